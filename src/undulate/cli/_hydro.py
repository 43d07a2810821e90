"""Options shared by the commands that run a built-in gait in a hydrodynamic model
(``simulate``, ``flow``, ``pump``): the wave, the model and the body, and building the
gait and its model from them."""

from __future__ import annotations

import click

from ._common import COUNT, POSITIVE, Number

GAITS = ("sinusoid", "travelling-wave", "crawl", "crawl-sinusoid", "swim")


def _apply(command, options):
    for option in reversed(options):
        command = option(command)
    return command


def wave_options(command):
    """Decorator adding --amplitude and --waves of the built-in wave gaits."""
    return _apply(
        command,
        [
            click.option(
                "--amplitude",
                type=POSITIVE,
                help="Wave amplitude of a gait: tangent-angle amplitude (rad) for "
                "travelling-wave, crawl and swim; A/lambda for sinusoid and crawl-sinusoid.",
            ),
            click.option(
                "--waves",
                type=POSITIVE,
                help="Waves on the body of a gait (sinusoid: wavelengths along x per body length).",
            ),
        ],
    )


def hydro_model_options(default_hydro: str, default_slenderness: float, hydro_help: str):
    """Decorator adding --hydro, --slenderness, --radius-profile and --wall-distance."""

    def decorate(command):
        return _apply(
            command,
            [
                click.option(
                    "--hydro",
                    type=click.Choice(["rft", "sbt", "stokeslets"]),
                    default=default_hydro,
                    show_default=True,
                    help=hydro_help,
                ),
                click.option(
                    "--slenderness",
                    type=Number(low=0, high=0.2, low_open=True),
                    default=default_slenderness,
                    show_default=True,
                    help="Body radius over length a/L.",
                ),
                click.option(
                    "--radius-profile",
                    type=click.Choice(["spheroidal", "uniform"]),
                    help="Radius along the body (default: uniform for stokeslets, "
                    "spheroidal otherwise).",
                ),
                click.option(
                    "--wall-distance",
                    type=POSITIVE,
                    help="Stokeslets only: the body swims in a plane this far (m) above a "
                    "no-slip wall.",
                ),
            ],
        )

    return decorate


def gait_and_hydro_options(default_hydro: str = "sbt", gait_option: bool = False):
    """Decorator adding GAIT (an argument, or ``--gait`` with ``gait_option``) and the
    body and model options to a command."""

    def decorate(command):
        gait = (
            click.option("--gait", type=click.Choice(GAITS), default="swim", show_default=True)
            if gait_option
            else click.argument("gait", type=click.Choice(GAITS))
        )
        command = _apply(
            command,
            [
                gait,
                click.option(
                    "--viscosity", type=POSITIVE, default=1e-3, show_default=True, help="Pa s."
                ),
                click.option("--length", type=POSITIVE, default=1e-3, show_default=True, help="m."),
                click.option("--frequency", type=POSITIVE, help="Hz (default per gait)."),
                click.option(
                    "--points", type=COUNT, default=41, show_default=True, help="Per body."
                ),
            ],
        )
        command = hydro_model_options(
            default_hydro,
            0.02,
            "Local drag (consistent coefficients), slender-body theory or regularized Stokeslets.",
        )(command)
        return wave_options(command)

    return decorate


def planar_hydro_from_options(o: dict, viscosity: float):
    """The :class:`~undulate.hydro.swim.PlanarHydro` of the model options for a body of
    ``--length``."""
    from ..hydro.swim import planar_hydro

    length = o["length"]
    return planar_hydro(
        o["hydro"],
        viscosity,
        o["slenderness"] * length,
        length,
        o["radius_profile"],
        o["wall_distance"],
    )


def build_gait_and_hydro(gait: str, o: dict):
    """The gait and its :class:`~undulate.hydro.swim.PlanarHydro` from the options."""
    from .. import gaits

    g = gaits.builtin(gait, o["length"], o["frequency"], o["points"], o["amplitude"], o["waves"])
    return g, planar_hydro_from_options(o, o["viscosity"])
