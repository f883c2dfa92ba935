"""The consensus stops sampling triples once an all-inlier triple is certain enough: the rule's probability,
and the same inliers and blunders as trying every one of the 100 triples, photo by photo and over many."""

from math import comb

import numpy as np
import pytest

from resection.core import resect
from resection.core.solver import robust
from resection.core.solver.batched import consensus_many
from resection.core.solver.many import resect_many
from resection.core.solver.robust import MAX_SAMPLES, STOP_PROBABILITY, consensus, exhaustive, stop_sampling
from synthetic import aerial_scene


def _scenes(seed, count, n_choices, fractions, size_px=(150.0, 400.0)):
    """Aerial scenes with a known set of blunders: (camera, xyz, pixels, blunder flags)."""
    rng = np.random.default_rng(seed)
    scenes = []
    for k in range(count):
        n = int(rng.choice(n_choices))
        camera, _, _, xyz, pixels, _ = aerial_scene(rng, n=n, planar=k % 5 == 0)
        blunders = np.zeros(n, bool)
        blunders[rng.choice(n, int(round(fractions[k % len(fractions)] * n)), replace=False)] = True
        pixels[blunders] += rng.uniform(*size_px, (blunders.sum(), 2)) * rng.choice([-1, 1], (blunders.sum(), 2))
        scenes.append((camera, xyz, pixels, blunders))
    return scenes


def _local(xyz):
    centred = xyz - xyz.mean(axis=0)
    return centred / np.sqrt(np.mean(np.sum(centred**2, axis=1)))


def test_the_stop_rule_is_the_probability_of_no_all_inlier_triple():
    # One blunder in 20: a triple is clean with probability C(19, 3) / C(20, 3) = 0.85; 10 triples leave
    # 0.15^10 = 6e-9 of none clean.
    assert stop_sampling(19, 20, 10)
    assert (1 - comb(19, 3) / comb(20, 3)) ** 10 <= STOP_PROBABILITY
    # 30 % blunders (14 of 20 good): 0.68^k falls below 2e-6 between 30 and 40 triples.
    assert not stop_sampling(14, 20, 30) and stop_sampling(14, 20, 40)
    # Half blunders: a triple is clean with probability C(50, 3) / C(100, 3) = 0.12, so even the 100 triples
    # leave 2.5e-6 and all of them are tried.
    assert not stop_sampling(50, 100, MAX_SAMPLES) and not stop_sampling(10, 20, MAX_SAMPLES)
    # A support of three or fewer never stops it.
    assert not np.any(stop_sampling(np.array([0, 1, 2, 3]), 20, 100))
    # Few GCPs: every triple is tried in order (not a random draw), so the rule does not apply.
    assert exhaustive(9) and not exhaustive(10)


def _every_triple(monkeypatch):
    """The consensus made to try all of its triples (the sampling before it stopped early)."""
    monkeypatch.setattr(robust, "stop_sampling", lambda support, n, drawn: np.zeros(np.shape(support), bool))


@pytest.mark.parametrize("size_px", [(150.0, 400.0), (20.0, 60.0)], ids=["large blunders", "small blunders"])
def test_stopping_early_gives_resects_answer_of_every_triple_tried(size_px, monkeypatch):
    """The consensus's first inliers may differ at the margin (a best pose over more triples fits its 40 %
    quantile tighter, so its first cut is tighter), but data snooping then settles on the same GCPs: the
    same flags and decisions, the same pose; and they are the planted blunders."""
    scenes = _scenes(5, 100, [12, 20, 30], [0.0, 0.05, 0.1, 0.3, 0.45], size_px)
    early = [resect(xyz, pixels, camera, robust=True) for camera, xyz, pixels, _ in scenes]
    _every_triple(monkeypatch)
    found = 0
    for (camera, xyz, pixels, blunders), answer in zip(scenes, early):
        every = resect(xyz, pixels, camera, robust=True)
        np.testing.assert_array_equal(answer.inliers, every.inliers)
        assert answer.decisions == every.decisions
        radius = np.sqrt(np.mean(np.sum((xyz - xyz.mean(axis=0)) ** 2, axis=1)))
        assert np.max(np.abs(answer.position - every.position)) <= 1e-6 * radius
        found += np.array_equal(answer.inliers, ~blunders)
    assert found >= 97  # the planted blunders, exactly, in all but the odd scene (as with every triple)


def test_stopping_early_over_many_photos_is_each_photos_own(monkeypatch):
    """consensus_many stops each photo after the block the single-photo consensus stops it at: the same
    inliers, threshold and pose, photo by photo; the final answers are those of every triple tried."""
    scenes = _scenes(6, 120, [20], [0.0, 0.05, 0.3, 0.45])
    local = np.stack([_local(s[1]) for s in scenes])
    pixels = np.stack([s[2] for s in scenes])
    rays = np.stack([s[0].pixel_to_ray(s[2]) for s in scenes])
    camera = scenes[0][0]
    early = consensus_many(local, pixels, rays, camera)
    for k in range(len(scenes)):
        inliers, threshold, (position, _) = consensus(local[k], pixels[k], rays[k], camera)
        np.testing.assert_array_equal(inliers, early.inliers[k])
        assert threshold == pytest.approx(early.threshold[k], rel=1e-6)
        np.testing.assert_allclose(position, early.positions[k], atol=1e-6)
    answers = resect_many([s[1] for s in scenes], [s[2] for s in scenes], camera, robust=True)
    _every_triple(monkeypatch)
    for (_, xyz, pixels_k, _), answer in zip(scenes, answers):
        every = resect(xyz, pixels_k, camera, robust=True)
        np.testing.assert_array_equal(answer.inliers, every.inliers)


def test_an_a_priori_sigma_looser_than_the_noise_does_not_stop_the_sampling_on_small_blunders(monkeypatch):
    """A pixel sigma of 10 px given for 0.5 px of noise, 8 of 20 GCPs off by 15-40 px: the support that may
    stop the sampling is counted within the 95 % radius of the smaller of the a-priori sigma and the pose's
    own, so these blunders do not pass for support; the answers are those of every triple tried, photo by
    photo and in the arrays. (Counted within 3.7 a-priori sigmas, 2 of these 300 photos kept every blunder.)"""
    rng = np.random.default_rng(1)
    scenes = []
    for _ in range(300):
        camera, _, _, xyz, pixels, _ = aerial_scene(rng, n=20, noise_px=0.5)
        blunders = np.zeros(20, bool)
        blunders[rng.choice(20, 8, replace=False)] = True
        pixels[blunders] += rng.uniform(15.0, 40.0, (8, 2)) * rng.choice([-1, 1], (8, 2))
        scenes.append((camera, xyz, pixels))
    camera = scenes[0][0]
    early = [resect(xyz, pixels, camera, robust=True, pixel_sigma_px=10.0) for _, xyz, pixels in scenes]
    many = resect_many([s[1] for s in scenes], [s[2] for s in scenes], camera, robust=True, pixel_sigma_px=10.0)
    _every_triple(monkeypatch)
    for (_, xyz, pixels), answer, in_arrays in zip(scenes, early, many):
        every = resect(xyz, pixels, camera, robust=True, pixel_sigma_px=10.0)
        np.testing.assert_array_equal(answer.inliers, every.inliers)
        np.testing.assert_array_equal(in_arrays.inliers, every.inliers)
