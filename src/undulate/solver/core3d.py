"""The 3D solver's public API: force- and torque-free motion of a 3D body
(:class:`~undulate.bodies3d.Body3D`), its grand resistance matrix, and lab poses on SE(3).

The solve is instantaneous and linear: given the body's configuration and its
shape-change velocities (or displacements over a step) at each of ``steps`` instants, it
returns the rigid velocity (or displacement) of the body frame. Inputs are shifted to a
reference point inside the body and scaled to lengths and drag coefficients of order one
before the compiled solve (:mod:`.kernels3d`), and the answers are scaled back: the
conditioning of the 6x6 (or larger) system is then independent of the units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import geometry
from ..bodies3d import Body3D
from ..errors import InputError
from . import kernels3d


@dataclass(frozen=True)
class Motion3D:
    """Per-step results of the 3D force balance (body frame, SI units).

    Attributes:
        velocity: ``(steps, 3)`` velocity of the body-frame origin (m/s, or m per step
            when the inputs are displacements).
        angular_velocity: ``(steps, 3)`` (rad/s, or rad per step).
        joint_rates: ``(steps, joints)`` rate of each joint relative to the body (given
            for rate-driven joints, solved for torque-driven ones).
        joint_torques: ``(steps, joints)`` the motor torque of each joint about its axis
            (given, or measured from the forces on its sub-body), N m.
        residual_force, residual_torque: ``(steps,)`` |net force| / sum |f| and
            |net torque| / sum |q x f| from the element forces (external loads included).
        dissipation: ``(steps,)`` sum of f . v over the elements (W).
        forces: ``(steps, slender elements, 3)`` slender element forces (N), or None.
    """

    velocity: np.ndarray
    angular_velocity: np.ndarray
    joint_rates: np.ndarray
    joint_torques: np.ndarray
    residual_force: np.ndarray
    residual_torque: np.ndarray
    dissipation: np.ndarray
    forces: np.ndarray | None = None

    @property
    def twists(self) -> np.ndarray:
        """``(steps, 6)``: (velocity, angular velocity)."""
        return np.concatenate([self.velocity, self.angular_velocity], axis=-1)


@dataclass(frozen=True)
class _Scaled:
    """Kernel arguments in scaled units, and the scales: ``length`` (m), ``drag`` (N s/m),
    the reference point ``centre`` ``(steps, 3)`` (m)."""

    args: tuple
    length: float
    drag: float
    centre: np.ndarray


def _reference_point(body: Body3D) -> np.ndarray:
    """The mean element centre of each step ``(steps, 3)``."""
    points = np.concatenate([body.slender.positions, body.rigid.centres], axis=1)
    if points.shape[1] == 0:
        raise InputError("the body has no drag elements")
    return points.mean(axis=1)


def _check_finite(body: Body3D) -> None:
    body.check_joints()
    s, r = body.slender, body.rigid
    for name, x in (
        ("slender positions", s.positions),
        ("slender velocities", s.velocities),
        ("slender tangents", s.tangents),
        ("slender coefficients", s.a),
        ("slender coefficients", s.n),
        ("rigid centres", r.centres),
        ("rigid velocities", r.velocities),
        ("rigid resistances", r.resistance),
    ):
        if not np.all(np.isfinite(x)):
            raise InputError(f"{name} contain non-finite values")
    if np.any(s.a <= 0) or np.any(s.n <= 0):
        raise InputError("slender drag coefficients must be > 0")


def _scaled(body: Body3D, external) -> _Scaled:
    """Shift to the reference point and scale lengths and drag to order one."""
    _check_finite(body)
    s, r = body.slender, body.rigid
    centre = _reference_point(body)
    q = s.positions - centre[:, None]
    c = r.centres - centre[:, None]
    points = np.concatenate([q, c], axis=1)
    length = float(np.abs(points).max()) or 1.0
    diag = np.abs(np.diagonal(r.resistance, axis1=-2, axis2=-1)) if r.centres.shape[1] else None
    candidates = [s.a.max(initial=0.0), s.n.max(initial=0.0)]
    if diag is not None:
        candidates += [diag[..., :3].max(), diag[..., 3:].max() / length**2]
    drag = float(max(candidates))
    scale = np.ones(6)
    scale[:3] = length  # velocities: (v / length, w)
    R = r.resistance / drag
    R[..., :3, 3:] /= length
    R[..., 3:, :3] /= length
    R[..., 3:, 3:] /= length**2
    joints = body.joints
    axis = np.array([j.unit_axis for j in joints]).reshape(-1, 3)
    point = np.array([j.point for j in joints], dtype=float).reshape(-1, 3)
    # joint points are fixed in the body frame; the reference point may differ per step
    steps = body.steps
    rates = np.array([[j.value if j.mode == "rate" else 0.0 for j in joints]] * steps)
    torques = np.array([[j.value if j.mode == "torque" else 0.0 for j in joints]] * steps)
    torques = torques.reshape(steps, -1) / (drag * length**2)
    rates = rates.reshape(steps, -1)
    column = np.full(len(joints), -1, dtype=np.int64)
    column[[i for i, j in enumerate(joints) if j.mode == "torque"]] = 6 + np.arange(
        sum(j.mode == "torque" for j in joints)
    )
    ext = np.zeros((steps, 6)) if external is None else np.array(external, dtype=float)
    ext = np.broadcast_to(ext, (steps, 6)).copy()
    ext[:, 3:] -= np.cross(centre, ext[:, :3])  # torque about the reference point
    ext[:, :3] /= drag * length
    ext[:, 3:] /= drag * length**2
    point = (point[None] - centre[:, None]) / length  # (steps, joints, 3)
    args = (
        np.ascontiguousarray(q / length),
        np.ascontiguousarray(s.velocities / length),
        np.ascontiguousarray(s.tangents),
        np.ascontiguousarray(s.a / drag),
        np.ascontiguousarray(s.n / drag),
        np.ascontiguousarray(s.joint, dtype=np.int64),
        np.ascontiguousarray(c / length),
        np.ascontiguousarray(r.velocities / scale),
        np.ascontiguousarray(R),
        np.ascontiguousarray(r.joint, dtype=np.int64),
        np.ascontiguousarray(axis),
        np.ascontiguousarray(point),
        column,
        np.ascontiguousarray(rates),
        np.ascontiguousarray(torques),
        ext,
    )
    return _Scaled(args, length, drag, centre)


def solve_body3d(body: Body3D, *, external=None, with_forces: bool = False) -> Motion3D:
    """Force- and torque-free motion of a 3D body at every step.

    Args:
        body: slender and rigid elements and joints (:mod:`undulate.bodies3d`).
        external: optional external load on the body ``(6,)`` or ``(steps, 6)``: force
            (N) and torque about the body-frame origin (N m), e.g. a towing force.
        with_forces: also return the slender element forces.
    """
    sc = _scaled(body, external)
    steps, count = body.steps, body.slender.positions.shape[1]
    forces = np.zeros((steps if with_forces else 0, count, 3))
    out, rates, torques = kernels3d.body_steps(*sc.args, forces)
    bad = ~np.isfinite(out).all(axis=1)
    if bad.any():
        raise InputError(
            f"degenerate 3D body at step {int(np.argmax(bad))}: the drag system is singular "
            "(too few elements to resist every rigid motion)"
        )
    L, c0 = sc.length, sc.drag
    omega = out[:, 3:6].copy()
    velocity = out[:, :3] * L - np.cross(omega, sc.centre)  # about the body-frame origin
    return Motion3D(
        velocity=velocity,
        angular_velocity=omega,
        joint_rates=rates,
        joint_torques=torques * c0 * L**2,
        residual_force=out[:, kernels3d.OUT_RES_FORCE].copy(),
        residual_torque=out[:, kernels3d.OUT_RES_TORQUE].copy(),
        dissipation=out[:, kernels3d.OUT_DISSIPATION] * c0 * L**2,
        forces=forces * c0 * L if with_forces else None,
    )


def resistance_matrix(body: Body3D) -> np.ndarray:
    """The grand resistance ``(steps, 6, 6)`` of the body moving rigidly (joints locked,
    shape changes ignored) about the body-frame origin: ``(F, N) = -R (U, Omega)``, with
    blocks ``[[A_UU, A_UO], [A_OU, A_OO]]`` in N s/m, N s and N s m."""
    locked = body.with_joints([type(j)(j.axis, j.point, "rate", 0.0) for j in body.joints])
    sc = _scaled(locked, None)
    A, _ = kernels3d.body_systems(*sc.args)
    L, c0 = sc.length, sc.drag
    A = A.copy()
    A[:, :3, :3] *= c0
    A[:, :3, 3:] *= c0 * L
    A[:, 3:, :3] *= c0 * L
    A[:, 3:, 3:] *= c0 * L**2
    # about the origin: U_ref = U_0 + Omega x r, i.e. z_ref = T z_0, T = [[I, -[r]x], [0, I]]
    T = np.tile(np.eye(6), (body.steps, 1, 1))
    T[:, :3, 3:] = -geometry.so3_hat(sc.centre)
    return np.einsum("kji,kjl,klm->kim", T, A, T)


def integrate_poses3d(twists: np.ndarray, dt, start=None) -> np.ndarray:
    """Lab poses ``(steps+1, 4, 4)`` from body-frame twists ``(steps, 6)`` held over steps
    of ``dt`` (s, scalar or per step): ``g_{k+1} = g_k exp(xi_k dt_k)`` (second order when
    each twist is taken at its step's midpoint)."""
    twists = np.asarray(twists, dtype=float)
    dt = np.broadcast_to(np.asarray(dt, dtype=float), (len(twists),))
    start = np.eye(4) if start is None else np.asarray(start, dtype=float)
    return geometry.compose_poses3d(start, geometry.se3_exp(twists * dt[:, None]))
