"""``drag``: the resistance of a rigid spheroid, torus or helix in RFT, slender-body
theory or regularized Stokeslets."""

from __future__ import annotations

from ._params import LENGTH, VISCOSITY, Applies, Choice, Number, Numbers, Options, Param
from ._shared import HELIX_NAMES, HELIX_PARAMS, SOLVER_PARAMS, helix_from_options
from ._task import Task, finish

UNITS = {
    "body": "1",
    "hydro": "1",
    "nodes": "1",
    "resistance": "N s m-1 | N s | N s m (blocks UU, UO/OU, OO)",
    "force_axial": "N s m-1",
    "force_transverse": "N s m-1",
    "torque_axial": "N s m",
    "torque_transverse": "N s m",
    "exact.force_axial": "N s m-1",
    "exact.force_transverse": "N s m-1",
    "exact.torque_axial": "N s m",
    "exact.torque_transverse": "N s m",
    "viscosity": "Pa s",
    "solver": "1",
    "product": "1",
    "gmres_iterations": "1",
    "gmres_residuals": "1",
    "resolution_nodes": "1",
    "resolution_change": "1",
    "error_estimate": "1",
    "extrapolated.force_axial": "N s m-1",
    "extrapolated.force_transverse": "N s m-1",
    "extrapolated.torque_axial": "N s m",
    "extrapolated.torque_transverse": "N s m",
}

#: Two positive lengths A,B (m).
PAIR = Numbers(2, "A,B", positive=True, low=LENGTH.least, high=LENGTH.high)

PARAMS = (
    Param("shape", Choice(("spheroid", "torus", "helix")), "spheroid", flag="--body"),
    Param(
        "semi_axes",
        PAIR,
        (5e-6, 0.5e-6),
        "Spheroid semi-axes A,B (m), A along the symmetry axis, A >= B.  [default: 5e-6,0.5e-6]",
        unit="m",
        show_default=False,
    ),
    Param(
        "radii",
        PAIR,
        (5e-6, 0.25e-6),
        "Torus centreline and tube radii CENTRE,TUBE (m).  [default: 5e-6,0.25e-6]",
        unit="m",
        show_default=False,
    ),
    *HELIX_PARAMS,
    Param(
        "hydro",
        Choice(("rft", "sbt", "stokeslets")),
        "sbt",
        "Local drag (consistent coefficients), slender-body theory, regularized Stokeslets.",
    ),
    Param("viscosity", VISCOSITY, 1e-3, "Pa s.", unit="Pa s"),
    Param(
        "nodes",
        Number(low=2, high=100_000, integer=True),
        200,
        "Force nodes (segments of a filament; points of a spheroid's surface in "
        "stokeslets; --solver auto solves regularized Stokeslets matrix-free by GMRES "
        "above 2500).",
    ),
    *SOLVER_PARAMS,
)


#: Which options apply to which body: its own dimensions.
APPLIES = (
    Applies("shape", {"spheroid": ("semi_axes",), "torus": ("radii",), "helix": HELIX_NAMES}),
)


def drag(o: Options):
    """The 6x6 resistance of the rigid body and its axial and transverse entries, with
    the closed forms where known: :func:`~undulate.hydro.drag.body_drag`."""
    from ..hydro.drag import body_drag

    helix = helix_from_options(o) if o["shape"] == "helix" else None
    result = body_drag(
        o["shape"],
        o["hydro"],
        o["viscosity"],
        o["nodes"],
        semi_axes=o["semi_axes"],
        radii=o["radii"],
        helix=helix,
        solver=o["solver"],
        product=o["product"],
    )
    return finish("drag", result, UNITS)


TASK = Task(
    "drag",
    drag,
    PARAMS,
    UNITS,
    "The resistance of a rigid spheroid, torus or helix.",
    applies=APPLIES,
)
