"""Pumps: a tethered undulator and a carpet of cilia above a wall.

**Tethered undulator.** A planar gait whose body is held: ``clamped`` (no rigid motion:
the shapes are the lab-frame shapes) or anchored at the ``head`` (a pivot: it may turn
about its first point, the torque there vanishing). Each step solves the free-swimmer
system with the held motions removed; the fluid's force on the body is what the anchor
must resist, so the mean ``anchor_force`` is the pull a tethered swimmer exerts (its
stall force), in the direction it would swim. For the clamped body at each instant
``anchor force = R(t) xi(t)``, the instantaneous resistance times the free swimmer's
twist (linearity of Stokes flow; tested).

**Flow along a wall.** A point force F parallel to a no-slip wall at height h drives a
net volume flux ``Q = F h / (pi mu)`` through any plane across it (the flux of the Blake
image system; checked by quadrature in the tests), so a body's forces on the fluid
``g_j`` at heights ``h_j`` pump ``Q = sum_j g_jx h_j / (pi mu)`` along x, exactly, for
any shape: the ``flow_rate`` of wall set-ups.

**Cilia.** Each cilium, clamped at its base on the wall, beats in the x-z plane with a
tangent angle ``phi(s, t)`` from the wall's normal: an effective stroke (a fraction of
the period) sweeps the straight cilium from ``-Phi`` to ``+Phi``; the recovery stroke
brings it back as a bend that starts at the base and travels to the tip, the tip
lagging by ``asymmetry`` of the recovery (0: the effective stroke reversed, a
reciprocal beat that pumps nothing). Any user beat is a function ``phi(s, phase)``;
one may name its strokes' phase boundaries in a ``strokes`` attribute (the parametrised
beat does).

**Time rule.** The volume a step pumps depends only on the two configurations it joins
(Stokes flow has no time scale), and the step's rule is odd under their exchange (nodes
at the midpoint, displacement ``b - a``), so a stroke traversed back over the *same*
configurations pumps minus what it pumped forward, to round-off. The beat is therefore
sampled stroke by stroke: each stroke gets the same number of steps, uniform in phase
within it (:func:`beat_phases`). A reciprocal beat (its recovery the effective stroke
reversed, at whatever uniform speed) meets the same configurations both ways and pumps
nothing to round-off; uniform steps over the whole period (an effective stroke a third
of it) met different ones and left a residual of about 1% of the asymmetric beat's flow
at 60 steps, falling as 1/steps^2. Mean rates are time means over the steps' durations.
``efficiency = mu Q^2 / (P L^3)`` (Osterman & Vilfan 2011, PNAS 108, 15727, as
recalled).
"""

from __future__ import annotations

import itertools

import numpy as np

from ..errors import InputError, ParameterError, require_positive
from .bodies import FilamentNodes
from .models import RegularizedStokeslets
from .swim import PlanarHydro, step_forces, step_nodes

ANCHORS = ("head", "clamped")


def wall_flow_rate(forces_on_fluid: np.ndarray, heights: np.ndarray, viscosity: float) -> float:
    """Volume flux along x (m^3/s) pumped past a plane across the wall by point forces
    on the fluid (N) at ``heights`` (m) above it: ``sum F_x h / (pi mu)``."""
    return float(np.sum(forces_on_fluid[:, 0] * heights) / (np.pi * viscosity))


def tethered_swimmer(shapes, times, hydro: PlanarHydro, anchor: str = "head") -> dict:
    """Mean anchor force (N, lab frame, along the swimming direction for a forward
    swimmer), anchor torque (N m, about the head; zero for a pivot), power (W) and,
    above a wall, the flow rate (m^3/s) of a tethered planar gait ``shapes`` ``(frames,
    points, 2)`` at ``times`` (s, spanning whole periods). Per step also
    ``anchor_forces``, ``anchor_torques``, ``rotation`` (rad, the pivoting body's
    orientation)."""
    if anchor not in ANCHORS:
        raise ParameterError(f"anchor must be one of {ANCHORS}, got {anchor!r}")
    shapes = np.asarray(shapes, float)
    dt = np.diff(np.asarray(times, float))
    if len(shapes) < 2 or np.any(dt <= 0):
        raise InputError("need at least two frames at increasing times")
    mu = getattr(hydro.model, "viscosity", None)
    motions = (5,) if anchor == "head" else ()
    steps = len(shapes) - 1
    force, torque = np.zeros((steps, 2)), np.zeros(steps)
    power, flow, rotation = np.zeros(steps), np.zeros(steps), np.zeros(steps + 1)
    for k in range(steps):
        head = shapes[k, 0]
        step = step_forces(shapes[k], shapes[k + 1], hydro, head, motions)
        nodes, f = step.nodes, step.forces
        omega = step.free_motion[0] if anchor == "head" else 0.0
        wf = nodes.weights[:, None] * f / dt[k]  # N per node, body frame
        q = nodes.nodes[:, :2] - head
        c, s = np.cos(rotation[k] + 0.5 * omega), np.sin(rotation[k] + 0.5 * omega)
        lab = wf[:, :2] @ np.array([[c, s], [-s, c]])
        force[k] = lab.sum(axis=0)
        torque[k] = np.sum(q[:, 0] * wf[:, 1] - q[:, 1] * wf[:, 0])
        power[k] = -_body_power(nodes, f, shapes[k], shapes[k + 1], omega, head) / dt[k] ** 2
        if hydro.wall_distance is not None:
            flow[k] = wall_flow_rate(-lab, nodes.nodes[:, 2], mu)
        rotation[k + 1] = rotation[k] + omega
    mean = {
        "anchor_force": (force * dt[:, None]).sum(0) / dt.sum(),
        "anchor_torque": float((torque * dt).sum() / dt.sum()),
        "power": float((power * dt).sum() / dt.sum()),
    }
    return {
        "anchor": anchor,
        "anchor_force": mean["anchor_force"].tolist(),
        "anchor_torque": mean["anchor_torque"],
        "power": mean["power"],
        "flow_rate": float((flow * dt).sum() / dt.sum()) if hydro.wall_distance else None,
        "anchor_forces": force,
        "anchor_torques": torque,
        "rotation": rotation,
    }


def _body_power(nodes: FilamentNodes, f, a, b, omega, head) -> float:
    """sum w f . v over the nodes, v the shape change plus the pivot's rotation (J s^2
    per step^2 units: the caller divides by dt^2)."""
    shift = 0.5 * ((b[1:] + b[:-1]) - (a[1:] + a[:-1]))
    q = nodes.nodes[:, :2] - head
    v = shift + omega * np.column_stack([-q[:, 1], q[:, 0]])
    return float(np.sum(nodes.weights[:, None] * f[:, :2] * v))


def beat_angle(length: float, amplitude: float, asymmetry: float, effective: float = 1 / 3):
    """The parametrised asymmetric beat ``phi(s, phase)`` (rad from the wall normal,
    positive towards +x) of a cilium of ``length`` (m): effective stroke over the first
    ``effective`` of the period, recovery over the rest with the tip lagging the base
    by ``asymmetry`` (0 to 0.9) of it (module docstring)."""
    require_positive("length", length)
    if not 0 < amplitude < np.pi / 2:
        raise ParameterError(f"beat amplitude must be in (0, pi/2) rad, got {amplitude!r}")
    if not 0 <= asymmetry <= 0.9:
        raise ParameterError(f"beat asymmetry must be in [0, 0.9], got {asymmetry!r}")
    if not 0 < effective < 1:
        raise ParameterError(f"the effective stroke's share must be in (0, 1), got {effective!r}")

    def phi(s, phase):
        p = np.mod(phase, 1.0)
        progress = np.clip(p / effective, 0, 1)
        forward = -amplitude * np.cos(np.pi * progress)
        r = np.clip((p - effective) / (1 - effective), 0, 1)
        local = np.clip((r - asymmetry * s / length) / (1 - asymmetry), 0, 1)
        back = amplitude * np.cos(np.pi * local)
        return np.where(p < effective, forward + 0 * s, back)

    phi.strokes = (0.0, effective, 1.0)
    return phi


def beat_phases(phi, phases: int) -> np.ndarray:
    """Phases (periods, from 0 to 1 inclusive) at which the beat ``phi`` is sampled:
    the same number of steps in each stroke of ``phi.strokes`` (phase boundaries from 0
    to 1; one stroke, the whole period, when absent), uniform in phase within it, at
    least ``phases`` steps in all (rounded up to a multiple of the strokes)."""
    edges = np.asarray(getattr(phi, "strokes", (0.0, 1.0)), float)
    if edges[0] != 0.0 or edges[-1] != 1.0 or np.any(np.diff(edges) <= 0):
        raise ParameterError(f"a beat's strokes must rise from 0 to 1, got {edges.tolist()}")
    per = -(-int(phases) // (len(edges) - 1))
    parts = [np.linspace(a, b, per + 1)[:-1] for a, b in itertools.pairwise(edges)]
    return np.concatenate([*parts, [1.0]])


def cilium_shapes(phi, length: float, base, segments: int, phases) -> np.ndarray:
    """Vertices ``(phases, segments + 1, 3)`` (m) of a cilium with base at ``base``
    (x, y, z) beating in the x-z plane with tangent angle ``phi(s, phase)`` from the
    normal: ``x = int sin phi ds``, ``z = int cos phi ds`` (midpoint rule on a fine
    sub-grid, so arclength is kept to the sub-grid's accuracy)."""
    fine = 8 * segments
    s = (np.arange(fine) + 0.5) * length / fine
    angles = np.asarray([phi(s, p) for p in np.asarray(phases, float)])
    ds = length / fine
    dx = np.cumsum(np.sin(angles) * ds, axis=1)
    dz = np.cumsum(np.cos(angles) * ds, axis=1)
    take = np.arange(8, fine + 1, 8) - 1
    out = np.zeros((len(angles), segments + 1, 3))
    out[:, 1:, 0] = dx[:, take]
    out[:, 1:, 2] = dz[:, take]
    return out + np.asarray(base, float)


def cilia_carpet(
    cilia: int = 1,
    spacing: float = 5e-6,
    length: float = 10e-6,
    radius: float = 0.1e-6,
    asymmetry: float = 0.5,
    amplitude: float = 1.2,
    viscosity: float = 1e-3,
    frequency: float = 30.0,
    segments: int | None = None,
    phases: int = 60,
    beat=None,
    phase_lag: float = 0.0,
    solver: str = "dense",
) -> dict:
    """A row of ``cilia`` cilia along y, ``spacing`` apart, beating in the x-z plane above
    the wall z = 0 (regularized Stokeslets with the wall's images, blob sqrt(e) radius,
    all hydrodynamic interactions; ``segments`` defaults to the fewest no coarser than
    the blob), each ``phase_lag`` periods behind its neighbour at -y (a metachronal wave
    along +y; 0: all in phase), stepped through the phases of :func:`beat_phases` (in
    phase) or ``phases`` steps uniform in time (with a lag, when the cilia are in
    different strokes at once). ``solver`` (``dense``, ``iterative`` or ``auto``,
    :func:`~undulate.hydro.solve.choose_solver`) solves each step's mobility by LU or by
    preconditioned GMRES on the matrix-free image-system product, started from the last
    step's forces.

    Returns the mean ``flow_rate`` (m^3/s, along x), ``flow_rate_per_width`` (m^2/s,
    over the row's width ``cilia x spacing``), ``flow_rate_per_cilium`` (m^3/s),
    ``power`` (W), ``efficiency``, the ``phases`` (steps) used, per-step ``flow_rates``
    (m^3/s), the sampled phases ``phase`` (periods), the ``solver`` used and, by GMRES,
    the iterations and final relative residual of each step."""
    from .solve import choose_solver

    if not (isinstance(cilia, (int, np.integer)) and 1 <= cilia <= 1000):
        raise ParameterError(f"cilia must be an integer from 1 to 1000, got {cilia!r}")
    if not (np.isfinite(phase_lag) and -0.5 <= phase_lag <= 0.5):
        raise ParameterError(f"phase lag must be within [-0.5, 0.5] periods, got {phase_lag!r}")
    require_positive("spacing", spacing)
    require_positive("radius", radius)
    require_positive("frequency", frequency)
    if cilia > 1 and spacing <= 2 * radius:
        raise InputError(f"cilia {spacing:g} m apart overlap: they are {2 * radius:g} m thick")
    phi = beat or beat_angle(length, amplitude, asymmetry)
    model = RegularizedStokeslets(viscosity, wall=True)
    if segments is None:
        segments = cilium_segments(length, radius)
    base_height = model.blob_factor * radius  # the first node clears the wall
    phase = beat_phases(phi, phases) if phase_lag == 0 else np.linspace(0.0, 1.0, phases + 1)
    phases = len(phase) - 1
    bases = [(0.0, (k - 0.5 * (cilia - 1)) * spacing, base_height) for k in range(cilia)]
    shapes = np.stack(
        [
            cilium_shapes(phi, length, b, segments, phase - k * phase_lag)
            for k, b in enumerate(bases)
        ],
        axis=1,
    )
    dt = np.diff(phase) / frequency
    chosen = choose_solver(solver, model, cilia * segments)
    flow, power = np.zeros(phases), np.zeros(phases)
    iterations, residuals, f = [], [], None
    for k in range(phases):
        nodes, velocities = _carpet_nodes(shapes[k], shapes[k + 1], radius)
        rhs = velocities.ravel() / dt[k]
        if chosen == "dense":
            f = np.linalg.solve(model.mobility(nodes), rhs)
        else:
            from .iterative import solve_mobility

            solved = solve_mobility(nodes, model, rhs, x0=f)
            f = solved.forces
            iterations.append(solved.iterations[0])
            residuals.append(solved.residuals[0])
        g = -nodes.weights[:, None] * f.reshape(-1, 3)  # on the fluid, N
        flow[k] = wall_flow_rate(g, nodes.nodes[:, 2], viscosity)
        power[k] = float(np.sum(g * velocities / dt[k]))
    q, p = float(np.sum(flow * dt) * frequency), float(np.sum(power * dt) * frequency)
    return {
        "cilia": cilia,
        "flow_rate": q,
        "flow_rate_per_width": q / (cilia * spacing),
        "flow_rate_per_cilium": q / cilia,
        "power": p,
        "efficiency": viscosity * q**2 / (p * length**3) if p > 0 else None,
        "phases": phases,
        "phase_lag": float(phase_lag),
        "flow_rates": flow,
        "phase": phase,
        "shapes": shapes,
        "solver": chosen,
        "gmres_iterations": iterations or None,
        "gmres_residuals": residuals or None,
    }


def cilium_segments(length: float, radius: float) -> int:
    """The fewest segments of a cilium no coarser than the blob (sqrt(e) radius), each a
    force node of :func:`cilia_carpet`."""
    from .models import MATCHED_BLOB

    return int(np.ceil(length / (MATCHED_BLOB * radius)))


def _carpet_nodes(a: np.ndarray, b: np.ndarray, radius: float):
    """Force nodes of all cilia for the step from ``a`` to ``b`` ``(cilia, vertices,
    3)`` (each as the swimmers' :func:`~undulate.hydro.swim.step_nodes`), and their
    displacements over the step."""
    steps = [step_nodes(a[c], b[c], radius, "uniform") for c in range(len(a))]
    nodes = FilamentNodes(
        *(
            np.concatenate([getattr(n, f) for n, _ in steps])
            for f in ("nodes", "tangents", "weights", "radius")
        )
    )
    return nodes, np.concatenate([shift for _, shift in steps])
