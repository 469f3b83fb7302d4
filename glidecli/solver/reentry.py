"""Sec. 5.3 of the report: re-entry of a ballistic missile (zero lift, exponential atmosphere).

Variables (Eqs. 63-64): pi = K_B sigma, eps = u^2/2, with the ballistic factor
K_B = -2 K_D / sin(gamma) evaluated at the (fixed) entry inclination.  Heavy body (gravity kept):
d eps/d pi + eps - 1/pi = 0 (Eq. 65), eps = [C + Ei(pi)] exp(-pi) (Eq. 66); light body (gravity
dropped, Sec. 5.3.1): eps = C exp(-pi) (Eq. 78).  Ei is the principal-value exponential integral
``scipy.special.expi`` (ERRATA, convention of Sec. 5.3).  alpha = (dV/dt)/(g sin gamma) =
eps pi - 1 (Eq. 72) is the deceleration in g divided by |sin gamma| (positive when slowing).

Numerics: exp(pi) overflows and [C + Ei(pi)] exp(-pi) - 1/pi cancels for large pi, so every
formula is written with the scaled function exp(-x) Ei(x) (:func:`expi_scaled`, an asymptotic
series beyond x = 50) and the roots of Eqs. (70) and (74) are found by bisection in ln pi and
ln(pi - 1), over which they are well conditioned for C from 1 to 1e4 and beyond.

Sec. 5.3.2 (variable geometry, K_B = K_B1 / sigma^x): the transformation of coordinates that
maps it on the constant-geometry model, and the exact ratio of the maximum decelerations.

The last part integrates the unsimplified Eqs. (45) (gamma free) for ``glidecli verify``;
scipy.integrate is imported inside those functions.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.special import expi

from .numerics import bisect

EULER_GAMMA = float(np.euler_gamma)
EI_1 = float(expi(1.0))          # Ei(1) = 1.8951...: alpha_max ~ (C + Ei(1))/e for large C
_ASYMPTOTIC_FROM = 50.0          # exp(-x) Ei(x) by its asymptotic series beyond this
_ASYMPTOTIC_TERMS = 60


# --------------------------------------------------------------------------- Ei, scaled
def _asymptotic_sum(x, start):
    """sum_{k >= start} k! / x^k (divergent asymptotic series, summed while its terms fall;
    for x >= 50 the smallest term is below 1e-20 of the first)."""
    x = np.asarray(x, dtype=float)
    term = np.ones_like(x)
    for k in range(1, start + 1):
        term = term * k / x
    total = term.copy()
    k = start
    for _ in range(_ASYMPTOTIC_TERMS):
        k += 1
        nxt = term * k / x
        keep = nxt < term
        term = np.where(keep, nxt, 0.0)
        total = total + term
    return total


def expi_scaled(x):
    """exp(-x) Ei(x) for x > 0, without overflow (Ei as in Eq. 67, scipy.special.expi).

    Direct product up to x = 50; beyond, the asymptotic series exp(-x) Ei(x) = sum k!/x^(k+1).
    """
    x = np.asarray(x, dtype=float)
    big = x > _ASYMPTOTIC_FROM
    small = np.where(big, 1.0, x)
    direct = expi(small) * np.exp(-small)
    if not np.any(big):
        return direct
    xb = np.where(big, x, _ASYMPTOTIC_FROM + 1.0)
    return np.where(big, _asymptotic_sum(xb, 0) / xb, direct)


def expi_scaled_excess(x):
    """x exp(-x) Ei(x) - 1 for x > 0: the gravity part of Eq. (73) (it tends to 1/x + 2/x^2
    + ... as x -> infinity, where the direct difference would cancel)."""
    x = np.asarray(x, dtype=float)
    big = x > _ASYMPTOTIC_FROM
    small = np.where(big, 1.0, x)
    direct = small * expi(small) * np.exp(-small) - 1.0
    if not np.any(big):
        return direct
    xb = np.where(big, x, _ASYMPTOTIC_FROM + 1.0)
    return np.where(big, _asymptotic_sum(xb, 1), direct)


# --------------------------------------------------------------------------- Eqs. (63)-(68)
def ballistic_factor(K_D, gamma):
    """K_B = -2 K_D / sin(gamma) (Sec. 5.3, before Eq. 63); gamma < 0 (radians)."""
    return -2.0 * np.asarray(K_D, dtype=float) / np.sin(gamma)


def integration_constant(eps1, pi1):
    """C of Eq. (66) from the entry state: C = eps1 exp(pi1) - Ei(pi1), exact
    (ERRATA on Eq. 68).  ``eps1 = u1^2/2``, ``pi1 = K_B sigma1``."""
    eps1, pi1 = np.asarray(eps1, dtype=float), np.asarray(pi1, dtype=float)
    return eps1 * np.exp(pi1) - expi(pi1)


def integration_constant_approx(u1, eta1, K_B):
    """Eq. (68), corrected (ERRATA): C = u1^2/2 + eta1 - gamma_E - ln K_B, the small-pi1 form
    of :func:`integration_constant` (what must be small is eps1 pi1)."""
    return 0.5 * np.asarray(u1, dtype=float) ** 2 + eta1 - EULER_GAMMA - np.log(K_B)


def entry_energy(C, pi1):
    """eps1 = u1^2/2 at the entry point pi1 for the constant C: Eq. (66) at pi1."""
    return energy(pi1, C)


# --------------------------------------------------------------------------- heavy body
def energy(pi, C):
    """Eq. (66): eps = [C + Ei(pi)] exp(-pi) = C exp(-pi) + exp(-pi) Ei(pi) (scaled form).

    Negative where no real velocity exists (pi below the point where the body would have had
    zero speed); the callers turn that into NaN."""
    pi, C = np.broadcast_arrays(np.asarray(pi, dtype=float), np.asarray(C, dtype=float))
    big = pi > _ASYMPTOTIC_FROM
    small = np.where(big, 1.0, pi)
    direct = (C + expi(small)) * np.exp(-small)
    if not np.any(big):
        return direct
    return np.where(big, C * np.exp(-pi) + expi_scaled(pi), direct)


def velocity(pi, C):
    """Eq. (69): u = sqrt(2 [C + Ei(pi)] exp(-pi)); NaN where eps <= 0 (no such state)."""
    eps = energy(pi, C)
    return np.where(eps > 0, np.sqrt(2.0 * np.where(eps > 0, eps, 1.0)), np.nan)


def velocity_ratio(pi, C):
    """u / sqrt(2C) of Eq. (69), the ordinate of Figs. 12-13: sqrt(eps / C)."""
    eps = energy(pi, C)
    C = np.asarray(C, dtype=float)
    ok = eps > 0
    return np.where(ok, np.sqrt(np.where(ok, eps, 1.0) / C), np.nan)


def deceleration(pi, C):
    """Eqs. (72)-(73): alpha = eps pi - 1 = pi [C + Ei(pi)] exp(-pi) - 1, written as
    C pi exp(-pi) + [pi exp(-pi) Ei(pi) - 1] (no cancellation at large pi).  NaN where the
    state does not exist (eps <= 0)."""
    pi, C = np.broadcast_arrays(np.asarray(pi, dtype=float), np.asarray(C, dtype=float))
    eps = energy(pi, C)
    alpha = C * pi * np.exp(-pi) + expi_scaled_excess(pi)
    return np.where(eps > 0, alpha, np.nan)


def velocity_max_residual(pi, C):
    """Eq. (70) times exp(-pi): 1/pi - exp(-pi) Ei(pi) - C exp(-pi); zero at the velocity
    maximum, positive before it (smaller pi), negative after.  Strictly decreasing in pi."""
    pi = np.asarray(pi, dtype=float)
    return 1.0 / pi - expi_scaled(pi) - C * np.exp(-pi)


def velocity_max_point(C):
    """pi at the velocity maximum: the root of Eq. (70), C = exp(pi)/pi - Ei(pi) (Fig. 14).

    The right side falls monotonically from +inf to -inf (its derivative is -exp(pi)/pi^2),
    so the root is unique; for C >= 1 it lies in [0.5/(C+2), 3].  Bisection in ln pi.
    """
    C = np.asarray(C, dtype=float)
    if np.any(C < 1):
        raise ValueError("velocity_max_point: C must be >= 1")
    lo = np.log(0.5 / (C + 2.0))
    hi = np.full(C.shape, np.log(3.0))
    s = bisect(lambda s: velocity_max_residual(np.exp(s), C), lo, hi)
    return np.exp(s)


def velocity_max(C):
    """Eq. (71): u_max = sqrt(2 / pi) at the root of Eq. (70) (Fig. 15)."""
    return np.sqrt(2.0 / velocity_max_point(C))


def deceleration_max_residual(d, C):
    """Eq. (74) at pi = 1 + d, times exp(-pi): 1/d - exp(-pi) Ei(pi) - C exp(-pi); zero at the
    deceleration maximum; strictly decreasing in d > 0."""
    d = np.asarray(d, dtype=float)
    p = 1.0 + d
    return 1.0 / d - expi_scaled(p) - C * np.exp(-p)


def deceleration_max_excess(C):
    """pi - 1 at the deceleration maximum: Eq. (74), C = exp(pi)/(pi - 1) - Ei(pi), root
    pi > 1 (d alpha/d pi = eps (1 - pi) + 1 > 0 for pi <= 1, so there is none below).

    The right side falls from +inf to -inf on pi > 1 (derivative -exp(pi)/(pi (pi-1)^2)); for
    C >= 1 the root has pi - 1 in [e/(C+5), 3].  Returned as pi - 1, found by bisection in
    ln(pi - 1), so that alpha_max = 1/(pi - 1) keeps full precision when pi -> 1 (large C).
    """
    C = np.asarray(C, dtype=float)
    if np.any(C < 1) or np.any(C > 1e12):
        raise ValueError("deceleration_max_excess: C must lie in [1, 1e12] (beyond, pi - 1 "
                         "~ e/C is below the resolution of 1 + d)")
    values, inverse = np.unique(C, return_inverse=True)
    if values.size < C.size:          # e.g. one C broadcast over a K_B grid (Fig. 19)
        return deceleration_max_excess(values)[inverse].reshape(C.shape)
    lo = np.log(np.e / (C + 5.0))
    hi = np.full(C.shape, np.log(3.0))
    s = bisect(lambda s: deceleration_max_residual(np.exp(s), C), lo, hi)
    return np.exp(s)


def deceleration_max_point(C):
    """pi at the deceleration maximum, the root pi > 1 of Eq. (74) (Fig. 17)."""
    return 1.0 + deceleration_max_excess(C)


def deceleration_max(C):
    """Eq. (75): alpha_max = 1/(pi - 1) at the root of Eq. (74) (Fig. 18)."""
    return 1.0 / deceleration_max_excess(C)


# --------------------------------------------------------------------------- Fig. 19
def maximum_above_sea_level(C, K_B):
    """Whether the deceleration maximum lies above sea level (sigma = 1, pi = K_B): K_B > 1
    and inequality (76), C - exp(K_B)/(K_B - 1) + Ei(K_B) > 0 (corrected, ERRATA: the
    inequality alone also holds for K_B < 1, where there is no interior maximum).  Evaluated
    as pi* < K_B with pi* the root of Eq. (74), which is the same condition."""
    C, K_B = np.broadcast_arrays(np.asarray(C, dtype=float), np.asarray(K_B, dtype=float))
    return (K_B > 1.0) & (deceleration_max_point(C) < K_B)


def inequality_76(C, K_B):
    """The left side of inequality (76) as printed, times exp(-K_B) (scaled, same sign):
    C exp(-K_B) - 1/(K_B - 1) + exp(-K_B) Ei(K_B).  NaN at K_B = 1."""
    C, K_B = np.broadcast_arrays(np.asarray(C, dtype=float), np.asarray(K_B, dtype=float))
    one = K_B == 1.0
    k = np.where(one, 2.0, K_B)
    return np.where(one, np.nan, C * np.exp(-k) - 1.0 / (k - 1.0) + expi_scaled(k))


def sea_level_deceleration(C, K_B):
    """Eq. (77): alpha at sea level, K_B [C + Ei(K_B)] exp(-K_B) - 1 (Eq. 73 at pi = K_B)."""
    return deceleration(K_B, C)


def largest_deceleration(C, K_B):
    """The envelope of Fig. 19: the largest deceleration along a path from high altitude
    (pi -> 0) to sea level (pi = K_B).  alpha increases with pi up to the root pi* of Eq. (74)
    and falls after it, so it is Eq. (75) where pi* < K_B (maximum above sea level) and the
    sea-level value Eq. (77) otherwise.

    Returns (alpha, at_sea_level, pi_at_max) with pi_at_max = min(pi*, K_B).
    """
    C, K_B = np.broadcast_arrays(np.asarray(C, dtype=float), np.asarray(K_B, dtype=float))
    d = deceleration_max_excess(C)
    above = (1.0 + d) < K_B
    alpha = np.where(above, 1.0 / d, sea_level_deceleration(C, K_B))
    return alpha, ~above, np.where(above, 1.0 + d, K_B)


def boundary_deceleration(K_B):
    """The dot-dash line of Fig. 19, Eqs. (74) and (75) with pi = K_B, C eliminated:
    alpha = 1/(K_B - 1) for K_B > 1 (ERRATA on Eq. 76); NaN where it does not exist (K_B <= 1)."""
    K_B = np.asarray(K_B, dtype=float)
    ok = K_B > 1.0
    return np.where(ok, 1.0 / np.where(ok, K_B - 1.0, 1.0), np.nan)


def largest_deceleration_on_path(C, pi1, pi2):
    """The largest alpha (Eq. 73) over a path segment pi1 <= pi <= pi2: at the root of
    Eq. (74) if it lies inside (Eq. 75), else at the nearer end (alpha rises before the root
    and falls after it).  Returns (alpha, pi_at_max)."""
    C, pi1, pi2 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (C, pi1, pi2)))
    d = deceleration_max_excess(C)
    star = 1.0 + d
    inside = (star > pi1) & (star < pi2)
    at = np.clip(star, pi1, pi2)
    alpha = np.where(inside, 1.0 / d, deceleration(at, C))
    return alpha, np.where(inside, star, at)


# --------------------------------------------------------------------------- light body
def light_velocity_ratio(pi):
    """Eq. (80): u/sqrt(2C) = exp(-pi/2) (light body, gravity neglected)."""
    return np.exp(-0.5 * np.asarray(pi, dtype=float))


def light_velocity_ratio_altitude(eta, K_B):
    """Eq. (81): u/sqrt(2C) = exp[-(K_B/2) exp(-eta)] (Fig. 20)."""
    pi = np.asarray(K_B, dtype=float) * np.exp(-np.asarray(eta, dtype=float))
    return light_velocity_ratio(pi)


def light_deceleration_ratio(pi):
    """Eq. (82), corrected (ERRATA): alpha/C = pi exp(-pi) (light body; alpha, not a, and the
    gravity term -1 of Eq. 72 dropped with gravity)."""
    pi = np.asarray(pi, dtype=float)
    return pi * np.exp(-pi)


def light_deceleration_ratio_altitude(eta, K_B):
    """Eq. (83): alpha/C = K_B exp(-eta) exp[-K_B exp(-eta)] (Fig. 21)."""
    pi = np.asarray(K_B, dtype=float) * np.exp(-np.asarray(eta, dtype=float))
    return light_deceleration_ratio(pi)


def light_largest_deceleration_ratio(K_B):
    """Eqs. (84)-(85): the largest alpha/C of a light body, 1/e at pi = 1 if K_B >= 1 (above
    sea level), else K_B exp(-K_B) at sea level."""
    K_B = np.asarray(K_B, dtype=float)
    return np.where(K_B >= 1.0, np.exp(-1.0), light_deceleration_ratio(np.minimum(K_B, 1.0)))


def light_integration_constant(eps1, pi1):
    """The light-body constant of Eq. (78) from the entry state: C = eps1 exp(pi1); Eq. (79)
    C ~ u1^2/2 is its limit pi1 -> 0 (ERRATA on Eq. 79)."""
    return np.asarray(eps1, dtype=float) * np.exp(np.asarray(pi1, dtype=float))


# --------------------------------------------------------------------------- Sec. 5.3.2
def variable_geometry_coordinates(sigma, u, K_B1, x):
    """Sec. 5.3.2 transformation (ERRATA: the first r is pi) for K_B = K_B1 / sigma^x,
    0 <= x < 1: pi = K_B1 sigma^(1-x) / (1-x), eps = (1-x) u^2/2.  With them Eqs. (62-3) and
    (72) become d eps/d pi + eps - 1/pi = 0 and alpha = eps pi - 1 exactly (Eqs. 65, 72)."""
    sigma, u = np.asarray(sigma, dtype=float), np.asarray(u, dtype=float)
    return K_B1 * sigma ** (1.0 - x) / (1.0 - x), (1.0 - x) * 0.5 * u**2


def variable_geometry_constant(u1, eta1, K_B1, x):
    """The exact constant C of the variable-geometry missile from its entry state:
    C = eps1 exp(pi1) - Ei(pi1) in the coordinates of :func:`variable_geometry_coordinates`."""
    pi1, eps1 = variable_geometry_coordinates(np.exp(-np.asarray(eta1, dtype=float)), u1, K_B1, x)
    if np.any(pi1 > 700.0):
        raise ValueError("variable_geometry_constant: pi1 > 700 (x too close to 1)")
    return integration_constant(eps1, pi1)


def variable_geometry_constant_approx(u1, eta1, K_B1, x):
    """Eq. (86), corrected (ERRATA): C = (1-x)(u1^2/2 + eta1) - gamma_E - ln(K_B1/(1-x)),
    valid for pi1 << 1 (which fails sooner as x grows)."""
    return ((1.0 - x) * (0.5 * np.asarray(u1, dtype=float) ** 2 + eta1) - EULER_GAMMA
            - np.log(K_B1 / (1.0 - x)))


def variable_geometry_largest_deceleration(x, K_B1, u1, eta1):
    """The largest alpha (Eq. 72, deceleration in g per |sin gamma|) between the entry point
    and sea level of a missile with K_B = K_B1 / sigma^x (x = 0: constant geometry K_B1), from
    the transformed Eqs. (65), (73)-(75).  Returns (alpha, pi_at_max, C).

    Where the entry already lies past the maximum (pi1 > 1 and eps1 (pi1 - 1) >= 1, so that
    d alpha/d pi = eps (1 - pi) + 1 <= 0 from the start: spoilers so far out at entry that the
    missile brakes hardest there) the answer is the entry value pi1 eps1 - 1, and C (which
    may then be huge) is not needed: NaN is returned for it.
    """
    pi1, eps1 = variable_geometry_coordinates(math.exp(-eta1), u1, K_B1, x)
    pi1, eps1 = float(pi1), float(eps1)
    if pi1 > 1.0 and eps1 * (pi1 - 1.0) >= 1.0:
        return pi1 * eps1 - 1.0, pi1, math.nan
    C = float(variable_geometry_constant(u1, eta1, K_B1, x))
    if C < 1.0:
        raise ValueError("variable_geometry_largest_deceleration: C < 1 (entry far too slow)")
    alpha, at = largest_deceleration_on_path(C, pi1, K_B1 / (1.0 - x))
    return float(alpha), float(at), C


def deceleration_ratio(x, K_B1, u1, eta1):
    """Sec. 5.3.2: the exact ratio r of the largest deceleration of the variable-geometry
    missile (K_B = K_B1/sigma^x) to that of the constant-geometry one (K_B = K_B1), same entry
    state and inclination; the report's rule of thumb is r ~ 1 - x."""
    a_var = variable_geometry_largest_deceleration(x, K_B1, u1, eta1)[0]
    a_const = variable_geometry_largest_deceleration(0.0, K_B1, u1, eta1)[0]
    return a_var / a_const


# --------------------------------------------------------------------------- Eqs. (45)
def full_equations_altitude_rhs(eta, y, K_D):
    """Eqs. (45) with zero lift, exponential atmosphere, altitude eta as the independent
    variable (eta' = u sin g < 0 all along a re-entry): y = (xi, tau, u, gamma),
    d/d eta = (1/(u sin g)) d/d tau of xi' = u cos g, u' = -sin g - K_D u^2 sigma,
    u g' = -cos g, with sigma = exp(-eta)."""
    xi, tau, u, g = y
    s, c = math.sin(g), math.cos(g)
    dudt = -s - K_D * u * u * math.exp(-eta)
    rate = 1.0 / (u * s)
    return [c / s, rate, dudt * rate, -c / u * rate]


def full_equations_path(u1, gamma1, eta1, K_D, eta_end=0.0, rtol=1e-11, atol=1e-12):
    """Integrate Eqs. (45) (zero lift, gamma free) from the entry state (eta1, u1, gamma1) down
    to ``eta_end``; returns the solve_ivp solution in eta with dense output, and events at the
    velocity maximum (u' = 0) and at the deceleration maximum (d/dtau of -u' = 0)."""
    from scipy.integrate import solve_ivp

    def accel_rate(eta, y, K_D):          # d(u')/d tau, zero at an extremum of the deceleration
        _, _, u, g = y
        sigma = math.exp(-eta)
        s, c = math.sin(g), math.cos(g)
        dudt = -s - K_D * u * u * sigma
        return c * c / u - K_D * sigma * (2.0 * u * dudt - u**3 * s)

    def speed_rate(eta, y, K_D):
        _, _, u, g = y
        return -math.sin(g) - K_D * u * u * math.exp(-eta)

    return solve_ivp(full_equations_altitude_rhs, (eta1, eta_end), [0.0, 0.0, u1, gamma1],
                     args=(K_D,), method="DOP853", rtol=rtol, atol=atol, dense_output=True,
                     events=(speed_rate, accel_rate))


def full_equations_deceleration(eta, y, K_D):
    """-u' = sin g + K_D u^2 sigma: the deceleration in g of Eqs. (45) (zero lift)."""
    _, _, u, g = y
    return np.sin(g) + K_D * u * u * np.exp(-eta)


def heavy_body_path(pi1, eps1, pi_end, light=False, rtol=1e-12, atol=1e-14):
    """Integrate the simplified model numerically in s = ln pi and y = ln eps (smooth down to
    tiny pi, relative accuracy even where a light body's eps falls to exp(-100)): Eq. (65),
    d eps/ds = 1 - pi eps (heavy body), or d eps/ds = -pi eps (light body, Sec. 5.3.1), from
    (pi1, eps1 > 0) to ``pi_end``.  Events: the velocity maximum (pi eps = 1) and the
    deceleration maximum (eps (1 - pi) + 1 = 0, i.e. d alpha/ds = 0).  Returns the solve_ivp
    solution in s with dense output of ln eps."""
    from scipy.integrate import solve_ivp

    g = 0.0 if light else 1.0

    def rhs(s, y):
        return [g * math.exp(-y[0]) - math.exp(s)]

    def speed_max(s, y):
        return math.exp(s + y[0]) - 1.0

    def decel_max(s, y):
        return math.exp(y[0]) * (1.0 - math.exp(s)) + g

    return solve_ivp(rhs, (math.log(pi1), math.log(pi_end)), [math.log(eps1)], method="DOP853",
                     rtol=rtol, atol=atol, dense_output=True, events=(speed_max, decel_max))


# --------------------------------------------------------------------------- claims of Sec. 5.3
def claim_entry_speed(C, eta1, K_B, lambda_ft, g_ft_s2, earth_radius_ft=20.9e6):
    """"Typical values are C = 100 for intermediate range missiles and C = 300 for long range
    missiles" (after Eq. 68).  The entry speed V1 (ft/s) that a constant C means at entry
    altitude eta1 for ballistic factor K_B (exact relation, Eq. 66 at pi1), and, to put a range
    on it, the minimum-energy ballistic range over a spherical, airless Earth for a burnout at
    that speed: sin(Phi/2) = nu / (2 - nu), nu = V^2 / (g R).  Returns (V1_ft_s, range_nmi);
    the range is NaN from nu = 1 up (circular speed: no ballistic range exists)."""
    pi1 = np.asarray(K_B, dtype=float) * np.exp(-np.asarray(eta1, dtype=float))
    V1 = np.sqrt(2.0 * entry_energy(C, pi1) * lambda_ft * g_ft_s2)
    nu = V1**2 / (g_ft_s2 * earth_radius_ft)
    ok = nu < 1.0
    phi = 2.0 * np.arcsin(np.where(ok, nu, 0.0) / (2.0 - np.where(ok, nu, 0.0)))
    return V1, np.where(ok, phi * earth_radius_ft / 6076.115, np.nan)


def claim_alpha_over_C_independent(C_a=100.0, C_b=300.0, pi_range=(1e-3, 10.0), n=4001):
    """"alpha/C ... is roughly independent of C" (Fig. 16, C = 100 and 300): the largest
    difference of alpha/C (Eq. 73) between the two over the pi range of Fig. 16, as a fraction
    of the peak 1/e, and the two maxima alpha_max/C (Eq. 75).  Returns
    (max_diff_over_peak, alpha_max_over_C_a, alpha_max_over_C_b)."""
    pi = np.geomspace(*pi_range, n)
    diff = np.max(np.abs(deceleration(pi, C_a) / C_a - deceleration(pi, C_b) / C_b))
    return (float(diff * np.e), float(deceleration_max(C_a) / C_a),
            float(deceleration_max(C_b) / C_b))


def claim_light_body_distribution(C, pi_min=0.2, pi_max=10.0, tol=0.05, n=4001):
    """"for values of pi > 0.2, the light body approximation is sufficiently precise in the
    prediction of both the velocity distribution and the acceleration distribution" (Sec. 5.3.1):
    over pi_min <= pi <= pi_max, the largest deviation of Eq. (80) from Eq. (69) and of Eq. (82)
    from Eq. (73): relative, and absolute on the figures' normalised axes (u/sqrt(2C),
    alpha/C); and the largest pi up to which both relative deviations stay below ``tol``.
    Returns a dict."""
    pi = np.geomspace(pi_min, pi_max, n)
    u, ul = velocity_ratio(pi, C), light_velocity_ratio(pi)
    a, al = deceleration(pi, C) / C, light_deceleration_ratio(pi)
    rel_u, rel_a = np.abs(ul / u - 1.0), np.abs(al / a - 1.0)
    bad = (rel_u > tol) | (rel_a > tol)
    first_bad = pi[np.argmax(bad)] if bad.any() else np.inf
    ok = pi < first_bad
    return {"velocity_rel": float(rel_u.max()), "velocity_abs": float(np.abs(ul - u).max()),
            "decel_rel": float(rel_a.max()), "decel_abs": float(np.abs(al - a).max()),
            "velocity_rel_at_pi_min": float(rel_u[0]), "decel_rel_at_pi_min": float(rel_a[0]),
            "pi_within_tol": float(pi[ok][-1]) if ok.any() else math.nan}


def claim_light_body_envelope(C, K_B_min=0.2, K_B_max=50.0, n=4001):
    """"the light-body approximation is also sufficiently precise [for the largest deceleration,
    Fig. 19], provided the ballistic factor exceeds 0.2": the largest relative deviation of
    Eqs. (84)-(85) from the heavy-body envelope (Eqs. 74-77) for K_B in [K_B_min, K_B_max]
    (it is largest at K_B_min).  Returns (max_rel_dev, K_B_at_max)."""
    K_B = np.geomspace(K_B_min, K_B_max, n)
    heavy = largest_deceleration(C, K_B)[0]
    dev = np.abs(C * light_largest_deceleration_ratio(K_B) / heavy - 1.0)
    return float(dev.max()), float(K_B[np.argmax(dev)])


def claim_velocity_loss(K_B):
    """"values of K_B < 0.1 yield re-entry paths characterized by velocity drops of less than 5%
    of the initial velocity" (Fig. 20): the light-body velocity loss at sea level, where it is
    largest, 1 - exp(-K_B/2) (Eq. 81 at eta = 0)."""
    return 1.0 - light_velocity_ratio_altitude(0.0, K_B)


def claim_variable_geometry(x, K_B1, u1, eta1):
    """"the maximum deceleration occurring in a variable geometry missile such that x = 0.4 is
    about 60% of [that of] a constant geometry missile" (r ~ 1 - x, Sec. 5.3.2): the exact
    ratio, the rule, and the transformed entry pi1 = K_B1 sigma1^(1-x)/(1-x) on whose
    smallness the rule depends.  Returns (r, 1 - x, pi1)."""
    pi1, _ = variable_geometry_coordinates(math.exp(-eta1), u1, K_B1, x)
    return float(deceleration_ratio(x, K_B1, u1, eta1)), 1.0 - x, float(pi1)


def variable_geometry_rule_validity(K_B1, u1, eta1, tol=0.05, n=181):
    """The range of validity of r ~ 1 - x for one entry state: the largest x (scanning
    0 < x <= 0.9) up to which |r/(1 - x) - 1| <= tol, and the transformed entry pi1 there.
    Returns (x_max, pi1_at_x_max)."""
    xs = np.linspace(0.005, 0.9, n)
    ok = np.array([abs(deceleration_ratio(x, K_B1, u1, eta1) / (1.0 - x) - 1.0) <= tol
                   for x in xs])
    last = int(np.argmin(ok)) - 1 if not ok.all() else n - 1
    if last < 0:
        return math.nan, math.nan
    x = float(xs[last])
    return x, float(variable_geometry_coordinates(math.exp(-eta1), u1, K_B1, x)[0])
