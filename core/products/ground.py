"""Photo pixel -> ground point: the camera ray met with a DEM or a constant height, on a curved Earth.

Rays are straight in the photo's local east-north-up frame (:class:`~resection.core.geodesy.photo_frame.
PhotoFrame`: PROJ through geocentric coordinates), not in the map grid. Each ray becomes three polynomials
in its distance from the camera, map x(t), y(t) and ellipsoidal height h(t) (:class:`~resection.core.
geodesy.photo_frame.RayMap`), and is marched through the DEM grid as it is (its cells in the orientation's
CRS, the heights converted from the DEM's own vertical datum to ellipsoidal heights).

The march runs from where the ray comes down to a little above the DEM's highest point to where it passes
a little below its lowest (or leaves the DEM), in steps that move it at most half a DEM cell across the
grid, finds the first step where the ray passes from above the surface to on or below it (so a ridge in
front is hit before the valley behind it), and refines that step by regula falsi (Illinois). The steps of
one ray are capped at ``MAX_MARCH_SAMPLES``: a ray grazing a large DEM with much relief at a low angle then
takes longer steps and can pass over a feature narrower than a step. A constant height is met exactly
(a root of h(t)). Rays that never reach the ground give NaN with a status:

* ``ABOVE_HORIZON``: the ray never comes down to the ground's height (it points up, or over the horizon);
* ``MISSED``: the ray leaves the DEM (or the reach around the camera), or the camera is below the
  surface, before it meets the ground.
"""

import math
import os
import warnings
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import List

import numpy as np
from pyproj import CRS
from scipy import ndimage

from ..errors import InputError
from ..geodesy.dem import undeclared_voids
from ..geodesy.frames import horizontal_crs, metres_per_unit  # noqa: F401 (also offered here)
from ..geodesy.photo_frame import PhotoFrame
from ..io import rasters

HIT, ABOVE_HORIZON, MISSED = 0, 1, 2
MAX_MARCH_SAMPLES = 4096
REFINE_STEPS = 30
DEM_READ_MAX_CELLS = 4096 * 4096
# Samples per ray computed at once, and rays in one group (so the arrays stay within a few MB).
MARCH_CHUNK = 8
SKIP_CHUNK = 4
# The march first skips, in steps of half this many cells, what lies above the highest cell around.
SKIP_BLOCK = 8
RAY_GROUP = 32768
# A constant ground is reached out to this many times the camera's height above it, or twice the distance
# to its horizon when that is farther (and at most this far).
CONSTANT_REACH_FACTOR = 50.0
CONSTANT_REACH_MAX_M = 500_000.0


@dataclass
class Surface:
    """The ground: ellipsoidal heights on a regular grid (``heights`` rows x cols, NaN = no data;
    ``transform`` an affine in the orientation's horizontal CRS), or a constant ``height`` (ellipsoidal)
    when ``heights`` is None. ``native``: the cells are the DEM's own, unresampled. ``dem_crs``: the DEM's
    CRS; ``heights_model``: how its heights were made ellipsoidal (None: they were given so);
    ``void_value``: an undeclared void value found in it; ``warnings``: what the user should know."""

    heights: np.ndarray = None
    transform: object = None
    height: float = None
    source: str = ""
    native: bool = False
    dem_crs: object = None
    heights_model: object = None
    void_value: float = None
    warnings: List[str] = field(default_factory=list)

    @classmethod
    def constant(cls, height):
        height = float(height)
        if not np.isfinite(height):
            raise InputError(f"The ground height must be finite, got {height!r}.")
        return cls(height=height, source=f"constant height {height:g}")

    @property
    def z_range(self):
        if self.heights is None:
            return self.height, self.height
        return float(np.nanmin(self.heights)), float(np.nanmax(self.heights))

    @property
    def cell_size(self):
        if self.heights is None:
            return np.inf
        return float(min(abs(self.transform.a), abs(self.transform.e)))

    @property
    def bounds(self):
        """(left, bottom, right, top) of the grid in the orientation's CRS."""
        rows, cols = self.heights.shape
        xs, ys = apply_affine(self.transform, np.array([0.0, cols, 0.0, cols]), np.array([0.0, 0.0, rows, rows]))
        return float(xs.min()), float(ys.min()), float(xs.max()), float(ys.max())

    def height_at(self, x, y):
        """Bilinear heights at map x, y (any shape); NaN outside the grid or next to a no-data cell."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        if self.heights is None:
            return np.full(np.broadcast(x, y).shape, self.height)
        col, row = apply_affine(~self.transform, x, y)
        return ndimage.map_coordinates(
            self.heights, [np.asarray(row) - 0.5, np.asarray(col) - 0.5], order=1, mode="constant",
            cval=np.nan, prefilter=False,
        )


def _horner(coefficients, tau):
    """Polynomials (degree + 1, n) at ``tau`` ((n,) or (n, k)), by Horner's rule in place."""
    shape = (slice(None),) + (None,) * (tau.ndim - 1)
    result = coefficients[-1][shape] * tau
    for m in range(len(coefficients) - 2, 0, -1):
        result += coefficients[m][shape]
        result *= tau
    result += coefficients[0][shape]
    return result


def surface_for_photo(orientation, dem=None, height=None, frame=None):
    """The ground under a photo: the DEM (a raster path) in the orientation's CRS, else the constant
    ``height`` (in the orientation's height system), else the orientation's mean control height; refused
    when there is none of them. Heights are made ellipsoidal (see :class:`Surface`)."""
    frame = frame or PhotoFrame(orientation)
    if dem is not None:
        return read_dem_surface(dem, orientation.crs, frame=frame)
    if height is None:
        height = getattr(orientation, "mean_ground_height", None)
        if height is None:
            height = getattr(orientation, "mean_control_height", None)
    if height is None:
        raise InputError("Give a DEM or a ground height: the orientation records no mean control height.")
    return constant_surface(frame, height)


def constant_surface(frame, height):
    """A constant ground ``height`` in the orientation's height system, as an ellipsoidal height (taken
    at the camera's nadir when the orientation's heights are not ellipsoidal: a geoid's slope over the
    photo then tilts it slightly)."""
    surface = Surface.constant(height)
    if not frame.orientation_heights.identity:
        surface.height = float(frame.orientation_heights.ellipsoidal(frame.position[0], frame.position[1], height))
    return surface


def apply_affine(affine, x, y):
    """``affine * (x, y)`` on arrays, spelled out (the operator's spelling changed across affine versions)."""
    return affine.a * x + affine.b * y + affine.c, affine.d * x + affine.e * y + affine.f


def same_horizontal_crs(crs_a, crs_b):
    """Whether two CRSs share their horizontal part (names and vertical parts ignored)."""
    return horizontal_crs(crs_a).equals(horizontal_crs(crs_b), ignore_axis_order=True)


def read_dem_surface(dem_path, crs, bounds=None, band=1, max_cells=DEM_READ_MAX_CELLS, frame=None):
    """A DEM as a :class:`Surface` in ``crs``, reprojected when the DEM's CRS differs.

    ``bounds`` (left, bottom, right, top) in ``crs`` limits what is read; the grid is decimated when
    it would exceed ``max_cells`` cells (so memory stays bounded for a large DEM). With ``frame`` (a
    :class:`PhotoFrame`) the heights are converted from the DEM's vertical datum to ellipsoidal heights.
    A DEM without a nodata value whose voids hold -9999 (or another usual void value far below its heights)
    has them taken as voids, with a warning.
    """
    crs = CRS.from_user_input(crs)
    try:
        dataset = rasters.open_raster(dem_path)
    except rasters.raster_errors() as error:
        raise InputError(f"Cannot open the DEM {dem_path}: {rasters.gdal_detail(error)}") from None
    with dataset:
        if dataset.crs is None:
            raise InputError(f"The DEM {dem_path} has no CRS: assign one (e.g. with gdal_edit -a_srs).")
        dem_crs = dataset.crs
        same_crs = same_horizontal_crs(dem_crs, crs)
        dem_bounds = tuple(dataset.bounds)
        dem_bounds_in_crs = dem_bounds if same_crs else rasters.transform_bounds(dem_crs, crs, *dem_bounds)
        left, bottom, right, top = dem_bounds_in_crs
        if bounds is not None:
            left, bottom = max(left, bounds[0]), max(bottom, bounds[1])
            right, top = min(right, bounds[2]), min(top, bounds[3])
        if right <= left or top <= bottom:
            raise InputError(f"The DEM {dem_path} does not cover the photo's footprint.")
        cell = min(abs(dataset.res[0]), abs(dataset.res[1]))
        if not same_crs:
            # Cell size carried over through the bounds' scale between the two CRSs.
            scale = (dem_bounds_in_crs[2] - dem_bounds_in_crs[0]) / (dem_bounds[2] - dem_bounds[0])
            cell *= abs(scale)
        # One cell of margin so bilinear sampling reaches the edge of the requested area.
        left, bottom, right, top = left - cell, bottom - cell, right + cell, top + cell
        cells = (right - left) / cell * (top - bottom) / cell
        if cells > max_cells:
            cell *= np.sqrt(cells / max_cells)
        width = max(int(np.ceil((right - left) / cell)), 2)
        height = max(int(np.ceil((top - bottom) / cell)), 2)
        transform = rasters.from_origin(left, top, cell, cell)
        heights = np.full((height, width), np.nan, dtype=np.float64)
        nodata = dataset.nodata
        native = same_crs and cells <= max_cells
        surface_warnings = []
        if native:
            # Read on the DEM's own grid: no resampling of the heights.
            window = rasters.window_from_bounds(left, bottom, right, top, dataset.transform).rounded()
            heights = read_window_padded(dataset, band, window)
            transform = dataset.window_transform(window)
            void, message = undeclared_voids(heights, nodata, dem_path)
            if void is not None:
                heights[heights == void] = np.nan
        else:
            void, message = _undeclared_voids_of(dataset, band, dem_path)
            rasters.reproject(dataset, heights, transform, crs.to_wkt(), src_nodata=nodata if void is None else void,
                              dst_nodata=np.nan, resampling="bilinear", band=band)
        if message:
            surface_warnings.append(message)
    if not np.any(np.isfinite(heights)):
        raise InputError(f"The DEM {dem_path} holds no heights over the photo's footprint.")
    surface = Surface(heights=heights, transform=transform, source=str(dem_path), native=native, dem_crs=dem_crs,
                      void_value=void, warnings=surface_warnings)
    if frame is not None:
        _make_ellipsoidal(surface, frame)
    return surface


def _undeclared_voids_of(dataset, band, dem_path):
    """Undeclared voids (see :func:`~resection.core.geodesy.dem.undeclared_voids`) from a read of the
    whole band, decimated (nearest) to at most a million cells."""
    if dataset.nodata is not None:
        return None, None
    step = max(1, int(math.ceil(math.sqrt(dataset.width * dataset.height / 1e6))))
    shape = (max(1, dataset.height // step), max(1, dataset.width // step))
    return undeclared_voids(dataset.read(band, out_shape=shape), None, dem_path)


def _make_ellipsoidal(surface, frame):
    """Convert the surface's heights from the DEM's vertical datum to ellipsoidal heights, through an
    offset and scale computed by PROJ on a lattice of the grid and interpolated bilinearly (the geoid is
    smooth at that spacing)."""
    model = frame.heights_of(surface.dem_crs, f"the DEM {surface.source}")
    surface.heights_model = model
    if model.warning:
        surface.warnings.append(model.warning)
    if model.identity:
        return
    rows, cols = surface.heights.shape
    lattice_rows, lattice_cols = (np.unique(np.linspace(0, n - 1, min(n, 33)).round()) for n in (rows, cols))
    lattice_x, lattice_y = apply_affine(surface.transform, lattice_cols[None, :] + 0.5, lattice_rows[:, None] + 0.5)
    offset, scale = model.offset_and_scale(*np.broadcast_arrays(lattice_x, lattice_y))
    row_index = np.interp(np.arange(rows), lattice_rows, np.arange(len(lattice_rows)))
    col_index = np.interp(np.arange(cols), lattice_cols, np.arange(len(lattice_cols)))
    where = np.meshgrid(row_index, col_index, indexing="ij")
    offset = ndimage.map_coordinates(offset, where, order=1, mode="nearest")
    scale = ndimage.map_coordinates(scale, where, order=1, mode="nearest")
    surface.heights = offset + scale * surface.heights


def read_window_padded(dataset, band, window):
    """Heights (float64, NaN = no data) of ``window``, NaN where it reaches past the raster (read
    directly: rasterio's boundless reads go through a warped VRT, which is slow)."""
    col0, row0 = int(window.col_off), int(window.row_off)
    width, height = int(window.width), int(window.height)
    heights = np.full((height, width), np.nan)
    read_col0, read_row0 = max(col0, 0), max(row0, 0)
    read_col1, read_row1 = min(col0 + width, dataset.width), min(row0 + height, dataset.height)
    if read_col1 > read_col0 and read_row1 > read_row0:
        window = rasters.Window(read_col0, read_row0, read_col1 - read_col0, read_row1 - read_row0)
        data = dataset.read(band, window=window, masked=True)
        heights[read_row0 - row0:read_row1 - row0, read_col0 - col0:read_col1 - col0] = np.ma.filled(
            data.astype(np.float64), np.nan)
    return heights


class RayCaster:
    """Rays from a photo's camera (unit directions in its local frame) met with a :class:`Surface`."""

    def __init__(self, frame, surface):
        self.frame, self.surface = frame, surface
        camera_height = frame.camera_height
        z_min, z_max = surface.z_range
        self.lift = 1e-3 * max(1.0, z_max - z_min)
        if surface.heights is not None:
            left, bottom, right, top = surface.bounds
            corners_x, corners_y = np.meshgrid([left, right, 0.5 * (left + right)], [bottom, top, 0.5 * (bottom + top)])
            corners = [frame.ellipsoidal_to_local(corners_x.ravel(), corners_y.ravel(), np.full(9, z))
                       for z in (z_min - 10 * self.lift, z_max + 10 * self.lift)]
            corners = np.vstack(corners)
            self.reach = None
        else:
            above = max(camera_height - surface.height, 1.0)
            horizon = math.sqrt(2.0 * 6.371e6 * above)
            self.reach = min(max(CONSTANT_REACH_FACTOR * above, 2.0 * horizon), CONSTANT_REACH_MAX_M)
            drop = self.reach**2 / (2 * 6.3e6)
            corners = np.array([[-self.reach, -self.reach, surface.height - camera_height - drop - 1.0],
                                [self.reach, self.reach, max(surface.height - camera_height + 1.0, 0.0)]])
        margin = 1.0 + 1e-3 * np.ptp(corners, axis=0)
        self.box = np.array([corners.min(axis=0) - margin, corners.max(axis=0) + margin])
        self.ray_map = frame.ray_map(self.box)
        if surface.heights is not None:  # built once here: the ray groups share them, in threads
            self._padded_heights = np.pad(surface.heights, 1, constant_values=np.nan)
            self._maxima = self._block_maxima_of(self._padded_heights)

    def cast(self, directions, threads=None):
        """Ground points (n, 3) as map x, y and ellipsoidal height, the distance from the camera along
        each ray (n,, metres) and the status (n,) of HIT / ABOVE_HORIZON / MISSED; NaN where not HIT.
        ``threads``: groups of rays cast at once (default: the machine's CPU count)."""
        directions = np.asarray(directions, dtype=float).reshape(-1, 3)
        n = len(directions)
        points = np.full((n, 3), np.nan)
        distance = np.full(n, np.nan)
        status = np.full(n, MISSED, dtype=np.int8)
        parts = [slice(start, start + RAY_GROUP) for start in range(0, n, RAY_GROUP)]
        threads = min(len(parts), threads or os.cpu_count() or 1)
        if threads <= 1:
            results = map(self._cast_group, (directions[part] for part in parts))
        else:  # numpy releases the GIL in its loops: groups of rays run side by side
            with ThreadPoolExecutor(max_workers=threads) as pool:
                results = list(pool.map(self._cast_group, (directions[part] for part in parts)))
        for part, (group_points, group_distance, group_status) in zip(parts, results):
            points[part], distance[part], status[part] = group_points, group_distance, group_status
        return points, distance, status

    def cast_camera(self, camera_xy, threads=None):
        """:meth:`cast` of the rays through camera-frame points (x, y, 1) (n, 2; a photo's ideal
        normalised coordinates)."""
        return self.cast(local_rays(self.frame, camera_xy), threads)

    def _cast_group(self, directions):
        n = len(directions)
        points = np.full((n, 3), np.nan)
        tau_hit = np.full(n, np.nan)
        status = np.full(n, MISSED, dtype=np.int8)
        coefficients = self.ray_map.compose(directions)
        rays = self._grid_polynomials(coefficients)
        tau_exit = self._box_exit(directions) / self.ray_map.scale
        camera_height = float(coefficients[0, 0, 2])
        if self.surface.heights is None:
            tau = _first_root(coefficients[..., 2], self.surface.height)
            status[~np.isfinite(tau)] = ABOVE_HORIZON
            reached = np.isfinite(tau)
            beyond = reached & (tau > tau_exit)
            status[beyond] = MISSED
            hit = reached & ~beyond & (camera_height > self.surface.height)
            status[reached & ~beyond & ~hit] = MISSED
            tau_hit[hit] = tau[hit]
        else:
            go, tau_top, tau_end = self.spans(coefficients, tau_exit, status)
            if len(go):
                start = self._skip(rays[:, :, go], tau_top[go], tau_end[go])
                found, low, high = self._march(rays[:, :, go], start, tau_end[go])
                hits = go[found]
                tau_hit[hits] = self._refine(rays[:, :, hits], low[found], high[found])
                status[hits] = HIT
        hit = np.isfinite(tau_hit)
        status[hit] = HIT
        points[hit] = np.column_stack([_horner(coefficients[:, hit, k], tau_hit[hit]) for k in range(3)])
        return points, tau_hit * self.ray_map.scale, status

    def spans(self, coefficients, tau_exit, status):
        """Where rays (map polynomials ``coefficients`` from :meth:`RayMap.compose`) can meet the DEM: the
        rays that come down to a little above its highest point before they pass a little below its lowest
        or leave the box (``tau_exit``), their indices ``go``, and ``tau_top``, ``tau_end`` (n,) bounding
        that stretch; ``status`` (n,) is set to ``ABOVE_HORIZON`` for rays that never come down to it."""
        n = coefficients.shape[1]
        z_min, z_max = self.surface.z_range
        camera_height = float(coefficients[0, 0, 2])
        top_level, bottom_level = z_max + self.lift, z_min - self.lift
        tau_top = np.zeros(n) if camera_height <= top_level else _first_root(coefficients[..., 2], top_level)
        status[~np.isfinite(tau_top)] = ABOVE_HORIZON
        if camera_height <= z_min:  # the camera below the whole DEM: it meets the ground from below only
            return np.zeros(0, np.intp), tau_top, np.full(n, np.nan)
        tau_bottom = _first_root(coefficients[..., 2], bottom_level)
        tau_end = np.fmin(np.where(np.isfinite(tau_bottom), tau_bottom, np.inf), tau_exit)
        go = np.flatnonzero(np.isfinite(tau_top) & (tau_top < tau_end))
        return go, tau_top, tau_end

    def _grid_polynomials(self, coefficients):
        """Per-ray polynomials (3, degree + 1, n) of the DEM's array row, array column (index i holds the cell
        whose centre is at i + 0.5) and the ellipsoidal height, from the map x, y, h ones."""
        if self.surface.heights is None:
            return None
        inverse = ~self.surface.transform
        x, y, h = coefficients[..., 0], coefficients[..., 1], coefficients[..., 2]
        col = inverse.a * x + inverse.b * y
        row = inverse.d * x + inverse.e * y
        col[0] += inverse.c - 0.5
        row[0] += inverse.f - 0.5
        return np.stack([row, col, h])

    def _box_exit(self, directions):
        """Distance (metres) at which each ray leaves the box the ray map holds."""
        with np.errstate(divide="ignore", invalid="ignore"):
            low = self.ray_map.box[0] / directions
            high = self.ray_map.box[1] / directions
        far = np.where(np.isfinite(low) | np.isfinite(high), np.fmax(low, high), np.inf)
        far[directions == 0] = np.inf
        return np.min(far, axis=1)

    def _skip(self, coefficients, tau_top, tau_end):
        """Where each ray's march can start: the ray is skipped, in steps of half ``SKIP_BLOCK`` cells,
        while it stays above the highest cell of the blocks around it (so no crossing is passed over);
        ``tau_end`` for a ray that stays above them to its end."""
        bounds, block = self._maxima, SKIP_BLOCK
        n = len(tau_top)
        speed = np.hypot(coefficients[0, 1], coefficients[1, 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            steps = np.ceil((tau_end - tau_top) * speed / (0.5 * block))
        steps = np.clip(np.nan_to_num(steps, nan=1.0, posinf=MAX_MARCH_SAMPLES), 1, MAX_MARCH_SAMPLES).astype(int)
        step = (tau_end - tau_top) / steps
        start = tau_end.copy()
        active = np.arange(n)
        height_before = _horner(coefficients[2], tau_top)
        offset = 0
        offsets = np.arange(0, SKIP_CHUNK + 1)
        # The ray's bend between two samples (its curvature term), and rounding.
        margin = 1e-3 + np.abs(coefficients[2, 2]) * step**2 if len(coefficients[2]) > 2 else np.full(n, 1e-3)
        while len(active):
            index = offset + offsets
            tau = np.minimum(tau_top[active, None] + step[active, None] * index[None, :], tau_end[active, None])
            row, col = _horner(coefficients[0, :, active].T, tau), _horner(coefficients[1, :, active].T, tau)
            block_row = np.floor((row[:, :-1] + 1.0) / block).astype(np.intp)
            block_col = np.floor((col[:, :-1] + 1.0) / block).astype(np.intp)
            outside = (block_row < 0) | (block_col < 0) | (block_row >= bounds.shape[0]) | (block_col >= bounds.shape[1])
            bound = bounds[np.clip(block_row, 0, bounds.shape[0] - 1), np.clip(block_col, 0, bounds.shape[1] - 1)]
            bound[outside] = -np.inf
            height = _horner(coefficients[2, :, active].T, tau)
            height[:, 0] = height_before[active]
            lowest = np.minimum(height[:, :-1], height[:, 1:]) - margin[active, None]
            unsafe = ~(lowest > bound) & (index[None, 1:] <= steps[active, None])
            stop = unsafe.any(axis=1)
            first = np.argmax(unsafe, axis=1)
            rows = np.flatnonzero(stop)
            start[active[rows]] = tau[rows, first[rows]]
            keep = ~stop & (offset + SKIP_CHUNK < steps[active])
            height_before[active[keep]] = height[keep, -1]
            active = active[keep]
            offset += SKIP_CHUNK
        return start

    @staticmethod
    def _block_maxima_of(padded):
        """The highest cell of each ``SKIP_BLOCK``-square block of the NaN-bordered cells and of the blocks
        around it (-inf where all are voids)."""
        block = SKIP_BLOCK
        rows, cols = -(-padded.shape[0] // block) * block, -(-padded.shape[1] // block) * block
        cells = np.full((rows, cols), -np.inf)
        cells[:padded.shape[0], :padded.shape[1]] = np.nan_to_num(padded, nan=-np.inf)
        maxima = cells.reshape(rows // block, block, cols // block, block).max(axis=(1, 3))
        return ndimage.maximum_filter(maxima, size=3, mode="constant", cval=-np.inf)

    def _march(self, coefficients, tau_top, tau_end):
        """The first step of each ray from above the surface to on or below it: (found (n,), low tau,
        high tau) where found."""
        n = len(tau_top)
        speed = np.hypot(coefficients[0, 1], coefficients[1, 1])  # cells per unit of tau
        with np.errstate(divide="ignore"):
            steps = np.ceil((tau_end - tau_top) * speed / 0.5).astype(float)
        steps = np.clip(np.nan_to_num(steps, nan=1.0, posinf=MAX_MARCH_SAMPLES), 1, MAX_MARCH_SAMPLES).astype(int)
        step = (tau_end - tau_top) / steps
        found = np.zeros(n, bool)
        low, high = np.full(n, np.nan), np.full(n, np.nan)
        active = np.arange(n)
        previous = self._above(coefficients, tau_top)
        offset = 0
        offsets = np.arange(1, MARCH_CHUNK + 1)
        while len(active):
            index = offset + offsets  # sample numbers 1..steps of this chunk
            tau = tau_top[active, None] + step[active, None] * index[None, :]
            above = self._above(coefficients[:, :, active], tau)
            above[index[None, :] > steps[active, None]] = np.nan
            sequence = np.concatenate([previous[:, None], above], axis=1)
            crossing = (sequence[:, :-1] > 0) & (sequence[:, 1:] <= 0)
            done = crossing.any(axis=1)
            first = np.argmax(crossing, axis=1)
            rows = np.flatnonzero(done)
            rays = active[rows]
            found[rays] = True
            high[rays] = tau[rows, first[rows]]
            low[rays] = tau_top[rays] + step[rays] * (offset + first[rows])
            keep = ~done & (offset + MARCH_CHUNK < steps[active])
            previous = above[keep, -1]
            active = active[keep]
            offset += MARCH_CHUNK
        return found, low, high

    def _above(self, rays, tau):
        """Ray height above the surface at ``tau`` ((n,) or (n, k)) of rays (3, degree + 1, n) from
        :meth:`_grid_polynomials`; NaN off the DEM."""
        ground_height = self._heights_at_cells(_horner(rays[0], tau), _horner(rays[1], tau))
        height = _horner(rays[2], tau)
        height -= ground_height
        return height

    def _heights_at_cells(self, row, col):
        """Bilinear heights at array coordinates (index i holds the cell centred at i + 0.5): the cells with
        a border of NaN, so that beyond the grid (and next to a void) the result is NaN."""
        padded = self._padded_heights
        rows, cols = padded.shape
        row = row + 1.0
        col = col + 1.0
        row0 = np.floor(row)
        col0 = np.floor(col)
        row -= row0
        col -= col0
        np.clip(row0, 0, rows - 2, out=row0)
        np.clip(col0, 0, cols - 2, out=col0)
        index = row0.astype(np.intp)
        index *= cols
        index += col0.astype(np.intp)
        flat = padded.ravel()
        top = flat[index]
        top += col * (flat[index + 1] - top)
        index += cols
        bottom = flat[index]
        bottom += col * (flat[index + 1] - bottom)
        bottom -= top
        bottom *= row
        top += bottom
        return top

    def _refine(self, coefficients, low, high):
        """The crossing in [low, high] (above the surface at ``low``, not above at ``high``) by regula falsi
        with the Illinois step, bisecting where the interpolation stalls."""
        f_low, f_high = self._above(coefficients, low), self._above(coefficients, high)
        side = np.zeros(len(low))
        low, high = low.copy(), high.copy()
        active = np.arange(len(low))
        tolerance = 1e-4 / self.ray_map.scale  # 0.1 mm along the ray
        for _ in range(REFINE_STEPS):
            a_low, a_high, fa_low, fa_high = low[active], high[active], f_low[active], f_high[active]
            with np.errstate(divide="ignore", invalid="ignore"):
                guess = (a_low * fa_high - a_high * fa_low) / (fa_high - fa_low)
            bad = ~np.isfinite(guess) | (guess <= a_low) | (guess >= a_high)
            guess[bad] = 0.5 * (a_low + a_high)[bad]
            f_guess = self._above(coefficients[:, :, active], guess)
            is_above = f_guess > 0
            a_side = side[active]
            # Illinois: the end kept a second time running has its value halved, so both ends move.
            f_high[active] = np.where(is_above, np.where(a_side > 0, 0.5 * fa_high, fa_high), f_guess)
            f_low[active] = np.where(is_above, f_guess, np.where(a_side < 0, 0.5 * fa_low, fa_low))
            low[active] = np.where(is_above, guess, a_low)
            high[active] = np.where(is_above, a_high, guess)
            side[active] = np.where(is_above, 1.0, -1.0)
            on_surface = np.abs(f_guess) < 1e-7
            low[active[on_surface]] = high[active[on_surface]] = guess[on_surface]
            active = active[(high[active] - low[active] > tolerance) & ~on_surface]
            if not len(active):
                break
        # The secant of the last interval, on fresh values (exact where the surface is a plane there).
        f_low, f_high = self._above(coefficients, low), self._above(coefficients, high)
        with np.errstate(divide="ignore", invalid="ignore"):
            final = (low * f_high - high * f_low) / (f_high - f_low)
        inside = np.isfinite(final) & (final >= low) & (final <= high)
        return np.where(inside, final, 0.5 * (low + high))


def _first_root(coefficients, level):
    """The smallest tau > 0 where the per-ray polynomial (degree + 1, n) reaches ``level`` from above, by
    the quadratic's root refined with Newton steps; inf where it does not (meaningless beyond the ray map's
    box: callers compare it with the box's exit)."""
    c0, c1 = coefficients[0] - level, coefficients[1]
    c2 = coefficients[2] if len(coefficients) > 2 else np.zeros_like(c0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        root = np.sqrt(c1 * c1 - 4 * c2 * c0)
        q = -0.5 * (c1 + np.copysign(root, c1))  # the two roots are q / c2 and c0 / q, without cancellation
        candidates = np.stack([q / c2, c0 / q])
    candidates[~(candidates > 0)] = np.inf
    tau = np.min(candidates, axis=0)
    # A ray rising at the camera (c0 > 0: above the level) never comes down to it: the Earth curves away.
    tau[~(c1 < 0)] = np.inf
    derivative = coefficients[1:] * np.arange(1, len(coefficients))[:, None]
    for _ in range(2):
        finite = np.isfinite(tau)
        value = np.zeros_like(tau)
        slope = np.zeros_like(tau)
        for m in range(len(coefficients) - 1, -1, -1):
            value = value * np.where(finite, tau, 0.0) + coefficients[m]
        for m in range(len(derivative) - 1, -1, -1):
            slope = slope * np.where(finite, tau, 0.0) + derivative[m]
        with np.errstate(divide="ignore", invalid="ignore"):
            tau = np.where(finite, tau - (value - level) / slope, tau)
    tau[~(tau > 0)] = np.inf
    return tau


def local_rays(frame, camera_xy):
    """Unit rays (n, 3) in the photo's local frame through camera-frame points (x, y, 1) (n, 2: a photo's
    ideal normalised coordinates): ``camera.pixel_to_ray(pixel_xy) @ frame.local_to_camera``, summed out
    term by term (on a million rays numpy's norm and a BLAS matrix product, with its threads, cost more than
    the patch cast)."""
    camera_xy = np.asarray(camera_xy, dtype=float).reshape(-1, 2)
    x, y = camera_xy[:, 0], camera_xy[:, 1]
    inverse_length = 1.0 / np.sqrt(x * x + y * y + 1.0)
    rotation = frame.local_to_camera
    rays = np.empty((len(camera_xy), 3))
    for axis in range(3):
        rays[:, axis] = (x * rotation[0, axis] + y * rotation[1, axis] + rotation[2, axis]) * inverse_length
    return rays


def cast_pixels(orientation, pixel_xy, surface, frame=None):
    """Ground points (n, 3) seen at photo pixels (n, 2) (GDAL convention) as map x, y and ellipsoidal
    height, the distance along each ray (n,) and the status (n,)."""
    frame = frame or PhotoFrame(orientation)
    camera = orientation.camera
    rays = camera.pixel_to_ray(np.asarray(pixel_xy, float).reshape(-1, 2)) @ frame.local_to_camera
    if surface.heights is None and len(rays) <= FEW_RAYS:
        found = _cast_few_on_constant(frame, surface.height, rays)
        if found is not None:
            return found
    return RayCaster(frame, surface).cast(rays)


# Up to this many rays on a constant height (a footprint's border) are met with it directly, by Newton's
# method on the ellipsoidal height along each ray through PROJ, rather than through a ray map fitted over
# all the volume they may reach (which pays for itself over many rays: a footprint would spend 0.1 s on it).
FEW_RAYS = 256
NEWTON_TOLERANCE_M = 1e-4


def _cast_few_on_constant(frame, height, rays):
    """Where rays (n, 3, local frame) from the camera meet the ellipsoidal ``height``, as :meth:`RayCaster.cast`
    returns it; None when some ray does not come down to it (the ray map's cast then says how each fares)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        distance = (height - frame.camera_height) / rays[:, 2]  # on a flat Earth: the start
    if not np.all(np.isfinite(distance) & (distance > 0)):
        return None
    for _ in range(8):
        at = frame.local_to_ellipsoidal(distance[:, None] * rays)[:, 2]
        slope = frame.local_to_ellipsoidal((distance + 1.0)[:, None] * rays)[:, 2] - at  # metres of height per metre
        if not np.all(slope < 0):
            return None
        step = (height - at) / slope
        distance = distance + step
        if not np.all(distance > 0):
            return None
        if np.max(np.abs(step)) < NEWTON_TOLERANCE_M:
            points = frame.local_to_ellipsoidal(distance[:, None] * rays)
            return points, distance, np.full(len(rays), HIT, dtype=np.int8)
    return None


def cast_many_on_constant(frames, heights, rays):
    """:func:`_cast_few_on_constant` of many photos at once: rays (k, n, 3) of the k photos of ``frames`` (a
    :class:`~resection.core.geodesy.photo_frame.PhotoFrames`), each in its photo's local frame, met with each
    photo's ellipsoidal height (k,) by the same Newton iteration, photo by photo (a photo stops when its own
    steps are below the tolerance), through one PROJ call per step for the photos still going. Returns the
    points (k, n, 3: map x, y, ellipsoidal height) and ``ok`` (k,): False for the photos
    :func:`_cast_few_on_constant` gives None for (their points NaN)."""
    heights = np.asarray(heights, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        distance = (heights - frames.camera_height)[:, None] / rays[..., 2]  # on a flat Earth: the start
    ok = np.all(np.isfinite(distance) & (distance > 0), axis=1)
    points = np.full(rays.shape, np.nan)
    active = np.flatnonzero(ok)
    for _ in range(8):
        if not len(active):
            break
        ray, along = rays[active], distance[active]
        # The distances and their metre further on, in one call (as the photo-by-photo cast makes them in two).
        both = frames.local_to_geographic(np.concatenate([along[..., None] * ray, (along + 1.0)[..., None] * ray],
                                                         axis=1), active)[..., 2]
        at, slope = both[:, :ray.shape[1]], both[:, ray.shape[1]:] - both[:, :ray.shape[1]]
        falling = np.all(slope < 0, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = (heights[active, None] - at) / slope
        along = along + step
        going = falling & np.all(along > 0, axis=1)
        distance[active] = along
        ok[active[~going]] = False
        converged = going & (np.max(np.abs(step), axis=1) < NEWTON_TOLERANCE_M)
        done = active[converged]
        if len(done):
            points[done] = frames.local_to_ellipsoidal(distance[done, :, None] * rays[done], done)
        active = active[going & ~converged]
    ok[active] = False  # not converged in eight steps
    return points, ok


def pixel_to_ground(orientation, pixel_xy, surface, frame=None):
    """Ground points (n, 3) in the orientation's CRS (its own heights) seen at photo pixels (n, 2)
    (GDAL convention), and the status of each (HIT, ABOVE_HORIZON, MISSED)."""
    frame = frame or PhotoFrame(orientation)
    points, _, status = cast_pixels(orientation, pixel_xy, surface, frame)
    return to_map_heights(frame, points), status


def to_map_heights(frame, points):
    """Points as map x, y and ellipsoidal height -> the same with the orientation's own heights."""
    if frame.orientation_heights.identity:
        return points
    points = points.copy()
    hit = np.all(np.isfinite(points), axis=1)
    points[hit, 2] = frame.orientation_heights.from_ellipsoidal(points[hit, 0], points[hit, 1], points[hit, 2])
    return points


def intersect_rays(origin, directions, surface):
    """Ground points (n, 3) where rays from ``origin`` (3,) along ``directions`` (n, 3) meet ``surface``
    in a Cartesian frame (no CRS: x, y and heights in one unit), and a status (n,)."""
    from ..orientation import Orientation

    frame = PhotoFrame(Orientation(origin, np.eye(3), None))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        points, _, status = RayCaster(frame, surface).cast(directions)
    return points, status


def photo_grid(camera, columns, rows, inset=0.5):
    """A columns x rows grid of pixels (GDAL convention) from the centre of the first to the centre of
    the last pixel (``inset`` = 0.5), as (n, 2), row by row."""
    xs = np.linspace(inset, camera.width - inset, columns)
    ys = np.linspace(inset, camera.height - inset, rows)
    grid_x, grid_y = np.meshgrid(xs, ys)
    return np.column_stack([grid_x.ravel(), grid_y.ravel()])


def seen_ground_message(status, image=""):
    """A warning (str) when part of the photo sees no ground, or raise when none of it does."""
    name = f"Photo {image}" if image else "The photo"
    n = len(status)
    above = int(np.sum(status == ABOVE_HORIZON))
    missed = int(np.sum(status == MISSED))
    if above + missed == n:
        if above == n:
            raise InputError(
                f"{name} looks above the horizon everywhere: no pixel's ray meets the ground. Check the "
                "orientation (omega/phi/kappa convention, a camera looking up) before writing ground outputs."
            )
        raise InputError(
            f"{name} sees no ground on the DEM: {above} of {n} sampled rays point above the horizon and "
            f"{missed} leave the DEM (or start below it). Check the DEM covers the photo and the camera height."
        )
    parts = []
    if above:
        parts.append(f"{100 * above / n:.0f}% of the photo looks above the horizon")
    if missed:
        parts.append(f"{100 * missed / n:.0f}% of it sees beyond the DEM")
    if parts:
        return f"{name}: {' and '.join(parts)}; outputs cover only the ground actually seen."
    return None
