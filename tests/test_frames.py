"""The local east-north-up frame: round trips, checks against GeographicLib and pyproj, heights."""

import warnings

import numpy as np
import pyproj
import pytest
from geographiclib.geodesic import Geodesic
from pyproj.transformer import TransformerGroup

from resection.core.errors import InputError
from resection.core.geodesy.frames import LocalFrame


def block(crs, centre_xy, half_width, heights=(0.0, 300.0), n=7):
    """A grid of n x n points around a centre in ``crs``, with heights spread over ``heights``."""
    u = np.linspace(-half_width, half_width, n)
    x, y = np.meshgrid(centre_xy[0] + u, centre_xy[1] + u)
    z = np.linspace(*heights, x.size)
    return np.column_stack([x.ravel(), y.ravel(), z])


ROUND_TRIP_CASES = {
    # UTM 22S over the Curitiba data, a 10 km block.
    "EPSG:32722": block("EPSG:32722", (677000.0, 7183000.0), 5000.0, (850.0, 950.0)),
    # British National Grid (OSGB36, Airy ellipsoid), a 20 km block.
    "EPSG:27700": block("EPSG:27700", (530000.0, 180000.0), 10000.0),
    # WGS 84 3D longitude, latitude, ellipsoidal height, about 10 km.
    "EPSG:4979": block("EPSG:4979", (13.4, 52.5), 0.05, (30.0, 5030.0)),
}


@pytest.mark.parametrize("crs", sorted(ROUND_TRIP_CASES))
def test_round_trip_map_local_map_is_below_a_millimetre(crs):
    map_xyz = ROUND_TRIP_CASES[crs]
    frame = LocalFrame.at_centroid(crs, map_xyz)
    local = frame.map_to_local(map_xyz)
    back = frame.local_to_map(local)
    if frame.is_projected:
        horizontal_error_m = np.abs(back[:, :2] - map_xyz[:, :2]).max()
    else:
        horizontal_error_m = np.radians(np.abs(back[:, :2] - map_xyz[:, :2]).max()) * 6.4e6
    assert horizontal_error_m < 1e-3
    assert np.abs(back[:, 2] - map_xyz[:, 2]).max() < 1e-3
    # The local frame is centred on the control: the centroid maps to the origin.
    assert np.allclose(frame.map_to_local(frame.origin_map_xyz), 0.0, atol=1e-6)


def _geoid_grid(path, lon0, lat0, nodes=41, spacing_deg=0.05):
    """A small geoid-undulation GeoTIFF that PROJ can use: N = 40 m + 2 m/deg east + 1 m/deg north."""
    import rasterio
    from rasterio.transform import from_origin

    lon = lon0 + spacing_deg * np.arange(nodes)
    lat = lat0 - spacing_deg * np.arange(nodes)
    undulation = 40.0 + 2.0 * (lon[None, :] - lon0) + 1.0 * (lat[:, None] - lat0)
    with rasterio.open(
        path, "w", driver="GTiff", width=nodes, height=nodes, count=1, dtype="float32", crs="EPSG:4979",
        transform=from_origin(lon0 - spacing_deg / 2, lat0 + spacing_deg / 2, spacing_deg, spacing_deg),
    ) as dataset:
        dataset.write(undulation.astype("float32"), 1)
    return lambda lon_deg, lat_deg: 40.0 + 2.0 * (lon_deg - lon0) + 1.0 * (lat_deg - lat0)


def test_compound_crs_with_a_geoid_grid_converts_heights_and_round_trips(tmp_path):
    """Orthometric heights through a geoid grid (one made here, so the test needs no downloaded grid)."""
    undulation = _geoid_grid(tmp_path / "geoid.tif", 8.0, 47.0)
    crs = pyproj.CRS(f"+proj=utm +zone=32 +datum=WGS84 +geoidgrids={tmp_path / 'geoid.tif'} +vunits=m +type=crs")
    assert crs.is_compound
    map_xyz = block(crs, (500000.0, 5150000.0), 5000.0, (400.0, 2400.0))
    frame = LocalFrame.at_centroid(crs, map_xyz)
    back = frame.local_to_map(frame.map_to_local(map_xyz))
    assert np.abs(back - map_xyz).max() < 1e-3
    lon_lat_h = frame.map_to_geographic(map_xyz)
    expected_h = map_xyz[:, 2] + undulation(lon_lat_h[:, 0], lon_lat_h[:, 1])
    assert np.abs(lon_lat_h[:, 2] - expected_h).max() < 1e-3
    assert "geoid.tif" in frame.heights
    assert not frame.warnings


def _egm96_available():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # pyproj's note of the missing grid
        group = TransformerGroup(
            pyproj.CRS("EPSG:32631+5773"), pyproj.CRS("EPSG:4979"), always_xy=True, allow_ballpark=False
        )
    return bool(group.transformers)


def test_compound_egm96_is_used_when_installed_and_named_when_missing():
    """EPSG:32631+5773 (UTM 31N + EGM96 height) at (0 E, 0 N), where the EGM96 undulation is +17.16 m.

    Debian's proj-data ships egm96_15.gtx; the pyproj wheels ship no grids. With the grid the round trip holds
    and H = 0 becomes h = 17.16 m; without it orienting is refused with the grid's name.
    """
    crs = "EPSG:32631+5773"
    easting, northing = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:32631", always_xy=True).transform(0.0, 0.0)
    map_xyz = block(crs, (easting + 5000.0, northing + 5000.0), 5000.0)
    if _egm96_available():
        frame = LocalFrame.at_centroid(crs, map_xyz)
        back = frame.local_to_map(frame.map_to_local(map_xyz))
        assert np.abs(back - map_xyz).max() < 1e-3
        h = frame.map_to_geographic([easting, northing, 0.0])[2]
        assert h == pytest.approx(17.16, abs=0.05)
        assert "EGM96" in frame.heights
    else:
        with pytest.raises(InputError, match="us_nga_egm96_15.tif"):
            LocalFrame.at_centroid(crs, map_xyz)


def test_horizontal_distances_and_azimuths_match_geographiclib():
    """On the ellipsoid, east-north distances are geodesic distances shortened by s^3 / (6 R^2) (4 mm at 10 km),
    and the azimuths are the geodesic ones; the up coordinate drops by about s^2 / (2 R)."""
    lon0, lat0 = -49.25, -25.45
    geodesic = Geodesic.WGS84
    azimuths = np.arange(0.0, 360.0, 30.0)
    distances = np.array([500.0, 2000.0, 10000.0])
    ends = [geodesic.Direct(lat0, lon0, a, s) for a in azimuths for s in distances]
    map_xyz = np.array([[lon0, lat0, 0.0]] + [[e["lon2"], e["lat2"], 0.0] for e in ends])
    frame = LocalFrame("EPSG:4979", map_xyz[0])
    local = frame.map_to_local(map_xyz[1:])
    s = np.tile(distances, azimuths.size)
    horizontal = np.hypot(local[:, 0], local[:, 1])
    assert np.abs(horizontal - s).max() < 0.01
    azimuth = np.degrees(np.arctan2(local[:, 0], local[:, 1])) % 360.0
    assert np.abs((azimuth - np.repeat(azimuths, distances.size) + 180.0) % 360.0 - 180.0).max() < 1e-6
    drop = -local[:, 2]
    assert np.allclose(drop, s**2 / (2 * 6.37e6), rtol=0.01)


def test_utm_distances_match_geographiclib_despite_the_grid_scale():
    """Grid distances in UTM are off by the scale factor (0.9996 near the central meridian, 40 cm per km);
    the local frame's are not."""
    map_xyz = np.array([[500000.0, 7180000.0, 0.0], [508000.0, 7186000.0, 0.0]])
    frame = LocalFrame.at_centroid("EPSG:32722", map_xyz)
    lon_lat = frame.map_to_geographic(map_xyz)
    s12 = Geodesic.WGS84.Inverse(lon_lat[0, 1], lon_lat[0, 0], lon_lat[1, 1], lon_lat[1, 0])["s12"]
    local = frame.map_to_local(map_xyz)
    chord = np.linalg.norm(local[1] - local[0])
    grid = np.linalg.norm(map_xyz[1] - map_xyz[0])
    assert abs(chord - s12) < 0.01  # the chord is shorter by s^3 / (24 R^2) = 0.1 mm
    assert abs(grid - s12) > 3.0


@pytest.mark.parametrize("crs, xy", [("EPSG:32722", (690000.0, 7190000.0)), ("EPSG:27700", (540000.0, 190000.0))])
def test_meridian_convergence_matches_pyproj_factors(crs, xy):
    frame = LocalFrame(crs, [xy[0], xy[1], 100.0])
    point = [xy[0] + 3000.0, xy[1] - 2000.0, 150.0]
    lon, lat, _ = frame.map_to_geographic(point)
    expected = pyproj.Proj(crs).get_factors(lon, lat).meridian_convergence
    assert frame.meridian_convergence_deg(point) == pytest.approx(expected, abs=1e-5)
    assert abs(expected) > 0.5  # far enough from the central meridian for the check to mean something


def test_grid_and_enu_axes_at_a_point():
    """At a point 7 km from the origin, grid up and ENU up are both the ellipsoid normal there, tilted from the
    origin's vertical by the angle the distance subtends (7 km / 6371 km = 0.063 deg); at the origin ENU is the
    local frame itself."""
    origin = [677000.0, 7183000.0, 900.0]
    frame = LocalFrame("EPSG:32722", origin)
    point = [682000.0, 7188000.0, 975.0]
    grid_to_local = frame.grid_to_local(point)
    enu_to_local = frame.enu_to_local(point)
    for rotation in (grid_to_local, enu_to_local):
        assert np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(rotation) == pytest.approx(1.0)
    assert np.allclose(grid_to_local[:, 2], enu_to_local[:, 2], atol=1e-7)
    tilt_deg = np.degrees(np.arccos(enu_to_local[2, 2]))
    assert tilt_deg == pytest.approx(np.degrees(np.hypot(5000.0, 5000.0) / 6.37e6), rel=0.01)
    assert np.allclose(frame.enu_to_local(origin), np.eye(3), atol=1e-9)


def test_horizontal_only_crs_takes_heights_as_ellipsoidal_and_says_so():
    frame = LocalFrame("EPSG:32722", [677000.0, 7183000.0, 900.0])
    assert "ellipsoidal" in frame.heights and "assumed" in frame.heights
    assert any("no vertical component" in w and "EPSG:32722+5773" in w for w in frame.warnings)
    # The height goes through unchanged as the ellipsoidal height.
    assert frame.map_to_geographic([677000.0, 7183000.0, 900.0])[2] == pytest.approx(900.0, abs=1e-6)


def test_no_crs_means_a_local_cartesian_frame():
    map_xyz = np.array([[10.0, 20.0, 3.0], [14.0, 26.0, 5.0]])
    frame = LocalFrame.at_centroid(None, map_xyz)
    assert frame.is_local and frame.opk_frame == "local Cartesian"
    assert np.allclose(frame.map_to_local(map_xyz), map_xyz - map_xyz.mean(axis=0))
    assert np.allclose(frame.local_to_map(frame.map_to_local(map_xyz)), map_xyz)
    assert np.allclose(frame.grid_to_local(map_xyz[0]), np.eye(3))


def test_bad_crs_is_refused_clearly():
    with pytest.raises(InputError, match="Unknown CRS"):
        LocalFrame("EPSG:999999", [0.0, 0.0, 0.0])
    with pytest.raises(InputError, match="not a map CRS"):
        LocalFrame("EPSG:4978", [0.0, 0.0, 0.0])


def test_horizontal_crs_and_linear_unit_helpers():
    from resection.core.geodesy import dem, frames
    from resection.core.products import ground

    assert ground.horizontal_crs is frames.horizontal_crs is dem.horizontal_crs  # one helper, not three
    assert frames.horizontal_crs("EPSG:4326+3855").to_epsg() == 4326
    assert frames.horizontal_crs(pyproj.CRS("EPSG:32633")).to_epsg() == 32633
    assert frames.metres_per_unit("EPSG:2227+6360") == pytest.approx(1200.0 / 3937.0, rel=1e-12)  # US feet
    assert frames.metres_per_unit("EPSG:32633") == 1.0 and frames.metres_per_unit(None) == 1.0
    with pytest.raises(InputError, match="geographic"):
        frames.metres_per_unit("EPSG:4326")


def test_a_crs_named_again_is_the_same_object_and_a_bad_name_is_refused_each_time():
    """as_crs gives the same CRS object for the same text or EPSG code (so its transformers, kept per CRS
    object, are built once for all the calls that name it), a different one for another name of the same
    CRS, and refuses a bad name every time it is given."""
    from resection.core.geodesy.frames import as_crs

    first = as_crs("EPSG:32633")
    assert as_crs("EPSG:32633") is first and as_crs(32633) is as_crs(32633)
    assert as_crs(32633) is not first and as_crs(32633) == first
    assert as_crs(first) is first and as_crs(None) is None
    assert as_crs({"proj": "utm", "zone": 33, "datum": "WGS84"}) == pyproj.CRS("+proj=utm +zone=33 +datum=WGS84")
    for _ in range(2):
        with pytest.raises(InputError, match="Unknown CRS 'EPSG:99999999'"):
            as_crs("EPSG:99999999")
