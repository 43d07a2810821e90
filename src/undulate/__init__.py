"""undulate: undulatory locomotion at low Reynolds number.

The package is laid out by layers (see DESIGN.md): ``geometry``, ``media``, ``bodies``,
``gaits``, ``solver``, ``theory``, ``io``, ``figures`` and ``cli``. Importing ``undulate``
itself is cheap; heavy dependencies (Numba, xarray, matplotlib) load with the layer that
needs them.
"""

__version__ = "0.1.0"

__all__ = ["__version__"]
