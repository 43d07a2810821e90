"""Rigid-body resistance, free swimming and flow fields for any hydrodynamic model.

All three problems rest on the dense mobility ``A`` of :mod:`undulate.hydro.models`.

- **Resistance** of a rigid body about a point ``c``: solve ``A f = U + Omega x (x_i -
  c)`` for the six unit motions; ``(F, T) = -R (U, Omega)`` with ``F = sum w_i f_i``,
  ``T = sum w_i (x_i - c) x f_i``.
- **Free swimming** with prescribed shape change (velocities ``v_i`` in the body frame):
  the single ``(3N + 6)`` system

      sum_j A_ij f_j - U - Omega x (x_i - c) = v_i,
      sum_j w_j f_j = 0,   sum_j w_j (x_j - c) x f_j = 0,

  one dense LU per step, built once (:func:`free_swimmer_system`) for every swimmer
  here; the planar gaits of :mod:`undulate.hydro.swim` keep the in-plane rows of it. For
  local drag its 6x6 Schur complement is the planar solver's system, which the tests
  compare against.
- **Flow**: the fluid velocity at any points from the node forces (regularized
  Stokeslets of the model's blobs; for slender-body theory and local drag, the line of
  Stokeslets with the matched blob ``sqrt(e) a``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError, ParameterError
from . import kernels
from .models import MAX_DENSE_NODES, Hydrodynamics, RegularizedStokeslets, require_above_wall


def rigid_motion_map(nodes: np.ndarray, centre) -> np.ndarray:
    """``J`` ``(3N, 6)``: the node velocities ``U + Omega x (x_i - c)`` of a twist."""
    q = np.asarray(nodes, float) - np.asarray(centre, float)
    n = len(q)
    J = np.zeros((n, 3, 6))
    J[:, :, :3] = np.eye(3)
    J[:, 0, 4], J[:, 0, 5] = q[:, 2], -q[:, 1]
    J[:, 1, 3], J[:, 1, 5] = -q[:, 2], q[:, 0]
    J[:, 2, 3], J[:, 2, 4] = q[:, 1], -q[:, 0]
    return J.reshape(3 * n, 6)


#: Solvers of a regularized-Stokeslet resistance: ``dense`` LU of the mobility,
#: ``iterative`` (preconditioned GMRES, matrix-free: :mod:`undulate.hydro.iterative`),
#: ``auto`` (iterative above :data:`ITERATIVE_NODES` nodes where it applies).
SOLVERS = ("auto", "dense", "iterative")
#: Nodes above which ``auto`` takes the iterative solver (regularized Stokeslets): the
#: measured crossover of the six-column resistance of a sphere of blobs, dense LU against
#: block GMRES (direct product, overlapping-block preconditioner) on this 2-core machine:
#: ``python benchmarks/bench_hydro.py --sections resistance --sphere-nodes 1500 2000 3000
#: 4000`` gave dense / GMRES 1.33 / 1.98 s at 1500, 2.36 / 2.72 at 2000, 7.66 / 5.29 at
#: 3000, 16.5 / 8.45 at 4000 (power-law fits cross at 2191). With one GMRES per column
#: (before block GMRES) the crossover was about 6000 nodes.
ITERATIVE_NODES = 2500
#: Old name of the dense limit (the matrix-free path is also taken where the dense
#: matrix would not fit).
DENSE_NODES = MAX_DENSE_NODES
METHODS = ("auto", "dense", "gmres", "fmm")


@dataclass(frozen=True)
class ResistanceSolve:
    """A resistance and how it was solved.

    Attributes
    ----------
    resistance : numpy.ndarray
        The 6x6 grand resistance (:func:`resistance`).
    solver : str
        ``dense`` or ``iterative``.
    product : str or None
        The iterative path's product (``direct`` or ``fmm``), None for dense.
    iterations : tuple or None
        GMRES iterations of each of the six right-hand sides (1).
    residuals : tuple or None
        Final relative residual ``|b - A f| / |b|`` of each (1).
    """

    resistance: np.ndarray
    solver: str
    product: str | None = None
    iterations: tuple | None = None
    residuals: tuple | None = None

    def summary(self) -> dict:
        """JSON keys: ``solver``, ``product``, ``gmres_iterations``, ``gmres_residuals``."""
        return {
            "solver": self.solver,
            "product": self.product,
            "gmres_iterations": None if self.iterations is None else list(self.iterations),
            "gmres_residuals": None if self.residuals is None else list(self.residuals),
        }


def choose_solver(solver: str, model, nodes: int) -> str:
    """``dense`` or ``iterative`` for ``solver`` (one of :data:`SOLVERS`) on a body of
    ``nodes`` nodes in ``model``; refuses ``iterative`` where it does not apply."""
    if solver not in SOLVERS:
        raise ParameterError(f"solver must be one of {SOLVERS}, got {solver!r}")
    applies = isinstance(model, RegularizedStokeslets)
    if solver == "iterative" and not applies:
        raise ParameterError(
            f"--solver iterative is for regularized Stokeslets, not the {model.name} model: "
            "use --solver dense"
        )
    if solver == "auto":
        return "iterative" if applies and nodes > ITERATIVE_NODES else "dense"
    return solver


def resistance_solve(
    body,
    model: Hydrodynamics,
    centre=(0.0, 0.0, 0.0),
    solver: str = "auto",
    product: str = "direct",
) -> ResistanceSolve:
    """:func:`resistance` with the solver chosen by name (:data:`SOLVERS`,
    :func:`choose_solver`) and its GMRES counters kept (:class:`ResistanceSolve`).
    ``product`` (``direct`` or ``fmm``) is the iterative solver's mobility product."""
    _check_model(model)
    chosen = choose_solver(solver, model, len(body.weights))
    J = rigid_motion_map(body.nodes, centre)
    if chosen == "dense":
        f = np.linalg.solve(model.mobility(body), J)  # forces per unit weight, six motions
        info = {}
    else:
        from .iterative import solve_mobility

        solution = solve_mobility(body, model, J, product)
        f = solution.forces
        info = {
            "product": product,
            "iterations": solution.iterations,
            "residuals": solution.residuals,
        }
    R = -(J.T * np.repeat(body.weights, 3)) @ f
    mu = getattr(model, "viscosity", None)
    if mu is not None and hasattr(body, "tangents"):
        t = body.tangents
        spin = 4 * np.pi * mu * body.radius**2 * body.weights
        R[3:, 3:] += np.einsum("n,ni,nj->ij", spin, t, t)
    # symmetric by reciprocity; drop the discretisation's asymmetry
    return ResistanceSolve(0.5 * (R + R.T), chosen, **info)


def resistance(
    body, model: Hydrodynamics, centre=(0.0, 0.0, 0.0), method: str = "auto"
) -> np.ndarray:
    """The 6x6 grand resistance of a rigid body about ``centre``: ``(F, T) = -R (U,
    Omega)`` (blocks in N s/m, N s, N s m). A filament's centreline of forces cannot
    resist spinning about its own tangent, so for filaments in a model with a viscosity
    the local rotlet torque ``4 pi mu a^2`` per length about the tangent is added (the
    slender-body result; it gives Chwang & Wu's axial torque of a slender spheroid).

    ``method``: ``dense`` (LU of the mobility), ``gmres`` or ``fmm`` (matrix-free with
    the direct or the FMM product, for free-space regularized Stokeslets:
    :mod:`undulate.hydro.iterative`), or ``auto`` (GMRES above
    :data:`ITERATIVE_NODES` nodes where it applies). :func:`resistance_solve` also
    returns the GMRES counters."""
    if method not in METHODS:
        raise ParameterError(f"method must be one of {METHODS}, got {method!r}")
    solver = {"gmres": "iterative", "fmm": "iterative"}.get(method, method)
    if solver == "iterative" and not (isinstance(model, RegularizedStokeslets) and not model.wall):
        raise ParameterError(f"method {method!r} is for regularized Stokeslets in free space")
    product = "fmm" if method == "fmm" else "direct"
    return resistance_solve(body, model, centre, solver, product).resistance


def free_swimmer_system(body, velocities, model: Hydrodynamics, centre) -> tuple:
    """The ``(3N + 6)`` free-swimmer system of ``body`` (N nodes) in ``model``: matrix
    ``[[A, -J], [J^T W, 0]]`` and right-hand side ``(v, 0)``, with ``A`` the mobility,
    ``J`` the rigid-motion map about ``centre`` (m) and ``W`` the node weights, for the
    shape-change ``velocities`` ``(N, 3)`` (m/s, or m per step). Its solution is the
    forces per unit weight ``(3N,)`` and the twist ``(U, Omega)`` about ``centre``:
    ``A f - U - Omega x (x - c) = v`` with zero net force and torque."""
    weights = np.asarray(body.weights, float)
    n = len(weights)
    J = rigid_motion_map(body.nodes, centre)
    M = np.zeros((3 * n + 6, 3 * n + 6))
    M[: 3 * n, : 3 * n] = model.mobility(body)
    M[: 3 * n, 3 * n :] = -J
    M[3 * n :, : 3 * n] = J.T * np.repeat(weights, 3)
    rhs = np.concatenate([np.asarray(velocities, float).ravel(), np.zeros(6)])
    return M, rhs


def balance_residuals(arms: np.ndarray, forces: np.ndarray) -> tuple[float, float]:
    """Relative net force and torque of the node ``forces`` ``(N, 3)`` (or ``(N, 2)``
    in a plane, torques about its normal) at ``arms`` from the centre: ``|sum F| / sum
    |F components|`` and ``|sum q x F| / sum |q x F|`` (zero for an exact free swimmer,
    so round-off measures the solve)."""
    if forces.shape[1] == 2:
        torques = (arms[:, 0] * forces[:, 1] - arms[:, 1] * forces[:, 0])[:, None]
    else:
        torques = np.cross(arms, forces)
    net_torque = np.linalg.norm(torques.sum(0))
    return (
        float(np.linalg.norm(forces.sum(0)) / np.abs(forces).sum()),
        float(net_torque / max(np.linalg.norm(torques, axis=1).sum(), 1e-300)),
    )


@dataclass(frozen=True)
class SwimStep:
    """One instant of free swimming (body frame, SI units).

    Attributes
    ----------
    velocity, angular_velocity : numpy.ndarray
        ``(3,)`` the rigid twist about ``centre`` (m/s and rad/s, or m and rad per
        step when the shape change is given per step).
    centre : numpy.ndarray
        ``(3,)`` the point the twist is taken about (m).
    forces : numpy.ndarray
        ``(N, 3)`` the fluid's force on the body per unit weight at each node (N/m on a
        filament, Pa on a surface, times the step's duration for per-step shape
        changes).
    residual_force, residual_torque : float
        Relative net force and torque (:func:`balance_residuals`).
    gmres_iterations, gmres_residual : int or float or None
        By GMRES: its block iterations and largest final relative residual (None for
        the dense LU).
    """

    velocity: np.ndarray
    angular_velocity: np.ndarray
    centre: np.ndarray
    forces: np.ndarray
    residual_force: float
    residual_torque: float
    gmres_iterations: int | None = None
    gmres_residual: float | None = None

    @property
    def twist(self) -> np.ndarray:
        """``(6,)``: (velocity, angular velocity)."""
        return np.concatenate([self.velocity, self.angular_velocity])


def swim_step(
    body,
    velocities,
    model: Hydrodynamics,
    centre=None,
    solver: str = "dense",
    product: str = "direct",
    x0=None,
) -> SwimStep:
    """One instant of free swimming: the body's shape-change ``velocities`` ``(N, 3)`` at
    its nodes (m/s, or m per step: the problem is linear) give its rigid twist about
    ``centre`` (default: the nodes' weighted centroid) and the node forces.

    ``solver="dense"``: one dense LU of the :func:`free_swimmer_system`.
    ``"iterative"`` (free-space regularized Stokeslets, :func:`choose_solver`; ``auto``
    picks by :data:`ITERATIVE_NODES`): seven GMRES solves ``A F = [J, v]`` sharing one
    operator and preconditioner, then the 6x6 Schur complement: ``f = F_v + F_J t``
    with ``t = -(J^T W F_J)^-1 J^T W F_v`` (zero net force and torque). ``x0`` ``(3N,
    7)``: starting forces of the seven columns (e.g. a previous step's)."""
    _check_model(model)
    x, w = body.nodes, np.asarray(body.weights, float)
    c = np.average(x, axis=0, weights=w) if centre is None else np.asarray(centre, float)
    v = np.asarray(velocities, float)
    if v.shape != x.shape or not np.all(np.isfinite(v)):
        raise InputError(f"velocities must be finite with shape {x.shape}, got {v.shape}")
    n = len(x)
    counters = (None, None)
    if choose_solver(solver, model, n) == "dense":
        solution = np.linalg.solve(*free_swimmer_system(body, v, model, c))
        f, twist = solution[: 3 * n].reshape(n, 3), solution[3 * n :]
    else:
        from .iterative import solve_mobility

        J = rigid_motion_map(x, c)
        columns = solve_mobility(body, model, np.column_stack([J, v.ravel()]), product, x0=x0)
        JW = J.T * np.repeat(w, 3)
        twist = -np.linalg.solve(JW @ columns.forces[:, :6], JW @ columns.forces[:, 6])
        f = (columns.forces[:, 6] + columns.forces[:, :6] @ twist).reshape(n, 3)
        counters = (columns.iterations[0], max(columns.residuals))
    residual_force, residual_torque = balance_residuals(x - c, w[:, None] * f)
    return SwimStep(twist[:3], twist[3:], c, f, residual_force, residual_torque, *counters)


def flow_velocity(points, body, forces, model: Hydrodynamics) -> np.ndarray:
    """Fluid velocity ``(M, 3)`` (m/s) at ``points`` ``(M, 3)`` driven by the node
    ``forces`` per unit weight (the fluid's force on the body) of ``body`` in ``model``'s
    viscosity: a regularized Stokeslet ``-w_j f_j`` at each node, with the model's blobs
    (matched blobs ``sqrt(e) a`` for slender-body theory and local drag) and, for a
    model with a wall, their images."""
    y = np.ascontiguousarray(np.asarray(points, float).reshape(-1, 3))
    if not np.all(np.isfinite(y)):
        raise InputError("flow points must be finite")
    stokeslets = (
        model
        if isinstance(model, RegularizedStokeslets)
        else RegularizedStokeslets(getattr(model, "viscosity", None) or _viscosity(model))
    )
    eps = stokeslets.blobs(body) if hasattr(body, "blob") else stokeslets.blob_factor * body.radius
    g = -np.asarray(body.weights, float)[:, None] * np.asarray(forces, float)
    out = np.empty_like(y)
    nodes = np.ascontiguousarray(body.nodes, float)
    if stokeslets.wall:
        require_above_wall(y, "flow point")
        kernels.blake_velocity(y, nodes, g, eps, out)
    else:
        kernels.stokeslet_velocity(y, nodes, g, eps, out)
    return out / (8 * np.pi * stokeslets.viscosity)


def _viscosity(model) -> float:
    raise InputError(f"the {model.name} model has no viscosity: flow needs one")


def _check_model(model) -> None:
    if not isinstance(model, Hydrodynamics):
        missing = [a for a in ("name", "mobility") if not hasattr(model, a)]
        raise InputError(
            f"{type(model).__name__} is not a hydrodynamic model: it lacks {missing} "
            "(see undulate.hydro.Hydrodynamics)"
        )
