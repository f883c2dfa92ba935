"""resection:orientbatch and core.batch.orient_batch on the ten odm_br photos (two have only 2 GCPs)."""

import csv
import json
import math
import shutil
from concurrent.futures import ThreadPoolExecutor

import pyproj
import pytest
from qgis.core import QgsProcessingFeedback, QgsWkbTypes
from qgis_helpers import ODM_BR, ODM_BR_PHOTOS, SAMPLE_CAMERA, SAMPLE_GCPS, read_layer

from resection.core.batch import orient_batch
from resection.core.io import read_camera, read_gcps
from resection.core.orient import orient

TOO_FEW = {"IMG_5349.JPG", "IMG_5354.JPG"}  # 2 GCPs each in gcp_list_floatxy_raw.txt
PHOTOS = read_gcps(SAMPLE_GCPS).images  # the order of first appearance in the list
ORIENTED = [p for p in PHOTOS if p not in TOO_FEW]


def batch_outputs(tmp_path):
    gpkg = tmp_path / "batch.gpkg"
    return {
        "OUTPUT_CAMERAS": f"ogr:dbname='{gpkg}' table=\"cameras\" (geom)",
        "OUTPUT_GCPS": f"ogr:dbname='{gpkg}' table=\"gcps\" (geom)",
        "OUTPUT_FOOTPRINTS": f"ogr:dbname='{gpkg}' table=\"footprints\" (geom)",
        "OUTPUT_FOLDER": str(tmp_path / "reports"),
        "OUTPUT_OPK": str(tmp_path / "opk.csv"),
    }, gpkg


class CancelAfter(QgsProcessingFeedback):
    """Says 'cancelled' once ``photos`` photos of ``total`` are done (progress is reported per photo)."""

    def __init__(self, photos, total):
        super().__init__()
        self.threshold = 100.0 * photos / total - 1e-6

    def isCanceled(self):  # noqa: N802 (QGIS's name)
        return self.progress() >= self.threshold


@pytest.fixture
def batch(run_algorithm, tmp_path):
    parameters, gpkg = batch_outputs(tmp_path)
    parameters.update({"GCPS": str(SAMPLE_GCPS), "CAMERA": str(SAMPLE_CAMERA)})
    return run_algorithm("resection:orientbatch", parameters), gpkg, tmp_path


def test_every_photo_with_enough_gcps_is_oriented_and_the_others_are_listed(batch):
    results, _, folder = batch
    assert (results["N_PHOTOS"], results["N_OK"], results["N_FAILED"]) == (10, 8, 2)
    reasons = dict(item.split(": ", 1) for item in results["FAILED"].split("\n"))
    assert set(reasons) == TOO_FEW
    assert all("2 GCP(s)" in reason and "at least 3" in reason for reason in reasons.values())
    with open(folder / "reports" / "summary.csv", newline="") as stream:
        summary = {row["image"]: row for row in csv.DictReader(stream)}
    assert set(summary) == set(PHOTOS) == set(ODM_BR_PHOTOS)
    assert {image for image, row in summary.items() if row["status"] == "failed"} == TOO_FEW
    assert summary["IMG_5349.JPG"]["reason"] == reasons["IMG_5349.JPG"]


def test_one_camera_layer_holds_all_photos_as_orientimage_finds_them(batch, run_algorithm, tmp_path):
    _, gpkg, _ = batch
    cameras, crs, wkb = read_layer(gpkg, "cameras")
    assert crs == "EPSG:32722" and QgsWkbTypes.hasZ(wkb)
    assert [c["image"] for c in cameras] == ORIENTED
    single = run_algorithm("resection:orientimage", {
        "GCPS": str(SAMPLE_GCPS), "IMAGE_ID": "IMG_5357.JPG", "CAMERA": str(SAMPLE_CAMERA),
        "OUTPUT_CAMERA": str(tmp_path / "single.gpkg")})
    camera = next(c for c in cameras if c["image"] == "IMG_5357.JPG")
    point = camera["geometry"].constGet()
    assert (point.x(), point.y(), point.z()) == pytest.approx((single["X"], single["Y"], single["Z"]), abs=1e-6)
    assert (camera["omega"], camera["phi"], camera["kappa"]) == pytest.approx(
        (single["OMEGA"], single["PHI"], single["KAPPA"]), abs=1e-9)


def test_known_blunders_are_found_in_their_photos(batch):
    _, gpkg, _ = batch
    gcps, _, _ = read_layer(gpkg, "gcps")
    blunders = {(g["image"], g["id"]) for g in gcps if not g["inlier"]}
    # the dataset's two known blunders: a second, wrong HV11 in IMG_5352, a wrong HV14 in IMG_5358
    assert ("IMG_5352.JPG", "HV11") in blunders and ("IMG_5358.JPG", "HV14") in blunders
    hv14 = next(g for g in gcps if (g["image"], g["id"]) == ("IMG_5358.JPG", "HV14"))
    assert hv14["length_px"] > 1000
    assert {g["image"] for g in gcps} == set(ORIENTED)


def test_report_folder_and_opk_table_match_the_camera_layer(batch):
    _, gpkg, folder = batch
    cameras, _, _ = read_layer(gpkg, "cameras")
    for camera in cameras:
        stem = camera["image"].rsplit(".", 1)[0]
        report = json.loads((folder / "reports" / f"{stem}.json").read_text())
        assert report["position"]["x"] == pytest.approx(camera["x"])
        assert (folder / "reports" / f"{stem}.html").read_text().startswith("<!DOCTYPE html>")
    with open(folder / "opk.csv", newline="") as stream:
        rows = list(csv.reader(stream))
    assert rows[0] == ["filename", "x", "y", "z", "omega", "phi", "kappa"]
    table = {row[0]: [float(v) for v in row[1:]] for row in rows[1:]}
    assert list(table) == ORIENTED
    for camera in cameras:
        expected = [camera[k] for k in ("x", "y", "z", "omega", "phi", "kappa")]
        assert table[camera["image"]] == pytest.approx(expected, abs=1e-4)
    assert pyproj.CRS.from_wkt((folder / "opk.prj").read_text()).to_epsg() == 32722
    # The table is one the orthophoto and sidecar algorithms read back (an Orthority CSV with its .prj).
    from resection.core.io.orientation_files import read_orientation

    back = read_orientation(folder / "opk.csv", image=ORIENTED[0], camera=SAMPLE_CAMERA)
    assert back.position == pytest.approx(table[ORIENTED[0]][:3], abs=1e-4)
    assert back.crs.to_epsg() == 32722
    footprints, _, _ = read_layer(gpkg, "footprints")
    assert [f["image"] for f in footprints] == ORIENTED


@pytest.mark.parametrize("finished", [3, 6])
def test_cancel_leaves_complete_outputs_for_the_finished_photos_only(run_algorithm, tmp_path, finished):
    parameters, gpkg = batch_outputs(tmp_path)
    parameters.update({"GCPS": str(SAMPLE_GCPS), "CAMERA": str(SAMPLE_CAMERA)})
    feedback = CancelAfter(finished, len(ODM_BR_PHOTOS))
    results = run_algorithm("resection:orientbatch", parameters, feedback)
    with open(tmp_path / "reports" / "summary.csv", newline="") as stream:
        summary = list(csv.DictReader(stream))
    done = [row["image"] for row in summary if row["status"] in ("ok", "failed")]
    assert done == PHOTOS[:finished]
    assert [row["image"] for row in summary if row["status"] == "not run (cancelled)"] == PHOTOS[finished:]
    oriented = [p for p in PHOTOS[:finished] if p not in TOO_FEW]
    cameras, _, _ = read_layer(gpkg, "cameras")
    assert [c["image"] for c in cameras] == oriented
    gcps, _, _ = read_layer(gpkg, "gcps")
    assert {g["image"] for g in gcps} == set(oriented)
    reports = sorted(p.stem for p in (tmp_path / "reports").glob("*.json"))
    assert reports == sorted(p.rsplit(".", 1)[0] for p in oriented)
    for name in reports:  # each report complete: it parses and has the orientation
        assert "opk_deg" in json.loads((tmp_path / "reports" / f"{name}.json").read_text())
    with open(tmp_path / "opk.csv", newline="") as stream:
        assert [row[0] for row in list(csv.reader(stream))[1:]] == oriented
    assert results["N_OK"] == len(oriented)


def test_a_rerun_into_the_folder_of_a_cancelled_run_draws_every_photo_in_its_layers(run_algorithm, tmp_path):
    """The rerun resumes the photos done before (their reports are not written again) and still draws them:
    its layers hold the features of a run never cancelled."""
    parameters, _ = batch_outputs(tmp_path)
    parameters.update({"GCPS": str(SAMPLE_GCPS), "CAMERA": str(SAMPLE_CAMERA)})
    run_algorithm("resection:orientbatch", parameters, CancelAfter(6, len(ODM_BR_PHOTOS)))
    done_before = {p.name: p.stat().st_mtime_ns for p in (tmp_path / "reports").glob("*.json")}
    assert len(done_before) == len([p for p in PHOTOS[:6] if p not in TOO_FEW])
    rerun_gpkg = tmp_path / "rerun.gpkg"
    parameters.update({name: f"ogr:dbname='{rerun_gpkg}' table=\"{table}\" (geom)" for name, table in (
        ("OUTPUT_CAMERAS", "cameras"), ("OUTPUT_GCPS", "gcps"), ("OUTPUT_FOOTPRINTS", "footprints"))})
    results = run_algorithm("resection:orientbatch", parameters)
    assert {name: (tmp_path / "reports" / name).stat().st_mtime_ns for name in done_before} == done_before
    whole_parameters, whole_gpkg = batch_outputs(tmp_path / "whole")
    (tmp_path / "whole").mkdir()
    whole_parameters.update({"GCPS": str(SAMPLE_GCPS), "CAMERA": str(SAMPLE_CAMERA)})
    whole = run_algorithm("resection:orientbatch", whole_parameters)
    assert (results["N_OK"], results["N_FAILED"]) == (whole["N_OK"], whole["N_FAILED"]) == (8, 2)
    for table in ("cameras", "gcps", "footprints"):
        rerun, _, _ = read_layer(rerun_gpkg, table)
        uninterrupted, _, _ = read_layer(whole_gpkg, table)
        assert [f["image"] for f in rerun] == [f["image"] for f in uninterrupted]
        assert [f["geometry"].asWkt(6) for f in rerun] == [f["geometry"].asWkt(6) for f in uninterrupted]
    assert [c["image"] for c in read_layer(rerun_gpkg, "cameras")[0]] == ORIENTED


def test_a_folder_of_photos_gives_each_photo_its_size(run_algorithm, tmp_path):
    """IMAGES_FOLDER: the photos present are matched to the GCP list; the absent ones are listed as failed."""
    folder = tmp_path / "photos"
    folder.mkdir()
    shutil.copy(ODM_BR / "IMG_5349_ODM_GCP.JPG", folder / "IMG_5352.JPG")  # a 4000 x 3000 frame of the camera
    parameters, gpkg = batch_outputs(tmp_path)
    parameters.update({"GCPS": str(SAMPLE_GCPS), "IMAGES_FOLDER": str(folder), "FOCAL_PX": 2904})
    results = run_algorithm("resection:orientbatch", parameters)
    assert results["N_OK"] == 1
    cameras, _, _ = read_layer(gpkg, "cameras")
    assert [c["image"] for c in cameras] == ["IMG_5352.JPG"]
    assert "IMG_5353.JPG: photo 'IMG_5353.JPG' is not in the folder of photos" in results["FAILED"]


@pytest.mark.parametrize("first", [2, 64])
def test_the_residual_exaggeration_is_fixed_by_the_first_photos_oriented(run_algorithm, tmp_path, monkeypatch, first):
    """The layers take each photo as it finishes, so the residual vectors' one exaggeration is decided without
    a second pass: the smallest automatic scale of the first BatchLayers.SCALE_PHOTOS photos oriented (all of
    them here when it is 64), and every photo's vectors drawn at it."""
    from resection.algorithms.orient_batch import BatchLayers
    from resection.core.products.residual_vectors import batch_scale

    monkeypatch.setattr(BatchLayers, "SCALE_PHOTOS", first)
    gpkg = tmp_path / "batch.gpkg"
    run_algorithm("resection:orientbatch", {
        "GCPS": str(SAMPLE_GCPS), "CAMERA": str(SAMPLE_CAMERA), "OUTPUT_FOLDER": str(tmp_path / "reports"),
        "OUTPUT_RESIDUALS": f"ogr:dbname='{gpkg}' table=\"residuals\" (geom)"})
    reports = [json.loads((tmp_path / "reports" / f"{p.rsplit('.', 1)[0]}.json").read_text()) for p in ORIENTED]
    assert batch_scale(reports[:2]) > batch_scale(reports)  # so the two cases differ
    lines, _, _ = read_layer(gpkg, "residuals")
    assert {line["image"] for line in lines} == set(ORIENTED)
    expected = batch_scale(reports[:first])
    assert all(line["scale"] == pytest.approx(expected, rel=1e-12) for line in lines)


# --- the core function with executors -------------------------------------------------------------------

def reference_positions():
    gcps = read_gcps(SAMPLE_GCPS)
    camera = read_camera(SAMPLE_CAMERA)
    return {image: orient(gcps, camera, image=image).position for image in ORIENTED}


def test_orient_batch_in_process_reports_progress_and_failures():
    seen = []
    batch = orient_batch(str(SAMPLE_GCPS), read_camera(SAMPLE_CAMERA),
                         progress=lambda done, total, outcome: seen.append((done, total, outcome.image)))
    assert seen == [(i + 1, 10, image) for i, image in enumerate(PHOTOS)]
    assert [o.image for o in batch.succeeded] == ORIENTED
    assert {o.image for o in batch.failed} == TOO_FEW
    assert all(o.error_type == "TooFewPointsError" for o in batch.failed)
    assert [row[0] for row in batch.opk_rows()] == ORIENTED


def test_orient_batch_on_a_thread_pool_matches_the_sequential_run():
    reference = reference_positions()
    with ThreadPoolExecutor(max_workers=2) as executor:
        batch = orient_batch(str(SAMPLE_GCPS), read_camera(SAMPLE_CAMERA), executor=executor)
    assert [o.image for o in batch.outcomes] == PHOTOS
    for outcome in batch.succeeded:
        position = outcome.report["position"]
        assert [position[k] for k in "xyz"] == pytest.approx(list(reference[outcome.image]), abs=1e-6)


def test_orient_batch_on_a_dask_local_cluster_matches_the_sequential_run():
    import distributed  # dask[distributed], from requirements/test-qgis.txt
    reference = reference_positions()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=50) as cluster, distributed.Client(cluster) as client:
        batch = orient_batch(str(SAMPLE_GCPS), read_camera(SAMPLE_CAMERA), executor=client)
        workers = client.run(lambda: __import__("os").getpid())
    assert len(set(workers.values())) == 2  # really other processes
    assert [o.image for o in batch.outcomes] == PHOTOS
    assert {o.image for o in batch.failed} == TOO_FEW
    for outcome in batch.succeeded:
        position = outcome.report["position"]
        assert [position[k] for k in "xyz"] == pytest.approx(list(reference[outcome.image]), abs=1e-6)
    assert all(math.isfinite(o.report["rmse_px"]) for o in batch.succeeded)


def test_orient_batch_cancel_on_an_executor_keeps_the_finished_photos_only():
    finished = []
    with ThreadPoolExecutor(max_workers=1) as executor:
        batch = orient_batch(str(SAMPLE_GCPS), read_camera(SAMPLE_CAMERA), executor=executor,
                             progress=lambda done, total, outcome: finished.append(outcome.image),
                             cancel=lambda: len(finished) >= 2)
    assert batch.cancelled
    assert [o.image for o in batch.outcomes] == finished == PHOTOS[:2]  # one worker: in order
    assert batch.not_run == PHOTOS[2:]
