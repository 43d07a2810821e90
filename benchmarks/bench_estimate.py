"""Accuracy, interval coverage and speed of K estimation over seeded repeats, on recordings
from the independent generator (continuous RFT, no shared discretisation with the
estimator; :mod:`undulate.estimate.independent`) with tracker-like errors: noise of 0.4%
of the body length correlated along the body (0.05 L) and in time (80 ms), 3% of frames
dropped plus two bursts of 8, 1% head-tail swaps; 49-point skeletons at 25 fps for 20 s.

For each gait (crawl 0.5 Hz, swim 2 Hz) and K it prints the bias (median and mean of
K_hat / K - 1) and the spread (sd) of K_hat / K - 1 over seeds, the coverage of the 95%
interval and its median relative width, how often only a lower bound was given and
whether it held, and seconds per estimate. ``--generator solver`` makes the recordings
with the estimator's own solver instead (a consistency check, not an accuracy one).

    python benchmarks/bench_estimate.py [--repeats 50] [--K 1.2 1.5 ...] [--workers 2] [--json]
"""

from __future__ import annotations

import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from _common import emit_report

K_VALUES = (1.2, 1.5, 2.0, 3.0, 6.0, 10.0, 27.0, 50.0, 100.0)


def _gait(name: str, points: int):
    from undulate import gaits

    if name == "crawl":
        return gaits.celegans_crawl(length=1e-3, frequency=0.5, n_points=points)
    return gaits.celegans_swim(length=1e-3, frequency=2.0, n_points=points)


def one(job):
    name, K, seed, generator = job
    from undulate.estimate import estimate_k, independent_recording, synthetic_recording

    if generator == "independent":
        rec = independent_recording(_gait(name, 49), K, seed=seed)
    else:
        rec = synthetic_recording(_gait(name, 193), K, seed=seed)
    t0 = time.perf_counter()
    est = estimate_k(rec, seed=seed)
    return name, K, est.K, est.ci95, est.lower_bound, time.perf_counter() - t0


def summarise(results, name, K) -> dict:
    mine = [r for r in results if r[0] == name and r[1] == K]
    est = np.array([np.nan if r[2] is None else r[2] for r in mine])
    lo = np.array([r[3][0] or 0.0 for r in mine])
    hi = np.array([np.inf if r[3][1] is None else r[3][1] for r in mine])
    bound = np.array([r[4] is not None for r in mine])
    held = [r[4] <= K for r in mine if r[4] is not None]
    rel = est / K - 1
    return {
        "repeats": len(mine),
        "median_bias": float(np.nanmedian(rel)) if np.isfinite(rel).any() else None,
        "mean_bias": float(np.nanmean(rel)) if np.isfinite(rel).any() else None,
        "sd_relative_error": float(np.nanstd(rel, ddof=1)) if np.isfinite(rel).sum() > 1 else None,
        "ci95_coverage": float(np.mean((lo <= K) & (K <= hi))),
        "median_ci95_relative_width": float(np.median((np.minimum(hi, 1e9) - lo) / K)),
        "lower_bound_only": int(bound.sum()),
        "lower_bound_held": float(np.mean(held)) if held else None,
        "seconds_per_estimate": float(np.mean([r[5] for r in mine])),
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=50)
    parser.add_argument("--K", type=float, nargs="+", default=list(K_VALUES))
    parser.add_argument("--gaits", nargs="+", default=["crawl", "swim"])
    parser.add_argument("--generator", choices=["independent", "solver"], default="independent")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    jobs = [
        (name, K, seed, args.generator)
        for name in args.gaits
        for K in args.K
        for seed in range(args.repeats)
    ]
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(one, jobs))
    report = {f"{name} K={K:g}": summarise(results, name, K) for name in args.gaits for K in args.K}
    emit_report(report, args.json, width=28)


if __name__ == "__main__":
    main()
