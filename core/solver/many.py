"""Many photos at once: :func:`resect_many` gives each photo the answer :func:`~.resect.resect` gives it.

Photos are grouped by their number of GCPs and their camera; each group goes through the solver's stages
as arrays over its photos (:mod:`.batched`), in chunks of :data:`CHUNK_PHOTOS`. The stages are resect's own
default path: the checks and the centred frame (as array tests over the chunk; a photo failing one is
checked alone by :func:`~.resect._prepare`, so that its refusal or warning is resect's), with ``robust``
the consensus over the same seeded three-point samples, resect's rounds of starts (above the control
plane; for a photo whose fits may have missed the best root, below it, then a triple's poses and more
directions: every (photo, start) of a round in one set of arrays, :class:`_Rounds`), the closed-form
attitude, the refinements, the consensus pose's refinement as the last candidate, data snooping, the
statistics and the plausibility checks (a fit failing the global test short of
:func:`~.plausibility.worth_diagnosing` gets its warning here).

A photo whose answer the arrays cannot replicate goes to ``resect`` itself, whole, so that every photo's
answer is resect's: fewer than :data:`~.resect.FEW_POINTS` GCPs or more than
:data:`~.inner_product.ALL_PAIRS_UP_TO` (resect then tries more starts, or pairs GCPs by a seeded draw), a
fit failing the global test far beyond the noise (:func:`~.plausibility.worth_diagnosing`: resect then
tries other models of the GCPs), weights that differ between GCPs or weighted control, a threshold, a hint
or the collinearity attitude, a camera to estimate or pose priors (:mod:`.calibrate`), and any stage that
ends without a pose (the refusal is resect's to word). ``stats`` (a dict) receives how many photos took the
arrays and how many went to resect, by reason.
"""

from collections import Counter

import numpy as np

from ..checks import IDENTICAL_OBJECT_FRACTION, IDENTICAL_PIXEL_PX
from ..errors import ResectionError
from . import plausibility
from .batched import (
    assess_many,
    closed_form_attitude_many,
    consensus_many,
    in_front_many,
    inner_product_many,
    principal_normals,
    project_many,
    refine_many,
    snoop_many,
)
from .inner_product import ALL_PAIRS_UP_TO
from .refine import PoseFit
from .resect import (
    FEW_POINTS,
    MIN_DEPTH,
    ONE_MORE_LOOK_FRACTION,
    START_DISTANCE,
    _Candidate,
    _ControlFrame,
    _conclude,
    _fallback_starts,
    _prepare,
    _triple_starts,
    resect,
)
from .robust import MIN_POINTS

# Photos solved together in one set of arrays: large enough that numpy's per-call cost is shared, small
# enough that the arrays (about 10 kB per photo of 20 GCPs at the largest stage) stay in cache-sized chunks.
CHUNK_PHOTOS = 256


def resect_many(object_xyz_list, pixel_xy_list, cameras, robust=False, ids_list=None, seed=0, max_iterations=200,
                pixel_sigma_px=1.0, stats=None, **options):
    """:func:`~.resect.resect` of many photos: a list with, per photo, its :class:`~.resect.ResectionResult` or
    the :class:`~.errors.ResectionError` resect raises for it (returned, not raised, so one bad photo does not
    stop the others).

    ``object_xyz_list`` and ``pixel_xy_list``: one (n_i, 3) and (n_i, 2) array per photo; ``cameras``: one
    :class:`~.camera.Camera` for all or one per photo; ``ids_list``: per photo the GCP ids (or None);
    ``pixel_sigma_px``: one number, or one value per photo (a number or one per GCP). Other keyword
    arguments are resect's and go to it unchanged (a photo with any of them is solved by resect itself).
    """
    count = len(object_xyz_list)
    if len(pixel_xy_list) != count:
        raise ValueError(f"{count} object point arrays but {len(pixel_xy_list)} pixel arrays.")
    cameras = list(cameras) if isinstance(cameras, (list, tuple)) else [cameras] * count
    ids_list = list(ids_list) if ids_list is not None else [None] * count
    sigmas = (list(pixel_sigma_px) if isinstance(pixel_sigma_px, (list, tuple)) else [pixel_sigma_px] * count)
    stats = stats if stats is not None else {}
    reasons = Counter()
    results = [None] * count
    common = dict(robust=robust, seed=seed, max_iterations=max_iterations)
    # Any of resect's options set (a threshold, a hint, weighted control, a camera to estimate, pose priors...)
    # takes the photos off the default path the arrays replicate.
    defaults = all(value is None for key, value in options.items() if key != "attitude") and \
        options.get("attitude", "closed-form") == "closed-form"

    def by_resect(k, reason):
        reasons[reason] += 1
        try:
            results[k] = resect(object_xyz_list[k], pixel_xy_list[k], cameras[k], ids=ids_list[k],
                                pixel_sigma_px=sigmas[k], **common, **options)
        except ResectionError as error:
            results[k] = error

    def prepare(k):
        """Photo ``k`` checked and framed alone (resect's own _prepare): its refusal, resect, or a problem."""
        try:
            problem = _prepare(object_xyz_list[k], pixel_xy_list[k], cameras[k], robust, None, None, ids_list[k],
                               "closed-form", None, max_iterations, sigmas[k], None)
        except ResectionError as error:
            results[k] = error
            reasons["refused by the checks"] += 1
            return
        n = len(problem.object_xyz)
        if not problem.uniform:
            by_resect(k, "weights that differ between GCPs")
        elif n < FEW_POINTS or n > ALL_PAIRS_UP_TO:
            by_resect(k, f"fewer than {FEW_POINTS} or more than {ALL_PAIRS_UP_TO} GCPs")
        else:
            prepared.setdefault((n, cameras[k]), []).append((k, problem))

    def solve(batch, members):
        for k, (result, reason) in zip(members, _solve_chunk(batch, cameras[members[0]], robust, seed, max_iterations)):
            if reason is not None:
                by_resect(k, reason)
            else:
                results[k] = result
                reasons["arrays"] += 1

    screened, prepared = {}, {}
    screening = isinstance(max_iterations, (int, np.integer)) and max_iterations >= 1
    for k in range(count):
        if not defaults:
            by_resect(k, "options beyond the defaults")
        elif not cameras[k].has_focal:
            by_resect(k, "a camera without a focal length")
        else:
            arrays = _screenable(object_xyz_list[k], pixel_xy_list[k], ids_list[k], sigmas[k]) if screening else None
            if arrays is None:
                prepare(k)
            else:
                screened.setdefault((len(arrays[0]), cameras[k]), []).append((k, arrays))
    for (n, camera), members in screened.items():
        for start in range(0, len(members), CHUNK_PHOTOS):
            chunk = members[start:start + CHUNK_PHOTOS]
            batch = _Batch.screened([m[1] for m in chunk], [ids_list[k] for k, _ in chunk], camera)
            for k, _ in (chunk[i] for i in np.flatnonzero(~batch.clear)):
                prepare(k)
            if batch.clear.any():
                solve(batch.take(batch.clear), [k for (k, _), clear in zip(chunk, batch.clear) if clear])
    for members in prepared.values():
        for start in range(0, len(members), CHUNK_PHOTOS):
            chunk = members[start:start + CHUNK_PHOTOS]
            solve(_Batch.of_problems([p for _, p in chunk]), [k for k, _ in chunk])
    stats.update({"photos": count, "arrays": reasons.pop("arrays", 0),
                  "refused by the checks": reasons.pop("refused by the checks", 0),
                  "resect": sum(reasons.values()), "resect reasons": dict(reasons)})
    return results


def _screenable(object_xyz, pixel_xy, ids, pixel_sigma_px):
    """(object_xyz, pixel_xy, sigma) as float arrays when the photo's shapes suit the arrays' checks (n GCPs
    within the arrays' range, one pixel sigma, ids matching), else None (the photo is checked alone)."""
    try:
        object_xyz = np.asarray(object_xyz, dtype=float)
        pixel_xy = np.asarray(pixel_xy, dtype=float)
        sigma = np.asarray(pixel_sigma_px, dtype=float)
    except (TypeError, ValueError):
        return None
    n = len(object_xyz) if object_xyz.ndim == 2 else 0
    if (object_xyz.shape != (n, 3) or pixel_xy.shape != (n, 2) or not FEW_POINTS <= n <= ALL_PAIRS_UP_TO
            or sigma.ndim != 0 or (ids is not None and len(ids) != n)):
        return None
    return object_xyz, pixel_xy, float(sigma)


class _Frame(_ControlFrame):
    """A control frame whose centroid and scale were computed with the chunk's (as _ControlFrame computes them)."""

    def __init__(self, centroid, scale):
        self.centroid, self.scale = centroid, scale


class _Batch:
    """One chunk's photos as the arrays take them: (P, n, ...) GCPs as given, in each photo's centred and scaled
    frame, and their rays; per photo its pixel sigma, frame, ids, warnings and weights."""

    def __init__(self, object_xyz, pixel_xy, local_xyz, rays, sigma, frames, ids, warnings, clear=None):
        self.object_xyz, self.pixel_xy, self.local_xyz, self.rays, self.sigma = object_xyz, pixel_xy, local_xyz, rays, sigma
        self.frames, self.ids, self.warnings = frames, ids, warnings
        self.clear = np.ones(len(sigma), bool) if clear is None else clear

    @property
    def weights(self):
        n = self.local_xyz.shape[1]
        return [(np.full(n, s), None) for s in self.sigma]

    @classmethod
    def of_problems(cls, problems):
        return cls(np.stack([p.object_xyz for p in problems]), np.stack([p.pixel_xy for p in problems]),
                   np.stack([p.local_xyz for p in problems]), np.stack([p.rays for p in problems]),
                   np.array([p.weights[0][0] for p in problems]), [p.frame for p in problems],
                   [p.ids for p in problems], [p.warnings for p in problems])

    @classmethod
    def screened(cls, arrays, ids, camera):
        """resect's checks of photos with equal GCP counts as array tests, and their frames. ``clear`` marks the
        photos that pass every test with a margin; the others are left for _prepare alone, which refuses them
        or words their warnings as resect does (the margins only send more photos there)."""
        object_xyz = np.stack([a[0] for a in arrays])
        pixel_xy = np.stack([a[1] for a in arrays])
        sigma = np.array([a[2] for a in arrays])
        count, n = object_xyz.shape[:2]
        margin = 1.01
        with np.errstate(invalid="ignore", over="ignore"):
            clear = (np.all(np.isfinite(object_xyz), axis=(1, 2)) & np.all(np.isfinite(pixel_xy), axis=(1, 2))
                     & np.isfinite(sigma) & (sigma > 0))
            size = np.maximum(1.0, np.max(np.abs(object_xyz), axis=(1, 2)))
            spread = np.max(np.abs(object_xyz - object_xyz[:, :1]), axis=(1, 2))
            clear &= spread > margin * IDENTICAL_OBJECT_FRACTION * size
            # No two GCPs on one ground point or one pixel (resect refuses or, robust, warns).
            first, second = np.triu_indices(n, k=1)
            ground = np.sqrt(np.sum((object_xyz[:, first] - object_xyz[:, second]) ** 2, axis=2))
            image = np.sqrt(np.sum((pixel_xy[:, first] - pixel_xy[:, second]) ** 2, axis=2))
            clear &= np.all(ground > margin * IDENTICAL_OBJECT_FRACTION * size[:, None], axis=1)
            clear &= np.all(image > margin * IDENTICAL_PIXEL_PX, axis=1)
        object_xyz = np.where(clear[:, None, None], object_xyz, 0.0)
        pixel_xy = np.where(clear[:, None, None], pixel_xy, camera.cx)
        # Centred and scaled as _ControlFrame does it (the same values: the same reductions, photo by photo).
        centroid = object_xyz.mean(axis=1)
        centred = object_xyz - centroid[:, None]
        scale = np.sqrt(np.mean(np.sum(centred ** 2, axis=2), axis=1))
        singular = np.linalg.svd(centred, compute_uv=False)
        clear &= singular[:, 1] > margin * 1e-9 * np.maximum(singular[:, 0], 1e-300)  # not on one line
        scale = np.where(clear, scale, 1.0)
        local_xyz = centred / scale[:, None, None]
        rays = camera.pixel_to_ray(pixel_xy.reshape(-1, 2)).reshape(count, n, 3)
        singular = np.linalg.svd(rays, compute_uv=False)
        clear &= singular[:, 2] > margin * 1e-6 * singular[:, 0]  # rays not in one plane
        frames = [_Frame(centroid[k], float(scale[k])) for k in range(count)]
        names = [[str(i) for i in (given if given is not None else range(1, n + 1))] for given in ids]
        return cls(object_xyz, pixel_xy, local_xyz, rays, sigma, frames, names, [[] for _ in range(count)], clear)

    def take(self, rows):
        picked = np.flatnonzero(rows)
        return _Batch(self.object_xyz[picked], self.pixel_xy[picked], self.local_xyz[picked], self.rays[picked],
                      self.sigma[picked], [self.frames[k] for k in picked], [self.ids[k] for k in picked],
                      [self.warnings[k] for k in picked])


def _solve_chunk(batch, camera, robust, seed, max_iterations):
    """(result or refusal, None) per photo of the :class:`_Batch`, or (None, reason) for the photos resect must
    solve itself."""
    local, pixels, rays, sigma = batch.local_xyz, batch.pixel_xy, batch.rays, batch.sigma
    count = len(sigma)
    n = local.shape[1]
    outcome = [None] * count
    alive = np.ones(count, bool)

    def drop(rows, reason):
        for k in np.flatnonzero(rows):
            if alive[k]:
                outcome[k] = (None, reason)
                alive[k] = False

    snooping = robust and n >= MIN_POINTS
    if robust:
        agreed = consensus_many(local, pixels, rays, camera, seed, pixel_sigma=sigma)
        inliers, consensus_positions, consensus_rotations = agreed.inliers, agreed.positions, agreed.rotations
        drop(~agreed.valid | (inliers.sum(axis=1) < 4), "no consistent pose among the samples")
    else:
        inliers = np.ones((count, n), bool)
    if not alive.any():
        return outcome

    # resect's rounds of starts: above the control's best-fit plane; for the photos whose fits may have missed
    # the best root, below it; then the three-point poses of a well-spread triple and more directions.
    upper = START_DISTANCE * principal_normals(local, inliers)
    n_inliers = inliers.sum(axis=1)
    diagonal = np.hypot(camera.width, camera.height)
    rounds = _Rounds(local, pixels, rays, camera, inliers, max_iterations)
    photos = np.flatnonzero(alive)
    rounds.run(photos, [upper[k][None] for k in photos])
    for further in (lambda k: -upper[k][None], lambda k: _third_round_starts(local[k][inliers[k]], rays[k][inliers[k]])):
        photos = [k for k in photos if rounds.worth_more_starts(k, n_inliers[k], diagonal)]
        if not photos:
            break
        rounds.run(photos, [further(k) for k in photos])
    if robust:
        # The consensus pose's refinement, the last candidate (an inner-product candidate reaching the same
        # optimum wins the tie and brings its history).
        rows = np.flatnonzero(alive)
        second = refine_many(local[rows], pixels[rows], inliers[rows], camera, consensus_positions[rows],
                             consensus_rotations[rows], max_iterations=max_iterations)
        usable = in_front_many(second.camera_xyz, inliers[rows], MIN_DEPTH)
        for local_row, k in enumerate(rows):
            if usable[local_row]:
                rounds.candidates[k].append((float(second.cost[local_row]), bool(second.converged[local_row]),
                                             second, local_row, None))
    chosen = {}
    for k in np.flatnonzero(alive):
        best = rounds.best(k)
        if best is None:
            # No converged pose: resect's refusal, in its words.
            outcome[k] = (None, "no converged pose from resect's starts")
            alive[k] = False
        else:
            chosen[k] = best
    kept = np.flatnonzero(alive)
    if not kept.size:
        return outcome
    # The chosen candidates' fits as one set of arrays over the photos kept, in their order.
    groups = {}
    for place, k in enumerate(kept):
        source, row = chosen[k][2], chosen[k][3]
        group = groups.setdefault(id(source), (source, [], []))
        group[1].append(place)
        group[2].append(row)
    fit = None
    for source, places, rows in groups.values():
        if fit is None:
            fit = source.take(np.zeros(len(kept), int))
        fit.put(places, source.take(rows))
    local, pixels, inliers, sigma = local[kept], pixels[kept], inliers[kept], sigma[kept]
    if snooping:
        fit, inliers, assessment = snoop_many(local, pixels, camera, fit, inliers, sigma, max_iterations)
    else:
        assessment = assess_many(fit.jacobians, fit.residuals, sigma, inliers)

    weights = batch.weights
    for place, k in enumerate(kept):
        pose = PoseFit(fit.positions[place], fit.rotations[place], fit.residuals[place], None,
                       int(fit.iterations[place]), bool(fit.converged[place]), fit.camera_xyz[place],
                       fit.jacobians[place])
        inner, row = chosen[k][4], chosen[k][3]
        candidate = (_Candidate(None, inner.histories[row], int(inner.iterations[row]), bool(inner.converged[row]),
                                inner.stops[row]) if inner is not None else _Candidate(None, [], 0, True))
        warnings = list(batch.warnings[k])
        result = _conclude(pose, candidate, batch.frames[k], fit.residuals[place], inliers[place].copy(), None,
                           batch.ids[k], warnings, assessment.adjustment(place), weights[k], snooping)
        if plausibility.worth_diagnosing(result):
            outcome[k] = (None, "a fit far beyond the noise (resect tries other models)")
            continue
        try:
            # Short of the diagnoses' gate: the checks need no other solve.
            outcome[k] = (plausibility.check(result, batch.object_xyz[k], batch.pixel_xy[k], camera, None, robust),
                          None)
        except ResectionError as refusal:
            outcome[k] = (refusal, None)
    return outcome


def _third_round_starts(local_xyz, rays):
    """resect's last round of starts for one photo's GCPs (those it fits): the three-point poses of a
    well-spread triple, then more directions."""
    return np.array(_triple_starts(local_xyz, rays) + _fallback_starts(local_xyz)).reshape(-1, 3)


class _Rounds:
    """resect's rounds of starts (:func:`~.resect._candidates_from_starts`) for many photos at once: each
    round's inner products, attitudes and refinements as arrays over every (photo, start), resect's
    decisions between them (the same root from another start, mirror roots, points behind) per photo.

    ``candidates[k]`` lists photo k's candidates in resect's order, each (cost, converged, fits, row, inner):
    the refinement is row ``row`` of the :class:`~.batched.FitMany` ``fits`` and the inner-product run row
    ``row`` of the :class:`~.batched.InnerProductMany` ``inner`` (None for the consensus pose's)."""

    def __init__(self, local, pixels, rays, camera, inliers, max_iterations):
        self.local, self.pixels, self.rays, self.camera = local, pixels, rays, camera
        self.inliers, self.max_iterations = inliers, max_iterations
        self.candidates = {}
        self.earlier = {}  # per photo, the roots found so far with every point in front, and their initial costs

    def run(self, photos, starts):
        """One round: ``starts[i]`` (m_i, 3) for photo ``photos[i]``."""
        counts = [len(s) for s in starts]
        rows = np.repeat(np.asarray(photos, int), counts)
        if not rows.size:
            return
        local, rays, mask = self.local[rows], self.rays[rows], self.inliers[rows]
        inner = inner_product_many(local, rays, np.concatenate(starts), mask, max_iterations=self.max_iterations)
        finite = np.all(np.isfinite(inner.positions), axis=1)
        positions = np.where(finite[:, None], inner.positions, 0.0)
        rotations = closed_form_attitude_many(positions, local, rays, mask)
        projected, camera_xyz = project_many(local, self.camera, positions, rotations)
        front = finite & in_front_many(camera_xyz, mask, MIN_DEPTH)
        with np.errstate(invalid="ignore"):
            misfit = np.where(mask[..., None], self.pixels[rows] - projected, 0.0)
        initial_cost = np.einsum("pni,pni->p", misfit, misfit)
        refined = []
        start = 0
        for k, m in zip(photos, counts):
            span = range(start, start + m)
            start += m
            earlier = self.earlier.setdefault(k, [])
            found = []
            for r in span:
                if not finite[r]:
                    continue
                roots = [inner.positions[f] for f in found] + [root for root, _ in earlier]
                if roots and np.min(np.linalg.norm(np.array(roots) - inner.positions[r], axis=1)) < 1e-3:
                    continue  # the same root from another start
                if front[r]:
                    found.append(r)
            if not found:
                continue
            # A mirror root fits the image much worse before refinement (by the best initial fit so far).
            best_initial = min([initial_cost[r] for r in found] + [cost for _, cost in earlier])
            earlier.extend((inner.positions[r], initial_cost[r]) for r in found)
            refined += [r for r in found if not initial_cost[r] > 10 * best_initial + 1e-18]
        if not refined:
            return
        refined = np.array(refined)
        fits = refine_many(local[refined], self.pixels[rows[refined]], mask[refined], self.camera,
                           positions[refined], rotations[refined], max_iterations=self.max_iterations)
        usable = np.isfinite(fits.cost) & in_front_many(fits.camera_xyz, mask[refined], MIN_DEPTH)
        # The inner-product runs of the refined rows, row for row with the fits.
        runs = _Runs(inner, refined)
        for place, r in enumerate(refined):
            if usable[place]:
                self.candidates.setdefault(int(rows[r]), []).append(
                    (float(fits.cost[place]), bool(fits.converged[place]), fits, place, runs))

    def _converged_costs(self, k):
        return [c[0] for c in self.candidates.get(k, []) if c[1]]

    def worth_more_starts(self, k, n, diagonal):
        """:func:`~.resect._worth_more_starts` of photo k's candidates so far (n GCPs fitted)."""
        costs = self._converged_costs(k)
        if not costs or n < FEW_POINTS:
            return True
        return np.sqrt(min(costs) / n) > ONE_MORE_LOOK_FRACTION * diagonal

    def best(self, k):
        """:func:`~.resect._best` among photo k's converged candidates (None without one)."""
        converged = [c for c in self.candidates.get(k, []) if c[1]]
        if not converged:
            return None
        least = min(c[0] for c in converged)
        return next(c for c in converged if c[0] <= least * (1 + 1e-9) + 1e-18)


class _Runs:
    """Rows ``rows`` of an :class:`~.batched.InnerProductMany`, renumbered from 0 (a fit's row is its run's)."""

    def __init__(self, inner, rows):
        self.histories = [inner.histories[r] for r in rows]
        self.iterations, self.converged = inner.iterations[rows], inner.converged[rows]
        self.stops = [inner.stops[r] for r in rows]
