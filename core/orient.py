"""Orient one photo from GCPs in map coordinates: map CRS -> local east-north-up -> ``resect`` -> map terms.

``orient`` takes the GCPs (a :class:`GcpSet` or a GCP file) and the camera, fills missing heights from a DEM
or a constant, checks the control, transforms it with PROJ into a local east-north-up frame at the control
centroid (:class:`~resection.core.geodesy.frames.LocalFrame`), runs :func:`~resection.core.solver.resect.resect` there,
and returns the camera in the GCPs' CRS with omega/phi/kappa relative to the CRS's grid axes at the camera
(a projected CRS) or to east-north-up at the camera (a geographic CRS), the propagated standard deviations,
the geodesic ground distance and the photo's footprint (:class:`~resection.core.report.OrientationResult`).
"""

from dataclasses import dataclass, replace

import numpy as np
import pyproj

from .camera import Camera
from .checks import IDENTICAL_OBJECT_FRACTION, SAME_PIXEL_PX, close_pairs, pixels_outside, repeated_ids
from .geodesy.dem import DEM_HEIGHTS_NOTE, sample_dem
from .errors import (
    AmbiguousPoseError, DegenerateGeometryError, DuplicatePointError, ImplausiblePoseError, InputError, ResectionError,
    listing,
)
from .geodesy.frames import LocalFrame, as_crs, crs_label, per_crs
from .gcp import GcpSet
from .io.rasters import input_failures
from .priors import local_arguments as local_prior_arguments
from .priors import report as prior_report
from .priors import resolve as resolve_priors
from .report import OrientationResult
from .solver.plausibility import BETTER_FIT, suspicious, worth_diagnosing
from .solver.resect import resect
from .solver.robust import MIN_POINTS
from .statistics import check_ids, check_point_errors, gcp_weights, split_checks
from .rotation import opk_to_world_to_camera, world_to_camera_to_opk

# Pixels along each edge of the photo for the footprint ring.
FOOTPRINT_EDGE_SAMPLES = 8
# Step (radians) of the finite differences that carry the angle covariance into another frame.
_ANGLE_STEP_RAD = 1e-6


def orient(gcps, camera, crs=None, dem=None, robust=True, threshold_px=None, initial_position=None, image=None,
           height=None, pixel_sigma_px=1.0, gcp_sigma_xy=None, gcp_sigma_z=None, check_points=None, height_unit=None,
           calibrate=None, camera_position=None, position_std=None, attitude_deg=None, attitude_std_deg=None,
           priors=None, photo=None, fiducials=None):
    """Exterior orientation of one photo from its GCPs, in the GCPs' map CRS.

    ``gcps``: a :class:`GcpSet` or the path of a GCP file (read by ``read_gcps``). ``camera``: a
    :class:`Camera` or a camera file (read by ``read_camera``). ``crs``: the GCPs' CRS when their source has
    none, or to override it; ``None`` with a source without CRS means a local Cartesian frame in metres (no
    geodesy). ``dem``: a DEM raster for GCPs without heights (bilinear, in the DEM's CRS); ``height``: a
    constant height for them instead. ``robust``: flag blunders by consensus (``threshold_px`` in pixels, or
    chosen from the data). ``initial_position``: a rough camera position in the GCP CRS; needed only with
    three GCPs, to pick one of the poses that fit them. ``image``: which photo of a multi-photo GCP file.
    ``height_unit``: the unit of the GCPs' heights when the CRS has no vertical component ('metre', 'foot',
    'us-ft'; default: the CRS's own unit, e.g. US survey feet for EPSG:2229); the report's ``heights`` says
    which was used.

    Weights (a GCP's own ``sigma_xy``, ``sigma_z``, ``sigma_px`` win over these defaults): ``pixel_sigma_px``
    the a-priori standard deviation of a pixel coordinate (per axis, pixels); ``gcp_sigma_xy`` and
    ``gcp_sigma_z`` those of the GCPs' horizontal and vertical coordinates (metres on the ground, whatever the CRS's unit; None or
    0: the control is exact), which makes the ground coordinates observations of the adjustment.
    ``check_points``: ids of GCPs to leave out of the fit and report as checks (with those marked ``check``).

    The camera (:mod:`.solver.calibrate`): ``calibrate`` names camera parameters estimated with the pose
    (``"f"``, ``"f,k1"``, ``"f,k1,k2"``, ``"f,cx,cy"``, ``"f,cx,cy,k1,k2"``, or ``"auto"``: chosen by an
    information criterion); the camera may then have no focal length (``Camera(width, height)``). The report's
    ``camera`` gives the adjusted camera with the standard deviations, correlations and warnings.

    Priors (:mod:`.priors`): ``camera_position`` (x, y, z in the GCP CRS) with ``position_std`` (metres; None:
    held fixed), ``attitude_deg`` (omega, phi, kappa relative to the report's ``opk_frame``) with
    ``attitude_std_deg`` (None: held fixed); ``priors="photo"`` takes them from the photo file ``photo`` (EXIF
    GPS, drones' XMP gimbal angles; given values win). With ``gcps=None`` and a complete prior the photo is
    placed on the map from the priors alone (:func:`~resection.core.direct.direct_georeference`).

    ``fiducials``: the scanned film's fiducial marks (:mod:`.io.fiducials`; a CSV file or ``{mark: (col, row)}``)
    with ``camera`` a film camera's certificate: the GCPs' scan pixels go through the scan-to-film transform and
    the report carries the interior orientation.

    Returns an :class:`OrientationResult`; raises a ``ResectionError`` naming the culprit otherwise (an
    :class:`ImplausiblePoseError` for a pose that cannot be right, naming the likely cause).
    """
    if gcps is None:
        from .direct import direct_georeference

        return direct_georeference(camera, crs=crs, dem=dem, height=height, image=image, camera_position=camera_position,
                                   position_std=position_std, attitude_deg=attitude_deg,
                                   attitude_std_deg=attitude_std_deg, priors=priors, photo=photo)
    prior_arguments = dict(camera_position=camera_position, position_std=position_std, attitude_deg=attitude_deg,
                           attitude_std_deg=attitude_std_deg, priors=priors, photo=photo)
    prepared = _prepare(gcps, camera, crs, dem, robust, threshold_px, initial_position, image, height, pixel_sigma_px,
                        gcp_sigma_xy, gcp_sigma_z, check_points, height_unit, calibrate, fiducials, prior_arguments)
    try:
        result = _resect_one(prepared)
    except ImplausiblePoseError as refusal:
        result = refusal
    return _conclude(prepared, result)


@dataclass
class _Photo:
    """One photo's control ready for the solver: what :func:`_prepare` makes of ``orient``'s arguments and
    :func:`_conclude` needs to put the solver's pose on the map."""

    control: "PhotoControl"
    prior: object
    hint: object
    solve: dict
    dem: object
    robust: bool
    initial_position: object

    @property
    def default(self):
        """Whether the solver's default path serves this photo: no camera estimated, no priors, no position
        hint, no threshold, exact control (what :func:`~.solver.many.resect_many` solves itself)."""
        return (self.solve["calibrate"] is None and self.prior is None and self.hint is None
                and self.solve["threshold_px"] is None and self.solve["object_sigma"] is None)


def _resect_one(photo):
    """``resect`` of one prepared photo, with its hint, weights, camera estimation and priors."""
    control = photo.control
    return resect(control.local_xyz, control.gcps.pixel_xy, control.camera, initial_position=photo.hint,
                  ids=control.gcps.ids, **photo.solve, **local_prior_arguments(photo.prior, control.frame))


def _prepare(gcps, camera, crs, dem, robust, threshold_px, initial_position, image, height, pixel_sigma_px,
             gcp_sigma_xy, gcp_sigma_z, check_points, height_unit, calibrate=None, fiducials=None,
             prior_arguments=None):
    """Read, check and carry the control into the local frame: a :class:`_Photo`, or the refusal raised."""
    control = control_in_local_frame(gcps, camera, crs, image, dem, height, check_points, robust, fiducials,
                                     height_unit)
    return _photo_of(control, dem, robust, threshold_px, initial_position, pixel_sigma_px, gcp_sigma_xy, gcp_sigma_z,
                     calibrate, prior_arguments)


def _photo_of(control, dem, robust, threshold_px, initial_position, pixel_sigma_px, gcp_sigma_xy, gcp_sigma_z,
              calibrate, prior_arguments):
    """The :class:`_Photo` of control in its local frame: the priors, the position hint, the weights."""
    prior = resolve_priors(**(prior_arguments or {}), crs=control.crs)
    hint = None
    if initial_position is not None:
        initial_position = _initial_position(initial_position, control.crs)
        hint = control.frame.map_to_local(initial_position)
    pixel_sigma, object_sigma = gcp_weights(control.gcps, pixel_sigma_px, gcp_sigma_xy, gcp_sigma_z)
    solve = dict(robust=robust, threshold_px=threshold_px, pixel_sigma_px=pixel_sigma, object_sigma=object_sigma,
                 calibrate=calibrate)
    return _Photo(control, prior, hint, solve, dem, robust, initial_position)


def _conclude(photo, result, terms=None, cast_footprint=True):
    """The :class:`OrientationResult` of the solver's ``result`` (or refusal) for ``photo``: the checks of the
    pose in map terms, then the pose, its precision, footprint and check points on the map. ``terms``: the
    pose's :class:`_MapTerms` when :func:`_map_terms_many` made them with other photos' (else made here).
    ``cast_footprint=False`` leaves the footprint None, for :func:`_footprints_many` to cast with other photos'
    (the last step that adds to the warnings for a photo without priors)."""
    control = photo.control
    gcps, camera, crs, frame, local_xyz = control.gcps, control.camera, control.crs, control.frame, control.local_xyz
    warnings, robust, prior, solve = control.warnings, photo.robust, photo.prior, dict(photo.solve)
    if isinstance(result, ImplausiblePoseError):
        _refuse_if_axes_swapped(gcps, camera, crs, solve, result)
    if isinstance(result, Exception):
        raise result
    # The swapped order is tried only for a misfit noise cannot explain (as resect's other diagnoses are).
    if worth_diagnosing(result):
        if result.calibration is not None:  # the swapped order is fitted with the camera model chosen
            solve["calibrate"] = result.calibration["model"] if result.calibration["estimated"] else None
        _refuse_if_axes_swapped(gcps, camera, crs, solve, None, result)
    _check_looking_up(frame, result, local_xyz)
    if ((len(gcps) == 3 or result.ambiguous) and photo.initial_position is None
            and not (prior and prior.position is not None)):
        _refuse_ambiguous(gcps, control.photo, frame, result)
    camera = result.camera if result.camera is not None else camera

    if terms is None:
        terms = _map_terms_many([frame], [result])[0]
    pose, geographic, convergence = terms.pose, terms.geographic, terms.convergence_deg
    # After to_wgs84, which may add a warning of its own to the frame's.
    warnings += list(frame.warnings) + list(result.warnings)
    threshold = getattr(result, "threshold_px", None)
    orientation = OrientationResult(
        crs=crs,
        position=pose.position,
        geographic=geographic,
        world_to_camera=pose.world_to_camera,
        opk_deg=pose.opk_deg,
        opk_frame=frame.opk_frame,
        opk_enu_deg=pose.opk_enu_deg,
        covariance=pose.covariance,
        std=pose.std,
        std_units=pose.std_units,
        rmse_px=float(result.rmse_px),
        sigma0_px=float(result.sigma0_px),
        gcps=gcps,
        residuals_px=np.asarray(result.residuals_px, dtype=float),
        inliers=np.asarray(result.inliers, dtype=bool),
        camera=camera,
        image=str(control.photo),
        method=_method(frame, robust, threshold, len(gcps), result.calibration),
        history=list(result.history),
        heights="; ".join([frame.heights] + control.height_notes),
        warnings=warnings,
        meridian_convergence_deg=convergence,
        threshold_px=threshold,
        frame=frame,
        resection=result,
        local_xyz=local_xyz,
    )
    orientation.ground_distance_m = terms.ground_distance_m
    orientation.footprint = None
    if cast_footprint:
        _attach_footprint(orientation, photo)
    orientation.check_points = check_point_errors(control.checks, camera, frame, result)
    if result.calibration is not None:
        orientation.calibration = _calibration_in_map_terms(result.calibration, frame, pose.position, result)
    orientation.interior = control.interior
    if prior is not None:
        from .direct import prior_pose_check

        orientation.priors = prior_report(prior, result, frame, pose.opk_deg, pose.opk_enu_deg)
        orientation.priors["direct_check"] = prior_pose_check(prior, orientation, frame, local_xyz)
    return orientation


def _attach_footprint(orientation, photo):
    """The photo's footprint (:func:`_footprint`) set on ``orientation``; None with a warning saying why when
    it cannot be cast."""
    control, result = photo.control, orientation.resection
    try:
        orientation.footprint = _footprint(orientation, control.frame, np.asarray(result.position, dtype=float),
                                           np.asarray(result.rotation, dtype=float), control.local_xyz, photo.dem,
                                           orientation.warnings)
    except InputError as error:  # the pose stands without its outline on the ground
        orientation.warnings.append(f"No footprint is given: {error}")
        orientation.footprint = None


def _calibration_in_map_terms(calibration, frame, position, result):
    """The calibration block with its joint covariance carried to the reported axes (as the pose's)."""
    calibration = dict(calibration)
    enu_to_local = frame.enu_to_local(position)
    grid_to_local = enu_to_local if frame.opk_frame == "local ENU" else frame.grid_to_local(position)
    jacobian, _ = _map_jacobian(frame, position, result, grid_to_local)
    full = np.asarray(calibration["covariance"], dtype=float)
    transform = np.eye(len(full))
    transform[:6, :6] = jacobian
    calibration["covariance"] = transform @ full @ transform.T
    return calibration


@dataclass
class PhotoControl:
    """One photo's control ready for the solver: the GCPs fitted and the check points (map CRS), the camera (in
    film pixels for a film scan), the photo's name, the CRS, the local east-north-up frame at the control's
    centroid and the GCPs in it, the warnings so far, the notes on heights, the interior orientation."""

    gcps: GcpSet
    checks: GcpSet
    camera: Camera
    photo: str
    crs: object
    frame: LocalFrame
    local_xyz: np.ndarray
    warnings: list
    height_notes: list
    interior: dict = None


def control_in_local_frame(gcps, camera, crs=None, image=None, dem=None, height=None, check_points=None, robust=True,
                           fiducials=None, height_unit=None):
    """A photo's control read, checked and carried into its local frame (as :func:`orient` takes it): a
    :class:`PhotoControl`."""
    control = _checked_control(gcps, camera, crs, image, dem, height, check_points, robust, fiducials)
    control.frame = LocalFrame.at_centroid(control.crs, control.gcps.map_xyz, height_unit=height_unit)
    control.local_xyz = control.frame.map_to_local(control.gcps.map_xyz)
    return control


def _checked_control(gcps, camera, crs=None, image=None, dem=None, height=None, check_points=None, robust=True,
                     fiducials=None):
    """A photo's control read and checked, its heights filled: a :class:`PhotoControl` without its frame."""
    gcps, camera, photo_name, crs, warnings = _read_inputs(gcps, camera, crs, image, fiducials)
    interior = None
    if fiducials is not None:
        from .io.fiducials import to_film

        gcps, camera, interior = to_film(gcps, camera, fiducials, photo_name)
        warnings += interior["warnings"]
    gcps, checks = split_checks(gcps, check_points)
    gcps.require(3)
    _check_pixels_inside(gcps, camera)
    _check_duplicate_ids(gcps, robust)
    warnings += _check_shared_pixels(gcps, robust)
    gcps, height_notes = _fill_heights(gcps, crs, dem, height)
    _check_one_point(gcps, crs)
    return PhotoControl(gcps, checks, camera, photo_name, crs, None, None, warnings, height_notes, interior)


def _place_controls(controls, height_unit):
    """Each control's frame and its GCPs in it (as :func:`control_in_local_frame`), the controls of one CRS
    together (:meth:`~.geodesy.frames.LocalFrame.many_at_centroids`); {index: the refusal} of those that cannot
    be placed (each then placed on its own, so that a failure costs its photo only)."""
    groups, refusals = {}, {}
    for k, control in enumerate(controls):
        groups.setdefault(id(control.crs), []).append(k)
    for members in groups.values():
        try:
            frames, local = LocalFrame.many_at_centroids(controls[members[0]].crs,
                                                         [controls[k].gcps.map_xyz for k in members], height_unit)
        except ResectionError:
            frames = local = None
        for j, k in enumerate(members):
            control = controls[k]
            if frames is not None:
                control.frame, control.local_xyz = frames[j], local[j]
                continue
            try:
                control.frame = LocalFrame.at_centroid(control.crs, control.gcps.map_xyz, height_unit=height_unit)
                control.local_xyz = control.frame.map_to_local(control.gcps.map_xyz)
            except ResectionError as refusal:
                refusals[k] = refusal
    return refusals


def orient_many(jobs, options):
    """``orient`` of many photos, the solver run over all of them at once (:func:`~.solver.many.resect_many`):
    ``jobs`` are (gcps, camera, image) per photo, ``options`` orient's keyword arguments (``check_points``
    are checks in the photos that have them); returns per photo its :class:`OrientationResult` or the
    :class:`ResectionError` that ``orient`` raises for it. Photos off the solver's default path (a camera
    estimated, priors, weighted control, a threshold) go through ``resect`` one by one, as ``orient`` takes
    them."""
    from .solver.many import resect_many

    answers = [None] * len(jobs)
    photos = {}
    wanted_checks = check_ids(options.get("check_points"))
    try:  # one CRS object for every photo: their controls are then placed together, on one set of transformers
        crs = as_crs(options.get("crs"))
    except InputError as refusal:
        return [refusal] * len(jobs)
    controls = {}
    for k, (gcps, camera, image) in enumerate(jobs):
        try:
            ids = set(gcps.ids) if wanted_checks else ()
            controls[k] = _checked_control(gcps, camera, crs, image, options.get("dem"),
                                           options.get("height"), [i for i in wanted_checks if i in ids],
                                           options.get("robust", True), options.get("fiducials"))
        except ResectionError as refusal:
            answers[k] = refusal
    placed = list(controls)
    for j, refusal in _place_controls([controls[k] for k in placed], options.get("height_unit")).items():
        answers[placed[j]] = refusal
        del controls[placed[j]]
    for k, control in controls.items():
        try:
            photos[k] = _photo_of(control, options.get("dem"), options.get("robust", True), options.get("threshold_px"),
                                  None, options.get("pixel_sigma_px", 1.0), options.get("gcp_sigma_xy"),
                                  options.get("gcp_sigma_z"), options.get("calibrate"),
                                  _prior_arguments(options, jobs[k][2]))
        except ResectionError as refusal:
            answers[k] = refusal
    batched = [k for k, p in photos.items() if p.default]
    results = dict(zip(batched, resect_many(
        [photos[k].control.local_xyz for k in batched], [photos[k].control.gcps.pixel_xy for k in batched],
        [photos[k].control.camera for k in batched], robust=options.get("robust", True),
        ids_list=[photos[k].control.gcps.ids for k in batched],
        pixel_sigma_px=[photos[k].solve["pixel_sigma_px"] for k in batched]))) if batched else {}
    solved = {}
    for k, photo in photos.items():
        result = results.get(k)
        if result is None:
            try:
                result = _resect_one(photo)
            except ResectionError as refusal:
                result = refusal
        if isinstance(result, ResectionError) and not isinstance(result, ImplausiblePoseError):
            answers[k] = result
        else:
            solved[k] = result
    posed = [k for k, result in solved.items() if not isinstance(result, Exception)]
    try:
        terms = dict(zip(posed, _map_terms_many([photos[k].control.frame for k in posed], [solved[k] for k in posed])))
    except ResectionError:  # one photo's geodesy fails: each photo's by the same arrays alone, so that it costs
        terms = {}  # that photo only and the others' figures do not depend on which photos share the chunk
        for k in posed:
            try:
                terms[k] = _map_terms_many([photos[k].control.frame], [solved[k]])[0]
            except ResectionError:
                pass  # _conclude makes this photo's terms on its own, and says what fails
    together = []
    for k, result in solved.items():
        photo = photos[k]
        # Footprints on the mean control height, cast with the chunk's others (a DEM's, and a photo with
        # priors, whose checks follow the footprint, each on its own).
        with_others = photo.dem is None and photo.prior is None and not photo.control.frame.is_local
        try:
            answers[k] = _conclude(photo, result, terms.get(k), cast_footprint=not with_others)
        except ResectionError as refusal:
            answers[k] = refusal
        else:
            if with_others:
                together.append(k)
    _footprints_many([answers[k] for k in together], [photos[k] for k in together])
    return answers


def _footprint_ring_alone(orientation):
    """:func:`_footprint_rings_many` of one photo (None where it fails: the photo is then cast on its own)."""
    try:
        return _footprint_rings_many([orientation])[0]
    except InputError:
        return None


def _footprints_many(orientations, photos):
    """The footprints of many photos on their mean control heights (:func:`_footprint`'s), their border rays
    cast for all the photos of a CRS at once (:func:`~.products.ground.cast_many_on_constant`), the rings'
    geographic coordinates in one PROJ call per CRS; a photo whose rays that cast does not bring down (and every
    photo of a CRS whose PROJ calls fail) is cast on its own."""
    groups = {}
    for orientation, photo in zip(orientations, photos):
        groups.setdefault(id(photo.control.frame._map_to_geographic), []).append((orientation, photo))
    for members in groups.values():
        try:
            rings = _footprint_rings_many([o for o, _ in members])
        except InputError:  # each photo by the same arrays alone: one photo's failure costs that photo only
            rings = [_footprint_ring_alone(o) for o, _ in members]
        cast = [k for k, ring in enumerate(rings) if ring is not None]
        lon_lat = []
        if cast:
            frame = members[cast[0]][1].control.frame
            lon_lat = frame.map_to_geographic(np.stack([rings[k] for k in cast])).reshape(len(cast), -1, 3)
        found = dict(zip(cast, lon_lat))
        for k, (orientation, photo) in enumerate(members):
            if k not in found:
                _attach_footprint(orientation, photo)
                continue
            closed = np.vstack([rings[k], rings[k][:1]])
            area, perimeter = _geodesic(photo.control.frame).polygon_area_perimeter(found[k][:, 0], found[k][:, 1])
            orientation.footprint = {
                "surface": f"the mean control height ({orientation.mean_control_height:.3f})",
                "ring": closed.tolist(),
                "area_m2": float(abs(area)),
                "perimeter_m": float(perimeter),
                "area_on": "the ellipsoid of the GCP CRS (GeographicLib geodesic polygon)",
                "ring_lonlat": np.vstack([found[k][:, :2], found[k][:1, :2]]).tolist(),
            }


def _footprint_rings_many(orientations):
    """The border rings (map x, y and the orientation's heights, (n, 3) each; None for a photo the cast does
    not bring down) of photos sharing a CRS, on their mean control heights."""
    from .geodesy.photo_frame import PhotoFrame, PhotoFrames
    from .products.ground import cast_many_on_constant

    frames = PhotoFrames(PhotoFrame(orientations[0]), [o.position for o in orientations], [o.world_to_camera for o in orientations])
    camera_rays = {}
    for orientation in orientations:
        if id(orientation.camera) not in camera_rays:
            camera_rays[id(orientation.camera)] = orientation.camera.pixel_to_ray(_border_pixels(orientation.camera))
    rays = np.stack([camera_rays[id(o.camera)] for o in orientations]) @ frames.local_to_camera
    heights = np.array([o.mean_control_height for o in orientations])
    model = frames.orientation_heights
    if not model.identity:  # as constant_surface: the height's ellipsoidal value at each camera's nadir
        heights = model.ellipsoidal(frames.positions[:, 0], frames.positions[:, 1], heights)
    points, ok = cast_many_on_constant(frames, heights, rays)
    if not model.identity and ok.any():  # as to_map_heights
        points[ok, :, 2] = model.from_ellipsoidal(points[ok, :, 0], points[ok, :, 1], points[ok, :, 2])
    return [points[k] if ok[k] else None for k in range(len(orientations))]


def _prior_arguments(options, image):
    """orient's keyword arguments for the pose priors (see :func:`~.priors.resolve`) among a batch's ``options``,
    with the photo's own file from ``photo_files`` ({image key: path}) for ``priors="photo"``."""
    from .gcp import image_key

    arguments = {key: options.get(key) for key in ("camera_position", "position_std", "attitude_deg",
                                                   "attitude_std_deg", "priors", "photo")}
    if "photo_files" in options:
        arguments["photo"] = options["photo_files"].get(image_key(image))
    return arguments


def _refuse_if_axes_swapped(gcps, camera, crs, solve, refusal, result=None):
    """Raise an :class:`ImplausiblePoseError` naming the axis order when the GCPs with x and y swapped give a
    plausible pose that fits far better than the one found (or refused)."""
    swapped = GcpSet([replace(p, x=p.y, y=p.x) for p in gcps.points], gcps.crs, gcps.source, gcps.format)
    try:
        frame = LocalFrame.at_centroid(crs, swapped.map_xyz)
        other = resect(frame.map_to_local(swapped.map_xyz), swapped.pixel_xy, camera, ids=swapped.ids, **solve)
    except (ResectionError, ValueError, ArithmeticError):
        return
    # Refused as given, the swapped order gave a pose that passes every check; or it fits far better.
    if result is not None and not other.sigma0_px <= BETTER_FIT * result.sigma0_px:
        return
    found = (f"as given: {refusal}" if result is None else
             f"as given the pose fits with sigma0 = {result.sigma0_px:.3g} px, {len(result.blunders)} GCP(s) flagged")
    what = ("longitude, latitude" if crs is not None and crs.is_geographic else "easting, northing")
    raise ImplausiblePoseError(
        f"The GCPs' x and y look swapped: with them exchanged the pose fits with sigma0 = {other.sigma0_px:.3g} px "
        f"and {len(other.blunders)} GCP(s) flagged ({found}). Check the axis order of the coordinates"
        f"{' in ' + crs_label(crs) if crs is not None else ''}: x must be the {what.split(', ')[0]} and y the "
        f"{what.split(', ')[1]} (a CRS whose official order is {what.split(', ')[1]} first, such as EPSG:4326, "
        "still takes x first here); then check the CRS and its units.", cause="axis order")


# The optical axis this far above the horizon (degrees), from a camera below every GCP: an aerial photo
# reached through a wrong axis order or height unit looks like this; a photo of a cliff or a facade too.
LOOKING_UP_DEG = 10.0


def _check_looking_up(frame, result, local_xyz):
    """A camera below all the control looking up at it: refused when the fit is also poor and many GCPs were
    flagged (the signs of a wrong axis order, CRS or height unit), otherwise a warning."""
    if frame.is_local:
        return  # no up without a CRS
    position = np.asarray(result.position, dtype=float)
    axis = np.asarray(result.rotation, dtype=float)[2]  # the optical axis in the local east-north-up frame
    elevation = float(np.degrees(np.arcsin(np.clip(axis[2], -1.0, 1.0))))
    below = position[2] < np.min(local_xyz[result.inliers, 2])
    if not (below and elevation > LOOKING_UP_DEG):
        return
    depth = float(np.min(local_xyz[result.inliers, 2]) - position[2])
    text = (f"The camera is {depth:.4g} m below the lowest GCP and looks {elevation:.3g} degrees above the "
            "horizon")
    flagged = len(result.blunders)
    if suspicious(result) and 4 * flagged >= len(result.inliers):
        raise ImplausiblePoseError(
            f"{text}, the fit is poor (sigma0 = {result.sigma0_px:.3g} px) and {flagged} of {len(result.inliers)} "
            "GCPs were flagged: the pose cannot be right. Check the axis order of the GCP coordinates, the CRS and "
            "its units (heights in feet taken as metres?), and the focal length.", cause="below the control")
    result.warnings.insert(0, f"{text}: right for a photo taken from below (a cliff, a facade), wrong for an aerial "
                              "one; if so check the axis order of the GCP coordinates, the CRS and its height unit.")


def _read_inputs(gcps, camera, crs, image, fiducials=None):
    """The photo's GCPs (read from a file when a path is given, ``crs`` applied), the camera (read from a
    file when a path is given; a film camera's certificate with ``fiducials``), the photo's name, the CRS and
    the warnings so far."""
    crs_warnings = []
    if not isinstance(gcps, GcpSet):
        from .io import read_gcps

        gcps = read_gcps(gcps, crs=crs, image=image)
    elif crs is not None:
        crs = as_crs(crs)
        if gcps.crs is not None and not as_crs(gcps.crs).equals(crs):
            crs_warnings.append(
                f"The CRS given ({crs_label(crs)}) replaces the GCP list's own ({crs_label(as_crs(gcps.crs))})."
            )
        gcps = gcps.for_image(image).with_crs(crs)  # the photo's rows only: no records of the others made
    if fiducials is not None:
        from .io.fiducials import read_film_camera

        camera = read_film_camera(camera)
    elif not isinstance(camera, Camera):
        from .io import read_camera

        camera = read_camera(camera)
    gcps = gcps.for_image(image)
    warnings = list(gcps.warnings) + crs_warnings + _focal_warnings(camera)
    photo = image if image is not None else (gcps.images[0] if gcps.images else "")
    return gcps, camera, photo, as_crs(gcps.crs), warnings


def _initial_position(value, crs):
    """``initial_position`` as three finite numbers (x, y, z in the GCPs' CRS), or an InputError saying
    what was given instead."""
    try:
        position = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        position = None
    if position is None or position.shape != (3,) or not np.all(np.isfinite(position)):
        count = "" if position is None else f" ({position.size} value{'s' if position.size != 1 else ''})"
        raise InputError(
            f"initial_position must be three finite numbers, the rough camera x, y and z in {crs_label(crs)}; "
            f"got {value!r}{count}."
        )
    return position


@dataclass
class _MapPose:
    """The solver's pose carried from the local frame to the map: the camera position in the CRS, the
    rotation and OPK relative to the reported axes (grid, or ENU at the camera), OPK relative to ENU, and
    the covariance with its standard deviations (see :func:`_propagate_covariance`)."""

    position: np.ndarray
    world_to_camera: np.ndarray
    opk_deg: np.ndarray
    opk_enu_deg: object
    covariance: np.ndarray
    std: np.ndarray
    std_units: str


def _pose_in_map_terms(frame, result):
    position = frame.local_to_map(np.asarray(result.position, dtype=float))
    world_to_camera_local = np.asarray(result.rotation, dtype=float)
    enu_to_local = frame.enu_to_local(position)
    grid_to_local = enu_to_local if frame.opk_frame == "local ENU" else frame.grid_to_local(position)
    world_to_camera = world_to_camera_local @ grid_to_local
    opk_enu_deg = None if frame.is_local else world_to_camera_to_opk(world_to_camera_local @ enu_to_local)
    covariance, std_units = _propagate_covariance(frame, position, result, grid_to_local)
    std = np.sqrt(np.clip(np.diag(covariance), 0.0, None))
    std[~np.isfinite(np.diag(covariance))] = np.nan
    return _MapPose(position, world_to_camera, world_to_camera_to_opk(world_to_camera), opk_enu_deg, covariance,
                    std, std_units)


@dataclass
class _MapTerms:
    """A pose on the map: the :class:`_MapPose`, the camera's WGS 84 longitude, latitude and height (None
    without a CRS), the meridian convergence at the camera (projected CRS) and the ground distance (m)."""

    pose: _MapPose
    geographic: object
    convergence_deg: object
    ground_distance_m: float


def _map_terms_many(frames, results):
    """:class:`_MapTerms` of many photos' poses (each in its own frame) as array operations over the photos,
    with a few PROJ calls for all of them (:func:`~.geodesy.frames.camera_terms`): the same steps as
    :func:`_pose_in_map_terms`, ``to_wgs84``, ``meridian_convergence_deg`` and :func:`_ground_distance`."""
    from .geodesy.frames import camera_terms, geodesic_distances, polar_rotations

    answers = [None] * len(frames)
    mapped = [k for k, frame in enumerate(frames) if not frame.is_local]
    for k in (k for k, frame in enumerate(frames) if frame.is_local):
        position_local = np.asarray(results[k].position, dtype=float)
        answers[k] = _MapTerms(_pose_in_map_terms(frames[k], results[k]), None, None,
                               _ground_distance(frames[k], position_local))
    if not mapped:
        return answers
    frames = [frames[k] for k in mapped]
    results = [results[k] for k in mapped]
    local = np.array([np.asarray(r.position, dtype=float) for r in results])
    world_to_camera_local = np.array([np.asarray(r.rotation, dtype=float) for r in results])
    covariance_local = np.array([np.asarray(r.covariance, dtype=float) for r in results])
    opk_local = np.array([np.asarray(r.opk_deg, dtype=float) for r in results])
    position, geographic_datum, local_jacobian, enu_to_local = camera_terms(frames, local)
    projected = np.array([frame.is_projected for frame in frames])
    grid_to_local = np.where(projected[:, None, None], polar_rotations(local_jacobian), enu_to_local)
    position_jacobian = np.where(projected[:, None, None],
                                 np.linalg.inv(np.where(projected[:, None, None], local_jacobian, np.eye(3))),
                                 np.swapaxes(enu_to_local, 1, 2))
    world_to_camera = world_to_camera_local @ grid_to_local
    opk = world_to_camera_to_opk(world_to_camera)
    opk_enu = world_to_camera_to_opk(world_to_camera_local @ enu_to_local)
    jacobian = np.zeros((len(frames), 6, 6))
    jacobian[:, :3, :3] = position_jacobian
    jacobian[:, 3:, 3:] = _angle_jacobians(opk_local, grid_to_local)
    covariance = jacobian @ covariance_local @ np.swapaxes(jacobian, 1, 2)
    variances = np.diagonal(covariance, axis1=1, axis2=2)
    std = np.sqrt(np.clip(variances, 0.0, None))
    std[~np.isfinite(variances)] = np.nan
    grid_north_enu = np.einsum("kji,kj->ki", enu_to_local, grid_to_local[:, :, 1])
    convergence = np.degrees(np.arctan2(grid_north_enu[:, 0], grid_north_enu[:, 1]))
    wgs84 = _to_wgs84_many(frames, position)
    distance = np.empty(len(frames))
    for indices in _by_crs(frames).values():
        centroid = np.array([frames[i].origin_geographic for i in indices])
        camera = geographic_datum[indices]
        distance[indices] = geodesic_distances(_geodesic(frames[indices[0]]), camera[:, 0], camera[:, 1],
                                               centroid[:, 0], centroid[:, 1])
    for j, k in enumerate(mapped):
        units = ("CRS units along the grid axes at the camera; degrees (radians in the covariance)" if projected[j]
                 else "metres east, north, up at the camera; degrees (radians in the covariance)")
        pose = _MapPose(position[j], world_to_camera[j], opk[j], opk_enu[j], covariance[j], std[j], units)
        answers[k] = _MapTerms(pose, wgs84[j], float(convergence[j]) if projected[j] else None, float(distance[j]))
    return answers


def _by_crs(frames):
    """{CRS: [index of its frames]} (frames of one GCP list share their CRS object)."""
    groups = {}
    for index, frame in enumerate(frames):
        groups.setdefault(id(frame.crs), []).append(index)
    return groups


def _to_wgs84_many(frames, map_xyz):
    """Each frame's ``to_wgs84`` of its row of ``map_xyz``, one PROJ call per CRS; the warning it may add goes
    to every frame of the CRS."""
    out = np.empty_like(map_xyz)
    for indices in _by_crs(frames).values():
        first = frames[indices[0]]
        before = list(first.warnings)
        out[indices] = first.to_wgs84(map_xyz[indices])
        added = [w for w in first.warnings if w not in before]
        for i in indices[1:]:
            frames[i].warnings.extend(w for w in added if w not in frames[i].warnings)
    return out


def _angle_jacobians(opk_local_deg, grid_to_local):
    """d(reported OPK)/d(local OPK) (k, 3, 3) by central differences of each angle (as :func:`_map_jacobian`)."""
    count = len(opk_local_deg)
    step_deg = np.degrees(_ANGLE_STEP_RAD)
    deltas = np.vstack([step_deg * np.eye(3), -step_deg * np.eye(3)])  # plus, then minus, per angle
    shifted = (opk_local_deg[:, None, :] + deltas[None]).reshape(-1, 3)
    turned = opk_to_world_to_camera(shifted) @ np.repeat(grid_to_local, 6, axis=0)
    opk = world_to_camera_to_opk(turned).reshape(count, 6, 3)
    return np.swapaxes(((opk[:, :3] - opk[:, 3:] + 180.0) % 360.0 - 180.0) / (2.0 * step_deg), 1, 2)


def _check_pixels_inside(gcps, camera):
    pixel = gcps.pixel_xy
    outside = pixels_outside(pixel, camera.width, camera.height)
    if outside.any():
        listed = listing(
            (f"{gcps.points[i].where} at column {pixel[i, 0]:g}, row {pixel[i, 1]:g}" for i in np.flatnonzero(outside)),
            separator="; ",
        )
        raise InputError(
            f"{listed}: outside the {camera.width} x {camera.height} px photo. Check the camera's image size "
            "(full resolution, or the size the GCPs were measured on) and that the pixels are column, row from "
            "the top-left corner."
        )


# Focal lengths outside this range of the photo's long side are fisheye or telescope territory, or a unit
# mix-up (a pixel size in mm given as micrometres, or the reverse).
PLAUSIBLE_FOCAL_RANGE = (0.2, 20.0)


def _check_one_point(gcps, crs):
    """Refuse GCPs that are all one map point (the solver would call them collinear)."""
    xyz = gcps.map_xyz
    if np.max(np.abs(xyz - xyz[0])) > IDENTICAL_OBJECT_FRACTION * max(1.0, float(np.max(np.abs(xyz)))):
        return
    raise DegenerateGeometryError(
        f"All {len(gcps)} GCPs{_in_photo(gcps, 'of')} are at one map point "
        f"({', '.join(f'{v:.10g}' for v in xyz[0])} in {crs_label(crs)}): one point's coordinates copied to every "
        "row? Give each GCP its own map coordinates."
    )


def _focal_warnings(camera):
    if getattr(camera, "focal_px", None) is None:
        return []
    ratio = camera.focal_px / max(camera.width, camera.height)
    low, high = PLAUSIBLE_FOCAL_RANGE
    if low <= ratio <= high:
        return []
    return [
        f"The focal length, {camera.focal_px:.4g} px, is {ratio:.3g} times the photo's long side "
        f"({max(camera.width, camera.height)} px): frame cameras lie between {low:g} and {high:g}. Check the "
        "focal length and the pixel size and their units (mm against micrometres)."
    ]


def _check_duplicate_ids(gcps, robust):
    """One GCP id twice in a photo: kept for robust estimation (which flags the wrong one), else refused."""
    repeated = repeated_ids(gcps.ids)
    if not repeated or (robust and len(gcps) >= MIN_POINTS):
        return
    listed = listing(
        (f"{gcp_id!r} ({', '.join(_line_of(gcps.points[r]) for r in rows)})" for (_, gcp_id), rows in repeated.items()),
        separator="; ",
    )
    raise DuplicatePointError(
        f"GCP id {listed} appears more than once{_in_photo(gcps)}: at most one of each can be right. Delete or rename "
        f"the wrong row, or use robust estimation{'' if len(gcps) >= MIN_POINTS else ' (with 5 or more GCPs)'} to flag it."
    )


def _line_of(point):
    return "line " + str(point.line) if point.line is not None else "no line"


def _in_photo(gcps, preposition="in"):
    return f" {preposition} photo {gcps.images[0]!r}" if len(gcps.images) == 1 and gcps.images[0] else ""


def _check_shared_pixels(gcps, robust):
    """Different ground points on one pixel: refused unless robust estimation has enough GCPs to decide."""
    pixel = gcps.pixel_xy
    xyz = gcps.map_xyz
    close = close_pairs(pixel, SAME_PIXEL_PX)
    gap_ground = np.linalg.norm(np.nan_to_num(xyz[close[:, 0], :2] - xyz[close[:, 1], :2]), axis=-1)
    pairs = close[gap_ground > 0]
    gap_ground = gap_ground[gap_ground > 0]
    if not len(pairs):
        return []
    listed = listing(
        (f"{gcps.points[i].id!r} and {gcps.points[j].id!r} "
         f"({np.linalg.norm(pixel[i] - pixel[j]):.2g} px apart in the photo, "
         f"{ground:.4g} map units apart on the ground)"
         for (i, j), ground in zip(pairs.tolist(), gap_ground)),
        separator="; ",
    )
    photo = _in_photo(gcps, "of")
    if robust and len(gcps) >= MIN_POINTS:
        return [f"GCPs {listed}{photo} share a pixel: robust estimation decides which is wrong."]
    raise DuplicatePointError(
        f"GCPs {listed}{photo} are different ground points on one pixel: at least one is misplaced. Fix or "
        f"remove it{'' if len(gcps) >= MIN_POINTS else f' (with {len(gcps)} GCPs robust estimation cannot decide)'}."
    )


def _fill_heights(gcps, crs, dem, height):
    """GCPs with missing heights (NaN) get them from the DEM, or the constant ``height``; else refused."""
    z = gcps.map_xyz[:, 2].copy()
    missing = ~np.isfinite(z)
    notes = []
    if not missing.any():
        if dem is not None or height is not None:
            notes.append("every GCP has its own height; the DEM or constant height was not used for them")
        return gcps, notes
    ids = [gcps.points[i].id for i in np.flatnonzero(missing)]
    if dem is not None:
        xyz = gcps.map_xyz
        with input_failures({"the DEM": dem}):
            z[missing] = sample_dem(dem, xyz[missing, 0], xyz[missing, 1], crs, ids=ids)
        notes.append(f"heights of GCP(s) {listing(ids)} from the DEM {dem}; {DEM_HEIGHTS_NOTE}")
    elif height is not None:
        if not np.isfinite(float(height)):
            raise InputError(f"The constant height must be a finite number, got {height!r}.")
        z[missing] = float(height)
        notes.append(f"GCP(s) {listing(ids)} were given the constant height {float(height):g}")
    else:
        raise InputError(
            f"GCP(s) {listing(repr(i) for i in ids)}{_in_photo(gcps)} have no height: give a DEM, a constant height, "
            "or a Z column in the GCP list."
        )
    return gcps.with_heights(z), notes


def _refuse_ambiguous(gcps, photo, frame, result):
    solutions = list(getattr(result, "solutions", []) or [])
    candidates = [frame.local_to_map(np.asarray(s.position, dtype=float)) for s in solutions]
    if not candidates:
        candidates = [frame.local_to_map(np.asarray(result.position, dtype=float))]
    listed = "; ".join("(" + ", ".join(f"{v:.3f}" for v in c) + ")" for c in candidates)
    name = f"Photo {photo!r}" if photo else "The photo"
    if len(candidates) > 1:
        fit = f"{len(candidates)} camera positions fit them exactly, in {crs_label(frame.crs)}: {listed}."
    else:
        fit = (f"The one pose in front of the camera that fits them, at {listed} in {crs_label(frame.crs)}, "
               "cannot be checked.")
    raise AmbiguousPoseError(
        f"{name} has only {len(gcps)} GCPs ({', '.join(gcps.ids)}): three points leave no redundancy, so a "
        f"blunder or a wrong pose among the several that fit three points goes unnoticed. {fit} Add a GCP, or "
        "give the rough camera position (x, y, z in the GCPs' CRS) as initial_position, INITIAL_POSITION in "
        "QGIS's Orient image, to accept the nearest pose.",
        candidates=candidates,
    )


def _opk_in_frame(opk_local_deg, frame_to_local):
    """OPK (degrees) of the same attitude when the world axes are ``frame_to_local`` instead of local ones."""
    return world_to_camera_to_opk(opk_to_world_to_camera(opk_local_deg) @ frame_to_local)


def _propagate_covariance(frame, position, result, grid_to_local):
    """The 6x6 covariance carried from the local frame to the reported position axes and OPK frame.

    Position: through d(map)/d(local) at the camera for a projected CRS (grid units, the grid scale
    included), or the rotation to east-north-up at the camera otherwise (metres). Angles: through the
    derivative of the reported OPK with respect to the local OPK (numerical; nearly the identity).
    """
    jacobian, units = _map_jacobian(frame, position, result, grid_to_local)
    covariance = np.asarray(result.covariance, dtype=float)
    return jacobian @ covariance @ jacobian.T, units


def _map_jacobian(frame, position, result, grid_to_local):
    """d(reported position, OPK)/d(local position, OPK) (6x6) at the camera, and the units it gives."""
    if frame.is_local:
        return np.eye(6), "metres in the local frame; degrees (radians in the covariance)"
    if frame.is_projected:
        position_jacobian = np.linalg.inv(frame.local_jacobian(position))
        units = "CRS units along the grid axes at the camera; degrees (radians in the covariance)"
    else:
        position_jacobian = frame.enu_to_local(position).T
        units = "metres east, north, up at the camera; degrees (radians in the covariance)"
    opk_local = np.asarray(result.opk_deg, dtype=float)
    angle_jacobian = np.empty((3, 3))
    step_deg = np.degrees(_ANGLE_STEP_RAD)
    for k in range(3):
        delta = np.zeros(3)
        delta[k] = step_deg
        plus = _opk_in_frame(opk_local + delta, grid_to_local)
        minus = _opk_in_frame(opk_local - delta, grid_to_local)
        angle_jacobian[:, k] = ((plus - minus + 180.0) % 360.0 - 180.0) / (2.0 * step_deg)
    jacobian = np.zeros((6, 6))
    jacobian[:3, :3] = position_jacobian
    jacobian[3:, 3:] = angle_jacobian
    return jacobian, units


def _geodesic(frame):
    """GeographicLib's geodesics on the CRS's ellipsoid, as PROJ carries them (``pyproj.Geod``: the same
    algorithms, compiled, about 50 times faster than the Python port on a footprint's 33 vertices)."""
    return per_crs(frame.crs, "geod", lambda: pyproj.Geod(a=frame.semi_major_metre, f=frame.flattening))


def _ground_distance(frame, position_local):
    """Ground distance (m) from the camera's nadir to the control centroid: geodesic on the CRS's ellipsoid."""
    if frame.is_local:
        return float(np.hypot(position_local[0], position_local[1]))
    camera = frame.local_to_geographic(position_local)
    centroid = frame.origin_geographic
    return float(_geodesic(frame).inv(float(camera[0]), float(camera[1]), float(centroid[0]), float(centroid[1]))[2])


def _border_pixels(camera):
    """Pixels around the photo's border, clockwise from the top-left corner (GDAL convention)."""
    t = np.linspace(0.0, 1.0, FOOTPRINT_EDGE_SAMPLES, endpoint=False)
    w, h = float(camera.width), float(camera.height)
    top = np.column_stack([t * w, np.zeros_like(t)])
    right = np.column_stack([np.full_like(t, w), t * h])
    bottom = np.column_stack([w - t * w, np.full_like(t, h)])
    left = np.column_stack([np.zeros_like(t), h - t * h])
    return np.vstack([top, right, bottom, left])


def _footprint(orientation, frame, position_local, world_to_camera_local, local_xyz, dem, warnings):
    """The photo's outline on the ground: its border's rays cast on the DEM (a projected CRS) or on the
    mean control height (:mod:`~resection.core.products.ground`, on the curved Earth); its area on the
    ellipsoid by GeographicLib."""
    from .geodesy.photo_frame import PhotoFrame
    from .products.ground import HIT, constant_surface, pixel_to_ground

    pixels = _border_pixels(orientation.camera)
    photo_frame = PhotoFrame(orientation)
    ring_map = surface = None
    if dem is not None and not frame.is_local and frame.is_projected:
        ring_map, surface = _footprint_on_dem(orientation, photo_frame, pixels, dem, warnings)
    if ring_map is None:
        mean_height = orientation.mean_control_height
        ring_map, status = pixel_to_ground(orientation, pixels, constant_surface(photo_frame, mean_height), photo_frame)
        if not np.all(status == HIT):
            warnings.append(
                "Part of the photo's border looks above the horizon (or level), or the camera is below the mean "
                "control height: no footprint is given."
            )
            return None
        surface = (
            f"the mean control height ({mean_height:.3f})" + ("" if dem is None else "; the DEM footprint needs a "
                                                              "projected CRS")
        )
    closed = np.vstack([ring_map, ring_map[:1]])
    footprint = {
        "surface": surface,
        "ring": [[float(v) for v in p] for p in closed],
        "area_m2": None,
    }
    if frame.is_local:
        x, y = closed[:, 0], closed[:, 1]
        footprint["area_m2"] = float(abs(np.dot(x[:-1], y[1:]) - np.dot(x[1:], y[:-1])) / 2.0)
        footprint["area_on"] = "the local frame's horizontal plane"
        return footprint
    lon_lat = frame.map_to_geographic(ring_map)
    area, perimeter = _geodesic(frame).polygon_area_perimeter(lon_lat[:, 0], lon_lat[:, 1])
    footprint["area_m2"] = float(abs(area))
    footprint["perimeter_m"] = float(perimeter)
    footprint["area_on"] = "the ellipsoid of the GCP CRS (GeographicLib geodesic polygon)"
    footprint["ring_lonlat"] = [[float(v) for v in p] for p in np.vstack([lon_lat[:, :2], lon_lat[:1, :2]])]
    return footprint


def _footprint_on_dem(orientation, photo_frame, pixels, dem, warnings):
    """Border rays cast on the DEM; (None, None) when some ray misses."""
    from .products.ground import HIT, constant_surface, pixel_to_ground, read_dem_surface

    # Read the DEM around the footprint on the mean control height, generously (an oblique or hilly view
    # reaches further).
    plane = constant_surface(photo_frame, orientation.mean_control_height)
    reach, status = pixel_to_ground(orientation, pixels, plane, photo_frame)
    if not np.all(status == HIT):
        return None, None
    spread = np.ptp(reach[:, :2], axis=0).max()
    left, bottom = reach[:, :2].min(axis=0) - spread
    right, top = reach[:, :2].max(axis=0) + spread
    try:
        surface = read_dem_surface(dem, orientation.crs, bounds=(left, bottom, right, top), frame=photo_frame)
    except InputError as error:
        warnings.append(f"Footprint on the mean control height instead of the DEM: {error}")
        return None, None
    warnings.extend(w for w in surface.warnings if w not in warnings)
    points, status = pixel_to_ground(orientation, pixels, surface, photo_frame)
    if not np.all(status == HIT):
        warnings.append(
            f"{int(np.sum(status != HIT))} of the photo's border rays miss the DEM: footprint on the mean control "
            "height instead."
        )
        return None, None
    return points, f"the DEM {dem}"


def _method(frame, robust, threshold_px, n, calibration=None):
    frame_text = (
        "in the control's own Cartesian frame (no CRS)" if frame.is_local else
        f"in a local east-north-up frame at the control centroid (PROJ: {crs_label(frame.crs)} -> geographic "
        "-> +proj=cart -> +proj=topocentric)"
    )
    robust_text = (
        f"; blunders flagged by consensus over three-point samples (threshold {threshold_px:.3g} px)"
        if robust and threshold_px is not None else ""
    )
    return (
        f"Space resection of {n} GCPs by Chon and Sastry's inner-product method {frame_text}: position from the "
        "inner-product condition, closed-form attitude, joint maximum-likelihood refinement of the six "
        f"parameters on the pixel residuals{robust_text}"
        + (f"; self-calibration of the camera ({calibration['model']}, start: {calibration['start']})"
           if calibration and calibration.get("estimated") else "")
        + (f"; with priors on the pose (held fixed: {', '.join(calibration['covariance_fixed'])})"
           if calibration and calibration.get("covariance_fixed") else
           "; with priors on the pose" if calibration and calibration.get("priors") else "")
    )
