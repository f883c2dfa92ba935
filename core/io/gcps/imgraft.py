"""ImGRAFT's GCP text (the MATLAB toolbox's demos, e.g. ``gcp8902.txt``): ``X Y Z U V`` per row.

Layout::

    % comments start with a percent sign
    445562 7395662 596.4 1951+9 1490+4      <- world X, Y, Z; pixel U (column), V (row)

Whitespace separated, five values, no CRS (world coordinates are whatever the survey used: give ``crs=``), no
photo name and no GCP name: ids are the rows' order, ``1``, ``2``, ... Pixels are MATLAB's: 1-based, pixel
centres at integers, so GDAL column = U - 0.5 and row = V - 0.5.

A cell written as a sum (``1951+9``) is read as the sum, the corrected value its author wrote: ImGRAFT's
demo files carry five such rows, which MATLAB's ``load()`` of that era read as their first term only (the
published demo's 5.1 px fit; with the sums its own fit reaches 3.0 px). The reader says which rows were
summed.
"""

import re

from .common import fail, parse_number
from ...gcp import GcpRows

FORMAT = "imgraft"
PIXEL_TO_GDAL = -0.5  # MATLAB pixel centres are integers from 1
_TERM = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?:[-+](?:\d+\.?\d*|\.\d+))*$")


def _rows(text):
    for number, line in enumerate(text.split("\n"), start=1):
        line = line.split("%", 1)[0].strip()
        if line:
            yield number, line


def looks_like(text):
    """Whether the text is ImGRAFT's: '%' comments and rows of five values (numbers or sums of numbers)."""
    rows = list(_rows(text))[:3]
    if not rows or not text.lstrip().startswith("%"):
        return False
    return all(len(line.split()) == 5 and all(_TERM.match(t) for t in line.split()) for _, line in rows)


def _value(token, path, number, column):
    terms = re.findall(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", token)
    if not _TERM.match(token) or not terms:
        raise fail(path, number, f"{column} {token!r} is not a number (or a sum of numbers).")
    return sum(parse_number(t, path, number, column) for t in terms), len(terms) > 1


def parse(path, text):
    """(points, crs (None), warnings) of an ImGRAFT GCP text."""
    points, summed, warnings = GcpRows(), [], []
    for number, line in _rows(text):
        tokens = line.split()
        if len(tokens) != 5:
            raise fail(path, number, f"{len(tokens)} value(s) where an ImGRAFT GCP row has 5 (X Y Z U V).")
        values = [_value(t, path, number, c) for t, c in zip(tokens, ("X", "Y", "Z", "U", "V"))]
        if any(was_sum for _, was_sum in values):
            summed.append(number)
        x, y, z, u, v = (value for value, _ in values)
        points.add(str(len(points) + 1), x, y, z, u + PIXEL_TO_GDAL, v + PIXEL_TO_GDAL, image="", line=number)
    if not len(points):
        raise fail(path, None, "holds only comments: no GCP rows 'X Y Z U V'.")
    if summed:
        warnings.append(f"{path}: line(s) {', '.join(map(str, summed))} write values as sums (e.g. '1951+9'): read as "
                        "the sums, the corrected values (MATLAB's load() read only the first term).")
    return points, None, warnings
