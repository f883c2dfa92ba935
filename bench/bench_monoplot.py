"""Monoplotting on a real oriented photo, and its speed against the orthophoto's.

1. Real case (the NGI frames in ``../shared/data/orthority_ngi_aerial``, which may not ship with the
   project): corners picked in the raw photo by a Harris detector are cast to the DEM with
   ``image_to_ground``; the same corners are found, independently, in the orthophotos Orthority and
   Resection make of the frame (Harris again); the distance from where ``image_to_ground`` puts each corner
   to the nearest corner the orthophoto shows is reported in orthophoto pixels.
2. Speed: ``image_to_ground`` of about a million pixels of the frame (every pixel centre, 737 280, and a
   million random pixels), and the orthophoto of the same frame at 5 m (1 Mpx) and 1 m (27 Mpx), in this
   process, wall and CPU time; the orthophoto's time per million output pixels beside the cast's per
   million pixels. Also the synthetic curved-Earth block of the tests.

    .venv/core/bin/python bench/bench_monoplot.py        # writes bench/results/monoplot.md

Orthority runs from its own venv (as bench/bench_ortho.py): ``/usr/bin/python3 -m venv bench/.venv-ortho &&
bench/.venv-ortho/bin/pip install orthority``.
"""

import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy import ndimage

REPO = Path(__file__).resolve().parent.parent
# ../shared beside the checkout (or beside the folder of worktrees it is one of).
NGI = next((folder / "shared" / "data" / "orthority_ngi_aerial" for folder in (REPO.parent, REPO.parent.parent)
            if (folder / "shared" / "data" / "orthority_ngi_aerial").exists()),
           REPO.parent / "shared" / "data" / "orthority_ngi_aerial")
ORTHORITY = REPO / "bench" / ".venv-ortho" / "bin" / "oty"
RESULTS = REPO / "bench" / "results" / "monoplot.md"
FRAME = "3324c_2015_1004_05_0182_RGB"
RESOLUTION = 5.0
MATCH_RADIUS_PX = 3.0
RUNS = 2  # image_to_ground and the orthophoto: the better of this many runs


def harris_corners(gray, count=200, spacing=15, border=12):
    """Sub-pixel Harris corners (n, 2) as (column, row) in GDAL's convention (pixel centres at + 0.5),
    the ``count`` strongest at least ``spacing`` pixels apart, away from the edges and from no-data."""
    gray = np.asarray(gray, float)
    valid = np.isfinite(gray)
    filled = np.where(valid, gray, np.nanmean(gray))
    gx, gy = ndimage.sobel(filled, axis=1), ndimage.sobel(filled, axis=0)
    xx, yy, xy = (ndimage.gaussian_filter(a, 1.5) for a in (gx * gx, gy * gy, gx * gy))
    response = xx * yy - xy * xy - 0.05 * (xx + yy) ** 2
    response[~ndimage.binary_erosion(valid, iterations=border)] = -np.inf
    peaks = (response == ndimage.maximum_filter(response, size=spacing)) & np.isfinite(response)
    rows, cols = np.nonzero(peaks)
    order = np.argsort(response[rows, cols])[::-1][:count]
    rows, cols = rows[order], cols[order]
    inside = (rows > 0) & (cols > 0) & (rows < gray.shape[0] - 1) & (cols < gray.shape[1] - 1)
    order = np.flatnonzero(inside)
    rows, cols = rows[order], cols[order]
    points = []
    for r, c in zip(rows, cols):
        if not np.all(np.isfinite(response[r - 1:r + 2, c - 1:c + 2])):
            continue
        # A parabola through the peak and its neighbours on each axis.
        dc = _vertex(response[r, c - 1], response[r, c], response[r, c + 1])
        dr = _vertex(response[r - 1, c], response[r, c], response[r + 1, c])
        points.append((c + dc + 0.5, r + dr + 0.5))
    return np.array(points)


def _vertex(before, at, after):
    denominator = before - 2 * at + after
    return 0.0 if denominator == 0 else float(np.clip(0.5 * (before - after) / denominator, -0.5, 0.5))


def _gray(path):
    import rasterio

    with rasterio.open(path) as dataset:
        data = dataset.read().astype(float).mean(axis=0)
        if dataset.crs is not None:
            data[dataset.dataset_mask() == 0] = np.nan
        return data, dataset.transform


def real_case(work):
    import rasterio

    from resection.core import image_to_ground, orthorectify, read_orientation

    orientation = read_orientation(NGI / "ngi_xyz_opk.csv", image=FRAME, camera=NGI / "ngi_int_param.yaml")
    theirs_dir = work / "oty"
    theirs_dir.mkdir()
    subprocess.run([str(ORTHORITY), "frame", "--dem", str(NGI / "dem.tif"), "--int-param", str(NGI / "ngi_int_param.yaml"),
                    "--ext-param", str(NGI / "ngi_xyz_opk.csv"), "--res", str(RESOLUTION), "--interp", "bilinear",
                    "--dem-interp", "bilinear", "--write-mask", "--out-dir", str(theirs_dir), "--overwrite",
                    str(NGI / f"{FRAME}.tif")], check=True, capture_output=True)
    theirs = theirs_dir / f"{FRAME}_ORTHO.tif"
    with rasterio.open(theirs) as dataset:
        bounds, resolution = tuple(dataset.bounds), dataset.res[0]
    ours = work / "ours.tif"
    orthorectify(NGI / f"{FRAME}.tif", orientation, ours, dem=NGI / "dem.tif", resolution=resolution, bounds=bounds,
                 resampling="bilinear")
    photo_gray, _ = _gray(NGI / f"{FRAME}.tif")
    picked = harris_corners(photo_gray)
    ground = image_to_ground(orientation, picked, dem=NGI / "dem.tif")
    rows = {}
    for name, path in (("Orthority", theirs), ("Resection", ours)):
        gray, transform = _gray(path)
        found = harris_corners(gray, count=2000, spacing=7)
        inverse = ~transform
        predicted = np.column_stack([inverse.a * ground.map_xyz[:, 0] + inverse.b * ground.map_xyz[:, 1] + inverse.c,
                                     inverse.d * ground.map_xyz[:, 0] + inverse.e * ground.map_xyz[:, 1] + inverse.f])
        distance = np.linalg.norm(predicted[:, None, :] - found[None, :, :], axis=2).min(axis=1)
        matched = ground.hit & (distance <= MATCH_RADIUS_PX)
        rows[name] = (int(ground.hit.sum()), int(matched.sum()), distance[matched])
    return len(picked), rows, ground.warnings


def timed(function, *args, **kwargs):
    wall, cpu = time.perf_counter(), time.process_time()
    result = function(*args, **kwargs)
    return result, time.perf_counter() - wall, time.process_time() - cpu


def best_of(runs, function, *args, **kwargs):
    """``timed`` of the run with the least CPU time among ``runs`` (on a shared machine one run can take
    the kernel's time for memory, e.g. compacting pages, on top of its own)."""
    return min((timed(function, *args, **kwargs) for _ in range(runs)), key=lambda outcome: outcome[2])


def speed(work):
    from resection.core import image_to_ground, orthorectify, read_orientation

    orientation = read_orientation(NGI / "ngi_xyz_opk.csv", image=FRAME, camera=NGI / "ngi_int_param.yaml")
    camera = orientation.camera
    cols, rows = np.meshgrid(np.arange(camera.width) + 0.5, np.arange(camera.height) + 0.5)
    every_pixel = np.column_stack([cols.ravel(), rows.ravel()])
    rng = np.random.default_rng(0)
    million = np.column_stack([rng.uniform(0, camera.width, 1_000_000), rng.uniform(0, camera.height, 1_000_000)])
    image_to_ground(orientation, every_pixel[:1000], dem=NGI / "dem.tif")  # imports and caches warmed
    lines = []
    for label, pixels in (("every pixel centre of the frame", every_pixel), ("a million random pixels", million)):
        result, wall, cpu = best_of(RUNS, image_to_ground, orientation, pixels, dem=NGI / "dem.tif")
        lines.append((f"image_to_ground, {label}", len(pixels), wall, cpu, float(result.hit.mean())))
        (_, status), wall, cpu = timed(marched, orientation, pixels, NGI / "dem.tif")
        lines.append((f"the same by the march (as image_to_ground cast before the patch cast), {label}", len(pixels),
                      wall, cpu, float(np.mean(status == 0))))
    comparison = cast_comparison(orientation, NGI / "dem.tif", [("NGI frame, every pixel centre", every_pixel),
                                                                  ("NGI frame, a million random pixels", million)])
    for resolution in (5.0, 1.0):
        result, wall, cpu = best_of(RUNS, orthorectify, NGI / f"{FRAME}.tif", orientation, work / f"ortho_{resolution:g}.tif",
                                  dem=NGI / "dem.tif", resolution=resolution, overwrite=True)
        lines.append((f"orthorectify at {resolution:g} m (output pixels)", result.width * result.height, wall, cpu,
                      result.valid_fraction))
    return lines, comparison


def marched(orientation, pixels, dem):
    """image_to_ground's cast as it was before the patch cast: the DEM read, then every ray marched."""
    from resection.core.geodesy.photo_frame import PhotoFrame
    from resection.core.geodesy.utm import projected_orientation
    from resection.core.products import ground

    orientation = projected_orientation(orientation)
    frame = PhotoFrame(orientation)
    surface = ground.surface_for_photo(orientation, dem, None, frame)
    return ground.pixel_to_ground(orientation, pixels, surface, frame)


def cast_comparison(orientation, dem, pixel_sets):
    """The rays of each pixel set cast by the march (RayCaster) and by the patch cast (PatchCaster) on one
    surface read once: CPU time per ray on one thread (the better of two runs), wall and CPU time with the
    default threads, and how far the answers agree."""
    from resection.core.geodesy.photo_frame import PhotoFrame
    from resection.core.geodesy.utm import projected_orientation
    from resection.core.products import ground
    from resection.core.products.patch_cast import PatchCaster

    orientation = projected_orientation(orientation)
    frame = PhotoFrame(orientation)
    surface = ground.surface_for_photo(orientation, dem, None, frame)
    rows = []
    for label, pixels in pixel_sets:
        rays = orientation.camera.pixel_to_ray(pixels) @ frame.local_to_camera
        march = ground.RayCaster(frame, surface)
        patches = PatchCaster(frame, surface, march)
        single = {}
        for name, caster in (("march", march), ("patch cast", patches)):
            caster.cast(rays[:1000], threads=1)
            best = np.inf
            for _ in range(2):
                result, _, cpu = timed(caster.cast, rays, threads=1)
                best = min(best, cpu)
            _, wall, cpu = timed(caster.cast, rays)
            single[name] = (result, best, wall, cpu)
        (_, distance, status), _, _, _ = single["patch cast"]
        (_, march_distance, march_status), _, _, _ = single["march"]
        both = (status == ground.HIT) & (march_status == ground.HIT)
        gap = np.abs(distance - march_distance)[both]
        other = int(np.sum(gap >= 1e-3) + np.sum(status != march_status))
        agreement = (int(both.sum()), int(np.sum(gap <= 1e-6)), int(np.sum((gap > 1e-6) & (gap < 1e-3))),
                     float(gap[gap < 1e-3].max()) if np.any(gap < 1e-3) else 0.0, other)
        rows.append((label, len(rays), single["march"][1:], single["patch cast"][1:], agreement))
    return surface.heights.shape, rows


def synthetic_speed(work):
    sys.path.insert(0, str(REPO / "tests"))
    import monoplot_scenes as scenes

    from resection.core import image_to_ground, read_orientation

    scene, report = scenes.oriented_curved_earth_scene(work)
    orientation = read_orientation(report)
    rng = np.random.default_rng(1)
    pixels = np.column_stack([rng.uniform(0, 4000, 1_000_000), rng.uniform(0, 3000, 1_000_000)])
    result, wall, cpu = best_of(RUNS, image_to_ground, orientation, pixels, dem=scene.dem)
    error = np.linalg.norm(image_to_ground(orientation, scene.pixel_xy, dem=scene.dem).map_xyz - scene.ground_xyz,
                           axis=1)
    comparison = cast_comparison(orientation, scene.dem, [("synthetic block, a million random pixels", pixels)])
    return ("image_to_ground, a million random pixels of the synthetic block", len(pixels), wall, cpu,
            float(result.hit.mean())), float(error.max()), comparison


def main():
    if not ORTHORITY.exists():
        raise SystemExit(f"{ORTHORITY} is missing: /usr/bin/python3 -m venv bench/.venv-ortho && "
                         "bench/.venv-ortho/bin/pip install orthority")
    load_before = os.getloadavg()[0]
    uptime_before = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    with tempfile.TemporaryDirectory() as work:
        work = Path(work)
        picked, rows, warnings = real_case(work)
        lines, (ngi_shape, ngi_casts) = speed(work)
        synthetic, synthetic_error, (block_shape, block_casts) = synthetic_speed(work)
    load_after = os.getloadavg()[0]
    uptime_after = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    text = [
        "# Monoplotting: a real oriented photo, and speed",
        "",
        f"Command: `.venv/core/bin/python bench/bench_monoplot.py`  ",
        f"Python {platform.python_version()}; {platform.machine()}, {os.cpu_count()} CPUs; date "
        f"{time.strftime('%Y-%m-%d %H:%M')}; 1-minute load average {load_before:.2f} before, {load_after:.2f} after "
        "(the machine is shared: the load includes other users' work).",
        "",
        f"## Real case: NGI frame {FRAME}, DEM, orthophotos at {RESOLUTION:g} m",
        "",
        f"{picked} Harris corners picked in the raw photo, cast to the DEM by `image_to_ground`; corners found "
        "independently in each orthophoto (Harris, 2000 strongest); for each cast corner, the distance to the nearest "
        f"orthophoto corner within {MATCH_RADIUS_PX:g} px (orthophoto pixels of {RESOLUTION:g} m; corners with no "
        "match within that radius are counted, not measured).",
        "",
        "| orthophoto | cast corners that hit | matched | median [px] | 90 % [px] | max [px] |",
        "|---|---|---|---|---|---|",
    ]
    for name, (hit, matched, distance) in rows.items():
        text.append(f"| {name} | {hit} | {matched} | {np.median(distance):.3f} | {np.percentile(distance, 90):.3f} | "
                    f"{distance.max():.3f} |")
    text += ["", "Warnings of the cast: " + ("; ".join(warnings) if warnings else "none") + ".", "",
             "## Speed", "",
             f"In one process, after a warm-up call; wall and CPU time (all threads) of the run with the least CPU time "
             f"among {RUNS} (image_to_ground and the orthophoto; the march: one run); per million pixels cast or output.",
             "", "| what | pixels | wall [s] | CPU [s] | wall per Mpx [s] | CPU per Mpx [s] | hit / valid |",
             "|---|---|---|---|---|---|---|"]
    for label, count, wall, cpu, share in lines + [synthetic]:
        text.append(f"| {label} | {count} | {wall:.2f} | {cpu:.2f} | {wall / count * 1e6:.3f} | {cpu / count * 1e6:.3f} | "
                    f"{share:.3f} |")
    text += ["", f"The synthetic block's truth (7662 points over the frame) is met within {synthetic_error:.2e} m.", ""]
    text += ["## Ray cast: the march against the patch cast", "",
             "The rays of the pixels cast on the surface read once (the NGI DEM: "
             f"{ngi_shape[0]} x {ngi_shape[1]} cells; the synthetic block's: {block_shape[0]} x {block_shape[1]}) by "
             "`RayCaster` (the march) and `PatchCaster`; CPU per ray on one thread (`threads=1`, the better of two "
             "runs), then wall and CPU with the default threads (all CPUs). `uptime` before the bench: "
             f"`{uptime_before}`; after: `{uptime_after}`.", "",
             "| rays | n | march, 1 thread CPU [us/ray] | patch cast, 1 thread CPU [us/ray] | speed-up | "
             "march wall / CPU [s] | patch cast wall / CPU [s] |", "|---|---|---|---|---|---|---|"]
    agreements = []
    for label, count, march, patches, agreement in ngi_casts + block_casts:
        text.append(f"| {label} | {count} | {march[0] / count * 1e6:.3f} | {patches[0] / count * 1e6:.3f} | "
                    f"{march[0] / patches[0]:.1f} | {march[1]:.2f} / {march[2]:.2f} | {patches[1]:.2f} / {patches[2]:.2f} |")
        agreements.append((label, agreement))
    text += ["", "| rays | hit by both | same point within 1e-6 m | same crossing, 1e-6 m to 1 mm apart | "
             "largest gap on the same crossing [m] | another crossing, or a hit where the march missed |",
             "|---|---|---|---|---|---|"]
    for label, (both, within, grazing, largest, other) in agreements:
        text.append(f"| {label} | {both} | {within} | {grazing} | {largest:.2e} | {other} |")
    text.append("")
    notes = ""
    marker = "<!-- notes (kept by bench_monoplot.py) -->"
    if RESULTS.exists() and marker in RESULTS.read_text():
        notes = RESULTS.read_text().split(marker, 1)[1]
    RESULTS.write_text("\n".join(text) + "\n" + marker + notes.rstrip("\n") + "\n")
    print(RESULTS.read_text())


if __name__ == "__main__":
    main()
