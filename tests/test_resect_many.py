"""resect_many gives every photo resect's answer: the same pose (to rounding), flags, decisions, warnings,
statistics and covariance, the same refusals; photos the arrays cannot replicate are solved by resect."""

import numpy as np
import pytest

from resection.core import Camera, ResectionError, resect
from resection.core.solver.many import resect_many
from synthetic import aerial_scene


def _scenes(seed, count, blunders):
    rng = np.random.default_rng(seed)
    scenes = []
    for k in range(count):
        n = int(rng.choice([8, 12, 20, 20, 30]))
        offset = (500000.0, 4100000.0, 0.0) if k % 3 == 0 else (0.0, 0.0, 0.0)
        camera, _, _, xyz, pixels, _ = aerial_scene(rng, n=n, planar=k % 5 == 0)
        xyz = xyz + offset
        if blunders and k % 2 == 0:
            moved = rng.choice(n, max(1, n // 8), replace=False)
            pixels[moved] += rng.uniform(50, 400, (len(moved), 2)) * rng.choice([-1, 1], (len(moved), 2))
        if blunders and k % 7 == 0:
            pixels[:2] += rng.normal(0.0, 6.0, (2, 2))  # small ones, for the statistics to find
        scenes.append((camera, xyz, pixels))
    return scenes


def _resect_or_refusal(xyz, pixels, camera, robust):
    try:
        return resect(xyz, pixels, camera, robust=robust)
    except ResectionError as error:
        return error


def _same(single, batched, radius):
    assert type(single) is type(batched)
    if isinstance(single, ResectionError):
        assert str(single) == str(batched)
        return
    assert np.max(np.abs(single.position - batched.position)) <= 1e-6 * radius
    assert np.max(np.abs(single.covariance - batched.covariance)) <= 1e-6 * np.max(np.abs(single.covariance))
    np.testing.assert_array_equal(single.inliers, batched.inliers)
    assert single.decisions == batched.decisions
    assert single.warnings == batched.warnings
    assert single.iterations == batched.iterations
    np.testing.assert_allclose(single.history, batched.history, rtol=1e-6)
    np.testing.assert_allclose(single.test_values, batched.test_values, rtol=1e-4, atol=1e-9)
    assert abs(single.variance_factor - batched.variance_factor) <= 1e-6 * single.variance_factor
    assert single.dof == batched.dof and single.covariance_basis == batched.covariance_basis
    np.testing.assert_allclose(single.opk_deg, batched.opk_deg, atol=1e-7)


@pytest.mark.parametrize("robust", [True, False], ids=["robust", "plain"])
def test_resect_many_gives_every_photo_resects_answer(robust):
    scenes = _scenes(11 if robust else 12, 120, blunders=robust)
    stats = {}
    batched = resect_many([s[1] for s in scenes], [s[2] for s in scenes], [s[0] for s in scenes], robust=robust,
                          stats=stats)
    assert stats["arrays"] >= 80, stats  # most photos take the arrays; the rest are resect's by construction
    for (camera, xyz, pixels), answer in zip(scenes, batched):
        single = _resect_or_refusal(xyz, pixels, camera, robust)
        _same(single, answer, np.sqrt(np.mean(np.sum((xyz - xyz.mean(axis=0)) ** 2, axis=1))))


def test_resect_many_returns_refusals_and_hands_the_rest_to_resect():
    rng = np.random.default_rng(4)
    camera, _, _, xyz, pixels, _ = aerial_scene(rng, n=20)
    few = (xyz[:6], pixels[:6])  # fewer than FEW_POINTS: resect's extra starts
    line = (np.column_stack([np.arange(10.0), np.zeros(10), np.zeros(10)]), pixels[:10])  # collinear: refused
    nan = (xyz.copy(), pixels)
    nan[0][3, 2] = np.nan
    stats = {}
    results = resect_many([xyz, few[0], line[0], nan[0]], [pixels, few[1], line[1], nan[1]], camera, robust=True,
                          ids_list=[None, None, None, [f"p{i}" for i in range(20)]], stats=stats)
    assert stats == {"photos": 4, "arrays": 1, "refused by the checks": 2, "resect": 1,
                     "resect reasons": {"fewer than 8 or more than 64 GCPs": 1}}
    _same(resect(xyz, pixels, camera, robust=True), results[0], 1.0)
    _same(resect(*few, camera, robust=True), results[1], 1.0)
    for k, (points, pixel) in ((2, line), (3, nan)):
        with pytest.raises(ResectionError) as refusal:
            resect(points, pixel, camera, robust=True, ids=None if k == 2 else [f"p{i}" for i in range(20)])
        assert type(results[k]) is type(refusal.value) and str(results[k]) == str(refusal.value)
    assert "'p3'" in str(results[3])


def test_resect_many_per_photo_cameras_and_options_beyond_the_defaults():
    rng = np.random.default_rng(8)
    scenes = [aerial_scene(rng, n=15) for _ in range(6)]
    cameras = [Camera(4000, 3000, 4000.0), Camera(4000, 3000, 4000.0, k1=-0.01)] * 3
    pixels = [cameras[k].normalised_to_pixel(cameras[0].pixel_to_normalised(s[4])) for k, s in enumerate(scenes)]
    results = resect_many([s[3] for s in scenes], pixels, cameras, robust=True)
    for k, s in enumerate(scenes):
        _same(resect(s[3], pixels[k], cameras[k], robust=True), results[k], 1.0)
    stats = {}
    hinted = resect_many([s[3] for s in scenes], pixels, cameras, threshold_px=5.0, robust=True, stats=stats)
    assert stats["resect reasons"] == {"options beyond the defaults": 6}
    _same(resect(scenes[1][3], pixels[1], cameras[1], robust=True, threshold_px=5.0), hinted[1], 1.0)


def test_resect_many_hands_cameras_to_estimate_and_priors_to_resect():
    rng = np.random.default_rng(9)
    scenes = [aerial_scene(rng, n=15) for _ in range(3)]
    xyz, pixels = [s[3] for s in scenes], [s[4] for s in scenes]
    for options in ({"calibrate": "f"}, {"camera_position": scenes[0][1]}, {"attitude_deg": (0.0, 0.0, 0.0),
                                                                             "attitude_std_deg": (5.0, 5.0, 5.0)}):
        stats = {}
        results = resect_many(xyz, pixels, scenes[0][0], robust=True, stats=stats, **options)
        assert stats["resect reasons"] == {"options beyond the defaults": 3}
        for k in range(3):
            single = resect(xyz[k], pixels[k], scenes[0][0], robust=True, **options)
            _same(single, results[k], 1.0)
            assert (single.calibration is None) == (results[k].calibration is None)
    unknown = Camera(4000, 3000)  # no focal length and none to estimate: resect's refusal, photo by photo
    stats = {}
    results = resect_many(xyz, pixels, unknown, robust=True, stats=stats)
    assert stats["resect reasons"] == {"a camera without a focal length": 3}
    with pytest.raises(ResectionError) as refusal:
        resect(xyz[0], pixels[0], unknown, robust=True)
    assert all(type(r) is type(refusal.value) and str(r) == str(refusal.value) for r in results)


@pytest.mark.parametrize("robust", [True, False], ids=["robust", "plain"])
def test_resect_many_checks_over_the_chunk_refuse_and_warn_as_resect_does(robust):
    """Photos of one GCP count checked together: each that fails a check gets resect's refusal or warning,
    and the photos around it are solved in the arrays."""
    rng = np.random.default_rng(21)
    camera, _, _, xyz, pixels, _ = aerial_scene(rng, n=12)
    cases = {"good": (xyz, pixels, 1.0)}
    twice = xyz.copy(), pixels.copy()
    twice[0][5], twice[1][5] = twice[0][2], twice[1][2]  # one GCP listed twice
    cases["same point twice"] = (*twice, 1.0)
    ground = xyz.copy()
    ground[7] = ground[3]  # one ground point at two pixels
    cases["one ground point, two pixels"] = (ground, pixels, 1.0)
    pixel = pixels.copy()
    pixel[9] = pixel[1] + 1e-7  # two ground points on one pixel
    cases["two ground points, one pixel"] = (xyz, pixel, 1.0)
    cases["one point"] = (np.repeat(xyz[:1], 12, axis=0), pixels, 1.0)
    line = np.column_stack([np.linspace(0.0, 100.0, 12), np.linspace(0.0, 50.0, 12), np.zeros(12)])
    cases["collinear"] = (line, pixels, 1.0)
    # The camera in the plane of planar control: every ray in one plane.
    side = np.column_stack([rng.uniform(-50, 50, 12), np.full(12, 100.0), rng.uniform(0, 10, 12)])
    side_pixels = np.column_stack([2000.0 + side[:, 0] / side[:, 1] * 4000.0, np.full(12, 1500.0)])
    cases["rays in a plane"] = (np.column_stack([side[:, 0], side[:, 2], side[:, 1]]), side_pixels, 1.0)
    cases["infinite"] = (xyz, np.where(np.arange(12)[:, None] == 4, np.inf, pixels), 1.0)
    cases["zero sigma"] = (xyz, pixels, 0.0)
    names = list(cases) + ["good again"]
    cases["good again"] = (xyz, pixels + 0.25, 1.0)
    stats = {}
    batched = resect_many([cases[k][0] for k in names], [cases[k][1] for k in names], camera, robust=robust,
                          pixel_sigma_px=[cases[k][2] for k in names], stats=stats)
    refused = 0
    for name, answer in zip(names, batched):
        points, pixel_xy, sigma = cases[name]
        try:
            single = resect(points, pixel_xy, camera, robust=robust, pixel_sigma_px=sigma)
        except ResectionError as error:
            single = error
            refused += 1
        _same(single, answer, 100.0)
    assert refused >= 6 and stats["refused by the checks"] == refused
    assert stats["arrays"] == len(names) - refused, stats
    if robust:  # the coincidences are warned of, and robust estimation decides
        assert any("Robust estimation decides which" in w for w in batched[2].warnings)



@pytest.mark.parametrize("robust", [True, False], ids=["robust", "plain"])
def test_resect_many_runs_resects_further_rounds_of_starts_in_the_arrays(robust):
    """Photos whose first fit resect would look at again (without robust estimation a blunder of 150 to 400 px
    kept, so a loose fit; robust, fewer than 8 GCPs left agreeing) take resect's further rounds of starts
    (below the control plane, then a triple's poses and more directions) in the arrays, with resect's
    answer."""
    rng = np.random.default_rng(31)
    scenes = []
    for k in range(24):
        n = int(rng.choice([8, 10, 20] if robust else [16, 20, 30]))
        camera, _, _, xyz, pixels, _ = aerial_scene(rng, n=n, planar=k % 4 == 0)
        moved = rng.choice(n, 2 if robust and n == 10 else 1, replace=False)
        pixels[moved] += rng.uniform(150, 400, (len(moved), 2)) * rng.choice([-1, 1], (len(moved), 2))
        scenes.append((camera, xyz, pixels))
    stats = {}
    batched = resect_many([s[1] for s in scenes], [s[2] for s in scenes], [s[0] for s in scenes], robust=robust,
                          stats=stats)
    # Only the photos that resect would diagnose further (another model of the photo) leave the arrays.
    assert set(stats["resect reasons"]) <= {"a fit far beyond the noise (resect tries other models)"}, stats
    assert stats["arrays"] >= 16, stats
    looked_again = 0
    diagonal = np.hypot(scenes[0][0].width, scenes[0][0].height)
    for (camera, xyz, pixels), answer in zip(scenes, batched):
        single = _resect_or_refusal(xyz, pixels, camera, robust)
        _same(single, answer, np.sqrt(np.mean(np.sum((xyz - xyz.mean(axis=0)) ** 2, axis=1))))
        # Photos whose best fit is loose (without robust estimation they are refused as implausible, with the
        # RMSE in the words) or that keep fewer than 8 GCPs: their first fit got the further rounds.
        if isinstance(single, ResectionError):
            rmse = float(str(single).split("RMSE ")[1].split(" px")[0]) if "RMSE " in str(single) else 0.0
            looked_again += rmse > 0.005 * diagonal
        else:
            rmse = np.sqrt(np.mean(np.sum(single.residuals_px[single.inliers] ** 2, axis=1)))
            looked_again += bool(rmse > 0.005 * diagonal or single.n_inliers < 8)
    assert looked_again >= 8
