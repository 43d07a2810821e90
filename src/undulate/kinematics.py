"""Gait kinematics of any sequence of body shapes: simulated worms and recorded skeletons.

From centre lines ``(frames, points, 2)`` (point 0 the head) and times, following the
method of the BBC model notes (docs/models.md, gait measures): the curvature kymograph kappa(s, t);
the Hilbert phase of kappa along time at every s; the undulation frequency from the mean
rate of that phase, fitted away from the record's ends (and, as a check, the FFT peak of
mid-body curvature); the wavelength
``lambda = 2 pi ds / <dphase>`` from the mean neighbour-to-neighbour phase difference over
s in [0.15, 0.85] L; the curvature amplitude; the speed of the centroid; the direction of
the wave and the ratio of speed to wave speed.

Curvature comes from the tangent angles of the centre line, or from body-axis angles the
caller supplies (e.g. the rod orientations of the BBC body, whose centre line also shears).
"""

from __future__ import annotations

import numpy as np

from . import geometry
from .errors import InputError


def curvature_kymograph(points, axis_angle=None) -> tuple[np.ndarray, np.ndarray]:
    """Curvature ``(frames, n)`` (1/m) and the arclength of its samples from the head (m).

    Without ``axis_angle``: at the interior points of the centre line. With
    ``axis_angle`` ``(frames, points)`` (rad): ``d angle / ds`` between neighbouring
    points, at segment midpoints.
    """
    p = geometry.as_curves(points, "centre lines", min_points=5)
    s = geometry.cumulative_arclength(p).mean(axis=0)
    if axis_angle is None:
        return geometry.curvature(p), s[1:-1]
    angle = np.unwrap(np.asarray(axis_angle, dtype=float), axis=1)
    if angle.shape != p.shape[:2]:
        raise InputError(f"axis_angle must be {p.shape[:2]}, got {angle.shape}")
    return np.diff(angle, axis=1) / np.diff(s), 0.5 * (s[1:] + s[:-1])


def _analytic(signal: np.ndarray) -> np.ndarray:
    from scipy.signal import hilbert

    return hilbert(signal - signal.mean(axis=0, keepdims=True), axis=0)


def gait(points, time, transient: float = 0.0, axis_angle=None, region=(0.15, 0.85)) -> dict:
    """Gait measures of the frames after ``transient`` seconds (see the module docstring).

    Returns ``frequency`` (Hz), ``frequency_fft`` (Hz), ``wavelength`` (body lengths),
    ``speed`` (m/s), ``amplitude`` (mid-body kappa L, half its 5-95 percentile range),
    ``wave_direction`` (``head-to-tail`` or ``tail-to-head``), ``speed_over_wave_speed``.
    """
    p = geometry.as_curves(points, "centre lines", min_points=5)
    t = np.asarray(time, dtype=float)
    keep = t >= t[0] + transient
    if keep.sum() < 8:
        raise InputError(f"only {int(keep.sum())} frames after the {transient:g} s transient")
    angle = None if axis_angle is None else np.asarray(axis_angle, dtype=float)[keep]
    p, t = p[keep], t[keep]
    kappa, s = curvature_kymograph(p, angle)
    L = float(np.median(geometry.body_length(p)))
    inside = (s >= region[0] * L) & (s <= region[1] * L)
    phase = np.unwrap(np.angle(_analytic(kappa[:, inside])), axis=0)
    steps = np.angle(np.exp(1j * np.diff(phase, axis=1)))  # neighbour differences in (-pi, pi]
    along = float(np.mean(steps)) / float(np.mean(np.diff(s[inside])))
    # phase rate: least-squares slope over the central 80% of frames (the Hilbert phase is
    # distorted near the ends of the record)
    centre = slice(len(t) // 10, len(t) - len(t) // 10)
    rate = float(np.polyfit(t[centre], phase[centre].mean(axis=1), 1)[0])
    frequency = abs(rate) / (2 * np.pi)
    wavelength = 2 * np.pi / abs(along) / L if along != 0 else np.inf
    mid = kappa.shape[1] // 2
    spectrum = np.abs(np.fft.rfft(kappa[:, mid] - kappa[:, mid].mean()))
    freqs = np.fft.rfftfreq(len(t), float(np.median(np.diff(t))))
    centroid = geometry.centroid(p)
    speed = float(np.linalg.norm(centroid[-1] - centroid[0]) / (t[-1] - t[0]))
    wave_speed = frequency * wavelength * L
    amplitude = float(0.5 * np.diff(np.percentile(kappa[:, mid], [5, 95]))[0] * L)
    frequency_fft = float(freqs[1:][np.argmax(spectrum[1:])])
    coherence = float(np.abs(np.mean(np.exp(1j * steps))))
    problem = _no_gait(amplitude, frequency, frequency_fft, coherence, float(t[-1] - t[0]))
    result = {
        "frequency": frequency,
        "frequency_fft": frequency_fft,
        "wavelength": float(wavelength),
        "speed": speed,
        "amplitude": amplitude,
        # the phase grows in time; falling along the body means the wave runs head to tail
        "wave_direction": "head-to-tail" if along * rate < 0 else "tail-to-head",
        "speed_over_wave_speed": speed / wave_speed if wave_speed > 0 else None,
        "body_length": L,
        "transient": float(transient),
        "frames": len(t),
        "duration_analysed": float(t[-1] - t[0]),
        "wave_coherence": coherence,
        "warnings": [],
    }
    if problem:
        result.update(
            dict.fromkeys(
                (
                    "frequency",
                    "frequency_fft",
                    "wavelength",
                    "wave_direction",
                    "speed_over_wave_speed",
                )
            )
        )
        result["warnings"] = [f"no gait: {problem}; frequency and wavelength are not defined"]
    return result


#: Below this mid-body curvature amplitude (kappa L) the body is not undulating.
MIN_AMPLITUDE = 0.1
#: Hilbert-phase and FFT frequencies further apart than this fraction: no steady rhythm.
MAX_FREQUENCY_DISAGREEMENT = 0.25
#: Below this mean resultant length of the neighbour phase steps there is no coherent
#: travelling wave (1: one wave, 0: phases at random along the body).
MIN_WAVE_COHERENCE = 0.5


def _no_gait(amplitude, frequency, frequency_fft, coherence, duration) -> str | None:
    """Why the measured undulation is not a gait, or None when it is one. The two
    frequencies may differ by the FFT's bin width 1 / duration as well."""
    if not amplitude >= MIN_AMPLITUDE:
        return f"the undulation has collapsed (amplitude {amplitude:.2g} < {MIN_AMPLITUDE} kappa L)"
    allowed = max(MAX_FREQUENCY_DISAGREEMENT * max(frequency, frequency_fft), 1.0 / duration)
    if not abs(frequency - frequency_fft) <= allowed:
        return (
            f"no steady rhythm (Hilbert {frequency:.3g} Hz and FFT {frequency_fft:.3g} Hz "
            "frequencies disagree)"
        )
    if not coherence >= MIN_WAVE_COHERENCE:
        return (
            f"no coherent travelling wave (phase coherence {coherence:.2f} < {MIN_WAVE_COHERENCE})"
        )
    return None
