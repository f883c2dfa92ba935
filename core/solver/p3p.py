"""Every pose from three control points (Grunert's 1841 solution, as reviewed by Haralick et al. 1994),
vectorised over many triples at once; the minimal solver of the consensus and the answer for n = 3.

The three camera-to-point distances s1, s2, s3 satisfy the law of cosines in each pair of rays
(the inner-product condition for three points); with s2 = u s1, s3 = v s1 this gives a quartic in v.
Up to four poses per triple.
"""

import numpy as np

from ..rotation import best_rotation


# A complex pair whose imaginary part is below this (relative to 1 + |real part|) is taken as a double real
# root that rounding split: near-degenerate triangles give such pairs.
DOUBLE_ROOT_TOLERANCE = 1e-6
# Roots closer than this (relative) make Ferrari's split ill-conditioned: such quartics go to the eigenvalues.
CLOSE_ROOTS = 1e-3


def _largest_cubic_root(b, c, d):
    """The largest real root of x^3 + b x^2 + c x + d (arrays), by Cardano's formula where the cubic has one
    real root and Viete's trigonometric one where it has three, polished by two Newton steps on the cubic;
    and whether the cubic has nearly a double root (then that root is accurate to about the square root of
    the rounding error only)."""
    shift = b / 3.0
    p = c - b * shift
    q = d - shift * (c - 2.0 * shift * shift)  # the depressed cubic t^3 + p t + q, x = t - b / 3
    half_q = q / 2.0
    third_p = p / 3.0
    discriminant = half_q * half_q + third_p**3
    # One real root: t = u - p / (3 u), u = cbrt(-q/2 - sign(q) sqrt(discriminant)) (no cancellation).
    u = np.cbrt(-half_q - np.copysign(np.sqrt(np.maximum(discriminant, 0.0)), half_q))
    one = np.where(u != 0, u - third_p / u, 0.0)
    # Three real roots (p < 0): the largest is 2 sqrt(-p/3) cos(acos(...) / 3).
    radius = np.sqrt(np.maximum(-third_p, 0.0))
    cosine = np.clip(np.where(radius > 0, -half_q / radius**3, 0.0), -1.0, 1.0)
    three = 2.0 * radius * np.cos(np.arccos(cosine) / 3.0)
    x = np.where(discriminant > 0, one, three) - shift
    value = ((x + b) * x + c) * x + d
    for _ in range(2):
        trial = x - value / ((3.0 * x + 2.0 * b) * x + c)
        trial_value = ((trial + b) * trial + c) * trial + d
        better = np.abs(trial_value) < np.abs(value)
        x, value = np.where(better, trial, x), np.where(better, trial_value, value)
    nearly_double = np.abs(discriminant) <= 1e-8 * (half_q * half_q + np.abs(third_p) ** 3)
    return x, nearly_double


def _quadratic_roots(linear, constant, offset):
    """Roots y of y^2 + linear y + constant, returned as y + offset (two arrays), and whether the two are
    within :data:`CLOSE_ROOTS` of each other. A complex pair within :data:`DOUBLE_ROOT_TOLERANCE` of the real
    axis is a double root (its real part twice); the roots of other complex pairs are NaN."""
    discriminant = linear * linear - 4.0 * constant
    middle = -linear / 2.0
    root = np.sqrt(np.maximum(discriminant, 0.0))
    separation = np.sqrt(np.abs(discriminant)) / 2.0 / (1.0 + np.abs(middle + offset))
    near = separation <= DOUBLE_ROOT_TOLERANCE
    # The larger root without cancellation, the other from the product of the roots.
    big = middle - np.copysign(root, linear) / 2.0
    small = np.where(big != 0, constant / big, middle)
    real = (discriminant >= 0) | near
    return np.where(real, big + offset, np.nan), np.where(real, small + offset, np.nan), separation <= CLOSE_ROOTS


def _ferrari_roots(coefficients):
    """Real roots (m, 4) of the quartics by Ferrari's method (NaN where none), and the rows it may get wrong:
    those with nearly double roots, where the resolvent's root and hence the split are ill-conditioned.

    With v = y - a/4 the monic quartic is y^4 + p y^2 + q y + r, which equals
    (y^2 + p/2 + m)^2 - 2 m (y - q / (4 m))^2 for a root m of the resolvent cubic
    m^3 + p m^2 + (p^2/4 - r) m - q^2/8 (its largest, never negative), so the roots are those of two
    quadratics. Where m vanishes (q = 0) the quartic is a quadratic in y^2."""
    monic = coefficients[:, 1:] / coefficients[:, 0:1]
    a, b, c, d = monic.T
    a2 = a * a
    p = b - 0.375 * a2
    q = c - a * (b - 0.25 * a2) / 2.0
    r = d - a * (c - a * (b - 0.1875 * a2) / 4.0) / 4.0
    m, resolvent_double = _largest_cubic_root(p, p * p / 4.0 - r, -q * q / 8.0)
    m = np.maximum(m, 0.0)
    offset = -a / 4.0
    split = np.sqrt(2.0 * m)
    biquadratic = m <= 1e-14 * (np.abs(p) + np.sqrt(np.abs(r)))
    half_q_over_split = np.where(biquadratic, 0.0, q / (2.0 * np.where(biquadratic, 1.0, split)))
    first_big, first_small, first_near = _quadratic_roots(-split, p / 2.0 + m + half_q_over_split, offset)
    second_big, second_small, second_near = _quadratic_roots(split, p / 2.0 + m - half_q_over_split, offset)
    roots = np.column_stack([first_big, first_small, second_big, second_small])
    # q = 0: y^2 = w for the roots w of w^2 + p w + r, each giving y = +-sqrt(w).
    square_big, square_small, square_near = _quadratic_roots(p, r, 0.0)
    squares = np.column_stack([square_big, square_small])
    halves = np.sqrt(np.where(squares >= 0, squares, np.nan))
    roots = np.where(biquadratic[:, None], np.column_stack([halves, -halves]) + offset[:, None], roots)
    doubtful = np.where(biquadratic, square_near | np.any(np.abs(squares) <= 1e-12, axis=1),
                        first_near | second_near)
    return roots, doubtful | resolvent_double | ~np.all(np.isfinite(monic), axis=1)


def _companion_roots(coefficients):
    """Real roots (m, 4) of the quartics as eigenvalues of their companion matrices (NaN where none; complex
    pairs within :data:`DOUBLE_ROOT_TOLERANCE` of the real axis taken as their real part)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        monic = coefficients[:, 1:] / coefficients[:, 0:1]
    companion = np.zeros((len(coefficients), 4, 4))
    companion[:, 0, :] = -monic
    companion[:, 1, 0] = companion[:, 2, 1] = companion[:, 3, 2] = 1.0
    ok = np.all(np.isfinite(companion), axis=(1, 2))
    roots = np.full((len(coefficients), 4), np.nan, dtype=complex)
    if np.any(ok):
        roots[ok] = np.linalg.eigvals(companion[ok])
    return np.where(np.abs(roots.imag) <= DOUBLE_ROOT_TOLERANCE * (1 + np.abs(roots.real)), roots.real, np.nan)


def _quartic_real_roots(coefficients):
    """Real roots of A4 v^4 + ... + A0 for (m, 5) coefficients: (m, 4) with NaN where no real root.

    Ferrari's closed form (:func:`_ferrari_roots`); the few quartics with nearly double roots, where it loses
    accuracy, by the eigenvalues of their companion matrices. Newton's method on the quartic then polishes
    every root."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        real, doubtful = _ferrari_roots(coefficients)
        if np.any(doubtful):
            real[doubtful] = _companion_roots(coefficients[doubtful])
        # Two Newton steps, each kept only where it lowers |value|: at a double root the slope vanishes and a
        # step would throw the root away.
        value, derivative = _quartic_and_slope(coefficients, real)
        for _ in range(2):
            trial = real - value / derivative
            trial_value, trial_derivative = _quartic_and_slope(coefficients, trial)
            better = np.abs(trial_value) < np.abs(value)
            real = np.where(better, trial, real)
            value, derivative = np.where(better, trial_value, value), np.where(better, trial_derivative, derivative)
    return np.where(np.isfinite(real), real, np.nan)


def _quartic_and_slope(coefficients, v):
    """The quartic (m, 5 coefficients, highest power first) and its derivative at v (m, k), by Horner."""
    value = np.zeros_like(v)
    derivative = np.zeros_like(v)
    for power in range(5):
        derivative = derivative * v + value
        value = value * v + coefficients[:, power : power + 1]
    return value, derivative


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


def _cross(a, b):
    """np.cross of (..., 3) arrays, the same products, without its axis handling (twice as fast here)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _triad(points):
    """Orthonormal frames (..., 3, 3), as columns, of triangles (..., 3 points, 3): the first edge, the
    normal, and their cross product."""
    first = points[..., 1, :] - points[..., 0, :]
    normal = _cross(first, points[..., 2, :] - points[..., 0, :])
    with np.errstate(invalid="ignore", divide="ignore"):
        first = first / np.linalg.norm(first, axis=-1, keepdims=True)
        normal = normal / np.linalg.norm(normal, axis=-1, keepdims=True)
    return np.stack([first, _cross(normal, first), normal], axis=-1)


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
