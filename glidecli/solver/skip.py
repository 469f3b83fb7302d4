"""Sec. 5.4 of the report: skipping paths in an exponential atmosphere.

The model is Eqs. (87)-(88) (gravity neglected against the aerodynamic forces) with the
kinematics (45-1)-(45-2), at constant K_L, K_D and E = K_L / K_D:

    xi' = u cos g,   sigma' = -u sigma sin g,   u' = -K_D u^2 sigma,   g' = K_L u sigma,

with sigma = exp(-eta).  The path starts at (xi1 = 0, eta1, gamma1 < 0) and, by Eq. (91),
leaves the atmosphere at eta2 = eta1 with gamma2 = -gamma1.  Angles are in radians.

The constant of Eq. (90) is C = K_L sigma1 - cos gamma1 (ERRATA: a different constant from the
C of Sec. 5.3).  Every closed form below is written in terms of

    s = K_L sigma1          (small: 4.5e-5 K_L at eta1 = 10)
    1 + C = s + 2 sin^2(gamma1/2)
    C + cos g = s + (cos g - cos gamma1) = s - 2 sin((g+gamma1)/2) sin((g-gamma1)/2)

so that nothing cancels near the entry or exit (where C + cos g = s) or for shallow entries.
The formulas need |C| < 1 (C > -1 always holds; C < 1 means the entry lies in the thin outer
atmosphere, s < 1 + cos gamma1).
"""
from __future__ import annotations

import numpy as np

# --------------------------------------------------------------------------- helpers


def entry_lift(K_L, eta1):
    """s = K_L sigma1 = K_L exp(-eta1), the lift factor times the entry density (Eq. 90)."""
    return np.asarray(K_L, dtype=float) * np.exp(-np.asarray(eta1, dtype=float))


def integration_constant(gamma1, K_L, eta1):
    """Eq. (90): C = K_L sigma1 - cos gamma1 (Sec. 5.4; not the C of Sec. 5.3, ERRATA)."""
    return entry_lift(K_L, eta1) - np.cos(gamma1)


def cos_difference(gamma, gamma1):
    """cos(gamma) - cos(gamma1) = -2 sin((gamma+gamma1)/2) sin((gamma-gamma1)/2), without the
    cancellation of the plain difference for nearby angles."""
    gamma, gamma1 = np.asarray(gamma, dtype=float), np.asarray(gamma1, dtype=float)
    return -2.0 * np.sin(0.5 * (gamma + gamma1)) * np.sin(0.5 * (gamma - gamma1))


def lift_density(gamma, gamma1, s):
    """K_L sigma = C + cos gamma = s + cos gamma - cos gamma1, Eq. (90), computed stably."""
    return s + cos_difference(gamma, gamma1)


# --------------------------------------------------------------------------- geometry
def altitude(gamma, gamma1, K_L, eta1):
    """Eq. (91): eta = ln(K_L / (C + cos gamma)), written as
    eta = eta1 - ln(1 + (cos gamma - cos gamma1) / (K_L sigma1)), exact at entry and exit."""
    s = entry_lift(K_L, eta1)
    return np.asarray(eta1, dtype=float) - np.log1p(cos_difference(gamma, gamma1) / s)


def lowest_altitude(gamma1, K_L, eta1):
    """Eq. (91) at gamma = 0 (the minimum altitude of the path, Sec. 5.4):
    eta_low = ln(K_L / (1 + C)), with 1 + C = K_L sigma1 + 2 sin^2(gamma1/2)."""
    return altitude(0.0, gamma1, K_L, eta1)


def ground_clearance_margin(gamma1, K_L, eta1):
    """K_L - (1 + C) = K_L (1 - sigma1) - (1 - cos gamma1): positive when the path clears the
    ground (the condition K_L > 1 + C of Sec. 5.4, ERRATA); zero for a path grazing eta = 0."""
    K_L = np.asarray(K_L, dtype=float)
    return -K_L * np.expm1(-np.asarray(eta1, dtype=float)) - 2.0 * np.sin(0.5 * np.asarray(gamma1)) ** 2


def grazing_entrance_angle(K_L, eta1):
    """The entrance angle (< 0) whose path just touches the ground, from K_L = 1 + C (Sec. 5.4,
    after Eq. 91; ERRATA):
    cos gamma1 = 1 - K_L (1 - sigma1), i.e. gamma1 = -2 arcsin(sqrt(K_L (1 - sigma1) / 2)).
    NaN where every entrance angle above -90 deg clears the ground (K_L (1 - sigma1) >= 1)."""
    q = -np.asarray(K_L, dtype=float) * np.expm1(-np.asarray(eta1, dtype=float))
    with np.errstate(invalid="ignore"):
        g = -2.0 * np.arcsin(np.sqrt(np.where(q < 1.0, q, np.nan) / 2.0))
    return g


def _log_ratio(gamma, gamma1, s):
    """L(gamma) = ln((k + t) / (k - t)) with t = tan(gamma/2), k = sqrt((1+C)/(1-C)): the
    logarithm of Eq. (93) (|t| < k on the path).  The small one of k -+ t is obtained from
    k^2 - t^2 = (1 + t^2)(C + cos gamma)/(1 - C), which Eq. (90) gives without cancellation."""
    gamma = np.asarray(gamma, dtype=float)
    one_plus_C = s + 2.0 * np.sin(0.5 * gamma1) ** 2
    one_minus_C = 2.0 - one_plus_C
    k = np.sqrt(one_plus_C / one_minus_C)
    t = np.tan(0.5 * gamma)
    k2_t2 = (1.0 + t * t) * lift_density(gamma, gamma1, s) / one_minus_C
    big = k + np.abs(t)
    small = k2_t2 / big                       # k - |t|
    # t <= 0: k + t is the small one; t > 0: k - t is.
    return np.where(t <= 0, np.log(small) - np.log(big), np.log(big) - np.log(small))


def _cot_factor(gamma1, s):
    """C / sqrt(1 - C^2) with 1 - C^2 = (1 + C)(1 - C) (Eq. 93)."""
    one_plus_C = s + 2.0 * np.sin(0.5 * gamma1) ** 2
    C = one_plus_C - 1.0
    return C / np.sqrt(one_plus_C * (2.0 - one_plus_C))


def range_exact(gamma, gamma1, K_L, eta1):
    """Eq. (93) with xi1 = 0: xi = (gamma - gamma1) - C/sqrt(1 - C^2) [L(gamma) - L(gamma1)],
    L = ln|(tan(g/2) + k)/(tan(g/2) - k)|, k = sqrt((1+C)/(1-C)); exact within Eqs. (87)-(88)
    (dxi/dgamma = cos g / (cos g + C)).  Valid for |C| < 1."""
    gamma = np.asarray(gamma, dtype=float)
    s = entry_lift(K_L, eta1)
    return (gamma - gamma1) - _cot_factor(gamma1, s) * (_log_ratio(gamma, gamma1, s)
                                                         - _log_ratio(gamma1, gamma1, s))


def phi_parameter(gamma1, K_L, eta1):
    """phi = K_L sigma1 / sin^2 gamma1, the small parameter of Eq. (94) (ERRATA)."""
    return entry_lift(K_L, eta1) / np.sin(gamma1) ** 2


def range_report(gamma, gamma1, K_L, eta1):
    """Eq. (94), the report's approximation of Eq. (93) for phi << 1 (xi1 = 0):
    xi = gamma - gamma1 - cot(gamma1) ln| (2+phi)/phi * ((1+phi) T1 - T)/((1+phi) T1 + T) |,
    T = tan(gamma/2), T1 = tan(gamma1/2).  The sums are formed as phi T1 + (T1 -+ T) with
    T1 -+ T = sin((gamma1 -+ gamma)/2) / (cos(gamma1/2) cos(gamma/2)), stable at both ends."""
    gamma = np.asarray(gamma, dtype=float)
    phi = phi_parameter(gamma1, K_L, eta1)
    T1 = np.tan(0.5 * gamma1)
    cc = np.cos(0.5 * gamma1) * np.cos(0.5 * gamma)
    num = phi * T1 + np.sin(0.5 * (gamma1 - gamma)) / cc
    den = phi * T1 + np.sin(0.5 * (gamma1 + gamma)) / cc
    return (gamma - gamma1) - (np.log1p(2.0 / phi) + np.log(num / den)) / np.tan(gamma1)


def total_range_report(gamma1, K_L, eta1):
    """Eq. (95) (ERRATA: the left side is the total range xi2, xi1 = 0):
    xi2 = -2 [gamma1 + cot(gamma1) (eta1 + ln(2 sin^2 gamma1 / K_L))]."""
    gamma1 = np.asarray(gamma1, dtype=float)
    return -2.0 * (gamma1 + (np.asarray(eta1) + np.log(2.0 * np.sin(gamma1) ** 2
                                                       / np.asarray(K_L))) / np.tan(gamma1))


def total_range_eq94(gamma1, K_L, eta1):
    """Eq. (94) at the exit gamma = -gamma1: xi2 = -2 [gamma1 + cot(gamma1) ln((2+phi)/phi)]
    (Eq. 95 replaces ln((2+phi)/phi) by ln(2/phi))."""
    phi = phi_parameter(gamma1, K_L, eta1)
    return -2.0 * (np.asarray(gamma1) + np.log1p(2.0 / phi) / np.tan(gamma1))


def total_range_exact(gamma1, K_L, eta1):
    """Eq. (93) at the exit gamma = -gamma1 (L is odd in gamma):
    xi2 = -2 gamma1 + 2 C/sqrt(1 - C^2) L(gamma1)."""
    s = entry_lift(K_L, eta1)
    gamma1 = np.asarray(gamma1, dtype=float)
    return -2.0 * gamma1 + 2.0 * _cot_factor(gamma1, s) * _log_ratio(gamma1, gamma1, s)


# --------------------------------------------------------------------------- velocity
def velocity_ratio(gamma, gamma1, E):
    """Eq. (92): u / u1 = exp((gamma1 - gamma) / E); at the exit u2/u1 = exp(2 gamma1 / E)."""
    return np.exp((np.asarray(gamma1, dtype=float) - np.asarray(gamma, dtype=float)) / np.asarray(E))


def nondimensional_speed(V_ft_s, lambda_ft, g_ft_s2):
    """u = V / sqrt(lambda g), the reference speed of Sec. 5 (Eq. 45)."""
    return np.asarray(V_ft_s, dtype=float) / np.sqrt(lambda_ft * g_ft_s2)


# --------------------------------------------------------------------------- accelerations
def normal_acceleration(gamma, gamma1, E, s=0.0):
    """alpha_n / u1^2 along the path, Eqs. (97) with (90) and (92) (corrected Eq. 98, ERRATA:
    the left side is alpha_n/u1^2): (s + cos gamma - cos gamma1) exp(2 (gamma1 - gamma)/E).
    ``s`` = K_L sigma1; the report drops it (s = 0), which makes the result depend on gamma1
    and E alone."""
    return lift_density(gamma, gamma1, s) * velocity_ratio(gamma, gamma1, E) ** 2


def tangential_from_normal(alpha_n, E):
    """alpha_t = alpha_n / E (after Eq. 97, ERRATA)."""
    return np.asarray(alpha_n, dtype=float) / np.asarray(E)


def total_from_normal(alpha_n, E):
    """alpha = alpha_n sqrt(1 + E^2) / E (after Eq. 97, ERRATA)."""
    E = np.asarray(E, dtype=float)
    return np.asarray(alpha_n, dtype=float) * np.sqrt(1.0 + E * E) / E


def max_acceleration_inclination(gamma1, E, s=0.0):
    """gamma*, the root in (gamma1, 0) of Eq. (99): sin g + (2/E)(cos g - cos gamma1 + s) = 0
    (s = K_L sigma1; the report's Eq. 99 has s = 0).  Closed form (ERRATA): with
    t = tan(g/2) the equation is a(1-C) t^2 - 2t - a(1+C) = 0, a = 2/E, C = s - cos gamma1,
    and its negative root is t* = -a(1+C) / (1 + sqrt(1 + a^2 (1+C)(1-C))).  The left side of
    Eq. (99) increases on (gamma1, 0), so this root is the only one there; the other root of
    the quadratic (t > 0) is the minimum of alpha_n beyond the exit."""
    E = np.asarray(E, dtype=float)
    a = 2.0 / E
    one_plus_C = s + 2.0 * np.sin(0.5 * np.asarray(gamma1, dtype=float)) ** 2
    one_minus_C = 2.0 - one_plus_C
    t = -a * one_plus_C / (1.0 + np.sqrt(1.0 + a * a * one_plus_C * one_minus_C))
    return 2.0 * np.arctan(t)


def max_normal_acceleration(gamma1, E, s=0.0):
    """alpha_n,max / u1^2 = alpha_n(gamma*) / u1^2 (corrected Eq. 98 at the root of Eq. 99).
    With Eq. (99), C + cos gamma* = -(E/2) sin gamma*, so
    alpha_n,max / u1^2 = -(E/2) sin(gamma*) exp(2 (gamma1 - gamma*)/E), free of cancellation."""
    E = np.asarray(E, dtype=float)
    gs = max_acceleration_inclination(gamma1, E, s)
    return -0.5 * E * np.sin(gs) * np.exp(2.0 * (np.asarray(gamma1) - gs) / E)


def lowest_point_normal_acceleration(gamma1, E, s=0.0):
    """Corrected Eq. (100) (ERRATA: alpha_n/u1^2 on the left):
    alpha_n,low / u1^2 = (1 - cos gamma1 + s) exp(2 gamma1 / E), 1 - cos = 2 sin^2(gamma1/2)."""
    gamma1 = np.asarray(gamma1, dtype=float)
    return (s + 2.0 * np.sin(0.5 * gamma1) ** 2) * np.exp(2.0 * gamma1 / np.asarray(E))


# --------------------------------------------------------------------------- claims
def claim_range_trends(gamma1, K_L, eta1):
    """"The range flown during the skipping phase decreases as the lift factor and the modulus
    of the entrance angle increase" (Sec. 5.4, Figs. 22-24).

    ``gamma1`` (1-d, radians, monotone) and ``K_L`` (1-d, increasing) span the grid.  Returns
    the largest increase of the total range per step of |gamma1| and per step of K_L, for Eq. (95)
    and for the exact Eq. (93), over the points where the path clears the ground: the claim
    holds where these are negative."""
    g = np.asarray(gamma1, dtype=float)
    order = np.argsort(-g)                       # |gamma1| increasing
    g = g[order][:, None]
    K = np.asarray(K_L, dtype=float)[None, :]
    ok = ground_clearance_margin(g, K, eta1) > 0
    out = {}
    for name, fun in (("eq95", total_range_report), ("exact", total_range_exact)):
        xi = np.where(ok, fun(g, K, eta1), np.nan)
        out[f"max_step_in_abs_gamma1_{name}"] = float(np.nanmax(np.diff(xi, axis=0)))
        out[f"max_step_in_K_L_{name}"] = float(np.nanmax(np.diff(xi, axis=1)))
    return out


def claim_acceleration_trends(gamma1, E):
    """"The maximum normal acceleration increases with the lift to drag ratio, the maximum
    tangential deceleration decreases" (Sec. 5.4 and Conclusions).  Over the grid of
    ``gamma1`` (radians) and increasing ``E`` returns the smallest relative step of
    alpha_n,max and the largest relative step of alpha_t,max from one E to the next (report's
    normalisation, s = 0): the claim holds where the first is positive and the second negative."""
    g = np.asarray(gamma1, dtype=float)[:, None]
    E = np.asarray(E, dtype=float)[None, :]
    an = max_normal_acceleration(g, E)
    at = tangential_from_normal(an, E)
    return {"min_rel_step_alpha_n_max": float(np.min(np.diff(an, axis=1) / an[:, :-1])),
            "max_rel_step_alpha_t_max": float(np.max(np.diff(at, axis=1) / at[:, :-1]))}


def range_peak_entrance_angle(K_L, eta1):
    """The |gamma1| (radians) at which the exact total range (Eq. 93) is largest, for scalar
    K_L, eta1.  Below it the range falls again as the entry gets shallower (the path then runs
    ever closer to the entry density, phi = K_L sigma1 / sin^2 gamma1 is no longer small), so
    "the range decreases as |gamma1| increases" holds only above this angle."""
    from scipy.optimize import minimize_scalar

    s = float(entry_lift(K_L, eta1))
    hi = min(1.5, 200.0 * np.sqrt(s))
    res = minimize_scalar(lambda a: -float(total_range_exact(-a, K_L, eta1)),
                          bounds=(1e-3 * np.sqrt(s), hi), method="bounded",
                          options={"xatol": 1e-12})
    return float(res.x)


def total_acceleration_max(gamma1, E, s=0.0):
    """alpha_max / u1^2 = alpha_n,max / u1^2 * sqrt(1 + E^2)/E (after Eq. 97, ERRATA; Fig. 28)."""
    return total_from_normal(max_normal_acceleration(gamma1, E, s), E)


def optimal_lift_to_drag(gamma1, E_bounds=(0.02, 50.0)):
    """The E that minimises alpha_max / u1^2 at entrance angle ``gamma1`` (scalar, radians):
    the report's "for an entrance angle of twenty degrees, this minimum occurs for a lift to
    drag ratio of about one".  Returns (E_opt, alpha_max/u1^2 there)."""
    from scipy.optimize import minimize_scalar

    res = minimize_scalar(lambda lnE: float(total_acceleration_max(gamma1, np.exp(lnE))),
                          bounds=tuple(np.log(E_bounds)), method="bounded",
                          options={"xatol": 1e-12})
    E_opt = float(np.exp(res.x))
    return E_opt, float(total_acceleration_max(gamma1, E_opt))


def acceleration_in_g(alpha_over_u1sq, V1_ft_s, lambda_ft, g_ft_s2):
    """An acceleration in g from its value over u1^2: alpha is already in g (Eq. 96) and
    u1 = V1 / sqrt(lambda g), so alpha = (alpha/u1^2) V1^2 / (lambda g)."""
    return np.asarray(alpha_over_u1sq) * nondimensional_speed(V1_ft_s, lambda_ft, g_ft_s2) ** 2


def claim_twenty_to_thirty_g(V1_ft_s, E, lambda_ft, g_ft_s2, band=(20.0, 30.0),
                             gamma1_max_deg=40.0, s=0.0):
    """"Accelerations in the order of 20-30 g are not impossible during the skipping phase."

    For entry speed ``V1_ft_s`` and lift-to-drag ratio ``E`` (scalars), the total acceleration
    alpha_max (g) grows monotonically with |gamma1|; returns the |gamma1| interval (deg) in which
    it lies in ``band`` (NaN ends where the band is not reached within ``gamma1_max_deg``) and
    the value at the steepest entry.  ``s`` = K_L sigma1 (0: the report's normalisation)."""
    from .numerics import bisect

    def alpha_g(abs_deg):
        return acceleration_in_g(total_acceleration_max(-np.radians(abs_deg), E, s),
                                 V1_ft_s, lambda_ft, g_ft_s2)

    top = float(alpha_g(gamma1_max_deg))
    ends = []
    for level in band:
        if top < level:
            ends.append(np.nan)
        else:
            ends.append(float(bisect(lambda d: alpha_g(d) - level, 1e-9, gamma1_max_deg)))
    return {"abs_gamma1_deg_at_band": tuple(ends), "alpha_g_at_max_angle": top}


def claim_descending_branch(gamma1, E, s=0.0):
    """"The point of maximum acceleration occurs during the descending portion of the flight
    trajectory": returns the largest gamma* (must be < 0, before the lowest point) and the
    smallest gamma* - gamma1 (must be > 0, after the entry) over the grid."""
    g = np.asarray(gamma1, dtype=float)[:, None]
    gs = max_acceleration_inclination(g, np.asarray(E, dtype=float)[None, :], s)
    return {"max_gamma_star": float(np.max(gs)), "min_gamma_star_minus_gamma1": float(np.min(gs - g))}


def skip_distance_miles(gamma1, K_L, eta1, lambda_ft):
    """"The relatively short distance covered in the skipping phase (order of magnitude:
    10^2 miles)": the exact total range of Eq. (93) in statute miles, xi2 lambda / 5280."""
    return total_range_exact(gamma1, K_L, eta1) * lambda_ft / 5280.0
