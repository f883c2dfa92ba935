"""QGIS Georeferencer ``.points`` files.

Layout (QGIS src/app/georeferencer, QgsGCPList::loadGcps / saveGcps)::

    #CRS: <WKT or any definition QGIS accepts>        <- optional
    mapX,mapY,sourceX,sourceY,enable,dX,dY,residual   <- header (older: mapX,mapY,pixelX,pixelY,enable,...)
    658528.361,7167002.098,2460.6,-233.9,1,0,0,0

Very old files are tab separated; QGIS splits a row on ',' when it holds one, else on tabs, and reads only the
first five columns. The source coordinates of a photo without georeferencing are GDAL's pixel coordinates with
the row negated (QGIS shows such a raster with y up): ``col = sourceX``, ``row = -sourceY``, corner origin.

What this reader adds: columns are found by their header names (``mapZ``, ``z`` or ``height`` is taken as the
height when present: QGIS itself has none, so heights are NaN otherwise); ``enable`` = 0 rows are skipped, with
a note. A file whose sourceY are all >= 0 looks like rows rather than -rows: it is read as rows, with a
warning; positive and negative sourceY mixed in one file are refused. Without ``#CRS:`` the CRS is None and
the caller decides (QGIS uses the project's CRS then). The photo is the file name without ``.points`` (QGIS
names the file after the raster) unless ``image=`` names it. Ids are ``gcp1``, ``gcp2``, ... by data row.
"""

import os
from array import array

from .common import fail, parse_number, to_crs
from ...gcp import GcpRows

FORMAT = "qgis-points"
_X = ("mapx",)
_Y = ("mapy",)
_Z = ("mapz", "z", "height", "elevation")
_COL = ("sourcex", "pixelx")
_ROW = ("sourcey", "pixely")
_ENABLE = ("enable", "enabled")


def looks_like(first_line):
    lowered = first_line.strip().lower()
    return lowered.startswith("#crs:") or (lowered.startswith("mapx") and ("sourcex" in lowered or "pixelx" in lowered))


def image_from_path(path):
    """The photo a .points file belongs to: 'IMG_1.JPG.points' -> 'IMG_1.JPG'."""
    name = os.path.basename(path)
    return name[: -len(".points")] if name.lower().endswith(".points") else os.path.splitext(name)[0]


def parse(path, text, image=None):
    """(rows (a :class:`~resection.core.gcp.GcpRows`), crs or None, warnings) of a QGIS .points file."""
    warnings = []
    lines = text.split("\n")
    index = 0
    while index < len(lines) and not lines[index].strip():
        index += 1
    crs = None
    if index < len(lines) and lines[index].strip().lower().startswith("#crs:"):
        definition = lines[index].strip()[len("#crs:"):].strip()
        if definition:
            crs = to_crs(definition, path, index + 1, what="CRS on the #CRS: line")
        index += 1
    while index < len(lines) and not lines[index].strip():
        index += 1
    if index >= len(lines):
        raise fail(path, None, "holds a #CRS: line but no header: expected 'mapX,mapY,sourceX,sourceY,enable,...'.")
    header_number = index + 1
    header_line = lines[index].strip()
    delimiter = "," if "," in header_line else "\t"
    names = [name.strip().lower() for name in header_line.split(delimiter)]
    columns = _columns(names, path, header_number, header_line)
    needed = max(columns[key] for key in ("x", "y", "col", "row")) + 1

    image = image or image_from_path(path)
    # Per row: x, y, z, column, sourceY, its ordinal and line; the rows are made once the sign of sourceY is known.
    values_read, numbers, disabled = array("d"), array("q"), []
    for number, line in enumerate(lines[index + 1:], start=header_number + 1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        values = stripped.split(",") if "," in stripped else stripped.split("\t")
        if len(values) < needed:
            hint = ""
            if len(values) == 1 and (";" in stripped or " " in stripped.strip()):
                hint = " The values must be separated by commas (or, in old files, tabs), not by semicolons or spaces."
            raise fail(
                path, number,
                f"{len(values)} value(s) where {needed} are needed ({', '.join(names[:needed])}).{hint} "
                "Correct the row or delete it."
            )
        if len(values) > len(names):
            raise fail(
                path, number,
                f"{len(values)} values but the header (line {header_number}) names {len(names)} columns: a stray "
                "delimiter, or a decimal comma? Use '.' as the decimal separator."
            )
        ordinal = len(numbers) // 2 + len(disabled) + 1
        gcp_id = f"gcp{ordinal}"
        if "enable" in columns and columns["enable"] < len(values):
            flag = values[columns["enable"]].strip().lower()
            if flag not in ("", "1", "0", "true", "false"):
                raise fail(path, number, f"enable is {flag!r}: it must be 1 (use the point) or 0 (skip it).")
            if flag in ("0", "false"):
                disabled.append(f"{gcp_id} (line {number})")
                continue
        x = parse_number(values[columns["x"]], path, number, names[columns["x"]])
        y = parse_number(values[columns["y"]], path, number, names[columns["y"]])
        z = float("nan")
        if "z" in columns and columns["z"] < len(values):
            z = parse_number(values[columns["z"]], path, number, names[columns["z"]], allow_nan=True)
        col = parse_number(values[columns["col"]], path, number, names[columns["col"]])
        source_row = parse_number(values[columns["row"]], path, number, names[columns["row"]])
        values_read.extend((x, y, z, col, source_row))
        numbers.extend((ordinal, number))

    if disabled:
        warnings.append(
            f"{os.path.basename(path)}: {len(disabled)} GCP(s) disabled in the file (enable = 0) are skipped: "
            f"{', '.join(disabled)}."
        )
    source_y, lines = values_read[4::5], numbers[1::2]
    positive = next(((value, line) for value, line in zip(source_y, lines) if value > 0), None)
    negative = next(((value, line) for value, line in zip(source_y, lines) if value < 0), None)
    if positive and negative:
        value, number = positive
        raise fail(
            path, number,
            f"sourceY is {value:g}, positive, while other rows (e.g. line {negative[1]}) are negative. QGIS writes "
            "sourceY = -row for a photo without georeferencing; positive values look like rows, not -rows. Make "
            "the column consistent (negate the positive values if they are rows)."
        )
    sign = 1.0 if positive else -1.0
    points = GcpRows()
    for k, (ordinal, line) in enumerate(zip(numbers[::2], lines)):
        x, y, z, col, source_row = values_read[5 * k:5 * k + 5]
        points.add(f"gcp{ordinal}", x, y, z, col, sign * source_row, image=image, line=line)
    if positive:
        warnings.append(
            f"{os.path.basename(path)}: every sourceY is >= 0 (line {positive[1]}: {positive[0]:g}). QGIS writes "
            "sourceY = -row for a photo without georeferencing, so these look like rows, not -rows, and are read "
            "as rows. If the photo was georeferenced when the points were taken, sourceX/sourceY are map "
            "coordinates, not pixels: take the points on the raw photo instead."
        )
    return points, crs, warnings


def _columns(names, path, number, header_line):
    """Column indices by header name; QGIS's positions (0..4) when the header does not name them."""
    found = {}
    for key, spellings in (("x", _X), ("y", _Y), ("z", _Z), ("col", _COL), ("row", _ROW), ("enable", _ENABLE)):
        for index, name in enumerate(names):
            if name in spellings:
                found[key] = index
                break
    if "x" not in found or "y" not in found:
        raise fail(
            path, number,
            f"the header {header_line!r} has no mapX and mapY columns: a QGIS .points header is "
            "'mapX,mapY,sourceX,sourceY,enable,dX,dY,residual'."
        )
    if "col" not in found or "row" not in found:
        raise fail(
            path, number,
            f"the header {header_line!r} has no sourceX/sourceY (or pixelX/pixelY) columns: a QGIS .points header is "
            "'mapX,mapY,sourceX,sourceY,enable,dX,dY,residual'."
        )
    return found
