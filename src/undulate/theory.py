"""Closed-form results of low-Reynolds-number locomotion (SI units throughout).

Sources are cited per function; see also ``docs/models.md``.
"""

from __future__ import annotations

import numpy as np

from .errors import ParameterError, require_positive


def reynolds_number(density: float, speed: float, length: float, viscosity: float) -> float:
    """Re = rho U L / mu (dimensionless); density kg/m^3, speed m/s, length m, viscosity Pa s."""
    return density * abs(speed) * length / require_positive("viscosity", viscosity)


def stokes_drag_coefficient(viscosity: float, radius: float) -> float:
    """Stokes' law for a sphere, ``F = 6 pi mu a U``.

    Parameters
    ----------
    viscosity : float
        Dynamic viscosity mu (Pa s).
    radius : float
        Sphere radius a (m).

    Returns
    -------
    float
        ``6 pi mu a`` (N s/m).

    References
    ----------
    Stokes (1851).
    """
    return 6 * np.pi * require_positive("viscosity", viscosity) * require_positive("radius", radius)


def stokes_rotational_drag(viscosity: float, radius: float) -> float:
    """Rotational Stokes drag of a sphere, ``T = 8 pi mu a^3 Omega``.

    Parameters
    ----------
    viscosity, radius : float
        mu (Pa s) and a (m), as in :func:`stokes_drag_coefficient`.

    Returns
    -------
    float
        ``8 pi mu a^3`` (N m s).

    References
    ----------
    Lamb (1932), ch. XI.
    """
    return (
        8
        * np.pi
        * require_positive("viscosity", viscosity)
        * require_positive("radius", radius) ** 3
    )


def _log_ratio(name: str, numerator: float, radius: float) -> float:
    ratio = numerator / require_positive("radius", radius)
    if ratio <= np.e:
        raise ParameterError(f"{name}/radius = {ratio:.3g} is too small for slender-body theory")
    return float(np.log(ratio))


def lighthill_coefficients(viscosity: float, radius: float, wavelength: float):
    """Lighthill's drag per unit length of a slender filament.

    ``c_perp = 4 pi mu / (ln(2q/a) + 1/2)``, ``c_par = 2 pi mu / ln(2q/a)``, with
    ``q = 0.09 Lambda`` and the wavelength Lambda measured along the body.

    Parameters
    ----------
    viscosity : float
        Dynamic viscosity mu (Pa s).
    radius : float
        Filament radius a (m), much smaller than q.
    wavelength : float
        Wavelength Lambda along the body (m).

    Returns
    -------
    tuple of float
        ``(c_par, c_perp)`` (Pa s).

    Raises
    ------
    ParameterError
        Where ``2q / a <= e``: too thick for slender-body theory.

    References
    ----------
    Lighthill (1976).
    """
    mu = require_positive("viscosity", viscosity)
    log = _log_ratio("2q", 2 * 0.09 * require_positive("wavelength", wavelength), radius)
    return 2 * np.pi * mu / log, 4 * np.pi * mu / (log + 0.5)


def cox_coefficients(viscosity: float, radius: float, length: float):
    """Cox's drag per unit length of a slender rod of length L.

    ``c_perp = 4 pi mu / (ln(L/a) + 1/2)``, ``c_par = 2 pi mu / (ln(L/a) - 1/2)``.

    Parameters
    ----------
    viscosity : float
        mu (Pa s).
    radius : float
        Rod radius a (m).
    length : float
        Rod length L (m).

    Returns
    -------
    tuple of float
        ``(c_par, c_perp)`` (Pa s) of the rod.

    References
    ----------
    Cox (1970).
    """
    mu = require_positive("viscosity", viscosity)
    log = _log_ratio("length", require_positive("length", length), radius)
    return 2 * np.pi * mu / (log - 0.5), 4 * np.pi * mu / (log + 0.5)


def gray_hancock_coefficients(viscosity: float, radius: float, wavelength: float):
    """Gray & Hancock's drag per unit length of a waving filament.

    ``c_perp = 4 pi mu / (ln(2 lambda/a) + 1/2)``,
    ``c_par = 2 pi mu / (ln(2 lambda/a) - 1/2)``.

    Parameters
    ----------
    viscosity : float
        mu (Pa s).
    radius : float
        Filament radius a (m).
    wavelength : float
        Wavelength lambda (m).

    Returns
    -------
    tuple of float
        ``(c_par, c_perp)`` (Pa s) of the filament at that wavelength.

    References
    ----------
    Gray & Hancock (1955).
    """
    mu = require_positive("viscosity", viscosity)
    log = _log_ratio("2 wavelength", 2 * require_positive("wavelength", wavelength), radius)
    return 2 * np.pi * mu / (log - 0.5), 4 * np.pi * mu / (log + 0.5)


def gray_hancock_B(amplitude, wavelength):
    """The mean squared slope of ``y = A sin(2 pi x / lambda)``, ``B = 2 pi^2 A^2 / lambda^2``.

    Parameters
    ----------
    amplitude, wavelength : float or array_like
        A and lambda (any one length unit).

    Returns
    -------
    float or numpy.ndarray
        B (dimensionless).

    References
    ----------
    Gray & Hancock (1955).
    """
    return 2 * np.pi**2 * np.asarray(amplitude) ** 2 / np.asarray(wavelength) ** 2


def gray_hancock_slip_ratio(K, amplitude, wavelength):
    """Gray–Hancock slip of a sinusoid, ``v_slip / v_wave = (B + 1) / (K B + 1)``.

    The forward speed is then ``v_prog = v_wave (1 - slip ratio) = v_wave (K - 1) B /
    (1 + K B)``, with B from :func:`gray_hancock_B`.

    Parameters
    ----------
    K : float or array_like
        Drag ratio c_perp / c_par.
    amplitude, wavelength : float or array_like
        A and lambda of ``y = A sin(2 pi x / lambda)``.

    Returns
    -------
    float or numpy.ndarray
        The slip ratio v_slip / v_wave of the sinusoid (dimensionless).

    References
    ----------
    Gray & Hancock (1955).
    """
    B = gray_hancock_B(amplitude, wavelength)
    return (B + 1) / (np.asarray(K) * B + 1)


def infinite_wave_slip_ratio(K, mean_sin2):
    """Exact RFT slip of an infinitely long periodic planar wave.

    ``v_slip / v_wave = 1 / (1 + (K - 1) <sin^2 psi>)``, psi the tangent angle to the
    swimming axis, the mean taken over arclength.

    Parameters
    ----------
    K : float or array_like
        Drag ratio c_perp / c_par.
    mean_sin2 : float or array_like
        ``<sin^2 psi>`` over arclength (see :func:`sine_mean_sin2`).

    Returns
    -------
    float or numpy.ndarray
        The slip ratio v_slip / v_wave of the infinite wave (dimensionless).

    References
    ----------
    Lighthill (1975), ch. 3.
    """
    return 1.0 / (1.0 + (np.asarray(K) - 1.0) * np.asarray(mean_sin2))


def transverse_wave_speed_ratio(K, amplitude_wavenumber, samples: int = 4096):
    """Exact RFT swimming speed over wave speed, U / c, of an infinite transverse wave.

    The filament's points move only across the axis, ``y = b sin(k x + w t)`` (Gray &
    Hancock's kinematics, not inextensible): with the slope ``s = b k cos(.)``, zero mean
    axial force gives::

        U / c = (K - 1) <s^2 / sqrt(1 + s^2)> / <K sqrt(1 + s^2) - (K - 1) / sqrt(1 + s^2)>,

    the averages over one wavelength (trapezoid rule on a periodic integrand: spectrally
    accurate). Tends to the small-slope value (K - 1) B / (1 + K B), B = (b k)^2 / 2.

    Parameters
    ----------
    K : float or array_like
        Drag ratio c_perp / c_par.
    amplitude_wavenumber : float or array_like
        b k (dimensionless).
    samples : int, optional
        Quadrature points over one wavelength.

    Returns
    -------
    float or numpy.ndarray
        U / c (dimensionless).

    References
    ----------
    Gray & Hancock (1955).
    """
    K = np.asarray(K, dtype=float)
    phase = np.linspace(0.0, 2 * np.pi, int(samples), endpoint=False)
    s2 = (np.asarray(amplitude_wavenumber, dtype=float)[..., None] * np.cos(phase)) ** 2
    root = np.sqrt(1 + s2)
    num = (s2 / root).mean(axis=-1)
    inv = (1 / root).mean(axis=-1)
    return (K - 1) * num / (K * root.mean(axis=-1) - (K - 1) * inv)


def sine_mean_sin2(amplitude_over_wavelength):
    """``<sin^2 psi>`` over arclength for ``y = A sin(2 pi x/lambda)``, in closed form.

    ``S = 1 - K(m) / ((1 + eps^2) E(m))``, ``eps = 2 pi A / lambda``,
    ``m = eps^2 / (1 + eps^2)``, with K, E the complete elliptic integrals (parameter
    convention of scipy).

    Parameters
    ----------
    amplitude_over_wavelength : float or array_like
        A / lambda.

    Returns
    -------
    float or numpy.ndarray
        ``<sin^2 psi>`` (dimensionless).

    References
    ----------
    Abramowitz & Stegun (1964), ch. 17.
    """
    from scipy.special import ellipe, ellipk

    eps2 = (2 * np.pi * np.asarray(amplitude_over_wavelength, dtype=float)) ** 2
    m = eps2 / (1 + eps2)
    return 1 - ellipk(m) / ((1 + eps2) * ellipe(m))


def sine_arclength_per_wavelength(amplitude_over_wavelength):
    """Lambda / lambda: arclength of one wavelength of a sinusoid over its wavelength,
    (2/pi) sqrt(1 + eps^2) E(m) with eps, m as in :func:`sine_mean_sin2`."""
    from scipy.special import ellipe

    eps2 = (2 * np.pi * np.asarray(amplitude_over_wavelength, dtype=float)) ** 2
    return 2 / np.pi * np.sqrt(1 + eps2) * ellipe(eps2 / (1 + eps2))


def mean_sin2_of_tangent_angle(theta, weights=None):
    """<sin^2 psi> over arclength from tangent-angle samples (rad) with arclength weights."""
    theta = np.asarray(theta, dtype=float)
    w = np.ones_like(theta) if weights is None else np.asarray(weights, dtype=float)
    return float((np.sin(theta) ** 2 * w).sum() / w.sum())


def purcell_small_amplitude_curvature(
    K: float, arm_length: float = 1.0, middle_length: float = 1.0
):
    """Curvature D_x of the local connection of Purcell's three-link swimmer at the straight shape.

    In the body frame of the middle link, in RFT with drag ratio K::

        D_x(0) = -(K - 1) l_a^3 l_m (3 l_a + 2 l_m) / (2 l_a + l_m)^4,

    ``-5 (K - 1) / 81`` for equal links. A small counter-clockwise loop of area S in the
    joint angles (alpha1 rear, alpha2 front) moves the swimmer by ``S D_x(0)`` along the
    middle link, so a square of half-width w moves it by ``4 w^2 D_x(0)``. Derived by
    expanding the zero force and torque conditions to first order in the joint angles
    (script: docs/derivations/purcell_small_amplitude.py); it vanishes at K = 1 as it
    must (Becker, Koehler & Stone 2003).

    Parameters
    ----------
    K : float
        Drag ratio c_perp / c_par.
    arm_length, middle_length : float, optional
        l_a and l_m (any one length unit).

    Returns
    -------
    float
        D_x(0) (length units per rad^2).

    References
    ----------
    Purcell (1977); Becker, Koehler & Stone (2003).
    """
    K = require_positive("K", K)
    la = require_positive("arm_length", arm_length)
    lm = require_positive("middle_length", middle_length)
    return -(K - 1.0) * la**3 * lm * (3 * la + 2 * lm) / (2 * la + lm) ** 4


def pushmepullyou_displacement(l_short: float, l_long: float, big: float, small: float) -> float:
    """Distance per cycle of push-me-pull-you without hydrodynamic interaction.

    ``dx = (l_L - l_S)(a_b - a_s)/(a_b + a_s)``, towards the sphere that is small while
    the rod extends. Exact in the model of Stokes drag on each sphere; interaction adds
    O(a/l) corrections.

    Parameters
    ----------
    l_short, l_long : float
        The rod's short and long lengths.
    big, small : float
        The two sphere radii.

    Returns
    -------
    float
        dx (the lengths' unit).

    References
    ----------
    Avron, Kenneth & Oaknin (2005).
    """
    if not 0 < l_short < l_long or not 0 < small < big:
        raise ParameterError("need 0 < l_short < l_long and 0 < small < big")
    return (l_long - l_short) * (big - small) / (big + small)


def three_sphere_velocity(radius, arms, amplitudes, omega, phase_difference) -> float:
    """Mean speed of the three-sphere swimmer, leading order in a/L and d/L.

    From an Oseen point-force mobility::

        V0 = (a/6) [1/L1^2 + 1/L2^2 - 1/(L1 + L2)^2] d1 d2 omega sin(phi1 - phi2),

    positive from sphere 1 towards sphere 3 when arm 1 leads in phase; equal arms give
    ``(7/24) a d1 d2 omega sin(dphi) / L^2``.

    Parameters
    ----------
    radius : float
        Sphere radius a.
    arms : tuple of float
        Mean arm lengths (L1, L2).
    amplitudes : tuple of float
        Arm amplitudes (d1, d2).
    omega : float
        Angular frequency (rad/s).
    phase_difference : float
        phi1 - phi2 (rad).

    Returns
    -------
    float
        V0 (length unit per s).

    References
    ----------
    Najafi & Golestanian (2004); Golestanian & Ajdari (2008).
    """
    a = require_positive("radius", radius)
    L1, L2 = (require_positive("arms", x) for x in arms)
    d1, d2 = amplitudes
    geometric_factor = 1 / L1**2 + 1 / L2**2 - 1 / (L1 + L2) ** 2
    return a / 6 * geometric_factor * d1 * d2 * omega * np.sin(phase_difference)


def sphere_wall_drag_perpendicular(height_over_radius):
    """Drag of a sphere moving towards a plane no-slip wall over Stokes' ``6 pi mu a U``.

    At centre height ``h = height_over_radius a``, exact::

        lambda = (4/3) sinh(alpha) sum_n n(n+1) / ((2n-1)(2n+3)) *
                 [(2 sinh((2n+1) alpha) + (2n+1) sinh(2 alpha)) /
                  (4 sinh^2((n+1/2) alpha) - (2n+1)^2 sinh^2(alpha)) - 1],

    ``alpha = arccosh(h / a)``; summed until the terms vanish in double precision.

    Parameters
    ----------
    height_over_radius : float
        h / a, above 1.

    Returns
    -------
    float
        lambda (dimensionless).

    References
    ----------
    Brenner (1961), eq. 2.19.
    """
    ratio = float(height_over_radius)
    if not (np.isfinite(ratio) and ratio > 1):
        raise ParameterError(f"the sphere must sit above the wall: h/a > 1, got {ratio!r}")
    alpha = np.arccosh(ratio)
    n = np.arange(1, max(2, min(2000, int(340 / alpha))))  # sinh stays finite
    bracket = (2 * np.sinh((2 * n + 1) * alpha) + (2 * n + 1) * np.sinh(2 * alpha)) / (
        4 * np.sinh((n + 0.5) * alpha) ** 2 - (2 * n + 1) ** 2 * np.sinh(alpha) ** 2
    ) - 1
    return float(
        4 / 3 * np.sinh(alpha) * np.sum(n * (n + 1) / ((2 * n - 1) * (2 * n + 3)) * bracket)
    )


def sphere_wall_drag_parallel(height_over_radius):
    """Drag of a sphere translating parallel to a plane no-slip wall over ``6 pi mu a U``.

    Faxén's series in ``xi = a / h``: ``1 / (1 - 9/16 xi + 1/8 xi^3 - 45/256 xi^4 - 1/16
    xi^5)``; accurate to about 1% down to h = 1.5 a.

    Parameters
    ----------
    height_over_radius : float
        h / a.

    Returns
    -------
    float
        The drag factor (dimensionless).

    References
    ----------
    Happel & Brenner (1965), eq. 7-4.28.
    """
    xi = 1.0 / float(height_over_radius)
    return 1.0 / (1 - 9 / 16 * xi + xi**3 / 8 - 45 / 256 * xi**4 - xi**5 / 16)


def peristaltic_pressure_rise(
    mean_flow, amplitude_ratio, viscosity, wave_speed, half_width, wavelength
):
    """Pressure rise per wavelength of long-wavelength peristalsis in a 2D channel.

    The walls are at ``+-h``, ``h = a (1 + phi sin(2 pi (x - c t) / lambda))``, pumping a
    time-mean flow ``mean_flow``; by lubrication theory (our derivation)::

        wave frame: q = -2 c h - (2 h^3 / 3 mu) dp/dx   (steady, walls at speed -c)
        Delta p = -(3 mu / 2) (q I_3 + 2 c I_2),   I_n = int_0^lambda h^-n dx,
        I_2 = lambda / (a^2 (1 - phi^2)^{3/2}),
        I_3 = lambda (1 + phi^2 / 2) / (a^3 (1 - phi^2)^{5/2}),
        mean_flow = q + 2 c a.

    Free pumping (Delta p = 0) gives ``mean_flow / (2 c a) = 3 phi^2 / (2 + phi^2)``.

    Parameters
    ----------
    mean_flow : float or array_like
        Time-mean flow per unit depth (m^2/s).
    amplitude_ratio : float
        phi = b / a, in [0, 1).
    viscosity : float
        mu (Pa s).
    wave_speed : float
        c (m/s).
    half_width : float
        a (m).
    wavelength : float
        lambda (m).

    Returns
    -------
    float or numpy.ndarray
        Delta p (Pa).

    References
    ----------
    Shapiro, Jaffrin & Weinberg (1969).
    """
    phi = float(amplitude_ratio)
    if not 0 <= phi < 1:
        raise ParameterError(f"the amplitude ratio b/a must be in [0, 1), got {amplitude_ratio!r}")
    a, c, lam = half_width, wave_speed, wavelength
    i2 = lam / (a**2 * (1 - phi**2) ** 1.5)
    i3 = lam * (1 + phi**2 / 2) / (a**3 * (1 - phi**2) ** 2.5)
    q = np.asarray(mean_flow, dtype=float) - 2 * c * a
    return -1.5 * viscosity * (q * i3 + 2 * c * i2)


# --- elastic filaments at small amplitude ---------------------------------------------

#: The end conditions of a filament driven at s = 0 (the other end free).
FILAMENT_DRIVES = ("angle", "transverse")


def _filament_roots(sperm_number: float) -> np.ndarray:
    """The four roots ``mu L`` of ``mu^4 = -i Sp^4`` (``mu = Sp e^{i(-pi/8 + n pi/2)}``)."""
    return sperm_number * np.exp(1j * (-np.pi / 8 + np.pi / 2 * np.arange(4)))


def filament_linear_coefficients(sperm_number: float, drive: str):
    """Closed-form small-amplitude beat of an elastic filament driven at one end.

    In the frame of its rest axis x (driven end at 0, free end at L) a filament of bending
    stiffness A in local drag ``c_perp`` beats at small amplitude by the linear
    hyperdiffusion (Machin 1958; Wiggins & Goldstein 1998)::

        c_perp y_t = -A y_xxxx,     y = Re[Y(x) e^{i omega t}],   Y'''' = -i k^4 Y,

    with ``k^4 = c_perp omega / A`` and the sperm number ``Sp = k L``. In ``xi = x / L``,
    ``Y / L = sum_n c_n exp(mu_n (xi - xi_n))`` over the four roots ``mu_n^4 = -i Sp^4``
    (``xi_n = 1`` where ``Re mu_n > 0``, else 0, so that no term overflows), and the four
    ``c_n`` solve the 4x4 system of the end conditions, written for unit amplitude of the
    drive ``sin(omega t) = Re[-i e^{i omega t}]``:

    - ``angle``: ``Y(0) = 0``, ``Y'(0) = -i`` (so ``y'(0, t) = sin omega t``);
    - ``transverse``: ``Y(0) = -i L``, ``Y''(0) = 0`` (no moment, so ``y(0, t) / L = sin
      omega t``);
    - the free end: ``Y''(L) = Y'''(L) = 0`` (no moment, no force).

    Parameters
    ----------
    sperm_number : float
        ``Sp = L (c_perp omega / A)^(1/4)`` (1).
    drive : {"angle", "transverse"}
        The condition at the driven end.

    Returns
    -------
    mu : numpy.ndarray
        ``(4,)`` complex roots ``mu_n L`` (1).
    shift : numpy.ndarray
        ``(4,)`` the ``xi_n`` (0 or 1).
    coefficients : numpy.ndarray
        ``(4,)`` complex ``c_n`` for an amplitude theta0 = 1 (angle) or a / L = 1
        (transverse); the shape scales linearly with the amplitude.

    References
    ----------
    Machin, K. E. (1958). Wave propagation along flagella. J. Exp. Biol. 35, 796-806.
    Wiggins, C. H. & Goldstein, R. E. (1998). Flexive and propulsive dynamics of elastica
    at low Reynolds number. Phys. Rev. Lett. 80, 3879-3882.
    """
    sp = require_positive("sperm number", sperm_number)
    if drive not in FILAMENT_DRIVES:
        raise ParameterError(f"drive must be one of {FILAMENT_DRIVES}, got {drive!r}")
    mu = _filament_roots(sp)
    shift = (mu.real > 0).astype(float)
    at0 = np.exp(-mu * shift)  # exp(mu (0 - xi_n))
    at1 = np.exp(mu * (1 - shift))
    rows = np.empty((4, 4), dtype=complex)
    rhs = np.zeros(4, dtype=complex)
    if drive == "angle":
        rows[0], rows[1] = at0, mu * at0
        rhs[1] = -1j
    else:
        rows[0], rows[1] = at0, mu**2 * at0
        rhs[0] = -1j
    rows[2], rows[3] = mu**2 * at1, mu**3 * at1
    return mu, shift, np.linalg.solve(rows, rhs)


def filament_linear_shape(xi, sperm_number: float, drive: str, derivative: int = 0):
    """The complex beat ``d^j (Y/L) / d xi^j`` of :func:`filament_linear_coefficients`
    at ``xi = x / L`` for unit amplitude (``j = derivative``, 0 to 3).

    The beat is ``y(x, t) = amplitude L Re[Y(x/L) e^{i omega t}]`` with amplitude theta0
    (angle drive, rad) or a / L (transverse); its envelope is ``|Y|`` and its phase lag
    behind the drive ``arg(Y(0) or Y'(0)) - arg(Y)``.
    """
    mu, shift, c = filament_linear_coefficients(sperm_number, drive)
    xi = np.asarray(xi, dtype=float)[..., None]
    return np.sum(c * mu**derivative * np.exp(mu * (xi - shift)), axis=-1)


def filament_linear_thrust_coefficient(sperm_number: float, drive: str) -> float:
    """The dimensionless mean thrust ``Phi(Sp) = Sp^4 / 2 int_0^1 Im(eta conj(eta')) dxi``
    of a tethered filament at small amplitude (``eta = Y / L`` of unit amplitude).

    The axial force per length of local drag on a slightly bent filament (tangent
    ``(1, y_x)``, velocity ``(x_t, y_t)``, ``x_t`` of second order) is, to second order,
    ``f_x = (c_perp - c_par) y_t y_x - c_par x_t``; ``x_t`` averages to zero over a period
    at each material point, so the mean force of the fluid along +x is::

        <F_x> = (c_perp - c_par) int_0^L <y_t y_x> dx,   <y_t y_x> = -(omega / 2) Im(Y Y'*)

    (the propulsive force of Wiggins & Goldstein 1998 in our notation; our derivation).
    The thrust, positive towards the driven end (-x), is then::

        T = -<F_x> = (1 - c_par / c_perp) (A amplitude^2 / L^2) Phi(Sp).

    The integral is evaluated in closed form term by term
    (``int_0^1 e^{(mu_n + mu_m*) xi} d xi``, never singular as ``mu_n + mu_m* != 0``).
    By ``c_perp y_t = -A y_xxxx`` and the free-end conditions it also equals the boundary
    value ``(A / c_perp) [y_xxx y_x - y_xx^2 / 2]`` at x = 0 (tested).
    """
    mu, shift, c = filament_linear_coefficients(sperm_number, drive)
    # eta = sum c_n e^{mu_n (xi - s_n)}; eta' conj = sum conj(c_m mu_m) e^{conj(mu_m)(xi - s_m)}
    total = 0.0 + 0.0j
    for n in range(4):
        for m in range(4):
            rate = mu[n] + np.conj(mu[m])
            integral = (
                np.exp(rate - mu[n] * shift[n] - np.conj(mu[m]) * shift[m])
                - np.exp(-mu[n] * shift[n] - np.conj(mu[m]) * shift[m])
            ) / rate
            total += c[n] * np.conj(c[m] * mu[m]) * integral
    return float(sperm_number**4 / 2 * total.imag)


def filament_linear_thrust(
    length, bending_stiffness, c_par, c_perp, frequency, drive: str, amplitude
) -> float:
    """Mean thrust (N) of a tethered elastic filament at small amplitude: the time-mean
    force of the fluid on it along its rest axis, positive towards the driven end,
    ``T = (1 - c_par / c_perp) (A amplitude^2 / L^2) Phi(Sp)`` with ``Phi`` of
    :func:`filament_linear_thrust_coefficient` and ``Sp = L (c_perp omega / A)^(1/4)``.

    Parameters
    ----------
    length : float
        L (m).
    bending_stiffness : float
        A (N m^2).
    c_par, c_perp : float
        Local drag coefficients (Pa s).
    frequency : float
        f = omega / 2 pi (Hz).
    drive : {"angle", "transverse"}
        Imposed angle ``theta0 sin(omega t)`` or displacement ``a sin(omega t)`` at x = 0.
    amplitude : float
        theta0 (rad) or a (m).
    """
    L = require_positive("length", length)
    A = require_positive("bending stiffness", bending_stiffness)
    cn = require_positive("c_perp", c_perp)
    omega = 2 * np.pi * require_positive("frequency", frequency)
    sp = L * (cn * omega / A) ** 0.25
    amp = float(amplitude) / (L if drive == "transverse" else 1.0)
    phi = filament_linear_thrust_coefficient(sp, drive)
    return (1 - float(c_par) / cn) * A * amp**2 / L**2 * phi


def filament_thrust_at_fixed_frequency(sperm_number, drive: str):
    """The thrust of :func:`filament_linear_thrust` at fixed omega, A, c_perp, c_par and
    drive amplitude as the length varies, made dimensionless by the semi-infinite
    filament's scale: ``Phi(Sp) / Sp^2`` (angle: ``T = (1 - c_par/c_perp) A theta0^2 k^2
    Phi / Sp^2``) or ``Phi(Sp) / Sp^4`` (transverse, amplitude a in metres: ``T = (1 -
    c_par/c_perp) A a^2 k^4 Phi / Sp^4``), ``k = (c_perp omega / A)^(1/4)``. Both rise
    from zero (a stiff filament pivots reciprocally) through a maximum to the
    semi-infinite limit at large Sp (the beat confined to a length 1/k at the driven
    end), as Wiggins & Goldstein (1998, Fig. 3) found."""
    power = 2 if drive == "angle" else 4
    sp = np.atleast_1d(np.asarray(sperm_number, dtype=float))
    out = np.array([filament_linear_thrust_coefficient(s, drive) / s**power for s in sp])
    return out if np.ndim(sperm_number) else float(out[0])


def filament_thrust_optimum(drive: str) -> tuple[float, float]:
    """``(Sp, value)`` at the global maximum of :func:`filament_thrust_at_fixed_frequency`
    over Sp in [0.5, 12]: a scan at steps of 0.05 (the curve has damped oscillations
    about its large-Sp limit, so it has several local maxima), then golden-section
    search about the best point of the scan, to 1e-9."""
    grid = np.arange(0.5, 12.0 + 1e-9, 0.05)
    best = grid[np.argmax(filament_thrust_at_fixed_frequency(grid, drive))]
    lo, hi = best - 0.05, best + 0.05
    g = (np.sqrt(5) - 1) / 2
    a, b = hi - g * (hi - lo), lo + g * (hi - lo)
    fa, fb = (filament_thrust_at_fixed_frequency(x, drive) for x in (a, b))
    while hi - lo > 1e-9:
        if fa > fb:
            hi, b, fb = b, a, fa
            a = hi - g * (hi - lo)
            fa = filament_thrust_at_fixed_frequency(a, drive)
        else:
            lo, a, fa = a, b, fb
            b = lo + g * (hi - lo)
            fb = filament_thrust_at_fixed_frequency(b, drive)
    sp = 0.5 * (lo + hi)
    return float(sp), filament_thrust_at_fixed_frequency(sp, drive)


# --- elastic filaments driven by an internal moment wave ------------------------------


def _exponential_sum_integral(coef, rate, shift) -> complex:
    """``int_0^1 eta conj(eta') dxi`` for ``eta = sum_n a_n exp(r_n (xi - s_n))``, term
    by term in closed form (a pair with ``r_n + conj(r_m) = 0`` integrates to 1)."""
    total = 0.0 + 0.0j
    for n in range(len(coef)):
        for m in range(len(coef)):
            rho = rate[n] + np.conj(rate[m])
            scale = np.exp(-rate[n] * shift[n] - np.conj(rate[m]) * shift[m])
            if abs(rho) < 1e-12:
                integral = scale
            else:
                integral = (
                    np.exp(rho - rate[n] * shift[n] - np.conj(rate[m]) * shift[m]) - scale
                ) / rho
            total += coef[n] * np.conj(coef[m] * rate[m]) * integral
    return total


def filament_moment_wave_coefficients(
    sperm_number: float, waves: float, head: float = 0.0, tethered: bool = False
):
    """Closed-form small-amplitude beat of a filament driven by an internal moment wave.

    An active moment ``m(s, t) = m0 sin(k s - omega t)`` along a filament of bending
    stiffness A in local drag (the motors of a sperm flagellum: Machin 1958; Camalet &
    Jülicher 2000) makes the bending moment ``M = A y_xx - m``; at small amplitude, in
    the frame of the rest axis (x from 0 to L)::

        c_perp y_t = -A y_xxxx + m_xx,     m = Re[i m0 e^{-i k x} e^{i omega t}].

    With ``y = (m0 L^2 / A) Re[eta(x / L) e^{i omega t}]``, ``Sp = L (c_perp omega /
    A)^(1/4)`` and ``q = k L = 2 pi waves``::

        eta'''' = -i Sp^4 eta - i q^2 e^{-i q xi},

    solved by ``eta = sum_n c_n exp(mu_n (xi - xi_n)) + P e^{-i q xi}`` with the roots
    ``mu_n^4 = -i Sp^4`` of :func:`filament_linear_coefficients` and ``P = -i q^2 / (q^4
    + i Sp^4)``. The ends (``M = 0``, i.e. ``eta'' = i e^{-i q xi}``, at both; the
    tail's shear force ``A y_xxx - m_x`` zero, ``eta'''(1) = q e^{-i q}``):

    - free, with a point head of drag ``zeta = head c_perp L`` at x = 0 (head 0: a
      free-free filament): the head's drag balances the shear force, ``eta'''(0) + i head
      Sp^4 eta(0) = q``;
    - ``tethered``: ``eta(0) = 0`` (held, angle free).

    The conditions at the head follow from the variation of ``int (A/2 y_xx^2 - m y_xx)
    dx`` with the head's drag (our derivation); force and torque balance of the free
    swimmer are then implied.

    Parameters
    ----------
    sperm_number : float
        Sp (1).
    waves : float
        ``k L / 2 pi``: moment wavelengths along the filament (0: a standing moment).
    head : float
        ``zeta / (c_perp L)`` (1), free filament only.
    tethered : bool
        Pin x = 0 instead of a free end with a head.

    Returns
    -------
    coefficients, rates, shifts : numpy.ndarray
        ``(5,)`` each: ``eta = sum a_n exp(r_n (xi - s_n))`` for m0 = 1 (the beat scales
        with ``m0 L^2 / A``).
    """
    sp = require_positive("sperm number", sperm_number)
    q = 2 * np.pi * float(waves)
    mu = _filament_roots(sp)
    shift = (mu.real > 0).astype(float)
    at0 = np.exp(-mu * shift)
    at1 = np.exp(mu * (1 - shift))
    p = -1j * q**2 / (q**4 + 1j * sp**4)
    wave0, wave1 = 1.0 + 0j, np.exp(-1j * q)
    d = -1j * q  # the particular term's rate
    rows = np.empty((4, 4), dtype=complex)
    rhs = np.empty(4, dtype=complex)
    rows[0], rhs[0] = mu**2 * at0, 1j * wave0 - p * d**2 * wave0
    if tethered:
        rows[1], rhs[1] = at0, -p * wave0
    else:
        rows[1] = mu**3 * at0 + 1j * head * sp**4 * at0
        rhs[1] = q * wave0 - p * (d**3 + 1j * head * sp**4) * wave0
    rows[2], rhs[2] = mu**2 * at1, 1j * wave1 - p * d**2 * wave1
    rows[3], rhs[3] = mu**3 * at1, q * wave1 - p * d**3 * wave1
    c = np.linalg.solve(rows, rhs)
    return np.append(c, p), np.append(mu, d), np.append(shift, 0.0)


def filament_moment_wave_shape(
    xi, sperm_number, waves, head=0.0, tethered=False, derivative: int = 0
):
    """``d^j eta / d xi^j`` of :func:`filament_moment_wave_coefficients` at ``xi = x /
    L``: the beat is ``y = (m0 L^2 / A) Re[eta e^{i omega t}]``."""
    a, r, s = filament_moment_wave_coefficients(sperm_number, waves, head, tethered)
    xi = np.asarray(xi, dtype=float)[..., None]
    return np.sum(a * r**derivative * np.exp(r * (xi - s)), axis=-1)


def filament_moment_wave_thrust_coefficient(sperm_number, waves, head=0.0, tethered=False):
    """``Phi_m = Sp^4 / 2 int_0^1 Im(eta conj(eta')) dxi`` (1): the mean thrust of the
    beat of :func:`filament_moment_wave_coefficients` is ``T = (1 - c_par / c_perp) (m0^2
    / A) Phi_m`` (the axial force of :func:`filament_linear_thrust_coefficient`, here from
    the moment wave's beat)."""
    a, r, s = filament_moment_wave_coefficients(sperm_number, waves, head, tethered)
    return float(sperm_number**4 / 2 * _exponential_sum_integral(a, r, s).imag)


def _moment_wave_numbers(length, bending_stiffness, c_perp, frequency, head_drag):
    L = require_positive("length", length)
    A = require_positive("bending stiffness", bending_stiffness)
    cn = require_positive("c_perp", c_perp)
    omega = 2 * np.pi * require_positive("frequency", frequency)
    return L, A, cn, L * (cn * omega / A) ** 0.25, float(head_drag) / (cn * L)


def filament_moment_wave_thrust(
    length,
    bending_stiffness,
    c_par,
    c_perp,
    frequency,
    moment,
    waves,
    head_drag=0.0,
    tethered=False,
) -> float:
    """Small-amplitude mean thrust (N) of a filament beating under the moment wave
    ``m0 sin(k x - omega t)``: ``T = (1 - c_par / c_perp) (m0^2 / A) Phi_m`` (the force
    of the fluid along -x that its beat would feel, positive when it pushes fluid
    towards x = L; for a tethered filament the mean force on the pin).

    Parameters
    ----------
    length, bending_stiffness : float
        L (m), A (N m^2).
    c_par, c_perp : float
        Local drag (Pa s).
    frequency : float
        f (Hz).
    moment : float
        m0 (N m).
    waves : float
        k L / 2 pi (1).
    head_drag : float
        zeta (N s/m) of a point head at x = 0 (free filament).
    tethered : bool
        x = 0 pinned instead.
    """
    _, A, cn, sp, head = _moment_wave_numbers(
        length, bending_stiffness, c_perp, frequency, head_drag
    )
    phi = filament_moment_wave_thrust_coefficient(sp, waves, head, tethered)
    return (1 - float(c_par) / cn) * float(moment) ** 2 / A * phi


def filament_moment_wave_speed(
    length, bending_stiffness, c_par, c_perp, frequency, moment, waves, head_drag=0.0
) -> float:
    """Small-amplitude swimming speed (m/s, positive towards x = 0, head first) of the
    free filament of :func:`filament_moment_wave_thrust`.

    To second order the mean axial force of the fluid is ``-(c_par L + zeta) U_x +
    (c_perp - c_par) int <y_t y_x> dx`` (every material point and the head move on
    average at the swimming velocity ``U_x``; the lateral beat is the free swimmer's own
    first-order beat, heave and pitch included); force-free, ``U = -U_x = T / (c_par L +
    zeta)`` with T of the free beat (our derivation; the thrust-drag balance of local
    drag made exact at second order)."""
    L, A, cn, _, _ = _moment_wave_numbers(length, bending_stiffness, c_perp, frequency, head_drag)
    thrust = filament_moment_wave_thrust(
        L, A, c_par, cn, frequency, moment, waves, head_drag, tethered=False
    )
    return thrust / (float(c_par) * L + float(head_drag))


# --- magnetic filaments ---------------------------------------------------------------


def filament_magnetic_coefficients(
    sperm_number: float, magnetoelastic_number: float, head: float = 0.0, tethered: bool = False
):
    """Closed-form small-amplitude beat of a magnetised filament in an oscillating field.

    A filament with a moment M per length along its tangent (A m) in a uniform field
    ``B = (B_x, B_y sin(omega t))`` has the energy ``-M int t . B ds``; to second order in
    the slope ``y_x`` that is a uniform tension ``M B_x`` (the static field pulls the
    ends apart) and the end forces ``-+M B_y(t)`` across the axis, so that at small
    amplitude, in the frame of the rest axis (x from 0 to L)::

        c_perp y_t = -A y_xxxx + M B_x y_xx,
        A y_xx = 0 at both ends,   -A y_xxx + M B_x y_x - M B_y = 0 at x = L,
        A y_xxx - M B_x y_x + M B_y + zeta y_t = 0 at x = 0 (a point head of drag zeta),

    or ``y(0) = 0`` (pinned, angle free). A superparamagnetic chain (moment ``chi (t . B)
    t``) beats the same at this order with ``M = chi B_x``. With ``y = (M B_y L^3 / A)
    Re[eta(x / L) e^{i omega t}]`` (``B_y sin(omega t) = Re[-i B_y e^{i omega t}]``), the
    sperm number ``Sp = L (c_perp omega / A)^(1/4)`` and the magnetoelastic number ``Mn = M
    B_x L^2 / A``, with primes d/dxi::

        eta'''' - Mn eta'' + i Sp^4 eta = 0,
        eta''(0) = eta''(1) = 0,   eta'''(1) - Mn eta'(1) = i,
        eta'''(0) - Mn eta'(0) + i head Sp^4 eta(0) = i   (or eta(0) = 0),

    solved by four exponentials ``exp(mu_n (xi - xi_n))``, ``mu^2 = (Mn +- sqrt(Mn^2 - 4 i
    Sp^4)) / 2`` (our derivation; the balance of Roper et al. 2006, who write it for the
    induced chain of Dreyfus et al. 2005). Without a head the beat is symmetric about the
    middle and the filament cannot swim.

    Parameters
    ----------
    sperm_number : float
        Sp (1).
    magnetoelastic_number : float
        Mn = M B_x L^2 / A (1, >= 0).
    head : float
        ``zeta / (c_perp L)`` (1), free filament only.
    tethered : bool
        Pin x = 0 instead of a free end with a head.

    Returns
    -------
    coefficients, rates, shifts : numpy.ndarray
        ``(4,)`` each: ``eta = sum a_n exp(r_n (xi - s_n))`` (the beat scales with ``M
        B_y L^3 / A``, m).

    References
    ----------
    Dreyfus, R. et al. (2005). Microscopic artificial swimmers. Nature 437, 862-865.
    Roper, M. et al. (2006). On the dynamics of magnetically driven elastic filaments.
    J. Fluid Mech. 554, 167-190.
    """
    sp = require_positive("sperm number", sperm_number)
    mn = float(magnetoelastic_number)
    if not (np.isfinite(mn) and mn >= 0):
        raise ParameterError(f"magnetoelastic number must be finite and >= 0, got {mn!r}")
    root = np.sqrt(complex(mn * mn, -4.0 * sp**4))
    squares = np.array([(mn + root) / 2, (mn - root) / 2])
    mu = np.concatenate([np.sqrt(squares), -np.sqrt(squares)])
    shift = (mu.real > 0).astype(float)
    at0 = np.exp(-mu * shift)
    at1 = np.exp(mu * (1 - shift))
    rows = np.empty((4, 4), dtype=complex)
    rhs = np.array([0.0, 1j, 0.0, 1j])
    rows[0] = mu**2 * at0
    if tethered:
        rows[1], rhs[1] = at0, 0.0
    else:
        rows[1] = (mu**3 - mn * mu + 1j * head * sp**4) * at0
    rows[2] = mu**2 * at1
    rows[3] = (mu**3 - mn * mu) * at1
    return np.linalg.solve(rows, rhs), mu, shift


def filament_magnetic_shape(
    xi, sperm_number, magnetoelastic_number, head=0.0, tethered=False, derivative: int = 0
):
    """``d^j eta / d xi^j`` of :func:`filament_magnetic_coefficients` at ``xi = x / L``:
    the beat is ``y = (M B_y L^3 / A) Re[eta e^{i omega t}]``."""
    a, r, s = filament_magnetic_coefficients(sperm_number, magnetoelastic_number, head, tethered)
    xi = np.asarray(xi, dtype=float)[..., None]
    return np.sum(a * r**derivative * np.exp(r * (xi - s)), axis=-1)


def filament_magnetic_thrust_coefficient(
    sperm_number, magnetoelastic_number, head=0.0, tethered=False
) -> float:
    """``Phi_B = Sp^4 / 2 int_0^1 Im(eta conj(eta')) dxi`` (1) of the beat of
    :func:`filament_magnetic_coefficients`: the mean thrust is ``T = (1 - c_par /
    c_perp) (M B_y L)^2 / A Phi_B`` (the axial force of
    :func:`filament_linear_thrust_coefficient`, here from the field's beat)."""
    a, r, s = filament_magnetic_coefficients(sperm_number, magnetoelastic_number, head, tethered)
    return float(sperm_number**4 / 2 * _exponential_sum_integral(a, r, s).imag)


def filament_magnetic_thrust(
    length,
    bending_stiffness,
    c_par,
    c_perp,
    frequency,
    moment,
    static_field,
    field_amplitude,
    head_drag=0.0,
    tethered=False,
) -> float:
    """Small-amplitude mean thrust (N) of a magnetised filament in the field ``(B_x, B_y
    sin(omega t))``: ``T = (1 - c_par / c_perp) (M B_y L)^2 / A Phi_B``
    (:func:`filament_magnetic_thrust_coefficient`), the force of the fluid along -x that
    its beat feels (for a pinned filament the mean force on the pin).

    Parameters
    ----------
    length, bending_stiffness : float
        L (m), A (N m^2).
    c_par, c_perp : float
        Local drag (Pa s).
    frequency : float
        f (Hz) of the oscillating field.
    moment : float
        M (A m), or ``chi B_x`` for an induced magnet.
    static_field, field_amplitude : float
        B_x and B_y (T).
    head_drag : float
        zeta (N s/m) of a point head at x = 0 (free filament).
    tethered : bool
        x = 0 pinned instead.
    """
    L, A, cn, sp, head = _moment_wave_numbers(
        length, bending_stiffness, c_perp, frequency, head_drag
    )
    mn = float(moment) * float(static_field) * L**2 / A
    phi = filament_magnetic_thrust_coefficient(sp, mn, head, tethered)
    return (1 - float(c_par) / cn) * (float(moment) * float(field_amplitude) * L) ** 2 / A * phi


def filament_magnetic_speed(
    length,
    bending_stiffness,
    c_par,
    c_perp,
    frequency,
    moment,
    static_field,
    field_amplitude,
    head_drag,
) -> float:
    """Small-amplitude swimming speed (m/s, positive towards x = 0, head first) of the
    free magnetised filament of :func:`filament_magnetic_thrust` with a head of drag
    ``head_drag`` (N s/m): ``U = T / (c_par L + zeta)`` (the force balance of
    :func:`filament_moment_wave_speed`). A negative speed is a swimmer that goes free
    end first, as Dreyfus et al.'s did."""
    thrust = filament_magnetic_thrust(
        length,
        bending_stiffness,
        c_par,
        c_perp,
        frequency,
        moment,
        static_field,
        field_amplitude,
        head_drag,
    )
    return thrust / (float(c_par) * float(length) + float(head_drag))


def sawtooth_speed_ratio(angle, K):
    """Swimming speed over wave speed of Lighthill's infinite sawtooth flagellum (linear RFT).

    The body is an infinite zig-zag of straight segments at ``+-theta`` to the swimming
    axis x; the wave runs along x at speed V relative to the body. In the wave's frame
    the shape is steady and the material slides along it at ``q = V / cos theta``; in the
    lab that frame moves at W along x, so a material point's velocity is ``v = W e_x - q t``
    with ``t = (cos theta, +-sin theta)``. The axial force per unit length of either kind of
    segment,

        f_x = c_par (q - W cos theta) cos theta - c_perp W sin^2 theta,

    vanishes (the lateral forces of the two kinds cancel over a period) when
    ``W = V / (cos^2 theta + K sin^2 theta)``; the body swims against the wave at
    ``U = V - W``:

        U / V = (K - 1) sin^2 theta / (1 + (K - 1) sin^2 theta),   K = c_perp / c_par,

    the slip ratio of :func:`infinite_wave_slip_ratio` with ``<sin^2 psi> = sin^2 theta``.

    Parameters
    ----------
    angle : float or array_like
        theta (rad), in (0, pi/2).
    K : float or array_like
        Drag ratio c_perp / c_par (> 0).

    Returns
    -------
    float or numpy.ndarray
        U / V (dimensionless; negative for K < 1, the body then swims with the wave).

    References
    ----------
    Lighthill (1975), *Mathematical Biofluiddynamics*, SIAM, ch. 3 (the sawtooth); the
    derivation above is ours.
    """
    s2 = np.sin(np.asarray(angle, dtype=float)) ** 2
    a = np.asarray(K, dtype=float) - 1.0
    return a * s2 / (1.0 + a * s2)


def sawtooth_efficiency(angle, K):
    """Lighthill's efficiency ``c_par U^2 L / P`` of the infinite sawtooth (linear RFT).

    With the velocities of :func:`sawtooth_speed_ratio` (V = 1,
    ``D = cos^2 theta + K sin^2 theta``), ``v . t = W cos theta - q = -K sin^2 theta /
    (D cos theta)`` and ``v . n = -+ W sin theta``, so the power per unit length is
    ``c_par (v.t)^2 + c_perp (v.n)^2 = c_par K sin^2 theta / (D cos^2 theta)`` and

        eta = (K - 1)^2 sin^2 theta cos^2 theta / (K (cos^2 theta + K sin^2 theta)),

    independent of the wave speed and of the length (power and towing power both per
    unit arclength).

    Parameters
    ----------
    angle, K : float or array_like
        As in :func:`sawtooth_speed_ratio`.

    Returns
    -------
    float or numpy.ndarray
        eta (dimensionless).

    References
    ----------
    Lighthill (1975), ch. 3; derivation ours.
    """
    theta = np.asarray(angle, dtype=float)
    K = np.asarray(K, dtype=float)
    s2, c2 = np.sin(theta) ** 2, np.cos(theta) ** 2
    return (K - 1.0) ** 2 * s2 * c2 / (K * (c2 + K * s2))


def sawtooth_optimum(K) -> tuple[float, float]:
    """Efficiency-optimal angle and efficiency of the infinite sawtooth (linear RFT).

    With ``s = sin^2 theta``, ``eta`` of :func:`sawtooth_efficiency` is proportional to
    ``s (1 - s) / (1 + (K - 1) s)``, whose derivative vanishes where
    ``1 - 2 s - (K - 1) s^2 = 0``, i.e. ``s* = 1 / (1 + sqrt K)``:

        tan theta* = K^(-1/4),   eta* = (1 - K^(-1/2))^2.

    At K = 2: theta* = 40.06 deg, eta* = 0.0858 (Lighthill 1975 quotes about 40 deg for
    K = 2 - recalled, not read; the closed form here is the reference).

    Parameters
    ----------
    K : float
        Drag ratio c_perp / c_par (> 0, != 1: at K = 1 nothing swims).

    Returns
    -------
    (float, float)
        theta* (rad) and eta* (dimensionless).
    """
    K = require_positive("K", K)
    if K == 1.0:
        raise ParameterError("K = 1: an isotropic-drag sawtooth does not swim, no optimum")
    return float(np.arctan(K**-0.25)), float((1.0 - K**-0.5) ** 2)
