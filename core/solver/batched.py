"""The stages of the single-photo solver as arrays over many photos, for :func:`~.many.resect_many`.

Every function takes photos with the same number of GCPs n and one camera, as (P, n, ...) arrays in each
photo's centred and scaled frame (see :mod:`.resect`), and a (P, n) ``mask`` of the GCPs a stage uses:
GCPs left out (blunders, the consensus's outliers) keep their place with weight zero, so the arrays stay
rectangular and every stage runs as a few numpy operations over all photos. Each follows its single-photo
counterpart step for step (the same starts, the same step control and damping, the same stopping rules and
decisions), so a photo gets the answer ``resect`` gives it, to rounding:

* :func:`inner_product_many` - :func:`.inner_product.solve_position` over all pairs of the masked GCPs;
* :func:`refine_many` - :func:`.refine.refine_pose` with equal weights (Levenberg-Marquardt, damping per
  photo);
* :func:`assess_many` - :func:`.adjustment.assess` with one pixel sigma per photo and exact control;
* :func:`consensus_many` - :func:`.robust.consensus` without a threshold (the same seeded triples);
* :func:`snoop_many` - :func:`.robust.snoop`, one GCP out or back in per step for every photo at once.

Matrix products are einsums over the photo axis: many small problems, which threaded BLAS would only slow.
"""

from dataclasses import dataclass

import numpy as np
from scipy.special import chdtri, fdtri

from ..rotation import best_rotation, rotate, rotvec_to_matrix
from .adjustment import BLUNDER_ALPHA, GLOBAL_CONFIDENCE, SIGMA_FLOOR_PX, inverse_2x2
from .inner_product import MAX_HALVINGS, RELATIVE_DECREASE, pair_residuals, pair_residuals_only
from .p3p import p3p
from .refine import camera_pixels, projection_jacobian
from .robust import (INITIAL_CUT, MAX_SAMPLES, SCORE_QUANTILE, SUPPORT_CUT, exhaustive, sample_blocks, sample_triples,
                     stop_sampling)


def _masked(values, mask):
    """``values`` (P, n, ...) with the rows outside ``mask`` (P, n) set to zero (NaN included)."""
    return np.where(mask.reshape(mask.shape + (1,) * (values.ndim - 2)), values, 0.0)


def _solve(matrices, vectors):
    """Batched ``solve``; a singular matrix in the batch makes NaN for that problem only."""
    try:
        return np.linalg.solve(matrices, vectors[..., None])[..., 0]
    except np.linalg.LinAlgError:
        out = np.full(vectors.shape, np.nan)
        for k in range(len(matrices)):
            try:
                out[k] = np.linalg.solve(matrices[k], vectors[k])
            except np.linalg.LinAlgError:
                pass
        return out


# --- the inner-product condition ----------------------------------------------------------------------------

# Halvings of a rising step tried in one block (of the 1-in-2 to 1-in-16 steps, most photos take one).
HALVINGS_AT_ONCE = 4

@dataclass
class InnerProductMany:
    positions: np.ndarray  # (P, 3)
    histories: list  # per photo, mean |F| per iteration
    iterations: np.ndarray  # (P,)
    converged: np.ndarray  # (P,) bool
    stops: list  # per photo, why it stopped


def inner_product_many(object_xyz, rays, starts, mask, max_iterations=200, tolerance=1e-10):
    """:func:`.inner_product.solve_position` from one start per photo (P, 3), over every pair of GCPs that
    ``mask`` keeps (n <= :data:`.inner_product.ALL_PAIRS_UP_TO`, where the single-photo solver uses all pairs).

    Every photo still iterating either takes a step or stops in each iteration, so all of them are at the
    same iteration count: their arrays are held compacted (the photos that stopped dropped), and the loop
    gathers nothing while none stops."""
    count, n = mask.shape
    first, second = np.triu_indices(n, k=1)
    weight = (mask[:, first] & mask[:, second]).astype(float)
    pairs = np.maximum(weight.sum(axis=1), 1.0)
    points_a, points_b = object_xyz[:, first], object_xyz[:, second]
    cos_theta = np.einsum("pmi,pmi->pm", rays[:, first], rays[:, second])
    position = np.array(starts, dtype=float)
    points_sum = points_a + points_b
    residual, jacobian = pair_residuals(position, points_a, points_b, cos_theta, weight, points_sum)
    cost = np.einsum("pm,pm->p", residual, residual)
    history = np.full((count, max_iterations + 1), np.nan)
    history[:, 0] = np.sum(np.abs(residual), axis=1) / pairs
    final_position = position.copy()
    iterations = np.zeros(count, int)
    converged = np.zeros(count, bool)
    stop = np.full(count, _LIMIT)
    # The photos still iterating (``rows``) and their arrays, in one list so that they are compacted together.
    rows = np.arange(count)
    state = [rows, position, residual, jacobian, cost, points_a, points_b, cos_theta, weight, pairs, points_sum]
    halvings = np.split(0.5 ** np.arange(1, MAX_HALVINGS), [HALVINGS_AT_ONCE])  # the first few, then the rest
    identity = np.eye(3)
    for iteration in range(1, max_iterations + 1):
        rows, position, residual, jacobian, cost, points_a, points_b, cos_theta, weight, pairs, points_sum = state
        if not rows.size:
            break
        normal = np.einsum("pmi,pmj->pij", jacobian, jacobian)
        trace = np.einsum("pii->p", normal)
        singular = trace == 0  # the single-photo solve raises on exactly these
        if singular.any():
            final_position[rows[singular]], stop[rows[singular]] = position[singular], _SINGULAR
            state = [values[~singular] for values in state]
            rows, position, residual, jacobian, cost, points_a, points_b, cos_theta, weight, pairs, points_sum = state
            normal, trace = normal[~singular], trace[~singular]
            if not rows.size:
                break
        step = _solve(normal + (1e-14 * trace)[:, None, None] * identity, -np.einsum("pmi,pm->pi", jacobian, residual))
        trial = position + step
        trial_residual, trial_jacobian = pair_residuals(trial, points_a, points_b, cos_theta, weight, points_sum)
        trial_cost = np.einsum("pm,pm->p", trial_residual, trial_residual)
        unbounded = ~np.isfinite(cost)
        moved = (trial_cost <= cost) | unbounded
        if not moved.all():
            # The full step rose: those photos' steps halved, the first halving that descends taken, as the
            # single-photo loop takes it (most descend at the first or second halving; the halvings beyond the
            # first block are computed only for the photos still rising).
            pending = np.flatnonzero(~moved)
            for factors in halvings:
                # A block of halvings at once, residuals only (each photo takes its first that descends; the
                # Jacobian only at the one taken): one call where the photos that rise take two or three.
                steps = step[pending][:, None, :] * factors[:, None]  # (pending, halvings, 3)
                position_k = position[pending][:, None, :] + steps
                residual_k = pair_residuals_only(position_k, points_a[pending][:, None], points_b[pending][:, None],
                                                 cos_theta[pending][:, None], weight[pending][:, None])
                cost_k = np.einsum("phm,phm->ph", residual_k, residual_k)
                descends = (cost_k <= cost[pending][:, None]) | unbounded[pending][:, None]
                accept = descends.any(axis=1)
                if accept.any():
                    taken, first = pending[accept], np.argmax(descends[accept], axis=1)
                    step[taken], trial[taken] = steps[accept, first], position_k[accept, first]
                    trial_residual[taken], trial_jacobian[taken] = pair_residuals(
                        trial[taken], points_a[taken], points_b[taken], cos_theta[taken], weight[taken],
                        points_sum[taken])
                    trial_cost[taken] = cost_k[accept, first]
                    moved[taken] = True
                    pending = pending[~accept]
                if not pending.size:
                    break
        if not moved.all():
            # No descent along the Gauss-Newton direction even after all halvings: stationary to working precision.
            stationary = ~moved
            finished = rows[stationary]
            final_position[finished] = position[stationary]
            converged[finished], stop[finished] = True, _STATIONARY
            rows, cost, step, pairs = rows[moved], cost[moved], step[moved], pairs[moved]
            trial, trial_residual, trial_jacobian = trial[moved], trial_residual[moved], trial_jacobian[moved]
            trial_cost = trial_cost[moved]
            points_a, points_b, cos_theta, weight = points_a[moved], points_b[moved], cos_theta[moved], weight[moved]
            points_sum = points_sum[moved]
        decrease = (cost - trial_cost) / np.maximum(cost, 1e-300)
        iterations[rows] = iteration
        history[rows, iteration] = np.sum(np.abs(trial_residual), axis=1) / pairs
        step_length = np.sqrt(np.einsum("pi,pi->p", step, step))
        negligible = step_length <= tolerance * (1.0 + np.sqrt(np.einsum("pi,pi->p", trial, trial)))
        slow = ~negligible & (decrease < RELATIVE_DECREASE)
        state = [rows, trial, trial_residual, trial_jacobian, trial_cost, points_a, points_b, cos_theta, weight, pairs,
                 points_sum]
        done = negligible | slow
        if done.any():
            final_position[rows[done]] = trial[done]
            converged[rows[negligible]], stop[rows[negligible]] = True, _NEGLIGIBLE
            stop[rows[slow]] = _SLOW
            state = [values[~done] for values in state]
    rows, position = state[0], state[1]
    final_position[rows] = position  # at the iteration limit
    position = final_position
    spread = np.sum(mask * np.sum((object_xyz - position[:, None]) ** 2, axis=2), axis=1) / np.maximum(
        mask.sum(axis=1), 1)
    last = history[np.arange(count), iterations]
    rounding = ~converged & (last <= 1e-10 * spread)
    converged[rounding], stop[rounding] = True, _ROUNDING
    converged &= np.all(np.isfinite(position), axis=1)
    texts = {_LIMIT: f"iteration limit ({max_iterations})", _SINGULAR: "singular normal equations",
             _STATIONARY: "stationary: no descent left along the Gauss-Newton step", _NEGLIGIBLE: "negligible step",
             _SLOW: f"sum(F^2) fell by less than {RELATIVE_DECREASE:g} of itself in an iteration",
             _ROUNDING: "F at rounding level"}
    histories = [history[k, :iterations[k] + 1].tolist() for k in range(count)]
    return InnerProductMany(position, histories, iterations, converged, [texts[code] for code in stop])


# Why an inner-product iteration stopped (the texts of .inner_product's).
_LIMIT, _SINGULAR, _STATIONARY, _NEGLIGIBLE, _SLOW, _ROUNDING = range(6)


def closed_form_attitude_many(positions, object_xyz, rays, mask):
    """:func:`.attitude.closed_form_attitude` per photo over the masked GCPs: (P, 3, 3)."""
    to_points = object_xyz - positions[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        to_points = to_points / np.linalg.norm(to_points, axis=-1, keepdims=True)
    return best_rotation(_masked(to_points, mask), _masked(rays, mask))


def principal_normals(object_xyz, mask):
    """The best-fit plane's unit normal of each photo's masked GCPs, pointing up (z >= 0): (P, 3)."""
    weight = mask[..., None].astype(float)
    mean = np.sum(object_xyz * weight, axis=1) / np.sum(weight, axis=1)
    centred = (object_xyz - mean[:, None]) * weight
    _, axes = np.linalg.eigh(np.einsum("pni,pnj->pij", centred, centred))
    normal = axes[:, :, 0]  # the smallest eigenvalue's vector
    return np.where(normal[:, 2:3] >= 0, normal, -normal)


# --- the maximum-likelihood refinement ----------------------------------------------------------------------

@dataclass
class FitMany:
    """Poses of P photos and what ``resect`` needs of them, for every GCP (masked or not) at the pose."""

    positions: np.ndarray  # (P, 3)
    rotations: np.ndarray  # (P, 3, 3) world -> camera
    residuals: np.ndarray  # (P, n, 2) observed minus projected, every GCP
    jacobians: np.ndarray  # (P, n, 2, 6) every GCP
    camera_xyz: np.ndarray  # (P, n, 3) every GCP
    cost: np.ndarray  # (P,) sum of squares over the masked GCPs
    iterations: np.ndarray  # (P,)
    converged: np.ndarray  # (P,) bool

    def take(self, rows):
        return FitMany(*(getattr(self, name)[rows] for name in self.__dataclass_fields__))

    def put(self, rows, other):
        for name in self.__dataclass_fields__:
            getattr(self, name)[rows] = getattr(other, name)


def project_many(object_xyz, camera, positions, rotations):
    """Pixels (P, n, 2) and camera-frame points (P, n, 3) of each photo's points at its pose."""
    camera_xyz = rotate(rotations, object_xyz - positions[:, None])
    return camera_pixels(camera_xyz, camera), camera_xyz


def in_front_many(camera_xyz, mask, depth):
    """(P,) whether every masked point lies deeper than ``depth`` in front of the camera."""
    return np.all(~mask | (camera_xyz[..., 2] > depth), axis=1)


def refine_many(object_xyz, pixel_xy, mask, camera, positions, rotations, max_iterations=100, tolerance=1e-10):
    """:func:`.refine.refine_pose` with equal weights for P photos at once, each on its masked GCPs."""
    count, n = mask.shape
    position = np.array(positions, dtype=float)
    rotation = np.array(rotations, dtype=float)
    projected, camera_xyz = project_many(object_xyz, camera, position, rotation)
    residual = pixel_xy - projected
    jacobian = projection_jacobian(camera_xyz, camera, rotation)
    masked_residual = _masked(residual, mask)
    cost = np.einsum("pni,pni->p", masked_residual, masked_residual)
    damping = np.full(count, 1e-6)
    converged = np.zeros(count, bool)
    iterations = np.zeros(count, int)
    active = np.ones(count, bool)
    for iteration in range(1, max_iterations + 1):
        rows = np.flatnonzero(active)
        if not rows.size:
            break
        iterations[rows] = iteration
        flat_jacobian = _masked(jacobian[rows], mask[rows]).reshape(len(rows), -1, 6)
        normal = np.einsum("pmi,pmj->pij", flat_jacobian, flat_jacobian)
        gradient = np.einsum("pmi,pm->pi", flat_jacobian, _masked(residual[rows], mask[rows]).reshape(len(rows), -1))
        diagonal = np.diagonal(normal, axis1=1, axis2=2) + 1e-12
        trying = np.ones(len(rows), bool)
        step = np.zeros((len(rows), 6))
        trial_position, trial_rotation = np.empty((len(rows), 3)), np.empty((len(rows), 3, 3))
        trial_camera_xyz, trial_residual = np.empty((len(rows), n, 3)), np.empty((len(rows), n, 2))
        trial_cost = np.empty(len(rows))
        for _ in range(20):
            try_rows = np.flatnonzero(trying)
            if not try_rows.size:
                break
            photos = rows[try_rows]
            damped = normal[try_rows] + damping[photos][:, None, None] * (np.eye(6) * diagonal[try_rows][:, None, :])
            step_k = _solve(damped, gradient[try_rows])
            solved = np.all(np.isfinite(step_k), axis=1)
            step_k = np.where(solved[:, None], step_k, 0.0)
            position_k = position[photos] + step_k[:, :3]
            rotation_k = rotvec_to_matrix(step_k[:, 3:]) @ rotation[photos]
            projected_k, camera_xyz_k = project_many(object_xyz[photos], camera, position_k, rotation_k)
            residual_k = pixel_xy[photos] - projected_k
            masked_k = _masked(residual_k, mask[photos])
            cost_k = np.einsum("pni,pni->p", masked_k, masked_k)
            accept = solved & np.isfinite(cost_k) & (cost_k <= cost[photos])
            taken = try_rows[accept]
            step[taken], trial_position[taken], trial_rotation[taken] = step_k[accept], position_k[accept], rotation_k[accept]
            trial_camera_xyz[taken], trial_residual[taken] = camera_xyz_k[accept], residual_k[accept]
            trial_cost[taken] = cost_k[accept]
            trying[taken] = False
            damping[photos[~accept]] *= 10
        stuck = rows[trying]
        converged[stuck] = np.isfinite(cost[stuck])
        active[stuck] = False
        moved_local = np.flatnonzero(~trying)
        if not moved_local.size:
            continue
        photos = rows[moved_local]
        new_cost = trial_cost[moved_local]
        relative_decrease = (cost[photos] - new_cost) / np.maximum(cost[photos], 1e-300)
        position[photos], rotation[photos] = trial_position[moved_local], trial_rotation[moved_local]
        camera_xyz[photos], residual[photos] = trial_camera_xyz[moved_local], trial_residual[moved_local]
        cost[photos] = new_cost
        jacobian[photos] = projection_jacobian(camera_xyz[photos], camera, rotation[photos])
        damping[photos] = np.maximum(damping[photos] / 10, 1e-12)
        step_length = np.linalg.norm(step[moved_local], axis=1)
        done = (step_length <= tolerance * (1 + np.linalg.norm(position[photos], axis=1))) | (relative_decrease < 1e-12)
        converged[photos[done]] = True
        active[photos[done]] = False
    return FitMany(position, rotation, residual, jacobian, camera_xyz, cost, iterations, converged)


# --- the adjustment's statistics ----------------------------------------------------------------------------

@dataclass
class AssessMany:
    """:class:`.adjustment.Adjustment` of P fits, as arrays (see there)."""

    fitted: np.ndarray  # (P, n)
    dof: np.ndarray  # (P,)
    omega: np.ndarray
    variance_factor: np.ndarray
    global_bounds: np.ndarray  # (P, 2)
    covariance_a_priori: np.ndarray  # (P, 6, 6)
    residual_cofactor: np.ndarray  # (P, n, 2, 2)
    redundancy: np.ndarray
    q: np.ndarray
    test_value: np.ndarray
    critical_value: np.ndarray

    def adjustment(self, k):
        """The single-photo :class:`.adjustment.Adjustment` of photo ``k``."""
        from .adjustment import Adjustment

        n = self.fitted.shape[1]
        bounds = tuple(float(b) for b in self.global_bounds[k]) if self.dof[k] > 0 else (np.nan, np.nan)
        return Adjustment(self.fitted[k].copy(), int(self.dof[k]), float(self.omega[k]), float(self.variance_factor[k]),
                          bounds, self.covariance_a_priori[k], self.residual_cofactor[k], self.redundancy[k],
                          self.q[k], self.test_value[k], self.critical_value[k], np.zeros((n, 3)))


def _critical(dof, per_gcp):
    with np.errstate(invalid="ignore"):
        return np.where(dof > 0, fdtri(2, np.maximum(dof, 1), 1.0 - per_gcp), np.nan)


def assess_many(jacobians, residuals, pixel_sigma, fitted, alpha=BLUNDER_ALPHA):
    """:func:`.adjustment.assess` of P fits with exact control and one pixel sigma per photo (P,)."""
    count, n = fitted.shape
    finite = np.all(np.isfinite(residuals), axis=2) & np.all(np.isfinite(jacobians), axis=(2, 3))
    sigma2 = np.asarray(pixel_sigma, dtype=float).reshape(count, 1) ** 2
    use = fitted & finite
    jacobian = np.where(finite[..., None, None], jacobians, 0.0)
    residual = np.where(finite[..., None], residuals, 0.0)
    used_jacobian = _masked(jacobian, use)
    normal = np.einsum("pnai,pnaj->pij", used_jacobian, used_jacobian) / sigma2[:, :, None]
    covariance = np.full((count, 6, 6), np.inf)
    invertible = np.abs(np.linalg.det(normal)) > 0
    if np.any(invertible):
        try:
            covariance[invertible] = np.linalg.inv(normal[invertible])
        except np.linalg.LinAlgError:
            for k in np.flatnonzero(invertible):
                try:
                    covariance[k] = np.linalg.inv(normal[k])
                except np.linalg.LinAlgError:
                    pass
    projected = np.einsum("pnai,pij,pnbj->pnab", jacobian, covariance, jacobian)
    cofactor = sigma2[:, :, None, None] * np.eye(2)
    sign = np.where(fitted, -1.0, 1.0)[..., None, None]
    residual_cofactor = cofactor + sign * projected
    q = np.einsum("pna,pnab,pnb->pn", residual, inverse_2x2(residual_cofactor.reshape(-1, 2, 2)).reshape(count, n, 2, 2),
                  residual)
    omega = np.sum(np.where(use, np.sum(residual**2, axis=2), 0.0), axis=1) / sigma2[:, 0]
    dof = 2 * use.sum(axis=1) - 6
    with np.errstate(invalid="ignore", divide="ignore"):
        variance_factor = np.where(dof > 0, omega / dof, np.nan)
    redundancy = np.where(use, (residual_cofactor[..., 0, 0] + residual_cofactor[..., 1, 1]) / sigma2 / 2.0, np.nan)
    deleted_dof = np.where(fitted, dof[:, None] - 2, dof[:, None])
    deleted_omega = np.where(fitted, omega[:, None] - q, omega[:, None])
    floor = SIGMA_FLOOR_PX**2 / sigma2
    with np.errstate(divide="ignore", invalid="ignore"):
        deleted_factor = np.maximum(deleted_omega / deleted_dof, floor)
        test_value = np.where((deleted_dof > 0) & finite, (q / 2.0) / deleted_factor, np.nan)
    per_gcp = alpha / np.maximum(finite.sum(axis=1), 1)
    critical = np.where(fitted, np.where(dof > 2, _critical(dof - 2, per_gcp), np.nan)[:, None],
                        _critical(dof, per_gcp)[:, None])
    tail = (1.0 - GLOBAL_CONFIDENCE) / 2.0
    safe_dof = np.maximum(dof, 1)
    bounds = np.column_stack([chdtri(safe_dof, 1.0 - tail) / safe_dof, chdtri(safe_dof, tail) / safe_dof])
    return AssessMany(fitted.copy(), dof, omega, variance_factor, bounds, covariance, residual_cofactor, redundancy,
                      q, test_value, critical)


# --- blunders -------------------------------------------------------------------------------------------------

@dataclass
class ConsensusMany:
    inliers: np.ndarray  # (P, n)
    threshold: np.ndarray  # (P,)
    positions: np.ndarray  # (P, 3) the consensus pose
    rotations: np.ndarray  # (P, 3, 3)
    valid: np.ndarray  # (P,) False: no sample gave a pose (resect refuses the photo)


# Poses x GCPs scored per block of photos: the temporaries stay in cache (a whole chunk's 100 samples x 4 roots
# x 20 GCPs would not).
SCORING_BLOCK = 1 << 16


def _squared_lengths(object_xyz, pixel_xy, camera, positions, rotations):
    """Squared reprojection error lengths (P, K, n) of K poses per photo; inf behind the camera (and for a
    pose of NaN). The camera frame's coordinates come as R X - R C per component, without the (P, K, n, 3)
    differences; photos go in blocks of about :data:`SCORING_BLOCK` values, each value computed alike."""
    count, poses = positions.shape[:2]
    n = object_xyz.shape[1]
    out = np.empty((count, poses, n))
    step = max(1, SCORING_BLOCK // max(poses * n, 1))
    for start in range(0, count, step):
        rows = slice(start, start + step)
        out[rows] = _block_squared_lengths(object_xyz[rows], pixel_xy[rows], camera, positions[rows],
                                           rotations[rows])
    return out


def _block_squared_lengths(object_xyz, pixel_xy, camera, positions, rotations):
    offsets = np.einsum("pkij,pkj->pki", rotations, positions)
    coordinates = [object_xyz[:, None, :, j] for j in range(3)]
    components = []
    for i in range(3):
        value = rotations[..., i, 0, None] * coordinates[0]
        term = rotations[..., i, 1, None] * coordinates[1]
        value += term
        np.multiply(rotations[..., i, 2, None], coordinates[2], out=term)
        value += term
        value -= offsets[..., i, None]
        components.append(value)
    x, y, z = components
    if camera.has_distortion:
        projected = camera_pixels(np.stack([x, y, z], axis=-1), camera)
        lengths2 = np.sum((pixel_xy[:, None] - projected) ** 2, axis=-1)
    else:
        with np.errstate(divide="ignore", invalid="ignore"):
            inverse_z = np.where(z > 0, 1.0 / z, np.nan)
        # pixel - (f x / z + c), in that order of operations, in place.
        x *= camera.focal_px
        x *= inverse_z
        x += camera.cx
        du = np.subtract(pixel_xy[:, None, :, 0], x, out=x)
        y *= camera.focal_y_px
        y *= inverse_z
        y += camera.cy
        dv = np.subtract(pixel_xy[:, None, :, 1], y, out=y)
        du *= du
        dv *= dv
        lengths2 = np.add(du, dv, out=du)
    lengths2[~np.isfinite(lengths2)] = np.inf
    return lengths2


def consensus_many(object_xyz, pixel_xy, rays, camera, seed=0, samples=MAX_SAMPLES, pixel_sigma=1.0, stop_early=True):
    """:func:`.robust.consensus` without a threshold for P photos of n GCPs (the same seeded triples for all:
    the single-photo solver draws them from ``seed`` and n alone), in the same blocks of triples, each photo
    stopping after the block where its own rule stops it; ``pixel_sigma`` one a-priori sigma or one per photo."""
    count, n = object_xyz.shape[:2]
    rng = np.random.default_rng(seed)
    triples = sample_triples(n, samples, rng)
    rank = min(n - 1, max(3, int(np.ceil(SCORE_QUANTILE * n)) - 1))
    support_cut2 = (SUPPORT_CUT * np.broadcast_to(np.asarray(pixel_sigma, dtype=float), (count,))) ** 2
    adaptive = stop_early and not exhaustive(n, samples)
    quantile = min(max((rank - 2) / max(n - 3, 1), 0.05), 0.95)
    chi2_scale = -2.0 * np.log1p(-quantile)
    best_score = np.full(count, np.inf)
    position, rotation = np.zeros((count, 3)), np.tile(np.eye(3), (count, 1, 1))
    support = np.zeros(count, int)
    valid = np.zeros(count, bool)  # a pose kept so far; the first kept is the answer while every score is inf
    active = np.ones(count, bool)
    for start, end in sample_blocks(len(triples)):
        rows = np.flatnonzero(active)
        if not rows.size:
            break
        block = triples[start:end]
        xyz, pixels = object_xyz[rows], pixel_xy[rows]
        positions, rotations = p3p(xyz[:, block].reshape(-1, 3, 3), rays[rows][:, block].reshape(-1, 3, 3))
        positions = positions.reshape(len(rows), -1, 3)
        rotations = rotations.reshape(len(rows), -1, 3, 3)
        keep = np.all(np.isfinite(positions), axis=2)
        # Every pose place scored, in its photo's arrays (a place without a pose scores inf and is not chosen).
        with np.errstate(invalid="ignore"):
            lengths2 = _squared_lengths(xyz, pixels, camera, positions, rotations)
        score = np.where(keep, np.partition(lengths2, rank, axis=2)[..., rank], np.inf)
        best = np.argmin(score, axis=1)
        local = np.arange(len(rows))
        block_score = score[local, best]
        first = ~valid[rows] & keep.any(axis=1)
        better = (block_score < best_score[rows]) | first
        # The first kept pose stands in until a finite score; a finite score replaces it (or a lower one).
        pick = np.where(np.isfinite(block_score), best, np.argmax(keep, axis=1))
        take = better & (first | np.isfinite(block_score))
        photos = rows[take]
        position[photos], rotation[photos] = positions[local[take], pick[take]], rotations[local[take], pick[take]]
        best_score[photos] = block_score[take]
        # The support's cut: never looser than the a-priori one nor than the pose's own (robust.consensus).
        cut2 = np.minimum(support_cut2[photos], SUPPORT_CUT**2 * np.maximum(best_score[photos] / chi2_scale,
                                                                             SIGMA_FLOOR_PX**2))
        support[photos] = np.sum(lengths2[local[take], pick[take]] <= cut2[:, None], axis=1)
        valid[rows] |= keep.any(axis=1)
        if adaptive:
            drawn = end
            active[rows[np.isfinite(best_score[rows]) & stop_sampling(support[rows], n, drawn)]] = False
    best_score = np.where(valid, best_score, np.inf)
    with np.errstate(invalid="ignore"):
        sigma = np.maximum(np.sqrt(best_score / chi2_scale), SIGMA_FLOOR_PX)
    threshold = INITIAL_CUT * sigma
    inliers = np.sqrt(_squared_lengths(object_xyz, pixel_xy, camera, position[:, None], rotation[:, None])[:, 0]) \
        <= threshold[:, None]
    active = valid.copy()
    for _ in range(10):
        active &= inliers.sum(axis=1) >= 4
        rows = np.flatnonzero(active)
        if not rows.size:
            break
        fit = refine_many(object_xyz[rows], pixel_xy[rows], inliers[rows], camera, position[rows], rotation[rows])
        position[rows], rotation[rows] = fit.positions, fit.rotations
        lengths_all = np.linalg.norm(fit.residuals, axis=2)
        lengths_all[~np.isfinite(lengths_all)] = np.inf
        sigma = np.maximum(np.sqrt(np.median(lengths_all**2, axis=1) / (2.0 * np.log(2.0))), SIGMA_FLOOR_PX)
        threshold[rows] = INITIAL_CUT * sigma
        new_inliers = lengths_all <= threshold[rows][:, None]
        settled = np.all(new_inliers == inliers[rows], axis=1)
        active[rows[settled]] = False
        inliers[rows[~settled]] = new_inliers[~settled]
    return ConsensusMany(inliers, threshold, position, rotation, valid)


def snoop_many(object_xyz, pixel_xy, camera, fit, fitted, pixel_sigma, max_iterations=100):
    """:func:`.robust.snoop` with equal weights for P photos: returns (fit, fitted, assessment), the fit's
    arrays updated in place for the photos whose GCPs changed."""
    count, n = fitted.shape
    fitted = fitted.copy()
    seen = [{row.tobytes()} for row in fitted]
    assessment = assess_many(fit.jacobians, fit.residuals, pixel_sigma, fitted)
    active = np.ones(count, bool)
    for _ in range(2 * n):
        rows = np.flatnonzero(active)
        if not rows.size:
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = assessment.test_value[rows] / assessment.critical_value[rows]
        ratio = np.where(np.isfinite(ratio), ratio, np.inf)
        fitted_rows = fitted[rows]
        worst = np.argmax(np.where(fitted_rows, ratio, -np.inf), axis=1)
        worst_ratio = ratio[np.arange(len(rows)), worst]
        remove = fitted_rows.any(axis=1) & (worst_ratio > 1) & (fitted_rows.sum(axis=1) > 5)
        best = np.argmin(np.where(~fitted_rows, ratio, np.inf), axis=1)
        best_ratio = ratio[np.arange(len(rows)), best]
        add = ~remove & (~fitted_rows).any(axis=1) & ~(best_ratio > 1)
        candidate = fitted_rows.copy()
        candidate[np.flatnonzero(remove), worst[remove]] = False
        candidate[np.flatnonzero(add), best[add]] = True
        going = remove | add
        for local in np.flatnonzero(going):
            key = candidate[local].tobytes()
            if key in seen[rows[local]]:
                going[local] = False
            else:
                seen[rows[local]].add(key)
        active[rows[~going]] = False
        rows, candidate = rows[going], candidate[going]
        if not rows.size:
            break
        refit = refine_many(object_xyz[rows], pixel_xy[rows], candidate, camera, fit.positions[rows],
                            fit.rotations[rows], max_iterations=max_iterations)
        ok = refit.converged & in_front_many(refit.camera_xyz, candidate, 0.0)
        active[rows[~ok]] = False
        rows, candidate = rows[ok], candidate[ok]
        if not rows.size:
            break
        fit.put(rows, refit.take(ok))
        fitted[rows] = candidate
        again = assess_many(fit.jacobians[rows], fit.residuals[rows], np.asarray(pixel_sigma)[rows], candidate)
        for name in assessment.__dataclass_fields__:
            getattr(assessment, name)[rows] = getattr(again, name)
    return fit, fitted, assessment
