"""A Niebur-Erdos-style worm (Niebur & Erdos 1991), reconstructed on the BBC body.

**A reconstruction in the spirit of the paper, not a replication** (spec
docs/models.md, Niebur–Erdős; details of the original are unverified): a
head oscillator drives the first segments, and stretch receptors pass each segment's bend
to the segment behind after a delay, so the bend travels head to tail without a
distributed pattern generator. In a groove (large K = C_perp / C_par) the body slides
along its own track and forward speed approaches the wave speed.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from . import kernels
from .body import AGAR_TOTAL, WormBody
from .simulate import (
    _check_run,
    _initial_state,
    _integrator,
    _mechanics,
    newton_counters,
    rods_dataset,
    run_in_chunks,
)


def simulate_relay_worm(
    K: float = 40.0,
    duration: float = 12.0,
    *,
    c_par_total: float = AGAR_TOTAL[0],
    frequency: float = 0.5,
    wavelength: float = 0.7,
    head_segments: int = 4,
    gain: float = 20.0,
    amplitude: float = 0.3,
    tau_m: float = 0.01,
    body: WormBody | None = None,
    dt: float = 1e-3,
    substeps: int = 1,
    order: int = 2,
    tolerance: float = 1e-9,
    sample_rate: float = 25.0,
    progress: bool = False,
):
    """Simulate the reconstruction in a medium of drag ratio ``K`` (whole-body tangential
    drag ``c_par_total``, N s/m). The relay delay per segment is chosen for a wave of
    ``wavelength`` body lengths at ``frequency``: ``delay = 1 / (f N_seg lambda)``
    (the muscles and mechanics add their own lag, so measure the wave you get).
    Returns an ``xarray.Dataset`` like :func:`~undulate.neuromech.simulate_worm`'s
    (``x``, ``y``, ``phi``)."""
    body = body or WormBody()
    if (
        not K > 0
        or not frequency > 0
        or not wavelength > 0
        or not 1 <= head_segments < body.n_segments
    ):
        raise ParameterError(
            "need K, frequency, wavelength > 0 and 1 <= head_segments < n_segments"
        )
    _check_run(duration, dt, substeps, order, tolerance)
    delay = 1.0 / (frequency * body.n_segments * wavelength)
    delay_steps = max(1, round(delay / dt))
    steps = round(duration / dt)
    sample_every = max(1, round(1.0 / (sample_rate * dt)))
    mech = _mechanics(body, c_par_total, K * c_par_total, True)
    integ = _integrator(dt, substeps, order, tolerance)
    drive = kernels.RelayDrive(
        int(head_segments),
        float(frequency),
        float(gain),
        int(delay_steps),
        float(amplitude),
        float(tau_m),
    )
    half = np.full(body.n_segments, 0.5)
    state = _initial_state(body.straight_state().ravel(), 1, half, half.copy())
    history = np.zeros((delay_steps + 1, body.n_segments))
    out = np.zeros((steps // sample_every, 3 * body.rods))
    work = kernels.workspace(mech)

    def chunk(first: int, n: int) -> int:
        view = out[first // sample_every : (first + n) // sample_every]
        return kernels.run_relay(
            state, history, n, first, integ, mech, drive, work, view, sample_every
        )

    run_in_chunks(chunk, steps, integ, sample_every, progress)
    return rods_dataset(
        out,
        body,
        sample_every * dt,
        {},
        {
            "model": "Niebur-Erdos-style reconstruction on the BBC body (not a replication)",
            "medium": f"K={K:g}",
            "K": K,
            "relay_delay_s": delay_steps * dt,
            "head_frequency_Hz": frequency,
            "gain": gain,
            **newton_counters(work),
        },
    )
