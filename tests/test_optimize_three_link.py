"""``undulate optimize three-link`` (issue 24 items 2-4): Purcell's swimmer's stroke as a
closed Fourier curve in joint space. Exact shape sensitivities, the solve against the
Gauss-exact link solver, gradients against central differences, an optimum that no
stroke of a brute-force grid of the same family beats, invariance to the body's length
and the period, windings, refusals."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from undulate import classic, tasks
from undulate.errors import ParameterError
from undulate.gaits.swimmers import LinkChain
from undulate.media import ResistiveMedium
from undulate.solver.derivatives import gait_outcomes
from undulate.solver.gait_optimization import Problem
from undulate.solver.gait_optimization import gradient_check as _gradient_check
from undulate.solver.stroke_sensitivities import (
    stroke_windings,
    three_link_batch,
    three_link_names,
    three_link_sensitivities,
    three_link_stroke,
)

L, F = 3.0, 1.0
CHEAP = {"points_per_link": 8, "frames_per_cycle": 48}
X2 = np.array([0.1, 0.6, 0.05, -0.1, -0.08, 0.3, 0.55, 0.07, 0.02])  # N = 2, generic


def test_names_and_stroke():
    assert three_link_names(1) == ("c1", "a1_1", "c2", "a2_1", "b2_1")
    assert len(three_link_names(3)) == 13
    tau = np.array([0.0, 0.25])
    alpha = three_link_stroke([0.1, 0.5, -0.2, 0.0, 0.4], 1, tau)
    assert alpha == pytest.approx(np.array([[0.6, -0.2], [0.1, 0.2]]), abs=1e-15)


def test_shapes_are_the_link_chain_and_their_derivatives_exact():
    t = np.linspace(0.0, 1.0, 9)
    links = (1.0, 0.7, 1.3)
    shapes, dshapes = three_link_sensitivities(X2, 2, links, 4, F, t)
    joints = LinkChain(link_lengths=links).joints(three_link_stroke(X2, 2, t))
    assert np.abs(shapes[:, ::4] - joints).max() < 1e-14
    for j in range(X2.size):
        e = np.zeros(X2.size)
        e[j] = 1e-6
        fd = (
            three_link_sensitivities(X2 + e, 2, links, 4, F, t)[0]
            - three_link_sensitivities(X2 - e, 2, links, 4, F, t)[0]
        ) / 2e-6
        assert np.abs(dshapes[..., j] - fd).max() < 1e-8, j


def test_solve_converges_to_the_gauss_exact_link_solver():
    """Midpoint elements: the torque on a link is quadratic in arclength, so the error
    falls as (points per link)^-2 (and frames^-2)."""
    rho, K = 0.8, 2.0
    ref = np.hypot(*classic.three_link(K=K, stroke="circle", amplitude=(rho,))[1][
        "displacement_per_cycle"
    ])  # fmt: skip
    errors = []
    for n, frames in ((8, 60), (16, 120), (32, 240)):
        t = np.linspace(0.0, 1.0, frames + 1)
        shapes, dshapes = three_link_sensitivities([0, rho, 0, 0, rho], 1, (1, 1, 1), n, F, t)
        out = gait_outcomes(shapes, dshapes[..., :0], ResistiveMedium.from_K(K), t, L)
        errors.append(abs(out.speed - ref) / ref)
    assert errors[1] < 1e-3 and errors[2] < 3e-4
    assert errors[0] / errors[1] > 2.5 and errors[1] / errors[2] > 2.5


@pytest.mark.parametrize("objective", ["distance-per-cycle", "efficiency", "speed"])
@pytest.mark.parametrize("K", [1.5, 40.0])
def test_gradients_match_central_differences(objective, K):
    problem = Problem("three-link", objective, ResistiveMedium.from_K(K), L, F, 6, 40)
    grad = problem(X2)[1]
    assert _gradient_check(lambda p: problem(p)[0], X2, grad) < 1e-6
    assert _gradient_check(lambda p: problem(p)[0], X2, grad * (1 + 1e-5)) > 5e-6


def _grid_n1(bound):
    """Every N = 1 stroke (c1, a1_1, c2, a2_1, b2_1) of a coarse grid inside the joint
    bound (a1_1 >= 0: half a period flips the first harmonics)."""
    fractions = (0.25, 0.5, 0.75, 1.0)
    for c1, c2 in itertools.product(np.linspace(-0.5, 0.5, 5) * bound, repeat=2):
        for f1, f2 in itertools.product(fractions, repeat=2):
            for phase in np.linspace(0.0, 2 * np.pi, 16, endpoint=False):
                r2 = f2 * (bound - abs(c2))
                yield [c1, f1 * (bound - abs(c1)), c2, r2 * np.cos(phase), r2 * np.sin(phase)]


@pytest.mark.parametrize("objective", ["distance-per-cycle", "efficiency"])
def test_n1_optimum_is_stationary_and_unbeaten_by_a_brute_force_grid(objective):
    """6400 ellipses in the joint bound, solved without derivatives: none beats the
    optimum; neither does any neighbour (+-0.02 rad along each coefficient, shrunk back
    into the bound where it left it)."""
    res = tasks.run(
        "optimize", family="three-link", objective=objective, K=2.0, modes=1, **CHEAP
    ).summary
    assert res["converged"] and res["gradient_norm"] < 1e-6
    best = res["objective_value"]
    medium, t = ResistiveMedium.from_K(2.0), np.linspace(0.0, 1.0, 49)

    def values(xs):
        alpha = np.stack([three_link_stroke(x, 1, t) for x in xs])
        dist, eta, _ = three_link_batch(alpha, (1 / 3, 1 / 3, 1 / 3), 8, medium, t, 1.0)
        return eta if objective == "efficiency" else dist

    grid = values(list(_grid_n1(1.0)))
    assert grid.size == 6400 and grid.max() <= best * (1 + 1e-9)
    assert grid.max() > 0.9 * best  # the grid is not trivially poor
    x = np.array(list(res["parameters"].values()))
    near = []  # each coefficient moved by +-0.02 rad, the stroke shrunk back into the bound
    for j, step in itertools.product(range(5), (-0.02, 0.02)):
        y = x.copy()
        y[j] += step
        reach = np.abs(three_link_stroke(y, 1, np.linspace(0, 1, 4096))).max()
        near.append(y * min(1.0, 1.0 / reach))
    assert values(near).max() <= best * (1 + 1e-9)


def test_optimum_is_invariant_to_length_and_period():
    base = tasks.run("optimize", family="three-link", K=2.0, modes=1, **CHEAP).summary
    for length, frequency in ((3e-3, 1.0), (1e-3, 7.0)):
        other = tasks.run(
            "optimize",
            family="three-link",
            K=2.0,
            modes=1,
            length=length,
            frequency=frequency,
            **CHEAP,
        ).summary
        assert other["objective_value"] == pytest.approx(base["objective_value"], rel=1e-6)
        for name, v in base["parameters"].items():
            assert other["parameters"][name] == pytest.approx(v, abs=1e-5)


def test_windings_and_the_distance_optimum_winds_once():
    assert stroke_windings([0, 1, 0, 0, 1], 1) == 1
    assert stroke_windings([0, -1, 0, 0, 1], 1) == -1
    double = np.zeros(9)
    double[2], double[8] = 0.5, 0.5  # a1_2 cos 4 pi t, b2_2 sin 4 pi t
    assert stroke_windings(double, 2) == 2
    res = tasks.run(
        "optimize", family="three-link", objective="distance-per-cycle", K=2.0, modes=2,
        starts=2, seed=1, **CHEAP,
    ).summary  # fmt: skip
    assert abs(res["windings"]) == 1
    assert res["max_joint_angle"] < 1.0 + 5e-3


def test_refusals_in_one_line():
    for options, words in (
        ({"joint_bound": 3.2}, "joint"),
        ({"start": [0.9, 0.9, 0.0, 0.0, 0.5], "modes": 1}, "--start"),
        ({"points": 33}, "--points"),
        ({"infinite": True}, "--infinite"),
    ):
        with pytest.raises(ParameterError) as err:
            tasks.run("optimize", family="three-link", **options)
        assert words in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("family", ["three-link", "sawtooth"])
def test_plot_and_out(tmp_path, family):
    import xarray as xr

    cheap = {**CHEAP, "modes": 1} if family == "three-link" else {"points": 17}
    res = tasks.run(
        "optimize", family=family, K=2.0, plot=tmp_path / "o.png", out=tmp_path / "o.nc", **cheap
    ).summary
    assert (tmp_path / "o.png").stat().st_size > 1000
    ds = xr.open_dataset(tmp_path / "o.nc", engine="h5netcdf")
    for name in ds.data_vars:
        assert ds[name].attrs.get("units"), name
    assert ds.attrs["objective_value"] == pytest.approx(res["objective_value"])
    # the run is the optimum's: its distance over the cycle is the objective's
    lab = ds["centroid"].values
    if family == "three-link":
        assert ds["joint_angle"].shape == (49, 2)
        dist = np.hypot(*(ds["lab_points"].values[-1].mean(0) - ds["lab_points"].values[0].mean(0)))
        assert dist / 1e-3 == pytest.approx(res["distance_per_cycle"], rel=1e-9)
    assert np.isfinite(lab).all()
    with pytest.raises(ParameterError, match="--out"):
        tasks.run("optimize", family="sawtooth", infinite=True, out=tmp_path / "x.nc")
