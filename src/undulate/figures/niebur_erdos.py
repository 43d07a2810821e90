"""Niebur-Erdos-style crawling in a groove: forward speed over wave speed against K.

A head oscillator and a stretch-receptor relay (each segment copies the bend of the one in
front after a delay) drive the BBC body; the drag ratio K = C_perp / C_par of the groove is
swept with C_par fixed at agar's. Forward speed over wave speed rises from near 0 at
K ~ 1 towards 1 as K grows, and follows the exact resistive-force result for an infinite
wave of the same shapes, 1 - 1 / (1 + (K - 1) <sin^2 psi>) (already in the toolkit), from
slightly below (the body is finite). A reconstruction in the spirit of Niebur & Erdos
(1991), not a replication of their model.
"""

from __future__ import annotations

import numpy as np

from .. import geometry, theory
from ..neuromech import centre_line, worm_gait
from ..neuromech.relay import simulate_relay_worm
from ._common import save_figure, save_table, subplots

TITLE = "Niebur-Erdos-style crawling: speed over wave speed rises towards 1 with K"
K_VALUES = (1.5, 3.0, 10.0, 40.0, 150.0, 1000.0)


def make(out_dir, K_values=K_VALUES, duration: float = 22.0, transient: float = 12.0) -> dict:
    rows = []
    for K in K_values:
        ds = simulate_relay_worm(K, duration)
        g = worm_gait(ds, transient)
        shapes = geometry.to_body_frame(centre_line(ds)[ds["time"].values >= transient])[0]
        sin2 = float(np.mean(np.sin(geometry.tangent_angles(shapes)) ** 2))
        rft = float(1 - theory.infinite_wave_slip_ratio(K, sin2))
        rows.append(
            [
                K,
                g["speed_over_wave_speed"],
                rft,
                g["frequency"],
                g["wavelength"],
                g["wave_direction"],
            ]
        )
    fig, ax = subplots(figsize=(6, 4.5))
    K = np.array([r[0] for r in rows])
    ax.semilogx(K, [r[1] for r in rows], "ko-", label="simulated (head oscillator + relay)")
    ax.semilogx(K, [r[2] for r in rows], "r--", label="RFT, infinite wave of the same shapes")
    ax.axhline(1.0, color="0.6", lw=1)
    ax.set_xlabel("K = C_perp / C_par (groove)")
    ax.set_ylabel("forward speed / wave speed")
    ax.set_title("Niebur-Erdos-style reconstruction on the BBC body", fontsize=10)
    ax.legend(fontsize=8)
    paths = save_figure(fig, out_dir, "niebur_erdos")
    paths.append(
        save_table(
            out_dir,
            "niebur_erdos",
            [
                "K",
                "speed_over_wave_speed",
                "rft_infinite_wave",
                "frequency_Hz",
                "wavelength_L",
                "wave_direction",
            ],
            rows,
        )
    )
    return {
        "files": paths,
        "speed_over_wave_speed": {f"{r[0]:g}": r[1] for r in rows},
        "rft": {f"{r[0]:g}": r[2] for r in rows},
    }
