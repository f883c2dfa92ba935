"""The result of orienting one photo in map terms, and its JSON report.

``OrientationResult.to_dict()`` gives the keys users' tools read (see ``REPORT_KEYS``):

* ``crs``: ``{"wkt", "authority", "name"}`` of the GCP CRS (null for a local Cartesian frame);
* ``position``: ``{x, y, z}`` of the camera in the GCP CRS (easting/longitude, northing/latitude, height);
* ``geographic``: ``{lon, lat, height}``, WGS 84 degrees and ellipsoidal height in metres (null without CRS);
* ``opk_deg``: PATB ``{omega, phi, kappa}`` in degrees relative to ``opk_frame``: "grid" (the projected CRS's
  easting, northing, up axes at the camera), "local ENU" (east, north, up at the camera, for a geographic
  CRS) or "local Cartesian" (no CRS); ``opk_enu_deg`` always relative to east-north-up at the camera;
* ``std``: ``{x, y, z}`` in the CRS's length unit along its grid axes at the camera for a projected CRS
  (metres for most), metres east/north/up otherwise, and ``{omega, phi, kappa}`` in degrees, scaled by
  sigma0; ``std_units`` says which; ``covariance``: the 6x6 matrix behind it, with the angles in radians;
* ``rmse_px``, ``sigma0_px``, ``n_gcps``, ``n_inliers``; ``gcps``: per GCP ``id, col, row, x, y, z,
  residual_px [dx, dy]`` (observed minus projected pixels, GDAL convention) and ``inlier``;
* ``camera`` (``Camera.to_dict()``), ``image``, ``software`` {name, version}, ``method``, ``history``,
  ``warnings``, ``heights`` (the height system assumed);
* geodesy by GeographicLib on the CRS's ellipsoid: ``ground_distance_m`` (camera nadir to control centroid)
  and ``footprint`` (the photo's outline on the ground as a ring in the GCP CRS, with its ellipsoidal area).

Added keys (the adjustment's statistics, see :mod:`resection.core.solver.adjustment`):

* ``statistics``: ``pixel_sigma_px`` (the a-priori pixel sigma, per axis), ``variance_factor`` (1 when the
  a-priori sigmas are right) and its ``dof``, ``global_test`` {``confidence``, ``bounds`` of the variance
  factor, ``passed``, ``verdict`` in words}, ``covariance_basis`` ("a priori" when the global test passes,
  "a posteriori": scaled by the variance factor, when it does not), ``blunder_test`` {``alpha``
  (family-wise), ``statistic``}, ``attitude_std_camera_axes_deg`` {``x_right``, ``y_down``, ``z_forward``}:
  the attitude's standard deviations as rotations about the camera's own axes, free of the Euler angles'
  singularity (``near_gimbal_lock`` says when omega/kappa's are meaningless), ``weighted_control``;
* per GCP in ``gcps``: ``sigma_px``, ``sigma_xy_m``, ``sigma_z_m`` (the weights used; 0: exact),
  ``redundancy`` (0..1), ``standardised_residual`` [per axis, over its a-posteriori standard deviation],
  ``test_value`` and ``critical_value`` (F(2, dof) of the studentised deleted residual), ``decision``
  ("inlier", "blunder", "suspect", "not tested"), ``residual_ground_m`` [east, north]: the observed pixel's
  ray cast to the GCP's height minus the GCP, metres in the local east-north-up frame, and
  ``ground_correction_m`` [east, north, up]: adjusted minus given ground point (weighted control);
* ``check_points`` (null without): ``n``, ``rmse_x``, ``rmse_y``, ``rmse_h``, ``rmse_z``, ``rmse_px``, ``units``,
  ``definition`` (ASPRS 2023) and per check point ``dx``, ``dy``, ``dz`` and ``residual_px``
  (:mod:`resection.core.statistics`).

The camera (self-calibration, :mod:`resection.core.solver.calibrate`): ``camera`` holds every parameter of the
camera used (``focal_px``, ``cx``, ``cy``, ``k1``, ``k2``, ...; the adjusted values when estimated),
``estimated`` (the names estimated; empty when the camera was taken as given) and ``std`` (a standard deviation
per estimated one, pixels or unitless, on the same basis as the pose's); with self-calibration also ``model``,
``start`` (where the first focal length came from), ``correlations`` (``focal_px~camera_distance``,
``cx~rotation_y_down``, ``cy~rotation_x_right``), ``correlation_matrix`` (among the camera parameters),
``warnings`` (the geometry cannot separate them) and ``selection`` (``calibrate="auto"``: the criterion, each
model's value, the one chosen and why). ``covariance_with_camera`` {``parameters``, ``matrix``} is the joint
covariance of the pose (in ``std_units``, angles in radians) and the camera parameters.

``priors`` (null without): per prior (``position``, ``attitude``) its ``source``, value, standard deviation or
``fixed``, how far the fit lands from it (``offset_enu_m``, ``distance_m``; ``adjusted_minus_given_deg``) with
its test, and a ``text`` ("EXIF GPS of IMG_1.JPG 2.3 m off ..."); ``direct_check``: the GCPs seen from the
prior pose alone (direct georeferencing against the control). ``direct_georeferencing`` (null unless the photo
was placed from its priors without GCPs) states the expected accuracy on the ground. ``interior`` (film scans:
:mod:`resection.core.io.fiducials`): the scan-to-film transform and each fiducial mark's residual.
"""

import functools
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional

import numpy as np

from .geodesy.frames import crs_label, per_crs
from .io.json_text import to_json

REPORT_KEYS = (
    "crs", "position", "geographic", "opk_deg", "opk_frame", "opk_enu_deg", "std", "rmse_px", "sigma0_px",
    "n_gcps", "n_inliers", "gcps", "camera", "image", "software", "method", "history", "warnings", "heights",
)
SOFTWARE_NAME = "Resection"


@functools.lru_cache(maxsize=1)
def software_version():
    """The plugin's version from metadata.txt (the repository root is the plugin folder), read once."""
    metadata = Path(__file__).resolve().parent.parent / "metadata.txt"
    try:
        match = re.search(r"^version\s*=\s*(\S+)", metadata.read_text(encoding="utf-8"), re.MULTILINE)
    except OSError:
        match = None
    if match:
        return match.group(1)
    try:
        from importlib.metadata import version

        return version("resection")
    except Exception:  # not installed either: say so rather than guess
        return "unknown"


def _number(value):
    """A JSON-safe float: NaN and inf become None (JSON has no NaN)."""
    value = float(value)
    return value if math.isfinite(value) else None


def _numbers(values):
    """An array's values as (nested) lists of floats, NaN and inf as None."""
    values = np.asarray(values, dtype=float)
    listed = values.tolist()
    if values.size and not np.all(np.isfinite(values)):
        return _finite_or_none(listed)
    return listed


def _finite_or_none(listed):
    if isinstance(listed, list):
        return [_finite_or_none(v) for v in listed]
    return listed if math.isfinite(listed) else None


def _triple(values, names):
    return {name: _number(v) for name, v in zip(names, np.asarray(values, dtype=float).reshape(-1))}


def _crs_dict(crs):
    """The report's ``crs`` (kept per CRS: PROJ's authority search takes milliseconds)."""
    authority = crs.to_authority(min_confidence=90)
    return {
        "wkt": crs.to_wkt(),
        "authority": f"{authority[0]}:{authority[1]}" if authority else (crs.srs if crs.srs else None),
        "name": crs_label(crs),
    }


@dataclass
class OrientationResult:
    """A photo's exterior orientation in the GCPs' CRS, built by :func:`resection.core.orient`.

    ``world_to_camera`` is the rotation from the ``opk_frame`` axes at the camera to the computer-vision
    camera frame (x right, y down, z forward), so that for a projected CRS, near the camera,
    ``x_cam ~ world_to_camera @ (X_map - position) / scale``. ``covariance`` is 6x6 over x, y, z (the units
    of ``std_units``) and omega, phi, kappa (radians, of ``opk_deg``). ``resection`` is the solver's result in
    the local east-north-up frame ``frame`` (metres at the control centroid).
    """

    crs: object
    position: np.ndarray
    geographic: Optional[np.ndarray]
    world_to_camera: np.ndarray
    opk_deg: np.ndarray
    opk_frame: str
    opk_enu_deg: Optional[np.ndarray]
    covariance: np.ndarray
    std: np.ndarray
    std_units: str
    rmse_px: float
    sigma0_px: float
    gcps: object
    residuals_px: np.ndarray
    inliers: np.ndarray
    camera: object
    image: str
    method: str
    history: List[float]
    heights: str
    warnings: List[str] = field(default_factory=list)
    meridian_convergence_deg: Optional[float] = None
    ground_distance_m: Optional[float] = None
    footprint: Optional[dict] = None
    threshold_px: Optional[float] = None
    frame: object = None
    resection: object = None
    check_points: Optional[dict] = None
    calibration: Optional[dict] = None
    priors: Optional[dict] = None
    interior: Optional[dict] = None
    direct_georeferencing: Optional[dict] = None
    ground_height: Optional[float] = None
    # The GCPs in ``frame`` as the solver took them (else carried there again for the report's statistics).
    local_xyz: Optional[np.ndarray] = field(default=None, repr=False)

    @property
    def n_gcps(self):
        return len(self.inliers)

    @property
    def n_inliers(self):
        return int(np.sum(self.inliers))

    @property
    def blunders(self):
        """Ids of the GCPs flagged as blunders."""
        return [p.id for p, ok in zip(self.gcps.points, self.inliers) if not ok]

    @property
    def mean_control_height(self):
        """The GCPs' mean height; without GCPs (direct georeferencing) the ground height the photo was put on."""
        if not len(self.gcps.points):
            return float("nan") if self.ground_height is None else float(self.ground_height)
        return float(np.mean(self.gcps.map_xyz[:, 2]))

    def crs_dict(self):
        if self.crs is None:
            return None
        return dict(per_crs(self.crs, "report", lambda: _crs_dict(self.crs)))

    def to_dict(self):
        """The report as JSON-ready builtins (NaN as null)."""
        std = np.asarray(self.std, dtype=float).copy()
        std_deg = np.concatenate([std[:3], np.degrees(std[3:])])
        pixel = _numbers(self.gcps.pixel_xy)
        xyz = _numbers(self.gcps.map_xyz)
        residuals = _numbers(np.asarray(self.residuals_px, dtype=float).reshape(-1, 2))
        inliers = np.asarray(self.inliers, dtype=bool).tolist()
        names = ["id", "col", "row", "x", "y", "z", "residual_px", "inlier"]
        columns = [[point.id for point in self.gcps.points], [p[0] for p in pixel], [p[1] for p in pixel],
                   [p[0] for p in xyz], [p[1] for p in xyz], [p[2] for p in xyz], residuals, inliers]
        statistics = self._gcp_statistics()
        if statistics is not None:
            names += list(statistics)
            columns += list(statistics.values())
        # One dict per GCP, made from the columns.
        gcps = [dict(zip(names, row)) for row in zip(*columns)]
        return {
            "crs": self.crs_dict(),
            "position": _triple(self.position, ("x", "y", "z")),
            "geographic": None if self.geographic is None else _triple(self.geographic, ("lon", "lat", "height")),
            "opk_deg": _triple(self.opk_deg, ("omega", "phi", "kappa")),
            "opk_frame": self.opk_frame,
            "opk_enu_deg": None if self.opk_enu_deg is None else _triple(self.opk_enu_deg, ("omega", "phi", "kappa")),
            "std": _triple(std_deg, ("x", "y", "z", "omega", "phi", "kappa")),
            "std_units": self.std_units,
            "rmse_px": _number(self.rmse_px),
            "sigma0_px": _number(self.sigma0_px),
            "n_gcps": self.n_gcps,
            "n_inliers": self.n_inliers,
            "gcps": gcps,
            "camera": self.camera_dict(),
            "image": self.image,
            "software": {"name": SOFTWARE_NAME, "version": software_version()},
            "method": self.method,
            "history": _numbers(self.history),
            "warnings": list(self.warnings),
            "heights": self.heights,
            "world_to_camera": np.asarray(self.world_to_camera, dtype=float).tolist(),
            "covariance": _numbers(self.covariance),
            "meridian_convergence_deg": None if self.meridian_convergence_deg is None
            else _number(self.meridian_convergence_deg),
            "threshold_px": None if self.threshold_px is None else _number(self.threshold_px),
            "blunders": self.blunders,
            "mean_control_height": _number(self.mean_control_height),
            "ground_distance_m": None if self.ground_distance_m is None else _number(self.ground_distance_m),
            "footprint": self.footprint,
            "statistics": self._statistics(),
            "check_points": self.check_points,
            "covariance_with_camera": self._joint_covariance(),
            "priors": self.priors,
            "interior": self.interior,
            "direct_georeferencing": self.direct_georeferencing,
        }

    def camera_dict(self):
        """The camera's parameters, what was estimated and how well (see the module's docstring)."""
        camera = self.camera.to_dict()
        calibration = self.calibration or {}
        camera["estimated"] = list(calibration.get("estimated", []))
        camera["std"] = {k: _number(v) for k, v in (calibration.get("std") or {}).items()}
        if calibration:
            camera.update({
                "model": calibration.get("model"), "start": calibration.get("start"),
                "correlations": {k: None if v is None else _number(v)
                                 for k, v in (calibration.get("correlations") or {}).items()},
                "correlation_matrix": calibration.get("correlation_matrix"),
                "warnings": list(calibration.get("warnings", [])),
                "selection": calibration.get("selection"),
            })
        return camera

    def _joint_covariance(self):
        calibration = self.calibration or {}
        if calibration.get("covariance") is None:
            return None
        return {"parameters": list(calibration["covariance_parameters"]),
                "fixed": list(calibration.get("covariance_fixed", [])),
                "matrix": [[_number(v) for v in row] for row in np.asarray(calibration["covariance"], dtype=float)]}

    def _statistics(self):
        """The adjustment's figures for the report (see the module's docstring)."""
        result = self.resection
        if result is None or getattr(result, "pixel_sigma_px", None) is None:
            return None
        low, high = (float(b) for b in result.global_bounds)
        factor = float(result.variance_factor)
        sigma = float(np.median(result.pixel_sigma_px))
        passed = result.global_test_passed
        if passed is None:
            verdict = "no redundancy: the fit cannot be tested"
        elif passed:
            verdict = f"the residuals fit sigma = {sigma:.3g} px"
        elif factor > high:
            verdict = (f"they do not: sigma0 = {self.sigma0_px:.3g} px against sigma = {sigma:.3g} px; the camera model "
                       "or the control is wrong (or the pixels are rougher than stated)")
        else:
            verdict = (f"the residuals are smaller than sigma = {sigma:.3g} px allows (sigma0 = {self.sigma0_px:.3g} "
                       "px): the a-priori sigma is pessimistic")
        rotation_std = result.rotation_std_rad
        return {
            "pixel_sigma_px": _number(sigma),
            "variance_factor": _number(factor),
            "sigma0_px": _number(self.sigma0_px),
            "dof": int(result.dof),
            "global_test": {"confidence": result.global_confidence, "bounds": [_number(low), _number(high)],
                            "passed": passed, "verdict": verdict},
            "covariance_basis": result.covariance_basis,
            "blunder_test": {
                "alpha": result.blunder_alpha,
                "statistic": "studentised deleted residual per GCP, F(2, dof - 2), at alpha / n per GCP "
                             "(family-wise alpha); the noise estimated from the data",
            },
            "attitude_std_camera_axes_deg": None if rotation_std is None else
            _triple(np.degrees(rotation_std), ("x_right", "y_down", "z_forward")),
            "near_gimbal_lock": bool(abs(float(self.opk_deg[1])) > 80.0),
            "weighted_control": result.object_sigma is not None,
        }

    def _gcp_statistics(self):
        """Per GCP, as columns ({key: [value per GCP]}; None without them): the weights, redundancy,
        standardised residual, test and decision, the residual on the ground (metres east, north at the GCP's
        height) and the ground correction (weighted control)."""
        result = self.resection
        n = len(self.gcps.points)
        if result is None or getattr(result, "redundancy", None) is None or len(result.inliers) != n:
            return None
        position = np.asarray(result.position, dtype=float)
        rotation = np.asarray(result.rotation, dtype=float)
        local = (self.local_xyz if self.local_xyz is not None else
                 self.frame.map_to_local(self.gcps.map_xyz) if self.frame is not None else self.gcps.map_xyz)
        rays = self.camera.pixel_to_ray(self.gcps.pixel_xy) @ rotation
        object_sigma = result.object_sigma if result.object_sigma is not None else np.zeros((n, 3))
        # The observed ray cast to the GCP's height, where it reaches it in front of the camera.
        level = np.abs(rays[:, 2]) <= 1e-12
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (local[:, 2] - position[2]) / np.where(level, 1.0, rays[:, 2])
        hits = ~level & (t > 0)
        grounds = _numbers((position + t[:, None] * rays - local)[:, :2])
        decisions = list(result.decisions[:n]) + [None] * (n - len(result.decisions[:n]))
        return {
            "sigma_px": _numbers(result.pixel_sigma_px), "sigma_xy_m": _numbers(object_sigma[:, 0]),
            "sigma_z_m": _numbers(object_sigma[:, 2]), "redundancy": _numbers(result.redundancy),
            "standardised_residual": _numbers(np.asarray(result.standardised_residuals, dtype=float)),
            "test_value": _numbers(result.test_values), "critical_value": _numbers(result.critical_values),
            "decision": decisions,
            "residual_ground_m": [ground if hit else [None, None] for ground, hit in zip(grounds, hits.tolist())],
            "ground_correction_m": _numbers(np.asarray(result.ground_corrections, dtype=float)),
        }

    def to_json(self, indent=2):
        return to_json(self.to_dict(), indent=indent)

    def write_json(self, path, overwrite=False):
        """Write the report to ``path`` through a temporary file; an existing file is kept unless asked."""
        from .io.files import write_text_atomic

        return write_text_atomic(path, self.to_json(), overwrite=overwrite)
