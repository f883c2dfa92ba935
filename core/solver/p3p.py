"""Every pose from three control points (Grunert's 1841 solution, as reviewed by Haralick et al. 1994),
vectorised over many triples at once; the minimal solver of the consensus and the answer for n = 3.

The three camera-to-point distances s1, s2, s3 satisfy the law of cosines in each pair of rays
(the inner-product condition for three points); with s2 = u s1, s3 = v s1 this gives a quartic in v.
Up to four poses per triple.
"""

import numpy as np

from ..rotation import best_rotation


def _quartic_real_roots(coefficients):
    """Real roots of A4 v^4 + ... + A0 for (m, 5) coefficients: (m, 4) with NaN where no real root."""
    leading = coefficients[:, 0:1]
    with np.errstate(divide="ignore", invalid="ignore"):
        monic = coefficients[:, 1:] / leading
    m = len(coefficients)
    companion = np.zeros((m, 4, 4))
    companion[:, 0, :] = -monic
    companion[:, 1, 0] = companion[:, 2, 1] = companion[:, 3, 2] = 1.0
    ok = np.all(np.isfinite(companion), axis=(1, 2))
    roots = np.full((m, 4), np.nan, dtype=complex)
    if np.any(ok):
        roots[ok] = np.linalg.eigvals(companion[ok])
    real = np.where(np.abs(roots.imag) <= 1e-6 * (1 + np.abs(roots.real)), roots.real, np.nan)
    # Two Newton steps polish roots that the eigenvalue solver leaves a little off.
    for _ in range(2):
        value = np.zeros_like(real)
        derivative = np.zeros_like(real)
        for power in range(5):
            coefficient = coefficients[:, power : power + 1]
            derivative = derivative * real + value
            value = value * real + coefficient
        with np.errstate(divide="ignore", invalid="ignore"):
            real = np.where(derivative != 0, real - value / derivative, real)
    return real


def p3p(object_xyz, rays):
    """Poses from triples: ``object_xyz`` (m, 3, 3) world points, ``rays`` (m, 3, 3) unit camera rays.

    Returns ``positions`` (m, 4, 3) and ``world_to_camera`` (m, 4, 3, 3), NaN where a root is absent or
    puts a point behind the camera.
    """
    p1, p2, p3 = object_xyz[:, 0], object_xyz[:, 1], object_xyz[:, 2]
    r1, r2, r3 = rays[:, 0], rays[:, 1], rays[:, 2]
    a2 = np.sum((p2 - p3) ** 2, axis=1)
    b2 = np.sum((p1 - p3) ** 2, axis=1)
    c2 = np.sum((p1 - p2) ** 2, axis=1)
    cos_alpha = np.sum(r2 * r3, axis=1)
    cos_beta = np.sum(r1 * r3, axis=1)
    cos_gamma = np.sum(r1 * r2, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        amc = (a2 - c2) / b2
        apc = (a2 + c2) / b2
        coefficients = np.stack(
            [
                (amc - 1) ** 2 - 4 * c2 / b2 * cos_alpha**2,
                4 * (amc * (1 - amc) * cos_beta - (1 - apc) * cos_alpha * cos_gamma
                     + 2 * c2 / b2 * cos_alpha**2 * cos_beta),
                2 * (amc**2 - 1 + 2 * amc**2 * cos_beta**2 + 2 * (b2 - c2) / b2 * cos_alpha**2
                     - 4 * apc * cos_alpha * cos_beta * cos_gamma + 2 * (b2 - a2) / b2 * cos_gamma**2),
                4 * (-amc * (1 + amc) * cos_beta + 2 * a2 / b2 * cos_gamma**2 * cos_beta
                     - (1 - apc) * cos_alpha * cos_gamma),
                (1 + amc) ** 2 - 4 * a2 / b2 * cos_gamma**2,
            ],
            axis=1,
        )
    v = _quartic_real_roots(coefficients)  # (m, 4)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = ((-1 + amc[:, None]) * v**2 - 2 * amc[:, None] * cos_beta[:, None] * v + 1 + amc[:, None]) / (
            2 * (cos_gamma[:, None] - v * cos_alpha[:, None])
        )
        s1 = np.sqrt(b2[:, None] / (1 + v**2 - 2 * v * cos_beta[:, None]))
    s = np.stack([s1, u * s1, v * s1], axis=2)  # (m, 4, 3) distances along the rays
    valid = np.all(np.isfinite(s) & (s > 0), axis=2)
    camera_points = s[..., None] * rays[:, None, :, :]  # (m, 4, 3 points, 3)
    # One world triangle per triple, broadcast over its four roots (its frame computed once).
    positions, rotations = triangle_orientation(object_xyz[:, None], np.where(valid[..., None, None], camera_points, 0.0))
    positions[~valid] = np.nan
    rotations[~valid] = np.nan
    return positions, rotations


def absolute_orientation(world_points, camera_points):
    """Rigid motion (no scale) with camera_points ~ R (world_points - C), batched over leading axes
    (Kabsch / Umeyama by SVD). Returns C (..., 3) and R (..., 3, 3)."""
    world_mean = world_points.mean(axis=-2, keepdims=True)
    camera_mean = camera_points.mean(axis=-2, keepdims=True)
    rotation = best_rotation(world_points - world_mean, camera_points - camera_mean)
    position = world_mean[..., 0, :] - np.einsum("...ji,...j->...i", rotation, camera_mean[..., 0, :])
    return position, rotation


def _triad(points):
    """Orthonormal frames (..., 3, 3), as columns, of triangles (..., 3 points, 3): the first edge, the
    normal, and their cross product."""
    first = points[..., 1, :] - points[..., 0, :]
    normal = np.cross(first, points[..., 2, :] - points[..., 0, :])
    with np.errstate(invalid="ignore", divide="ignore"):
        first = first / np.linalg.norm(first, axis=-1, keepdims=True)
        normal = normal / np.linalg.norm(normal, axis=-1, keepdims=True)
    return np.stack([first, np.cross(normal, first), normal], axis=-1)


def triangle_orientation(world_points, camera_points):
    """:func:`absolute_orientation` of congruent triangles (..., 3, 3) (the world's may broadcast against the
    camera's), as the three-point poses give them:
    the rotation that takes one triangle's frame to the other's (exact for congruent triangles, where the
    least-squares rotation is the same), without one SVD per triangle."""
    rotation = _triad(camera_points) @ np.swapaxes(_triad(world_points), -1, -2)
    world_mean = world_points.mean(axis=-2)
    camera_mean = camera_points.mean(axis=-2)
    position = np.broadcast_to(world_mean, camera_mean.shape) - np.einsum("...ji,...j->...i", rotation, camera_mean)
    return position, rotation
