"""Taylor's swimming sheet: a 2D periodic Stokes problem solved spectrally.

The sheet ``y = b sin(k x - w t)`` carries a wave at speed ``c = w / k`` and swims the
other way. In the frame of the wave the flow above it is steady, the sheet is fixed,
``y = b sin(k xi)``, and its material slides along it, so the sheet is a streamline. The
stream function (Stokes: biharmonic, periodic in xi, uniform far away) is

    psi = (U - c) y + sum_{n=1}^{M} exp(-n k y) [(A_n + B_n y) cos(n k xi)
                                                 + (C_n + D_n y) sin(n k xi)],

U the swimming speed (the fluid far away relative to the sheet's material). At 2M + 1
collocation points on the sheet: ``psi = psi_0`` (unknown) and the velocity along the
sheet equals the material's: a square system for U, psi_0 and the 4M coefficients.

Kinematics: ``inextensible`` (material moves along the sheet at the uniform arclength
speed ``c Lambda / lambda``, Lambda the arclength of one wavelength; Taylor 1951:
``U / c = eps^2 / 2 (1 - 19/16 eps^2) + O(eps^6)``, eps = b k) or ``transverse``
(material points move only across the sheet's mean line; the same ``eps^2 / 2`` and a
different eps^4 term).

References
----------
Taylor, G. I. (1951). Analysis of the swimming of microscopic organisms. Proc. R. Soc.
Lond. A 209, 447-461.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError

KINEMATICS = ("inextensible", "transverse")


def sheet_speed(
    amplitude_wavenumber: float, kinematics: str = "inextensible", modes: int = 24
) -> dict:
    """Swimming speed over wave speed, ``U / c``, of Taylor's sheet with ``eps = b k``,
    from ``modes`` Fourier modes; also the collocation residual and the change from
    ``modes / 2`` modes (its convergence)."""
    eps = float(amplitude_wavenumber)
    if not (np.isfinite(eps) and 0 < eps <= 1.0):
        raise ParameterError(
            f"amplitude x wavenumber must be in (0, 1], got {amplitude_wavenumber!r}"
        )
    if kinematics not in KINEMATICS:
        raise ParameterError(f"kinematics must be one of {KINEMATICS}, got {kinematics!r}")
    if not (isinstance(modes, (int, np.integer)) and 4 <= modes <= 200):
        raise ParameterError(f"modes must be an integer from 4 to 200, got {modes!r}")
    speed, residual = _solve(eps, kinematics, modes)
    coarse, _ = _solve(eps, kinematics, modes // 2)
    return {
        "speed_over_wave_speed": speed,
        "taylor": 0.5 * eps**2 * (1 - 19 / 16 * eps**2),
        "modes": modes,
        "change_from_half_the_modes": abs(speed - coarse),
        "residual": residual,
        "kinematics": kinematics,
        "amplitude_wavenumber": eps,
    }


def _solve(eps: float, kinematics: str, modes: int) -> tuple[float, float]:
    """(U / c, max residual) with k = c = 1."""
    points = 2 * modes + 1
    xi = 2 * np.pi * np.arange(points) / points
    y = eps * np.sin(xi)
    slope = eps * np.cos(xi)
    norm = np.sqrt(1 + slope**2)
    tx, ty = 1 / norm, slope / norm
    if kinematics == "inextensible":
        fine = np.linspace(0, 2 * np.pi, 4097)
        arclength = np.trapezoid(np.sqrt(1 + (eps * np.cos(fine)) ** 2), fine)
        along = np.full(points, -arclength / (2 * np.pi))
    else:
        along = -norm
    n = np.arange(1, modes + 1)[None, :]
    decay = np.exp(-n * y[:, None])
    cos, sin = np.cos(n * xi[:, None]), np.sin(n * xi[:, None])
    yy = y[:, None]
    # columns: U, psi_0, A_n, B_n, C_n, D_n
    psi = np.hstack(
        [
            y[:, None],
            -np.ones((points, 1)),
            decay * cos,
            decay * yy * cos,
            decay * sin,
            decay * yy * sin,
        ]
    )
    du = np.hstack(
        [
            np.ones((points, 1)),
            np.zeros((points, 1)),
            -n * decay * cos,
            decay * (1 - n * yy) * cos,
            -n * decay * sin,
            decay * (1 - n * yy) * sin,
        ]
    )
    dv = np.hstack(
        [
            np.zeros((points, 2)),
            n * decay * sin,
            n * decay * yy * sin,
            -n * decay * cos,
            -n * decay * yy * cos,
        ]
    )
    tangential = tx[:, None] * du + ty[:, None] * dv
    M = np.vstack([psi, tangential])
    rhs = np.concatenate([y, along + tx])  # move the -c y (and -c u) terms to the right
    solution = np.linalg.solve(M, rhs)
    residual = float(np.abs(M @ solution - rhs).max())
    return float(solution[0]), residual
