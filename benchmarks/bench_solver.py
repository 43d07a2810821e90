"""Throughput of the exact solver against a plain NumPy path and the relaxation method.

Prints point-frames per second (points per body x frames solved per second of wall time)
and the ratios. ``--json`` prints ``exact_point_frames_per_s``,
``numpy_point_frames_per_s`` and ``relaxation_point_frames_per_s`` (plus details).

    python benchmarks/bench_solver.py [--frames 100000] [--points 64] [--K 10] [--json]
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from _common import best_time


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=100_000)
    parser.add_argument("--points", type=int, default=64)
    parser.add_argument("--K", type=float, default=10.0)
    parser.add_argument("--numpy-frames", type=int, default=20_000)
    parser.add_argument("--relaxation-frames", type=int, default=2_000)
    parser.add_argument("--tolerance", type=float, default=1e-8)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)

    import numba

    from undulate import gaits
    from undulate.bodies import filament
    from undulate.media import ResistiveMedium
    from undulate.solver import solve_shapes
    from undulate.solver.reference import solve_elements_numpy

    gait = gaits.celegans_crawl(n_points=args.points)
    shapes = np.ascontiguousarray(gait.shapes(gait.times(args.frames / 100, 100)))
    medium = ResistiveMedium.from_K(args.K)
    solve_shapes(shapes[:3], medium)  # compile / load the cache
    solve_shapes(shapes[:3], medium, method="relaxation")

    pf = args.points
    n_exact = shapes.shape[0] - 1
    t_exact = best_time(lambda: solve_shapes(shapes, medium), args.repeats)
    sub = shapes[: args.numpy_frames + 1]
    t_numpy = best_time(lambda: solve_elements_numpy(filament(sub, medium)), args.repeats)
    rel = shapes[: args.relaxation_frames + 1]
    t_relax = best_time(
        lambda: solve_shapes(rel, medium, method="relaxation", tolerance=args.tolerance), 1
    )
    its = solve_shapes(rel, medium, method="relaxation", tolerance=args.tolerance).iterations

    result = {
        "exact_point_frames_per_s": pf * n_exact / t_exact,
        "numpy_point_frames_per_s": pf * (sub.shape[0] - 1) / t_numpy,
        "relaxation_point_frames_per_s": pf * (rel.shape[0] - 1) / t_relax,
        "frames": n_exact,
        "points": pf,
        "K": args.K,
        "relaxation_tolerance": args.tolerance,
        "relaxation_mean_iterations": float(its.mean()),
        "threads": numba.get_num_threads(),
    }
    result["exact_over_numpy"] = (
        result["exact_point_frames_per_s"] / result["numpy_point_frames_per_s"]
    )
    result["exact_over_relaxation"] = (
        result["exact_point_frames_per_s"] / result["relaxation_point_frames_per_s"]
    )
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print(f"{n_exact} frames x {pf} points, K = {args.K:g}, {result['threads']} threads")
    for key in ("exact", "numpy", "relaxation"):
        print(f"  {key:>10}: {result[key + '_point_frames_per_s']:.3e} point-frames/s")
    print(f"  exact / numpy      = {result['exact_over_numpy']:.1f}x")
    print(
        f"  exact / relaxation = {result['exact_over_relaxation']:.1f}x "
        f"(relaxation: {result['relaxation_mean_iterations']:.0f} iterations per frame "
        f"to {args.tolerance:g})"
    )


if __name__ == "__main__":
    main()
