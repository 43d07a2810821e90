"""``undulate sheet``: Taylor's swimming sheet, by a spectral 2D Stokes solve."""

from __future__ import annotations

import click

from ._common import Number, emit, run_guarded


@click.command("sheet")
@click.option(
    "--amplitude-wavenumber",
    type=Number(low=0, high=1, low_open=True),
    default=0.1,
    show_default=True,
    help="eps = b k: wave amplitude times wavenumber.",
)
@click.option(
    "--kinematics",
    type=click.Choice(["inextensible", "transverse"]),
    default="inextensible",
    show_default=True,
    help="Material sliding along the sheet at a uniform arclength speed (Taylor), or "
    "moving only across its mean line.",
)
@click.option("--modes", type=Number(low=4, high=200, integer=True), default=24, show_default=True)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def command(**o):
    """Swimming speed of Taylor's sheet y = b sin(kx - wt) over its wave speed c.

    Stokes flow above the sheet, periodic in x, solved in the wave's frame by a
    spectral stream function with collocation on the sheet; Taylor's small-amplitude
    result U/c = eps^2/2 (1 - 19/16 eps^2) is printed beside it.

    \b
      undulate sheet --amplitude-wavenumber 0.2 --json

    --json keys: speed_over_wave_speed, taylor, modes, change_from_half_the_modes,
    residual, kinematics, amplitude_wavenumber.
    """
    run_guarded(lambda: _run(o))


def _run(o):
    from ..hydro.sheet import sheet_speed
    from ..summary import SHEET_UNITS

    result = sheet_speed(o["amplitude_wavenumber"], o["kinematics"], int(o["modes"]))
    emit(result, o["as_json"], SHEET_UNITS)
