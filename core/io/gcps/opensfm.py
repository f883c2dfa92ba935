"""OpenSfM ``ground_control_points.json``.

Layout (OpenSfM io.read_ground_control_points)::

    {"points": [{"id": "0",
                 "position": {"latitude": 52.52, "longitude": 13.40, "altitude": 14.9},   <- optional
                 "observations": [{"shot_id": "02.jpg", "projection": [-0.0157, -0.0625]}]}]}

Projections are OpenSfM's normalised image coordinates: origin at the image centre, x right, y down, the
larger side of the image = 1. OpenSfM's features.denormalized_image_coordinates gives
``px = x_n * max(w, h) - 0.5 + w / 2`` with the OpenCV origin (centre of the top-left pixel = (0, 0)); in
GDAL terms (corner origin) that is ``col = x_n * max(w, h) + w / 2``, ``row = y_n * max(w, h) + h / 2``.
So the image size is needed: ``image_size=(w, h)`` (or ``{shot_id: (w, h)}``), or the photos beside the file
(same folder or ``images/``), whose size is read with GDAL.

Positions are WGS84 latitude/longitude (EPSG:4326; x = longitude) and the altitude as given (NaN when
absent). A point without a position cannot control a resection: it is skipped, with a note.
"""

import json
import math
import os

from .common import at, fail, image_size_for, to_crs
from ...errors import InputError
from ...gcp import GcpRows, image_key

FORMAT = "opensfm"


def parse(path, text, image=None, image_size=None):
    """(points, crs, warnings) of an OpenSfM ground_control_points.json."""
    try:
        document = json.loads(text)
    except json.JSONDecodeError as error:
        raise fail(path, error.lineno, f"is not valid JSON ({error.msg}, column {error.colno}): correct it.") from None
    if not isinstance(document, dict) or not isinstance(document.get("points"), list):
        raise fail(
            path, None,
            "is JSON but not an OpenSfM ground_control_points.json: it needs a top-level \"points\" list of "
            "{\"id\", \"position\": {\"latitude\", \"longitude\", \"altitude\"}, \"observations\": "
            "[{\"shot_id\", \"projection\": [x, y]}]}."
        )
    warnings, points, no_position = [], GcpRows(), []
    wanted = image_key(image) if image is not None else None
    sizes = {}
    for index, entry in enumerate(document["points"]):
        if not isinstance(entry, dict):
            raise fail(path, None, f"points[{index}] is {type(entry).__name__}, not an object with id, position and observations.")
        gcp_id = str(entry.get("id", f"gcp{index + 1}"))
        position = entry.get("position")
        observations = entry.get("observations", [])
        if not isinstance(observations, list):
            raise fail(path, None, f"GCP {gcp_id!r}: \"observations\" must be a list of {{\"shot_id\", \"projection\"}}.")
        if not position:
            no_position.append(gcp_id)
            continue
        if not isinstance(position, dict):
            raise fail(path, None, f"GCP {gcp_id!r}: \"position\" must be {{\"latitude\", \"longitude\", \"altitude\"}}.")
        lat = _number(position, "latitude", path, gcp_id)
        lon = _number(position, "longitude", path, gcp_id)
        alt = _number(position, "altitude", path, gcp_id, missing=math.nan)
        for number, observation in enumerate(observations):
            if not isinstance(observation, dict) or "shot_id" not in observation:
                raise fail(path, None, f"GCP {gcp_id!r}: observation {number} has no \"shot_id\".")
            shot = str(observation["shot_id"])
            if wanted is not None and image_key(shot) != wanted:
                continue
            projection = observation.get("projection")
            if (
                not isinstance(projection, (list, tuple))
                or len(projection) != 2
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in projection)
            ):
                raise fail(
                    path, None,
                    f"GCP {gcp_id!r} in photo {shot!r}: \"projection\" is {projection!r}; it must be two finite "
                    "normalised coordinates [x, y]."
                )
            if shot not in sizes:
                sizes[shot] = _size_of(shot, path, image_size)
            width, height = sizes[shot]
            scale = max(width, height)
            col = projection[0] * scale + width / 2.0
            row = projection[1] * scale + height / 2.0
            points.add(gcp_id, lon, lat, alt, col, row, image=shot)
    if no_position:
        warnings.append(
            f"{at(path)}: {len(no_position)} GCP(s) without a position are skipped (they cannot control a "
            f"resection): {', '.join(repr(i) for i in no_position)}."
        )
    return points, to_crs("EPSG:4326"), warnings


def _number(mapping, key, path, gcp_id, missing=None):
    if key not in mapping or mapping[key] is None:
        if missing is not None:
            return missing
        raise fail(path, None, f"GCP {gcp_id!r}: the position has no {key}; give latitude, longitude (and altitude).")
    value = mapping[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise fail(path, None, f"GCP {gcp_id!r}: {key} is {value!r}, not a finite number: correct it.")
    return float(value)


def _size_of(shot, path, image_size):
    """(width, height) of a photo: from image_size, else from the photo found beside the file."""
    size = image_size_for(image_size, shot)
    if size is not None:
        return size
    folder = os.path.dirname(os.path.abspath(path))
    for candidate in (os.path.join(folder, shot), os.path.join(folder, "images", shot)):
        if os.path.isfile(candidate):
            return _raster_size(candidate)
    raise InputError(
        f"{at(path)}: the projections of photo {shot!r} are normalised by the image size, which is not known: "
        "pass image_size=(width, height), or put the photo beside the file (or in images/)."
    )


def _raster_size(image_path):
    from .. import rasters

    try:
        with rasters.open_raster(image_path) as raster:
            return float(raster.width), float(raster.height)
    except rasters.raster_errors() as error:
        raise InputError(f"Photo {image_path} cannot be read ({rasters.gdal_detail(error)}): pass "
                         "image_size=(width, height).") from None
