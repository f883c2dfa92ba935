"""Median time per `resect` call on synthetic aerial scenes (camera 1000 m up, f = 4000 px, 0.5 px noise).

    python bench/bench_resect_speed.py [--trials 200] [--profile 20]

Prints a markdown table of the median CPU time (the process's, so other work on a shared machine counts
less) and wall time per call; targets on a 2-core machine: n=6 <= 5 ms, n=20 <= 1 ms, robust with 30 %
blunders <= 15 ms, n=2000 <= 100 ms. ``--profile n`` adds cProfile's view of ``trials`` calls at n GCPs:
the Python calls per resect and where the time goes. Run it with ``OPENBLAS_NUM_THREADS=1`` too: the same
figures at n = 200 and 2000 show that the solver calls no threaded BLAS.
"""

import argparse
import cProfile
import io
import os
import platform
import pstats
import time

import numpy as np

from resection.core import resect
from scenes import add_blunders, aerial_scene


def median_ms(rng, trials, n, robust=False, blunder_fraction=0.0):
    """(CPU, wall) median milliseconds per call over ``trials`` scenes, after one call to warm up."""
    cpu, wall = [], []
    for trial in range(trials + 1):
        camera, _, _, object_xyz, pixel_xy, _ = aerial_scene(rng, n=n)
        if blunder_fraction:
            pixel_xy, _ = add_blunders(rng, pixel_xy, blunder_fraction)
        cpu_start, wall_start = time.process_time(), time.perf_counter()
        resect(object_xyz, pixel_xy, camera, robust=robust)
        if trial:
            cpu.append(time.process_time() - cpu_start)
            wall.append(time.perf_counter() - wall_start)
    return 1e3 * float(np.median(cpu)), 1e3 * float(np.median(wall))


def profile(rng, trials, n, lines=25):
    """cProfile of ``trials`` calls at ``n`` GCPs: the calls per resect and the top of the own-time list."""
    scenes = [aerial_scene(rng, n=n) for _ in range(trials)]
    profiler = cProfile.Profile()
    profiler.enable()
    for camera, _, _, object_xyz, pixel_xy, _ in scenes:
        resect(object_xyz, pixel_xy, camera)
    profiler.disable()
    text = io.StringIO()
    stats = pstats.Stats(profiler, stream=text)
    stats.sort_stats("tottime").print_stats(lines)
    print(f"\nProfile at n = {n}: {stats.total_calls / trials:.0f} Python calls per resect\n\n```")
    print("\n".join(line for line in text.getvalue().splitlines() if line.strip())[:6000])
    print("```")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--profile", type=int, default=None, metavar="N", help="also profile resect at N GCPs")
    args = parser.parse_args()
    rng = np.random.default_rng(1)
    cases = [
        ("n = 6", dict(n=6), 5.0),
        ("n = 20", dict(n=20), 1.0),
        ("n = 20, robust, 30 % blunders", dict(n=20, robust=True, blunder_fraction=0.3), 15.0),
        ("n = 200", dict(n=200), None),
        ("n = 2000", dict(n=2000), 100.0),
        ("n = 2000, robust, 30 % blunders", dict(n=2000, robust=True, blunder_fraction=0.3), None),
    ]
    print(f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}, trials {args.trials}, "
          f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}, "
          f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print("| case | median CPU ms | median wall ms | target ms |\n|---|---|---|---|")
    for name, kwargs, target in cases:
        trials = args.trials if kwargs["n"] < 1000 else max(3, args.trials // 10)
        cpu, wall = median_ms(rng, trials, **kwargs)
        print(f"| {name} | {cpu:.2f} | {wall:.2f} | {target if target else '-'} |")
    if args.profile:
        profile(rng, args.trials, args.profile)


if __name__ == "__main__":
    main()
