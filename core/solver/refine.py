"""Joint refinement of position and attitude on the reprojection error: the maximum-likelihood pose
under independent Gaussian pixel noise, with sigma0 and the covariance.

Parameters are the camera centre C and a small rotation ``delta`` applied in the camera frame,
``R <- expm([delta]x) R``; the Jacobian is analytic, distortion included. Levenberg-Marquardt damping
keeps each step a descent. With weights (per-GCP pixel sigmas, or ground sigmas for weighted control) the
residuals are whitened by each GCP's cofactor (:func:`.adjustment.cofactors`), recomputed at each pose.
"""

import math
from dataclasses import dataclass

import numpy as np
from ..rotation import rotvec_to_matrix, skew
from .adjustment import cofactors, inverse_2x2


@dataclass
class PoseFit:
    position: np.ndarray  # (3,)
    world_to_camera: np.ndarray  # (3, 3)
    residuals_px: np.ndarray  # (n, 2) observed minus projected
    normal_matrix: np.ndarray  # (6, 6) J^T J over (C, delta)
    iterations: int
    converged: bool
    camera_xyz: np.ndarray = None  # (n, 3) the points in the camera frame at the final pose
    jacobian: np.ndarray = None  # (n, 2, 6) d(pixel)/d(C, delta) at the final pose
    objective: float = None  # the minimised sum: squared pixels, or weighted (a-priori units)

    @property
    def cost(self):
        return float(np.sum(self.residuals_px**2))

    @property
    def score(self):
        """What the refinement minimised: compares fits of the same GCPs with the same weights."""
        return self.cost if self.objective is None else self.objective


def project_points(object_xyz, camera, position, world_to_camera):
    """Pixels (n, 2) of object points; NaN for points behind the camera. Also the camera-frame points."""
    camera_xyz = (object_xyz - position) @ world_to_camera.T
    return camera_pixels(camera_xyz, camera), camera_xyz


def camera_pixels(camera_xyz, camera):
    """``camera.project(camera_xyz)``: pixels (..., 2) of camera-frame points (..., 3), NaN behind the camera.
    Without distortion written out here, with the same arithmetic (x / z times the focal length plus the
    principal point), as the solver's loops call it a few times per iteration."""
    if camera.has_distortion:
        return camera.project(camera_xyz)
    z = camera_xyz[..., 2:3]
    normalised = np.divide(camera_xyz[..., :2], z, out=np.full(camera_xyz.shape[:-1] + (2,), np.nan), where=z > 0)
    normalised *= (camera.focal_px, camera.focal_y_px)
    normalised += (camera.cx, camera.cy)
    return normalised


def projection_jacobian(camera_xyz, camera, world_to_camera):
    """d(pixel)/d(C, delta): (..., n, 2, 6), for points (..., n, 3) in the camera frame (batched over leading
    axes with one ``world_to_camera`` (..., 3, 3) per batch)."""
    if not camera.has_distortion:
        return _pinhole_jacobian(camera_xyz, camera, world_to_camera)
    x, y, z = np.moveaxis(camera_xyz, -1, 0)
    inverse_z = 1.0 / z
    dnormalised_dcamera = np.zeros(camera_xyz.shape[:-1] + (2, 3))
    dnormalised_dcamera[..., 0, 0] = inverse_z
    dnormalised_dcamera[..., 1, 1] = inverse_z
    dnormalised_dcamera[..., 0, 2] = -x * inverse_z**2
    dnormalised_dcamera[..., 1, 2] = -y * inverse_z**2
    normalised = camera_xyz[..., :2] * inverse_z[..., None]
    dpixel_dnormalised = camera.distortion_jacobian(normalised) * np.array([[camera.focal_px], [camera.focal_y_px]])
    dpixel_dcamera = dpixel_dnormalised @ dnormalised_dcamera  # (..., n, 2, 3)
    dcamera_dposition = -np.asarray(world_to_camera)[..., None, :, :]  # same for every point
    dcamera_ddelta = -skew(camera_xyz)  # delta x p = -[p]x delta
    return np.concatenate([dpixel_dcamera @ dcamera_dposition, dpixel_dcamera @ dcamera_ddelta], axis=-1)


def _pinhole_jacobian(camera_xyz, camera, world_to_camera):
    """:func:`projection_jacobian` of a camera without distortion, in closed form: with u = x / z, v = y / z,
    d(column)/d(C) = -(fx / z) (R_x - u R_z) (R's rows; the point moves opposite to the camera) and, as the
    point turns by ``delta x p``, d(column)/d(delta) = fx (-u v, 1 + u^2, -v), d(row)/d(delta) =
    fy (-(1 + v^2), u v, u)."""
    x, y, z = camera_xyz[..., 0], camera_xyz[..., 1], camera_xyz[..., 2]
    u, v = x / z, y / z
    fx, fy = camera.focal_px, camera.focal_y_px
    rows = np.asarray(world_to_camera)[..., None, :, :]  # (..., 1, 3, 3): one rotation for every point
    jacobian = np.empty(camera_xyz.shape[:-1] + (2, 6))
    jacobian[..., 0, :3] = (-fx / z)[..., None] * (rows[..., 0, :] - u[..., None] * rows[..., 2, :])
    jacobian[..., 1, :3] = (-fy / z)[..., None] * (rows[..., 1, :] - v[..., None] * rows[..., 2, :])
    uv = u * v
    jacobian[..., 0, 3], jacobian[..., 0, 4], jacobian[..., 0, 5] = -fx * uv, fx * (1.0 + u * u), -fx * v
    jacobian[..., 1, 3], jacobian[..., 1, 4], jacobian[..., 1, 5] = -fy * (1.0 + v * v), fy * uv, fy * u
    return jacobian


def normal_equations(jacobian, residual):
    """(J^T J, J^T r) of a stacked Jacobian (m, k) and residual (m,), by einsum: BLAS's threaded matrix
    product costs more in thread start-up than these thin matrices take (2.8 times slower on two cores at
    2000 GCPs), and one thread leaves the other cores to the other photos of a batch."""
    return np.einsum("mi,mj->ij", jacobian, jacobian), np.einsum("mi,m->i", jacobian, residual)


def _whitening(full_jacobian, pixel_sigma, object_sigma):
    """(n, 2, 2) matrices L with L^T L = C^-1 (C the GCPs' cofactors), or None without weights."""
    if pixel_sigma is None and object_sigma is None:
        return None
    weight = inverse_2x2(cofactors(full_jacobian, 1.0 if pixel_sigma is None else pixel_sigma, object_sigma))
    # Cholesky of a 2x2 SPD matrix in closed form: upper-triangular L with L^T L = W.
    a, b, d = weight[:, 0, 0], weight[:, 0, 1], weight[:, 1, 1]
    l11 = np.sqrt(a)
    l12 = b / l11
    l22 = np.sqrt(np.maximum(d - l12**2, 0.0))
    whitening = np.zeros_like(weight)
    whitening[:, 0, 0], whitening[:, 0, 1], whitening[:, 1, 1] = l11, l12, l22
    return whitening


def _objective(residual, whitening):
    """The sum of squared (whitened) residuals, as a float; NaN when a point is behind the camera."""
    whitened = residual if whitening is None else np.einsum("nab,nb->na", whitening, residual)
    return float(np.einsum("na,na->", whitened, whitened))


def refine_pose(object_xyz, pixel_xy, camera, position, world_to_camera, fix_position=False,
                max_iterations=100, tolerance=1e-10, pixel_sigma=None, object_sigma=None):
    """Levenberg-Marquardt on the pixel residuals from a starting pose; returns a PoseFit.

    ``pixel_sigma`` (scalar or (n,), pixels per axis) and ``object_sigma`` ((n, 3), the object frame's unit)
    weight the GCPs (see :mod:`.adjustment`); without them every pixel counts alike. Points behind the
    camera at the start make the residual undefined: the caller must start from a pose with every point in
    front (``resect`` does).
    """
    position = np.asarray(position, dtype=float).copy()
    rotation = np.asarray(world_to_camera, dtype=float).copy()
    free = slice(3, 6) if fix_position else slice(0, 6)
    weighted = pixel_sigma is not None or object_sigma is not None
    projected, camera_xyz = project_points(object_xyz, camera, position, rotation)
    residual = pixel_xy - projected
    damping = 1e-6
    converged = False
    iteration = 0
    whitening = None
    full_jacobian = projection_jacobian(camera_xyz, camera, rotation)
    cost = _objective(residual, None)
    for iteration in range(1, max_iterations + 1):
        if weighted:
            # The cofactors move with the pose (the ground sigmas through the viewing geometry).
            whitening = _whitening(full_jacobian, pixel_sigma, object_sigma)
            cost = _objective(residual, whitening)
            jacobian = np.einsum("nab,nbk->nak", whitening, full_jacobian).reshape(-1, 6)[:, free]
            normal, gradient = normal_equations(jacobian, np.einsum("nab,nb->na", whitening, residual).reshape(-1))
        else:
            jacobian = full_jacobian.reshape(-1, 6)[:, free]
            # residual = observed - projected: the step solves J dp = r
            normal, gradient = normal_equations(jacobian, residual.reshape(-1))
        improved = False
        diagonal = np.diag(normal.diagonal() + 1e-12)
        for _ in range(20):
            try:
                step = np.linalg.solve(normal + damping * diagonal, gradient)
            except np.linalg.LinAlgError:
                damping *= 10
                continue
            full_step = step if not fix_position else np.concatenate([np.zeros(3), step])
            trial_position = position + full_step[:3]
            trial_rotation = rotvec_to_matrix(full_step[3:]) @ rotation
            trial_projected, trial_camera_xyz = project_points(object_xyz, camera, trial_position, trial_rotation)
            trial_residual = pixel_xy - trial_projected
            trial_cost = _objective(trial_residual, whitening)
            if math.isfinite(trial_cost) and trial_cost <= cost:
                improved = True
                break
            damping *= 10
        if not improved:
            converged = np.isfinite(cost)
            break
        relative_decrease = (cost - trial_cost) / max(cost, 1e-300)
        position, rotation, camera_xyz, residual, cost = (
            trial_position, trial_rotation, trial_camera_xyz, trial_residual, trial_cost)
        full_jacobian = projection_jacobian(camera_xyz, camera, rotation)
        damping = max(damping / 10, 1e-12)
        if np.sqrt(step @ step) <= tolerance * (1 + np.sqrt(position @ position)) or relative_decrease < 1e-12:
            converged = True
            break
    objective = None
    if weighted:
        whitening = _whitening(full_jacobian, pixel_sigma, object_sigma)
        whitened = np.einsum("nab,nbk->nak", whitening, full_jacobian).reshape(-1, 6)
        normal = np.einsum("mi,mj->ij", whitened, whitened)
        objective = float(_objective(residual, whitening))
    else:
        flat = full_jacobian.reshape(-1, 6)
        normal = np.einsum("mi,mj->ij", flat, flat)
    return PoseFit(position, rotation, residual, normal, iteration, converged, camera_xyz, full_jacobian, objective)
