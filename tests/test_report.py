"""The orientation report: its keys, its numbers against independent computations, its geodesy."""

import json
import re
from pathlib import Path

import numpy as np
import pyproj
import pytest
from geographiclib.geodesic import Geodesic

from resection.core import InputError, orient
from resection.core.report import REPORT_KEYS
from test_orient import synthetic_block

REPO_ROOT = Path(__file__).resolve().parent.parent
GCP_KEYS = {"id", "col", "row", "x", "y", "z", "residual_px", "inlier"}  # the keys users' tools read
GCP_STATISTICS_KEYS = {"sigma_px", "sigma_xy_m", "sigma_z_m", "redundancy", "standardised_residual", "test_value",
                       "critical_value", "decision", "residual_ground_m", "ground_correction_m"}


@pytest.fixture(scope="module")
def synthetic_result():
    gcps, camera, truth = synthetic_block(noise_px=0.1)
    return orient(gcps, camera, robust=True), truth


def test_report_has_the_named_keys_and_is_strict_json(synthetic_result):
    result, _ = synthetic_result
    report = json.loads(result.to_json())  # allow_nan=False: would raise on NaN
    assert set(REPORT_KEYS) <= set(report)
    assert set(report["position"]) == {"x", "y", "z"}
    assert set(report["geographic"]) == {"lon", "lat", "height"}
    assert set(report["opk_deg"]) == set(report["opk_enu_deg"]) == {"omega", "phi", "kappa"}
    assert set(report["std"]) == {"x", "y", "z", "omega", "phi", "kappa"}
    assert report["opk_frame"] == "grid"
    assert report["crs"]["authority"] == "EPSG:32722"
    assert pyproj.CRS.from_wkt(report["crs"]["wkt"]).equals(pyproj.CRS("EPSG:32722"))
    assert report["n_gcps"] == len(report["gcps"]) == len(result.gcps)
    assert report["n_inliers"] == sum(g["inlier"] for g in report["gcps"])
    for gcp in report["gcps"]:
        assert set(gcp) == GCP_KEYS | GCP_STATISTICS_KEYS and len(gcp["residual_px"]) == 2
    assert report["camera"]["focal_px"] == 1500.0
    assert "inner-product" in report["method"] and "topocentric" in report["method"]
    assert "ellipsoidal" in report["heights"]
    version = re.search(r"^version=(\S+)", (REPO_ROOT / "metadata.txt").read_text(), re.M).group(1)
    assert report["software"] == {"name": "Resection", "version": version}


def test_report_numbers_match_independent_computations(synthetic_result):
    result, truth = synthetic_result
    report = result.to_dict()
    position = [report["position"][k] for k in "xyz"]
    assert np.allclose(position, result.position)
    lon, lat, h = pyproj.Transformer.from_crs("EPSG:32722", "EPSG:4979", always_xy=True).transform(*position)
    geographic = report["geographic"]
    assert (geographic["lon"], geographic["lat"], geographic["height"]) == pytest.approx((lon, lat, h), abs=1e-9)
    # std in metres and degrees: the angles are the radians of the covariance, converted.
    assert report["std"]["kappa"] == pytest.approx(np.degrees(np.sqrt(result.covariance[5, 5])))
    # Residuals in the report are observed minus projected, per GCP.
    first = report["gcps"][0]
    assert first["residual_px"] == pytest.approx(result.residuals_px[0].tolist())


def test_ground_distance_is_the_geodesic_from_nadir_to_the_control_centroid(synthetic_result):
    result, _ = synthetic_result
    to_geographic = pyproj.Transformer.from_crs("EPSG:32722", "EPSG:4326", always_xy=True)
    camera_lon, camera_lat = to_geographic.transform(*result.position[:2])
    centroid = result.gcps.map_xyz.mean(axis=0)
    centroid_lon, centroid_lat = to_geographic.transform(*centroid[:2])
    expected = Geodesic.WGS84.Inverse(camera_lat, camera_lon, centroid_lat, centroid_lon)["s12"]
    assert result.ground_distance_m == pytest.approx(expected, abs=1e-3)


def test_footprint_ring_and_its_area_on_the_ellipsoid():
    """The near-nadir synthetic photo (omega 2, phi -1.5 deg) over a block 5 km below: the footprint is close to
    the nadir rectangle W D / f by H D / f (D the camera's height above the mean control height)."""
    gcps, camera, _ = synthetic_block(noise_px=0.0)
    result = orient(gcps, camera, robust=False)
    footprint = result.footprint
    assert footprint["surface"].startswith("the mean control height")
    ring = np.array(footprint["ring"])
    assert np.allclose(ring[0], ring[-1]) and len(ring) == 4 * 8 + 1
    # Area check by an independent route: the ring's lon/lat through pyproj, the polygon through GeographicLib.
    lon, lat = pyproj.Transformer.from_crs("EPSG:32722", "EPSG:4326", always_xy=True).transform(ring[:, 0], ring[:, 1])
    polygon = Geodesic.WGS84.Polygon()
    for a, b in zip(lat[:-1], lon[:-1]):
        polygon.AddPoint(a, b)
    _, _, area = polygon.Compute(False, True)
    assert footprint["area_m2"] == pytest.approx(abs(area), rel=1e-9)
    height_above = result.position[2] - result.mean_control_height
    rectangle = (camera.width * height_above / camera.focal_px) * (camera.height * height_above / camera.focal_px)
    assert footprint["area_m2"] == pytest.approx(rectangle, rel=0.02)


def test_footprint_on_a_dem(tmp_path):
    import rasterio
    from rasterio.transform import from_origin

    gcps, camera, _ = synthetic_block(noise_px=0.0)
    plain = orient(gcps, camera, robust=False)
    centre = plain.position
    level = plain.mean_control_height
    dem = tmp_path / "flat.tif"
    with rasterio.open(
        dem, "w", driver="GTiff", width=300, height=300, count=1, dtype="float32", crs="EPSG:32722",
        transform=from_origin(centre[0] - 15000.0, centre[1] + 15000.0, 100.0, 100.0), nodata=-9999.0,
    ) as dataset:
        # A gentle east-west slope (+-15 m): real ground, and not an exactly level grid.
        slope = np.linspace(-15.0, 15.0, 300)[None, :].repeat(300, axis=0)
        dataset.write((level + slope).astype("float32"), 1)
    on_dem = orient(gcps, camera, robust=False, dem=dem)
    assert on_dem.footprint["surface"] == f"the DEM {dem}"
    # A nearly level DEM at the mean control height: nearly the plane's outline (the slope, and the Earth's
    # curvature between the grid and the tangent plane, move the edges by metres over 10 km).
    assert on_dem.footprint["area_m2"] == pytest.approx(plain.footprint["area_m2"], rel=0.01)
    assert np.allclose(on_dem.position, plain.position)


def test_write_json_keeps_an_existing_file(tmp_path, synthetic_result):
    result, _ = synthetic_result
    path = tmp_path / "report.json"
    result.write_json(path)
    assert json.loads(path.read_text())["n_gcps"] == len(result.gcps)
    with pytest.raises(InputError, match="exists"):
        result.write_json(path)
    result.write_json(path, overwrite=True)


def test_report_text_has_one_gcp_and_one_covariance_row_per_line(synthetic_result):
    result, _ = synthetic_result
    text = result.to_json()
    lines = text.splitlines()
    report = json.loads(text)
    assert report == json.loads(json.dumps(result.to_dict()))  # the same values as the compact text
    gcp_lines = [line for line in lines if line.lstrip().startswith('{"id": ')]
    assert len(gcp_lines) == len(report["gcps"])
    assert [json.loads(line.strip().rstrip(",")) for line in gcp_lines] == report["gcps"]
    start = lines.index('  "covariance": [')
    assert [json.loads(line.strip().rstrip(",")) for line in lines[start + 1:start + 7]] == report["covariance"]
    assert lines[start + 7] == "  ],"
    assert '  "position": {' in lines and '    "x": ' + repr(report["position"]["x"]) + "," in lines


def test_report_text_of_numpy_values_and_nan():
    from resection.core.io.json_text import to_json

    data = {"a": np.float64(1.5), "b": np.arange(3), "c": {"d": [np.nan, np.int64(2), np.bool_(True)]},
            "e": [[float("inf"), 1.0]], "f": {}, "g": []}
    text = to_json(data)
    assert json.loads(text) == {"a": 1.5, "b": [0, 1, 2], "c": {"d": [None, 2, True]}, "e": [[None, 1.0]], "f": {},
                                "g": []}
    assert to_json(data, indent=None) == ('{"a": 1.5, "b": [0, 1, 2], "c": {"d": [null, 2, true]}, '
                                          '"e": [[null, 1.0]], "f": {}, "g": []}')
