"""Monoplotting: from an oriented photo to the map and back, on a curved Earth, with what the terrain hides.

:func:`image_to_ground` casts the rays of photo pixels to the DEM (the first intersection from the camera)
or to a constant height (many rays at once through the DEM's patches, :mod:`~resection.core.products.
patch_cast`; a few by the march of :class:`~resection.core.products.ground.RayCaster`);
:func:`ground_to_image` projects map points into the photo and, with a DEM, says which of them the terrain
hides from the camera. Both work in the photo's local east-north-up frame
(:mod:`resection.core.geodesy.photo_frame`), with the DEM's heights in their own vertical datum, and are
vectorised over the points.

Conventions: pixels are (column, row), GDAL's (the top-left corner of the photo at (0, 0), the centre of the
first pixel at (0.5, 0.5)); map points are (x, y, z) in the orientation's CRS, z in its height system.
"""

from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np

from . import ground
from .patch_cast import caster_for
from ..errors import InputError
from ..geodesy.frames import metres_per_unit
from ..geodesy.photo_frame import PhotoFrame
from ..geodesy.utm import projected_orientation

# A point counts as hidden when the terrain cuts its line of sight this far (in DEM cells) before it.
HIDDEN_MARGIN_CELLS = 0.5


@dataclass
class GroundResult:
    """``map_xyz`` (n, 3) in the orientation's CRS (NaN where missed), ``hit`` (n,), ``status`` (n,)
    (``ground.HIT``, ``ground.ABOVE_HORIZON``, ``ground.MISSED``), ``distance_m`` (n,) from the camera."""

    map_xyz: np.ndarray
    hit: np.ndarray
    status: np.ndarray
    distance_m: np.ndarray
    crs: object = None
    warnings: List[str] = field(default_factory=list)


@dataclass
class ImageResult:
    """``pixel_xy`` (n, 2) (NaN behind the camera), ``in_front`` (n,), ``inside`` (n,: within the photo),
    ``visible`` (n,: not hidden by the terrain; None without a DEM), and the map points used (with the
    heights taken from the DEM or the constant height where none were given)."""

    pixel_xy: np.ndarray
    in_front: np.ndarray
    inside: np.ndarray
    visible: Optional[np.ndarray]
    map_xyz: np.ndarray
    warnings: List[str] = field(default_factory=list)


def _prepared(orientation):
    orientation = projected_orientation(orientation)
    orientation._need_camera()
    frame = PhotoFrame(orientation)
    return orientation, frame


def _points(values, columns, what):
    array = np.asarray(values, dtype=float)
    if array.ndim == 1 and array.size in columns:
        array = array[None, :]
    if array.ndim != 2 or array.shape[1] not in columns:
        raise InputError(f"{what} must be an (n, {' or '.join(str(c) for c in columns)}) array, got shape "
                         f"{np.shape(values)}.")
    return array


def image_to_ground(orientation, pixel_xy, dem=None, height=None):
    """Where the rays of photo pixels ``pixel_xy`` (n, 2, GDAL convention) meet the ground: the DEM (a
    raster path; the first intersection from the camera) or, without one, the constant ``height`` (in the
    orientation's height system; default its mean control height). Returns a :class:`GroundResult`."""
    orientation, frame = _prepared(orientation)
    pixels = _points(pixel_xy, (2,), "pixel_xy")
    if not np.all(np.isfinite(pixels)):
        raise InputError("pixel_xy holds NaN or infinite values.")
    surface = ground.surface_for_photo(orientation, dem, height, frame)
    normalised = orientation.camera.pixel_to_normalised(pixels)
    points, distance, status = caster_for(frame, surface, len(pixels)).cast_camera(normalised)
    hit = status == ground.HIT
    result_warnings = list(frame.warnings) + list(surface.warnings)
    if len(pixels) and not hit.any():
        try:
            ground.seen_ground_message(status, orientation.image)
        except InputError as error:  # here a result (nothing hit), with the reason
            result_warnings.append(str(error))
    return GroundResult(ground.to_map_heights(frame, points), hit, status, distance, orientation.crs,
                        [w for w in result_warnings if w])


def ground_to_image(orientation, map_xyz, dem=None, height=None):
    """Photo pixels (GDAL convention) of map points ``map_xyz`` ((n, 3) in the orientation's CRS, or (n, 2)
    or NaN heights: the heights then come from the DEM, or the constant ``height``, or the orientation's
    mean control height). With ``dem`` (a raster path) also ``visible``: False where the terrain hides the
    point from the camera (its line of sight passes below the DEM before it). Returns an :class:`ImageResult`."""
    orientation, frame = _prepared(orientation)
    points = _points(map_xyz, (2, 3), "map_xyz")
    if points.shape[1] == 2:
        points = np.column_stack([points, np.full(len(points), np.nan)])
    if not np.all(np.isfinite(points[:, :2])):
        raise InputError("map_xyz holds NaN or infinite x or y values.")
    surface = None
    result_warnings = list(frame.warnings)
    if dem is not None:
        surface = ground.read_dem_surface(dem, orientation.crs, frame=frame)
        result_warnings += surface.warnings
    missing = ~np.isfinite(points[:, 2])
    local = np.empty((len(points), 3))
    given = np.flatnonzero(~missing)
    if len(given):
        local[given] = frame.map_to_local(points[given])
    if missing.any():
        ellipsoidal = _ground_heights(orientation, frame, surface, height, points[missing])
        local[missing] = frame.ellipsoidal_to_local(points[missing, 0], points[missing, 1], ellipsoidal)
        draped = np.column_stack([points[missing, :2], ellipsoidal])
        points[missing, 2] = ground.to_map_heights(frame, draped)[:, 2]
    camera_xyz = local @ frame.local_to_camera.T
    in_front = camera_xyz[:, 2] > 0
    with np.errstate(invalid="ignore", divide="ignore"):
        pixels = orientation.camera.project(camera_xyz)
    pixels[~in_front] = np.nan
    camera = orientation.camera
    with np.errstate(invalid="ignore"):
        inside = in_front & (pixels[:, 0] >= 0) & (pixels[:, 0] <= camera.width) & (pixels[:, 1] >= 0) & (
            pixels[:, 1] <= camera.height)
    visible = None
    if surface is not None:
        visible = in_front & ~hidden(frame, surface, local)
    return ImageResult(pixels, in_front, inside, visible, points, result_warnings)


def _ground_heights(orientation, frame, surface, height, points):
    """Ellipsoidal heights of map points without one: the DEM's, else the constant height's."""
    if surface is None:
        surface = ground.surface_for_photo(orientation, None, height, frame)
        return np.full(len(points), surface.height)
    heights = surface.height_at(points[:, 0], points[:, 1])
    outside = ~np.isfinite(heights)
    if outside.any():
        raise InputError(
            f"{int(outside.sum())} of the {len(points)} points without a height lie outside the DEM "
            f"{surface.source} (or on its voids), e.g. ({points[outside][0, 0]:.3f}, {points[outside][0, 1]:.3f}): "
            "give their heights, or a DEM that covers them."
        )
    return heights


def hidden(frame, surface, local_xyz):
    """Whether the terrain hides each point (local (n, 3), metres from the camera): the ray towards it
    meets the DEM more than ``HIDDEN_MARGIN_CELLS`` cells before it."""
    return hidden_by(caster_for(frame, surface, len(local_xyz)), local_xyz)


def hidden_by(caster, local_xyz, threads=None):
    """:func:`hidden` with a caster made already (:class:`~resection.core.products.ground.RayCaster` or
    :class:`~resection.core.products.patch_cast.PatchCaster`)."""
    local_xyz = np.asarray(local_xyz, dtype=float).reshape(-1, 3)
    distance = np.linalg.norm(local_xyz, axis=1)
    result = np.zeros(len(local_xyz), bool)
    seen = distance > 0
    if not seen.any():
        return result
    directions = local_xyz[seen] / distance[seen, None]
    _, hit_distance, status = caster.cast(directions, threads=threads)
    frame, surface = caster.frame, caster.surface
    cell_m = surface.cell_size * (1.0 if frame.crs is None else metres_per_unit(frame.crs))
    margin = HIDDEN_MARGIN_CELLS * cell_m
    result[seen] = (status == ground.HIT) & (hit_distance < distance[seen] - margin)
    return result
