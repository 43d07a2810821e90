"""The drag system of a step, ``A xi = b``, in the two forms the package assembles it.

A trial rigid displacement ``xi = (dx, dy, dtheta)`` of the body frame moves element m by
``v_m = G_m xi + d_m`` with the rigid-motion map ``G_m = [[1, 0, -q_y], [0, 1, q_x]]``. For
a resistance ``R`` relating the stacked element forces to the stacked displacements,
``f = -R v``, zero net force and torque and the dissipation read

    A = G^T R G,   b = -G^T R d,   c = d^T R d,   P(xi) = xi^T A xi - 2 b^T xi + c.

Local drag (block-diagonal ``R`` of 2x2 tensors ``C_m``) is assembled element by element
in the compiled kernels (:func:`undulate.solver.kernels._accumulate`, exposed as
:func:`local_systems`); a dense ``R`` (elements coupled through the fluid) by
:func:`dense_system`. Both are the same sums; a test checks one against the other.
"""

from __future__ import annotations

import numpy as np

from . import kernels


def rigid_motion_map(q: np.ndarray) -> np.ndarray:
    """G_m = [[1, 0, -q_y], [0, 1, q_x]] for every element position ``q`` ``(..., 2)``:
    ``(..., 2, 3)``, mapping (dx, dy, dtheta) to the element's displacement."""
    G = np.zeros((*q.shape[:-1], 2, 3))
    G[..., 0, 0] = 1.0
    G[..., 1, 1] = 1.0
    G[..., 0, 2] = -q[..., 1]
    G[..., 1, 2] = q[..., 0]
    return G


def dense_system(
    positions: np.ndarray, displacements: np.ndarray, resistance: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``A (steps, 3, 3)``, ``b (steps, 3)``, ``c (steps,)`` for a dense resistance
    ``(steps, 2M, 2M)`` acting on the stacked displacements of M elements at
    ``positions`` ``(steps, M, 2)`` (relative to the point xi is taken about)."""
    steps, count = positions.shape[:2]
    G = rigid_motion_map(positions).reshape(steps, 2 * count, 3)
    d = displacements.reshape(steps, 2 * count)
    RG = resistance @ G
    Rd = np.einsum("kij,kj->ki", resistance, d)
    A = np.einsum("kim,kin->kmn", G, RG)
    b = -np.einsum("kim,ki->km", G, Rd)
    c = np.einsum("ki,ki->k", d, Rd)
    return A, b, c


def local_systems(
    positions, displacements, tangents, a, n
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``A``, ``b``, ``c`` as in :func:`dense_system` for local drag elements (tensor
    ``C_m = n_m I + (a_m - n_m) t_m t_m^T``), about the body-frame origin, from the
    compiled assembly the solvers use."""
    packed = kernels.element_systems(positions, displacements, tangents, a, n)
    upper = packed[:, :6]
    A = np.empty((len(packed), 3, 3))
    for (i, j), column in zip(np.transpose(np.triu_indices(3)), upper.T, strict=True):
        A[:, i, j] = A[:, j, i] = column
    return A, packed[:, 6:9].copy(), packed[:, 9].copy()
