"""Chapman's second-order entry theory over a spherical planet (D. R. Chapman, "An
Approximate Analytical Method for Studying Entry into Planetary Atmospheres", NASA TR R-11,
1959), derived here from the spherical equations of motion; pure numpy, nothing integrates
(the equation is integrated through :func:`glidecli.motion.integrate.integrate` by
:mod:`glidecli.simulation.second_order`, its right-hand side is
:func:`glidecli.motion.chapman.chapman_rhs`).

The spherical, non-rotating equations (:mod:`glidecli.motion.planet`), gamma < 0 descending,
beta = m/(C_D S), D/m = rho V^2/(2 beta), L = E D::

    dr/dt = V sin gamma                                                      (C1)
    (1/r) d(r V cos gamma)/dt = -(D/m) (cos gamma + E sin gamma)            (C2)
    d(V sin gamma)/dt - (V cos gamma)^2 / r = -g + (D/m) (E cos gamma - sin gamma)   (C3)

(C2) is the angular momentum, (C3) the radial component; the atmosphere is exponential,
rho = rho0 exp(-h/H).  Chapman's variables, with r and g held at one reference radius r and
its gravity g (his first assumption: the fractional change of r is small against that of the
horizontal speed)::

    u = V cos gamma / sqrt(g r)                                              (C4)
    Z = (rho / (2 beta)) sqrt(r H) u                                         (C5)

Under that assumption (C2) reads d(V cos gamma)/dt = -(D/m) cos gamma (1 + E tan gamma), and
under his second, |E tan gamma| << 1, du/dt = -(D/m) cos gamma / sqrt(g r).  With (C4) and
(C5), D/m = g sqrt(r/H) u Z / cos^2 gamma, so that::

    dt/du = -sqrt(H/g) cos gamma / (u Z)                                     (C6)

and, from (C1) and d rho/dt = -(rho/H) V sin gamma, d rho/du = (2 beta / H) sin gamma / u,
i.e. for Z = Z(u) (' = d/du)::

    Z' - Z/u = sqrt(r/H) sin gamma                                           (C7)

(exact under the two assumptions).  (C3) with V sin gamma = sqrt(g r) u tan gamma and (C6)
(the same two assumptions in the du/dt of its left side) gives
u d(tan gamma)/du = (1 - u^2) cos gamma / (sqrt(r/H) u Z) - E, i.e.
sqrt(r/H) cos gamma dgamma/du = (1 - u^2) cos^4 gamma / (u^2 Z) - sqrt(r/H) E cos^3 gamma / u;
the derivative of (C7) then gives Chapman's equation::

    u Z'' - (Z' - Z/u) = (1 - u^2) cos^4 gamma / (u Z) - sqrt(r/H) E cos^3 gamma       (C8)

with cos gamma from (C7).  Gravity and the centrifugal term are its (1 - u^2): without them
(C8) is u Z'' = Z' - Z/u at zero lift, sin gamma is constant (the straight path) and
Z = u (Z1/u1 + sqrt(r/H) sin gamma1 ln(u/u1)), Allen and Eggers' solution
(:func:`gravity_free_Z`).  A lifting entry along which Z'' and Z' - Z/u are small is the
equilibrium glide Z_II = (1 - u^2)/(u sqrt(r/H) E) (:func:`equilibrium_glide_Z`).  Its
small-angle form (cos gamma = 1) is the one cited beside Yaroshevskii's equation in Vinh,
Busemann and Culp (Hypersonic and Planetary Entry Flight Mechanics, 1980); neither that book
nor TR R-11 was at hand: the form here is derived, not copied.  Divided by u it reads
Z'' - (Z' - Z/u)/u = (1 - u^2) cos^4 gamma / (u^2 Z) - sqrt(r/H) E cos^3 gamma / u.

The form differs from a derivation through the flight-path-angle equation
V dgamma/dt = L/m - (g - V^2/r) cos gamma, which gives (cos^2 gamma - u^2) cos^2 gamma in
place of (1 - u^2) cos^4 gamma and E cos gamma in place of E cos^3 gamma: the two differ by
the terms the first assumption drops (u^2 sin^2 gamma cos^2 gamma, the centrifugal effect of
the radius change) and the second (E tan gamma); (C8) is Chapman's.  The sign of the lift
term is the one of gamma < 0 descending (Chapman counts the angle positive downwards).

Everything here is nondimensional: u, Z, the flight-path angle in radians, k = sqrt(r/H);
times in sqrt(H/g), downrange angles in radians of the reference radius (x = R theta on the
ground), the deceleration D/(m g) in units of the reference g.  The equation is singular at
Z = 0 (an entry from vacuum): it starts from the entry density, Z1 > 0.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .types import ArrayLike, FloatArray


def speed_ratio(V: ArrayLike, gamma: ArrayLike, g: float, r: float) -> FloatArray:
    """Eq. (C4): u = V cos gamma / sqrt(g r).

    Parameters
    ----------
    V : array_like
        [m/s] speed.
    gamma : array_like
        [rad] flight-path angle.
    g, r : float
        [m/s^2], [m] the reference gravity and radius.

    Returns
    -------
    ndarray
        [1] u.
    """
    return np.asarray(V, dtype=float) * np.cos(gamma) / math.sqrt(g * r)


def density_group(rho: ArrayLike, u: ArrayLike, beta: float, r: float, H: float) -> FloatArray:
    """Eq. (C5): Z = (rho / (2 beta)) sqrt(r H) u.

    Parameters
    ----------
    rho : array_like
        [kg/m^3] density.
    u : array_like
        [1] Chapman's speed ratio, Eq. (C4).
    beta : float
        [kg/m^2] m/(C_D S).
    r, H : float
        [m] reference radius and scale height.

    Returns
    -------
    ndarray
        [1] Z.
    """
    return np.asarray(rho, dtype=float) / (2.0 * beta) * math.sqrt(r * H) * np.asarray(u)


def density(Z: ArrayLike, u: ArrayLike, beta: float, r: float, H: float) -> FloatArray:
    """Eq. (C5) inverted: rho = 2 beta Z / (sqrt(r H) u) [kg/m^3]."""
    return 2.0 * beta * np.asarray(Z, dtype=float) / (math.sqrt(r * H) * np.asarray(u))


def flight_path_sine(u: ArrayLike, Z: ArrayLike, dZ: ArrayLike, k: float) -> FloatArray:
    """Eq. (C7): sin gamma = (Z' - Z/u) / k, k = sqrt(r/H).

    Parameters
    ----------
    u, Z, dZ : array_like
        [1] u, Z(u) and dZ/du.
    k : float
        [1] sqrt(r/H).

    Returns
    -------
    ndarray
        [1] sin gamma (outside [-1, 1] where the theory has turned the path past vertical).
    """
    return (np.asarray(dZ, dtype=float) - np.asarray(Z) / np.asarray(u)) / k


def cosine(sine: ArrayLike) -> FloatArray:
    """cos gamma = sqrt((1 - s)(1 + s)) for |gamma| <= pi/2 (0 past the vertical)."""
    s = np.clip(np.asarray(sine, dtype=float), -1.0, 1.0)
    return np.sqrt((1.0 - s) * (1.0 + s))


def second_derivative(u: float, Z: float, dZ: float, k: float, E: float,
                      gravity: bool = True) -> float:
    """Eq. (C8) solved for Z'': Z'' = [(Z' - Z/u) + (1 - u^2) cos^4 gamma / (u Z)
    - k E cos^3 gamma] / u, cos gamma from Eq. (C7).

    Parameters
    ----------
    u, Z, dZ : float
        [1] the state.
    k : float
        [1] sqrt(r/H).
    E : float
        [1] L/D.
    gravity : bool
        False drops gravity and the centrifugal term, (1 - u^2): the Allen-Eggers limit.

    Returns
    -------
    float
        [1] d^2 Z / du^2.
    """
    c = float(cosine((dZ - Z / u) / k))
    c2 = c * c
    weight = (1.0 - u * u) * c2 * c2 / (u * Z) if gravity else 0.0
    return ((dZ - Z / u) + weight - k * E * c2 * c) / u


def path_curvature(u: float, Z: float, dZ: float, d2Z: float) -> float:
    """The derivative of Eq. (C7) times k: k cos gamma dgamma/du = Z'' - Z'/u + Z/u^2."""
    return d2Z - dZ / u + Z / (u * u)


def deceleration(u: ArrayLike, Z: ArrayLike, cos_gamma: ArrayLike, k: float) -> FloatArray:
    """D / (m g) = k u Z / cos^2 gamma (from Eqs. C4-C5 with D/m = rho V^2 / (2 beta)).

    Parameters
    ----------
    u, Z, cos_gamma : array_like
        [1] the solution.
    k : float
        [1] sqrt(r/H).

    Returns
    -------
    ndarray
        [g of the reference gravity] the drag deceleration.
    """
    return k * np.asarray(u) * np.asarray(Z) / np.asarray(cos_gamma) ** 2


def log_deceleration_slope(u: float, Z: float, dZ: float, d2Z: float, k: float) -> float:
    """d ln(D/(m g))/du = Z'/Z + 1/u + 2 tan gamma dgamma/du (differentiating the
    deceleration above, dgamma/du from :func:`path_curvature`): its zero, rising as u falls
    past the pulse, is the peak of the deceleration (and of the load factor)."""
    s = float(flight_path_sine(u, Z, dZ, k))
    c = float(cosine(s))
    return dZ / Z + 1.0 / u + 2.0 * s * path_curvature(u, Z, dZ, d2Z) / (k * c * c)


def heat_flux_group(u: ArrayLike, Z: ArrayLike, cos_gamma: ArrayLike) -> FloatArray:
    """The Sutton-Graves heat flux k_sg sqrt(rho/R_n) V^3 over its constant
    k_sg sqrt(2 beta / (R_n sqrt(r H))) (g r)^(3/2): sqrt(Z/u) u^3 / cos^3 gamma."""
    return np.sqrt(np.asarray(Z) / np.asarray(u)) * np.asarray(u) ** 3 / np.asarray(
        cos_gamma) ** 3


def log_heat_flux_slope(u: float, Z: float, dZ: float, d2Z: float, k: float) -> float:
    """d ln q/du = Z'/(2 Z) + 5/(2 u) + 3 tan gamma dgamma/du (:func:`heat_flux_group`):
    its zero is the peak of the heat flux."""
    s = float(flight_path_sine(u, Z, dZ, k))
    c = float(cosine(s))
    return 0.5 * dZ / Z + 2.5 / u + 3.0 * s * path_curvature(u, Z, dZ, d2Z) / (k * c * c)


def time_rate(u: float, Z: float, cos_gamma: float) -> float:
    """Eq. (C6): dt/du in units of sqrt(H/g): -cos gamma / (u Z)."""
    return -cos_gamma / (u * Z)


def range_rate(Z: float, cos_gamma: float, k: float) -> float:
    """d theta/du = (V cos gamma / r) dt/du = -cos gamma / (k Z): the central angle
    (downrange over the reference radius)."""
    return -cos_gamma / (k * Z)


def heat_load_rate(u: float, Z: float, cos_gamma: float) -> float:
    """dQ/du over the constant of :func:`heat_flux_group` times sqrt(H/g):
    the heat flux times Eq. (C6), -u^(3/2) / (sqrt(Z) cos^2 gamma)."""
    return -u * math.sqrt(u / Z) / (cos_gamma * cos_gamma)


def initial_state(u1: float, Z1: float, gamma1: float, k: float) -> tuple[float, float]:
    """The entry state (Z1, Z1') of Eq. (C8): Z1' = Z1/u1 + k sin gamma1 (Eq. C7).

    Parameters
    ----------
    u1, Z1 : float
        [1] the entry's u (Eq. C4) and Z (Eq. C5) from the entry density, Z1 > 0.
    gamma1 : float
        [rad] entry flight-path angle.
    k : float
        [1] sqrt(r/H).

    Returns
    -------
    tuple of float
        (Z1, dZ/du at u1).
    """
    if not Z1 > 0.0:
        raise ValueError(f"Chapman's equation needs Z1 > 0 (singular at Z = 0), got {Z1!r}")
    return Z1, Z1 / u1 + k * math.sin(gamma1)


def gravity_free_Z(u: ArrayLike, u1: float, Z1: float, gamma1: float, k: float) -> FloatArray:
    """Eq. (C8) without gravity and centrifugal term at zero lift, integrated in closed form:
    sin gamma = sin gamma1 and Z = u (Z1/u1 + k sin gamma1 ln(u/u1)) (Allen and Eggers)."""
    u = np.asarray(u, dtype=float)
    return u * (Z1 / u1 + k * math.sin(gamma1) * np.log(u / u1))


def gravity_free_peak(u1: float, Z1: float, gamma1: float, k: float) -> tuple[float, float]:
    """The deceleration peak of :func:`gravity_free_Z`: (u*, (D/(m g))_max) with
    u* = u1 exp(-1/2 - a/b), a = Z1/u1, b = k sin gamma1, and
    D/(m g) = k^2 |sin gamma1| u*^2 / (2 cos^2 gamma1): V1^2 |sin gamma1| exp(-2 a / b) /
    (2 e g H), i.e. Allen and Eggers' V1^2 |sin gamma1| / (2 e g H) at u1 e^(-1/2) as Z1 -> 0."""
    b = k * math.sin(gamma1)
    u_star = u1 * math.exp(-0.5 - (Z1 / u1) / b)
    return u_star, -0.5 * k * b * u_star ** 2 / math.cos(gamma1) ** 2


def equilibrium_glide_Z(u: ArrayLike, k: float, E: float) -> FloatArray:
    """Chapman's equilibrium glide (Z'' and Z' - Z/u neglected, cos gamma = 1 in Eq. C8):
    Z_II = (1 - u^2) / (u k E)."""
    u = np.asarray(u, dtype=float)
    return (1.0 - u * u) / (u * k * E)


def altitude_exponential(rho: ArrayLike, rho0: float, H: float) -> FloatArray:
    """The exponential atmosphere inverted: h = H ln(rho0 / rho) [m]."""
    return H * np.log(rho0 / np.asarray(rho, dtype=float))


def speed(u: ArrayLike, cos_gamma: ArrayLike, g: float, r: float) -> FloatArray:
    """Eq. (C4) inverted: V = u sqrt(g r) / cos gamma [m/s]."""
    return np.asarray(u) * math.sqrt(g * r) / np.asarray(cos_gamma)
