"""Flagellated swimmers in 3D, on the drag-element core of :mod:`undulate.bodies3d` and
:mod:`undulate.solver.core3d`.

- :mod:`.helix`: helical filaments, their drag coefficients and propulsion matrix;
- :mod:`.bacterium`: a cell body pushed by a motor-driven helix (E. coli), axial and
  drag-element models;
- :mod:`.sperm`: a head pushed by a beating tail (transverse, inextensible, helical).
"""

from .bacterium import Bacterium, CellBody, Motor, TorqueSpeedCurve, swim_axial, swim_elements
from .helix import Helix
from .sperm import Beat, Sperm, swim_sperm

__all__ = [
    "Bacterium",
    "Beat",
    "CellBody",
    "Helix",
    "Motor",
    "Sperm",
    "TorqueSpeedCurve",
    "swim_axial",
    "swim_elements",
    "swim_sperm",
]
