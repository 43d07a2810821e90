"""undulate: undulatory locomotion at low Reynolds number.

The package is laid out by layers (see ``docs/architecture.md``): ``geometry``, ``media``,
``bodies``, ``gaits``, ``solver``, ``geometric``, ``dissipation``, ``classic``,
``estimate``, ``neuromech``, ``kinematics``, ``theory``, ``analysis``, ``io``, ``viz``,
``figures`` and ``cli``. Importing ``undulate`` itself is cheap: each layer is imported
on first use (``undulate.io``, ``undulate.solver``...), with its heavy dependencies
(Numba, xarray, matplotlib).
"""

from __future__ import annotations

import importlib

from ._version import __version__

#: Layers importable as attributes of the package (loaded lazily, PEP 562).
SUBMODULES = (
    "analysis",
    "bodies",
    "classic",
    "cli",
    "dissipation",
    "errors",
    "estimate",
    "figures",
    "gaits",
    "geometric",
    "geometry",
    "io",
    "kinematics",
    "media",
    "neuromech",
    "solver",
    "summary",
    "theory",
    "viz",
)

__all__ = ["SUBMODULES", "__version__", *SUBMODULES]


def __getattr__(name: str):
    if name in SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(__all__)
