"""Sec. 5.1 of the report: exponential atmosphere, shallow quasi-steady paths.

Variables of Sec. 5: sigma = exp(-eta), eta = h / lambda, u = V / sqrt(lambda g),
tau = t g / sqrt(lambda g), xi = X / lambda.  The shallow-path model is Eqs. (48): small
inclination, negligible centripetal acceleration (lift balances weight, K_L u^2 sigma = 1),
constant K_L, K_D and E = K_L / K_D.  Every variable is then a function of the velocity alone,
Eqs. (49)-(52).  Angles are in radians.

Pure numpy, nondimensional, vectorised; no integration here (the numerical checks of these
closed forms are in :mod:`glidecli.checks.shallow_sounding`, Eqs. (48) as a DAE in
:func:`glidecli.motion.equations.shallow_dae_rhs`).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .types import ArrayLike, FloatArray, FloatOrArray, Real


# --------------------------------------------------------------------------- Eqs. (48)-(54)
def shallow_altitude(u: ArrayLike, K_L: float) -> FloatArray:
    """Eq. (49): the altitude of the shallow path at a given speed (Fig. 7).

    eta = ln K_L + 2 ln u, i.e. sigma = 1 / (K_L u^2) (lift equals weight, Eq. 48-4).

    Parameters
    ----------
    u : array_like
        [1] speed over sqrt(lambda g), > 0.
    K_L : float
        [1] lift factor, Eq. (47), > 0.

    Returns
    -------
    eta : ndarray
        [1] altitude over lambda, h / lambda.
    """
    u = np.asarray(u, dtype=float)
    return np.log(K_L) + 2.0 * np.log(u)


def shallow_speed_at_altitude(eta: ArrayLike, K_L: float) -> FloatArray:
    """Eq. (49) solved for the velocity: u = exp(eta / 2) / sqrt(K_L).

    At eta = 0 (sea level) this is u = 1 / sqrt(K_L), the lowest speed of a shallow path above
    the ground.

    Parameters
    ----------
    eta : array_like
        [1] altitude over lambda.
    K_L : float
        [1] lift factor, Eq. (47), > 0.

    Returns
    -------
    u : ndarray
        [1] speed over sqrt(lambda g) at which the shallow path is at ``eta``.
    """
    return np.exp(0.5 * np.asarray(eta, dtype=float)) / np.sqrt(K_L)


def shallow_altitude_above(u: ArrayLike, K_L: float, eta_floor: float) -> FloatArray:
    """Eq. (49) along a curve that starts where the shallow path meets a floor (Fig. 7).

    At the floor speed u_f = exp(eta_floor / 2) / sqrt(K_L) (Eq. 49 inverted) the altitude is
    eta_floor by construction, so every u <= u_f gets exactly eta_floor: Eq. (49) through
    its two logarithms gives a rounding residue there instead (ln 10 + 2 ln(1/sqrt 10) =
    4.4e-16, not 0).  Above u_f it is Eq. (49), never below the floor.

    Parameters
    ----------
    u : array_like
        [1] speed over sqrt(lambda g), >= u_f (the curve's speeds, rising from its start).
    K_L : float
        [1] lift factor, Eq. (47), > 0.
    eta_floor : float
        [1] the lowest altitude over lambda drawn (0: the ground).

    Returns
    -------
    eta : ndarray
        [1] altitude over lambda, >= eta_floor, exactly eta_floor at u <= u_f.
    """
    u = np.asarray(u, dtype=float)
    floor_speed = shallow_speed_at_altitude(eta_floor, K_L)
    eta = np.maximum(shallow_altitude(u, K_L), eta_floor)
    return np.where(u <= floor_speed, float(eta_floor), eta)


def shallow_inclination(u: ArrayLike, E: float) -> FloatArray:
    """Eq. (50): the inclination of the shallow path, gamma = -(1/E) 2 / (2 + u^2) (Fig. 8).

    Negative: the path descends.

    Parameters
    ----------
    u : array_like
        [1] speed over sqrt(lambda g).
    E : float
        [1] lift-to-drag ratio K_L / K_D, > 0.

    Returns
    -------
    gamma : ndarray
        [rad] path inclination.
    """
    u = np.asarray(u, dtype=float)
    return -2.0 / (E * (2.0 + u * u))


def alpha_function(u: ArrayLike) -> FloatArray:
    """alpha(u) = -(2 ln u + u^2 / 2) of Eq. (51): xi / E = alpha(u) + const (Fig. 9; the
    caption's "e(u)").

    Parameters
    ----------
    u : array_like
        [1] speed over sqrt(lambda g), > 0.

    Returns
    -------
    alpha : ndarray
        [1] range function (xi over E, up to a constant).
    """
    u = np.asarray(u, dtype=float)
    return -(2.0 * np.log(u) + 0.5 * u * u)


def beta_function(u: ArrayLike) -> FloatArray:
    """beta(u) = 2 / u - u of Eq. (52): tau / E = beta(u) + const (Fig. 9).

    Parameters
    ----------
    u : array_like
        [1] speed over sqrt(lambda g), > 0.

    Returns
    -------
    beta : ndarray
        [1] time function (tau over E, up to a constant).
    """
    u = np.asarray(u, dtype=float)
    return 2.0 / u - u


def alpha_zero() -> float:
    """The speed where alpha(u) of Eq. (51) vanishes: 2 ln u + u^2/2 = 0, i.e. w e^(w/2) = 1
    with w = u^2, so u = sqrt(2 W(1/2)) = 0.83873 (W the Lambert function, principal branch).

    Returns
    -------
    u : float
        [1] speed over sqrt(lambda g).
    """
    from scipy.special import lambertw

    return float(np.sqrt(2.0 * lambertw(0.5).real))


def beta_zero() -> float:
    """The speed where beta(u) = 2/u - u of Eq. (52) vanishes: u = sqrt(2).

    Returns
    -------
    u : float
        [1] speed over sqrt(lambda g).
    """
    return float(np.sqrt(2.0))


def energy_invariant(xi: ArrayLike, eta: ArrayLike, u: ArrayLike, E: float) -> FloatArray:
    """The left side of Eq. (53), xi / E + eta + u^2 / 2: constant along a shallow path (the
    dimensionless form of Eq. 11).

    Parameters
    ----------
    xi : array_like
        [1] range over lambda.
    eta : array_like
        [1] altitude over lambda.
    u : array_like
        [1] speed over sqrt(lambda g).
    E : float
        [1] lift-to-drag ratio.

    Returns
    -------
    invariant : ndarray
        [1] xi / E + eta + u^2 / 2.
    """
    return np.asarray(xi, dtype=float) / E + np.asarray(eta, dtype=float) + 0.5 * np.asarray(u) ** 2


def time_invariant(tau: ArrayLike, sigma: ArrayLike, u: ArrayLike, E: float,
                   K_L: float) -> FloatArray:
    """The left side of Eq. (54), tau / E - 2 sqrt(K_L sigma) + u: constant along a shallow
    path.

    Parameters
    ----------
    tau : array_like
        [1] time over sqrt(lambda / g).
    sigma : array_like
        [1] relative density exp(-eta).
    u : array_like
        [1] speed over sqrt(lambda g).
    E : float
        [1] lift-to-drag ratio.
    K_L : float
        [1] lift factor, Eq. (47).

    Returns
    -------
    invariant : ndarray
        [1] tau / E - 2 sqrt(K_L sigma) + u.
    """
    return (np.asarray(tau, dtype=float) / E - 2.0 * np.sqrt(K_L * np.asarray(sigma, dtype=float))
            + np.asarray(u, dtype=float))


# --------------------------------------------------------------------------- Sec. 5.1.1-5.1.3
def range_between(eta_i: FloatOrArray, eta_f: FloatOrArray, u_i: ArrayLike, u_f: ArrayLike,
                  E: float) -> FloatArray:
    """Eq. (55), corrected per E8 (the printed form has the wrong overall sign):
    xi_f - xi_i = E (eta_i - eta_f + (u_i^2 - u_f^2) / 2).

    Parameters
    ----------
    eta_i, eta_f : float or ndarray
        [1] initial and final altitude over lambda.
    u_i, u_f : array_like
        [1] initial and final speed over sqrt(lambda g).
    E : float
        [1] lift-to-drag ratio.

    Returns
    -------
    dxi : ndarray
        [1] range flown, xi_f - xi_i.
    """
    return E * (eta_i - eta_f + 0.5 * (np.square(u_i) - np.square(u_f)))


def time_between(sigma_i: ArrayLike, sigma_f: ArrayLike, u_i: ArrayLike, u_f: ArrayLike, E: float,
                 K_L: float) -> FloatArray:
    """Eq. (56), corrected per E9 (the second term is -E (u_f - u_i)):
    tau_f - tau_i = 2 E sqrt(K_L) (sqrt(sigma_f) - sqrt(sigma_i)) - E (u_f - u_i).

    Parameters
    ----------
    sigma_i, sigma_f : array_like
        [1] initial and final relative density.
    u_i, u_f : array_like
        [1] initial and final speed over sqrt(lambda g).
    E : float
        [1] lift-to-drag ratio.
    K_L : float
        [1] lift factor, Eq. (47).

    Returns
    -------
    dtau : ndarray
        [1] time of flight, tau_f - tau_i.
    """
    return (2.0 * E * np.sqrt(K_L) * (np.sqrt(sigma_f) - np.sqrt(sigma_i))
            - E * (np.asarray(u_f, dtype=float) - u_i))


def range_quasi_steady(eta_1: ArrayLike, eta_2: ArrayLike, E: float) -> FloatArray:
    """Sec. 5.1.2, corrected per E10: xi_2 - xi_1 = E (eta_1 - eta_2) (kinetic-energy change
    neglected, i.e. the term (W/g) dV/dt of Eq. 3 dropped).

    Parameters
    ----------
    eta_1, eta_2 : array_like
        [1] initial and final altitude over lambda.
    E : float
        [1] lift-to-drag ratio.

    Returns
    -------
    dxi : ndarray
        [1] range flown, xi_2 - xi_1.
    """
    return E * (np.asarray(eta_1, dtype=float) - eta_2)


def time_quasi_steady(sigma_1: ArrayLike, sigma_2: ArrayLike, E: float, K_L: float) -> FloatArray:
    """Sec. 5.1.2 (right as printed, E10):
    tau_2 - tau_1 = 2 E sqrt(K_L) (sqrt(sigma_2) - sqrt(sigma_1)).

    Parameters
    ----------
    sigma_1, sigma_2 : array_like
        [1] initial and final relative density.
    E : float
        [1] lift-to-drag ratio.
    K_L : float
        [1] lift factor, Eq. (47).

    Returns
    -------
    dtau : ndarray
        [1] time of flight, tau_2 - tau_1.
    """
    return 2.0 * E * np.sqrt(K_L) * (np.sqrt(sigma_2) - np.sqrt(sigma_1))


def range_hypervelocity(u_1: ArrayLike, u_2: ArrayLike, E: float) -> FloatArray:
    """Sec. 5.1.3, corrected per E10: xi_2 - xi_1 = (E / 2) (u_1^2 - u_2^2) (potential-energy
    change neglected, i.e. the term W sin(gamma) of Eq. 3 dropped).

    Parameters
    ----------
    u_1, u_2 : array_like
        [1] initial and final speed over sqrt(lambda g).
    E : float
        [1] lift-to-drag ratio.

    Returns
    -------
    dxi : ndarray
        [1] range flown, xi_2 - xi_1.
    """
    return 0.5 * E * (np.square(u_1) - np.square(u_2))


def time_hypervelocity(u_1: ArrayLike, u_2: ArrayLike, E: float) -> FloatArray:
    """Sec. 5.1.3, corrected per E10: tau_2 - tau_1 = E (u_1 - u_2).

    Parameters
    ----------
    u_1, u_2 : array_like
        [1] initial and final speed over sqrt(lambda g).
    E : float
        [1] lift-to-drag ratio.

    Returns
    -------
    dtau : ndarray
        [1] time of flight, tau_2 - tau_1.
    """
    return E * (np.asarray(u_1, dtype=float) - u_2)


# --------------------------------------------------------------------------- Eqs. (48) as a DAE
def dae_inclination(u: Real, sigma: Real, K_D: float) -> Real:
    """The algebraic inclination of Eqs. (48) as a DAE: gamma = -2 K_D u^2 sigma / (2 + u^2),
    from Eq. (48-3) and the time derivative of Eq. (48-4) (with sigma = 1 / (K_L u^2) it is
    Eq. 50).

    Parameters
    ----------
    u : float or ndarray
        [1] speed over sqrt(lambda g).
    sigma : float or ndarray
        [1] relative density exp(-eta), as integrated.
    K_D : float
        [1] drag factor, Eq. (46).

    Returns
    -------
    gamma : float or ndarray
        [rad] path inclination (a float for floats, an array for arrays).
    """
    return -2.0 * K_D * u * u * sigma / (2.0 + u * u)
