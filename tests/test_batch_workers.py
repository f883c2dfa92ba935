"""The processes that orient a batch's chunks write their photos' reports themselves where they see the run's
report folder, and hand them back to the main process where they do not; the outputs are the serial run's,
byte for byte, either way."""

import dataclasses
import os
import threading
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np

from resection.core.batch import JOURNAL, ChunkReports, LeanReport, orient_batch
from synthetic import write_odm_block


def _outputs(folder):
    return {name: (folder / name).read_bytes() for name in sorted(os.listdir(folder)) if name != JOURNAL}


def _serial_run(tmp_path, seed, photos=64):
    """A GCP file of ``photos`` photos, its camera, and its serial run's report folder (OPK table beside)."""
    gcp_file = tmp_path / "gcp_list.txt"
    camera = write_odm_block(gcp_file, np.random.default_rng(seed), photos=photos)
    orient_batch(str(gcp_file), camera, report_folder=tmp_path / "serial", opk_table=tmp_path / "serial.csv")
    return gcp_file, camera


def _assert_the_serial_run_s_bytes(tmp_path, name):
    """The report folder ``name`` and its OPK table (with .prj) hold the serial run's bytes."""
    expected, got = _outputs(tmp_path / "serial"), _outputs(tmp_path / name)
    assert sorted(got) == sorted(expected) and [file for file in expected if got[file] != expected[file]] == []
    for suffix in (".csv", ".prj"):
        assert (tmp_path / (name + suffix)).read_bytes() == (tmp_path / ("serial" + suffix)).read_bytes()


class ElsewherePool(ThreadPoolExecutor):
    """Workers on machines where the report folder's path names another folder (a cluster without a shared
    folder): each chunk's ChunkReports is handed over with ``elsewhere`` as its folder, as such a worker
    would resolve the path. Counts the chunks handed over with one."""

    def __init__(self, elsewhere):
        super().__init__(max_workers=2)
        self.elsewhere, self.handed = str(elsewhere), 0

    def submit(self, fn, *args):
        args = list(args)
        for index, value in enumerate(args):
            if isinstance(value, ChunkReports):
                args[index] = dataclasses.replace(value, folder=self.elsewhere)
                self.handed += 1
        return super().submit(fn, *args)


def test_workers_that_do_not_see_the_folder_send_the_reports_back_and_the_bytes_are_the_serial_run_s(tmp_path):
    gcp_file, camera = _serial_run(tmp_path, 31)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    with ElsewherePool(elsewhere) as pool:
        batch = orient_batch(str(gcp_file), camera, executor=pool, report_folder=tmp_path / "remote",
                             opk_table=tmp_path / "remote.csv", progress_reports=False)
    assert pool.handed == 32 and len(batch.succeeded) == 64
    assert os.listdir(elsewhere) == []  # no probe there: nothing written into the other machine's folder
    _assert_the_serial_run_s_bytes(tmp_path, "remote")


def test_worker_processes_write_the_reports_of_the_serial_run_and_send_back_lean_outcomes(tmp_path):
    gcp_file, camera = _serial_run(tmp_path, 32)
    seen = []
    with ProcessPoolExecutor(2) as pool:
        batch = orient_batch(str(gcp_file), camera, executor=pool, report_folder=tmp_path / "pooled",
                             opk_table=tmp_path / "pooled.csv", progress=lambda *args: seen.append(args[2]),
                             progress_reports=False)
        worker_pids = set(pool._processes)
    assert len(batch.succeeded) == 64 and len(seen) == 64
    # progress_reports=False: progress is handed the lean outcome, with its report's file name.
    assert all(isinstance(o.report, LeanReport) and o.report_file == o.image.replace(".jpg", ".json") for o in seen)
    _assert_the_serial_run_s_bytes(tmp_path, "pooled")
    assert worker_pids and os.getpid() not in worker_pids


def test_progress_gets_the_whole_report_from_a_worker_that_wrote_it(tmp_path):
    gcp_file = tmp_path / "gcp_list.txt"
    camera = write_odm_block(gcp_file, np.random.default_rng(33), photos=40)
    seen = {}
    with ThreadPoolExecutor(2) as pool:
        orient_batch(str(gcp_file), camera, executor=pool, report_folder=tmp_path / "reports",
                     progress=lambda done, total, outcome: seen.setdefault(outcome.image, outcome))
    assert len(seen) == 40
    for outcome in seen.values():
        assert isinstance(outcome.report, dict) and len(outcome.report["gcps"]) == 12
        assert outcome.report_file == outcome.image.replace(".jpg", ".json")


def _write_reports_slowly(monkeypatch):
    """Each photo's reports written 10 ms late in this process (its threads), so that a stop finds chunks
    writing."""
    import time

    from resection.core import batch as batch_module

    write = batch_module.write_report_files

    def slow_write(*args):
        time.sleep(0.01)
        write(*args)

    monkeypatch.setattr(batch_module, "write_report_files", slow_write)


def test_a_cancelled_batch_on_a_pool_leaves_no_report_its_summary_does_not_list(tmp_path, monkeypatch):
    """The chunks running when the batch is cancelled are waited for and recorded: once the pool is shut down
    (every task it had run to its end), the folder holds the reports of the photos the summary lists as
    oriented, and no others. The reports are written slowly here, so that the cancel finds chunks writing."""
    import csv

    _write_reports_slowly(monkeypatch)
    gcp_file = tmp_path / "gcp_list.txt"
    camera = write_odm_block(gcp_file, np.random.default_rng(34), photos=192)
    folder = tmp_path / "reports"
    done = []
    started = threading.Event()
    with ThreadPoolExecutor(2) as pool:
        batch = orient_batch(str(gcp_file), camera, executor=pool, report_folder=folder, finish_cancelled=True,
                             progress=lambda count, *_: (done.append(count), started.set()),
                             cancel=lambda: len(done) >= 30)
    assert started.is_set() and batch.cancelled and 30 <= len(batch.outcomes) < 192
    with open(folder / "summary.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    listed = {row["report"] for row in rows if row["status"] == "ok"}
    assert len(listed) == len(batch.succeeded) and {o.report_file for o in batch.succeeded} == listed
    reports = {name for name in os.listdir(folder) if name.endswith(".json")}
    htmls = {name[:-len(".html")] + ".json" for name in os.listdir(folder) if name.endswith(".html")}
    assert reports == htmls == listed
    assert [name for name in os.listdir(folder) if name.startswith(".") and name != JOURNAL] == []  # no probe left
    rerun = orient_batch(str(gcp_file), camera, report_folder=folder)
    whole = tmp_path / "whole"
    orient_batch(str(gcp_file), camera, report_folder=whole)
    assert len(rerun.succeeded) == 192 and _outputs(folder) == _outputs(whole)


def test_a_report_the_folder_refuses_in_a_worker_stops_the_batch_naming_it(tmp_path):
    """A worker's report that the folder refuses (here a folder in the way of one report; a full disk or a
    read-only folder alike) stops the batch with the FileError naming it, as the main process's own write
    does, rather than failing every photo of the chunks after it."""
    import pytest

    from resection.core import FileError

    gcp_file = tmp_path / "gcp_list.txt"
    camera = write_odm_block(gcp_file, np.random.default_rng(35), photos=64)
    folder = tmp_path / "reports"
    (folder / "photo_00010.json").mkdir(parents=True)
    with ThreadPoolExecutor(2) as pool, pytest.raises(FileError, match="photo_00010.json is a folder"):
        orient_batch(str(gcp_file), camera, executor=pool, report_folder=folder)
    assert [name for name in os.listdir(folder) if name.startswith(".") and name != JOURNAL] == []  # no probe left


def _no_file_writes():
    """A worker process that sees the report folder but may write no byte to a file (its file-size limit 0,
    as a worker run as another user or on a read-only mount meets the folder)."""
    import resource
    import signal

    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write beyond the limit then fails with EFBIG
    resource.setrlimit(resource.RLIMIT_FSIZE, (0, resource.getrlimit(resource.RLIMIT_FSIZE)[1]))


def test_workers_that_see_the_folder_but_cannot_write_there_hand_the_reports_back(tmp_path):
    """Workers whose writes the folder refuses, where the main process may write, leave the writing to the
    main process: the batch is the serial run's, byte for byte, and no temporary is left."""
    gcp_file, camera = _serial_run(tmp_path, 36)
    with ProcessPoolExecutor(2, initializer=_no_file_writes) as pool:
        batch = orient_batch(str(gcp_file), camera, executor=pool, report_folder=tmp_path / "readonly",
                             opk_table=tmp_path / "readonly.csv")
    assert len(batch.succeeded) == 64
    _assert_the_serial_run_s_bytes(tmp_path, "readonly")
    assert [name for name in os.listdir(tmp_path / "readonly") if name.startswith(".") and name != JOURNAL] == []


def test_after_a_refused_report_stops_the_batch_no_worker_writes_another(tmp_path, monkeypatch):
    """The batch stopped by a report the folder refuses waits for the chunks still running and takes its probe
    away first: once orient_batch has raised, no report appears in the folder (the reports are written slowly
    here, so that the stop finds chunks writing)."""
    import time

    import pytest

    from resection.core import FileError

    _write_reports_slowly(monkeypatch)
    gcp_file = tmp_path / "gcp_list.txt"
    camera = write_odm_block(gcp_file, np.random.default_rng(37), photos=192)
    folder = tmp_path / "reports"
    (folder / "photo_00040.json").mkdir(parents=True)
    with ThreadPoolExecutor(2) as pool:
        with pytest.raises(FileError, match="photo_00040.json is a folder"):
            orient_batch(str(gcp_file), camera, executor=pool, report_folder=folder)
        at_the_stop = sorted(os.listdir(folder))
        time.sleep(0.5)
        assert sorted(os.listdir(folder)) == at_the_stop


def _dies_on_photo_5():
    """A worker process killed (out of memory, pre-empted) while it orients photo_00005."""
    from resection.core import orient as orient_module

    real = orient_module.orient_many

    def orient_many(jobs, options):
        if any(image == "photo_00005.jpg" for _, _, image in jobs):
            os._exit(1)
        return real(jobs, options)

    orient_module.orient_many = orient_many


def test_photos_whose_worker_died_are_oriented_by_a_rerun(tmp_path):
    """A worker that dies breaks its pool, which stops the batch with the pool's error; the journal keeps the
    photos of the chunks the pool lost as not done (not as failed photos): a rerun into the folder orients
    them and gives the uninterrupted run's bytes."""
    import pytest
    from concurrent.futures.process import BrokenProcessPool

    gcp_file = tmp_path / "gcp_list.txt"
    camera = write_odm_block(gcp_file, np.random.default_rng(38), photos=16)
    folder = tmp_path / "reports"
    with ProcessPoolExecutor(2, initializer=_dies_on_photo_5) as pool, pytest.raises(BrokenProcessPool):
        orient_batch(str(gcp_file), camera, executor=pool, report_folder=folder)
    assert '"photo_00005.jpg"' not in (folder / JOURNAL).read_text(encoding="utf-8")
    rerun = orient_batch(str(gcp_file), camera, report_folder=folder)
    assert len(rerun.succeeded) == 16
    orient_batch(str(gcp_file), camera, report_folder=tmp_path / "whole")
    assert _outputs(folder) == _outputs(tmp_path / "whole")
