"""Camera position from the inner-product condition (Chon & Sastry, eq. 2-5 and Appendix I).

For two control points a, b seen along unit image rays u_a, u_b, the angle between the rays equals the
angle between the object-space vectors from the camera centre C:

    F_ab(C) = (P_a - C) . (P_b - C) - |P_a - C| |P_b - C| cos(theta_ab) = 0,   cos(theta_ab) = u_a . u_b

The rotation drops out, so C is found alone by Gauss-Newton over the pairs, with the analytic Jacobian

    dF_ab/dC = (2 C - (P_a + P_b)) - cos(theta_ab) (dL_a/dC L_b + dL_b/dC L_a),   dL/dC = -(P - C) / L.

Coordinates here are in any Cartesian frame; ``resect`` calls this in a frame centred and scaled on the
control, where it is well conditioned.
"""

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..checks import every_pair

# Up to this many points every pair is used (n(n-1)/2 <= 2016); beyond it each point joins a fixed number
# of pairs, so the cost stays linear in n.
ALL_PAIRS_UP_TO = 64
PAIRS_PER_POINT = 24
# A step halved this often without a descent means the iteration is at a stationary point to working
# precision: that start stops there.
MAX_HALVINGS = 12
# An iteration that lowers sum(F^2) by less than this fraction ends that start: with noisy rays F cannot
# reach zero and Gauss-Newton then creeps; the maximum-likelihood refinement that follows finishes the job.
RELATIVE_DECREASE = 1e-4
_IDENTITY = np.eye(3)


@dataclass
class InnerProductSolution:
    position: np.ndarray  # (3,) in the frame of the input points
    history: list  # mean |F| per iteration, the initial value first (units of the frame, squared)
    iterations: int
    converged: bool  # the condition is met (a negligible step or F at rounding level), not merely stopped
    stop: str = ""  # why the iteration ended


@lru_cache(maxsize=64)
def point_pairs(n, seed=0):
    """Index arrays (i, j) of the point pairs used: all pairs for small n, O(n) pairs for large n. Kept per
    (n, seed), read-only: every start and every photo of that size uses the same."""
    if n <= ALL_PAIRS_UP_TO:
        return every_pair(n)
    order = np.random.default_rng(seed).permutation(n)
    offsets = np.arange(1, PAIRS_PER_POINT // 2 + 1)
    first = np.repeat(order, offsets.size)
    second = order[(np.repeat(np.arange(n), offsets.size) + np.tile(offsets, n)) % n]
    first.flags.writeable = second.flags.writeable = False
    return first, second


def pair_residuals(position, points_a, points_b, cos_theta, weight=None, points_sum=None):
    """F_ab at a camera position (3,): residuals (m,) and their Jacobian (m, 3); batched over leading axes
    too (positions (P, 3), points (P, m, 3), cosines (P, m)). ``weight`` (0 or 1 per pair, as the cosines)
    multiplies both: a pair of weight 0 drops out of the normal equations. ``points_sum`` is
    ``points_a + points_b`` when the caller keeps it (the same for every iteration)."""
    position, to_a, to_b, length_a, length_b, residual = _pair_geometry(position, points_a, points_b, cos_theta)
    # dL_a/dC L_b = -(P_a - C) L_b / L_a; a camera exactly on a point contributes no gradient.
    if length_a.all() and length_b.all():
        ratio_ba, ratio_ab = length_b / length_a, length_a / length_b
    else:
        ratio_ba = np.divide(length_b, length_a, out=np.zeros(length_a.shape), where=length_a > 0)
        ratio_ab = np.divide(length_a, length_b, out=np.zeros(length_b.shape), where=length_b > 0)
    # (2 C - (P_a + P_b)) + cos(theta) ((P_a - C) L_b / L_a + (P_b - C) L_a / L_b), in place.
    along = np.multiply(to_a, ratio_ba[..., None], out=to_a)
    along += np.multiply(to_b, ratio_ab[..., None], out=to_b)
    along *= cos_theta[..., None]
    jacobian = 2 * position - (points_a + points_b if points_sum is None else points_sum)
    jacobian += along
    if weight is not None:
        residual *= weight
        jacobian *= weight[..., None]
    return residual, jacobian


def pair_residuals_only(position, points_a, points_b, cos_theta, weight=None):
    """The residuals of :func:`pair_residuals` without the Jacobian (the same arithmetic), for trial steps."""
    residual = _pair_geometry(position, points_a, points_b, cos_theta)[-1]
    if weight is not None:
        residual *= weight
    return residual


def _pair_geometry(position, points_a, points_b, cos_theta):
    """(position (..., 1, 3), P_a - C, P_b - C, L_a, L_b, F_ab) at a camera position."""
    position = np.asarray(position)[..., None, :]
    to_a = points_a - position
    to_b = points_b - position
    length_a = np.sqrt(np.einsum("...i,...i->...", to_a, to_a))
    length_b = np.sqrt(np.einsum("...i,...i->...", to_b, to_b))
    residual = np.einsum("...i,...i->...", to_a, to_b) - length_a * length_b * cos_theta
    return position, to_a, to_b, length_a, length_b, residual


def solve_position(object_xyz, rays, start, max_iterations=200, tolerance=1e-10, pairs=None):
    """Gauss-Newton on the inner-product condition from ``start``; returns an InnerProductSolution.

    ``object_xyz`` (n, 3) and ``start`` (3,) are in one Cartesian frame; ``rays`` (n, 3) are unit image
    rays in the camera frame. ``start`` may also be (k, 3): then a list of k solutions. A step that
    increases sum(F^2) is halved (at most MAX_HALVINGS times), which leaves the paper's iteration
    unchanged wherever it already descends.
    """
    starts = np.asarray(start, dtype=float)
    i, j = pairs if pairs is not None else point_pairs(len(object_xyz))
    points_a, points_b = object_xyz[i], object_xyz[j]
    cos_theta = np.einsum("ij,ij->i", rays[i], rays[j])
    arguments = (object_xyz, points_a, points_b, cos_theta, max_iterations, tolerance)
    if starts.ndim == 1:
        return _gauss_newton(starts.copy(), *arguments)
    starts = starts.reshape(-1, 3)
    n = len(object_xyz)
    if len(starts) > 1 and n <= ALL_PAIRS_UP_TO and len(i) == n * (n - 1) // 2:
        # Every pair, from several starts (few GCPs: resect tries many): the same iteration for all starts at
        # once, as arrays over the starts (.batched).
        from .batched import inner_product_many

        many = inner_product_many(np.broadcast_to(object_xyz, (len(starts),) + object_xyz.shape),
                                  np.broadcast_to(rays, (len(starts),) + rays.shape), starts,
                                  np.ones((len(starts), n), bool), max_iterations, tolerance)
        return [InnerProductSolution(many.positions[k], many.histories[k], int(many.iterations[k]),
                                     bool(many.converged[k]), many.stops[k]) for k in range(len(starts))]
    return [_gauss_newton(s.copy(), *arguments) for s in starts]


def _gauss_newton(position, object_xyz, points_a, points_b, cos_theta, max_iterations, tolerance):
    points_sum = points_a + points_b
    residual, jacobian = pair_residuals(position, points_a, points_b, cos_theta, points_sum=points_sum)
    cost = _sum_of_squares(residual)
    history = [_mean_abs(residual)]
    converged = False
    stop = f"iteration limit ({max_iterations})"
    iterations = 0
    for _ in range(max_iterations):
        # The paper's eq. 5: delta = (J^T J)^-1 J^T B with B = -F.
        normal = np.einsum("mi,mj->ij", jacobian, jacobian)  # einsum: no threaded BLAS (see refine)
        try:
            # LAPACK's solve, as the arrays over many photos take it (.batched): the stop tests near convergence
            # are decided at rounding level, and both must decide them alike.
            step = np.linalg.solve(normal + (1e-14 * normal.trace()) * _IDENTITY,
                                   -np.einsum("mi,m->i", jacobian, residual))
        except np.linalg.LinAlgError:
            stop = "singular normal equations"
            break
        for _ in range(MAX_HALVINGS):
            trial = position + step
            trial_residual, trial_jacobian = pair_residuals(trial, points_a, points_b, cos_theta, points_sum=points_sum)
            trial_cost = _sum_of_squares(trial_residual)
            if trial_cost <= cost or not math.isfinite(cost):
                break
            step = step / 2
        else:
            # No descent along the Gauss-Newton direction even after all halvings: stationary to working
            # precision (that direction descends wherever the gradient is not zero).
            converged = True
            stop = "stationary: no descent left along the Gauss-Newton step"
            break
        decrease = (cost - trial_cost) / max(cost, 1e-300)
        position, residual, jacobian, cost = trial, trial_residual, trial_jacobian, trial_cost
        iterations += 1
        history.append(_mean_abs(residual))
        # Stop on a negligible step (converged), or when sum(F^2) no longer falls appreciably (stopped: with
        # noisy rays F cannot reach zero, and the refinement that follows finishes the job).
        if np.sqrt(step @ step) <= tolerance * (1.0 + np.sqrt(position @ position)):
            converged = True
            stop = "negligible step"
            break
        if decrease < RELATIVE_DECREASE:
            stop = f"sum(F^2) fell by less than {RELATIVE_DECREASE:g} of itself in an iteration"
            break
    # A residual at rounding level is convergence too.
    if not converged and history[-1] <= 1e-10 * np.mean(np.sum((object_xyz - position) ** 2, axis=1)):
        converged, stop = True, "F at rounding level"
    return InnerProductSolution(position, history, iterations, bool(converged and np.all(np.isfinite(position))),
                                stop)


def _mean_abs(values):
    """mean(|values|) of a vector, as a float (the history's entry)."""
    return float(np.abs(values).sum()) / len(values)


def _sum_of_squares(values):
    """sum(values**2) by einsum: ``values @ values`` is BLAS's dot, which OpenBLAS spreads over its threads for
    long vectors (a thousand GCPs give some 24 000 pairs), several times slower on a shared machine."""
    return float(np.einsum("i,i->", values, values))
