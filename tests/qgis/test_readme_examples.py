"""The README's examples of "Using it" run as written from the clone's folder: here from a copy of the
checkout (what they write goes to its output/), in the order the README gives them. The shell blocks run in
one bash session, as a user types them one after the other; the QGIS console block under QGIS's Python with
the plugin loaded; the plain Python blocks in one interpreter each, after one another."""

import json
import os
import re
import shutil
import subprocess
import sys

import pytest
from data_paths import REPO_ROOT

BLOCK = re.compile(r"^```(sh|python)\n(.*?)^```", re.M | re.S)
LEFT_OUT = shutil.ignore_patterns(".git", ".venv", "__pycache__", "*.pyc", "output", ".pytest_cache", ".hypothesis",
                                  "bench")


def readme_blocks():
    """(language, text) of the code blocks of the README's "Using it" section, in order."""
    text = (REPO_ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## Using it\n"):text.index("### Precision of the control, and check points")]
    return BLOCK.findall(section)


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    """A copy of the checkout, named resection (so that ``import resection`` there finds the copy)."""
    folder = tmp_path_factory.mktemp("readme") / "resection"
    shutil.copytree(REPO_ROOT, folder, ignore=LEFT_OUT)
    return folder


def run(command, clone, **kwargs):
    environment = dict(os.environ, QT_QPA_PLATFORM="offscreen", PROJ_DATA="/usr/share/proj",
                       PYTHONPATH=str(clone.parent), QGIS_CUSTOM_CONFIG_PATH=str(clone / "output" / "profile"))
    done = subprocess.run(command, cwd=clone, capture_output=True, text=True, env=environment, timeout=900, **kwargs)
    assert done.returncode == 0, (command, done.stdout[-3000:], done.stderr[-3000:])
    return done


def test_the_readme_has_the_examples_this_test_runs():
    kinds = [language for language, _ in readme_blocks()]
    assert kinds == ["sh", "python", "sh", "sh", "python", "python", "python"]


def test_the_shell_examples_run_as_written(clone):
    shell = "\n".join(text for language, text in readme_blocks() if language == "sh")
    run(["bash", "-euo", "pipefail", "-c", shell], clone)
    output = clone / "output"
    report = json.loads((output / "IMG_5352.json").read_text())
    assert report["n_inliers"] == 11 and report["opk_deg"]["kappa"] == pytest.approx(-87.5456, abs=1e-3)
    for name in ("ortho_0101.tif", "strip1_0103_RGB.tif.aux.xml", "strip1_0103_RGB.kml", "pixels_on_map.gpkg",
                 "pixels_on_photo.gpkg"):
        assert (output / "aerial" / name).is_file(), name


def test_the_qgis_console_example_runs_with_the_plugin(clone):
    (console,) = [text for language, text in readme_blocks()[1:2] if language == "python"]
    script = (
        "import sys\nsys.path.append('/usr/share/qgis/python/plugins')\n"
        "from qgis.core import QgsApplication\napp = QgsApplication([], False)\napp.initQgis()\n"
        "from processing.core.Processing import Processing\nProcessing.initialize()\n"
        "import resection\nplugin = resection.classFactory(None)\nplugin.initProcessing()\n" + console)
    done = run([sys.executable, "-c", script], clone)
    x, y, z, omega, phi, kappa = (float(v) for v in done.stdout.split()[-6:])
    assert (x, kappa) == (pytest.approx(658570.6156, abs=1e-3), pytest.approx(-87.5456, abs=1e-3))


# dask's logged record of a worker whose heartbeat met the scheduler already closing, as the README's
# `with Client()` block ends: a race in dask's own shutdown (dask/distributed#7105, #9032), after the batch
# has finished, which the README names; any other traceback fails the test.
LOG_RECORD_START = re.compile(r"^\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d+ - ", re.M)
DASK_SHUTDOWN_RACE = re.compile(r"^\S+ \S+ - distributed\.worker - ERROR - Failed to communicate with scheduler "
                                r"during heartbeat\.")


def without_dask_shutdown_race(stderr):
    """``stderr`` without dask's logged heartbeat failures at shutdown (each record to the next record)."""
    starts = [m.start() for m in LOG_RECORD_START.finditer(stderr)] + [len(stderr)]
    records = [stderr[:starts[0]]] + [stderr[a:b] for a, b in zip(starts, starts[1:])]
    return "".join(record for record in records if not DASK_SHUTDOWN_RACE.match(record))


def test_dask_s_heartbeat_race_at_shutdown_is_the_only_traceback_set_aside():
    race = ("2026-12-15 18:01:02,345 - distributed.worker - ERROR - Failed to communicate with scheduler during "
            "heartbeat.\nTraceback (most recent call last):\n  File \"tcp.py\", line 226, in read\n"
            "tornado.iostream.StreamClosedError: Stream is closed\n")
    other = ("2026-12-15 18:01:02,400 - distributed.worker - ERROR - Compute Failed\nTraceback (most recent call "
             "last):\nValueError: x\n")
    ours = "Traceback (most recent call last):\n  File \"<string>\", line 1\nInputError: y\n"
    assert without_dask_shutdown_race(race) == ""
    assert without_dask_shutdown_race("warning line\n" + race + other) == "warning line\n" + other
    assert without_dask_shutdown_race(ours + race) == ours


def test_the_plain_python_examples_run_in_order(clone):
    for text in [text for language, text in readme_blocks() if language == "python"][1:]:
        done = run([sys.executable, "-c", text], clone)
        assert "Traceback" not in without_dask_shutdown_race(done.stderr)
    assert (clone / "output" / "IMG_5352.json").is_file()
