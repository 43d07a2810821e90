"""Validation of ``undulate optimize`` (issue 24 item 4) for the sawtooth and Fourier
families: Lighthill's closed form for the infinite sawtooth (tan theta* = K^-1/4,
eta* = (1 - K^-1/2)^2, :func:`undulate.theory.sawtooth_optimum`) reached at first order
in the points per wavelength, long finite bodies approaching the infinite one as
waves^-2, the Fourier optimum rising towards the sawtooth's efficiency as modes are
added, optima that are stationary and unbeaten by a grid solved without the derivative
machinery, and optima invariant to the body's length and frequency."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from undulate import tasks, theory
from undulate.errors import ParameterError
from undulate.media import ResistiveMedium
from undulate.solver.core import net_displacement, solve_shapes
from undulate.solver.derivatives import fourier_sensitivities, sawtooth_sensitivities
from undulate.solver.gait_optimization import Problem

L, F = 1e-3, 1.0


def _optimum(family, **options):
    return tasks.run("optimize", family=family, **options)


def _infinite_sawtooth(K, segments):
    """The infinite sawtooth's optimum with the corners on the points in every frame
    (frames = segments per wavelength): the polyline is then the exact zig-zag."""
    return _optimum("sawtooth", K=K, infinite=True, points=segments + 1, frames_per_cycle=segments)


@pytest.mark.parametrize("K", [10.0, 2.0])
def test_infinite_sawtooth_optimum_is_lighthills_closed_form(K):
    """First order in the points per wavelength (the elements next to a corner turn by
    2 theta within a step); Richardson's 2 x(256) - x(128) meets the closed form to 2e-5."""
    theta_star, eta_star = theory.sawtooth_optimum(K)
    coarse, fine = _infinite_sawtooth(K, 128), _infinite_sawtooth(K, 256)
    for res in (coarse, fine):
        assert res["converged"] and res["gradient_norm"] < 1e-6 and res["at_bounds"] == []
    t_coarse, t_fine = coarse["parameters"]["angle"], fine["parameters"]["angle"]
    e_coarse, e_fine = coarse["efficiency"], fine["efficiency"]
    assert (t_coarse - theta_star) / (t_fine - theta_star) == pytest.approx(2.0, rel=0.1)
    assert (eta_star - e_coarse) / (eta_star - e_fine) == pytest.approx(2.0, rel=0.1)
    assert 0 < eta_star - e_fine < 1e-3  # from below
    assert 2 * t_fine - t_coarse == pytest.approx(theta_star, abs=2e-5)
    assert 2 * e_fine - e_coarse == pytest.approx(eta_star, abs=2e-5)


def test_infinite_sawtooth_speed_is_lighthills_at_any_angle():
    medium = ResistiveMedium.from_K(10.0)
    for theta in (0.3, 0.9):
        ratios = []
        for segments in (64, 128):
            problem = Problem("sawtooth", "speed", medium, L, F, segments + 1, segments, 1.0, True)
            _, _, out, wave_speed = problem([theta])
            ratios.append(out.speed / wave_speed)
        exact = theory.sawtooth_speed_ratio(theta, 10.0)
        assert 2 * ratios[1] - ratios[0] == pytest.approx(exact, abs=1e-4)


def test_long_finite_sawtooth_approaches_the_infinite_one_as_waves_squared():
    """Same 32 segments per wavelength and 32 frames: the end effects of a body of w waves
    (integer) fall as w^-2 in the optimal angle and efficiency, from below."""
    inf = _infinite_sawtooth(10.0, 32)
    gaps = []
    for waves in (4, 8):
        res = _optimum(
            "sawtooth", K=10.0, waves=float(waves), points=32 * waves + 1, frames_per_cycle=32
        )
        assert res["converged"] and res["gradient_norm"] < 1e-6
        gaps.append(
            (res["parameters"]["angle"] - inf["parameters"]["angle"],
             inf["efficiency"] - res["efficiency"])
        )  # fmt: skip
    (dt4, de4), (dt8, de8) = gaps
    assert 0 < de8 < de4 and 0 < dt8 < dt4
    assert dt4 / dt8 == pytest.approx(4.0, rel=0.15)
    assert de4 / de8 == pytest.approx(4.0, rel=0.15)
    assert de8 < 1e-3 and dt8 < 5e-4


def test_fourier_efficiency_rises_towards_the_sawtooths():
    """K = 10, infinite body, 33 points and 32 frames: N = 1, 2 equal (the optimum is
    half-wave symmetric, even modes idle), then rising, all below eta*."""
    eta_star = theory.sawtooth_optimum(10.0)[1]
    runs = {
        n: _optimum("fourier", modes=n, K=10.0, infinite=True, points=33, frames_per_cycle=32)
        for n in (1, 2, 3, 5)
    }
    eta = {n: r["efficiency"] for n, r in runs.items()}
    for r in runs.values():
        assert r["converged"] and r["gradient_norm"] < 1e-6 and r["at_bounds"] == []
    assert eta[2] == pytest.approx(eta[1], abs=1e-6)
    assert eta[3] > eta[2] + 2e-3 and eta[5] > eta[3] + 5e-4
    assert eta[5] < eta_star
    assert eta_star - eta[5] < 0.3 * (eta_star - eta[1])
    p5 = runs[5]["parameters"]
    assert max(abs(p5[f"{c}{n}"]) for c in "ab" for n in (2, 4)) < 1e-5


def _plain_solve(family, x, K, waves, points, frames, length=L):
    """Efficiency c_par U^2 L / P from the public solver (no derivatives)."""
    t = np.linspace(0.0, 1.0 / F, frames + 1)
    if family == "sawtooth":
        shapes = sawtooth_sensitivities(x[0], waves, length, F, points, t)[0]
    else:
        shapes = fourier_sensitivities(x, waves, length, F, points, t)[0]
    medium = ResistiveMedium.from_K(K)
    sol = solve_shapes(shapes, medium)
    speed = np.hypot(*net_displacement(sol, shapes)) / t[-1]
    power = (sol.dissipation / np.diff(t)).sum() / t[-1]
    return medium.c_par * speed**2 * length / power


@pytest.mark.parametrize(("family", "extra"), [("sawtooth", {}), ("fourier", {"modes": 2})])
def test_optimum_is_stationary_and_unbeaten_by_its_grid(family, extra):
    res = _optimum(family, K=10.0, waves=1.5, points=17, frames_per_cycle=24, **extra)
    assert res["converged"] and res["gradient_norm"] < 1e-6 and res["at_bounds"] == []
    x = np.array(list(res["parameters"].values()))
    best = _plain_solve(family, x, 10.0, 1.5, 17, 24)
    assert best == pytest.approx(res["efficiency"], rel=1e-10)
    steps = (-0.02, 0.0, 0.02)
    for d in itertools.product(steps, repeat=len(x)):
        if any(d):
            assert _plain_solve(family, x + np.array(d), 10.0, 1.5, 17, 24) < best, d


@pytest.mark.parametrize(
    ("family", "extra"),
    [("sawtooth", {}), ("sawtooth", {"infinite": True}), ("fourier", {"modes": 2})],
)
def test_optimum_is_invariant_to_length_and_frequency(family, extra):
    cheap = {"K": 10.0, "points": 17, "frames_per_cycle": 24, **extra}
    base = _optimum(family, **cheap)
    scaled = _optimum(family, length=3e-3, frequency=7.0, **cheap)
    for name, value in base["parameters"].items():
        assert scaled["parameters"][name] == pytest.approx(value, rel=1e-6, abs=1e-8)
    assert scaled["efficiency"] == pytest.approx(base["efficiency"], rel=1e-9)
    assert scaled["speed"] == pytest.approx(21 * base["speed"], rel=1e-6)
    assert scaled["speed_over_wave_speed"] == pytest.approx(base["speed_over_wave_speed"], rel=1e-6)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (
            {"family": "sinusoid", "infinite": True, "waves_range": (1.0, 2.0)},
            "--waves-range does not apply with --infinite",
        ),
        ({"family": "sawtooth", "infinite": True, "waves": 2.0}, "--waves does not apply with"),
    ],
)
def test_infinite_refusals(options, message):
    with pytest.raises(ParameterError, match=message):
        tasks.run("optimize", **options)


def test_infinite_fourier_wave_swims_at_the_exact_infinite_wave_speed():
    """One period of an infinite smooth wave against the exact RFT result
    ``U/V = 1 - 1/(1 + (K - 1) <sin^2 psi>)`` (:func:`theory.infinite_wave_slip_ratio`, psi
    from the wave axis): second order in the points per wavelength. The wave is odd in q
    (sines only): an asymmetric one drifts at a small angle to its axis (0.03 deg for
    cosine terms of 0.1), which the formula leaves out."""
    from undulate.solver.derivatives import fourier_wave

    K, x = 10.0, np.array([0.0, 0.6, 0.0, 0.1, 0.0, 0.15])
    q = np.linspace(0.0, 1.0, 4096, endpoint=False)
    psi = fourier_wave(x, 1.0, 1.0, 1.0)(q, [0.0])[0]
    axis = np.angle(np.exp(1j * psi).mean())
    exact = 1 - theory.infinite_wave_slip_ratio(K, (np.sin(psi - axis) ** 2).mean())
    ratios = []
    for segments in (64, 128, 256):
        problem = Problem(
            "fourier", "speed", ResistiveMedium.from_K(K), L, F, segments + 1, segments, 1.0, True
        )
        _, _, out, wave_speed = problem(x)
        ratios.append(out.speed / wave_speed)
    errors = np.array(ratios) - exact
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.1)
    assert (4 * ratios[2] - ratios[1]) / 3 == pytest.approx(exact, abs=2e-6)


def test_infinite_sinusoid_is_gray_and_hancocks_and_sits_below_the_sawtooth():
    """One wavelength of the infinite sinusoid (waves tied to A/lambda): U/V against the
    exact RFT ``1 - 1/(1 + (K - 1) <sin^2 psi>)`` at second order; its efficiency optimum
    lies between the tangent-angle sinusoid's (Fourier N = 1) and the sawtooth's."""
    K, r = 10.0, 0.12
    medium = ResistiveMedium.from_K(K)
    exact = 1 - theory.infinite_wave_slip_ratio(K, theory.sine_mean_sin2(r))
    ratios = []
    for segments in (64, 128):
        problem = Problem("sinusoid", "speed", medium, L, F, segments + 1, segments, 1.0, True)
        _, _, out, wave_speed = problem([r])
        assert out.rotation == 0.0
        ratios.append(out.speed / wave_speed)
    assert (ratios[0] - exact) / (ratios[1] - exact) == pytest.approx(4.0, rel=0.05)
    assert (4 * ratios[1] - ratios[0]) / 3 == pytest.approx(exact, abs=2e-6)
    cheap = {"K": K, "infinite": True, "points": 65, "frames_per_cycle": 64}
    sine = _optimum("sinusoid", check_gradient=True, **cheap)
    assert sine["converged"] and sine["gradient_norm"] < 1e-6 and sine["gradient_check"] < 1e-6
    assert set(sine["parameters"]) == {"amplitude"}
    assert sine["waves"] == pytest.approx(
        theory.sine_arclength_per_wavelength(sine["parameters"]["amplitude"]), rel=1e-12
    )
    tangent_sine = _optimum("fourier", modes=1, **cheap)
    assert tangent_sine["efficiency"] < sine["efficiency"] < theory.sawtooth_optimum(K)[1]
