"""``undulate simulate``: force- and torque-free motion of a gait or of recorded skeletons."""

from __future__ import annotations

import click

from ._common import (
    COUNT,
    POSITIVE,
    Fail,
    check_outputs,
    emit,
    given,
    note,
    refuse_inapplicable,
    run_guarded,
)
from ._hydro import hydro_model_options, planar_hydro_from_options, wave_options

GAIT_NAMES = ("sinusoid", "travelling-wave", "crawl", "crawl-sinusoid", "swim")
#: Below these the O(h^2) step error of the solver reaches about a per cent.
WELL_RESOLVED_FRAMES_PER_CYCLE = 32
WELL_RESOLVED_POINTS = 17

MEDIUM_OPTIONS = {
    "K",
    "c_par",
    "c_perp",
    "medium",
    "viscosity",
    "radius",
    "drag_model",
    "wavelength",
}
COMMON_OPTIONS = MEDIUM_OPTIONS | {"method", "out", "as_json"}
HYDRO_OPTIONS = {"hydro", "slenderness", "radius_profile", "wall_distance"}
GAIT_OPTIONS = (
    COMMON_OPTIONS
    | HYDRO_OPTIONS
    | {"length", "frequency", "cycles", "frames_per_cycle", "points", "amplitude", "waves"}
)
RECORDING_OPTIONS = COMMON_OPTIONS | {"skeletons", "units", "pixel_size", "worm_id"}


def choose_medium(ctx, wavelength, length):
    """The medium from exactly one of --K, --c-par/--c-perp, --medium, --viscosity."""
    from .. import media

    p = ctx.params
    chosen = [
        p["K"] is not None,
        p["c_par"] is not None or p["c_perp"] is not None,
        p["medium"] is not None,
        p["viscosity"] is not None,
    ]
    if sum(chosen) > 1:
        raise Fail("give only one of --K, --c-par/--c-perp, --medium, --viscosity")
    if p["viscosity"] is None:
        only_viscous = {"radius", "drag_model", "wavelength"}
        refuse_inapplicable(ctx, set(p) - only_viscous, "a medium without --viscosity")
    elif p["drag_model"] == "cox":
        refuse_inapplicable(ctx, set(p) - {"wavelength"}, "--drag-model cox")
    if p["K"] is not None:
        return media.ResistiveMedium.from_K(p["K"])
    if p["c_par"] is not None or p["c_perp"] is not None:
        if p["c_par"] is None or p["c_perp"] is None:
            raise Fail("--c-par and --c-perp go together")
        return media.ResistiveMedium(p["c_par"], p["c_perp"])
    if p["viscosity"] is not None:
        if p["radius"] is None:
            raise Fail("--viscosity needs --radius (body radius, m)")
        if p["drag_model"] == "cox":
            return media.ResistiveMedium.cox(p["viscosity"], p["radius"], length)
        if wavelength is None:
            raise Fail(f"--drag-model {p['drag_model']} needs --wavelength (m) for recordings")
        build = {
            "lighthill": media.ResistiveMedium.lighthill,
            "gray-hancock": media.ResistiveMedium.gray_hancock,
        }[p["drag_model"]]
        return build(p["viscosity"], p["radius"], wavelength)
    return media.PRESETS[p["medium"] or "water"]


@click.command("simulate")
@click.argument("gait", required=False, type=click.Choice(GAIT_NAMES))
@click.option(
    "--skeletons",
    type=click.Path(dir_okay=False),
    help="Recorded skeletons (.npz, .csv, .wcon, .wcon.zip, .hdf5) instead of a gait.",
)
@click.option(
    "--K", "K", type=POSITIVE, help="Drag ratio c_perp/c_par (any K > 0; c_par = 1 Pa s)."
)
@click.option("--c-par", type=POSITIVE, help="Tangential drag per unit length (Pa s).")
@click.option("--c-perp", type=POSITIVE, help="Normal drag per unit length (Pa s).")
@click.option(
    "--medium",
    type=click.Choice(["water", "agar"]),
    help="Preset: water (Lighthill, C. elegans, K=1.59) or agar (K=40). Default water.",
)
@click.option("--viscosity", type=POSITIVE, help="Newtonian viscosity (Pa s); needs --radius.")
@click.option("--radius", type=POSITIVE, help="Body radius (m) for --viscosity.")
@click.option(
    "--drag-model",
    type=click.Choice(["lighthill", "cox", "gray-hancock"]),
    default="lighthill",
    show_default=True,
    help="Coefficients from viscosity and geometry (with --viscosity).",
)
@click.option(
    "--wavelength",
    type=POSITIVE,
    help="Body wavelength along the body (m) for Lighthill/Gray–Hancock with recordings.",
)
@click.option(
    "--length", type=POSITIVE, default=1e-3, show_default=True, help="Body length of a gait (m)."
)
@click.option(
    "--frequency", type=POSITIVE, help="Undulation frequency of a gait (Hz; default per gait)."
)
@wave_options
@hydro_model_options(
    "rft",
    0.01,
    "Local drag (the medium options), slender-body theory or regularized Stokeslets "
    "(viscosity from --viscosity, default water 1e-3 Pa s).",
)
@click.option("--cycles", type=POSITIVE, default=2.0, show_default=True, help="Cycles to simulate.")
@click.option("--frames-per-cycle", type=COUNT, default=200, show_default=True)
@click.option("--points", type=COUNT, default=65, show_default=True, help="Points per body.")
@click.option(
    "--method",
    type=click.Choice(["exact", "relaxation"]),
    default="exact",
    show_default=True,
    help="Exact linear solve or the literature's relaxation.",
)
@click.option(
    "--units",
    type=click.Choice(["m", "mm", "um", "px"]),
    help="Coordinate units of a CSV file (default m).",
)
@click.option(
    "--pixel-size", help="Pixel size with its unit, e.g. 4um (microns per pixel) for files in px."
)
@click.option("--worm-id", help="Which id of a multi-worm WCON or Tierpsy file.")
@click.option(
    "--out",
    type=click.Path(dir_okay=True),
    help="Write the result: .nc (NetCDF), .zarr, or .wcon (lab-frame shapes).",
)
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON (SI units).")
@click.pass_context
def command(ctx, gait, skeletons, **options):
    """Find the force- and torque-free motion of a gait or of recorded skeletons.

    GAIT is a built-in inextensible gait: sinusoid (Gray–Hancock lateral sinusoid, 1.5
    waves, A/lambda = 0.05), travelling-wave (tangent-angle wave), crawl (C. elegans on
    agar, wavelength growing toward the tail), crawl-sinusoid (its sinusoidal
    idealisation) or swim (C. elegans in water, wave longer than the body).

    With --skeletons, the recorded lab-frame shapes are split into body-frame shapes and
    observed motion; the path predicted from the shapes alone is compared with the
    observed one over the valid segments (gaps are never bridged).

    --hydro sbt or stokeslets replaces local drag by non-local Stokes flow around a
    body of radius --slenderness x --length (the medium options then do not apply);
    with --wall-distance the body is held in its plane above a no-slip wall.

    \b
      undulate simulate travelling-wave --amplitude 1 --waves 2 --hydro sbt \\
          --slenderness 0.02 --json

    The JSON summary has speed, mean_velocity, net_displacement, net_rotation,
    v_prog_over_v_wave (null without a wave), residual_force, residual_torque,
    body_length, and for recordings observed_displacement and predicted_displacement;
    "units" gives the unit of every number and "warnings" what a user should know.
    """
    run_guarded(lambda: _run(ctx, gait, skeletons, options))


def _run(ctx, gait, skeletons, o):
    from ..io import SHAPE_FORMATS
    from ..summary import SIMULATE_UNITS

    if (gait is None) == (skeletons is None):
        raise Fail("give a GAIT or --skeletons FILE (not both)")
    check_outputs(out=(o["out"], SHAPE_FORMATS))
    if skeletons is not None:
        refuse_inapplicable(ctx, RECORDING_OPTIONS, "--skeletons (options of built-in gaits)")
        ds, summary, points = _recording(ctx, skeletons, o)
    else:
        refuse_inapplicable(ctx, GAIT_OPTIONS, "a built-in gait (options of recordings)")
        ds, summary, points = _gait(ctx, gait, o)
    if o["out"]:
        from ..io import save_shapes

        summary["output"] = save_shapes(ds, o["out"], points)
    emit(summary, o["as_json"], SIMULATE_UNITS)


def _gait(ctx, name, o):
    from .. import analysis, gaits

    g = gaits.builtin(name, o["length"], o["frequency"], o["points"], o["amplitude"], o["waves"])
    hydro, medium = _hydro(ctx, o)
    if hydro is None:
        medium = choose_medium(ctx, o["wavelength"] or g.body_wavelength, o["length"])
    ds, summary = analysis.simulate_gait(
        g, medium, o["cycles"], o["frames_per_cycle"], o["method"], hydro=hydro
    )
    summary["gait"] = g.describe()
    summary["medium"] = medium.describe()
    if hydro is not None:
        summary["hydro"] = hydro.describe() | {"nodes": o["points"] - 1}
    warnings = []
    if o["frames_per_cycle"] < WELL_RESOLVED_FRAMES_PER_CYCLE:
        warnings.append(
            f"--frames-per-cycle {o['frames_per_cycle']} is under-resolved: the step error "
            f"falls as 1/frames^2 and is about a per cent below {WELL_RESOLVED_FRAMES_PER_CYCLE}"
        )
    if o["points"] < WELL_RESOLVED_POINTS:
        warnings.append(
            f"--points {o['points']} is under-resolved: the shape is a {o['points'] - 1}-segment "
            f"polyline; use at least {WELL_RESOLVED_POINTS} points"
        )
    summary["warnings"] = warnings
    return ds, summary, "lab_points"


def _hydro(ctx, o):
    """The non-local model of --hydro sbt/stokeslets and the slender-body limit of local
    drag that labels it; (None, None) for --hydro rft."""
    if o["hydro"] == "rft":
        for name in ("slenderness", "radius_profile", "wall_distance"):
            if given(ctx, name):
                raise Fail(f"--{name.replace('_', '-')} needs --hydro sbt or stokeslets")
        return None, None
    from .. import media
    from ..hydro.swim import planar_hydro

    for name in MEDIUM_OPTIONS - {"viscosity"}:
        if given(ctx, name):
            raise Fail(f"--{name.replace('_', '-')} is for --hydro rft (local drag)")
    mu = o["viscosity"] or 1e-3
    hydro = planar_hydro_from_options(o, mu)
    local = planar_hydro("rft", mu, hydro.radius, o["length"]).model
    medium = media.ResistiveMedium(
        local.c_par, local.c_perp, mu, name=f"{o['hydro']} (labelled by its local limit)"
    )
    return hydro, medium


def _recording(ctx, path, o):
    import numpy as np

    from .. import analysis
    from ..geometry import body_length
    from ..io import read_recording

    rec = read_recording(path, units=o["units"], pixel_size=o["pixel_size"], worm_id=o["worm_id"])
    for line in rec.notes:
        note(line)
    rec.require_usable()
    length = float(np.median(body_length(rec.xy[rec.valid])))
    medium = choose_medium(ctx, o["wavelength"], length)
    ds = analysis.predict_recording(rec, medium, method=o["method"])
    summary = analysis.recording_summary(ds)
    summary["medium"] = medium.describe()
    warnings = rec.plausibility_warnings() if rec.metadata.get("lab_frame") is not False else []
    if rec.metadata.get("lab_frame") is False:
        text = (
            "skeletons in camera-cropped frames: the predicted path is the one these "
            "shapes would produce; the observed_* values are not lab-frame motion"
        )
        if rec.metadata.get("length_unit") == "px":
            text += "; lengths are in pixels (give --pixel-size for metres)"
        warnings.append(text)
    summary["warnings"] = warnings
    return ds, summary, "predicted_points"
