"""Options shared by the commands that run a built-in gait in a hydrodynamic model
(``flow``, ``pump``): the gait, its body and the model, and building both from them."""

from __future__ import annotations

import click

from ._common import COUNT, POSITIVE, Number

GAITS = ("sinusoid", "travelling-wave", "crawl", "crawl-sinusoid", "swim")


def gait_and_hydro_options(default_hydro: str = "sbt", gait_option: bool = False):
    """Decorator adding GAIT (an argument, or ``--gait`` with ``gait_option``) and the
    body and model options to a command."""

    def decorate(command):
        gait = (
            click.option("--gait", type=click.Choice(GAITS), default="swim", show_default=True)
            if gait_option
            else click.argument("gait", type=click.Choice(GAITS))
        )
        options = [
            gait,
            click.option(
                "--hydro",
                type=click.Choice(["rft", "sbt", "stokeslets"]),
                default=default_hydro,
                show_default=True,
                help="Local drag (consistent coefficients), slender-body theory or "
                "regularized Stokeslets.",
            ),
            click.option(
                "--viscosity", type=POSITIVE, default=1e-3, show_default=True, help="Pa s."
            ),
            click.option(
                "--slenderness",
                type=Number(low=0, high=0.2, low_open=True),
                default=0.02,
                show_default=True,
                help="Body radius over length.",
            ),
            click.option("--radius-profile", type=click.Choice(["spheroidal", "uniform"])),
            click.option(
                "--wall-distance",
                type=POSITIVE,
                help="Stokeslets: the body's plane this far (m) above a no-slip wall.",
            ),
            click.option("--length", type=POSITIVE, default=1e-3, show_default=True, help="m."),
            click.option("--frequency", type=POSITIVE, help="Hz (default per gait)."),
            click.option("--amplitude", type=POSITIVE, help="As in undulate simulate."),
            click.option("--waves", type=POSITIVE, help="As in undulate simulate."),
            click.option("--points", type=COUNT, default=41, show_default=True, help="Per body."),
        ]
        for option in reversed(options):
            command = option(command)
        return command

    return decorate


def build_gait_and_hydro(gait: str, o: dict):
    """The gait and its :class:`~undulate.hydro.swim.PlanarHydro` from the options."""
    from .. import gaits
    from ..hydro.swim import planar_hydro

    length = o["length"]
    g = gaits.builtin(gait, length, o["frequency"], o["points"], o["amplitude"], o["waves"])
    hydro = planar_hydro(
        o["hydro"],
        o["viscosity"],
        o["slenderness"] * length,
        length,
        o["radius_profile"],
        o["wall_distance"],
    )
    return g, hydro
