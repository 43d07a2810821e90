"""``undulate tracks``: runs, tumbles and diffusivity from measured 3D tracks."""

from __future__ import annotations

import click

from ._common import POSITIVE, check_outputs, emit, run_guarded


@click.command("tracks")
@click.argument("path", type=click.Path(dir_okay=False))
@click.option(
    "--units",
    default="m",
    show_default=True,
    help="Length unit of the coordinates where the file does not say (m, mm, um).",
)
@click.option("--frame-rate", type=POSITIVE, help="Hz, for a file without times.")
@click.option(
    "--speed-drop",
    type=POSITIVE,
    default=0.7,
    show_default=True,
    help="A tumble frame is slower than this fraction of the track's run speed.",
)
@click.option(
    "--turn-threshold",
    type=POSITIVE,
    default=3.0,
    show_default=True,
    help="... and turns faster than the median by this many robust SDs.",
)
@click.option("--angle-only", is_flag=True, help="Detect tumbles by the turn alone.")
@click.option(
    "--min-duration",
    type=POSITIVE,
    default=2.0,
    show_default=True,
    help="Shorter track pieces are rejected, s.",
)
@click.option("--plot", type=click.Path(dir_okay=False), help="Write a summary figure.")
@click.option("--json", "as_json", is_flag=True, help="Print the statistics as JSON (SI).")
def command(path, **o):
    """Find runs and tumbles in 3D tracks (CSV id,t,x,y,z; NPZ; JSON list; HDF5
    centroid array (tracks, frames, 2 or 3), planar tracks analysed in 2D).

    Frames that repeat the previous position exactly are held samples and are dropped
    (counted as held_frames_dropped). Tracks split at gaps (never bridged); pieces that
    are too short, have non-increasing times or do not move are rejected and counted by
    reason. Per piece, a tumble is a run of frames that turn sharply and slow down
    relative to that piece's own run statistics; its angle is between the directions
    over three frames before and after. The mean run time is a censored exponential fit
    corrected for tumbles too short to span a frame.

    --json keys: tracks_used, tracks_rejected (reason: count), mean_speed (m/s),
    mean_run_time (s) and mean_run_time_ci95, mean_tumble_time (s), tumble_fraction,
    mean_tumble_angle (deg), mean_cos_tumble_angle, effective_diffusivity (m^2/s),
    dimensions (2 or 3), held_frames_dropped, detector (the thresholds used).

    \b
      undulate tracks worm_centroids.h5 --units mm --frame-rate 16 --json
    """
    run_guarded(lambda: _run(path, o))


def _run(path, o):
    from ..io.output import FIGURE_FORMATS
    from ..io.tracks import read_tracks
    from ..motility.tracks import DetectorSettings, analyse_tracks
    from ..summary import TRACKS_UNITS

    check_outputs(plot=(o["plot"], FIGURE_FORMATS))
    tracks = read_tracks(path, o["units"], o["frame_rate"])
    settings = DetectorSettings(
        speed_drop=o["speed_drop"],
        turn_threshold=o["turn_threshold"],
        min_duration=o["min_duration"],
        angle_only=o["angle_only"],
    )
    summary = analyse_tracks(tracks, settings)
    if o["plot"]:
        from ..viz import plot_tracks_summary, save

        summary["plot"] = save(plot_tracks_summary(tracks, settings), o["plot"])
    emit(summary, o["as_json"], TRACKS_UNITS)
