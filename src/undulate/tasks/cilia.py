"""``cilia``: a row of cilia beating above a wall, and the flow they pump."""

from __future__ import annotations

from ..errors import ParameterError
from ._params import FREQUENCY, LENGTH, VISCOSITY, Applies, Choice, Number, Options, Param
from ._task import Task, TaskResult, finish

UNITS = {
    "cilia": "1",
    "flow_rate": "m3 s-1",
    "flow_rate_per_width": "m2 s-1",
    "flow_rate_per_cilium": "m3 s-1",
    "power": "W",
    "efficiency": "1",
    "phases": "1",
    "phase_lag": "1",
    "solver": "1",
    "nodes": "1",
    "gmres_iterations": "1",
    "gmres_residuals": "1",
}

PARAMS = (
    Param("count", Number(low=1, high=1000, integer=True), 1, flag="--cilia"),
    Param(
        "spacing",
        LENGTH,
        5e-6,
        "Along the row, m (at most 1000 cilium lengths: further apart they do not interact).",
        unit="m",
    ),
    Param("length", LENGTH, 10e-6, "Cilium length, m (more than its thickness).", unit="m"),
    Param("radius", LENGTH, 0.1e-6, "Cilium radius, m.", unit="m"),
    Param(
        "beat_asymmetry",
        Number(low=0, high=0.9),
        0.5,
        "Lag of the tip behind the base in the recovery stroke, as a share of it "
        "(0: the effective stroke reversed, which pumps nothing).",
        unit="1",
    ),
    Param(
        "beat_amplitude",
        Number(low=0, high=1.5707, low_open=True),
        1.2,
        "Sweep either side of the wall's normal, rad.",
        unit="rad",
    ),
    Param("frequency", FREQUENCY, 30.0, "Hz.", unit="Hz"),
    Param("viscosity", VISCOSITY, 1e-3, "Pa s.", unit="Pa s"),
    Param(
        "phases",
        Number(low=4, high=10_000, integer=True),
        60,
        "Steps per beat (at least 4: one step samples no motion), shared equally by the "
        "effective and recovery strokes (rounded up to even), uniform in phase within each.",
    ),
    Param(
        "phase_lag",
        Number(low=-0.5, high=0.5),
        0.0,
        "Periods each cilium lags its neighbour at -y: a metachronal wave along the row "
        "(+y), across the beat's x-z plane (diaplectic; its sign picks the handedness); 0: "
        "all in phase. With a lag the beat is sampled uniformly in time.",
        unit="1",
    ),
    Param(
        "hydro",
        Choice(("stokeslets",)),
        "stokeslets",
        "Regularized Stokeslets with the wall's image system (the only model with a wall).",
    ),
    Param(
        "solver",
        Choice(("auto", "dense", "iterative")),
        "auto",
        "dense: LU of the mobility at every step; iterative: GMRES on the matrix-free "
        "image-system product (block preconditioner, each step started from the last "
        "one's forces); auto: iterative above 2500 nodes.",
    ),
)

#: The keys of :func:`~undulate.hydro.pump.cilia_carpet`'s result that the summary keeps.
SUMMARY_KEYS = (
    "cilia",
    "flow_rate",
    "flow_rate_per_width",
    "flow_rate_per_cilium",
    "power",
    "efficiency",
    "phases",
    "phase_lag",
    "solver",
)

#: Most force nodes in all (cilia x segments no coarser than the blob) for the dense
#: solve (a 9000 x 9000 system at every phase) and for the iterative one (O(N^2) work per
#: product, O(N) memory).
MAX_NODES = {"dense": 3000, "iterative": 60000}
#: Widest spacing, in cilium lengths.
MAX_SPACING = 1000.0

#: --spacing applies to a row of two or more.
APPLIES = (
    Applies(
        "count",
        {"one": (), "row": ("spacing",)},
        key=lambda o: "one" if o["count"] == 1 else "row",
        names={"one": "--cilia 1", "row": "--cilia 2 or more"},
    ),
)


def check_cilium(o: Options) -> None:
    """Refuse a cilium that cannot exist or cannot be solved: thicker than it is long,
    its row spread beyond :data:`MAX_SPACING` lengths, or more than :data:`MAX_NODES`
    force nodes (or the memory) for the dense solve."""
    from ..errors import require_memory

    length, radius = o["length"], o["radius"]
    if 2 * radius >= length:
        raise ParameterError(
            f"--radius {radius:g} m makes the cilium thicker than it is long "
            f"(--length {length:g} m): its diameter must be less than its length"
        )
    if o["spacing"] > MAX_SPACING * length:
        raise ParameterError(
            f"--spacing {o['spacing']:g} m is more than {MAX_SPACING:g} cilium lengths: "
            "cilia so far apart do not interact (run one)"
        )
    nodes = _nodes(o)
    solver = _solver(o, nodes)
    if nodes > MAX_NODES[solver]:
        way_out = "" if solver == "iterative" else ", or --solver iterative"
        raise ParameterError(
            f"{'one cilium' if o['count'] == 1 else str(o['count']) + ' cilia'} of --length "
            f"{length:g} m and --radius {radius:g} m need "
            f"{nodes:.0f} force nodes, more than the {MAX_NODES[solver]} allowed with "
            f"--solver {solver}: use fewer, shorter or thicker cilia{way_out}"
        )
    if solver == "dense":
        require_memory(4 * 8.0 * (3 * nodes) ** 2, "the cilia's mobility matrix")


def _nodes(o: Options) -> int:
    """Force nodes of all the cilia (:func:`~undulate.hydro.pump.cilium_segments` each)."""
    from ..hydro.pump import cilium_segments

    return o["count"] * cilium_segments(o["length"], o["radius"])


def _solver(o: Options, nodes: int) -> str:
    """The solver --solver names, ``auto`` resolved by the node count as the hydro
    layer resolves it (:func:`~undulate.hydro.solve.choose_solver`)."""
    from ..hydro.models import RegularizedStokeslets
    from ..hydro.solve import choose_solver

    return choose_solver(o["solver"], RegularizedStokeslets(o["viscosity"], wall=True), nodes)


def cilia(o: Options) -> TaskResult:
    """Beat a row of cilia above a no-slip wall: the mean flow rate they pump, their
    power and efficiency (:func:`~undulate.hydro.pump.cilia_carpet`), by the dense or
    the iterative solver, with GMRES's counters."""
    from ..hydro.pump import cilia_carpet

    check_cilium(o)
    nodes = _nodes(o)
    result = cilia_carpet(
        cilia=int(o["count"]),
        spacing=o["spacing"],
        length=o["length"],
        radius=o["radius"],
        asymmetry=o["beat_asymmetry"],
        amplitude=o["beat_amplitude"],
        viscosity=o["viscosity"],
        frequency=o["frequency"],
        phases=int(o["phases"]),
        phase_lag=float(o["phase_lag"]),
        solver=_solver(o, nodes),
    )
    summary = {k: result[k] for k in SUMMARY_KEYS}
    summary["nodes"] = nodes
    its, res = result["gmres_iterations"], result["gmres_residuals"]
    summary["gmres_iterations"] = None if its is None else [int(i) for i in its]
    summary["gmres_residuals"] = None if res is None else [float(r) for r in res]
    return finish("cilia", summary, UNITS)


TASK = Task(
    "cilia",
    cilia,
    PARAMS,
    UNITS,
    "A row of cilia above a wall, and the flow they pump.",
    applies=APPLIES,
)
