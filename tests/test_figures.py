"""The Gray–Hancock figure: the qualitative claims of the review, measured."""

from __future__ import annotations

import csv

import numpy as np

from undulate.figures import load


def test_gray_hancock_panels(tmp_path):
    summary = load("gray-hancock").make(tmp_path, cycles=1.0, frames_per_cycle=80)
    err = summary["max_relative_error_vs_gray_hancock"]
    assert err["A"] < 0.05  # excellent agreement
    assert err["A"] < err["C"] < err["D"]  # realistic shapes disagree more
    assert err["D"] > 0.2  # poor agreement for the swim
    with open(tmp_path / "gray_hancock.csv") as fh:
        rows = list(csv.DictReader(fh))
    slip = np.array([float(r["slip_simulated"]) for r in rows])
    assert np.all((slip > 0) & (slip < 1))
