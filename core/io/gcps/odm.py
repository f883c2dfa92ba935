"""OpenDroneMap ``gcp_list.txt``.

Layout (ODM's opendm/gcp.py; OpenSfM's io.read_gcp_list, which ODM hands the file to)::

    +proj=utm +zone=22 +south +datum=WGS84 +units=m +no_defs      <- line 1: the CRS
    geo_x geo_y geo_z im_x im_y image_name [gcp_name] [extra ...]  <- whitespace separated
    # comments and blank lines are skipped

The CRS line is ``EPSG:n``, a ``+proj=`` string, ``WGS84 UTM <zone><N|S>`` or ``WGS84`` (EPSG:4326, with
geo_x the LONGITUDE). A file without a CRS line is refused (naming line 1) unless ``crs=`` is given.
A NaN height is a missing height (OpenSfM treats it so); NaN anywhere else is refused.

Pixels: ODM passes ``im_x im_y`` to OpenSfM's ``features.normalized_image_coordinates``, which takes them in
the OpenCV convention (the CENTRE of the top-left pixel is (0, 0): ``x_n = (px + 0.5 - w/2) / max(w, h)``).
In GDAL terms (corner origin) that is ``col = im_x + 0.5``, ``row = im_y + 0.5``: the reader adds the 0.5.
Rows without a GCP name get ids ``gcp1``, ``gcp2``, ... numbered by the first line at which each distinct map
position appears, so that the same ground point has the same id in every photo.
"""

import re

from .common import fail, numbered_lines, parse_number, to_crs
from ...gcp import GcpRows

FORMAT = "odm"
# GDAL column/row = ODM im_x/im_y + this (ODM/OpenSfM pixel centres are integers).
PIXEL_TO_GDAL = 0.5
ROW_LAYOUT = "geo_x geo_y geo_z im_x im_y image_name [gcp_name]"


def looks_like_row(line):
    """Whether a line is an ODM GCP row: at least 6 whitespace-separated values, the first five numbers."""
    tokens = line.split()
    if len(tokens) < 6:
        return False
    try:
        [float(t) for t in tokens[:5]]
    except ValueError:
        return False
    return True


def parse(path, text, crs_override=None):
    """(rows (a :class:`~resection.core.gcp.GcpRows`), crs or None, warnings) of an ODM gcp_list.txt."""
    points, crs, warnings, _ = parse_lines(path, numbered_lines(text), crs_override)
    return points, crs, warnings


def parse_lines(path, lines, crs_override=None, image=None):
    """(rows (a :class:`~resection.core.gcp.GcpRows`), crs or None, warnings, photos in the file in order) of an ODM gcp_list.txt given as
    (number, stripped line) pairs, read as they come. With ``image`` only that photo's rows become GCPs (and
    only theirs are checked): one pass over a huge list keeps only what is asked for."""
    from ...gcp import image_key

    lines = iter(lines)
    warnings = []
    first = next(lines, None)
    if first is None:
        raise fail(path, None, "holds only comments or blank lines: no CRS line and no GCPs.")
    first_number, first_line = first
    if looks_like_row(first_line):
        if crs_override is None:
            raise fail(
                path, first_number,
                f"the first line of an ODM gcp_list.txt must be the CRS ({_forms()}), but it is a GCP row: "
                "add the CRS line at the top of the file, or give the CRS with crs=."
            )
        crs, rows = None, _chain([first], lines)
        warnings.append(f"{path} has no CRS line; the CRS given with crs= is used.")
    else:
        # crs= rules when given; the file's line is then read only to say that it was overridden.
        crs = to_crs(first_line, path, first_number) if crs_override is None else _try_crs(first_line)
        rows = lines

    wanted = None if image is None else image_key(image)
    points = GcpRows()
    ids_by_position = {}
    # One string per photo name (the rows share it), and whether it is the photo asked for.
    photos = {}
    any_row = False
    for number, line in rows:
        any_row = True
        if "#" in line:
            line = _cut_comment(line)
        tokens = line.split()
        if len(tokens) < 6:
            hint = ""
            if any(sep in line for sep in ",;"):
                hint = " The values must be separated by spaces or tabs, not commas or semicolons."
            raise fail(
                path, number,
                f"{len(tokens)} value(s) where an ODM GCP row needs at least 6 ({ROW_LAYOUT}).{hint} "
                "Correct the row or delete it."
            )
        name = tokens[5]
        photo = photos.get(name)
        if photo is None:
            photo = photos[name] = (name, wanted is None or image_key(name) == wanted)
        name, kept = photo
        named = len(tokens) >= 7
        if not kept and named:
            continue  # another photo's row: nothing of it is needed
        x = parse_number(tokens[0], path, number, "geo_x")
        y = parse_number(tokens[1], path, number, "geo_y")
        z = parse_number(tokens[2], path, number, "geo_z", allow_nan=True)
        if named:
            gcp_id = tokens[6]  # GcpRows keeps the ids as bytes, not a string each
        else:  # numbered by the first row of each map position in the whole file, whichever photo
            key = (x, y, "nan" if z != z else z)
            gcp_id = ids_by_position.setdefault(key, f"gcp{len(ids_by_position) + 1}")
            if not kept:
                continue
        col = parse_number(tokens[3], path, number, "im_x")
        row = parse_number(tokens[4], path, number, "im_y")
        points.add(gcp_id, x, y, z, col + PIXEL_TO_GDAL, row + PIXEL_TO_GDAL, image=name, line=number)
    if not any_row:
        raise fail(path, None, f"holds a CRS line but no GCP rows: add rows '{ROW_LAYOUT}'.")
    return points, crs, warnings, list(photos)


def _chain(first, rest):
    yield from first
    yield from rest


def _try_crs(text):
    """The file's CRS when it parses; None (the caller's crs= rules anyway) when it does not."""
    try:
        return to_crs(text)
    except Exception:  # noqa: BLE001 - only a courtesy comparison with crs=
        return None


_TRAILING_COMMENT = re.compile(r"[ \t]#")


def _cut_comment(line):
    """Drop a trailing '# ...' comment (a '#' after whitespace)."""
    match = _TRAILING_COMMENT.search(line)
    return line[:match.start()].rstrip() if match else line


def _forms():
    return "EPSG:32722, '+proj=utm +zone=22 +south +datum=WGS84 +units=m +no_defs', 'WGS84 UTM 22S' or 'WGS84'"
