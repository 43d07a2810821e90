"""Bodies for the non-local Stokes models: filaments (a centreline polyline with a radius
per segment, open or closed) and surfaces (points with area weights), in SI units.

A :class:`Filament` of N segments carries one force node per segment, at its midpoint,
with the segment's length as weight and its radius; a :class:`Surface` carries nodes
with area weights and a blob size (regularized Stokeslets only). Constructors build the
bodies of the validation cases: straight spheroids, rings, helices, spheres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError, ParameterError, require_positive

#: Radius profiles of a straight or curved open filament.
PROFILES = ("spheroidal", "uniform")
#: Most force nodes of a body (the dense mobility is 72 N^2 bytes: see
#: ``models.MAX_DENSE_NODES``; larger bodies take the matrix-free path).
MAX_NODES = 100_000


@dataclass(frozen=True)
class FilamentNodes:
    """The force nodes of a filament as the models use them: ``nodes`` ``(N, 3)`` (m),
    unit ``tangents``, ``weights`` (each node's segment length, m), ``radius`` (m), and
    whether the filament is a closed loop. Built by :meth:`Filament.discretised`, or
    directly by the swimmers (one per step, from the mid-step shape)."""

    nodes: np.ndarray
    tangents: np.ndarray
    weights: np.ndarray
    radius: np.ndarray
    closed: bool = False

    @property
    def segment_lengths(self) -> np.ndarray:
        return self.weights

    @property
    def length(self) -> float:
        return float(np.sum(self.weights))

    @property
    def arclength(self) -> np.ndarray:
        """Arclength of each node from the filament's start (m)."""
        return np.cumsum(self.weights) - 0.5 * self.weights


@dataclass(frozen=True)
class Filament:
    """A slender filament: centreline vertices ``points`` ``(N + 1, 3)`` (``(N, 3)`` and
    ``closed``: the last segment joins the last vertex to the first) and ``radius``
    ``(N,)`` per segment (m)."""

    points: np.ndarray
    radius: np.ndarray
    closed: bool = False

    def __post_init__(self):
        pts = np.asarray(self.points, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 2:
            raise InputError(f"filament points must be (vertices >= 2, 3), got {pts.shape}")
        if not np.all(np.isfinite(pts)):
            raise InputError("filament points must be finite")
        segments = len(pts) if self.closed else len(pts) - 1
        if segments > MAX_NODES:
            raise ParameterError(f"at most {MAX_NODES} segments, got {segments}")
        radius = np.broadcast_to(np.asarray(self.radius, dtype=float), (segments,)).copy()
        bad = np.flatnonzero(~(np.isfinite(radius) & (radius > 0)))
        if bad.size:
            raise InputError(
                f"the radius must be finite and > 0 on every segment; segment {bad[0]} of "
                f"{segments} has {radius[bad[0]]!r}"
            )
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "radius", radius)
        h = self.segment_lengths
        zero = np.flatnonzero(h <= 1e-12 * h.sum())
        if zero.size:
            raise InputError(f"segment {zero[0]} of the filament has zero length")

    @property
    def _starts(self) -> np.ndarray:
        return self.points if self.closed else self.points[:-1]

    @property
    def _segments(self) -> np.ndarray:
        """Segment vectors ``(N, 3)``, vertex k to vertex k + 1 (m)."""
        pts = self.points
        return np.roll(pts, -1, axis=0) - pts if self.closed else np.diff(pts, axis=0)

    @property
    def segment_lengths(self) -> np.ndarray:
        return np.linalg.norm(self._segments, axis=1)

    @property
    def nodes(self) -> np.ndarray:
        """Segment midpoints ``(N, 3)`` (m)."""
        return self._starts + 0.5 * self._segments

    @property
    def tangents(self) -> np.ndarray:
        d = self._segments
        return d / np.linalg.norm(d, axis=1, keepdims=True)

    @property
    def weights(self) -> np.ndarray:
        """Quadrature weight of each node: its segment's length (m)."""
        return self.segment_lengths

    @property
    def length(self) -> float:
        return float(self.segment_lengths.sum())

    def discretised(self) -> FilamentNodes:
        """The force nodes: one per segment, at its midpoint."""
        return FilamentNodes(
            self.nodes, self.tangents, self.segment_lengths, self.radius, self.closed
        )

    @classmethod
    def straight(
        cls, length, radius, segments: int, profile: str = "spheroidal", axis=(1.0, 0.0, 0.0)
    ) -> Filament:
        """A straight filament centred on the origin along ``axis``; ``profile``
        ``spheroidal``: ``a(s) = radius sqrt(1 - 4 s^2 / length^2)`` at the segment
        midpoints (a prolate spheroid of semi-axes length/2 and radius), ``uniform``."""
        require_positive("length", length)
        require_positive("radius", radius)
        _check_segments(segments)
        e = np.asarray(axis, dtype=float)
        e = e / np.linalg.norm(e)
        s = np.linspace(-0.5 * length, 0.5 * length, segments + 1)
        mid = 0.5 * (s[1:] + s[:-1])
        return cls(s[:, None] * e, profile_radius(mid, length, radius, profile))

    @classmethod
    def ring(cls, centre_radius, tube_radius, segments: int) -> Filament:
        """A closed circular ring (a slender torus) in the x-y plane, centred on the
        origin, with a uniform tube radius."""
        require_positive("centre_radius", centre_radius)
        require_positive("tube_radius", tube_radius)
        _check_segments(segments)
        phi = 2 * np.pi * np.arange(segments) / segments
        pts = centre_radius * np.column_stack([np.cos(phi), np.sin(phi), np.zeros(segments)])
        return cls(pts, tube_radius, closed=True)

    @classmethod
    def along(cls, points, radius, profile: str = "uniform") -> Filament:
        """A filament through the vertices ``points`` ``(N + 1, 3)`` (or ``(N + 1, 2)``:
        in the plane z = 0) whose radius follows ``profile`` along its arclength."""
        pts = np.asarray(points, dtype=float)
        if pts.ndim == 2 and pts.shape[1] == 2:
            pts = np.column_stack([pts, np.zeros(len(pts))])
        h = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        s = np.cumsum(h) - 0.5 * h
        total = h.sum()
        return cls(pts, profile_radius(s - 0.5 * total, total, radius, profile))


def profile_radius(s_centred, length, radius, profile) -> np.ndarray:
    """Radius at arclengths ``s_centred`` from the middle of a filament of ``length``:
    ``spheroidal`` ``radius sqrt(1 - 4 s^2 / length^2)``, ``uniform``, or ``profile``
    itself when it is an array of radii relative to ``radius``, one per segment (a
    head on a tail, a taper)."""
    if not isinstance(profile, str):
        relative = np.asarray(profile, dtype=float)
        s = np.asarray(s_centred, dtype=float)
        if relative.shape != s.shape or not np.all(np.isfinite(relative) & (relative > 0)):
            raise InputError(
                f"a radius profile array needs one finite value > 0 per segment ({s.shape}), "
                f"got shape {relative.shape}"
            )
        return radius * relative
    if profile not in PROFILES:
        raise ParameterError(f"radius profile must be one of {PROFILES}, got {profile!r}")
    s = np.asarray(s_centred, dtype=float)
    if profile == "uniform":
        return np.full(s.shape, float(radius))
    return radius * np.sqrt(np.clip(1 - 4 * s**2 / length**2, 0.0, 1.0))


def _check_segments(segments) -> None:
    if not (isinstance(segments, (int, np.integer)) and 2 <= segments <= MAX_NODES):
        raise ParameterError(f"segments must be an integer from 2 to {MAX_NODES}, got {segments!r}")


@dataclass(frozen=True)
class Surface:
    """Force nodes on a closed surface: ``nodes`` ``(N, 3)`` (m), area ``weights``
    ``(N,)`` (m^2) and the regularized-Stokeslet blob size ``blob`` (m)."""

    nodes: np.ndarray
    weights: np.ndarray
    blob: float | np.ndarray

    @property
    def spacing(self) -> float:
        """Typical node spacing, sqrt(mean area per node) (m)."""
        return float(np.sqrt(np.mean(self.weights)))

    @classmethod
    def sphere(cls, radius, nodes: int, blob: float | None = None) -> Surface:
        """``nodes`` points on a sphere of ``radius`` about the origin (Fibonacci
        lattice, equal areas); the blob defaults to half the node spacing (the drag error
        is then O(blob / radius): +0.7% at 2000 nodes)."""
        return cls.spheroid(radius, radius, nodes, blob)

    @classmethod
    def spheroid(cls, semi_major, semi_minor, nodes: int, blob: float | None = None) -> Surface:
        """``nodes`` points on a prolate spheroid (semi-axes ``semi_major`` along x,
        ``semi_minor``) about the origin: a Fibonacci lattice of the unit sphere mapped
        by ``(cos t, sin t e) -> (a cos t, b sin t e)``, area weights from the map's
        Jacobian ``b sqrt(a^2 sin^2 t + b^2 cos^2 t)``; blobs default to half the local
        spacing, sqrt(weight) / 2."""
        a = require_positive("semi_major", semi_major)
        b = require_positive("semi_minor", semi_minor)
        _check_segments(nodes)
        k = np.arange(nodes) + 0.5
        z = 1 - 2 * k / nodes
        phi = np.pi * (1 + 5**0.5) * k
        rho = np.sqrt(1 - z * z)
        pts = np.column_stack([a * z, b * rho * np.cos(phi), b * rho * np.sin(phi)])
        weights = 4 * np.pi / nodes * b * np.sqrt(a**2 * rho**2 + b**2 * z**2)
        return cls(pts, weights, 0.5 * np.sqrt(weights) if blob is None else float(blob))
