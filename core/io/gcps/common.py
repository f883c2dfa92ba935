"""What the GCP readers share: numbers, CRSs, messages, and the checks every format gets.

Every refusal is an :class:`~resection.core.errors.InputError` whose message starts with the file and the line
("gcp_list.txt, line 7: ..."), names the culprit and says what to do. Doubts that do not stop the reading
(duplicated ids, the same point twice, two GCPs on one pixel, pixels outside a photo of known size, skipped
rows) go to ``GcpSet.warnings``; :mod:`resection.core.checks` finds them and ``orient`` decides.

Map coordinates are kept in east/north order whatever the CRS's own axis order: for a geographic CRS ``x`` is
the longitude and ``y`` the latitude (pyproj's ``always_xy=True`` order, as GIS files write them).
"""

import math
import os
import re

import numpy as np
import pyproj
from pyproj.exceptions import CRSError

from ...checks import SAME_PIXEL_PX, close_pairs, pixels_outside, repeated_rows
from ...errors import InputError

CRS_FORMS = "EPSG:32722, a '+proj=...' string, 'WGS84 UTM 22S' or 'WGS84'"


def numbered_lines(text):
    """(line number from 1, stripped line) for the lines that are neither blank nor whole-line ``#`` comments."""
    return significant_lines(enumerate(text.split("\n"), start=1))


def significant_lines(numbered):
    """The (number, stripped line) of ``numbered`` ((number, line) pairs, e.g. from ``stream_lines``) that are
    neither blank nor whole-line ``#`` comments."""
    for number, line in numbered:
        stripped = line.strip()
        if stripped and not stripped.startswith("#"):
            yield number, stripped


def at(path, line=None):
    """How a message names a place in a file."""
    name = os.path.basename(path) if path else "the GCP file"
    return f"{name}, line {line}" if line is not None else name


def fail(path, line, message):
    return InputError(f"{at(path, line)}: {message}")


def parse_number(text, path, line, column, allow_nan=False, decimal_comma=False):
    """A finite float from ``text``; NaN only when ``allow_nan`` (a missing height), never inf."""
    try:  # the common case first: a plain finite number
        value = float(text)
        if math.isfinite(value):
            return value
    except ValueError:
        pass
    original = text
    text = text.strip().strip('"').strip("'")
    if decimal_comma and "," in text and "." not in text:
        text = text.replace(",", ".")
    try:
        value = float(text)
    except ValueError:
        if text == "":
            raise fail(path, line, f"{column} is empty: fill it in or delete the row.") from None
        raise fail(
            path, line, f"{column} is {original.strip()!r}, not a number: correct the value (use '.' as the decimal "
            "separator) or delete the row."
        ) from None
    if math.isnan(value):
        if allow_nan:
            return value
        raise fail(path, line, f"{column} is NaN: give a value or delete the row.")
    if math.isinf(value):
        raise fail(path, line, f"{column} is {original.strip()!r}, not a finite number: correct it or delete the row.")
    return value


def to_crs(value, path=None, line=None, what="CRS"):
    """A ``pyproj.CRS`` from a CRS, an EPSG code, WKT, a PROJ string or the ODM forms ('WGS84 UTM 22S', 'WGS84').

    A definition that names a known EPSG CRS exactly (e.g. the '+proj=utm +zone=22 +south +datum=WGS84' of
    ODM files) is returned as that EPSG CRS, so that reports say 'EPSG:32722'.
    """
    if value is None:
        return None
    if isinstance(value, pyproj.CRS):
        return value
    if hasattr(value, "to_wkt") and not isinstance(value, str):  # rasterio's CRS and the like
        value = value.to_wkt()
    if isinstance(value, (int, np.integer)):
        value = f"EPSG:{int(value)}"
    text = str(value).strip()
    odm = _odm_crs_text(text)
    try:
        crs = pyproj.CRS.from_user_input(odm or text)
    except CRSError as error:
        detail = str(error).split(":", 1)[-1].strip() or str(error)
        where = f"{at(path, line)}: " if path else ""
        raise InputError(
            f"{where}unknown {what} {text!r} ({detail}); write it as {CRS_FORMS}, or as WKT."
        ) from None
    if text.startswith("+") or odm:
        code = crs.to_epsg(min_confidence=70)
        if code is not None:
            candidate = pyproj.CRS.from_epsg(code)
            if candidate == crs:
                return candidate
    return crs


_UTM = re.compile(r"^WGS\s*-?\s*84\s+UTM\s+(?:ZONE\s+)?(\d{1,2})\s*([NS]?)$", re.IGNORECASE)


def _odm_crs_text(text):
    """'WGS84 UTM 22S' -> 'EPSG:32722', 'WGS84' -> 'EPSG:4326'; None for anything else."""
    if re.fullmatch(r"WGS\s*-?\s*84", text, re.IGNORECASE):
        return "EPSG:4326"
    match = _UTM.match(text)
    if match:
        zone = int(match.group(1))
        if not 1 <= zone <= 60:
            return f"invalid UTM zone {zone}"  # pyproj refuses it, and the message shows the text
        return f"EPSG:{(32700 if match.group(2).upper() == 'S' else 32600) + zone}"
    return None


def looks_like_odm_crs(text):
    """Whether a line is written like an ODM CRS line (not whether the CRS exists)."""
    text = text.strip()
    return bool(
        re.match(r"^(EPSG|ESRI|IGNF):\s*\w+$", text, re.IGNORECASE)
        or text.startswith("+proj")
        or text.startswith("+init")
        or re.match(r"^WGS\s*-?\s*84\b", text, re.IGNORECASE)
    )


def image_size_for(image_size, image):
    """(width, height) for ``image`` from ``image_size``: None, one (w, h) for every photo, or {photo: (w, h)}."""
    if image_size is None:
        return None
    if isinstance(image_size, dict):
        from ...gcp import image_key

        wanted = image_key(image)
        for key, size in image_size.items():
            if image_key(key) == wanted:
                return check_size(size)
        return None
    return check_size(image_size)


def check_size(size, where=""):
    """``(width, height)`` in pixels from ``size``, refused with a message (prefixed by ``where``) if not."""
    prefix = f"{where}: " if where else ""
    try:
        width, height = (float(v) for v in size)
    except (TypeError, ValueError):
        raise InputError(f"{prefix}image_size must be (width, height) in pixels, got {size!r}.") from None
    if not (width >= 1 and height >= 1 and math.isfinite(width) and math.isfinite(height)
            and width.is_integer() and height.is_integer()):
        raise InputError(f"{prefix}image_size must be whole positive numbers (width, height) of pixels, got {size!r}.")
    return width, height


def finish(rows, crs, path, format_name, warnings, crs_override=None, image=None, image_size=None):
    """The GcpSet every reader returns (from its :class:`~resection.core.gcp.GcpRows`): CRS chosen, photo
    filtered, coordinates checked, doubts noted."""
    file_crs = crs
    if crs_override is not None:
        crs = to_crs(crs_override, what="CRS given with crs=")
        if file_crs is not None and file_crs != crs:
            warnings.append(
                f"{at(path)} says its CRS is {crs_name(file_crs)}; crs={crs_name(crs)} given by the caller is used."
            )
    if not len(rows):
        detail = " ".join(warnings) if warnings else "add rows after the header."
        raise fail(path, None, f"holds no usable GCPs: {detail}")
    gcps = rows.to_set(crs=crs, source=path, format=format_name, warnings=warnings)
    if image is not None:
        gcps = gcps.for_image(image)
    _check_map_coordinates(gcps)
    _warn_pixels_outside(gcps, image_size)
    gcps = _drop_repeated_rows(gcps)
    _warn_duplicate_ids(gcps)
    _warn_shared_pixels(gcps)
    return gcps


def crs_name(crs):
    if crs is None:
        return "none"
    code = crs.to_epsg(min_confidence=90)
    return f"EPSG:{code} ({crs.name})" if code else crs.name


def _check_map_coordinates(gcps):
    crs = gcps.crs
    if crs is None or not len(gcps):
        return
    xyz = gcps.map_xyz
    x, y = xyz[:, 0], xyz[:, 1]
    if crs.is_geographic:
        bad_lat = np.abs(y) > 90
        bad_lon = np.abs(x) > 180
        if np.any(bad_lat):
            point = gcps.point(int(np.argmax(bad_lat)))
            if np.all(np.abs(x) <= 90):
                raise InputError(
                    f"{at(gcps.source, point.line)}: latitude {point.y:g} of GCP {point.id!r} is beyond +-90 "
                    f"degrees while every longitude is within +-90: longitude and latitude look swapped. The "
                    f"file must give longitude first (x = longitude, y = latitude) for {crs_name(crs)}: swap "
                    "the two columns."
                )
            raise InputError(
                f"{at(gcps.source, point.line)}: latitude {point.y:g} of GCP {point.id!r} is beyond +-90 degrees: "
                f"for {crs_name(crs)} the coordinates must be longitude, latitude in degrees; if they are "
                "projected (metres), give their CRS instead."
            )
        if np.any(bad_lon):
            point = gcps.point(int(np.argmax(bad_lon)))
            raise InputError(
                f"{at(gcps.source, point.line)}: longitude {point.x:g} of GCP {point.id!r} is beyond +-180 degrees: "
                f"for {crs_name(crs)} the coordinates must be longitude, latitude in degrees; if they are "
                "projected (metres), give their CRS instead."
            )
    elif crs.is_projected and len(x) >= 3 and np.all(np.abs(x) <= 180) and np.all(np.abs(y) <= 90):
        spread = max(np.ptp(x), np.ptp(y))
        if spread < 1.0:
            gcps.warnings.append(
                f"{at(gcps.source)}: every coordinate is within +-180/+-90 and they spread over {spread:.3g} "
                f"units only, although {crs_name(crs)} is projected: they look like degrees; if so, give the "
                "geographic CRS (e.g. EPSG:4326, longitude first)."
            )


def _warn_pixels_outside(gcps, image_size):
    """GCPs outside the photo's frame (when the size is known): warned here, refused by ``orient`` for that
    photo only, so the other photos of a list can still be oriented."""
    if image_size is None:
        return
    pixel = gcps.pixel_xy
    sizes = [image_size_for(image_size, name) for name in gcps.photo_names]
    width = np.array([np.nan if size is None else size[0] for size in sizes])[gcps.photo_codes]
    height = np.array([np.nan if size is None else size[1] for size in sizes])[gcps.photo_codes]
    known = np.isfinite(width)
    outside = np.zeros(len(gcps), dtype=bool)
    for w, h in {size for size in sizes if size is not None}:  # one test per distinct size, as pixels_outside takes it
        these = known & (width == w) & (height == h)
        outside[these] = pixels_outside(pixel[these], w, h)
    for row in np.flatnonzero(outside).tolist():
        point = gcps.point(row)
        w, h = width[row], height[row]
        gcps.warnings.append(
            f"{at(gcps.source, point.line)}: {point.where} is at pixel ({point.col:g}, {point.row:g}), outside "
            f"the {w:g} x {h:g} image: check the pixel columns (and that the image size is that of "
            "the photo the pixels were measured on), or delete the row."
        )


def _drop_repeated_rows(gcps):
    """Exact copies of a row (same id, photo, map and pixel coordinates) carry nothing new: keep the first."""
    copies = {}
    for rows in gcps.row_blocks(CHECK_BLOCK_ROWS):
        columns = _columns_of(gcps, rows)
        for group in repeated_rows([columns["photo"], columns["id"], *columns["map_xyz"].T, *columns["pixel_xy"].T]):
            copies.update((int(rows[row]), int(rows[group[0]])) for row in group[1:])
    if not copies:
        return gcps
    for row, first in sorted(copies.items()):
        point = gcps.point(row)
        gcps.warnings.append(
            f"{at(gcps.source, point.line)}: the same point twice: {point.where} repeats line {gcps.line(first)} "
            "exactly; the copy is ignored (delete it from the file)."
        )
    kept = np.ones(len(gcps), dtype=bool)
    kept[list(copies)] = False
    reduced = gcps.take(np.flatnonzero(kept))
    reduced.warnings = gcps.warnings
    return reduced


def _warn_duplicate_ids(gcps):
    found = []
    for rows in gcps.row_blocks(CHECK_BLOCK_ROWS):
        columns = _columns_of(gcps, rows)
        found += [rows[group].tolist() for group in repeated_rows([columns["photo"], columns["id"]])]
    for rows in sorted(found):
        image, gcp_id = gcps.photo_names[gcps.photo_codes[rows[0]]], gcps.id_names[gcps.id_codes[rows[0]]]
        where = f" in photo {image!r}" if image else ""
        listed = ", ".join(str(gcps.line(r)) for r in rows if gcps.line(r) is not None)
        gcps.warnings.append(
            f"{at(gcps.source)}: GCP id {gcp_id!r} appears {len(rows)} times{where}"
            f"{' (lines ' + listed + ')' if listed else ''} with different coordinates: all are kept, so that "
            "robust estimation can reject the wrong one; without it, delete or rename the wrong row."
        )


def _warn_shared_pixels(gcps):
    """Two different GCPs of one photo on (nearly) the same pixel: at least one of them is misplaced."""
    found = []
    for rows in gcps.row_blocks(CHECK_BLOCK_ROWS):
        columns = _columns_of(gcps, rows)
        pairs = close_pairs(columns["pixel_xy"], SAME_PIXEL_PX, groups=columns["photo"])
        found += [(int(rows[i]), int(rows[j])) for i, j in pairs.tolist()]
    for i, j in sorted(found):
        a, b = gcps.point(i), gcps.point(j)
        pixel_gap = float(np.hypot(a.col - b.col, a.row - b.row))
        ground_gap = float(np.hypot(a.x - b.x, a.y - b.y))
        if a.id == b.id and ground_gap == 0:
            continue  # the same GCP, already reported as a duplicated id
        if ground_gap == 0:
            message = "name the same map position"
        else:
            message = f"are {ground_gap:.4g} map units apart on the ground"
        gcps.warnings.append(
            f"{at(gcps.source)}: GCPs {a.id!r} (line {a.line}) and {b.id!r} (line {b.line}) in photo {a.image!r} "
            f"are {pixel_gap:.2f} px apart in the image but {message}: one of them is probably misplaced; check "
            "both in the photo."
        )


# Rows checked at once (whole photos) for repeats and shared pixels: the checks' scratch arrays stay a few MB
# whatever the length of the list.
CHECK_BLOCK_ROWS = 1 << 16


def _columns_of(gcps, rows):
    """The photo and id codes, map and pixel coordinates of ``rows`` (a block of whole photos, or every row)."""
    return {"photo": gcps.photo_codes[rows], "id": gcps.id_codes[rows], "map_xyz": gcps.map_xyz_of(rows),
            "pixel_xy": gcps.pixel_xy_of(rows)}
