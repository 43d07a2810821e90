"""``undulate run-tumble``: a population of run-and-tumble bacteria, with chemotaxis."""

from __future__ import annotations

import click

from ._common import (
    FINITE,
    NON_NEGATIVE,
    POSITIVE,
    Fail,
    Number,
    check_outputs,
    emit,
    given,
    run_guarded,
)


@click.command("run-tumble")
@click.option(
    "--cells",
    type=Number(low=1, high=10**7, integer=True),
    default=10000,
    show_default=True,
    help="Cells simulated.",
)
@click.option("--duration", type=POSITIVE, default=200.0, show_default=True, help="s.")
@click.option("--dt", type=POSITIVE, default=0.01, show_default=True, help="Time step, s.")
@click.option(
    "--speed",
    type=POSITIVE,
    default=14.2e-6,
    show_default=True,
    help="Run speed, m/s (Berg & Brown 1972).",
)
@click.option(
    "--run-time", type=POSITIVE, default=0.86, show_default=True, help="Mean run time, s."
)
@click.option(
    "--tumble-time",
    type=NON_NEGATIVE,
    default=0.14,
    show_default=True,
    help="Mean tumble time, s (0: instantaneous).",
)
@click.option(
    "--tumble-cos",
    type=Number(low=-0.999, high=0.999),
    help="Mean cosine of the turn angle (a von Mises-Fisher law).",
)
@click.option(
    "--tumble-angles",
    type=click.Choice(["berg-brown"]),
    default="berg-brown",
    show_default=True,
    help="Turn-angle law (mean 68, SD 36 degrees).",
)
@click.option(
    "--rotational-diffusion",
    type=NON_NEGATIVE,
    default=0.06,
    show_default=True,
    help="During runs, rad^2/s.",
)
@click.option(
    "--gradient",
    type=FINITE,
    default=0.0,
    show_default=True,
    help="Linear gradient along x, concentration units per m.",
)
@click.option(
    "--kernel-gain",
    type=FINITE,
    default=0.0,
    show_default=True,
    help="Gain of the adapting response kernel (per concentration unit).",
)
@click.option(
    "--kernel-time",
    type=NON_NEGATIVE,
    default=0.5,
    show_default=True,
    help="Time constant of the kernel's filters, s (0 with --response absolute: no delay).",
)
@click.option(
    "--response",
    type=click.Choice(["adapting", "absolute"]),
    default="adapting",
    show_default=True,
    help="adapting: the two-lobe kernel (drifts up a gradient); absolute: the "
    "non-adapting one-lobe kernel (accumulates, no steady drift).",
)
@click.option(
    "--seed", type=Number(low=0, high=2**32 - 1, integer=True), default=0, show_default=True
)
@click.option("--out", type=click.Path(dir_okay=True), help="Write positions (.nc or .zarr).")
@click.option("--json", "as_json", is_flag=True, help="Print the statistics as JSON (SI).")
@click.pass_context
def command(ctx, **o):
    """Simulate run-and-tumble bacteria in 3D and compare with the closed forms.

    Cells run at --speed, end runs at rate 1/--run-time (lowered by the adapting kernel
    as they climb a --gradient), tumble for --tumble-time on average and leave at a
    random turn angle; their direction diffuses during runs. The effective diffusivity
    comes from the slope of the mean-square displacement at lags of 20-60 s (or the
    last two thirds of a shorter run), the drift from the mean x displacement after the
    first 30 s (or a fifth of the run).

    \b
      undulate run-tumble --json                                   # Berg & Brown
      undulate run-tumble --tumble-time 0 --speed 20e-6 --run-time 1 --tumble-cos 0 \\
          --rotational-diffusion 0 --gradient 2e4 --kernel-gain 1 --cells 20000 --json

    --json keys: effective_diffusivity and effective_diffusivity_theory (m^2/s),
    drift_velocity, drift_velocity_stderr and drift_velocity_theory (m/s along x; the
    formula assumes instantaneous tumbles), mean_run_time, mean_tumble_time (s),
    tumble_fraction, mean_speed (m/s, tumbles included).
    """
    run_guarded(lambda: _run(ctx, o))


def _run(ctx, o):
    import sys

    from ..io import DATASET_FORMATS
    from ..motility.population import (
        Field,
        RunTumble,
        TurnAngles,
        population_summary,
        simulate_population,
    )
    from ..summary import RUN_TUMBLE_UNITS

    check_outputs(out=(o["out"], DATASET_FORMATS))
    if o["tumble_cos"] is not None and given(ctx, "tumble_angles"):
        raise Fail("give --tumble-cos or --tumble-angles, not both")
    turn = (
        TurnAngles.with_mean_cos(o["tumble_cos"])
        if o["tumble_cos"] is not None
        else TurnAngles.berg_brown()
    )
    model = RunTumble(
        o["speed"],
        o["run_time"],
        o["tumble_time"],
        turn,
        o["rotational_diffusion"],
        o["kernel_gain"],
        o["kernel_time"],
        o["response"],
    )
    field = Field.linear(o["gradient"]) if o["gradient"] else None
    duration = o["duration"]
    ds = simulate_population(
        model,
        o["cells"],
        duration,
        dt=o["dt"],
        field=field,
        seed=o["seed"],
        sample_interval=min(1.0, duration / 20),
        progress=sys.stderr.isatty(),
    )
    lags = (20.0, 60.0) if duration >= 60 else (duration / 3, duration)
    summary = population_summary(
        ds, model, o["gradient"], fit_lags=lags, discard=min(30.0, duration / 5)
    )
    if o["out"]:
        from ..io import save_dataset

        summary["out"] = save_dataset(ds, o["out"])
    emit(summary, o["as_json"], RUN_TUMBLE_UNITS)
