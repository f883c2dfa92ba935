"""The patch cast (many rays solved in the DEM patches they cross) against the march and known answers."""

import numpy as np
import pytest
from rasterio.transform import from_origin

from resection.core import Orientation
from resection.core.geodesy.photo_frame import PhotoFrame
from resection.core.products import ground
from resection.core.products.monoplot import hidden_by
from resection.core.products.patch_cast import PatchCaster, caster_for

import monoplot_scenes as scenes


def _rays(orientation, frame, columns, rows):
    pixels = ground.photo_grid(orientation.camera, columns, rows)
    return orientation.camera.pixel_to_ray(pixels) @ frame.local_to_camera


def _height_above(surface, map_xyh):
    return map_xyh[:, 2] - surface.height_at(map_xyh[:, 0], map_xyh[:, 1])


def _first_crossing_checked(frame, surface, direction, distance, samples=20001):
    """Whether ``distance`` along ``direction`` is on the surface and the ray is nowhere below it before,
    sampled every 1/20000 of the way on the rays' map polynomials (the Earth model both casters share,
    within 1 mm of PROJ), independently of either caster's search."""
    ray_map = ground.RayCaster(frame, surface).ray_map
    t = np.linspace(0.0, distance, samples)
    map_xyh = ray_map.at(ray_map.compose(direction[None, :]), t[None, :] / ray_map.scale)[0]
    above = _height_above(surface, map_xyh)
    return abs(above[-1]) < 1e-6 and not np.any(above[:-1] <= -1e-9)  # NaN: over a void, neither


def _assert_as_the_march(frame, surface, rays):
    """Same status as the march for every ray and the same point where both hit: within 1e-6 m, or
    (grazing rays) on the same crossing with the march's point within its stopping tolerance (1e-7 m of
    height) of the surface and the patch cast's on it; except where the march passed over a crossing
    between two of its samples: there the patch cast's crossing comes first and is a crossing. Returns
    the statuses, distances and points."""
    march = ground.RayCaster(frame, surface)
    points, distance, status = PatchCaster(frame, surface, march).cast(rays)
    march_points, march_distance, march_status = march.cast(rays, threads=1)
    both = np.flatnonzero((status == ground.HIT) & (march_status == ground.HIT))
    gap = np.abs(distance[both] - march_distance[both])
    grazing = both[(gap > 1e-6) & (gap < 1e-3)]
    assert np.all(np.abs(_height_above(surface, march_points[grazing])) <= 1.01e-7)
    assert np.all(np.abs(_height_above(surface, points[grazing])) <= 1e-9)
    differ = np.union1d(both[gap >= 1e-3], np.flatnonzero(status != march_status))
    assert len(differ) <= 0.01 * len(rays)
    for i in differ:
        assert status[i] == ground.HIT and (march_status[i] != ground.HIT or distance[i] < march_distance[i])
        assert _first_crossing_checked(frame, surface, rays[i], distance[i])
    same = both[gap <= 1e-6]
    assert len(same) >= 0.9 * len(both)
    np.testing.assert_allclose(points[same], march_points[same], atol=1e-6, rtol=0)
    assert np.all(np.isnan(points[status != ground.HIT]))
    return status, distance, points


@pytest.fixture(scope="module")
def ridge_surface(tmp_path_factory):
    dem = scenes.write_ridge_dem(tmp_path_factory.mktemp("ridge") / "ridge.tif")
    return dem


def _ridge_frame(height):
    position = np.array([scenes.RIDGE_ORIGIN[0], scenes.RIDGE_ORIGIN[1], height])
    orientation = Orientation(position, scenes.ridge_world_to_camera(), "EPSG:32633", camera=scenes.RIDGE_CAMERA)
    return orientation, PhotoFrame(orientation)


def test_over_the_ridge_as_the_march_with_sky_ground_beyond_the_dem_and_the_ridge_in_front(ridge_surface):
    orientation, frame = _ridge_frame(scenes.RIDGE_POSITION[2])
    surface = ground.read_dem_surface(ridge_surface, orientation.crs, frame=frame)
    rays = _rays(orientation, frame, 240, 160)
    status, distance, points = _assert_as_the_march(frame, surface, rays)
    # Looking 80 degrees from the nadir: the top of the photo is sky, the sides see past the DEM's edges.
    counts = np.bincount(status, minlength=3)
    assert counts[ground.HIT] > 10_000 and counts[ground.ABOVE_HORIZON] > 1000 and counts[ground.MISSED] > 1000
    # The first intersection: nothing lands in the stretch the ridge hides.
    start, end = scenes.ridge_shadow()
    offsets = points[status == ground.HIT, 0] - scenes.RIDGE_ORIGIN[0]
    assert not np.any((offsets > start + 1.0) & (offsets < end - 60.0))
    assert np.any(offsets > end + 10.0) and np.any((offsets > start - 300.0) & (offsets < start))


def test_a_camera_below_the_crest_as_the_march(ridge_surface):
    # 150 m up, below the 200 m crest: the rays start below the DEM's highest point.
    orientation, frame = _ridge_frame(150.0)
    surface = ground.read_dem_surface(ridge_surface, orientation.crs, frame=frame)
    rays = _rays(orientation, frame, 240, 160)
    status, distance, points = _assert_as_the_march(frame, surface, rays)
    hit = status == ground.HIT
    # The ridge's front slope stops every ray that reaches it: none lands behind the crest.
    assert hit.sum() > 5000 and np.all(points[hit, 0] - scenes.RIDGE_ORIGIN[0] <= scenes.RIDGE_X + 1e-6)


def test_what_the_ridge_hides_as_with_the_march(ridge_surface):
    orientation, frame = _ridge_frame(scenes.RIDGE_POSITION[2])
    surface = ground.read_dem_surface(ridge_surface, orientation.crs, frame=frame)
    offsets = np.linspace(600.0, 5500.0, 2000)
    x = scenes.RIDGE_ORIGIN[0] + offsets
    y = scenes.RIDGE_ORIGIN[1] + np.linspace(-400.0, 400.0, 2000)
    local = frame.ellipsoidal_to_local(x, y, scenes.ridge_heights(offsets))
    patches = PatchCaster(frame, surface)
    hidden = hidden_by(patches, local)
    # Where the march sees a point the patch cast hides, its line of sight clips the crest between two of
    # the march's samples: the crossing is checked, and lies before the point.
    differ = np.flatnonzero(hidden != hidden_by(ground.RayCaster(frame, surface), local))
    assert len(differ) <= 5 and hidden[differ].all()
    directions = local[differ] / np.linalg.norm(local[differ], axis=1)[:, None]
    _, distance, _ = patches.cast(directions)
    for direction, crossing in zip(directions, distance):
        assert _first_crossing_checked(frame, surface, direction, crossing)
    assert np.all(distance < np.linalg.norm(local[differ], axis=1) - 2.5)
    start, end = scenes.ridge_shadow()
    assert hidden[(offsets > start + 30) & (offsets < end - 100)].all()
    assert not hidden[(offsets < start - 10) | (offsets > end + 30)].any()


def test_the_curved_block_within_a_tenth_of_a_millimetre_of_its_truth_and_as_the_march(curved):
    scene, orientation = curved
    frame = PhotoFrame(orientation)
    surface = ground.read_dem_surface(scene.dem, orientation.crs, frame=frame)
    rays = orientation.camera.pixel_to_ray(scene.pixel_xy) @ frame.local_to_camera
    status, _, points = _assert_as_the_march(frame, surface, rays)
    assert np.all(status == ground.HIT)
    assert np.linalg.norm(ground.to_map_heights(frame, points) - scene.ground_xyz, axis=1).max() < 1e-4


def _plane_with_voids():
    """A tilted plane (exact under bilinear interpolation) on 10 m cells in a local Cartesian frame, with
    two square voids."""
    transform = from_origin(-1000.0, 1000.0, 10.0, 10.0)
    cols, rows = np.meshgrid(np.arange(200) + 0.5, np.arange(200) + 0.5)
    x, y = transform.c + cols * 10.0, transform.f - rows * 10.0
    heights = 50.0 + 0.05 * x - 0.02 * y
    heights[60:80, 60:90] = np.nan
    heights[120:126, 130:133] = np.nan
    return ground.Surface(heights=heights, transform=transform)


def _assert_on_the_plane(orientation, columns=200, rows=200):
    """The patch cast (and the march) of a grid of the photo's rays on :func:`_plane_with_voids` against
    the known answer: each ray meets the plane at t = (50 + 0.05 x0 - 0.02 y0 - z0) / (dz - 0.05 dx +
    0.02 dy), a hit where that point is ahead of the camera and on the DEM. Returns the count of hits
    and of rays that meet no ground."""
    surface = _plane_with_voids()
    frame = PhotoFrame(orientation)
    rays = _rays(orientation, frame, columns, rows)
    status, distance, points = _assert_as_the_march(frame, surface, rays)
    x0, y0, z0 = orientation.position
    with np.errstate(divide="ignore"):
        t = (50.0 + 0.05 * x0 - 0.02 * y0 - z0) / (rays[:, 2] - 0.05 * rays[:, 0] + 0.02 * rays[:, 1])
    plane = orientation.position + t[:, None] * rays
    on_surface = (t > 0) & np.isfinite(surface.height_at(plane[:, 0], plane[:, 1]))
    np.testing.assert_array_equal(status == ground.HIT, on_surface)
    np.testing.assert_allclose(points[on_surface], plane[on_surface], atol=1e-6, rtol=0)
    np.testing.assert_allclose(distance[on_surface], t[on_surface], atol=1e-6, rtol=0)
    return int(on_surface.sum()), int((~on_surface).sum())


def test_a_dem_with_voids_meets_the_plane_exactly_and_nothing_through_the_voids():
    orientation = Orientation(np.array([30.0, -40.0, 1500.0]), np.diag([1.0, -1.0, -1.0]), None,
                              camera=scenes.Camera(400, 400, 300.0))
    hits, misses = _assert_on_the_plane(orientation)
    assert hits > 30_000 and misses > 500


@pytest.mark.parametrize("kappa_deg", [30.0, 45.0, 90.0, 160.0])
def test_a_photo_turned_about_its_axis_meets_the_plane_exactly(kappa_deg):
    # The patches' bounds are boxes in a frame turned to the DEM's columns: the same answers at any kappa.
    kappa = np.radians(kappa_deg)
    turn = np.array([[np.cos(kappa), np.sin(kappa), 0.0], [-np.sin(kappa), np.cos(kappa), 0.0], [0.0, 0.0, 1.0]])
    orientation = Orientation(np.array([30.0, -40.0, 1500.0]), turn @ np.diag([1.0, -1.0, -1.0]), None,
                              camera=scenes.Camera(400, 300, 300.0))
    hits, misses = _assert_on_the_plane(orientation)
    assert hits > 20_000 and misses > 500


def _looking_west(easting):
    """A photo 400 m up at ``easting`` over :func:`_plane_with_voids`, looking west 60 degrees from the nadir."""
    forward = np.array([-np.sin(np.radians(60.0)), 0.0, -np.cos(np.radians(60.0))])
    right = np.array([0.0, 1.0, 0.0])
    return Orientation(np.array([easting, 20.0, 400.0]), np.vstack([right, np.cross(forward, right), forward]), None,
                       camera=scenes.Camera(300, 200, 250.0))


def test_a_photo_looking_away_from_the_dem_centre_meets_the_plane_exactly():
    # West of the DEM's centre, looking west: the DEM's centre is behind the camera (its columns' direction
    # is then taken at the photo's centre); the rays leave the DEM or meet it.
    hits, misses = _assert_on_the_plane(_looking_west(-300.0), 300, 200)
    assert hits > 10_000 and misses > 5_000


def test_rays_that_all_pass_beyond_the_dem_edge_meet_nothing():
    # Near the DEM's west edge, looking west: patches bound the rays (those near the edge may be crossed)
    # but every ray meets the plane beyond the DEM.
    hits, misses = _assert_on_the_plane(_looking_west(-850.0), 300, 200)
    assert hits == 0 and misses == 300 * 200


def test_a_level_camera_over_the_grid_as_the_march_beyond_the_dem_and_above_the_horizon():
    surface = _plane_with_voids()
    # Looking north, level: half the photo is sky, the other half meets the plane or leaves the DEM.
    orientation = Orientation(np.array([0.0, -900.0, 120.0]), np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]]),
                              None, camera=scenes.Camera(300, 200, 150.0))
    frame = PhotoFrame(orientation)
    rays = _rays(orientation, frame, 300, 200)
    status, _, _ = _assert_as_the_march(frame, surface, rays)
    counts = np.bincount(status, minlength=3)
    assert counts[ground.ABOVE_HORIZON] > 20_000 and counts[ground.MISSED] > 1000 and counts[ground.HIT] > 10_000


def test_a_single_row_of_cells_has_no_patch_to_meet():
    transform = from_origin(-100.0, 5.0, 10.0, 10.0)
    surface = ground.Surface(heights=np.zeros((1, 20)), transform=transform)
    frame = PhotoFrame(Orientation(np.array([0.0, 0.0, 100.0]), np.diag([1.0, -1.0, -1.0]), None))
    rays = np.array([[0.0, 0.0, -1.0], [0.3, 0.0, -0.95]])
    points, distance, status = PatchCaster(frame, surface).cast(rays / np.linalg.norm(rays, axis=1)[:, None])
    np.testing.assert_array_equal(status, ground.RayCaster(frame, surface).cast(rays, threads=1)[2])
    assert np.all(status != ground.HIT) and np.all(np.isnan(points))


def test_the_patch_cast_serves_many_rays_and_the_march_few():
    surface = _plane_with_voids()
    frame = PhotoFrame(Orientation(np.zeros(3) + [0, 0, 1000.0], np.eye(3), None))
    patches = 199 * 199
    assert isinstance(caster_for(frame, surface, patches), PatchCaster)
    assert type(caster_for(frame, surface, patches // 100)) is ground.RayCaster
    assert type(caster_for(frame, ground.Surface.constant(10.0), 10**7)) is ground.RayCaster


def _cast_camera_as_cast(frame, surface, camera_xy):
    """cast_camera of camera-frame points (x, y, 1) against cast of their unit rays: the same status, and
    the same points and distances within 1e-8 m (two spellings of the same ray polynomials)."""
    camera_xy = np.asarray(camera_xy, float)
    rays = ground.local_rays(frame, camera_xy)
    patches = PatchCaster(frame, surface)
    points, distance, status = patches.cast_camera(camera_xy)
    expected_points, expected_distance, expected_status = patches.cast(rays)
    np.testing.assert_array_equal(status, expected_status)
    np.testing.assert_allclose(points, expected_points, atol=1e-8, rtol=0)
    np.testing.assert_allclose(distance, expected_distance, atol=1e-8, rtol=0)
    # The rays themselves: unit, and through (x, y, 1) in the camera frame.
    camera_rays = rays @ frame.local_to_camera.T
    np.testing.assert_allclose(np.linalg.norm(rays, axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(camera_rays[:, :2] / camera_rays[:, 2:], camera_xy, rtol=1e-12, atol=1e-12)
    return status


def test_rays_given_in_the_camera_frame_meet_the_ground_as_their_unit_directions(ridge_surface, curved):
    # The ridge seen from above and from below its crest (sky, ground beyond the DEM, the ridge in front),
    # with rays beyond MAX_OFF_AXIS_DEG from the axis (marched), and the curved block (a ray map of degree 3).
    for height in (scenes.RIDGE_POSITION[2], 150.0):
        orientation, frame = _ridge_frame(height)
        surface = ground.read_dem_surface(ridge_surface, orientation.crs, frame=frame)
        camera_xy = orientation.camera.pixel_to_normalised(ground.photo_grid(orientation.camera, 120, 80))
        camera_xy = np.vstack([camera_xy, [[12.0, 0.5], [-0.3, 15.0], [0.0, 0.0]]])  # 85-86 degrees off the axis
        status = _cast_camera_as_cast(frame, surface, camera_xy)
        assert np.bincount(status, minlength=3)[ground.HIT] > 1000
    scene, orientation = curved
    frame = PhotoFrame(orientation)
    surface = ground.read_dem_surface(scene.dem, orientation.crs, frame=frame)
    assert PatchCaster(frame, surface).ray_map.degree > 2
    status = _cast_camera_as_cast(frame, surface, orientation.camera.pixel_to_normalised(scene.pixel_xy))
    assert np.all(status == ground.HIT)
