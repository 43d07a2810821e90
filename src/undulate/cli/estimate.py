"""``undulate estimate-k``: the drag ratio K of a medium from recorded skeletons."""

from __future__ import annotations

import click

from ._common import (
    COUNT0,
    POSITIVE,
    SEED,
    Fail,
    Number,
    check_outputs,
    emit,
    note,
    numbers,
    run_guarded,
)

#: Fewest points per skeleton the fit accepts, and below which it warns.
MIN_POINTS = 5
WELL_RESOLVED_POINTS = 13


@click.command("estimate-k")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--units", help="Length unit of CSV files (m, mm, um, px).")
@click.option(
    "--pixel-size", help="Pixel size with its unit, e.g. 4um (microns per pixel) for files in px."
)
@click.option("--worm-id", help="Which worm of a multi-worm WCON or Tierpsy file.")
@click.option(
    "--points",
    type=Number(low=MIN_POINTS, integer=True),
    default=49,
    show_default=True,
    help="Points each skeleton is resampled to by arclength (never more than recorded).",
)
@click.option(
    "--window",
    type=POSITIVE,
    default=1.0,
    show_default=True,
    help="Window (s) over which observed and predicted motions are compared.",
)
@click.option(
    "--K-range",
    "k_range",
    default="0.2,1000",
    show_default=True,
    help="Range of K searched, MIN,MAX.",
)
@click.option(
    "--bootstrap",
    type=Number(low=1, integer=True),
    default=1000,
    show_default=True,
    help="Window-bootstrap replicates (the 95% interval when no tracker noise is measurable).",
)
@click.option(
    "--calibrate",
    type=COUNT0,
    default=12,
    show_default=True,
    help="Parametric-bootstrap replicates with the measured tracker noise: the noise-bias "
    "correction and the 95% interval (0: off, window-bootstrap interval; else >= 2).",
)
@click.option("--seed", type=SEED, default=0, show_default=True, help="Random seed (>= 0).")
@click.option("--no-denoise", is_flag=True, help="Use the skeletons as recorded.")
@click.option(
    "--plot",
    type=click.Path(dir_okay=False),
    help="Write the goodness-of-fit figure (.png, .svg, .pdf).",
)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def command(file, **o):
    """Estimate the drag ratio K of the medium from a recording of skeletons.

    At low Re a body's path follows from its shapes and K alone, so the K for which the
    motion predicted from the recorded shape changes matches the recorded motion measures
    the medium. FILE is NPZ, CSV, WCON or HDF5 (Tierpsy; WormPose files have no lab-frame
    path and are refused). Gaps split the recording and are never bridged; head/tail
    flips are undone; noise is estimated and smoothed, and its bias on K is corrected, as
    is the bias of a coarse skeleton (whose uncertainty the interval carries).

    --json keys: K (null when only a lower bound is possible), ci95 ([low, high], high
    null when unbounded), lower_bound, frames_used, segments, windows, residual (RMS
    per-window misfit / body length), denoising, preprocessing, warnings, units.
    """
    run_guarded(lambda: _run(file, o))


def _run(file, o):
    import sys

    from ..estimate import estimate_k as fit
    from ..io import FIGURE_FORMATS, read_recording
    from ..summary import ESTIMATE_UNITS

    check_outputs(plot=(o["plot"], FIGURE_FORMATS))
    k_range = numbers(o["k_range"], 2, "--K-range")
    if not 0 < k_range[0] < k_range[1]:
        raise Fail(f"--K-range needs 0 < MIN < MAX, got {o['k_range']!r}")
    rec = read_recording(file, units=o["units"], pixel_size=o["pixel_size"], worm_id=o["worm_id"])
    result = fit(
        rec,
        K_range=k_range,
        window=o["window"],
        bootstrap=o["bootstrap"],
        calibrate=o["calibrate"],
        seed=o["seed"],
        n_points=o["points"],
        denoise=not o["no_denoise"],
        progress=sys.stderr.isatty(),
    )
    summary = result.to_dict()
    summary["warnings"] = rec.plausibility_warnings() + summary["warnings"]
    if o["points"] < WELL_RESOLVED_POINTS:
        summary["warnings"].append(
            f"--points {o['points']} is under-resolved: use at least {WELL_RESOLVED_POINTS}"
        )
    if o["plot"]:
        from ..viz import plot_k_fit

        summary["plot"] = plot_k_fit(result, o["plot"])
    if o["as_json"]:
        emit(summary, True, ESTIMATE_UNITS)
        return
    lo, hi = summary["ci95"]
    value = "none (see the lower bound)" if summary["K"] is None else f"{summary['K']:.4g}"
    click.echo(f"K = {value}, 95% interval [{lo and f'{lo:.4g}'}, {hi and f'{hi:.4g}'}]")
    click.echo(
        f"{summary['frames_used']} frames in {summary['segments']} segment(s), "
        f"{summary['windows']} windows, RMS misfit {summary['residual']:.3g} body lengths"
    )
    for line in summary["warnings"]:
        note(line)
