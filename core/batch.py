"""Orient every photo of a GCP list, in chunks of photos, here or on any ``concurrent.futures``-style executor.

``orient_batch`` cuts the photos into chunks of :data:`CHUNK_PHOTOS` (in the list's order) and hands each
chunk to ``executor.submit(orient_chunk, ...)`` (a ThreadPoolExecutor, a ProcessPoolExecutor, or a
``dask.distributed.Client``, whose ``submit`` and futures behave alike), or runs them in this process when
no executor is given; a chunk's photos are solved together (:func:`~resection.core.orient.orient_many`). A
photo that fails does not stop the others: its outcome holds the reason. ``cancel()`` is asked between
chunks (and while waiting for them; a small batch has chunks of one photo); once it says yes no further chunk starts, pending ones are cancelled,
and the result holds the photos finished so far only.

With ``report_folder`` the outputs stream: each photo's ``<photo>.json`` and ``<photo>.html`` are written as
its chunk finishes, by the process that oriented the chunk (a worker; this process without an executor)
where that process sees the folder, and its outcome keeps a lean summary (:class:`LeanReport` over :data:`LEAN_KEYS`) with the report's file
name instead of the whole report; ``summary.csv`` and the omega/phi/kappa table are written at the end from
those summaries. Memory then holds, per photo, the GCP list as read (columns: a few tens of bytes a GCP row,
see :class:`~resection.core.gcp.GcpSet`), its name and report name, and one lean outcome (a few hundred
bytes); and, whatever the number of photos, the chunks in flight: each chunk's GCP subsets are built when
the chunk is handed out, one chunk at a time here, at most :func:`chunks_in_flight` on an executor (two per
worker and two more), so that no photo's control is held before or after its chunk. ``progress`` sees each
photo's whole report as it finishes (the Processing algorithm draws its layers from it), and the report is
let go after. The folder's journal (:data:`JOURNAL`, one line per photo finished, appended
after its reports are in place) makes a rerun into the same folder with the same inputs (the input files
matched by their content, see :func:`_fingerprint`) resume: the chunks whose
photos the journal lists (with their reports on disk) are not run again, the others are, and the outputs
are the same, byte for byte, as those of a run never interrupted. A line cut short by a kill is not taken
as done, and a report is only ever written whole (a temporary file, then a rename).

A worker knows it sees the run's folder by a probe file the run keeps there while it runs (a temporary of
this process, :class:`ChunkReports`): a worker that does not see it (a cluster's node without the folder, its
path naming another folder or none there) writes nothing and sends its photos' whole reports back, which
this process then writes, so that a cluster without a shared folder gives the same files, with the reports
sent over the network. A worker that wrote its photos' reports sends back lean outcomes only, unless
``progress`` wants whole reports (``progress_reports``). On a cancel the probe is taken away first, so that
the workers still running write no further photo; the chunks that were running are waited for and recorded
(a ``concurrent.futures`` future cannot be stopped once it runs), so that no report lands after the batch
ends beside a summary that says its photo was not run. A dask future is cancelled whatever its state: a task
already running finishes the photo it is writing, and a rerun finds that photo unjournalled and writes it
again.
"""

import csv
import hashlib
import io
import json
import math
import os
import queue
import struct
import uuid
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import List, NamedTuple, Optional

import numpy as np

from .camera import Camera
from .errors import AmbiguousPoseError, FileError, InputError, ResectionError
from .gcp import GcpSet, image_key
from .io.files import (
    environment_errors, make_folder, refuse_inputs_as_outputs, remove_quietly, remove_stale_temporaries,
    temporary_path, write_all_or_nothing, write_text_atomic,
)
from .io.json_text import to_json

# How long (seconds) to wait for a finished chunk before asking ``cancel()`` again.
_POLL_SECONDS = 0.1
# Photos per task: enough for the solver's arrays over photos to pay (resect_many), few enough that progress
# and cancel stay responsive and a cluster's workers share the work.
CHUNK_PHOTOS = 64
MIN_CHUNKS = 32
# Chunks submitted to an executor at once, at the least (see chunks_in_flight).
MIN_IN_FLIGHT = 4
# The journal of a report folder: one JSON line per photo finished.
JOURNAL = ".resection-batch.jsonl"
# What a lean outcome keeps of its report (with ``report_file``): what summary.csv and the OPK table need.
LEAN_KEYS = ("image", "position", "opk_deg", "rmse_px", "n_gcps", "n_inliers", "blunders")
# The columns of ``summary.csv``: one row per photo, oriented or not.
SUMMARY_HEADER = ("image", "status", "x", "y", "z", "omega", "phi", "kappa", "rmse_px", "n_gcps", "n_inliers",
                  "blunders", "reason", "report")


class LeanReport(Mapping):
    """What a lean outcome keeps of its photo's report: the values of :data:`LEAN_KEYS`, read as the report's
    (``report["position"]["x"]``, ``report["blunders"]``, a Mapping equal to the dict of those keys), held
    packed: seven floats and two counts in one bytes object, the blunders' ids in a tuple (the empty one
    shared), the photo's name. A value the report gives as None (JSON's NaN) comes back as None."""

    __slots__ = ("_numbers", "_blunders", "_image")
    _PACKED = struct.Struct("<7d2q")

    def __init__(self, report):
        position, opk = report["position"], report["opk_deg"]
        numbers = (position["x"], position["y"], position["z"], opk["omega"], opk["phi"], opk["kappa"], report["rmse_px"])
        self._numbers = self._PACKED.pack(*(math.nan if v is None else v for v in numbers),
                                          report["n_gcps"], report["n_inliers"])
        self._blunders = tuple(report["blunders"] or ())
        self._image = report["image"]

    def _values(self):
        *floats, n_gcps, n_inliers = self._PACKED.unpack(self._numbers)
        return [None if v != v else v for v in floats], n_gcps, n_inliers

    def __getitem__(self, key):
        floats, n_gcps, n_inliers = self._values()
        if key == "position":
            return dict(zip("xyz", floats[:3]))
        if key == "opk_deg":
            return dict(zip(("omega", "phi", "kappa"), floats[3:6]))
        values = {"image": self._image, "rmse_px": floats[6], "n_gcps": n_gcps, "n_inliers": n_inliers,
                  "blunders": list(self._blunders)}
        if key not in values:
            raise KeyError(key)
        return values[key]

    def __iter__(self):
        return iter(LEAN_KEYS)

    def __len__(self):
        return len(LEAN_KEYS)

    def __repr__(self):
        return f"LeanReport({dict(self)!r})"


class PhotoOutcome:
    """One photo of a batch: its report (``OrientationResult.to_dict()``, or a :class:`LeanReport`) or why it
    failed; with a report folder, ``report_file`` is the report's file name there."""

    __slots__ = ("image", "report", "error", "error_type", "report_file")

    def __init__(self, image, report=None, error=None, error_type=None, report_file=None):
        self.image, self.report, self.error, self.error_type, self.report_file = (
            image, report, error, error_type, report_file)

    @property
    def ok(self):
        return self.report is not None

    def lean(self, report_file=None):
        """This outcome with a :class:`LeanReport` of its report (itself when it failed or is lean already)."""
        if self.report is None or (isinstance(self.report, LeanReport) and report_file is None):
            return self
        return PhotoOutcome(self.image, report=LeanReport(self.report), report_file=report_file or self.report_file)

    def _fields(self):
        return tuple(getattr(self, name) for name in self.__slots__)

    def __eq__(self, other):
        return self._fields() == other._fields() if isinstance(other, PhotoOutcome) else NotImplemented

    def __repr__(self):
        return "PhotoOutcome(" + ", ".join(f"{name}={value!r}" for name, value in zip(self.__slots__, self._fields())
                                           if value is not None) + ")"


class WorkerFailure(PhotoOutcome):
    """A photo whose chunk the executor could not run (its worker died, its task was cancelled elsewhere): a
    failed outcome of this run that the journal does not keep, so that a rerun orients the photo again."""

    __slots__ = ()


@dataclass
class BatchResult:
    """The photos finished, in the order of the GCP list, and whether the batch was cancelled."""

    outcomes: List[PhotoOutcome] = field(default_factory=list)
    images: List[str] = field(default_factory=list)
    cancelled: bool = False
    shared_camera: Optional[object] = None  # the SharedCamera when one camera was estimated for all photos

    @property
    def succeeded(self):
        return [o for o in self.outcomes if o.ok]

    @property
    def failed(self):
        return [o for o in self.outcomes if not o.ok]

    @property
    def not_run(self):
        """Photos that never finished because the batch was cancelled."""
        done = {o.image for o in self.outcomes}
        return [image for image in self.images if image not in done]

    def opk_rows(self):
        """Orthority-style rows ``(filename, x, y, z, omega, phi, kappa)`` of the photos that succeeded."""
        rows = []
        for outcome in self.succeeded:
            position, opk = outcome.report["position"], outcome.report["opk_deg"]
            rows.append((outcome.image, position["x"], position["y"], position["z"],
                         opk["omega"], opk["phi"], opk["kappa"]))
        return rows


def orient_photo(gcps, camera, image, options):
    """Orient one photo and return a :class:`PhotoOutcome` (never raises for a bad photo).

    A module-level function so that process pools and dask workers can unpickle it.
    """
    from .orient import orient

    try:
        if options.get("check_points"):
            from .statistics import check_ids

            options = dict(options, check_points=[i for i in check_ids(options["check_points"]) if i in set(gcps.ids)])
        if "photo_files" in options:  # the photo's own file, for its priors
            options = dict(options)
            options["photo"] = options.pop("photo_files").get(image_key(image))
        result = orient(gcps, camera, image=image, **options)
        return PhotoOutcome(image, report=result.to_dict())
    except AmbiguousPoseError as error:
        # A batch has no position per photo to pick one of the poses with.
        return PhotoOutcome(image, error=f"{error} A batch cannot: orient this photo on its own.",
                            error_type=type(error).__name__)
    except ResectionError as error:
        return PhotoOutcome(image, error=str(error), error_type=type(error).__name__)
    except Exception as error:  # one photo's unforeseen failure must not lose the others
        return PhotoOutcome(image, error=f"unexpected {type(error).__name__}: {error}", error_type=type(error).__name__)


def chunk_size(photos):
    """Photos per chunk: :data:`CHUNK_PHOTOS`, fewer for a small batch, so that it still has
    :data:`MIN_CHUNKS` chunks to report progress and cancel between (one photo each below that)."""
    return max(1, min(CHUNK_PHOTOS, photos // MIN_CHUNKS))


def orient_chunk(jobs, options, run=None, reports=None):
    """Orient a chunk of photos together: ``jobs`` are (image, GCPs of that photo, camera); returns their
    :class:`PhotoOutcome` in order (never raises for a bad photo), or with ``reports`` (a
    :class:`ChunkReports`) a :class:`WrittenChunk` of them, their reports written into the report folder
    where this process sees it. A module-level function so that process pools and dask workers can unpickle
    it. ``run`` (ignored) names the batch: dask keys a task by its arguments, and a rerun's chunk must not be
    taken for the same chunk of a run just cancelled, whose cancellation the scheduler may still be carrying
    out."""
    outcomes = _orient_chunk(jobs, options)
    return outcomes if reports is None else reports.write(outcomes)


def _orient_chunk(jobs, options):
    from .orient import orient_many

    try:
        answers = orient_many([(gcps, camera, image) for image, gcps, camera in jobs], options)
    except Exception:  # an unforeseen failure: each photo on its own, so that it costs that photo only
        return [orient_photo(gcps, camera, image, options) for image, gcps, camera in jobs]
    outcomes = []
    for (image, gcps, camera), answer in zip(jobs, answers):
        if isinstance(answer, AmbiguousPoseError):
            # A batch has no position per photo to pick one of the poses with.
            outcomes.append(PhotoOutcome(image, error=f"{answer} A batch cannot: orient this photo on its own.",
                                         error_type=type(answer).__name__))
        elif isinstance(answer, ResectionError):
            outcomes.append(PhotoOutcome(image, error=str(answer), error_type=type(answer).__name__))
        else:
            outcomes.append(PhotoOutcome(image, report=answer.to_dict()))
    return outcomes


def orient_batch(gcp_path_or_set, camera, images=None, executor=None, progress=None, cancel=None, crs=None,
                 dem=None, robust=True, threshold_px=None, height=None, pixel_sigma_px=1.0, gcp_sigma_xy=None,
                 gcp_sigma_z=None, check_points=None, height_unit=None, calibrate=None, shared_camera=False,
                 priors=None, photo_files=None, camera_position=None, position_std=None, attitude_deg=None,
                 attitude_std_deg=None, fiducials=None, report_folder=None, opk_table=None, keep_reports=True,
                 failures=None, finish_cancelled=False, input_files=None, resumed=None, progress_reports=True):
    """Orient each photo of a (multi-photo) GCP list.

    ``gcp_path_or_set``: a GCP file or a :class:`GcpSet`. ``camera``: one :class:`Camera` for every photo, or
    a mapping ``{photo: Camera}`` (photos named as in the GCP list). ``images``: the photos to orient (default:
    all, in order of first appearance). ``executor``: anything with ``submit(fn, *args)`` returning futures
    with ``result()``, ``cancel()`` and ``add_done_callback()`` (concurrent.futures executors,
    ``dask.distributed.Client``); None runs here. ``progress(done, total, outcome)`` is called after each
    photo, with its whole report (also when the result keeps lean ones; with ``progress_reports=False`` and a
    report folder, its lean outcome, which spares sending each report back from worker processes); ``resumed(outcome)`` is called for
    each photo taken as done from ``report_folder`` (below), before the others run, with its whole report read
    back from its JSON file (the Processing algorithm draws its layers from both); ``cancel()`` -> True stops between
    photos. ``crs``, ``dem``, ``robust``, ``threshold_px``,
    ``height``, ``pixel_sigma_px``, ``gcp_sigma_xy``, ``gcp_sigma_z``, ``height_unit``, ``calibrate`` go to
    :func:`~resection.core.orient.orient` for every photo; ``check_points`` (GCP ids) are checks in every photo
    that has them. ``shared_camera=True`` with ``calibrate`` naming parameters (e.g. ``"f,k1"``) estimates one
    camera for all the photos first (:mod:`.solver.shared`: the focal length and distortion shared, each photo
    its own pose), then orients each photo with it; each report's ``camera`` then says so (``shared``).
    ``priors="photo"`` with ``photo_files`` ({photo: file path}) takes each photo's position and attitude priors
    from its file (EXIF GPS, drone XMP). ``camera_position``, ``position_std``, ``attitude_deg``,
    ``attitude_std_deg`` hold for every photo (a fixed time-lapse camera). ``fiducials`` (a CSV with an ``image``
    column) gives each film scan's marks, ``camera`` then being the film camera's certificate.
    ``failures`` ({photo: reason}): photos of ``images`` known to fail before the batch (their photo file is
    missing, say): each is a failed outcome with that reason, in its place.

    ``report_folder``: stream the reports into this folder as photos finish (see the module's docstring),
    resuming an interrupted run of the same inputs there; ``opk_table``: also write the omega/phi/kappa
    table there (with its ``.prj``) at the end. Outcomes then hold lean reports (:class:`LeanReport`), as they
    do without a folder with ``keep_reports=False``. ``finish_cancelled=True`` writes ``summary.csv`` (the
    photos not run listed as such) and the table after a cancel too; the journal stays, so that a rerun still
    resumes. ``input_files`` ({what: path}): further inputs (e.g. the camera file a :class:`Camera` was read
    from) that no output may replace; the file a :class:`GcpSet` was read from (its ``source``) is one already.

    Returns a :class:`BatchResult` whose outcomes follow the GCP list's photo order.
    """
    if isinstance(gcp_path_or_set, GcpSet):
        gcps = gcp_path_or_set
        if crs is not None:
            gcps = gcps.with_crs(crs)
    else:
        from .io import read_gcps

        gcps = read_gcps(gcp_path_or_set, crs=crs)
    images = list(images) if images is not None else gcps.images
    wanted = set(images)
    failures = {image: reason for image, reason in (failures or {}).items() if image in wanted}
    if check_points:
        from .statistics import check_ids, split_checks

        if gcps.id_names.missing(set(check_ids(check_points))):
            split_checks(gcps, check_points)  # every id listed must be a GCP of the list: it names those that are not
    options = {"dem": dem, "robust": robust, "threshold_px": threshold_px, "height": height,
               "pixel_sigma_px": pixel_sigma_px, "gcp_sigma_xy": gcp_sigma_xy, "gcp_sigma_z": gcp_sigma_z,
               "check_points": check_points, "height_unit": height_unit, "calibrate": calibrate}
    for key, value in (("camera_position", camera_position), ("position_std", position_std),
                       ("attitude_deg", attitude_deg), ("attitude_std_deg", attitude_std_deg), ("fiducials", fiducials)):
        if value is not None:
            options[key] = value
    if priors is not None:
        options["priors"] = priors
        options["photo_files"] = {image_key(k): v for k, v in (photo_files or {}).items()}
    batch = BatchResult(images=images)
    if not images:
        return batch
    if fiducials is not None:  # each scan its own marks: marks naming no photo cannot serve several scans
        from .io.fiducials import read_fiducial_marks

        read_fiducial_marks(fiducials).require_photo_names([image for image in images if image not in failures])
    if not isinstance(camera, (Camera, dict)) and fiducials is None:  # a film camera's certificate is read per scan
        from .io import read_camera

        camera = read_camera(camera)  # once for the batch; a bad camera file stops it before any photo
    shared = None
    if shared_camera and calibrate:
        shared = _shared_camera(gcps, camera, [image for image in images if image not in failures], options)
        camera = shared.camera
        options = dict(options, calibrate=None)
    cameras = _PhotoCameras(camera)
    stream = None
    if report_folder is not None:
        source = None if isinstance(gcp_path_or_set, GcpSet) else gcp_path_or_set
        if source is None and gcps.source and os.path.isfile(gcps.source):
            source = gcps.source
        inputs = [("the GCP list", source),
                  ("the camera file", camera if isinstance(camera, (str, os.PathLike)) else None),
                  ("the DEM", dem), ("the fiducial marks", fiducials if isinstance(fiducials, (str, os.PathLike)) else None)]
        inputs += [("the photo", path) for path in (photo_files or {}).values()]
        inputs += [(what, path) for what, path in (input_files or {}).items()]
        stream = ReportStream(report_folder, images,
                              _fingerprint(gcp_path_or_set, gcps, cameras, options, images, inputs, failures),
                              inputs, opk_table)
    size = chunk_size(len(images))
    chunks = [images[start:start + size] for start in range(0, len(images), size)]
    stop = cancel or (lambda: False)
    finished = {}

    def record(outcome):
        if shared is not None and outcome.ok and outcome.report_file is None:  # not written by its worker
            outcome.report["camera"].update(shared.block())
        whole = outcome
        if stream is not None:
            outcome = stream.add(outcome)
        elif not keep_reports:
            outcome = outcome.lean()
        finished[outcome.image] = outcome
        if progress is not None:
            progress(len(finished), len(images), whole)

    def chunk_jobs(chunk):
        # Each photo gets only its own GCPs (less to send to a remote worker), built as its chunk is handed
        # out, so that the subsets of chunks not yet run are not held; a photo without GCPs or without a
        # camera is a failed outcome, and the others go on.
        jobs = []
        for image in chunk:
            if image in failures:
                record(PhotoOutcome(image, error=failures[image], error_type="InputError"))
                continue
            photo_camera = cameras.of(image)
            subset = photo_camera if isinstance(photo_camera, PhotoOutcome) else _subset(gcps, image)
            if isinstance(subset, PhotoOutcome):
                record(subset)
            else:
                jobs.append((image, subset, photo_camera))
        return jobs

    todo = (jobs for jobs in (chunk_jobs(chunk) for chunk in chunks
                              if not all(image in finished for image in chunk)) if jobs)
    reports = None
    if stream is not None:
        camera_block = shared.block() if shared is not None else None
        send_reports = progress is not None and progress_reports

        def reports(jobs):
            return stream.chunk_reports([image for image, _, _ in jobs], camera_block, send_reports)

    def record_chunk(done):
        if isinstance(done, WrittenChunk):
            stream.note_crs(done.crs_wkt)
            done = done.outcomes
        for outcome in done:
            record(outcome)

    try:
        if stream is not None:
            for outcome in stream.done_outcomes(chunks):
                finished[outcome.image] = outcome
                if resumed is not None:
                    resumed(stream.read_back(outcome))
        if executor is None:
            for jobs in todo:
                if stop():
                    batch.cancelled = True
                    break
                record_chunk(orient_chunk(jobs, options, None, reports and reports(jobs)))
        else:
            _run_on_executor(executor, todo, options, record_chunk, stop, batch, reports, stream)
    finally:
        if stream is not None:
            stream.close()  # cancelled or failed too: a rerun resumes from what the journal holds
    batch.outcomes = [finished[image] for image in images if image in finished]
    finished.clear()  # the outcomes are the result's now: the index of them is let go
    batch.shared_camera = shared
    if stream is not None and (finish_cancelled or not batch.cancelled):
        stream.finish(batch, opk_table)
    return batch


class _PhotoCameras:
    """Each photo's camera (:func:`_camera_for`), looked up when asked: one camera for all holds nothing per photo."""

    def __init__(self, camera):
        self.camera = camera
        self.by_key = {image_key(name): value for name, value in camera.items()} if isinstance(camera, dict) else None

    def of(self, image):
        return _camera_for(self.camera, image, self.by_key)


def _shared_camera(gcps, camera, images, options):
    """One camera for the photos (see :mod:`.solver.shared`), from each photo's control in its local frame."""
    from .errors import InputError
    from .orient import control_in_local_frame
    from .solver.shared import calibrate_shared
    from .statistics import check_ids, gcp_weights

    if isinstance(camera, dict):
        raise InputError("One camera for all the photos (shared_camera) needs one camera, not one per photo.")
    photos = []
    for image in images:
        try:
            subset = gcps.for_image(image)
            checks = [i for i in check_ids(options.get("check_points")) if i in set(subset.ids)]
            control = control_in_local_frame(subset, camera, image=image, dem=options["dem"], height=options["height"],
                                              check_points=checks, robust=options["robust"],
                                              height_unit=options.get("height_unit"),
                                              fiducials=options.get("fiducials"))
        except ResectionError:
            continue  # this photo fails on its own, with its reason, when it is oriented
        weights = gcp_weights(control.gcps, options["pixel_sigma_px"], options["gcp_sigma_xy"], options["gcp_sigma_z"])
        photos.append({"xyz": control.local_xyz, "pixels": control.gcps.pixel_xy, "weights": weights, "name": image})
    if not photos:
        raise InputError("No photo of the set has enough GCPs to estimate a shared camera.")
    return calibrate_shared(photos, camera, options["calibrate"], robust=options["robust"])


def chunks_in_flight(executor):
    """How many chunks ``orient_batch`` keeps submitted to ``executor`` at once: two per worker and two more
    (a pool's ``_max_workers``, a dask client's threads), at least :data:`MIN_IN_FLIGHT`; the next chunk is
    submitted as one finishes, so memory holds these chunks, not the whole batch."""
    workers = getattr(executor, "_max_workers", None)
    if workers is None and callable(getattr(executor, "nthreads", None)):
        try:
            workers = sum(executor.nthreads().values())
        except Exception:  # a client without a cluster yet: the minimum
            workers = None
    return max(MIN_IN_FLIGHT, 2 * int(workers or 0) + 2)


def _run_on_executor(executor, todo, options, record_chunk, stop, batch, reports=None, stream=None):
    """Run the chunks of ``todo`` on ``executor``, :func:`chunks_in_flight` at a time, handing each chunk's
    result to ``record_chunk`` as it finishes. On a cancel the chunks not started are cancelled; with a
    report folder (``stream``) its probe is taken away first, and the chunks that could not be cancelled
    (running) are waited for and recorded, so that no worker writes a report after the batch ends (a dask
    future cancels whatever its state: a task already running then finds the probe gone and writes no
    further photo)."""
    done = queue.Queue()
    futures = {}
    window = chunks_in_flight(executor)
    run = uuid.uuid4().hex

    def submit_next():
        jobs = next(todo, None)
        if jobs is None:
            return False
        if reports is None:
            future = executor.submit(orient_chunk, jobs, options, run)
        else:
            future = executor.submit(orient_chunk, jobs, options, run, reports(jobs))
        futures[future] = [image for image, _, _ in jobs]
        future.add_done_callback(done.put)
        return True

    def collect(future):
        images = futures.pop(future)
        try:
            result = future.result()
        except FileError:  # an output the folder refuses (a full disk, a folder in the way): named
            raise
        except Exception as error:  # the worker itself died, or the future was cancelled elsewhere
            result = [WorkerFailure(image, error=f"{type(error).__name__}: {error}", error_type=type(error).__name__)
                      for image in images]
        record_chunk(result)

    try:
        _run_window(futures, window, submit_next, collect, done, stop, batch, stream)
    except FileError:
        # The folder refuses a report: the batch stops, and no worker writes after it (those running are
        # waited for, their results let go; those not started are cancelled).
        if stream is not None:
            stream.withdraw_probe()
        for future in list(futures):
            if not future.done() and future.cancel() is False:
                try:
                    future.result()
                except Exception:
                    pass
        raise


def _run_window(futures, window, submit_next, collect, done, stop, batch, stream):
    """The loop of :func:`_run_on_executor`: ``window`` chunks in flight, each collected as it finishes."""
    while len(futures) < window and submit_next():
        pass
    while futures:
        if stop():
            batch.cancelled = True
            if stream is None:
                for future in futures:
                    future.cancel()
                return
            stream.withdraw_probe()
            for future in list(futures):
                # Finished (its reports written), or running (concurrent.futures cannot stop it): recorded.
                if future.done() or future.cancel() is False:
                    collect(future)
            return
        try:
            future = done.get(timeout=_POLL_SECONDS)
        except queue.Empty:
            continue
        if future not in futures:
            continue
        collect(future)
        submit_next()


def _subset(gcps, image):
    """The GCPs of one photo, or a failed outcome when the list cannot give them."""
    try:
        return gcps.for_image(image)
    except ResectionError as error:
        return PhotoOutcome(image, error=str(error), error_type=type(error).__name__)


def _camera_for(camera, image, by_key=None):
    """The camera of one photo, or a failed outcome when a per-photo mapping has none for it (``by_key``: the
    mapping by :func:`image_key`, when made already)."""
    if not isinstance(camera, dict):
        return camera
    if by_key is None:
        by_key = {image_key(name): value for name, value in camera.items()}
    found = by_key.get(image_key(image))
    if found is None:
        return PhotoOutcome(image, error=f"No camera for photo {image!r}: give one camera for all photos, or one "
                                         "for each.", error_type="InputError")
    return found


def report_stem(image):
    """A file-name stem for a photo's report: its name without folder and extension, other characters than
    letters, digits, '-', '_' and '.' replaced by '_'."""
    stem = os.path.splitext(os.path.basename(str(image).replace("\\", "/")))[0] or "photo"
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in stem)


def summary_row(outcome, report_name=None):
    """The ``summary.csv`` row of one photo (a dict over :data:`SUMMARY_HEADER`)."""
    report = outcome.report
    if report is None:
        return {"image": outcome.image, "status": "failed", "reason": outcome.error}
    position, opk = report["position"], report["opk_deg"]
    return {
        "image": outcome.image, "status": "ok", "x": position["x"], "y": position["y"], "z": position["z"],
        "omega": opk["omega"], "phi": opk["phi"], "kappa": opk["kappa"], "rmse_px": report["rmse_px"],
        "n_gcps": report["n_gcps"], "n_inliers": report["n_inliers"], "blunders": " ".join(report["blunders"]),
        "report": report_name if report_name is not None else outcome.report_file,
    }


def write_report_folder(folder, outcomes, not_run=(), inputs=None):
    """``<photo>.json`` and ``<photo>.html`` for each oriented photo of ``outcomes`` and ``summary.csv`` for all
    (the photos of ``not_run`` listed as not run), written as one set: all of it or, on a failure, nothing.

    A folder holds one run: the reports of the run there before (those its ``summary.csv`` lists) that this
    run does not write are removed once the new set is in place, so no report is left beside a summary that
    says its photo failed; other files are never touched, and a ``summary.csv`` that Resection did not write
    is refused. ``inputs`` ({what: path}) are the run's input files, which no report may replace."""
    from .products.html_report import load_templates, render

    folder = os.fspath(folder)
    templates = load_templates()
    texts, rows, used = {}, [], set()
    for outcome in outcomes:
        name = None
        if outcome.report is not None:
            stem = report_stem(outcome.image)
            while stem in used:
                stem += "_"
            used.add(stem)
            name = stem + ".json"
            texts[os.path.join(folder, name)] = to_json(outcome.report)
            texts[os.path.join(folder, stem + ".html")] = render(outcome.report, templates)
        rows.append(summary_row(outcome, name))
    rows += [{"image": image, "status": "not run (cancelled)"} for image in not_run]
    text = io.StringIO()
    writer = csv.DictWriter(text, SUMMARY_HEADER, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    summary = os.path.join(folder, "summary.csv")
    texts[summary] = text.getvalue()  # last: the summary lands once every report it lists is in place
    refuse_inputs_as_outputs([("the report", path) for path in texts], inputs or {})
    previous = _previous_reports(folder, summary)
    write_all_or_nothing(texts)
    written = {os.path.normcase(os.path.abspath(path)) for path in texts}
    remove_quietly(*(path for path in previous if os.path.normcase(os.path.abspath(path)) not in written))


def _previous_reports(folder, summary):
    """The reports (``.json`` and ``.html``) that the ``summary.csv`` of an earlier run in ``folder`` lists; a
    ``summary.csv`` that is not Resection's is refused, naming it."""
    if not os.path.exists(summary):
        return []
    try:
        with open(summary, encoding="utf-8", newline="") as stream:
            rows = list(csv.reader(stream))
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        raise InputError(f"{summary} cannot be read ({error}): move it, or choose another report folder.") from None
    if not rows or tuple(rows[0]) != SUMMARY_HEADER:
        raise InputError(
            f"{summary} is not a summary Resection wrote (its first line is {','.join(rows[0]) if rows else 'empty'!r}): "
            "the report folder would replace it; move it, or choose another report folder."
        )
    column = SUMMARY_HEADER.index("report")
    reports = []
    for row in rows[1:]:
        name = row[column] if len(row) > column else ""
        # Only plain names of reports: a summary edited to name other files must not delete them.
        if name and name == os.path.basename(name) and name.endswith(".json"):
            reports += [os.path.join(folder, name), os.path.join(folder, name[:-len(".json")] + ".html")]
    return reports


# Input files up to this size are fingerprinted by their content, larger ones (a DEM) by size and time.
CONTENT_HASH_BYTES = 1 << 28


def _fingerprint(source, gcps, cameras, options, images, inputs=(), failures=None):
    """What a resumed run must share with the run it resumes: the GCP list (the file's content, or the points
    of a GcpSet), the other input files (their content; size and modification time above
    :data:`CONTENT_HASH_BYTES`, and for the photos), the cameras (:class:`_PhotoCameras`), the options, the
    photos (and those that failed before the batch) and the software's version. A file copied, touched or
    restored with its content unchanged resumes; one edited does not."""
    from .report import software_version

    digest = hashlib.sha256()
    if isinstance(source, GcpSet):  # its columns, not a record per row
        for part in (gcps.map_xyz, gcps.pixel_xy, gcps.id_codes.astype(np.int64), gcps.photo_codes.astype(np.int64)):
            digest.update(np.ascontiguousarray(part).tobytes())
        digest.update(gcps.id_names.joined(b"\0") + b"\1" + "\0".join(map(str, gcps.photo_names)).encode())
    for what, path in inputs:
        if path is not None:
            # Photos (read for their EXIF priors only, and many) by size and time: hashing them would read
            # every photo whole before the first one is oriented.
            digest.update(f"{what}\0{_file_stamp(path, content=what != 'the photo')}\0".encode())
    texts = {}  # each distinct camera described once (one camera for all: one description, not one per photo)
    for image in images:
        camera = cameras.of(image)
        if id(camera) not in texts:  # held with its text, so that its id is not another's; a film certificate's path is read per scan
            texts[id(camera)] = camera, json.dumps(camera.to_dict() if isinstance(camera, Camera) else camera.error
                                                   if isinstance(camera, PhotoOutcome) else str(camera), default=str)
        digest.update(texts[id(camera)][1].encode() + b"\0")
    digest.update(json.dumps([str(gcps.crs.to_wkt()) if gcps.crs is not None else None,
                              {k: (str(v) if v is not None else None) for k, v in sorted(options.items())},
                              images, sorted((failures or {}).items()), software_version()], default=str).encode())
    return digest.hexdigest()


def _file_stamp(path, content=True):
    """A file's content digest (size and modification time for a large file, a folder, or without ``content``)."""
    try:
        status = os.stat(path)
        if not content or not os.path.isfile(path) or status.st_size > CONTENT_HASH_BYTES:
            return f"{status.st_size}\0{status.st_mtime_ns}"
        digest = hashlib.sha256()
        with open(path, "rb") as stream:
            for block in iter(lambda: stream.read(1 << 20), b""):
                digest.update(block)
        return digest.hexdigest()
    except OSError as error:  # unreadable: a rerun cannot be matched to it
        return f"unreadable {error}"


class WrittenChunk(NamedTuple):
    """What :func:`orient_chunk` gives back with a :class:`ChunkReports`: the chunk's outcomes in order (an
    outcome with ``report_file`` has its reports in the folder already; one without is for the main process to
    write) and the WKT of the reports' CRS (None when none was written, or without a CRS)."""

    outcomes: list
    crs_wkt: Optional[str]


@dataclass(frozen=True)
class ChunkReports:
    """How the process that orients a chunk writes its photos' reports into the run's report folder.

    ``folder``: the folder as the batch names it; ``probe``: the name of a file the run keeps there while it
    runs (:meth:`ReportStream.close`). A process that does not see the probe (a cluster's worker on a machine
    without the folder, or one still running after the batch was cancelled) writes nothing and sends its
    photos' whole reports back, for the main process to write; one that sees it writes each photo's
    ``<stem>.json`` and ``<stem>.html`` (``stems``: {photo: stem}) and sends back a lean outcome, or the
    whole report with ``send_reports`` (for a ``progress`` that wants it). ``camera_block``: the shared
    camera's block, put into each report first."""

    folder: str
    probe: str
    stems: dict
    camera_block: Optional[dict] = None
    send_reports: bool = True

    def write(self, outcomes):
        from .products.html_report import cached_templates

        probe = os.path.join(self.folder, self.probe)
        written, crs_wkt = [], None
        writable = True
        for outcome in outcomes:
            # Asked per photo: a cancelled run takes its probe away, and its workers stop writing then.
            if not writable or outcome.report is None or not os.path.exists(probe):
                written.append(outcome)
                continue
            report = outcome.report
            if self.camera_block is not None:
                report["camera"].update(self.camera_block)
            stem = self.stems[outcome.image]
            try:
                write_report_files(os.path.join(self.folder, stem), report, cached_templates())
            except FileError:
                # This process sees the folder but may not write there (a worker run as another user, a
                # read-only mount on its node): the main process writes this chunk's reports, and names the
                # folder's fault if it cannot either (a full disk, a folder in the way).
                writable = False
                written.append(outcome)
                continue
            crs_wkt = crs_wkt or (report.get("crs") or {}).get("wkt")
            written.append(PhotoOutcome(outcome.image, report=report if self.send_reports else LeanReport(report),
                                        report_file=stem + ".json"))
        return WrittenChunk(written, crs_wkt)


def write_report_files(stem_path, report, templates):
    """``<stem_path>.json`` and ``<stem_path>.html`` of one photo's report, each whole or not at all (a
    temporary file, then a rename; its folder is not searched for stale temporaries)."""
    from .products.html_report import render

    write_text_atomic(stem_path + ".json", to_json(report), overwrite=True, clean_folder=False)
    write_text_atomic(stem_path + ".html", render(report, templates), overwrite=True, clean_folder=False)


class ReportStream:
    """A report folder written as photos finish, with the journal that lets a rerun resume (see the module's
    docstring)."""

    def __init__(self, folder, images, fingerprint, inputs=(), opk_table=None):
        from .products.html_report import cached_templates

        self.folder = os.fspath(folder)
        make_folder(self.folder)
        remove_stale_temporaries(self.folder)  # once: the reports below are written without searching again
        self.templates = cached_templates()
        self.fingerprint = fingerprint
        self.crs_wkt = None
        self.stems = {}
        used = set()
        for image in images:  # report names fixed by the list's order, as write_report_folder gives them
            stem = report_stem(image)
            while stem in used:
                stem += "_"
            used.add(stem)
            self.stems[image] = stem
        self.journal_path = os.path.join(self.folder, JOURNAL)
        self._refuse_inputs(inputs, opk_table)
        self._previous = None
        self.done = self._read_journal()
        if self._previous is None:  # no journal of this run: a new run
            self._previous = _previous_reports(self.folder, os.path.join(self.folder, "summary.csv"))
            self._start_journal()
        # Named as a temporary of this process: a killed run's probe goes with its other temporaries. Made
        # before the journal is opened, so that a folder refusing it leaves no open journal; a refusal names
        # the folder (the probe is a hidden name of ours).
        self.probe_path = str(temporary_path(self.journal_path, role="run"))
        with environment_errors(self.folder), open(self.probe_path, "x"):
            pass
        try:
            with environment_errors(self.journal_path):
                self.journal = open(self.journal_path, "a", encoding="utf-8", newline="\n")
        except BaseException:
            remove_quietly(self.probe_path)
            raise

    def chunk_reports(self, images, camera_block=None, send_reports=True):
        """The :class:`ChunkReports` of a chunk of ``images``, for the process that orients it."""
        # Absolute: a worker's working folder is not this process's.
        return ChunkReports(os.path.abspath(self.folder), os.path.basename(self.probe_path),
                            {image: self.stems[image] for image in images}, camera_block, send_reports)

    def withdraw_probe(self):
        """Take the probe away: the workers still running write no more reports (a cancel)."""
        remove_quietly(self.probe_path)

    def close(self):
        """The journal closed (a rerun resumes from what it holds) and the probe taken away."""
        self.journal.close()
        self.withdraw_probe()

    def _refuse_inputs(self, inputs, opk_table):
        """No output may replace an input: the fixed files, and the reports named as an input in the folder."""
        inputs = [(what, path) for what, path in inputs if path is not None]
        names = {os.path.basename(os.fspath(path)) for _, path in inputs}
        outputs = [("the summary", os.path.join(self.folder, "summary.csv")), ("the journal", self.journal_path)]
        if opk_table is not None:
            outputs += [("the OPK table", opk_table), ("the OPK table's .prj", os.path.splitext(opk_table)[0] + ".prj")]
        outputs += [("the report", os.path.join(self.folder, stem + ext)) for stem in self.stems.values()
                    for ext in (".json", ".html") if stem + ext in names]
        refuse_inputs_as_outputs(outputs, inputs)

    def _read_journal(self):
        """{image: entry} of the photos a journal of the same run lists, with their reports on disk."""
        try:
            with open(self.journal_path, encoding="utf-8") as stream:
                lines = stream.read().split("\n")
        except (OSError, UnicodeDecodeError):
            return {}
        if len(lines) < 3 or lines[0] != json.dumps({"fingerprint": self.fingerprint}):
            return {}
        try:
            self._previous = [os.path.join(self.folder, name) for name in json.loads(lines[1])["previous"]]
        except (ValueError, KeyError, TypeError):
            return {}
        done = {}
        for line in lines[2:-1]:  # the last piece has no newline after it: complete lines only
            try:
                entry = json.loads(line)
            except ValueError:
                continue
            if "crs_wkt" in entry:
                self.crs_wkt = entry["crs_wkt"]
                continue
            image = entry.get("image")
            if image not in self.stems:
                continue
            if entry.get("report") is not None:
                stem = self.stems[image]
                if not all(os.path.isfile(os.path.join(self.folder, stem + ext)) for ext in (".json", ".html")):
                    continue
            done[image] = self._outcome(entry)  # held lean, not as the journal's dict
        return done

    def _start_journal(self):
        previous = [os.path.basename(path) for path in self._previous]
        write_text_atomic(self.journal_path, json.dumps({"fingerprint": self.fingerprint}) + "\n"
                          + json.dumps({"previous": previous}) + "\n", overwrite=True)

    def done_outcomes(self, chunks):
        """The lean outcomes of the photos done before, for the chunks done whole (the others run again)."""
        outcomes = []
        for chunk in chunks:
            if all(image in self.done for image in chunk):
                outcomes += [self.done[image] for image in chunk]
        return outcomes

    def read_back(self, outcome):
        """A lean outcome of a photo done before, with its whole report read back from its JSON file."""
        if not outcome.ok:
            return outcome
        path = os.path.join(self.folder, outcome.report_file)
        try:
            with open(path, encoding="utf-8") as stream:
                report = json.load(stream)
        except (OSError, ValueError) as error:
            raise InputError(f"The report {path} of a photo done before cannot be read back ({error}): it was "
                             f"changed or damaged since; remove the folder's journal {self.journal_path} to orient "
                             f"every photo again.") from error
        return PhotoOutcome(outcome.image, report=report, report_file=outcome.report_file)

    def _outcome(self, entry):
        if entry.get("report") is None:
            return PhotoOutcome(entry["image"], error=entry["error"], error_type=entry.get("error_type"))
        return PhotoOutcome(entry["image"], report=LeanReport(entry["report"]),
                            report_file=self.stems[entry["image"]] + ".json")

    def note_crs(self, crs_wkt):
        """The reports' CRS, journalled once (the OPK table's .prj is written from it)."""
        if self.crs_wkt is None and crs_wkt:
            self.crs_wkt = crs_wkt
            self.journal.write(json.dumps({"crs_wkt": self.crs_wkt}) + "\n")

    def add(self, outcome):
        """Journal one finished photo, first writing its reports unless its worker wrote them (an outcome with
        ``report_file``); returns its lean outcome."""
        if isinstance(outcome, WorkerFailure):  # not the photo's failure: a rerun tries it again
            return outcome
        if outcome.report is None:
            entry = {"image": outcome.image, "report": None, "error": outcome.error, "error_type": outcome.error_type}
        else:
            if outcome.report_file is None:
                write_report_files(os.path.join(self.folder, self.stems[outcome.image]), outcome.report, self.templates)
                self.note_crs((outcome.report.get("crs") or {}).get("wkt"))
            entry = {"image": outcome.image, "report": {key: outcome.report[key] for key in LEAN_KEYS}}
        # The lean values are builtins (floats, ints, strings, None): they come back from the journal as they are.
        self.journal.write(json.dumps(entry, allow_nan=False) + "\n")
        self.journal.flush()
        if isinstance(outcome.report, LeanReport) and outcome.report_file is not None:
            return outcome
        return self._outcome(entry)

    def finish(self, batch, opk_table=None):
        """summary.csv (and the OPK table) from the lean outcomes; the earlier run's reports not rewritten
        removed."""
        rows = (summary_row(outcome) for outcome in batch.outcomes)  # one row at a time: the text alone is held
        text = io.StringIO()
        writer = csv.DictWriter(text, SUMMARY_HEADER, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
        writer.writerows({"image": image, "status": "not run (cancelled)"} for image in batch.not_run)
        write_text_atomic(os.path.join(self.folder, "summary.csv"), text.getvalue(), overwrite=True)
        written = {os.path.join(self.folder, self.stems[o.image] + ext) for o in batch.succeeded for ext in (".json", ".html")}
        remove_quietly(*(path for path in self._previous if path not in written))
        if opk_table is not None:
            from pyproj import CRS

            write_opk_table(opk_table, batch, CRS.from_wkt(self.crs_wkt) if self.crs_wkt else None)


# Photos formatted at once into the omega/phi/kappa table.
OPK_BLOCK_PHOTOS = 256


def write_opk_table(path, batch, crs=None):
    """Orthority's exterior-parameter CSV (``filename,x,y,z,omega,phi,kappa``) of the photos of ``batch`` that
    were oriented, and its ``.prj`` beside it (the same files ``write_sidecars`` exports and
    ``read_orientation`` reads)."""
    from pyproj import CRS

    from .io.orientation_tables import format_orthority_csv, prj_text
    from .orientation import Orientation

    if crs is None:
        reports = [o.report for o in batch.succeeded]
        crs = (reports[0].get("crs") or {}) if reports else {}
        crs = CRS.from_wkt(crs["wkt"]) if crs.get("wkt") else None
    rows = batch.opk_rows()
    parts = []
    for start in range(0, max(len(rows), 1), OPK_BLOCK_PHOTOS):  # a block of orientations at a time: the text is held
        text = format_orthority_csv([Orientation.from_opk([x, y, z], [omega, phi, kappa], crs, image=image)
                                     for image, x, y, z, omega, phi, kappa in rows[start:start + OPK_BLOCK_PHOTOS]])
        parts.append(text if start == 0 else text.split("\n", 1)[1])  # the header once
    texts = {path: "".join(parts)}
    if crs is not None:
        texts[os.path.splitext(path)[0] + ".prj"] = prj_text(crs)
    write_all_or_nothing(texts)  # the table and its .prj together, or neither
