"""Many rays of one photo met with a DEM at once: each DEM patch projected into the photo, each ray solved
in the patches it can cross.

:class:`~resection.core.products.ground.RayCaster` marches every ray through the DEM, evaluating the
surface at many points along each. For many rays (a dense set of pixels) the work is turned around, as the
orthophoto does: the DEM's nodes (its cell centres; a *patch* is the bilinear surface between four of them)
go into the camera frame, and each patch's corners, projected, bound the directions of the rays that can
cross it (the patch lies in the convex hull of its corners, to within the Earth's curvature over one patch,
the fit of the nodes' positions and that of the rays' map polynomials: a margin covers them). The rays are sorted into buckets of their
direction, so each patch finds the rays inside its bounds (bounds and buckets are taken in a frame turned
about the camera's axis to the DEM's columns, so that patches seen turned fill their boxes); each ray-patch pair is then solved in closed
form and refined on the very polynomials and bilinear surface the march uses (the ray's array row, column
and ellipsoidal height in its length, :meth:`RayCaster._grid_polynomials`; here along (x, y, 1) in the
camera frame rather than the unit direction, their coefficients multiplied out once as polynomials in x and
y, so a ray needs only its projection), and a ray's hit is the nearest of its pairs. Within one patch the ray's height above the surface is, to the ray's curvature, a quadratic
in its length: its root where the ray passes from above the surface to below it is taken, then one Newton
step on the exact polynomials.

The answer is the march's (the first crossing from above to on or below the surface, from the camera; the
same status for the rays that miss), found exactly: where the march's half-cell samples pass over a
crossing thinner than a sample step (a ray clipping a crest, or meeting the surface within half a cell of a
void or of the DEM's edge), this finds the crossing and the march a later one or none. Rays at more than ``MAX_OFF_AXIS_DEG`` from the camera's axis (none of a photo's pixels in
practice) go to the march.
"""

import math
import os
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from scipy import signal

from . import ground
from ..geodesy.frames import metres_per_unit

# Rays farther than this from the camera's axis are marched (their direction's projection grows without bound).
MAX_OFF_AXIS_DEG = 84.0
# Largest departure (metres) accepted for the fitted positions of the DEM's nodes in the camera frame.
NODE_FIT_TOLERANCE_M = 1e-3
MAX_NODE_FIT_DEGREE = 7
EARTH_RADIUS_M = 6.0e6  # a little under the smallest radius of curvature, for the margins
# DEM rows taken at once (so the arrays of one band stay within a few MB), and rays per direction bucket.
BAND_PATCHES = 16384
STRIP_RAYS = 16384
RAYS_PER_BUCKET = 1.0
# Rays per DEM patch from which the patches pay for themselves (projecting a patch costs about a tenth of
# marching a ray: bench/bench_monoplot.py).
RAYS_PER_PATCH = 0.1


def caster_for(frame, surface, ray_count):
    """The caster for ``ray_count`` rays: a :class:`PatchCaster` when the surface is a DEM with at most
    ``ray_count / RAYS_PER_PATCH`` patches, else the march (:class:`RayCaster`)."""
    caster = ground.RayCaster(frame, surface)
    if surface.heights is None:
        return caster
    rows, cols = surface.heights.shape
    if ray_count < RAYS_PER_PATCH * (rows - 1) * (cols - 1):
        return caster
    return PatchCaster(frame, surface, caster)


class PatchCaster:
    """Rays from a photo's camera (unit directions in its local frame) met with a :class:`Surface` that has
    a DEM; :meth:`cast` answers as :meth:`RayCaster.cast` does."""

    def __init__(self, frame, surface, caster=None):
        if surface.heights is None:
            raise ValueError("PatchCaster needs a DEM surface")
        self.frame, self.surface = frame, surface
        self.caster = caster or ground.RayCaster(frame, surface)
        self.ray_map = self.caster.ray_map
        self._fit_nodes()
        self._turn = self._grid_turn()

    # --- the DEM's nodes in the camera frame ----------------------------------------------------------------

    def _fit_nodes(self):
        """``camera_xyz = A(row, col) + h B(row, col)`` at the DEM's nodes (array row, column; h the
        ellipsoidal height): exact in h (geocentric coordinates are linear in it), A and B tensor
        polynomials fitted to PROJ, of the lowest degree within ``NODE_FIT_TOLERANCE_M`` at check points."""
        frame, surface = self.frame, self.surface
        rows, cols = surface.heights.shape
        self._half = np.array([max(rows - 1, 1) / 2.0, max(cols - 1, 1) / 2.0])
        z_min, z_max = surface.z_range
        rng = np.random.default_rng(0)
        check = rng.random((300, 3))
        check_rc = check[:, :2] * 2 - 1
        check_h = z_min + (z_max - z_min) * check[:, 2]
        truth = self._camera_exact(check_rc, check_h)
        for degree in range(2, MAX_NODE_FIT_DEGREE + 1):
            k = degree + 3
            nodes = np.cos(np.pi * (np.arange(k) + 0.5) / k)
            grid = np.stack([g.ravel() for g in np.meshgrid(nodes, nodes, indexing="ij")], axis=1)
            at_zero = self._camera_exact(grid, np.zeros(len(grid)))
            at_thousand = self._camera_exact(grid, np.full(len(grid), 1000.0))
            design = self._tensor(grid[:, 0], grid[:, 1], degree)
            coefficients, *_ = np.linalg.lstsq(design, np.hstack([at_zero, (at_thousand - at_zero) / 1000.0]),
                                               rcond=None)
            self._degree, self._coefficients = degree, coefficients.reshape(degree + 1, degree + 1, 6)
            terms = self._tensor(check_rc[:, 0], check_rc[:, 1], degree) @ coefficients
            error = np.abs(terms[:, :3] + check_h[:, None] * terms[:, 3:] - truth).max()
            if error <= NODE_FIT_TOLERANCE_M:
                break
        metres = 1.0 if frame.crs is None else metres_per_unit(frame.crs)
        cell_m = float(max(abs(surface.transform.a), abs(surface.transform.e),
                           math.hypot(surface.transform.a, surface.transform.b))) * metres
        # The patch's sag below the hull of its corners (the Earth's curvature over its diagonal), the
        # errors of this fit and of the rays' map polynomials (the pairs are solved on those: a ray there
        # may stray from the straight one by that much), measured at check points and taken thrice, and
        # rounding.
        ray_fit_m = float(np.max(self.ray_map.fit_error * [metres, metres, 1.0]))
        self.margin_m = 3.0 * (error + ray_fit_m) + (2.0 * cell_m) ** 2 / EARTH_RADIUS_M + 1e-6 * (1.0 + cell_m)

    def _grid_turn(self):
        """(cos, sin) of the turn about the camera's axis that lays the DEM's columns, as the photo sees
        them at the DEM's centre, along the first axis of the rays' projected directions. The patches'
        bounds and the rays' buckets are taken in the turned frame (p, q) = (u cos + v sin, v cos - u sin):
        patches seen turned (a photo's kappa) fill their boxes there, not boxes of up to twice their area."""
        z_min, z_max = self.surface.z_range
        step = 1.0 / max(self._half[1], 1.0)  # one column, in normalised array coordinates
        with np.errstate(divide="ignore", invalid="ignore"):
            x, y, z = self._camera_exact(np.array([[0.0, 0.0], [0.0, step]]), np.full(2, 0.5 * (z_min + z_max))).T
            if np.all(z > 0):
                du, dv = x[1] / z[1] - x[0] / z[0], y[1] / z[1] - y[0] / z[0]
            else:  # the DEM's centre behind the camera: the column's direction as seen at the photo's centre
                du, dv = x[1] - x[0], y[1] - y[0]
        length = math.hypot(du, dv)
        if not (math.isfinite(length) and length > 0):
            return 1.0, 0.0
        return du / length, dv / length

    def _turned(self, u, v):
        """Projected directions (u, v) in the turned frame of :meth:`_grid_turn`."""
        cos, sin = self._turn
        if sin == 0.0 and cos == 1.0:
            return u, v
        return cos * u + sin * v, cos * v - sin * u

    def _unturned(self, p, q):
        cos, sin = self._turn
        if sin == 0.0 and cos == 1.0:
            return p, q
        return cos * p - sin * q, sin * p + cos * q

    def _camera_exact(self, rc, h):
        """Camera-frame points (n, 3) of normalised array (row, col) in [-1, 1] and ellipsoidal heights."""
        row = (rc[:, 0] + 1.0) * self._half[0]
        col = (rc[:, 1] + 1.0) * self._half[1]
        x, y = ground.apply_affine(self.surface.transform, col + 0.5, row + 0.5)
        return self.frame.ellipsoidal_to_local(x, y, h) @ self.frame.local_to_camera.T

    @staticmethod
    def _tensor(u, v, degree):
        powers_u = u[:, None] ** np.arange(degree + 1)[None, :]
        powers_v = v[:, None] ** np.arange(degree + 1)[None, :]
        return (powers_u[:, :, None] * powers_v[:, None, :]).reshape(len(u), -1)

    def _band_nodes(self, row0, row1):
        """Camera-frame coordinates (3, rows, cols) of the nodes in array rows row0..row1 - 1."""
        rows, cols = self.surface.heights.shape
        u = np.arange(row0, row1) / self._half[0] - 1.0
        v = np.arange(cols) / self._half[1] - 1.0
        powers_u = u[:, None] ** np.arange(self._degree + 1)[None, :]
        powers_v = v[:, None] ** np.arange(self._degree + 1)[None, :]
        # Sums of products spelled out (no BLAS: its threads cost more CPU than they save on these sizes).
        by_row = np.einsum("ri,ijk->rjk", powers_u, self._coefficients)
        terms = np.einsum("rjk,cj->krc", by_row, powers_v)
        return terms[:3] + self.surface.heights[row0:row1] * terms[3:]

    # --- the cast -------------------------------------------------------------------------------------------

    def cast(self, directions, threads=None):
        """Ground points (n, 3) as map x, y and ellipsoidal height, the distance from the camera along
        each ray (n,, metres) and the status (n,) of HIT / ABOVE_HORIZON / MISSED; NaN where not HIT.
        ``threads``: strips of rays cast at once (default: the machine's CPU count)."""
        directions = np.asarray(directions, dtype=float).reshape(-1, 3)
        # The rays' directions in the camera frame, projected: u = x / z, v = y / z.
        rotation = self.frame.local_to_camera
        x, y, z = (directions[:, 0] * rotation[k, 0] + directions[:, 1] * rotation[k, 1]
                   + directions[:, 2] * rotation[k, 2] for k in range(3))
        with np.errstate(divide="ignore", invalid="ignore"):  # rays off the axis are marched: not used
            x /= z
            y /= z
        return self._cast(x, y, z, directions, threads)

    def cast_camera(self, camera_xy, threads=None):
        """:meth:`cast` of the rays through camera-frame points (x, y, 1) (n, 2: x right, y down, at unit
        depth; a photo's ideal normalised coordinates, :meth:`Camera.pixel_to_normalised`), with no unit
        directions in the local frame to make."""
        camera_xy = np.asarray(camera_xy, dtype=float).reshape(-1, 2)
        u, v = np.ascontiguousarray(camera_xy[:, 0]), np.ascontiguousarray(camera_xy[:, 1])
        return self._cast(u, v, 1.0 / np.sqrt(u * u + v * v + 1.0), None, threads)

    def _directions(self, u, v, directions, index):
        """The local unit directions of rays ``index``: given, or made from their projection (u, v)."""
        if directions is not None:
            return directions[index]
        return ground.local_rays(self.frame, np.column_stack([u[index], v[index]]))

    def _cast(self, u, v, z, directions, threads):
        """:meth:`cast` of rays projected in the camera frame (u = x / z, v = y / z; z the cosine of
        their angle to the camera's axis) and their local unit ``directions`` (None: made when needed)."""
        n = len(u)
        z_min, _ = self.surface.z_range
        if not n or self.frame.camera_height <= z_min:  # the camera below the whole DEM: nothing to solve
            return self.caster.cast(self._directions(u, v, directions, slice(None)), threads)
        axial = z >= math.cos(math.radians(MAX_OFF_AXIS_DEG))
        tau_hit = np.full(n, np.inf)
        points = np.full((n, 3), np.nan)
        if axial.all():
            on_axis = None
            self._solve(u, v, float(z.min()), tau_hit, points, threads)
        else:
            on_axis = np.flatnonzero(axial)
            if len(on_axis):
                tau_part, points_part = np.full(len(on_axis), np.inf), np.full((len(on_axis), 3), np.nan)
                self._solve(u[on_axis], v[on_axis], float(z[on_axis].min()), tau_part, points_part, threads)
                tau_hit[on_axis], points[on_axis] = tau_part, points_part
        hit = np.isfinite(tau_hit)
        status = np.full(n, ground.MISSED, dtype=np.int8)
        status[hit] = ground.HIT
        # tau runs along (u, v, 1), of length 1 / z.
        with np.errstate(invalid="ignore"):
            distance = np.where(hit, tau_hit * (self.ray_map.scale / z), np.nan)
        # The rays that meet nothing: above the horizon, or missed (as the march says of them).
        missed = np.flatnonzero(~hit)
        if len(missed):
            missed_directions = self._directions(u, v, directions, missed)
            coefficients = self.ray_map.compose(missed_directions)
            tau_exit = self.caster._box_exit(missed_directions) / self.ray_map.scale
            missed_status = status[missed]
            self.caster.spans(coefficients, tau_exit, missed_status)
            status[missed] = missed_status
        marched = np.flatnonzero(~axial) if on_axis is not None else ()
        if len(marched):
            points[marched], distance[marched], status[marched] = self.caster.cast(
                self._directions(u, v, directions, marched), threads)
        return points, distance, status

    def _camera_terms(self):
        """The rays' array row, array column and ellipsoidal height as polynomials in tau along (u, v, 1)
        (the point at ``tau * scale * (u, v, 1)`` in the camera frame), their coefficients polynomials in
        (u, v): for each power m of tau, (3, terms) over the monomials :data:`_UV_EXPONENTS` of degree 1 to m
        and (3,) for the constant. Exact: the ray map's monomials of the local direction, each a product of
        linear forms in (u, v), multiplied out."""
        ray_map = self.ray_map
        degree = ray_map.degree
        inverse = ~self.surface.transform
        rotation = self.frame.local_to_camera
        # (local axis)(u, v) = rotation[0, axis] u + rotation[1, axis] v + rotation[2, axis], as [u power, v power].
        linear = [np.array([[rotation[2, axis], rotation[1, axis]], [rotation[0, axis], 0.0]]) for axis in range(3)]
        powers = [[np.ones((1, 1))] for _ in range(3)]
        for axis in range(3):
            for _ in range(degree):
                powers[axis].append(signal.convolve2d(powers[axis][-1], linear[axis]))
        by_power = [np.zeros((degree + 1, degree + 1, 3)) for _ in range(degree + 1)]
        for exponent, coefficient in zip(ray_map.exponents, ray_map.coefficients):
            product = powers[0][exponent[0]]
            for axis in (1, 2):
                product = signal.convolve2d(product, powers[axis][exponent[axis]])
            m = sum(exponent)
            by_power[m][:m + 1, :m + 1] += product[:, :, None] * coefficient
        exponents = _uv_exponents(degree)
        terms = []
        for m, polynomial in enumerate(by_power):
            x, y, h = (np.array([polynomial[i, j, k] for i, j in [(0, 0)] + exponents]) for k in range(3))
            grid = np.stack([inverse.d * x + inverse.e * y, inverse.a * x + inverse.b * y, h])
            if m == 0:  # the camera's place
                grid[:, 0] += [inverse.f - 0.5, inverse.c - 0.5, 0.0]
            count = (m + 1) * (m + 2) // 2 - 1
            terms.append((np.ascontiguousarray(grid[:, 1:count + 1]), grid[:, 0].copy()))
        return exponents, terms

    def _grid_rows(self, u, v):
        """Each ray's array row, array column and ellipsoidal height as polynomials in tau along (u, v, 1)
        (as :meth:`RayCaster._grid_polynomials` along the unit direction), one contiguous row per
        coefficient: (3 * (degree + 1), n)."""
        if not hasattr(self, "_uv_terms"):
            self._uv_terms = self._camera_terms()
        exponents, terms = self._uv_terms
        degree = self.ray_map.degree
        n = len(u)
        monomials = np.empty((len(exponents), n))
        monomials[0], monomials[1] = u, v
        for index in range(2, len(exponents)):
            i, j = exponents[index]
            if i:
                np.multiply(monomials[exponents.index((i - 1, j))], u, out=monomials[index])
            else:
                np.multiply(monomials[exponents.index((0, j - 1))], v, out=monomials[index])
        result = np.empty((3, degree + 1, n))
        result[:, 0] = terms[0][1][:, None]
        for m in range(1, degree + 1):
            coefficients, constant = terms[m]
            # einsum, not a matrix product: BLAS's threads, beside the strips' own, cost more than they bring.
            np.einsum("ot,tn->on", coefficients, monomials[:len(coefficients[0])], out=result[:, m])
            result[:, m] += constant[:, None]
        return result.reshape(3 * (degree + 1), -1)

    def _solve(self, u, v, z_axis, tau, points, threads=None):
        """The first crossing of each ray (projected in the camera frame u, v; ``z_axis`` the smallest
        cosine of their angle to the camera's axis) into ``tau`` (m,; along (u, v, 1); left inf where none)
        and its point into ``points`` (m, 3) as map x, y and ellipsoidal height.

        The rays are sorted by bucket and taken in strips of about ``STRIP_RAYS`` (whole rows of buckets),
        each with the patches whose bounds reach it, so that the arrays of one strip stay small."""
        m = len(u)
        buckets = _Buckets(*self._turned(u, v))
        patches = self._all_patches(z_axis, buckets)
        bounds = patches.bounds
        # Strips: runs of bucket rows holding about STRIP_RAYS rays.
        row_starts = buckets.start[::buckets.columns]
        cuts = np.unique(np.searchsorted(row_starts, np.arange(0, m, STRIP_RAYS), side="right") - 1)
        strip_rows = np.append(cuts, buckets.rows)  # strip k: bucket rows strip_rows[k] .. strip_rows[k + 1] - 1
        patch_row0, patch_row1 = buckets.row_range(bounds[2], bounds[3])
        first_strip = np.searchsorted(strip_rows, patch_row0, side="right") - 1
        last_strip = np.searchsorted(strip_rows, patch_row1, side="right") - 1
        strip_of = _repeat_ranges(last_strip - first_strip + 1)
        strip_patch = strip_of
        strip_of = first_strip[strip_of] + _offsets(last_strip - first_strip + 1)
        by_strip = np.argsort(strip_of, kind="stable")
        strip_patch, strip_of = strip_patch[by_strip], strip_of[by_strip]
        strip_start = np.searchsorted(strip_of, np.arange(len(strip_rows)))

        def strip(k):
            selected = strip_patch[strip_start[k]:strip_start[k + 1]]
            ray0, ray1 = row_starts[strip_rows[k]], buckets.start[strip_rows[k + 1] * buckets.columns]
            if not len(selected) or ray1 <= ray0:
                return
            rows = self._grid_rows(*self._unturned(buckets.u[ray0:ray1], buckets.v[ray0:ray1]))
            patch, ray = buckets.pairs([b[selected] for b in bounds], strip_rows[k], strip_rows[k + 1] - 1)
            ray -= ray0
            crossing = self._crossings(patches, selected[patch], rows, ray)
            found = np.flatnonzero(crossing < np.inf)
            best = np.full(ray1 - ray0, np.inf)
            _keep_smallest(best, ray[found], crossing[found])
            hit = np.flatnonzero(best < np.inf)
            rays = buckets.order[ray0:ray1]
            # The strips' rays are disjoint: the threads write to different elements.
            tau[rays] = best
            if not len(hit):  # a strip where no ray meets the ground
                return
            if len(hit) == len(best):
                found_rows, found_tau, found_rays = rows.reshape(3, -1, len(hit)), best, rays
            else:
                found_rows, found_tau, found_rays = rows[:, hit].reshape(3, -1, len(hit)), best[hit], rays[hit]
            row, col, height = (ground._horner(found_rows[j], found_tau) for j in range(3))
            x, y = ground.apply_affine(self.surface.transform, col + 0.5, row + 0.5)
            _as_rows(points)[found_rays] = _as_rows(np.column_stack([x, y, height]))

        strips = range(len(strip_rows) - 1)
        threads = min(len(strips), threads or os.cpu_count() or 1)
        if threads <= 1:
            for k in strips:
                strip(k)
        else:  # numpy releases the GIL in its loops: strips run side by side
            with ThreadPoolExecutor(max_workers=threads) as pool:
                list(pool.map(strip, strips))

    def _all_patches(self, z_axis, buckets):
        """The patches the rays may cross (:class:`_Patches`), taken in bands of ``BAND_PATCHES``."""
        heights = self.surface.heights
        band = max(1, BAND_PATCHES // max(heights.shape[1] - 1, 1))
        parts = [self._patch_bounds(row0, min(row0 + band, heights.shape[0] - 1), z_axis, buckets)
                 for row0 in range(0, heights.shape[0] - 1, band)]
        if not parts:  # a single row of cells: no patch
            parts = [(np.zeros(0, np.intp), np.zeros(0, np.intp), [np.zeros(0)] * 4)]
        rows, cols = (np.concatenate([part[j] for part in parts]) for j in range(2))
        return _Patches(heights, rows, cols, [np.concatenate([part[2][j] for part in parts]) for j in range(4)])

    def _patch_bounds(self, row0, row1, z_axis, buckets):
        """The patches between node rows row0..row1 that hold heights and can be crossed by the rays:
        their array row and column (of the first corner) and bounds (u0, u1, v0, v1) on the rays'
        projected directions (x / z, y / z in the camera frame, turned by :meth:`_grid_turn`), cut to those
        of the rays."""
        nodes = self._band_nodes(row0, row1 + 1)
        heights = self.surface.heights[row0:row1 + 1]
        corners = [(slice(0, -1), slice(0, -1)), (slice(0, -1), slice(1, None)), (slice(1, None), slice(0, -1)),
                   (slice(1, None), slice(1, None))]
        valid = np.isfinite(heights)
        valid = valid[:-1, :-1] & valid[:-1, 1:] & valid[1:, :-1] & valid[1:, 1:]
        x, y, z = nodes
        x, y = self._turned(x, y)
        delta = self.margin_m
        z_low = np.minimum.reduce([z[c] for c in corners])
        regular = valid & (z_low > 2.0 * delta)
        with np.errstate(divide="ignore", invalid="ignore"):
            pu, pv = x / z, y / z
        u0 = np.minimum.reduce([pu[c] for c in corners])
        u1 = np.maximum.reduce([pu[c] for c in corners])
        v0 = np.minimum.reduce([pv[c] for c in corners])
        v1 = np.maximum.reduce([pv[c] for c in corners])
        # A point of the patch within delta of the hull projects within delta (1 + |u|) / (z - delta).
        with np.errstate(divide="ignore", invalid="ignore"):
            grow = delta / (z_low - delta)
        grow_u = grow * (1.0 + np.maximum(np.abs(u0), np.abs(u1))) + 1e-12
        grow_v = grow * (1.0 + np.maximum(np.abs(v0), np.abs(v1))) + 1e-12
        u0, u1, v0, v1 = u0 - grow_u, u1 + grow_u, v0 - grow_v, v1 + grow_v
        bounds = [u0, u1, v0, v1]
        near = valid & ~regular
        if near.any():
            near_bounds = self._near_bounds([np.stack([a[c][near] for a in (x, y, z)], axis=1) for c in corners],
                                            z_axis, buckets)
            for target, source in zip(bounds, near_bounds):
                target[near] = source
        u0, u1, v0, v1 = bounds
        keep = valid & (u1 >= buckets.u_min) & (u0 <= buckets.u_max) & (v1 >= buckets.v_min) & (v0 <= buckets.v_max)
        patch_rows, patch_cols = np.nonzero(keep)
        return patch_rows + row0, patch_cols, [b[keep] for b in bounds]

    def _near_bounds(self, corners, z_axis, buckets):
        """Bounds (u0, u1, v0, v1) for patches with a corner near or behind the camera's plane: a ray within
        ``MAX_OFF_AXIS_DEG`` of the axis meets the patch only where z >= cos(angle) times the distance, so
        the hull is cut at that z (no bound when the patch reaches the camera: every ray may cross it)."""
        delta = self.margin_m
        points = np.stack(corners, axis=1)  # (k, 4, 3)
        distance = np.linalg.norm(points, axis=2)
        span = np.linalg.norm(points[:, :, None, :] - points[:, None, :, :], axis=3).max(axis=(1, 2))
        reach = distance.min(axis=1) - span - delta
        cut = z_axis * reach - delta
        vertices = [points[:, i] for i in range(4)]
        for i in range(4):
            for j in range(i + 1, 4):
                zi, zj = points[:, i, 2], points[:, j, 2]
                with np.errstate(divide="ignore", invalid="ignore"):
                    share = (cut - zi) / (zj - zi)
                    on_edge = points[:, i] + share[:, None] * (points[:, j] - points[:, i])
                on_edge[~((share >= 0) & (share <= 1))] = np.nan
                vertices.append(on_edge)
        vertices = np.stack(vertices, axis=1)  # (k, 10, 3)
        usable = vertices[:, :, 2] >= cut[:, None] - 1e-9 * np.abs(cut[:, None])
        with np.errstate(divide="ignore", invalid="ignore"):
            pu = np.where(usable, vertices[:, :, 0] / vertices[:, :, 2], np.nan)
            pv = np.where(usable, vertices[:, :, 1] / vertices[:, :, 2], np.nan)
            grow = delta / cut
        none = ~usable.any(axis=1)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN rows: patches wholly behind the cut
            u0, u1 = np.nanmin(pu, axis=1), np.nanmax(pu, axis=1)
            v0, v1 = np.nanmin(pv, axis=1), np.nanmax(pv, axis=1)
        grow_u = grow * (1.0 + np.maximum(np.abs(u0), np.abs(u1))) + 1e-12
        grow_v = grow * (1.0 + np.maximum(np.abs(v0), np.abs(v1))) + 1e-12
        u0, u1, v0, v1 = u0 - grow_u, u1 + grow_u, v0 - grow_v, v1 + grow_v
        everywhere = ~(cut > 0)  # the patch reaches the camera: every ray may cross it
        for values, fill in ((u0, buckets.u_min), (u1, buckets.u_max), (v0, buckets.v_min), (v1, buckets.v_max)):
            values[everywhere] = fill
        for values, fill in ((u0, np.inf), (u1, -np.inf), (v0, np.inf), (v1, -np.inf)):
            values[none & ~everywhere] = fill  # wholly behind the cut: no ray crosses it
        return u0, u1, v0, v1

    def _crossings(self, patches, chosen, rows, ray):
        """The crossing from above to below (tau; inf where none) of ray ``ray`` in patch ``chosen`` (of
        ``patches``, a :class:`_Patches`), from the polynomial ``rows`` of :meth:`_grid_rows`: the root of
        the ray's height above the patch to second order in tau, then Newton on the exact polynomials."""
        patch_row, patch_col = patches.row[chosen], patches.col[chosen]
        h00, slope_row, slope_col, twist = (values[chosen] for values in patches.heights)
        degree = len(rows) // 3 - 1
        # The constant terms are the camera's, the same for every ray.
        row_camera, col_camera, h_camera = rows[0, 0], rows[degree + 1, 0], rows[2 * (degree + 1), 0]
        polynomials = [[rows[k * (degree + 1) + j][ray] for j in range(1, degree + 1)] for k in range(3)]
        r1, c1 = polynomials[0][0], polynomials[1][0]
        # Expand about where the ray passes the patch's centre (by its linear terms).
        with np.errstate(divide="ignore", invalid="ignore"):
            tau0 = ((patch_row + (0.5 - row_camera)) * r1 + (patch_col + (0.5 - col_camera)) * c1) / (r1 * r1 + c1 * c1)
        tau0[~np.isfinite(tau0)] = 0.0  # a ray that does not move across the grid (straight down)
        if degree == 2:
            (a0, a1, a2), (b0, b1, b2), (g0, g1, g2) = (
                _shifted_quadratic(constant, p1, p2, tau0) for constant, (p1, p2) in
                zip((row_camera, col_camera, h_camera), polynomials))
        else:
            (a0, a1, a2), (b0, b1, b2), (g0, g1, g2) = (
                _taylor(constant, coefficients, tau0)
                for constant, coefficients in zip((row_camera, col_camera, h_camera), polynomials))
        a0 -= patch_row
        b0 -= patch_col
        # f(s) = h(s) - H(a(s), b(s)) with H = h00 + slope_row a + slope_col b + twist a b, to second order in
        # s (H's slopes at the expansion point: along rows slope_row + twist b0, along columns slope_col +
        # twist a0); its root where it falls through zero, refined.
        along_row = twist * b0
        along_row += slope_row
        along_col = twist * a0
        along_col += slope_col
        f0 = g0 - h00
        f0 -= along_row * a0
        f0 -= slope_col * b0
        f1 = g1 - along_row * a1
        f1 -= along_col * b1
        f2 = g2 - along_row * a2
        f2 -= along_col * b2
        f2 -= twist * (a1 * b1)
        s = _falling_root(f0, f1, f2)
        terms = (a0, a1, a2, b0, b1, b2, tau0, g0, g1, g2, h00, slope_row, slope_col, twist)
        return self._newton(terms, s, (row_camera, col_camera, h_camera), polynomials, patch_row, patch_col)

    def _newton(self, terms, s, constants, polynomials, patch_row, patch_col):
        """tau of the crossing from the quadratic's root ``s``, refined by a Newton step on the exact
        polynomials (on the expansion itself for a ray map of degree 2, where it is exact); inf where the
        refined crossing falls outside its patch or does not go down through the surface."""
        a0, a1, a2, b0, b1, b2, tau0, g0, g1, g2, h00, slope_row, slope_col, twist = terms
        tau = tau0 + s
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            if len(polynomials[0]) == 2:
                (a, da, _), (b, db, _), (g, dg, _) = (_shifted_quadratic(*terms, s) for terms in
                                                      ((a0, a1, a2), (b0, b1, b2), (g0, g1, g2)))
            else:
                (a, da), (b, db), (g, dg) = (_value_and_slope(constant, coefficients, tau)
                                             for constant, coefficients in zip(constants, polynomials))
                a -= patch_row
                b -= patch_col
            along_row = twist * b
            along_row += slope_row
            value = g - h00
            value -= along_row * a
            value -= slope_col * b
            slope = twist * a
            slope += slope_col
            slope *= db
            slope += along_row * da
            np.subtract(dg, slope, out=slope)
            step = value / slope
            tau -= step
            a -= step * da
            b -= step * db
        tolerance = 1e-9
        inside = (a >= -tolerance) & (a <= 1 + tolerance) & (b >= -tolerance) & (b <= 1 + tolerance)
        inside &= (tau > 0) & (slope <= 0)
        return np.where(inside, tau, np.inf)


def _falling_root(f0, f1, f2):
    """The root of f0 + f1 s + f2 s^2 where it falls through zero, (-f1 - sqrt(D)) / (2 f2), written
    2 f0 / (sqrt(D) - f1) where f1 <= 0 (no cancellation; the linear root when f2 = 0); NaN without one."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        root = np.sqrt(f1 * f1 - 4.0 * f0 * f2)
        s = 2.0 * f0 / (root - f1)
        rising = np.flatnonzero(f1 > 0)
        s[rising] = (-f1[rising] - root[rising]) / (2.0 * f2[rising])
    return s


def _shifted_quadratic(constant, p1, p2, tau):
    """``constant + p1 t + p2 t^2`` about t = tau: its value, slope and p2."""
    half_slope = tau * p2
    value = half_slope + p1
    value *= tau
    value += constant
    half_slope *= 2.0
    half_slope += p1
    return value, half_slope, p2


def _taylor(constant, coefficients, tau):
    """Value, first derivative and half the second of polynomials ``constant + sum_m coefficients[m - 1]
    tau^m`` (each (k,)) at tau (k,)."""
    value, first, second = coefficients[-1], np.zeros_like(tau), np.zeros_like(tau)
    for c in coefficients[-2::-1] + [constant]:
        second = second * tau + first
        first = first * tau + value
        value = value * tau + c
    return value, first, second


def _value_and_slope(constant, coefficients, tau):
    value, slope = coefficients[-1], np.zeros_like(tau)
    for c in coefficients[-2::-1] + [constant]:
        slope = slope * tau + value
        value = value * tau + c
    return value, slope


def _as_rows(array):
    """A C-contiguous (n, k) array as n opaque rows: an indexed write then copies each row at once (about half
    the time of numpy's element by element copy into scattered rows)."""
    return array.view(np.dtype((np.void, array.itemsize * array.shape[1]))).reshape(len(array))


def _keep_smallest(best, index, values):
    """best[index] = min(best[index], values), repeated indices included (without ufunc.at, slow in numpy < 1.25)."""
    while len(index):
        lower = values < best[index]
        index, values = index[lower], values[lower]
        best[index] = values  # among repeated indices one wins; the others are tried again
    return best


class _Buckets:
    """Rays sorted into a grid of buckets over their projected directions (u, v), about
    ``RAYS_PER_BUCKET`` rays a bucket, to find those inside a patch's bounds."""

    def __init__(self, u, v):
        self.u_min, self.u_max = float(u.min()), float(u.max())
        self.v_min, self.v_max = float(v.min()), float(v.max())
        width, height = self.u_max - self.u_min, self.v_max - self.v_min
        area = max(width * height, 1e-30)
        size = math.sqrt(area * RAYS_PER_BUCKET / len(u))
        size = max(size, 1e-12, width / 65536, height / 65536)
        self.size = size
        self.columns = int(width / size) + 1
        self.rows = int(height / size) + 1
        small = self.rows * self.columns < 2**31
        bucket = ((v - self.v_min) * (1.0 / size)).astype(np.int32 if small else np.intp)
        np.minimum(bucket, self.rows - 1, out=bucket)
        bucket *= self.columns
        column = ((u - self.u_min) * (1.0 / size)).astype(bucket.dtype)
        np.minimum(column, self.columns - 1, out=column)
        bucket += column
        del column
        self.order = np.argsort(bucket)
        self.start = np.zeros(self.rows * self.columns + 1, np.intp)
        np.cumsum(np.bincount(bucket, minlength=self.rows * self.columns), out=self.start[1:])
        self.u, self.v = u[self.order], v[self.order]

    def _column(self, u):
        # As the rays' buckets are computed (the same rounding).
        return np.clip(((u - self.u_min) * (1.0 / self.size)).astype(np.intp), 0, self.columns - 1)

    def _row(self, v):
        return np.clip(((v - self.v_min) * (1.0 / self.size)).astype(np.intp), 0, self.rows - 1)

    def row_range(self, v0, v1):
        """The bucket rows (first, last) that bounds v0..v1 reach."""
        return self._row(np.maximum(v0, self.v_min)), self._row(np.minimum(v1, self.v_max))

    def pairs(self, bounds, first_row=0, last_row=None):
        """(patch, ray) index pairs with the ray's (u, v) inside the patch's bounds (u0, u1, v0, v1); rays
        by their place in bucket order; only the rays of bucket rows first_row..last_row."""
        u0, u1, v0, v1 = bounds[:4]
        col0, col1 = self._column(np.maximum(u0, self.u_min)), self._column(np.minimum(u1, self.u_max))
        row0, row1 = self.row_range(v0, v1)
        row0 = np.maximum(row0, first_row)
        row1 = np.minimum(row1, self.rows - 1 if last_row is None else last_row)
        # One run of sorted rays per patch and bucket row: buckets col0..col1 of a row are consecutive.
        count = np.maximum(row1 - row0 + 1, 0)
        patch = _repeat_ranges(count)
        bucket_row = row0[patch] + _offsets(count)
        first = self.start[bucket_row * self.columns + col0[patch]]
        last = self.start[bucket_row * self.columns + col1[patch] + 1]
        lengths = last - first
        run = _repeat_ranges(lengths)
        position = first[run] + _offsets(lengths)
        patch = patch[run]
        u, v = self.u[position], self.v[position]
        inside = np.flatnonzero((u >= u0[patch]) & (u <= u1[patch]) & (v >= v0[patch]) & (v <= v1[patch]))
        return patch[inside], position[inside]


class _Patches:
    """DEM patches by the array row and column (float) of their first corner, their bilinear surface's terms
    (``heights``: h00, slope along rows, slope along columns, twist) and their bounds (u0, u1, v0, v1)."""

    def __init__(self, grid_heights, rows, cols, bounds):
        self.row, self.col, self.bounds = rows.astype(float), cols.astype(float), bounds
        flat = grid_heights.ravel()
        index = rows * grid_heights.shape[1] + cols
        h00, h01 = flat[index], flat[index + 1]
        index += grid_heights.shape[1]
        h10, h11 = flat[index], flat[index + 1]
        slope_col = h01 - h00
        self.heights = (h00, h10 - h00, slope_col, h11 - h10 - slope_col)


def _uv_exponents(degree):
    """Exponents (i, j) of the monomials u^i v^j of degree 1 to ``degree``, by degree."""
    return [(total - j, j) for total in range(1, degree + 1) for j in range(total + 1)]


def _repeat_ranges(lengths):
    """Index i repeated lengths[i] times."""
    return np.repeat(np.arange(len(lengths)), lengths)


def _offsets(lengths):
    """0..lengths[i] - 1 for each i, concatenated."""
    total = int(lengths.sum())
    ends = np.cumsum(lengths)
    return np.arange(total) - np.repeat(ends - lengths, lengths)
