"""The GCP ids held as UTF-8 bytes (NameTable), distinct ids told apart without a dict, and the columns held in
the smallest types that lose nothing."""

import pickle

import numpy as np
import pytest

from resection.core import gcp
from resection.core.gcp import GcpRows, NameTable, distinct_names, index_dtype
from resection.core.io import read_gcps

# Uniform lengths (held padded to one width) and uneven ones with a NUL, an accent, an empty name and a lone
# surrogate (held as one buffer with offsets).
UNIFORM = ["g01", "g02", "Pé", "g01", "X_9"]
UNEVEN = ["a", "a much longer name than the others", "", "with\0nul", "Pé", "\udcff", "a"]


def _encoded(names):
    return [name.encode("utf-8", "surrogatepass") for name in names]


@pytest.mark.parametrize("names", [UNIFORM, UNEVEN], ids=["uniform", "uneven"])
def test_a_name_table_gives_back_each_name_it_was_given(names):
    table = NameTable(names)
    assert len(table) == len(names) and list(table) == names and table == names and table == tuple(names)
    assert [table[k] for k in range(len(names))] == names and table[-1] == names[-1]
    assert table[np.int16(1)] == names[1]
    with pytest.raises(IndexError):
        table[len(names)]
    picked = table.take(np.array([3, 0, 3], dtype=np.int8))
    assert picked == [names[3], names[0], names[3]]
    assert pickle.loads(pickle.dumps(table)) == names
    assert table.joined(b"\0") == b"\0".join(_encoded(names))
    assert all(name in table for name in names)
    assert "g0" not in table and "a much" not in table and "zz" not in table and 5 not in table
    assert table != names[:-1] and table != names[::-1]


def test_a_name_table_holds_the_bytes_and_little_more():
    """Padded to one width when that is smaller than a buffer with offsets, else a buffer: either way the
    pickled table is about the names' bytes, not a Python string each (about 50 bytes more a name)."""
    uniform = [f"g{k:07d}" for k in range(10000)]
    uneven = [f"g{k}" + "x" * (k % 50) for k in range(10000)]
    for names in (uniform, uneven):
        size = sum(map(len, _encoded(names)))
        held = len(pickle.dumps(NameTable(names)))
        assert held < size + 4 * len(names) + 1000, (held, size)
    assert len(pickle.dumps(NameTable(uniform))) < 8 * 10000 + 1000  # 8 bytes a name, no offsets


def _reference(names):
    first = {}
    codes = [first.setdefault(name, len(first)) for name in names]
    return list(first), codes


@pytest.mark.parametrize("kind", ["short", "with NUL", "one very long"])
def test_distinct_names_are_those_a_dict_finds_in_order_of_first_appearance(kind):
    rng = np.random.default_rng(5)
    names = [f"p{k}" for k in rng.integers(0, 700, 3000)] + ["", "p1", ""]
    if kind == "with NUL":
        names[17] = "p\0"
    if kind == "one very long":  # padding every name to its width would cost more than a dict
        names[100] = "L" * 10000
    encoded = _encoded(names)
    table, codes = distinct_names(b"".join(encoded), np.array([len(e) for e in encoded]))
    expected_names, expected_codes = _reference(names)
    assert table == expected_names and codes.tolist() == expected_codes
    assert codes.dtype == index_dtype(len(expected_names)) == np.int16


def _odm(tmp_path, photos=6, per_photo=5):
    """An ODM list whose ids are distinct across photos ('g<photo>_<k>'), with in photo 'p2' an id used twice
    elsewhere (lines 15 and 33), and an exact repeat of a row."""
    lines = ["EPSG:32633"]
    for k in range(photos):
        for i in range(per_photo):
            lines.append(f"{500000 + 100 * k + 7 * i} {4100000 + 11 * i} {10 + i} {300 + 500 * i} {200 + 400 * i} "
                         f"p{k}.jpg g{k}_{i}")
    lines.append("500250 4100050 12 800 600 p2.jpg g2_3")  # id g2_3 again, elsewhere
    lines.append("500000 4100000 10 300 200 p0.jpg g0_0")  # the same row as line 2
    path = tmp_path / "gcp_list.txt"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_a_list_of_many_distinct_ids_reads_as_one_of_few(tmp_path, monkeypatch):
    """Beyond ID_DICT_LIMIT distinct ids the rows' ids are kept as bytes and told apart at the end: the same
    GCPs, ids, warnings (the duplicate id named with its lines) and photo subsets as through the dict."""
    path = _odm(tmp_path)
    few = read_gcps(path)
    monkeypatch.setattr(gcp, "ID_DICT_LIMIT", 4)
    many = read_gcps(path)
    assert many.points == few.points and many.ids == few.ids and many.id_names == few.id_names
    assert many.warnings == few.warnings
    assert any("GCP id 'g2_3' appears 2 times in photo 'p2.jpg' (lines 15, 32)" in w for w in many.warnings)
    assert any("line 33: the same point twice: GCP 'g0_0' in photo 'p0.jpg' (line 33) repeats line 2" in w
               for w in many.warnings)
    for photo in ("p0", "p2", "p5.jpg"):
        assert many.for_image(photo).points == few.for_image(photo).points
        assert many.for_image(photo).warnings == few.for_image(photo).warnings
    assert many.for_image("p2").id_names == ["g2_0", "g2_1", "g2_2", "g2_3", "g2_4"]
    back = pickle.loads(pickle.dumps(many))  # what a worker is sent
    assert back.points == many.points and back.id_names == many.id_names


def test_the_columns_are_held_in_the_smallest_types_that_lose_nothing(tmp_path):
    gcps = read_gcps(_odm(tmp_path))
    columns = gcps._columns
    assert columns["photo"].dtype == np.int8 and columns["id"].dtype == np.int8
    assert columns["sigma"] is None and columns["check"] is None
    assert columns["line"] == 2 and [p.line for p in gcps.for_image("p5").points] == [27, 28, 29, 30, 31]  # a row a line
    assert gcps.line(-1) == 32 and gcps.point(30).line == 32
    commented = tmp_path / "commented.txt"
    text = _odm(tmp_path).read_text(encoding="utf-8").splitlines()
    commented.write_text("\n".join(text[:5] + ["# a comment"] + text[5:]) + "\n", encoding="utf-8")
    lines = read_gcps(commented)
    assert lines._columns["line"].dtype == np.int32
    assert [p.line for p in lines.for_image("p0").points] == [2, 3, 4, 5, 7]
    assert columns["map_xyz"].dtype == columns["pixel_xy"].dtype == np.float64
    csv = tmp_path / "gcps.csv"
    csv.write_text("id,x,y,z,col,row,sigma_xy,check\n" + "".join(
        f"c{k},{500000 + k},{4100000 + 3 * k},{k},{10 + 5 * k},{20 + 7 * k},{'' if k % 2 else 0.05},"
        f"{'check' if k == 3 else ''}\n" for k in range(300)), encoding="utf-8")
    with_sigma = read_gcps(csv, crs="EPSG:32633")
    assert with_sigma._columns["id"].dtype == np.int16 and with_sigma._columns["sigma"].shape == (300, 3)
    assert with_sigma.point(0).sigma_xy == 0.05 and np.isnan(with_sigma.point(1).sigma_xy)
    assert [p.check for p in with_sigma.points[:5]] == [False, False, False, True, False]


def test_a_line_beyond_32_bits_widens_the_line_column():
    rows = GcpRows()
    rows.add("a", 1.0, 2.0, 3.0, 4.0, 5.0, "p.jpg", line=7)
    rows.add("b", 1.0, 2.0, 3.0, 4.0, 5.0, "p.jpg", line=2 ** 33)
    rows.add("c", 1.0, 2.0, 3.0, 4.0, 5.0, "p.jpg")
    gcps = rows.to_set()
    assert [gcps.line(k) for k in range(3)] == [7, 2 ** 33, None]


def test_index_dtype_is_the_smallest_that_indexes_every_item():
    assert [index_dtype(n) for n in (0, 128, 129, 32768, 32769, 2 ** 31, 2 ** 31 + 1)] == [
        np.int8, np.int8, np.int16, np.int16, np.int32, np.int32, np.int64]


@pytest.mark.parametrize("names", [UNIFORM, UNEVEN], ids=["uniform", "uneven"])
def test_the_names_missing_from_a_table_are_found_in_one_pass(names):
    table = NameTable(names)
    asked = set(names) | {"g0", "a much", "zz", "Pé ", 5}
    assert table.missing(asked) == {name for name in asked if name not in table} == {"g0", "a much", "zz", "Pé ", 5}
    assert table.missing(set(names)) == set() and table.missing(set()) == set()
    many = NameTable([f"id{k:07d}" for k in range(200_000)])
    assert many.missing({"id0000000", "id0199999", "id0200000", "id"}) == {"id0200000", "id"}


def test_an_id_that_is_not_text_is_held_as_its_text():
    from resection.core import GcpSet, GroundControlPoint

    points = [GroundControlPoint(5, 1.0, 2.0, 3.0, 10.0, 20.0, "a.jpg"),
              GroundControlPoint(np.int64(7), 4.0, 5.0, 6.0, 30.0, 40.0, "a.jpg"),
              GroundControlPoint("b", 7.0, 8.0, 9.0, 50.0, 60.0, "a.jpg")]
    gcps = GcpSet(points)
    assert gcps.ids == ["5", "7", "b"] and [p.id for p in gcps.for_image("a.jpg")] == ["5", "7", "b"]


@pytest.mark.parametrize("photo", [[0, 0, 2, 2], [2, 2, 0, 0], [0, 2, 0, 2]], ids=["together", "reversed", "mixed"])
def test_the_row_blocks_of_a_set_with_a_photo_name_without_rows_cover_every_row(photo):
    from resection.core import GcpSet

    columns = {"map_xyz": np.zeros((4, 3)), "pixel_xy": np.zeros((4, 2)), "line": np.arange(4),
               "photo": np.array(photo), "id": np.array([0, 1, 0, 1]), "sigma": None, "check": None}
    gcps = GcpSet.from_columns(columns, ["a.jpg", "unused.jpg", "b.jpg"], ["g1", "g2"])
    blocks = [block.tolist() for block in gcps.row_blocks(2)]
    assert sorted(row for block in blocks for row in block) == [0, 1, 2, 3]
    assert sorted(sorted(np.array(photo)[block].tolist()) for block in blocks) == [[0, 0], [2, 2]]
