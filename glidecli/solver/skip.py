"""Sec. 5.4 of the report: skipping paths in an exponential atmosphere.

The model is Eqs. (87)-(88) (gravity neglected against the aerodynamic forces) with the
kinematics (45-1)-(45-2), at constant K_L, K_D and E = K_L / K_D:

    xi' = u cos g,   sigma' = -u sigma sin g,   u' = -K_D u^2 sigma,   g' = K_L u sigma,

with sigma = exp(-eta).  The path starts at (xi1 = 0, eta1, gamma1 < 0) and, by Eq. (91),
leaves the atmosphere at eta2 = eta1 with gamma2 = -gamma1.  Angles are in radians; every
quantity here is nondimensional (xi = X / lambda, eta = h / lambda, u = V / sqrt(lambda g),
accelerations in g divided by u1^2).

The constant of Eq. (90) is C = K_L sigma1 - cos gamma1 (corrected per E21: a different constant
from the C of Sec. 5.3).  Every closed form below is written in terms of

    s = K_L sigma1          (small: 4.5e-5 K_L at eta1 = 10)
    1 + C = s + 2 sin^2(gamma1/2)
    C + cos g = s + (cos g - cos gamma1) = s - 2 sin((g+gamma1)/2) sin((g-gamma1)/2)

so that nothing cancels near the entry or exit (where C + cos g = s) or for shallow entries.
The formulas need |C| < 1 (C > -1 always holds; C < 1 means the entry lies in the thin outer
atmosphere, s < 1 + cos gamma1).

The equations of motion themselves (Eqs. 87-88, and the full Eqs. 45 they simplify) are
:func:`glidecli.motion.equations.exponential_rhs`; nothing here integrates.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .types import ArrayLike, FloatArray, FloatOrArray


# --------------------------------------------------------------------------- helpers
def entry_lift(K_L: ArrayLike, eta1: ArrayLike) -> FloatArray:
    """s = K_L sigma1 = K_L exp(-eta1), the lift factor times the entry density (Eq. 90).

    Parameters
    ----------
    K_L : array_like
        [1] lift factor, Eq. (47).
    eta1 : array_like
        [1] entry altitude h1 / lambda.

    Returns
    -------
    ndarray
        [1] s = K_L sigma1.
    """
    return np.asarray(K_L, dtype=float) * np.exp(-np.asarray(eta1, dtype=float))


def integration_constant(gamma1: ArrayLike, K_L: ArrayLike, eta1: ArrayLike) -> FloatArray:
    """Eq. (90): C = K_L sigma1 - cos gamma1 (Sec. 5.4; not the C of Sec. 5.3, per E21).

    Parameters
    ----------
    gamma1 : array_like
        [rad] entrance angle (< 0).
    K_L : array_like
        [1] lift factor, Eq. (47).
    eta1 : array_like
        [1] entry altitude h1 / lambda.

    Returns
    -------
    ndarray
        [1] the constant C of Eq. (90).
    """
    return entry_lift(K_L, eta1) - np.cos(gamma1)


def cos_difference(gamma: ArrayLike, gamma1: ArrayLike) -> FloatArray:
    """cos(gamma) - cos(gamma1) = -2 sin((gamma+gamma1)/2) sin((gamma-gamma1)/2), without the
    cancellation of the plain difference for nearby angles (the term of Eqs. 90-91).

    Parameters
    ----------
    gamma, gamma1 : array_like
        [rad] path inclination and entrance angle.

    Returns
    -------
    ndarray
        [1] cos gamma - cos gamma1.
    """
    gamma, gamma1 = np.asarray(gamma, dtype=float), np.asarray(gamma1, dtype=float)
    return -2.0 * np.sin(0.5 * (gamma + gamma1)) * np.sin(0.5 * (gamma - gamma1))


def lift_density(gamma: ArrayLike, gamma1: ArrayLike, s: FloatOrArray) -> FloatArray:
    """K_L sigma = C + cos gamma = s + cos gamma - cos gamma1, Eq. (90), computed stably.

    Parameters
    ----------
    gamma, gamma1 : array_like
        [rad] path inclination and entrance angle.
    s : float or ndarray
        [1] K_L sigma1 (:func:`entry_lift`).

    Returns
    -------
    ndarray
        [1] K_L sigma at inclination gamma.
    """
    return s + cos_difference(gamma, gamma1)


# --------------------------------------------------------------------------- geometry
def altitude(gamma: ArrayLike, gamma1: ArrayLike, K_L: ArrayLike, eta1: ArrayLike) -> FloatArray:
    """Eq. (91): eta = ln(K_L / (C + cos gamma)), written as
    eta = eta1 - ln(1 + (cos gamma - cos gamma1) / (K_L sigma1)), exact at entry and exit.

    Parameters
    ----------
    gamma : array_like
        [rad] path inclination, from gamma1 to -gamma1.
    gamma1 : array_like
        [rad] entrance angle (< 0).
    K_L : array_like
        [1] lift factor, Eq. (47).
    eta1 : array_like
        [1] entry altitude h1 / lambda.

    Returns
    -------
    ndarray
        [1] eta = h / lambda, the altitude at inclination gamma.
    """
    s = entry_lift(K_L, eta1)
    return np.asarray(eta1, dtype=float) - np.log1p(cos_difference(gamma, gamma1) / s)


def lowest_altitude(gamma1: ArrayLike, K_L: ArrayLike, eta1: ArrayLike) -> FloatArray:
    """Eq. (91) at gamma = 0 (the minimum altitude of the path, Sec. 5.4):
    eta_low = ln(K_L / (1 + C)), with 1 + C = K_L sigma1 + 2 sin^2(gamma1/2).

    Parameters
    ----------
    gamma1 : array_like
        [rad] entrance angle (< 0).
    K_L : array_like
        [1] lift factor, Eq. (47).
    eta1 : array_like
        [1] entry altitude h1 / lambda.

    Returns
    -------
    ndarray
        [1] eta at the lowest point of the path.

    Notes
    -----
    Computed as ln(1 + m / (1 + C)) with the ground clearance margin m = K_L - (1 + C)
    (:func:`ground_clearance_margin`): accurate to the last digits near the ground, where
    eta1 - ln(1 + (1 - cos gamma1)/(K_L sigma1)) loses them to cancellation.
    """
    gamma1 = np.asarray(gamma1, dtype=float)
    one_plus_C = entry_lift(K_L, eta1) + 2.0 * np.sin(0.5 * gamma1) ** 2
    return np.log1p(ground_clearance_margin(gamma1, K_L, eta1) / one_plus_C)


def ground_clearance_margin(gamma1: ArrayLike, K_L: ArrayLike, eta1: ArrayLike) -> FloatArray:
    """K_L - (1 + C) = K_L (1 - sigma1) - (1 - cos gamma1) (Eqs. 90-91 at gamma = 0): positive
    when the path clears the ground (the condition K_L > 1 + C, corrected per E21); zero for a
    path grazing eta = 0.

    Parameters
    ----------
    gamma1 : array_like
        [rad] entrance angle (< 0).
    K_L : array_like
        [1] lift factor, Eq. (47).
    eta1 : array_like
        [1] entry altitude h1 / lambda.

    Returns
    -------
    ndarray
        [1] K_L - (1 + C), > 0 where the lowest point lies above the ground.
    """
    K_L = np.asarray(K_L, dtype=float)
    return (-K_L * np.expm1(-np.asarray(eta1, dtype=float))
            - 2.0 * np.sin(0.5 * np.asarray(gamma1)) ** 2)


def grazing_entrance_angle(K_L: ArrayLike, eta1: ArrayLike) -> FloatArray:
    """The entrance angle (< 0) whose path just touches the ground, from K_L = 1 + C (Sec. 5.4,
    after Eq. 91; corrected per E21):
    cos gamma1 = 1 - K_L (1 - sigma1), i.e. gamma1 = -2 arcsin(sqrt(K_L (1 - sigma1) / 2)).

    Parameters
    ----------
    K_L : array_like
        [1] lift factor, Eq. (47).
    eta1 : array_like
        [1] entry altitude h1 / lambda.

    Returns
    -------
    ndarray
        [rad] the grazing entrance angle; NaN where every entrance angle above -90 deg clears
        the ground (K_L (1 - sigma1) >= 1).
    """
    q = -np.asarray(K_L, dtype=float) * np.expm1(-np.asarray(eta1, dtype=float))
    with np.errstate(invalid="ignore"):
        g = -2.0 * np.arcsin(np.sqrt(np.where(q < 1.0, q, np.nan) / 2.0))
    return g


def _log_ratio(gamma: ArrayLike, gamma1: FloatOrArray, s: FloatOrArray) -> FloatArray:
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


def _cot_factor(gamma1: FloatOrArray, s: FloatOrArray) -> FloatArray:
    """C / sqrt(1 - C^2) with 1 - C^2 = (1 + C)(1 - C) (Eq. 93)."""
    one_plus_C = s + 2.0 * np.sin(0.5 * gamma1) ** 2
    C = one_plus_C - 1.0
    return C / np.sqrt(one_plus_C * (2.0 - one_plus_C))


def range_exact(gamma: ArrayLike, gamma1: FloatOrArray, K_L: ArrayLike,
                eta1: ArrayLike) -> FloatArray:
    """Eq. (93) with xi1 = 0: xi = (gamma - gamma1) - C/sqrt(1 - C^2) [L(gamma) - L(gamma1)],
    L = ln|(tan(g/2) + k)/(tan(g/2) - k)|, k = sqrt((1+C)/(1-C)); exact within Eqs. (87)-(88)
    (dxi/dgamma = cos g / (cos g + C)).  Valid for |C| < 1.

    Parameters
    ----------
    gamma : array_like
        [rad] path inclination, from gamma1 to -gamma1.
    gamma1 : float or ndarray
        [rad] entrance angle (< 0).
    K_L : array_like
        [1] lift factor, Eq. (47).
    eta1 : array_like
        [1] entry altitude h1 / lambda.

    Returns
    -------
    ndarray
        [1] xi = X / lambda, the range flown from the entry to inclination gamma.
    """
    gamma = np.asarray(gamma, dtype=float)
    s = entry_lift(K_L, eta1)
    return (gamma - gamma1) - _cot_factor(gamma1, s) * (_log_ratio(gamma, gamma1, s)
                                                         - _log_ratio(gamma1, gamma1, s))


def phi_parameter(gamma1: ArrayLike, K_L: ArrayLike, eta1: ArrayLike) -> FloatArray:
    """phi = K_L sigma1 / sin^2 gamma1, the small parameter of Eq. (94) (per E22).

    Parameters
    ----------
    gamma1 : array_like
        [rad] entrance angle (< 0).
    K_L : array_like
        [1] lift factor, Eq. (47).
    eta1 : array_like
        [1] entry altitude h1 / lambda.

    Returns
    -------
    ndarray
        [1] phi.
    """
    return entry_lift(K_L, eta1) / np.sin(gamma1) ** 2


def range_report(gamma: ArrayLike, gamma1: FloatOrArray, K_L: ArrayLike,
                 eta1: ArrayLike) -> FloatArray:
    """Eq. (94), the report's approximation of Eq. (93) for phi << 1 (xi1 = 0; per E22):
    xi = gamma - gamma1 - cot(gamma1) ln abs((2+phi)/phi * ((1+phi) T1 - T)/((1+phi) T1 + T)),
    T = tan(gamma/2), T1 = tan(gamma1/2).  The sums are formed as phi T1 + (T1 -+ T) with
    T1 -+ T = sin((gamma1 -+ gamma)/2) / (cos(gamma1/2) cos(gamma/2)), stable at both ends, and
    the logarithm as ln(1 + R - 1) with R - 1 = 2 (1+phi)(T1 - T) / (phi ((1+phi) T1 + T)),
    the argument minus one in closed form: xi is exactly 0 at the entry (gamma = gamma1), not
    the round-off of ln((2+phi)/phi) + ln(phi/(2+phi)).

    Parameters
    ----------
    gamma : array_like
        [rad] path inclination, from gamma1 to -gamma1.
    gamma1 : float or ndarray
        [rad] entrance angle (< 0).
    K_L : array_like
        [1] lift factor, Eq. (47).
    eta1 : array_like
        [1] entry altitude h1 / lambda.

    Returns
    -------
    ndarray
        [1] xi = X / lambda from Eq. (94).
    """
    gamma = np.asarray(gamma, dtype=float)
    phi = phi_parameter(gamma1, K_L, eta1)
    T1 = np.tan(0.5 * gamma1)
    cc = np.cos(0.5 * gamma1) * np.cos(0.5 * gamma)
    diff = np.sin(0.5 * (gamma1 - gamma)) / cc            # T1 - T, exactly 0 at the entry
    den = phi * T1 + np.sin(0.5 * (gamma1 + gamma)) / cc  # (1+phi) T1 + T, < 0 on the path
    log_ratio = np.log1p(2.0 * (1.0 + phi) * diff / (phi * den))
    return (gamma - gamma1) - log_ratio / np.tan(gamma1)


def total_range_report(gamma1: ArrayLike, K_L: ArrayLike, eta1: ArrayLike) -> FloatArray:
    """Eq. (95) (corrected per E23: the left side is the total range xi2, xi1 = 0):
    xi2 = -2 [gamma1 + cot(gamma1) (eta1 + ln(2 sin^2 gamma1 / K_L))].

    Parameters
    ----------
    gamma1 : array_like
        [rad] entrance angle (< 0).
    K_L : array_like
        [1] lift factor, Eq. (47).
    eta1 : array_like
        [1] entry altitude h1 / lambda.

    Returns
    -------
    ndarray
        [1] xi2 = X2 / lambda, the total range of the skipping phase by Eq. (95).
    """
    gamma1 = np.asarray(gamma1, dtype=float)
    return -2.0 * (gamma1 + (np.asarray(eta1) + np.log(2.0 * np.sin(gamma1) ** 2
                                                       / np.asarray(K_L))) / np.tan(gamma1))


def total_range_eq94(gamma1: ArrayLike, K_L: ArrayLike, eta1: ArrayLike) -> FloatArray:
    """Eq. (94) at the exit gamma = -gamma1: xi2 = -2 [gamma1 + cot(gamma1) ln((2+phi)/phi)]
    (Eq. 95 replaces ln((2+phi)/phi) by ln(2/phi), see E31).

    Parameters
    ----------
    gamma1 : array_like
        [rad] entrance angle (< 0).
    K_L : array_like
        [1] lift factor, Eq. (47).
    eta1 : array_like
        [1] entry altitude h1 / lambda.

    Returns
    -------
    ndarray
        [1] xi2 = X2 / lambda by Eq. (94).
    """
    phi = phi_parameter(gamma1, K_L, eta1)
    return -2.0 * (np.asarray(gamma1) + np.log1p(2.0 / phi) / np.tan(gamma1))


def total_range_exact(gamma1: ArrayLike, K_L: ArrayLike, eta1: ArrayLike) -> FloatArray:
    """Eq. (93) at the exit gamma = -gamma1 (L is odd in gamma):
    xi2 = -2 gamma1 + 2 C/sqrt(1 - C^2) L(gamma1).

    Parameters
    ----------
    gamma1 : array_like
        [rad] entrance angle (< 0).
    K_L : array_like
        [1] lift factor, Eq. (47).
    eta1 : array_like
        [1] entry altitude h1 / lambda.

    Returns
    -------
    ndarray
        [1] xi2 = X2 / lambda, the exact total range within Eqs. (87)-(88).
    """
    s = entry_lift(K_L, eta1)
    gamma1 = np.asarray(gamma1, dtype=float)
    return -2.0 * gamma1 + 2.0 * _cot_factor(gamma1, s) * _log_ratio(gamma1, gamma1, s)


# --------------------------------------------------------------------------- accelerations
def tangential_from_normal(alpha_n: ArrayLike, E: ArrayLike) -> FloatArray:
    """alpha_t = alpha_n / E (after Eq. 97, corrected per E24).

    Parameters
    ----------
    alpha_n : array_like
        [g] (or [1] when divided by u1^2) normal acceleration.
    E : array_like
        [1] lift-to-drag ratio K_L / K_D.

    Returns
    -------
    ndarray
        tangential deceleration, in the units of ``alpha_n``.
    """
    return np.asarray(alpha_n, dtype=float) / np.asarray(E)


def total_from_normal(alpha_n: ArrayLike, E: ArrayLike) -> FloatArray:
    """alpha = alpha_n sqrt(1 + E^2) / E (after Eq. 97, corrected per E24).

    Parameters
    ----------
    alpha_n : array_like
        [g] (or [1] when divided by u1^2) normal acceleration.
    E : array_like
        [1] lift-to-drag ratio K_L / K_D.

    Returns
    -------
    ndarray
        total acceleration, in the units of ``alpha_n``.
    """
    E = np.asarray(E, dtype=float)
    return np.asarray(alpha_n, dtype=float) * np.sqrt(1.0 + E * E) / E


def max_acceleration_inclination(gamma1: ArrayLike, E: ArrayLike,
                                 s: ArrayLike = 0.0) -> FloatArray:
    """gamma*, the root in (gamma1, 0) of Eq. (99): sin g + (2/E)(cos g - cos gamma1 + s) = 0
    (s = K_L sigma1; the report's Eq. 99 has s = 0, see E25).  Closed form (E26): with
    t = tan(g/2) the equation is a(1-C) t^2 - 2t - a(1+C) = 0, a = 2/E, C = s - cos gamma1,
    and its negative root is t* = -a(1+C) / (1 + sqrt(1 + a^2 (1+C)(1-C))).  The left side of
    Eq. (99) increases on (gamma1, 0), so this root is the only one there; the other root of
    the quadratic (t > 0) is the minimum of alpha_n beyond the exit.

    Parameters
    ----------
    gamma1 : array_like
        [rad] entrance angle (< 0).
    E : array_like
        [1] lift-to-drag ratio K_L / K_D.
    s : array_like, optional
        [1] K_L sigma1; 0 (default) is the report's normalisation.

    Returns
    -------
    ndarray
        [rad] gamma*, the inclination of the largest aerodynamic load.
    """
    E = np.asarray(E, dtype=float)
    a = 2.0 / E
    one_plus_C = s + 2.0 * np.sin(0.5 * np.asarray(gamma1, dtype=float)) ** 2
    one_minus_C = 2.0 - one_plus_C
    t = -a * one_plus_C / (1.0 + np.sqrt(1.0 + a * a * one_plus_C * one_minus_C))
    return 2.0 * np.arctan(t)


def max_normal_acceleration(gamma1: ArrayLike, E: ArrayLike, s: ArrayLike = 0.0) -> FloatArray:
    """alpha_n,max / u1^2 = alpha_n(gamma*) / u1^2 (Eq. 98, corrected per E25, at the root of
    Eq. 99).  With Eq. (99), C + cos gamma* = -(E/2) sin gamma*, so
    alpha_n,max / u1^2 = -(E/2) sin(gamma*) exp(2 (gamma1 - gamma*)/E), free of cancellation.

    Parameters
    ----------
    gamma1 : array_like
        [rad] entrance angle (< 0).
    E : array_like
        [1] lift-to-drag ratio K_L / K_D.
    s : array_like, optional
        [1] K_L sigma1; 0 (default) is the report's normalisation.

    Returns
    -------
    ndarray
        [1] alpha_n,max / u1^2 (alpha_n in g, u1 = V1 / sqrt(lambda g)).
    """
    E = np.asarray(E, dtype=float)
    gs = max_acceleration_inclination(gamma1, E, s)
    return -0.5 * E * np.sin(gs) * np.exp(2.0 * (np.asarray(gamma1) - gs) / E)


def lowest_point_normal_acceleration(gamma1: ArrayLike, E: ArrayLike,
                                     s: ArrayLike = 0.0) -> FloatArray:
    """Eq. (100), corrected per E25 (alpha_n / u1^2 on the left):
    alpha_n,low / u1^2 = (1 - cos gamma1 + s) exp(2 gamma1 / E), 1 - cos = 2 sin^2(gamma1/2).

    Parameters
    ----------
    gamma1 : array_like
        [rad] entrance angle (< 0).
    E : array_like
        [1] lift-to-drag ratio K_L / K_D.
    s : array_like, optional
        [1] K_L sigma1; 0 (default) is the report's normalisation.

    Returns
    -------
    ndarray
        [1] alpha_n / u1^2 at the lowest point (gamma = 0).
    """
    gamma1 = np.asarray(gamma1, dtype=float)
    return (s + 2.0 * np.sin(0.5 * gamma1) ** 2) * np.exp(2.0 * gamma1 / np.asarray(E))


def total_acceleration_max(gamma1: ArrayLike, E: ArrayLike, s: ArrayLike = 0.0) -> FloatArray:
    """alpha_max / u1^2 = alpha_n,max / u1^2 * sqrt(1 + E^2)/E (Eq. 98 with Eq. 99 and the
    relation after Eq. 97, corrected per E24 and E25; Fig. 28).

    Parameters
    ----------
    gamma1 : array_like
        [rad] entrance angle (< 0).
    E : array_like
        [1] lift-to-drag ratio K_L / K_D.
    s : array_like, optional
        [1] K_L sigma1; 0 (default) is the report's normalisation.

    Returns
    -------
    ndarray
        [1] alpha_max / u1^2, the largest total acceleration over u1^2.
    """
    return total_from_normal(max_normal_acceleration(gamma1, E, s), E)


def optimal_lift_to_drag(gamma1: float,
                         E_bounds: tuple[float, float] = (0.02, 50.0)) -> tuple[float, float]:
    """The lift-to-drag ratio E that minimises alpha_max / u1^2 at the entrance angle
    ``gamma1`` (Eq. 98 at the root of Eq. 99 with the relation after Eq. 97, corrected per
    E24-E25; the report's "for an entrance angle of twenty degrees, this minimum occurs for a
    lift to drag ratio of about one", E34): a bounded scalar search in ln E.

    Parameters
    ----------
    gamma1 : float
        [rad] entrance angle (< 0).
    E_bounds : tuple of float
        [1] the interval of E searched.

    Returns
    -------
    tuple of float
        ([1] E_opt, [1] alpha_max / u1^2 there).
    """
    from scipy.optimize import minimize_scalar

    res = minimize_scalar(lambda lnE: float(total_acceleration_max(gamma1, np.exp(lnE))),
                          bounds=tuple(np.log(E_bounds)), method="bounded",
                          options={"xatol": 1e-12})
    E_opt = float(np.exp(res.x))
    return E_opt, float(total_acceleration_max(gamma1, E_opt))
