"""A batch killed midway and rerun into the same report folder gives the same outputs, byte for byte, as a
batch never interrupted; the rerun does not orient again the photos done before."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np

from resection.core.batch import JOURNAL, orient_batch
from synthetic import write_odm_block

RUN = """
import sys
from resection.core import Camera
from resection.core.batch import orient_batch
orient_batch(sys.argv[1], Camera(4000, 3000, 4000.0), report_folder=sys.argv[2], opk_table=sys.argv[3])
"""


def _outputs(folder, table):
    files = {name: (folder / name).read_bytes() for name in sorted(os.listdir(folder)) if name != JOURNAL}
    files["opk.csv"] = table.read_bytes()
    files["opk.prj"] = table.with_suffix(".prj").read_bytes()
    return files


def _journal_photos(folder):
    """Photos the journal lists as finished (whole lines only; a photo finished twice counts twice)."""
    try:
        return (folder / JOURNAL).read_text(encoding="utf-8").count('\n{"image"')
    except OSError:
        return 0


def _run(gcp_file, folder, table):
    """orient_batch in a fresh process (each run sees the same environment, whatever this one has loaded)."""
    return subprocess.Popen([sys.executable, "-c", RUN, str(gcp_file), str(folder), str(table)])


def test_a_killed_batch_rerun_gives_the_outputs_of_an_uninterrupted_one(tmp_path):
    gcp_file = tmp_path / "gcp_list.txt"
    write_odm_block(gcp_file, np.random.default_rng(21), photos=480)
    whole, resumed = tmp_path / "whole", tmp_path / "resumed"
    assert _run(gcp_file, whole, tmp_path / "whole.csv").wait() == 0

    child = _run(gcp_file, resumed, tmp_path / "resumed.csv")
    try:
        deadline = time.monotonic() + 600  # a loaded machine may take minutes to start and orient 100 photos
        while _journal_photos(resumed) < 100 and child.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        assert child.poll() is None, "the batch finished before it could be killed: give it more photos"
        child.send_signal(signal.SIGKILL)
    finally:
        child.wait()
    done_before = _journal_photos(resumed)
    assert 100 <= done_before < 480
    assert not (resumed / "summary.csv").exists()  # killed before the end

    assert _run(gcp_file, resumed, tmp_path / "resumed.csv").wait() == 0
    # The journal lists each photo once per run that finished it: the chunk cut by the kill runs again, no more.
    assert _journal_photos(resumed) - done_before <= 480 - done_before + 64
    assert _journal_photos(resumed) >= 480
    expected = _outputs(whole, tmp_path / "whole.csv")
    got = _outputs(resumed, tmp_path / "resumed.csv")
    # No temporary of the killed run is left: the rerun's writes into the folder removed them.
    assert sorted(got) == sorted(expected)
    assert [name for name in expected if got[name] != expected[name]] == []
    summary = expected["summary.csv"].decode().splitlines()
    assert len(summary) == 481 and sum(",ok," in row for row in summary) == 480
    assert json.loads(expected["photo_00000.json"])["blunders"] == ["g0_0"]


def test_a_rerun_with_other_inputs_starts_again(tmp_path):
    gcp_file = tmp_path / "gcp_list.txt"
    camera = write_odm_block(gcp_file, np.random.default_rng(22), photos=40)
    folder = tmp_path / "reports"
    orient_batch(str(gcp_file), camera, report_folder=folder)
    counted = []
    orient_batch(str(gcp_file), camera, report_folder=folder, progress=lambda *_: counted.append(1))
    assert counted == []  # the same run, done: nothing to orient again
    orient_batch(str(gcp_file), camera, report_folder=folder, robust=False, progress=lambda *_: counted.append(1))
    assert len(counted) == 40  # other options: every photo again


def test_a_rerun_resumes_by_the_gcp_list_s_content_not_its_time_or_name(tmp_path):
    gcp_file = tmp_path / "gcp_list.txt"
    camera = write_odm_block(gcp_file, np.random.default_rng(23), photos=40)
    folder = tmp_path / "reports"
    orient_batch(str(gcp_file), camera, report_folder=folder)
    status = gcp_file.stat()
    os.utime(gcp_file, ns=(status.st_atime_ns, status.st_mtime_ns + 10**9))  # touched, content unchanged
    copy = tmp_path / "copy_of_gcp_list.txt"
    copy.write_bytes(gcp_file.read_bytes())
    counted = []
    orient_batch(str(gcp_file), camera, report_folder=folder, progress=lambda *_: counted.append(1))
    orient_batch(str(copy), camera, report_folder=folder, progress=lambda *_: counted.append(1))
    assert counted == []  # the same content: done, nothing to orient again
    lines = copy.read_text().splitlines()
    first = lines[1].split(" ")
    first[0] = f"{float(first[0]) + 0.5:.3f}"  # one GCP moved half a metre
    copy.write_text("\n".join([lines[0], " ".join(first)] + lines[2:]) + "\n")
    orient_batch(str(copy), camera, report_folder=folder, progress=lambda *_: counted.append(1))
    assert len(counted) == 40  # another GCP list: every photo again


def test_a_batch_on_a_dask_cluster_writes_the_bytes_of_the_serial_run(tmp_path):
    from dask.distributed import Client, LocalCluster

    gcp_file = tmp_path / "gcp_list.txt"
    camera = write_odm_block(gcp_file, np.random.default_rng(23), photos=96)
    serial, clustered = tmp_path / "serial", tmp_path / "cluster"
    orient_batch(str(gcp_file), camera, report_folder=serial, opk_table=tmp_path / "serial.csv")
    progress = []
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        batch = orient_batch(str(gcp_file), camera, executor=client, report_folder=clustered,
                             opk_table=tmp_path / "cluster.csv", progress=lambda done, *_: progress.append(done))
    assert len(batch.succeeded) == 96 and progress == list(range(1, 97))
    expected, got = _outputs(serial, tmp_path / "serial.csv"), _outputs(clustered, tmp_path / "cluster.csv")
    assert sorted(got) == sorted(expected) and [name for name in expected if got[name] != expected[name]] == []


def test_a_cancelled_batch_on_a_dask_cluster_stops_and_a_rerun_finishes_it(tmp_path):
    from dask.distributed import Client, LocalCluster

    gcp_file = tmp_path / "gcp_list.txt"
    camera = write_odm_block(gcp_file, np.random.default_rng(24), photos=96)
    done = []
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        batch = orient_batch(str(gcp_file), camera, executor=client, report_folder=tmp_path / "reports",
                             progress=lambda count, *_: done.append(count), cancel=lambda: len(done) >= 30)
        assert batch.cancelled and 30 <= len(batch.outcomes) < 96
        assert not (tmp_path / "reports" / "summary.csv").exists()
        again = []
        rerun = orient_batch(str(gcp_file), camera, executor=client, report_folder=tmp_path / "reports",
                             progress=lambda count, *_: again.append(count))
    assert not rerun.cancelled and len(rerun.succeeded) == 96 and len(again) <= 96 - 30 + 3
    whole = tmp_path / "whole"
    orient_batch(str(gcp_file), camera, report_folder=whole)
    got, expected = _outputs_no_table(tmp_path / "reports"), _outputs_no_table(whole)
    assert sorted(got) == sorted(expected)
    assert _differences(got, expected) == []


def _outputs_no_table(folder):
    return {name: (folder / name).read_bytes() for name in sorted(os.listdir(folder)) if name != JOURNAL}


def _differences(got, expected):
    """The files whose bytes differ, each with the report keys whose values differ (JSON reports), so that a
    failure says what changed."""
    found = []
    for name in sorted(expected):
        if got.get(name) == expected[name]:
            continue
        if name.endswith(".json") and name in got:
            a, b = json.loads(got[name]), json.loads(expected[name])
            keys = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
            found.append((name, [(k, a.get(k), b.get(k)) for k in keys]))
        else:
            found.append((name, None))
    return found


def test_a_report_folder_never_replaces_an_input(tmp_path):
    import pytest

    from resection.core import InputError

    folder = tmp_path / "reports"
    folder.mkdir()
    gcp_file = folder / "photo_00001.json"  # a GCP list named as a photo's report would be
    camera = write_odm_block(tmp_path / "gcp_list.txt", np.random.default_rng(25), photos=3)
    gcp_file.write_bytes((tmp_path / "gcp_list.txt").read_bytes())
    with pytest.raises(InputError, match="would replace the GCP list"):
        orient_batch(str(gcp_file), camera, report_folder=folder)
    assert gcp_file.read_bytes() == (tmp_path / "gcp_list.txt").read_bytes()
    with pytest.raises(InputError, match="would replace the GCP list"):
        orient_batch(str(tmp_path / "gcp_list.txt"), camera, report_folder=tmp_path / "other",
                     opk_table=tmp_path / "gcp_list.txt")
