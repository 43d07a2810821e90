"""``undulate flow``: the flow a swimming gait drives, on a grid, to NetCDF and a picture."""

from __future__ import annotations

import click

from ._common import Number, Numbers, check_outputs, emit, run_guarded
from ._hydro import build_gait_and_hydro, gait_and_hydro_options


@click.command("flow")
@gait_and_hydro_options()
@click.option(
    "--phase",
    type=Number(low=0, high=1),
    default=0.0,
    show_default=True,
    help="Instant of the stroke, in periods.",
)
@click.option(
    "--grid",
    type=Numbers(6, "X0,X1,Y0,Y1,NX,NY"),
    help="X0,X1,Y0,Y1,NX,NY in m (default: 1.5 body lengths square, 61 x 61).",
)
@click.option("--out", type=click.Path(dir_okay=True), help="Write the field (.nc or .zarr).")
@click.option("--plot", type=click.Path(dir_okay=False), help="Write streamlines and speed.")
@click.option("--json", "as_json", is_flag=True, help="Print a summary as JSON (SI).")
def command(gait, **o):
    """The flow a swimming gait drives, at one instant, in the body's plane.

    The body's forces come from the free-swimmer solve of the chosen model; the flow is
    the sum of their regularized Stokeslets (slender-body and local-drag forces are
    drawn with the blob sqrt(e) x radius), in the lab frame around the body where it is.
    A force-free swimmer's flow decays like 1/r^2 far away.

    \b
      undulate flow swim --hydro sbt --out flow.nc --plot flow.png --json
      undulate flow travelling-wave --hydro stokeslets --wall-distance 5e-5 --plot wall.png

    --json keys: max_speed, body_velocity (m/s), grid (nx, ny), hydro, out, plot.
    """
    run_guarded(lambda: _run(gait, o))


def _run(gait, o):
    from ..hydro.flow import check_grid, swimmer_flow
    from ..io import DATASET_FORMATS
    from ..io.output import FIGURE_FORMATS
    from ..summary import FLOW_UNITS

    check_outputs(out=(o["out"], DATASET_FORMATS), plot=(o["plot"], FIGURE_FORMATS))
    g, hydro = build_gait_and_hydro(gait, o)
    length = o["length"]
    frames = 100
    t = g.times(1, frames)
    frame = min(round(o["phase"] * frames), frames - 1)
    shapes = g.shapes(t)
    grid = o["grid"] or (-0.75 * length, 0.75 * length, -0.75 * length, 0.75 * length, 61, 61)
    x, y = check_grid(*grid)
    ds = swimmer_flow(shapes, t, hydro, frame, x, y)
    summary = {
        "max_speed": float(ds["speed"].max()),
        "body_velocity": [ds.attrs["body_velocity_x"], ds.attrs["body_velocity_y"]],
        "grid": [len(x), len(y)],
        "hydro": hydro.describe(),
        "time": ds.attrs["time"],
    }
    if o["out"]:
        from ..io import save_dataset

        summary["out"] = save_dataset(ds, o["out"])
    if o["plot"]:
        from ..viz import plot_flow

        summary["plot"] = plot_flow(ds, path=o["plot"])
    emit(summary, o["as_json"], FLOW_UNITS)
