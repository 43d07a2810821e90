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
