"""Resistive media: the local drag law f = -C v of a slender element or a sphere.

A slender element with unit tangent t feels, per unit length,
``C = c_par t t^T + c_perp (I - t t^T)`` with ``K = c_perp / c_par``; a sphere of radius a
feels ``C = 6 pi mu a I`` (Stokes). A medium is fully described here by ``c_par``,
``c_perp`` (Pa s = N s / m^2) and optionally a viscosity (for spheres). "Anomalous-K"
media (gels, agar grooves, granular beds) are simply media with any K > 0, including
K < 1 and K >> 1; only K matters for the path of an inextensible body.
"""

from __future__ import annotations

from dataclasses import dataclass

from . import theory
from .errors import ParameterError, require_positive


@dataclass(frozen=True)
class ResistiveMedium:
    """A linear resistive-force medium.

    Attributes:
        c_par: tangential drag per unit length (Pa s).
        c_perp: normal drag per unit length (Pa s).
        viscosity: dynamic viscosity (Pa s) for Stokes spheres, or None if undefined
            (e.g. a gel described only by its drag coefficients).
        name: a label for outputs.
    """

    c_par: float
    c_perp: float
    viscosity: float | None = None
    name: str = "custom"

    def __post_init__(self):
        object.__setattr__(self, "c_par", require_positive("c_par", self.c_par))
        object.__setattr__(self, "c_perp", require_positive("c_perp", self.c_perp))
        if self.viscosity is not None:
            object.__setattr__(self, "viscosity", require_positive("viscosity", self.viscosity))

    @property
    def K(self) -> float:
        """Drag anisotropy K = c_perp / c_par (dimensionless)."""
        return self.c_perp / self.c_par

    @classmethod
    def from_K(cls, K: float, c_par: float = 1.0, name: str | None = None) -> ResistiveMedium:
        """A medium of drag ratio K (any K > 0) with tangential drag ``c_par`` (default 1)."""
        K = require_positive("K", K)
        return cls(c_par=c_par, c_perp=K * c_par, name=name or f"K={K:g}")

    @classmethod
    def lighthill(cls, viscosity: float, radius: float, wavelength: float) -> ResistiveMedium:
        """Newtonian fluid, Lighthill's coefficients (see :func:`theory.lighthill_coefficients`)."""
        c_par, c_perp = theory.lighthill_coefficients(viscosity, radius, wavelength)
        return cls(c_par, c_perp, viscosity=viscosity, name=f"Lighthill mu={viscosity:g} Pa s")

    @classmethod
    def cox(cls, viscosity: float, radius: float, length: float) -> ResistiveMedium:
        """Newtonian fluid, Cox's slender-rod coefficients (see :func:`theory.cox_coefficients`)."""
        c_par, c_perp = theory.cox_coefficients(viscosity, radius, length)
        return cls(c_par, c_perp, viscosity=viscosity, name=f"Cox mu={viscosity:g} Pa s")

    @classmethod
    def gray_hancock(cls, viscosity: float, radius: float, wavelength: float) -> ResistiveMedium:
        """Newtonian fluid, Gray & Hancock's coefficients."""
        c_par, c_perp = theory.gray_hancock_coefficients(viscosity, radius, wavelength)
        return cls(c_par, c_perp, viscosity=viscosity, name=f"Gray-Hancock mu={viscosity:g} Pa s")

    def sphere_drag(self, radius: float) -> float:
        """Stokes drag coefficient 6 pi mu a of a sphere in this medium (N s / m)."""
        if self.viscosity is None:
            raise ParameterError(f"medium {self.name!r} has no viscosity; spheres need one")
        return theory.stokes_drag_coefficient(self.viscosity, radius)

    def describe(self) -> dict:
        """Parameters as a JSON-ready dict (SI units)."""
        return {
            "name": self.name,
            "c_par": self.c_par,
            "c_perp": self.c_perp,
            "K": self.K,
            "viscosity": self.viscosity,
        }


#: C. elegans (radius 40 um) in water (1 mPa s), Lighthill with a 1.5 mm body wavelength:
#: c_par = 3.29e-3, c_perp = 5.22e-3 Pa s (Boyle, Berri & Cohen 2012; references.md §2).
WATER = ResistiveMedium(
    *theory.lighthill_coefficients(viscosity=1e-3, radius=40e-6, wavelength=1.5e-3),
    viscosity=1e-3,
    name="water",
)

#: Agar surface, Boyle, Berri & Cohen (2012): c_par = 3.2, c_perp = 128 Pa s, K = 40
#: (recalled values, references.md §2 [R]).
AGAR = ResistiveMedium(c_par=3.2, c_perp=128.0, name="agar")

PRESETS = {"water": WATER, "agar": AGAR}
