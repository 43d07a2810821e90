"""``undulate bacterium``: a bacterium pushed by a rotating helical flagellum (E. coli)."""

from __future__ import annotations

import click

from ._common import (
    POSITIVE,
    Fail,
    Number,
    check_drag_options,
    check_outputs,
    emit,
    given,
    helix_from_options,
    helix_options,
    run_guarded,
)


@click.command("bacterium")
@click.option(
    "--body",
    "body_shape",
    type=click.Choice(["spheroid", "sphere", "cylinder"]),
    default="spheroid",
    show_default=True,
    help="Cell-body shape.",
)
@click.option(
    "--body-length",
    type=POSITIVE,
    default=2.5e-6,
    show_default=True,
    help="Spheroid or cylinder length, m.",
)
@click.option(
    "--body-width",
    type=POSITIVE,
    default=0.88e-6,
    show_default=True,
    help="Spheroid width, m (a sphere's diameter).",
)
@click.option("--body-radius", type=POSITIVE, help="Sphere radius, m (with --body sphere).")
@helix_options
@click.option("--viscosity", type=POSITIVE, default=1e-3, show_default=True, help="Pa s.")
@click.option(
    "--drag",
    type=click.Choice(["lighthill", "gray-hancock"]),
    default="lighthill",
    show_default=True,
    help="Filament drag coefficients.",
)
@click.option("--c-par", type=POSITIVE, help="Filament tangential drag, Pa s (with --c-perp).")
@click.option("--c-perp", type=POSITIVE, help="Filament normal drag, Pa s.")
@click.option(
    "--motor-rate",
    type=click.FLOAT,
    help="Motor rate, Hz (default 154; negative reverses the motor, as in a tumble).",
)
@click.option("--motor-torque", type=click.FLOAT, help="Motor torque, N m (e.g. 1e-18).")
@click.option(
    "--torque-speed",
    type=click.Choice(["chen-berg"]),
    help="Run on a torque-speed curve (1260 pN nm to 175 Hz, zero at 300 Hz).",
)
@click.option(
    "--model",
    type=click.Choice(["elements", "axial"]),
    default="elements",
    show_default=True,
    help="Drag elements on the 3D core, or the axial model.",
)
@click.option(
    "--elements",
    type=Number(low=8, high=10**6, integer=True),
    default=2000,
    show_default=True,
    help="Drag elements on the helix.",
)
@click.option(
    "--phases",
    type=Number(low=1, high=10**4, integer=True),
    default=12,
    show_default=True,
    help="Flagellum phases averaged.",
)
@click.option(
    "--out",
    type=click.Path(dir_okay=True),
    help="Write a run over two motor turns (poses, flagellum) as .nc or .zarr.",
)
@click.option(
    "--animate",
    type=click.Path(dir_okay=False),
    help="Write a 3D animation of two motor turns (.gif, or .mp4 with ffmpeg).",
)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON (SI units).")
@click.pass_context
def command(ctx, **o):
    """Swim a bacterium: a cell body pushed by a rotating helical flagellum.

    The motor turns the flagellum relative to the body about the body's axis; the fluid
    makes the flagellum push ("each part of the helix a small tilted rod") and the body
    counter-rotate. Defaults are E. coli: a 2.5 x 0.88 um spheroid, a left-handed helix
    of pitch 2.22 um, radius 0.205 um, 7 um long, at 154 Hz in water.

    \b
      undulate bacterium --json                           # 6x6 drag elements, 12 phases
      undulate bacterium --model axial --json             # Purcell's 3-unknown model
      undulate bacterium --motor-torque 1e-18 --json      # torque-driven motor
      undulate bacterium --torque-speed chen-berg --json  # operating point on the curve

    --json keys: speed (m/s, + is body first), flagellum_rate and body_rate (turns per
    second about the swimming axis: opposite signs in a run), motor_rate (Hz),
    motor_torque (N m), efficiency (Lighthill's: towing power of the body at the swimming
    speed over motor power), efficiency_max (B^2/4AD), propulsion_matrix (A, B, D),
    body_drag (the four spheroid drags), model; the element model adds the wobble and the
    spread of the speed over phase.
    """
    run_guarded(lambda: _run(ctx, o))


def _motor(ctx, o):
    from ..flagella.bacterium import Motor

    chosen = [n for n in ("motor_rate", "motor_torque", "torque_speed") if given(ctx, n)]
    if len(chosen) > 1:
        names = ", ".join("--" + n.replace("_", "-") for n in chosen)
        raise Fail(f"give one of --motor-rate, --motor-torque, --torque-speed, not {names}")
    for name in ("motor_rate", "motor_torque"):
        value = o[name]
        if value is not None and not (abs(value) < float("inf") and value != 0):
            raise Fail(f"--{name.replace('_', '-')} must be finite and non-zero, got {value!r}")
    if o["motor_torque"] is not None:
        return Motor("torque", torque=o["motor_torque"])
    if o["torque_speed"]:
        return Motor("curve")
    return Motor("rate", rate=o["motor_rate"] if o["motor_rate"] is not None else 154.0)


def _cell(ctx, o):
    from ..flagella.bacterium import Bacterium, CellBody

    check_drag_options(ctx, o)
    if o["body_radius"] is not None:
        if o["body_shape"] != "sphere":
            raise Fail("--body-radius applies to --body sphere (use --body-width)")
        o["body_width"] = 2 * o["body_radius"]
    helix = helix_from_options(o)
    body = CellBody(o["body_shape"], o["body_length"], o["body_width"])
    return Bacterium(
        helix, body, _motor(ctx, o), o["viscosity"], o["drag"], o["c_par"], o["c_perp"]
    )


def _run(ctx, o):
    from ..flagella.bacterium import swim_axial, swim_elements, swim_trajectory
    from ..io import DATASET_FORMATS
    from ..io.output import ANIMATION_FORMATS
    from ..summary import BACTERIUM_UNITS

    check_outputs(out=(o["out"], DATASET_FORMATS), animate=(o["animate"], ANIMATION_FORMATS))
    if o["model"] == "axial" and (given(ctx, "elements") or given(ctx, "phases")):
        raise Fail("--elements and --phases apply to --model elements")
    cell = _cell(ctx, o)
    if o["model"] == "axial":
        summary = swim_axial(cell)
    else:
        summary = swim_elements(cell, o["elements"], o["phases"])
    h = cell.helix
    summary["helix"] = {
        "pitch": h.pitch,
        "radius": h.radius,
        "length": h.length,
        "filament_radius": h.filament_radius,
        "pitch_angle": h.pitch_angle,
        "handedness": h.handedness,
    }
    summary["body"] = {
        "shape": cell.cell.shape,
        "length": cell.cell.length,
        "width": cell.cell.width,
    }
    summary["c_par"], summary["c_perp"] = cell.coefficients()
    summary["K"] = summary["c_perp"] / summary["c_par"]
    summary["viscosity"] = cell.viscosity
    if o["out"] or o["animate"]:
        run = swim_trajectory(cell, min(o["elements"], 1000))
    if o["out"]:
        from ..io import save_dataset

        summary["out"] = save_dataset(run, o["out"])
    if o["animate"]:
        from ..viz import animate_swimmer3d

        summary["animation"] = animate_swimmer3d(run, o["animate"], cell.cell.length, every=2)
    emit(summary, o["as_json"], BACTERIUM_UNITS)
