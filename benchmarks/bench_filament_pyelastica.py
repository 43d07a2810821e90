"""The planar elastic filament side by side with PyElastica on the same problem: a
tethered filament in local resistive drag, its tangent angle imposed at s = 0 as
theta0 sin(wt), the other end free, at Sp = 4.

    pip install pyelastica          # the peer (not a dependency of undulate)
    python benchmarks/bench_filament_pyelastica.py [--segments 50 200]
        [--peer-periods 8 0.02] [--json]

The problem, in SI units chosen so that every number is of order one: L = 1 m, bending
stiffness A = 1 N m^2, c_perp = 1 Pa s, c_par = 0.5 Pa s, omega = Sp^4 A / (c_perp L^4) =
256 rad/s, theta0 = 0.05 rad (a slope small enough that the closed-form linear thrust is a
third, independent check, to about slope^2).

**undulate**: :class:`~undulate.elastic.ElasticFilament` (inextensible and unshearable,
overdamped, BDF2 implicit in bending, Newton on positions and tensions), 400 steps per
period, 8 periods, the last measured.

**PyElastica** (Gazzola et al. 2018), built as its users build a simulation: a
``CosseratRod.straight_rod`` (extensible and shearable, with inertia) in a simulator with
a constraint and a forcing, integrated by its ``PositionVerlet`` stepper; the drag is the
same local law as ours (``c_par`` along the element's tangent, ``c_perp`` across it, on
each element's mean velocity, half to each node; compiled with Numba as PyElastica's own
forcings are), and the imposed angle a constraint that sets node 0 and element 0's
directors every step (and their rates). The overdamped filament is its limit of a light
rod: the line density rho A is chosen so that inertia is a small correction (``rho A
omega / c_perp = 1e-3``), the radius so that the rod is nearly inextensible (axial
stiffness ``E pi r^2 = 4 A / r^2``, r = 0.01 L), the elements' spin damped as a
cross-section's drag would (:data:`ROTATIONAL_DAMPING`). Its explicit step must resolve
the fastest axial and bending waves of one element (:func:`explicit_step`: half the
limit, 6.3e-8 s at 50 elements, about 390,000 steps a period; at 0.8 of it the run blew
up within 8 periods); PyElastica runs the same 8
periods at 50 elements and the last is measured the same way; at 200 elements (a step
16 times smaller by the bending limit) it runs a fiftieth of a period and its time per
period is that run's time per step times its steps per period (the cost of a step does
not change along the run). Each side is timed after a warm-up call (Numba compiled and
cached); the thrust of both is printed beside the linear theory's.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from _common import emit_report

L, A, C_PERP, C_PAR = 1.0, 1.0, 1.0, 0.5
SP = 4.0
OMEGA = SP**4 * A / (C_PERP * L**4)
FREQUENCY = OMEGA / (2 * np.pi)
THETA0 = 0.05
PERIODS = 8
STEPS = 400
RADIUS = 0.01 * L
INERTIA = 1e-3  # rho A omega / c_perp
#: PyElastica's rotational damping of each element's spin (its "physical" protocol, a
#: torque ``-gamma omega``), which nothing else damps in an overdamped problem (the drag
#: acts on the centreline): ``gamma = ROTATIONAL_DAMPING c_perp h r^2`` per element, the
#: drag of a cross-section turning, 1e-4 of the bending's ``c_perp (L / Sp)^2`` per length
#: yet enough to damp the elements' spin waves within a few steps (without it the run
#: blows up within two periods; with 1e3 times more the directors cannot turn at all).
ROTATIONAL_DAMPING = 1.0


def undulate_case(segments: int) -> dict:
    from undulate.elastic import ElasticFilament

    f = ElasticFilament(
        L, A, C_PAR, C_PERP, drive="angle", amplitude=THETA0, frequency=FREQUENCY,
        segments=segments,
    )  # fmt: skip
    f.beat(periods=2, steps_per_period=20)  # compile / load the kernels
    t0 = time.perf_counter()
    b = f.beat(periods=PERIODS, steps_per_period=STEPS)
    seconds = time.perf_counter() - t0
    return {
        "seconds_per_period": seconds / PERIODS,
        "steps_per_period": STEPS,
        "thrust": b.thrust,
        "newton_iterations_mean": b.counters["newton_iterations_mean"],
    }


def _peer_classes():
    import elastica as ea
    from numba import njit

    @njit(cache=True)
    def drag(x, v, forces, c_par, c_perp):
        """Local drag on each element's mean velocity, half to each node; returns the
        total force of the fluid along x."""
        total = 0.0
        for k in range(x.shape[1] - 1):
            tx = x[0, k + 1] - x[0, k]
            ty = x[1, k + 1] - x[1, k]
            tz = x[2, k + 1] - x[2, k]
            h = np.sqrt(tx * tx + ty * ty + tz * tz)
            tx, ty, tz = tx / h, ty / h, tz / h
            vx = 0.5 * (v[0, k] + v[0, k + 1])
            vy = 0.5 * (v[1, k] + v[1, k + 1])
            vz = 0.5 * (v[2, k] + v[2, k + 1])
            along = vx * tx + vy * ty + vz * tz
            fx = -h * (c_par * along * tx + c_perp * (vx - along * tx))
            fy = -h * (c_par * along * ty + c_perp * (vy - along * ty))
            fz = -h * (c_par * along * tz + c_perp * (vz - along * tz))
            for node in (k, k + 1):
                forces[0, node] += 0.5 * fx
                forces[1, node] += 0.5 * fy
                forces[2, node] += 0.5 * fz
            total += fx
        return total

    class LocalDrag(ea.NoForces):
        def __init__(self, c_par, c_perp, record):
            super().__init__()
            self.c_par, self.c_perp, self.record = c_par, c_perp, record

        def apply_forces(self, system, time=0.0):
            fx = drag(
                system.position_collection,
                system.velocity_collection,
                system.external_forces,
                self.c_par,
                self.c_perp,
            )
            self.record.append(fx)

    class ImposedAngle(ea.ConstraintBase):
        """Node 0 held at the origin, element 0 turned by theta0 sin(wt) about z."""

        def __init__(self, *args, theta0, omega, **kwargs):
            super().__init__(*args, **kwargs)
            self.theta0, self.omega = theta0, omega
            self.rest = None

        def constrain_values(self, system, time):
            if self.rest is None:
                self.rest = system.director_collection[..., 0].copy()
            a = self.theta0 * np.sin(self.omega * time)
            c, s = np.cos(a), np.sin(a)
            turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
            system.position_collection[..., 0] = 0.0
            system.director_collection[..., 0] = self.rest @ turn.T

        def constrain_rates(self, system, time):
            rate = self.theta0 * self.omega * np.cos(self.omega * time)
            system.velocity_collection[..., 0] = 0.0
            # the lab z axis in element 0's frame (rows of the director are d1, d2, d3)
            system.omega_collection[..., 0] = system.director_collection[..., 0] @ [0, 0, rate]

    class Simulator(ea.BaseSystemCollection, ea.Constraints, ea.Forcing, ea.Damping):
        pass

    return ea, LocalDrag, ImposedAngle, Simulator


def pyelastica_run(segments: int, dt: float, periods: float, rotational_damping=ROTATIONAL_DAMPING):
    """One PyElastica run: (seconds, the mean fluid force along -x over its last period,
    finite) for ``periods`` periods at step ``dt``."""
    ea, LocalDrag, ImposedAngle, Simulator = _peer_classes()
    area = np.pi * RADIUS**2
    density = INERTIA * C_PERP / (OMEGA * area)
    youngs = 4 * A / (np.pi * RADIUS**4)  # E I = A
    rod = ea.CosseratRod.straight_rod(
        segments,
        np.zeros(3),
        np.array([1.0, 0.0, 0.0]),
        np.array([0.0, 1.0, 0.0]),
        L,
        RADIUS,
        density,
        youngs_modulus=youngs,
        shear_modulus=youngs / 1.5,
    )
    sim = Simulator()
    sim.append(rod)
    record: list[float] = []
    sim.constrain(rod).using(ImposedAngle, theta0=THETA0, omega=OMEGA)
    sim.add_forcing_to(rod).using(LocalDrag, C_PAR, C_PERP, record)
    sim.dampen(rod).using(
        ea.AnalyticalLinearDamper,
        translational_damping_constant=0.0,
        rotational_damping_constant=rotational_damping * C_PERP * (L / segments) * RADIUS**2,
        time_step=dt,
    )
    sim.finalize()
    steps = round(periods / (FREQUENCY * dt))
    t0 = time.perf_counter()
    ea.integrate(ea.PositionVerlet(), sim, steps * dt, steps, progress_bar=False)
    seconds = time.perf_counter() - t0
    finite = bool(np.isfinite(rod.position_collection).all())
    per_period = round(1 / (FREQUENCY * dt))
    forces = np.asarray(record[-per_period:]) if finite and len(record) >= per_period else None
    thrust = -float(forces.mean()) if forces is not None else None
    return seconds, thrust, finite, steps


def explicit_step(segments: int) -> float:
    """Half the smallest explicit stability limit ``2 / omega_max`` of the light rod:
    its bending waves on one element (``omega = (pi / h)^2 sqrt(A / rho A)``) and its
    axial waves (``omega = (pi / h) sqrt(E A / rho A)``, the stiffest of stretch and
    shear); the drag's relaxation of a node's mass is slower than both here."""
    h = L / segments
    rho_a = INERTIA * C_PERP / OMEGA
    bending = 2 * h**2 / (np.pi**2 * np.sqrt(A / rho_a))
    axial = 2 * h / (np.pi * np.sqrt(4 * A / RADIUS**2 / rho_a))
    return 0.5 * min(bending, axial, 2 * rho_a / C_PERP)


def pyelastica_case(segments: int, periods: float = PERIODS) -> dict:
    dt = explicit_step(segments)
    pyelastica_run(segments, dt, 0.001)  # compile its kernels and ours
    seconds, thrust, finite, steps = pyelastica_run(segments, dt, periods)
    return {
        "seconds_per_period": seconds / periods,
        "steps_per_period": steps / periods,
        "dt": dt,
        "thrust": thrust if periods >= PERIODS else None,  # a shorter run is still transient
        "finite": finite,
        "periods": periods,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--segments", type=int, nargs="+", default=[50, 200])
    parser.add_argument(
        "--peer-periods",
        type=float,
        nargs="+",
        default=[PERIODS, 0.02],
        help="periods PyElastica runs at each --segments (its thrust is measured only "
        f"after {PERIODS}; a shorter run times its steps, which cost the same throughout)",
    )
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    from undulate import theory

    linear = theory.filament_linear_thrust(L, A, C_PAR, C_PERP, FREQUENCY, "angle", THETA0)
    report = {}
    for n, periods in zip(args.segments, args.peer_periods, strict=True):
        ours, peer = undulate_case(n), pyelastica_case(n, periods)
        report[f"{n} segments, Sp {SP:g}, theta0 {THETA0:g}"] = {
            "undulate_seconds_per_period": ours["seconds_per_period"],
            "pyelastica_seconds_per_period": peer["seconds_per_period"],
            "speedup": peer["seconds_per_period"] / ours["seconds_per_period"],
            "undulate_steps_per_period": ours["steps_per_period"],
            "pyelastica_steps_per_period": peer["steps_per_period"],
            "undulate_thrust_over_linear_theory": ours["thrust"] / linear,
            "pyelastica_thrust_over_linear_theory": (
                peer["thrust"] / linear if peer["thrust"] is not None else None
            ),
            "pyelastica_dt": peer["dt"],
            "pyelastica_periods_run": peer["periods"],
        }
    emit_report(report, args.json)


if __name__ == "__main__":
    main()
