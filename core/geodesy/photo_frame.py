"""The Earth model every ray of a photo is cast in: the photo's own east-north-up frame.

A photo's rays are straight lines in a Cartesian frame, not in its map grid: over a 10 km block seen
from 5 km the Earth's surface drops 2 m at 5 km from nadir and a UTM grid scales lengths by up to 4 parts
in 10 000. :class:`PhotoFrame` puts the camera at the origin of a topocentric east-north-up frame
(:class:`~resection.core.geodesy.frames.LocalFrame` at the camera: PROJ through geocentric Cartesian
coordinates, as ``orient`` works) and turns the orientation's rotation into that frame: for a projected
CRS the orientation's omega/phi/kappa are relative to the grid axes at the camera (what ``orient`` reports
and orientation tables mean), so ``ray_local = grid_to_local(camera) @ ray_grid``.

Ground points are handled as *(x, y, h)*: map easting and northing in the orientation's horizontal CRS and
the ellipsoidal height on its datum. Heights users give (the orientation's own, a constant ground
height, a DEM's) are converted to ellipsoidal heights by :class:`HeightModel`, each in its own vertical
datum.

Two fitted maps keep the rays fast, both checked against PROJ where they are fitted:

* :class:`RayMap`: local (E, N, U) -> (x, y, h) as one polynomial over the volume the rays cross, so each
  ray becomes three polynomials in its distance ``t`` from the camera (``compose``) and can be marched
  through a DEM grid with no PROJ call per sample. The degree grows until the fit is within
  ``FIT_TOLERANCE_M`` of PROJ at check points (curvature is a quadratic term; what the projection adds is
  of the third order and smaller).
* :meth:`PhotoFrame.camera_terms`: map (x, y) over an orthophoto block -> camera coordinates
  ``a(x, y) + H b(x, y)`` for heights ``H`` in a surface's own datum, exactly linear in ``H`` (geocentric
  coordinates are linear in the ellipsoidal height), ``a`` and ``b`` quadratic over the block.
"""

import functools
import itertools
import warnings

import numpy as np
import pyproj
from pyproj.crs import CompoundCRS

from ..errors import InputError
from .frames import (
    LocalFrame, _transformer_without_ballpark, _vertical_crs, as_crs, crs_label, horizontal_crs, map_crs_3d, per_crs,
    transform_arrays,
)

# Largest departure (metres) of the fitted maps from PROJ that is accepted.
FIT_TOLERANCE_M = 1e-3
MAX_RAY_MAP_DEGREE = 8


class HeightModel:
    """Heights ``H`` of a source (a DEM, a constant, the orientation's) at map (x, y) -> ellipsoidal heights.

    ``transformer``: (x, y, H) -> (lon, lat, h) in the frame's geographic 3D CRS, or None when ``H`` are
    ellipsoidal heights already. ``note`` says what was assumed or done, ``warning`` a doubt for the user.
    """

    def __init__(self, transformer=None, note="", warning=None, scale=1.0):
        self.transformer, self.note, self.warning, self.scale = transformer, note, warning, float(scale)

    @property
    def identity(self):
        return self.transformer is None and self.scale == 1.0

    def ellipsoidal(self, x, y, heights):
        heights = np.asarray(heights, dtype=float)
        if self.transformer is None:
            return heights * self.scale
        x, y, heights = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float), heights)
        _, _, h = transform_arrays(self.transformer, x.ravel(), y.ravel(), heights.ravel())
        return h.reshape(x.shape)

    def from_ellipsoidal(self, x, y, h):
        """The inverse: ellipsoidal heights back to the source's heights."""
        h = np.asarray(h, dtype=float)
        if self.transformer is None:
            return h / self.scale
        x, y, h = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float), h)
        # The offset and scale are those at (x, y); heights are linear in each other there.
        zero, thousand = self.ellipsoidal(x, y, 0.0), self.ellipsoidal(x, y, 1000.0)
        return (h - zero) * 1000.0 / (thousand - zero)

    def offset_and_scale(self, x, y):
        """``h = offset + scale * H`` at (x, y): both (any shape)."""
        zero = self.ellipsoidal(x, y, np.zeros(np.shape(x)))
        thousand = self.ellipsoidal(x, y, np.full(np.shape(x), 1000.0))
        return zero, (thousand - zero) / 1000.0


class PhotoFrame:
    """The local east-north-up frame at a photo's camera (metres), and the conversions rays need.

    ``orientation``: anything with ``position``, ``world_to_camera`` (relative to the grid axes at the
    camera for a projected CRS, to east-north-up for a geographic one), ``crs`` and ``camera``. ``crs=None``
    is a local Cartesian frame: the map is the local frame, heights are the third coordinate.
    """

    def __init__(self, orientation):
        self.orientation = orientation
        self.position = np.asarray(orientation.position, dtype=float).reshape(3)
        self.crs = as_crs(orientation.crs)
        # Heights of a CRS without a vertical component are in its horizontal unit (feet in a US-feet
        # grid); the local frame's 3D CRS may take them in another (metres): scaled to what it takes.
        self._height_scale = 1.0 if self.crs is None else per_crs(self.crs, "height scale",
                                                                  lambda: _height_unit_scale(self.crs))
        self.local = LocalFrame(self.crs, self._scaled(self.position))
        self.warnings = list(self.local.warnings)
        world_to_camera = np.asarray(orientation.world_to_camera, dtype=float)
        if self.crs is None:
            self.horizontal = None
            grid_to_local = np.eye(3)
        else:
            self.horizontal = horizontal_crs(self.crs)
            # Built once per CRS (a transformer costs milliseconds; a batch has one CRS for many photos).
            self._geographic_3d, self._to_lon_lat = per_crs(self.crs, "photo frame",
                                                            lambda: _geographic_terms(self.horizontal))
            at = self._scaled(self.position)
            grid_to_local = self.local.enu_to_local(at) if self.horizontal.is_geographic else self.local.grid_to_local(at)
        # x_cam = R v_grid and v_grid = G^T v_local.
        self.local_to_camera = world_to_camera @ grid_to_local.T
        self.camera_height = (float(self.position[2]) if self.crs is None
                              else float(self.local.origin_geographic[2]))
        self.orientation_heights = self.heights_of(None)

    # --- exact conversions (PROJ) -------------------------------------------------------------------------

    def ellipsoidal_to_local(self, x, y, h):
        """Map x, y (orientation's horizontal CRS) and ellipsoidal heights -> local (..., 3) metres."""
        x, y, h = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x, y, h)))
        if self.crs is None:
            return np.stack([x, y, h], axis=-1) - self.position
        lon, lat = transform_arrays(self._to_lon_lat, x.ravel(), y.ravel())
        local = LocalFrame._apply(self.local._geographic_to_local, np.column_stack([lon, lat, h.ravel()]))
        return local.reshape(x.shape + (3,))

    def local_to_ellipsoidal(self, local_xyz):
        """Local (n, 3) metres -> map x, y and ellipsoidal height (n, 3)."""
        local_xyz = np.asarray(local_xyz, dtype=float).reshape(-1, 3)
        if self.crs is None:
            return local_xyz + self.position
        lon_lat_h = self.local.local_to_geographic(local_xyz)
        x, y = transform_arrays(self._to_lon_lat, lon_lat_h[:, 0], lon_lat_h[:, 1], direction="INVERSE")
        return np.column_stack([x, y, lon_lat_h[:, 2]])

    def map_to_local(self, map_xyz):
        """Map points (n, 3) in the orientation's CRS (its own heights) -> local (n, 3)."""
        return self.local.map_to_local(self._scaled(np.asarray(map_xyz, dtype=float).reshape(-1, 3)))

    def _scaled(self, map_xyz):
        if self._height_scale == 1.0:
            return map_xyz
        map_xyz = np.array(map_xyz, dtype=float)
        map_xyz[..., 2] *= self._height_scale
        return map_xyz

    # --- heights --------------------------------------------------------------------------------------------

    def heights_of(self, source_crs, what="the DEM"):
        """The :class:`HeightModel` of heights in ``source_crs`` (a DEM's CRS; None: the orientation's own
        heights). A source CRS without a vertical component has heights in the orientation's height system.
        When PROJ lacks a grid the source needs, its heights are taken in the orientation's system with a
        warning saying so."""
        if self.crs is None:
            return HeightModel(note="heights as given (local Cartesian frame)")
        own_vertical = _vertical_crs(self.crs)
        source_vertical = None if source_crs is None else _vertical_crs(as_crs(source_crs))
        own = self._height_model(own_vertical, "the orientation's heights")
        if source_vertical is None or (own_vertical is not None and source_vertical.equals(own_vertical)):
            if source_crs is None:
                return own
            return HeightModel(own.transformer, f"heights of {what} taken in the orientation's height system "
                                                f"({self.local.heights})", scale=own.scale)
        try:
            model = self._height_model(source_vertical, f"heights of {what}")
        except InputError as error:
            return HeightModel(
                own.transformer, f"heights of {what} taken in the orientation's height system", scale=own.scale,
                warning=(f"The heights of {what} are in {source_vertical.name} (its CRS says so), but PROJ cannot "
                         f"convert them here: {error} They were taken in the orientation's height system instead "
                         f"({self.local.heights}), which is off by the geoid undulation if the two differ."),
            )
        if own_vertical is None:
            model.warning = (
                f"The heights of {what} are in {source_vertical.name} and were converted to ellipsoidal "
                f"heights; the orientation's CRS {crs_label(self.crs)} has no vertical component, so its heights "
                f"were taken as ellipsoidal. If they are {source_vertical.name} heights too, give the orientation "
                "that compound CRS, or the ground sits off by the geoid undulation."
            )
        return model

    def _height_model(self, vertical, what):
        if vertical is None:
            metres = _unit_metres(self.horizontal) if not self.horizontal.is_geographic else 1.0
            return HeightModel(note=f"{what}: ellipsoidal heights ({self.local.heights})", scale=metres)
        transformer, failure = _vertical_transformer(self.horizontal.to_wkt(), vertical.to_wkt(),
                                                     self._geographic_3d.to_wkt())
        if failure:
            raise InputError(failure.replace("Converting the heights", f"Converting {what}"))
        return HeightModel(transformer, f"{what} in {vertical.name}, converted to ellipsoidal heights by PROJ")

    # --- fitted maps ----------------------------------------------------------------------------------------

    def ray_map(self, box_local):
        """A :class:`RayMap` over ``box_local`` ((E_min, N_min, U_min), (E_max, N_max, U_max)), which
        should hold every ray segment that will be evaluated."""
        return RayMap(self, np.asarray(box_local, dtype=float))

    def camera_terms(self, x, y, to_orientation, heights, at=None, samples=5):
        """Camera-frame coefficients over a tile: ``camera_xyz = a + H b`` at map points (x, y) of the tile
        spanned by ``x`` and ``y`` (its first and last pixel centres, in the CRS of the output grid;
        ``to_orientation`` transforms them to the orientation's horizontal CRS, None when they are in it),
        for heights ``H`` of the :class:`HeightModel` ``heights``.

        Returns ``(a_terms, b_terms)``, for each camera axis ``(col_term, row_term, cross, u, v)`` at the
        columns ``at[0]`` and rows ``at[1]`` (default ``x``, ``y``): ``a = col_term[None, :] +
        row_term[:, None] + cross * u[None, :] * v[:, None]`` (u, v: x, y from the tile's centre), and the
        same for ``b``; quadratics in (u, v) fitted on ``samples`` x ``samples`` nodes through PROJ (exact
        in ``H``: geocentric coordinates are linear in the ellipsoidal height; the remainder in (u, v) is
        of the third order in the tile's size).
        """
        x, y = np.asarray(x, float), np.asarray(y, float)
        centre = np.array([0.5 * (x[0] + x[-1]), 0.5 * (y[0] + y[-1])])
        node_u = np.linspace(x.min(), x.max(), samples) - centre[0]
        node_v = np.linspace(y.min(), y.max(), samples) - centre[1]
        grid_u, grid_v = (g.ravel() for g in np.meshgrid(node_u, node_v))
        map_x, map_y = grid_u + centre[0], grid_v + centre[1]
        if to_orientation is not None:
            map_x, map_y = transform_arrays(to_orientation, map_x, map_y)
        offset, scale = heights.offset_and_scale(map_x, map_y)
        at_zero = self.ellipsoidal_to_local(map_x, map_y, offset) @ self.local_to_camera.T
        at_thousand = self.ellipsoidal_to_local(map_x, map_y, offset + 1000.0 * scale) @ self.local_to_camera.T
        a_nodes, b_nodes = at_zero, (at_thousand - at_zero) / 1000.0
        design = np.column_stack([np.ones_like(grid_u), grid_u, grid_v, grid_u**2, grid_u * grid_v, grid_v**2])
        coefficients, *_ = np.linalg.lstsq(design, np.hstack([a_nodes, b_nodes]), rcond=None)
        columns, rows = (x, y) if at is None else (np.asarray(at[0], float), np.asarray(at[1], float))
        u, v = columns - centre[0], rows - centre[1]
        terms = []
        for column in coefficients.T:
            c0, cu, cv, cuu, cuv, cvv = column
            terms.append((c0 + cu * u + cuu * u * u, cv * v + cvv * v * v, cuv, u, v))
        return terms[:3], terms[3:]


class PhotoFrames:
    """The :class:`PhotoFrame` of many photos in one CRS as arrays over the photos: what casting their rays on
    a constant height asks of each photo's frame, by the same steps, with a few PROJ calls for all of them.

    ``template``: the :class:`PhotoFrame` of one of the photos (its CRS's transformers and height model serve
    all); ``positions`` (k, 3) each camera's map position, ``world_to_camera`` (k, 3, 3) its rotation (as
    ``PhotoFrame`` takes them). Needs a CRS (``template.crs`` not None).
    """

    def __init__(self, template, positions, world_to_camera):
        from .frames import _GRID_STEP, polar_rotations

        self.template = template
        local = template.local
        self._geocentric = local._geographic_to_local._geocentric
        self.positions = np.asarray(positions, dtype=float).reshape(-1, 3)
        origins_map = template._scaled(self.positions)
        self.origin_geographic = LocalFrame._apply(local._map_to_geographic, origins_map)
        self._origins, self._rotations = self._topocentric(self.origin_geographic)
        count = len(self.positions)
        if template.horizontal.is_geographic:
            # East-north-up at each frame's own origin: its own axes.
            grid_to_local = np.broadcast_to(np.eye(3), (count, 3, 3))
        else:
            # d(local)/d(map) at each origin by central differences, as LocalFrame._local_jacobian.
            step = np.full(3, _GRID_STEP)
            offsets = np.vstack([np.diag(step), -np.diag(step)])
            points = (origins_map[:, None, :] + offsets[None]).reshape(-1, 3)
            geographic = LocalFrame._apply(local._map_to_geographic, points).reshape(count, 6, 3)
            moved = self._to_local(geographic)
            jacobian = np.swapaxes((moved[:, :3] - moved[:, 3:]) / (2.0 * step[None, :, None]), 1, 2)
            grid_to_local = polar_rotations(jacobian)
        self.local_to_camera = np.asarray(world_to_camera, dtype=float) @ np.swapaxes(grid_to_local, 1, 2)
        self.camera_height = self.origin_geographic[:, 2].copy()
        self.orientation_heights = template.orientation_heights

    def _topocentric(self, lon_lat_h):
        """Geocentric origins (k, 3) and rotations (k, 3, 3; rows east, north, up) of topocentric frames at
        geographic points, as :class:`~.frames._Topocentric` makes them."""
        from .frames import enu_rotations

        return LocalFrame._apply(self._geocentric, lon_lat_h), enu_rotations(lon_lat_h[:, 0], lon_lat_h[:, 1])

    def _to_local(self, geographic, photos=None):
        """Geographic points (m, n, 3) of the photos ``photos`` (m,; default all) -> each one's local (m, n, 3)."""
        photos = slice(None) if photos is None else photos
        ecef = LocalFrame._apply(self._geocentric, geographic)
        return np.einsum("knj,kij->kni", ecef - self._origins[photos, None, :], self._rotations[photos])

    def local_to_geographic(self, local_xyz, photos=None):
        """Local points (m, n, 3) of the photos ``photos`` (m,; default all) -> longitude, latitude, ellipsoidal
        height (m, n, 3), as each photo's ``local.local_to_geographic``."""
        photos = slice(None) if photos is None else photos
        ecef = np.einsum("kni,kij->knj", local_xyz, self._rotations[photos]) + self._origins[photos, None, :]
        return LocalFrame._apply(self._geocentric, ecef, direction="INVERSE")

    def local_to_ellipsoidal(self, local_xyz, photos=None):
        """Local points (m, n, 3) -> map x, y and ellipsoidal height (m, n, 3), as each photo's
        :meth:`PhotoFrame.local_to_ellipsoidal`."""
        lon_lat_h = self.local_to_geographic(local_xyz, photos)
        x, y = transform_arrays(self.template._to_lon_lat, lon_lat_h[..., 0], lon_lat_h[..., 1], direction="INVERSE")
        return np.stack([x, y, lon_lat_h[..., 2]], axis=-1)


@functools.lru_cache(maxsize=32)
def _vertical_transformer(horizontal_wkt, vertical_wkt, geographic_wkt):
    """(transformer, None) from heights in a vertical CRS over a horizontal one to ellipsoidal heights, or
    (None, the reason) when PROJ cannot (a missing geoid grid, named); kept, as PROJ takes a while to find
    out (a missing grid: about half a second)."""
    horizontal, vertical = pyproj.CRS.from_wkt(horizontal_wkt), pyproj.CRS.from_wkt(vertical_wkt)
    source = CompoundCRS(f"{horizontal.name} + {vertical.name}", [horizontal, vertical])
    try:
        return _transformer_without_ballpark(source, pyproj.CRS.from_wkt(geographic_wkt),
                                             f"Converting the heights ({vertical.name})"), None
    except InputError as error:
        return None, str(error)


def _unit_metres(crs):
    axes = crs.axis_info
    return float(axes[0].unit_conversion_factor) if axes else 1.0


def _geographic_terms(horizontal):
    """(geographic 3D CRS, transformer horizontal -> geographic) of a horizontal CRS."""
    geodetic = horizontal.geodetic_crs
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return geodetic.to_3d(), pyproj.Transformer.from_crs(horizontal, geodetic, always_xy=True)


def _height_unit_scale(crs):
    """The factor from a 2D projected CRS's heights (taken in its horizontal unit) to the height unit its
    local frame's 3D CRS takes (``map_crs_3d``: the same unit, so 1); 1 otherwise."""
    if crs is None or _vertical_crs(crs) is not None or len(crs.axis_info) >= 3 or horizontal_crs(crs).is_geographic:
        return 1.0
    axes_3d = map_crs_3d(crs).axis_info
    height_unit = float(axes_3d[2].unit_conversion_factor) if len(axes_3d) >= 3 else 1.0
    return _unit_metres(crs) / height_unit


def _exponents(degree):
    """Exponents (i, j, k) of the monomials E^i N^j U^k up to ``degree``, by total degree."""
    return [e for total in range(degree + 1) for e in itertools.product(range(total + 1), repeat=3) if sum(e) == total]


class RayMap:
    """Local (E, N, U) -> map (x, y, h) as a polynomial in (E, N, U) / scale, fitted to PROJ over a box.

    :meth:`compose` turns rays from the camera (the origin) into per-ray polynomials in ``t``; :meth:`at`
    evaluates them. The box must hold what is evaluated (the fit is checked there only).
    """

    def __init__(self, frame, box):
        self.frame = frame
        low, high = np.minimum(box[0], box[1]), np.maximum(box[0], box[1])
        low, high = np.minimum(low, 0.0), np.maximum(high, 0.0)  # the camera is in the box
        self.box = np.array([low, high])
        self.scale = float(max(np.max(np.abs(self.box)), 1.0))
        tolerance = np.array([FIT_TOLERANCE_M / self.frame_metres_per_unit()] * 2 + [FIT_TOLERANCE_M])
        rng = np.random.default_rng(0)
        check = low + (high - low) * rng.random((400, 3))
        check_map = frame.local_to_ellipsoidal(check)
        for degree in range(2, MAX_RAY_MAP_DEGREE + 1):
            self.exponents, self.degree = _exponents(degree), degree
            nodes = self._nodes(degree + 2)
            values = frame.local_to_ellipsoidal(nodes)
            design = self._monomials(nodes / self.scale)
            self.coefficients, *_ = np.linalg.lstsq(design, values, rcond=None)
            error = np.abs(self._monomials(check / self.scale) @ self.coefficients - check_map).max(axis=0)
            self.fit_error = error
            if np.all(error <= tolerance) or frame.crs is None:
                return
        raise InputError(
            f"The rays of this photo reach {self.scale / 1000:.0f} km from the camera, too far for one map of "
            f"the Earth's curvature (fit error {error.max():.3g}): limit the distance (max_distance) or the area."
        )

    def frame_metres_per_unit(self):
        if self.frame.horizontal is None:
            return 1.0
        if self.frame.horizontal.is_geographic:
            return 111_320.0  # metres in a degree of latitude (and at most in one of longitude)
        return _unit_metres(self.frame.horizontal)

    def _nodes(self, count):
        """Chebyshev nodes of the box, ``count`` a side (three a side for the height when it is thin)."""
        sides = []
        for axis in range(3):
            low, high = self.box[:, axis]
            k = count if high - low > 1e-6 else 1
            chebyshev = np.cos(np.pi * (np.arange(k) + 0.5) / k) if k > 1 else np.zeros(1)
            sides.append(0.5 * (low + high) + 0.5 * (high - low) * chebyshev)
        return np.stack([g.ravel() for g in np.meshgrid(*sides, indexing="ij")], axis=1)

    def _monomials(self, scaled):
        exponents = np.array(self.exponents)
        powers = np.ones((3, self.degree + 1, len(scaled)))  # (axis, power, n)
        for p in range(1, self.degree + 1):
            np.multiply(powers[:, p - 1], scaled.T, out=powers[:, p])
        terms = powers[0, exponents[:, 0]]
        terms *= powers[1, exponents[:, 1]]
        terms *= powers[2, exponents[:, 2]]
        return terms.T

    def compose(self, directions):
        """Per-ray polynomial coefficients (degree + 1, n, 3) in ``tau = t / scale`` for unit ``directions``
        (n, 3) from the camera: ``map_xyh(t) = sum_m coefficients[m] tau^m``."""
        directions = np.asarray(directions, dtype=float).reshape(-1, 3)
        terms = self._monomials(directions)  # d^mu: the same monomials of the direction
        degrees = np.array([sum(e) for e in self.exponents])
        composed = np.empty((self.degree + 1, len(directions), 3))
        for m in range(self.degree + 1):
            np.matmul(terms[:, degrees == m], self.coefficients[degrees == m], out=composed[m])
        return composed

    @staticmethod
    def at(coefficients, tau, component=None):
        """Evaluate composed polynomials at ``tau`` ((n,) or (n, k)): (n, [k,] 3), or one component."""
        tau = np.asarray(tau, dtype=float)
        c = coefficients if component is None else coefficients[..., component]
        extra = (slice(None),) + (None,) * (tau.ndim - 1)
        if component is None:
            extra = extra + (slice(None),)
            tau = tau[..., None]
        result = np.broadcast_to(c[-1][extra], np.broadcast(c[-1][extra], tau).shape).copy()
        for m in range(len(c) - 2, -1, -1):
            result *= tau
            result += c[m][extra]
        return result
