"""``undulate pump``: a tethered undulator, the force on its anchor and the flow it drives."""

from __future__ import annotations

import click

from ._common import COUNT, emit, run_guarded
from ._hydro import build_gait_and_hydro, gait_and_hydro_options


@click.command("pump")
@gait_and_hydro_options(gait_option=True)
@click.option(
    "--anchor",
    type=click.Choice(["head", "clamped"]),
    default="clamped",
    show_default=True,
    help="head: pinned at its first point, free to turn; clamped: held still.",
)
@click.option("--frames-per-cycle", type=COUNT, default=60, show_default=True)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON (SI).")
def command(gait, **o):
    """A tethered gait: the mean force on its anchor (the stall force it could exert
    as a swimmer: positive along the way it would swim) and the power it spends, over
    one period; near a wall (--hydro stokeslets --wall-distance H) also the flow it
    pumps along the wall, Q = sum F_x h / (pi mu) over its forces on the fluid.

    \b
      undulate pump --gait swim --anchor clamped --hydro sbt --json
      undulate pump --gait travelling-wave --hydro stokeslets --wall-distance 5e-5 --json

    --json keys: anchor_force (N, x and y), anchor_torque (N m, about the head),
    power (W), flow_rate (m^3/s along x; null away from a wall), anchor, hydro.
    """
    run_guarded(lambda: _run(gait, o))


def _run(gait, o):
    from ..hydro.pump import tethered_swimmer
    from ..summary import PUMP_UNITS

    g, hydro = build_gait_and_hydro(gait, o)
    t = g.times(1, o["frames_per_cycle"])
    result = tethered_swimmer(g.shapes(t), t, hydro, o["anchor"])
    summary = {
        k: result[k] for k in ("anchor", "anchor_force", "anchor_torque", "power", "flow_rate")
    }
    summary["hydro"] = hydro.describe()
    summary["gait"] = g.describe()
    emit(summary, o["as_json"], PUMP_UNITS)
