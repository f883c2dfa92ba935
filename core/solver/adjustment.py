"""The resection as a surveyor's adjustment: weights, redundancy, standardised residuals, the tests.

Observations per GCP: its pixel (column, row), a-priori standard deviation ``pixel_sigma`` per axis, and,
with weighted control, its ground coordinates X, Y, Z with ``object_sigma`` (the local frame's unit). The
ground coordinates are observations of three unknowns each (the adjusted ground point), which enter only
that GCP's two pixel equations; eliminating them (the reduced normal equations, a Schur complement) leaves
each GCP's pixel residual with the cofactor matrix

    C_i = pixel_sigma_i^2 I_2 + B_i diag(object_sigma_i^2) B_i^T,     B_i = d(pixel_i)/d(X_i),

so the pose, its covariance and the tests below are those of the combined adjustment; the ground
corrections follow as ``object_sigma^2 B^T C^-1 v``. Cofactors are in pixels squared, relative to a
variance factor of one (the a-priori weights).

Per GCP, with A_i = d(pixel_i)/d(pose) and Q_xx = (sum over the fitted GCPs of A^T C^-1 A)^-1:

* the residual's cofactor Q_vv,i = C_i - A_i Q_xx A_i^T for a fitted GCP (C_i + A_i Q_xx A_i^T for one left
  out, a check point or a blunder: the prediction error);
* the redundancy number r_i = trace(Q_vv,i C_i^-1) / 2, from 0 (the GCP controls nothing of itself) to 1;
* q_i = v_i^T Q_vv,i^-1 v_i, the GCP's squared standardised residual in a-priori units;
* the test value F_i = (q_i / 2) / s_(i)^2, with s_(i)^2 the variance factor of the fit without GCP i
  (Omega - q_i) / (r - 2): the studentised deleted residual, exactly F(2, r - 2)-distributed for a good GCP
  in the linearised model whatever the a-priori scale. So the blunder test estimates the noise from the
  data (a surveyor's tau test, Pope 1976) and a camera model that leaves every GCP a few pixels off does
  not make good GCPs blunders; the global test below says that the model or the a-priori sigma is wrong.
  A left-out GCP is tested the same way against the fit without it (F(2, r)), so a GCP flagged earlier
  is taken back when it fits. The level is family-wise: the worst of n GCPs is tested, so each GCP is
  tested at ``BLUNDER_ALPHA / n`` (Bonferroni, as in Pope's and Lund's outlier tests), and a photo of good
  GCPs loses one with a probability of at most ``BLUNDER_ALPHA``.

The global test: Omega = sum over the fitted GCPs of v^T C^-1 v is chi-square with r = 2 n - 6 degrees of
freedom when the a-priori sigmas are right; the variance factor Omega / r is tested against its two-sided
bounds at ``GLOBAL_CONFIDENCE``.
"""

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.special import chdtri, fdtri

# Family-wise significance level of the blunder test: the chance that a photo of good GCPs loses one.
BLUNDER_ALPHA = 0.001
# Two-sided confidence of the global test of the variance factor.
GLOBAL_CONFIDENCE = 0.95
# No pixel is measured better than this (pixels): the test's noise estimate does not fall below it, so
# rounding in noise-free data does not make blunders.
SIGMA_FLOOR_PX = 1e-3


def cofactors(jacobian, pixel_sigma, object_sigma=None):
    """C_i (n, 2, 2) in pixels squared from the projection Jacobian (n, 2, 6) over (camera centre, rotation),
    the per-axis pixel sigma (n,) and the ground sigma (n, 3) or None (control taken as exact)."""
    n = len(jacobian)
    cofactor = np.zeros((n, 2, 2))
    cofactor[:, 0, 0] = cofactor[:, 1, 1] = np.asarray(pixel_sigma, dtype=float) ** 2
    if object_sigma is not None:
        ground = -jacobian[:, :, :3]  # the pixel moves with the point as against the camera centre
        cofactor += np.einsum("nak,nk,nbk->nab", ground, np.asarray(object_sigma, dtype=float) ** 2, ground)
    return cofactor


def inverse_2x2(matrices):
    """Inverses of (n, 2, 2) matrices, in closed form (no per-matrix LAPACK call)."""
    a, b = matrices[:, 0, 0], matrices[:, 0, 1]
    c, d = matrices[:, 1, 0], matrices[:, 1, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = 1.0 / (a * d - b * c)
    inverse = np.empty_like(matrices)
    inverse[:, 0, 0], inverse[:, 0, 1] = d * scale, -b * scale
    inverse[:, 1, 0], inverse[:, 1, 1] = -c * scale, a * scale
    return inverse


@lru_cache(maxsize=1024)
def global_bounds(dof, confidence=GLOBAL_CONFIDENCE):
    """(lower, upper) bounds of the variance factor Omega / dof at the two-sided ``confidence``."""
    tail = (1.0 - confidence) / 2.0
    return float(chdtri(dof, 1.0 - tail)) / dof, float(chdtri(dof, tail)) / dof


@lru_cache(maxsize=4096)
def blunder_critical(dof, alpha=BLUNDER_ALPHA):
    """Critical value of F(2, dof) at ``alpha``."""
    return float(fdtri(2, dof, 1.0 - alpha)) if dof > 0 else float("nan")


@dataclass
class Adjustment:
    """Statistics of one fit. Arrays are per GCP (n,); ``fitted`` marks the GCPs the pose was fitted on.

    ``covariance_a_priori`` (6, 6) over (camera centre, rotation in the camera frame) is (A^T C^-1 A)^-1,
    the precision the a-priori sigmas promise; multiply by ``variance_factor`` for the a-posteriori one.
    """

    fitted: np.ndarray
    dof: int
    omega: float
    variance_factor: float
    global_bounds: tuple
    covariance_a_priori: np.ndarray
    residual_cofactor: np.ndarray  # (n, 2, 2) Q_vv (fitted) or the prediction cofactor (left out)
    redundancy: np.ndarray  # (n,) NaN for GCPs left out
    q: np.ndarray  # (n,) squared standardised residual in a-priori units
    test_value: np.ndarray  # (n,) F_i; NaN where it cannot be computed
    critical_value: np.ndarray  # (n,) F(2, dof_i) at BLUNDER_ALPHA
    ground_correction: np.ndarray  # (n, 3) object-space corrections (weighted control), zeros otherwise

    @property
    def failing(self):
        """(n,) True where the GCP fails the blunder test."""
        with np.errstate(invalid="ignore"):
            return self.test_value > self.critical_value

    @property
    def global_passed(self):
        low, high = self.global_bounds
        return bool(low <= self.variance_factor <= high) if np.isfinite(self.variance_factor) else None

    @property
    def global_too_large(self):
        return bool(np.isfinite(self.variance_factor) and self.variance_factor > self.global_bounds[1])


def assess(jacobian, residuals_px, cofactor, fitted, object_sigma=None, alpha=BLUNDER_ALPHA, position_jacobian=None,
           prior=None, unknowns=6):
    """The :class:`Adjustment` of a fit: ``jacobian`` (n, 2, p) over the unknowns (the pose's six unless
    ``unknowns`` says otherwise) and ``residuals_px`` (n, 2) at the fitted pose for every GCP (finite rows only
    are assessed), ``cofactor`` (n, 2, 2) from :func:`cofactors`, ``fitted`` (n,) bool. ``position_jacobian``
    (n, 2, 3) d(pixel)/d(camera centre) when it is not the first three columns of ``jacobian``; ``prior`` is
    (normal (p, p), Omega, count) of further observations of the unknowns (priors on the pose), whose normal
    matrix, weighted squares and number join the fit's."""
    n = len(residuals_px)
    fitted = np.asarray(fitted, dtype=bool)
    if np.isfinite(residuals_px).all() and np.isfinite(jacobian).all():
        finite = np.ones(n, dtype=bool)  # the usual case, without the reductions per row
    else:
        finite = np.all(np.isfinite(residuals_px), axis=1) & np.all(np.isfinite(jacobian), axis=(1, 2))
    weight = inverse_2x2(cofactor)
    use = fitted & finite
    rows = slice(None) if use.all() else use  # the GCPs fitted and finite (most often all of them)
    weighted_jacobian = np.einsum("nab,nbk->nak", weight[rows], jacobian[rows])
    normal = np.einsum("nai,naj->ij", jacobian[rows], weighted_jacobian)
    if prior is not None:
        normal = normal + prior[0]
    try:
        covariance = np.linalg.inv(normal)
    except np.linalg.LinAlgError:
        covariance = np.full((unknowns, unknowns), np.inf)
    all_finite = finite.all()
    residuals = residuals_px if all_finite else np.where(finite[:, None], residuals_px, 0.0)
    jacobian = jacobian if all_finite else np.where(finite[:, None, None], jacobian, 0.0)
    projected = np.einsum("nai,ij,nbj->nab", jacobian, covariance, jacobian)
    sign = np.where(fitted, -1.0, 1.0)[:, None, None]
    residual_cofactor = cofactor + sign * projected
    q = np.einsum("na,nab,nb->n", residuals, inverse_2x2(residual_cofactor), residuals)
    omega = float(np.sum(np.einsum("na,nab,nb->n", residuals[rows], weight[rows], residuals[rows])))
    dof = 2 * int(use.sum()) - unknowns
    if prior is not None:
        omega, dof = omega + prior[1], dof + prior[2]
    variance_factor = omega / dof if dof > 0 else float("nan")
    if isinstance(rows, slice):
        redundancy = np.einsum("nab,nba->n", residual_cofactor, weight) / 2.0
    else:
        redundancy = np.full(n, np.nan)
        redundancy[rows] = np.einsum("nab,nba->n", residual_cofactor[rows], weight[rows]) / 2.0
    # Variance factor without GCP i: Omega - q_i over dof - 2 for a fitted GCP; the fit itself for one left out.
    deleted_dof = np.where(fitted, dof - 2, dof)
    deleted_omega = np.where(fitted, omega - q, omega)
    floor = (SIGMA_FLOOR_PX**2) * (weight[:, 0, 0] + weight[:, 1, 1]) / 2.0  # the floor in a-priori units
    with np.errstate(divide="ignore", invalid="ignore"):
        deleted_factor = np.maximum(deleted_omega / deleted_dof, floor)
        test_value = np.where((deleted_dof > 0) & finite, (q / 2.0) / deleted_factor, np.nan)
    per_gcp = alpha / max(int(finite.sum()), 1)
    critical = np.where(fitted, blunder_critical(dof - 2, per_gcp) if dof > 2 else np.nan,
                        blunder_critical(dof, per_gcp) if dof > 0 else np.nan)
    correction = np.zeros((n, 3))
    if object_sigma is not None:
        # Adjusted minus observed ground point: Sigma_X B^T C^-1 v with B = -A_position.
        ground = -(jacobian[:, :, :3] if position_jacobian is None else np.where(
            finite[:, None, None], position_jacobian, 0.0))
        correction = np.asarray(object_sigma, dtype=float) ** 2 * np.einsum(
            "nak,nab,nb->nk", ground, weight, residuals)
        correction[~finite | ~fitted] = 0.0
    return Adjustment(fitted, dof, omega, variance_factor, global_bounds(dof) if dof > 0 else (np.nan, np.nan),
                      covariance, residual_cofactor, redundancy, q, test_value, critical, correction)


def truncation_factor(critical_f, dof):
    """E[q | q below the test's cut] / E[q] for a good GCP: the share of the variance left after the test cuts
    the tail; dividing the variance factor by it undoes the bias low of testing (chi-square 2 approximation,
    cut at 2 F_crit)."""
    if not np.isfinite(critical_f):
        return 1.0
    cut = 2.0 * critical_f
    tail = np.exp(-cut / 2.0)
    return float(1.0 - (cut / 2.0) * tail / (1.0 - tail))
