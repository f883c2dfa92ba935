"""Archive scale: orient_batch end to end at 1 000, 10 000 and 100 000 photos against OpenCV, in one run.

    bench/.venv/bin/python bench/bench_archive.py [--sizes 1000 10000 100000] [--out bench/results/archive.md]
        [--parts per-call profile e2e solve] [--workers 2]
    bench/.venv/bin/python bench/bench_archive.py --solve-only --sizes 1000 10000   (the pure solve alone)

For each size a GCP file is generated (deterministically: seed 14) in UTM 33N (an ODM gcp_list.txt, 20 GCPs per
photo, 1 px noise, one GCP 150 px off in every 20th photo; f = 4000 px, 4000 x 3000, 1000 m up). Then, each in a
fresh process whose peak resident memory is read at its end:

* end to end: ``read_gcps`` and ``orient_batch(robust=True, report_folder=..., opk_table=...)`` (reading,
  geodesy, solve, JSON and HTML reports, summary.csv and the OPK table on disk), on ``--workers`` processes;
* the pure solve on the same photos: their GCPs in each photo's local frame, solved by ``resect_many``
  (robust and not), and by a plain loop of OpenCV's SQPNP + solvePnPRefineLM (which does no geodesy and no
  blunder detection), with how many photos ``resect_many`` handed to ``resect``.

Then ``resect`` per call (the median of single calls) against OpenCV's SQPNP + LM at n = 6, 20, 200, 2000 on the
nadir scenes of ``scenes.py``, and a profile of what is left in one ``resect`` at n = 20 and in the batch.
Writes a markdown report; nothing is timed in the tests.
"""

import argparse
import atexit
import cProfile
import io
import json
import math
import os
import platform
import pstats
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SEED = 14
GCPS_PER_PHOTO = 20
CAMERA = dict(width=4000, height=3000, focal_px=4000.0)
PARTS = ("per-call", "profile", "e2e", "solve")


def make_block(path, photos, gcps_per_photo=GCPS_PER_PHOTO, seed=SEED):
    """Write the ODM GCP list of ``photos`` synthetic nadir photos (vectorised: 100 000 photos in seconds)."""
    from resection.core import opk_to_world_to_camera

    rng = np.random.default_rng(seed)
    width, height, focal = CAMERA["width"], CAMERA["height"], CAMERA["focal_px"]
    columns = int(np.ceil(np.sqrt(photos)))
    k = np.arange(photos)
    centre = np.column_stack([500000.0 + 400.0 * (k % columns) - 200.0 * columns,
                              4100000.0 + 400.0 * (k // columns), np.full(photos, 1200.0)])
    centre[:, :2] += rng.uniform(-50.0, 50.0, (photos, 2))
    rotation = opk_to_world_to_camera(rng.normal(0.0, 3.0, (photos, 3)))
    pixel = np.stack([rng.uniform(100, width - 100, (photos, gcps_per_photo)),
                      rng.uniform(100, height - 100, (photos, gcps_per_photo))], axis=-1)
    rays = np.concatenate([(pixel - [width / 2, height / 2]) / focal, np.ones((photos, gcps_per_photo, 1))], axis=-1)
    directions = np.einsum("pji,pnj->pni", rotation, rays)  # R^T ray: the world frame
    ground = 200.0 + rng.uniform(0.0, 50.0, (photos, gcps_per_photo))
    depth = (ground - centre[:, 2:3]) / directions[..., 2]
    xyz = centre[:, None] + depth[..., None] * directions
    observed = pixel + rng.normal(0.0, 1.0, pixel.shape)
    blunder = k % 20 == 0
    observed[blunder, 0] += np.where(observed[blunder, 0] < [width / 2, height / 2], 150.0, -150.0)
    observed -= 0.5  # ODM's pixel origin: the centre of the top-left pixel
    with open(path, "w", encoding="utf-8") as stream:
        stream.write("WGS84 UTM 33N\n")
        for p in range(photos):
            stream.write("".join(
                f"{x:.3f} {y:.3f} {z:.3f} {c:.2f} {r:.2f} photo_{p:06d}.jpg g{p}_{i}\n"
                for i, ((x, y, z), (c, r)) in enumerate(zip(xyz[p], observed[p]))))


def _camera():
    from resection.core import Camera

    return Camera(CAMERA["width"], CAMERA["height"], CAMERA["focal_px"])


def child_end_to_end(gcp_file, out, workers="1"):
    """read_gcps and orient_batch with reports on disk, on ``workers`` processes (a ProcessPoolExecutor; 1:
    this process); CPU time and peak memory count the workers too."""
    from concurrent.futures import ProcessPoolExecutor

    from resection.core import read_gcps
    from resection.core.batch import orient_batch

    workers = int(workers)
    start, cpu = time.perf_counter(), time.process_time()
    gcps = read_gcps(gcp_file)
    read_s = time.perf_counter() - start
    executor = ProcessPoolExecutor(workers) if workers > 1 else None
    try:
        batch = orient_batch(gcps, _camera(), robust=True, report_folder=os.path.join(out, "reports"),
                             opk_table=os.path.join(out, "opk.csv"), executor=executor)
    finally:
        if executor is not None:
            executor.shutdown()
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    workers_usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    files = len(os.listdir(os.path.join(out, "reports")))
    return {"wall_s": wall, "cpu_s": cpu + workers_usage.ru_utime + workers_usage.ru_stime, "main_cpu_s": cpu,  # the main process alone
            "read_s": read_s,
            "photos": len(batch.images), "ok": len(batch.succeeded), "files": files, "workers": workers,
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
            "worker_peak_rss_mb": workers_usage.ru_maxrss / 1024.0 if workers > 1 else 0.0}


def _opencv_loop(xyz_list, pixel_list, camera):
    import cv2

    matrix = camera.matrix.copy()
    matrix[0, 2] -= 0.5  # OpenCV's pixel origin is the centre of the top-left pixel
    matrix[1, 2] -= 0.5
    start = time.perf_counter()
    for xyz, pixel in zip(xyz_list, pixel_list):
        image = np.ascontiguousarray(pixel - 0.5)
        ok, rvec, tvec = cv2.solvePnP(xyz, image, matrix, None, flags=cv2.SOLVEPNP_SQPNP)
        if ok:
            cv2.solvePnPRefineLM(xyz, image, matrix, None, rvec, tvec)
    return time.perf_counter() - start


def child_solve(gcp_file):
    """The pure solve: each photo's GCPs in its local frame (made before the clock starts)."""
    from resection.core import LocalFrame, read_gcps
    from resection.core.solver.many import resect_many

    gcps = read_gcps(gcp_file)
    camera = _camera()
    xyz_list, pixel_list = [], []
    for image in gcps.images:
        photo = gcps.for_image(image)
        frame = LocalFrame.at_centroid(gcps.crs, photo.map_xyz)
        xyz_list.append(np.ascontiguousarray(frame.map_to_local(photo.map_xyz)))
        pixel_list.append(photo.pixel_xy)
    result = {"photos": len(xyz_list)}
    for robust in (True, False):
        stats = {}
        start, cpu = time.perf_counter(), time.process_time()
        resect_many(xyz_list, pixel_list, camera, robust=robust, stats=stats)
        result[f"resect_many_{'robust' if robust else 'plain'}_s"] = time.perf_counter() - start
        result[f"resect_many_{'robust' if robust else 'plain'}_cpu_s"] = time.process_time() - cpu
        result[f"stats_{'robust' if robust else 'plain'}"] = stats
    cpu = time.process_time()
    result["opencv_s"] = _opencv_loop(xyz_list, pixel_list, camera)
    result["opencv_cpu_s"] = time.process_time() - cpu
    return result


def child_per_call(trials):
    """Median of single resect calls against OpenCV SQPNP + LM on the same scenes."""
    import cv2

    sys.path.insert(0, HERE)
    from scenes import aerial_scene

    from resection.core import resect

    rows = []
    for n in (6, 20, 200, 2000):
        rng = np.random.default_rng(SEED + n)
        count = trials if n < 1000 else max(10, trials // 10)
        scenes = [aerial_scene(rng, n=n, noise_px=1.0) for _ in range(count)]
        ours, theirs, ours_cpu = [], [], []
        for camera, _, _, xyz, pixel, _ in scenes:
            start, cpu = time.perf_counter(), time.process_time()
            resect(xyz, pixel, camera)
            ours.append(time.perf_counter() - start)
            ours_cpu.append(time.process_time() - cpu)
            centred = np.ascontiguousarray(xyz - xyz.mean(axis=0))
            matrix = camera.matrix.copy()
            matrix[:2, 2] -= 0.5
            start = time.perf_counter()
            ok, rvec, tvec = cv2.solvePnP(centred, np.ascontiguousarray(pixel - 0.5), matrix, None,
                                          flags=cv2.SOLVEPNP_SQPNP)
            if ok:
                cv2.solvePnPRefineLM(centred, np.ascontiguousarray(pixel - 0.5), matrix, None, rvec, tvec)
            theirs.append(time.perf_counter() - start)
        rows.append({"n": n, "trials": count, "resect_ms": 1e3 * float(np.median(ours)),
                     "resect_cpu_ms": 1e3 * float(np.median(ours_cpu)), "opencv_ms": 1e3 * float(np.median(theirs))})
    camera, _, _, xyz, pixel, _ = aerial_scene(np.random.default_rng(SEED), n=20, noise_px=1.0)
    profile = cProfile.Profile()
    profile.enable()
    for _ in range(200):
        resect(xyz, pixel, camera)
    profile.disable()
    return {"rows": rows, "profile_n20": _profile_text(profile, 200, 14)}


def child_profile_batch(gcp_file, out):
    """Where the time of orient_batch goes (cumulative, the project's functions)."""
    from resection.core import read_gcps
    from resection.core.batch import orient_batch

    gcps = read_gcps(gcp_file)
    profile = cProfile.Profile()
    profile.enable()
    batch = orient_batch(gcps, _camera(), robust=True, report_folder=os.path.join(out, "reports"))
    profile.disable()
    return {"profile": _profile_text(profile, len(batch.images), 24, cumulative=True)}


def _profile_text(profile, calls, lines, cumulative=False):
    stream = io.StringIO()
    stats = pstats.Stats(profile, stream=stream)
    stats.sort_stats("cumulative" if cumulative else "tottime")
    stats.print_stats(r"core/|json|pyproj" if cumulative else "", lines)
    kept = [line for line in stream.getvalue().splitlines() if line.strip() and line.strip()[0].isdigit()]
    return f"per {'photo' if cumulative else 'call'}: divide the times by {calls}\n" + "\n".join(kept)


def _run_child(*arguments, environment=None):
    output = subprocess.run([sys.executable, os.path.abspath(__file__), "--child", *arguments], check=True,
                            capture_output=True, text=True, env=environment)
    return json.loads(output.stdout.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000])
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--out", default=os.path.join(HERE, "results", "archive.md"))
    parser.add_argument("--parts", nargs="+", choices=PARTS, default=list(PARTS),
                        help="the parts to run (default: all)")
    parser.add_argument("--workers", type=int, default=2,
                        help="processes for the end-to-end batch (a ProcessPoolExecutor; 1: no executor)")
    parser.add_argument("--child", nargs="+")
    parser.add_argument("--solve-only", action="store_true",
                        help="only the pure solve at each size (resect_many against OpenCV), printed as its table")
    args = parser.parse_args()
    if args.child:
        kind, *rest = args.child
        result = {"e2e": lambda: child_end_to_end(*rest), "solve": lambda: child_solve(*rest),
                  "per-call": lambda: child_per_call(int(rest[0])),
                  "profile": lambda: child_profile_batch(*rest)}[kind]()
        print(json.dumps(result))
        return
    import cv2

    from resection.core.report import software_version

    work = tempfile.mkdtemp(prefix="bench_archive.")
    atexit.register(shutil.rmtree, work, True)
    if args.solve_only:
        print("\n".join(_solve_header() + [_solve_row(work, size) for size in sorted(args.sizes)]))
        return
    started = time.time()
    load = os.getloadavg()
    header = [
        "# Archive scale: orient_batch end to end, against OpenCV",
        "",
        f"`{os.path.relpath(sys.executable)} bench/bench_archive.py --sizes {' '.join(map(str, args.sizes))}` "
        f"(Resection {software_version()}, commit {_commit()}), one run on this machine: {os.cpu_count()} cores "
        f"shared with other work (load average {load[0]:.1f} at the start; the load column gives it at the end of "
        f"each step), Python {platform.python_version()}, numpy {np.__version__}, OpenCV {cv2.__version__}. "
        "Synthetic photos: 20 GCPs each in one ODM GCP file in UTM 33N (1 px noise, one blunder of 150 px in every "
        "20th photo); robust estimation; f = 4000 px. The per-call medians and the profiles are measured first, "
        "then the sizes from the smallest (a stopped run keeps the sizes done).",
    ]
    per_call_lines = _per_call_section(args.trials) if "per-call" in args.parts else []
    profile_lines = _profile_section(work, min(args.sizes)) if "profile" in args.parts else []
    e2e_lines = [
        "", "## End to end (one process per size: reading, geodesy, solve, JSON + HTML reports, summary, OPK table)",
        "",
        f"orient_batch on {args.workers} worker process{'es (a ProcessPoolExecutor, one BLAS thread each)' if args.workers > 1 else ' (no executor)'}; "
        "CPU time counts the main process and the workers; peak memory is the main process's, and the largest "
        "worker's beside it.",
        "",
        "| photos | GCP rows | wall s | photos/s | CPU ms/photo | main process CPU ms/photo | reading s | "
        "peak memory MB | worker peak MB | files written | load |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    solve_lines = _solve_header() if "solve" in args.parts else []
    per_size = {}
    for size in sorted(args.sizes):
        gcp_file = os.path.join(work, f"gcp_list_{size}.txt")
        make_block(gcp_file, size)
        out = os.path.join(work, f"out_{size}")
        os.makedirs(out)
        if "e2e" in args.parts:
            # One BLAS thread per worker: the workers share the cores.
            e2e = _run_child("e2e", gcp_file, out, str(args.workers), environment=dict(
                os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1") if args.workers > 1 else None)
            per_size[size] = e2e
            e2e_lines.append(f"| {size} | {size * GCPS_PER_PHOTO} | {e2e['wall_s']:.1f} | {size / e2e['wall_s']:.0f} | "
                             f"{1e3 * e2e['cpu_s'] / size:.2f} | {1e3 * e2e.get('main_cpu_s', math.nan) / size:.2f} | "
                             f"{e2e['read_s']:.1f} | {e2e['peak_rss_mb']:.0f} | "
                             f"{e2e['worker_peak_rss_mb']:.0f} | {e2e['files']} | {os.getloadavg()[0]:.1f} |")
        shutil.rmtree(out)
        if "solve" in args.parts:
            solve_lines.append(_solve_row(work, size, gcp_file))
        else:
            os.unlink(gcp_file)
        _write(args.out, header + e2e_lines + _linearity(per_size) + solve_lines + per_call_lines + profile_lines
               + ["", f"Run time of the benchmark so far: {(time.time() - started) / 60:.1f} min."])
    with open(args.out, encoding="utf-8") as stream:
        print(stream.read())


def _solve_header():
    return [
        "", "## The pure solve on the same photos (each photo's GCPs in its local frame, made beforehand)", "",
        "Wall ms per photo, CPU ms per photo in brackets (the machine's other work takes a share of the wall time).",
        "",
        "| photos | resect_many robust ms/photo | resect_many without robust ms/photo | OpenCV SQPNP + LM loop "
        "ms/photo | photos handed to resect, robust | why | without robust | why | load |",
        "|---|---|---|---|---|---|---|---|---|"]


def _solve_row(work, size, gcp_file=None):
    """The pure solve's table row at ``size`` photos (the GCP file made here unless given; removed after)."""
    if gcp_file is None:
        gcp_file = os.path.join(work, f"gcp_list_{size}.txt")
        make_block(gcp_file, size)
    solve = _run_child("solve", gcp_file)
    os.unlink(gcp_file)
    handed = []
    for kind in ("robust", "plain"):
        stats = solve[f"stats_{kind}"]
        why = "; ".join(f"{reason}: {count}" for reason, count in stats["resect reasons"].items()) or "-"
        handed.append(f"{stats['resect']} ({100 * stats['resect'] / size:.1f} %) | {why}")
    return (f"| {size} | {1e3 * solve['resect_many_robust_s'] / size:.3f} "
            f"({1e3 * solve['resect_many_robust_cpu_s'] / size:.3f}) | "
            f"{1e3 * solve['resect_many_plain_s'] / size:.3f} ({1e3 * solve['resect_many_plain_cpu_s'] / size:.3f}) | "
            f"{1e3 * solve['opencv_s'] / size:.3f} ({1e3 * solve['opencv_cpu_s'] / size:.3f}) | "
            f"{' | '.join(handed)} | {os.getloadavg()[0]:.1f} |")


def _linearity(per_size):
    """The line comparing the largest size with the smallest (time and memory per photo)."""
    sizes = sorted(per_size)
    linearity = []
    if len(sizes) > 1:
        first, last = sizes[0], sizes[-1]
        ratio = (per_size[last]["wall_s"] / per_size[first]["wall_s"]) / (last / first)
        cpu_ratio = (per_size[last]["cpu_s"] / per_size[first]["cpu_s"]) / (last / first)
        linearity = ["", f"Linearity: {last} photos took {ratio:.2f} times {last // first} x the wall time of "
                         f"{first} ({cpu_ratio:.2f} times in CPU time; 1.00 is linear). Peak memory per photo "
                         f"at {last}: {1e3 * per_size[last]['peak_rss_mb'] / last:.1f} kB; between {first} and "
                         f"{last}: {1e3 * (per_size[last]['peak_rss_mb'] - per_size[first]['peak_rss_mb']) / (last - first):.1f}"
                         " kB per photo more."]
    return linearity


def _per_call_section(trials):
    per_call = _run_child("per-call", str(trials))
    lines = ["", "## resect per call against OpenCV (median of single calls, the same scenes)", "",
             f"Load average {os.getloadavg()[0]:.1f} after it.", "",
             "| n | trials | resect ms | resect CPU ms | OpenCV SQPNP + LM ms |", "|---|---|---|---|---|"]
    lines += [f"| {row['n']} | {row['trials']} | {row['resect_ms']:.2f} | {row['resect_cpu_ms']:.2f} | "
              f"{row['opencv_ms']:.3f} |" for row in per_call["rows"]]
    single = _run_child("per-call", str(max(10, trials // 4)),
                        environment=dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1"))
    lines += ["", "The same with BLAS held to one thread (OPENBLAS_NUM_THREADS=1): "
              + ", ".join(f"n = {row['n']}: {row['resect_ms']:.2f} ms" for row in single["rows"]) + "."]
    return lines + ["", "## What is left", "", "One `resect` at n = 20 (200 calls, by own time):", "", "```",
                    per_call["profile_n20"], "```"]


def _profile_section(work, size):
    gcp_file = os.path.join(work, f"gcp_list_profile_{size}.txt")
    make_block(gcp_file, size)
    out = os.path.join(work, "profile")
    os.makedirs(out)
    profile = _run_child("profile", gcp_file, out)
    shutil.rmtree(out)
    os.unlink(gcp_file)
    return ["", f"orient_batch of {size} photos (cumulative, under the profiler):", "", "```", profile["profile"], "```"]


def _write(path, lines):
    """The report so far (a long run's sizes are kept when a later one is stopped)."""
    with open(path, "w", encoding="utf-8") as stream:
        stream.write("\n".join(lines) + "\n")


def _commit():
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=HERE, capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


if __name__ == "__main__":
    main()
