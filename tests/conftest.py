"""Shared fixtures: the recordings in ../shared/data (skipped with a reason when absent)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("UNDULATE_DATA", ROOT.parent / "shared" / "data"))


@pytest.fixture
def data_dir() -> Path:
    if not DATA.is_dir():
        pytest.skip(f"recordings not found at {DATA} (set UNDULATE_DATA; CI has ../shared/data)")
    return DATA


def chain_from_angles(angles: np.ndarray, segment: float = 1.0) -> np.ndarray:
    """An exactly inextensible polyline: equal segments with tangent angles ``angles``
    ``(frames, segments)``; returns ``(frames, segments+1, 2)``."""
    steps = segment * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    zero = np.zeros((*angles.shape[:-1], 1, 2))
    return np.concatenate([zero, np.cumsum(steps, axis=-2)], axis=-2)
