"""resection:orientbatch — every photo of a multi-photo GCP list (or of a folder of photos with one list)."""

import os

from qgis.core import (
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingOutputString,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterFolderDestination,
)

from . import outputs, styles
from .calibration import add_calibration_parameters, calibration_options, needs_no_focal, write_camera_file
from .fiducial_parameters import film_camera_file, has_fiducials
from .base import (
    FILE_BEHAVIOR_FOLDER,
    SOURCE_LINE,
    SOURCE_POINT,
    SOURCE_POLYGON,
    WKB_LINESTRING,
    WKB_POINT_Z,
    WKB_POLYGON_Z,
    ResectionAlgorithm,
    given,
    tr,
)
from .orient_image import add_solver_parameters, log_result, residual_scale, solver_options
from .parameters import (
    add_camera_parameters,
    add_gcp_parameters,
    missing_camera_source,
    missing_gcp_source,
    parse_camera,
    parse_crs,
    parse_gcps,
    qgis_crs,
)

PHOTO_EXTENSIONS = (".jpg", ".jpeg", ".tif", ".tiff", ".png", ".dng", ".jp2")
# A warning named at the end of a batch by its first words, up to this many characters.
WARNING_LEAD = 90


def _stem(name):
    from ..core.gcp import image_key

    return image_key(name)


class BatchWarnings:
    """The photos' warnings said once per batch: a warning is given with the first photo it comes with, and
    :meth:`close` then says once which other photos gave the same warning (the same CRS without a vertical
    part gives every photo the same words)."""

    def __init__(self, feedback):
        self.feedback = feedback
        self.photos = {}  # {warning: [photo, ...]} in the order met

    def warn(self, photo, warning):
        photos = self.photos.setdefault(warning, [])
        if not photos:
            self.feedback.pushWarning(tr(f"{photo}: {warning}"))
        photos.append(photo)

    def close(self, n_photos):
        from ..core.errors import listing

        for warning, photos in self.photos.items():
            if len(photos) < 2:
                continue
            lead = warning if len(warning) <= WARNING_LEAD else warning[:WARNING_LEAD].rsplit(" ", 1)[0] + " ..."
            others = ("all the other photos oriented" if len(photos) == n_photos else
                      f"{len(photos) - 1} other photos: {listing(photos[1:])}")
            self.feedback.pushInfo(tr(f"The warning of {photos[0]} \"{lead}\" holds for {others} too; said once."))


class OrientBatchAlgorithm(ResectionAlgorithm):
    NAME = "orientbatch"
    DISPLAY_NAME = "Orient many photos from one GCP list"

    def defineParameters(self):  # noqa: N802
        add_gcp_parameters(self)
        self.add(QgsProcessingParameterFile(
            "IMAGES_FOLDER", tr("Folder of photos (sizes and EXIF focal lengths)"), behavior=FILE_BEHAVIOR_FOLDER,
            optional=True))
        add_camera_parameters(self)
        add_solver_parameters(self)
        add_calibration_parameters(self, batch=True)
        self.add(QgsProcessingParameterFeatureSink(
            "OUTPUT_CAMERAS", tr("Camera positions"), SOURCE_POINT, optional=True, createByDefault=True))
        self.add(QgsProcessingParameterFeatureSink(
            "OUTPUT_GCPS", tr("GCPs with residuals"), SOURCE_POINT, optional=True, createByDefault=True))
        self.add(QgsProcessingParameterFeatureSink(
            "OUTPUT_RESIDUALS", tr("Residual vectors (exaggerated)"), SOURCE_LINE, optional=True,
            createByDefault=True))
        self.add(QgsProcessingParameterFeatureSink(
            "OUTPUT_FOOTPRINTS", tr("Photo footprints"), SOURCE_POLYGON, optional=True, createByDefault=True))
        self.add(QgsProcessingParameterFolderDestination(
            "OUTPUT_FOLDER", tr("Report folder (JSON and HTML per photo, summary.csv)"), optional=True,
            createByDefault=True))
        self.add(QgsProcessingParameterFileDestination(
            "OUTPUT_OPK", tr("Omega/phi/kappa table (Orthority CSV, with .prj)"), "CSV files (*.csv)",
            optional=True, createByDefault=True))
        for name, description in (("N_PHOTOS", "Photos in the batch"), ("N_OK", "Photos oriented"),
                                  ("N_FAILED", "Photos that failed")):
            self.addOutput(QgsProcessingOutputNumber(name, tr(description)))
        self.addOutput(QgsProcessingOutputString("FAILED", tr("Photos that failed, with the reason")))

    # --- inputs -----------------------------------------------------------------------------------------

    def photos_in_folder(self, parameters, context, gcps, feedback):
        """``{photo name in the GCP list: file path}`` for the photos of IMAGES_FOLDER named in the list."""
        folder = self.parameterAsFile(parameters, "IMAGES_FOLDER", context)
        if not os.path.isdir(folder):
            raise QgsProcessingException(tr(f"Folder of photos {folder!r} does not exist."))
        files = {_stem(name): os.path.join(folder, name) for name in sorted(os.listdir(folder))
                 if name.lower().endswith(PHOTO_EXTENSIONS)}
        listed = {_stem(image): image for image in gcps.images}
        unlisted = sorted(os.path.basename(files[key]) for key in set(files) - set(listed))
        if unlisted:
            feedback.pushInfo(tr(f"No GCPs in the list for {len(unlisted)} photo(s) of the folder: {', '.join(unlisted)}."))
        return {image: files.get(key) for key, image in listed.items()}

    def cameras(self, parameters, context, feedback, gcps, photo_files):
        """One Camera for every photo, or ``{photo: Camera}`` when photos come from a folder."""
        focal_optional = needs_no_focal(self, parameters, context)
        if has_fiducials(parameters):  # the film camera's certificate, read for each scan with its marks
            return film_camera_file(self, parameters, context), {}
        if not photo_files:
            return parse_camera(self, parameters, context, feedback, exif=False, focal_optional=focal_optional), {}
        cameras, failures = {}, {}
        from ..core.errors import ResectionError
        from ..core.io.rasters import raster_size

        for image, path in photo_files.items():
            if path is None:
                failures[image] = f"photo {image!r} is not in the folder of photos"
                continue
            try:
                # Read with rasterio: a QgsRasterLayer would leave its statistics in an .aux.xml beside the photo.
                size = raster_size(path)
                cameras[image] = parse_camera(self, parameters, context, feedback, path=path, size=size,
                                              focal_optional=focal_optional)
            except (QgsProcessingException, ResectionError) as error:
                failures[image] = str(error)
        return cameras, failures

    # --- run ----------------------------------------------------------------------------------------------

    def missing_inputs(self, parameters):
        return missing_gcp_source(parameters) or missing_camera_source(parameters, photos="IMAGES_FOLDER")

    def process(self, parameters, context, feedback):
        from ..core.batch import orient_batch, write_opk_table

        gcps = parse_gcps(self, parameters, context)
        photo_files = self.photos_in_folder(parameters, context, gcps, feedback) if given(parameters, "IMAGES_FOLDER") else {}
        camera, camera_failures = self.cameras(parameters, context, feedback, gcps, photo_files)
        images = gcps.images
        total = len(images)
        feedback.pushInfo(tr(f"{total} photo(s) in {gcps.source or 'the GCP list'}."))

        warnings = BatchWarnings(feedback)
        crs = parse_crs(self, parameters, context)
        layers = BatchLayers(self, parameters, context, crs or gcps.crs)
        first_camera = []  # the first oriented photo's camera, for the camera file of a shared camera

        def draw(outcome):
            if outcome.ok:
                log_result(feedback, outcome.report, warn=lambda warning: warnings.warn(outcome.image, warning))
                layers.add(outcome.report)
                if not first_camera:
                    first_camera.append(outcome.report["camera"])
            else:
                feedback.reportError(tr(f"{outcome.image}: {outcome.error}"), False)

        taken = []  # photos done by an earlier run into the folder, drawn from their reports there

        def resumed(outcome):
            taken.append(outcome.image)
            draw(outcome)

        def progress(done, count, outcome):
            feedback.setProgress(100.0 * done / max(total, 1))
            draw(outcome)

        calibration = calibration_options(self, parameters, context, crs or gcps.crs)
        if calibration.get("fiducials") is not None:
            calibration["fiducials"].require_photo_names([image for image in images if image not in camera_failures])
        if calibration.get("priors") and not photo_files:
            raise QgsProcessingException(tr("USE_PHOTO_METADATA needs the photos: give the folder of photos (IMAGES_FOLDER)."))
        shared = given(parameters, "SHARED_CAMERA") and self.parameterAsBoolean(parameters, "SHARED_CAMERA", context)
        if shared and isinstance(camera, dict):
            distinct = {str(c) for c in camera.values()}
            if len(distinct) > 1:
                raise QgsProcessingException(tr(
                    "SHARED_CAMERA needs one camera for all the photos, but the photos' sizes or EXIF focal lengths differ."))
            camera = next(iter(camera.values()))
        folder = self.parameterAsString(parameters, "OUTPUT_FOLDER", context) if given(parameters, "OUTPUT_FOLDER") else None
        opk_path = self.parameterAsFileOutput(parameters, "OUTPUT_OPK", context) if given(parameters, "OUTPUT_OPK") else None
        # The reports stream into the folder and the layers take each photo as it finishes; the result keeps a
        # lean summary per photo.
        batch = orient_batch(gcps, camera, images=images, progress=progress, cancel=feedback.isCanceled, crs=crs,
                             shared_camera=shared, photo_files=photo_files if calibration.get("priors") else None,
                             report_folder=folder, opk_table=opk_path if folder is not None else None,
                             keep_reports=False, failures=camera_failures, finish_cancelled=True, resumed=resumed,
                             input_files={f"the input {name}": path for name, path in self.input_files(parameters).items()},
                             **solver_options(self, parameters, context), **calibration)
        warnings.close(len(batch.succeeded))
        if taken:
            from ..core.batch import JOURNAL

            feedback.pushInfo(tr(
                f"{len(taken)} photo(s) were done by an earlier run of the same inputs into {folder}: taken from "
                f"its reports, not oriented again (remove {JOURNAL} there to orient every photo again)."))
        failed = {o.image: o for o in batch.failed}
        if batch.cancelled:
            feedback.pushWarning(tr(
                f"Cancelled after {len(batch.outcomes)} of {len(images)} photo(s): the outputs hold those only; "
                f"not run: {', '.join(batch.not_run)}."))
        results = layers.close()
        if folder is not None:
            results["OUTPUT_FOLDER"] = folder
        if opk_path is not None:
            if folder is None:
                write_opk_table(opk_path, batch, crs=as_pyproj(crs or gcps.crs))
            results["OUTPUT_OPK"] = opk_path
        if batch.shared_camera is not None:
            feedback.pushInfo(tr(f"One camera for {batch.shared_camera.n_photos} photos: " + ", ".join(
                f"{name} {getattr(batch.shared_camera.camera, name):.6g} +- {std:.3g}"
                for name, std in batch.shared_camera.std.items())))
            results.update(write_camera_file(self, parameters, context, first_camera[0],
                                             f"estimated from the GCPs of {batch.shared_camera.n_photos} photos")
                           if first_camera else {})
        results.update({
            "N_PHOTOS": total,
            "N_OK": len(batch.succeeded),
            "N_FAILED": len(failed),
            "FAILED": "\n".join(f"{image}: {o.error}" for image, o in failed.items()),
        })
        return results


def as_pyproj(crs):
    """A pyproj CRS of ``crs`` (None stays None)."""
    if crs is None:
        return None
    from ..core.io.gcps.common import to_crs

    return to_crs(crs)


class BatchLayers:
    """The batch's layers (camera positions, GCPs with residuals, residual vectors, footprints), written as
    photos finish: each oriented photo's features go to the sinks when its report comes, so that no report is
    held for the layers' sake.

    The residual vectors of all the photos share one exaggeration, so that they compare: RESIDUAL_SCALE when
    given, else the smallest automatic scale (:func:`~resection.core.products.residual_vectors.batch_scale`)
    of the first :data:`SCALE_PHOTOS` photos oriented (of all of them in a smaller batch), whose reports are
    held until then; later photos are drawn at that scale, without a second pass."""

    SCALE_PHOTOS = 64

    def __init__(self, algorithm, parameters, context, crs):
        self.context = context
        self.scale = residual_scale(algorithm, parameters, context)
        self.waiting = []
        crs = qgis_crs(crs)
        self.fields = {name: outputs.make_fields(fields) for name, fields in (
            ("camera", outputs.CAMERA_FIELDS), ("gcps", outputs.GCP_FIELDS), ("residuals", outputs.RESIDUAL_FIELDS),
            ("footprint", outputs.FOOTPRINT_FIELDS))}
        self.sinks = {}
        for name, style, wkb in (("OUTPUT_CAMERAS", "camera", WKB_POINT_Z), ("OUTPUT_GCPS", "gcps", WKB_POINT_Z),
                                 ("OUTPUT_RESIDUALS", "residuals", WKB_LINESTRING),
                                 ("OUTPUT_FOOTPRINTS", "footprint", WKB_POLYGON_Z)):
            sink, dest = algorithm.parameterAsSink(parameters, name, context, self.fields[style], wkb, crs)
            if sink is not None:
                self.sinks[style] = (name, sink, dest)

    def add(self, report):
        """One oriented photo's features (held with the first photos until the exaggeration is fixed)."""
        if self.scale is not None:
            self._write(report)
            return
        self.waiting.append(report)
        if len(self.waiting) >= self.SCALE_PHOTOS:
            self._fix_scale()

    def _fix_scale(self):
        from ..core.products.residual_vectors import batch_scale

        self.scale = batch_scale(self.waiting)
        waiting, self.waiting = self.waiting, []
        for report in waiting:
            self._write(report)

    def _write(self, report):
        if "camera" in self.sinks:
            outputs.add_features(self.sinks["camera"][1], [outputs.camera_feature(report, self.fields["camera"])])
        if "gcps" in self.sinks or "residuals" in self.sinks:
            points, lines, _ = outputs.gcp_features(report, self.fields["gcps"], self.fields["residuals"], self.scale)
            for style, features in (("gcps", points), ("residuals", lines)):
                if style in self.sinks:
                    outputs.add_features(self.sinks[style][1], features)
        if "footprint" in self.sinks:
            outputs.add_features(self.sinks["footprint"][1], [outputs.footprint_feature(report, self.fields["footprint"])])

    def close(self):
        """The photos still held written; returns {output name: destination}, each styled on load."""
        if self.scale is None:
            self._fix_scale()
        results = {}
        sinks, self.sinks = self.sinks, {}
        for style, (name, sink, dest) in sinks.items():
            sink.flushBuffer()
            results[name] = dest
            styles.style_on_load(self.context, dest, style, exaggeration=self.scale if style == "residuals" else None)
        sinks.clear()  # the last references: each file is finished as its sink goes
        return results
