"""Compiled kernels of the 3D force/torque balance (Numba, cached, parallel over steps).

Unknowns per step: the body frame's rigid velocity ``xi = (U, Omega)`` about the reference
point, plus the rate ``w_j`` of every torque-driven joint. Slender element m at ``q``
(relative to the reference point) with tensor ``C = n I + (a - n) t t^T`` moves at

    v_m = U + Omega x q + d_m + sum_j [m on j] w_j e_j x (q - x_j),

with the rates of rate-driven joints folded into the known part ``d_m``. Rigid elements
move with ``(U + Omega x c + d, Omega + w_d)`` (plus their joint's contribution) against
their 6x6 resistance. Zero net force and torque on the body, and for each torque joint
the balance of its sub-body's fluid torque about the axis with the motor torque
(``e_j . sum (q - x_j) x f = -tau_j``), give the symmetric positive-definite system

    A z = b,   A = sum_m P_m^T R_m P_m,   b = (F_ext, N_ext, tau) - sum_m P_m^T R_m d_m,

with ``P_m`` the map from the unknowns z to the element's velocity (Lauga & Powers 2009,
sec. 4; the torque row is the joint's virtual-work balance). For slender elements the
blocks are written out: ``A_UU = C``, ``A_UO = -n [q]x + (a - n) t (q x t)^T``,
``A_OO = n (|q|^2 I - q q^T) + (a - n) (q x t)(q x t)^T``. The system is solved by
Cholesky; residuals are measured from the element forces afterwards.

Inputs are scaled by the caller (:mod:`undulate.solver.core3d`): lengths of order one and
drag coefficients of order one.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

#: Columns of the per-step output: rigid velocity, residuals, dissipation.
OUT_U, OUT_OMEGA = 0, 3
OUT_RES_FORCE, OUT_RES_TORQUE, OUT_DISSIPATION = 6, 7, 8
N_OUT = 9


@njit(cache=True, inline="always")
def _cross(ax, ay, az, bx, by, bz):
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


@njit(cache=True, inline="always")
def _add_slender(A, b, qx, qy, qz, tx, ty, tz, a, n, dx, dy, dz):
    """Add one slender element's rigid-motion blocks (upper triangle of the 6x6 part)
    and its known-velocity term to A, b."""
    delta = a - n
    px, py, pz = _cross(qx, qy, qz, tx, ty, tz)
    q2 = qx * qx + qy * qy + qz * qz
    # A_UU = n I + delta t t^T
    A[0, 0] += n + delta * tx * tx
    A[0, 1] += delta * tx * ty
    A[0, 2] += delta * tx * tz
    A[1, 1] += n + delta * ty * ty
    A[1, 2] += delta * ty * tz
    A[2, 2] += n + delta * tz * tz
    # A_UO = -n [q]x + delta t p^T, [q]x = [[0, -qz, qy], [qz, 0, -qx], [-qy, qx, 0]]
    A[0, 3] += delta * tx * px
    A[0, 4] += n * qz + delta * tx * py
    A[0, 5] += -n * qy + delta * tx * pz
    A[1, 3] += -n * qz + delta * ty * px
    A[1, 4] += delta * ty * py
    A[1, 5] += n * qx + delta * ty * pz
    A[2, 3] += n * qy + delta * tz * px
    A[2, 4] += -n * qx + delta * tz * py
    A[2, 5] += delta * tz * pz
    # A_OO = n (|q|^2 I - q q^T) + delta p p^T
    A[3, 3] += n * (q2 - qx * qx) + delta * px * px
    A[3, 4] += -n * qx * qy + delta * px * py
    A[3, 5] += -n * qx * qz + delta * px * pz
    A[4, 4] += n * (q2 - qy * qy) + delta * py * py
    A[4, 5] += -n * qy * qz + delta * py * pz
    A[5, 5] += n * (q2 - qz * qz) + delta * pz * pz
    # b -= (C d, q x C d)
    td = tx * dx + ty * dy + tz * dz
    fx, fy, fz = n * dx + delta * td * tx, n * dy + delta * td * ty, n * dz + delta * td * tz
    b[0] -= fx
    b[1] -= fy
    b[2] -= fz
    mx, my, mz = _cross(qx, qy, qz, fx, fy, fz)
    b[3] -= mx
    b[4] -= my
    b[5] -= mz


@njit(cache=True, inline="always")
def _apply_slender(tx, ty, tz, a, n, vx, vy, vz):
    """C v for one slender element."""
    td = (a - n) * (tx * vx + ty * vy + tz * vz)
    return n * vx + td * tx, n * vy + td * ty, n * vz + td * tz


@njit(cache=True)
def _cholesky_solve(A, b, size):
    """Solve the SPD system in the upper triangle of A[:size, :size] (overwritten by its
    Cholesky factor) for b in place; False if not positive definite."""
    for j in range(size):
        s = A[j, j]
        for k in range(j):
            s -= A[k, j] * A[k, j]
        if not s > 1e-14 * max(abs(A[j, j]), 1e-300):
            return False
        A[j, j] = np.sqrt(s)
        for i in range(j + 1, size):
            s = A[j, i]
            for k in range(j):
                s -= A[k, j] * A[k, i]
            A[j, i] = s / A[j, j]
    for j in range(size):
        s = b[j]
        for k in range(j):
            s -= A[k, j] * b[k]
        b[j] = s / A[j, j]
    for j in range(size - 1, -1, -1):
        s = b[j]
        for k in range(j + 1, size):
            s -= A[j, k] * b[k]
        b[j] = s / A[j, j]
    return True


@njit(cache=True, inline="always")
def _joint_velocity(axis, point, j, x, y, z):
    """Velocity per unit rate of joint j at (x, y, z): e_j x (r - x_j)."""
    return _cross(
        axis[j, 0], axis[j, 1], axis[j, 2], x - point[j, 0], y - point[j, 1], z - point[j, 2]
    )


@njit(cache=True)
def _rigid_map(c, joint_column, axis, point, j, size):
    """P ``(6, size)``: unknowns to a rigid element's (velocity, angular velocity)."""
    P = np.zeros((6, size))
    for i in range(3):
        P[i, i] = 1.0
        P[3 + i, 3 + i] = 1.0
    # v += Omega x c  ->  columns 3..5 of the translation rows: -[c]x
    P[0, 4], P[0, 5] = c[2], -c[1]
    P[1, 3], P[1, 5] = -c[2], c[0]
    P[2, 3], P[2, 4] = c[1], -c[0]
    if j >= 0 and joint_column[j] >= 0:
        col = joint_column[j]
        ux, uy, uz = _joint_velocity(axis, point, j, c[0], c[1], c[2])
        P[0, col], P[1, col], P[2, col] = ux, uy, uz
        for i in range(3):
            P[3 + i, col] = axis[j, i]
    return P


@njit(cache=True)
def _rigid_known(k, r, centres, velocities, joint, rates, joint_column, axis, point):
    """Known (shape-change and rate-joint) velocity ``(6,)`` of rigid element r."""
    v = velocities[k, r].copy()
    j = joint[r]
    if j >= 0 and joint_column[j] < 0:
        c = centres[k, r]
        ux, uy, uz = _joint_velocity(axis, point, j, c[0], c[1], c[2])
        v[0] += rates[k, j] * ux
        v[1] += rates[k, j] * uy
        v[2] += rates[k, j] * uz
        for i in range(3):
            v[3 + i] += rates[k, j] * axis[j, i]
    return v


@njit(cache=True)
def _slender_known(k, m, s_pos, s_vel, s_joint, rates, joint_column, axis, point):
    """Known velocity of slender element m: shape change plus rate-driven joints."""
    dx, dy, dz = s_vel[k, m, 0], s_vel[k, m, 1], s_vel[k, m, 2]
    j = s_joint[m]
    if j >= 0 and joint_column[j] < 0:
        ux, uy, uz = _joint_velocity(axis, point, j, s_pos[k, m, 0], s_pos[k, m, 1], s_pos[k, m, 2])
        dx += rates[k, j] * ux
        dy += rates[k, j] * uy
        dz += rates[k, j] * uz
    return dx, dy, dz


@njit(cache=True)
def _assemble(
    k,
    s_pos,
    s_vel,
    s_tan,
    s_a,
    s_n,
    s_joint,
    r_cen,
    r_vel,
    r_res,
    r_joint,
    axis,
    point,
    joint_column,
    rates,
    torques,
    external,
    size,
    A,
    b,
):
    """A, b of step k (upper triangle of A)."""
    A[:, :] = 0.0
    b[:] = 0.0
    for i in range(6):
        b[i] = external[k, i]
    for j in range(axis.shape[0]):
        if joint_column[j] >= 0:
            b[joint_column[j]] = torques[k, j]
    for m in range(s_pos.shape[1]):
        qx, qy, qz = s_pos[k, m, 0], s_pos[k, m, 1], s_pos[k, m, 2]
        tx, ty, tz = s_tan[k, m, 0], s_tan[k, m, 1], s_tan[k, m, 2]
        a, n = s_a[k, m], s_n[k, m]
        dx, dy, dz = _slender_known(k, m, s_pos, s_vel, s_joint, rates, joint_column, axis, point)
        _add_slender(A, b, qx, qy, qz, tx, ty, tz, a, n, dx, dy, dz)
        j = s_joint[m]
        if j >= 0 and joint_column[j] >= 0:
            col = joint_column[j]
            ux, uy, uz = _joint_velocity(axis, point, j, qx, qy, qz)
            cx, cy, cz = _apply_slender(tx, ty, tz, a, n, ux, uy, uz)
            mx, my, mz = _cross(qx, qy, qz, cx, cy, cz)
            A[0, col] += cx
            A[1, col] += cy
            A[2, col] += cz
            A[3, col] += mx
            A[4, col] += my
            A[5, col] += mz
            A[col, col] += ux * cx + uy * cy + uz * cz
            fx, fy, fz = _apply_slender(tx, ty, tz, a, n, dx, dy, dz)
            b[col] -= ux * fx + uy * fy + uz * fz
    for r in range(r_cen.shape[1]):
        P = _rigid_map(r_cen[k, r], joint_column, axis, point, r_joint[r], size)
        RP = r_res[k, r] @ P
        v = _rigid_known(k, r, r_cen, r_vel, r_joint, rates, joint_column, axis, point)
        Rv = r_res[k, r] @ v
        for i in range(size):
            for jj in range(i, size):
                s = 0.0
                for c in range(6):
                    s += P[c, i] * RP[c, jj]
                A[i, jj] += s
            s = 0.0
            for c in range(6):
                s += P[c, i] * Rv[c]
            b[i] -= s


@njit(cache=True)
def _balance(
    k,
    z,
    s_pos,
    s_vel,
    s_tan,
    s_a,
    s_n,
    s_joint,
    r_cen,
    r_vel,
    r_res,
    r_joint,
    axis,
    point,
    joint_column,
    rates,
    external,
    out,
    joint_torque,
    forces,
    want_forces,
):
    """Element forces of the solved motion z: residuals, dissipation, and the torque each
    joint's sub-body receives from the fluid about its axis (the motor torque)."""
    acc = np.zeros(8)  # Fx, Fy, Fz, Nx, Ny, Nz, sum|f|, sum|q x f|
    dissipation = 0.0
    for j in range(axis.shape[0]):
        joint_torque[k, j] = 0.0
    for m in range(s_pos.shape[1]):
        qx, qy, qz = s_pos[k, m, 0], s_pos[k, m, 1], s_pos[k, m, 2]
        dx, dy, dz = _slender_known(k, m, s_pos, s_vel, s_joint, rates, joint_column, axis, point)
        ox, oy, oz = _cross(z[3], z[4], z[5], qx, qy, qz)
        vx, vy, vz = z[0] + ox + dx, z[1] + oy + dy, z[2] + oz + dz
        j = s_joint[m]
        if j >= 0 and joint_column[j] >= 0:
            ux, uy, uz = _joint_velocity(axis, point, j, qx, qy, qz)
            w = z[joint_column[j]]
            vx, vy, vz = vx + w * ux, vy + w * uy, vz + w * uz
        cx, cy, cz = _apply_slender(
            s_tan[k, m, 0], s_tan[k, m, 1], s_tan[k, m, 2], s_a[k, m], s_n[k, m], vx, vy, vz
        )
        fx, fy, fz = -cx, -cy, -cz
        mx, my, mz = _cross(qx, qy, qz, fx, fy, fz)
        acc[0] += fx
        acc[1] += fy
        acc[2] += fz
        acc[3] += mx
        acc[4] += my
        acc[5] += mz
        acc[6] += np.sqrt(fx * fx + fy * fy + fz * fz)
        acc[7] += np.sqrt(mx * mx + my * my + mz * mz)
        dissipation += cx * vx + cy * vy + cz * vz
        if j >= 0:
            ux, uy, uz = _joint_velocity(axis, point, j, qx, qy, qz)
            joint_torque[k, j] -= ux * fx + uy * fy + uz * fz
        if want_forces:
            forces[k, m, 0], forces[k, m, 1], forces[k, m, 2] = fx, fy, fz
    size = z.shape[0]
    for r in range(r_cen.shape[1]):
        P = _rigid_map(r_cen[k, r], joint_column, axis, point, r_joint[r], size)
        v = P @ z + _rigid_known(k, r, r_cen, r_vel, r_joint, rates, joint_column, axis, point)
        f = -(r_res[k, r] @ v)
        c = r_cen[k, r]
        mx, my, mz = _cross(c[0], c[1], c[2], f[0], f[1], f[2])
        mx, my, mz = mx + f[3], my + f[4], mz + f[5]
        for i in range(3):
            acc[i] += f[i]
        acc[3] += mx
        acc[4] += my
        acc[5] += mz
        acc[6] += np.sqrt(f[0] ** 2 + f[1] ** 2 + f[2] ** 2)
        acc[7] += np.sqrt(mx * mx + my * my + mz * mz)
        dissipation -= f @ v
        j = r_joint[r]
        if j >= 0:
            ux, uy, uz = _joint_velocity(axis, point, j, c[0], c[1], c[2])
            joint_torque[k, j] -= ux * f[0] + uy * f[1] + uz * f[2]
            joint_torque[k, j] -= axis[j, 0] * f[3] + axis[j, 1] * f[4] + axis[j, 2] * f[5]
    net_f = np.sqrt(
        (acc[0] + external[k, 0]) ** 2
        + (acc[1] + external[k, 1]) ** 2
        + (acc[2] + external[k, 2]) ** 2
    )
    net_t = np.sqrt(
        (acc[3] + external[k, 3]) ** 2
        + (acc[4] + external[k, 4]) ** 2
        + (acc[5] + external[k, 5]) ** 2
    )
    scale_f = acc[6] + np.sqrt(external[k, 0] ** 2 + external[k, 1] ** 2 + external[k, 2] ** 2)
    scale_t = acc[7] + np.sqrt(external[k, 3] ** 2 + external[k, 4] ** 2 + external[k, 5] ** 2)
    out[k, OUT_RES_FORCE] = net_f / scale_f if scale_f > 0 else 0.0
    out[k, OUT_RES_TORQUE] = net_t / scale_t if scale_t > 0 else 0.0
    out[k, OUT_DISSIPATION] = dissipation


@njit(cache=True, parallel=True)
def body_steps(
    s_pos,
    s_vel,
    s_tan,
    s_a,
    s_n,
    s_joint,
    r_cen,
    r_vel,
    r_res,
    r_joint,
    axis,
    point,
    joint_column,
    rates,
    torques,
    external,
    forces,
):
    """Force- and torque-free motion of a 3D body at every step (scaled units, positions
    relative to the reference point).

    Returns ``(out, joint_rates, joint_torques)``: ``out`` ``(steps, N_OUT)`` (rigid
    velocity, residuals, dissipation; NaN row where the system is not positive definite),
    the rate of every joint (given or solved) and the motor torque of every joint (given
    or measured from the forces)."""
    steps = s_pos.shape[0]
    n_joints = axis.shape[0]
    size = 6
    for j in range(n_joints):
        if joint_column[j] >= 0:
            size += 1
    out = np.empty((steps, N_OUT))
    joint_rates = np.empty((steps, n_joints))
    joint_torques = np.empty((steps, n_joints))
    want_forces = forces.shape[0] == steps
    for k in prange(steps):
        A = np.empty((size, size))
        b = np.empty(size)
        _assemble(
            k,
            s_pos,
            s_vel,
            s_tan,
            s_a,
            s_n,
            s_joint,
            r_cen,
            r_vel,
            r_res,
            r_joint,
            axis,
            point[k],
            joint_column,
            rates,
            torques,
            external,
            size,
            A,
            b,
        )
        if not _cholesky_solve(A, b, size):
            out[k, :] = np.nan
            joint_rates[k, :] = np.nan
            joint_torques[k, :] = np.nan
            continue
        for i in range(6):
            out[k, i] = b[i]
        for j in range(n_joints):
            joint_rates[k, j] = b[joint_column[j]] if joint_column[j] >= 0 else rates[k, j]
        _balance(
            k,
            b,
            s_pos,
            s_vel,
            s_tan,
            s_a,
            s_n,
            s_joint,
            r_cen,
            r_vel,
            r_res,
            r_joint,
            axis,
            point[k],
            joint_column,
            rates,
            external,
            out,
            joint_torques,
            forces,
            want_forces,
        )
    return out, joint_rates, joint_torques


@njit(cache=True, parallel=True)
def body_systems(
    s_pos,
    s_vel,
    s_tan,
    s_a,
    s_n,
    s_joint,
    r_cen,
    r_vel,
    r_res,
    r_joint,
    axis,
    point,
    joint_column,
    rates,
    torques,
    external,
):
    """The assembled systems ``A`` ``(steps, size, size)`` (symmetric, both triangles) and
    ``b`` ``(steps, size)`` of :func:`body_steps`, for resistance and propulsion matrices."""
    steps = s_pos.shape[0]
    size = 6
    for j in range(axis.shape[0]):
        if joint_column[j] >= 0:
            size += 1
    A_out = np.empty((steps, size, size))
    b_out = np.empty((steps, size))
    for k in prange(steps):
        A = np.empty((size, size))
        b = np.empty(size)
        _assemble(
            k,
            s_pos,
            s_vel,
            s_tan,
            s_a,
            s_n,
            s_joint,
            r_cen,
            r_vel,
            r_res,
            r_joint,
            axis,
            point[k],
            joint_column,
            rates,
            torques,
            external,
            size,
            A,
            b,
        )
        for i in range(size):
            for j in range(i, size):
                A_out[k, i, j] = A[i, j]
                A_out[k, j, i] = A[i, j]
            b_out[k, i] = b[i]
    return A_out, b_out
