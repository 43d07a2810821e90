"""Estimated against true K on synthetic recordings with tracker noise.

Recordings made by the simulator (C. elegans crawl at 0.5 Hz and swim at 2 Hz, 1 mm,
49-point skeletons at 25 fps for 20 s, Gaussian noise of 0.4% of the body length on every
coordinate, 5% of frames missing) are given to :func:`undulate.estimate.estimate_k`; the
estimate and its 95% interval are plotted against the K that made them, across
1.2 <= K <= 50. Where the slip is too small to resolve, only a lower bound is drawn.
"""

from __future__ import annotations

import numpy as np

from .. import gaits
from ..estimate import estimate_k, synthetic_recording
from ._common import save_figure, save_table, subplots

TITLE = "K estimation: estimated against true K on noisy synthetic recordings"
K_VALUES = (1.2, 1.5, 2.0, 3.0, 4.5, 6.0, 10.0, 18.0, 27.0, 50.0)


def _waveforms():
    return {
        "crawl": gaits.celegans_crawl(length=1e-3, frequency=0.5, n_points=193),
        "swim": gaits.celegans_swim(length=1e-3, frequency=2.0, n_points=193),
    }


def make(
    out_dir, K_values=K_VALUES, duration: float = 20.0, calibrate: int = 12, seed: int = 0
) -> dict:
    fig, ax = subplots(figsize=(6.5, 6))
    rows = []
    for offset, (name, gait) in zip((0.97, 1.03), _waveforms().items(), strict=True):
        for i, K in enumerate(K_values):
            rec = synthetic_recording(gait, K, duration=duration, seed=seed + 1000 * i)
            est = estimate_k(rec, calibrate=calibrate, seed=seed + i)
            lo, hi = est.ci95
            rows.append([name, K, est.K, lo, hi, est.lower_bound])
        data = [r for r in rows if r[0] == name]
        x = np.array([r[1] for r in data]) * offset
        k = np.array([np.nan if r[2] is None else r[2] for r in data])
        lo = np.array([r[3] for r in data], dtype=float)
        hi = np.array([np.nan if r[4] is None else r[4] for r in data])
        err = np.vstack([k - lo, hi - k])
        ax.errorbar(x, k, yerr=err, fmt="o", ms=4, capsize=2, label=f"{name} (95% interval)")
        bound = np.array([r[5] is not None for r in data])
        if bound.any():
            ax.plot(x[bound], lo[bound], "^", color="k", label=f"{name}: lower bound only")
    span = [min(K_values) / 1.3, max(K_values) * 1.3]
    ax.loglog(span, span, "k:", lw=1, label="estimate = truth")
    ax.fill_between(span, np.array(span) * 0.9, np.array(span) * 1.1, color="0.9", label="+-10%")
    ax.set_xlabel("true K")
    ax.set_ylabel("estimated K")
    ax.set_title("noise 0.4% L, 5% frames missing, 25 fps, 20 s", fontsize=10)
    ax.legend(fontsize=8, loc="upper left")
    paths = save_figure(fig, out_dir, "k_estimation")
    paths.append(
        save_table(
            out_dir,
            "k_estimation",
            ["waveform", "K_true", "K_estimated", "ci95_low", "ci95_high", "lower_bound"],
            rows,
        )
    )
    errors = [abs(r[2] / r[1] - 1) for r in rows if r[2] is not None]
    covered = [(r[3] or 0) <= r[1] <= (r[4] or np.inf) for r in rows]
    return {
        "files": paths,
        "max_relative_error": max(errors) if errors else None,
        "covered": int(sum(covered)),
        "estimates": len(rows),
    }
