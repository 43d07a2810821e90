"""Compiled run-and-tumble population kernel (Numba, cached, parallel over cells).

Each cell is advanced through all steps of a call by one thread, drawing from its own
random stream (SplitMix64, Steele, Lea & Flood 2014), so a seed gives the same
population whatever the number of threads. Per step of length dt a cell

- runs: moves at speed v along its direction e, which diffuses on the sphere: a rotation
  by an angle whose cosine follows a von Mises-Fisher law of concentration kappa_r,
  chosen so that the mean cosine per step is ``exp(-2 D_r dt)``, the exact
  decorrelation of rotational diffusion over dt;
- ends its run with probability ``1 - exp(-lambda dt)``, ``lambda = lambda_0 -
  gain (m_2 - m_3)`` (clamped at zero), where ``m_1, m_2, m_3`` filter the concentration
  it senses through three first-order stages of time constant tau (the adapting
  two-lobe kernel: ``K(s) = gain (g_2 - g_3)(s)``, with g_n the n-stage impulse
  response), or, for the non-adapting response (``RESPONSE_ABSOLUTE``), ``lambda =
  lambda_0 - gain m_1`` (``K = gain g_1``, whose integral is ``gain``, not zero);
- tumbles for an exponential time of mean tau_t (none when tau_t = 0), not moving, and
  leaves it in a new direction at a turn angle drawn from the turn-angle table (inverse
  CDF), with a uniform azimuth.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

#: Columns of the per-cell state (the random streams are a separate uint64 array).
S_X, S_E, S_M = 0, 3, 6  # position (3), direction (3), filters m1, m2, m3
S_TUMBLING = 9  # 1 while tumbling
N_STATE = 10

#: Concentration fields (FIELD_GIVEN: one value per cell in ``field_params``, for a
#: single step: how a user's Python function is applied).
FIELD_NONE, FIELD_LINEAR, FIELD_POINT, FIELD_GIVEN, FIELD_PERIODIC = 0, 1, 2, 3, 4

#: Responses: the adapting two-lobe kernel, or the non-adapting one-lobe kernel.
RESPONSE_ADAPTING, RESPONSE_ABSOLUTE = 0, 1

#: Per-cell counters.
C_TUMBLES, C_RUN_TIME, C_TUMBLE_TIME, C_CLAMPED = 0, 1, 2, 3
N_COUNTERS = 4


@njit(cache=True, inline="always")
def _splitmix(state):
    """Next (state, output) of SplitMix64 (uint64 arithmetic wraps modulo 2^64)."""
    state = state + np.uint64(0x9E3779B97F4A7C15)
    z = state
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return state, z ^ (z >> np.uint64(31))


@njit(cache=True, inline="always")
def _uniform(state):
    """(state, u) with u uniform in (0, 1): the top 53 bits, offset by half a step."""
    state, z = _splitmix(state)
    return state, ((z >> np.uint64(11)) + 0.5) * (1.0 / 9007199254740992.0)


def seed_states(seed: int, cells: int) -> np.ndarray:
    """Starting states ``(cells,)`` uint64 of the cells' streams: the seed and each cell's
    index mixed by two SplitMix64 rounds, so neighbouring cells are uncorrelated."""
    with np.errstate(over="ignore"):
        states = np.uint64(seed) * np.uint64(0xD1B54A32D192ED03) + np.arange(
            cells, dtype=np.uint64
        ) * np.uint64(0x9E3779B97F4A7C15)
    return _mix(states)


@njit(cache=True)
def _mix(states):
    out = np.empty_like(states)
    for i in range(states.shape[0]):
        _, z = _splitmix(states[i])
        _, out[i] = _splitmix(z)
    return out


@njit(cache=True, inline="always")
def _vmf_cosine(state, kappa):
    """Cosine of the angle to the mean direction for a von Mises-Fisher law on S^2."""
    state, u = _uniform(state)
    if kappa > 700.0:  # e^{-2 kappa} underflows: the same formula without it
        return state, 1.0 + np.log(u) / kappa
    return state, 1.0 + np.log(u + (1.0 - u) * np.exp(-2.0 * kappa)) / kappa


@njit(cache=True, inline="always")
def _turn(e, cos_angle, state):
    """Turn unit vector e by the angle with this cosine about a uniformly random axis
    perpendicular to e (in place)."""
    state, u = _uniform(state)
    phi = 2.0 * np.pi * u
    # an orthonormal pair perpendicular to e
    if abs(e[0]) < 0.9:
        ax, ay, az = 0.0, e[2], -e[1]
    else:
        ax, ay, az = -e[2], 0.0, e[0]
    norm = np.sqrt(ax * ax + ay * ay + az * az)
    ax, ay, az = ax / norm, ay / norm, az / norm
    bx, by, bz = e[1] * az - e[2] * ay, e[2] * ax - e[0] * az, e[0] * ay - e[1] * ax
    sin_angle = np.sqrt(max(0.0, 1.0 - cos_angle * cos_angle))
    c, s = np.cos(phi), np.sin(phi)
    e[0] = cos_angle * e[0] + sin_angle * (c * ax + s * bx)
    e[1] = cos_angle * e[1] + sin_angle * (c * ay + s * by)
    e[2] = cos_angle * e[2] + sin_angle * (c * az + s * bz)
    norm = np.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2)
    e[0], e[1], e[2] = e[0] / norm, e[1] / norm, e[2] / norm
    return state


@njit(cache=True, inline="always")
def _concentration(field, params, x, y, z):
    """Concentration at (x, y, z): linear ``c0 + g x`` (params g, c0), a point source
    ``q / (4 pi r)`` at (px, py, pz) with strength q (params q, px, py, pz), or periodic
    ``c0 + A cos(2 pi x / L)`` (params A, L, c0)."""
    if field == FIELD_LINEAR:
        return params[1] + params[0] * x
    if field == FIELD_PERIODIC:
        return params[2] + params[0] * np.cos(2.0 * np.pi * x / params[1])
    if field == FIELD_POINT:
        r = np.sqrt((x - params[1]) ** 2 + (y - params[2]) ** 2 + (z - params[3]) ** 2)
        return params[0] / (4.0 * np.pi * max(r, 1e-12))
    return 0.0


@njit(cache=True, inline="always")
def _turn_cosine(table, state):
    """A turn-angle cosine by inverse CDF from ``table`` (cosines at equal probability
    steps, first 0, last 1 in probability), linear between entries."""
    state, u = _uniform(state)
    position = u * (table.shape[0] - 1)
    i = min(int(position), table.shape[0] - 2)
    f = position - i
    return state, (1.0 - f) * table[i] + f * table[i + 1]


@njit(cache=True, parallel=True)
def advance(
    state,
    rngs,
    counters,
    steps,
    dt,
    speed,
    base_rate,
    tumble_time,
    kappa_r,
    gain,
    tau,
    response,
    turn_table,
    field,
    field_params,
    sample_every,
    samples,
):
    """Advance every cell ``steps`` steps of ``dt`` in place on ``state`` (cells,
    N_STATE), its random streams ``rngs`` and ``counters``; every ``sample_every``
    steps the positions go to ``samples`` (n_samples, cells, 3), and the tumbling flag
    to a fourth column when ``samples`` has one."""
    cells = state.shape[0]
    leave = 1.0 - np.exp(-dt / tumble_time) if tumble_time > 0 else 1.0
    filter_rate = 1.0 - np.exp(-dt / tau) if tau > 0 else 1.0
    for cell in prange(cells):
        s = state[cell]
        rng = rngs[cell]
        e = s[S_E : S_E + 3]
        sample = 0
        for step in range(steps):
            if field == FIELD_GIVEN:
                c = field_params[cell]
            else:
                c = _concentration(field, field_params, s[0], s[1], s[2])
            s[S_M] += filter_rate * (c - s[S_M])
            s[S_M + 1] += filter_rate * (s[S_M] - s[S_M + 1])
            s[S_M + 2] += filter_rate * (s[S_M + 1] - s[S_M + 2])
            if s[S_TUMBLING] == 1.0:
                counters[cell, C_TUMBLE_TIME] += dt
                rng, u = _uniform(rng)
                if u < leave:
                    s[S_TUMBLING] = 0.0
                    rng, cos_angle = _turn_cosine(turn_table, rng)
                    rng = _turn(e, cos_angle, rng)
            else:
                counters[cell, C_RUN_TIME] += dt
                for i in range(3):
                    s[S_X + i] += speed * dt * e[i]
                if kappa_r > 0:
                    rng, cos_angle = _vmf_cosine(rng, kappa_r)
                    rng = _turn(e, cos_angle, rng)
                if response == RESPONSE_ABSOLUTE:
                    rate = base_rate - gain * s[S_M]
                else:
                    rate = base_rate - gain * (s[S_M + 1] - s[S_M + 2])
                if rate < 0:
                    rate = 0.0
                    counters[cell, C_CLAMPED] += 1
                rng, u = _uniform(rng)
                if u < 1.0 - np.exp(-rate * dt):
                    counters[cell, C_TUMBLES] += 1
                    if tumble_time > 0:
                        s[S_TUMBLING] = 1.0
                    else:
                        rng, cos_angle = _turn_cosine(turn_table, rng)
                        rng = _turn(e, cos_angle, rng)
            if (step + 1) % sample_every == 0 and sample < samples.shape[0]:
                for i in range(3):
                    samples[sample, cell, i] = s[S_X + i]
                if samples.shape[2] == 4:
                    samples[sample, cell, 3] = s[S_TUMBLING]
                sample += 1
        rngs[cell] = rng


@njit(cache=True, parallel=True)
def pooled_msd(xyz, offsets, lags):
    """Time-averaged mean-square displacement at each lag (frames), pooled over the
    tracks stored one after another in ``xyz`` (frames, 3), track k being rows
    ``offsets[k]:offsets[k + 1]``; tracks no longer than a lag drop out of it (NaN
    where none is longer)."""
    out = np.empty(lags.shape[0])
    for i in prange(lags.shape[0]):
        lag = lags[i]
        total, count = 0.0, 0
        for k in range(offsets.shape[0] - 1):
            for f in range(offsets[k], offsets[k + 1] - lag):
                d0 = xyz[f + lag, 0] - xyz[f, 0]
                d1 = xyz[f + lag, 1] - xyz[f, 1]
                d2 = xyz[f + lag, 2] - xyz[f, 2]
                total += d0 * d0 + d1 * d1 + d2 * d2
                count += 1
        out[i] = total / count if count else np.nan
    return out
