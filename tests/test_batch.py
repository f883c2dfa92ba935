"""Many photos in one call: each photo succeeds or fails on its own."""

import json
from pathlib import Path

import numpy as np
import pytest

from resection.core import Camera, GcpSet, InputError
from resection.core.batch import orient_batch

SAMPLE_GCPS = Path(__file__).resolve().parent.parent / "resources" / "sample" / "gcp_list_floatxy_raw.txt"


def test_a_photo_without_its_camera_fails_alone():
    """Per-photo cameras: the photo missing from the mapping is listed as failed, the others are oriented."""
    camera = Camera(4000, 3000, 2904.0)
    batch = orient_batch(SAMPLE_GCPS, {"IMG_5350.JPG": camera, "IMG_5352.JPG": camera},
                         images=["IMG_5350.JPG", "IMG_5351.JPG", "IMG_5352.JPG"])
    outcomes = {o.image: o for o in batch.outcomes}
    assert outcomes["IMG_5350.JPG"].ok and outcomes["IMG_5352.JPG"].ok
    assert not outcomes["IMG_5351.JPG"].ok
    assert "No camera for photo 'IMG_5351.JPG'" in outcomes["IMG_5351.JPG"].error


def test_a_camera_file_is_read_once_for_the_whole_batch(tmp_path):
    camera_file = tmp_path / "camera.json"
    camera_file.write_text('{"width": 4000, "height": 3000, "focal_px": 2904.0}')
    batch = orient_batch(SAMPLE_GCPS, str(camera_file), images=["IMG_5350.JPG", "IMG_5351.JPG"])
    assert [o.ok for o in batch.outcomes] == [True, True]
    assert batch.outcomes[0].report["camera"]["focal_px"] == 2904.0


def _survey(rng, true_camera, photos=8, n=12):
    """GCPs of several nadir photos at different heights taken with one camera (local frame)."""
    from resection.core import GroundControlPoint, opk_to_world_to_camera
    from synthetic import random_pixels

    points, poses = [], {}
    for k in range(photos):
        position = np.array([rng.uniform(-300, 300), rng.uniform(-300, 300), rng.uniform(700, 900)])
        rotation = opk_to_world_to_camera(rng.normal(0, 3, 3))
        pixels = random_pixels(rng, true_camera, n)
        rays = np.concatenate([true_camera.pixel_to_normalised(pixels), np.ones((n, 1))], axis=1) @ rotation
        heights = rng.uniform(0, 30, n)
        xyz = position + ((heights - position[2]) / rays[:, 2])[:, None] * rays
        noisy = pixels + rng.normal(0, 0.5, pixels.shape)
        points += [GroundControlPoint(id=f"p{k}_{i}", x=x, y=y, z=z, col=c, row=r, image=f"img{k}")
                   for i, ((x, y, z), (c, r)) in enumerate(zip(xyz, noisy))]
        poses[f"img{k}"] = position
    return GcpSet(points, None), poses


def test_one_camera_for_a_set_of_photos_is_better_determined_than_any_one_photo():
    rng = np.random.default_rng(2)
    true = Camera(4000, 3000, 3500.0, k1=-0.06)
    gcps, positions = _survey(rng, true)
    shared = orient_batch(gcps, Camera(4000, 3000), calibrate="f,k1", shared_camera=True, pixel_sigma_px=0.5)
    single = orient_batch(gcps, Camera(4000, 3000), calibrate="f,k1", pixel_sigma_px=0.5)
    camera = shared.shared_camera
    assert abs(camera.camera.focal_px - 3500.0) < 4 * camera.std["focal_px"]
    assert abs(camera.camera.k1 + 0.06) < 4 * camera.std["k1"]
    assert camera.std["focal_px"] < 0.5 * min(o.report["camera"]["std"]["focal_px"] for o in single.succeeded)
    for outcome in shared.outcomes:
        report = outcome.report
        assert report["camera"]["focal_px"] == camera.camera.focal_px and report["camera"]["shared"]["photos"] == 8
        assert report["camera"]["estimated"] == ["focal_px", "k1"]
        position = np.array([report["position"][k] for k in "xyz"])
        assert np.linalg.norm(position - positions[outcome.image]) < 5.0


def test_shared_camera_needs_the_parameters_named():
    rng = np.random.default_rng(3)
    gcps, _ = _survey(rng, Camera(4000, 3000, 3500.0), photos=2)
    with pytest.raises(InputError, match="needs the parameters to estimate named"):
        orient_batch(gcps, Camera(4000, 3000), calibrate="auto", shared_camera=True)


@pytest.mark.parametrize("options", [{}, {"calibrate": "f"}, {"attitude_deg": (0.0, 0.0, 0.0),
                                                               "attitude_std_deg": (10.0, 10.0, 10.0)}],
                         ids=["default", "calibrate", "attitude prior"])
def test_a_batch_gives_each_photo_the_report_orient_gives_it(options):
    """The chunks solved together (the default path by arrays over photos, the others by resect) give every
    photo orient's own report, whatever the options."""
    from resection.core import orient

    rng = np.random.default_rng(6)
    gcps, _ = _survey(rng, Camera(4000, 3000, 3500.0), photos=40)
    camera = Camera(4000, 3000, 3500.0)
    batch = orient_batch(gcps, camera, pixel_sigma_px=0.5, **options)
    assert len(batch.succeeded) == 40
    for outcome in batch.outcomes:
        single = orient(gcps, camera, image=outcome.image, pixel_sigma_px=0.5, **options).to_dict()
        assert outcome.report.keys() == single.keys()
        assert outcome.report["warnings"] == single["warnings"]
        assert outcome.report["camera"] == single["camera"]
        for key in ("x", "y", "z"):
            assert outcome.report["position"][key] == pytest.approx(single["position"][key], abs=1e-6)
        assert [g["inlier"] for g in outcome.report["gcps"]] == [g["inlier"] for g in single["gcps"]]


def test_a_shared_camera_is_in_every_streamed_report(tmp_path):
    import json

    rng = np.random.default_rng(2)
    gcps, _ = _survey(rng, Camera(4000, 3000, 3500.0, k1=-0.06))
    batch = orient_batch(gcps, Camera(4000, 3000), calibrate="f,k1", shared_camera=True, pixel_sigma_px=0.5,
                         report_folder=tmp_path / "reports")
    focal = batch.shared_camera.camera.focal_px
    assert len(batch.succeeded) == 8
    for outcome in batch.succeeded:
        report = json.loads((tmp_path / "reports" / outcome.report_file).read_text(encoding="utf-8"))
        assert report["camera"]["focal_px"] == focal and report["camera"]["shared"]["photos"] == 8


@pytest.mark.parametrize("crs", ["EPSG:32633", "EPSG:4326"], ids=["projected", "geographic"])
def test_the_map_terms_of_a_chunk_are_each_frame_s_own(crs):
    """The map terms made for a chunk's photos at once (a few PROJ calls for all) are those each photo's own
    frame gives one by one: position, rotation, OPK, covariance, WGS 84 position, convergence, ground distance."""
    import pyproj

    from resection.core.geodesy.frames import LocalFrame
    from resection.core.orient import _ground_distance, _map_terms_many, _pose_in_map_terms
    from resection.core.solver.resect import resect
    from synthetic import aerial_scene

    rng = np.random.default_rng(31)
    frames, results = [], []
    to_map = pyproj.Transformer.from_crs("EPSG:32633", crs, always_xy=True)
    for k in range(12):
        camera, _, _, xyz, pixels, _ = aerial_scene(rng, n=10, noise_px=0.5)
        xyz = xyz + [440000.0 + 10000.0 * k, 4100000.0 + 1500.0 * (k % 4), 300.0]
        map_xyz = np.column_stack(to_map.transform(xyz[:, 0], xyz[:, 1], xyz[:, 2]))
        frame = LocalFrame.at_centroid(crs, map_xyz)
        frames.append(frame)
        results.append(resect(frame.map_to_local(map_xyz), pixels, camera))
    terms = _map_terms_many(frames, results)
    for frame, result, got in zip(frames, results, terms):
        pose = _pose_in_map_terms(frame, result)
        scale = 1e-9 if crs == "EPSG:4326" else 1e-4  # degrees or metres: a tenth of a millimetre
        assert np.allclose(got.pose.position, pose.position, rtol=0, atol=scale)
        assert np.allclose(got.pose.world_to_camera, pose.world_to_camera, rtol=0, atol=1e-9)
        assert np.allclose(got.pose.opk_deg, pose.opk_deg, rtol=0, atol=1e-7)
        assert np.allclose(got.pose.opk_enu_deg, pose.opk_enu_deg, rtol=0, atol=1e-7)
        assert np.allclose(got.pose.covariance, pose.covariance, rtol=1e-6, atol=1e-14)
        assert np.allclose(got.pose.std, pose.std, rtol=1e-6, atol=1e-12)
        assert got.pose.std_units == pose.std_units
        assert np.allclose(got.geographic, frame.to_wgs84(pose.position), rtol=0, atol=1e-9)
        if crs == "EPSG:32633":
            assert got.convergence_deg == pytest.approx(frame.meridian_convergence_deg(pose.position), abs=1e-9)
        else:
            assert got.convergence_deg is None
        assert got.ground_distance_m == pytest.approx(_ground_distance(frame, np.asarray(result.position)), abs=1e-6)
    if crs == "EPSG:32633":  # photos away from the central meridian: real convergences, of both signs
        assert max(t.convergence_deg for t in terms) > 0.1 and min(t.convergence_deg for t in terms) < -0.1


def test_an_executor_is_handed_a_few_chunks_at_a_time():
    """Chunks go to an executor as earlier ones finish, at most chunks_in_flight at once (two per worker and
    two more), so that the photos' GCP subsets are not all held at once; the outcomes keep the list's order."""
    import threading
    from concurrent.futures import ThreadPoolExecutor

    from resection.core.batch import chunks_in_flight

    class CountingPool(ThreadPoolExecutor):
        def __init__(self):
            super().__init__(max_workers=1)
            self.lock, self.pending, self.most = threading.Lock(), 0, 0

        def submit(self, fn, *args):
            with self.lock:
                self.pending += 1
                self.most = max(self.most, self.pending)
            future = super().submit(fn, *args)
            future.add_done_callback(self._done)
            return future

        def _done(self, _):
            with self.lock:
                self.pending -= 1

    rng = np.random.default_rng(8)
    gcps, _ = _survey(rng, Camera(4000, 3000, 3500.0), photos=40)
    with CountingPool() as pool:
        batch = orient_batch(gcps, Camera(4000, 3000, 3500.0), executor=pool)
    assert chunks_in_flight(pool) == 4
    assert 1 <= pool.most <= 4  # 40 chunks of one photo, never more than four of them submitted
    assert [o.image for o in batch.outcomes] == gcps.images and len(batch.succeeded) == 40


def test_lean_outcomes_keep_the_report_s_summary_and_progress_sees_the_whole_report():
    """keep_reports=False: each outcome holds a LeanReport equal to the report's LEAN_KEYS, while progress
    is handed the whole report (the GCPs' residuals, the footprint) as each photo finishes."""
    from resection.core.batch import LEAN_KEYS, LeanReport

    camera = Camera(4000, 3000, 2904.0)
    images = ["IMG_5349.JPG", "IMG_5350.JPG", "IMG_5352.JPG", "IMG_5358.JPG"]
    seen = {}
    batch = orient_batch(SAMPLE_GCPS, camera, images=images, keep_reports=False,
                         progress=lambda done, total, outcome: seen.setdefault(outcome.image, outcome.report))
    full = orient_batch(SAMPLE_GCPS, camera, images=images)
    assert [o.image for o in batch.outcomes] == images and not batch.outcomes[0].ok  # IMG_5349: 2 GCPs
    assert seen["IMG_5349.JPG"] is None
    for lean, whole in zip(batch.outcomes[1:], full.outcomes[1:]):
        assert isinstance(lean.report, LeanReport)
        assert lean.report == {key: whole.report[key] for key in LEAN_KEYS}
        assert seen[lean.image].keys() == whole.report.keys() and seen[lean.image]["gcps"] == whole.report["gcps"]
    assert batch.outcomes[3].report["blunders"] == full.outcomes[3].report["blunders"] == ["HV14"]
    assert batch.opk_rows() == full.opk_rows()


def test_a_lean_outcome_is_held_in_a_few_hundred_bytes():
    """The bound per photo: a lean outcome (its PhotoOutcome, LeanReport and packed numbers) under 400 bytes,
    whatever the size of the report it sums up (tens of kilobytes with the GCPs' rows)."""
    import tracemalloc

    from resection.core.batch import PhotoOutcome

    report = orient_batch(SAMPLE_GCPS, Camera(4000, 3000, 2904.0), images=["IMG_5358.JPG"]).outcomes[0].report
    names = [f"photo_{k:05d}.jpg" for k in range(2000)]
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        outcomes = [PhotoOutcome(name, report=report).lean() for name in names]
        held = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    assert len(outcomes) == 2000 and outcomes[-1].report["n_gcps"] == report["n_gcps"]
    assert held / len(outcomes) < 400


def test_photos_that_failed_before_the_batch_are_listed_in_their_place(tmp_path):
    import csv

    camera = Camera(4000, 3000, 2904.0)
    images = ["IMG_5350.JPG", "IMG_5351.JPG", "IMG_5352.JPG"]
    batch = orient_batch(SAMPLE_GCPS, camera, images=images, failures={"IMG_5351.JPG": "its photo file is missing"},
                         report_folder=tmp_path / "reports")
    assert [(o.image, o.ok, o.error) for o in batch.outcomes] == [
        ("IMG_5350.JPG", True, None), ("IMG_5351.JPG", False, "its photo file is missing"), ("IMG_5352.JPG", True, None)]
    with open(tmp_path / "reports" / "summary.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    assert [(row["image"], row["status"], row["reason"]) for row in rows] == [
        ("IMG_5350.JPG", "ok", ""), ("IMG_5351.JPG", "failed", "its photo file is missing"), ("IMG_5352.JPG", "ok", "")]


def test_a_cancelled_batch_can_write_its_summary_and_a_rerun_still_resumes(tmp_path):
    """finish_cancelled=True: the summary lists the photos not run; a rerun finishes them only, and ends with
    the outputs of a run never cancelled."""
    from resection.core.batch import JOURNAL

    camera = Camera(4000, 3000, 2904.0)
    folder, whole = tmp_path / "reports", tmp_path / "whole"
    done = []
    batch = orient_batch(SAMPLE_GCPS, camera, report_folder=folder, opk_table=tmp_path / "opk.csv",
                         finish_cancelled=True, progress=lambda count, *_: done.append(count),
                         cancel=lambda: len(done) >= 4)
    assert batch.cancelled and len(batch.outcomes) == 4
    summary = (folder / "summary.csv").read_text(encoding="utf-8").splitlines()
    assert [row.split(",")[1] for row in summary[1:]].count("not run (cancelled)") == 6
    assert (tmp_path / "opk.csv").exists()
    again, taken = [], []
    orient_batch(SAMPLE_GCPS, camera, report_folder=folder, opk_table=tmp_path / "opk.csv", finish_cancelled=True,
                 progress=lambda count, *_: again.append(count), resumed=taken.append)
    assert len(again) == 6
    # The 4 photos done before are handed to ``resumed``, each with its whole report as its file holds it.
    assert [outcome.image for outcome in taken] == [outcome.image for outcome in batch.outcomes]
    for before, resumed in zip(batch.outcomes, taken):
        assert resumed.image == before.image
        if before.ok:
            assert resumed.report == json.loads((folder / before.report_file).read_text(encoding="utf-8"))
            assert resumed.report["image"] == before.image
    orient_batch(SAMPLE_GCPS, camera, report_folder=whole, opk_table=tmp_path / "whole.csv")
    read = lambda f: {p.name: p.read_bytes() for p in sorted(f.iterdir()) if p.name != JOURNAL}  # noqa: E731
    assert read(folder) == read(whole)
    assert (tmp_path / "opk.csv").read_bytes() == (tmp_path / "whole.csv").read_bytes()
