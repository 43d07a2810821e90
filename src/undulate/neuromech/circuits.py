"""The circuits of the review's CPG figure, runnable and measured alike.

- ``half-centre``: two mutually inhibiting units that escape by adaptation (fatigue of
  the active one releases the other): Matsuoka (1985), :class:`.oscillators.Matsuoka`.
- ``nematode``: the simplified nematode circuit, excitatory units E_L, E_R (tonic drive
  s) exciting inhibitory units I_L, I_R that inhibit the opposite E (our rate-model
  form of the review's sketch):

      tau_E u_E,i' = -u_E,i - w y_I,j + s - beta v_i,   tau_a v_i' = -v_i + y_E,i,
      tau_I u_I,i' = -u_I,i + y_E,i,                    y = max(0, u).

  Without adaptation (beta = 0) the loop is a two-stage reciprocal inhibition: it
  settles, with both sides equal (weak inhibition) or one side winning (strong), and
  does not oscillate; with enough adaptation it does. :func:`nematode_region` maps where.
- ``lamprey-segment``: one segment of Ekeberg's (1993) network (MN, EIN, CIN, LIN per
  side; parameter tables recalled, unverified), :func:`.oscillators.ekeberg_segment`.
- ``lamprey-chain``: a chain of phase oscillators keeping a fixed lag per segment
  (Cohen, Holmes & Rand 1982), :func:`.oscillators.phase_chain`.

Every measure comes from :func:`alternation`: frequency (upward crossings of left minus
right), left-right correlation, duty cycle (share of the period the left output is
above 10% of its peak), and ``oscillates`` with the reason when it does not.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from .oscillators import Matsuoka, _ekeberg_traces, phase_chain

CIRCUITS = ("half-centre", "nematode", "lamprey-segment", "lamprey-chain")


def alternation(t, left, right, transient: float) -> dict:
    """Rhythm of two outputs after ``transient``: ``frequency`` (Hz, or per time unit),
    ``left_right_correlation``, ``duty_cycle`` and ``oscillates`` / ``reason``."""
    keep = t >= transient
    t, left, right = t[keep], left[keep], right[keep]
    late = slice(len(t) // 2, None)
    swing = float(np.ptp((left - right)[late]))
    scale = float(max(np.abs(left).max(), np.abs(right).max(), 1e-12))
    out = left - right
    up = np.flatnonzero((out[:-1] < 0) & (out[1:] >= 0))
    if swing < 1e-3 * scale or len(up) < 3:
        winner = "one side stays active" if abs(np.mean(out[late])) > 0.1 * scale else "both settle"
        return {
            "oscillates": False,
            "reason": f"no sustained alternation ({winner})",
            "frequency": None,
            "left_right_correlation": None,
            "duty_cycle": None,
        }
    period = float(np.mean(np.diff(t[up])))
    corr = float(np.corrcoef(left, right)[0, 1]) if min(left.std(), right.std()) > 0 else None
    return {
        "oscillates": True,
        "reason": None,
        "frequency": 1.0 / period,
        "left_right_correlation": corr,
        "duty_cycle": float(np.mean(left > 0.1 * left.max())),
    }


def nematode_traces(
    drive=1.0, w=2.5, beta=2.5, tau_e=0.25, tau_i=0.1, tau_a=0.5, duration=40.0, dt=1e-3
):
    """Times and the two excitatory outputs ``(frames, 2)`` of the nematode circuit."""
    from scipy.integrate import solve_ivp

    def rhs(_t, x):
        ue, ui, v = x[:2], x[2:4], x[4:]
        ye, yi = np.maximum(ue, 0), np.maximum(ui, 0)
        due = (-ue - w * yi[::-1] + drive - beta * v) / tau_e
        dui = (-ui + ye) / tau_i
        dv = (-v + ye) / tau_a
        return np.concatenate([due, dui, dv])

    t = np.arange(0.0, duration, dt)
    sol = solve_ivp(rhs, (0, t[-1]), [0.1, 0, 0, 0, 0, 0], t_eval=t, rtol=1e-8, atol=1e-10)
    return sol.t, np.maximum(sol.y[:2].T, 0.0)


def nematode_region(weights, adaptations, drive=1.0, duration=30.0) -> np.ndarray:
    """``oscillates`` (bool, ``(len(adaptations), len(weights))``) of the nematode circuit
    over the inhibition weight and the adaptation gain."""
    out = np.zeros((len(adaptations), len(weights)), dtype=bool)
    for i, beta in enumerate(adaptations):
        for j, w in enumerate(weights):
            t, y = nematode_traces(drive, w, beta, duration=duration, dt=5e-3)
            out[i, j] = alternation(t, y[:, 0], y[:, 1], duration / 3)["oscillates"]
    return out


def run(
    circuit: str, drive: float = 1.0, segments: int = 100, duration: float | None = None
) -> dict:
    """Run ``circuit`` (one of :data:`CIRCUITS`) and measure it; ``traces`` holds the
    times and the left and right outputs (chains: the phases)."""
    if circuit not in CIRCUITS:
        raise ParameterError(f"circuit must be one of {CIRCUITS}, got {circuit!r}")
    if not (np.isfinite(drive) and drive > 0):
        raise ParameterError(f"--drive must be finite and > 0, got {drive!r}")
    if circuit == "half-centre":
        model = Matsuoka(s=drive)
        t, y = model.simulate(duration or 40.0)
        result = alternation(t, y[:, 0], y[:, 1], 10.0)
        result["conditions_met"] = model.oscillates()
        return result | {"traces": (t, y[:, 0], y[:, 1]), "time_unit": "tau units"}
    if circuit == "nematode":
        t, y = nematode_traces(drive, duration=duration or 40.0)
        return alternation(t, y[:, 0], y[:, 1], 10.0) | {
            "traces": (t, y[:, 0], y[:, 1]),
            "time_unit": "tau units",
        }
    if circuit == "lamprey-segment":
        t, left, right = _ekeberg_traces(drive, duration or 3.0)
        return alternation(t, left, right, 1.0) | {"traces": (t, left, right), "time_unit": "s"}
    if not (isinstance(segments, (int, np.integer)) and 2 <= segments <= 1000):
        raise ParameterError(f"--segments must be an integer from 2 to 1000, got {segments!r}")
    theta, summary = phase_chain(n=segments, frequency=drive, duration=duration or 200.0)
    return {
        "oscillates": True,
        "reason": None,
        "frequency": summary["frequency"],
        "left_right_correlation": None,
        "duty_cycle": None,
        "phase_lag_per_segment": summary["lag_per_segment"],
        "phase_lag_sd": summary["lag_sd"],
        "waves_per_body": summary["waves_per_body"],
        "direction": summary["direction"],
        "traces": (np.arange(segments), theta, theta),
        "time_unit": "s",
    }
