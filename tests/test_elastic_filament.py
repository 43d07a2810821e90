"""The planar elastic filament (undulate.elastic) against the closed-form small-amplitude
beat of undulate.theory (Machin 1958; Wiggins & Goldstein 1998), and its own identities:
energy balance, convergence, symmetry, an unforced filament at rest."""

from __future__ import annotations

import numpy as np
import pytest

from undulate import theory
from undulate.elastic import ElasticFilament
from undulate.elastic.filament import phase_lag

L, A, C_PERP, C_PAR = 1e-5, 1e-21, 2e-3, 1e-3  # a 10 um filament in water-like drag


def frequency(sp: float) -> float:
    """f (Hz) giving sperm number sp for the filament above."""
    return sp**4 * A / (C_PERP * L**4) / (2 * np.pi)


def beat(drive, sp, amplitude, segments=64, steps=400, periods=10, c_par=C_PAR):
    filament = ElasticFilament(
        L,
        A,
        c_par,
        C_PERP,
        drive=drive,
        amplitude=amplitude,
        frequency=frequency(sp),
        segments=segments,
    )
    return filament, filament.beat(periods=periods, steps_per_period=steps)


def small(drive):
    """A small amplitude: theta0 (rad) or a (m)."""
    return 1e-3 if drive == "angle" else 1e-3 * L


# --- the closed form ---------------------------------------------------------------


@pytest.mark.parametrize("drive", theory.FILAMENT_DRIVES)
@pytest.mark.parametrize("sp", [0.7, 2.0, 5.0, 15.0])
def test_closed_form_solves_the_hyperdiffusion_problem(drive, sp):
    """Y'''' = -i Sp^4 Y inside; the drive and the free end's conditions at the ends."""
    xi = np.linspace(0, 1, 7)
    y = theory.filament_linear_shape(xi, sp, drive)
    y4 = theory.filament_linear_shape(xi, sp, drive, derivative=4)
    assert np.allclose(y4, -1j * sp**4 * y, atol=1e-9 * sp**4)
    d = [theory.filament_linear_shape(0.0, sp, drive, j) for j in range(4)]
    e = [theory.filament_linear_shape(1.0, sp, drive, j) for j in range(4)]
    if drive == "angle":
        assert abs(d[0]) < 1e-12 and abs(d[1] + 1j) < 1e-12
    else:
        assert abs(d[0] + 1j) < 1e-12 and abs(d[2]) < 1e-9 * sp**2
    assert abs(e[2]) < 1e-9 * sp**2 and abs(e[3]) < 1e-9 * sp**3


@pytest.mark.parametrize("drive", theory.FILAMENT_DRIVES)
@pytest.mark.parametrize("sp", [0.7, 2.0, 5.0, 15.0])
def test_thrust_integral_equals_its_boundary_form(drive, sp):
    """int <y_t y_x> dx = (A / c_perp) <y_xxx y_x - y_xx^2 / 2> at x = 0: the closed-form
    integral against the boundary value, two different expressions."""
    d1, d2, d3 = (theory.filament_linear_shape(0.0, sp, drive, j) for j in (1, 2, 3))
    boundary = -(0.5 * (d3 * np.conj(d1)).real - 0.25 * abs(d2) ** 2)
    phi = theory.filament_linear_thrust_coefficient(sp, drive)
    assert phi == pytest.approx(boundary, rel=1e-9)
    assert phi > 0  # pushes fluid towards the free end: thrust towards the driven end


def test_thrust_has_a_maximum_in_sperm_number():
    """At fixed frequency and stiffness the thrust rises from zero, peaks, and settles to
    the semi-infinite filament's value (numerically (2 - sqrt 2) / 4 and 1 / (4 sqrt 2))."""
    sp_angle, top_angle = theory.filament_thrust_optimum("angle")
    sp_trans, top_trans = theory.filament_thrust_optimum("transverse")
    assert 2.0 < sp_angle < 2.4 and 3.9 < sp_trans < 4.3
    far_angle = theory.filament_thrust_at_fixed_frequency(40.0, "angle")
    far_trans = theory.filament_thrust_at_fixed_frequency(40.0, "transverse")
    assert far_angle == pytest.approx((2 - np.sqrt(2)) / 4, rel=1e-6)
    assert far_trans == pytest.approx(1 / (4 * np.sqrt(2)), rel=1e-6)
    assert top_angle > 1.5 * far_angle and top_trans > 1.1 * far_trans
    assert theory.filament_thrust_at_fixed_frequency(0.5, "angle") < 1e-3


# --- the nonlinear filament against it ------------------------------------------------


@pytest.mark.parametrize("drive", theory.FILAMENT_DRIVES)
@pytest.mark.parametrize("sp", [1.0, 2.0, 4.0, 8.0])
def test_small_amplitude_thrust_is_the_linear_theory(drive, sp):
    _, b = beat(drive, sp, small(drive), segments=96)
    expected = theory.filament_linear_thrust(
        L, A, C_PAR, C_PERP, frequency(sp), drive, small(drive)
    )
    assert b.thrust == pytest.approx(expected, rel=5e-3)
    assert b.counters["failed_steps"] == 0


@pytest.mark.parametrize("drive", theory.FILAMENT_DRIVES)
@pytest.mark.parametrize("sp", [2.0, 8.0])
def test_envelope_and_phase_lag_are_the_linear_theory(drive, sp):
    """The complex beat of every node against ``amplitude L eta(s / L)``: the envelope and
    the phase lag along the filament (the wave runs from the driven end)."""
    f, b = beat(drive, sp, small(drive), segments=96)
    scale = small(drive) * (L if drive == "angle" else 1.0)
    expected = scale * theory.filament_linear_shape(f.arclength / L, sp, drive)
    error = np.abs(b.amplitude - expected).max() / np.abs(expected).max()
    assert error < 3e-3
    lag, expected_lag = b.phase_lag, phase_lag(expected)
    assert abs(lag[0]) < 1e-3 and lag[-1] > 0.5  # the free end lags the driven end
    moving = np.abs(expected) > 0.05 * np.abs(expected).max()
    assert np.abs(lag - expected_lag)[moving].max() < 1e-2


@pytest.mark.parametrize("drive", theory.FILAMENT_DRIVES)
def test_thrust_grows_as_the_amplitude_squared(drive):
    """T / amplitude^2 tends to the linear value, with a correction of order amplitude^2."""
    sp = 4.0
    amps = np.array([0.05, 0.1, 0.2]) if drive == "angle" else np.array([0.02, 0.04, 0.08]) * L
    lin = theory.filament_linear_thrust(L, A, C_PAR, C_PERP, frequency(sp), drive, 1.0)
    ratio = np.array([beat(drive, sp, a, segments=48)[1].thrust / a**2 for a in amps]) / lin
    assert abs(ratio[0] - 1) < 0.01
    # the correction quadruples per doubling (differences cancel the discretisation error)
    assert (ratio[2] - ratio[1]) / (ratio[1] - ratio[0]) == pytest.approx(4.0, rel=0.15)


@pytest.mark.parametrize("drive", theory.FILAMENT_DRIVES)
def test_isotropic_drag_gives_no_mean_thrust(drive):
    """With c_par = c_perp the fluid force is -c d/dt (sum w r): its mean over a period of
    a periodic beat vanishes, at any amplitude."""
    amp = 0.5 if drive == "angle" else 0.3 * L
    # the transverse drive's rigid rotation about the pin is marginal: its transient (a
    # mean angle of 1e-3 after 12 periods, 3e-4 after 48) decays slowly
    periods = 12 if drive == "angle" else 24
    _, iso = beat(drive, 3.0, amp, segments=32, c_par=C_PERP, periods=periods)
    _, aniso = beat(drive, 3.0, amp, segments=32, periods=12)
    assert abs(iso.thrust) < 3e-5 * abs(aniso.thrust)  # measured 2e-6 and 1e-5
    assert aniso.thrust > 0


def test_an_unforced_straight_filament_stays_straight():
    f, b = beat("angle", 4.0, 0.0, segments=32, periods=2)
    assert np.abs(b.frames[..., 1]).max() == 0.0
    assert np.allclose(b.frames[..., 0], f.arclength, atol=1e-15 * L)
    assert b.thrust == 0.0 and b.power == 0.0


def test_a_bent_filament_relaxes_and_loses_energy():
    """Drive, then stop: the free beat decays to straight (the energy E = sum of the
    bending terms falls every step)."""
    f = ElasticFilament(L, A, C_PAR, C_PERP, drive="angle", amplitude=0.5, frequency=frequency(3))
    dt = 1 / (400 * f.frequency)
    f.step(dt, 100)  # a quarter period: bent
    f.amplitude = 0.0  # clamp held straight from now on
    energies = []
    for _ in range(40):
        f.step(dt, 50)
        r = f.positions
        h = L / f.segments
        d2 = r[2:] - 2 * r[1:-1] + r[:-2]
        clamp = r[1] - r[0] - np.array([h, 0.0])
        energies.append(A / (2 * h**3) * (d2**2).sum() + A / h**3 * (clamp**2).sum())
    assert np.all(np.diff(energies) < 0)
    assert energies[-1] < 1e-3 * energies[0]


def test_the_mirror_beat_has_the_same_thrust():
    """Reflection y -> -y (amplitude -> -amplitude) mirrors the shapes and keeps the thrust."""
    _, up = beat("transverse", 3.0, 0.2 * L, segments=32, periods=3)
    _, down = beat("transverse", 3.0, -0.2 * L, segments=32, periods=3)
    assert np.allclose(down.frames[..., 1], -up.frames[..., 1], atol=1e-12 * L)
    assert down.thrust == pytest.approx(up.thrust, rel=1e-10)


# --- the integrator ------------------------------------------------------------------


@pytest.mark.parametrize("drive", theory.FILAMENT_DRIVES)
def test_power_in_equals_dissipation_to_second_order(drive):
    """<P_in> = <D> over a period, to the step's order: the mismatch falls ~4x per halving."""
    amp = 0.3 if drive == "angle" else 0.2 * L
    mismatch = []
    for steps in (100, 200, 400):
        _, b = beat(drive, 3.0, amp, segments=32, steps=steps, periods=6)
        mismatch.append(abs(b.power / b.dissipation - 1))
    assert mismatch[-1] < 3e-4
    assert mismatch[0] / mismatch[1] > 3 and mismatch[1] / mismatch[2] > 3


@pytest.mark.parametrize("drive", theory.FILAMENT_DRIVES)
def test_convergence_in_segments_and_time_step(drive):
    """Second order in h = L / N (against the linear theory at small amplitude, Sp = 8,
    where the beat is shortest) and in dt (successive differences)."""
    target = theory.filament_linear_thrust(L, A, C_PAR, C_PERP, frequency(8), drive, small(drive))
    err = [
        abs(beat(drive, 8, small(drive), segments=n, steps=400)[1].thrust / target - 1)
        for n in (16, 32, 64)
    ]
    assert err[0] / err[1] > 3 and err[1] / err[2] > 3
    thrusts = [
        beat(drive, 4, 0.2 if drive == "angle" else 0.1 * L, segments=24, steps=s, periods=6)[
            1
        ].thrust
        for s in (50, 100, 200)
    ]
    assert abs(thrusts[0] - thrusts[1]) / abs(thrusts[1] - thrusts[2]) > 3


def test_large_amplitude_keeps_the_length_and_converges():
    _, b = beat("angle", 4.0, 1.0, segments=48, periods=4)
    c = b.counters
    assert c["failed_steps"] == 0 and c["length_error_max"] < 1e-10
    assert 1 <= c["newton_iterations_mean"] <= c["newton_iterations_max"] <= 8
    seg = np.linalg.norm(np.diff(b.frames, axis=1), axis=-1)
    assert np.allclose(seg, L / 48, rtol=1e-9)


# --- the command ---------------------------------------------------------------------


def test_filament_command_json_contract():
    """``undulate filament --json``: the keys, a unit for every number, the same numbers
    from Python, and the small-amplitude thrust beside the theory's."""
    import json

    from click.testing import CliRunner

    from undulate import tasks
    from undulate.cli import main
    from undulate.summary import missing_units

    args = ["--amplitude", "1e-3", "--segments", "64", "--periods", "6", "--frequency", "10"]
    printed = CliRunner().invoke(main, ["filament", *args, "--json"])
    assert printed.exit_code == 0, printed.output
    out = json.loads(printed.stdout)
    keys = {"thrust", "theory_thrust", "sperm_number", "power", "amplitude_envelope"}
    assert keys | {"wave_direction", "counters", "warnings", "phase_lag"} <= out.keys()
    assert "efficiency" not in out  # a tethered filament does no useful work
    assert missing_units(out) == []
    assert out["thrust"] == pytest.approx(out["theory_thrust"], rel=2e-2)
    assert out["wave_direction"] == "driven-to-free" and out["warnings"] == []
    assert out["counters"]["failed_steps"] == 0
    ours = tasks.run("filament", amplitude=1e-3, segments=64, periods=6, frequency=10)
    assert ours.summary == out


@pytest.mark.parametrize(
    "args, message",
    [
        (["--amplitude", "2"], "above 1.5"),
        (["--drive", "transverse", "--amplitude", "1e-3"], "above --length"),
        (["--segments", "4"], "--segments"),
    ],
)
def test_filament_command_refuses_in_one_line(args, message):
    from click.testing import CliRunner

    from undulate.cli import main

    result = CliRunner().invoke(main, ["filament", *args])
    assert result.exit_code == 2 and message in result.output
    assert len([ln for ln in result.output.splitlines() if ln.strip()]) == 1


# --- the internal moment wave: free swimmers, a head, a pin ----------------------------

M0 = 2e-3 * np.pi * A / L  # slope about 1e-3: the linear limit
HEAD = 0.3 * C_PERP * L  # a head's drag zeta (N s/m)


def wave(sp, moment=M0, segments=64, steps=400, periods=10, c_par=C_PAR, **kw):
    filament = ElasticFilament(
        L,
        A,
        c_par,
        C_PERP,
        drive="moment-wave",
        amplitude=moment,
        frequency=frequency(sp),
        segments=segments,
        **kw,
    )
    return filament, filament.beat(periods=periods, steps_per_period=steps)


def test_moment_wave_closed_form_solves_its_problem():
    """eta'''' = -i Sp^4 eta - i q^2 e^{-i q xi}; M = 0 at both ends, no shear force at
    the tail, the head's drag against the shear force at xi = 0 (or eta(0) = 0 pinned)."""
    sp, waves, head = 4.0, 1.3, 0.4
    q = 2 * np.pi * waves
    xi = np.linspace(0, 1, 9)
    for tethered in (False, True):
        h = 0.0 if tethered else head

        def eta(x, j, h=h, tethered=tethered):
            return theory.filament_moment_wave_shape(x, sp, waves, h, tethered, j)

        residual = eta(xi, 4) + 1j * sp**4 * eta(xi, 0) + 1j * q**2 * np.exp(-1j * q * xi)
        assert np.abs(residual).max() < 1e-9 * sp**4
        assert abs(eta(0.0, 2) - 1j) < 1e-9 and abs(eta(1.0, 2) - 1j * np.exp(-1j * q)) < 1e-9
        assert abs(eta(1.0, 3) - q * np.exp(-1j * q)) < 1e-9 * q**3
        if tethered:
            assert abs(eta(0.0, 0)) < 1e-12
        else:
            assert abs(eta(0.0, 3) + 1j * head * sp**4 * eta(0.0, 0) - q) < 1e-9 * sp**4


@pytest.mark.parametrize("sp", [2.0, 6.0])
@pytest.mark.parametrize(
    "kw",
    [{}, {"head_drag": HEAD}, {"waves": 0.0, "head_drag": HEAD}],
    ids=["free", "head", "standing-head"],
)
def test_moment_wave_speed_is_the_second_order_theory(sp, kw):
    """The free swimmer's speed at small amplitude against ``T / (c_par L + zeta)`` of
    the closed-form free beat (a standing moment with a head swims too: its beat is not
    reciprocal, the phase varies along the body)."""
    _, b = wave(sp, **kw)
    expected = theory.filament_moment_wave_speed(
        L, A, C_PAR, C_PERP, frequency(sp), M0, kw.get("waves", 1.0), kw.get("head_drag", 0.0)
    )
    assert b.speed == pytest.approx(expected, rel=3e-3)
    assert abs(b.lateral_speed) < 1e-6 * abs(b.speed) and abs(b.rotation) < 1e-9
    beat_force = C_PERP * L * 2 * np.pi * frequency(sp) * b.envelope.max()
    assert abs(b.thrust) < 1e-6 * beat_force  # force-free to Newton's tolerance
    assert b.counters["failed_steps"] == 0


@pytest.mark.parametrize("waves", [1.0, 0.5])
def test_tethered_moment_wave_thrust_is_the_theory(waves):
    sp = 4.0
    _, b = wave(sp, tethered=True, waves=waves)
    expected = theory.filament_moment_wave_thrust(
        L, A, C_PAR, C_PERP, frequency(sp), M0, waves, tethered=True
    )
    assert b.thrust == pytest.approx(expected, rel=3e-3) and b.speed == 0.0
    tip = np.abs(b.frames[:, 0]).max()
    assert tip < 1e-20 * L  # the pin holds (to round-off of the Newton update)


def test_moment_wave_envelope_is_the_theory():
    f, b = wave(5.0, head_drag=HEAD)
    expected = M0 * L**2 / A * theory.filament_moment_wave_shape(f.arclength / L, 5.0, 1.0, 0.3)
    assert np.abs(np.abs(b.amplitude) - np.abs(expected)).max() < 3e-3 * np.abs(expected).max()


@pytest.mark.parametrize("kw", [{}, {"head_drag": HEAD}, {"tethered": True}])
def test_motor_power_equals_dissipation_to_second_order(kw):
    mismatch = []
    for steps in (100, 200, 400):
        _, b = wave(4.0, moment=0.5 * A / L * 2 * np.pi, segments=32, steps=steps, periods=6, **kw)
        mismatch.append(abs(b.power / b.dissipation - 1))
    assert mismatch[-1] < 3e-4
    assert mismatch[0] / mismatch[1] > 3 and mismatch[1] / mismatch[2] > 3


def test_a_standing_moment_on_a_free_filament_swims_nothing():
    """A standing moment ``-m0 sin(omega t)`` (k = 0) on a free filament with no head:
    mirror-symmetric about its middle at every instant (no axial motion, no turn) and
    mirrored in y every half period, so no net motion at all, at large amplitude too;
    the same filament under a travelling wave swims."""
    m0 = 3 * A / L
    _, standing = wave(4.0, moment=m0, segments=32, waves=0.0)
    _, travelling = wave(4.0, moment=m0, segments=32)
    scale = abs(travelling.speed)
    assert scale > 1e-3 * L * frequency(4.0)
    assert abs(standing.speed) < 1e-9 * scale and abs(standing.lateral_speed) < 1e-6 * scale
    assert abs(standing.rotation) < 1e-12
    assert np.abs(standing.frames).max() > 0.1 * L  # it did bend


def test_isotropic_drag_with_a_head_holds_the_weighted_centroid():
    """c_par = c_perp: the fluid force on filament and head is ``-d/dt sum W_i r_i``
    (W_i = c w_i, plus zeta at the head), zero for a free swimmer: that point never
    moves, at any amplitude, step by step; the swimmer makes no headway."""
    f, b = wave(4.0, moment=3 * A / L, segments=32, c_par=C_PERP, head_drag=HEAD, periods=4)
    centroids = np.array([f.centroid(r) for r in b.frames])
    assert np.abs(centroids - f.centroid(f.arclength[:, None] * [1.0, 0.0])).max() < 1e-13 * L
    assert abs(b.speed) < 1e-12 * L * frequency(4.0)
    assert np.abs(b.frames[..., 1]).max() > 0.05 * L


def test_moment_wave_is_rigid_motion_and_reflection_invariant():
    """Rotated and shifted, the filament's steps are the rotated and shifted steps;
    m0 -> -m0 mirrors them in y."""
    make = {"drive": "moment-wave", "amplitude": 3 * A / L, "frequency": frequency(4.0)}
    make["segments"] = 24
    a = ElasticFilament(L, A, C_PAR, C_PERP, head_drag=HEAD, **make)
    b = ElasticFilament(L, A, C_PAR, C_PERP, head_drag=HEAD, **make)
    angle, shift = 0.7, np.array([3e-6, -2e-6])
    rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    b.positions = a.positions @ rot.T + shift
    b.previous = b.positions.copy()
    dt = 1 / (200 * a.frequency)
    a.step(dt, 300)
    b.step(dt, 300)
    assert np.abs(a.positions @ rot.T + shift - b.positions).max() < 1e-10 * L
    mirror = ElasticFilament(
        L, A, C_PAR, C_PERP, head_drag=HEAD, **{**make, "amplitude": -3 * A / L}
    )
    mirror.step(dt, 300)
    assert np.abs(mirror.positions - a.positions * [1, -1]).max() < 1e-12 * L


def test_moment_wave_converges_in_segments():
    """The tethered and head-on beats against the closed form, N = 16, 32, 64: second order."""
    for kw in ({"tethered": True}, {"head_drag": HEAD}):
        target = (
            theory.filament_moment_wave_thrust(
                L, A, C_PAR, C_PERP, frequency(6), M0, 1.0, tethered=True
            )
            if kw.get("tethered")
            else theory.filament_moment_wave_speed(L, A, C_PAR, C_PERP, frequency(6), M0, 1.0, HEAD)
        )
        got = [wave(6.0, segments=n, steps=800, **kw)[1] for n in (16, 32, 64)]
        value = [g.thrust if kw.get("tethered") else g.speed for g in got]
        err = [abs(v / target - 1) for v in value]
        assert err[0] / err[1] > 3 and err[1] / err[2] > 2.5, err


def test_filament_command_moment_wave_swimmer_and_out(tmp_path):
    """``--drive moment-wave --head-radius``: speed beside the theory, efficiency, no
    thrust (force-free); ``--out`` writes the period's shapes with CF units."""
    import json

    import xarray as xr
    from click.testing import CliRunner

    from undulate.cli import main
    from undulate.summary import missing_units

    path = tmp_path / "beat.nc"
    args = ["--drive", "moment-wave", "--amplitude", "1e-19", "--head-radius", "1e-6"]
    args += ["--segments", "48", "--periods", "6", "--frequency", "10", "--out", str(path)]
    printed = CliRunner().invoke(main, ["filament", *args, "--json"])
    assert printed.exit_code == 0, printed.output
    out = json.loads(printed.stdout)
    assert "thrust" not in out and missing_units(out) == [] and out["warnings"] == []
    assert out["speed"] == pytest.approx(out["theory_speed"], rel=1e-2) and out["speed"] > 0
    assert 0 < out["efficiency"] < 1 and out["tethered"] is False
    ds = xr.open_dataset(path)
    assert ds["x"].dims == ("time", "s") and ds.sizes["s"] == 49 and ds.sizes["time"] == 400
    assert all("units" in ds[v].attrs for v in [*ds.data_vars, *ds.coords])
    seg = np.hypot(np.diff(ds["x"].values, axis=1), np.diff(ds["y"].values, axis=1))
    assert np.allclose(seg, out["length"] / 48, rtol=1e-9)
    ds.close()


@pytest.mark.parametrize(
    "args, message",
    [
        (["--waves", "2"], "--waves"),
        (["--drive", "moment-wave", "--tethered", "--head-radius", "1e-6"], "--head-radius"),
        (["--drive", "moment-wave", "--amplitude", "1"], "above 20 A / L"),
    ],
)
def test_filament_moment_wave_refusals(args, message):
    from click.testing import CliRunner

    from undulate.cli import main

    result = CliRunner().invoke(main, ["filament", *args])
    assert result.exit_code == 2 and message in result.output, result.output
    assert len([ln for ln in result.output.splitlines() if ln.strip()]) == 1


# --- the magnetic drive: a magnetised filament in an oscillating field ----------------

B_X = 0.01  # T, along the rest axis
MN = 4.0  # magnetoelastic number M B_x L^2 / A
MOMENT = MN * A / (B_X * L**2)  # A m
B_Y = 0.01 * B_X  # slope about 1e-3: the linear limit


def magnetic(sp, field=B_Y, magnet="permanent", segments=64, steps=400, periods=10, **kw):
    strength = MOMENT if magnet == "permanent" else MOMENT / B_X  # chi B_x = M
    filament = ElasticFilament(
        L,
        A,
        kw.pop("c_par", C_PAR),
        C_PERP,
        drive="magnetic",
        amplitude=field,
        frequency=frequency(sp),
        segments=segments,
        magnet=magnet,
        magnetization=strength,
        static_field=kw.pop("static_field", B_X),
        **kw,
    )
    return filament, filament.beat(periods=periods, steps_per_period=steps)


def test_magnetic_closed_form_solves_its_problem():
    """eta'''' - Mn eta'' + i Sp^4 eta = 0; no moment at either end; the field's end
    force against the shear force and the tension's share at xi = 1 and, with the head's
    drag, at xi = 0 (or eta(0) = 0 pinned)."""
    sp, mn, head = 4.0, 3.0, 0.4
    xi = np.linspace(0, 1, 9)
    for tethered in (False, True):
        h = 0.0 if tethered else head

        def eta(x, j, h=h, tethered=tethered):
            return theory.filament_magnetic_shape(x, sp, mn, h, tethered, j)

        residual = eta(xi, 4) - mn * eta(xi, 2) + 1j * sp**4 * eta(xi, 0)
        assert np.abs(residual).max() < 1e-9 * sp**4
        assert abs(eta(0.0, 2)) < 1e-9 and abs(eta(1.0, 2)) < 1e-9
        assert abs(eta(1.0, 3) - mn * eta(1.0, 1) - 1j) < 1e-9 * sp**3
        if tethered:
            assert abs(eta(0.0, 0)) < 1e-12
        else:
            shear = eta(0.0, 3) - mn * eta(0.0, 1) + 1j * head * sp**4 * eta(0.0, 0)
            assert abs(shear - 1j) < 1e-9 * sp**4


@pytest.mark.parametrize("sp", [2.0, 6.0])
@pytest.mark.parametrize("magnet", ["permanent", "induced"])
def test_magnetic_swimmer_speed_is_the_second_order_theory(sp, magnet):
    """With a head, the field's beat swims at ``T / (c_par L + zeta)`` of the closed-form
    beat (an induced chain as a permanent one of M = chi B_x), free end first. The
    field aligns the filament in about ``Sp^4 / (24 pi Mn)`` periods (4 at Sp = 6): the
    run is long enough for that transient to die out."""
    _, b = magnetic(sp, magnet=magnet, head_drag=HEAD, periods=40)
    expected = theory.filament_magnetic_speed(
        L, A, C_PAR, C_PERP, frequency(sp), MOMENT, B_X, B_Y, HEAD
    )
    assert expected < 0  # free end first, as Dreyfus et al.'s swimmer
    assert b.speed == pytest.approx(expected, rel=3e-3)
    assert abs(b.lateral_speed) < 1e-5 * abs(b.speed)
    assert b.counters["failed_steps"] == 0


def test_pinned_magnetic_filament_thrust_is_the_theory():
    _, b = magnetic(4.0, tethered=True)
    expected = theory.filament_magnetic_thrust(
        L, A, C_PAR, C_PERP, frequency(4.0), MOMENT, B_X, B_Y, tethered=True
    )
    assert b.thrust == pytest.approx(expected, rel=3e-3) and b.speed == 0.0


def test_magnetic_envelope_is_the_theory():
    f, b = magnetic(5.0, head_drag=HEAD)
    shape = theory.filament_magnetic_shape(f.arclength / L, 5.0, MN, HEAD / (C_PERP * L))
    expected = MOMENT * B_Y * L**3 / A * shape
    assert np.abs(np.abs(b.amplitude) - np.abs(expected)).max() < 3e-3 * np.abs(expected).max()


def test_a_headless_magnetic_filament_cannot_swim():
    """A uniform field on a uniform filament with no head: the problem is symmetric
    under s -> L - s (with y -> -y), so no mean motion, at large amplitude too; with a
    head the same field swims."""
    _, bare = magnetic(4.0, field=0.5 * B_X, segments=32)
    _, headed = magnetic(4.0, field=0.5 * B_X, segments=32, head_drag=HEAD)
    scale = abs(headed.speed)
    assert scale > 1e-3 * L * frequency(4.0)
    assert abs(bare.speed) < 1e-9 * scale
    assert np.abs(bare.frames[..., 1]).max() > 0.02 * L  # it did beat


def test_magnetic_speed_grows_as_the_field_squared_and_keeps_its_sign_when_mirrored():
    _, one = magnetic(4.0, head_drag=HEAD, segments=32)
    _, two = magnetic(4.0, field=2 * B_Y, head_drag=HEAD, segments=32)
    _, mirror = magnetic(4.0, field=-B_Y, head_drag=HEAD, segments=32)
    assert two.speed / one.speed == pytest.approx(4.0, rel=1e-3)
    assert mirror.speed == pytest.approx(one.speed, rel=1e-9)


@pytest.mark.parametrize("magnet", ["permanent", "induced"])
def test_field_power_equals_dissipation_to_second_order(magnet):
    mismatch = []
    for steps in (50, 100, 200):
        _, b = magnetic(
            4.0,
            field=0.3 * B_X,
            magnet=magnet,
            segments=32,
            steps=steps,
            periods=12,
            head_drag=HEAD,
        )
        mismatch.append(abs(b.power / b.dissipation - 1))
    assert mismatch[-1] < 3e-5
    assert mismatch[0] / mismatch[1] > 3 and mismatch[1] / mismatch[2] > 3


def test_induced_and_permanent_magnets_part_at_large_field():
    """At small B_y both beat alike (M = chi B_x); at B_y comparable to B_x the induced
    chain's nematic energy -(chi/2)(t . B)^2 differs from the polar -M t . B."""
    _, p_small = magnetic(4.0, head_drag=HEAD, segments=32)
    _, i_small = magnetic(4.0, magnet="induced", head_drag=HEAD, segments=32)
    _, p_large = magnetic(4.0, field=B_X, head_drag=HEAD, segments=32)
    _, i_large = magnetic(4.0, field=B_X, magnet="induced", head_drag=HEAD, segments=32)
    assert i_small.speed == pytest.approx(p_small.speed, rel=1e-3)
    assert abs(i_large.speed / p_large.speed - 1) > 0.05
    assert p_large.counters["failed_steps"] == i_large.counters["failed_steps"] == 0


def test_an_aligned_filament_in_a_static_field_stays_straight():
    """B_y = 0: the field along the filament only pulls it straight (either magnet)."""
    for magnet in ("permanent", "induced"):
        f, b = magnetic(4.0, field=0.0, magnet=magnet, segments=16, periods=3)
        assert np.abs(b.frames[..., 1]).max() == 0.0
        assert abs(b.speed) < 1e-9 * L * f.frequency


def test_magnetic_drive_converges_in_segments():
    target = theory.filament_magnetic_speed(
        L, A, C_PAR, C_PERP, frequency(6.0), MOMENT, B_X, B_Y, HEAD
    )
    got = [
        magnetic(6.0, segments=n, steps=800, head_drag=HEAD, periods=40)[1].speed
        for n in (16, 32, 64)
    ]
    err = [abs(v / target - 1) for v in got]
    assert err[0] / err[1] > 3 and err[1] / err[2] > 2.5, err


def test_filament_command_magnetic_swimmer_and_pin():
    """``--drive magnetic``: a head swims free end first beside the theory, with the
    magnetoelastic number; pinned, the thrust on the pin beside its theory; headless, a
    warning that it cannot swim."""
    import json

    from click.testing import CliRunner

    from undulate.cli import main
    from undulate.summary import missing_units

    base = ["filament", "--drive", "magnetic", "--amplitude", "5e-4", "--segments", "48"]
    base += ["--periods", "8", "--frequency", "10", "--json"]
    printed = CliRunner().invoke(main, [*base, "--head-radius", "3e-6"])
    assert printed.exit_code == 0, printed.output
    out = json.loads(printed.stdout)
    assert missing_units(out) == [] and out["warnings"] == []
    assert out["speed"] < 0 and out["speed"] == pytest.approx(out["theory_speed"], rel=1e-2)
    assert out["magnetoelastic_number"] == pytest.approx(5.0)
    assert out["units"]["amplitude"] == "T" and out["units"]["magnetization"] == "A m"
    assert abs(out["energy_balance_error"]) < 1e-3
    pinned = CliRunner().invoke(main, [*base, "--tethered", "--magnet", "induced"])
    pin = json.loads(pinned.stdout)
    assert pin["thrust"] == pytest.approx(pin["theory_thrust"], rel=1e-2)
    assert pin["units"]["magnetization"] == "A m/T"
    bare = json.loads(CliRunner().invoke(main, base).stdout)
    assert any("cannot swim" in w for w in bare["warnings"])
    assert abs(bare["speed"]) < 1e-6 * abs(out["speed"])


@pytest.mark.parametrize(
    "args, message",
    [
        (["--static-field", "0.1"], "--static-field"),
        (["--magnet", "induced"], "--magnet"),
        (["--drive", "magnetic", "--amplitude", "1"], "above 10 --static-field"),
        (["--drive", "magnetic", "--magnetization", "-1"], "--magnetization"),
    ],
)
def test_filament_magnetic_refusals(args, message):
    from click.testing import CliRunner

    from undulate.cli import main

    result = CliRunner().invoke(main, ["filament", *args])
    assert result.exit_code == 2 and message in result.output, result.output
    assert len([ln for ln in result.output.splitlines() if ln.strip()]) == 1


# --- non-local drag: regularized Stokeslets, free space and above a wall ---------------


class _LocalAsDense:
    """Local drag written as a dense resistance (block-diagonal ``w_i C_i``): through the
    Python stepper of the non-local drag it must repeat the compiled local steps."""

    wall = False

    def __init__(self, viscosity, radius, length):
        from undulate.media import slender_body_coefficients

        self.viscosity, self.radius = viscosity, radius
        self.c_par, self.c_perp = slender_body_coefficients(viscosity, radius, length)

    def check_resolution(self, length, segments):
        pass

    def resistance(self, r, w):
        from undulate.elastic import kernels

        C = np.empty((len(r), 2, 2))
        kernels.drag_tensors(np.ascontiguousarray(r), self.c_par, self.c_perp, C)
        D = np.zeros((2 * len(r), 2 * len(r)))
        for i in range(len(r)):
            D[2 * i : 2 * i + 2, 2 * i : 2 * i + 2] = w[i] * C[i]
        return D


@pytest.mark.parametrize(
    "drive, amplitude, kw",
    [
        ("angle", 0.3, {}),
        ("transverse", 0.1 * L, {}),
        ("moment-wave", 3 * A / L, {"head_drag": HEAD}),
        ("moment-wave", 3 * A / L, {"tethered": True}),
        ("magnetic", 0.5 * B_X, {"head_drag": HEAD, "magnetization": MOMENT, "static_field": B_X}),
    ],
)
def test_the_dense_drag_stepper_repeats_the_compiled_local_steps(drive, amplitude, kw):
    fake = _LocalAsDense(1e-3, 0.05e-6, L)
    f = frequency(4.0)
    local = ElasticFilament(
        L, A, fake.c_par, fake.c_perp, drive=drive, amplitude=amplitude, frequency=f,
        segments=16, **kw,
    )  # fmt: skip
    dense = ElasticFilament(
        L, A, drive=drive, amplitude=amplitude, frequency=f, segments=16, hydro=fake, **kw
    )
    one, two = (
        local.beat(periods=3, steps_per_period=60),
        dense.beat(periods=3, steps_per_period=60),
    )
    assert np.abs(one.frames - two.frames).max() < 1e-13 * L
    assert two.power == pytest.approx(one.power, rel=1e-10)
    assert two.speed == pytest.approx(one.speed, rel=1e-8, abs=1e-14 * L * f)


def _stokeslet_filament(sp=3.0, segments=32, wall=False, gap=None, amplitude=1e-2, **kw):
    from undulate.elastic.hydrodynamic import StokesletDrag
    from undulate.media import slender_body_coefficients

    radius = 0.2e-6  # blob 0.33 um: 31 segments on 10 um
    c_perp = slender_body_coefficients(1e-3, radius, L)[1]
    f = sp**4 * A / (c_perp * L**4) / (2 * np.pi)
    hydro = StokesletDrag(1e-3, radius, wall=wall, gap=gap)
    return ElasticFilament(
        L, A, drive="angle", amplitude=amplitude, frequency=f, segments=segments, hydro=hydro,
        **kw,
    )  # fmt: skip


def test_stokeslet_drag_keeps_the_energy_balance_and_is_near_slender_body_rft():
    """With every hydrodynamic interaction: power in = dissipation to O(dt^2); the
    thrust at small amplitude within 3% of the local theory with slender-body theory's
    own local coefficients (the non-local part is a correction of a few per cent at
    a/L = 0.02), and closer as the steps shrink."""
    balance = []
    for steps in (50, 100):
        f = _stokeslet_filament(amplitude=1e-2)
        b = f.beat(periods=4, steps_per_period=steps)
        balance.append(abs(b.power / b.dissipation - 1))
        assert b.counters["failed_steps"] == 0
    assert balance[1] < 3e-3 and balance[0] / balance[1] > 3
    linear = theory.filament_linear_thrust(L, A, f.c_par, f.c_perp, f.frequency, "angle", 1e-2)
    assert b.thrust == pytest.approx(linear, rel=0.03)


def test_a_wall_adds_drag_and_a_symmetric_drive_pumps_nothing():
    """Standing on a wall a stiff filament's drive (Sp 1: nearly a rigid pivot) does more
    work the closer the wall (a floppier one need not: the drag also shortens its beat);
    a drive whose negative is itself half a period later pumps nothing along the wall
    (mirror symmetry: y -> -y maps the flow to minus itself), to the solver's accuracy."""
    free = _stokeslet_filament(sp=1.0, amplitude=0.3).beat(periods=3, steps_per_period=60)
    far, near = (
        _stokeslet_filament(sp=1.0, wall=True, gap=g, amplitude=0.3).beat(
            periods=3, steps_per_period=60
        )
        for g in (3 * L, 0.4e-6)
    )
    assert free.power < far.power < near.power
    assert far.power == pytest.approx(free.power, rel=0.05)
    f = _stokeslet_filament(sp=2.0, wall=True, amplitude=0.3)
    b = f.beat(periods=3, steps_per_period=60)
    pumped = f.pumped.mean()  # the last period's steps
    scale = b.dissipation / (1e-3 * 2 * np.pi * f.frequency) / L  # a volume flux's scale
    assert abs(pumped) < 1e-6 * scale
    with pytest.raises(Exception, match="coarser than the blob"):
        _stokeslet_filament(segments=16)


def test_an_elastic_cilium_on_a_wall_pumps_and_a_stiff_one_does_not():
    """A clamped filament standing on the wall, its base turned by theta0 (sin wt + b
    sin 2wt) (the two half-strokes unequal in time): at Sp 2 the elastic beat pumps
    along the wall, odd in b (the mirror image), converged in the steps and periods; a
    stiff one (Sp 0.5) moves nearly as a rigid pivot, a reciprocal stroke, whose flow is
    the time discretisation's alone, falling as steps^-2 (the scallop theorem)."""

    def pumped(sp, harmonic, steps, periods=4):
        f = _stokeslet_filament(sp=sp, wall=True, amplitude=0.5, harmonic=harmonic)
        f.beat(periods=periods, steps_per_period=steps)
        return f.pumped.mean() / (L**3 * f.frequency)

    elastic = pumped(2.0, 0.5, 80)
    assert abs(elastic) > 1e-3
    assert pumped(2.0, -0.5, 80) == pytest.approx(-elastic, rel=1e-3)
    assert pumped(2.0, 0.5, 160, periods=6) == pytest.approx(elastic, rel=0.01)
    stiff = [pumped(0.5, 0.5, n) for n in (80, 160)]
    assert stiff[0] / stiff[1] == pytest.approx(4.0, rel=0.1)
    assert abs(stiff[1]) < 0.1 * abs(elastic)


def test_a_second_harmonic_adds_its_own_linear_thrust():
    """theta0 (sin wt + b sin 2wt) at small amplitude: the thrust is the sum of the two
    harmonics' linear thrusts (their cross terms average to zero), as the command's
    theory_thrust says."""
    import json

    from click.testing import CliRunner

    from undulate.cli import main

    args = ["filament", "--amplitude", "2e-3", "--second-harmonic", "0.7", "--length", "1e-5"]
    args += ["--bending-stiffness", "1e-21", "--frequency", "500", "--segments", "48", "--json"]
    out = json.loads(CliRunner().invoke(main, args).stdout)
    assert out["thrust"] == pytest.approx(out["theory_thrust"], rel=5e-3)
    one = theory.filament_linear_thrust(1e-5, 1e-21, 1e-3, 1.7e-3, 500.0, "angle", 2e-3)
    assert out["theory_thrust"] > 1.2 * one


def test_filament_command_stokeslets_above_a_wall():
    import json

    from click.testing import CliRunner

    from undulate.cli import main
    from undulate.summary import missing_units

    args = ["filament", "--hydro", "stokeslets", "--radius", "0.2e-6", "--length", "1e-5"]
    args += ["--segments", "32", "--wall-gap", "0.33e-6", "--amplitude", "0.5"]
    args += ["--second-harmonic", "0.5", "--periods", "4", "--steps-per-period", "80"]
    args += ["--bending-stiffness", "1e-21", "--frequency", "200", "--json"]
    printed = CliRunner().invoke(main, args)
    assert printed.exit_code == 0, printed.output
    out = json.loads(printed.stdout)
    assert missing_units(out) == [] and out["hydro"] == "stokeslets"
    assert out["flow_rate"] != 0 and out["units"]["flow_rate"] == "m3 s-1"
    assert out["wall_gap"] == 0.33e-6 and out["second_harmonic"] == 0.5
    for bad, message in (
        (["--radius", "1e-7", "--c-par", "1e-3", "--c-perp", "2e-3"], "--radius"),
        (["--hydro", "stokeslets", "--c-par", "1e-3"], "--c-par"),
        (["--hydro", "stokeslets", "--segments", "8"], "coarser than the blob"),
        (["--drive", "angle", "--viscosity", "2e-3"], "--viscosity"),
    ):
        result = CliRunner().invoke(main, ["filament", *bad])
        assert result.exit_code == 2 and message in result.output, result.output


def test_filament_command_animates_the_measured_period(tmp_path):
    import json

    from click.testing import CliRunner
    from PIL import Image

    from undulate.cli import main

    gif = tmp_path / "beat.gif"
    args = ["filament", "--segments", "16", "--periods", "2", "--steps-per-period", "20"]
    out = CliRunner().invoke(main, [*args, "--animate", str(gif), "--json"])
    assert out.exit_code == 0, out.output
    assert json.loads(out.stdout)["animation"] == str(gif)
    assert Image.open(gif).n_frames == 20
    bad = CliRunner().invoke(main, [*args, "--animate", str(tmp_path / "beat.txt")])
    assert bad.exit_code == 2 and "--animate" in bad.output and ".gif" in bad.output


def test_a_radius_with_local_drag_gives_slender_body_coefficients():
    import json

    from click.testing import CliRunner

    from undulate.cli import main
    from undulate.media import slender_body_coefficients

    args = ["filament", "--radius", "0.1e-6", "--viscosity", "2e-3", "--periods", "2"]
    out = json.loads(CliRunner().invoke(main, [*args, "--segments", "16", "--json"]).stdout)
    c_par, c_perp = slender_body_coefficients(2e-3, 0.1e-6, 50e-6)
    assert out["c_par"] == pytest.approx(c_par) and out["c_perp"] == pytest.approx(c_perp)
    assert out["hydro"] == "local"
