"""The local frames of a chunk's photos made together are those each photo's control gets on its own."""

import numpy as np
import pyproj
import pytest

from resection.core.errors import InputError
from resection.core.geodesy.frames import LocalFrame

US_FEET_UTM_22S = "+proj=utm +zone=22 +south +datum=WGS84 +units=us-ft +no_defs"
CASES = {
    "EPSG:32633": ([500000.0, 4100000.0, 200.0], [500.0, 500.0, 30.0], [1000.0, 700.0, 0.0]),
    "EPSG:4326": ([179.99, 37.0, 200.0], [0.01, 0.01, 30.0], [0.004, 0.01, 0.0]),  # across the antimeridian
    US_FEET_UTM_22S: ([1640416.0, 22965879.0, 900.0], [1500.0, 1500.0, 90.0], [3000.0, 2000.0, 0.0]),
}


@pytest.mark.parametrize("crs", list(CASES), ids=["projected", "geographic", "US feet"])
def test_frames_made_together_are_each_control_s_own_bit_for_bit(crs):
    base, spread, shift = (np.array(v) for v in CASES[crs])
    rng = np.random.default_rng(5)
    crs = pyproj.CRS(crs)
    sets = [base + k * shift + spread * rng.uniform(-1.0, 1.0, (12, 3)) for k in range(7)]
    sets[0][:, 0] = np.where(np.arange(12) % 2, sets[0][:, 0], sets[0][:, 0] - (360.0 if crs.is_geographic else 0.0))
    frames, local = LocalFrame.many_at_centroids(crs, sets)
    for frame, local_xyz, xyz in zip(frames, local, sets):
        alone = LocalFrame.at_centroid(crs, xyz)
        assert np.array_equal(frame.origin_map_xyz, alone.origin_map_xyz)
        assert np.array_equal(frame.origin_geographic, alone.origin_geographic)
        assert np.array_equal(local_xyz, alone.map_to_local(xyz))
        assert np.array_equal(frame.local_to_map(local_xyz[:3]), alone.local_to_map(local_xyz[:3]))
        assert frame.warnings == alone.warnings and frame.heights == alone.heights


def test_a_point_proj_cannot_take_fails_the_chunk_as_it_fails_its_frame():
    crs = pyproj.CRS("EPSG:32633")
    good = np.array([[500000.0, 4100000.0, 200.0], [500100.0, 4100100.0, 210.0]])
    bad = np.array([[500000.0, 4100000.0, 200.0], [5e12, 4100100.0, 210.0]])
    with pytest.raises(InputError, match="PROJ could not transform"):
        LocalFrame.at_centroid(crs, bad).map_to_local(bad)
    with pytest.raises(InputError, match="PROJ could not transform"):
        LocalFrame.many_at_centroids(crs, [good, bad])


def test_a_photo_whose_control_proj_cannot_take_is_refused_alone_in_its_chunk():
    """orient_many places the chunk's controls together; one that PROJ cannot take is refused as orient
    refuses it, and the others are oriented as orient orients them."""
    from dataclasses import replace

    from resection.core import GcpSet, orient
    from resection.core.orient import orient_many
    from synthetic import map_scene

    rng = np.random.default_rng(8)
    crs = pyproj.CRS("EPSG:32633")
    points = []
    for k in range(3):
        gcps, camera, *_ = map_scene(rng, crs="EPSG:32633", origin=(500000.0 + 2000.0 * k, 4100000.0, 200.0))
        points += [replace(p, image=f"photo_{k}.jpg", x=p.x + (1e8 if k == 1 else 0.0)) for p in gcps.points]
    gcps = GcpSet(points, crs)
    answers = orient_many([(gcps.for_image(image), camera, image) for image in gcps.images], {"robust": True})
    with pytest.raises(InputError) as alone:
        orient(gcps, camera, image="photo_1.jpg")
    assert isinstance(answers[1], InputError) and str(answers[1]) == str(alone.value)
    for k in (0, 2):
        expected = orient(gcps, camera, image=f"photo_{k}.jpg")
        assert np.allclose(answers[k].position, expected.position, rtol=0, atol=1e-6)
        assert answers[k].warnings == expected.warnings


def test_a_crs_given_by_name_places_a_chunk_as_the_set_in_that_crs_does():
    """``crs`` given as text to orient and orient_many for a GCP set without one (or with another, which it
    replaces, saying so): the answers are those of the set read in that CRS, the photos of a chunk placed
    together on one CRS object, and each photo's own warnings only."""
    from dataclasses import replace

    from resection.core import GcpSet, orient
    from resection.core.orient import orient_many
    from synthetic import map_scene

    rng = np.random.default_rng(9)
    points = []
    for k in range(3):
        gcps, camera, *_ = map_scene(rng, crs="EPSG:32633", origin=(500000.0 + 2000.0 * k, 4100000.0, 200.0))
        points += [replace(p, image=f"photo_{k}.jpg") for p in gcps.points]
    in_crs = GcpSet(points, pyproj.CRS("EPSG:32633"))
    for given in (GcpSet(points), GcpSet(points, pyproj.CRS("EPSG:32632"))):
        jobs = [(given, camera, image) for image in given.images]
        answers = orient_many(jobs, {"robust": True, "crs": "EPSG:32633"})
        assert len({id(answer.frame.crs) for answer in answers}) == 1
        for image, answer in zip(given.images, answers):
            expected = orient(in_crs, camera, image=image)
            alone = orient(given, camera, image=image, crs="EPSG:32633")
            for result in (answer, alone):
                assert np.allclose(result.position, expected.position, rtol=0, atol=1e-6)
                replaced = [w for w in result.warnings if "replaces the GCP list's own" in w]
                assert [w for w in result.warnings if w not in replaced] == expected.warnings
                assert len(replaced) == (given.crs is not None)
    assert isinstance(orient_many(jobs, {"crs": "EPSG:99999999"})[0], InputError)
