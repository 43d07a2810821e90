"""Curves and rigid motions: arclength, resampling, tangents, curvature, SE(2).

Skeleton arrays have shape ``(frames, points, dim)``; a single curve ``(points, dim)`` is
accepted wherever it makes sense and treated as one frame. Point 0 is the head. This layer
knows nothing about physics.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .errors import InputError

#: Gauss–Legendre order used to integrate tangent angles segment by segment.
_GAUSS_ORDER = 8


def as_curves(points, name: str = "points", min_points: int = 2) -> np.ndarray:
    """Validate skeletons and return them as a float64 array ``(frames, points, dim)``.

    Raises :class:`InputError` (naming ``name`` and the first bad frame) for a wrong shape,
    fewer than ``min_points`` points, non-finite coordinates, or zero-length bodies.
    """
    arr = np.asarray(points, dtype=float)
    if arr.ndim == 2:
        arr = arr[None]
    if arr.ndim != 3 or arr.shape[-1] not in (2, 3):
        raise InputError(f"{name} must have shape (frames, points, 2 or 3), got {arr.shape}")
    if arr.shape[0] == 0:
        raise InputError(f"{name} has no frames")
    if arr.shape[1] < min_points:
        raise InputError(f"{name} has {arr.shape[1]} point(s) per skeleton; need >= {min_points}")
    kind, frame = _first_bad_frame(np.ascontiguousarray(arr))
    if kind == 1:
        raise InputError(f"{name}: non-finite coordinates in frame {frame}")
    if kind == 2:
        raise InputError(f"{name}: zero-length body in frame {frame}")
    return arr


@njit(cache=True)
def _first_bad_frame(points) -> tuple[int, int]:
    """``(kind, frame)`` of the first frame with a non-finite coordinate (kind 1) or a
    polyline of zero length (kind 2), or ``(0, -1)``: one serial pass that stops at the
    first bad frame (memory-bound: threads cost more than they save, 2.6 against 4.0 ms
    for 8000 frames of 97 points on 2 cores, and far more on a busy machine)."""
    for f in range(points.shape[0]):
        kind = _frame_kind(points, f)
        if kind != 0:
            return kind, f
    return 0, -1


@njit(cache=True, inline="always")
def _frame_kind(points, f) -> int:
    total = 0.0
    for i in range(points.shape[1]):
        for k in range(points.shape[2]):
            if not np.isfinite(points[f, i, k]):
                return 1
        if i == 0:
            continue
        acc = 0.0
        for k in range(points.shape[2]):
            d = points[f, i, k] - points[f, i - 1, k]
            acc += d * d
        total += np.sqrt(acc)
    return 0 if total > 1e-300 else 2


def segment_lengths(points: np.ndarray) -> np.ndarray:
    """Lengths of the segments between consecutive points, ``(frames, points-1)``."""
    return np.linalg.norm(np.diff(points, axis=-2), axis=-1)


def zero_length_segments(points: np.ndarray, rtol: float = 1e-12) -> np.ndarray:
    """True for each segment no longer than ``rtol`` times the median segment length of
    all the polylines (repeated points), ``(..., points-1)``."""
    length = segment_lengths(points)
    return length <= rtol * np.median(length)


def cumulative_arclength(points: np.ndarray) -> np.ndarray:
    """Arclength from the head at each point, ``(..., points)``, starting at 0."""
    seg = segment_lengths(points)
    zeros = np.zeros((*seg.shape[:-1], 1))
    return np.concatenate([zeros, np.cumsum(seg, axis=-1)], axis=-1)


def body_length(points: np.ndarray) -> np.ndarray:
    """Total polyline length per frame (m)."""
    return segment_lengths(points).sum(axis=-1)


def unit_tangents(points: np.ndarray) -> np.ndarray:
    """Unit tangent of each segment, pointing from head to tail, ``(..., points-1, dim)``."""
    d = np.diff(points, axis=-2)
    norm = np.linalg.norm(d, axis=-1, keepdims=True)
    if (norm == 0).any():
        frame = int(np.argmax((norm == 0).reshape(norm.shape[0], -1).any(axis=1)))
        raise InputError(f"coincident consecutive points in frame {frame}")
    return d / norm


def tangent_angles(points: np.ndarray) -> np.ndarray:
    """Tangent angle of each segment (rad), unwrapped along the body, ``(frames, points-1)``."""
    d = np.diff(points[..., :2], axis=-2)
    return np.unwrap(np.arctan2(d[..., 1], d[..., 0]), axis=-1)


def curvature(points: np.ndarray) -> np.ndarray:
    """Signed curvature (1/m) at interior points, ``(frames, points-2)``.

    kappa = d(theta)/ds, the change of tangent angle between neighbouring segments divided by
    the mean of their lengths.
    """
    theta = tangent_angles(points)
    seg = segment_lengths(points)
    return np.diff(theta, axis=-1) / (0.5 * (seg[..., 1:] + seg[..., :-1]))


def centroid(points: np.ndarray) -> np.ndarray:
    """Arclength-weighted centroid of each polyline, ``(frames, dim)``.

    ``sum_m l_m (p_m + p_{m+1})/2 / sum_m l_m``: the centre of a uniform inextensible rod.
    """
    seg = segment_lengths(points)
    mid = 0.5 * (points[..., 1:, :] + points[..., :-1, :])
    return (seg[..., None] * mid).sum(axis=-2) / seg.sum(axis=-1)[..., None]


def mean_forward_angle(points: np.ndarray) -> np.ndarray:
    """Orientation of each body (rad): the arclength-weighted mean tangent angle, turned to
    point from tail to head, continuous across frames.

    This defines the body frame of a recording; it stays well defined for coiled shapes,
    unlike the head–tail chord. A hairpin of exactly pi between two segments has no
    unique unwrapped angle; such a frame gets one of the two branches.
    """
    theta = tangent_angles(points)
    seg = segment_lengths(points)
    mean = (seg * theta).sum(axis=-1) / seg.sum(axis=-1) + np.pi
    return np.unwrap(mean)


@njit(cache=True)
def _resample_kernel(points, n_out):
    frames, n_in, dim = points.shape
    out = np.empty((frames, n_out, dim))
    s = np.empty(n_in)
    for f in range(frames):
        s[0] = 0.0
        for i in range(1, n_in):
            acc = 0.0
            for k in range(dim):
                d = points[f, i, k] - points[f, i - 1, k]
                acc += d * d
            s[i] = s[i - 1] + np.sqrt(acc)
        total = s[n_in - 1]
        j = 0
        for i in range(n_out):
            target = total * i / (n_out - 1)
            while j < n_in - 2 and s[j + 1] < target:
                j += 1
            span = s[j + 1] - s[j]
            w = 0.0 if span == 0.0 else (target - s[j]) / span
            w = min(max(w, 0.0), 1.0)
            for k in range(dim):
                out[f, i, k] = (1.0 - w) * points[f, j, k] + w * points[f, j + 1, k]
    return out


def resample_by_arclength(points, n_points: int) -> np.ndarray:
    """Resample each polyline to ``n_points`` equally spaced in arclength (linear interpolation).

    Head and tail are kept. Input ``(frames, points, dim)`` or ``(points, dim)``; returns the
    same rank.
    """
    if int(n_points) < 2:
        raise InputError(f"n_points must be >= 2, got {n_points}")
    arr = np.asarray(points, dtype=float)
    single = arr.ndim == 2
    curves = as_curves(arr)
    out = _resample_kernel(np.ascontiguousarray(curves), int(n_points))
    return out[0] if single else out


def points_from_tangent_angle(theta, s_nodes: np.ndarray) -> np.ndarray:
    """Positions of points at arclengths ``s_nodes`` of an inextensible curve with tangent
    angle ``theta(s)`` (vectorised over leading axes of its output).

    ``x(s) = int_0^s (cos theta, sin theta) ds``, integrated exactly up to Gauss–Legendre
    quadrature of order 8 on each interval between nodes, so the arclength between nodes is
    exact and positions converge spectrally in the quadrature. Returns ``(..., nodes, 2)``
    with the first node at the origin.

    ``theta`` is called once with an array of arclengths of shape ``(intervals, order)`` and
    must return an array broadcastable to ``(..., intervals, order)``.
    """
    s = np.asarray(s_nodes, dtype=float)
    nodes, weights = np.polynomial.legendre.leggauss(_GAUSS_ORDER)
    a, b = s[:-1, None], s[1:, None]
    s_q = 0.5 * (b - a) * nodes[None, :] + 0.5 * (a + b)
    th = np.asarray(theta(s_q), dtype=float)
    th = np.broadcast_to(th, np.broadcast_shapes(th.shape, s_q.shape))
    h = 0.5 * (b - a) * weights[None, :]
    dx = (np.cos(th) * h).sum(axis=-1)
    dy = (np.sin(th) * h).sum(axis=-1)
    steps = np.stack([dx, dy], axis=-1)
    zero = np.zeros((*steps.shape[:-2], 1, 2))
    return np.concatenate([zero, np.cumsum(steps, axis=-2)], axis=-2)


def rotation_matrix(angle) -> np.ndarray:
    """2D rotation matrices ``(..., 2, 2)`` for angles (rad)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def _se2_v(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``sin a / a`` and ``(1 - cos a) / a``, the entries of SE(2)'s V matrix, with their
    series below |a| = 1e-4."""
    small = np.abs(a) < 1e-4
    a_safe = np.where(small, 1.0, a)
    sin_a = np.where(small, 1 - a**2 / 6 + a**4 / 120, np.sin(a_safe) / a_safe)
    cos_a = np.where(small, a / 2 - a**3 / 24, (1 - np.cos(a_safe)) / a_safe)
    return sin_a, cos_a


def se2_exp(twist: np.ndarray) -> np.ndarray:
    """Exponential map of SE(2): body-frame twists to the rigid displacements they generate.

    Translation is ``V(dtheta) (dx, dy)`` with
    ``V = [[sin a/a, -(1-cos a)/a], [(1-cos a)/a, sin a/a]]`` (series near a = 0).

    Parameters
    ----------
    twist : array_like
        ``(..., 3)`` twists (dx, dy, dtheta) in the starting body frame.

    Returns
    -------
    numpy.ndarray
        ``(..., 3)`` rigid displacements (dx, dy, dtheta) in the starting body frame.

    References
    ----------
    Murray, Li & Sastry (1994), ch. 2.
    """
    tw = np.asarray(twist, dtype=float)
    flat = np.ascontiguousarray(tw.reshape(-1, 3))
    return _se2_exp_rows(flat).reshape(tw.shape)


@njit(cache=True, inline="always")
def se2_exp_one(ux, uy, a):
    """:func:`se2_exp` of one twist (ux, uy, a), compiled: ``(V u, a)`` with ``V = [[s,
    -c], [c, s]]``, ``s = sin(a) / a``, ``c = (1 - cos a) / a`` (series below 1e-4)."""
    if abs(a) < 1e-4:
        s = 1 - a * a / 6 + a**4 / 120
        c = a / 2 - a**3 / 24
    else:
        s = np.sin(a) / a
        c = (1 - np.cos(a)) / a
    return s * ux - c * uy, c * ux + s * uy, a


@njit(cache=True)
def _se2_exp_rows(tw):
    """:func:`se2_exp` of twists ``(n, 3)``, compiled (one pass, no temporaries; the
    K fit calls it for every trial K)."""
    out = np.empty_like(tw)
    for i in range(tw.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = se2_exp_one(tw[i, 0], tw[i, 1], tw[i, 2])
    return out


def se2_log(displacement: np.ndarray) -> np.ndarray:
    """Logarithm of SE(2), the inverse of :func:`se2_exp`: the constant body-frame twist
    ``(..., 3)`` that generates a rigid displacement (dx, dy, dtheta), ``|dtheta| < pi``."""
    g = np.asarray(displacement, dtype=float)
    a = g[..., 2]
    s, c = _se2_v(a)
    det = s * s + c * c
    ux = (s * g[..., 0] + c * g[..., 1]) / det
    uy = (-c * g[..., 0] + s * g[..., 1]) / det
    return np.stack([ux, uy, a], axis=-1)


def se2_inverse(displacement: np.ndarray) -> np.ndarray:
    """Inverse rigid displacement: ``g^{-1} = (-R^T t, -theta)`` for g = (t, theta)."""
    g = np.asarray(displacement, dtype=float)
    c, s = np.cos(g[..., 2]), np.sin(g[..., 2])
    x = -(c * g[..., 0] + s * g[..., 1])
    y = -(-s * g[..., 0] + c * g[..., 1])
    return np.stack([x, y, -g[..., 2]], axis=-1)


def se2_compose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Group product ``a b`` of rigid displacements (x, y, theta), broadcasting over
    leading axes: ``b`` is expressed in the frame that ``a`` reaches."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    x = a[..., 0] + c * b[..., 0] - s * b[..., 1]
    y = a[..., 1] + s * b[..., 0] + c * b[..., 1]
    return np.stack([x, y, a[..., 2] + b[..., 2]], axis=-1)


def relative_poses(start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """Rigid displacements ``start^-1 end`` between lab poses ``(..., 3)``, expressed in
    the body frame at ``start``."""
    return se2_compose(se2_inverse(start), end)


def se2_bracket(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Lie bracket ``[a, b]`` of se(2) twists (dx, dy, dtheta): translation
    ``omega_a x u_b - omega_b x u_a``, no rotation."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    tx = -a[..., 2] * b[..., 1] + b[..., 2] * a[..., 1]
    ty = a[..., 2] * b[..., 0] - b[..., 2] * a[..., 0]
    return np.stack([tx, ty, np.zeros_like(tx)], axis=-1)


def compose_poses(start: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """Lab poses ``(steps+1, 3)`` = (x, y, theta) from a start pose and per-step body-frame
    rigid displacements ``(steps, 3)`` (already exponentiated, see :func:`se2_exp`).

    ``g_{k+1} = g_k * delta_k`` on SE(2): angles add, and each translation is rotated by
    the pose it starts from (cumulative sums, compiled in one pass: the K fit calls it for
    every trial K).
    """
    steps = np.ascontiguousarray(steps, dtype=float).reshape(-1, 3)
    return _compose_rows(np.asarray(start, dtype=float), steps)


@njit(cache=True, inline="always")
def compose_step(x, y, angle, heading0, dx, dy, da):
    """One step of :func:`compose_poses`' running sums: the translation (dx, dy) rotated
    by the heading ``heading0 + angle`` it starts from, added to (x, y); da to angle."""
    c, s = np.cos(heading0 + angle), np.sin(heading0 + angle)
    return x + c * dx - s * dy, y + s * dx + c * dy, angle + da


@njit(cache=True)
def _compose_rows(start, steps):
    """:func:`compose_poses`, compiled: running sums of the angle and of the rotated
    translations (the same left-to-right summation order as ``np.cumsum``)."""
    out = np.empty((steps.shape[0] + 1, 3))
    out[0, 0], out[0, 1], out[0, 2] = start[0], start[1], start[2]
    x = y = angle = 0.0
    for i in range(steps.shape[0]):
        x, y, angle = compose_step(x, y, angle, start[2], steps[i, 0], steps[i, 1], steps[i, 2])
        out[i + 1, 0] = start[0] + x
        out[i + 1, 1] = start[1] + y
        out[i + 1, 2] = start[2] + angle
    return out


def apply_poses(poses: np.ndarray, body_points: np.ndarray) -> np.ndarray:
    """Map body-frame points ``(frames, points, 2)`` to the lab with poses ``(frames, 3)``."""
    rot = rotation_matrix(poses[:, 2])
    return np.matmul(body_points, np.swapaxes(rot, -1, -2)) + poses[:, None, :2]


def to_body_frame(lab_points: np.ndarray):
    """Split lab-frame skeletons into body-frame shapes plus the observed rigid motion.

    The body frame of each frame has its origin at the arclength-weighted centroid and its
    x-axis along :func:`mean_forward_angle`. Returns ``(body_points, poses)`` with
    ``apply_poses(poses, body_points) == lab_points``.
    """
    origin = centroid(lab_points)
    angle = mean_forward_angle(lab_points)
    # x R (row vectors) is R^T x: each frame's points turned by -angle, one batched product
    body = np.matmul(lab_points - origin[:, None, :], rotation_matrix(angle))
    return body, np.column_stack([origin, angle])


def head_tail_parity(xy: np.ndarray, segments) -> np.ndarray:
    """Which frames of ``xy (frames, points, dim)`` a tracker recorded tail first relative
    to the first frame of their run (``segments``: slices of consecutive frames): a frame
    is swapped relative to the previous one when its reversed point order lies closer to
    it. Returns a boolean mask over all frames (False outside segments)."""
    parity = np.zeros(len(xy), dtype=bool)
    for seg in segments:
        p = xy[seg]
        same = np.sum((p[1:] - p[:-1]) ** 2, axis=(1, 2))
        rev = np.sum((p[1:, ::-1] - p[:-1]) ** 2, axis=(1, 2))
        parity[seg] = np.concatenate([[0], np.cumsum(rev < same) % 2]).astype(bool)
    return parity


def undo_head_tail_swaps(xy: np.ndarray, segments) -> int:
    """Undo head/tail swaps of a tracker inside each run of frames (in place; see
    :func:`head_tail_parity`); the first frame of each segment keeps its order. Returns
    how many frames were reversed."""
    parity = head_tail_parity(xy, segments)
    xy[parity] = xy[parity, ::-1]
    return int(parity.sum())


# --- SE(3) -------------------------------------------------------------------------------


def so3_hat(w: np.ndarray) -> np.ndarray:
    """Skew matrices ``(..., 3, 3)`` with ``hat(w) v = w x v``."""
    w = np.asarray(w, dtype=float)
    zero = np.zeros(w.shape[:-1])
    x, y, z = w[..., 0], w[..., 1], w[..., 2]
    rows = [np.stack([zero, -z, y], -1), np.stack([z, zero, -x], -1), np.stack([-y, x, zero], -1)]
    return np.stack(rows, -2)


def _so3_coefficients(a: np.ndarray):
    """``sin a / a``, ``(1 - cos a) / a^2`` and ``(a - sin a) / a^3``, with their series
    below a = 1e-3 (relative error of the truncated series below 1e-16 there)."""
    small = a < 1e-3
    s = np.where(small, 1.0, a)
    a2 = a * a
    first = np.where(small, 1 - a2 / 6 + a2 * a2 / 120, np.sin(s) / s)
    second = np.where(small, 0.5 - a2 / 24 + a2 * a2 / 720, (1 - np.cos(s)) / s**2)
    third = np.where(small, 1 / 6 - a2 / 120 + a2 * a2 / 5040, (s - np.sin(s)) / s**3)
    return first, second, third


def se3_exp(twist: np.ndarray) -> np.ndarray:
    """Exponential map of SE(3): body-frame twists to homogeneous rigid displacements.

    ``R = I + (sin a/a) W + ((1 - cos a)/a^2) W^2`` (Rodrigues) and translation ``V u``
    with ``V = I + ((1 - cos a)/a^2) W + ((a - sin a)/a^3) W^2``, ``W = hat(w)``,
    ``a = |w|``. A twist with u_z = w_x = w_y = 0 gives the SE(2) displacement of
    :func:`se2_exp`.

    Parameters
    ----------
    twist : array_like
        ``(..., 6)`` twists (translation u, rotation vector w).

    Returns
    -------
    numpy.ndarray
        ``(..., 4, 4)`` homogeneous rigid displacements.

    References
    ----------
    Murray, Li & Sastry (1994), eqs. 2.14 and 2.36.
    """
    tw = np.asarray(twist, dtype=float)
    W = so3_hat(tw[..., 3:])
    a = np.linalg.norm(tw[..., 3:], axis=-1)
    first, second, third = (c[..., None, None] for c in _so3_coefficients(a))
    W2 = W @ W
    eye = np.eye(3)
    g = np.zeros((*tw.shape[:-1], 4, 4))
    g[..., :3, :3] = eye + first * W + second * W2
    g[..., :3, 3] = np.einsum("...ij,...j->...i", eye + second * W + third * W2, tw[..., :3])
    g[..., 3, 3] = 1.0
    return g


@njit(cache=True)
def _compose_homogeneous(start, steps, out):
    out[0] = start
    for k in range(steps.shape[0]):
        out[k + 1] = out[k] @ steps[k]


def compose_poses3d(start: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """Lab poses ``(steps+1, 4, 4)`` from a start pose ``(4, 4)`` and per-step body-frame
    rigid displacements ``(steps, 4, 4)`` (see :func:`se3_exp`): ``g_{k+1} = g_k delta_k``
    (compiled loop; the product does not commute, so there is no cumulative-sum form)."""
    steps = np.ascontiguousarray(steps, dtype=float)
    out = np.empty((steps.shape[0] + 1, 4, 4))
    _compose_homogeneous(np.ascontiguousarray(start, dtype=float), steps, out)
    return out
