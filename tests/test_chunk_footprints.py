"""The footprints of a chunk of photos cast together (orient_many) are those each photo's own cast gives."""

from dataclasses import replace

import numpy as np
import pyproj
import pytest

from resection.core import GcpSet, orient
from resection.core.orient import _footprint, orient_many
from synthetic import map_scene

US_FEET_UTM_22S = "+proj=utm +zone=22 +south +datum=WGS84 +units=us-ft +no_defs"
SCENES = {
    "EPSG:32633": [(500000.0 + 3000.0 * k, 4100000.0 + 2000.0 * k, 200.0 + 50.0 * k) for k in range(6)],
    "EPSG:4326": [(15.0 + 0.03 * k, 37.0 - 0.02 * k, 300.0) for k in range(6)],
    US_FEET_UTM_22S: [(1640416.0 + 9000.0 * k, 22965879.0 - 6000.0 * k, 900.0) for k in range(6)],
}


def _block(crs, seed):
    """Six photos of one CRS in one GcpSet: four near nadir, one oblique (omega 40 degrees: a long footprint),
    and one so oblique (omega 55) that its border's top corners look at the horizon (no footprint)."""
    rng = np.random.default_rng(seed)
    points, camera = [], None
    for k, origin in enumerate(SCENES[crs]):
        opk = {4: (40.0, 3.0, 20.0), 5: (55.0, 3.0, 20.0)}.get(k, (rng.normal(0, 3), rng.normal(0, 3),
                                                                  rng.uniform(-180, 180)))
        gcps, camera, *_ = map_scene(rng, crs=crs, origin=origin, n=12, height=400.0 + 100.0 * k, opk_deg=opk)
        points += [replace(p, image=f"photo_{k}.jpg") for p in gcps.points]
    return GcpSet(points, pyproj.CRS(crs)), camera  # one CRS object, as read_gcps gives: one group of frames


@pytest.mark.parametrize("crs", list(SCENES), ids=["projected", "geographic", "US feet heights"])
def test_a_chunk_s_footprints_are_each_photo_s_own(crs):
    """orient_many casts the chunk's footprints together: each is what the photo's own cast (``_footprint``)
    gives for its pose, and the photo's warnings are orient's."""
    gcps, camera = _block(crs, seed=len(crs))
    answers = orient_many([(gcps.for_image(image), camera, image) for image in gcps.images], {"robust": True})
    for image, together in zip(gcps.images, answers):
        assert together.warnings == orient(gcps, camera, image=image).warnings
        frame, result = together.frame, together.resection
        expected = _footprint(together, frame, np.asarray(result.position), np.asarray(result.rotation),
                              frame.map_to_local(together.gcps.map_xyz), None, [])
        got = together.footprint
        if image == "photo_5.jpg":  # cast on its own, as orient does, which says why there is none
            assert got is None and expected is None
            assert "Part of the photo's border looks above the horizon" in together.warnings[-1]
            continue
        assert list(got) == list(expected) and got["surface"] == expected["surface"]
        assert got["area_on"] == expected["area_on"]
        assert np.abs(np.subtract(got["ring"], expected["ring"])).max() < 1e-6
        assert np.abs(np.subtract(got["ring_lonlat"], expected["ring_lonlat"])).max() < 1e-11
        assert got["area_m2"] == pytest.approx(expected["area_m2"], rel=1e-9)
        assert got["perimeter_m"] == pytest.approx(expected["perimeter_m"], abs=1e-6)
    oblique = answers[4].footprint["ring"]
    assert np.ptp(np.array(oblique)[:, 1]) > 3 * np.ptp(np.array(answers[0].footprint["ring"])[:, 1])


def test_rays_of_a_chunk_that_do_not_come_down_leave_only_their_photo_uncast():
    """A photo whose border looks above the horizon is marked, the others cast as one by one."""
    from resection.core.geodesy.photo_frame import PhotoFrame, PhotoFrames
    from resection.core.orientation import Orientation
    from resection.core.products.ground import _cast_few_on_constant, cast_many_on_constant
    from resection.core.rotation import opk_to_world_to_camera

    crs = "EPSG:32633"
    positions = np.array([[500000.0, 4100000.0, 1500.0], [503000.0, 4101000.0, 1400.0],
                          [506000.0, 4102000.0, 1300.0]])
    rotations = opk_to_world_to_camera(np.array([[2.0, -1.0, 30.0], [80.0, 0.0, 0.0], [-3.0, 2.0, 100.0]]))
    orientations = [Orientation(p, r, crs) for p, r in zip(positions, rotations)]
    frames = PhotoFrames(PhotoFrame(orientations[0]), positions, rotations)
    directions = np.array([[0.1, -0.2, 1.0], [0.3, 0.4, 1.0], [-0.5, 0.6, 1.0], [0.0, -0.6, 1.0]])
    camera_rays = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    rays = camera_rays @ frames.local_to_camera
    heights = np.array([250.0, 250.0, 300.0])
    points, ok = cast_many_on_constant(frames, heights, rays)
    assert ok.tolist() == [True, False, True]
    assert np.all(np.isnan(points[1]))
    for k in (0, 2):
        frame = PhotoFrame(orientations[k])
        alone = camera_rays @ frame.local_to_camera
        assert np.abs(alone - rays[k]).max() < 1e-12
        expected, _, _ = _cast_few_on_constant(frame, heights[k], alone)
        assert np.abs(points[k] - expected).max() < 1e-6
        assert np.abs(points[k, :, 2] - heights[k]).max() < 1e-3
    assert _cast_few_on_constant(PhotoFrame(orientations[1]), heights[1], camera_rays @ frames.local_to_camera[1]) is None
