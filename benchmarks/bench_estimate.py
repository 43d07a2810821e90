"""Accuracy, interval coverage and speed of K estimation over seeded synthetic repeats.

For each case (crawl at K = 6, swim at K = 1.5, crawl at K = 27; 49-point skeletons at
25 fps for 20 s, Gaussian noise of 0.4% of body length, 5% of frames missing) it makes
``--repeats`` recordings with seeds 0, 1, ... and prints the median and worst relative
error, the fraction within the issue's tolerance (10%, 10%, 15%), the coverage of the 95%
interval, its median relative width, and seconds per estimate.

    python benchmarks/bench_estimate.py [--repeats 50] [--workers 2] [--json]
"""

from __future__ import annotations

import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from _common import emit_report

CASES = (("crawl", 6.0, 0.10), ("swim", 1.5, 0.10), ("crawl", 27.0, 0.15))


def one(job):
    name, K, seed = job
    from undulate import gaits
    from undulate.estimate import estimate_k, synthetic_recording

    gait = (
        gaits.celegans_crawl(length=1e-3, frequency=0.5, n_points=193)
        if name == "crawl"
        else gaits.celegans_swim(length=1e-3, frequency=2.0, n_points=193)
    )
    rec = synthetic_recording(gait, K, seed=seed)
    t0 = time.perf_counter()
    est = estimate_k(rec, seed=seed)
    return name, K, est.K, est.ci95, time.perf_counter() - t0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=50)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    jobs = [(name, K, seed) for name, K, _ in CASES for seed in range(args.repeats)]
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(one, jobs))
    report = {}
    for name, K, tolerance in CASES:
        mine = [r for r in results if r[0] == name and r[1] == K]
        est = np.array([np.nan if r[2] is None else r[2] for r in mine])
        err = np.abs(est / K - 1)
        lo = np.array([r[3][0] or 0.0 for r in mine])
        hi = np.array([np.inf if r[3][1] is None else r[3][1] for r in mine])
        report[f"{name} K={K:g}"] = {
            "repeats": len(mine),
            "median_relative_error": float(np.nanmedian(err)),
            "max_relative_error": float(np.nanmax(err)),
            "within_tolerance": float(np.mean(err <= tolerance)),
            "tolerance": tolerance,
            "ci95_coverage": float(np.mean((lo <= K) & (K <= hi))),
            "median_ci95_relative_width": float(np.median((hi - lo) / K)),
            "lower_bound_only": int(np.isnan(est).sum()),
            "seconds_per_estimate": float(np.mean([r[4] for r in mine])),
        }
    emit_report(report, args.json, width=28)


if __name__ == "__main__":
    main()
