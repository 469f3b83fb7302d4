"""The equations of motion of the report, as right-hand sides for :func:`..integrate.integrate`:
every right-hand side that glidecli integrates is here (or, for the dimensional point mass over
a flat or spherical Earth, in :mod:`.planet`), with the event and measurement functions that
belong to its state.

These are the unsimplified (or only partly simplified) equations against which the closed forms
are checked, and the simplified models the closed forms solve, in ODE form.  Pure numpy (and
math for the scalar ones), nondimensional unless said otherwise, no integration here; the
closed forms themselves are in :mod:`glidecli.solver`.
"""
from __future__ import annotations

import math

import numpy as np

from ..solver.shallow import dae_inclination

# The integrator calls the right-hand sides below once per stage, with a state of floats:
# Python's math on the state's elements costs a quarter of numpy's scalar functions (the same
# bits: both are the C library's).  Where math raises and numpy answers inf or NaN (an
# overflow, an infinite argument, a division by zero), the numpy form answers, so that the
# integrator's door reports a non-finite state as before.
_IEEE = (OverflowError, ValueError, ZeroDivisionError)


def _floats(y, n):
    """The first ``n`` elements of the state ``y`` as Python floats."""
    return y[:n].tolist() if isinstance(y, np.ndarray) else [float(v) for v in y[:n]]


# ------------------------------------------------------------ Sec. 4: Eq. (31), Sec. 4.4
def zero_lift_rhs(t, y, density_scale=0.0):
    """Eq. (31) with zero lift (E = 0), in the variables of reference speed Eq. (29):
    xi' = u cos g, eta' = u sin g, u' = -sin g - sigma u^2, g' = -cos g / u.

    ``density_scale`` = V_R^2 / (g lambda) lets the density vary as sigma = exp(-s eta) (the
    exponential atmosphere of Sec. 5 seen in the units of Sec. 4); 0 is the homogeneous
    atmosphere of Sec. 4.2, where sigma = 1.
    """
    try:
        xi, eta, u, g = _floats(y, 4)
        sigma, cg, sg = math.exp(-density_scale * eta), math.cos(g), math.sin(g)
        return [u * cg, u * sg, -sg - sigma * u * u, -cg / u]
    except _IEEE:
        xi, eta, u, g = y
        sigma = np.exp(-density_scale * eta)
        return [u * np.cos(g), u * np.sin(g), -np.sin(g) - sigma * u * u, -np.cos(g) / u]


def level_flight_rhs(t, y, rho, g, wing_loading, CD0, K):
    """Sec. 4.4 in feet and seconds (gamma = 0, L = W; Eqs. (36)-(37) before scaling):
    dX/dt = V, dV/dt = -g D/W with D/W = (C_D0 q + K (W/S)^2 / q) / (W/S), q = rho V^2 / 2."""
    q = 0.5 * rho * y[1] ** 2
    return [y[1], -g * (CD0 * q + K * wing_loading**2 / q) / wing_loading]


# ------------------------------------------------------------ Secs. 5.1, 5.4: Eqs. (45)
def exponential_rhs(t, y, K_L, K_D, gravity=1.0):
    """Eqs. (45), the unsimplified equations of motion in the exponential atmosphere, with the
    state y = (xi, eta, u, gamma) (eta = -ln sigma instead of sigma):
    xi' = u cos g, eta' = u sin g, u' = -w sin g - K_D u^2 sigma, u g' = -w cos g + K_L u^2 sigma.

    ``gravity`` w = 1 keeps the weight; w = 0 gives Eqs. (87)-(88) of the skipping analysis
    (Sec. 5.4), the same equations with the gravity components dropped.
    """
    try:
        xi, eta, u, g = _floats(y, 4)
        sigma, sg, cg = math.exp(-eta), math.sin(g), math.cos(g)
        return [u * cg, u * sg, -gravity * sg - K_D * u * u * sigma,
                K_L * u * sigma - gravity * cg / u]
    except _IEEE:
        xi, eta, u, g = y[:4]
        sigma = np.exp(-eta)
        sg, cg = np.sin(g), np.cos(g)
        return [u * cg, u * sg, -gravity * sg - K_D * u * u * sigma,
                K_L * u * sigma - gravity * cg / u]


def exponential_timed_rhs(t, y, K_L, K_D):
    """Eqs. (45) (:func:`exponential_rhs`) with the time tau riding along:
    state y = (xi, eta, u, gamma, tau)."""
    return [*exponential_rhs(t, y, K_L, K_D), 1.0]


# ------------------------------------------------------------ Sec. 5.1: Eqs. (48) as a DAE
def shallow_dae_rhs(t, y, K_L, K_D):
    """Eqs. (48) as an index-reduced differential-algebraic system, the right-hand side for an
    integrator.

    State y = (xi, sigma, u, tau).  gamma is the algebraic variable fixed by the time
    derivative of the constraint K_L u^2 sigma = 1 (Eq. 48-4), i.e. 2 u' / u + sigma' / sigma
    = 0 with u' from Eq. (48-3) and sigma' from Eq. (48-2), which gives
    gamma = -2 K_D u^2 sigma / (2 + u^2) with the integrated sigma (not Eq. 49).

    Parameters
    ----------
    t : float
        [1] time tau (unused: the system is autonomous).
    y : array_like
        [1] state (xi, sigma, u, tau).
    K_L : float
        [1] lift factor, Eq. (47) (enters only through the initial state).
    K_D : float
        [1] drag factor, Eq. (46).

    Returns
    -------
    dy : list of float
        [1] (xi', sigma', u', tau') with respect to tau.
    """
    xi, sigma, u, _ = y
    gamma = dae_inclination(u, sigma, K_D)
    return [u, -u * sigma * gamma, -gamma - K_D * u * u * sigma, 1.0]


# ------------------------------------------------------------ Sec. 5.2: Eqs. (57)
def vertical_rhs(t, y, K_D):
    """Eqs. (57) in eta = -ln sigma, the right-hand side for an integrator:
    eta' = u, u' = -1 - K_D u^2 exp(-eta).

    Parameters
    ----------
    t : float
        [1] time tau (unused: the system is autonomous).
    y : array_like
        [1] state (eta, u).
    K_D : float
        [1] drag factor, Eq. (46).

    Returns
    -------
    dy : list of float
        [1] (eta', u') with respect to tau.
    """
    try:
        eta, u = _floats(y, 2)
        return [u, -1.0 - K_D * u * u * math.exp(-eta)]
    except _IEEE:
        eta, u = y
        return [u, -1.0 - K_D * u * u * np.exp(-eta)]


# ------------------------------------------------------------ Sec. 5.3: Eq. (65), ODE form
# The right-hand side and event functions below are scalar (the integrator calls them one state
# at a time); ``gravity`` is 1.0 for the heavy body (Eq. 65) and 0.0 for the light body.
def simplified_rhs(s, y, gravity):
    """Eq. (65) in s = ln pi and y = ln eps (smooth down to tiny pi, relative accuracy even
    where a light body's eps falls to exp(-100)): d ln eps/ds = gravity/eps - pi, i.e.
    d eps/ds = 1 - pi eps (heavy body, Eq. 65) or -pi eps (light body, Sec. 5.3.1).

    Parameters
    ----------
    s : float [1]
        ln pi.
    y : sequence of float [1]
        (ln eps,).
    gravity : float [1]
        1.0 heavy body, 0.0 light body.

    Returns
    -------
    list of float [1]
        d ln eps / ds.
    """
    return [gravity * math.exp(-y[0]) - math.exp(s)]


def simplified_velocity_max_condition(s, y, gravity):
    """pi eps - 1: zero at the velocity maximum of Eq. (65) (d eps/d pi = 0, Eq. 70).

    Parameters
    ----------
    s : float [1]
        ln pi.
    y : sequence of float [1]
        (ln eps,).
    gravity : float [1]
        Unused (the condition is the same for both bodies); there for the integrator's args.

    Returns
    -------
    float [1]
        pi eps - 1.
    """
    return math.exp(s + y[0]) - 1.0


def simplified_deceleration_max_condition(s, y, gravity):
    """eps (1 - pi) + gravity: zero at the deceleration maximum of Eq. (65) (d alpha/ds = 0,
    alpha = eps pi - 1 of Eq. 72; Eq. 74 for the heavy body, pi = 1 of Eq. 84 for the light).

    Parameters
    ----------
    s : float [1]
        ln pi.
    y : sequence of float [1]
        (ln eps,).
    gravity : float [1]
        1.0 heavy body, 0.0 light body.

    Returns
    -------
    float [1]
        eps (1 - pi) + gravity.
    """
    return math.exp(y[0]) * (1.0 - math.exp(s)) + gravity


# ------------------------------------------------------------ Sec. 5.3: Eqs. (62), gamma free
def full_equations_altitude_rhs(eta, y, K_D):
    """Eqs. (62) with the inclination free (Eqs. 45 with zero lift, exponential atmosphere),
    altitude eta as the independent variable (eta' = u sin g < 0 all along a re-entry):
    y = (xi, tau, u, gamma), d/d eta = (1/(u sin g)) d/d tau of xi' = u cos g,
    u' = -sin g - K_D u^2 sigma, u g' = -cos g, with sigma = exp(-eta).  Scalar.

    Parameters
    ----------
    eta : float [1]
        Altitude over lambda.
    y : sequence of float
        (xi [1] range over lambda, tau [1] time over sqrt(lambda/g), u [1] speed over
        sqrt(lambda g), gamma [rad] path inclination).
    K_D : float [1]
        Drag factor of Eqs. (45).

    Returns
    -------
    list of float
        d(xi, tau, u, gamma)/d eta.
    """
    xi, tau, u, g = y
    s, c = math.sin(g), math.cos(g)
    dudt = -s - K_D * u * u * math.exp(-eta)
    rate = 1.0 / (u * s)
    return [c / s, rate, dudt * rate, -c / u * rate]


def full_equations_speed_rate(eta, y, K_D):
    """u' = -sin g - K_D u^2 sigma (Eq. 45-3, zero lift): zero at a velocity extremum.  Scalar.

    Parameters
    ----------
    eta : float [1]
        Altitude over lambda.
    y : sequence of float
        (xi, tau, u [1], gamma [rad]) as in :func:`full_equations_altitude_rhs`.
    K_D : float [1]
        Drag factor.

    Returns
    -------
    float [1]
        du/dtau.
    """
    _, _, u, g = y
    return -math.sin(g) - K_D * u * u * math.exp(-eta)


def full_equations_deceleration_rate(eta, y, K_D):
    """d(u')/d tau along Eqs. (45) (zero lift): cos^2 g / u - K_D sigma (2 u u' - u^3 sin g);
    zero at an extremum of the deceleration -u'.  Scalar.

    Parameters
    ----------
    eta : float [1]
        Altitude over lambda.
    y : sequence of float
        (xi, tau, u [1], gamma [rad]) as in :func:`full_equations_altitude_rhs`.
    K_D : float [1]
        Drag factor.

    Returns
    -------
    float [1]
        d(u')/d tau, minus the rate of change of the deceleration.
    """
    _, _, u, g = y
    sigma = math.exp(-eta)
    s, c = math.sin(g), math.cos(g)
    dudt = full_equations_speed_rate(eta, y, K_D)
    return c * c / u - K_D * sigma * (2.0 * u * dudt - u**3 * s)


def full_equations_deceleration(eta, y, K_D):
    """-u' = sin g + K_D u^2 sigma: the deceleration in g of Eqs. (45) (zero lift).

    Parameters
    ----------
    eta : array_like [1]
        Altitude over lambda.
    y : array_like
        States (xi, tau, u [1], gamma [rad]) along the first axis.
    K_D : float [1]
        Drag factor.

    Returns
    -------
    ndarray [g]
        The deceleration -du/dtau.
    """
    _, _, u, g = y
    return np.sin(g) + K_D * u * u * np.exp(-eta)
