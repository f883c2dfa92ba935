"""Rotation conventions, in one place.

Two frames are used by the project:

* the *computer-vision camera frame* (the paper's and OpenCV's): x right, y down, z forward along the
  viewing direction. ``world_to_camera`` is the 3x3 matrix R with ``x_cam = R @ (X - C)``.
* the *PATB camera frame* (Pix4D, Orthority, ArcGIS): x right, y up, z back. Omega, phi, kappa (degrees)
  give ``R_camera_to_world = Rx(omega) @ Ry(phi) @ Rz(kappa)``, active, counter-clockwise positive.
  A nadir photo whose top edge faces north (+Y of the world frame) has omega = phi = kappa = 0.

The two are related by ``world_to_camera = diag(1, -1, -1) @ R_patb.T``.
"""

import math

import numpy as np
from scipy.spatial.transform import Rotation

PATB_TO_CV = np.diag([1.0, -1.0, -1.0])


def opk_to_world_to_camera(opk_deg):
    """World->camera rotation (x right, y down, z forward) from PATB omega, phi, kappa in degrees.

    Accepts (3,) or (..., 3); returns (3, 3) or (..., 3, 3). ``R_camera_to_world = Rx(omega) Ry(phi) Rz(kappa)``
    (scipy's intrinsic 'XYZ') written out, so that a stack of many photos costs one pass of numpy.
    """
    omega, phi, kappa = np.moveaxis(np.radians(np.asarray(opk_deg, dtype=float)), -1, 0)
    so, co, sp, cp, sk, ck = np.sin(omega), np.cos(omega), np.sin(phi), np.cos(phi), np.sin(kappa), np.cos(kappa)
    camera_to_world_patb = np.stack([
        np.stack([cp * ck, -cp * sk, sp], axis=-1),
        np.stack([co * sk + so * sp * ck, co * ck - so * sp * sk, -so * cp], axis=-1),
        np.stack([so * sk - co * sp * ck, so * ck + co * sp * sk, co * cp], axis=-1),
    ], axis=-2)
    return PATB_TO_CV @ np.swapaxes(camera_to_world_patb, -1, -2)


# Below this cos(phi) omega and kappa are not separable (gimbal lock): scipy's convention decides them.
_GIMBAL_COS_PHI = 1e-7


def world_to_camera_to_opk(world_to_camera):
    """PATB omega, phi, kappa in degrees from a world->camera rotation (x right, y down, z forward).

    Phi is in [-90, 90]; omega and kappa in (-180, 180]. Accepts (3, 3) or (..., 3, 3). The angles come
    from the matrix elements of ``Rx(omega) Ry(phi) Rz(kappa)`` in closed form; at gimbal lock (|phi| within
    about 1e-5 degrees of 90) scipy's ``as_euler`` splits omega and kappa as it always has.
    """
    world_to_camera = np.asarray(world_to_camera, dtype=float)
    m = np.swapaxes(PATB_TO_CV @ world_to_camera, -1, -2)  # camera -> world, PATB axes
    cos_phi = np.hypot(m[..., 0, 0], m[..., 0, 1])
    opk = np.degrees(np.stack([np.arctan2(-m[..., 1, 2], m[..., 2, 2]),
                               np.arctan2(m[..., 0, 2], cos_phi),
                               np.arctan2(-m[..., 0, 1], m[..., 0, 0])], axis=-1))
    locked = cos_phi < _GIMBAL_COS_PHI
    if np.any(locked):
        opk[locked] = Rotation.from_matrix(m[locked]).as_euler("XYZ", degrees=True)
    return opk


def rotvec_to_matrix(rotvec):
    """Rotation matrices (..., 3, 3) of rotation vectors (..., 3) (axis times angle, radians): the exponential
    map by Rodrigues' formula, as ``Rotation.from_rotvec(...).as_matrix()`` gives it, without its fixed cost per
    call (the refinement takes one small step rotation per iteration)."""
    rotvec = np.asarray(rotvec, dtype=float)
    if rotvec.ndim == 1:
        return _rotvec_to_matrix_one(*(float(v) for v in rotvec))
    angle2 = np.einsum("...i,...i->...", rotvec, rotvec)[..., None, None]
    small = angle2 < 1e-12
    safe2 = np.where(small, 1.0, angle2)
    angle = np.sqrt(safe2)
    # sin(t)/t and (1 - cos(t))/t^2, by their series where t is tiny.
    a = np.where(small, 1.0 - angle2 / 6.0, np.sin(angle) / angle)
    b = np.where(small, 0.5 - angle2 / 24.0, (1.0 - np.cos(angle)) / safe2)
    k = skew(rotvec)
    return np.eye(3) + a * k + b * (k @ k)


def _rotvec_to_matrix_one(x, y, z):
    """:func:`rotvec_to_matrix` of one vector, in scalars (a few microseconds rather than numpy's tens)."""
    angle2 = x * x + y * y + z * z
    if angle2 < 1e-12:
        a, b = 1.0 - angle2 / 6.0, 0.5 - angle2 / 24.0
    else:
        angle = math.sqrt(angle2)
        a, b = math.sin(angle) / angle, (1.0 - math.cos(angle)) / angle2
    # I + a K + b K^2 with K = [v]x and K^2 = v v^T - |v|^2 I.
    return np.array([
        [1.0 + b * (x * x - angle2), -a * z + b * x * y, a * y + b * x * z],
        [a * z + b * x * y, 1.0 + b * (y * y - angle2), -a * x + b * y * z],
        [-a * y + b * x * z, a * x + b * y * z, 1.0 + b * (z * z - angle2)],
    ])


def opk_jacobian_rad(world_to_camera, epsilon=1e-7):
    """d(omega, phi, kappa)/d(delta) (3x3, radians per radian) for a small rotation delta applied in the camera
    frame, ``R <- expm([delta]x) R``. Analytic: with M = (PATB R)^T (camera -> world, PATB axes), dM/d(delta_k)
    = -R^T [e_k]x PATB, and each angle's atan2 differentiated, d atan2(y, x) = (x dy - y dx) / (x^2 + y^2).
    Near phi = +-90 degrees (gimbal lock), where those denominators vanish, central differences of the
    conversion (step ``epsilon``) as before."""
    world_to_camera = np.asarray(world_to_camera, dtype=float)
    (m00, m01, m02), (_, _, m12), (_, _, m22) = (PATB_TO_CV @ world_to_camera).T.tolist()
    cos_phi2 = m00**2 + m01**2
    if cos_phi2 < _ANALYTIC_COS_PHI**2:
        return _opk_jacobian_by_differences(world_to_camera, epsilon)
    # In Python floats, one delta_k at a time: nine values, where numpy's fixed cost per operation would dominate.
    cos_phi = math.sqrt(cos_phi2)
    omega_scale, phi_scale = m12**2 + m22**2, m02**2 + cos_phi2
    columns = []
    for dm in (-(world_to_camera.T @ _GENERATORS_TO_PATB)).tolist():  # dM/d(delta_k), (3, 3) each
        d_cos_phi = (m00 * dm[0][0] + m01 * dm[0][1]) / cos_phi
        columns.append(((m12 * dm[2][2] - m22 * dm[1][2]) / omega_scale,
                        (cos_phi * dm[0][2] - m02 * d_cos_phi) / phi_scale,
                        (m01 * dm[0][0] - m00 * dm[0][1]) / cos_phi2))
    return np.array(columns).T


# Below this cos(phi) the OPK Jacobian is taken by differences (the analytic one divides by cos(phi)^2).
_ANALYTIC_COS_PHI = 1e-4
_AXIS_GENERATORS = np.array([[[0.0, 0, 0], [0, 0, -1], [0, 1, 0]], [[0, 0, 1], [0, 0, 0], [-1, 0, 0]],
                             [[0, -1, 0], [1, 0, 0], [0, 0, 0]]])  # [e_k]x for the three axes
# [e_k]x PATB_TO_CV: one +-1 per column, so R^T times it is exact (as the sums over k, j, l it replaces).
_GENERATORS_TO_PATB = _AXIS_GENERATORS @ PATB_TO_CV


def _opk_jacobian_by_differences(world_to_camera, epsilon):
    """:func:`opk_jacobian_rad` by central differences of the conversion, all six perturbed rotations at once."""
    deltas = np.concatenate([np.eye(3), -np.eye(3)]) * epsilon
    opk = world_to_camera_to_opk(rotvec_to_matrix(deltas) @ world_to_camera)
    return np.radians((opk[:3] - opk[3:] + 180) % 360 - 180).T / (2 * epsilon)


def rotation_angle_deg(rotation_a, rotation_b):
    """Angle in degrees of the rotation that takes ``rotation_a`` to ``rotation_b`` (both 3x3)."""
    relative = np.asarray(rotation_a).T @ np.asarray(rotation_b)
    return float(np.degrees(Rotation.from_matrix(relative).magnitude()))


def skew(vectors):
    """Cross-product matrices [v]x of (..., 3) vectors, shape (..., 3, 3)."""
    v = np.asarray(vectors, dtype=float)
    out = np.zeros(v.shape + (3,))
    out[..., 0, 1], out[..., 0, 2], out[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    out[..., 1, 0], out[..., 2, 0], out[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    return out


def rotate(rotations, vectors):
    """``rotations @ v`` for each vector: rotations (..., 3, 3), vectors (..., n, 3) -> (..., n, 3), by
    elementwise arithmetic, which over stacks of many small rotations is several times faster than einsum
    or matmul."""
    r = np.asarray(rotations)[..., None, :, :]
    x, y, z = vectors[..., 0], vectors[..., 1], vectors[..., 2]
    out = np.empty(np.broadcast_shapes(vectors.shape, r.shape[:-1]))
    for i in range(3):
        out[..., i] = r[..., i, 0] * x + r[..., i, 1] * y + r[..., i, 2] * z
    return out


def best_rotation(from_vectors, to_vectors):
    """The proper rotation R minimising sum |to - R from|^2 (Wahba's problem, Kabsch's SVD solution),
    batched: vectors (..., n, 3) -> rotations (..., 3, 3). Numpy's batched SVD serves many problems in
    one call, which ``Rotation.align_vectors`` does not."""
    covariance = np.swapaxes(to_vectors, -1, -2) @ from_vectors
    u, _, vt = np.linalg.svd(covariance)
    sign = np.sign(np.linalg.det(u @ vt))
    sign = np.where(sign == 0, 1.0, sign)
    correction = np.ones(u.shape[:-1])
    correction[..., 2] = sign
    return (u * correction[..., None, :]) @ vt
