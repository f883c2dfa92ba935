"""read_gcps on real GCP files and on constructed ones with known answers, and every refusal it makes."""

import json
import math
import re
import shutil
from dataclasses import replace
import numpy as np
import pyproj
import pytest

from resection.core import Camera, orient
from resection.core.errors import InputError
from resection.core.gcp import GroundControlPoint
from resection.core.io import read_gcps
from resection.core.io.gcps.read import detect_format

from data_paths import SAMPLE_GCPS, TEST_DATA, copy_into

ODM_BR = TEST_DATA / "odm_br_curitiba"  # its gcp_list_floatxy_raw.txt is the bundled sample, SAMPLE_GCPS
BERLIN = TEST_DATA / "opensfm_berlin"
COPR = TEST_DATA / "odm_data_copr"


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def data_rows(path):
    """The GCP rows of an ODM file, counted independently of the reader: non-blank lines after the first."""
    lines = [line for line in path.read_text().splitlines() if line.strip()]
    return [line.split() for line in lines[1:]]


# --- OpenDroneMap gcp_list.txt, real files ------------------------------------------------------------------

def test_odm_br_floatxy_reads_every_row_of_ten_photos_in_utm_22s():
    path = SAMPLE_GCPS
    gcps = read_gcps(path)
    assert gcps.format == "odm"
    assert len(gcps) == len(data_rows(path)) == 82
    assert len(gcps.images) == 10
    assert gcps.crs == pyproj.CRS.from_epsg(32722)
    assert gcps.crs.to_epsg() == 32722


def test_odm_br_known_row_hv01_of_img_5349_with_pixels_moved_to_the_gdal_corner_origin():
    gcps = read_gcps(SAMPLE_GCPS, image="IMG_5349.JPG")
    hv01 = next(p for p in gcps if p.id == "HV01")
    assert (hv01.x, hv01.y, hv01.z) == (658528.361, 7167002.098, 890.636)
    # ODM/OpenSfM pixel centres are integers (OpenCV origin): GDAL = ODM + 0.5.
    assert hv01.col == pytest.approx(2460.6 + 0.5)
    assert hv01.row == pytest.approx(233.9 + 0.5)
    assert hv01.line == 2
    assert hv01.image == "IMG_5349.JPG"


def test_odm_br_duplicated_id_in_one_photo_is_kept_and_named():
    gcps = read_gcps(SAMPLE_GCPS, image="IMG_5352")
    assert [p.id for p in gcps].count("HV11") == 2
    assert any("'HV11'" in w and "IMG_5352.JPG" in w and "all are kept" in w for w in gcps.warnings)


@pytest.mark.parametrize("name", ["gcp_list_chk_raw.txt", "gcp_list_raw_int.txt", "gcp_list_resized2400.txt"])
def test_odm_br_other_lists_read_in_utm_22s(name):
    path = ODM_BR / name
    gcps = read_gcps(path)
    assert len(gcps) == len(data_rows(path))
    assert gcps.crs.to_epsg() == 32722


def test_opensfm_berlin_gcp_list_is_wgs84_longitude_first():
    gcps = read_gcps(BERLIN / "gcp_list.txt")
    assert gcps.crs == pyproj.CRS.from_epsg(4326)
    assert len(gcps) == 26 and sorted(gcps.images) == ["01.jpg", "02.jpg", "03.jpg"]
    xyz = gcps.map_xyz
    assert np.all((13.40 < xyz[:, 0]) & (xyz[:, 0] < 13.41))  # x is the longitude
    assert np.all((52.51 < xyz[:, 1]) & (xyz[:, 1] < 52.52))
    # Unnamed rows: one id per map position, the same in every photo, numbered by first appearance.
    first_three = gcps.points[:3]
    assert [p.id for p in first_three] == ["gcp1", "gcp1", "gcp1"]
    assert gcps.points[3].id == "gcp2"


def test_odm_data_copr_warns_of_two_gcps_on_one_pixel_of_img_0031():
    gcps = read_gcps(COPR / "gcp_list.txt")
    assert gcps.crs.to_epsg() == 32611
    shared = [w for w in gcps.warnings if "IMG_0031.jpg" in w]
    assert len(shared) == 1
    assert "'gcp04'" in shared[0] and "'gcp00'" in shared[0] and "misplaced" in shared[0]


def test_odm_data_copr_list_without_pixels_is_refused_naming_its_line():
    with pytest.raises(InputError, match=r"gcp_list_noimg.txt, line 2: 4 value\(s\) where an ODM GCP row needs at least 6"):
        read_gcps(COPR / "gcp_list_noimg.txt")


@pytest.mark.parametrize(
    "header, epsg",
    [("WGS84 UTM 22S", 32722), ("WGS84 UTM 32N", 32632), ("WGS84 UTM 11", 32611), ("WGS84", 4326),
     ("EPSG:32722", 32722), ("+proj=utm +zone=22 +south +datum=WGS84 +units=m +no_defs", 32722)],
)
def test_odm_crs_line_forms(tmp_path, header, epsg):
    row = "13.4 52.5 10 100 200 a.jpg p1" if epsg == 4326 else "658528.361 7167002.098 890.6 100 200 a.jpg p1"
    gcps = read_gcps(write(tmp_path, "gcp_list.txt", f"{header}\n{row}\n"))
    assert gcps.crs == pyproj.CRS.from_epsg(epsg)


def test_odm_comments_blank_lines_extras_and_nan_height(tmp_path):
    text = "# made by hand\n\nEPSG:32722\n# first target\n1 2 NaN 10 20 a.jpg t1 extra1 extra2\n\n3 4 5 30 40 b.jpg\n"
    gcps = read_gcps(write(tmp_path, "gcp_list.txt", text))
    first, second = gcps.points
    assert (first.id, first.line, first.image) == ("t1", 5, "a.jpg") and math.isnan(first.z)
    assert (second.id, second.line, second.z, second.col, second.row) == ("gcp1", 7, 5.0, 30.5, 40.5)


# --- OpenSfM ground_control_points.json ------------------------------------------------------------------

def test_opensfm_json_normalised_projections_follow_opensfm_pixel_convention(tmp_path):
    """OpenSfM: x_n = (px + 0.5 - w/2) / max(w, h) with px the OpenCV pixel (centre of top-left pixel = 0).

    The centre of the top-left pixel (OpenCV 0, 0) must come back as GDAL (0.5, 0.5), and the centre of the
    bottom-right one (OpenCV w-1, h-1) as (w - 0.5, h - 0.5).
    """
    width, height = 3264, 2448
    size = max(width, height)
    corners_opencv = [(0.0, 0.0), (width - 1.0, height - 1.0)]
    observations = [
        {"shot_id": "a.jpg", "projection": [(u + 0.5 - width / 2) / size, (v + 0.5 - height / 2) / size]}
        for u, v in corners_opencv
    ]
    document = {"points": [
        {"id": f"p{i}", "position": {"latitude": 52.5, "longitude": 13.4 + i * 1e-4, "altitude": 5.0},
         "observations": [observation]}
        for i, observation in enumerate(observations)
    ]}
    path = write(tmp_path, "ground_control_points.json", json.dumps(document))
    gcps = read_gcps(path, image_size=(width, height))
    np.testing.assert_allclose(gcps.pixel_xy, [[0.5, 0.5], [width - 0.5, height - 0.5]], atol=1e-9)
    assert gcps.crs == pyproj.CRS.from_epsg(4326)
    assert gcps.points[0].x == 13.4 and gcps.points[0].y == 52.5 and gcps.points[0].z == 5.0


@pytest.fixture
def berlin_json_with_photos(tmp_path):
    """ground_control_points.json with its photos beside it, in tmp_path: 01.jpg the real one, 02.jpg and
    03.jpg (not shipped) blank JPEGs of the same 3264 x 2448 px, which is all the reader takes from them."""
    import warnings

    import rasterio

    copy_into(tmp_path, BERLIN / "ground_control_points.json", BERLIN / "01.jpg")
    for name in ("02.jpg", "03.jpg"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", rasterio.errors.NotGeoreferencedWarning)
            with rasterio.open(tmp_path / name, "w", driver="JPEG", width=3264, height=2448, count=1,
                               dtype="uint8") as photo:
                photo.write(np.zeros((1, 2448, 3264), np.uint8))
    return tmp_path / "ground_control_points.json"


def test_opensfm_berlin_json_reads_with_the_photos_beside_it_and_skips_the_point_without_position(
        berlin_json_with_photos):
    gcps = read_gcps(berlin_json_with_photos)
    assert gcps.format == "opensfm"
    assert sorted({p.id for p in gcps}) == ["0", "3"]
    assert any("'1'" in w and "without a position" in w for w in gcps.warnings)
    given = read_gcps(BERLIN / "ground_control_points.json", image_size=(3264, 2448))
    np.testing.assert_array_equal(gcps.pixel_xy, given.pixel_xy)


def test_opensfm_berlin_json_agrees_with_a_camera_fitted_to_the_txt(berlin_json_with_photos):
    """The JSON and the txt share no point, so a projective camera (DLT) fitted to each photo's txt points
    predicts where the JSON points should be. Agreement within 100 px (3 % of the width; the JSON positions
    come from a later, re-surveyed data set) checks the centre and the signs of the normalisation: with both
    axes the other way round the points miss by more than 300 px. (The half pixel is OpenSfM's formula, tested above.)"""
    txt = read_gcps(BERLIN / "gcp_list.txt")
    js = read_gcps(berlin_json_with_photos)
    to_ecef = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)

    def ecef(gcps):
        # Point by point as floats: pyproj 3.7 turns one-element arrays into scalars, which numpy 2 deprecates.
        return np.array([to_ecef.transform(*(float(v) for v in xyz)) for xyz in gcps.map_xyz])

    for photo in ("02.jpg", "03.jpg"):
        control, checked = txt.for_image(photo), js.for_image(photo)
        origin = ecef(control).mean(axis=0)
        ground, target = ecef(control) - origin, ecef(checked) - origin
        rows = []
        for (x, y, z), (u, v) in zip(ground, control.pixel_xy):
            rows.append([x, y, z, 1, 0, 0, 0, 0, -u * x, -u * y, -u * z, -u])
            rows.append([0, 0, 0, 0, x, y, z, 1, -v * x, -v * y, -v * z, -v])
        projection = np.linalg.svd(np.array(rows))[2][-1].reshape(3, 4)

        def project(points):
            homogeneous = np.column_stack([points, np.ones(len(points))]) @ projection.T
            return homogeneous[:, :2] / homogeneous[:, 2:]

        assert np.sqrt(np.mean((project(ground) - control.pixel_xy) ** 2)) < 1.0
        miss = np.hypot(*(project(target) - checked.pixel_xy).T)
        assert np.all(miss < 100), (photo, miss)
        flipped = np.array([3264, 2448]) - checked.pixel_xy  # both normalised axes the other way
        assert np.all(np.hypot(*(project(target) - flipped).T) > 300)


def test_opensfm_json_without_photos_or_size_names_the_photo(tmp_path):
    copy = tmp_path / "ground_control_points.json"
    shutil.copy(BERLIN / "ground_control_points.json", copy)
    with pytest.raises(InputError, match=r"ground_control_points.json: the projections of photo '02.jpg' .* image_size"):
        read_gcps(copy)


# --- QGIS .points ------------------------------------------------------------------------------------------

UTM22S_WKT = pyproj.CRS.from_epsg(32722).to_wkt()


@pytest.mark.parametrize(
    "dialect, text",
    [
        ("new header with #CRS", f"#CRS: {UTM22S_WKT}\nmapX,mapY,sourceX,sourceY,enable,dX,dY,residual\n"
                                 "658528.361,7167002.098,2461.1,-234.4,1,0,0,0\n658586.168,7167009.487,1855.8,-602.3,1,0,0,0\n"),
        ("old pixelX header", "mapX,mapY,pixelX,pixelY,enable\n658528.361,7167002.098,2461.1,-234.4,1\n"
                              "658586.168,7167009.487,1855.8,-602.3,1\n"),
        ("tab separated", "mapX\tmapY\tpixelX\tpixelY\tenable\n658528.361\t7167002.098\t2461.1\t-234.4\t1\n"
                          "658586.168\t7167009.487\t1855.8\t-602.3\t1\n"),
        ("#CRS as EPSG code", "#CRS: EPSG:32722\nmapX,mapY,sourceX,sourceY,enable,dX,dY,residual\n"
                              "658528.361,7167002.098,2461.1,-234.4,1,0,0,0\n658586.168,7167009.487,1855.8,-602.3,1,0,0,0\n"),
    ],
)
def test_points_dialects_give_gdal_pixels_with_row_equal_minus_source_y(tmp_path, dialect, text):
    gcps = read_gcps(write(tmp_path, "IMG_5349.JPG.points", text))
    assert gcps.format == "qgis-points"
    np.testing.assert_allclose(gcps.pixel_xy, [[2461.1, 234.4], [1855.8, 602.3]])
    np.testing.assert_allclose(gcps.map_xyz[:, :2], [[658528.361, 7167002.098], [658586.168, 7167009.487]])
    assert np.all(np.isnan(gcps.map_xyz[:, 2]))  # .points has no heights
    assert gcps.images == ["IMG_5349.JPG"] and [p.id for p in gcps] == ["gcp1", "gcp2"]
    if "#CRS" in dialect:
        assert gcps.crs.to_epsg() == 32722
    else:
        assert gcps.crs is None  # the caller decides (QGIS would use the project's CRS)


def test_points_built_from_odm_rows_read_back_to_the_same_gcps(tmp_path):
    odm = read_gcps(SAMPLE_GCPS, image="IMG_5350.JPG")
    lines = [f"#CRS: {UTM22S_WKT}", "mapX,mapY,mapZ,sourceX,sourceY,enable,dX,dY,residual"]
    lines += [f"{p.x!r},{p.y!r},{p.z!r},{p.col!r},{-p.row!r},1,0,0,0" for p in odm]
    points = read_gcps(write(tmp_path, "IMG_5350.JPG.points", "\n".join(lines) + "\n"))
    np.testing.assert_array_equal(points.map_xyz, odm.map_xyz)
    np.testing.assert_array_equal(points.pixel_xy, odm.pixel_xy)
    assert points.crs == odm.crs
    assert points.images == odm.images


def test_points_disabled_rows_are_skipped_with_a_note(tmp_path):
    text = "mapX,mapY,sourceX,sourceY,enable\n1,2,10,-20,1\n3,4,30,-40,0\n5,6,50,-60,1\n"
    gcps = read_gcps(write(tmp_path, "a.tif.points", text))
    assert [p.id for p in gcps] == ["gcp1", "gcp3"]
    assert any("disabled" in w and "gcp2 (line 3)" in w for w in gcps.warnings)


def test_points_positive_source_y_is_read_as_rows_with_a_warning(tmp_path):
    gcps = read_gcps(write(tmp_path, "a.tif.points", "mapX,mapY,sourceX,sourceY,enable\n1,2,10,20,1\n3,4,30,40,1\n"))
    np.testing.assert_allclose(gcps.pixel_xy, [[10, 20], [30, 40]])
    assert any("look like rows, not -rows" in w for w in gcps.warnings)


def test_points_positive_and_negative_source_y_mixed_is_refused(tmp_path):
    path = write(tmp_path, "a.tif.points", "mapX,mapY,sourceX,sourceY,enable\n1,2,10,-20,1\n3,4,30,40,1\n")
    with pytest.raises(InputError, match=r"a.tif.points, line 3: sourceY is 40, positive.*rows, not -rows"):
        read_gcps(path)


# --- CSV ---------------------------------------------------------------------------------------------------

@pytest.mark.parametrize(
    "header, sep",
    [("id,x,y,z,col,row", ","), ("Name;Easting;Northing;Height;px;py", ";"), ("label\tlon\tlat\talt\tpixel_x\tpixel_y", "\t"),
     ("point easting northing elevation image_x image_y", " "), ("gcp,X,Y,Z,sourceX,v", ",")],
)
def test_csv_spellings_and_delimiters(tmp_path, header, sep):
    rows = [["A1", "13.5", "52.25", "34.5", "100.5", "200.25"], ["A2", "13.75", "52.5", "", "300", "400"]]
    text = header + "\n" + "\n".join(sep.join(r) if sep != " " else " ".join(v or "NaN" for v in r) for r in rows) + "\n"
    gcps = read_gcps(write(tmp_path, "gcps.csv", text), crs="EPSG:4326", image="IMG_1.JPG")
    assert gcps.format == "csv"
    assert [p.id for p in gcps] == ["A1", "A2"]
    np.testing.assert_allclose(gcps.map_xyz[0], [13.5, 52.25, 34.5])
    assert math.isnan(gcps.points[1].z)
    np.testing.assert_allclose(gcps.pixel_xy, [[100.5, 200.25], [300, 400]])
    assert gcps.crs == pyproj.CRS.from_epsg(4326) and gcps.images == ["IMG_1.JPG"]


def test_csv_latitude_column_first_still_gives_longitude_as_x(tmp_path):
    gcps = read_gcps(write(tmp_path, "g.csv", "id,lat,lon,px,py\np,52.5,13.4,1,2\n"), crs=4326)
    assert (gcps.points[0].x, gcps.points[0].y) == (13.4, 52.5)


def test_csv_decimal_comma_with_semicolons_and_image_column(tmp_path):
    text = "id;x;y;z;col;row;image\nP1;658528,361;7167002,098;890,6;2461,1;234,4;IMG_5349.JPG\n"
    gcps = read_gcps(write(tmp_path, "g.csv", text), crs="EPSG:32722")
    assert gcps.points[0].x == 658528.361 and gcps.points[0].col == 2461.1 and gcps.images == ["IMG_5349.JPG"]


def test_csv_without_crs_returns_none_for_the_caller_to_decide(tmp_path):
    gcps = read_gcps(write(tmp_path, "g.csv", "id,x,y,col,row\na,1,2,3,4\n"))
    assert gcps.crs is None


# --- the catalogue of bad input: one refusal (or warning) per case -----------------------------------------

def test_empty_file(tmp_path):
    with pytest.raises(InputError, match=r"empty.gcp: is empty"):
        read_gcps(write(tmp_path, "empty.gcp", "\n  \n"))


@pytest.mark.parametrize(
    "name, text, message",
    [("g.csv", "id,x,y,z,col,row\n", r"g.csv: holds a header \(line 1\) but no GCP rows"),
     ("a.points", "mapX,mapY,sourceX,sourceY,enable,dX,dY,residual\n", r"a.points: holds no usable GCPs"),
     ("gcp_list.txt", "EPSG:32722\n\n", r"gcp_list.txt: holds a CRS line but no GCP rows")],
)
def test_header_only(tmp_path, name, text, message):
    with pytest.raises(InputError, match=message):
        read_gcps(write(tmp_path, name, text))


def test_wrong_delimiter_csv_rows_with_semicolons(tmp_path):
    path = write(tmp_path, "g.csv", "id,x,y,z,col,row\na;1;2;3;4;5\n")
    with pytest.raises(InputError, match=r"g.csv, line 2: 1 value\(s\) but the header .* contains semicolons"):
        read_gcps(path, crs=32722)


def test_wrong_delimiter_odm_rows_with_commas(tmp_path):
    path = write(tmp_path, "gcp_list.txt", "EPSG:32722\n1,2,3,4,5,a.jpg\n")
    with pytest.raises(InputError, match=r"gcp_list.txt, line 2: .*separated by spaces or tabs, not commas"):
        read_gcps(path)


def test_unrecognised_delimiter_names_the_first_line(tmp_path):
    with pytest.raises(InputError, match=r"g.txt, line 1: is not a GCP file .*'id\|x\|y\|col\|row'"):
        read_gcps(write(tmp_path, "g.txt", "id|x|y|col|row\na|1|2|3|4\n"))


@pytest.mark.parametrize(
    "name, text, message",
    [("g.csv", "id,x,y,z,col,row\na,1,2,3,4\n", r"g.csv, line 2: 5 value\(s\) but the header \(line 1\) names 6"),
     ("g.csv", "id,x,y,z,col\na,1,2,3,4\n", r"g.csv, line 1: the header 'id,x,y,z,col' has no row column"),
     ("gcp_list.txt", "EPSG:32722\n1 2 3 4 5\n", r"gcp_list.txt, line 2: 5 value\(s\) where an ODM GCP row needs at least 6"),
     ("a.points", "mapX,mapY,sourceX,sourceY,enable\n1,2,3\n", r"a.points, line 2: 3 value\(s\) where 4 are needed")],
)
def test_missing_columns(tmp_path, name, text, message):
    with pytest.raises(InputError, match=message):
        read_gcps(write(tmp_path, name, text))


@pytest.mark.parametrize(
    "name, text, message",
    [("g.csv", "id,x,y,col,row\na,1.5,2,3,4,9\n", r"g.csv, line 2: 6 value\(s\) but the header .* decimal comma"),
     ("a.points", "mapX,mapY,sourceX,sourceY,enable\n1,2,3,-4,1,7,8\n", r"a.points, line 2: 7 values but the header .* stray")],
)
def test_extra_columns(tmp_path, name, text, message):
    with pytest.raises(InputError, match=message):
        read_gcps(write(tmp_path, name, text))


@pytest.mark.parametrize(
    "name, text, message",
    [("gcp_list.txt", "EPSG:32722\n1 2 3 4 5 a.jpg\n1 2x 3 4 5 a.jpg\n", r"gcp_list.txt, line 3: geo_y is '2x', not a number"),
     ("g.csv", "id,x,y,col,row\na,1,2,abc,4\n", r"g.csv, line 2: col is 'abc', not a number"),
     ("a.points", "mapX,mapY,sourceX,sourceY\n1,2,,-4\n", r"a.points, line 2: sourcex is empty")],
)
def test_non_numeric_values(tmp_path, name, text, message):
    with pytest.raises(InputError, match=message):
        read_gcps(write(tmp_path, name, text))


def test_nan_coordinate_is_refused_but_a_nan_height_is_a_missing_height(tmp_path):
    with pytest.raises(InputError, match=r"gcp_list.txt, line 2: im_x is NaN"):
        read_gcps(write(tmp_path, "gcp_list.txt", "EPSG:32722\n1 2 3 nan 5 a.jpg\n"))
    with pytest.raises(InputError, match=r"g.csv, line 2: x is 'inf', not a finite number"):
        read_gcps(write(tmp_path, "g.csv", "id,x,y,col,row\na,inf,2,3,4\n"))
    gcps = read_gcps(write(tmp_path, "gcp_list2.txt", "EPSG:32722\n1 2 nan 4 5 a.jpg\n"))
    assert math.isnan(gcps.points[0].z)


def test_duplicated_gcp_ids_within_one_photo_are_kept_and_named(tmp_path):
    text = "EPSG:32722\n1 2 3 10 20 a.jpg P7\n5 6 7 300 400 a.jpg P7\n1 2 3 10 20 b.jpg P7\n"
    gcps = read_gcps(write(tmp_path, "gcp_list.txt", text))
    assert len(gcps) == 3
    duplicated = [w for w in gcps.warnings if "appears 2 times" in w]
    assert len(duplicated) == 1 and "'P7'" in duplicated[0] and "'a.jpg'" in duplicated[0] and "lines 2, 3" in duplicated[0]


def test_the_same_point_twice_is_warned_and_the_copy_ignored(tmp_path):
    text = "EPSG:32722\n1 2 3 10 20 a.jpg P1\n5 6 7 300 400 a.jpg P2\n1 2 3 10 20 a.jpg P1\n"
    gcps = read_gcps(write(tmp_path, "gcp_list.txt", text))
    assert [p.line for p in gcps] == [2, 3]
    assert any("line 4: the same point twice" in w and "repeats line 2" in w for w in gcps.warnings)


def test_two_gcps_on_one_pixel_are_named(tmp_path):
    text = "EPSG:32722\n100 200 3 10 20 a.jpg P1\n150 260 3 10.5 20.2 a.jpg P2\n150 260 3 10.5 20.2 b.jpg P2\n"
    gcps = read_gcps(write(tmp_path, "gcp_list.txt", text))
    shared = [w for w in gcps.warnings if "misplaced" in w]
    assert len(shared) == 1 and "'P1' (line 2) and 'P2' (line 3)" in shared[0] and "'a.jpg'" in shared[0]


def test_unknown_crs_in_odm_names_line_1(tmp_path):
    with pytest.raises(InputError, match=r"gcp_list.txt, line 1: unknown CRS 'EPSG:999999'"):
        read_gcps(write(tmp_path, "gcp_list.txt", "EPSG:999999\n1 2 3 4 5 a.jpg\n"))
    with pytest.raises(InputError, match=r"gcp_list.txt, line 1: unknown CRS 'WGS84 UTM 75S'"):
        read_gcps(write(tmp_path, "gcp_list.txt", "WGS84 UTM 75S\n1 2 3 4 5 a.jpg\n"))


def test_missing_crs_in_odm_names_line_1_unless_crs_is_given(tmp_path):
    path = write(tmp_path, "gcp_list.txt", "658528.361 7167002.098 890.636 2460.6 233.9 IMG_5349.JPG HV01\n")
    with pytest.raises(InputError, match=r"gcp_list.txt, line 1: the first line of an ODM gcp_list.txt must be the CRS"):
        read_gcps(path)
    gcps = read_gcps(path, crs="EPSG:32722")
    assert gcps.crs.to_epsg() == 32722 and len(gcps) == 1


def test_crs_argument_overrides_the_file_and_says_so():
    gcps = read_gcps(ODM_BR / "gcp_list_raw_int.txt", crs="EPSG:31982")  # SIRGAS 2000 / UTM 22S
    assert gcps.crs.to_epsg() == 31982
    assert any("crs=" in w and "EPSG:32722" in w for w in gcps.warnings)


def test_bad_crs_argument_is_refused():
    with pytest.raises(InputError, match=r"unknown CRS given with crs= 'EPSG:0'"):
        read_gcps(ODM_BR / "gcp_list_raw_int.txt", crs="EPSG:0")


def test_latitude_longitude_swapped_for_a_geographic_crs(tmp_path):
    path = write(tmp_path, "gcp_list.txt", "WGS84\n52.519 13.4007 12 100 200 01.jpg\n52.5192 -113.4005 16 300 400 01.jpg\n")
    with pytest.raises(InputError, match=r"gcp_list.txt, line 3: latitude -113.4 .* look swapped"):
        read_gcps(path)


def test_longitude_out_of_range_for_a_geographic_crs(tmp_path):
    path = write(tmp_path, "g.csv", "id,lon,lat,col,row\na,200.5,52.5,1,2\n")
    with pytest.raises(InputError, match=r"g.csv, line 2: longitude 200.5 of GCP 'a' is beyond \+-180"):
        read_gcps(path, crs="EPSG:4326")


def test_projected_crs_with_degree_values_is_warned(tmp_path):
    text = "EPSG:32722\n13.40 52.51 1 10 20 a.jpg\n13.41 52.52 1 30 40 a.jpg\n13.42 52.50 1 50 60 a.jpg\n"
    gcps = read_gcps(write(tmp_path, "gcp_list.txt", text))
    assert any("look like degrees" in w for w in gcps.warnings)


def test_image_absent_from_the_file():
    with pytest.raises(InputError, match=r"Photo 'IMG_9999.JPG' is not in .*gcp_list_floatxy_raw.txt; it holds 'IMG_5349.JPG'"):
        read_gcps(SAMPLE_GCPS, image="IMG_9999.JPG")


def test_image_filter_ignores_folder_extension_and_case():
    gcps = read_gcps(SAMPLE_GCPS, image="/photos/img_5349")
    assert gcps.images == ["IMG_5349.JPG"]
    assert len(gcps) == sum(1 for row in data_rows(SAMPLE_GCPS) if row[5] == "IMG_5349.JPG")


def test_pixels_outside_the_image_are_warned_by_the_reader_and_refused_by_orient_for_that_photo_only(tmp_path):
    path = write(tmp_path, "gcp_list.txt", "EPSG:32722\n1 2 3 10 20 a.jpg P1\n5 6 7 4100 400 a.jpg P2\n"
                 "9 1 2 900 800 a.jpg P3\n1 2 3 10 20 b.jpg P1\n")
    gcps = read_gcps(path, image_size=(4000, 3000))
    outside = [w for w in gcps.warnings if "outside" in w]
    assert len(outside) == 1
    assert re.search(r"gcp_list.txt, line 3: GCP 'P2' in photo 'a.jpg' .* outside the 4000 x 3000 image", outside[0])
    assert len(gcps.for_image("b.jpg")) == 1  # the other photo of the list is still there
    camera = Camera(4000, 3000, 3000.0)
    with pytest.raises(InputError, match=r"GCP 'P2' in photo 'a.jpg' \(line 3\) at column 4100.5, row 400.5: outside the 4000 x 3000 px photo"):
        orient(gcps, camera, image="a.jpg")


def test_files_that_are_not_gcp_lists():
    with pytest.raises(InputError, match=r"IMG_5349_ODM_GCP.JPG is a binary file"):
        read_gcps(ODM_BR / "IMG_5349_ODM_GCP.JPG")
    with pytest.raises(InputError, match=r"left_intrinsics.yml, line 1: is not a GCP file"):
        read_gcps(TEST_DATA / "opencv_left_chessboard" / "left_intrinsics.yml")
    with pytest.raises(InputError, match=r"reconstruction_example.json: is JSON but not an OpenSfM ground_control_points"):
        read_gcps(BERLIN / "reconstruction_example.json")
    with pytest.raises(InputError, match=r"GCP file .*nowhere.txt does not exist"):
        read_gcps(TEST_DATA / "nowhere.txt")


def test_malformed_json_names_its_line(tmp_path):
    with pytest.raises(InputError, match=r"g.json, line 2: is not valid JSON"):
        read_gcps(write(tmp_path, "g.json", '{"points": [\n  {"id": 1,, }]}'))


def test_detect_format_by_content_not_extension(tmp_path):
    odm_text = (ODM_BR / "gcp_list_raw_int.txt").read_text()
    assert detect_format("x.csv", odm_text) == "odm"
    assert detect_format("x.txt", "mapX,mapY,sourceX,sourceY\n1,2,3,-4\n") == "qgis-points"
    assert detect_format("x.points", "id,x,y,col,row\na,1,2,3,4\n") == "csv"
    assert detect_format("x.txt", '{"points": []}') == "opensfm"


# --- properties: random valid files round-trip; junk only ever raises InputError --------------------------

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

PROPERTY_SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
finite = dict(allow_nan=False, allow_infinity=False)


@st.composite
def gcp_rows(draw, geographic=False, images=("a.jpg", "b.jpg")):
    count = draw(st.integers(1, 8))
    rows = []
    for index in range(count):
        if geographic:
            x, y = draw(st.floats(-179.9, 179.9, **finite)), draw(st.floats(-89.9, 89.9, **finite))
        else:
            x, y = draw(st.floats(-2e6, 2e6, **finite)), draw(st.floats(0, 1e7, **finite))
        z = draw(st.one_of(st.just(float("nan")), st.floats(-500, 9000, **finite)))
        col, row = draw(st.floats(0, 4000, **finite)), draw(st.floats(0, 3000, **finite))
        rows.append((f"P{index}", x, y, z, col, row, draw(st.sampled_from(images))))
    return rows


def assert_same(gcps, rows, pixel_atol=1e-9):
    assert [p.id for p in gcps] == [r[0] for r in rows]
    np.testing.assert_array_equal(gcps.map_xyz[:, :2], [r[1:3] for r in rows])
    np.testing.assert_array_equal(gcps.map_xyz[:, 2], [r[3] for r in rows])  # NaN equals NaN here
    np.testing.assert_allclose(gcps.pixel_xy, [r[4:6] for r in rows], rtol=0, atol=pixel_atol)
    assert [p.image for p in gcps] == [r[6] for r in rows]


@PROPERTY_SETTINGS
@given(rows=gcp_rows())
def test_property_odm_round_trip(tmp_path, rows):
    text = "EPSG:32722\n" + "".join(f"{x!r} {y!r} {z!r} {c - 0.5!r} {r - 0.5!r} {im} {i}\n" for i, x, y, z, c, r, im in rows)
    gcps = read_gcps(write(tmp_path, "gcp_list.txt", text))
    assert_same(gcps, rows, pixel_atol=1e-9)
    assert gcps.crs.to_epsg() == 32722


@PROPERTY_SETTINGS
@given(rows=gcp_rows(images=("IMG_1.JPG",)), delimiter=st.sampled_from([",", "\t"]))
def test_property_points_round_trip(tmp_path, rows, delimiter):
    header = delimiter.join(["mapX", "mapY", "mapZ", "sourceX", "sourceY", "enable", "dX", "dY", "residual"])
    body = "".join(delimiter.join([repr(x), repr(y), repr(z), repr(c), repr(-r), "1", "0", "0", "0"]) + "\n"
                   for _, x, y, z, c, r, _ in rows)
    gcps = read_gcps(write(tmp_path, "IMG_1.JPG.points", f"#CRS: EPSG:32722\n{header}\n{body}"))
    assert_same(gcps, [(f"gcp{k + 1}",) + r[1:] for k, r in enumerate(rows)])


@PROPERTY_SETTINGS
@given(rows=gcp_rows(), delimiter=st.sampled_from([",", ";", "\t"]))
def test_property_csv_round_trip(tmp_path, rows, delimiter):
    lines = [delimiter.join(["name", "easting", "northing", "height", "col", "row", "image"])]
    lines += [delimiter.join([i, repr(x), repr(y), "" if z != z else repr(z), repr(c), repr(r), im]) for i, x, y, z, c, r, im in rows]
    gcps = read_gcps(write(tmp_path, "gcps.csv", "\n".join(lines) + "\n"), crs="EPSG:32722")
    assert_same(gcps, rows)


@PROPERTY_SETTINGS
@given(rows=gcp_rows(geographic=True), size=st.tuples(st.integers(4001, 9000), st.integers(3001, 9000)))
def test_property_opensfm_json_round_trip(tmp_path, rows, size):
    width, height = size
    scale = max(width, height)
    points = [{"id": i, "position": {"latitude": y, "longitude": x, **({} if z != z else {"altitude": z})},
               "observations": [{"shot_id": im, "projection": [(c - width / 2) / scale, (r - height / 2) / scale]}]}
              for i, x, y, z, c, r, im in rows]
    gcps = read_gcps(write(tmp_path, "gcp.json", json.dumps({"points": points})), image_size=(width, height))
    assert_same(gcps, rows, pixel_atol=1e-6)


VALID_FILES = {
    "gcp_list.txt": (ODM_BR / "gcp_list_raw_int.txt").read_text(),
    "a.tif.points": "#CRS: EPSG:32722\nmapX,mapY,sourceX,sourceY,enable,dX,dY,residual\n1,2,10,-20,1,0,0,0\n3,4,30,-40,1,0,0,0\n",
    "g.csv": "id;x;y;z;col;row\na;1;2;3;4;5\nb;6;7;8;9;10\n",
    "g.json": (BERLIN / "ground_control_points.json").read_text(),
}
junk_line = st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\n\r"), max_size=60)


def read_or_refuse(path, **kwargs):
    """read_gcps either returns a GcpSet or refuses with InputError; any other exception fails the test."""
    try:
        return read_gcps(path, **kwargs)
    except InputError as error:
        assert str(error).strip()
        return None


@PROPERTY_SETTINGS
@given(name=st.sampled_from(sorted(VALID_FILES)), junk=st.lists(junk_line, min_size=1, max_size=4),
       where=st.lists(st.integers(0, 30), min_size=4, max_size=4))
def test_property_junk_lines_only_raise_input_error(tmp_path, name, junk, where):
    lines = VALID_FILES[name].split("\n")
    for text, position in zip(junk, where):
        lines.insert(position % (len(lines) + 1), text)
    read_or_refuse(write(tmp_path, name, "\n".join(lines)), image_size=(3264, 2448))


@PROPERTY_SETTINGS
@given(name=st.sampled_from(sorted(VALID_FILES)), position=st.integers(0, 10 ** 6), char=st.characters(blacklist_categories=("Cs",)))
def test_property_one_character_changed_only_raises_input_error(tmp_path, name, position, char):
    text = VALID_FILES[name]
    position %= len(text)
    read_or_refuse(write(tmp_path, name, text[:position] + char + text[position + 1:]), image_size=(3264, 2448))


json_values = st.recursive(
    st.none() | st.booleans() | st.floats() | st.integers() | st.text(max_size=8),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4),
    max_leaves=12,
)
keys = st.sampled_from(["id", "position", "observations", "latitude", "longitude", "altitude", "shot_id", "projection"])
json_points = st.recursive(
    json_values, lambda children: st.lists(children, max_size=3) | st.dictionaries(keys, children, max_size=4), max_leaves=20
)


@PROPERTY_SETTINGS
@given(points=json_points)
def test_property_random_opensfm_json_only_raises_input_error(tmp_path, points):
    read_or_refuse(write(tmp_path, "g.json", json.dumps({"points": points})), image_size=(100, 100))


def test_a_photo_keeps_only_its_own_warnings():
    """odm_br lists HV11 twice in IMG_5352: that warning goes with IMG_5352, not with IMG_5358."""
    from resection.core import read_gcps

    gcps = read_gcps(SAMPLE_GCPS)
    assert any("'HV11'" in w and "'IMG_5352.JPG'" in w for w in gcps.warnings)
    assert any("'HV11'" in w for w in gcps.for_image("IMG_5352.JPG").warnings)
    assert not any("'HV11'" in w for w in gcps.for_image("IMG_5358.JPG").warnings)


# --- the list held as columns -------------------------------------------------------------------------------

def _interleaved_odm(tmp_path, photos=6, per_photo=5):
    """An ODM list whose photos' rows alternate, with in photo 'p1' an exact repeat of a row, a GCP id used
    twice and two GCPs on one pixel, and in 'p4' the same three doubts."""
    lines = ["EPSG:32633"]
    for i in range(per_photo):
        for k in range(photos):
            lines.append(f"{500000 + 100 * k + 7 * i} {4100000 + 11 * i} {10 + i} {300 + 500 * i} {200 + 400 * i} p{k}.jpg g{i}")
    for k in (1, 4):
        lines.append(f"{500000 + 100 * k} {4100000} 10 300 200 p{k}.jpg g0")  # the same row as g0's
        lines.append(f"{500000 + 100 * k + 50} {4100050} 12 800 600 p{k}.jpg g1")  # id g1 again, elsewhere
        lines.append(f"{500000 + 100 * k + 70} {4100070} 13 300.1 200.1 p{k}.jpg g9")  # on g0's pixel
    return write(tmp_path, "gcp_list.txt", "\n".join(lines) + "\n")


def test_the_checks_over_blocks_of_photos_find_what_one_pass_finds(tmp_path, monkeypatch):
    """A huge list is checked a block of whole photos at a time: the same warnings, in the same order, and the
    same rows as when the whole list is one block."""
    from resection.core.io.gcps import common

    path = _interleaved_odm(tmp_path)
    whole = read_gcps(path)
    monkeypatch.setattr(common, "CHECK_BLOCK_ROWS", 7)  # blocks of one or two photos
    blocks = read_gcps(path)
    assert blocks.warnings == whole.warnings
    assert sum("the same point twice" in w for w in whole.warnings) == 2
    assert sum("appears 2 times" in w for w in whole.warnings) == 2
    assert sum("px apart in the image" in w for w in whole.warnings) == 4  # g1 again and g9, in each
    assert blocks.points == whole.points and len(whole) == 6 * 5 + 2 * 2  # each repeat dropped
    assert [p.line for p in whole.for_image("p1.jpg")] == [3, 9, 15, 21, 27, 33, 34]


def test_a_photo_s_subset_carries_only_its_own_names(tmp_path):
    """A photo's GCPs sent to a worker hold that photo's rows and names, not the whole list's."""
    import pickle

    gcps = read_gcps(_interleaved_odm(tmp_path))
    subset = gcps.for_image("p3")
    assert subset.photo_names == ["p3.jpg"] and subset.id_names == ["g0", "g1", "g2", "g3", "g4"]
    back = pickle.loads(pickle.dumps(subset))
    assert back.points == subset.points and back.images == ["p3.jpg"] and back.warnings == subset.warnings


def test_records_of_the_same_row_are_equal_with_their_missing_values():
    """A missing height or sigma (NaN) equals a missing one: two records made apart from the same row are
    equal and hash alike (each NaN its own object, as numpy's tolist makes them)."""
    made = [GroundControlPoint("g1", 1.0, 2.0, float("nan"), 3.0, 4.0, "p.jpg", 7, float("nan"), 0.05, float("nan"))
            for _ in range(2)]
    assert made[0] == made[1] and hash(made[0]) == hash(made[1]) and len(set(made)) == 1
    assert made[0] != replace(made[0], z=5.0) and made[0] != replace(made[0], sigma_xy=0.1)


def test_a_set_s_points_cannot_be_changed_in_place_only_set_whole(tmp_path):
    """The set is its columns: its records are a tuple (an append would silently differ from len, map_xyz and
    for_image), and setting ``points`` whole rebuilds the columns."""
    gcps = read_gcps(_interleaved_odm(tmp_path))
    extra = replace(gcps.points[0], id="new", image="p9.jpg")
    with pytest.raises(AttributeError):
        gcps.points.append(extra)
    gcps.points = list(gcps.points) + [extra]
    assert len(gcps) == len(gcps.points) == len(gcps.map_xyz) and gcps.points[-1] == extra
    assert [p.id for p in gcps.for_image("p9.jpg")] == ["new"]


@pytest.mark.parametrize("distinct, limit, bound", [(False, None, 80), (True, None, 90), (True, 1000, 90)],
                         ids=["ids repeated", "every id its own", "every id its own, beyond the ids' dict"])
def test_a_list_of_many_photos_is_held_in_a_few_tens_of_bytes_a_row(tmp_path, monkeypatch, distinct, limit, bound):
    """The readers build columns, not an object per row, and hold the ids as bytes: reading 20 000 rows of
    1 000 photos holds under 80 bytes a row, the photos grouped included, when the ids repeat from photo to
    photo, under 90 when every row has an id of its own ('g<photo>_<k>'; a Python string an id would add
    more than 50 bytes a row), whether the distinct ids are counted in a dict or, beyond
    ``gcp.ID_DICT_LIMIT``, told apart from their bytes."""
    import tracemalloc

    from resection.core import gcp

    lines = ["EPSG:32633"] + [f"{500000 + 0.5 * r:.3f} {4100000 + 0.25 * r:.3f} 12.5 {100 + 190 * (r % 20)}.5 "
                              f"{100 + 140 * (r % 20)}.25 IMG_{r // 20:06d}.JPG g{f'{r // 20}_' if distinct else ''}{r % 20}"
                              for r in range(20000)]
    path = write(tmp_path, "gcp_list.txt", "\n".join(lines) + "\n")
    del lines
    if limit is not None:
        monkeypatch.setattr(gcp, "ID_DICT_LIMIT", limit)
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        gcps = read_gcps(path)
        assert len(gcps.images) == 1000
        held = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    assert len(gcps) == 20000 and not gcps.warnings and len(gcps.id_names) == (20000 if distinct else 20)
    assert held / len(gcps) < bound, held / len(gcps)
    assert gcps.for_image("IMG_000999").points[19].id == ("g999_19" if distinct else "g19")
