"""The adjustment's statistics: blunders by their standardised residuals, the global test, weighted control,
check points, the attitude's precision about the camera's axes, and the solver defects they exposed."""

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from resection.core import (
    ConvergenceError,
    InputError,
    Orientation,
    opk_to_world_to_camera,
    orient,
    read_camera,
    read_gcps,
    resect,
)
from synthetic import CAMERA_4000, aerial_scene, project, scene_on_plane

SAMPLE = Path(__file__).resolve().parent.parent / "resources" / "sample"


def _small_blunder_scene(rng):
    """30 GCPs on 50 m relief under a camera 1000 m up, 0.5 px noise, three blunders of 4-8 px (8-16 sigma)."""
    position = np.array([rng.uniform(-50, 50), rng.uniform(-50, 50), 1000.0])
    _, object_xyz, exact = scene_on_plane(rng, CAMERA_4000, position, rng.normal(0, 3, 3), 30, relief=50.0)
    pixels = exact + rng.normal(0, 0.5, exact.shape)
    blunders = rng.choice(30, 3, replace=False)
    angle = rng.uniform(0, 2 * np.pi, 3)
    pixels[blunders] += rng.uniform(4, 8, 3)[:, None] * np.column_stack([np.cos(angle), np.sin(angle)])
    return object_xyz, pixels, blunders


def test_small_blunders_are_flagged_by_their_statistics_with_the_default_settings():
    """The image-size floor (25 px here) let all such blunders through; the studentised residuals find them."""
    rng = np.random.default_rng(2024)
    found = lost = total_good = 0
    for _ in range(60):
        object_xyz, pixels, blunders = _small_blunder_scene(rng)
        result = resect(object_xyz, pixels, CAMERA_4000, robust=True)
        flagged = set(np.flatnonzero(~result.inliers))
        found += len(flagged & set(blunders))
        lost += len(flagged - set(blunders))
        total_good += 30 - 3
    assert found >= 0.9 * 180, found
    assert lost <= 0.02 * total_good, lost


def test_each_gcp_carries_its_redundancy_standardised_residual_test_and_decision():
    rng = np.random.default_rng(3)
    object_xyz, pixels, blunders = _small_blunder_scene(rng)
    result = resect(object_xyz, pixels, CAMERA_4000, robust=True, pixel_sigma_px=0.5)
    assert result.redundancy.shape == (30,) and np.all(np.isnan(result.redundancy[~result.inliers]))
    inlier_redundancy = result.redundancy[result.inliers]
    assert np.all((inlier_redundancy > 0) & (inlier_redundancy < 1))
    # Redundancy numbers add up to the degrees of freedom (two per GCP).
    assert 2 * inlier_redundancy.sum() == pytest.approx(result.dof, rel=1e-6)
    assert result.dof == 2 * result.n_inliers - 6
    assert [result.decisions[i] for i in blunders] == ["blunder"] * 3
    assert np.all(result.test_values[blunders] > result.critical_values[blunders])
    # Noise as stated: the global test passes and the covariance rests on the a-priori sigma.
    assert result.global_test_passed and result.covariance_basis == "a priori"
    assert 0.4 < result.sigma0_px < 0.6


def test_odm_br_blunders_found_by_statistics_and_the_global_test_says_the_model_is_wrong():
    """Without a distortion model good GCPs miss by up to 13 px: the test estimates the noise from the data
    and flags only the two documented blunders; the global test says the residuals do not fit 1 px."""
    camera = read_camera(SAMPLE / "camera_canon_sx260hs.json")
    gcps = read_gcps(SAMPLE / "gcp_list_floatxy_raw.txt")
    flagged, failing = {}, 0
    for image in gcps.images:
        if len(gcps.for_image(image)) < 5:
            continue
        result = orient(gcps, camera, image=image)
        assert result.threshold_px is None  # no distance threshold decided
        if result.blunders:
            flagged[image] = result.blunders
        report = result.to_dict()
        if report["statistics"]["global_test"]["passed"] is False:
            failing += 1
            assert "the camera model or the control is wrong" in report["statistics"]["global_test"]["verdict"]
            assert any("do not fit the a-priori pixel sigma" in w for w in result.warnings)
            assert report["statistics"]["covariance_basis"] == "a posteriori"
        assert {g["decision"] for g in report["gcps"]} <= {"inlier", "blunder"}
    assert flagged == {"IMG_5352.JPG": ["HV11"], "IMG_5358.JPG": ["HV14"]}
    assert failing >= 6  # of the 8 photos with five GCPs or more


def _weighted_scene(rng, opk_deg, n=20):
    position = np.array([0.0, 0.0, 300.0])
    rotation, object_xyz, exact = scene_on_plane(rng, CAMERA_4000, position, opk_deg, n, relief=40.0)
    return position, rotation, object_xyz, exact


@pytest.mark.parametrize("opk_deg", [(2.0, 3.0, 40.0), (5.0, 89.5, 10.0)], ids=["nadir", "phi 89.5"])
def test_reported_precision_matches_the_scatter_with_weighted_control(opk_deg):
    """Monte Carlo, 250 trials: noisy pixels (0.5 px) and noisy control (5 cm horizontal, 8 cm vertical), both
    weighted: the reported standard deviations of the position and of the rotation about the camera axes
    (and omega/phi/kappa away from phi = 90) match the scatter within 15 %."""
    rng = np.random.default_rng(77)
    if opk_deg[1] > 80:
        # A camera 300 m east of a cliff looking west, horizontally: control on a vertical face.
        rotation = opk_to_world_to_camera(opk_deg)
        position = np.array([300.0, 0.0, 0.0])
        pixels = np.column_stack([rng.uniform(200, 3800, 20), rng.uniform(200, 2800, 20)])
        rays = CAMERA_4000.pixel_to_ray(pixels) @ rotation
        depth = (rng.uniform(-20, 20, 20) - position[0]) / rays[:, 0]
        object_xyz = position + depth[:, None] * rays
        exact = project(CAMERA_4000, position, rotation, object_xyz)
    else:
        position, rotation, object_xyz, exact = _weighted_scene(rng, opk_deg)
    sigma = np.array([0.05, 0.05, 0.08])
    errors, stds, rotation_errors, rotation_stds, opk_errors, opk_stds = [], [], [], [], [], []
    for _ in range(250):
        pixels = exact + rng.normal(0, 0.5, exact.shape)
        control = object_xyz + rng.normal(0, 1, object_xyz.shape) * sigma
        result = resect(control, pixels, CAMERA_4000, pixel_sigma_px=0.5, object_sigma=sigma)
        errors.append(result.position - position)
        stds.append(result.std[:3])
        rotation_errors.append(Rotation.from_matrix(result.rotation @ rotation.T).as_rotvec())
        rotation_stds.append(result.rotation_std_rad)
        opk_errors.append(np.radians((result.opk_deg - world_opk(rotation) + 180) % 360 - 180))
        opk_stds.append(result.std[3:])
    ratio = np.sqrt(np.mean(np.square(errors), axis=0)) / np.sqrt(np.mean(np.square(stds), axis=0))
    assert np.all(np.abs(ratio - 1) < 0.15), ratio
    ratio = np.sqrt(np.mean(np.square(rotation_errors), axis=0)) / np.sqrt(np.mean(np.square(rotation_stds), axis=0))
    assert np.all(np.abs(ratio - 1) < 0.15), ratio
    if opk_deg[1] < 80:
        ratio = np.sqrt(np.mean(np.square(opk_errors), axis=0)) / np.sqrt(np.mean(np.square(opk_stds), axis=0))
        assert np.all(np.abs(ratio - 1) < 0.15), ratio
    else:
        assert any("gimbal lock" in w for w in result.warnings)


def world_opk(rotation):
    from resection.core import world_to_camera_to_opk

    return world_to_camera_to_opk(rotation)


def test_weighted_control_widens_the_precision_and_moves_the_ground_points():
    rng = np.random.default_rng(5)
    position, rotation, object_xyz, exact = _weighted_scene(rng, (1.0, 2.0, 3.0))
    pixels = exact + rng.normal(0, 0.5, exact.shape)
    exact_control = resect(object_xyz, pixels, CAMERA_4000, pixel_sigma_px=0.5)
    control = object_xyz + rng.normal(0, 1.0, object_xyz.shape)
    digitised = resect(control, pixels, CAMERA_4000, pixel_sigma_px=0.5, object_sigma=(1.0, 1.0, 1.0))
    assert digitised.global_test_passed
    # Control digitised from a 1 m orthophoto fixes the camera far less well than survey-grade control.
    assert np.all(digitised.std[:3] > 2 * exact_control.std[:3])
    assert np.all(exact_control.ground_corrections == 0)
    assert np.any(np.abs(digitised.ground_corrections) > 1e-3)
    with pytest.raises(InputError, match="object_sigma"):
        resect(object_xyz, pixels, CAMERA_4000, object_sigma=(1.0, -1.0, 1.0))


def test_check_points_on_odm_br_are_left_out_and_reported_with_asprs_rmses():
    camera = read_camera(SAMPLE / "camera_canon_sx260hs.json")
    gcps = read_gcps(SAMPLE / "gcp_list_floatxy_raw.txt")
    checks = ["HV05", "HV10", "HV15", "HV19"]
    result = orient(gcps, camera, image="IMG_5357.JPG", check_points=checks)
    assert result.n_gcps == 10 and not set(checks) & set(result.gcps.ids)
    report = result.to_dict()["check_points"]
    assert report["n"] == 4 and [p["id"] for p in report["points"]] == checks
    dx = np.array([p["dx"] for p in report["points"]])
    dy = np.array([p["dy"] for p in report["points"]])
    assert report["rmse_x"] == pytest.approx(np.sqrt(np.mean(dx**2)))
    assert report["rmse_y"] == pytest.approx(np.sqrt(np.mean(dy**2)))
    assert report["rmse_h"] == pytest.approx(np.hypot(report["rmse_x"], report["rmse_y"]))
    # Targets 70 m below a 2904 px camera, residuals of a few pixels: centimetres to decimetres on the ground.
    assert 0.01 < report["rmse_h"] < 0.3 and report["rmse_z"] is not None
    with pytest.raises(InputError, match="'HV99'"):
        orient(gcps, camera, image="IMG_5357.JPG", check_points=["HV99"])


def test_a_hint_breaks_ties_and_never_beats_a_better_fit():
    """Hints 50-5000 m off on 4-GCP planar scenes made the hinted candidate win at up to 36 000 times the cost."""
    rng = np.random.default_rng(5)
    for trial in range(45):
        n, planar = int(rng.integers(4, 8)), bool(rng.integers(0, 2))
        camera, position, rotation, object_xyz, pixels, _ = aerial_scene(rng, n=n, planar=planar)
        direction = rng.normal(size=3)
        hint = position + direction / np.linalg.norm(direction) * rng.uniform(50, 5000)
        try:
            free = resect(object_xyz, pixels, camera)
        except ConvergenceError:
            continue
        hinted = resect(object_xyz, pixels, camera, initial_position=hint)
        assert np.sum(hinted.residuals_px**2) <= np.sum(free.residuals_px**2) * (1 + 1e-6) + 1e-9, trial


def test_an_orientation_refuses_a_reflection():
    with pytest.raises(InputError, match="reflection"):
        Orientation(np.zeros(3), np.diag([1.0, 1.0, -1.0]), "EPSG:32633")


def test_three_points_honour_attitude_and_max_iterations():
    rng = np.random.default_rng(13)
    position = np.array([0.0, 0.0, 100.0])
    rotation, object_xyz, pixels = scene_on_plane(rng, CAMERA_4000, position, (10.0, 5.0, 0.0), 3)
    with pytest.raises(InputError, match="attitude"):
        resect(object_xyz, pixels, CAMERA_4000, attitude="guess")
    result = resect(object_xyz, pixels, CAMERA_4000, attitude="collinearity", initial_opk_deg=(10.0, 5.0, 0.0))
    assert min(np.linalg.norm(s.position - position) for s in result.solutions) < 1e-6
    # One iteration from initial angles far off converges to nothing: refused, not returned.
    with pytest.raises(ConvergenceError, match="did not converge"):
        resect(object_xyz, pixels, CAMERA_4000, attitude="collinearity", initial_opk_deg=(120.0, -60.0, 170.0),
               max_iterations=1)


def test_the_inner_product_stage_says_when_it_merely_stopped():
    from resection.core.solver.inner_product import solve_position

    rng = np.random.default_rng(4)
    position = np.array([0.0, 0.0, 500.0])
    rotation, object_xyz, pixels = scene_on_plane(rng, CAMERA_4000, position, (1.0, 2.0, 3.0), 12, relief=30.0)
    rays = CAMERA_4000.pixel_to_ray(pixels + rng.normal(0, 3.0, pixels.shape))
    stopped = solve_position(object_xyz, rays, position + 200.0, max_iterations=2)
    assert not stopped.converged and "iteration limit" in stopped.stop
    exact = solve_position(object_xyz, CAMERA_4000.pixel_to_ray(pixels), position + 200.0)
    assert exact.converged


def test_csv_columns_give_each_gcp_its_precision_and_check_role(tmp_path):
    camera = read_camera(SAMPLE / "camera_canon_sx260hs.json")
    rows = [line.split() for line in (SAMPLE / "gcp_list_floatxy_raw.txt").read_text().splitlines()[1:]]
    rows = [r for r in rows if r[5] == "IMG_5357.JPG"]
    lines = ["id,x,y,z,col,row,sigma_xy,sigma_z,sigma_px,check"]
    for r in rows:
        check = "check" if r[6] in ("HV05", "HV10") else ""
        lines.append(f"{r[6]},{r[0]},{r[1]},{r[2]},{r[3]},{r[4]},0.02,0.03,,{check}")
    path = tmp_path / "gcps.csv"
    path.write_text("\n".join(lines) + "\n")
    gcps = read_gcps(path, crs="EPSG:32722")
    assert [p.check for p in gcps.points].count(True) == 2
    assert gcps.points[0].sigma_xy == 0.02 and gcps.points[0].sigma_z == 0.03 and np.isnan(gcps.points[0].sigma_px)
    result = orient(gcps, camera, pixel_sigma_px=2.0)
    report = result.to_dict()
    assert report["check_points"]["n"] == 2 and report["statistics"]["weighted_control"]
    assert {g["sigma_xy_m"] for g in report["gcps"]} == {0.02} and {g["sigma_px"] for g in report["gcps"]} == {2.0}
    bad = tmp_path / "bad.csv"
    bad.write_text(lines[0] + "\n" + lines[1].rsplit(",", 1)[0] + ",maybe\n")
    with pytest.raises(InputError, match="line 2.*'maybe'"):
        read_gcps(bad, crs="EPSG:32722")
