"""``undulate drag``: the resistance of a rigid spheroid, torus or helix in RFT,
slender-body theory or regularized Stokeslets."""

from __future__ import annotations

import click

from ._common import (
    POSITIVE,
    Number,
    Numbers,
    emit,
    helix_from_options,
    helix_options,
    run_guarded,
)


@click.command("drag")
@click.option(
    "--body",
    "shape",
    type=click.Choice(["spheroid", "torus", "helix"]),
    default="spheroid",
    show_default=True,
)
@click.option(
    "--semi-axes",
    type=Numbers(2, "A,B", positive=True),
    default="5e-6,0.5e-6",
    show_default=True,
    help="Spheroid semi-axes A,B (m), A along the symmetry axis, A >= B.",
)
@click.option(
    "--radii",
    type=Numbers(2, "A,B", positive=True),
    default="5e-6,0.25e-6",
    show_default=True,
    help="Torus centreline and tube radii CENTRE,TUBE (m).",
)
@helix_options
@click.option(
    "--hydro",
    type=click.Choice(["rft", "sbt", "stokeslets"]),
    default="sbt",
    show_default=True,
    help="Local drag (consistent coefficients), slender-body theory, regularized Stokeslets.",
)
@click.option("--viscosity", type=POSITIVE, default=1e-3, show_default=True, help="Pa s.")
@click.option(
    "--nodes",
    type=Number(low=2, high=100_000, integer=True),
    default=200,
    show_default=True,
    help="Force nodes (segments of a filament; points of a spheroid's surface in "
    "stokeslets; above 8000 regularized Stokeslets are solved matrix-free by GMRES).",
)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON (SI).")
def command(**o):
    """Resistance of a rigid body: forces and torques per unit velocity.

    The spheroid's and helix's axis is x; the torus lies in the x-y plane and its
    "axial" direction is its normal. Slender-body theory uses a spheroidal radius
    profile for the spheroid (exact to O(b/a)^2), a uniform one for the torus and
    helix; regularized Stokeslets put blobs on the spheroid's surface, or along the
    centreline of the torus and helix with the blob sqrt(e) x radius (nodes no coarser
    than the blob). Closed forms appear under "exact": Chwang & Wu for the spheroid,
    the slender-body ring formulas for the torus.

    \b
      undulate drag --body spheroid --semi-axes 5e-6,0.5e-6 --hydro sbt --json
      undulate drag --body torus --radii 5e-6,0.25e-6 --nodes 400 --json
      undulate drag --body helix --hydro stokeslets --nodes 600 --json

    --json keys: resistance (6x6 about the centroid, (F, T) = -R (U, Omega)),
    force_axial, force_transverse (N s/m), torque_axial, torque_transverse (N s m),
    nodes, exact.
    """
    run_guarded(lambda: _run(o))


def _run(o):
    from ..hydro.drag import body_drag
    from ..summary import DRAG_UNITS

    helix = helix_from_options(o) if o["shape"] == "helix" else None
    result = body_drag(
        o["shape"],
        o["hydro"],
        o["viscosity"],
        int(o["nodes"]),
        semi_axes=o["semi_axes"],
        radii=o["radii"],
        helix=helix,
    )
    emit(result, o["as_json"], DRAG_UNITS)
