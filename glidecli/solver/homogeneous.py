"""Sec. 4 of the report: homogeneous atmosphere.

Zero-lift paths (Sec. 4.2, reference speed Eq. 29, equations of motion Eq. 31 with E = 0) and
level-flight deceleration with a parabolic polar (Sec. 4.4).  Angles are in radians.  Pure
closed forms and quadratures; the numerical integrations that check them are in
:mod:`glidecli.checks.homogeneous`.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from .atmosphere import FT as M_PER_FT
from .atmosphere import H_TOP, density_slug_ft3
from .numerics import bisect, cumulative_integral, integrate_panels

if TYPE_CHECKING:
    from .types import ArrayLike, FloatArray, FloatOrArray

HALF_PI = 0.5 * np.pi
H_TOP_FT = H_TOP / M_PER_FT       # 65,616.8 ft: the top of the standard atmosphere of Fig. 6


# --------------------------------------------------------------------------- Sec. 4.2
def log_tan_half(gamma: ArrayLike) -> FloatArray:
    """ln|tan(pi/4 + gamma/2)|, the logarithm in Eq. (34), read with the modulus (per E6).

    Computed as asinh(tan gamma), the same function, which stays accurate near gamma = 0.

    Parameters
    ----------
    gamma : array_like
        [rad] path inclination, in (-pi/2, pi/2).

    Returns
    -------
    ndarray
        [1] ln|tan(pi/4 + gamma/2)|.
    """
    return np.arcsinh(np.tan(gamma))


def asymptote_function(gamma: ArrayLike) -> FloatArray:
    """sin(g)/cos^2(g) + ln tan(pi/4 + g/2): the right side of the asymptote equation (Sec. 4.2,
    after Eq. 34; logarithm per E6).  Strictly increasing from -inf to +inf on (-pi/2, pi/2).

    Parameters
    ----------
    gamma : array_like
        [rad] path inclination, in (-pi/2, pi/2).

    Returns
    -------
    ndarray
        [1] the value of C whose asymptotic inclination is ``gamma``.
    """
    c = np.cos(gamma)
    return np.sin(gamma) / c**2 + log_tan_half(gamma)


def velocity_zero_lift(gamma: ArrayLike, C: ArrayLike) -> FloatArray:
    """Eq. (34): u(gamma) = 1 / sqrt([C - ln tan(pi/4 + gamma/2)] cos^2 gamma - sin gamma),
    with the logarithm of the modulus (corrected per E6).

    Defined for gamma in (-pi/2, gamma_a(C)); NaN beyond the asymptote.  At gamma = -pi/2 the
    limit u = 1 (the terminal speed) is returned.

    Parameters
    ----------
    gamma : array_like
        [rad] path inclination.
    C : array_like
        [1] integration constant of Eq. (34) (broadcast against ``gamma``).

    Returns
    -------
    ndarray
        [1] speed u = V / V_R, V_R of Eq. (29); NaN where the curve does not exist.
    """
    gamma, C = np.broadcast_arrays(np.asarray(gamma, dtype=float), np.asarray(C, dtype=float))
    vertical = gamma <= -HALF_PI
    g = np.where(vertical, 0.0, gamma)
    denom = (C - log_tan_half(g)) * np.cos(g) ** 2 - np.sin(g)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(denom > 0, 1.0 / np.sqrt(np.where(denom > 0, denom, 1.0)), np.nan)
    return np.where(vertical, 1.0, u)


def asymptotic_inclination(C: ArrayLike) -> FloatArray:
    """gamma_a(C): the root of C = sin g / cos^2 g + ln tan(pi/4 + g/2) (Sec. 4.2, Fig. 2).

    The right side is strictly increasing on (-pi/2, pi/2), so the root is unique; it is found
    by bisection in t = tan(gamma), over which the function is smooth and unbounded both ways.

    Parameters
    ----------
    C : array_like
        [1] integration constant of Eq. (34).

    Returns
    -------
    ndarray
        [rad] the asymptotic inclination gamma_a, in (-pi/2, pi/2); exactly 0 at C = 0.
    """
    C = np.asarray(C, dtype=float)

    def f(t: FloatArray) -> FloatArray:   # asymptote_function written in t = tan(gamma)
        return t * np.sqrt(1.0 + t * t) + np.arcsinh(t) - C

    bound = np.sqrt(np.abs(C)) + 1.0 + np.abs(C)   # |f(t) + C| > |C| at |t| = bound
    root = bisect(f, -bound, bound)
    # The right side is odd in gamma, so C = 0 has the exact root gamma_a = 0; bisection only
    # closes a bracket around a root (it returned -3.6e-59 there), so that point is set exactly.
    return np.arctan(np.where(C == 0, 0.0, root))


def path_horizontal_launch(gamma: ArrayLike, u1: float) -> tuple[FloatArray, FloatArray]:
    """Eq. (35) integrated from a horizontal launch (xi1 = eta1 = 0, gamma1 = 0) down to each
    of ``gamma``: xi = int_gamma^0 u^2 dg, eta = int_gamma^0 u^2 tan g dg (negative), with u
    from Eq. (34) and C = 1/u1^2.

    Parameters
    ----------
    gamma : array_like
        [rad] inclinations along the path, decreasing from 0.
    u1 : float
        [1] launch speed over V_R of Eq. (29).

    Returns
    -------
    xi : ndarray
        [1] horizontal distance X g / V_R^2 (scaled per E5), Eq. (35-1).
    eta : ndarray
        [1] altitude h g / V_R^2 relative to the launch (negative), Eq. (35-2).
    """
    C = 1.0 / u1**2
    gamma = np.asarray(gamma, dtype=float)
    xi = -cumulative_integral(lambda g: velocity_zero_lift(g, C) ** 2, gamma)
    eta = -cumulative_integral(lambda g: velocity_zero_lift(g, C) ** 2 * np.tan(g), gamma)
    return xi, eta


def drop_inclination(u1: ArrayLike, eta_cut: float) -> FloatArray:
    """The inclination at which a horizontally launched body has fallen to ``eta_cut`` < 0
    (Eq. 35-2 integrated on 64 Gauss-Legendre panels, solved for gamma by bisection; the fall
    is monotonic in gamma).

    Parameters
    ----------
    u1 : array_like
        [1] launch speed over V_R of Eq. (29).
    eta_cut : float
        [1] the altitude below the launch, h g / V_R^2 < 0.

    Returns
    -------
    ndarray
        [rad] the inclination gamma where eta(gamma) = ``eta_cut``, in (-pi/2, 0).
    """
    C = 1.0 / np.asarray(u1, dtype=float) ** 2

    def eta_at(g: FloatArray) -> FloatArray:
        # eta(g) - eta_cut from 0 down to g, on 64 Gauss-Legendre panels
        edges = np.linspace(0.0, 1.0, 65) * g[..., None]
        vals = integrate_panels(
            lambda x: velocity_zero_lift(x, C[..., None, None]) ** 2 * np.tan(x),
            edges, order=12)
        return -vals.sum(axis=-1) - eta_cut

    lo = np.full(np.shape(C), -HALF_PI * (1 - 1e-12))
    hi = np.zeros(np.shape(C))
    return bisect(eta_at, lo, hi, iterations=80)


def limiting_distance(u1: ArrayLike, panels: int = 40, order: int = 16) -> FloatArray:
    """Fig. 4: xi_lim = int_{-pi/2}^0 u^2 dgamma for a horizontal launch (Eq. 35-1 in the limit
    gamma -> -pi/2, where the path turns vertical; per E6), with C = 1/u1^2.

    The integrand tends to 1 at -pi/2 with an s^2 ln s term (s = gamma + pi/2), and for a fast
    launch it peaks sharply at gamma = 0 (u(0) = u1), so the panels are graded geometrically
    towards both ends to keep the quadrature at rounding level.

    Parameters
    ----------
    u1 : array_like
        [1] launch speed over V_R of Eq. (29).
    panels : int, optional
        Gauss-Legendre panels graded towards each end.
    order : int, optional
        Gauss-Legendre points per panel.

    Returns
    -------
    ndarray
        [1] the limiting horizontal distance xi_lim = X g / V_R^2 (scaled per E5).
    """
    u1 = np.asarray(u1, dtype=float)
    C = 1.0 / u1**2
    ramp = np.geomspace(1e-13, 0.5, panels)
    s = HALF_PI * np.concatenate([[0.0], ramp, 1.0 - ramp[::-1][1:], [1.0]])
    edges = -HALF_PI + s
    vals = integrate_panels(lambda g: velocity_zero_lift(g, C[..., None, None]) ** 2,
                            np.broadcast_to(edges, C.shape + edges.shape), order=order)
    return vals.sum(axis=-1)


# --------------------------------------------------------------------------- Sec. 4.4
def A_function(u: ArrayLike) -> FloatArray:
    """Eq. (41): A(u) = 1/2 ln(1 + u^4), the integral of 2u^3/(1 + u^4) from 0 (Eq. 39).

    Parameters
    ----------
    u : array_like
        [1] speed over the reference speed of Sec. 4.4.

    Returns
    -------
    ndarray
        [1] A(u).
    """
    u = np.asarray(u, dtype=float)
    return 0.5 * np.log1p(u**4)


def B_function(u: ArrayLike) -> FloatArray:
    """Eq. (42) with the continuous arctangent branch (corrected per E7):
    B(u) = (1/sqrt2) [atan2(sqrt2 u, 1 - u^2) - 1/2 ln((1 + u^2 + sqrt2 u)/(1 + u^2 - sqrt2 u))].

    B(0) = 0 and B'(u) = 2u^2/(1 + u^4) > 0; the principal arctan would jump by pi/sqrt2 at u = 1.

    Parameters
    ----------
    u : array_like
        [1] speed over the reference speed of Sec. 4.4.

    Returns
    -------
    ndarray
        [1] B(u), the integral of 2u^2/(1 + u^4) from 0 (Eq. 40).
    """
    u = np.asarray(u, dtype=float)
    r2 = np.sqrt(2.0)
    return (np.arctan2(r2 * u, 1.0 - u**2)
            - 0.5 * np.log((1.0 + u**2 + r2 * u) / (1.0 + u**2 - r2 * u))) / r2


def max_lift_to_drag(CD0: FloatOrArray, K: FloatOrArray) -> FloatArray:
    """E_max = 1 / (2 sqrt(K C_D0)) (Sec. 4.4, after Eq. 38).

    Parameters
    ----------
    CD0 : float or ndarray
        [1] zero-lift drag coefficient of the parabolic polar, Eq. (20).
    K : float or ndarray
        [1] induced-drag factor of the parabolic polar, Eq. (20).

    Returns
    -------
    ndarray
        [1] the maximum lift-to-drag ratio.
    """
    return 1.0 / (2.0 * np.sqrt(K * CD0))


def reference_speed_level(wing_loading: FloatOrArray, rho: ArrayLike, CD0: FloatOrArray,
                          K: FloatOrArray) -> FloatArray:
    """V_R = sqrt(2 W / (rho S)) (K / C_D0)^(1/4), the reference speed of Sec. 4.4.

    Parameters
    ----------
    wing_loading : float or ndarray
        [lb/ft^2] W / S (any consistent force per area).
    rho : array_like
        [slug/ft^3] air density (consistent with ``wing_loading``).
    CD0, K : float or ndarray
        [1] coefficients of the parabolic polar, Eq. (20).

    Returns
    -------
    ndarray
        [ft/s] the reference speed (in the units the inputs imply).
    """
    return np.sqrt(2.0 * wing_loading / np.asarray(rho, dtype=float)) * (K / CD0) ** 0.25


def level_deceleration(V1: float, V2: float, rho: ArrayLike, wing_loading: float, CD0: float,
                       K: float, g: float) -> tuple[FloatArray, FloatArray]:
    """Eqs. (43)-(44): distance and time to decelerate at constant altitude from V1 to V2,
    X2 - X1 = V_R^2 E_max / g [A(u1) - A(u2)],  t2 - t1 = V_R E_max / g [B(u1) - B(u2)],
    with u = V / V_R (B per E7).  Units follow the inputs.

    Parameters
    ----------
    V1, V2 : float
        [ft/s] initial and final speed.
    rho : array_like
        [slug/ft^3] air density at the flight altitude.
    wing_loading : float
        [lb/ft^2] W / S.
    CD0, K : float
        [1] coefficients of the parabolic polar, Eq. (20).
    g : float
        [ft/s^2] acceleration of gravity.

    Returns
    -------
    distance : ndarray
        [ft] X2 - X1, Eq. (43).
    time : ndarray
        [s] t2 - t1, Eq. (44).
    """
    VR = reference_speed_level(wing_loading, rho, CD0, K)
    E = max_lift_to_drag(CD0, K)
    u1, u2 = V1 / VR, V2 / VR
    distance = VR**2 * E / g * (A_function(u1) - A_function(u2))
    time = VR * E / g * (B_function(u1) - B_function(u2))
    return distance, time



def lift_coefficient_level(wing_loading: FloatOrArray, rho: ArrayLike,
                           V: ArrayLike) -> FloatArray:
    """Eq. (38): the lift coefficient of level flight, C_L u^2 sqrt(K/C_D0) = 1, that is
    C_L = 2 (W/S) / (rho V^2) (lift equal to the weight).

    Parameters
    ----------
    wing_loading : float or ndarray
        [lb/ft^2] W / S.
    rho : array_like
        [slug/ft^3] air density.
    V : array_like
        [ft/s] flight speed.

    Returns
    -------
    ndarray
        [1] the lift coefficient that holds the altitude at speed ``V``.
    """
    return 2.0 * wing_loading / (np.asarray(rho, dtype=float) * np.asarray(V, dtype=float) ** 2)


def altitude_of_density(rho: ArrayLike) -> FloatArray:
    """The geopotential altitude [ft] at which the standard atmosphere of Fig. 6 has the
    density ``rho`` [slug/ft^3] (bisection on :func:`.atmosphere.density_slug_ft3`, which
    decreases with the altitude); NaN outside 0-65,616 ft.

    Parameters
    ----------
    rho : array_like
        [slug/ft^3] air density.

    Returns
    -------
    ndarray
        [ft] altitude h with density_slug_ft3(h) = ``rho``; NaN where no altitude of the model
        has that density.
    """
    rho = np.asarray(rho, dtype=float)
    lo, hi = 0.0, H_TOP_FT
    inside = (rho <= density_slug_ft3(lo)) & (rho >= density_slug_ft3(hi))
    target = np.where(inside, rho, density_slug_ft3(0.5 * (lo + hi)))
    h = bisect(lambda x: density_slug_ft3(x) - target, np.full(rho.shape, lo),
               np.full(rho.shape, hi))
    return np.where(inside, h, np.nan)


def _slope_A(u: ArrayLike) -> FloatArray:
    """d/dV_R [V_R^2 A(V/V_R)] / V_R = 2 A(u) - u A'(u) = ln(1 + u^4) - 2 u^4/(1 + u^4)
    (Eq. 41); it falls on (0, 1) and rises beyond, its minimum ln 2 - 1 at u = 1."""
    u4 = np.asarray(u, dtype=float) ** 4
    return np.log1p(u4) - 2.0 * u4 / (1.0 + u4)


def _slope_B(u: ArrayLike) -> FloatArray:
    """d/dV_R [V_R B(V/V_R)] = B(u) - u B'(u) = B(u) - 2 u^3/(1 + u^4) (Eq. 42, per E7); it
    falls on (0, 1) and rises beyond, its minimum at u = 1."""
    u = np.asarray(u, dtype=float)
    return B_function(u) - 2.0 * u**3 / (1.0 + u**4)


def optimal_final_speed_ratio(V1: float, V2: float) -> tuple[float, float]:
    """The u2 = V2/V_R at which the deceleration distance (Eq. 43) and time (Eq. 44) from V1
    to V2 are largest over V_R, i.e. over the altitude (V_R of Sec. 4.4 grows as the density
    falls).

    d/dV_R of V_R^2 [A(u1) - A(u2)] and of V_R [B(u1) - B(u2)] vanish where
    S(r u2) = S(u2), r = V1/V2 > 1, with S = 2A - u A' (distance) or B - u B' (time): both S
    fall on (0, 1) and rise beyond, so each root is unique and lies in [1/r, 1], where the
    difference goes from negative to positive.  It depends on r alone.

    Parameters
    ----------
    V1, V2 : float
        [ft/s] initial and final speed, V1 > V2 > 0.

    Returns
    -------
    u2_distance : float
        [1] V2/V_R at the largest distance, Eq. (43).
    u2_time : float
        [1] V2/V_R at the largest time, Eq. (44).
    """
    r = float(V1) / float(V2)

    def root(slope: Callable[[ArrayLike], FloatArray]) -> float:
        return float(bisect(lambda u2: slope(r * u2) - slope(u2), 1.0 / r, 1.0))

    return root(_slope_A), root(_slope_B)


def deceleration_maxima(V1: float, V2: float, wing_loading: float, CD0: float,
                        K: float) -> tuple[float, float]:
    """The altitudes [ft] of the standard atmosphere at which the level-flight deceleration
    distance (Eq. 43) and time (Eq. 44) from V1 to V2 are largest (:func:
    `optimal_final_speed_ratio`, then V_R = V2/u2 and the density of that V_R).

    Parameters
    ----------
    V1, V2 : float
        [ft/s] initial and final speed, V1 > V2.
    wing_loading : float
        [lb/ft^2] W / S.
    CD0, K : float
        [1] coefficients of the parabolic polar, Eq. (20).

    Returns
    -------
    h_distance, h_time : float
        [ft] altitude of the largest distance and of the largest time; NaN where it lies
        outside 0-65,616 ft (the distance or time is then monotonic in the altitude there).
    """
    u2 = np.array(optimal_final_speed_ratio(V1, V2))
    VR = V2 / u2
    # V_R = sqrt(2 W/(rho S)) (K/C_D0)^(1/4), solved for rho
    rho = 2.0 * wing_loading * np.sqrt(K / CD0) / VR**2
    h = altitude_of_density(rho)
    return float(h[0]), float(h[1])


def stall_altitude(V2: float, wing_loading: float, CL_max: float) -> float:
    """The altitude [ft] above which level flight at V2 needs C_L > ``CL_max`` (Eq. 38: C_L
    grows as the density falls): where rho = 2 (W/S) / (C_L,max V2^2).

    Parameters
    ----------
    V2 : float
        [ft/s] final speed of the deceleration.
    wing_loading : float
        [lb/ft^2] W / S.
    CL_max : float
        [1] the largest lift coefficient the aircraft can fly.

    Returns
    -------
    float
        [ft] that altitude; 0 when C_L > CL_max already at sea level, NaN when C_L stays
        below CL_max up to 65,616 ft.
    """
    rho = 2.0 * wing_loading / (CL_max * V2**2)
    if rho >= float(density_slug_ft3(0.0)):
        return 0.0
    return float(altitude_of_density(rho))
