"""Map coordinates <-> a local east-north-up frame, where the solver works; and the frames OPK is given in.

Map grids are not Cartesian: the grid scale factor, the meridian convergence and the curvature of the Earth
bend them (over a 10 km block seen from 5 km the curvature alone moves the camera by metres). ``LocalFrame``
takes map coordinates in any CRS through PROJ to geographic coordinates on the CRS's own datum (applying the
vertical datum, e.g. a geoid grid, when the CRS has one), then to geocentric Cartesian (``+proj=cart``) and
to a topocentric east-north-up frame (``+proj=topocentric``) at an origin, normally the control centroid.
Every step is a pyproj transformer; nothing here is hand-written geodesy.

Frames and units:

* *map*: the CRS's own axes in easting/longitude, northing/latitude, height order (``always_xy``), in the
  CRS's units (degrees for a geographic CRS).
* *local*: metres east, north, up of the origin, right-handed, the up axis along the ellipsoid normal.
* *grid at a point*: the directions of increasing map easting, northing and height at that point, made
  orthonormal; OPK for a projected CRS is given relative to these.
* *ENU at a point*: east, north and the ellipsoid normal at that point; OPK for a geographic CRS.

Heights: a compound CRS says which vertical datum its heights are in, and in which unit, and PROJ converts
them to ellipsoidal heights in metres (with a geoid grid where the datum needs one; a missing grid is an
error naming it). A CRS without a vertical component leaves the height type open: the heights are taken as
ellipsoidal and ``warnings`` says so; their unit is the CRS's own linear unit (US survey feet for a
``+units=us-ft`` or EPSG:2229 grid, metres for a geographic CRS) unless ``height_unit`` says otherwise
(``pyproj``'s ``CRS.to_3d`` would add a height axis in metres whatever the grid's unit). A ``height_unit``
that contradicts the CRS's own vertical axis is refused; heights in another unit than the horizontal
coordinates are stated in ``heights``. ``crs=None`` means a local Cartesian frame in metres: no geodesy,
the map frame is the local one.
"""

import functools
import threading
import warnings

import numpy as np
import pyproj
from pyproj.transformer import TransformerGroup
from scipy.linalg import polar

from ..errors import InputError

# Units a user may give the heights in (``height_unit``): PROJJSON linear units, by the names accepted.
_METRE = "metre"
_FOOT = {"type": "LinearUnit", "name": "foot", "conversion_factor": 0.3048, "id": {"authority": "EPSG", "code": 9002}}
_US_FOOT = {"type": "LinearUnit", "name": "US survey foot", "conversion_factor": 0.304800609601219,
            "id": {"authority": "EPSG", "code": 9003}}
HEIGHT_UNITS = {"metre": _METRE, "meter": _METRE, "m": _METRE, "foot": _FOOT, "ft": _FOOT,
                "us-ft": _US_FOOT, "us survey foot": _US_FOOT, "ftus": _US_FOOT}

# Steps of the finite differences that give the grid directions at a point (map units: metres or feet).
_GRID_STEP = 1.0
# Length of the axes transformed to find the rotation between two topocentric frames (metres).
_AXIS_LENGTH = 1000.0


def as_crs(crs):
    """A ``pyproj.CRS`` from anything pyproj accepts (None stays None); a clear error for a bad one. The same
    text or code gives the same CRS object (kept for the last ``_NAMED_CRSS``), so that what is kept per CRS
    object (:func:`per_crs`: the transformers) serves every call that names it."""
    if crs is None or isinstance(crs, pyproj.CRS):
        return crs
    key = (type(crs), crs) if isinstance(crs, (str, int)) else None
    made = _NAMED.get(key) if key is not None else None
    if made is not None:
        return made
    try:
        made = pyproj.CRS.from_user_input(crs)
    except pyproj.exceptions.CRSError as error:
        raise InputError(
            f"Unknown CRS {crs!r}: give an EPSG code (e.g. 'EPSG:32722'), a PROJ string or WKT ({error})."
        ) from None
    if key is not None:
        if len(_NAMED) >= _NAMED_CRSS:
            _NAMED.clear()
        _NAMED[key] = made  # pyproj's CRS objects may be shared between threads (pyproj 3.1 and later)
    return made


_NAMED = {}
_NAMED_CRSS = 64


# What PROJ takes long to build (a transformer: ~10 ms; an authority search: ~15 ms), kept per CRS object and
# per thread (pyproj's transformers are not to be shared between threads): a batch of photos in one CRS
# builds them once. Entries hold their CRS, so its id is not reused while it is kept.
_KEPT = threading.local()
_KEPT_CRSS = 32


def per_crs(crs, what, build):
    """``build()`` for the CRS object ``crs``, computed once per thread."""
    kept = getattr(_KEPT, "entries", None)
    if kept is None:
        kept = _KEPT.entries = {}
    entry = kept.get(id(crs))
    if entry is None or entry[0] is not crs:
        if len(kept) >= _KEPT_CRSS:
            kept.clear()
        entry = kept[id(crs)] = (crs, {})
    values = entry[1]
    if what not in values:
        values[what] = build()
    return values[what]


def crs_label(crs):
    """A short name for messages and reports: the authority code when there is one, else the CRS name."""
    if crs is None:
        return "local Cartesian (no CRS)"
    return per_crs(crs, "label", lambda: _crs_label_of(crs.to_wkt()))


@functools.lru_cache(maxsize=64)
def _crs_label_of(wkt):
    """:func:`crs_label` of a CRS by its WKT (kept: PROJ's search for an authority code takes ~15 ms)."""
    crs = pyproj.CRS.from_wkt(wkt)
    authority = crs.to_authority(min_confidence=90)
    if authority:
        return f"{authority[0]}:{authority[1]} ({crs.name})"
    if crs.is_compound:
        parts = [crs_label(sub) for sub in crs.sub_crs_list]
        return " + ".join(parts)
    return crs.name


def horizontal_crs(crs):
    """The horizontal component of a (possibly compound) CRS, from anything pyproj accepts."""
    crs = as_crs(crs)
    if crs is not None and crs.is_compound:
        return crs.sub_crs_list[0]
    return crs


def metres_per_unit(crs):
    """Metres in one unit of the CRS's horizontal axes (1 for metres, 0.3048006 for US survey feet); 1 for
    ``None`` (a local frame in metres). A geographic CRS has no linear unit: an InputError."""
    horizontal = horizontal_crs(crs)
    if horizontal is None:
        return 1.0
    if horizontal.is_geographic:
        raise InputError(f"The CRS {crs_label(horizontal)} is geographic: its axes are angles, not lengths.")
    axes = horizontal.axis_info
    return float(axes[0].unit_conversion_factor) if axes else 1.0


def _unit_factor(unit):
    """Metres in one PROJJSON linear ``unit`` ("metre" or a LinearUnit dict)."""
    return 1.0 if unit == _METRE or unit is None else float(unit["conversion_factor"])


def _unit_name(unit):
    return "metre" if unit == _METRE or unit is None else str(unit["name"])


def _plural(unit_name):
    return {"metre": "metres", "foot": "feet", "US survey foot": "US survey feet"}.get(unit_name, unit_name + " units")


def height_unit_of(value):
    """The PROJJSON unit of ``height_unit`` (None stays None): 'metre', 'foot' or 'us-ft' (and their
    abbreviations); anything else is refused, naming the choices."""
    if value is None:
        return None
    unit = HEIGHT_UNITS.get(str(value).strip().lower()) if isinstance(value, str) else None
    if unit is None:
        raise InputError(
            f"height_unit {value!r} is not a unit of length Resection knows: give 'metre', 'foot' (international) "
            "or 'us-ft' (US survey foot), or leave it empty for the CRS's own unit."
        )
    return unit


def _axis_unit(crs_json, index):
    """The PROJJSON unit of axis ``index`` of a CRS's coordinate system (None when it has no such axis)."""
    axes = (crs_json.get("coordinate_system") or {}).get("axis") or []
    if index >= len(axes):
        return None
    return axes[index].get("unit", _METRE)


def _with_height_unit(crs_3d, unit):
    """``crs_3d`` (a 3D CRS from ``to_3d``, its height axis in metres) with the height axis in ``unit``."""
    definition = crs_3d.to_json_dict()
    definition["coordinate_system"]["axis"][2]["unit"] = unit
    return pyproj.CRS.from_json_dict(definition)


def map_crs_3d(crs, height_unit=None):
    """The 3D CRS a :class:`LocalFrame` takes a 2D map CRS's coordinates in: its own axes and an ellipsoidal
    height in ``height_unit``, by default the CRS's own linear unit (metres for a geographic CRS)."""
    crs = as_crs(crs)
    horizontal_unit = None if crs.is_geographic else _axis_unit(crs.to_json_dict(), 0)
    return _with_height_unit(crs.to_3d(), height_unit_of(height_unit) or horizontal_unit or _METRE)


def _vertical_crs(crs):
    """The vertical component of a compound CRS, or None."""
    if crs.is_compound:
        for sub in crs.sub_crs_list[1:]:
            if sub.is_vertical:
                return sub
    return None


def _transformer_without_ballpark(source, target, what):
    """An exact transformer ``source -> target``, or an InputError naming the PROJ grids that are missing.

    A "ballpark" operation would silently drop a geoid (tens of metres), so it is refused.
    """
    try:
        with warnings.catch_warnings():
            # pyproj warns of a missing grid before failing; the error below names it.
            warnings.simplefilter("ignore", UserWarning)
            return pyproj.Transformer.from_crs(source, target, always_xy=True, allow_ballpark=False)
    except pyproj.exceptions.ProjError:
        pass
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        group = TransformerGroup(source, target, always_xy=True, allow_ballpark=False)
    missing = sorted(
        {grid.short_name for operation in group.unavailable_operations for grid in operation.grids
         if not grid.available}
    )
    if missing:
        urls = sorted(
            {grid.url for operation in group.unavailable_operations for grid in operation.grids
             if not grid.available and grid.url}
        )
        raise InputError(
            f"{what} needs the PROJ grid {', '.join(missing)}, which is not installed "
            f"(PROJ data directory: {pyproj.datadir.get_data_dir()}). Install it (e.g. `projsync --file "
            f"{missing[0]}`, or download {', '.join(urls) or 'it'} into the PROJ data directory), or enable "
            "PROJ's network access (PROJ_NETWORK=ON); or give the heights in a CRS without this vertical datum."
        )
    raise InputError(f"PROJ knows no exact transformation for {what}; give the control in another CRS.")



def transform_arrays(transformer, *coords, direction="FORWARD"):
    """pyproj's ``transformer.transform`` of coordinate arrays (equal shapes), as float arrays of that shape.
    One point goes as floats: pyproj 3.7 and before (Debian's, under QGIS 3.40 and 3.44) take one-element
    arrays through their single-point path, converting them to scalars, which numpy 2 deprecates."""
    arrays = [np.asarray(c, dtype=float) for c in coords]
    if arrays[0].size == 1:
        out = transformer.transform(*(float(a.reshape(-1)[0]) for a in arrays), direction=direction)
        return tuple(np.full(arrays[0].shape, v, dtype=float) for v in out)
    return tuple(np.asarray(v, dtype=float) for v in transformer.transform(*arrays, direction=direction))

def geodesic_distances(geod, lon1, lat1, lon2, lat2):
    """The geodesic distances (metres, (n,)) from (lon1, lat1) to (lon2, lat2) (degrees, (n,) each) by ``geod``
    (a ``pyproj.Geod``); one pair goes as floats, for the reason :func:`transform_arrays` gives."""
    arrays = [np.asarray(c, dtype=float).reshape(-1) for c in (lon1, lat1, lon2, lat2)]
    if arrays[0].size == 1:
        return np.array([geod.inv(*(float(a[0]) for a in arrays))[2]])
    return np.asarray(geod.inv(*arrays)[2], dtype=float)


class LocalFrame:
    """A topocentric east-north-up frame (metres) at ``origin_map_xyz``, with the transforms to and from a CRS.

    Build it with ``LocalFrame.at_centroid(crs, map_xyz)``. All methods take and return (n, 3) arrays (or
    (3,) for a single point) and work on all points at once.
    """

    def __init__(self, crs, origin_map_xyz, height_unit=None, _origin_terms=None):
        # _origin_terms: the origin's (geographic, geocentric) coordinates when :meth:`many_at_centroids` made
        # them for many frames at once.
        self._origin_terms = _origin_terms
        self.crs = as_crs(crs)
        self.origin_map_xyz = np.asarray(origin_map_xyz, dtype=float).reshape(3)
        self.warnings = []
        if not np.all(np.isfinite(self.origin_map_xyz)):
            raise InputError("The origin of the local frame must be finite (are some heights missing?).")
        given_unit = height_unit_of(height_unit)
        if self.crs is None:
            if given_unit is not None and _unit_factor(given_unit) != 1.0:
                raise InputError(
                    f"height_unit {height_unit!r} needs a CRS: without one the GCPs are a local Cartesian frame, "
                    "whose heights must be in the unit of its x and y (convert them, or give the CRS)."
                )
            self.heights = "local Cartesian frame (no CRS): heights are the third coordinate as given"
            self.height_unit, self.metres_per_height_unit = None, 1.0
            self.origin_geographic = None
            return
        terms_key = ("frame terms", None if given_unit is None else _unit_factor(given_unit))
        if self._from_kept(terms_key):
            return
        if not self.crs.is_compound and (self.crs.is_vertical or self.crs.is_geocentric or self.crs.is_engineering):
            raise InputError(
                f"The CRS {crs_label(self.crs)} is not a map CRS: give a projected or geographic CRS, "
                "possibly compound with a vertical CRS."
            )
        horizontal = horizontal_crs(self.crs)
        geodetic = horizontal.geodetic_crs
        if geodetic is None:
            raise InputError(f"The CRS {crs_label(self.crs)} has no geodetic datum; it cannot be placed on the Earth.")
        self._geographic_3d = geodetic.to_3d()
        ellipsoid = geodetic.ellipsoid
        self.semi_major_metre = float(ellipsoid.semi_major_metre)
        inverse_flattening = _inverse_flattening(ellipsoid)
        self.flattening = 1.0 / inverse_flattening if inverse_flattening else 0.0
        self._ellipsoid = (
            f"+a={self.semi_major_metre!r} +rf={inverse_flattening!r}" if inverse_flattening
            else f"+a={self.semi_major_metre!r} +b={self.semi_major_metre!r}"
        )
        self.is_projected = bool(horizontal.is_projected)
        horizontal_unit = None if horizontal.is_geographic else _axis_unit(horizontal.to_json_dict(), 0)
        vertical = _vertical_crs(self.crs)
        if vertical is not None:
            self._map_3d = self.crs
            unit = _axis_unit(vertical.to_json_dict(), 0)
            self._check_height_unit(given_unit, unit, f"its vertical CRS {vertical.name}")
            self.heights = (
                f"heights in {vertical.name} ({_plural(_unit_name(unit))}, the vertical CRS of {crs_label(self.crs)}), "
                f"converted to ellipsoidal heights on {geodetic.name} by PROJ"
            )
        elif len(self.crs.axis_info) >= 3:
            self._map_3d = self.crs
            unit = _axis_unit(self.crs.to_json_dict(), 2)
            self._check_height_unit(given_unit, unit, "its height axis")
            self.heights = f"ellipsoidal heights on {geodetic.name} (3D CRS {crs_label(self.crs)}) in {_plural(_unit_name(unit))}"
        else:
            # to_3d adds a height axis in metres whatever the grid's unit: the heights follow the grid's own
            # unit instead (a US-feet grid has its heights in US feet), or the one the user gives.
            unit = given_unit or horizontal_unit or _METRE
            self._map_3d = map_crs_3d(self.crs, height_unit)
            self.heights = (
                f"ellipsoidal heights on {geodetic.name} (assumed) in {_plural(_unit_name(unit))}"
                f"{'' if given_unit is None else ' (the unit given)'}"
            )
            self.warnings.append(
                f"The CRS {crs_label(self.crs)} has no vertical component: the heights were taken as "
                f"ellipsoidal heights on {geodetic.name}. If they are orthometric (above a geoid or mean sea "
                f"level), give a compound CRS (e.g. '{_compound_example(self.crs)}' for EGM96 heights), or the "
                "camera height is off by the geoid undulation."
            )
        self.height_unit = _unit_name(unit)
        self.metres_per_height_unit = _unit_factor(unit)
        if horizontal_unit is not None and _unit_factor(horizontal_unit) != _unit_factor(unit):
            self.heights += (
                f"; the heights are in {_plural(_unit_name(unit))} but x and y in "
                f"{_plural(_unit_name(horizontal_unit))}"
            )
        self._map_to_geographic = _transformer_without_ballpark(
            self._map_3d, self._geographic_3d, f"Converting {crs_label(self.crs)} to {geodetic.name} 3D"
        )
        grids = sorted(
            {grid.short_name for operation in (self._map_to_geographic.operations or ()) for grid in operation.grids}
        )
        if grids:
            self.heights += f" using {', '.join(grids)}"
        per_crs(self.crs, terms_key, lambda: {name: getattr(self, name) for name in _CRS_TERMS})
        self._at_origin()

    def _from_kept(self, key):
        """Take the CRS's terms (transformers, ellipsoid, heights) from a frame built before in this thread with
        the same height unit."""
        entry = getattr(_KEPT, "entries", {}).get(id(self.crs))
        terms = entry[1].get(key) if entry is not None and entry[0] is self.crs else None
        if terms is None:
            return False
        for name, value in terms.items():
            setattr(self, name, list(value) if name == "warnings" else value)
        self._at_origin()
        return True

    def _at_origin(self):
        geocentric = None
        if self._origin_terms is not None:
            self.origin_geographic, geocentric = self._origin_terms
        else:
            self.origin_geographic = self.map_to_geographic(self.origin_map_xyz)
        self._geographic_to_local = self._topocentric_at(self.origin_geographic, geocentric)

    def _check_height_unit(self, given_unit, crs_unit, where):
        """Refuse a ``height_unit`` that contradicts the unit the CRS itself gives the heights."""
        if given_unit is None or abs(_unit_factor(given_unit) - _unit_factor(crs_unit)) <= 1e-12:
            return
        raise InputError(
            f"height_unit says the heights are in {_plural(_unit_name(given_unit))}, but the CRS "
            f"{crs_label(self.crs)} gives them in {_plural(_unit_name(crs_unit))} ({where}): give a CRS whose "
            "vertical part has the heights' unit, or leave height_unit empty."
        )

    @classmethod
    def at_centroid(cls, crs, map_xyz, height_unit=None):
        """The frame at the centroid of the points ``map_xyz`` (n, 3), in the CRS's map coordinates."""
        crs = as_crs(crs)
        return cls(crs, _centroid(crs, map_xyz), height_unit=height_unit)

    @classmethod
    def many_at_centroids(cls, crs, map_xyz_list, height_unit=None):
        """:meth:`at_centroid` of many point sets (k arrays (n, 3)) in one CRS, and each set in its frame
        (:meth:`map_to_local`): ``(frames, local_xyz_list)``, with two PROJ calls for all the origins and two
        for all the points (the same values as frame by frame). An InputError as the first frame that fails
        raises it."""
        crs = as_crs(crs)
        map_xyz_list = [np.asarray(xyz, dtype=float).reshape(-1, 3) for xyz in map_xyz_list]
        centroids = [_centroid(crs, xyz) for xyz in map_xyz_list]
        first = cls(crs, centroids[0], height_unit=height_unit)
        if crs is None or len(centroids) == 1:
            frames = [first] + [cls(crs, c, height_unit=height_unit) for c in centroids[1:]]
            return frames, [frame.map_to_local(xyz) for frame, xyz in zip(frames, map_xyz_list)]
        cart = first._geographic_to_local._geocentric
        origins = np.array(centroids)
        if not np.all(np.isfinite(origins)):  # each frame says so for its own
            frames = [first] + [cls(crs, c, height_unit=height_unit) for c in centroids[1:]]
        else:
            geographic = cls._apply(first._map_to_geographic, origins)
            geocentric = cls._apply(cart, geographic)
            frames = [first] + [cls(crs, c, height_unit=height_unit, _origin_terms=(geographic[k], geocentric[k]))
                                for k, c in enumerate(centroids) if k]
        ends = np.cumsum([len(xyz) for xyz in map_xyz_list])
        points = cls._apply(cart, first.map_to_geographic(np.vstack(map_xyz_list)))
        local = [frame._geographic_to_local.from_geocentric(points[end - len(xyz):end])
                 for frame, xyz, end in zip(frames, map_xyz_list, ends)]
        return frames, local

    @property
    def is_local(self):
        """True for ``crs=None``: the map coordinates are already Cartesian metres."""
        return self.crs is None

    @property
    def opk_frame(self):
        """What OPK in the GCP CRS is relative to: "grid" (projected CRS), "local ENU" or "local Cartesian"."""
        if self.crs is None:
            return "local Cartesian"
        return "grid" if self.is_projected else "local ENU"

    def _topocentric_at(self, lon_lat_h, geocentric=None):
        """The east-north-up frame at a point (longitude, latitude in degrees, ellipsoidal height): PROJ's
        geocentric coordinates (``+proj=cart``, one transformer per ellipsoid) turned and moved, as
        ``+proj=topocentric`` does (:class:`_Topocentric`); ``geocentric``: the point's, when known."""
        cart = per_crs(self._geographic_3d, "geocentric", lambda: pyproj.Transformer.from_pipeline(
            "+proj=pipeline +step +proj=unitconvert +xy_in=deg +xy_out=rad "
            f"+step +proj=cart {self._ellipsoid}"))
        return _Topocentric(cart, *(float(v) for v in np.asarray(lon_lat_h).reshape(3)), origin=geocentric)

    @staticmethod
    def _apply(transformer, xyz, direction="FORWARD"):
        xyz = np.asarray(xyz, dtype=float)
        points = xyz.reshape(-1, 3)
        out = np.column_stack(transform_arrays(transformer, points[:, 0], points[:, 1], points[:, 2], direction=direction))
        if not np.all(np.isfinite(out)):
            bad = np.flatnonzero(~np.all(np.isfinite(out), axis=1))
            raise InputError(
                f"PROJ could not transform point(s) {', '.join(str(i) for i in bad[:10])}: are they inside the "
                "CRS's area of use, with the coordinates in the CRS's axis order (easting/longitude first)?"
            )
        return out.reshape(xyz.shape)

    def map_to_geographic(self, map_xyz):
        """Longitude, latitude (degrees) and ellipsoidal height (m) on the CRS's own datum."""
        return self._apply(self._map_to_geographic, map_xyz)

    def geographic_to_map(self, lon_lat_h):
        return self._apply(self._map_to_geographic, lon_lat_h, direction="INVERSE")

    def map_to_local(self, map_xyz):
        """Map coordinates (n, 3) -> local east, north, up (n, 3) metres."""
        if self.crs is None:
            return np.asarray(map_xyz, dtype=float) - self.origin_map_xyz
        return self._apply(self._geographic_to_local, self.map_to_geographic(map_xyz))

    def local_to_map(self, local_xyz):
        """Local east, north, up (n, 3) metres -> map coordinates (n, 3)."""
        if self.crs is None:
            return np.asarray(local_xyz, dtype=float) + self.origin_map_xyz
        return self.geographic_to_map(self._apply(self._geographic_to_local, local_xyz, direction="INVERSE"))

    def local_to_geographic(self, local_xyz):
        return self._apply(self._geographic_to_local, local_xyz, direction="INVERSE")

    def to_wgs84(self, map_xyz):
        """Longitude, latitude (degrees) and WGS 84 ellipsoidal height (m), through PROJ's best transformation.

        A datum shift without an exact transformation adds a warning (the result is then approximate).
        """
        if self.crs is None:
            raise InputError("A local Cartesian frame (no CRS) has no geographic position.")
        transformer, warning = per_crs(self._map_3d, "to WGS 84", self._transformer_to_wgs84)
        if warning and warning not in self.warnings:
            self.warnings.append(warning)
        return self._apply(transformer, map_xyz)

    def _transformer_to_wgs84(self):
        wgs84 = pyproj.CRS("EPSG:4979")
        try:
            return pyproj.Transformer.from_crs(self._map_3d, wgs84, always_xy=True, allow_ballpark=False), None
        except pyproj.exceptions.ProjError:
            return (pyproj.Transformer.from_crs(self._map_3d, wgs84, always_xy=True),
                    f"PROJ has no exact transformation from {crs_label(self.crs)} to WGS 84 here: the geographic "
                    "position is approximate (a ballpark datum shift, up to a few metres).")

    def local_jacobian(self, map_xyz):
        """d(local)/d(map) at one point (3,): a 3x3 matrix, by central differences through the transforms.

        Columns are the local-frame vectors of a unit step in map easting, northing and height (so their
        lengths carry the grid scale factor, and their directions the meridian convergence and tilt).
        """
        map_xyz = np.asarray(map_xyz, dtype=float).reshape(3)
        if self.crs is None:
            return np.eye(3)
        return self._at_point("jacobian", map_xyz, lambda: self._local_jacobian(map_xyz))

    def _at_point(self, what, map_xyz, build):
        """``build()`` kept for the last point asked (the camera's, which the map terms ask about several times)."""
        key = (what, map_xyz.tobytes())
        kept = self.__dict__.setdefault("_point_terms", {})
        if key not in kept:
            if len(kept) > 8:
                kept.clear()
            kept[key] = build()
        return kept[key].copy()

    def _local_jacobian(self, map_xyz):
        step = np.full(3, _GRID_STEP)
        if not self.is_projected:
            # Degrees: a step of about a metre on the ground.
            step[:2] = np.degrees(_GRID_STEP / self.semi_major_metre)
        offsets = np.diag(step)
        points = np.vstack([map_xyz + offsets, map_xyz - offsets])
        local = self.map_to_local(points)
        return ((local[:3] - local[3:]) / (2.0 * step[:, None])).T

    def grid_to_local(self, map_xyz):
        """Rotation (3x3) taking vectors in grid axes at ``map_xyz`` to the local frame: v_local = Q v_grid.

        The grid axes are made orthonormal by the polar decomposition of ``local_jacobian`` (exact for a
        conformal projection, whose Jacobian is a rotation times a scale).
        """
        if self.crs is None:
            return np.eye(3)
        rotation, _ = polar(self.local_jacobian(map_xyz))
        return rotation

    def enu_to_local(self, map_xyz):
        """Rotation (3x3) taking vectors in east-north-up at ``map_xyz`` to the local frame: v_local = Q v_enu.

        Found by transforming the local frame's axes through ECEF into the topocentric frame at the point;
        both frames are rigid images of ECEF, so this is exact.
        """
        if self.crs is None:
            return np.eye(3)
        map_xyz = np.asarray(map_xyz, dtype=float).reshape(3)
        return self._at_point("enu", map_xyz, lambda: self._enu_to_local(map_xyz))

    def _enu_to_local(self, map_xyz):
        at_point = self._topocentric_at(self.map_to_geographic(map_xyz))
        axes_local = np.vstack([np.zeros(3), _AXIS_LENGTH * np.eye(3)])
        axes_at_point = self._apply(at_point, self.local_to_geographic(axes_local))
        local_to_point = ((axes_at_point[1:] - axes_at_point[0]) / _AXIS_LENGTH).T
        rotation, _ = polar(local_to_point)
        return rotation.T

    def meridian_convergence_deg(self, map_xyz):
        """Angle (degrees) from true north to grid north at a point, positive when grid north is east of true.

        pyproj's ``Proj.get_factors`` gives the same for projected CRSs; here it comes from the transforms so
        that it holds for any CRS PROJ can convert.
        """
        grid_north_enu = self.enu_to_local(map_xyz).T @ self.grid_to_local(map_xyz)[:, 1]
        return float(np.degrees(np.arctan2(grid_north_enu[0], grid_north_enu[1])))


# The attributes of a LocalFrame that depend on its CRS alone.
_CRS_TERMS = ("warnings", "_geographic_3d", "semi_major_metre", "flattening", "_ellipsoid", "is_projected", "_map_3d",
              "heights", "_map_to_geographic", "height_unit", "metres_per_height_unit")


class _Topocentric:
    """Geographic coordinates (degrees, metres) <-> east, north, up metres at an origin, with pyproj's
    ``transform(x, y, z, direction=...)``: PROJ's geocentric coordinates of the points, less the origin's,
    turned by the rotation ``+proj=topocentric`` applies (rows: east, north, up at the origin's geodetic
    longitude and latitude). One geocentric transformer serves every origin, so a frame costs no PROJ setup."""

    def __init__(self, geocentric, lon_deg, lat_deg, height, origin=None):
        self._geocentric = geocentric
        self._origin = np.array(geocentric.transform(lon_deg, lat_deg, height) if origin is None else origin,
                                dtype=float)
        lon, lat = np.radians(lon_deg), np.radians(lat_deg)
        self._rotation = np.array([
            [-np.sin(lon), np.cos(lon), 0.0],
            [-np.sin(lat) * np.cos(lon), -np.sin(lat) * np.sin(lon), np.cos(lat)],
            [np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)],
        ])

    def transform(self, x, y, z, direction="FORWARD"):
        scalar = np.ndim(x) == 0
        x, y, z = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (x, y, z))
        if direction == "FORWARD":
            out = (self._cart(x, y, z) - self._origin) @ self._rotation.T
        else:
            ecef = np.column_stack([x, y, z]) @ self._rotation + self._origin
            out = self._cart(ecef[:, 0], ecef[:, 1], ecef[:, 2], direction="INVERSE")
        return tuple(float(v[0]) for v in out.T) if scalar else tuple(out.T)

    def from_geocentric(self, ecef):
        """Geocentric points (n, 3) -> east, north, up (n, 3): ``transform`` FORWARD after its PROJ call."""
        return (ecef - self._origin) @ self._rotation.T

    def _cart(self, x, y, z, direction="FORWARD"):
        """pyproj's geocentric transform of arrays (n,), as (n, 3)."""
        return np.column_stack(transform_arrays(self._geocentric, x, y, z, direction=direction))


def _centroid(crs, map_xyz):
    """The centroid of points (n, 3) in the CRS's map coordinates (longitudes averaged about the first one, so
    control straddling the antimeridian stays together)."""
    map_xyz = np.asarray(map_xyz, dtype=float).reshape(-1, 3)
    centroid = map_xyz.mean(axis=0)
    if crs is not None and horizontal_crs(crs).is_geographic:
        reference = map_xyz[0, 0]
        centroid[0] = reference + np.mean((map_xyz[:, 0] - reference + 180.0) % 360.0 - 180.0)
    return centroid


def _compound_example(crs):
    authority = crs.to_authority(min_confidence=90)
    return f"{authority[0]}:{authority[1]}+5773" if authority else "EPSG:<code>+5773"


def _inverse_flattening(ellipsoid):
    """Inverse flattening of a pyproj Ellipsoid (0 for a sphere, as PROJ's +rf would not accept)."""
    rf = ellipsoid.inverse_flattening
    if not rf or not np.isfinite(rf):
        a, b = ellipsoid.semi_major_metre, ellipsoid.semi_minor_metre
        return a / (a - b) if a != b else 0.0
    return float(rf)


def camera_terms(frames, local_xyz):
    """What the map terms of many photos ask of their frames, as a few PROJ calls for all of them.

    ``frames``: one :class:`LocalFrame` per photo, all with a CRS; ``local_xyz`` (k, 3): each photo's camera in
    its frame. Returns ``(map_xyz, geographic, local_jacobian, enu_to_local)``: per photo what its frame's
    :meth:`~LocalFrame.local_to_map`, :meth:`~LocalFrame.local_to_geographic` (k, 3), and at the camera's map
    position :meth:`~LocalFrame.local_jacobian` and :meth:`~LocalFrame.enu_to_local` (k, 3, 3) give, by the
    same steps (frames of different CRSs go in one group per CRS).
    """
    local_xyz = np.asarray(local_xyz, dtype=float).reshape(-1, 3)
    out = [np.empty((len(frames), 3)), np.empty((len(frames), 3)), np.empty((len(frames), 3, 3)),
           np.empty((len(frames), 3, 3))]
    groups = {}
    for index, frame in enumerate(frames):
        key = (id(frame._map_to_geographic), id(frame._geographic_to_local._geocentric), frame.is_projected)
        groups.setdefault(key, []).append(index)
    for indices in groups.values():
        for array, value in zip(out, _camera_terms_of_group([frames[i] for i in indices], local_xyz[indices])):
            array[indices] = value
    return tuple(out)


def _camera_terms_of_group(frames, local_xyz):
    """:func:`camera_terms` of frames sharing their CRS's transformers."""
    first = frames[0]
    geocentric, to_geographic = first._geographic_to_local._geocentric, first._map_to_geographic
    origins = np.stack([f._geographic_to_local._origin for f in frames])
    rotations = np.stack([f._geographic_to_local._rotation for f in frames])  # rows: east, north, up at the origin
    count = len(frames)

    def apply(transformer, xyz, direction="FORWARD"):
        return LocalFrame._apply(transformer, xyz, direction)

    def to_ecef(local, photo):  # local (m, 3) of the photos ``photo`` (m,): as _Topocentric's INVERSE
        return np.einsum("mi,mij->mj", local, rotations[photo]) + origins[photo]

    def to_local(ecef, photo):  # as _Topocentric's FORWARD
        return np.einsum("mj,mij->mi", ecef - origins[photo], rotations[photo])

    photos = np.arange(count)
    geographic = apply(geocentric, to_ecef(local_xyz, photos), "INVERSE")
    map_xyz = apply(to_geographic, geographic, "INVERSE")
    # d(local)/d(map) by central differences, as LocalFrame._local_jacobian.
    step = np.full(3, _GRID_STEP)
    if not first.is_projected:
        step[:2] = np.degrees(_GRID_STEP / first.semi_major_metre)
    offsets = np.vstack([np.diag(step), -np.diag(step)])
    points = (map_xyz[:, None, :] + offsets[None]).reshape(-1, 3)
    sixfold = np.repeat(photos, 6)
    local = to_local(apply(geocentric, apply(to_geographic, points)), sixfold).reshape(count, 6, 3)
    jacobian = np.swapaxes((local[:, :3] - local[:, 3:]) / (2.0 * step[None, :, None]), 1, 2)
    # East-north-up at the camera, as LocalFrame._enu_to_local: the local axes carried to the camera's frame.
    at_camera = apply(to_geographic, map_xyz)
    camera_ecef = apply(geocentric, at_camera)
    camera_rotation = enu_rotations(at_camera[:, 0], at_camera[:, 1])
    axes_local = np.tile(np.vstack([np.zeros(3), _AXIS_LENGTH * np.eye(3)]), (count, 1))
    fourfold = np.repeat(photos, 4)
    axes_ecef = apply(geocentric, apply(geocentric, to_ecef(axes_local, fourfold), "INVERSE"))
    axes_at_camera = np.einsum("mj,mij->mi", axes_ecef - camera_ecef[fourfold], camera_rotation[fourfold])
    axes_at_camera = axes_at_camera.reshape(count, 4, 3)
    local_to_camera = np.swapaxes((axes_at_camera[:, 1:] - axes_at_camera[:, :1]) / _AXIS_LENGTH, 1, 2)
    return map_xyz, geographic, jacobian, np.swapaxes(polar_rotations(local_to_camera), 1, 2)


def enu_rotations(lon_deg, lat_deg):
    """The rotations (k, 3, 3) from geocentric axes to east, north, up (rows) at longitudes and latitudes
    (degrees, (k,) each), as :class:`_Topocentric` makes each."""
    lon, lat = np.radians(lon_deg), np.radians(lat_deg)
    return np.stack([
        np.stack([-np.sin(lon), np.cos(lon), np.zeros_like(lon)], axis=-1),
        np.stack([-np.sin(lat) * np.cos(lon), -np.sin(lat) * np.sin(lon), np.cos(lat)], axis=-1),
        np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)], axis=-1),
    ], axis=-2)


def polar_rotations(matrices):
    """The rotations of the polar decompositions of (k, 3, 3) matrices (``scipy.linalg.polar``'s ``u``)."""
    left, _, right = np.linalg.svd(matrices)
    return left @ right
