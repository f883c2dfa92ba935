"""Ground control point records, as the readers return them and ``orient`` takes them.

Pixel coordinates are GDAL's (column, row; origin at the top-left corner of the top-left pixel). Map
coordinates are in ``GcpSet.crs``; a missing height is NaN.

A :class:`GcpSet` holds its rows as columns (numpy arrays, the ids and photo names as indices into the
distinct ones; the distinct ids in a :class:`NameTable`, their UTF-8 bytes in one buffer rather than a Python
string each), so that a list of millions of rows costs a few tens of bytes a row whether its ids repeat from
photo to photo or not; the :class:`GroundControlPoint` records and the id strings are made only when asked
for (``points``, iteration, ``ids``), which callers do on one photo's subset (``for_image``), not on the
whole list.
"""

import itertools
import operator
import os
import re
from array import array
from dataclasses import dataclass
from typing import Optional

import numpy as np

from .errors import InputError, TooFewPointsError

# A quoted name in a message: 'IMG_1.JPG' or "it's.jpg" (as repr writes them).
_QUOTED = re.compile(r"'(?:[^'\\]|\\.)*'|\"(?:[^\"\\]|\\.)*\"")
_NAN = float("nan")


# While a reader adds rows, the distinct ids are counted in a dict up to this many; beyond, each row's id is
# kept as its UTF-8 bytes and the distinct ones are found at the end by sorting (a dict entry and a string
# cost an id about 150 bytes, its bytes about its length).
ID_DICT_LIMIT = 1 << 16
# Names padded or gathered at once: the scratch arrays stay a few MB.
_BLOCK = 1 << 16
_UTF8 = ("utf-8", "surrogatepass")  # any str round-trips, even a lone surrogate


def index_dtype(count):
    """The smallest signed integer dtype whose values index ``count`` items."""
    for limit, dtype in _INDEX_DTYPES:
        if count <= limit:
            return dtype
    return np.dtype(np.int64)


_INDEX_DTYPES = tuple((int(np.iinfo(t).max) + 1, np.dtype(t)) for t in (np.int8, np.int16, np.int32))


class NameTable:
    """A sequence of strings (the GCP ids) held as their UTF-8 bytes: one buffer with offsets, or a numpy
    fixed-width array when that is smaller (only when no name holds a NUL, which the fixed width would drop).
    Items are decoded when asked for; ``take`` picks entries without decoding them. Equal to a list or tuple
    of the same strings."""

    __slots__ = ("_fixed", "_data", "_offsets")

    def __init__(self, names=()):
        encoded = [name.encode(*_UTF8) for name in names]
        self._set(b"".join(encoded), np.fromiter(map(len, encoded), dtype=np.int64, count=len(encoded)))

    @classmethod
    def _made(cls, data=None, lengths=None, fixed=None):
        table = cls.__new__(cls)
        if fixed is not None:
            table._set_fixed(fixed)
        else:
            table._set(data, lengths)
        return table

    def _set(self, data, lengths):
        """Hold the names whose UTF-8 bytes are ``data`` (concatenated) of ``lengths``, the smaller way."""
        data, lengths = bytes(data), np.asarray(lengths, dtype=np.int64)
        count, width = len(lengths), int(lengths.max()) if len(lengths) else 0
        offset_dtype = np.int32 if len(data) < 2 ** 31 else np.int64
        if width and count * width <= len(data) + (count + 1) * np.dtype(offset_dtype).itemsize and b"\0" not in data:
            self._fixed, self._data, self._offsets = _padded(data, lengths, width), None, None
        else:
            offsets = np.zeros(count + 1, dtype=offset_dtype)
            np.cumsum(lengths, out=offsets[1:])
            self._fixed, self._data, self._offsets = None, data, offsets

    def _set_fixed(self, fixed):
        """Hold the names of ``fixed`` (a numpy 'S' array of names without NUL), the smaller way (a few names
        as they are: a photo's subset)."""
        if len(fixed) <= 256 or len(fixed) * fixed.dtype.itemsize <= _unpadded_size(fixed) + (len(fixed) + 1) * 4:
            self._fixed, self._data, self._offsets = fixed, None, None
        else:
            self._set(*_unpadded(fixed))

    def _bytes(self):
        """(the names' UTF-8 bytes concatenated, their lengths)."""
        if self._fixed is not None:
            return _unpadded(self._fixed)
        return self._data, np.diff(self._offsets)

    def __getstate__(self):
        return self._fixed, self._data, self._offsets

    def __setstate__(self, state):
        self._fixed, self._data, self._offsets = state

    def __len__(self):
        return len(self._fixed) if self._fixed is not None else len(self._offsets) - 1

    def __getitem__(self, index):
        index = operator.index(index)
        count = len(self)
        if index < 0:
            index += count
        if not 0 <= index < count:
            raise IndexError(f"name {index} of {count}")
        if self._fixed is not None:
            return self._fixed[index].decode(*_UTF8)
        return self._data[int(self._offsets[index]):int(self._offsets[index + 1])].decode(*_UTF8)

    def __iter__(self):
        for first in range(0, len(self), _BLOCK):  # a block's bytes objects at a time, not the whole table's
            if self._fixed is not None:
                yield from (name.decode(*_UTF8) for name in self._fixed[first:first + _BLOCK].tolist())
            else:
                bounds = self._offsets[first:first + _BLOCK + 1].tolist()
                data = self._data
                yield from (data[a:b].decode(*_UTF8) for a, b in zip(bounds[:-1], bounds[1:]))

    def tolist(self):
        return list(self)

    def decoded(self, codes):
        """The names of entries ``codes`` (a few: a photo's), as a list of strings."""
        if self._fixed is not None:
            return [name.decode(*_UTF8) for name in self._fixed[codes].tolist()]
        return [self[code] for code in codes.tolist()]

    def joined(self, separator=b"\0"):
        """The names' UTF-8 bytes joined by ``separator`` (``separator.join(name.encode() ...)``), made a block
        at a time rather than from a string per name."""
        if self._fixed is not None:
            return separator.join(separator.join(self._fixed[first:first + _BLOCK].tolist())
                                  for first in range(0, len(self), _BLOCK))
        data, parts = self._data, []
        for first in range(0, len(self), _BLOCK):
            bounds = self._offsets[first:first + _BLOCK + 1].tolist()
            parts.append(separator.join([data[a:b] for a, b in zip(bounds[:-1], bounds[1:])]))
        return separator.join(parts)

    def __contains__(self, name):
        if not isinstance(name, str):
            return False
        encoded = name.encode(*_UTF8)
        if self._fixed is not None:
            return len(encoded) <= self._fixed.dtype.itemsize and b"\0" not in encoded and bool(
                np.any(self._fixed == encoded))
        size = len(encoded)
        candidates = np.flatnonzero(np.diff(self._offsets) == size)
        wanted = np.frombuffer(encoded, dtype=np.uint8)
        for first in range(0, len(candidates), _BLOCK):
            starts = self._offsets[candidates[first:first + _BLOCK]]
            if size == 0:
                return True
            block = _gathered(self._data, starts, np.full(len(starts), size))
            if np.any(np.all(np.frombuffer(block, dtype=np.uint8).reshape(-1, size) == wanted, axis=1)):
                return True
        return False

    def missing(self, names):
        """The set of ``names`` not in the table, in one pass over it (``in`` would make one per name)."""
        wanted = {name.encode(*_UTF8): name for name in names if isinstance(name, str)}
        missing = {name for name in names if not isinstance(name, str)}
        if not wanted:
            return missing
        sizes = np.array(sorted({len(encoded) for encoded in wanted}))
        found = set()
        for first in range(0, len(self), _BLOCK):  # a block's bytes objects at a time, as __iter__
            if self._fixed is not None:
                found.update(self._fixed[first:first + _BLOCK].tolist())
            else:
                bounds = self._offsets[first:first + _BLOCK + 1]
                keep = np.flatnonzero(np.isin(np.diff(bounds), sizes))
                starts, ends = bounds[keep].tolist(), bounds[keep + 1].tolist()
                found.update(self._data[a:b] for a, b in zip(starts, ends))
        return missing | {name for encoded, name in wanted.items() if encoded not in found}

    def take(self, codes):
        """The table of entries ``codes`` (indices, in that order)."""
        codes = np.asarray(codes, dtype=np.intp).reshape(-1)
        if self._fixed is not None:
            return NameTable._made(fixed=self._fixed[codes])
        starts = self._offsets[codes]
        lengths = self._offsets[codes + 1] - starts
        return NameTable._made(_gathered(self._data, starts, lengths), lengths)

    def __eq__(self, other):
        if isinstance(other, (NameTable, list, tuple)):
            return len(self) == len(other) and list(self) == list(other)
        return NotImplemented

    __hash__ = None

    def __repr__(self):
        shown = ", ".join(repr(name) for name in itertools.islice(self, 5))
        return f"NameTable([{shown}{', ...' if len(self) > 5 else ''}], {len(self)} names)"


def _padded(data, lengths, width):
    """The names of ``data`` (concatenated UTF-8) of ``lengths`` as a numpy 'S{width}' array."""
    count = len(lengths)
    fixed = np.zeros(count, dtype=f"S{max(width, 1)}")
    matrix = fixed.view(np.uint8).reshape(count, -1)
    source = np.frombuffer(data, dtype=np.uint8) if len(data) else np.zeros(0, np.uint8)
    columns = np.arange(matrix.shape[1])
    start = 0
    for first in range(0, count, _BLOCK):
        part = lengths[first:first + _BLOCK]
        end = start + int(part.sum())
        # A boolean mask fills row by row, left to right: the bytes in their order.
        matrix[first:first + len(part)][columns < part[:, None]] = source[start:end]
        start = end
    return fixed


def _unpadded_size(fixed):
    matrix = fixed.view(np.uint8).reshape(len(fixed), -1)
    return int(sum(np.count_nonzero(matrix[first:first + _BLOCK]) for first in range(0, len(fixed), _BLOCK)))


def _unpadded(fixed):
    """(the UTF-8 bytes concatenated, the lengths) of a numpy 'S' array of names without NUL."""
    matrix = fixed.view(np.uint8).reshape(len(fixed), -1)
    lengths = np.count_nonzero(matrix, axis=1)
    parts = [matrix[first:first + _BLOCK][matrix[first:first + _BLOCK] != 0].tobytes()
             for first in range(0, len(fixed), _BLOCK)]
    return b"".join(parts), lengths


def _gathered(data, starts, lengths):
    """The slices ``data[start:start + length]`` concatenated."""
    if len(starts) <= 256:
        return b"".join([data[a:a + n] for a, n in zip(starts.tolist(), lengths.tolist())])
    source = np.frombuffer(data, dtype=np.uint8)
    parts = []
    for first in range(0, len(starts), _BLOCK):
        start, length = starts[first:first + _BLOCK].astype(np.int64), lengths[first:first + _BLOCK].astype(np.int64)
        ends = np.cumsum(length)
        index = np.repeat(start - (ends - length), length) + np.arange(int(ends[-1]) if len(ends) else 0)
        parts.append(source[index].tobytes())
    return b"".join(parts)


def distinct_names(data, lengths):
    """(a :class:`NameTable` of the distinct names in order of first appearance, each name's index into it as
    the smallest integer dtype) of names given as their UTF-8 bytes ``data`` (concatenated) and ``lengths``:
    told apart by sorting them padded to one width, or, when a name holds a NUL or the lengths are so uneven
    that the padding would cost more than four times the bytes, in a dict."""
    fixed = padded_names(data, lengths)
    return _distinct_in_dict(bytes(data), lengths) if fixed is None else distinct_padded(fixed)


def padded_names(data, lengths):
    """The names (UTF-8 ``data`` of ``lengths``) as a numpy 'S' array of their greatest length, or None when a
    name holds a NUL or the padding would cost more than four times the bytes (and 16 MB)."""
    count = len(lengths)
    width = max(1, int(lengths.max())) if count else 1
    if b"\0" in data or count * width > 4 * len(data) + (1 << 24):
        return None
    return _padded(data, lengths, width)


def distinct_padded(fixed):
    """:func:`distinct_names` of names padded to one width (``padded_names``)."""
    count = len(fixed)
    order = np.argsort(fixed, kind="stable")
    starts = np.ones(count, dtype=bool)
    for first in range(1, count, _BLOCK):  # neighbours compared a block at a time: no sorted copy of them all
        rows = order[first - 1:first + _BLOCK]
        ordered = fixed[rows]
        starts[first:first + len(rows) - 1] = ordered[1:] != ordered[:-1]
    group = np.cumsum(starts, dtype=index_dtype(count))
    group -= 1
    first = order[starts]  # each name's first row (the sort is stable)
    del starts
    appearance = np.argsort(first, kind="stable")
    dtype = index_dtype(len(first))
    rank = np.empty(len(first), dtype=dtype)
    rank[appearance] = np.arange(len(first))
    codes = np.empty(count, dtype=dtype)
    codes[order] = rank[group]
    return NameTable._made(fixed=fixed[first[appearance]]), codes


def _distinct_in_dict(data, lengths):
    bounds = np.concatenate([[0], np.cumsum(lengths)]).tolist()
    found = {}
    codes = [found.setdefault(data[a:b], len(found)) for a, b in zip(bounds[:-1], bounds[1:])]
    names = list(found)
    return (NameTable._made(b"".join(names), np.fromiter(map(len, names), dtype=np.int64, count=len(names))),
            np.array(codes, dtype=index_dtype(len(names))))


def _numbers(typed, dtype):
    """A typed ``array`` as a numpy array (not copied)."""
    return np.frombuffer(typed, dtype=dtype) if len(typed) else np.zeros(0, dtype=dtype)


@dataclass(frozen=True, eq=False)
class GroundControlPoint:
    """One observation of a control point in one photo. Two records are equal when every field is, a missing
    height or sigma (NaN) equal to a missing one (Python 3.13's dataclasses compare field by field, where
    NaN != NaN)."""

    id: str
    x: float
    y: float
    z: float
    col: float
    row: float
    image: str = ""
    line: Optional[int] = None  # line number in the source file, for messages
    # The GCP's own a-priori precision (NaN: the defaults orient is given) and whether it is a check point
    # (left out of the fit and reported as an independent check).
    sigma_xy: float = float("nan")  # horizontal ground sigma, metres on the ground
    sigma_z: float = float("nan")  # vertical ground sigma, metres (the height unit)
    sigma_px: float = float("nan")  # pixel sigma per axis, pixels
    check: bool = False

    def _key(self):
        return tuple(None if value != value else value for value in (  # NaN is the only value unequal to itself
            self.id, self.x, self.y, self.z, self.col, self.row, self.image, self.line, self.sigma_xy, self.sigma_z,
            self.sigma_px, self.check))

    def __eq__(self, other):
        return self._key() == other._key() if other.__class__ is self.__class__ else NotImplemented

    def __hash__(self):
        return hash(self._key())

    @property
    def where(self):
        """How a message names this GCP: its id, photo and source line."""
        parts = [f"GCP {self.id!r}"]
        if self.image:
            parts.append(f"in photo {self.image!r}")
        if self.line is not None:
            parts.append(f"(line {self.line})")
        return " ".join(parts)


class GcpRows:
    """GCP rows gathered as a reader parses them, without an object per row: the numbers in typed arrays, the
    photo names as indices into the distinct ones, the ids so too while they are few (up to
    ``ID_DICT_LIMIT`` distinct), else each row's id as its UTF-8 bytes, told apart at the end.
    :meth:`to_set` makes the :class:`GcpSet`."""

    def __init__(self):
        self._numbers = array("d")  # x, y, z, col, row per row
        self._lines = array("i")  # -1: no line; widened to 64 bits by a line beyond 2**31
        self._photos = array("i")
        self._photo_codes = {}
        self._id_codes, self._ids = {}, array("i")  # while the distinct ids are few
        self._id_bytes, self._id_lengths = None, None  # then: each row's id, as UTF-8
        self._sigmas = None  # sigma_xy, sigma_z, sigma_px per row, once a row gives one
        self._checks = None  # 0/1 per row, once a row is a check point

    def __len__(self):
        return len(self._numbers) // 5

    def add(self, gcp_id, x, y, z, col, row, image="", line=None, sigma_xy=_NAN, sigma_z=_NAN, sigma_px=_NAN,
            check=False):
        """One row (the values as :class:`GroundControlPoint` takes them; an id that is not text, a number say,
        is held as its text)."""
        if not isinstance(gcp_id, str):
            gcp_id = str(gcp_id)
        n = len(self._lines)
        self._numbers.extend((x, y, z, col, row))
        try:
            self._lines.append(-1 if line is None else line)
        except OverflowError:
            self._lines = array("q", self._lines)
            self._lines.append(line)
        code = self._photo_codes.get(image)
        if code is None:
            code = self._photo_codes[image] = len(self._photo_codes)
        self._photos.append(code)
        codes = self._id_codes
        if codes is not None:
            code = codes.get(gcp_id)
            if code is None and len(codes) < ID_DICT_LIMIT:
                code = codes[gcp_id] = len(codes)
            if code is not None:
                self._ids.append(code)
            else:
                self._keep_id_bytes()
        if self._id_codes is None:
            encoded = gcp_id.encode(*_UTF8)
            self._id_bytes += encoded
            self._id_lengths.append(len(encoded))
        if self._sigmas is None and not (sigma_xy != sigma_xy and sigma_z != sigma_z and sigma_px != sigma_px):
            self._sigmas = array("d", (_NAN,)) * (3 * n)
        if self._sigmas is not None:
            self._sigmas.extend((sigma_xy, sigma_z, sigma_px))
        if self._checks is None and check:
            self._checks = array("b", (0,)) * n
        if self._checks is not None:
            self._checks.append(bool(check))

    def _keep_id_bytes(self):
        """From now on each row's id as its bytes (the rows so far too): the distinct ids are many."""
        data, lengths = NameTable(self._id_codes).take(_numbers(self._ids, np.int32))._bytes()
        self._id_bytes, self._id_lengths = bytearray(data), array("i", lengths.astype(np.int32).tobytes())
        self._id_codes = self._ids = None

    def to_set(self, crs=None, source="", format="", warnings=None):
        """The :class:`GcpSet` of these rows, once: the numbers are taken over, not copied, the indices put in the
        smallest integer type that holds them, and the rows let go of the rest (a reader's caller may hold
        them while the set is checked)."""
        if self._id_codes is not None:
            id_names = NameTable(self._id_codes)
            id_codes = _numbers(self._ids, np.int32).astype(index_dtype(len(id_names)))
        else:
            lengths = _numbers(self._id_lengths, np.int32)
            fixed = padded_names(self._id_bytes, lengths)
            if fixed is None:
                id_names, id_codes = _distinct_in_dict(bytes(self._id_bytes), lengths)
            else:  # the bytes let go of before the sorting's scratch is made
                self._id_bytes = self._id_lengths = lengths = None
                id_names, id_codes = distinct_padded(fixed)
                del fixed
        lines = _numbers(self._lines, np.int32 if self._lines.typecode == "i" else np.int64)
        if len(lines) > 1 and lines[0] >= 0 and lines[-1] - lines[0] == len(lines) - 1 and np.all(np.diff(lines) == 1):
            lines, self._lines = int(lines[0]), None  # a row a line: the first line says them all
        columns = {
            "map_xyz": _numbers(self._numbers, float).reshape(-1, 5)[:, :3],
            "pixel_xy": _numbers(self._numbers, float).reshape(-1, 5)[:, 3:], "line": lines,
            "photo": _numbers(self._photos, np.int32).astype(index_dtype(len(self._photo_codes))), "id": id_codes,
            "sigma": None if self._sigmas is None else _numbers(self._sigmas, float).reshape(-1, 3),
            "check": None if self._checks is None else _numbers(self._checks, np.int8).astype(bool),
        }
        photo_names = list(self._photo_codes)
        self._photos = self._photo_codes = self._ids = self._id_codes = self._id_lengths = None
        return GcpSet.from_columns(columns, photo_names, id_names, crs=crs, source=source, format=format,
                                   warnings=warnings)


class GcpSet:
    """GCPs read from one source, with their CRS (a ``pyproj.CRS`` or None) and the reader's warnings.

    ``GcpSet(points, crs, source, format, warnings)`` takes a list of :class:`GroundControlPoint`; the readers
    build one from columns (:class:`GcpRows`). The rows are held as columns; ``points`` (and iteration) makes
    the records on first ask and keeps them, so ask it of one photo's subset (``for_image``), not of a list of
    millions. The photos are grouped once (on first use): ``images`` and ``for_image`` then cost the photo's
    GCPs, not a pass over the whole list. Replace ``points`` (assign a new list) rather than change its items.
    """

    def __init__(self, points=(), crs=None, source="", format="", warnings=None):
        self.crs = crs
        self.source = source
        self.format = format
        self.warnings = [] if warnings is None else warnings
        self._set_points(points)

    @classmethod
    def from_columns(cls, columns, photo_names, id_names, crs=None, source="", format="", warnings=None):
        """A set from its columns: ``map_xyz`` (n, 3), ``pixel_xy`` (n, 2), ``line`` (n,) (-1: none) or an int
        (the first row's line, each further row on the next line), ``photo`` and
        ``id`` (n,) indices into ``photo_names`` (a list) and ``id_names`` (a :class:`NameTable` or a list of
        strings), ``sigma`` (n, 3) or None (all NaN), ``check`` (n,) or None (none is a check point)."""
        gcps = cls.__new__(cls)
        gcps.crs, gcps.source, gcps.format = crs, source, format
        gcps.warnings = [] if warnings is None else warnings
        gcps._columns, gcps._photo_names = columns, photo_names
        gcps._id_names = id_names if isinstance(id_names, NameTable) else NameTable(id_names)
        gcps._clear()
        return gcps

    def _set_points(self, points):
        rows = GcpRows()
        for p in points:
            rows.add(p.id, p.x, p.y, p.z, p.col, p.row, p.image, p.line, p.sigma_xy, p.sigma_z, p.sigma_px, p.check)
        made = rows.to_set()
        self._columns, self._photo_names, self._id_names = made._columns, made._photo_names, made._id_names
        self._clear()

    def _clear(self):
        self._points = None
        self._groups = None
        self._warning_cache = None

    def __getstate__(self):  # what a worker is sent: the columns, not the records or the index made from them
        state = dict(self.__dict__)
        state.update(_points=None, _groups=None, _warning_cache=None)
        return state

    def __len__(self):
        return len(self._columns["map_xyz"])

    def __iter__(self):
        return iter(self.points)

    def __eq__(self, other):
        if not isinstance(other, GcpSet):
            return NotImplemented
        return ((self.crs, self.source, self.format, self.warnings) == (other.crs, other.source, other.format, other.warnings)
                and self.points == other.points)

    def __repr__(self):
        return (f"GcpSet({len(self)} GCPs in {len(self.images)} photo(s), crs={self.crs!r}, source={self.source!r}, "
                f"format={self.format!r}, {len(self.warnings)} warning(s))")

    @property
    def points(self):
        """The rows as :class:`GroundControlPoint` records (made on first ask, then kept), as a tuple: the set
        is its columns, so a change is made by setting ``points`` whole (or a new set), never in place."""
        if self._points is None:
            self._points = tuple(self.point(row) for row in range(len(self)))
        return self._points

    @points.setter
    def points(self, points):
        self._set_points(points)

    def point(self, row):
        """Row ``row`` as a :class:`GroundControlPoint`."""
        c = self._columns
        (x, y, z), (col, pixel_row) = c["map_xyz"][row].tolist(), c["pixel_xy"][row].tolist()
        line = self.line(row)
        sigma = (_NAN, _NAN, _NAN) if c["sigma"] is None else c["sigma"][row].tolist()
        return GroundControlPoint(self._id_names[c["id"][row]], x, y, z, col, pixel_row,
                                  self._photo_names[c["photo"][row]], line, *sigma,
                                  check=bool(c["check"] is not None and c["check"][row]))

    def line(self, row):
        """The source line of row ``row`` (None when the source has no lines)."""
        line = self._columns["line"]
        if isinstance(line, np.ndarray):
            line = int(line[row])
            return None if line < 0 else line
        row = operator.index(row)
        if not -len(self) <= row < len(self):
            raise IndexError(f"row {row} of {len(self)}")
        return line + row % len(self)

    def _line_column(self, rows):
        """The line column of ``rows`` (an index array): an array (-1: none), or an int when the rows are
        consecutive lines."""
        line = self._columns["line"]
        if isinstance(line, np.ndarray):
            return line[rows]
        rows = np.asarray(rows, dtype=np.int64) % max(len(self), 1)
        if len(rows) > 1 and rows[-1] - rows[0] == len(rows) - 1 and np.all(np.diff(rows) == 1):
            return line + int(rows[0])  # still a row a line
        return (rows + line).astype(np.int32 if line + len(self) < 2 ** 31 else np.int64)

    @property
    def photo_codes(self):
        """(n,) index of each row's photo into :attr:`photo_names`."""
        return self._columns["photo"]

    @property
    def photo_names(self):
        """The distinct photo names that :attr:`photo_codes` index."""
        return self._photo_names

    @property
    def id_codes(self):
        """(n,) index of each row's GCP id into :attr:`id_names`."""
        return self._columns["id"]

    @property
    def id_names(self):
        """The distinct GCP ids that :attr:`id_codes` index (a :class:`NameTable`: strings made as read)."""
        return self._id_names

    def take(self, rows):
        """The set of rows ``rows`` (indices, in that order), with the same CRS, source, format and warnings
        (a copy of the list); its names are only those its rows use."""
        rows = np.asarray(rows, dtype=np.intp)
        c = self._columns
        photo_used, photo_codes = _used(c["photo"][rows])
        id_used, id_codes = _used(c["id"][rows])
        columns = {"map_xyz": c["map_xyz"][rows], "pixel_xy": c["pixel_xy"][rows], "line": self._line_column(rows),
                   "photo": photo_codes, "id": id_codes,
                   "sigma": None if c["sigma"] is None else c["sigma"][rows],
                   "check": None if c["check"] is None else c["check"][rows]}
        return GcpSet.from_columns(columns, [self._photo_names[k] for k in photo_used.tolist()],
                                   self._id_names.take(id_used), self.crs, self.source, self.format,
                                   list(self.warnings))

    def _photo_groups(self):
        """The rows of each photo (by :func:`image_key`), made once: (the keys, sorted, as UTF-8 bytes ending in
        0xFF (which UTF-8 never holds, so that no trailing NUL is lost), each key's first and end position in
        ``order``, ``order`` (rows grouped by key, each key's in file order; None when the file lists each
        photo's rows together: the positions are then rows), the photo names in order of first appearance)."""
        if self._groups is None:
            photo = self._columns["photo"]
            present, first = np.unique(photo, return_index=True)
            names = [self._photo_names[k] for k in present[np.argsort(first, kind="stable")].tolist()]
            keys, key_of_code = np.unique(np.array([image_key(name).encode(*_UTF8) + b"\xff"
                                                    for name in self._photo_names], dtype=bytes), return_inverse=True)
            row_keys = key_of_code.reshape(-1)[photo]
            changes = np.flatnonzero(row_keys[1:] != row_keys[:-1]) + 1
            runs = np.concatenate([[0], changes]) if len(photo) else changes
            position = np.int32 if len(photo) < 2 ** 31 else np.int64
            starts, ends = np.zeros(len(keys), dtype=position), np.zeros(len(keys), dtype=position)
            if len(runs) == len(np.unique(row_keys)):  # each key's rows together
                order = None
                starts[row_keys[runs]] = runs
                ends[row_keys[runs]] = np.append(runs[1:], len(photo))
            else:
                order = np.argsort(row_keys, kind="stable").astype(position)  # rows of a key stay in file order
                bounds = np.searchsorted(row_keys[order], np.arange(len(keys) + 1))
                starts[:], ends[:] = bounds[:-1], bounds[1:]
            self._groups = (keys, starts, ends, order, names)
        return self._groups

    def _rows_of_key(self, key):
        """The rows (ascending) whose photo has :func:`image_key` ``key``: empty when none has."""
        keys, starts, ends, order, _ = self._photo_groups()
        wanted = key.encode(*_UTF8) + b"\xff"
        at = int(np.searchsorted(keys, wanted)) if len(wanted) <= keys.dtype.itemsize else len(keys)
        if at == len(keys) or keys[at] != wanted:
            return np.zeros(0, dtype=np.intp)
        start, end = int(starts[at]), int(ends[at])
        return np.arange(start, end) if order is None else order[start:end]

    def row_blocks(self, max_rows):
        """Row indices (ascending arrays) in blocks of whole photos (by :func:`image_key`), about ``max_rows``
        rows each (a photo of more rows is a block of its own): all the rows in one block when they are no
        more, so that checks within photos run over a huge list with bounded scratch memory."""
        if len(self) <= max_rows:
            yield np.arange(len(self))
            return
        _, starts, ends, order, _ = self._photo_groups()
        held = np.flatnonzero(ends > starts)  # a photo name without rows (a set made from columns) has no block
        by_start = held[np.argsort(starts[held], kind="stable")]
        bounds = list(zip(starts[by_start].tolist(), ends[by_start].tolist()))
        start = 0
        while start < len(bounds):
            end = start
            while end < len(bounds) and (end == start or bounds[end][1] - bounds[start][0] <= max_rows):
                end += 1
            first, last = bounds[start][0], bounds[end - 1][1]
            yield np.arange(first, last) if order is None else np.sort(order[first:last])
            start = end

    def _warning_photos(self):
        """For each warning, the photos it names (by their repr, as the readers write them)."""
        stamp = (self.warnings, len(self.warnings))
        if self._warning_cache is None or self._warning_cache[0] is not stamp[0] or self._warning_cache[1] != stamp[1]:
            by_repr = {repr(name): name for name in self.images}
            found = [{by_repr[q] for q in _QUOTED.findall(w) if q in by_repr} for w in self.warnings]
            self._warning_cache = (stamp[0], stamp[1], found)
        return self._warning_cache[2]

    @property
    def images(self):
        """Photo ids in order of first appearance."""
        return list(self._photo_groups()[4])

    def for_image(self, image):
        """The GCPs of one photo; the photo may be named with or without its folder or extension."""
        if image is None:
            if len(self.images) > 1:
                raise InputError(
                    f"{self.source or 'The GCP list'} holds several photos ({', '.join(self.images)}): "
                    "say which one to orient."
                )
            return self
        wanted = image_key(image)
        rows = self._rows_of_key(wanted)
        if not len(rows):
            raise InputError(
                f"Photo {image!r} is not in {self.source or 'the GCP list'}; it holds "
                f"{', '.join(repr(i) for i in self.images) or 'no photos'}."
            )
        chosen = self.take(rows)
        # Keep the file's warnings that concern this photo, or no photo in particular.
        chosen.warnings = [w for w, named in zip(self.warnings, self._warning_photos())
                           if all(image_key(name) == wanted for name in named)]
        return chosen

    @property
    def ids(self):
        """The GCP id of each row."""
        return self._id_names.decoded(self._columns["id"])

    @property
    def map_xyz(self):
        """(n, 3) map coordinates in ``crs``; missing heights are NaN."""
        return np.array(self._columns["map_xyz"], dtype=float)

    @property
    def pixel_xy(self):
        """(n, 2) pixel column, row (GDAL convention)."""
        return np.array(self._columns["pixel_xy"], dtype=float)

    def map_xyz_of(self, rows):
        """(len(rows), 3) map coordinates of rows ``rows`` (a copy; not the whole list's)."""
        return self._columns["map_xyz"][rows]

    def pixel_xy_of(self, rows):
        """(len(rows), 2) pixel column, row of rows ``rows`` (a copy)."""
        return self._columns["pixel_xy"][rows]

    def with_crs(self, crs):
        """A copy in ``crs`` (the same rows, read as coordinates of that CRS; the warnings a copy of the list)."""
        return GcpSet.from_columns(self._columns, self._photo_names, self._id_names, crs, self.source, self.format,
                                   list(self.warnings))

    def with_heights(self, z):
        """A copy with the heights replaced by ``z`` (n,)."""
        columns = dict(self._columns)
        columns["map_xyz"] = np.column_stack([self._columns["map_xyz"][:, :2], np.asarray(z, dtype=float)])
        return GcpSet.from_columns(columns, self._photo_names, self._id_names, self.crs, self.source, self.format,
                                   self.warnings)

    def require(self, minimum=3):
        if len(self) < minimum:
            raise TooFewPointsError(
                f"{len(self)} GCP(s) in {self.source or 'the GCP list'}"
                f"{' for photo ' + repr(self.images[0]) if len(self.images) == 1 else ''}; "
                f"at least {minimum} are needed (4 for a unique pose, 5 or more to detect blunders)."
            )
        return self


def _used(codes):
    """(the distinct codes in order of first appearance, ``codes`` renumbered 0, 1, ... in that order, in the
    smallest integer dtype)."""
    present, first, inverse = np.unique(codes, return_index=True, return_inverse=True)
    appearance = np.argsort(first, kind="stable")
    rank = np.empty(len(present), dtype=index_dtype(len(present)))
    rank[appearance] = np.arange(len(present))
    return present[appearance], rank[inverse.reshape(-1)]


def image_key(name):
    """Compare photo names without folder, extension or case: 'IMG_1.JPG' matches 'img_1'."""
    base = os.path.basename(str(name).replace("\\", "/"))
    stem, ext = os.path.splitext(base)
    return (stem if ext.lower() in {".jpg", ".jpeg", ".tif", ".tiff", ".png", ".dng", ".jp2"} else base).lower()
