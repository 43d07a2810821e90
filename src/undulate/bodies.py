"""Drag-element builders: filaments (polylines), rigid links, spheres and composites.

A body over one step between two shapes is a set of drag elements (DESIGN.md): midpoint
positions ``q``, shape displacements ``d``, unit tangents ``t`` and weighted coefficients
``a = w c_par``, ``n = w c_perp`` (N s / m), each ``(steps, elements, ...)``. The elements
of a step are evaluated at the midpoint of the step, which makes the time integration
second order. This layer knows nothing about how the motion is found.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InputError
from .geometry import as_curves
from .media import ResistiveMedium


@dataclass(frozen=True)
class DragElements:
    """Drag elements of a body over a sequence of steps (body frame, SI units)."""

    positions: np.ndarray  # (steps, elements, 2), m
    displacements: np.ndarray  # (steps, elements, 2), m per step
    tangents: np.ndarray  # (steps, elements, 2), unit
    a: np.ndarray  # (steps, elements): w c_par, N s / m
    n: np.ndarray  # (steps, elements): w c_perp, N s / m

    @property
    def steps(self) -> int:
        return self.positions.shape[0]

    def __add__(self, other: DragElements) -> DragElements:
        """The composite body made of both element sets (same steps)."""
        if other.steps != self.steps:
            raise InputError(f"cannot combine bodies with {self.steps} and {other.steps} steps")
        return DragElements(
            *(
                np.concatenate([x, y], axis=1)
                for x, y in zip(self._fields(), other._fields(), strict=True)
            )
        )

    def _fields(self):
        return self.positions, self.displacements, self.tangents, self.a, self.n


def segment_drag(medium: ResistiveMedium, n_segments: int, drag_scale=None):
    """Per-segment (c_par, c_perp) arrays (Pa s), optionally scaled per segment (e.g. a
    tapering body) by ``drag_scale`` of shape ``(n_segments,)``."""
    scale = np.ones(n_segments) if drag_scale is None else np.asarray(drag_scale, dtype=float)
    if scale.shape != (n_segments,) or not np.all(np.isfinite(scale)) or np.any(scale <= 0):
        raise InputError(f"drag_scale must be {n_segments} finite positive numbers")
    return medium.c_par * scale, medium.c_perp * scale


def filament(shapes, medium: ResistiveMedium, drag_scale=None) -> DragElements:
    """Drag elements of a polyline filament, one per segment, for each step of ``shapes``
    ``(frames, points, 2)``: segment midpoints at the step's midpoint shape, the
    displacement of the segment midpoint, the midshape tangent, and weight = segment length
    (mean over the two frames, exact for inextensible bodies).

    Rigid links are filaments whose segments keep their relative positions: a three-link
    swimmer is a polyline with two kinks.
    """
    p = as_curves(shapes, "shapes")
    a0, a1, b0, b1 = p[:-1, :-1], p[:-1, 1:], p[1:, :-1], p[1:, 1:]
    positions = 0.25 * (a0 + a1 + b0 + b1)
    displacements = 0.5 * (b0 + b1 - a0 - a1)
    edge = 0.5 * (a1 + b1 - a0 - b0)
    tangents = edge / np.linalg.norm(edge, axis=-1, keepdims=True)
    lengths = 0.5 * (np.linalg.norm(a1 - a0, axis=-1) + np.linalg.norm(b1 - b0, axis=-1))
    c_par, c_perp = segment_drag(medium, p.shape[1] - 1, drag_scale)
    return DragElements(positions, displacements, tangents, lengths * c_par, lengths * c_perp)


def spheres(centres, radii, medium: ResistiveMedium) -> DragElements:
    """Stokes spheres, ``C = 6 pi mu a I``: centres ``(frames, spheres, 2)`` and radii
    ``(frames, spheres)`` or ``(spheres,)`` (m); the radius of a step is its midpoint value."""
    c = np.asarray(centres, dtype=float)
    if c.ndim != 3 or c.shape[-1] != 2 or c.shape[0] < 2:
        raise InputError(f"sphere centres must be (frames >= 2, spheres, 2), got {c.shape}")
    r = np.broadcast_to(np.asarray(radii, dtype=float), c.shape[:2])
    if not np.all(np.isfinite(c)) or not np.all(r > 0):
        raise InputError("sphere centres must be finite and radii > 0")
    r_mid = 0.5 * (r[1:] + r[:-1])
    drag = medium.sphere_drag(1.0) * r_mid
    tangents = np.zeros(c[1:].shape)
    tangents[..., 0] = 1.0
    return DragElements(0.5 * (c[1:] + c[:-1]), c[1:] - c[:-1], tangents, drag, drag.copy())


def links(joint_angles, link_lengths, points_per_link: int = 8) -> np.ndarray:
    """Polyline shapes of a chain of rigid links (e.g. Purcell's three-link swimmer).

    Args:
        joint_angles: ``(frames, links-1)`` relative angles between consecutive links (rad).
        link_lengths: ``(links,)`` lengths (m or any length unit).
        points_per_link: segments per link; each link stays straight and rigid.

    Returns ``(frames, links * points_per_link + 1, 2)`` points, link 0 along +x from the
    origin; the orientation of link i is the sum of the joint angles before it. Use with
    :func:`filament` or the solver directly: the kinks are where the joints are.
    """
    angles = np.atleast_2d(np.asarray(joint_angles, dtype=float))
    lengths = np.asarray(link_lengths, dtype=float)
    if lengths.ndim != 1 or angles.shape[1] != lengths.size - 1:
        raise InputError(
            f"{lengths.size} link lengths need {lengths.size - 1} joint angles per frame, "
            f"got shape {angles.shape}"
        )
    if not np.all(np.isfinite(angles)) or not np.all(lengths > 0):
        raise InputError("joint angles must be finite and link lengths > 0")
    if int(points_per_link) < 1:
        raise InputError("points_per_link must be >= 1")
    zero = np.zeros((angles.shape[0], 1))
    orientation = np.repeat(np.cumsum(np.hstack([zero, angles]), axis=1), points_per_link, 1)
    seg = np.repeat(lengths / points_per_link, points_per_link)
    steps = seg[None, :, None] * np.stack([np.cos(orientation), np.sin(orientation)], -1)
    start = np.zeros((angles.shape[0], 1, 2))
    return np.concatenate([start, np.cumsum(steps, axis=1)], axis=1)
