"""Points per second of a `simulate` sweep: on the local Dask cluster, as a serial loop in
one process, and as separate `undulate` calls (the shell loop a sweep replaces).

The sweep has --points points (K from 0.5 to 20, 2 cycles of the sinusoid at 100 frames
per cycle); the separate calls run the first --cli-points of them (each pays the start-up
of Python, NumPy, Numba's cache and xarray). All three give the same numbers.

    python benchmarks/bench_sweep.py [--points 200] [--cli-points 10] [--workers 2] [--json]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import emit_report


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=200)
    parser.add_argument("--cli-points", type=int, default=10)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)

    import numpy as np
    from click.testing import CliRunner

    from undulate.cli import main as cli
    from undulate.sweep import SweepSpec, command_line, run

    K = [float(k) for k in np.geomspace(0.5, 20.0, args.points)]
    spec = SweepSpec.from_dict(
        {
            "command": "simulate",
            "fixed": {"gait": "sinusoid", "cycles": 2, "frames-per-cycle": 100},
            "grid": {"K": K},
        }
    )
    calls = [command_line("simulate", p) for p in spec.points()]
    CliRunner().invoke(cli, calls[0])  # compile / load the cache
    t0 = time.perf_counter()
    serial = [json.loads(CliRunner().invoke(cli, c).output)["speed"] for c in calls]
    t_serial = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        ds = run(spec, Path(tmp) / "sweep.zarr", workers=args.workers)
        t_sweep = time.perf_counter() - t0
        same = bool(np.array_equal(ds["speed"].values, np.array(serial)))
    n_cli = min(args.cli_points, len(calls))
    t0 = time.perf_counter()
    for c in calls[:n_cli]:
        subprocess.run([sys.executable, "-m", "undulate", *c], capture_output=True, check=True)
    t_cli = time.perf_counter() - t0
    report = {
        "sweep (local Dask cluster, start-up included)": {
            "points_per_s": len(calls) / t_sweep,
            "wall_s": t_sweep,
            "equal_to_serial_to_the_last_digit": same,
        },
        "serial loop in one process": {"points_per_s": len(calls) / t_serial, "wall_s": t_serial},
        "separate undulate calls": {"points_per_s": n_cli / t_cli, "points": n_cli},
    }
    report["ratios"] = {
        "sweep_over_cli_calls": (len(calls) / t_sweep) / (n_cli / t_cli),
        "sweep_over_serial": t_serial / t_sweep,
    }
    emit_report(report, args.json, width=36)


if __name__ == "__main__":
    main()
