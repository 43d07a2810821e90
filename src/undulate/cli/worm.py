"""``undulate worm``: the Boyle–Berri–Cohen neuromechanical worm and its gait."""

from __future__ import annotations

import click

from ._common import COUNT, POSITIVE, Fail, Number, check_outputs, emit, given, run_guarded


@click.command("worm")
@click.option(
    "--medium",
    default="agar",
    show_default=True,
    help="water, agar, or the water-agar blend M in [0, 1] (try 1e-3 to 1e-1).",
)
@click.option(
    "--c-par", type=POSITIVE, help="Tangential drag per unit length (Pa s), with --c-perp."
)
@click.option("--c-perp", type=POSITIVE, help="Normal drag per unit length (Pa s).")
@click.option(
    "--duration", type=POSITIVE, default=12.0, show_default=True, help="Simulated seconds."
)
@click.option(
    "--transient",
    type=Number(low=0),
    default=4.0,
    show_default=True,
    help="Seconds discarded before the gait is measured.",
)
@click.option(
    "--sr-units",
    type=COUNT,
    default=6,
    show_default=True,
    help="Stretch-receptor field in units (6 reaches half the body; 1 is local).",
)
@click.option(
    "--angular",
    type=click.Choice(["code", "paper"]),
    default="code",
    show_default=True,
    help="Rod angular-velocity formula: the published code's or the paper's.",
)
@click.option(
    "--dt",
    type=POSITIVE,
    help="Neural (splitting) step, s (at most 0.01); default automatic: 1 ms in water "
    "rising to 8 ms on agar, where the gait has converged.",
)
@click.option(
    "--substeps", type=COUNT, default=1, show_default=True, help="Mechanics steps per dt."
)
@click.option(
    "--tolerance", type=POSITIVE, default=1e-9, show_default=True, help="Newton tolerance."
)
@click.option("--out", type=click.Path(dir_okay=True), help="Write the full state (.nc or .zarr).")
@click.option(
    "--animate", type=click.Path(dir_okay=False), help="Write an animation (.gif or .mp4)."
)
@click.option("--json", "as_json", is_flag=True, help="Print the gait as JSON (SI units).")
@click.pass_context
def command(ctx, **o):
    """Simulate the Boyle-Berri-Cohen (2012) C. elegans model and measure its gait.

    A 48-segment rod-and-spring body, B-class motor neurons driven only by AVB and by
    stretch receptors (no central pattern generator), first-order muscles, in a resistive
    medium. Only the drag changes between water and agar, yet the gait goes from swimming
    (about 2 Hz, 1.5 body lengths) to crawling (0.4 Hz, 0.7 body lengths).

    --json keys: frequency (Hz), wavelength (body lengths), speed (m/s), amplitude
    (mid-body curvature x L), wave_direction, speed_over_wave_speed, transient (s), the
    Newton solver's counters, "units" and "warnings". A body whose undulation has
    collapsed has no gait: frequency and wavelength are null, with the reason.
    """
    run_guarded(lambda: _run(ctx, o))


def _run(ctx, o):
    import sys

    from ..io import DATASET_FORMATS
    from ..io.output import ANIMATION_FORMATS
    from ..neuromech import BCircuit, WormBody, simulate_worm, worm_gait
    from ..summary import WORM_UNITS

    check_outputs(out=(o["out"], DATASET_FORMATS), animate=(o["animate"], ANIMATION_FORMATS))
    chosen = o["medium"]
    if o["c_par"] is not None or o["c_perp"] is not None:
        from ..media import ResistiveMedium

        if o["c_par"] is None or o["c_perp"] is None:
            raise Fail("--c-par and --c-perp go together")
        if given(ctx, "medium"):
            raise Fail("give --medium or --c-par/--c-perp, not both")
        chosen = ResistiveMedium(o["c_par"], o["c_perp"])
    if o["transient"] >= o["duration"]:
        raise Fail(
            f"--transient {o['transient']:g} s leaves nothing of --duration {o['duration']:g} s"
        )
    ds = simulate_worm(
        chosen,
        o["duration"],
        body=WormBody(angular=o["angular"]),
        circuit=BCircuit(sr_units=o["sr_units"]),
        dt=o["dt"],
        substeps=o["substeps"],
        tolerance=o["tolerance"],
        progress=sys.stderr.isatty(),
    )
    summary = worm_gait(ds, o["transient"])
    if o["out"]:
        from ..io import save_dataset

        summary["out"] = save_dataset(ds, o["out"])
    if o["animate"]:
        from ..viz import animate_worm

        summary["animation"] = animate_worm(ds, o["animate"])
    emit(summary, o["as_json"], WORM_UNITS)
