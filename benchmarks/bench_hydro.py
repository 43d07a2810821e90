"""Throughput of the non-local Stokes models: node-steps per second of a free swimmer
(a travelling wave, theta0 = 1 rad, one wave, a/L = 0.02) in local drag through the
(3N+6) system, slender-body theory and regularized Stokeslets, beside the planar
local-drag solver on the same shapes, all in this run; and the resistance of a sphere
of blobs against its node count by the dense LU and by preconditioned GMRES (direct
product; with fmm3dpy also the FMM product), with the fitted crossover size.

    python benchmarks/bench_hydro.py [--json]
"""

from __future__ import annotations

import argparse

from _common import best_time, emit_report


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--steps", type=int, default=40)
    parser.add_argument("--sphere-nodes", type=int, nargs="+", default=[1000, 2000, 3000])
    args = parser.parse_args()

    from undulate.gaits.waves import travelling_wave
    from undulate.hydro import (
        LocalDrag,
        RegularizedStokeslets,
        SlenderBody,
        Surface,
        resistance,
    )
    from undulate.hydro.swim import swim_shapes
    from undulate.media import ResistiveMedium
    from undulate.solver import solve_shapes

    report = {}
    mu, radius = 1e-3, 0.02
    for segments in (40, 80, 160):
        gait = travelling_wave(1.0, 1.0, 1.0, 1.0, segments + 1)
        shapes = gait.shapes(gait.times(1, args.steps))
        work = segments * args.steps
        local = LocalDrag.slender_body_limit(mu, 1.0, radius)
        cases = {
            "planar_local_drag": lambda s=shapes, m=local: solve_shapes(
                s, ResistiveMedium(m.c_par, m.c_perp)
            ),
            "rft_3n6": lambda s=shapes, m=local: swim_shapes(s, m, radius),
            "sbt": lambda s=shapes: swim_shapes(s, SlenderBody(mu), radius),
            "stokeslets": lambda s=shapes: swim_shapes(
                s, RegularizedStokeslets(mu), radius, "uniform"
            ),
        }
        row = {}
        for name, fn in cases.items():
            fn()  # compile
            row[f"{name}_node_steps_per_s"] = work / best_time(fn, 2)
        row["sbt_over_planar"] = (
            row["sbt_node_steps_per_s"] / row["planar_local_drag_node_steps_per_s"]
        )
        report[f"swimmer_{segments}_segments"] = row
    import numpy as np

    from undulate.hydro.iterative import fmm_available

    sphere, sizes = {}, np.array(args.sphere_nodes)
    model = RegularizedStokeslets(mu)
    methods = ["dense", "gmres"] + (["fmm"] if fmm_available() else [])
    times = {m: [] for m in methods}
    for nodes in sizes:
        body = Surface.sphere(1.0, int(nodes))
        for method in methods:
            if method == "fmm" and nodes > sizes[0]:
                continue  # FMM3D's per-product overhead: one size shows it
            times[method].append(
                best_time(lambda b=body, m=method: resistance(b, model, method=m), 1)
            )
            sphere[f"{method}_seconds_{nodes}_nodes"] = times[method][-1]
    dense = np.polyfit(np.log(sizes), np.log(times["dense"]), 1)
    gmres = np.polyfit(np.log(sizes), np.log(times["gmres"]), 1)
    sphere["dense_exponent"], sphere["gmres_exponent"] = float(dense[0]), float(gmres[0])
    if dense[0] > gmres[0]:
        sphere["fitted_crossover_nodes"] = float(
            np.exp((gmres[1] - dense[1]) / (dense[0] - gmres[0]))
        )
    report["sphere_resistance"] = sphere
    emit_report(report, args.json)


if __name__ == "__main__":
    main()
