"""The HTML report a person reads in the Processing results viewer, filled from the core's report dict.

The page and every repeated piece (table rows, SVG arrows, ticks) are templates kept as data in
``resources/report/report.html``: the page, followed by ``<!-- block NAME -->...<!-- end NAME -->``
pieces; this module only computes coordinates and fills them. The templates are written in
:class:`string.Template`'s syntax (``$name``, ``${name}``, ``$$``) and filled by :class:`FilledTemplate`,
which turns each into a ``str.format`` pattern once when the file is read (a report has a hundred rows).
The core writes it beside the JSON report (orientimage, orientbatch, and Python scripts alike).
"""

import html
import math
import re
from pathlib import Path
from string import Template

from .residual_vectors import round_down_125

TEMPLATE_PATH = Path(__file__).resolve().parents[2] / "resources" / "report" / "report.html"
_BLOCK = re.compile(r"<!-- block (\w+) -->\n?(.*?)<!-- end \1 -->\n?", re.DOTALL)

INLIER_COLOUR = "#1f5fa8"
BLUNDER_COLOUR = "#b3261e"
# The camera table's rows: the report's camera keys named, with their units (others shown by their key).
CAMERA_LABELS = {
    "name": "camera", "width": "photo width [px]", "height": "photo height [px]",
    "focal_px": "focal length [px]", "focal_y_px": "focal length along the rows [px]",
    "cx": "principal point column cx [px]", "cy": "principal point row cy [px]",
    "k1": "radial distortion k1", "k2": "radial distortion k2", "k3": "radial distortion k3",
    "p1": "tangential distortion p1", "p2": "tangential distortion p2",
}


class FilledTemplate:
    """A :class:`string.Template` text filled by ``str.format_map``: ``substitute(**values)`` gives what
    ``Template(text).substitute(**values)`` gives (a missing name raises KeyError), at a fraction of the cost."""

    def __init__(self, text):
        self.template = text
        pieces, positional, last = [], [], 0
        self.names = []  # the placeholders' names, in the order of their first use
        for match in Template.pattern.finditer(text):
            escaped, named, braced, invalid = match.group("escaped", "named", "braced", "invalid")
            if invalid is not None:
                raise ValueError(f"Invalid placeholder in the report template: {text[match.start():match.start() + 20]!r}")
            literal = text[last:match.start()].replace("{", "{{").replace("}", "}}")
            pieces.append(literal)
            positional.append(literal)
            if escaped is not None:
                pieces.append("$")
                positional.append("$")
            else:
                name = named or braced
                if name not in self.names:
                    self.names.append(name)
                pieces.append("{" + name + "}")
                positional.append("{" + str(self.names.index(name)) + "}")
            last = match.end()
        tail = text[last:].replace("{", "{{").replace("}", "}}")
        self._pattern = "".join(pieces) + tail
        self._positional = "".join(positional) + tail

    def substitute(self, **values):
        return self._pattern.format_map(values)

    def fill_rows(self, columns):
        """The template filled once per row of ``columns`` ({name: list of values, one per row}): what
        ``substitute`` gives for each row, without a mapping per row."""
        return list(map(self._positional.format, *(columns[name] for name in self.names)))


def load_templates(path=TEMPLATE_PATH):
    """``(page, {block name: FilledTemplate})`` from the template file."""
    text = Path(path).read_text(encoding="utf-8")
    blocks = {name: FilledTemplate(body) for name, body in _BLOCK.findall(text)}
    return FilledTemplate(_BLOCK.sub("", text)), blocks


_CACHED = {}


def cached_templates(path=TEMPLATE_PATH):
    """:func:`load_templates` of ``path``, read once per process (a batch's workers fill thousands of pages)."""
    key = str(path)
    if key not in _CACHED:
        _CACHED[key] = load_templates(path)
    return _CACHED[key]


def _fmt(value, digits=3):
    if type(value) is float:  # the common case, directly (``value - value`` is 0 for a finite value only)
        return f"{value:.{digits}f}" if value - value == 0.0 else "–"
    if value is None:
        return "–"
    try:
        value = float(value)
    except (TypeError, ValueError):
        return html.escape(str(value))
    return f"{value:.{digits}f}" if math.isfinite(value) else "–"


# Escaped texts, kept (a batch's reports repeat their GCP ids, decisions and labels).
_ESCAPED = {}


def _esc(value):
    text = value if type(value) is str else str(value if value is not None else "")
    escaped = _ESCAPED.get(text)
    if escaped is None:
        if len(_ESCAPED) > 65536:
            _ESCAPED.clear()
        escaped = _ESCAPED[text] = html.escape(text)
    return escaped


def render(report, templates=None):
    """The HTML text of the report of one photo."""
    page, blocks = templates or load_templates()
    position, opk = report["position"], report["opk_deg"]
    std = report.get("std") or {}
    horizontal_unit, height_unit = _position_units(report.get("crs"))
    rows = []
    for name, value, deviation, unit, digits in (
        ("X", position["x"], std.get("x"), horizontal_unit, 3),
        ("Y", position["y"], std.get("y"), horizontal_unit, 3),
        ("Z", position["z"], std.get("z"), height_unit, 3),
        ("omega", opk["omega"], std.get("omega"), "deg", 4),
        ("phi", opk["phi"], std.get("phi"), "deg", 4),
        ("kappa", opk["kappa"], std.get("kappa"), "deg", 4),
    ):
        rows.append(blocks["parameter_row"].substitute(
            name=name, value=_fmt(value, digits), std=_fmt(deviation, digits), unit=unit))
    geographic = report.get("geographic") or {}
    if geographic:
        rows.append(blocks["parameter_row"].substitute(
            name="longitude, latitude", value=f"{_fmt(geographic.get('lon'), 7)}, {_fmt(geographic.get('lat'), 7)}",
            std="", unit="deg"))
        rows.append(blocks["parameter_row"].substitute(
            name="ellipsoidal height", value=_fmt(geographic.get("height"), 3), std="", unit="m"))
    gcps = report.get("gcps", [])
    n_blunders = sum(1 for g in gcps if not g.get("inlier", True))
    statistics = report.get("statistics") or {}
    global_test = statistics.get("global_test") or {}
    bounds = global_test.get("bounds") or [None, None]
    fit = [
        ("RMSE of the inliers [px]", _fmt(report.get("rmse_px"))),
        ("sigma0 [px]", _fmt(report.get("sigma0_px"))),
        ("a-priori pixel sigma [px]", _fmt(statistics.get("pixel_sigma_px"))),
        ("variance factor (dof)", f"{_fmt(statistics.get('variance_factor'))} ({statistics.get('dof', '–')})"),
        (f"global test at {_fmt(100 * global_test['confidence'], 0) if global_test.get('confidence') else '–'} %",
         f"bounds {_fmt(bounds[0])} - {_fmt(bounds[1])}: {_esc(global_test.get('verdict', '–'))}"),
        ("GCPs / inliers / blunders", f"{report.get('n_gcps', len(gcps))} / {report.get('n_inliers', '–')} / {n_blunders}"),
        ("method", _esc(report.get("method", ""))),
    ]
    fit_rows = "".join(blocks["plain_row"].substitute(name=n, value=v) for n, v in fit)
    warnings = report.get("warnings") or []
    if warnings:
        items = "".join(blocks["warning_item"].substitute(text=_esc(w)) for w in warnings)
        warnings_html = blocks["warnings"].substitute(items=items)
    else:
        warnings_html = blocks["no_warnings"].substitute()
    gcp_rows = _gcp_rows(gcps, blocks["gcp_row"])
    camera_rows = _camera_rows(report.get("camera") or {}, report.get("priors"), blocks)
    residual_plot, scale = residual_svg(report, blocks)
    opk_enu = report.get("opk_enu_deg") or {}
    image = report.get("image") or "photo"
    return page.substitute(
        title=_esc(f"Resection of {image}"),
        subtitle=_esc(f"{len(gcps)} GCPs, {report.get('n_inliers', '–')} used; RMSE {_fmt(report.get('rmse_px'), 2)} px"),
        parameter_rows="".join(rows),
        crs_name=_esc(_crs_name(report.get("crs"))),
        opk_enu=_esc(", ".join(f"{k} {_fmt(opk_enu.get(k), 4)}" for k in ("omega", "phi", "kappa")) if opk_enu else "–"),
        covariance_basis=_esc(_basis_text(statistics, report.get("sigma0_px"))),
        attitude_axes=_esc(_attitude_text(statistics.get("attitude_std_camera_axes_deg"))),
        blunder_level=_esc(f"family-wise level {_fmt(100 * statistics['blunder_test']['alpha'], 1)} %"
                           if statistics.get("blunder_test") else "–"),
        check_points=_check_points_html(report.get("check_points"), blocks),
        fit_rows=fit_rows,
        warnings=warnings_html,
        residual_scale=_fmt(scale, 0),
        residual_plot=residual_plot,
        history_plot=history_svg(report.get("history") or [], blocks),
        gcp_rows="".join(gcp_rows),
        camera_rows=camera_rows,
        interior=_interior_html(report.get("interior"), blocks),
        software=_esc(_software_text(report.get("software"))),
    )


def _formatted(values, digits=3):
    """:func:`_fmt` of a column of values."""
    spec = f"{{:.{digits}f}}".format
    return [spec(v) if type(v) is float and v - v == 0.0 else _fmt(v, digits) for v in values]


def _gcp_rows(gcps, row):
    """The GCP table's rows (the template ``row`` filled per GCP), each column formatted at once."""
    if not gcps:
        return []
    nan_pair, none_pair = [float("nan")] * 2, [None, None]
    residual = [(g.get("residual_px") or nan_pair)[:2] for g in gcps]
    dx, dy = [r[0] for r in residual], [r[1] for r in residual]
    inlier = [g.get("inlier", True) for g in gcps]
    ground = [g.get("residual_ground_m") or none_pair for g in gcps]
    standardised = [g.get("standardised_residual") or none_pair for g in gcps]
    columns = dict(
        css=["" if ok else "blunder" for ok in inlier], id=[_esc(g["id"]) for g in gcps],
        col=_formatted([g["col"] for g in gcps], 1), row=_formatted([g["row"] for g in gcps], 1),
        x=_formatted([g["x"] for g in gcps]), y=_formatted([g["y"] for g in gcps]),
        z=_formatted([g.get("z") for g in gcps]), dx=_formatted(dx, 2), dy=_formatted(dy, 2),
        length=_formatted([math.hypot(a, b) for a, b in zip(dx, dy)], 2),
        ground=[f"{a}, {b}" for a, b in zip(_formatted([v[0] for v in ground]), _formatted([v[1] for v in ground]))],
        redundancy=_formatted([g.get("redundancy") for g in gcps], 2),
        standardised=[f"{a}, {b}" for a, b in zip(_formatted([v[0] for v in standardised], 2),
                                                   _formatted([v[1] for v in standardised], 2))],
        test=[f"{a} / {b}" for a, b in zip(_formatted([g.get("test_value") for g in gcps], 2),
                                          _formatted([g.get("critical_value") for g in gcps], 2))],
        used=[_esc(g.get("decision") or ("inlier" if ok else "blunder")) for g, ok in zip(gcps, inlier)],
    )
    return row.fill_rows(columns)


def _camera_rows(camera, priors, blocks):
    """The camera's parameters (an estimated one with its standard deviation), how it was estimated, and the
    priors' misfit."""
    std = camera.get("std") or {}
    rows = []
    for key, value in camera.items():
        if isinstance(value, (dict, list)) or key in ("model", "start"):
            continue
        text = _fmt(value, 4) if not isinstance(value, str) else _esc(value)
        if key in std:
            text += f" ± {_fmt(std[key], 4)} (estimated)"
        rows.append(blocks["plain_row"].substitute(name=_esc(camera_label(key)), value=text))
    if camera.get("estimated"):
        rows.append(blocks["plain_row"].substitute(name="calibration", value=_esc(
            f"{camera.get('model')}, from the GCPs; start: {camera.get('start')}")))
        selection = camera.get("selection")
        if selection:
            rows.append(blocks["plain_row"].substitute(name="model chosen", value=_esc(
                f"{selection['chosen']} by {selection['criterion']}: {selection['why']}")))
        for name, value in (camera.get("correlations") or {}).items():
            rows.append(blocks["plain_row"].substitute(name=_esc(f"correlation {name}"), value=_fmt(value, 3)))
        if camera.get("shared"):
            rows.append(blocks["plain_row"].substitute(name="shared", value=_esc(
                f"one camera for {camera['shared']['photos']} photos ({camera['shared']['gcps']} GCPs)")))
    for kind in ("position", "attitude"):
        prior = (priors or {}).get(kind)
        if prior and prior.get("text"):
            rows.append(blocks["plain_row"].substitute(name=_esc(f"prior {kind}"), value=_esc(prior["text"])))
    return "".join(rows)


def camera_label(key):
    """A camera block key as a person reads it, with its unit: 'focal length [px]' for ``focal_px``."""
    return CAMERA_LABELS.get(key, key.replace("_", " "))


def _basis_text(statistics, sigma0):
    basis = statistics.get("covariance_basis")
    if basis == "a priori":
        return f"from the a-priori sigmas (the global test passes; sigma0 = {_fmt(sigma0)} px)"
    return f"scaled by the variance factor (sigma0 = {_fmt(sigma0)} px)"


def _attitude_text(axes):
    if not axes:
        return "–"
    return ", ".join(f"{name.replace('_', ' ')} {_fmt(axes.get(name), 4)} deg" for name in ("x_right", "y_down", "z_forward"))


def _check_points_html(checks, blocks):
    """The check points' errors and their ASPRS RMSEs, or a line saying there were none."""
    if not checks:
        return blocks["no_check_points"].substitute()
    rows = "".join(blocks["check_row"].substitute(
        id=_esc(p["id"]), x=_fmt(p.get("x")), y=_fmt(p.get("y")), z=_fmt(p.get("z")), dx=_fmt(p.get("dx")),
        dy=_fmt(p.get("dy")), dz=_fmt(p.get("dz")),
        pixel=", ".join(_fmt(v, 2) for v in (p.get("residual_px") or [None, None]))) for p in checks["points"])
    return blocks["check_points"].substitute(
        rows=rows, rmse_x=_fmt(checks.get("rmse_x")), rmse_y=_fmt(checks.get("rmse_y")), rmse_h=_fmt(checks.get("rmse_h")),
        rmse_z=_fmt(checks.get("rmse_z")), rmse_px=_fmt(checks.get("rmse_px"), 2), units=_esc(checks.get("units", "")),
        definition=_esc(checks.get("definition", "")))


def _interior_html(interior, blocks):
    """A film scan's interior orientation: the transform, the film pixel, and each fiducial mark's residual;
    nothing for a photo that is no film scan."""
    if not interior:
        return ""
    frame = interior.get("film_frame_mm") or {}
    rows = [
        ("transform (scan pixels to film)", _esc(interior.get("transform"))),
        ("film pixel [µm]", _fmt(1000.0 * interior["film_px_mm"] if interior.get("film_px_mm") else None, 3)),
        ("film frame x, y [mm]", f"{_fmt(frame.get('x_min'))} to {_fmt(frame.get('x_max'))}, "
                                 f"{_fmt(frame.get('y_min'))} to {_fmt(frame.get('y_max'))}"),
        ("RMSE of the marks [µm]", _fmt(interior.get("rmse_um"), 2)),
        ("tolerance per mark [µm]", _fmt(interior.get("tolerance_um"), 1)),
        ("marks measured in", _esc(interior.get("marks_source") or "–")),
    ]
    mark_rows = []
    for mark in interior.get("marks") or []:
        dx, dy = (mark.get("residual_um") or [None, None])[:2]
        length = math.hypot(dx, dy) if dx is not None and dy is not None else None
        mark_rows.append(blocks["interior_mark_row"].substitute(
            mark=_esc(mark.get("mark")), col=_fmt(mark.get("col"), 2), row=_fmt(mark.get("row"), 2),
            x=_fmt(mark.get("x_mm")), y=_fmt(mark.get("y_mm")), dx=_fmt(dx, 2), dy=_fmt(dy, 2),
            length=_fmt(length, 2), length_px=_fmt(mark.get("residual_px"), 3)))
    return blocks["interior"].substitute(
        rows="".join(blocks["plain_row"].substitute(name=n, value=v) for n, v in rows), mark_rows="".join(mark_rows))


def _software_text(software):
    """'Resection 0.1.0' from the report's software entry (a dict, or text from older reports)."""
    if isinstance(software, dict):
        return " ".join(str(software[k]) for k in ("name", "version") if software.get(k))
    return str(software or "")


def _crs_name(crs):
    """The CRS as a person names it: 'WGS 84 / UTM zone 22S (EPSG:32722)'."""
    if not crs:
        return "a local Cartesian frame (no CRS)"
    if isinstance(crs, dict):
        name = crs.get("name") or _crs_name(crs.get("wkt"))
        authority = crs.get("authority")
        return f"{name} ({authority})" if authority and authority not in name else name
    text = str(crs)
    match = re.match(r'\s*\w+\["([^"]+)"', text)  # WKT: its name
    return match.group(1) if match else text


def _position_units(crs):
    """Units of the X/Y and Z rows: the CRS's length unit, degrees (std in metres) for a geographic CRS."""
    wkt = (crs.get("wkt") if isinstance(crs, dict) else crs) or ""
    if re.match(r"\s*GEOG(CRS|CS)\b", wkt) or (re.match(r"\s*COMPOUNDCRS", wkt) and "PROJCRS" not in wkt):
        return "deg (std. dev. m)", "m"
    match = re.search(r'LENGTHUNIT\["([^"]+)"', wkt)
    unit = {"metre": "m", "meter": "m"}.get(match.group(1), match.group(1)) if match else "m"
    return unit, unit


def residual_svg(report, blocks, plot_width=640):
    """The photo frame with one arrow per GCP; returns (svg, exaggeration)."""
    camera = report.get("camera") or {}
    gcps = report.get("gcps", [])
    width = float(camera.get("width") or max([g["col"] for g in gcps] + [1]))
    height = float(camera.get("height") or max([g["row"] for g in gcps] + [1]))
    margin, top = 20.0, 26.0
    factor = (plot_width - 2 * margin) / width
    frame_height = height * factor
    lengths = [math.hypot(*g["residual_px"][:2]) for g in gcps if g.get("inlier", True)]
    longest = max(lengths, default=0.0)
    # the longest inlier arrow spans ~8% of the frame width
    scale = round_down_125(0.08 * width / longest) if longest > 0 else 1.0
    columns = {name: [] for name in ("x", "y", "x2", "y2", "colour", "kind", "dash", "label_x", "label_y", "anchor",
                                     "label")}
    right, bottom = margin + width * factor, top + frame_height
    for g in gcps:
        inlier = g.get("inlier", True)
        x, y = margin + g["col"] * factor, top + g["row"] * factor
        dx, dy = g["residual_px"][:2]
        # Blunders at their true length (they need no exaggeration), shortened along their direction where
        # they would leave the frame, so one wild point does not hide the rest.
        vector_x, vector_y = dx * factor * (scale if inlier else 1.0), dy * factor * (scale if inlier else 1.0)
        shrink = 1.0
        for start, step, low, high in ((x, vector_x, margin, right), (y, vector_y, top, bottom)):
            if step > 0:
                shrink = min(shrink, (high - start) / step)
            elif step < 0:
                shrink = min(shrink, (low - start) / step)
        shrink = max(0.0, shrink)
        label = g["id"] if inlier else f"{g['id']} ({math.hypot(dx, dy):.0f} px)"
        # A label that would run past the picture's right edge (~6 units a character) ends at its point.
        right_side = x + 4 + 6.0 * len(label) > plot_width
        for name, value in (("x", f"{x:.1f}"), ("y", f"{y:.1f}"), ("x2", f"{x + vector_x * shrink:.1f}"),
                            ("y2", f"{y + vector_y * shrink:.1f}"), ("colour", INLIER_COLOUR if inlier else BLUNDER_COLOUR),
                            ("kind", "inlier" if inlier else "blunder"), ("dash", "4 3" if shrink < 1.0 else "none"),
                            ("label_x", f"{x - 4 if right_side else x + 4:.1f}"), ("label_y", f"{y - 4:.1f}"),
                            ("anchor", "end" if right_side else "start"), ("label", _esc(label))):
            columns[name].append(value)
    arrows = blocks["residual_arrow"].fill_rows(columns) if gcps else []
    scale_px = round_down_125(0.2 * width / scale) if scale else 1.0
    bar = scale_px * scale * factor
    frame_bottom = top + frame_height
    svg = blocks["residual_plot"].substitute(
        width=f"{plot_width:.0f}", height=f"{frame_bottom + 36:.0f}",
        frame_x=f"{margin:.1f}", frame_y=f"{top:.1f}", frame_width=f"{width * factor:.1f}",
        frame_height=f"{frame_height:.1f}", frame_right=f"{margin + width * factor:.1f}",
        frame_bottom=f"{frame_bottom:.1f}", centre_x=f"{margin + width * factor / 2:.1f}",
        centre_y=f"{top + frame_height / 2:.1f}", label_y=f"{top - 8:.1f}",
        frame_label=_esc(f"photo frame {width:.0f} x {height:.0f} px (column right, row down)"),
        arrows="".join(arrows),
        scale_x1=f"{margin + width * factor - bar:.1f}", scale_x2=f"{margin + width * factor:.1f}",
        scale_y=f"{frame_bottom + 14:.1f}", scale_text_y=f"{frame_bottom + 30:.1f}",
        scale_label=_esc(f"residual {scale_px:g} px"),
    )
    return svg, scale


def history_svg(history, blocks, width=480, height=260):
    """Mean |F| per iteration, logarithmic y axis, as the paper plots it."""
    values = [float(v) for v in history if v is not None and math.isfinite(float(v)) and float(v) > 0]
    if not values:
        return blocks["no_history"].substitute()
    left, right, top, bottom = 70.0, 16.0, 12.0, 40.0
    plot_width, plot_height = width - left - right, height - top - bottom
    low = math.floor(math.log10(min(values)))
    high = math.ceil(math.log10(max(values)))
    if high == low:
        high = low + 1
    n = len(values)

    def at(i, v):
        x = left + (plot_width * i / (n - 1) if n > 1 else plot_width / 2)
        y = top + plot_height * (high - math.log10(v)) / (high - low)
        return x, y

    points = [at(i, v) for i, v in enumerate(values)]
    ticks = []
    step = max(1, math.ceil((high - low) / 6))
    for decade in range(low, high + 1, step):
        y = top + plot_height * (high - decade) / (high - low)
        ticks.append(blocks["y_tick"].substitute(
            left=f"{left:.1f}", right=f"{left + plot_width:.1f}", y=f"{y:.1f}", text_x=f"{left - 6:.1f}",
            text_y=f"{y + 4:.1f}", label=_esc(f"1e{decade}")))
    x_step = max(1, math.ceil(n / 10))
    for i in range(0, n, x_step):
        x = at(i, values[i])[0]
        ticks.append(blocks["x_tick"].substitute(
            x=f"{x:.1f}", bottom=f"{top + plot_height:.1f}", tick_end=f"{top + plot_height + 5:.1f}",
            text_y=f"{top + plot_height + 17:.1f}", label=str(i)))
    return blocks["history_plot"].substitute(
        width=str(width), height=str(height), left=f"{left:.1f}", top=f"{top:.1f}",
        plot_width=f"{plot_width:.1f}", plot_height=f"{plot_height:.1f}", ticks="".join(ticks),
        points=" ".join(f"{x:.1f},{y:.1f}" for x, y in points),
        markers="".join(blocks["history_marker"].substitute(x=f"{x:.1f}", y=f"{y:.1f}") for x, y in points),
        x_label_x=f"{left + plot_width / 2:.1f}", x_label_y=f"{height - 6:.1f}", y_label_y=f"{top + plot_height / 2:.1f}",
    )
