"""Cilia rows above a wall at scale: the flow pumped per cilium against the number of
cilia and the phase lag between neighbours, and the cost of the dense and the
matrix-free (GMRES) solves side by side.

    python benchmarks/bench_cilia.py [--cilia 1 4 16 64] [--lags 0 0.1 0.25]
        [--largest 200] [--phases 24] [--json]

Each cilium: 10 um long, radius 0.2 um (31 force nodes, blob sqrt(e) a), the asymmetric
beat of ``undulate cilia`` (asymmetry 0.5, amplitude 1.2 rad), 30 Hz, 5 um apart, water.
For every row size and lag: the flow per cilium (m^3/s) and per width, the power per
cilium, and the wall time of the dense solve and of GMRES (both from the same start, the
GMRES iterations per step), with the two flows' relative difference. ``--largest N``
adds one row of N cilia by GMRES alone (at N = 200, 6200 nodes: a dense mobility of
3 GB per step), its flow per cilium beside the others'.
"""

from __future__ import annotations

import argparse
import time

from _common import emit_report

KWARGS = {"length": 10e-6, "radius": 0.2e-6, "spacing": 5e-6, "asymmetry": 0.5}


def _run(cilia: int, lag: float, phases: int, solver: str) -> tuple[dict, float]:
    from undulate.hydro.pump import cilia_carpet

    t0 = time.perf_counter()
    result = cilia_carpet(cilia=cilia, phase_lag=lag, phases=phases, solver=solver, **KWARGS)
    return result, time.perf_counter() - t0


def case(cilia: int, lag: float, phases: int, dense: bool = True) -> dict:
    gmres, gmres_s = _run(cilia, lag, phases, "iterative")
    out = {
        "nodes": cilia * 31,
        "flow_per_cilium_m3_s": gmres["flow_rate_per_cilium"],
        "flow_per_width_m2_s": gmres["flow_rate_per_width"],
        "power_per_cilium_W": gmres["power"] / cilia,
        "gmres_seconds": gmres_s,
        "gmres_iterations_mean": sum(gmres["gmres_iterations"]) / phases,
        "gmres_residual_max": max(gmres["gmres_residuals"]),
    }
    if dense:
        lu, lu_s = _run(cilia, lag, phases, "dense")
        out["dense_seconds"] = lu_s
        out["dense_over_gmres_seconds"] = lu_s / gmres_s
        out["flow_relative_difference"] = gmres["flow_rate"] / lu["flow_rate"] - 1
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cilia", type=int, nargs="+", default=[1, 4, 16, 64])
    parser.add_argument("--lags", type=float, nargs="+", default=[0.0, 0.1, 0.25])
    parser.add_argument("--largest", type=int, default=200)
    parser.add_argument("--phases", type=int, default=24)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    _run(2, 0.1, 4, "iterative")  # compile / load the kernels
    _run(2, 0.1, 4, "dense")
    report = {
        f"{n} cilia, lag {lag:g}": case(n, lag, args.phases)
        for n in args.cilia
        for lag in args.lags
    }
    if args.largest:
        lag = max(args.lags)
        report[f"{args.largest} cilia, lag {lag:g} (GMRES only)"] = case(
            args.largest, lag, args.phases, dense=False
        )
    emit_report(report, args.json)


if __name__ == "__main__":
    main()
