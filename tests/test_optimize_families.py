"""Gait families of ``undulate optimize`` (issue 24 items 2-3): the sawtooth (angle) and
the travelling tangent-angle Fourier wave (N modes). Their shape sensitivities and the
objectives' gradients against central differences, multi-start, the JSON contract and
one-line refusals."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from undulate import gaits, tasks
from undulate.cli import main
from undulate.errors import ParameterError
from undulate.media import ResistiveMedium
from undulate.solver.derivatives import fourier_sensitivities, sawtooth_sensitivities
from undulate.solver.gait_optimization import Problem
from undulate.solver.gait_optimization import gradient_check as _gradient_check

L, F, POINTS, FRAMES = 1e-3, 1.0, 17, 24
CHEAP = {"points": POINTS, "frames_per_cycle": FRAMES}
COEF = np.array([0.1, 0.5, -0.05, 0.04, 0.03, 0.12])


def _shape_fd(make, x, j, h=1e-6):
    e = np.zeros(len(x))
    e[j] = h
    return (make(x + e)[0] - make(x - e)[0]) / (2 * h)


def test_sawtooth_points_lie_on_the_zigzag_and_their_derivative_is_exact():
    t = np.linspace(0, 1, 13)
    theta = 0.5
    shapes, dshapes = sawtooth_sensitivities(theta, 2.0, L, F, 41, t)
    seg = np.diff(shapes, axis=1)
    ell = np.linalg.norm(seg, axis=-1)
    # every segment is a full step ds except those cut by a corner (chords, shorter)
    assert ell.max() == pytest.approx(L / 40, rel=1e-12)
    full = np.isclose(ell, L / 40, rtol=1e-12)
    # the straight pieces are at +-theta to the wave axis: 0 or 2 theta apart
    angles = np.unwrap(np.arctan2(seg[..., 1], seg[..., 0]), axis=1)
    turn = np.abs(angles - angles[:, :1])[full]
    assert np.all(np.isclose(turn, 0, atol=1e-9) | np.isclose(turn, 2 * theta, rtol=1e-9))
    assert np.isclose(turn, 2 * theta, rtol=1e-9).any()

    def make(x):
        return sawtooth_sensitivities(x[0], 2.0, L, F, 41, t)

    fd = _shape_fd(make, np.array([theta]), 0)
    assert np.abs(dshapes[..., 0] - fd).max() < 1e-8 * np.abs(fd).max()


def test_fourier_shapes_are_the_travelling_wave_and_their_derivatives_exact():
    t = np.linspace(0, 1, 13)
    one = fourier_sensitivities([0.0, 0.7], 1.3, L, F, 33, t)[0]
    wave = gaits.waves.travelling_wave(0.7, 1.3, L, F, 33)
    assert np.abs(one - wave.shapes(t)).max() < 1e-15

    def make(x):
        return fourier_sensitivities(x, 1.3, L, F, 33, t)

    dshapes = make(COEF)[1]
    for j in range(COEF.size):
        fd = _shape_fd(make, COEF, j)
        assert np.abs(dshapes[..., j] - fd).max() < 1e-7 * np.abs(fd).max(), j


@pytest.mark.parametrize("objective", ["speed", "efficiency", "distance-per-cycle"])
@pytest.mark.parametrize(("family", "x"), [("sawtooth", np.array([0.45])), ("fourier", COEF)])
@pytest.mark.parametrize("K", [1.5, 40.0])
def test_objective_gradients_match_central_differences(family, x, objective, K):
    problem = Problem(family, objective, ResistiveMedium.from_K(K), L, F, POINTS, FRAMES, 1.4)
    grad = problem(x)[1]
    assert _gradient_check(lambda p: problem(p)[0], x, grad) < 1e-6
    # and the check can fail: a 1e-5 relative error shows
    assert _gradient_check(lambda p: problem(p)[0], x, grad * (1 + 1e-5)) > 5e-6


def test_fourier_gradient_at_zero_coefficients_is_checked_absolutely():
    """A start with zero coefficients (the default's a1 = 0): the step is absolute there."""
    problem = Problem("fourier", "efficiency", ResistiveMedium.from_K(10.0), L, F, 17, 24, 1.5)
    x = np.array([0.0, 0.5, 0.0, 0.1])
    assert _gradient_check(lambda p: problem(p)[0], x, problem(x)[1]) < 1e-6


def test_json_contract_for_both_families():
    for args in (["sawtooth"], ["fourier", "--modes", "2"]):
        printed = CliRunner().invoke(
            main,
            ["optimize", *args, "--K", "10", "--points", "17", "--frames-per-cycle", "24",
             "--check-gradient", "--json", "--max-iterations", "3"],
        )  # fmt: skip
        assert printed.exit_code == 0, printed.output
        out = json.loads(printed.stdout)
        for key in (
            "objective", "objective_value", "parameters", "speed", "efficiency",
            "speed_over_wave_speed", "power", "iterations", "converged", "gradient_norm",
            "gradient_check", "warnings",
        ):  # fmt: skip
            assert key in out, key
        assert out["gradient_check"] < 1e-6
        assert out["objective_value"] == out["efficiency"]  # the default objective
        names = {"angle"} if args[0] == "sawtooth" else {"a1", "b1", "a2", "b2"}
        assert set(out["parameters"]) == names
        for name in names:
            assert out["units"][f"parameters.{name}"] == "rad"
        assert out["units"]["speed"] == "m s-1" and out["units"]["power"] == "W"


def test_sawtooth_wave_speed_is_along_the_axis():
    res = tasks.run("optimize", family="sawtooth", K=10.0, waves=2.0, **CHEAP)
    theta = res["parameters"]["angle"]
    assert res["wave_speed"] == pytest.approx(L / 2.0 * F * np.cos(theta), rel=1e-12)
    assert res["speed_over_wave_speed"] == pytest.approx(res["speed"] / res["wave_speed"])


def test_multistart_is_seeded_keeps_the_best_and_lists_all():
    opts = dict(family="fourier", modes=2, K=10.0, starts=3, seed=4, max_iterations=15, **CHEAP)
    res = tasks.run("optimize", **opts)
    again = tasks.run("optimize", **opts)
    assert len(res["starts"]) == 3
    assert res["starts"] == again["starts"]
    values = [s["objective_value"] for s in res["starts"]]
    assert res["objective_value"] == pytest.approx(max(values), rel=1e-12)
    assert res["starts"][0]["start"] == [0.0, 0.5, 0.0, 0.0]  # the default start first
    other = tasks.run("optimize", **(opts | {"seed": 5}))
    assert other["starts"][1]["start"] != res["starts"][1]["start"]


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"family": "sawtooth", "angle_range": (0.5, 0.2)}, "--angle-range 0.5,0.2 is empty"),
        ({"family": "sawtooth", "angle_range": (0.1, 1.6)}, "--angle-range: HIGH 1.6 is above"),
        ({"family": "sawtooth", "start": (0.1, 1.0)}, "--start needs 1 numbers"),
        ({"family": "sawtooth", "start": (1.5,)}, "--start: angle 1.5 is outside"),
        ({"family": "fourier", "modes": 2, "start": (0, 2.0, 0, 0)}, "--start: b1 2 is outside"),
        ({"family": "sawtooth", "modes": 2}, "--modes does not apply to"),
        ({"family": "sinusoid", "waves": 2.0}, "--waves does not apply to"),
        ({"family": "fourier", "amplitude_range": (0.1, 0.2)}, "--amplitude-range does not"),
    ],
)
def test_infeasible_options_are_refused_in_one_line(options, message):
    with pytest.raises(ParameterError, match=message):
        tasks.run("optimize", **options)
    args = [options["family"]]
    for name, value in options.items():
        if name == "family":
            continue
        args += [
            "--" + name.replace("_", "-"),
            ",".join(f"{v:g}" for v in value) if isinstance(value, tuple) else str(value),
        ]
    printed = CliRunner().invoke(main, ["optimize", *args])
    assert printed.exit_code == 2
    assert len(printed.output.strip().splitlines()) == 1, printed.output


@pytest.mark.parametrize("objective", ["speed", "efficiency"])
@pytest.mark.parametrize(
    ("family", "x"),
    [("sawtooth", np.array([0.45])), ("fourier", COEF), ("sinusoid", np.array([0.12]))],
)
def test_infinite_body_gradients_match_central_differences(family, x, objective):
    """One period of an infinite body: no rotation, and the gradient still exact."""
    medium = ResistiveMedium.from_K(10.0)
    problem = Problem(family, objective, medium, L, F, 33, 32, 1.0, True)
    value, grad, out, _ = problem(x)
    assert out.rotation == 0.0 and not np.any(out.d_rotation)
    assert _gradient_check(lambda p: problem(p)[0], x, grad) < 1e-6
    if family == "sinusoid":  # the same period as a finite body: waves = S(1, r)
        from undulate.theory import sine_arclength_per_wavelength

        x = np.array([x[0], sine_arclength_per_wavelength(x[0])])
    rotating = Problem(family, objective, medium, L, F, 33, 32, 1.0, False)(x)
    assert rotating[2].rotation != 0.0 and abs(rotating[0] - value) > 1e-3 * value
