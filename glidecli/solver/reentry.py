"""Sec. 5.3 of the report: re-entry of a ballistic missile (zero lift, exponential atmosphere).

Variables (Eqs. 63-64): pi = K_B sigma, eps = u^2/2, with the ballistic factor
K_B = -2 K_D / sin(gamma) evaluated at the (fixed) entry inclination.  Heavy body (gravity kept):
d eps/d pi + eps - 1/pi = 0 (Eq. 65), eps = [C + Ei(pi)] exp(-pi) (Eq. 66); light body (gravity
dropped, Sec. 5.3.1): eps = C exp(-pi) (Eq. 78).  Ei is the principal-value exponential integral
``scipy.special.expi`` (convention E16).  alpha = (dV/dt)/(g sin gamma) = eps pi - 1 (Eq. 72) is
the deceleration in g divided by |sin gamma| (positive when slowing).

Numerics: exp(pi) overflows and [C + Ei(pi)] exp(-pi) - 1/pi cancels for large pi, so every
formula is written with the scaled function exp(-x) Ei(x) (:func:`expi_scaled`, an asymptotic
series beyond x = 50) and the roots of Eqs. (70) and (74) are found by bisection in ln pi and
ln(pi - 1), over which they are well conditioned for C from 1 to 1e4 and beyond.

Sec. 5.3.2 (variable geometry, K_B = K_B1 / sigma^x): the transformation of coordinates that
maps it on the constant-geometry model, and the exact ratio of the maximum decelerations.

Everything is nondimensional, and nothing here integrates: the right-hand sides that
``glidecli verify`` integrates (Eq. 65 in ln pi and ln eps, Eqs. 62 with the inclination free
in altitude) are in :mod:`glidecli.motion.equations`.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from .numerics import bisect

if TYPE_CHECKING:
    from collections.abc import Callable

    from .types import ArrayLike, BoolArray, FloatArray

EULER_GAMMA = float(np.euler_gamma)
_ASYMPTOTIC_FROM = 50.0          # exp(-x) Ei(x) by its asymptotic series beyond this
_ASYMPTOTIC_TERMS = 60


# --------------------------------------------------------------------------- Ei, scaled
def _asymptotic_sum(x: ArrayLike, start: int) -> FloatArray:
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


def expi(x: ArrayLike) -> FloatArray:
    """Ei(x) = scipy.special.expi (convention E16): scipy.special imported on first use, so
    that a process drawing no figure of Sec. 5.3 (``glidecli fig 5``, the workers' start-up)
    does not pay for it."""
    from scipy.special import expi as scipy_expi

    return scipy_expi(x)


def expi_scaled(x: ArrayLike) -> FloatArray:
    """exp(-x) Ei(x) for x > 0, without overflow (Ei of Eq. 67, convention E16).

    Direct product up to x = 50; beyond, the asymptotic series exp(-x) Ei(x) = sum k!/x^(k+1).

    Parameters
    ----------
    x : array_like [1]
        Argument, x > 0 (a pi = K_B sigma of Eq. 63).

    Returns
    -------
    ndarray [1]
        exp(-x) Ei(x), Ei the principal-value integral ``scipy.special.expi``.
    """
    x = np.asarray(x, dtype=float)
    big = x > _ASYMPTOTIC_FROM
    small = np.where(big, 1.0, x)
    direct = expi(small) * np.exp(-small)
    if not np.any(big):
        return direct
    xb = np.where(big, x, _ASYMPTOTIC_FROM + 1.0)
    return np.where(big, _asymptotic_sum(xb, 0) / xb, direct)


def expi_scaled_excess(x: ArrayLike) -> FloatArray:
    """x exp(-x) Ei(x) - 1 for x > 0: the gravity part of Eq. (73) (it tends to 1/x + 2/x^2
    + ... as x -> infinity, where the direct difference would cancel).

    Parameters
    ----------
    x : array_like [1]
        Argument, x > 0 (a pi of Eq. 63).

    Returns
    -------
    ndarray [1]
        x exp(-x) Ei(x) - 1 (Ei per E16).
    """
    x = np.asarray(x, dtype=float)
    big = x > _ASYMPTOTIC_FROM
    small = np.where(big, 1.0, x)
    direct = small * expi(small) * np.exp(-small) - 1.0
    if not np.any(big):
        return direct
    xb = np.where(big, x, _ASYMPTOTIC_FROM + 1.0)
    return np.where(big, _asymptotic_sum(xb, 1), direct)


# --------------------------------------------------------------------------- Eqs. (63)-(68)
def integration_constant(eps1: ArrayLike, pi1: ArrayLike) -> FloatArray:
    """C of Eq. (66) from the entry state: C = eps1 exp(pi1) - Ei(pi1), exact (corrected per
    E17: Eq. 68 is only its small eps1 pi1 form).

    Parameters
    ----------
    eps1 : array_like [1]
        eps1 = u1^2/2 at entry, Eq. (64).
    pi1 : array_like [1]
        pi1 = K_B sigma1 at entry, Eq. (63).

    Returns
    -------
    ndarray [1]
        The integration constant C of Eq. (66).
    """
    eps1, pi1 = np.asarray(eps1, dtype=float), np.asarray(pi1, dtype=float)
    return eps1 * np.exp(pi1) - expi(pi1)


def integration_constant_approx(u1: ArrayLike, eta1: float, K_B: float) -> FloatArray:
    """Eq. (68), corrected per E17: C = u1^2/2 + eta1 - gamma_E - ln K_B, the small-pi1 form
    of :func:`integration_constant` (what must be small is eps1 pi1).

    Parameters
    ----------
    u1 : array_like [1]
        Entry speed over sqrt(lambda g).
    eta1 : float [1]
        Entry altitude over lambda.
    K_B : float [1]
        Ballistic factor.

    Returns
    -------
    ndarray [1]
        The approximate C of Eq. (68).
    """
    return 0.5 * np.asarray(u1, dtype=float) ** 2 + eta1 - EULER_GAMMA - np.log(K_B)


def entry_energy(C: ArrayLike, pi1: ArrayLike) -> FloatArray:
    """eps1 = u1^2/2 at the entry point pi1 for the constant C: Eq. (66) at pi1.

    Parameters
    ----------
    C : array_like [1]
        Integration constant of Eq. (66).
    pi1 : array_like [1]
        pi1 = K_B sigma1 at entry, Eq. (63).

    Returns
    -------
    ndarray [1]
        eps1 (negative where no real entry speed exists).
    """
    return energy(pi1, C)


# --------------------------------------------------------------------------- heavy body
def energy(pi: ArrayLike, C: ArrayLike) -> FloatArray:
    """Eq. (66): eps = [C + Ei(pi)] exp(-pi) = C exp(-pi) + exp(-pi) Ei(pi) (scaled form).

    Parameters
    ----------
    pi : array_like [1]
        pi = K_B sigma, Eq. (63).
    C : array_like [1]
        Integration constant of Eq. (66).

    Returns
    -------
    ndarray [1]
        eps = u^2/2 (Eq. 64); negative where no real velocity exists (pi below the point where
        the body would have had zero speed); the callers turn that into NaN.
    """
    pi, C = np.broadcast_arrays(np.asarray(pi, dtype=float), np.asarray(C, dtype=float))
    big = pi > _ASYMPTOTIC_FROM
    small = np.where(big, 1.0, pi)
    direct = (C + expi(small)) * np.exp(-small)
    if not np.any(big):
        return direct
    return np.where(big, C * np.exp(-pi) + expi_scaled(pi), direct)


def energy_of(C: float) -> Callable[[float], float]:
    """Eq. (66) as a function of one float pi, for the constant ``C``: :func:`energy`'s float,
    bit for bit (up to its asymptotic range the same ufuncs on the same numbers,
    (C + Ei(pi)) exp(-pi); beyond, :func:`energy` itself), without the array machinery that
    costs a quadrature's integrand ten times more."""
    from scipy.special import expi as scipy_expi

    def eps(pi: float) -> float:
        if not pi <= _ASYMPTOTIC_FROM:
            return float(energy(pi, C))
        return float((C + scipy_expi(pi)) * np.exp(-pi))
    return eps


def velocity(pi: ArrayLike, C: ArrayLike) -> FloatArray:
    """Eq. (69): u = sqrt(2 [C + Ei(pi)] exp(-pi)).

    Parameters
    ----------
    pi : array_like [1]
        pi = K_B sigma, Eq. (63).
    C : array_like [1]
        Integration constant of Eq. (66).

    Returns
    -------
    ndarray [1]
        u, speed over sqrt(lambda g); NaN where eps <= 0 (no such state).
    """
    eps = energy(pi, C)
    return np.where(eps > 0, np.sqrt(2.0 * np.where(eps > 0, eps, 1.0)), np.nan)


def velocity_ratio(pi: ArrayLike, C: ArrayLike) -> FloatArray:
    """u / sqrt(2C) of Eq. (69), the ordinate of Figs. 12-13: sqrt(eps / C).

    Parameters
    ----------
    pi : array_like [1]
        pi = K_B sigma, Eq. (63).
    C : array_like [1]
        Integration constant of Eq. (66).

    Returns
    -------
    ndarray [1]
        u/sqrt(2C); NaN where eps <= 0.
    """
    eps = energy(pi, C)
    C = np.asarray(C, dtype=float)
    ok = eps > 0
    return np.where(ok, np.sqrt(np.where(ok, eps, 1.0) / C), np.nan)


def deceleration(pi: ArrayLike, C: ArrayLike) -> FloatArray:
    """Eqs. (72)-(73): alpha = eps pi - 1 = pi [C + Ei(pi)] exp(-pi) - 1, written as
    C pi exp(-pi) + [pi exp(-pi) Ei(pi) - 1] (no cancellation at large pi).

    Parameters
    ----------
    pi : array_like [1]
        pi = K_B sigma, Eq. (63).
    C : array_like [1]
        Integration constant of Eq. (66).

    Returns
    -------
    ndarray [1]
        alpha = (dV/dt)/(g sin gamma), deceleration in g per |sin gamma|; NaN where the state
        does not exist (eps <= 0).
    """
    pi, C = np.broadcast_arrays(np.asarray(pi, dtype=float), np.asarray(C, dtype=float))
    eps = energy(pi, C)
    alpha = C * pi * np.exp(-pi) + expi_scaled_excess(pi)
    return np.where(eps > 0, alpha, np.nan)


def velocity_max_residual(pi: ArrayLike, C: ArrayLike) -> FloatArray:
    """Eq. (70) times exp(-pi): 1/pi - exp(-pi) Ei(pi) - C exp(-pi).

    Parameters
    ----------
    pi : array_like [1]
        pi = K_B sigma, Eq. (63).
    C : array_like [1]
        Integration constant of Eq. (66).

    Returns
    -------
    ndarray [1]
        Zero at the velocity maximum, positive before it (smaller pi), negative after;
        strictly decreasing in pi.
    """
    pi = np.asarray(pi, dtype=float)
    return 1.0 / pi - expi_scaled(pi) - C * np.exp(-pi)


def velocity_max_point(C: ArrayLike) -> FloatArray:
    """pi at the velocity maximum: the root of Eq. (70), C = exp(pi)/pi - Ei(pi) (Fig. 14).

    The right side falls monotonically from +inf to -inf (its derivative is -exp(pi)/pi^2),
    so the root is unique; for C >= 1 it lies in [0.5/(C+2), 3].  Bisection in ln pi.

    Parameters
    ----------
    C : array_like [1]
        Integration constant of Eq. (66), C >= 1.

    Returns
    -------
    ndarray [1]
        pi at the velocity maximum.
    """
    C = np.asarray(C, dtype=float)
    if np.any(C < 1):
        raise ValueError("velocity_max_point: C must be >= 1")
    lo = np.log(0.5 / (C + 2.0))
    hi = np.full(C.shape, np.log(3.0))
    s = bisect(lambda s: velocity_max_residual(np.exp(s), C), lo, hi)
    return np.exp(s)


def velocity_max(C: ArrayLike) -> FloatArray:
    """Eq. (71): u_max = sqrt(2 / pi) at the root of Eq. (70) (Fig. 15).

    Parameters
    ----------
    C : array_like [1]
        Integration constant of Eq. (66), C >= 1.

    Returns
    -------
    ndarray [1]
        u_max, the largest speed over sqrt(lambda g).
    """
    return np.sqrt(2.0 / velocity_max_point(C))


def deceleration_max_residual(d: ArrayLike, C: ArrayLike) -> FloatArray:
    """Eq. (74) at pi = 1 + d, times exp(-pi): 1/d - exp(-pi) Ei(pi) - C exp(-pi).

    Parameters
    ----------
    d : array_like [1]
        pi - 1 > 0.
    C : array_like [1]
        Integration constant of Eq. (66).

    Returns
    -------
    ndarray [1]
        Zero at the deceleration maximum; strictly decreasing in d > 0.
    """
    d = np.asarray(d, dtype=float)
    p = 1.0 + d
    return 1.0 / d - expi_scaled(p) - C * np.exp(-p)


def deceleration_max_excess(C: ArrayLike) -> FloatArray:
    """pi - 1 at the deceleration maximum: Eq. (74), C = exp(pi)/(pi - 1) - Ei(pi), root
    pi > 1 (d alpha/d pi = eps (1 - pi) + 1 > 0 for pi <= 1, so there is none below).

    The right side falls from +inf to -inf on pi > 1 (derivative -exp(pi)/(pi (pi-1)^2)); for
    C >= 1 the root has pi - 1 in [e/(C+5), 3].  Found by bisection in ln(pi - 1), so that
    alpha_max = 1/(pi - 1) keeps full precision when pi -> 1 (large C).

    Parameters
    ----------
    C : array_like [1]
        Integration constant of Eq. (66), 1 <= C <= 1e12.

    Returns
    -------
    ndarray [1]
        pi - 1 at the root of Eq. (74).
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


def deceleration_max_point(C: ArrayLike) -> FloatArray:
    """pi at the deceleration maximum, the root pi > 1 of Eq. (74) (Fig. 17).

    Parameters
    ----------
    C : array_like [1]
        Integration constant of Eq. (66), 1 <= C <= 1e12.

    Returns
    -------
    ndarray [1]
        pi at the deceleration maximum (also the K_B of Fig. 19's knee for this C).
    """
    return 1.0 + deceleration_max_excess(C)


def deceleration_max(C: ArrayLike) -> FloatArray:
    """Eq. (75): alpha_max = 1/(pi - 1) at the root of Eq. (74) (Fig. 18).

    Parameters
    ----------
    C : array_like [1]
        Integration constant of Eq. (66), 1 <= C <= 1e12.

    Returns
    -------
    ndarray [1]
        alpha_max, the largest deceleration in g per |sin gamma|.
    """
    return 1.0 / deceleration_max_excess(C)


# --------------------------------------------------------------------------- Fig. 19
def maximum_above_sea_level(C: ArrayLike, K_B: ArrayLike) -> BoolArray:
    """Whether the deceleration maximum lies above sea level (sigma = 1, pi = K_B): K_B > 1
    and inequality (76), C - exp(K_B)/(K_B - 1) + Ei(K_B) > 0 (corrected per E18: the
    inequality alone also holds for K_B < 1, where there is no interior maximum).  Evaluated
    as pi* < K_B with pi* the root of Eq. (74), which is the same condition.

    Parameters
    ----------
    C : array_like [1]
        Integration constant of Eq. (66).
    K_B : array_like [1]
        Ballistic factor (pi at sea level).

    Returns
    -------
    ndarray of bool
        True where the maximum lies above sea level.
    """
    C, K_B = np.broadcast_arrays(np.asarray(C, dtype=float), np.asarray(K_B, dtype=float))
    return (K_B > 1.0) & (deceleration_max_point(C) < K_B)


def inequality_76(C: ArrayLike, K_B: ArrayLike) -> FloatArray:
    """The left side of inequality (76) as printed, times exp(-K_B) (scaled, same sign):
    C exp(-K_B) - 1/(K_B - 1) + exp(-K_B) Ei(K_B) (not the whole test, see E18).

    Parameters
    ----------
    C : array_like [1]
        Integration constant of Eq. (66).
    K_B : array_like [1]
        Ballistic factor.

    Returns
    -------
    ndarray [1]
        The scaled left side; NaN at K_B = 1.
    """
    C, K_B = np.broadcast_arrays(np.asarray(C, dtype=float), np.asarray(K_B, dtype=float))
    one = K_B == 1.0
    k = np.where(one, 2.0, K_B)
    return np.where(one, np.nan, C * np.exp(-k) - 1.0 / (k - 1.0) + expi_scaled(k))


def sea_level_deceleration(C: ArrayLike, K_B: ArrayLike) -> FloatArray:
    """Eq. (77): alpha at sea level, K_B [C + Ei(K_B)] exp(-K_B) - 1 (Eq. 73 at pi = K_B).

    Parameters
    ----------
    C : array_like [1]
        Integration constant of Eq. (66).
    K_B : array_like [1]
        Ballistic factor.

    Returns
    -------
    ndarray [1]
        alpha at sea level, in g per |sin gamma|.
    """
    return deceleration(K_B, C)


def largest_deceleration(C: ArrayLike, K_B: ArrayLike) -> tuple[FloatArray, BoolArray, FloatArray]:
    """The envelope of Fig. 19: the largest deceleration along a path from high altitude
    (pi -> 0) to sea level (pi = K_B).  alpha increases with pi up to the root pi* of Eq. (74)
    and falls after it, so it is Eq. (75) where pi* < K_B (maximum above sea level, E18) and
    the sea-level value Eq. (77) otherwise.

    Parameters
    ----------
    C : array_like [1]
        Integration constant of Eq. (66).
    K_B : array_like [1]
        Ballistic factor.

    Returns
    -------
    alpha : ndarray [1]
        Largest deceleration in g per |sin gamma|.
    at_sea_level : ndarray of bool
        True where it occurs at sea level.
    pi_at_max : ndarray [1]
        Where it occurs, min(pi*, K_B).
    """
    C, K_B = np.broadcast_arrays(np.asarray(C, dtype=float), np.asarray(K_B, dtype=float))
    d = deceleration_max_excess(C)
    above = (1.0 + d) < K_B
    alpha = np.where(above, 1.0 / d, sea_level_deceleration(C, K_B))
    return alpha, ~above, np.where(above, 1.0 + d, K_B)


def boundary_deceleration(K_B: ArrayLike) -> FloatArray:
    """The dot-dash line of Fig. 19, Eqs. (74) and (75) with pi = K_B, C eliminated:
    alpha = 1/(K_B - 1) for K_B > 1 (per E18).

    Parameters
    ----------
    K_B : array_like [1]
        Ballistic factor.

    Returns
    -------
    ndarray [1]
        alpha on the boundary; NaN where it does not exist (K_B <= 1).
    """
    K_B = np.asarray(K_B, dtype=float)
    ok = K_B > 1.0
    return np.where(ok, 1.0 / np.where(ok, K_B - 1.0, 1.0), np.nan)


def largest_deceleration_on_path(C: ArrayLike, pi1: ArrayLike,
                                 pi2: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The largest alpha (Eq. 73) over a path segment pi1 <= pi <= pi2: at the root of
    Eq. (74) if it lies inside (Eq. 75), else at the nearer end (alpha rises before the root
    and falls after it).

    Parameters
    ----------
    C : array_like [1]
        Integration constant of Eq. (66).
    pi1, pi2 : array_like [1]
        Ends of the segment, pi1 < pi2 (entry and sea level).

    Returns
    -------
    alpha : ndarray [1]
        Largest deceleration in g per |sin gamma|.
    pi_at_max : ndarray [1]
        Where it occurs.
    """
    C, pi1, pi2 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (C, pi1, pi2)))
    d = deceleration_max_excess(C)
    star = 1.0 + d
    inside = (star > pi1) & (star < pi2)
    at = np.clip(star, pi1, pi2)
    alpha = np.where(inside, 1.0 / d, deceleration(at, C))
    return alpha, np.where(inside, star, at)


# --------------------------------------------------------------------------- light body
def light_velocity_ratio(pi: ArrayLike) -> FloatArray:
    """Eq. (80): u/sqrt(2C) = exp(-pi/2) (light body, gravity neglected).

    Parameters
    ----------
    pi : array_like [1]
        pi = K_B sigma, Eq. (63).

    Returns
    -------
    ndarray [1]
        u/sqrt(2C) of the light body.
    """
    return np.exp(-0.5 * np.asarray(pi, dtype=float))


def light_velocity_ratio_altitude(eta: ArrayLike, K_B: ArrayLike) -> FloatArray:
    """Eq. (81): u/sqrt(2C) = exp[-(K_B/2) exp(-eta)] (Fig. 20).

    Parameters
    ----------
    eta : array_like [1]
        Altitude over lambda (sigma = exp(-eta)).
    K_B : array_like [1]
        Ballistic factor.

    Returns
    -------
    ndarray [1]
        u/sqrt(2C) of the light body.
    """
    pi = np.asarray(K_B, dtype=float) * np.exp(-np.asarray(eta, dtype=float))
    return light_velocity_ratio(pi)


def light_velocity_loss_altitude(eta: ArrayLike, K_B: ArrayLike) -> FloatArray:
    """Eq. (81) as a loss: 1 - u/sqrt(2C) = -expm1[-(K_B/2) exp(-eta)] (Fig. 20's inset).

    Written with expm1 so that a loss far below 1 (the inset reaches 1e-7) keeps its digits,
    where 1 - :func:`light_velocity_ratio_altitude` would cancel.

    Parameters
    ----------
    eta : array_like [1]
        Altitude over lambda (sigma = exp(-eta)).
    K_B : array_like [1]
        Ballistic factor.

    Returns
    -------
    ndarray [1]
        The relative velocity loss.
    """
    pi = np.asarray(K_B, dtype=float) * np.exp(-np.asarray(eta, dtype=float))
    return -np.expm1(-0.5 * pi)


def light_deceleration_ratio(pi: ArrayLike) -> FloatArray:
    """Eq. (82), corrected per E19: alpha/C = pi exp(-pi) (light body; alpha, not a, and the
    gravity term -1 of Eq. 72 dropped with gravity).

    Parameters
    ----------
    pi : array_like [1]
        pi = K_B sigma, Eq. (63).

    Returns
    -------
    ndarray [1]
        alpha/C of the light body.
    """
    pi = np.asarray(pi, dtype=float)
    return pi * np.exp(-pi)


def light_deceleration_ratio_altitude(eta: ArrayLike, K_B: ArrayLike) -> FloatArray:
    """Eq. (83): alpha/C = K_B exp(-eta) exp[-K_B exp(-eta)] (Fig. 21; alpha per E19).

    Parameters
    ----------
    eta : array_like [1]
        Altitude over lambda.
    K_B : array_like [1]
        Ballistic factor.

    Returns
    -------
    ndarray [1]
        alpha/C of the light body.
    """
    pi = np.asarray(K_B, dtype=float) * np.exp(-np.asarray(eta, dtype=float))
    return light_deceleration_ratio(pi)


def light_largest_deceleration_ratio(K_B: ArrayLike) -> FloatArray:
    """Eqs. (84)-(85): the largest alpha/C of a light body, 1/e at pi = 1 if K_B >= 1 (above
    sea level), else K_B exp(-K_B) at sea level.

    Parameters
    ----------
    K_B : array_like [1]
        Ballistic factor.

    Returns
    -------
    ndarray [1]
        The largest alpha/C along the light-body path.
    """
    K_B = np.asarray(K_B, dtype=float)
    return np.where(K_B >= 1.0, np.exp(-1.0), light_deceleration_ratio(np.minimum(K_B, 1.0)))


def light_deceleration_max_altitude(K_B: float) -> float:
    """Eq. (84): the altitude of the light body's deceleration maximum, pi = K_B sigma = 1,
    i.e. eta = ln K_B for K_B >= 1 (exactly 0 for K_B = 1: the maximum reaches sea level);
    NaN for K_B < 1, where the largest deceleration is the sea-level value (Eq. 85).

    Parameters
    ----------
    K_B : float [1]
        Ballistic factor.

    Returns
    -------
    float [1]
        eta = h/lambda of the maximum alpha/C = 1/e, or NaN.
    """
    K_B = float(K_B)
    return math.log(K_B) if K_B >= 1.0 else math.nan


def altitude_of(pi: ArrayLike, K_B: ArrayLike) -> FloatArray:
    """Eq. (63) solved for the altitude: eta = ln(K_B / pi), with eta = 0 exactly where
    pi = K_B (sea level; not rounded through the logarithm of a quotient).

    Parameters
    ----------
    pi : array_like [1]
        pi = K_B sigma, Eq. (63), 0 < pi <= K_B.
    K_B : array_like [1]
        Ballistic factor.

    Returns
    -------
    ndarray [1]
        eta = h/lambda.
    """
    pi, K_B = np.broadcast_arrays(np.asarray(pi, dtype=float), np.asarray(K_B, dtype=float))
    sea = pi == K_B
    return np.where(sea, 0.0, np.log(K_B / np.where(sea, 1.0, pi)))


def light_integration_constant(eps1: ArrayLike, pi1: ArrayLike) -> FloatArray:
    """The light-body constant of Eq. (78) from the entry state: C = eps1 exp(pi1); Eq. (79)
    C ~ u1^2/2 is its limit pi1 -> 0 (per E19).

    Parameters
    ----------
    eps1 : array_like [1]
        eps1 = u1^2/2 at entry.
    pi1 : array_like [1]
        pi1 = K_B sigma1 at entry.

    Returns
    -------
    ndarray [1]
        C of Eq. (78).
    """
    return np.asarray(eps1, dtype=float) * np.exp(np.asarray(pi1, dtype=float))


# --------------------------------------------------------------------------- Sec. 5.3.2
def variable_geometry_coordinates(sigma: ArrayLike, u: ArrayLike, K_B1: float,
                                  x: float) -> tuple[FloatArray, FloatArray]:
    """Sec. 5.3.2 transformation (the first r is pi, E2; E20) for K_B = K_B1 / sigma^x,
    0 <= x < 1: pi = K_B1 sigma^(1-x) / (1-x), eps = (1-x) u^2/2.  With them Eqs. (62-3) and
    (72) become d eps/d pi + eps - 1/pi = 0 and alpha = eps pi - 1 exactly (Eqs. 65, 72).

    Parameters
    ----------
    sigma : array_like [1]
        Relative density exp(-eta).
    u : array_like [1]
        Speed over sqrt(lambda g).
    K_B1 : float [1]
        Ballistic factor at sea level.
    x : float [1]
        Exponent of the retraction law, 0 <= x < 1.

    Returns
    -------
    pi : ndarray [1]
        The transformed pi.
    eps : ndarray [1]
        The transformed eps.
    """
    sigma, u = np.asarray(sigma, dtype=float), np.asarray(u, dtype=float)
    return K_B1 * sigma ** (1.0 - x) / (1.0 - x), (1.0 - x) * 0.5 * u**2


def variable_geometry_constant(u1: ArrayLike, eta1: ArrayLike, K_B1: float,
                               x: float) -> FloatArray:
    """The exact constant C of the variable-geometry missile from its entry state:
    C = eps1 exp(pi1) - Ei(pi1) (Eq. 66 with the coordinates of
    :func:`variable_geometry_coordinates`; exact form of Eq. 86, E20).

    Parameters
    ----------
    u1 : array_like [1]
        Entry speed over sqrt(lambda g).
    eta1 : array_like [1]
        Entry altitude over lambda.
    K_B1 : float [1]
        Ballistic factor at sea level.
    x : float [1]
        Exponent of the retraction law, 0 <= x < 1.

    Returns
    -------
    ndarray [1]
        C of the transformed Eq. (66).
    """
    pi1, eps1 = variable_geometry_coordinates(np.exp(-np.asarray(eta1, dtype=float)), u1, K_B1, x)
    if np.any(pi1 > 700.0):
        raise ValueError("variable_geometry_constant: pi1 > 700 (x too close to 1)")
    return integration_constant(eps1, pi1)


def variable_geometry_constant_approx(u1: ArrayLike, eta1: float, K_B1: float,
                                      x: float) -> FloatArray:
    """Eq. (86), corrected per E20: C = (1-x)(u1^2/2 + eta1) - gamma_E - ln(K_B1/(1-x)),
    valid for pi1 << 1 (which fails sooner as x grows).

    Parameters
    ----------
    u1 : array_like [1]
        Entry speed over sqrt(lambda g).
    eta1 : float [1]
        Entry altitude over lambda.
    K_B1 : float [1]
        Ballistic factor at sea level.
    x : float [1]
        Exponent of the retraction law, 0 <= x < 1.

    Returns
    -------
    ndarray [1]
        The approximate C of Eq. (86).
    """
    return ((1.0 - x) * (0.5 * np.asarray(u1, dtype=float) ** 2 + eta1) - EULER_GAMMA
            - np.log(K_B1 / (1.0 - x)))


def variable_geometry_largest_deceleration(x: float, K_B1: float, u1: float,
                                           eta1: float) -> tuple[float, float, float]:
    """The largest alpha (Eq. 72) between the entry point and sea level of a missile with
    K_B = K_B1 / sigma^x (x = 0: constant geometry K_B1), from the transformed Eqs. (65),
    (73)-(75) (E20).

    Where the entry already lies past the maximum (pi1 > 1 and eps1 (pi1 - 1) >= 1, so that
    d alpha/d pi = eps (1 - pi) + 1 <= 0 from the start: spoilers so far out at entry that the
    missile brakes hardest there) the answer is the entry value pi1 eps1 - 1, and C (which
    may then be huge) is not needed: NaN is returned for it.

    Parameters
    ----------
    x : float [1]
        Exponent of the retraction law, 0 <= x < 1.
    K_B1 : float [1]
        Ballistic factor at sea level.
    u1 : float [1]
        Entry speed over sqrt(lambda g).
    eta1 : float [1]
        Entry altitude over lambda.

    Returns
    -------
    alpha : float [1]
        Largest deceleration in g per |sin gamma|.
    pi_at_max : float [1]
        Transformed pi where it occurs.
    C : float [1]
        The transformed constant (NaN when not needed).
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


def deceleration_ratio(x: float, K_B1: float, u1: float, eta1: float) -> float:
    """Sec. 5.3.2: the exact ratio r of the largest deceleration (Eqs. 73-75 in the transformed
    coordinates) of the variable-geometry missile (K_B = K_B1/sigma^x) to that of the
    constant-geometry one (K_B = K_B1), same entry state and inclination; the report's rule of
    thumb is r ~ 1 - x (see E35).

    Parameters
    ----------
    x : float [1]
        Exponent of the retraction law, 0 <= x < 1.
    K_B1 : float [1]
        Ballistic factor at sea level.
    u1 : float [1]
        Entry speed over sqrt(lambda g).
    eta1 : float [1]
        Entry altitude over lambda.

    Returns
    -------
    float [1]
        r = alpha_max(x) / alpha_max(0).
    """
    a_var = variable_geometry_largest_deceleration(x, K_B1, u1, eta1)[0]
    a_const = variable_geometry_largest_deceleration(0.0, K_B1, u1, eta1)[0]
    return a_var / a_const
