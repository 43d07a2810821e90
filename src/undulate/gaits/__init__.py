"""Prescribed shape sequences in the body frame.

- :mod:`.waves`: undulatory gaits (lateral sinusoid, tangent-angle travelling waves,
  C. elegans crawl and swim) as shapes ``(frames, points, 2)`` over time;
- :mod:`.swimmers`: the classic model swimmers (scallops, push-me-pull-you, Purcell's
  three-link swimmer, the three-sphere swimmer) as shape families over a few shape
  coordinates, with closed strokes through them.
"""

from .swimmers import (
    FAMILIES,
    LinkChain,
    PushMePullYou,
    Scallop,
    ShapeFamily,
    ThreeSphere,
    circle,
    ellipse,
    polygon,
    reciprocal,
    square,
)
from .waves import (
    BUILTIN,
    DEFAULT_FREQUENCY,
    Gait,
    LateralSinusoid,
    TangentAngleGait,
    builtin,
    celegans_crawl,
    celegans_crawl_idealised,
    celegans_swim,
    travelling_wave,
)

__all__ = [
    "BUILTIN",
    "DEFAULT_FREQUENCY",
    "FAMILIES",
    "Gait",
    "LateralSinusoid",
    "LinkChain",
    "PushMePullYou",
    "Scallop",
    "ShapeFamily",
    "TangentAngleGait",
    "ThreeSphere",
    "builtin",
    "celegans_crawl",
    "celegans_crawl_idealised",
    "celegans_swim",
    "circle",
    "ellipse",
    "polygon",
    "reciprocal",
    "square",
    "travelling_wave",
]
