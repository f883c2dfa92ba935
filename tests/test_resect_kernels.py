"""The solver's shortcuts give what the general code gives: bit for bit, the pinhole projection written out,
the residual-only pair evaluation and the roots' poses as arrays; to rounding, the analytic OPK Jacobian and
the inner product over many starts (halvings in blocks) against the single-start loop."""

import numpy as np
import pytest

from resection.core import Camera
from resection.core.rotation import (_opk_jacobian_by_differences, opk_jacobian_rad, opk_to_world_to_camera,
                                     rotvec_to_matrix)
from resection.core.solver.batched import inner_product_many
from resection.core.solver.inner_product import pair_residuals, pair_residuals_only, point_pairs, solve_position
from resection.core.solver.refine import camera_pixels
from resection.core.solver.resect import _closed_form_poses, _Options, _pose_of_root


def _points(rng, shape, depth=10.0):
    xyz = rng.normal(size=shape + (3,))
    xyz[..., 2] += depth
    return xyz


@pytest.mark.parametrize("distortion", [{}, {"k1": -0.1, "p2": 1e-3}])
def test_camera_pixels_equal_the_cameras_projection_behind_and_on_the_camera_too(distortion):
    camera = Camera(4000, 3000, 4000.0, focal_y_px=4010.0, cx=1990.5, cy=1510.25, **distortion)
    xyz = _points(np.random.default_rng(2), (5, 30), depth=0.0 if not distortion else 10.0)
    xyz[0, 0, 2], xyz[0, 1, 2], xyz[0, 2, 2] = 0.0, np.nan, -1.0  # on the camera, undefined, behind
    ours, theirs = camera_pixels(xyz, camera), camera.project(xyz)
    assert np.array_equal(ours, theirs, equal_nan=True)
    assert np.isnan(ours[0, :3]).all()


def test_residuals_alone_and_kept_pair_sums_equal_the_full_evaluation():
    rng = np.random.default_rng(3)
    xyz = _points(rng, (12,))
    first, second = point_pairs(12)
    cos_theta = rng.uniform(0.9, 1.0, len(first))
    weight = (rng.random(len(first)) > 0.2).astype(float)
    for position in (np.array([0.3, -0.2, 1.0]), xyz[4]):  # the second puts the camera on a point
        residual, jacobian = pair_residuals(position, xyz[first], xyz[second], cos_theta, weight)
        kept_residual, kept_jacobian = pair_residuals(position, xyz[first], xyz[second], cos_theta, weight,
                                                      xyz[first] + xyz[second])
        alone = pair_residuals_only(position, xyz[first], xyz[second], cos_theta, weight)
        assert np.array_equal(residual, alone) and np.array_equal(residual, kept_residual)
        assert np.array_equal(jacobian, kept_jacobian) and np.isfinite(jacobian).all()
    # On a point (L_a = 0) its pairs keep only 2 C - (P_a + P_b): both distance terms carry the factor L_a.
    on = np.flatnonzero((first == 4) & (weight > 0))[0]
    assert np.array_equal(jacobian[on], 2 * xyz[4] - (xyz[4] + xyz[second[on]]))


def test_the_roots_poses_as_arrays_equal_them_one_by_one():
    rng = np.random.default_rng(4)
    camera = Camera(4000, 3000, 4000.0)
    local_xyz = rng.normal(size=(7, 3)) * [1.0, 1.0, 0.05]
    rays = rng.normal(size=(7, 3)) * [0.2, 0.2, 0.0] + [0, 0, 1.0]
    rays /= np.linalg.norm(rays, axis=1, keepdims=True)
    pixel_xy = rng.uniform(0, 3000, (7, 2))
    # Above, not finite, amid the control (some points behind whatever the attitude), below, aside.
    positions = [np.array([0.1, 0.2, 3.0]), np.full(3, np.nan), np.array([0.05, 0.0, 0.0]), np.array([0.0, 0.0, -3.0]),
                 np.array([2.0, 1.0, 2.5])]
    together = _closed_form_poses(local_xyz, pixel_xy, rays, camera, positions, slice(None))
    options = _Options()
    for position, (rotation, in_front, cost) in zip(positions, together):
        alone_rotation, alone_in_front, alone_cost = _pose_of_root(local_xyz, pixel_xy, rays, camera, position,
                                                                   slice(None), options)
        assert in_front == alone_in_front
        if alone_rotation is None:
            assert rotation is None and not in_front
            continue
        assert np.array_equal(rotation, alone_rotation) and np.array_equal(cost, alone_cost, equal_nan=True)
    assert [pose[1] for pose in together] == [True, False, False, True, True]


def test_analytic_opk_jacobian_matches_central_differences():
    rng = np.random.default_rng(5)
    for opk in np.column_stack([rng.uniform(-180, 180, 50), rng.uniform(-85, 85, 50), rng.uniform(-180, 180, 50)]):
        rotation = opk_to_world_to_camera(opk)
        assert np.allclose(opk_jacobian_rad(rotation), _opk_jacobian_by_differences(rotation, 1e-6), atol=1e-6)


def test_many_starts_at_once_equal_the_single_start_loop_halvings_included(monkeypatch):
    from resection.core.solver import batched

    blocks = []
    monkeypatch.setattr(batched, "pair_residuals_only", lambda *a: blocks.append(1) or pair_residuals_only(*a))
    rng = np.random.default_rng(6)
    for _ in range(30):
        n = int(rng.integers(4, 9))
        xyz = rng.normal(size=(n, 3)) * [1.0, 1.0, rng.uniform(0.0, 0.5)]
        rotation = rotvec_to_matrix(rng.normal(0.0, 0.3, 3))
        camera_xyz = (xyz - [0.2, -0.1, 3.0]) @ rotation.T
        rays = camera_xyz + rng.normal(0.0, 2e-3, camera_xyz.shape)
        rays /= np.linalg.norm(rays, axis=1, keepdims=True)
        starts = rng.normal(size=(12, 3)) * 3.0
        many = inner_product_many(np.broadcast_to(xyz, (12, n, 3)), np.broadcast_to(rays, (12, n, 3)), starts,
                                  np.ones((12, n), bool))
        for k, start in enumerate(starts):
            # The same iteration to rounding (the sums over pairs are taken per photo there, over stacks here).
            single = solve_position(xyz, rays, start)
            assert np.allclose(single.position, many.positions[k], rtol=0.0, atol=1e-6)
    assert len(blocks) > 30  # rising steps were halved, in blocks
