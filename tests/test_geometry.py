"""Geometry: arclength, resampling, frames, SE(2) — including property-based input tests."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from undulate import geometry
from undulate.errors import InputError

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


@st.composite
def polylines(draw):
    """Random skeletons: frames of segments with random lengths and turns below 0.9 pi
    (an exact hairpin of pi has no unique mean tangent angle)."""
    frames, segs = draw(st.integers(1, 4)), draw(st.integers(2, 11))
    lengths = draw(arrays(float, (frames, segs), elements=st.floats(0.01, 5.0)))
    turns = draw(arrays(float, (frames, segs), elements=st.floats(-2.8, 2.8)))
    origin = draw(arrays(float, (frames, 1, 2), elements=finite))
    angles = np.cumsum(turns, axis=1)
    steps = lengths[..., None] * np.stack([np.cos(angles), np.sin(angles)], -1)
    zero = np.zeros((frames, 1, 2))
    return origin + np.concatenate([zero, np.cumsum(steps, axis=1)], axis=1)


@settings(max_examples=80, deadline=None)
@given(polylines(), st.floats(-np.pi, np.pi), finite, finite)
def test_body_frame_split_is_exact_and_rigid_invariant(points, angle, dx, dy):
    body, poses = geometry.to_body_frame(points)
    np.testing.assert_allclose(geometry.apply_poses(poses, body), points, atol=1e-8)
    moved = np.einsum("ij,fpj->fpi", geometry.rotation_matrix(angle), points) + np.array([dx, dy])
    body2, _ = geometry.to_body_frame(moved)
    np.testing.assert_allclose(body2, body, atol=1e-7)


@settings(max_examples=60, deadline=None)
@given(
    arrays(float, st.tuples(st.integers(1, 3), st.integers(2, 10), st.just(2)), elements=finite),
    st.integers(2, 40),
)
def test_resampling_keeps_ends_and_spacing(points, n):
    lengths = geometry.body_length(points)
    assume((lengths > 1e-6).all())
    out = geometry.resample_by_arclength(points, n)
    np.testing.assert_allclose(out[:, 0], points[:, 0])
    np.testing.assert_allclose(out[:, -1], points[:, -1], atol=1e-9 * max(1, abs(points).max()))
    # points lie on the polyline: resampled length never exceeds the original
    assert np.all(geometry.body_length(out) <= lengths * (1 + 1e-9) + 1e-12)


@given(st.sampled_from([np.nan, np.inf, -np.inf]), st.integers(0, 2), st.integers(0, 4))
def test_non_finite_input_names_the_frame(value, frame, point):
    pts = np.ones((3, 5, 2)) * np.arange(5)[None, :, None]
    pts[frame, point, 0] = value
    with pytest.raises(InputError, match=f"frame {frame}"):
        geometry.as_curves(pts)


def test_degenerate_bodies_are_rejected():
    with pytest.raises(InputError, match="zero-length body in frame 1"):
        geometry.as_curves(np.stack([np.eye(2), np.zeros((2, 2))]))
    with pytest.raises(InputError, match="coincident"):
        geometry.unit_tangents(np.array([[[0.0, 0], [0, 0], [1, 0]]]))


def test_points_from_tangent_angle_is_exact_for_a_circle():
    s = np.linspace(0, np.pi, 9)
    pts = geometry.points_from_tangent_angle(lambda u: u, s)
    np.testing.assert_allclose(pts, np.stack([np.sin(s), 1 - np.cos(s)], -1), atol=1e-12)


def test_se2_exponential_and_composition():
    twist = np.array([[1.0, 0.0, np.pi]])  # half a turn while moving 1 along x
    step = geometry.se2_exp(twist)[0]
    np.testing.assert_allclose(step, [0.0, 2 / np.pi, np.pi], atol=1e-12)
    small = geometry.se2_exp(np.array([[1.0, 0.5, 1e-7]]))[0]
    np.testing.assert_allclose(small[:2], [1.0, 0.5], atol=1e-6)
    poses = geometry.compose_poses(np.zeros(3), np.array([[1, 0, np.pi / 2]] * 4))
    np.testing.assert_allclose(poses[-1], [0, 0, 2 * np.pi], atol=1e-12)


def test_curvature_of_a_circle():
    a = np.linspace(0, 1, 50)
    pts = np.stack([2 * np.cos(a), 2 * np.sin(a)], -1)[None]
    np.testing.assert_allclose(geometry.curvature(pts), 0.5, rtol=1e-3)
