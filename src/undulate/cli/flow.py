"""``undulate flow``: the flow a swimming gait drives, on a grid, to NetCDF and a picture."""

from __future__ import annotations

import click

from ._common import COUNT, POSITIVE, Fail, Number, check_outputs, emit, run_guarded


class _Grid(click.ParamType):
    """X0,X1,Y0,Y1,NX,NY."""

    name = "X0,X1,Y0,Y1,NX,NY"

    def convert(self, value, param, ctx):
        parts = str(value).split(",")
        try:
            numbers = [float(p) for p in parts]
        except ValueError:
            self.fail(f"{value!r} is not six numbers X0,X1,Y0,Y1,NX,NY", param, ctx)
        if len(numbers) != 6:
            self.fail(f"{value!r} must be six numbers X0,X1,Y0,Y1,NX,NY", param, ctx)
        return tuple(numbers)


@click.command("flow")
@click.argument(
    "gait", type=click.Choice(["sinusoid", "travelling-wave", "crawl", "crawl-sinusoid", "swim"])
)
@click.option(
    "--hydro",
    type=click.Choice(["rft", "sbt", "stokeslets"]),
    default="sbt",
    show_default=True,
    help="Model of the forces (rft: local drag forces, drawn as Stokeslets).",
)
@click.option("--viscosity", type=POSITIVE, default=1e-3, show_default=True, help="Pa s.")
@click.option(
    "--slenderness",
    type=Number(low=0, high=0.2, low_open=True),
    default=0.02,
    show_default=True,
    help="Body radius over length.",
)
@click.option("--radius-profile", type=click.Choice(["spheroidal", "uniform"]))
@click.option("--wall-distance", type=POSITIVE, help="Stokeslets: body plane above a wall, m.")
@click.option("--length", type=POSITIVE, default=1e-3, show_default=True, help="Body length, m.")
@click.option("--frequency", type=POSITIVE, help="Hz (default per gait).")
@click.option("--amplitude", type=POSITIVE, help="As in undulate simulate.")
@click.option("--waves", type=POSITIVE, help="As in undulate simulate.")
@click.option("--points", type=COUNT, default=41, show_default=True, help="Points per body.")
@click.option(
    "--phase",
    type=Number(low=0, high=1),
    default=0.0,
    show_default=True,
    help="Instant of the stroke, in periods.",
)
@click.option(
    "--grid",
    type=_Grid(),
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
    from .. import gaits
    from ..hydro import LocalDrag, RegularizedStokeslets, SlenderBody
    from ..hydro.flow import check_grid, swimmer_flow
    from ..hydro.swim import PlanarHydro
    from ..io import DATASET_FORMATS
    from ..io.output import FIGURE_FORMATS
    from ..summary import FLOW_UNITS

    check_outputs(out=(o["out"], DATASET_FORMATS), plot=(o["plot"], FIGURE_FORMATS))
    if o["wall_distance"] is not None and o["hydro"] != "stokeslets":
        raise Fail("--wall-distance needs --hydro stokeslets (the wall's image system)")
    length, mu = o["length"], o["viscosity"]
    radius = o["slenderness"] * length
    default_f = 2.0 if gait == "swim" else 0.4 if gait.startswith("crawl") else 1.0
    g = gaits.BUILTIN[gait](
        length, o["frequency"] or default_f, o["points"], o["amplitude"], o["waves"]
    )
    model = {
        "rft": lambda: LocalDrag.slender_body_limit(mu, length, radius),
        "sbt": lambda: SlenderBody(mu),
        "stokeslets": lambda: RegularizedStokeslets(mu, wall=o["wall_distance"] is not None),
    }[o["hydro"]]()
    profile = o["radius_profile"] or ("uniform" if o["hydro"] == "stokeslets" else "spheroidal")
    hydro = PlanarHydro(model, radius, profile, o["wall_distance"])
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
