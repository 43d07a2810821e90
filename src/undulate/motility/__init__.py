"""Populations of run-and-tumble bacteria and the runs and tumbles of measured 3D tracks.

- :mod:`.population`: the model as data (:class:`RunTumble`, :class:`TurnAngles`,
  :class:`Field`), :func:`simulate_population` (compiled, seeded) and
  :func:`population_summary`;
- :mod:`.theory`: effective diffusivity, chemotactic drift, the Schnitzer limit, the
  persistent-walk MSD;
- :mod:`.tracks`: the tumble detector, censored run times, synthetic tracks and the
  detector's score;
- :mod:`.kernels`: the compiled population step.
"""

from .population import (
    Field,
    RunTumble,
    TurnAngles,
    population_summary,
    simulate_population,
)
from .tracks import DetectorSettings, analyse_tracks, score_detector, synthetic_tracks

__all__ = [
    "DetectorSettings",
    "Field",
    "RunTumble",
    "TurnAngles",
    "analyse_tracks",
    "population_summary",
    "score_detector",
    "simulate_population",
    "synthetic_tracks",
]
