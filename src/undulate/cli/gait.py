"""``undulate gait``: gait measures and eigenworms of recorded skeletons."""

from __future__ import annotations

import click

from ._common import NON_NEGATIVE, Number, emit, note, run_guarded


@click.command("gait")
@click.argument("path", type=click.Path(exists=True, dir_okay=False))
@click.option("--units", help="Length unit of CSV files (m, mm, um, px).")
@click.option("--pixel-size", help="Pixel size with its unit, e.g. 4um, for files in px.")
@click.option("--worm-id", help="Which worm of a multi-worm WCON or Tierpsy file.")
@click.option(
    "--transient",
    type=NON_NEGATIVE,
    default=0.0,
    show_default=True,
    help="Seconds left out at the start of each valid segment.",
)
@click.option("--modes", type=Number(low=1, high=12, integer=True), default=4, show_default=True)
@click.option(
    "--basis",
    type=click.Path(exists=True, dir_okay=False),
    help="An eigenworm basis (.npy or .csv, modes x 49 tangent-angle samples) to project "
    "on, e.g. a published one; default: fitted to this file.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the measures as JSON (SI).")
def command(path, **o):
    """Gait measures of a recording: frequency, wavelength, curvature amplitude, speed,
    wave direction, and the eigenworms of its postures (Stephens et al. 2008).

    The gait is measured on each valid segment (gaps are never bridged) of at least 16
    frames and combined by duration; a segment whose undulation has collapsed, has no
    steady rhythm or no coherent travelling wave has no gait and is counted, not
    averaged. Eigenworms are the principal components of the tangent-angle profiles
    (49 samples, mean angle removed) of all valid frames.

    \b
      undulate gait worm.wcon --json
      undulate gait features.h5 --modes 4 --basis lab_eigenworms.npy --json

    --json keys: frequency (Hz), wavelength (body lengths), amplitude (kappa L), speed
    (m/s; null without a lab frame), speed_over_wave_speed, wave_direction,
    body_length (m), segments_used, segments_without_gait, duration_analysed (s),
    eigenworms (variance_explained, eigenvalues, projection_rms, basis_source, modes),
    warnings.
    """
    run_guarded(lambda: _run(path, o))


def _run(path, o):
    from ..io import read_recording
    from ..kinematics import recording_gait
    from ..summary import GAIT_UNITS

    rec = read_recording(path, units=o["units"], pixel_size=o["pixel_size"], worm_id=o["worm_id"])
    for line in rec.notes:
        note(line)
    rec.require_usable()
    basis = _basis(o["basis"]) if o["basis"] else None
    result = recording_gait(rec, o["transient"], int(o["modes"]), basis)
    result.pop("_eigenworm_result")
    emit(result, o["as_json"], GAIT_UNITS)


def _basis(path: str):
    import numpy as np

    from ..errors import FormatError

    try:
        if path.lower().endswith(".npy"):
            return np.load(path, allow_pickle=False)
        return np.loadtxt(path, delimiter=",")
    except (OSError, ValueError) as exc:
        raise FormatError(path, f"cannot read an eigenworm basis ({exc})") from None
