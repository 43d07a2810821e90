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


@njit(cache=True, parallel=True)
def stokeslet_velocity(y, x, g, eps, out):
    """``8 pi mu u(y_k) = sum_j S_eps_j(y_k - x_j) g_j`` at points ``y`` ``(M, 3)`` for
    forces ``g`` ``(N, 3)`` on the fluid at nodes ``x`` (``out`` ``(M, 3)``)."""
    for k in prange(y.shape[0]):
        block = np.empty((3, 3))
        ux = 0.0
        uy = 0.0
        uz = 0.0
        for j in range(x.shape[0]):
            _stokeslet_block(
                y[k, 0] - x[j, 0],
                y[k, 1] - x[j, 1],
                y[k, 2] - x[j, 2],
                eps[j] * eps[j],
                1.0,
                block,
                0,
                0,
            )
            ux += block[0, 0] * g[j, 0] + block[0, 1] * g[j, 1] + block[0, 2] * g[j, 2]
            uy += block[1, 0] * g[j, 0] + block[1, 1] * g[j, 1] + block[1, 2] * g[j, 2]
            uz += block[2, 0] * g[j, 0] + block[2, 1] * g[j, 1] + block[2, 2] * g[j, 2]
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
