"""Where the noise calibration of K estimation errs: a decomposition on the independent
generator (:mod:`undulate.estimate.independent`), whose clean shapes and noise are known.

For each seed it fits the noisy recording without correction and reports the noise's
actual inflation of the anisotropy ``a = (K - 1) / (K + 1)``, ``a_fit / a_true - 1``, next
to the mean inflation of parametric replicates built in several ways (and, for each, the
replicates' spread of ``a_fit / a_true``, against the spread over seeds of the actual
inflation, which the 95% interval should match):

- ``as built``: the estimator's own replicates (denoised recorded shapes moved at the
  uncorrected estimate, noise of the measured model);
- ``clean truth``: the generator's clean shapes moved at the true K, same noise model
  (the difference from ``as built`` is what the recording's residual noise, carried into
  the replicates' truth, costs);
- ``clean truth, generator noise``: the same with fresh noise of the generator's own
  family (the difference from ``clean truth`` is the measured noise model's error);
- ``clean truth, generator rho``: the measured model with the generator's frame
  correlation in place of the measured one (how much of the model's error is that).

It also prints the segment-angle noise left after smoothing along the body, exact (noisy
against clean skeletons) and as measured from the recording, and the measured frame
correlation against the generator's. Means over seeds with their standard errors.

    python benchmarks/diagnose_calibration.py --gait crawl --K 100 [--seeds 20] [--workers 2]
"""

from __future__ import annotations

import argparse
import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

import numpy as np

from _common import emit_report

NOISE = {"noise": 0.004, "noise_length": 0.05, "noise_time": 0.08}  # the generator's
FPS = 25.0
REPLICATES = 12
SETTINGS = {"window": 1.0, "substeps": 4, "refine": 4, "n_points": 49}


class GeneratorNoise:
    """Fresh noise of the independent generator's family, for replicates."""

    def __init__(self, length: float, points: int):
        self.sd = NOISE["noise"] * length
        self.length_points = NOISE["noise_length"] * (points - 1)
        self.time_frames = NOISE["noise_time"] * FPS
        self.rho = float(np.exp(-1 / self.time_frames))  # lag-one correlation between frames

    def perturb(self, xy, segments, rng):
        from undulate.estimate.independent import tracker_noise

        out = np.array(xy, dtype=float)
        for seg in segments:
            out[seg] += tracker_noise(
                out[seg].shape, self.sd, self.length_points, self.time_frames, rng
            )
        return out


def _gait(name: str):
    from undulate import gaits

    if name == "crawl":
        return gaits.celegans_crawl(length=1e-3, frequency=0.5, n_points=49)
    return gaits.celegans_swim(length=1e-3, frequency=2.0, n_points=49)


def _inflation(recording, prep, fit, K, noise, chosen, rng) -> tuple[float, float]:
    from undulate.estimate import fit as F

    bounds = (np.log(K / 2), np.log(K * 8))
    poses = fit.problem.predicted(K)[1]
    fits = F._replicate_fits(
        recording, prep, fit.problem, poses, noise, chosen, bounds, SETTINGS, REPLICATES, rng
    )
    a = F.anisotropy(np.exp([f.log_best for f in fits])) / F.anisotropy(K)
    return float(a.mean() - 1), float(a.std(ddof=1))


def _processed_angle_noise(noisy, clean) -> float:
    from undulate.estimate.noise import segment_vectors

    frames = np.concatenate([np.arange(s.start, s.stop) for s in noisy.segments])
    z = segment_vectors(noisy.xy[frames]) * np.conj(segment_vectors(clean.xy[frames]))
    return float(np.mean(np.angle(z) ** 2))


def one(job) -> dict:
    gait_name, K, seed = job
    from undulate.estimate import fit as F
    from undulate.estimate import independent_recording, prepare
    from undulate.estimate.preprocess import spread_step

    gait = _gait(gait_name)
    recording = independent_recording(gait, K, seed=seed)
    clean = independent_recording(gait, K, seed=seed, noise=0.0)  # same drops and swaps
    grid = np.geomspace(0.2, 1000.0, 181)
    prep, prep_clean = prepare(recording), prepare(clean)
    fit = F._fit(prep, grid, SETTINGS["window"], SETTINGS["substeps"], SETTINGS["refine"])
    fit_clean = F._fit(
        prep_clean, grid, SETTINGS["window"], SETTINGS["substeps"], SETTINGS["refine"]
    )
    K_fit = float(np.exp(fit.log_best))
    rng = np.random.default_rng(seed)
    segments = fit.problem.segments
    chosen = range(0, len(segments), spread_step(segments, 2000))
    model = prep.noise
    generator = GeneratorNoise(gait.length, 49)
    return {
        "actual": float(F.anisotropy(K_fit) / F.anisotropy(K) - 1),
        "as built": _inflation(recording, prep, fit, K_fit, model, chosen, rng),
        "clean truth": _inflation(clean, prep_clean, fit_clean, K, model, chosen, rng),
        "clean truth, generator noise": _inflation(
            clean, prep_clean, fit_clean, K, generator, chosen, rng
        ),
        "clean truth, generator rho": _inflation(
            clean, prep_clean, fit_clean, K, replace(prep.noise, rho=generator.rho), chosen, rng
        ),
        "angle noise exact (rad2)": _processed_angle_noise(prep, prep_clean),
        "angle noise measured (rad2)": prep.noise.processed_angle_variance,
        "frame correlation measured": prep.noise.rho,
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gait", choices=["crawl", "swim"], default="crawl")
    parser.add_argument("--K", type=float, default=100.0)
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    jobs = [(args.gait, args.K, seed) for seed in range(args.seeds)]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(one, jobs))
    report = {}
    for key in rows[0]:
        values = np.array([row[key] for row in rows])
        if values.ndim == 2:  # replicates: mean inflation and spread
            report[f"{key}: sd of replicates"] = {"mean": float(values[:, 1].mean()), "se": 0.0}
            values = values[:, 0]
        report[key] = {
            "mean": float(values.mean()),
            "se": float(values.std(ddof=1) / np.sqrt(len(values))),
        }
    actual = np.array([row["actual"] for row in rows])
    report["actual: sd over seeds"] = {"mean": float(actual.std(ddof=1)), "se": 0.0}
    report["frame correlation of the generator"] = {
        "mean": GeneratorNoise(1.0, 49).rho,
        "se": 0.0,
    }
    if not args.json:  # one line per quantity: mean +- standard error
        report = {key: f"{v['mean']:.4g} ± {v['se']:.2g}" for key, v in report.items()}
    emit_report({f"{args.gait} K={args.K:g}, {args.seeds} seeds": report}, args.json, width=30)


if __name__ == "__main__":
    main()
