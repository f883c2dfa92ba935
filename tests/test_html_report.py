"""The HTML report a person reads: its camera table and its residual plot, from the bundled photo IMG_5352
(HV11 listed twice, one copy 642 px off)."""

import copy
import math
import re

import pytest

from data_paths import SAMPLE_CAMERA, SAMPLE_GCPS
from resection.core import orient, read_camera, read_gcps
from resection.core.products.html_report import render

ARROW = re.compile(
    r'<circle cx="([\d.]+)" cy="([\d.]+)" r="3" fill="(#\w+)"/>\s*'
    r'<line x1="[\d.]+" y1="[\d.]+" x2="([\d.]+)" y2="([\d.]+)" stroke="#\w+" stroke-width="[\d.]+" '
    r'stroke-dasharray="([^"]+)"[^>]*/>\s*<text[^>]*>([^<]*)</text>')
BLUNDER_COLOUR = "#b3261e"


@pytest.fixture(scope="module")
def report():
    result = orient(read_gcps(SAMPLE_GCPS, image="IMG_5352.JPG"), read_camera(SAMPLE_CAMERA), image="IMG_5352.JPG")
    return result.to_dict()


def arrows(page):
    """(start x, start y, end x, end y, dashed, label, colour) of every arrow of the residual plot."""
    return [(float(x), float(y), float(x2), float(y2), dash != "none", label, colour)
            for x, y, colour, x2, y2, dash, label in ARROW.findall(page)]


def plot_factor(page):
    """Plot units per photo pixel, from the frame's rectangle (4000 px wide)."""
    width = float(re.search(r'<rect x="[\d.]+" y="[\d.]+" width="([\d.]+)"', page).group(1))
    return width / 4000.0


def test_the_camera_table_names_its_rows_with_their_units(report):
    page = render(report)
    camera = page[page.index("<h2>Camera</h2>"):]
    assert "<tr><td>focal length [px]</td><td>2904.0000</td></tr>" in camera
    assert "<tr><td>photo width [px]</td><td>4000.0000</td></tr>" in camera
    assert "<td>principal point column cx [px]</td>" in camera and "<td>radial distortion k1</td>" in camera
    for key in report["camera"]:
        assert f"<td>{key}</td>" not in camera, key


def test_a_blunder_inside_the_frame_is_drawn_at_its_true_length_and_labelled_with_it(report):
    page = render(report)
    factor = plot_factor(page)
    hv11 = max((g for g in report["gcps"] if g["id"] == "HV11"), key=lambda g: math.hypot(*g["residual_px"]))
    true_px = math.hypot(*hv11["residual_px"])
    (x, y, x2, y2, dashed, label, _), = [a for a in arrows(page) if a[6] == BLUNDER_COLOUR]
    assert label == f"HV11 ({true_px:.0f} px)" and not dashed
    assert math.hypot(x2 - x, y2 - y) == pytest.approx(true_px * factor, abs=0.2)


def test_a_blunder_that_would_leave_the_frame_is_cut_at_its_edge_and_dashed_and_the_caption_says_so(report):
    report = copy.deepcopy(report)
    report["gcps"].append({"id": "EDGE", "col": 3900.0, "row": 1500.0, "x": 0.0, "y": 0.0, "z": 0.0,
                           "residual_px": [800.0, 0.0], "inlier": False})
    page = render(report)
    factor = plot_factor(page)
    frame_right = float(re.search(r'<rect x="([\d.]+)" y="[\d.]+" width="([\d.]+)"', page).group(1)) + 4000 * factor
    (x, y, x2, y2, dashed, label, _), = [a for a in arrows(page) if a[5].startswith("EDGE")]
    assert label == "EDGE (800 px)" and dashed
    assert x2 == pytest.approx(frame_right, abs=0.2) and y2 == pytest.approx(y, abs=0.1)
    assert x2 - x == pytest.approx(100 * factor, abs=0.2)  # 100 px to the edge of the 800
    # its label ends at the point, inside the picture
    label = re.search(r'<text x="([\d.]+)" y="[\d.]+" font-size="10" text-anchor="(\w+)"[^>]*>EDGE', page)
    assert label.group(2) == "end" and float(label.group(1)) < x
    assert "at their true length" not in page
    assert "cut at its edge and dashed" in page and "labelled\nwith their true length" in page


def test_inlier_arrows_are_their_residuals_exaggerated_by_the_stated_scale(report):
    page = render(report)
    factor = plot_factor(page)
    scale = float(re.search(r"exaggerated (\d+) times", page).group(1))
    drawn = [a for a in arrows(page) if a[6] != BLUNDER_COLOUR and not a[4]]
    assert len(drawn) == report["n_inliers"] == sum(g["inlier"] for g in report["gcps"])
    for x, y, x2, y2, _, label, _ in drawn:
        gcp = next(g for g in report["gcps"] if g["inlier"] and g["id"] == label)
        assert math.hypot(x2 - x, y2 - y) == pytest.approx(math.hypot(*gcp["residual_px"]) * scale * factor, abs=0.2)


def test_the_templates_fill_as_string_template_does():
    from string import Template

    from resection.core.products.html_report import FilledTemplate, load_templates

    text = "a {brace} $name, ${other}s cost $$5 }{ $name"
    values = {"name": "x{0}", "other": "y", "unused": 1}
    assert FilledTemplate(text).substitute(**values) == Template(text).substitute(**values) == \
        "a {brace} x{0}, ys cost $5 }{ x{0}"
    with pytest.raises(KeyError):
        FilledTemplate(text).substitute(name="x")
    page, blocks = load_templates()
    assert "gcp_row" in blocks and "$" not in page._pattern.replace("$$", "")
