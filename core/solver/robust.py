"""Blunder detection: consensus over minimal samples of three GCPs, then data snooping by statistics.

Each triple gives up to four poses (:mod:`.p3p`); each pose is scored on every GCP by its reprojection
error. Without a threshold the score is the least 40 % quantile of squares (the median's idea, robust up
to 60 % blunders), which also estimates the pixel noise sigma robustly; refits on the agreeing GCPs then
estimate it again from the median squared residual. A GCP more than ``INITIAL_CUT`` (the 99.9 % radius of a
two-dimensional Gaussian residual) of that sigma off is left out of the first fit, so blunders do not mask
each other in the tests that follow. Then :func:`snoop` decides, one GCP at a time,
by the studentised deleted residual of :mod:`.adjustment` (the noise estimated from the data, so an
unmodelled lens distortion that leaves good GCPs several pixels off does not make them blunders): the worst
fitted GCP that fails the test is left out, else the best left-out GCP that passes is taken back, until
neither happens. No threshold tied to the image size is involved.

With ``threshold_px`` given, the score is MSAC's truncated squares and GCPs within that reprojection
distance are inliers (the user's choice, tested statistics reported alongside). Samples come from a seeded
generator: the same input gives the same flags. They are tried in blocks, as RANSAC does, until an
all-inlier triple is certain enough (:func:`stop_sampling`: the support of the best pose so far, counted
within :data:`SUPPORT_CUT` of the smaller of the a-priori pixel sigma and the pose's own robust sigma,
leaves at most :data:`STOP_PROBABILITY` that none was drawn).
"""

from itertools import combinations

import numpy as np

from ..errors import NoValidSolutionError
from .adjustment import SIGMA_FLOOR_PX, assess, cofactors
from .p3p import p3p
from .refine import camera_pixels, project_points, projection_jacobian, refine_pose

CHI2_2DOF_999 = 3.717  # sqrt of the 99.9 % quantile of chi-square with 2 degrees of freedom
INITIAL_CUT = CHI2_2DOF_999  # in robust sigmas: what the consensus leaves out of the first fit
# in sigmas: the support that may stop the sampling (the 95 % radius of a 2-D normal, tighter than INITIAL_CUT
# so that blunders near the noise are not counted as support)
SUPPORT_CUT = float(np.sqrt(-2.0 * np.log(0.05)))
SCORE_QUANTILE = 0.4  # the order statistic that scores a hypothesis: robust up to 60 % blunders
MIN_POINTS = 5  # with fewer, a blunder cannot be told from a good point
MAX_SAMPLES = 100  # at 50 % blunders, P(no clean triple among 100) = (7/8)^100 = 2e-6
# Triples are tried in blocks ending at these counts (doubling: few blocks, so few calls per photo), and
# sampling stops after a block once the probability that no triple tried was all inliers is at most
# STOP_PROBABILITY (what MAX_SAMPLES allows at 50 % blunders).
SAMPLE_BLOCKS = (10, 20, 40)
STOP_PROBABILITY = 2e-6
SCORING_POINTS = 1000  # hypotheses are scored on at most this many GCPs, so memory stays bounded


def sample_triples(n, count, rng):
    """``count`` distinct triples of point indices (all of them when there are few), (m, 3)."""
    if n * (n - 1) * (n - 2) // 6 <= count:
        return np.array(list(combinations(range(n), 3)))
    draws = rng.integers(0, n, size=(2 * count, 3))
    distinct = (draws[:, 0] != draws[:, 1]) & (draws[:, 1] != draws[:, 2]) & (draws[:, 0] != draws[:, 2])
    return draws[distinct][:count]


def residual_lengths(object_xyz, pixel_xy, camera, positions, rotations):
    """Reprojection error length (k, n) of each pose on each point; inf behind the camera."""
    camera_xyz = np.einsum("kij,knj->kni", rotations, object_xyz[None] - positions[:, None])
    projected = camera_pixels(camera_xyz, camera)
    lengths = np.linalg.norm(pixel_xy[None] - projected, axis=2)
    return np.where(np.isfinite(lengths), lengths, np.inf)


def squared_lengths(object_xyz, pixel_xy, camera, positions, rotations):
    """Squared reprojection error lengths (k, n) of each pose on each point; inf behind the camera."""
    from .batched import _squared_lengths

    return _squared_lengths(object_xyz[None], pixel_xy[None], camera, positions[None], rotations[None])[0]


def stop_sampling(support, n, drawn):
    """Whether ``drawn`` random triples of n points have made an all-inlier triple certain enough: with at least
    ``support`` inliers each triple is all inliers with probability C(support, 3) / C(n, 3), so the probability
    that none of them is, (1 - C(support, 3) / C(n, 3))^drawn, is at most :data:`STOP_PROBABILITY`. Arrays
    (support, n) give an array."""
    support = np.asarray(support, dtype=float)
    clean = support * (support - 1) * (support - 2) / (n * (n - 1.0) * (n - 2.0))
    return (1.0 - np.clip(clean, 0.0, 1.0)) ** drawn <= STOP_PROBABILITY


def sample_blocks(count):
    """(start, end) of the blocks of ``count`` triples: ending at :data:`SAMPLE_BLOCKS`, then at ``count``."""
    ends = [end for end in SAMPLE_BLOCKS if end < count] + [count]
    return list(zip([0] + ends[:-1], ends))


def exhaustive(n, samples=MAX_SAMPLES):
    """Whether :func:`sample_triples` gives every triple of n points (none drawn at random, none left out)."""
    return n * (n - 1) * (n - 2) // 6 <= samples


def consensus(object_xyz, pixel_xy, rays, camera, threshold_px=None, seed=0, samples=MAX_SAMPLES, pixel_sigma=1.0,
              stop_early=True):
    """Inlier flags (n,) and the threshold used, from minimal-sample consensus and a refit on the inliers.

    The seeded triples are tried in the blocks of :func:`sample_blocks`; after each block, when the triples are
    random draws, sampling stops once :func:`stop_sampling` holds for the support of the best pose so far:
    its GCPs within ``threshold_px``, or without one within :data:`INITIAL_CUT` sigmas, sigma the smaller of
    the a-priori ``pixel_sigma`` and the pose's own robust noise estimate (its score's sigma): never looser
    than either, so that neither a pose from a triple with a blunder (whose own sigma is loose) nor an
    a-priori sigma larger than the noise (which would count small blunders) makes the support look larger
    than it is. ``stop_early=False`` tries every triple."""
    n = len(object_xyz)
    rng = np.random.default_rng(seed)
    triples = sample_triples(n, samples, rng)
    scored = np.arange(n) if n <= SCORING_POINTS else np.sort(rng.choice(n, SCORING_POINTS, replace=False))
    m = len(scored)
    rank = min(m - 1, max(3, int(np.ceil(SCORE_QUANTILE * m)) - 1))
    support_cut2 = (threshold_px if threshold_px is not None else SUPPORT_CUT * pixel_sigma) ** 2
    # |r|^2 / sigma^2 is chi-square with 2 degrees of freedom: its q-quantile is -2 ln(1 - q), with q the
    # rank's quantile among the points other than the sample's three.
    quantile = min(max((rank - 2) / max(m - 3, 1), 0.05), 0.95)
    chi2_scale = -2.0 * np.log1p(-quantile)
    adaptive = stop_early and not exhaustive(n, samples)
    best_score, position, rotation, first_kept = np.inf, None, None, None
    # Every triple's poses in one call (a call's fixed cost is most of it), scored block by block.
    all_positions, all_rotations = p3p(object_xyz[triples], rays[triples])
    for start, end in sample_blocks(len(triples)):
        positions = all_positions[start:end].reshape(-1, 3)
        rotations = all_rotations[start:end].reshape(-1, 3, 3)
        keep = np.all(np.isfinite(positions), axis=1)
        positions, rotations = positions[keep], rotations[keep]
        if not len(positions):
            continue
        if first_kept is None:
            first_kept = (positions[0], rotations[0])
        lengths2 = squared_lengths(object_xyz[scored], pixel_xy[scored], camera, positions, rotations)
        if threshold_px is None:
            # Least quantile of squares: the 40 % order statistic (not the median, which breaks down at 50 %
            # blunders), but never one of the three sample points, whose residuals are zero by construction.
            score = np.partition(lengths2, rank, axis=1)[:, rank]
        else:
            score = np.sum(np.minimum(lengths2, threshold_px**2), axis=1)
        best = int(np.argmin(score))
        if score[best] < best_score:  # the first of equal scores, over the blocks as within one
            best_score, position, rotation = float(score[best]), positions[best], rotations[best]
            cut2 = support_cut2 if threshold_px is not None else min(support_cut2, SUPPORT_CUT**2 * max(
                best_score / chi2_scale, SIGMA_FLOOR_PX**2))
            support = int(np.sum(lengths2[best] <= cut2))
        if adaptive and np.isfinite(best_score) and stop_sampling(support, m, end):
            break
    if first_kept is None:
        raise NoValidSolutionError(
            f"None of {len(triples)} samples of three GCPs gives a pose with them in front of the camera: check "
            "the pixel coordinates (column, row from the top-left corner), the focal length and the GCP list."
        )
    if position is None:  # every pose scores inf: the first kept, as an argmin over all of them gives it
        position, rotation = first_kept
    if threshold_px is None:
        sigma = max(float(np.sqrt(best_score / chi2_scale)), SIGMA_FLOOR_PX)
        threshold = INITIAL_CUT * sigma
    else:
        threshold = threshold_px
    inliers = np.sqrt(squared_lengths(object_xyz, pixel_xy, camera, position[None], rotation[None])[0]) <= threshold
    # Refit on the inliers and re-flag until the flags settle (local optimisation). Without a threshold the
    # noise is estimated again at each refit, from the median squared residual of all GCPs (robust below
    # 50 % blunders; a minimal sample's pose extrapolates badly, so the first estimate is often too large).
    for _ in range(10):
        if inliers.sum() < 4:
            break
        fit = refine_pose(object_xyz[inliers], pixel_xy[inliers], camera, position, rotation)
        position, rotation = fit.position, fit.world_to_camera
        projected, _ = project_points(object_xyz, camera, position, rotation)
        lengths_all = np.linalg.norm(pixel_xy - projected, axis=1)
        lengths_all[~np.isfinite(lengths_all)] = np.inf
        if threshold_px is None:
            sigma = max(float(np.sqrt(np.median(lengths_all**2) / (2.0 * np.log(2.0)))), SIGMA_FLOOR_PX)
            threshold = INITIAL_CUT * sigma
        new_inliers = lengths_all <= threshold
        if np.array_equal(new_inliers, inliers):
            break
        inliers = new_inliers
    return inliers, threshold, (position, rotation)


def assess_all(object_xyz, pixel_xy, camera, fit, fitted, weights):
    """Residuals (n, 2) of every GCP at ``fit``'s pose and the :class:`~.adjustment.Adjustment` of the GCPs
    ``fitted``; ``weights`` is (pixel_sigma, object_sigma) as :func:`.adjustment.cofactors` takes them."""
    if fit.jacobian is not None and len(fit.residuals_px) == len(object_xyz):
        residuals, jacobian = fit.residuals_px, fit.jacobian
    else:
        projected, camera_xyz = project_points(object_xyz, camera, fit.position, fit.world_to_camera)
        residuals = pixel_xy - projected
        jacobian = projection_jacobian(camera_xyz, camera, fit.world_to_camera)
    pixel_sigma, object_sigma = weights
    # The Jacobian enters the cofactors only with weighted control (exact control: pixel_sigma^2 I).
    cofactor = cofactors(jacobian if object_sigma is None else np.nan_to_num(jacobian), pixel_sigma, object_sigma)
    return residuals, assess(jacobian, residuals, cofactor, fitted, object_sigma)


def snoop(object_xyz, pixel_xy, camera, fit, fitted, weights, max_iterations=100, refine_weights=(None, None),
          refit=None, assess_fit=None):
    """Data snooping from ``fit`` on the GCPs ``fitted`` (n,): one GCP out (the worst failing the test) or
    back in (the best passing it) per step, each followed by a refit, until neither applies. Returns the
    final (fit, fitted, residuals, adjustment); ``fit`` is on the GCPs ``fitted``. ``refit(fit, fitted)`` and
    ``assess_fit(fit, fitted)`` replace the pose's refinement and :func:`assess_all` for a fit with more
    unknowns (self-calibration)."""
    if refit is None:
        def refit(previous, candidate):
            return refine_pose(object_xyz[candidate], pixel_xy[candidate], camera, previous.position,
                               previous.world_to_camera, max_iterations=max_iterations,
                               pixel_sigma=_take(refine_weights[0], candidate),
                               object_sigma=_take(refine_weights[1], candidate))
    if assess_fit is None:
        def assess_fit(current, current_fitted):
            return assess_all(object_xyz, pixel_xy, camera, current, current_fitted, weights)
    fitted = np.asarray(fitted, dtype=bool).copy()
    seen = {fitted.tobytes()}
    residuals, adjustment = assess_fit(fit, fitted)
    for _ in range(2 * len(fitted)):
        ratio = adjustment.test_value / adjustment.critical_value
        ratio = np.where(np.isfinite(ratio), ratio, np.inf)
        candidate = fitted.copy()
        worst = np.flatnonzero(fitted)[np.argmax(ratio[fitted])] if fitted.any() else None
        if worst is not None and ratio[worst] > 1 and fitted.sum() > 5:
            candidate[worst] = False
        elif (~fitted).any():
            best = np.flatnonzero(~fitted)[np.argmin(ratio[~fitted])]
            if ratio[best] > 1:
                break
            candidate[best] = True
        else:
            break
        if candidate.tobytes() in seen:
            break
        seen.add(candidate.tobytes())
        refitted = refit(fit, candidate)
        if not (refitted.converged and np.all(refitted.camera_xyz[:, 2] > 0)):
            break
        fit, fitted = refitted, candidate
        residuals, adjustment = assess_fit(fit, fitted)
    return fit, fitted, residuals, adjustment


def _take(values, rows):
    if values is None or np.ndim(values) == 0:
        return values
    return np.asarray(values)[rows]
