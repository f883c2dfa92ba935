"""Single-photo resection: the camera's position and attitude from three or more control points.

Pipeline (all in a frame centred on the control and scaled by its RMS radius, so map-sized coordinates
are as well conditioned as small ones):

1. Position from the inner-product condition (:mod:`.inner_product`), from the user's hint, then from
   starts on either side of the control's best-fit plane; with few GCPs or a loose fit also from the
   positions of the three-point poses of a well-spread triple and more directions. No initial value is
   needed.
2. Attitude in closed form (:func:`.attitude.closed_form_attitude`) or, on request, by the paper's
   collinearity least squares from initial angles.
3. Mirror roots are rejected: a candidate must put every point in front of the camera.
4. Joint maximum-likelihood refinement of all six parameters on the pixel residuals (:mod:`.refine`),
   with sigma0 and the covariance; the candidate with the lowest reprojection error wins.
5. With ``robust=True``, consensus over three-point samples first flags the blunders (:mod:`.robust`).
"""

import math
from dataclasses import dataclass, field, replace
from typing import List, Optional

import numpy as np

from .attitude import closed_form_attitude, collinearity_attitude
from ..checks import IDENTICAL_OBJECT_FRACTION, identical_points
from ..errors import (
    ConvergenceError,
    DegenerateGeometryError,
    DuplicatePointError,
    InputError,
    NoValidSolutionError,
    TooFewPointsError,
    listing,
)
from . import plausibility
from .adjustment import BLUNDER_ALPHA, GLOBAL_CONFIDENCE, truncation_factor
from .inner_product import point_pairs, solve_position
from .p3p import p3p
from .refine import camera_pixels, project_points, refine_pose
from .robust import MIN_POINTS, assess_all, consensus, snoop
from ..rotation import opk_jacobian_rad, opk_to_world_to_camera, world_to_camera_to_opk

START_DISTANCE = 3.0  # default starts: this many RMS control radii from the control, on either side
# Beyond this many GCPs the inner-product stage (which only has to land in the right basin) runs on a
# seeded sample of them; the refinement always uses all.
INNER_PRODUCT_POINTS = 2000
# With fewer GCPs than this, or a best fit looser than this RMSE (the robust threshold's floor, as a
# fraction of the image diagonal), the solver also tries the starts it otherwise saves.
FEW_POINTS = 8
ONE_MORE_LOOK_FRACTION = 0.005
# Beyond this |phi| (degrees) omega and kappa are near their singularity (gimbal lock): their standard
# deviations grow as 1 / cos(phi) and say little; the rotation angles about the camera's axes do not.
NEAR_GIMBAL_LOCK_DEG = 80.0
# Nearest depth a GCP may have, in RMS control radii (the local frame's unit).
MIN_DEPTH = 1e-3
PARAMETERS = ("X", "Y", "Z", "omega", "phi", "kappa")
CAMERA_AXES = ("x_right", "y_down", "z_forward")


@dataclass
class PoseSolution:
    """One pose that fits the control (several when n = 3)."""

    position: np.ndarray
    rotation: np.ndarray
    opk_deg: np.ndarray
    rmse_px: float


@dataclass
class ResectionResult:
    """The pose, in the frame of the input points, and the adjustment's statistics.

    ``rotation`` is world->camera (camera x right, y down, z forward): ``x_cam = rotation @ (X - position)``.
    ``opk_deg`` is PATB omega, phi, kappa in degrees (see :mod:`.rotation`). ``residuals_px`` are observed
    minus projected pixels for every point; ``rmse_px`` = sqrt(mean(dx^2 + dy^2)) over the inliers.
    ``variance_factor`` is sum(v^T C^-1 v) / dof over the inliers (C each GCP's cofactor from its pixel and
    ground sigmas, see :mod:`.adjustment`; 1 when the a-priori sigmas are right) and ``sigma0_px`` =
    sqrt(variance_factor) times the (median) a-priori pixel sigma: with equal weights and exact control,
    sqrt(sum(dx^2 + dy^2) / (2 n - 6)). ``global_bounds`` are the variance factor's two-sided bounds at
    ``global_confidence``. ``covariance`` is 6x6 over X, Y, Z (object units) and omega, phi, kappa (radians),
    from the a-priori weights when the global test passes and scaled by the variance factor when it does not
    (``covariance_basis`` says which); ``std`` its square-root diagonal and ``rotation_std_rad`` the
    standard deviations of the rotation about the camera's own axes (x right, y down, z forward), free of
    the Euler angles' singularity at phi = +-90 degrees. Per GCP: ``redundancy`` (0..1, NaN when left out),
    ``standardised_residuals`` (n, 2; per axis over its a-posteriori standard deviation), ``test_values``
    and ``critical_values`` of the blunder test (F(2, dof), :mod:`.adjustment`), ``decisions`` ("inlier",
    "blunder", "suspect": fails the test but kept as robust estimation was off, "not tested": too little
    redundancy), ``ground_corrections`` (n, 3; adjusted minus given ground point, object units, with
    weighted control). ``history`` is the mean |F| of the inner-product condition per iteration (object
    units squared), as the paper plots it; ``inner_product_converged`` whether that stage converged rather
    than merely stopped (``inner_product_stop`` says why it stopped).
    """

    position: np.ndarray
    rotation: np.ndarray
    opk_deg: np.ndarray
    residuals_px: np.ndarray
    rmse_px: float
    sigma0_px: float
    covariance: np.ndarray
    std: np.ndarray
    inliers: np.ndarray
    iterations: int
    history: List[float]
    refine_iterations: int = 0
    threshold_px: Optional[float] = None
    solutions: List[PoseSolution] = field(default_factory=list)
    ambiguous: bool = False
    warnings: List[str] = field(default_factory=list)
    ids: List[str] = field(default_factory=list)
    variance_factor: float = float("nan")
    dof: int = 0
    global_bounds: tuple = (float("nan"), float("nan"))
    global_confidence: float = GLOBAL_CONFIDENCE
    blunder_alpha: float = BLUNDER_ALPHA
    covariance_basis: str = "a posteriori"
    rotation_std_rad: np.ndarray = None
    pixel_sigma_px: np.ndarray = None
    object_sigma: Optional[np.ndarray] = None
    redundancy: np.ndarray = None
    standardised_residuals: np.ndarray = None
    test_values: np.ndarray = None
    critical_values: np.ndarray = None
    decisions: List[str] = field(default_factory=list)
    ground_corrections: np.ndarray = None
    inner_product_converged: bool = True
    inner_product_stop: str = ""
    # With self-calibration or priors (:mod:`.calibrate`): the adjusted camera, and what was estimated, how
    # well, why, and how far the pose lands from the priors.
    camera: Optional[object] = None
    calibration: Optional[dict] = None

    @property
    def n_inliers(self):
        return int(np.sum(self.inliers))

    @property
    def blunders(self):
        """Ids of the points flagged as blunders."""
        return [i for i, ok in zip(self.ids, self.inliers) if not ok]

    @property
    def global_test_passed(self):
        low, high = self.global_bounds
        return bool(low <= self.variance_factor <= high) if np.isfinite(self.variance_factor) else None

    def to_dict(self):
        """A JSON-ready summary (lists and floats)."""
        return {
            "position": self.position.tolist(),
            "rotation": self.rotation.tolist(),
            "opk_deg": self.opk_deg.tolist(),
            "std": dict(zip(PARAMETERS, self.std.tolist())),
            "rotation_std_rad": None if self.rotation_std_rad is None
            else dict(zip(CAMERA_AXES, np.asarray(self.rotation_std_rad).tolist())),
            "rmse_px": self.rmse_px,
            "sigma0_px": self.sigma0_px,
            "variance_factor": self.variance_factor,
            "dof": self.dof,
            "global_bounds": list(self.global_bounds),
            "global_test_passed": self.global_test_passed,
            "covariance_basis": self.covariance_basis,
            "n_points": len(self.inliers),
            "n_inliers": self.n_inliers,
            "threshold_px": self.threshold_px,
            "iterations": self.iterations,
            "history": list(self.history),
            "inner_product_converged": self.inner_product_converged,
            "ambiguous": self.ambiguous,
            "solutions": [
                {"position": s.position.tolist(), "opk_deg": s.opk_deg.tolist(), "rmse_px": s.rmse_px}
                for s in self.solutions
            ],
            "points": [
                {"id": i, "residual_px": r.tolist(), "inlier": bool(ok), "decision": d}
                for i, r, ok, d in zip(self.ids, self.residuals_px, self.inliers, self.decisions)
            ],
            "warnings": list(self.warnings),
        }


class _ControlFrame:
    """Centred and scaled coordinates: local = (X - centroid) / scale."""

    def __init__(self, object_xyz):
        self.centroid = object_xyz.mean(axis=0)
        self.scale = float(np.sqrt(np.mean(np.sum((object_xyz - self.centroid) ** 2, axis=1))))

    def to_local(self, xyz):
        return (np.asarray(xyz, dtype=float) - self.centroid) / self.scale

    def from_local(self, xyz):
        return np.asarray(xyz) * self.scale + self.centroid


def _names(ids, rows):
    return listing(f"{ids[r]!r}" for r in rows)


def _coincidence_message(ids, pixel_xy, rows, shared):
    """GCPs of ``rows`` that share a ground point (``shared`` 'ground point') or a pixel ('pixel') and differ in
    the other, in the words of the file: one id listed twice, or several ids, with their pixels."""
    pixels = [f"({pixel_xy[r, 0]:.1f}, {pixel_xy[r, 1]:.1f})" for r in rows]
    if len({ids[r] for r in rows}) == 1:
        what = ("with the same ground coordinates at different pixels" if shared == "ground point"
                else "on one pixel with different ground coordinates")
        where = listing(pixels[:-1]) + f" and {pixels[-1]}" if shared == "ground point" else pixels[0]
        return (f"GCP {ids[rows[0]]!r} is listed {len(rows)} times {what}, {where}: at most one of them can be "
                "right.")
    if shared == "ground point":
        named = listing(f"{ids[r]!r} at {pixel}" for r, pixel in zip(rows, pixels))
        return f"GCPs {named} are the same ground point at different pixels: at most one of them can be right."
    return (f"GCPs {_names(ids, rows)} are different ground points on one pixel, {pixels[0]}: at most one of them "
            "can be right.")


def _validate(object_xyz, pixel_xy, ids, robust):
    object_xyz = np.asarray(object_xyz, dtype=float)
    pixel_xy = np.asarray(pixel_xy, dtype=float)
    if object_xyz.ndim != 2 or object_xyz.shape[1] != 3:
        raise InputError(f"object_xyz must be an (n, 3) array of X, Y, Z; got shape {object_xyz.shape}.")
    if pixel_xy.shape != (len(object_xyz), 2):
        raise InputError(
            f"pixel_xy must be an (n, 2) array of column, row matching the {len(object_xyz)} object points; "
            f"got shape {pixel_xy.shape}."
        )
    n = len(object_xyz)
    ids = [str(i) for i in (ids if ids is not None else range(1, n + 1))]
    if len(ids) != n:
        raise InputError(f"{len(ids)} ids for {n} points.")
    if not (np.isfinite(object_xyz).all() and np.isfinite(pixel_xy).all()):
        bad = np.flatnonzero(~(np.all(np.isfinite(object_xyz), axis=1) & np.all(np.isfinite(pixel_xy), axis=1)))
        raise InputError(
            f"GCP {_names(ids, bad)}: coordinates must be finite numbers (NaN or inf found); "
            "fix or remove these points (a missing height can come from a DEM)."
        )
    if n < 3:
        raise TooFewPointsError(f"{n} GCP(s) given; at least 3 are needed (4 or more for a unique pose).")
    warnings = []
    spread = np.max(np.abs(object_xyz - object_xyz[0]))
    if spread <= IDENTICAL_OBJECT_FRACTION * max(1.0, float(np.max(np.abs(object_xyz)))):
        raise DegenerateGeometryError(
            f"All {n} GCPs are at one point (the same object coordinates): one point's coordinates copied to "
            "every row? Give each GCP its own coordinates."
        )
    same_point, same_object, same_pixel = identical_points(object_xyz, pixel_xy)
    for rows in same_point:
        if len({ids[r] for r in rows}) == 1:
            raise DuplicatePointError(f"GCP {ids[rows[0]]!r} is listed {len(rows)} times with the same coordinates "
                                      "and pixel: remove the copies.")
        raise DuplicatePointError(
            f"GCPs {_names(ids, rows)} are the same point twice (same coordinates and pixel): remove the duplicates."
        )
    for shared, groups in (("ground point", same_object), ("pixel", same_pixel)):
        for rows in groups:
            message = _coincidence_message(ids, pixel_xy, rows, shared)
            if not robust:
                raise DuplicatePointError(message + " Remove the wrong one, or use robust estimation to flag it.")
            warnings.append(message + " Robust estimation decides which.")
    centred = object_xyz - object_xyz.mean(axis=0)
    singular = np.linalg.svd(centred, compute_uv=False)
    if singular[1] <= 1e-9 * max(singular[0], 1e-300):
        raise DegenerateGeometryError(
            f"The {n} GCPs lie on one line: a pose cannot be fixed from collinear control. "
            "Add GCPs off that line."
        )
    return object_xyz, pixel_xy, ids, warnings


def _principal_axes(xyz):
    """Unit axes (rows) of the control's spread, largest first; the last is the best-fit plane's normal."""
    centred = xyz - xyz.mean(axis=0)
    # By einsum as resect_many's arrays take it (BLAS's product may round otherwise, and the start with it).
    _, axes = np.linalg.eigh(np.einsum("ni,nj->ij", centred, centred))
    return axes.T[::-1]


def _default_starts(local_xyz):
    """Starts on either side of the best-fit plane of the control (local frame), the upper side first."""
    normal = _principal_axes(local_xyz)[2]
    normal = normal if normal[2] >= 0 else -normal
    return [START_DISTANCE * normal, -START_DISTANCE * normal]


def _fallback_starts(local_xyz):
    """More directions, for when neither side of the control plane gave a valid pose."""
    axes = _principal_axes(local_xyz)
    directions = np.concatenate([axes, -axes, (axes[0] + axes[2])[None], (axes[1] + axes[2])[None],
                                 -(axes[0] + axes[2])[None], -(axes[1] + axes[2])[None]])
    directions = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    return [d * distance for distance in (2.0, START_DISTANCE) for d in directions]


@dataclass(frozen=True)
class _Options:
    attitude: str = "closed-form"
    initial_opk_deg: object = None
    max_iterations: int = 200
    pixel_sigma: object = None  # (n,) for the refinement; None: equal weights
    object_sigma: object = None  # (n, 3) in the local frame's unit; None: exact control


@dataclass
class _Candidate:
    fit: object
    history: list
    iterations: int
    converged: bool
    stop: str = ""


def _candidates_from_starts(local_xyz, pixel_xy, rays, camera, starts, options, pairs, earlier=None):
    """Inner product from each start, attitude, mirror-root rejection, then refinement of the promising.

    ``earlier`` is a list of (root, initial cost) that the rounds of starts before this one found, with every
    point in front (this round's are appended): a root found before is not refined again (its pose is
    among the candidates already, first, so it wins a tie anyway), and a root is a mirror root by the best
    initial fit of every round so far."""
    earlier = [] if earlier is None else earlier
    found = []
    sample = slice(None)
    if len(local_xyz) > INNER_PRODUCT_POINTS:
        sample = np.sort(np.random.default_rng(0).choice(len(local_xyz), INNER_PRODUCT_POINTS, replace=False))
        pairs = point_pairs(INNER_PRODUCT_POINTS)
    roots = [root for root, _ in earlier]
    solutions = solve_position(local_xyz[sample], rays[sample], np.array(starts), pairs=pairs,
                               max_iterations=options.max_iterations)
    if options.attitude == "closed-form" and len(solutions) > 1:
        # Many starts (few GCPs): every root's attitude, projection and initial fit as arrays over the roots.
        poses = _closed_form_poses(local_xyz, pixel_xy, rays, camera, [s.position for s in solutions], sample)
    else:
        poses = (_pose_of_root(local_xyz, pixel_xy, rays, camera, s.position, sample, options) for s in solutions)
    for solution, (rotation, in_front, cost) in zip(solutions, poses):
        if not np.all(np.isfinite(solution.position)):
            continue
        if roots and np.sqrt(np.min(np.sum((np.array(roots) - solution.position) ** 2, axis=1))) < 1e-3:
            continue  # the same root from another start (the refinement would take both to one pose)
        if not in_front:
            continue  # a point behind the camera, or the camera on a point
        found.append((solution, rotation, cost))
        roots.append(solution.position)
    if not found:
        return []
    # A mirror root fits the image much worse before refinement; refining it is wasted work.
    best_initial = min(cost for _, _, cost in found + [(None, None, cost) for _, cost in earlier])
    earlier.extend((solution.position, cost) for solution, _, cost in found)
    candidates = []
    for solution, rotation, cost in found:
        if cost > 10 * best_initial + 1e-18:
            continue
        fit = refine_pose(local_xyz, pixel_xy, camera, solution.position, rotation,
                          max_iterations=options.max_iterations, pixel_sigma=options.pixel_sigma,
                          object_sigma=options.object_sigma)
        if np.isfinite(fit.cost) and _in_front(fit.camera_xyz):
            candidates.append(_Candidate(fit, solution.history, solution.iterations, solution.converged,
                                         solution.stop))
    return candidates


def _pose_of_root(local_xyz, pixel_xy, rays, camera, position, sample, options):
    """(world_to_camera, every point in front, initial squared pixel error) at an inner-product root; the
    rotation is None for a root that is not finite."""
    if not np.all(np.isfinite(position)):
        return None, False, np.inf
    rotation = closed_form_attitude(position, local_xyz[sample], rays[sample])
    if options.attitude == "collinearity":
        initial = opk_to_world_to_camera(options.initial_opk_deg if options.initial_opk_deg is not None
                                         else (0.0, 0.0, 0.0))
        rotation = collinearity_attitude(position, local_xyz[sample], pixel_xy[sample], camera, initial,
                                         max_iterations=options.max_iterations)
    projected, camera_xyz = project_points(local_xyz, camera, position, rotation)
    return rotation, _in_front(camera_xyz), float(np.sum((pixel_xy - projected) ** 2))


def _closed_form_poses(local_xyz, pixel_xy, rays, camera, positions, sample):
    """:func:`_pose_of_root` of several roots with the closed-form attitude, as arrays over the roots."""
    positions = np.array(positions)
    finite = np.all(np.isfinite(positions), axis=1)
    poses = [(None, False, np.inf)] * len(positions)
    if not finite.any():
        return poses
    rows = np.flatnonzero(finite)
    rotations = closed_form_attitude(positions[rows][:, None], local_xyz[sample], rays[sample])
    camera_xyz = (local_xyz - positions[rows][:, None]) @ np.swapaxes(rotations, -1, -2)
    in_front = np.all(camera_xyz[..., 2] > MIN_DEPTH, axis=1)
    costs = np.sum((pixel_xy - camera_pixels(camera_xyz, camera)) ** 2, axis=(1, 2))
    for k, row in enumerate(rows):
        poses[row] = (rotations[k], bool(in_front[k]), float(costs[k]))
    return poses


def _in_front(camera_xyz):
    """Every point in front of the camera, none at the camera itself: a camera on a GCP satisfies every
    angle through that GCP (F = 0 for all its pairs) and sees it at any pixel, a spurious root."""
    return bool(np.all(camera_xyz[:, 2] > MIN_DEPTH))


def _best(candidates):
    """The candidate with the least cost; among equal costs (the same root reached from several starts) the
    first, i.e. the hint's: a hint breaks ties, it never beats a better fit."""
    costs = np.array([c.fit.score for c in candidates])
    return candidates[int(np.flatnonzero(costs <= costs.min() * (1 + 1e-9) + 1e-18)[0])]


def _covariance(fit, adjustment, scale):
    """6x6 covariance over X, Y, Z (object units) and omega, phi, kappa (radians), the standard deviations of
    the rotation about the camera axes (radians), and the basis ("a priori" or "a posteriori")."""
    local_covariance = adjustment.covariance_a_priori
    basis = "a priori"
    if not adjustment.global_passed:
        # The residuals do not fit the a-priori sigmas: the honest spread is the one the data show.
        local_covariance = local_covariance * adjustment.variance_factor
        basis = "a posteriori"
    rotation_std = np.sqrt(np.maximum(local_covariance.diagonal()[3:], 0.0))
    transform = np.diag([scale, scale, scale, 0.0, 0.0, 0.0])
    transform[3:, 3:] = opk_jacobian_rad(fit.world_to_camera)
    return transform @ local_covariance @ transform.T, rotation_std, basis


def _check_rays(rays, pixel_xy, camera):
    """Refuse image rays that all lie in one plane: the camera is in the plane of (planar) control, or,
    when the pixels themselves spread over the photo, a focal length far too long or too short made them so."""
    singular = np.linalg.svd(rays, compute_uv=False)
    if len(rays) >= 4 and singular[2] <= 1e-6 * singular[0]:
        offsets = pixel_xy - [camera.cx, camera.cy]
        spread = np.linalg.svd(offsets - offsets.mean(axis=0), compute_uv=False)
        if spread[1] > 1e-3 * spread[0]:
            radius = float(np.max(np.linalg.norm(offsets, axis=1)))
            too = "long" if camera.focal_px > radius else "short"
            raise DegenerateGeometryError(
                f"The focal length, {camera.focal_px:.4g} px, is far too {too} for GCPs up to {radius:.0f} px from "
                f"the principal point: their image rays are all {'parallel' if too == 'long' else 'nearly in the image plane'} "
                "to within the precision of the arithmetic. Check the focal length and its unit (pixels; or mm "
                "with the pixel size in mm)."
            )
        raise DegenerateGeometryError(
            f"The {len(rays)} GCPs lie on one straight line in the photo: the camera is in the plane of the "
            "control, which cannot fix a pose. Add GCPs off that line in the photo."
        )




def resect(object_xyz, pixel_xy, camera, robust=False, threshold_px=None, initial_position=None, ids=None,
           attitude="closed-form", initial_opk_deg=None, seed=0, max_iterations=200, pixel_sigma_px=1.0,
           object_sigma=None, calibrate=None, camera_position=None, position_std=None, attitude_deg=None,
           attitude_std_deg=None):
    """Exterior orientation of one photo from n >= 3 control points.

    ``object_xyz``: (n, 3) Cartesian coordinates in any consistent unit (map-sized values are fine; for map
    grids use :func:`orient`, which handles the Earth's curvature). ``pixel_xy``: (n, 2) column, row in
    the GDAL convention. ``camera``: a :class:`Camera`. ``robust``: flag blunders (consensus over three-point
    samples, then data snooping by the studentised residuals; or, with ``threshold_px``, by reprojection
    distance in pixels). ``pixel_sigma_px``: the a-priori standard deviation of a pixel coordinate (per
    axis; a number or one per GCP). ``object_sigma``: None (the control is exact) or the a-priori standard
    deviations of the GCPs' X, Y, Z (object units; (3,) for all or (n, 3)), which makes the ground
    coordinates observations (weighted control). ``initial_position``: an optional hint (object
    coordinates); never needed, it only breaks ties. ``attitude``: "closed-form" (no initial angles) or
    "collinearity" (the paper's eq. 6-7 from ``initial_opk_deg``, default 0, 0, 0). ``ids`` name the points
    in messages. ``max_iterations`` caps each iteration (the inner product per start, the attitude, the
    refinement).

    Self-calibration and priors (:mod:`.calibrate`): ``calibrate`` names camera parameters to estimate with the
    pose (``"f"``, ``"f,k1"``, ``"f,k1,k2"``, ``"f,cx,cy"``, ``"f,cx,cy,k1,k2"``, any comma-separated list of
    f, cx, cy, k1, k2, k3, p1, p2) or ``"auto"`` (the nested models compared by an information criterion);
    ``camera.focal_px`` may then be None. ``camera_position`` (object coordinates) with ``position_std``
    (object units; None: held fixed) and ``attitude_deg`` (omega, phi, kappa) with ``attitude_std_deg``
    (None: held fixed) make a known pose part of the adjustment. The result then carries ``camera`` (the
    adjusted camera) and ``calibration``.

    Returns a :class:`ResectionResult`; raises a :class:`ResectionError` subclass naming the culprit when
    the input cannot give a pose. With three points every valid pose is listed in ``solutions`` and
    ``ambiguous`` is set when there is more than one.
    """
    if (calibrate is not None or camera_position is not None or attitude_deg is not None or position_std is not None
            or attitude_std_deg is not None or not camera.has_focal):
        from .calibrate import make_priors, resect_calibrated

        return resect_calibrated(object_xyz, pixel_xy, camera, calibrate,
                                 make_priors(camera_position, position_std, attitude_deg, attitude_std_deg),
                                 robust=robust, threshold_px=threshold_px, initial_position=initial_position, ids=ids,
                                 seed=seed, max_iterations=max_iterations, pixel_sigma_px=pixel_sigma_px,
                                 object_sigma=object_sigma)
    arguments = dict(robust=robust, threshold_px=threshold_px, initial_position=initial_position, ids=ids,
                     attitude=attitude, initial_opk_deg=initial_opk_deg, seed=seed, max_iterations=max_iterations,
                     pixel_sigma_px=pixel_sigma_px, object_sigma=object_sigma)
    result, object_xyz, pixel_xy = _resect(object_xyz, pixel_xy, camera, **arguments)
    if len(result.inliers) > 3:
        plausibility.check(result, object_xyz, pixel_xy, camera,
                           lambda xyz, pixels: _resect(xyz, pixels, camera, **arguments)[0], robust)
    return result


def _resect(object_xyz, pixel_xy, camera, robust, threshold_px, initial_position, ids, attitude, initial_opk_deg,
            seed, max_iterations, pixel_sigma_px, object_sigma):
    """:func:`resect` without the plausibility checks: (result, object_xyz, pixel_xy) as validated."""
    problem = _prepare(object_xyz, pixel_xy, camera, robust, threshold_px, initial_position, ids, attitude,
                       initial_opk_deg, max_iterations, pixel_sigma_px, object_sigma)
    return _solve_problem(problem, camera, robust, threshold_px, seed, max_iterations)


@dataclass
class _Problem:
    """One photo's control as the solver takes it: validated, in the centred and scaled frame, with its rays
    and weights (what :func:`_prepare` makes of :func:`resect`'s arguments)."""

    object_xyz: np.ndarray
    pixel_xy: np.ndarray
    ids: list
    warnings: list
    frame: _ControlFrame
    local_xyz: np.ndarray
    rays: np.ndarray
    hint: object
    options: _Options
    weights: tuple
    uniform: bool


def _prepare(object_xyz, pixel_xy, camera, robust, threshold_px, initial_position, ids, attitude, initial_opk_deg,
             max_iterations, pixel_sigma_px, object_sigma):
    """The checks and the frame of one photo's control: a :class:`_Problem`, or the refusal raised."""
    if attitude not in ("closed-form", "collinearity"):
        raise InputError(f"attitude must be 'closed-form' or 'collinearity', got {attitude!r}.")
    if not (isinstance(max_iterations, (int, np.integer)) and max_iterations >= 1):
        raise InputError(f"max_iterations must be a whole number of at least 1, got {max_iterations!r}.")
    if threshold_px is not None and not (np.isfinite(threshold_px) and threshold_px > 0):
        raise InputError(f"threshold_px must be a positive number of pixels, got {threshold_px!r}.")
    object_xyz, pixel_xy, ids, warnings = _validate(object_xyz, pixel_xy, ids, robust)
    n = len(object_xyz)
    frame = _ControlFrame(object_xyz)
    local_xyz = frame.to_local(object_xyz)
    pixel_sigma, object_sigma_local = _weights(pixel_sigma_px, object_sigma, n, frame.scale)
    rays = camera.pixel_to_ray(pixel_xy)
    _check_rays(rays, pixel_xy, camera)
    hint = None
    if initial_position is not None:
        try:
            hint = frame.to_local(np.asarray(initial_position, dtype=float).reshape(3))
        except (TypeError, ValueError):
            hint = np.full(3, np.nan)
        if not np.all(np.isfinite(hint)):
            raise InputError(f"initial_position must be three finite numbers, got {initial_position!r}.")
    uniform = object_sigma_local is None and np.all(pixel_sigma == pixel_sigma[0])
    # Equal weights and exact control: the plain least squares, the fast path (the statistics scale it).
    options = _Options(attitude, initial_opk_deg, max_iterations,
                       None if uniform else pixel_sigma, object_sigma_local)
    weights = (pixel_sigma, object_sigma_local)
    return _Problem(object_xyz, pixel_xy, ids, warnings, frame, local_xyz, rays, hint, options, weights, bool(uniform))


def _solve_problem(problem, camera, robust, threshold_px, seed, max_iterations):
    object_xyz, pixel_xy, ids, warnings = problem.object_xyz, problem.pixel_xy, problem.ids, problem.warnings
    frame, local_xyz, rays, hint = problem.frame, problem.local_xyz, problem.rays, problem.hint
    options, weights = problem.options, problem.weights
    n = len(object_xyz)
    if n == 3:
        return (_three_points(local_xyz, pixel_xy, rays, camera, frame, hint, ids, warnings, options, weights),
                object_xyz, pixel_xy)

    inliers = np.ones(n, bool)
    consensus_pose = None
    threshold = threshold_px
    snooping = robust and threshold_px is None and n >= MIN_POINTS
    if robust and n < MIN_POINTS:
        warnings.append(f"Only {n} GCPs: too few to detect blunders (at least {MIN_POINTS}); all are used.")
    elif robust:
        inliers, threshold, consensus_pose = consensus(local_xyz, pixel_xy, rays, camera, threshold_px, seed,
                                                       pixel_sigma=_median(weights[0]))
        if inliers.sum() < 4:
            raise NoValidSolutionError(
                f"No consistent pose: at most {int(inliers.sum())} of the {n} GCPs agree within "
                f"{threshold:.3g} px. Check the GCP list (pixel or map coordinates swapped, wrong CRS, wrong "
                "photo, wrong focal length)" + (" or raise threshold_px." if threshold_px else ".")
            )
        if snooping:
            threshold = None

    if inliers.all():
        fit, chosen = _solve(local_xyz, pixel_xy, rays, camera, hint, options, consensus_pose)
    else:
        subset = replace(options, pixel_sigma=_rows(options.pixel_sigma, inliers),
                         object_sigma=_rows(options.object_sigma, inliers))
        fit, chosen = _solve(local_xyz[inliers], pixel_xy[inliers], rays[inliers], camera, hint, subset,
                             consensus_pose)
    if snooping:
        fit, inliers, residuals, adjustment = snoop(local_xyz, pixel_xy, camera, fit, inliers, weights,
                                                    max_iterations, (options.pixel_sigma, options.object_sigma))
    else:
        if robust and n >= MIN_POINTS:
            fit, inliers = _reflag_by_threshold(local_xyz, pixel_xy, camera, fit, inliers, threshold, options)
        residuals, adjustment = assess_all(local_xyz, pixel_xy, camera, fit, inliers, weights)
    return (_conclude(fit, chosen, frame, residuals, inliers, threshold, ids, warnings, adjustment, weights, snooping),
            object_xyz, pixel_xy)


def _conclude(fit, chosen, frame, residuals, inliers, threshold, ids, warnings, adjustment, weights, snooping):
    """The :class:`ResectionResult` of the final fit: the flags' warnings, the decisions, the result."""
    decisions = _flagged(adjustment, inliers, ids, warnings, tested=len(inliers) >= MIN_POINTS)
    truncation = truncation_factor(float(np.nanmax(adjustment.critical_value)), adjustment.dof) if snooping else 1.0
    return _result(fit, chosen, frame, residuals, inliers, threshold, ids, warnings, adjustment, decisions, weights,
                   truncation)


def _weights(pixel_sigma_px, object_sigma, n, scale):
    """Per-GCP pixel sigmas (n,) and ground sigmas in the local frame's unit ((n, 3) or None), checked."""
    if isinstance(pixel_sigma_px, (int, float)) and math.isfinite(pixel_sigma_px) and pixel_sigma_px > 0:
        pixel_sigma = np.full(n, float(pixel_sigma_px))  # one sigma for every GCP (the default)
        if object_sigma is None:
            return pixel_sigma, None
    pixel_sigma = np.asarray(pixel_sigma_px, dtype=float)
    if pixel_sigma.ndim > 1 or pixel_sigma.size not in (1, n) or not np.all(np.isfinite(pixel_sigma) & (pixel_sigma > 0)):
        raise InputError(f"pixel_sigma_px must be one positive number of pixels or one per GCP ({n}), "
                         f"got {pixel_sigma_px!r}.")
    pixel_sigma = np.broadcast_to(pixel_sigma.reshape(-1), (n,)).astype(float)
    if object_sigma is None:
        return pixel_sigma, None
    sigma = np.asarray(object_sigma, dtype=float)
    if sigma.shape not in ((3,), (n, 3)) or not np.all(np.isfinite(sigma) & (sigma >= 0)):
        raise InputError(f"object_sigma must be three non-negative standard deviations (X, Y, Z), for all GCPs "
                         f"or one row per GCP ({n}, 3), got shape {sigma.shape}.")
    sigma = np.broadcast_to(sigma, (n, 3)) / scale
    return pixel_sigma, (None if not np.any(sigma > 0) else sigma)


def _reflag_by_threshold(local_xyz, pixel_xy, camera, fit, inliers, threshold, options):
    """With a given threshold: the final fit may move some points across it; refit once on the new set and
    keep it if it converged (the flags always describe the set the pose was fitted on)."""
    projected, _ = project_points(local_xyz, camera, fit.position, fit.world_to_camera)
    flagged = ~(np.linalg.norm(pixel_xy - projected, axis=1) <= threshold)
    if (np.any(flagged & inliers) or np.any(~flagged & ~inliers)) and np.sum(~flagged) >= 4:
        refit = refine_pose(local_xyz[~flagged], pixel_xy[~flagged], camera, fit.position, fit.world_to_camera,
                            max_iterations=options.max_iterations, pixel_sigma=_rows(options.pixel_sigma, ~flagged),
                            object_sigma=_rows(options.object_sigma, ~flagged))
        if refit.converged:
            return refit, ~flagged
    return fit, inliers


def _rows(values, rows):
    return None if values is None else np.asarray(values)[rows]


def _flagged(adjustment, inliers, ids, warnings, tested):
    """Each GCP's decision, with the warnings that name the blunders and the suspects (added to ``warnings``)."""
    if np.sum(~inliers):
        warnings.append(f"{int(np.sum(~inliers))} blunder(s) flagged: {_names(ids, np.flatnonzero(~inliers))}.")
    decisions = _decisions(adjustment, inliers, tested)
    suspect = [i for i, d in enumerate(decisions) if d == "suspect"]
    if suspect:
        warnings.append(
            f"GCP {_names(ids, suspect)} fail{'s' if len(suspect) == 1 else ''} the blunder test (studentised "
            f"residual, {100 * BLUNDER_ALPHA:g} % level) but {'is' if len(suspect) == 1 else 'are'} kept: robust "
            "estimation is off. Check them, or turn robust estimation on to leave them out.")
    return decisions


def _decisions(adjustment, inliers, tested):
    """Each GCP's decision: "blunder" (left out), "not tested", "suspect" (fails the test) or "inlier"."""
    tested = np.isfinite(adjustment.test_value) if tested else np.zeros(len(inliers), bool)
    if inliers.all() and tested.all() and not adjustment.failing.any():
        return ["inlier"] * len(inliers)  # the usual case, without the arrays of strings
    decisions = np.where(~inliers, "blunder", np.where(~tested, "not tested",
                                                       np.where(adjustment.failing, "suspect", "inlier")))
    return decisions.tolist()


def _solve(local_xyz, pixel_xy, rays, camera, hint, options, consensus_pose):
    pairs = point_pairs(min(len(local_xyz), INNER_PRODUCT_POINTS))
    # Rounds of starts, each only if the ones before may have missed the best root: the hint; the side of
    # the control plane above it (where aerial cameras are), then the other side; last, the three-point
    # poses of a well-spread triple and more directions, so every root the control admits is within reach.
    upper, lower = _default_starts(local_xyz)
    rounds = [[hint], [upper, lower]] if hint is not None else [[upper], [lower]]
    rounds.append(lambda: _triple_starts(local_xyz, rays) + _fallback_starts(local_xyz))
    candidates, roots = [], []
    for number, starts in enumerate(rounds):
        if number and not _worth_more_starts(candidates, len(local_xyz), camera):
            break
        starts = starts() if callable(starts) else starts
        candidates += _candidates_from_starts(local_xyz, pixel_xy, rays, camera, starts, options, pairs, roots)
    if consensus_pose is not None:
        # Last, so that an inner-product candidate reaching the same optimum wins the tie and brings its
        # history.
        fit = refine_pose(local_xyz, pixel_xy, camera, *consensus_pose, max_iterations=options.max_iterations,
                          pixel_sigma=options.pixel_sigma, object_sigma=options.object_sigma)
        if _in_front(fit.camera_xyz):
            candidates.append(_Candidate(fit, [], 0, fit.converged))
    if not candidates:
        raise NoValidSolutionError(
            f"No pose puts all {len(local_xyz)} GCPs in front of the camera. Check that the pixel coordinates "
            "are column, row from the top-left corner (not y up), the focal length and the GCP coordinates, "
            "or use robust estimation to flag blunders."
        )
    # The refinement must converge; the inner-product stage only has to land in the right basin.
    converged = [c for c in candidates if c.fit.converged]
    if not converged:
        raise ConvergenceError(
            f"The adjustment of {len(local_xyz)} GCPs did not converge. Check the GCPs for blunders "
            "(robust estimation flags them) and the camera's focal length."
        )
    chosen = _best(converged)
    return chosen.fit, chosen


def _worth_more_starts(candidates, n, camera):
    """Whether the first starts may have missed the best root: with few GCPs several poses can fit; an RMSE
    above 0.5 % of the image diagonal may be a wrong local minimum (or a blunder, or a rough camera model;
    wrong minima seen in tests miss by hundreds of pixels)."""
    converged = [c for c in candidates if c.fit.converged]
    if not converged or n < FEW_POINTS:
        return True
    best = min(c.fit.cost for c in converged)
    return np.sqrt(best / n) > ONE_MORE_LOOK_FRACTION * np.hypot(camera.width, camera.height)


def _triple_starts(local_xyz, rays):
    """Camera positions from the three-point poses of a well-spread triple of GCPs."""
    first = int(np.argmax(np.sum(local_xyz**2, axis=1)))
    second = int(np.argmax(np.sum((local_xyz - local_xyz[first]) ** 2, axis=1)))
    cross = np.linalg.norm(np.cross(local_xyz - local_xyz[first], local_xyz[second] - local_xyz[first]), axis=1)
    third = int(np.argmax(cross))
    triple = [first, second, third]
    positions, _ = p3p(local_xyz[triple][None], rays[triple][None])
    return [p for p in positions[0] if np.all(np.isfinite(p))]


def _result(fit, chosen, frame, residuals, inliers, threshold, ids, warnings, adjustment, decisions, weights,
            truncation=1.0, solutions=None, ambiguous=False):
    if truncation != 1.0 and np.isfinite(adjustment.variance_factor):
        # Testing cut the tail of the good residuals: undo the bias low of the variance factor.
        adjustment.variance_factor /= truncation
    covariance, rotation_std, basis = _covariance(fit, adjustment, frame.scale)
    rmse_px = float(np.sqrt(np.mean(np.sum((residuals if inliers.all() else residuals[inliers]) ** 2, axis=1))))
    position = frame.from_local(fit.position)
    opk_deg = world_to_camera_to_opk(fit.world_to_camera)
    pixel_sigma, object_sigma = weights
    if abs(opk_deg[1]) > NEAR_GIMBAL_LOCK_DEG and np.all(np.isfinite(rotation_std)):
        warnings.append(
            f"phi = {opk_deg[1]:.1f} degrees is near +-90, where omega and kappa are singular (gimbal lock): their "
            "standard deviations grow as 1 / cos(phi) and say little about the attitude; the rotation angles "
            "about the camera's own axes give its precision.")
    if not solutions:
        solutions = [PoseSolution(position, fit.world_to_camera, opk_deg, rmse_px)]
    variance_factor = adjustment.variance_factor
    with np.errstate(invalid="ignore", divide="ignore"):
        axis_sigma = np.sqrt(np.abs(adjustment.residual_cofactor.diagonal(axis1=1, axis2=2)) * variance_factor)
        standardised = residuals / axis_sigma
    ground_corrections = adjustment.ground_correction * frame.scale
    return ResectionResult(
        position=position,
        rotation=fit.world_to_camera,
        opk_deg=opk_deg,
        residuals_px=residuals,
        rmse_px=rmse_px,
        sigma0_px=float(np.sqrt(variance_factor) * _median(pixel_sigma)),
        covariance=covariance,
        std=np.sqrt(np.diag(covariance)),
        inliers=inliers,
        iterations=chosen.iterations,
        history=[h * frame.scale**2 for h in chosen.history],
        refine_iterations=fit.iterations,
        threshold_px=threshold,
        solutions=solutions,
        ambiguous=ambiguous,
        warnings=warnings,
        ids=ids,
        variance_factor=float(variance_factor),
        dof=int(adjustment.dof),
        global_bounds=tuple(float(b) for b in adjustment.global_bounds),
        covariance_basis=basis,
        rotation_std_rad=rotation_std,
        pixel_sigma_px=np.asarray(pixel_sigma, dtype=float),
        object_sigma=None if object_sigma is None else object_sigma * frame.scale,
        redundancy=adjustment.redundancy,
        standardised_residuals=standardised,
        test_values=adjustment.test_value,
        critical_values=adjustment.critical_value,
        decisions=decisions,
        ground_corrections=ground_corrections,
        inner_product_converged=bool(chosen.converged),
        inner_product_stop=getattr(chosen, "stop", ""),
    )


def _median(values):
    """The median of (n,) values; the common value itself when all are equal (one pixel sigma for every GCP),
    without sorting."""
    return values[0] if np.all(values == values[0]) else np.median(values)


def _three_points(local_xyz, pixel_xy, rays, camera, frame, hint, ids, warnings, options, weights):
    """n = 3: every pose that fits, the inner-product solution (or the hint's nearest) first."""
    positions, rotations = p3p(local_xyz[None], rays[None])
    valid = np.all(np.isfinite(positions[0]), axis=1)
    if not np.any(valid):
        raise NoValidSolutionError(
            f"No pose puts the 3 GCPs {_names(ids, range(3))} in front of the camera: check their pixel and "
            "map coordinates and the focal length."
        )
    fits = []
    for position, rotation in zip(positions[0][valid], rotations[0][valid]):
        if options.attitude == "collinearity":
            initial = opk_to_world_to_camera(options.initial_opk_deg if options.initial_opk_deg is not None
                                             else (0.0, 0.0, 0.0))
            rotation = collinearity_attitude(position, local_xyz, pixel_xy, camera, initial,
                                             max_iterations=options.max_iterations)
        fit = refine_pose(local_xyz, pixel_xy, camera, position, rotation, max_iterations=options.max_iterations,
                          pixel_sigma=options.pixel_sigma, object_sigma=options.object_sigma)
        if fit.converged and _in_front(fit.camera_xyz):
            fits.append(fit)
    if not fits:
        raise ConvergenceError(
            f"The adjustment of the 3 GCPs {_names(ids, range(3))} did not converge to a pose with them in front "
            "of the camera: check their pixel and map coordinates and the focal length"
            + (", or allow more iterations." if options.max_iterations < 50 else ".")
        )
    reference = hint
    run = None
    if reference is None:
        run = solve_position(local_xyz, rays, _default_starts(local_xyz)[0], max_iterations=options.max_iterations)
        reference = run.position
    fits.sort(key=lambda f: np.linalg.norm(f.position - reference))
    # Distinct poses only (two roots can coincide).
    distinct = []
    for f in fits:
        if all(np.linalg.norm(f.position - d.position) > 1e-6 for d in distinct):
            distinct.append(f)
    solutions = [
        PoseSolution(frame.from_local(f.position), f.world_to_camera, world_to_camera_to_opk(f.world_to_camera),
                     float(np.sqrt(np.mean(np.sum(f.residuals_px**2, axis=1)))))
        for f in distinct
    ]
    ambiguous = len(distinct) > 1
    if ambiguous:
        warnings.append(
            f"Only 3 GCPs: {len(distinct)} poses fit them exactly, so the pose is ambiguous. Add a GCP, or give "
            "initial_position near the right one; all are listed in `solutions`."
        )
    warnings.append("Only 3 GCPs: no redundancy, so sigma0 and the covariance are undefined (NaN).")
    if run is None:
        run = solve_position(local_xyz, rays, hint, max_iterations=options.max_iterations)
    chosen = _Candidate(distinct[0], run.history, run.iterations, run.converged, run.stop)
    inliers = np.ones(3, bool)
    residuals, adjustment = assess_all(local_xyz, pixel_xy, camera, distinct[0], inliers, weights)
    adjustment.covariance_a_priori = np.full((6, 6), np.nan)
    return _result(distinct[0], chosen, frame, residuals, inliers, None, ids, warnings, adjustment,
                   ["not tested"] * 3, weights, solutions=solutions, ambiguous=ambiguous)
