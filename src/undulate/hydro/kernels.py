"""Compiled mobility kernels of the non-local Stokes models (Numba, cached, parallel).

Each builds the dense ``(3N, 3N)`` mobility ``A`` of N force nodes, ``u_i = sum_j A_ij
f_j``, where ``f_j`` is the force per unit weight (per length on a filament, per area on
a surface) that the fluid exerts on the body at node j, and ``u_i`` the velocity of the
body (= the fluid's, no slip) at node i. The factor ``1 / (8 pi mu)`` is left to the
caller.

References
----------
Cortez, R., Fauci, L. & Medovikov, A. (2005). The method of regularized Stokeslets in
three dimensions: analysis, validation, and application to helical swimming. Phys.
Fluids 17, 031504 (eq. 10: the blob ``15 eps^4 / (8 pi (r^2 + eps^2)^{7/2})`` and its
velocity).
Johnson, R. E. (1980). An improved slender-body theory for Stokes flow. J. Fluid Mech.
99, 411-431; Tornberg, A.-K. & Shelley, M. J. (2004). Simulating the dynamics and
interactions of flexible fibers in Stokes flows. J. Comput. Phys. 196, 8-40 (eq. 5: the
local and integral operators used here).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(cache=True, inline="always")
def _stokeslet_block(rx, ry, rz, e2, scale, out, i, j):
    """``out[3i:3i+3, 3j:3j+3] = scale [(r^2 + 2 e^2) I + r r^T] / (r^2 + e^2)^{3/2}``."""
    r2 = rx * rx + ry * ry + rz * rz
    d = (r2 + e2) ** 1.5
    a = scale * (r2 + 2.0 * e2) / d
    b = scale / d
    out[i, j] = a + b * rx * rx
    out[i, j + 1] = b * rx * ry
    out[i, j + 2] = b * rx * rz
    out[i + 1, j] = b * ry * rx
    out[i + 1, j + 1] = a + b * ry * ry
    out[i + 1, j + 2] = b * ry * rz
    out[i + 2, j] = b * rz * rx
    out[i + 2, j + 1] = b * rz * ry
    out[i + 2, j + 2] = a + b * rz * rz


@njit(cache=True, parallel=True)
def stokeslet_mobility(x, w, eps, out):
    """``8 pi mu A`` of regularized Stokeslets at nodes ``x`` ``(N, 3)`` with weights
    ``w`` and blob sizes ``eps`` ``(N,)``: the force on the fluid at node j is
    ``-w_j f_j``, so ``8 pi mu A_ij = -w_j [(r^2 + 2 eps_j^2) I + r r^T] / (r^2 +
    eps_j^2)^{3/2}``, ``r = x_i - x_j`` (CFM 2005, eq. 10)."""
    n = x.shape[0]
    for i in prange(n):
        for j in range(n):
            _stokeslet_block(
                x[i, 0] - x[j, 0],
                x[i, 1] - x[j, 1],
                x[i, 2] - x[j, 2],
                eps[j] * eps[j],
                -w[j],
                out,
                3 * i,
                3 * j,
            )


@njit(cache=True, inline="always")
def _stokeslet_times(rx, ry, rz, e2, gx, gy, gz):
    """``[(r^2 + 2 e^2) g + (g . r) r] / (r^2 + e^2)^{3/2}``: one regularized Stokeslet
    applied to g, without forming its block."""
    r2 = rx * rx + ry * ry + rz * rz
    d = (r2 + e2) ** 1.5
    a = (r2 + 2.0 * e2) / d
    dot = (rx * gx + ry * gy + rz * gz) / d
    return a * gx + dot * rx, a * gy + dot * ry, a * gz + dot * rz


@njit(cache=True, parallel=True)
def stokeslet_velocity(y, x, g, eps, out):
    """``8 pi mu u(y_k) = sum_j S_eps_j(y_k - x_j) g_j`` at points ``y`` ``(M, 3)`` for
    forces ``g`` ``(N, 3)`` on the fluid at nodes ``x`` (``out`` ``(M, 3)``); with
    ``y = x`` the matrix-free mobility product, O(N^2) work and O(N) memory."""
    for k in prange(y.shape[0]):
        ux = 0.0
        uy = 0.0
        uz = 0.0
        for j in range(x.shape[0]):
            vx, vy, vz = _stokeslet_times(
                y[k, 0] - x[j, 0],
                y[k, 1] - x[j, 1],
                y[k, 2] - x[j, 2],
                eps[j] * eps[j],
                g[j, 0],
                g[j, 1],
                g[j, 2],
            )
            ux += vx
            uy += vy
            uz += vz
        out[k, 0] = ux
        out[k, 1] = uy
        out[k, 2] = uz


@njit(cache=True, parallel=True)
def slender_body_mobility(x, t, s, h, local, subtracted, period, out):
    """``8 pi mu A = -(Lambda + K)`` of Johnson's slender-body theory on N segments
    (nodes ``x`` at their midpoints, unit tangents ``t``, midpoint arclengths ``s``,
    lengths ``h``), with::

        Lambda_i = L_i (I + t t) + (I - 3 t t),     L_i = local[i]
        K_ii = -S_i (I + t t),                      S_i = subtracted[i]
        K_ij = ln((d + h_j/2) / (d - h_j/2)) (d / |R|) (I + R R / |R|^2)

    where ``S_i`` is the integral of ``1/|s_i - s'|`` outside the node's own segment,
    ``d = |s_i - s_j|`` (periodic with ``period`` > 0 for a closed loop) and ``R = x_i -
    x_j``: the integrand's singular factor integrated exactly over segment j, its smooth
    factor at the midpoint (Tornberg & Shelley 2004, eq. 5; the self segment contributes
    nothing at first order)."""
    n = x.shape[0]
    for i in prange(n):
        for j in range(n):
            bi, bj = 3 * i, 3 * j
            if i == j:
                c = local[i] - subtracted[i]
                for p in range(3):
                    for q in range(3):
                        tt = t[i, p] * t[i, q]
                        eye = 1.0 if p == q else 0.0
                        out[bi + p, bj + q] = -(c * (eye + tt) + eye - 3.0 * tt)
                continue
            d = abs(s[i] - s[j])
            if period > 0.0 and d > 0.5 * period:
                d = period - d
            half = 0.5 * h[j]
            weight = np.log((d + half) / (d - half))
            rx = x[i, 0] - x[j, 0]
            ry = x[i, 1] - x[j, 1]
            rz = x[i, 2] - x[j, 2]
            r2 = rx * rx + ry * ry + rz * rz
            factor = -weight * d / np.sqrt(r2)
            r = (rx, ry, rz)
            for p in range(3):
                for q in range(3):
                    eye = 1.0 if p == q else 0.0
                    out[bi + p, bj + q] = factor * (eye + r[p] * r[q] / r2)


@njit(cache=True, inline="always")
def _blake_block(px, py, pz, sx, sy, h, eps, scale, out, i, j):
    """``out[3i:3i+3, 3j:3j+3] = scale`` times the regularized Stokeslet at (sx, sy, h)
    above the no-slip wall z = 0 with its image system, evaluated at (px, py, pz):
    Ainley, Durkin, Embid, Boindala & Cortez (2008), eq. 26, with the sign of the
    rotlet term as corrected by Smith (2009, Proc. R. Soc. A 465, 3605). Writing
    ``R = p - (sx, sy, -h)``, ``Re = sqrt(|R|^2 + e^2)``, ``D = diag(1, 1, -1)``:

        S_ij = S_e(p - s)_ij - S_e(R)_ij                      direct and image Stokeslet
             - 6 h^2 e^2 D_ij / Re^5                           blob term
             + 2 h^2 [D_ij / Re^3 - 3 R_i R_j D_jj / Re^5]     potential dipole
             + 2 h [d_i3 R_j D_jj (|R|^2 + 4 e^2) / Re^5 - D_ij R_3 / Re^3
                    + d_j3 R_i / Re^3 + 3 R_3 R_i R_j D_jj / Re^5]   Stokes dipole
             - 6 h e^2 (d_i3 R_j - d_ij R_3) / Re^5            rotlet difference
    """
    e2 = eps * eps
    rx, ry, rz = px - sx, py - sy, pz - h
    r2 = rx * rx + ry * ry + rz * rz
    d = (r2 + e2) ** 1.5
    R = (px - sx, py - sy, pz + h)
    R2 = R[0] * R[0] + R[1] * R[1] + R[2] * R[2]
    inv = 1.0 / np.sqrt(R2 + e2)
    inv3 = inv * inv * inv
    inv5 = inv3 * inv * inv
    r = (rx, ry, rz)
    for a in range(3):
        for b in range(3):
            delta = 1.0 if a == b else 0.0
            wall = (1.0 if b < 2 else -1.0) * delta  # D_ab
            sign_b = 1.0 if b < 2 else -1.0  # D_bb
            direct = ((r2 + 2.0 * e2) * delta + r[a] * r[b]) / d
            image = ((R2 + 2.0 * e2) * delta + R[a] * R[b]) * inv3
            blob = 6.0 * h * h * e2 * wall * inv5
            dipole = 2.0 * h * h * (wall * inv3 - 3.0 * R[a] * R[b] * sign_b * inv5)
            stokes = (
                2.0
                * h
                * (
                    (R[b] * sign_b * (R2 + 4.0 * e2) * inv5 if a == 2 else 0.0)
                    - wall * R[2] * inv3
                    + (R[a] * inv3 if b == 2 else 0.0)
                    + 3.0 * R[2] * R[a] * R[b] * sign_b * inv5
                )
            )
            rotlet = 6.0 * h * e2 * ((R[b] if a == 2 else 0.0) - delta * R[2]) * inv5
            out[i + a, j + b] = scale * (direct - image - blob + dipole + stokes - rotlet)


@njit(cache=True, parallel=True)
def blake_mobility(x, w, eps, out):
    """``8 pi mu A`` of regularized Stokeslets above the wall z = 0 (each node's force
    on the fluid ``-w_j f_j`` with its image system, :func:`_blake_block`)."""
    n = x.shape[0]
    for i in prange(n):
        for j in range(n):
            _blake_block(
                x[i, 0],
                x[i, 1],
                x[i, 2],
                x[j, 0],
                x[j, 1],
                x[j, 2],
                eps[j],
                -w[j],
                out,
                3 * i,
                3 * j,
            )


@njit(cache=True, parallel=True)
def blake_velocity(y, x, g, eps, out):
    """``8 pi mu u(y_k)`` above the wall z = 0 for forces ``g`` on the fluid at nodes
    ``x`` (``out`` ``(M, 3)``)."""
    for k in prange(y.shape[0]):
        block = np.empty((3, 3))
        for c in range(3):
            out[k, c] = 0.0
        for j in range(x.shape[0]):
            _blake_block(
                y[k, 0], y[k, 1], y[k, 2], x[j, 0], x[j, 1], x[j, 2], eps[j], 1.0, block, 0, 0
            )
            for a in range(3):
                out[k, a] += block[a, 0] * g[j, 0] + block[a, 1] * g[j, 1] + block[a, 2] * g[j, 2]


@njit(cache=True)
def near_corrections(x, eps, pairs, out):
    """``S_eps(r) - S_0(r)`` (3x3 per pair, the regularized minus the singular
    Stokeslet, which a fast multipole method sums) for the node pairs ``(i, j)`` closer
    than the cutoff, into ``out`` ``(pairs, 3, 3)``."""
    for p in range(pairs.shape[0]):
        i, j = pairs[p, 0], pairs[p, 1]
        r = (x[i, 0] - x[j, 0], x[i, 1] - x[j, 1], x[i, 2] - x[j, 2])
        r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2]
        e2 = eps[j] * eps[j]
        d = (r2 + e2) ** 1.5
        s3 = r2**1.5
        for a in range(3):
            for b in range(3):
                eye = 1.0 if a == b else 0.0
                regular = ((r2 + 2.0 * e2) * eye + r[a] * r[b]) / d
                singular = (r2 * eye + r[a] * r[b]) / s3
                out[p, a, b] = regular - singular
