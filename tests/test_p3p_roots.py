"""The three-point solver's quartic roots (Ferrari's closed form, eigenvalues for nearly double roots) and
its poses, on random and near-degenerate triangles with known answers."""

import numpy as np

from resection.core.solver.p3p import _companion_roots, _quartic_and_slope, _quartic_real_roots, p3p


def _quartics(rng, count, double_fraction):
    """Quartics from known real roots (some double), scaled at random: (coefficients, sorted roots)."""
    roots = rng.normal(0.0, 2.0, (count, 4))
    double = rng.random(count) < double_fraction
    roots[double, 1] = roots[double, 0]
    coefficients = np.array([np.poly(r) for r in roots]) * rng.uniform(0.1, 10.0, (count, 1))
    return coefficients, np.sort(roots, axis=1), double


def _errors(found, roots):
    """Per quartic, the largest distance of a found root from the known one (inf where a root is missing)."""
    found = np.sort(np.where(np.isnan(found), np.inf, found), axis=1)
    return np.max(np.abs(found - roots), axis=1)


def _companion_polished(coefficients):
    """The eigenvalue roots with the unguarded two Newton steps the solver took before the closed form."""
    real = _companion_roots(coefficients)
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(2):
            value, derivative = _quartic_and_slope(coefficients, real)
            real = np.where(derivative != 0, real - value / derivative, real)
    return real


def test_quartic_roots_simple_and_double_at_least_as_accurate_as_eigenvalues():
    rng = np.random.default_rng(20)
    coefficients, roots, double = _quartics(rng, 20000, 0.3)
    closed_form = _errors(_quartic_real_roots(coefficients), roots)
    eigenvalues = _errors(_companion_polished(coefficients), roots)
    # Simple roots: found wherever the eigenvalues find them, and no further from the truth than they put
    # them, up to rounding (1e-9: what roots of these sizes allow).
    simple = ~double & np.isfinite(eigenvalues)
    assert np.all(closed_form[simple] <= np.maximum(eigenvalues[simple], 1e-9))
    # Double roots are fixed by the coefficients only to about the square root of the rounding error; over
    # them the closed form is at least as accurate as the eigenvalues, at the median and in the tail, and
    # misses no more of them.
    assert np.sum(~np.isfinite(closed_form)) <= np.sum(~np.isfinite(eigenvalues))
    for quantile in (50, 90, 99):
        assert np.percentile(closed_form[double], quantile) <= np.percentile(eigenvalues[double], quantile)
    assert np.median(closed_form[double]) < 1e-12


def test_quartic_roots_leave_out_complex_pairs_and_take_a_biquadratic():
    # (v^2 + 1)(v - 2)(v + 3): two real roots; v^4 - 5 v^2 + 4 = (v^2 - 1)(v^2 - 4) has q = 0 (biquadratic).
    coefficients = np.array([np.poly([1j, -1j, 2.0, -3.0]).real, [1.0, 0.0, -5.0, 0.0, 4.0], [1.0, 0.0, 2.0, 0.0, 1.0]])
    found = _quartic_real_roots(coefficients)
    np.testing.assert_allclose(np.sort(found[0][np.isfinite(found[0])]), [-3.0, 2.0], atol=1e-12)
    np.testing.assert_allclose(np.sort(found[1]), [-2.0, -1.0, 1.0, 2.0], atol=1e-12)
    assert np.all(np.isnan(found[2]))  # (v^2 + 1)^2: no real root


def _camera_on_axis_of(triangle_xyz, height, tilt_deg=0.0):
    """Rays (3, 3) to ``triangle_xyz`` from a camera ``height`` above its centroid, looking down (tilted about x
    by ``tilt_deg``); returns (position, world_to_camera, rays)."""
    position = triangle_xyz.mean(axis=0) + [0.0, 0.0, height]
    tilt = np.radians(tilt_deg)
    down = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
    about_x = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(tilt), -np.sin(tilt)], [0.0, np.sin(tilt), np.cos(tilt)]])
    world_to_camera = about_x @ down
    rays = (triangle_xyz - position) @ world_to_camera.T
    return position, world_to_camera, rays / np.linalg.norm(rays, axis=1, keepdims=True)


def test_p3p_recovers_the_pose_of_random_and_near_degenerate_triangles():
    rng = np.random.default_rng(21)
    triangles, positions, rotations, rays = [], [], [], []
    # Random triangles, and near-degenerate ones: equilateral with the camera on its axis (the symmetric case
    # with double roots), nearly isosceles, and slivers.
    kinds = ["random"] * 300 + ["equilateral"] * 50 + ["isosceles"] * 50 + ["sliver"] * 50
    for kind in kinds:
        if kind == "random":
            triangle = rng.uniform(-100.0, 100.0, (3, 3)) * [1.0, 1.0, 0.2]
        elif kind == "equilateral":
            angles = np.radians([90.0, 210.0, 330.0]) + rng.uniform(0, 2 * np.pi)
            triangle = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(3)]) * rng.uniform(50, 150)
        elif kind == "isosceles":
            base = rng.uniform(50, 150)
            triangle = np.array([[-base, 0.0, 0.0], [base, 0.0, 0.0], [rng.normal(0.0, 1e-6), 2 * base, 0.0]])
        else:
            triangle = np.array([[-100.0, 0.0, 0.0], [100.0, 0.0, 0.0], [rng.uniform(-50, 50), rng.uniform(2, 5), 0.0]])
        position, world_to_camera, ray = _camera_on_axis_of(triangle, rng.uniform(200, 1000),
                                                            0.0 if kind == "equilateral" else rng.normal(0, 5))
        triangles.append(triangle), positions.append(position), rotations.append(world_to_camera), rays.append(ray)
    found_positions, found_rotations = p3p(np.array(triangles), np.array(rays))
    position_error = np.linalg.norm(found_positions - np.array(positions)[:, None], axis=2)
    best = np.argmin(np.where(np.isfinite(position_error), position_error, np.inf), axis=1)
    rows = np.arange(len(triangles))
    relative = position_error[rows, best] / np.linalg.norm(np.array(positions) - np.array(triangles).mean(axis=1), axis=1)
    kinds = np.array(kinds)
    relative_eigen = _eigenvalue_errors(triangles, rays, positions)
    # Nearly isosceles triangles, and random ones where the eigenvalue roots gave the pose within 1e-6 of the
    # distance: every pose found, the rotation with it.
    good = (kinds == "isosceles") | ((kinds == "random") & (relative_eigen < 1e-6))
    assert np.all(relative[good] < 1e-5)  # the triangle's conditioning times rounding
    np.testing.assert_allclose(found_rotations[rows[good], best[good]], np.array(rotations)[good], atol=1e-6)
    # Every random, isosceles and sliver pose found within 1e-3 of the distance; and, kind by kind, the closed
    # form finds the pose within 1e-5 at least as often as the eigenvalues. A camera on the axis of an
    # equilateral triangle is beyond both (Grunert's formulation divides by cos(gamma) - v cos(alpha), which
    # vanishes there): it is counted, not required.
    assert np.all(relative[kinds != "equilateral"] < 1e-3)
    for kind in ("random", "equilateral", "isosceles", "sliver"):
        of_kind = kinds == kind
        assert np.sum(relative[of_kind] < 1e-5) >= np.sum(relative_eigen[of_kind] < 1e-5), kind


def _eigenvalue_errors(triangles, rays, positions):
    """Relative position errors of the poses from the eigenvalue roots (the solver's before the closed form)."""
    import resection.core.solver.p3p as module

    closed_form = module._quartic_real_roots
    module._quartic_real_roots = _companion_polished
    try:
        found, _ = p3p(np.array(triangles), np.array(rays))
    finally:
        module._quartic_real_roots = closed_form
    error = np.linalg.norm(found - np.array(positions)[:, None], axis=2)
    best = np.min(np.where(np.isfinite(error), error, np.inf), axis=1)
    return best / np.linalg.norm(np.array(positions) - np.array(triangles).mean(axis=1), axis=1)
