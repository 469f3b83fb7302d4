"""Sec. 5.2 of the report: the vertically ascending path of a sounding rocket (Figs. 10-11).

Eqs. (57) are Eqs. (45) with gamma = pi/2 and no lift.  With pi = 2 K_D sigma and
epsilon = u^2 / 2 they give Eq. (58), d epsilon / d pi = epsilon + 1 / pi, solved by Eq. (59).
The peak (u2 = 0, E11) follows from Eq. (61), corrected per E12:

    E1(pi2) = E1(pi1) + (u1^2 / 2) exp(-pi1),      eta2 = ln(2 K_D / pi2),

with E1 = scipy.special.exp1 (the report's Ei(-x) of Eq. 60 is -E1(x), E13).

At u1 = 10 the peak pi2 is of order 1e-20, so the root is not sought in pi2.  Writing
pi2 = pi1 exp(-Delta), Delta = eta2 - eta1 the climb, and multiplying by exp(pi1), Eq. (61)
becomes

    G(Delta) = exp(pi1) [E1(pi1 exp(-Delta)) - E1(pi1)] = u1^2 / 2,
    G(Delta) = int_0^Delta exp(pi1 (1 - exp(-s))) ds,

G increasing, G(Delta) >= Delta, so 0 <= Delta <= u1^2/2 (the vacuum climb): the root is
bracketed, and Newton's method on ln G converges in a few steps.  The difference of the two E1
values is summed from their power series (no cancellation between the two large logarithms, and
exact for small Delta) for moderate pi1, and taken from exp1 directly for large pi1.
K_D = 0 (flight in a vacuum) is the exact Delta = u1^2 / 2.

Pure numpy/scipy.special, nondimensional; no integration here (Eqs. 57, the right-hand side
:func:`glidecli.motion.equations.vertical_rhs`, are integrated to the apex in
:mod:`glidecli.checks.shallow_sounding`).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .types import ArrayLike, FloatArray

EULER_GAMMA = 0.57721566490153286061
SERIES_PI_MAX = 2.5        # power series of E1 differences up to this pi1, exp1 above
SERIES_TERMS = 34          # 2.5^34 / (34 * 34!) ~ 1e-25
NEWTON_ITERATIONS = 200


def exp1(x: ArrayLike) -> FloatArray:
    """E1(x) = scipy.special.exp1 (the report's -Ei(-x), Eq. 60): scipy.special imported on
    first use, so that a process drawing no figure of Sec. 5.2 (``glidecli fig 5``, the
    workers' start-up) does not pay for it."""
    from scipy.special import exp1 as scipy_exp1

    return scipy_exp1(x)


def initial_pi(K_D: ArrayLike, eta1: ArrayLike) -> FloatArray:
    """pi1 = 2 K_D sigma1 = 2 K_D exp(-eta1), the variable of Eq. (58) at the launch (Sec. 5.2).

    Parameters
    ----------
    K_D : array_like
        [1] drag factor, Eq. (46), >= 0.
    eta1 : array_like
        [1] launch altitude over lambda.

    Returns
    -------
    pi1 : ndarray
        [1] 2 K_D exp(-eta1).
    """
    return 2.0 * np.asarray(K_D, dtype=float) * np.exp(-np.asarray(eta1, dtype=float))


def _e1_difference(pi1: ArrayLike, delta: ArrayLike) -> FloatArray:
    """E1(pi1 exp(-delta)) - E1(pi1) for delta >= 0 (elementwise), the two E1 terms of Eq. (61).

    For pi1 <= SERIES_PI_MAX from E1(x) = -gamma_E - ln x - sum (-x)^n / (n n!):
    delta + sum_n (-pi1)^n (1 - exp(-n delta)) / (n n!), each term from expm1; beyond, from exp1.
    """
    pi1, delta = np.broadcast_arrays(np.asarray(pi1, dtype=float), np.asarray(delta, dtype=float))
    n = np.arange(1, SERIES_TERMS + 1, dtype=float).reshape((-1,) + (1,) * pi1.ndim)
    small = pi1 <= SERIES_PI_MAX
    p = np.where(small, pi1, 0.0)
    log_fact = np.cumsum(np.log(n), axis=0)
    with np.errstate(divide="ignore"):
        coeff = np.where(p > 0, (-1.0) ** n * np.exp(n * np.log(p) - log_fact) / n, 0.0)
    series = delta + np.sum(coeff * -np.expm1(-n * delta), axis=0)
    large_pi = np.where(small, 1.0, pi1)
    direct = exp1(large_pi * np.exp(-delta)) - exp1(large_pi)
    return np.where(small, series, direct)


def _log_climb_residual(pi1: FloatArray, delta: FloatArray,
                        eps1: FloatArray) -> tuple[FloatArray, FloatArray]:
    """ln G(delta) - ln eps1 and its derivative G'/G, G'(delta) = exp(pi1 (1 - exp(-delta)))
    (corrected Eq. 61 in the climb, see the module docstring); delta > 0."""
    g = np.exp(pi1) * _e1_difference(pi1, delta)
    return np.log(g) - np.log(eps1), np.exp(-pi1 * np.expm1(-delta)) / g


def peak_climb(u1: ArrayLike, K_D: ArrayLike, eta1: ArrayLike = 0.0) -> FloatArray:
    """The climb eta2 - eta1 to the peak (u2 = 0, E11) from Eq. (61) corrected per E12, solved
    exactly (not the pi2 << 1 approximation, E14) in Delta = eta2 - eta1.

    Newton's method on ln G(Delta) = ln(u1^2/2) (see the module docstring), kept inside the
    bracket [0, u1^2/2] (a step that leaves it is replaced by bisection); vectorised over any
    broadcastable u1, K_D, eta1.  K_D = 0 is flight in a vacuum: exactly u1^2 / 2.

    Parameters
    ----------
    u1 : array_like
        [1] launch speed over sqrt(lambda g), >= 0.
    K_D : array_like
        [1] drag factor, Eq. (46), >= 0.
    eta1 : array_like
        [1] launch altitude over lambda.

    Returns
    -------
    climb : ndarray
        [1] eta2 - eta1, between 0 and u1^2 / 2.

    Raises
    ------
    ValueError
        If K_D or u1 is negative.
    """
    u1, K_D, eta1 = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (u1, K_D, eta1)))
    if np.any(K_D < 0) or np.any(u1 < 0):
        raise ValueError("peak_climb: K_D and u1 must be >= 0")
    eps1 = 0.5 * u1 * u1
    pi1 = initial_pi(K_D, eta1)
    active = (pi1 > 0) & (eps1 > 0)
    lo, hi = np.zeros_like(eps1), eps1.copy()     # G(0) = 0 < eps1 <= G(eps1)
    x = eps1.copy()
    safe_eps = np.where(active, eps1, 1.0)
    for _ in range(NEWTON_ITERATIONS):
        if not active.any():
            break
        phi, dphi = _log_climb_residual(np.where(active, pi1, 1.0), np.where(active, x, 1.0),
                                        safe_eps)
        hi = np.where(active & (phi >= 0), x, hi)
        lo = np.where(active & (phi < 0), x, lo)
        step = phi / dphi
        done = (phi == 0) | (np.abs(step) <= 4e-16 * x)       # at rounding level: converged
        newton = x - step
        inside = (newton > lo) & (newton < hi)
        new = np.where(inside | done, newton, 0.5 * (lo + hi))
        x = np.where(active, new, x)
        active &= ~done & (hi - lo > 1e-15 * hi)
    return np.where(pi1 > 0, x, eps1)


def peak_solution(u1: ArrayLike, K_D: ArrayLike, eta1: ArrayLike = 0.0) -> dict[str, FloatArray]:
    """The peak of a vertical climb from (eta1, u1), Eq. (61) corrected per E12, solved once
    (Figs. 10 and 11).

    Parameters
    ----------
    u1 : array_like
        [1] launch speed over sqrt(lambda g), >= 0.
    K_D : array_like
        [1] drag factor, Eq. (46), >= 0.
    eta1 : array_like
        [1] launch altitude over lambda.

    Returns
    -------
    peak : dict of ndarray
        ``eta2`` [1] the absolute peak altitude over lambda; ``climb`` [1] eta2 - eta1, the
        climb from :func:`peak_climb` itself (not eta2 - eta1 recomputed, which rounds: it is
        exactly 0 at u1 = 0); ``pi2`` [1] 2 K_D exp(-eta2) (0 for K_D = 0);
        ``climb_over_vacuum`` [1] (eta2 - eta1) / (u1^2/2), whose limit 1 is returned at
        u1 = 0.
    """
    u1, K_D, eta1 = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (u1, K_D, eta1)))
    climb = peak_climb(u1, K_D, eta1)
    eps1 = 0.5 * u1 * u1
    fraction = np.where(eps1 > 0, climb / np.where(eps1 > 0, eps1, 1.0), 1.0)
    return {"eta2": eta1 + climb, "climb": climb, "pi2": initial_pi(K_D, eta1) * np.exp(-climb),
            "climb_over_vacuum": fraction}


def vacuum_peak(u1: ArrayLike, eta1: ArrayLike = 0.0) -> FloatArray:
    """eta2 = eta1 + u1^2 / 2, the peak in a vacuum (Sec. 5.2, the K_D = 0 limit of Eq. 61).

    Parameters
    ----------
    u1 : array_like
        [1] launch speed over sqrt(lambda g).
    eta1 : array_like
        [1] launch altitude over lambda.

    Returns
    -------
    eta2 : ndarray
        [1] peak altitude over lambda without drag.
    """
    return np.asarray(eta1, dtype=float) + 0.5 * np.square(u1)


def peak_small_pi(u1: ArrayLike, K_D: ArrayLike, eta1: ArrayLike = 0.0) -> FloatArray:
    """The report's approximation of the peak for pi2 << 1 (Sec. 5.2, after Eq. 61; its gamma_2
    is Euler's constant, E4): eta2 = gamma_E + ln(2 K_D) - Ei(-pi1) + (u1^2/2) exp(-pi1), with
    -Ei(-pi1) = E1(pi1) (E13).  Its error is about pi2 (E14, E30).

    Parameters
    ----------
    u1 : array_like
        [1] launch speed over sqrt(lambda g).
    K_D : array_like
        [1] drag factor, Eq. (46), > 0.
    eta1 : array_like
        [1] launch altitude over lambda.

    Returns
    -------
    eta2 : ndarray
        [1] approximate peak altitude over lambda.
    """
    pi1 = initial_pi(K_D, eta1)
    return (EULER_GAMMA + np.log(2.0 * np.asarray(K_D, dtype=float)) + exp1(pi1)
            + 0.5 * np.square(u1) * np.exp(-pi1))


def printed_eq61_residual(pi2: ArrayLike, pi1: float, u1: float) -> FloatArray:
    """Eq. (61) as printed, Ei(-pi1) - Ei(-pi2) + (u1^2/2) exp(-pi1) (wrong sign on the last
    term, E12), with Ei(-x) = -E1(x) (E13): kept to show that it has no root once
    u1^2/2 > E1(pi1) exp(pi1).

    Parameters
    ----------
    pi2 : array_like
        [1] 2 K_D sigma at the candidate peak.
    pi1 : float
        [1] 2 K_D sigma at the launch.
    u1 : float
        [1] launch speed over sqrt(lambda g).

    Returns
    -------
    residual : ndarray
        [1] the printed left side of Eq. (61).
    """
    return -exp1(pi1) + exp1(pi2) + 0.5 * np.square(u1) * np.exp(-pi1)


def printed_eq61_max_speed(K_D: ArrayLike, eta1: ArrayLike = 0.0) -> FloatArray:
    """The largest u1 for which Eq. (61) as printed (E12) has a root: E1(pi2) = E1(pi1)
    - (u1^2/2) exp(-pi1) needs a positive right side, so u1 < sqrt(2 E1(pi1) exp(pi1)).

    Parameters
    ----------
    K_D : array_like
        [1] drag factor, Eq. (46), > 0.
    eta1 : array_like
        [1] launch altitude over lambda.

    Returns
    -------
    u1_max : ndarray
        [1] launch speed over sqrt(lambda g).
    """
    pi1 = initial_pi(K_D, eta1)
    return np.sqrt(2.0 * exp1(pi1) * np.exp(pi1))
