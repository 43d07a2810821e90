"""``undulate cilia``: a row of cilia beating above a wall, and the flow they pump."""

from __future__ import annotations

import click

from ._common import COUNT, POSITIVE, Number, emit, run_guarded


@click.command("cilia")
@click.option(
    "--cilia", "count", type=Number(low=1, high=200, integer=True), default=1, show_default=True
)
@click.option("--spacing", type=POSITIVE, default=5e-6, show_default=True, help="Along the row, m.")
@click.option("--length", type=POSITIVE, default=10e-6, show_default=True, help="Cilium length, m.")
@click.option(
    "--radius", type=POSITIVE, default=0.1e-6, show_default=True, help="Cilium radius, m."
)
@click.option(
    "--beat-asymmetry",
    type=Number(low=0, high=0.9),
    default=0.5,
    show_default=True,
    help="Lag of the tip behind the base in the recovery stroke, as a share of it "
    "(0: the effective stroke reversed, which pumps nothing).",
)
@click.option(
    "--beat-amplitude",
    type=Number(low=0, high=1.5707, low_open=True),
    default=1.2,
    show_default=True,
    help="Sweep either side of the wall's normal, rad.",
)
@click.option("--frequency", type=POSITIVE, default=30.0, show_default=True, help="Hz.")
@click.option("--viscosity", type=POSITIVE, default=1e-3, show_default=True, help="Pa s.")
@click.option("--phases", type=COUNT, default=60, show_default=True, help="Steps per beat.")
@click.option(
    "--hydro",
    type=click.Choice(["stokeslets"]),
    default="stokeslets",
    show_default=True,
    help="Regularized Stokeslets with the wall's image system (the only model with a wall).",
)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON (SI).")
def command(**o):
    """Cilia in a row along y, beating in phase in the x-z plane above a no-slip wall:
    an effective stroke sweeps each straight cilium towards +x, the recovery stroke
    brings it back as a bend travelling from base to tip, close to the wall. The mean
    flow rate along x follows from the forces on the fluid, Q = sum F_x h / (pi mu).

    \b
      undulate cilia --cilia 5 --spacing 4e-6 --beat-asymmetry 0.6 --json

    --json keys: flow_rate (m^3/s), flow_rate_per_width (m^2/s, over cilia x spacing),
    power (W), efficiency (mu Q^2 / (P L^3)), cilia.
    """
    run_guarded(lambda: _run(o))


def _run(o):
    from ..hydro.pump import cilia_carpet
    from ..summary import CILIA_UNITS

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
    )
    summary = {
        k: result[k] for k in ("cilia", "flow_rate", "flow_rate_per_width", "power", "efficiency")
    }
    emit(summary, o["as_json"], CILIA_UNITS)
