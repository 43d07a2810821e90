"""Built-in gaits: inextensible, periodic, and with the advertised wave properties."""

from __future__ import annotations

import numpy as np
import pytest

from undulate import gaits, geometry, theory
from undulate.errors import InputError, ParameterError


@pytest.mark.parametrize("name", sorted(gaits.BUILTIN))
def test_gaits_are_inextensible_and_periodic(name):
    gait = gaits.BUILTIN[name](1e-3, 0.7, 257)
    shapes = gait.shapes(gait.times(1.0, 40))
    lengths = geometry.body_length(shapes)
    np.testing.assert_allclose(lengths, 1e-3, rtol=2e-4)  # chords of an exact-arclength curve
    np.testing.assert_allclose(shapes[0], shapes[-1], atol=1e-12)
    np.testing.assert_allclose(geometry.centroid(shapes), 0, atol=1e-15)
    assert shapes[:, 0, 0].mean() > 0  # head toward +x


def test_lateral_sinusoid_lies_on_its_curve_with_exact_arclength():
    gait = gaits.LateralSinusoid(2.0, 201, 1.0, amplitude=0.1, wavelength=1.0)
    raw = gait.raw_shapes(np.array([0.0, 0.3]))
    np.testing.assert_allclose(raw[..., 1], 0.1 * np.sin(2 * np.pi * raw[..., 0]), atol=1e-14)
    lam = gait.arclength_per_wavelength
    assert lam == pytest.approx(theory.sine_arclength_per_wavelength(0.1))
    fine = gaits.LateralSinusoid(2.0, 4001, 1.0, amplitude=0.1, wavelength=1.0)
    assert geometry.body_length(fine.raw_shapes(np.array([0.2])))[0] == pytest.approx(2.0, rel=1e-7)


def test_travelling_wave_axis_wavelength():
    from scipy.special import j0

    g = gaits.travelling_wave(0.8, 2.0, 1.0)
    assert g.wavelength_x == pytest.approx(0.5 * j0(0.8), rel=1e-3)
    assert g.body_wavelength == pytest.approx(0.5)


def test_crawl_wavelength_grows_toward_the_tail():
    g = gaits.celegans_crawl(n_points=401)
    k = geometry.curvature(g.shapes(np.array([0.0])))[0]
    crossings = np.flatnonzero(np.diff(np.sign(k)) != 0)
    gaps = np.diff(crossings)
    assert gaps[-1] > gaps[0]  # half-wavelengths lengthen head to tail
    assert g.waves_on_body == 1.5


def test_swim_wave_is_longer_than_the_body():
    g = gaits.celegans_swim()
    assert g.body_wavelength > g.length
    assert g.frequency == 2.0


def test_user_function_gait_and_bad_functions():
    g = gaits.TangentAngleGait(1.0, 33, 1.0, theta=lambda s, t: 0.5 * np.sin(4 * s - 6 * t))
    assert g.shapes(g.times(0.5, 10)).shape == (6, 33, 2)
    assert g.wavelength_x is None and g.wave_speed is None
    with pytest.raises(ParameterError, match="theta"):
        gaits.TangentAngleGait(1.0, theta=3.0)
    bad = gaits.TangentAngleGait(1.0, theta=lambda s, t: np.where(s > 0.5, np.nan, s))
    with pytest.raises(InputError, match="non-finite"):
        bad.shapes([0.0])
    with pytest.raises(ParameterError, match="length"):
        gaits.celegans_crawl(length=-1)
