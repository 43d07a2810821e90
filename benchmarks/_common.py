"""Helpers shared by the benchmark scripts: timing and printing their reports."""

from __future__ import annotations

import time

import numpy as np


def best_time(fn, repeats: int = 3) -> float:
    """Best wall-clock time (s) of ``repeats`` calls of ``fn``."""
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def print_cases(report: dict, width: int = 34) -> None:
    """Print ``{case: {key: value}}``, floats to 4 significant figures."""
    for case, values in report.items():
        print(case)
        for key, value in values.items():
            shown = f"{value:.4g}" if isinstance(value, float) else value
            print(f"  {key:>{width}}: {shown}")


def emit_report(report: dict, as_json: bool, width: int = 34) -> None:
    """Print a benchmark report as JSON or as indented cases."""
    import json

    if as_json:
        print(json.dumps(report, indent=2))
    else:
        print_cases(report, width)
