"""CSV (or tab- or space-separated) GCP tables with a header; the CRS is given separately (``crs=``).

Columns are found by name, case and spaces ignored:

- id: ``id``, ``name``, ``label``, ``point``, ``gcp``, ``gcp_id``, ``gcp_name``, ``point_id`` (else ``gcp1``...)
- x: ``x``, ``easting``, ``east``, ``e``, ``lon``, ``long``, ``longitude``, ``map_x``, ``mapx``, ``x_map``
- y: ``y``, ``northing``, ``north``, ``n``, ``lat``, ``latitude``, ``map_y``, ``mapy``, ``y_map``
- z (optional, NaN when absent): ``z``, ``height``, ``elevation``, ``elev``, ``alt``, ``altitude``, ``h``, ``map_z``
- column: ``col``, ``column``, ``px``, ``pixel_x``, ``pixelx``, ``image_x``, ``u``, ``sourcex``, ``col_px``
- row: ``row``, ``py``, ``pixel_y``, ``pixely``, ``image_y``, ``v``, ``line``, ``row_px``
- photo (optional): ``image``, ``photo``, ``image_name``, ``image_id``, ``file``, ``filename``, ``shot_id``
- precision (optional; an empty cell takes the default): ``sigma_xy`` (``sxy``, ``std_xy``, ``sigma_h``) and
  ``sigma_z`` (``sz``, ``std_z``, ``sigma_v``), the ground standard deviations in metres on the ground (whatever the CRS's unit);
  ``sigma_px`` (``spx``, ``std_px``, ``pixel_sigma``), the pixel standard deviation per axis
- check point (optional): ``check`` (``role``, ``check_point``): ``check``, ``cp``, ``yes``, ``true``, ``1`` mark a
  check point (left out of the fit, reported as a check); ``control``, ``gcp``, ``no``, ``false``, ``0`` or empty
  a control point

Pixels are GDAL's (corner origin, row down). The delimiter is sniffed from the header: comma, semicolon, tab
or spaces; with a semicolon or tab delimiter a decimal comma is accepted. Without ``crs=`` the CRS is None:
the caller decides (``orient`` refuses to guess). Map x is the easting or the longitude, whatever the
column order in the file.
"""

import csv
import io
import re

from .common import fail, parse_number
from ...gcp import GcpRows

FORMAT = "csv"
SPELLINGS = {
    "id": ("id", "name", "label", "point", "gcp", "gcpid", "gcpname", "pointid", "pointname", "target"),
    "x": ("x", "easting", "east", "e", "lon", "long", "longitude", "mapx", "xmap", "worldx", "geox"),
    "y": ("y", "northing", "north", "n", "lat", "latitude", "mapy", "ymap", "worldy", "geoy"),
    "z": ("z", "height", "elevation", "elev", "alt", "altitude", "h", "mapz", "zmap", "worldz", "geoz"),
    "col": ("col", "column", "px", "pixelx", "imagex", "u", "sourcex", "colpx", "imx", "pixcol"),
    "row": ("row", "py", "pixely", "imagey", "v", "line", "rowpx", "imy", "pixrow"),
    "image": ("image", "photo", "imagename", "imageid", "file", "filename", "shotid", "shot", "img", "picture"),
    "sigma_xy": ("sigmaxy", "sxy", "stdxy", "sigmah", "sigmahorizontal"),
    "sigma_z": ("sigmaz", "sz", "stdz", "sigmav", "sigmavertical"),
    "sigma_px": ("sigmapx", "spx", "stdpx", "pixelsigma", "sigmapixel"),
    "check": ("check", "role", "checkpoint"),
}
CHECK_WORDS = {"check": True, "checkpoint": True, "cp": True, "yes": True, "y": True, "true": True, "1": True,
               "control": False, "gcp": False, "no": False, "n": False, "false": False, "0": False, "": False}
DELIMITERS = ((",", "comma"), (";", "semicolon"), ("\t", "tab"), (" ", "spaces"))
EXPECTED = "id, x, y, z, col, row (or name, easting/lon, northing/lat, height, px/pixel_x, py/pixel_y)"


def _key(name):
    return re.sub(r"[\s_\-\.\(\)\[\]]", "", name.strip().strip('"').strip("'").lower())


def header_columns(header_line):
    """(delimiter, names, {role: index}) for the delimiter that makes most of the header recognisable."""
    best = None
    for delimiter, _ in DELIMITERS:
        names = _split(header_line, delimiter)
        roles = {}
        for role, spellings in SPELLINGS.items():
            for index, name in enumerate(names):
                if _key(name) in spellings and index not in roles.values():
                    roles[role] = index
                    break
        score = (len(roles), len(names))
        if best is None or score > best[0]:
            best = (score, delimiter, names, roles)
    return best[1], best[2], best[3]


def looks_like(header_line):
    _, names, roles = header_columns(header_line)
    return len(names) > 1 and len(set(roles) & {"x", "y", "col", "row"}) >= 2


def _split(line, delimiter):
    if delimiter == " ":
        return line.split()
    return next(csv.reader(io.StringIO(line), delimiter=delimiter, skipinitialspace=True))


def parse(path, text, image=None):
    """(rows (a :class:`~resection.core.gcp.GcpRows`), None, warnings) of a CSV GCP table."""
    lines = [(n, line.strip()) for n, line in enumerate(text.split("\n"), start=1)]
    lines = [(n, line) for n, line in lines if line and not line.startswith("#")]
    if not lines:
        raise fail(path, None, "is empty: it needs a header line and GCP rows.")
    header_number, header_line = lines[0]
    delimiter, names, roles = header_columns(header_line)
    missing = [role for role in ("x", "y", "col", "row") if role not in roles]
    if missing:
        tried = ", ".join(label for _, label in DELIMITERS)
        hint = ""
        if {"col", "row"} & set(missing) and not {"x", "y"} & set(missing):
            hint = " If x, y are pixel coordinates, add the map coordinates of each point as further columns."
        raise fail(
            path, header_number,
            f"the header {header_line!r} has no {'/'.join(missing)} column(s) (delimiters tried: {tried}); "
            f"expected columns {EXPECTED}.{hint}"
        )
    rows = lines[1:]
    if not rows:
        raise fail(path, None, f"holds a header (line {header_number}) but no GCP rows: add the GCPs below it.")
    decimal_comma = delimiter in (";", "\t", " ")
    points = GcpRows()
    for number, line in rows:
        values = _split(line, delimiter)
        if len(values) != len(names):
            hint = ""
            others = [label for sep, label in DELIMITERS[:3] if sep != delimiter and sep in line]
            if others and len(values) < len(names):
                hint = f" The row contains {others[0]}s: is it separated by {others[0]}s while the header uses {_label(delimiter)}s?"
            elif delimiter == "," and len(values) > len(names):
                hint = " A decimal comma? Use '.' as the decimal separator, or separate the columns with semicolons."
            raise fail(
                path, number,
                f"{len(values)} value(s) but the header (line {header_number}) names {len(names)} columns "
                f"({', '.join(names)}).{hint} Correct the row or delete it."
            )

        def number_of(role, allow_nan=False):
            return parse_number(values[roles[role]], path, number, names[roles[role]], allow_nan, decimal_comma)

        gcp_id = values[roles["id"]].strip() if "id" in roles else ""
        gcp_id = gcp_id or f"gcp{len(points) + 1}"
        z = number_of("z", allow_nan=True) if "z" in roles and values[roles["z"]].strip() else float("nan")
        photo = values[roles["image"]].strip() if "image" in roles else (image or "")
        precision = {}
        for role in ("sigma_xy", "sigma_z", "sigma_px"):
            if role in roles and values[roles[role]].strip():
                value = number_of(role)
                if value < 0 or (role == "sigma_px" and value == 0):
                    raise fail(path, number, f"{names[roles[role]]} is {value:g}: a standard deviation must be "
                               f"{'positive' if role == 'sigma_px' else 'zero (exact) or more'}.")
                precision[role] = value
        if "check" in roles:
            word = values[roles["check"]].strip().strip('"').lower().replace(" ", "").replace("_", "")
            if word not in CHECK_WORDS:
                raise fail(path, number, f"{names[roles['check']]} is {values[roles['check']]!r}: write 'check' for a "
                           "check point or 'control' (or leave it empty) for a control point.")
            precision["check"] = CHECK_WORDS[word]
        points.add(gcp_id, number_of("x"), number_of("y"), z, number_of("col"), number_of("row"), image=photo,
                   line=number, **precision)
    return points, None, []


def _label(delimiter):
    return dict(DELIMITERS)[delimiter]
