"""Scanned film: fiducial marks give the scan-to-film transform; the GCPs then work in film coordinates."""

import json

import numpy as np
import pytest
import rasterio

from resection.core import GcpSet, GroundControlPoint, InputError, orient, opk_to_world_to_camera
from resection.core.io.fiducials import film_image, read_fiducials, to_film

FOCAL_MM = 152.817
PRINCIPAL_POINT_MM = (-0.004, 0.006)
MARKS_MM = {"1": (-106.0, 106.0), "2": (106.0, 106.0), "3": (106.0, -106.0), "4": (-106.0, -106.0),
            "5": (0.0, 110.0), "6": (110.0, 0.0), "7": (0.0, -110.0), "8": (-110.0, 0.0)}
PIXEL_MM = 0.021  # a 1200 dpi scan


def _scan_to_film(angle_deg=0.7, shear=2e-4, offset=(-120.0, 118.0)):
    """Film mm (y up) from scan pixels (rows down): a turned, slightly sheared scan."""
    angle = np.radians(angle_deg)
    rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    linear = PIXEL_MM * rotation @ np.array([[1.0, shear], [0.0, -1.0]])
    return np.vstack([np.column_stack([linear, offset]), [0.0, 0.0, 1.0]])


def _film_to_scan(matrix, film_mm):
    homogeneous = np.column_stack([film_mm, np.ones(len(film_mm))]) @ np.linalg.inv(matrix).T
    return homogeneous[:, :2]


def _certificate(tmp_path, **extra):
    path = tmp_path / "rc10.json"
    path.write_text(json.dumps({"type": "film", "name": "RC10 test", "focal_mm": FOCAL_MM,
                                "principal_point_mm": list(PRINCIPAL_POINT_MM),
                                "fiducials_mm": {k: list(v) for k, v in MARKS_MM.items()}, "frame_mm": [230, 230],
                                **extra}))
    return path


def _scene(rng, matrix, n=12):
    """GCPs on the ground seen by the film camera 1500 m up, as scan pixels; the true camera position."""
    position = np.array([1000.0, 2000.0, 1500.0])
    rotation = opk_to_world_to_camera([1.5, -2.0, 30.0])
    film = rng.uniform(-100, 100, (n, 2))
    rays = np.column_stack([(film[:, 0] - PRINCIPAL_POINT_MM[0]) / FOCAL_MM,
                            -(film[:, 1] - PRINCIPAL_POINT_MM[1]) / FOCAL_MM, np.ones(n)]) @ rotation
    heights = rng.uniform(0, 40, n)
    ground = position + ((heights - position[2]) / rays[:, 2])[:, None] * rays
    scan = _film_to_scan(matrix, film) + rng.normal(0.0, 0.3, (n, 2))
    points = [GroundControlPoint(id=f"p{i}", x=g[0], y=g[1], z=g[2], col=c, row=r, image="scan.tif")
              for i, (g, (c, r)) in enumerate(zip(ground, scan))]
    return GcpSet(points, None), position, rotation


def _marks(rng, matrix, noise_px=0.3):
    scan = _film_to_scan(matrix, np.array(list(MARKS_MM.values()))) + rng.normal(0.0, noise_px, (len(MARKS_MM), 2))
    return {k: tuple(v) for k, v in zip(MARKS_MM, scan)}


def test_fiducial_marks_put_the_scan_in_film_coordinates_and_the_pose_follows(tmp_path):
    rng = np.random.default_rng(1)
    matrix = _scan_to_film()
    gcps, position, rotation = _scene(rng, matrix)
    result = orient(gcps, _certificate(tmp_path), fiducials=_marks(rng, matrix), pixel_sigma_px=0.5)
    report = result.to_dict()
    assert np.linalg.norm(result.position - position) < 4 * np.linalg.norm(result.std[:3])
    interior = report["interior"]
    assert interior["transform"] == "affine" and len(interior["marks"]) == 8
    assert interior["rmse_um"] < 0.6 * PIXEL_MM * 1000  # 0.3 px of noise per axis
    assert interior["film_px_mm"] == pytest.approx(PIXEL_MM, rel=1e-3)
    camera = report["camera"]
    assert camera["focal_px"] == pytest.approx(FOCAL_MM / interior["film_px_mm"])
    assert camera["width"] == camera["height"] == int(np.ceil(230 / interior["film_px_mm"]))
    assert set(interior["gcps_scan_px"]) == set(gcps.ids)


def test_a_mark_off_by_more_than_the_tolerance_is_refused_by_name(tmp_path):
    rng = np.random.default_rng(2)
    matrix = _scan_to_film()
    gcps, _, _ = _scene(rng, matrix)
    marks = _marks(rng, matrix)
    marks["6"] = (marks["6"][0] + 6.0, marks["6"][1])
    with pytest.raises(InputError, match="Fiducial mark '6'.*off the affine fit"):
        orient(gcps, _certificate(tmp_path), fiducials=marks)


def test_a_scan_not_flat_needs_the_projective_transform(tmp_path):
    rng = np.random.default_rng(3)
    matrix = _scan_to_film()
    matrix[2, :2] = [2e-6, -1.5e-6]  # a perspective warp of the scan: about 10 um at the edges
    gcps, position, _ = _scene(rng, matrix)
    marks = _marks(rng, matrix, noise_px=0.1)
    result = orient(gcps, _certificate(tmp_path, transform="projective"), fiducials=marks, pixel_sigma_px=0.5)
    assert result.to_dict()["interior"]["rmse_um"] < 5.0
    assert np.linalg.norm(result.position - position) < 4 * np.linalg.norm(result.std[:3])


def test_fiducial_csv_and_its_refusals(tmp_path):
    csv_path = tmp_path / "marks.csv"
    csv_path.write_text("image,mark,col,row\nscan.tif,1,10.5,20.25\nscan.tif,2,900,22\nother.tif,1,1,1\n")
    assert read_fiducials(csv_path, "scan.tif") == {"1": (10.5, 20.25), "2": (900.0, 22.0)}
    with pytest.raises(InputError, match="no fiducial marks for photo 'absent.tif'"):
        read_fiducials(csv_path, "absent.tif")
    gcps = GcpSet([], None)
    with pytest.raises(InputError, match="needs 3 and one more"):
        to_film(gcps, _certificate(tmp_path), {"1": (0, 0), "2": (10, 0), "3": (0, 10)})
    with pytest.raises(InputError, match="'9'.*not on the camera's certificate"):
        to_film(gcps, _certificate(tmp_path), {"9": (0, 0), "2": (10, 0), "3": (0, 10), "4": (5, 5)})


def test_a_film_certificate_without_marks_is_refused_by_read_camera(tmp_path):
    with pytest.raises(InputError, match="film camera's certificate.*fiducial marks"):
        orient(GcpSet([], None), _certificate(tmp_path))


def test_the_scan_is_resampled_into_film_pixels(tmp_path):
    matrix = _scan_to_film(angle_deg=1.2, offset=(-2.5, 2.0))
    marks_mm = {"1": (-2.0, 1.5), "2": (2.0, 1.5), "3": (2.0, -1.5), "4": (-2.0, -1.5)}
    certificate = tmp_path / "small.json"
    certificate.write_text(json.dumps({"focal_mm": 10.0, "fiducials_mm": {k: list(v) for k, v in marks_mm.items()}}))
    scan_marks = _film_to_scan(matrix, np.array(list(marks_mm.values())))
    _, _, interior = to_film(GcpSet([], None), certificate, dict(zip(marks_mm, map(tuple, scan_marks))))
    scan = tmp_path / "scan.tif"
    rows, cols = np.mgrid[0:260, 0:260]
    with rasterio.open(scan, "w", driver="GTiff", width=260, height=260, count=1, dtype="float32") as dataset:
        dataset.write((cols + 0.5 + 1000.0 * (rows + 0.5)).astype("float32")[None])  # linear: bilinear is exact
    output = film_image(scan, interior, tmp_path / "film.tif")
    with rasterio.open(output) as dataset:
        values = dataset.read(1)
    film_to_scan = np.linalg.inv(np.array(interior["scan_to_film_px"]))
    for u, v in ((20, 30), (100, 90), (150, 40)):
        col, row, w = film_to_scan @ [u + 0.5, v + 0.5, 1.0]
        assert values[v, u] == pytest.approx(col / w + 1000.0 * row / w, abs=0.05)
    assert not [p for p in tmp_path.iterdir() if ".tmp" in p.name]
    # An 8-bit scan: the interpolated values are rounded to the nearest level, not truncated (which would
    # darken the film photo by half a level on average).
    byte_scan = tmp_path / "scan8.tif"
    with rasterio.open(byte_scan, "w", driver="GTiff", width=260, height=260, count=1, dtype="uint8") as dataset:
        dataset.write(np.minimum(cols, 255).astype("uint8")[None])  # the value at x = col + 0.5 is col
    with rasterio.open(film_image(byte_scan, interior, tmp_path / "film8.tif")) as dataset:
        levels = dataset.read(1).astype(float)
    film_v, film_u = np.mgrid[0:levels.shape[0], 0:levels.shape[1]]
    col, row, w = film_to_scan @ np.stack([film_u.ravel() + 0.5, film_v.ravel() + 0.5, np.ones(film_u.size)])
    col, row = col / w, row / w
    inside = (col > 2) & (col < 250) & (row > 2) & (row < 258)
    difference = levels.ravel()[inside] - (col[inside] - 0.5)
    assert inside.sum() > 10_000
    assert np.abs(difference).max() <= 0.5 + 1e-6 and abs(difference.mean()) < 0.05


def test_a_batch_of_scans_takes_each_its_own_marks(tmp_path):
    from resection.core import orient_batch

    rng = np.random.default_rng(5)
    rows, points, positions = ["image,mark,col,row"], [], {}
    for scan, angle in (("scan1.tif", 0.4), ("scan2.tif", -0.9)):
        matrix = _scan_to_film(angle_deg=angle)
        gcps, position, _ = _scene(rng, matrix)
        points += [p.__class__(**{**p.__dict__, "image": scan}) for p in gcps.points]
        positions[scan] = position
        rows += [f"{scan},{mark},{col},{row}" for mark, (col, row) in _marks(rng, matrix).items()]
    marks = tmp_path / "marks.csv"
    marks.write_text("\n".join(rows) + "\n")
    batch = orient_batch(GcpSet(points, None), str(_certificate(tmp_path)), fiducials=str(marks), pixel_sigma_px=0.5)
    assert [o.image for o in batch.succeeded] == ["scan1.tif", "scan2.tif"]
    for outcome in batch.succeeded:
        position = np.array([outcome.report["position"][k] for k in "xyz"])
        assert np.linalg.norm(position - positions[outcome.image]) < 1.0
        assert len(outcome.report["interior"]["marks"]) == 8
    # The same marks without their photo names would give both scans the same pixels: refused before any scan.
    unnamed = tmp_path / "unnamed.csv"
    unnamed.write_text("mark,col,row\n" + "\n".join(r.split(",", 1)[1] for r in rows[1:9]) + "\n")
    with pytest.raises(InputError, match=r"unnamed.csv name no photo, but 2 scans are to be oriented"):
        orient_batch(GcpSet(points, None), str(_certificate(tmp_path)), fiducials=str(unnamed), pixel_sigma_px=0.5)


# --- the marks from a layer or a CSV, checked alike ---------------------------------------------------------

def test_marks_digitised_on_the_scan_in_qgis_are_pixels_with_rows_down():
    from resection.core.io.fiducials import fiducial_marks

    rows = [{"mark": 1, "points": [(38.2, -40.5)], "where": "feature 1"},
            {"mark": 2.0, "points": [(461.0, -37.25)], "where": "feature 2"},
            {"mark": " 3 ", "points": [(463.5, -460.0)], "where": "feature 3"}]
    marks = fiducial_marks(rows, source="layer 'marks'", frame="qgis")
    # A QGIS integer or real field gives 1 and 2.0: the certificate's names are '1' and '2'.
    assert marks.for_photo() == {"1": (38.2, 40.5), "2": (461.0, 37.25), "3": (463.5, 460.0)}
    assert marks.source == "layer 'marks'" and [m.where for m in marks.measured] == ["feature 1", "feature 2", "feature 3"]


@pytest.mark.parametrize("rows, frame, message", [
    ([{"mark": "1", "points": [(10.0, 5.0)], "where": "feature 3"}], "qgis",
     r"layer 'marks', feature 3 \(fiducial mark '1'\) lies at y = 5, above the scan.*\(column, -row\)"),
    ([{"mark": "1", "points": [(10.0, -5.0), (12.0, -5.0)], "where": "feature 3"}], "qgis",
     r"feature 3 \(fiducial mark '1'\) has 2 points: give each mark one point"),
    ([{"mark": "1", "points": [], "where": "feature 3"}], "qgis", r"feature 3 \(fiducial mark '1'\) has no point"),
    ([{"mark": None, "points": [(10.0, -5.0)], "where": "feature 4"}], "qgis",
     r"layer 'marks', feature 4: the fiducial mark has no name"),
    ([{"mark": "1", "col": 10.0, "row": -5.0, "where": "feature 2"}], "pixels",
     r"feature 2 \(fiducial mark '1'\) is at column 10, row -5, off the scan.*at y = -r: negate such rows"),
    ([{"mark": "1", "col": "ten", "row": 5.0, "where": "feature 2"}], "pixels",
     r"feature 2 \(fiducial mark '1'\): its column must be a number of scan pixels, got 'ten'"),
    ([{"mark": "1", "points": [(10.0, -5.0)], "where": "feature 1", "image": "a.tif"},
      {"mark": "1", "points": [(12.0, -5.0)], "where": "feature 2", "image": "A.TIF"}], "qgis",
     r"feature 2 \(fiducial mark '1'\) is given twice for photo 'A.TIF': at feature 1 and at feature 2"),
    ([{"mark": "1", "points": [(10.0, -5.0)], "where": "feature 1", "image": "a.tif"},
      {"mark": "2", "points": [(12.0, -5.0)], "where": "feature 2"}], "qgis",
     r"feature 2 \(fiducial mark '2'\) names no photo while other marks do"),
    ([], "qgis", r"layer 'marks' holds no fiducial marks"),
])
def test_a_bad_mark_of_a_layer_is_refused_naming_the_feature(rows, frame, message):
    from resection.core.io.fiducials import fiducial_marks

    with pytest.raises(InputError, match=message):
        fiducial_marks(rows, source="layer 'marks'", frame=frame)


def test_a_mark_given_twice_in_a_csv_is_refused_with_both_lines(tmp_path):
    marks = tmp_path / "marks.csv"
    marks.write_text("mark,col,row\n1,10,20\n2,900,22\n# a comment\n1,11,20\n")
    with pytest.raises(InputError, match=r"marks.csv, line 5 \(fiducial mark '1'\) is given twice: at line 2 and at line 5"):
        read_fiducials(marks)


def test_the_fit_names_the_line_of_the_culprit_mark(tmp_path):
    rng = np.random.default_rng(6)
    matrix = _scan_to_film()
    marks = _marks(rng, matrix)
    marks["6"] = (marks["6"][0] + 6.0, marks["6"][1])
    csv_path = tmp_path / "marks.csv"
    csv_path.write_text("mark,col,row\n" + "".join(f"{k},{c},{r}\n" for k, (c, r) in marks.items()))
    with pytest.raises(InputError, match=r"Fiducial mark '6' \(marks.csv, line 7\) is .* off the affine fit"):
        to_film(GcpSet([], None), _certificate(tmp_path), csv_path)
    csv_path.write_text("mark,col,row\n1,0,0\n2,10,0\n3,0,10\nX9,5,5\n")
    with pytest.raises(InputError, match=r"'X9' \(marks.csv, line 5\) are not on the camera's certificate"):
        to_film(GcpSet([], None), _certificate(tmp_path), csv_path)


def test_the_marks_of_several_scans_are_taken_by_photo(tmp_path):
    from resection.core.io.fiducials import read_fiducial_marks

    csv_path = tmp_path / "marks.csv"
    csv_path.write_text("photo,mark,col,row\nscan1.tif,1,10,20\nscan2.tif,1,11,21\n")
    marks = read_fiducial_marks(csv_path)
    assert marks.images == ["scan1.tif", "scan2.tif"]
    assert marks.for_photo("SCAN2") == {"1": (11.0, 21.0)}
    with pytest.raises(InputError, match=r"marks of 2 scans \('scan1.tif', 'scan2.tif'\): say which photo"):
        marks.for_photo()
    marks.require_photo_names(["scan1.tif", "scan2.tif"])  # they name their photos
    unnamed = read_fiducial_marks({"1": (10, 20), "2": (30, 40)})
    unnamed.require_photo_names(["scan1.tif"])  # one scan: its marks need no photo name
    with pytest.raises(InputError, match="name no photo, but 2 scans are to be oriented"):
        unnamed.require_photo_names(["scan1.tif", "scan2.tif"])


def test_a_camera_in_pixels_is_refused_where_the_certificate_is_needed(tmp_path):
    from resection.core import Camera

    gcps, _, _ = _scene(np.random.default_rng(8), _scan_to_film())
    with pytest.raises(InputError, match="film camera's certificate.*not a camera in pixels"):
        orient(gcps, Camera(11000, 11000, 7000.0), fiducials=_marks(np.random.default_rng(8), _scan_to_film()))


# --- the film-pixel grid, before and after orienting ---------------------------------------------------------

def test_the_film_grid_from_the_marks_alone_is_the_orientations(tmp_path):
    from resection.core.io.fiducials import film_interior, read_interior
    from resection.core.io.json_text import to_json

    rng = np.random.default_rng(9)
    matrix = _scan_to_film()
    gcps, _, _ = _scene(rng, matrix)
    marks = _marks(rng, matrix)
    report = orient(gcps, _certificate(tmp_path), fiducials=marks, pixel_sigma_px=0.5).to_dict()
    camera, interior = film_interior(_certificate(tmp_path), marks)
    assert interior["scan_to_film_px"] == report["interior"]["scan_to_film_px"]
    assert (camera.width, camera.height, camera.focal_px, camera.cx, camera.cy) == pytest.approx(
        tuple(report["camera"][k] for k in ("width", "height", "focal_px", "cx", "cy")))
    path = tmp_path / "report.json"
    path.write_text(to_json(report))
    assert read_interior(path, image="scan.tif")["scan_to_film_px"] == report["interior"]["scan_to_film_px"]
    assert read_interior(path, image="scan.tif")["warnings"] == []
    assert "is the report of photo 'scan.tif', not of 'other.tif'" in read_interior(path, image="other.tif")["warnings"][0]
    report.pop("interior")
    path.write_text(to_json(report))
    with pytest.raises(InputError, match="report.json holds no interior orientation: it is not the report of a film scan"):
        read_interior(path)


def test_every_product_of_a_scan_oriented_with_fiducials_lands_where_the_scan_shows_it(tmp_path):
    """The chain a user runs: orient the scan's GCPs with its marks, resample the scan into film pixels, then
    the orthophoto, monoplotting and the sidecars of that photo, each checked against the scan's own pixels."""
    from film_scans import GROUND_HEIGHT, POSITION, UTM, film_scan, ground_grid, scan_value
    from resection.core import ground_to_image, image_to_ground, orthorectify, read_orientation, write_sidecars
    from resection.core.io.json_text import to_json

    scene = film_scan(tmp_path, np.random.default_rng(10))
    result = orient(str(scene.gcp_csv), str(scene.certificate), crs=UTM, fiducials=scene.marks, pixel_sigma_px=0.05)
    report = result.to_dict()
    assert np.linalg.norm(result.position - POSITION) < 4 * np.linalg.norm(result.std[:3])
    (tmp_path / "scan.json").write_text(to_json(report))
    film = film_image(scene.scan, report["interior"], tmp_path / "film.tif")
    orientation = read_orientation(tmp_path / "scan.json")
    assert "scan.json orients a film scan in film pixels" in orientation.notes[0]
    with rasterio.open(film) as dataset:
        assert (dataset.width, dataset.height) == (orientation.camera.width, orientation.camera.height)

    # Ground points below the camera, in film pixels through the report's transform from their true scan pixels.
    ground = ground_grid()
    scan_px = scene.scan_px(ground)
    homogeneous = np.column_stack([scan_px, np.ones(len(scan_px))]) @ np.array(report["interior"]["scan_to_film_px"]).T
    film_px = homogeneous[:, :2] / homogeneous[:, 2:3]
    on_map = image_to_ground(orientation, film_px, height=GROUND_HEIGHT)
    gsd_m = 0.5 / 152.817 * 1500.0  # a scan pixel on the ground
    assert np.abs(on_map.map_xyz[:, :2] - ground[:, :2]).max() < 0.1 * gsd_m
    assert np.abs(ground_to_image(orientation, ground).pixel_xy - film_px).max() < 0.1

    ortho = orthorectify(film, orientation, tmp_path / "ortho.tif", dem=scene.dem)
    with rasterio.open(ortho.path) as dataset:
        values, transform = dataset.read(1, masked=True), dataset.transform
    rows, cols = rasterio.transform.rowcol(transform, ground[:, 0], ground[:, 1])
    centres = np.column_stack(list(rasterio.transform.xy(transform, rows, cols)) + [np.full(len(rows), GROUND_HEIGHT)])
    assert not np.ma.getmaskarray(values[rows, cols]).any()
    # The orthophoto's value is the scan's at the ground point's true scan pixel (to 0.05 scan px).
    assert np.abs(values[rows, cols] - scan_value(scene.scan_px(centres))).max() < 0.05 * 3.6

    sidecars = write_sidecars(film, orientation, dem=scene.dem)
    assert sidecars.gcp_count > 0 and sidecars.written.get("aux_xml")


def test_a_scan_the_marks_cannot_lie_on_is_refused_and_a_cancel_leaves_nothing(tmp_path):
    from film_scans import film_scan
    from resection.core import CancelledError
    from resection.core.io.fiducials import film_interior

    scene = film_scan(tmp_path, np.random.default_rng(11))
    _, interior = film_interior(scene.certificate, scene.marks)
    small = tmp_path / "half.tif"
    with rasterio.open(small, "w", driver="GTiff", width=250, height=250, count=1, dtype="uint8") as dataset:
        dataset.write(np.zeros((1, 250, 250), dtype="uint8"))
    with pytest.raises(InputError, match=r"half.tif is 250 x 250 px, but fiducial mark '2' was measured at column 4"):
        film_image(small, interior, tmp_path / "film.tif")
    fractions = []
    with pytest.raises(CancelledError):
        film_image(scene.scan, interior, tmp_path / "film.tif", progress=fractions.append,
                   cancel=lambda: len(fractions) >= 1)
    assert fractions == [256 / 460]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dem.tif", "gcps.csv", "half.tif", "rc10.json", "scan.tif"]
    fractions.clear()
    film_image(scene.scan, interior, tmp_path / "film.tif", progress=fractions.append)
    assert fractions == [256 / 460, 1.0]


def test_the_html_report_shows_each_marks_residual(tmp_path):
    from resection.core.products.html_report import render

    rng = np.random.default_rng(12)
    matrix = _scan_to_film()
    gcps, _, _ = _scene(rng, matrix)
    report = orient(gcps, _certificate(tmp_path), fiducials=_marks(rng, matrix), pixel_sigma_px=0.5).to_dict()
    page = render(report)
    assert "Interior orientation of the film scan" in page
    for mark in report["interior"]["marks"]:
        length = np.hypot(*mark["residual_um"])
        assert (f"<tr><td>{mark['mark']}</td><td>{mark['col']:.2f}</td><td>{mark['row']:.2f}</td>"
                f"<td>{mark['x_mm']:.3f}</td><td>{mark['y_mm']:.3f}</td><td>{mark['residual_um'][0]:.2f}</td>"
                f"<td>{mark['residual_um'][1]:.2f}</td><td>{length:.2f}</td><td>{mark['residual_px']:.3f}</td></tr>") in page
    assert f"<tr><td>RMSE of the marks [µm]</td><td>{report['interior']['rmse_um']:.2f}</td></tr>" in page
    report.pop("interior")
    assert "Interior orientation" not in render(report)
