"""``undulate optimize three-sphere`` (issue 24 item 2): Najafi & Golestanian's swimmer,
its arm lengths a closed Fourier curve. The solve against the stroke runner of
:mod:`undulate.classic` and Golestanian & Ajdari's leading order, complex-step gradients
against central differences, an optimum unbeaten by a brute-force grid, invariance to the
length, period and viscosity, refusals, --out."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from undulate import classic, tasks, theory
from undulate.errors import ParameterError
from undulate.media import ResistiveMedium
from undulate.solver.gait_optimization import Problem
from undulate.solver.gait_optimization import gradient_check as _gradient_check
from undulate.solver.stroke_sensitivities import three_sphere_batch, three_sphere_outcomes

X2 = np.array([1.1, 0.15, 0.02, -0.03, 0.9, -0.05, 0.12, 0.04, 0.01])  # N = 2, generic


def test_solve_is_the_stroke_runners_and_golestanian_ajdaris_at_small_amplitude():
    _, s = classic.three_sphere(
        radius=0.05, arms=(1.0, 1.0), amplitudes=(0.1, 0.1), phase=np.pi / 2
    )
    # l1 = 1 + 0.1 cos(2 pi t + pi/2) is l1 = 1 + 0.1 cos 2 pi t a quarter cycle later
    out = three_sphere_outcomes([1.0, 0.1, 1.0, 0.0, 0.1], 1, 1.0, 0.05, 1.0, 1.0, 32)
    assert out.displacement[0] == pytest.approx(s["displacement_per_cycle"][0], rel=1e-6)
    assert out.power == pytest.approx(s["dissipation_per_cycle"], rel=1e-4)
    # spectral in the frames: 16 already gives 32's answer
    coarse = three_sphere_outcomes([1.0, 0.1, 1.0, 0.0, 0.1], 1, 1.0, 0.05, 1.0, 1.0, 16)
    assert coarse.displacement[0] == pytest.approx(out.displacement[0], rel=1e-12)
    small = three_sphere_outcomes([1.0, 0.01, 1.0, 0.0, 0.01], 1, 1.0, 0.01, 1.0, 1.0, 32)
    lead = theory.three_sphere_velocity(0.01, (1.0, 1.0), (0.01, 0.01), 2 * np.pi, np.pi / 2)
    assert small.displacement[0] == pytest.approx(lead, rel=0.02)


@pytest.mark.parametrize("objective", ["distance-per-cycle", "efficiency", "speed"])
def test_gradients_match_central_differences(objective):
    problem = Problem("three-sphere", objective, ResistiveMedium.from_K(2.0), 1e-3, 1.0, 0, 40)
    grad = problem(X2)[1]
    assert _gradient_check(lambda p: problem(p)[0], X2, grad) < 1e-6
    assert _gradient_check(lambda p: problem(p)[0], X2, grad * (1 + 1e-5)) > 5e-6


def _grid_n1(lo, hi):
    """N = 1 strokes (c1, a1_1, c2, a2_1, b2_1) of a coarse grid inside the arm range."""
    for c1, c2 in itertools.product(np.linspace(lo, hi, 7)[1:-1], repeat=2):
        r1max, r2max = min(c1 - lo, hi - c1), min(c2 - lo, hi - c2)
        for f1, f2 in itertools.product((0.25, 0.5, 0.75, 1.0), repeat=2):
            for phase in np.linspace(0.0, 2 * np.pi, 16, endpoint=False):
                r2 = f2 * r2max
                yield [c1, f1 * r1max, c2, r2 * np.cos(phase), r2 * np.sin(phase)]


@pytest.mark.parametrize("objective", ["distance-per-cycle", "efficiency"])
def test_n1_optimum_is_stationary_and_unbeaten_by_a_brute_force_grid(objective):
    res = tasks.run("optimize", family="three-sphere", objective=objective, modes=1).summary
    assert res["converged"] and res["gradient_norm"] < 1e-6 and abs(res["windings"]) == 1
    best = res["objective_value"]
    grid = np.array(list(_grid_n1(0.5, 1.5)))
    dist, eta = three_sphere_batch(grid, 1, 1.0, 0.05, 1e-3, 1.0, 60)
    values = eta if objective == "efficiency" else dist
    assert len(values) == 6400 and values.max() <= best * (1 + 1e-9)
    assert values.max() > 0.8 * best
    if objective == "distance-per-cycle":  # Golestanian & Ajdari: the arms pi/2 apart
        p = res["parameters"]
        assert abs(np.arctan2(p["b2_1"], p["a2_1"])) == pytest.approx(np.pi / 2, abs=0.1)


def test_optimum_is_invariant_to_length_period_and_viscosity():
    base = tasks.run("optimize", family="three-sphere", modes=1).summary
    for change in ({"length": 3e-3}, {"frequency": 7.0}, {"viscosity": 0.5}):
        other = tasks.run("optimize", family="three-sphere", modes=1, **change).summary
        assert other["objective_value"] == pytest.approx(base["objective_value"], rel=1e-6)
        for name, v in base["parameters"].items():
            assert other["parameters"][name] == pytest.approx(v, abs=1e-5)


def test_refusals_and_out(tmp_path):
    import xarray as xr

    for options, words in (
        ({"arm_range": (0.09, 1.0)}, "overlap"),
        ({"arm_range": (1.0, 0.9)}, "empty"),
        ({"start": [1.0, 0.9, 1.0, 0.0, 0.1], "modes": 1}, "--start"),
        ({"joint_bound": 0.5}, "--joint-bound"),
        ({"K": 10.0}, "--K"),
    ):
        with pytest.raises(ParameterError) as err:
            tasks.run("optimize", family="three-sphere", **options)
        assert words in str(err.value) and "\n" not in str(err.value)
    res = tasks.run(
        "optimize", family="three-sphere", modes=1, out=tmp_path / "s.nc",
        plot=tmp_path / "s.png",
    ).summary  # fmt: skip
    ds = xr.open_dataset(tmp_path / "s.nc", engine="h5netcdf")
    assert all(ds[v].attrs.get("units") for v in ds.data_vars)
    moved = ds["sphere_x"].values[-1, 1] - ds["sphere_x"].values[0, 1]
    assert abs(moved) / 1e-3 == pytest.approx(res["distance_per_cycle"], rel=1e-3)
    assert (tmp_path / "s.png").stat().st_size > 1000
