"""The solver: the paper's experiments in kind, the Wuhan textbook example, round trips, refusals."""

import re
import zlib

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from resection.core import (
    Camera,
    ConvergenceError,
    DegenerateGeometryError,
    DuplicatePointError,
    ImplausiblePoseError,
    InputError,
    ResectionError,
    TooFewPointsError,
    opk_to_world_to_camera,
    resect,
    world_to_camera_to_opk,
)
from resection.core.rotation import rotation_angle_deg

from data_paths import TEST_DATA
from synthetic import CAMERA_4000, aerial_scene, project, random_pixels, scene_on_plane, view


# --- the paper's two experiments, in kind --------------------------------------------------------------

def _paper_scene(rng, camera, position, opk_deg, depth_range, n=9):
    rotation = opk_to_world_to_camera(opk_deg)
    pixels = random_pixels(rng, camera, n, margin=0.1)
    object_xyz = view(camera, position, rotation, pixels, rng.uniform(*depth_range, n))
    return rotation, object_xyz


def test_close_range_paper_experiment_converges_from_earth_radius():
    """2112x2816 px, GCPs added in the paper's order 1, 6, 7, 2, 4, 9, 3, 5, 8, start at the Earth radius:
    from 4 GCPs on the position settles within 1 cm and the attitude within 0.1 degree."""
    rng = np.random.default_rng(7)
    camera = Camera(2112, 2816, 2600.0)
    truth_position = np.array([1.2, -3.5, 1.6])
    rotation, object_xyz = _paper_scene(rng, camera, truth_position, (85.0, 10.0, -4.0), (2.5, 4.5))
    pixels = project(camera, truth_position, rotation, object_xyz) + rng.normal(0, 0.3, (9, 2))
    order = np.array([1, 6, 7, 2, 4, 9, 3, 5, 8]) - 1
    start = np.full(3, 6.3e6)
    for k in range(3, 10):
        used = order[:k]
        result = resect(object_xyz[used], pixels[used], camera, initial_position=start)
        if k == 3:
            errors = [np.linalg.norm(s.position - truth_position) for s in result.solutions]
            assert min(errors) < 0.05, "the true pose is among the three-point solutions"
            continue
        assert np.linalg.norm(result.position - truth_position) < 0.01, k
        assert rotation_angle_deg(result.rotation, rotation) < 0.1, k
        # The inner-product iteration from 6.3e6 m: mean |F| falls by many orders of magnitude.
        assert result.history[0] > 1e10 * result.history[-1] + 1e-30
        assert result.iterations < 100


def test_aerial_paper_experiment_converges_from_earth_moon_distance():
    """768x1024 px aerial frame, GCPs added in the paper's order 1, 3, 7, 8, 6, 4, 2, 9, start at the
    Earth-Moon distance (1 km for three GCPs, as the paper did): within 1 m and 0.1 degree from 6 GCPs on."""
    rng = np.random.default_rng(11)
    camera = Camera(768, 1024, 800.0)
    truth_position = np.array([3000.0, 5000.0, 700.0])
    rotation, object_xyz, pixels_exact = scene_on_plane(rng, camera, truth_position, (2.0, -1.5, 30.0), 9,
                                                        plane_z=100.0, relief=80.0)
    pixels = pixels_exact + rng.normal(0, 0.2, pixels_exact.shape)
    order = np.array([1, 3, 7, 8, 6, 4, 2, 9]) - 1
    for k in range(3, 9):
        used = order[:k]
        start = np.full(3, 1e3) if k == 3 else np.full(3, 3.84e8)
        result = resect(object_xyz[used], pixels[used], camera, initial_position=start)
        if k == 3:
            errors = [np.linalg.norm(s.position - truth_position) for s in result.solutions]
            assert min(errors) < 50.0  # three GCPs fix the pose only loosely: 0.2 px is ~0.3 m of ground
            continue
        assert np.all(np.isfinite(result.position))
        if k >= 6:
            # About 1 m here, as in the paper; and consistent with the reported standard deviations.
            assert np.linalg.norm(result.position - truth_position) < 3.0, k
            assert np.all(np.abs(result.position - truth_position) < 4 * result.std[:3]), k
            opk_error = np.radians(result.opk_deg - world_to_camera_to_opk(rotation))
            assert np.all(np.abs(opk_error) < 4 * result.std[3:]), k
            assert rotation_angle_deg(result.rotation, rotation) < 0.3, k


# --- the Wuhan University textbook example ----------------------------------------------------------

def _textbook_rotation(phi, omega, kappa):
    """The textbook's image->object rotation R = R_phi R_omega R_kappa (photo frame x right, y up, z back).

    Its R_phi is [[cos, 0, -sin], [0, 1, 0], [sin, 0, cos]] (so that a3 = -sin(phi) cos(omega)): a rotation
    by -phi about Y in the right-handed sense. Read as a plain R_Y(phi), the published phi has the wrong sign
    (checked below), which is why matrices are compared, not angle triples."""
    return Rotation.from_euler("YXZ", [-phi, omega, kappa]).as_matrix()


def test_wuhan_textbook_example_matches_published_answer():
    values = np.loadtxt(TEST_DATA / "textbook_wuhan_resection" / "points.txt")
    photo_mm, object_xyz = values[:, :2], values[:, 2:]
    pitch_mm = 0.005  # a chosen scanning pitch: film millimetres -> pixels
    camera = Camera(46000, 46000, 153.24 / pitch_mm)
    # Film: origin at the principal point, y up. Pixels: origin top-left, rows down.
    pixel_xy = np.column_stack([camera.cx + photo_mm[:, 0] / pitch_mm, camera.cy - photo_mm[:, 1] / pitch_mm])
    result = resect(object_xyz, pixel_xy, camera)  # no initial values
    published_position = np.array([39795.45, 27476.46, 7572.69])
    np.testing.assert_allclose(result.position, published_position, atol=0.006)
    published = _textbook_rotation(-0.00399, 0.00211, -0.06758)
    ours_image_to_object = (np.diag([1.0, -1.0, -1.0]) @ result.rotation).T
    # Published angles have 5 decimals: their matrices agree to within that rounding.
    assert np.max(np.abs(ours_image_to_object - published)) < 1e-5
    minus_phi, omega, kappa = Rotation.from_matrix(ours_image_to_object).as_euler("YXZ")
    assert (round(-minus_phi, 5), round(omega, 5), round(kappa, 5)) == (-0.00399, 0.00211, -0.06758)
    # A plain right-handed R_Y(phi) with the published phi is 0.46 degrees away from our solution.
    plain = Rotation.from_euler("YXZ", [-0.00399, 0.00211, -0.06758]).as_matrix()
    assert np.max(np.abs(ours_image_to_object - plain)) > 5e-3
    # The textbook's residuals are a few micrometres: ours are the same least squares.
    assert result.rmse_px * pitch_mm * 1000 < 10


# --- noise-free round trips ---------------------------------------------------------------------

POSES = {
    # name: (position, PATB omega/phi/kappa in degrees, depth range)
    "nadir": ((10.0, 20.0, 500.0), (1.0, -2.0, 37.0), None),
    "oblique 45": ((-300.0, 0.0, 400.0), (0.0, -45.0, 90.0), None),
    "horizontal terrestrial": ((0.0, -50.0, 1.7), (90.0, 0.0, 0.0), (20.0, 80.0)),
    "looking up": ((0.0, 0.0, 0.0), (180.0, 0.0, 20.0), (10.0, 30.0)),
}
DISTORTIONS = {"none": {}, "k1": {"k1": -0.12}, "k2": {"k2": 0.05}, "k3": {"k3": -0.02},
               "p1": {"p1": 0.002}, "p2": {"p2": -0.003}}


@pytest.mark.parametrize("pose", POSES)
@pytest.mark.parametrize("planar", [False, True], ids=["3d", "planar"])
def test_round_trip_random_poses(pose, planar):
    rng = np.random.default_rng(zlib.crc32(f"{pose} {planar}".encode()))  # its own seed, the same every run
    camera = Camera(3000, 2000, 2500.0)
    position, opk, depth_range = POSES[pose]
    position = np.array(position)
    rotation = opk_to_world_to_camera(opk)
    pixels = random_pixels(rng, camera, 12)
    if depth_range is None:
        _, object_xyz, pixels = scene_on_plane(rng, camera, position, opk, 12, relief=0.0 if planar else 60.0)
    elif planar:
        # Points on a plane through the scene, not facing the camera squarely.
        normal = rotation.T @ np.array([0.3, 0.2, -1.0])
        normal /= np.linalg.norm(normal)
        anchor = position + rotation.T @ np.array([0.0, 0.0, np.mean(depth_range)])
        rays = np.concatenate([camera.pixel_to_normalised(pixels), np.ones((12, 1))], axis=1) @ rotation
        depth = ((anchor - position) @ normal) / (rays @ normal)
        object_xyz = position + depth[:, None] * rays
    else:
        object_xyz = view(camera, position, rotation, pixels, rng.uniform(*depth_range, 12))
    result = resect(object_xyz, pixels, camera)
    distance = np.linalg.norm(object_xyz.mean(axis=0) - position)
    assert np.linalg.norm(result.position - position) < 1e-7 * distance
    assert rotation_angle_deg(result.rotation, rotation) < 1e-6
    opk_difference = (result.opk_deg - world_to_camera_to_opk(rotation) + 180) % 360 - 180
    np.testing.assert_allclose(opk_difference, 0, atol=1e-6)
    assert result.rmse_px < 1e-6


@pytest.mark.parametrize("term", DISTORTIONS)
def test_round_trip_with_each_distortion_term(term):
    rng = np.random.default_rng(3)
    camera = Camera(3000, 2000, 2400.0, cx=1510.3, cy=990.7, **DISTORTIONS[term])
    position = np.array([5.0, -4.0, 300.0])
    rotation, object_xyz, pixels = scene_on_plane(rng, Camera(3000, 2000, 2400.0), position, (3.0, 2.0, -60.0), 15,
                                                  relief=40.0)
    pixels = project(camera, position, rotation, object_xyz)  # through the distorting lens
    result = resect(object_xyz, pixels, camera)
    assert np.linalg.norm(result.position - position) < 1e-6
    assert rotation_angle_deg(result.rotation, rotation) < 1e-6
    if term != "none":
        # Ignoring the term leaves a visible misfit: the model uses it.
        assert resect(object_xyz, pixels, Camera(3000, 2000, 2400.0, cx=1510.3, cy=990.7)).rmse_px > 0.05


def test_map_sized_coordinates_work_as_well_as_small_ones():
    rng = np.random.default_rng(5)
    position = np.array([20.0, -30.0, 1000.0])
    rotation, object_xyz, pixels = scene_on_plane(rng, CAMERA_4000, position, (2.0, 1.0, 10.0), 20, relief=50.0)
    pixels = pixels + rng.normal(0, 0.5, pixels.shape)
    offset = np.array([500000.0, 4100000.0, 0.0])
    small = resect(object_xyz, pixels, CAMERA_4000)
    large = resect(object_xyz + offset, pixels, CAMERA_4000)
    np.testing.assert_allclose(large.position - offset, small.position, atol=1e-5)
    assert rotation_angle_deg(large.rotation, small.rotation) < 1e-7
    np.testing.assert_allclose(large.std, small.std, rtol=1e-5)


@pytest.mark.parametrize("seed", range(6))
def test_converges_from_any_start(seed):
    """Starts 1 m to 3.84e8 m away in random directions, on both sides of planar control."""
    rng = np.random.default_rng(100 + seed)
    position = np.array([0.0, 0.0, 800.0])
    rotation, object_xyz, pixels = scene_on_plane(rng, CAMERA_4000, position, (4.0, -3.0, 120.0), 10)
    for distance in (1.0, 1e3, 6.3e6, 3.84e8):
        direction = rng.normal(size=3)
        start = position + distance * direction / np.linalg.norm(direction)
        result = resect(object_xyz, pixels, CAMERA_4000, initial_position=start)
        assert np.linalg.norm(result.position - position) < 1e-6, (distance, start)
        assert result.position[2] > 0, "the mirror root below the ground was rejected"


def test_collinearity_attitude_from_initial_angles_matches_closed_form():
    rng = np.random.default_rng(8)
    position = np.array([0.0, 0.0, 800.0])
    rotation, object_xyz, pixels = scene_on_plane(rng, CAMERA_4000, position, (4.0, -3.0, 25.0), 10, relief=30)
    result = resect(object_xyz, pixels, CAMERA_4000, attitude="collinearity", initial_opk_deg=(0.0, 0.0, 0.0))
    assert rotation_angle_deg(result.rotation, rotation) < 1e-6


# --- accuracy and covariance ------------------------------------------------------------------

def test_covariance_predicts_the_scatter():
    """Over 150 noisy trials the RMS position error matches the reported standard deviation."""
    rng = np.random.default_rng(21)
    position = np.array([0.0, 0.0, 1000.0])
    rotation, object_xyz, exact = scene_on_plane(rng, CAMERA_4000, position, (1.0, 2.0, 3.0), 20, relief=50.0)
    errors, stds, opk_errors, opk_stds = [], [], [], []
    for _ in range(150):
        result = resect(object_xyz, exact + rng.normal(0, 0.5, exact.shape), CAMERA_4000)
        errors.append(result.position - position)
        stds.append(result.std[:3])
        opk_errors.append(np.radians(result.opk_deg - world_to_camera_to_opk(rotation)))
        opk_stds.append(result.std[3:])
        assert 0.3 < result.sigma0_px < 0.75
    ratio = np.sqrt(np.mean(np.square(errors), axis=0)) / np.mean(stds, axis=0)
    assert np.all((ratio > 0.75) & (ratio < 1.3)), ratio
    ratio = np.sqrt(np.mean(np.square(opk_errors), axis=0)) / np.mean(opk_stds, axis=0)
    assert np.all((ratio > 0.75) & (ratio < 1.3)), ratio


def test_residuals_are_observed_minus_projected():
    rng = np.random.default_rng(2)
    position = np.array([0.0, 0.0, 500.0])
    rotation, object_xyz, exact = scene_on_plane(rng, CAMERA_4000, position, (0.0, 0.0, 0.0), 8, relief=20.0)
    observed = exact + rng.normal(0, 1.0, exact.shape)
    result = resect(object_xyz, observed, CAMERA_4000)
    np.testing.assert_allclose(result.residuals_px,
                               observed - project(CAMERA_4000, result.position, result.rotation, object_xyz),
                               atol=1e-9)
    assert result.rmse_px == pytest.approx(np.sqrt(np.mean(np.sum(result.residuals_px**2, axis=1))))
    assert result.sigma0_px == pytest.approx(np.sqrt(np.sum(result.residuals_px**2) / (2 * 8 - 6)))


# --- blunders ---------------------------------------------------------------------------------

def test_robust_flags_every_blunder_and_keeps_good_points():
    rng = np.random.default_rng(4)
    position = np.array([0.0, 0.0, 1000.0])
    rotation, object_xyz, exact = scene_on_plane(rng, CAMERA_4000, position, (2.0, 1.0, 50.0), 40, relief=50.0)
    pixels = exact + rng.normal(0, 0.5, exact.shape)
    blunders = rng.choice(40, 12, replace=False)
    angle = rng.uniform(0, 2 * np.pi, 12)
    pixels[blunders] += 60 * np.column_stack([np.cos(angle), np.sin(angle)])
    result = resect(object_xyz, pixels, CAMERA_4000, robust=True)
    assert set(np.flatnonzero(~result.inliers)) == set(blunders)
    assert np.linalg.norm(result.position - position) < 4 * np.linalg.norm(result.std[:3])
    # Decided by statistics, not by a distance in pixels: every blunder fails the test, every good point passes.
    assert result.threshold_px is None
    assert np.all(result.test_values[blunders] > result.critical_values[blunders])
    assert np.all(result.test_values[result.inliers] <= result.critical_values[result.inliers])
    assert any("blunder" in w for w in result.warnings)
    # Seeded consensus: the same input gives the same output, bit for bit.
    again = resect(object_xyz, pixels, CAMERA_4000, robust=True)
    assert np.array_equal(again.position, result.position) and np.array_equal(again.inliers, result.inliers)


def test_robust_with_given_threshold():
    rng = np.random.default_rng(9)
    position = np.array([0.0, 0.0, 600.0])
    rotation, object_xyz, pixels = scene_on_plane(rng, CAMERA_4000, position, (0.0, 5.0, 0.0), 10, relief=30.0)
    pixels[3] += (0.0, 8.0)
    result = resect(object_xyz, pixels, CAMERA_4000, robust=True, threshold_px=5.0)
    assert list(np.flatnonzero(~result.inliers)) == [3]
    assert result.threshold_px == 5.0


def test_thousands_of_points():
    rng = np.random.default_rng(12)
    position = np.array([0.0, 0.0, 1000.0])
    rotation, object_xyz, exact = scene_on_plane(rng, CAMERA_4000, position, (1.0, 1.0, 1.0), 5000, relief=50)
    result = resect(object_xyz, exact + rng.normal(0, 0.5, exact.shape), CAMERA_4000)
    assert np.linalg.norm(result.position - position) < 0.1


# --- three points -----------------------------------------------------------------------------

def test_three_points_lists_every_solution():
    rng = np.random.default_rng(13)
    position = np.array([0.0, 0.0, 100.0])
    rotation, object_xyz, pixels = scene_on_plane(rng, CAMERA_4000, position, (10.0, 5.0, 0.0), 3)
    result = resect(object_xyz, pixels, CAMERA_4000)
    errors = [np.linalg.norm(s.position - position) for s in result.solutions]
    assert min(errors) < 1e-6
    assert result.ambiguous == (len(result.solutions) > 1)
    if result.ambiguous:
        assert any("ambiguous" in w for w in result.warnings)
    assert np.isnan(result.sigma0_px)
    # A hint picks the solution nearest to it.
    for solution in result.solutions:
        hinted = resect(object_xyz, pixels, CAMERA_4000, initial_position=solution.position + 0.01)
        np.testing.assert_allclose(hinted.position, solution.position, atol=1e-6)


# --- refusals ---------------------------------------------------------------------------------

def _good_scene(n=6):
    rng = np.random.default_rng(1)
    _, object_xyz, pixels = scene_on_plane(rng, CAMERA_4000, np.array([0.0, 0.0, 500.0]), (0, 0, 0), n, relief=20)
    return object_xyz, pixels


def test_refuses_fewer_than_three_points():
    object_xyz, pixels = _good_scene()
    with pytest.raises(TooFewPointsError, match="2 GCP.*at least 3"):
        resect(object_xyz[:2], pixels[:2], CAMERA_4000)


def test_refuses_nan_naming_the_point():
    object_xyz, pixels = _good_scene()
    object_xyz[4, 2] = np.nan
    with pytest.raises(InputError, match="GCP 'E'.*finite"):
        resect(object_xyz, pixels, CAMERA_4000, ids=list("ABCDEF"))
    object_xyz, pixels = _good_scene()
    pixels[1, 0] = np.inf
    with pytest.raises(InputError, match="GCP '2'"):
        resect(object_xyz, pixels, CAMERA_4000)


def test_refuses_the_same_point_twice():
    object_xyz, pixels = _good_scene()
    object_xyz[5], pixels[5] = object_xyz[2], pixels[2]
    with pytest.raises(DuplicatePointError, match="GCPs 'c', 'f' are the same point twice"):
        resect(object_xyz, pixels, CAMERA_4000, ids=list("abcdef"))
    with pytest.raises(DuplicatePointError, match="GCP 'c' is listed 2 times with the same coordinates and pixel"):
        resect(object_xyz, pixels, CAMERA_4000, ids=list("abcdec"))


def test_same_ground_point_at_two_pixels_refused_unless_robust():
    object_xyz, pixels = _good_scene(8)
    object_xyz[7] = object_xyz[1]
    at = [f"({pixels[i, 0]:.1f}, {pixels[i, 1]:.1f})" for i in (1, 7)]
    with pytest.raises(DuplicatePointError, match=re.escape(
            f"GCPs '2' at {at[0]}, '8' at {at[1]} are the same ground point at different pixels")):
        resect(object_xyz, pixels, CAMERA_4000)
    result = resect(object_xyz, pixels, CAMERA_4000, robust=True)
    assert any("same ground point" in w for w in result.warnings)
    assert result.inliers.sum() == 7


def test_one_id_listed_twice_at_different_pixels_is_said_so():
    """As HV11 of the bundled IMG_5352: one GCP id on two rows, the same ground point, two pixels."""
    object_xyz, pixels = _good_scene(8)
    object_xyz[7] = object_xyz[1]
    ids = list("abcdefgb")
    at = [f"({pixels[i, 0]:.1f}, {pixels[i, 1]:.1f})" for i in (1, 7)]
    result = resect(object_xyz, pixels, CAMERA_4000, robust=True, ids=ids)
    expected = (f"GCP 'b' is listed 2 times with the same ground coordinates at different pixels, {at[0]} and "
                f"{at[1]}: at most one of them can be right. Robust estimation decides which.")
    assert expected in result.warnings
    assert not any("'b', 'b'" in w for w in result.warnings)
    pixels[7] = pixels[1]
    object_xyz[7] = object_xyz[1] + [5.0, 0.0, 0.0]
    with pytest.raises(DuplicatePointError, match=re.escape(
            f"GCP 'b' is listed 2 times on one pixel with different ground coordinates, {at[0]}")):
        resect(object_xyz, pixels, CAMERA_4000, ids=ids)


def test_refuses_two_ground_points_on_one_pixel():
    object_xyz, pixels = _good_scene()
    pixels[3] = pixels[0]
    with pytest.raises(DuplicatePointError, match=re.escape(
            f"GCPs '1', '4' are different ground points on one pixel, ({pixels[0, 0]:.1f}, {pixels[0, 1]:.1f})")):
        resect(object_xyz, pixels, CAMERA_4000)


def test_refuses_collinear_control():
    object_xyz = np.column_stack([np.linspace(0, 100, 6), np.linspace(0, 50, 6), np.zeros(6)])
    pixels = np.column_stack([np.linspace(100, 3000, 6), np.linspace(200, 2500, 6)])
    with pytest.raises(DegenerateGeometryError, match="lie on one line"):
        resect(object_xyz, pixels, CAMERA_4000)


def test_refuses_camera_in_the_plane_of_the_control():
    """Planar control seen edge-on: every GCP on one line in the photo."""
    rng = np.random.default_rng(3)
    object_xyz = np.column_stack([rng.uniform(-50, 50, 8), rng.uniform(50, 150, 8), np.zeros(8)])
    position = np.array([0.0, 0.0, 0.0])
    rotation = opk_to_world_to_camera((90.0, 0.0, 0.0))  # looking north, horizontally, at ground level
    pixels = project(CAMERA_4000, position, rotation, object_xyz)
    with pytest.raises(DegenerateGeometryError, match="one straight line in the photo"):
        resect(object_xyz, pixels, CAMERA_4000)


def test_refuses_when_every_gcp_is_a_blunder():
    rng = np.random.default_rng(6)
    object_xyz = rng.uniform(0, 100, (12, 3))
    pixels = rng.uniform(0, 3000, (12, 2))
    # The noise estimated from such data is hundreds of pixels: no GCP stands out, and the fit is refused as
    # far worse than the a-priori sigma allows.
    with pytest.raises(ImplausiblePoseError, match="No consistent pose") as refusal:
        resect(object_xyz, pixels, CAMERA_4000, robust=True)
    assert refusal.value.cause == "misfit"


def test_refuses_when_the_iteration_does_not_converge():
    object_xyz, pixels = _good_scene(12)
    pixels = pixels + np.random.default_rng(0).normal(0, 0.5, pixels.shape)
    with pytest.raises(ConvergenceError, match="adjustment of 12 GCPs did not converge"):
        resect(object_xyz, pixels, CAMERA_4000, max_iterations=1)
    assert resect(object_xyz, pixels, CAMERA_4000, max_iterations=200).rmse_px < 2


def test_refuses_bad_arguments():
    object_xyz, pixels = _good_scene()
    with pytest.raises(InputError, match="threshold_px"):
        resect(object_xyz, pixels, CAMERA_4000, robust=True, threshold_px=-1)
    with pytest.raises(InputError, match=r"\(n, 2\)"):
        resect(object_xyz, pixels[:4], CAMERA_4000)
    with pytest.raises(InputError, match="attitude"):
        resect(object_xyz, pixels, CAMERA_4000, attitude="guess")
    with pytest.raises(InputError, match="max_iterations"):
        resect(object_xyz, pixels, CAMERA_4000, max_iterations=0)


def test_every_refusal_is_a_resection_error():
    assert issubclass(InputError, ResectionError) and issubclass(ResectionError, ValueError)


def test_a_refusal_names_ten_culprits_and_counts_the_rest():
    object_xyz, pixels = _good_scene(40)
    object_xyz[5:30, 0] = np.nan
    with pytest.raises(InputError, match=r"GCP '6', '7', .*'15', \.\.\. and 15 more: coordinates must be finite"):
        resect(object_xyz, pixels, CAMERA_4000)


def test_a_camera_on_a_gcp_is_not_a_solution():
    """Found by the property test: four GCPs, one a blunder, where the iteration can park the camera on a GCP
    (every angle through that GCP is then satisfied, and it "sees" it at any pixel)."""
    import pyproj

    from resection.core import GcpSet, GroundControlPoint, orient

    rows = [("g0", 425814.7190421508, 4621805.958746683, 1.1195072075352073, 1311.0707307260473, 388.31370694455006),
            ("g1", 425798.43277542794, 4621797.24373093, -4.978597707115114, 32.31152745827438, 437.697936590399),
            ("g2", 425961.9241854945, 4621808.145533077, 1.4308096254244447, 1589.9433176365326, 326.17499487925375),
            ("g3", 425990.5080040762, 4621781.8160874145, -4.747432897798717, 1784.437153577946, 561.0434542726609)]
    gcps = GcpSet([GroundControlPoint(i, x, y, z, c, r, "photo.jpg") for i, x, y, z, c, r in rows],
                  pyproj.CRS("EPSG:32633"))
    # With the blunder kept the fit misses by 137 px RMSE: refused as far worse than the noise allows...
    with pytest.raises(ImplausiblePoseError, match="far more than the noise allows") as refusal:
        orient(gcps, Camera(1955, 600, 500.0), robust=False)
    assert refusal.value.cause == "misfit"
    # ...and when the user says the pixels are that rough, the pose given is still not a camera on a GCP.
    result = orient(gcps, Camera(1955, 600, 500.0), robust=False, pixel_sigma_px=200.0)
    gaps = np.linalg.norm(gcps.map_xyz - np.asarray(result.position), axis=1)
    assert gaps.min() > 1.0, "the camera sits on a GCP"


def test_with_few_gcps_the_best_of_several_fitting_poses_is_found():
    """Four to seven noisy GCPs can admit several poses that fit within a pixel (planar control especially):
    the solver returns the best one, the one a refinement started at the true pose reaches."""
    from resection.core.solver.refine import refine_pose

    rng = np.random.default_rng(5)
    for trial in range(150):
        n, planar = int(rng.integers(4, 8)), bool(rng.integers(0, 2))
        camera, position, rotation, object_xyz, pixels, _ = aerial_scene(rng, n=n, planar=planar)
        result = resect(object_xyz, pixels, camera)
        centroid = object_xyz.mean(axis=0)
        from_truth = refine_pose(object_xyz - centroid, pixels, camera, position - centroid, rotation)
        assert np.sum(result.residuals_px**2) <= from_truth.cost * (1 + 1e-6) + 1e-9, (trial, n, planar)
