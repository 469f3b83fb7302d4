"""The equations of motion of the report, as right-hand sides for :func:`..integrate.integrate`:
every right-hand side that glidecli integrates is here (or, for the dimensional point mass over
a flat or spherical Earth, in :mod:`.planet`), with the event and measurement functions that
belong to its state.

These are the unsimplified (or only partly simplified) equations against which the closed forms
are checked, and the simplified models the closed forms solve, in ODE form.  Pure numpy (and
math for the scalar ones), nondimensional unless said otherwise, no integration here; the
closed forms themselves are in :mod:`glidecli.solver`.

Each of Eqs. (31), (45) and (57), and the speed rate of Eqs. (45) with zero lift, is written
once, as a formula over the elementary functions it is given (:class:`Elementary`): the
integrator's one state at a time in Python's math (:data:`MATH`), whole trajectories (states of
shape (n, m)) in numpy's ufuncs (:data:`NUMPY`), so that a correction is made in one place.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Generic, TypeAlias

import numpy as np

from ..solver.shallow import dae_inclination
from ..solver.types import Real

if TYPE_CHECKING:
    from ..solver.types import ArrayLike, FloatArray, Vector

Rates: TypeAlias = "list[float] | list[FloatArray]"
"""A right-hand side's value: the rates of one state (floats) or of m states (arrays)."""


@dataclass(frozen=True, slots=True)
class Elementary(Generic[Real]):
    """The elementary functions a formula below is evaluated with: :data:`MATH` on floats or
    :data:`NUMPY` on arrays."""
    exp: Callable[[Real], Real]
    sin: Callable[[Real], Real]
    cos: Callable[[Real], Real]


# The integrator calls the right-hand sides below once per stage, with a state of floats:
# Python's math on the state's elements costs a quarter of numpy's scalar functions (the same
# bits: both are the C library's).  Where math raises and numpy answers inf or NaN (an
# overflow, an infinite argument, a division by zero), the numpy form answers, so that the
# integrator's door reports a non-finite state as before.
MATH: Elementary[float] = Elementary(math.exp, math.sin, math.cos)
NUMPY: Elementary[FloatArray] = Elementary(np.exp, np.sin, np.cos)
_IEEE = (OverflowError, ValueError, ZeroDivisionError)


def _scalars(y: Vector, n: int) -> list[float] | None:
    """The first ``n`` elements of one state ``y`` as Python floats; None for the states of a
    trajectory (an array of shape (n, m)), which numpy evaluates at once."""
    if isinstance(y, np.ndarray):
        return y[:n].tolist() if y.ndim == 1 else None
    return [float(v) for v in y[:n]]


def _rows(y: Vector, n: int) -> list[FloatArray]:
    """The first ``n`` components of the state(s) ``y`` as arrays (numpy scalars for one
    state): the arguments of a formula evaluated with :data:`NUMPY`."""
    return list(np.asarray(y, dtype=float)[:n])


# ------------------------------------------------------------ Sec. 4: Eq. (31), Sec. 4.4
def zero_lift_rates(f: Elementary[Real], eta: Real, u: Real, g: Real,
                    density_scale: float) -> list[Real]:
    """Eq. (31) with zero lift, the formula of :func:`zero_lift_rhs` (with ``f`` =
    :data:`MATH` or :data:`NUMPY`): (xi', eta', u', g') at altitude ``eta``, speed ``u`` and
    inclination ``g``, sigma = exp(-density_scale eta)."""
    sigma, cg, sg = f.exp(-density_scale * eta), f.cos(g), f.sin(g)
    return [u * cg, u * sg, -sg - sigma * u * u, -cg / u]


def zero_lift_rhs(t: float, y: Vector, density_scale: float = 0.0) -> Rates:
    """Eq. (31) with zero lift (E = 0), in the variables of reference speed Eq. (29):
    xi' = u cos g, eta' = u sin g, u' = -sin g - sigma u^2, g' = -cos g / u.

    ``density_scale`` = V_R^2 / (g lambda) lets the density vary as sigma = exp(-s eta) (the
    exponential atmosphere of Sec. 5 seen in the units of Sec. 4); 0 is the homogeneous
    atmosphere of Sec. 4.2, where sigma = 1.  ``y``: one state (xi, eta, u, g), or m of them
    as an array of shape (4, m) (then the rates are arrays, by numpy).
    """
    state = _scalars(y, 4)
    if state is not None:
        try:
            return zero_lift_rates(MATH, state[1], state[2], state[3], density_scale)
        except _IEEE:
            pass
    _, eta, u, g = _rows(y, 4)
    return zero_lift_rates(NUMPY, eta, u, g, density_scale)


def level_flight_rhs(t: float, y: Vector, rho: float, g: float, wing_loading: float,
                     CD0: float, K: float) -> Rates:
    """Sec. 4.4 in feet and seconds (gamma = 0, L = W; Eqs. (36)-(37) before scaling):
    dX/dt = V, dV/dt = -g D/W with D/W = (C_D0 q + K (W/S)^2 / q) / (W/S), q = rho V^2 / 2."""
    q = 0.5 * rho * y[1] ** 2
    return [y[1], -g * (CD0 * q + K * wing_loading**2 / q) / wing_loading]


# ------------------------------------------------------------ Secs. 5.1, 5.4: Eqs. (45)
def exponential_rates(f: Elementary[Real], eta: Real, u: Real, g: Real, K_L: float,
                      K_D: float, gravity: float) -> list[Real]:
    """Eqs. (45), the formula of :func:`exponential_rhs` (with ``f`` = :data:`MATH` or
    :data:`NUMPY`): (xi', eta', u', g') at altitude ``eta``, speed ``u``, inclination ``g``."""
    sigma, sg, cg = f.exp(-eta), f.sin(g), f.cos(g)
    return [u * cg, u * sg, -gravity * sg - K_D * u * u * sigma,
            K_L * u * sigma - gravity * cg / u]


def exponential_rhs(t: float, y: Vector, K_L: float, K_D: float, gravity: float = 1.0) -> Rates:
    """Eqs. (45), the unsimplified equations of motion in the exponential atmosphere, with the
    state y = (xi, eta, u, gamma) (eta = -ln sigma instead of sigma):
    xi' = u cos g, eta' = u sin g, u' = -w sin g - K_D u^2 sigma, u g' = -w cos g + K_L u^2 sigma.

    ``gravity`` w = 1 keeps the weight; w = 0 gives Eqs. (87)-(88) of the skipping analysis
    (Sec. 5.4), the same equations with the gravity components dropped.  ``y``: one state, or
    m of them as an array of shape (4, m) (further components are ignored).
    """
    state = _scalars(y, 4)
    if state is not None:
        try:
            return exponential_rates(MATH, state[1], state[2], state[3], K_L, K_D, gravity)
        except _IEEE:
            pass
    _, eta, u, g = _rows(y, 4)
    return exponential_rates(NUMPY, eta, u, g, K_L, K_D, gravity)


def exponential_timed_rhs(t: float, y: Vector, K_L: float, K_D: float) -> list[float | FloatArray]:
    """Eqs. (45) (:func:`exponential_rhs`) with the time tau riding along:
    state y = (xi, eta, u, gamma, tau)."""
    return [*exponential_rhs(t, y, K_L, K_D), 1.0]


# ------------------------------------------------------------ Sec. 5.1: Eqs. (48) as a DAE
def shallow_dae_rhs(t: float, y: Vector, K_L: float, K_D: float) -> list[float]:
    """Eqs. (48) as an index-reduced differential-algebraic system, the right-hand side for an
    integrator.

    Vector y = (xi, sigma, u, tau).  gamma is the algebraic variable fixed by the time
    derivative of the constraint K_L u^2 sigma = 1 (Eq. 48-4), i.e. 2 u' / u + sigma' / sigma
    = 0 with u' from Eq. (48-3) and sigma' from Eq. (48-2), which gives
    gamma = -2 K_D u^2 sigma / (2 + u^2) with the integrated sigma (not Eq. 49).

    Parameters
    ----------
    t : float
        [1] time tau (unused: the system is autonomous).
    y : sequence of float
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
def vertical_rates(f: Elementary[Real], eta: Real, u: Real, K_D: float) -> list[Real]:
    """Eqs. (57), the formula of :func:`vertical_rhs` (with ``f`` = :data:`MATH` or
    :data:`NUMPY`): (eta', u') at altitude ``eta`` and speed ``u``."""
    return [u, -1.0 - K_D * u * u * f.exp(-eta)]


def vertical_rhs(t: float, y: Vector, K_D: float) -> Rates:
    """Eqs. (57) in eta = -ln sigma, the right-hand side for an integrator:
    eta' = u, u' = -1 - K_D u^2 exp(-eta).

    Parameters
    ----------
    t : float
        [1] time tau (unused: the system is autonomous).
    y : sequence of float or ndarray
        [1] state (eta, u), or m states as an array of shape (2, m).
    K_D : float
        [1] drag factor, Eq. (46).

    Returns
    -------
    dy : list of float or list of ndarray
        [1] (eta', u') with respect to tau (arrays for m states).
    """
    state = _scalars(y, 2)
    if state is not None:
        try:
            return vertical_rates(MATH, state[0], state[1], K_D)
        except _IEEE:
            pass
    eta, u = _rows(y, 2)
    return vertical_rates(NUMPY, eta, u, K_D)


# ------------------------------------------------------------ Sec. 5.3: Eq. (65), ODE form
# The right-hand side and event functions below are scalar (the integrator calls them one state
# at a time); ``gravity`` is 1.0 for the heavy body (Eq. 65) and 0.0 for the light body.
def simplified_rhs(s: float, y: Vector, gravity: float) -> list[float]:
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


def simplified_velocity_max_condition(s: float, y: Vector, gravity: float) -> float:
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


def simplified_deceleration_max_condition(s: float, y: Vector,
                                          gravity: float) -> float:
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
# ------------------------------------------------------------ Sec. 5.3: Eqs. (62), gamma free
def speed_rate(f: Elementary[Real], eta: Real, u: Real, g: Real, K_D: float) -> Real:
    """u' = -sin g - K_D u^2 sigma, sigma = exp(-eta) (Eq. 45-3 with zero lift): the formula of
    :func:`full_equations_speed_rate`, :func:`full_equations_altitude_rhs` and (negated)
    :func:`full_equations_deceleration`, with ``f`` = :data:`MATH` or :data:`NUMPY`."""
    return -f.sin(g) - K_D * u * u * f.exp(-eta)


def full_equations_altitude_rhs(eta: float, y: Vector, K_D: float) -> list[float]:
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
    dudt = speed_rate(MATH, eta, u, g, K_D)
    rate = 1.0 / (u * s)
    return [c / s, rate, dudt * rate, -c / u * rate]


def full_equations_speed_rate(eta: float, y: Vector, K_D: float) -> float:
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
    return speed_rate(MATH, eta, u, g, K_D)


def full_equations_deceleration_rate(eta: float, y: Vector, K_D: float) -> float:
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


def full_equations_deceleration(eta: ArrayLike, y: Vector, K_D: float) -> FloatArray:
    """-u' = sin g + K_D u^2 sigma: the deceleration in g of Eqs. (45) (zero lift), by numpy
    (:func:`speed_rate` negated, the same bits as sin g + K_D u^2 sigma).

    Parameters
    ----------
    eta : array_like [1]
        Altitude over lambda.
    y : sequence of float or ndarray
        States (xi, tau, u [1], gamma [rad]) along the first axis.
    K_D : float [1]
        Drag factor.

    Returns
    -------
    ndarray [g]
        The deceleration -du/dtau.
    """
    _, _, u, g = _rows(y, 4)
    return -speed_rate(NUMPY, np.asarray(eta, dtype=float), u, g, K_D)
