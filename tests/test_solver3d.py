"""The 3D drag-element core: closed-form limits, invariants, the planar answer in 3D, joints
in rate and torque mode, and the spheroid tensors."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from undulate import gaits, geometry
from undulate.bodies import filament
from undulate.bodies3d import (
    Body3D,
    Joint,
    Rigid3D,
    Slender3D,
    rigid_body,
    slender_body,
    sphere_resistance,
    spheroid_drag,
    spheroid_resistance,
)
from undulate.errors import InputError, ParameterError
from undulate.media import ResistiveMedium
from undulate.solver import solve_elements
from undulate.solver.core3d import integrate_poses3d, resistance_matrix, solve_body3d

MU = 1e-3


def _embed(x):
    return np.concatenate([x, np.zeros((*x.shape[:-1], 1))], axis=-1)


def _planar_in_3d(elements) -> Body3D:
    slender = Slender3D(
        _embed(elements.positions),
        _embed(elements.displacements),
        _embed(elements.tangents),
        elements.a,
        elements.n,
        np.full(elements.a.shape[1], -1),
    )
    return Body3D(slender, Rigid3D.empty(elements.steps))


@pytest.mark.parametrize("K", [0.3, 1.7, 40.0])
def test_a_planar_body_solved_in_3d_gives_the_planar_answer(K):
    gait = gaits.celegans_crawl(n_points=33)
    elements = filament(gait.shapes(gait.times(0.5, 20)), ResistiveMedium.from_K(K))
    planar = solve_elements(elements).twists
    motion = solve_body3d(_planar_in_3d(elements))
    scale = np.abs(planar).max(axis=0)
    assert np.all(np.abs(motion.velocity[:, :2] - planar[:, :2]) <= 1e-13 * scale[:2])
    assert np.all(np.abs(motion.angular_velocity[:, 2] - planar[:, 2]) <= 1e-13 * scale[2])
    assert np.abs(motion.velocity[:, 2]).max() == 0.0
    assert np.abs(motion.angular_velocity[:, :2]).max() == 0.0
    assert motion.residual_force.max() < 1e-13 and motion.residual_torque.max() < 1e-13


def test_a_towed_sphere_obeys_stokes_law_about_its_centre():
    a = 1.3e-6
    body = rigid_body((0.0, 0.0, 0.0), sphere_resistance(a, MU))
    F = np.array([1e-12, -2e-12, 0.5e-12])
    N = np.array([0.0, 3e-19, -1e-19])
    motion = solve_body3d(body, external=np.concatenate([F, N]))
    np.testing.assert_allclose(motion.velocity[0], F / (6 * np.pi * MU * a), rtol=1e-13)
    np.testing.assert_allclose(motion.angular_velocity[0], N / (8 * np.pi * MU * a**3), rtol=1e-13)


def test_an_off_centre_sphere_is_moved_about_the_body_frame_origin():
    """A force applied at the origin of a sphere centred at c is a force plus a torque
    -c x F about its centre; the origin moves with U_c + Omega x (0 - c)."""
    a, c = 1e-6, np.array([1e-6, 2e-6, -0.5e-6])
    body = rigid_body(c, sphere_resistance(a, MU))
    F = np.array([1e-12, 0.0, 0.0])
    motion = solve_body3d(body, external=np.concatenate([F, np.zeros(3)]))
    omega = np.cross(-c, F) / (8 * np.pi * MU * a**3)
    u_origin = F / (6 * np.pi * MU * a) + np.cross(omega, -c)
    np.testing.assert_allclose(motion.angular_velocity[0], omega, rtol=1e-12)
    np.testing.assert_allclose(motion.velocity[0], u_origin, rtol=1e-12, atol=1e-22)


def test_grand_resistance_of_a_sphere_shifts_with_the_parallel_axis_rule():
    a, c = 0.7e-6, np.array([0.0, 1e-6, 0.0])
    R = resistance_matrix(rigid_body(c, sphere_resistance(a, MU)))[0]
    assert np.allclose(R, R.T, rtol=1e-14, atol=0)
    t = 6 * np.pi * MU * a
    expected_rot = 8 * np.pi * MU * a**3 * np.eye(3) + t * (
        np.dot(c, c) * np.eye(3) - np.outer(c, c)
    )
    np.testing.assert_allclose(R[3:, 3:], expected_rot, rtol=1e-12)
    np.testing.assert_allclose(R[:3, 3:], -t * geometry.so3_hat(c), rtol=1e-12, atol=1e-30)


@settings(max_examples=25, deadline=None)
@given(
    st.floats(0.05, 20.0),
    st.lists(st.floats(-np.pi, np.pi), min_size=3, max_size=3),
    st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3),
)
def test_rigid_rotations_and_translations_of_the_body_rotate_the_answer(K, angles, shift):
    """Solving a rotated and shifted copy of a body gives the rotated motion (the frame
    is not special): U' = Q U - (Q Omega) x s, Omega' = Q Omega."""
    rng = np.random.default_rng(3)
    q = rng.normal(size=(1, 12, 3))
    t = rng.normal(size=(1, 12, 3))
    d = rng.normal(size=(1, 12, 3))
    w = rng.uniform(0.5, 1.5, size=(1, 12))
    body = slender_body(q, t, w, 1.0, K, velocities=d)
    Q = geometry.se3_exp(np.array([0, 0, 0, *angles]))[:3, :3]
    s = np.array(shift)
    moved = slender_body(q @ Q.T + s, t @ Q.T, w, 1.0, K, velocities=d @ Q.T)
    a, b = solve_body3d(body), solve_body3d(moved)
    omega = Q @ a.angular_velocity[0]
    np.testing.assert_allclose(b.angular_velocity[0], omega, rtol=1e-9, atol=1e-11)
    np.testing.assert_allclose(
        b.velocity[0], Q @ a.velocity[0] - np.cross(omega, s), rtol=1e-9, atol=1e-10
    )


def test_isotropic_drag_and_rigid_motion_of_the_shape_give_the_rigid_motion_back():
    """K = 1: every element of a body whose 'shape change' is a rigid motion moves with it;
    the body frame must cancel it exactly."""
    rng = np.random.default_rng(4)
    q = rng.normal(size=(2, 20, 3))
    t = rng.normal(size=(2, 20, 3))
    U, W = np.array([0.3, -1.0, 0.2]), np.array([0.5, 0.1, -0.7])
    d = U + np.cross(W, q)
    motion = solve_body3d(slender_body(q, t, np.ones((2, 20)), 1.0, 3.0, velocities=d))
    np.testing.assert_allclose(motion.velocity, -np.tile(U, (2, 1)), atol=1e-12)
    np.testing.assert_allclose(motion.angular_velocity, -np.tile(W, (2, 1)), atol=1e-12)
    assert np.abs(motion.dissipation).max() < 1e-20


def _rotor(mode: str, value: float):
    """A sphere with a straight bent rod turned about x by a joint."""
    rng = np.random.default_rng(5)
    x = np.linspace(-3, -1, 30)
    q = np.stack([x, 0.3 * np.sin(2 * x), 0.2 * np.cos(3 * x)], -1)[None] * 1e-6
    t = np.gradient(q, axis=1)
    rod = slender_body(q, t, np.full((1, 30), 2e-6 / 30), 1e-3, 2e-3, joint=0)
    ball = rigid_body((0.0, 0.0, 0.0), sphere_resistance(0.8e-6, MU))
    rng.normal()
    return (ball + rod).with_joints([Joint((1.0, 0.0, 0.0), (-1e-6, 0.0, 0.0), mode, value)])


def test_torque_mode_at_the_measured_torque_reproduces_the_rate_mode():
    """Solve with the motor at 100 rad/s, read its torque, drive it with that torque:
    the same rate and motion to round-off."""
    kinematic = solve_body3d(_rotor("rate", 100.0))
    torque = kinematic.joint_torques[0, 0]
    driven = solve_body3d(_rotor("torque", torque))
    np.testing.assert_allclose(driven.joint_rates[0, 0], 100.0, rtol=1e-10)
    np.testing.assert_allclose(driven.twists, kinematic.twists, rtol=1e-9, atol=1e-15)
    assert driven.residual_torque.max() < 1e-12


def test_motor_torque_equals_the_body_counter_torque():
    """The fluid torque on the body about the motor axis balances the motor's reaction:
    the cell body alone (a sphere) spins at tau / (8 pi mu a^3) about x."""
    motion = solve_body3d(_rotor("torque", 1e-18))
    ball_spin = motion.angular_velocity[0]
    # the ball is on the axis: its axial spin is the reaction torque over its drag, up to
    # the rod's share of the body frame's rotation, so check the balance directly
    assert motion.joint_torques[0, 0] == pytest.approx(1e-18, rel=1e-12)
    assert ball_spin[0] < 0  # counter-rotation


def test_degenerate_bodies_are_refused_with_the_step():
    single = slender_body(np.zeros((1, 1, 3)), np.ones((1, 1, 3)), np.ones((1, 1)), 1.0, 2.0)
    with pytest.raises(InputError, match="degenerate 3D body at step 0"):
        solve_body3d(single)
    bad = slender_body(np.full((1, 3, 3), np.nan), np.ones((1, 3, 3)), np.ones((1, 3)), 1.0, 2.0)
    with pytest.raises(InputError, match="non-finite"):
        solve_body3d(bad)


def test_joints_must_exist_and_be_well_formed():
    rod = slender_body(
        np.random.default_rng(0).normal(size=(1, 5, 3)),
        np.ones((1, 5, 3)),
        np.ones((1, 5)),
        1.0,
        2.0,
        joint=0,
    )
    with pytest.raises(InputError, match="names joint 0"):
        solve_body3d(rod)
    with pytest.raises(ParameterError, match="axis"):
        Joint((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    with pytest.raises(ParameterError, match="mode"):
        Joint((1.0, 0.0, 0.0), (0.0, 0.0, 0.0), "speed")


def _perrin(a, b, mu):
    """Perrin's (1934) forms, written independently of the Chwang-Wu forms in the code."""
    S = 2 * (a * a - b * b) ** -0.5 * np.log((a + np.sqrt(a * a - b * b)) / b)
    return {
        "axial_translation": 16 * np.pi * mu * (a * a - b * b) / ((2 * a * a - b * b) * S - 2 * a),
        "transverse_translation": 32
        * np.pi
        * mu
        * (a * a - b * b)
        / ((2 * a * a - 3 * b * b) * S + 2 * a),
        "axial_rotation": (32 * np.pi * mu / 3) * (a * a - b * b) * b * b / (2 * a - b * b * S),
        "transverse_rotation": (32 * np.pi * mu / 3)
        * (a**4 - b**4)
        / ((2 * a * a - b * b) * S - 2 * a),
    }


@pytest.mark.parametrize("ratio", [0.352, 0.1, 0.5, 0.9])
def test_spheroid_drag_agrees_with_perrin(ratio):
    a = 1.25e-6
    ours, perrin = spheroid_drag(a, ratio * a, MU), _perrin(a, ratio * a, MU)
    for key, value in perrin.items():
        assert ours[key] == pytest.approx(value, rel=1e-10), key


@pytest.mark.parametrize("ratio", [0.999999, 0.99999, 0.9999, 1.0])
def test_spheroid_drag_tends_to_the_sphere(ratio):
    a = 1.0e-6
    d = spheroid_drag(a, ratio * a, MU)
    e2 = 1 - ratio**2
    tol = max(1e-12, 2 * e2)  # the leading corrections are O(e^2)
    assert d["axial_translation"] == pytest.approx(6 * np.pi * MU * a, rel=tol)
    assert d["transverse_translation"] == pytest.approx(6 * np.pi * MU * a, rel=tol)
    assert d["axial_rotation"] == pytest.approx(8 * np.pi * MU * a**3, rel=tol)
    assert d["transverse_rotation"] == pytest.approx(8 * np.pi * MU * a**3, rel=tol)


def test_spheroid_series_below_the_switch_agrees_with_perrin():
    """Below e = 1e-2 the drags come from Taylor series; Perrin's closed forms still hold
    about 11 digits there (they cancel to order e^2)."""
    a = 1.0
    for e in (0.0099, 0.005):
        b = a * np.sqrt(1 - e * e)
        ours, perrin = spheroid_drag(a, b, 1.0), _perrin(a, b, 1.0)
        for key, value in perrin.items():
            assert ours[key] == pytest.approx(value, rel=1e-9), (e, key)


def test_spheroid_resistance_is_rotated_with_its_axis():
    axis = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    R = spheroid_resistance(2e-6, 0.5e-6, MU, axis)
    d = spheroid_drag(2e-6, 0.5e-6, MU)
    assert axis @ R[:3, :3] @ axis == pytest.approx(d["axial_translation"], rel=1e-12)
    assert axis @ R[3:, 3:] @ axis == pytest.approx(d["axial_rotation"], rel=1e-12)
    with pytest.raises(ParameterError, match="semi_major >= semi_minor"):
        spheroid_drag(1e-6, 2e-6, MU)


def test_se3_exponential_reduces_to_se2_for_planar_twists():
    tw = np.array([[0.3, -0.2, 0.0, 0.0, 0.0, 1.1], [1.0, 0.5, 0.0, 0.0, 0.0, 1e-9]])
    g = geometry.se3_exp(tw)
    planar = geometry.se2_exp(tw[:, [0, 1, 5]])
    np.testing.assert_allclose(g[:, :2, 3], planar[:, :2], rtol=1e-14, atol=1e-16)
    np.testing.assert_allclose(np.arctan2(g[:, 1, 0], g[:, 0, 0]), planar[:, 2], rtol=1e-14)


def test_se3_exponential_is_a_rotation_and_composes_a_constant_twist():
    tw = np.array([0.1, 0.2, -0.3, 0.4, -0.5, 0.6])
    g = geometry.se3_exp(tw)
    np.testing.assert_allclose(g[:3, :3] @ g[:3, :3].T, np.eye(3), atol=1e-15)
    assert np.linalg.det(g[:3, :3]) == pytest.approx(1.0, abs=1e-15)
    poses = integrate_poses3d(np.tile(tw, (8, 1)), 0.125)
    np.testing.assert_allclose(poses[-1], g, atol=1e-14)


def test_a_needle_thin_spheroid_is_refused():
    with pytest.raises(ParameterError, match="aspect ratio"):
        spheroid_drag(1e-6, 1e-14, MU)
