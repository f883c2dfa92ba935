"""Checks a pose must pass before it leaves the solver as a success, and the diagnoses that name a cause.

A fit is suspicious when its variance factor is above the global test's bound (the residuals do not fit the
a-priori sigma). When it is also beyond the test's bound at :data:`DIAGNOSIS_ALPHA` (a misfit that noise
alone leaves one time in a million), even without its worst GCP, two other models of the same GCPs are tried, and the pose is refused
when one of them explains the data far better: the photo mirrored (rows counted from the bottom; equivalently, GCPs behind
the camera, whose pixels a pinhole camera in front of them sees mirrored), and a focal length the GCPs
themselves prefer (a 1-D search over a scale of the focal length with the pose refined at each step, then
its standard deviation from the seven-parameter normal equations). Without a cause found, a fit far worse
than the noise allows (``MAX_SIGMA_RATIO``) or a majority of GCPs flagged is refused too, and a merely poor
fit is returned with a warning: a camera without a distortion model leaves good GCPs a few pixels off, and
users need that pose (the warning says the camera model or the control is wrong).
"""

from dataclasses import replace
from functools import lru_cache

import numpy as np
from scipy.optimize import minimize_scalar
from scipy.special import chdtri

from ..errors import ImplausiblePoseError, InputError, ResectionError
from .refine import projection_jacobian, refine_pose

# sigma0 more than this many times the a-priori pixel sigma (a variance factor above its square) cannot come
# from measurement noise or an unmodelled lens: no pose fits.
MAX_SIGMA_RATIO = 25.0
# Another model is the cause when its sigma0 is at most this fraction of the pose's.
BETTER_FIT = 0.25
# A focal length the GCPs put outside this ratio of the one given, by more than FOCAL_SIGNIFICANCE of its
# standard deviation, contradicts the camera.
FOCAL_RATIO = (0.8, 1.25)
FOCAL_SIGNIFICANCE = 5.0
FOCAL_SEARCH = 30.0  # searched from 1/30 to 30 times the given focal length
# The other models are tried only for a fit failing the global test at this (one-sided) level. The causes they
# name (a mirrored photo, a focal length far off) leave variance factors in the hundreds and more, far beyond
# it; at the true noise a fit fails the 5 % test one time in forty, and would otherwise pay a mirrored
# re-solve and a focal-length search for nothing. Such a fit keeps its warning.
DIAGNOSIS_ALPHA = 1e-6
# The worst GCP is taken as the misfit's carrier (no diagnosis) only when this many degrees of freedom remain
# without it.
WORST_GCP_MIN_DOF = 12
UNUSABLE = 1e300  # the cost of a focal length with no converged pose in front of the camera


def suspicious(result):
    """Whether the fit fails the global test high (the residuals are larger than the a-priori sigma allows)."""
    low, high = result.global_bounds
    return bool(np.isfinite(result.variance_factor) and result.variance_factor > high)


def worth_diagnosing(result):
    """Whether another model of the photo (mirrored, another focal length) may be the cause of the misfit: the
    fit fails the global test even at :data:`DIAGNOSIS_ALPHA`, and, where at least :data:`WORST_GCP_MIN_DOF`
    degrees of freedom remain without its worst GCP and that GCP fails its blunder test, still does without
    it. (When one GCP carries the misfit, a blunder kept, the many others fit the camera model at the noise:
    no other model of the whole photo could fit them better.)"""
    if not (result.dof > 0 and np.isfinite(result.variance_factor)):
        return False
    if result.variance_factor <= _diagnosis_bound(result.dof, result.global_bounds[1]):
        return False
    remaining = result.dof - 2
    # Only with ample redundancy, and only for a worst GCP its own blunder test flags: with few GCPs the
    # others can fit a wrong model (a mirrored photo) at the noise.
    if remaining < WORST_GCP_MIN_DOF or result.test_values is None or result.critical_values is None:
        return True
    inliers = np.asarray(result.inliers, dtype=bool)
    tests = np.asarray(result.test_values, dtype=float)[inliers]
    critical = np.asarray(result.critical_values, dtype=float)[inliers]
    tests = np.where(np.isfinite(tests), tests, -np.inf)
    worst = int(np.argmax(tests)) if tests.size else None
    if worst is None or not tests[worst] > critical[worst]:
        return True
    # The variance factor without GCP i from its test value F_i = (q_i / 2) / ((Omega - q_i) / (dof - 2)):
    # Omega / (dof - 2 + 2 F_i), least for the largest F_i.
    without_worst = result.variance_factor * result.dof / (remaining + 2.0 * float(tests[worst]))
    return bool(without_worst > _diagnosis_bound(remaining, 0.0))


def _diagnosis_bound(dof, global_bound):
    return max(_chi2_bound(int(dof)), global_bound)


@lru_cache(maxsize=4096)
def _chi2_bound(dof):
    """The variance factor's bound at :data:`DIAGNOSIS_ALPHA` (one-sided), kept per degree of freedom."""
    return float(chdtri(dof, DIAGNOSIS_ALPHA)) / dof


def misfit_text(result):
    return (f"sigma0 = {result.sigma0_px:.3g} px against the a-priori {_typical_sigma(result):.3g} px "
            f"(variance factor {result.variance_factor:.3g}, above its {100 * result.global_confidence:g} % bound "
            f"{result.global_bounds[1]:.3g}), RMSE {result.rmse_px:.3g} px")


def mirrored_fit(object_xyz, pixel_xy, camera, solve):
    """The result of ``solve(object_xyz, pixel_xy)`` with the rows mirrored about the principal point, or None."""
    mirrored = np.column_stack([pixel_xy[:, 0], 2.0 * camera.cy - pixel_xy[:, 1]])
    try:
        return solve(object_xyz, mirrored)
    except ResectionError:
        return None


def focal_estimate(local_xyz, pixel_xy, camera, position, rotation, inliers):
    """(scale, its standard deviation in log, sigma0 ratio) of the focal length the inliers prefer: the
    scale k of the given focal length minimising the reprojection error with the pose refined, searched on
    a log grid and then by Brent's method; None when it cannot be found."""
    xyz, pixels = local_xyz[inliers], pixel_xy[inliers]
    # Centred and scaled as the solver works (map-sized coordinates otherwise lose digits).
    origin = xyz.mean(axis=0)
    unit = float(np.sqrt(np.mean(np.sum((xyz - origin) ** 2, axis=1))))
    xyz, position = (xyz - origin) / unit, (position - origin) / unit
    centroid = np.zeros(3)

    def fit_at(log_scale):
        scale = float(np.exp(log_scale))
        try:
            scaled = replace(camera, focal_px=camera.focal_px * scale, focal_y_px=camera.focal_y_px * scale)
        except InputError:  # the camera's distortion folds over at this focal length
            return UNUSABLE, None, None
        start = centroid + (position - centroid) * scale  # the same image scale on the control
        fit = refine_pose(xyz, pixels, scaled, start, rotation, max_iterations=50)
        ok = fit.converged and np.all(fit.camera_xyz[:, 2] > 0)
        return (fit.cost if ok and np.isfinite(fit.cost) else UNUSABLE), fit, scaled

    grid = np.linspace(-np.log(FOCAL_SEARCH), np.log(FOCAL_SEARCH), 15)
    costs = [fit_at(g)[0] for g in grid]
    best = int(np.argmin(costs))
    if costs[best] >= UNUSABLE:
        return None
    step = grid[1] - grid[0]
    found = minimize_scalar(lambda g: fit_at(g)[0], bounds=(grid[best] - step, grid[best] + step),
                            method="bounded", options={"xatol": 1e-4})
    cost, fit, scaled = fit_at(found.x)
    given_cost, _, _ = fit_at(0.0)
    if cost >= UNUSABLE or given_cost >= UNUSABLE:
        return None
    # Seven parameters: the pose and log k, whose pixel derivative is the projected offset from the
    # principal point.
    jacobian = projection_jacobian(fit.camera_xyz, scaled, fit.world_to_camera)
    offset = (pixels - fit.residuals_px) - np.array([scaled.cx, scaled.cy])
    full = np.concatenate([jacobian, offset[:, :, None]], axis=2).reshape(-1, 7)
    dof = full.shape[0] - 7
    if dof <= 0:
        return None
    try:
        covariance = np.linalg.inv(full.T @ full) * cost / dof
    except np.linalg.LinAlgError:
        return None
    return float(np.exp(found.x)), float(np.sqrt(max(covariance[6, 6], 0.0))), float(np.sqrt(cost / max(given_cost, 1e-300)))


def check(result, local_xyz, pixel_xy, camera, solve, robust):
    """Refuse the implausible (raise :class:`ImplausiblePoseError` naming the likely cause) or add the warning a
    poor fit deserves. ``solve(object_xyz, pixel_xy)`` re-solves with the same settings and no checks (called
    only when :func:`worth_diagnosing`);
    ``local_xyz`` is in the solver's object frame (as ``result.position``)."""
    n = len(result.inliers)
    flagged = n - result.n_inliers
    if worth_diagnosing(result):
        mirrored = mirrored_fit(local_xyz, pixel_xy, camera, solve)
        if (mirrored is not None and mirrored.sigma0_px <= BETTER_FIT * result.sigma0_px
                and mirrored.n_inliers >= result.n_inliers):
            raise ImplausiblePoseError(
                f"The GCPs fit a mirrored photo: with the rows counted from the bottom edge the fit is sigma0 = "
                f"{mirrored.sigma0_px:.3g} px, as given {misfit_text(result)}. The pixel rows are counted upward "
                "(y up), or the GCPs lie behind the camera. Give the rows from the top edge of the photo (GDAL's "
                "convention) and check the pixel and map coordinates.", cause="mirrored")
        if result.n_inliers >= 6:
            rotation = np.asarray(result.rotation, dtype=float)
            estimate = focal_estimate(local_xyz, pixel_xy, camera, np.asarray(result.position, dtype=float),
                                      rotation, result.inliers)
            if estimate is not None:
                scale, log_sigma, ratio = estimate
                low, high = FOCAL_RATIO
                if not (low <= scale <= high) and abs(np.log(scale)) > FOCAL_SIGNIFICANCE * log_sigma and ratio <= 0.5:
                    raise ImplausiblePoseError(
                        f"The focal length looks wrong: the GCPs fit f = {camera.focal_px * scale:.5g} px "
                        f"(+- {100 * log_sigma:.2g} %), {scale:.3g} times the {camera.focal_px:.5g} px given, and "
                        f"with it the residuals fall to {100 * ratio:.2g} % of the {misfit_text(result)}. Check the "
                        "focal length, the pixel size and their units (mm against micrometres, a 35 mm-equivalent "
                        "focal length), and that the camera's image size is the photo's.", cause="focal length")
    ratio = result.sigma0_px / _typical_sigma(result)
    if np.isfinite(ratio) and ratio > MAX_SIGMA_RATIO:
        raise ImplausiblePoseError(
            f"No consistent pose: the best pose misses the {result.n_inliers} GCPs it was fitted on far more than "
            f"the noise allows ({misfit_text(result)}). Check the GCPs' map coordinates, their axis order (x "
            "easting or longitude first) and the CRS and its units, the focal length and the photo; "
            + ("some GCPs may lie behind the camera or be blunders: use robust estimation to flag them; "
               if not robust else "")
            + "if the pixels really are this rough, give their standard deviation (pixel_sigma_px, PIXEL_SIGMA).",
            cause="misfit")
    if flagged * 2 > n or (flagged * 2 == n and suspicious(result)):
        raise ImplausiblePoseError(
            f"{flagged} of the {n} GCPs were flagged as blunders: the {result.n_inliers} left cannot be trusted to "
            "be the right ones. A wrong CRS or axis order, a wrong focal length or GCPs of another photo make "
            "most GCPs disagree; check them.", cause="blunder share")
    if suspicious(result):
        result.warnings.insert(0,
            f"The residuals do not fit the a-priori pixel sigma: {misfit_text(result)}. The camera model or the "
            "control is wrong (no or a poor lens distortion model, a wrong focal length or principal point, "
            "control in another datum or epoch), or the pixels are rougher than stated (give pixel_sigma_px, "
            "PIXEL_SIGMA). The precision reported is scaled to the residuals.")
    return result


def _typical_sigma(result):
    """The median a-priori pixel sigma of the GCPs: the common value itself when they share one (the usual
    case), without the sort of numpy's median."""
    sigma = np.asarray(result.pixel_sigma_px, dtype=float).reshape(-1)
    return sigma[0] if np.all(sigma == sigma[0]) else np.median(sigma)
