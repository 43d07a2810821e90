"""``undulate swimmer``: the classic low-Re model swimmers, per cycle."""

from __future__ import annotations

import click

from ._common import (
    COUNT,
    FINITE,
    POSITIVE,
    Number,
    emit,
    numbers,
    refuse_inapplicable,
    run_guarded,
)

SWIMMER_NAMES = ("scallop", "rotating-scallop", "pushmepullyou", "three-link", "three-sphere")
_RUN = {"cycles", "frames_per_cycle", "as_json"}
#: The options each swimmer takes; any other option given is refused.
OPTIONS = {
    "scallop": _RUN | {"K", "link_lengths", "opening", "opening_fraction"},
    "rotating-scallop": _RUN | {"K", "link_lengths"},
    "three-link": _RUN | {"K", "link_lengths", "stroke", "amplitude", "centre"},
    "pushmepullyou": _RUN | {"radii", "lengths", "interaction", "mobility"},
    "three-sphere": _RUN | {"radius", "arms", "amplitudes", "phase", "mobility"},
}


@click.command("swimmer")
@click.argument("name", type=click.Choice(SWIMMER_NAMES))
@click.option(
    "--K",
    "K",
    type=POSITIVE,
    default=2.0,
    show_default=True,
    help="Drag ratio c_perp/c_par of slender links (scallops, three-link).",
)
@click.option(
    "--link-lengths",
    help="Link lengths: L1,L2,L3 (three-link, default 1,1,1) or "
    "L1,L2 (scallops; default 1,1, rotating 1,0.6).",
)
@click.option(
    "--stroke",
    type=click.Choice(["square", "circle", "ellipse"]),
    default="square",
    show_default=True,
    help="Three-link stroke in joint-angle space.",
)
@click.option(
    "--amplitude",
    default="0.5",
    show_default=True,
    help="Half-width of the square or radius of the circle (rad); A1,A2 for an ellipse.",
)
@click.option(
    "--centre", default="0,0", show_default=True, help="Stroke centre alpha1,alpha2 (rad)."
)
@click.option(
    "--opening", default="0.5,2.5", show_default=True, help="Scallop opening angle MIN,MAX (rad)."
)
@click.option(
    "--opening-fraction",
    type=Number(low=0, high=1, low_open=True),
    default=0.25,
    show_default=True,
    help="Fraction of the scallop's cycle spent opening (its rate profile).",
)
@click.option(
    "--radii", default="1,0.5", show_default=True, help="Push-me-pull-you radii BIG,SMALL."
)
@click.option(
    "--lengths", default="10,20", show_default=True, help="Push-me-pull-you rod lengths SHORT,LONG."
)
@click.option(
    "--interaction",
    is_flag=True,
    help="Push-me-pull-you: add the hydrodynamic interaction between the spheres.",
)
@click.option(
    "--mobility",
    type=click.Choice(["oseen", "rpy"]),
    default="oseen",
    show_default=True,
    help="Interaction model: Oseen (leading order) or Rotne-Prager-Yamakawa.",
)
@click.option(
    "--radius", type=POSITIVE, default=0.02, show_default=True, help="Three-sphere radius a."
)
@click.option("--arms", default="1,1", show_default=True, help="Three-sphere mean arms L1,L2.")
@click.option(
    "--amplitudes",
    default="0.05,0.05",
    show_default=True,
    help="Three-sphere arm amplitudes d1,d2.",
)
@click.option(
    "--phase",
    type=FINITE,
    default=1.5707963267948966,
    show_default=True,
    help="Three-sphere phase lead of arm 1 over arm 2 (rad).",
)
@click.option("--cycles", type=COUNT, help="Cycles to run (default 1; rotating scallop 200).")
@click.option(
    "--frames-per-cycle", type=Number(low=4, integer=True), default=400, show_default=True
)
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
@click.pass_context
def command(ctx, name, **o):
    """Run a classic low-Re model swimmer and report its motion per cycle.

    \b
      scallop           two hinged rods opening and closing (any rate): goes nowhere
      rotating-scallop  opening angle turning 2 pi per cycle: the centre of mass
                        traces petals inside a disc (com_disc_radius)
      pushmepullyou     two spheres exchanging volume (Avron, Kenneth & Oaknin 2005)
      three-link        Purcell's swimmer on a square, circle or ellipse of joint angles
      three-sphere      Najafi & Golestanian's swimmer (Oseen interaction)

    Lengths are in the body's own unit L (link lengths, sphere separations); a cycle
    takes one time unit; dissipation_per_cycle is in units of c_par L^3 (links) or mu L^3
    (spheres) per cycle. displacement_per_cycle is [dx, dy] in the body frame at the start
    of the cycle (middle link; scallop hinge; sphere centroid axis); where a closed form
    exists it is printed with the relative error. Options that do not apply to NAME are
    refused.
    """
    run_guarded(lambda: _run(ctx, name, o))


def _run(ctx, name, o):
    from .. import classic
    from ..summary import SWIMMER_UNITS

    refuse_inapplicable(ctx, OPTIONS[name], f"swimmer {name}")
    options = {"frames_per_cycle": o["frames_per_cycle"]}
    if o["cycles"] is not None:
        options["cycles"] = o["cycles"]
    if name in ("scallop", "rotating-scallop", "three-link"):
        options["K"] = o["K"]
        chosen = numbers(o["link_lengths"], 3 if name == "three-link" else 2, "--link-lengths")
        if chosen is not None:
            options["link_lengths"] = chosen
    if name == "scallop":
        options.update(
            opening=numbers(o["opening"], 2, "--opening"), opening_fraction=o["opening_fraction"]
        )
    elif name == "three-link":
        amp = numbers(o["amplitude"], 2 if o["stroke"] == "ellipse" else 1, "--amplitude")
        options.update(
            stroke=o["stroke"], amplitude=amp, centre=numbers(o["centre"], 2, "--centre")
        )
    elif name == "pushmepullyou":
        options.update(
            radii=numbers(o["radii"], 2, "--radii"),
            lengths=numbers(o["lengths"], 2, "--lengths"),
            interaction=o["mobility"] if o["interaction"] else "none",
        )
    elif name == "three-sphere":
        options.update(
            radius=o["radius"],
            arms=numbers(o["arms"], 2, "--arms"),
            phase=o["phase"],
            amplitudes=numbers(o["amplitudes"], 2, "--amplitudes"),
            interaction=o["mobility"],
        )
    summary = classic.RUNNERS[name](**options)[1]
    emit(summary, o["as_json"], SWIMMER_UNITS)
