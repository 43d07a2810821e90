"""Gait kinematics on shapes of known frequency and wavelength, and on a real recording."""

from __future__ import annotations

import numpy as np
import pytest

from undulate import gaits
from undulate.errors import InputError
from undulate.io import read_recording
from undulate.kinematics import gait


def _wave(waves_on_body, frequency, backwards=False):
    g = gaits.travelling_wave(
        theta_amplitude=0.6,
        waves_on_body=waves_on_body,
        length=1e-3,
        frequency=frequency,
        n_points=65,
    )
    t = np.arange(0, 8.0, 0.04)
    shapes = g.shapes(t[::-1] if backwards else t)
    return shapes, t


@pytest.mark.parametrize("waves,frequency", [(1.5, 0.5), (0.7, 2.0)])
def test_frequency_wavelength_and_direction_of_a_known_wave(waves, frequency):
    shapes, t = _wave(waves, frequency)
    g = gait(shapes, t)
    assert g["frequency"] == pytest.approx(frequency, rel=0.01)
    assert g["wavelength"] == pytest.approx(1 / waves, rel=0.03)
    assert g["wave_direction"] == "head-to-tail"
    back = gait(*_wave(waves, frequency, backwards=True))
    assert back["wave_direction"] == "tail-to-head"


def test_gait_needs_frames_after_the_transient():
    shapes, t = _wave(1.5, 0.5)
    with pytest.raises(InputError, match="transient"):
        gait(shapes, t, transient=100.0)


def test_gait_of_a_real_recording(data_dir):
    rec = read_recording(data_dir / "tierpsy_wcon" / "asic-1_onfood_example.wcon")
    seg = max(rec.segments(), key=lambda s: s.stop - s.start)
    g = gait(rec.xy[seg], rec.t[seg])
    # a dwelling worm on food: it bends but has no steady travelling wave, so no gait is
    # reported (before, this gave "frequency 1.55 Hz" from a Hilbert phase that the FFT
    # peak at 0.12 Hz contradicts)
    assert g["frequency"] is None and g["wavelength"] is None
    assert g["amplitude"] > 1 and "no gait" in g["warnings"][0]
    assert g["body_length"] == pytest.approx(1e-3, rel=0.3)


def test_recording_gait_on_valid_segments_and_eigenworms_of_a_travelling_wave():
    """A lab-frame travelling wave with a gap: the gait is measured on both segments
    (never across the gap) at the designed frequency and wavelength, and two eigenworms
    (the sine and cosine of one wave) carry all of its postural variance."""
    import numpy as np

    from undulate.gaits import travelling_wave
    from undulate.io.recording import Recording
    from undulate.kinematics import eigenworms, recording_gait
    from undulate.media import ResistiveMedium
    from undulate.solver import simulate

    gait = travelling_wave(0.8, 1.0, 1e-3, 1.5, 65)
    t = gait.times(6, 40)
    ds = simulate(gait.shapes(t), ResistiveMedium(1.0, 2.0), time=t)
    xy = ds["lab_points"].values.copy()
    xy[120:125] = np.nan
    rec = Recording(t, xy, "wave")
    g = recording_gait(rec)
    assert g["segments_used"] == 2 and g["segments_without_gait"] == 0
    assert g["frequency"] == pytest.approx(1.5, rel=0.01)
    assert g["wavelength"] == pytest.approx(1.0, rel=0.03)
    assert g["wave_direction"] == "head-to-tail"
    modes = eigenworms(xy[np.isfinite(xy).all(axis=(1, 2))], modes=4)
    assert modes["variance_explained"][1] > 0.999
    again = eigenworms(xy[:100], modes=4, basis=modes["basis"])
    assert again["basis_source"] == "given"
    with pytest.raises(InputError, match="basis"):
        eigenworms(xy[:100], modes=4, basis=np.ones((3, 49)))


def test_four_eigenworms_carry_most_of_real_postures(data_dir):
    """Stephens et al. (2008): four eigenworms capture about 95% of the postural
    variance of N2 worms; on the three real recordings they capture at least 95%."""
    from undulate.io import read_recording
    from undulate.kinematics import recording_gait

    for name in (
        "wormpose_sample/features.h5",
        "tierpsy_wcon/ocr-3_offfood_example.wcon",
        "tierpsy_wcon/asic-1_onfood_example.wcon",
    ):
        g = recording_gait(read_recording(data_dir / name))
        explained = g["eigenworms"]["variance_explained"]
        assert explained[3] >= 0.95, name
        assert explained[0] < explained[1] < explained[2] < explained[3] <= 1.0 + 1e-12
    cropped = recording_gait(read_recording(data_dir / "wormpose_sample/features.h5"))
    assert cropped["speed"] is None and cropped["body_length"] is None
    assert cropped["frequency"] is not None and cropped["segments_used"] >= 1


def test_gait_command(tmp_path, data_dir):
    import json

    import numpy as np
    from click.testing import CliRunner

    from undulate.cli import main

    path = str(data_dir / "wormpose_sample/features.h5")
    out = CliRunner().invoke(main, ["gait", path, "--json"])
    assert out.exit_code == 0, out.output
    result = json.loads(
        out.output.splitlines()[-1] if False else out.output[out.output.index("{") :]
    )
    assert result["eigenworms"]["modes"] == 4 and result["units"]["frequency"] == "Hz"
    bad = tmp_path / "basis.npy"
    np.save(bad, np.ones((2, 49)))
    refused = CliRunner().invoke(main, ["gait", path, "--basis", str(bad)])
    assert refused.exit_code == 2 and "basis" in refused.output
