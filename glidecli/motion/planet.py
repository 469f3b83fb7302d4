"""Equations of motion of a point mass over a flat and a spherical Earth (SI, dimensional),
used by ``glidecli simulate`` and by the spherical column of ``glidecli verify``; the state is
y = (x, h, V, gamma):
downrange along the surface x [m], altitude h [m], speed V [m/s], flight-path angle gamma [rad]
(negative descending).  Point mass, constant lift-to-drag ratio E and ballistic coefficient
beta = m / (C_D S), so that D/m = rho V^2 / (2 beta) and L/m = E D/m.

Flat Earth (the report's Eqs. 1-4 as they stand, constant g = g0)::

    dx/dt = V cos gamma,  dh/dt = V sin gamma,
    dV/dt = -D/m - g0 sin gamma,  V dgamma/dt = L/m - g0 cos gamma.

Spherical, non-rotating Earth of radius R (r = R + h, g = g0 (R/r)^2, x = R theta)::

    dx/dt = R V cos gamma / r,  dh/dt = V sin gamma,
    dV/dt = -D/m - g sin gamma,  V dgamma/dt = L/m - (g - V^2/r) cos gamma.

The flat model is the R -> infinity limit of the spherical one; their difference is of order
V^2/(g R) (centrifugal relief) and h/R (gravity, downrange), i.e. ~ 1/R.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, TypeAlias

from .atmospheres import Atmosphere

if TYPE_CHECKING:
    from ..solver.types import Vector


@dataclass(frozen=True)
class Params:
    """Everything the right-hand sides need, SI.  ``gravity``: g0 in the equations (0 allowed
    for the gravity-free limit); ``g_unit``: the g of "deceleration in g"; ``radius``: the
    planet's radius (spherical model only)."""
    beta: float              # m / (C_D S) [kg/m^2]
    E: float                 # L / D [1]
    gravity: float           # [m/s^2]
    g_unit: float            # [m/s^2]
    radius: float            # [m]
    atmosphere: Atmosphere


def drag_accel(h: float, V: float, p: Params) -> float:
    """D/m = rho V^2 / (2 beta) [m/s^2]."""
    return p.atmosphere.density(h) * V * V / (2.0 * p.beta)


def flat_rhs(t: float, y: Vector, p: Params) -> list[float]:
    """The report's Eqs. (1)-(4) (flat Earth, constant gravity), dimensional.  The state is
    taken as Python floats (an integrator's are numpy's: the same numbers at a third of the
    cost); where a division by zero stops the floats, in its own type (numpy's give inf)."""
    _, h, V, gam = y
    try:
        return _flat(float(h), float(V), float(gam), p)
    except ZeroDivisionError:
        return _flat(h, V, gam, p)


def _flat(h: float, V: float, gam: float, p: Params) -> list[float]:
    d = drag_accel(h, V, p)
    c, s = math.cos(gam), math.sin(gam)
    return [V * c, V * s, -d - p.gravity * s, (p.E * d - p.gravity * c) / V]


def spherical_rhs(t: float, y: Vector, p: Params) -> list[float]:
    """Non-rotating spherical Earth: inverse-square gravity and the centrifugal term V^2/r
    (the state as Python floats, as in :func:`flat_rhs`)."""
    _, h, V, gam = y
    try:
        return _spherical(float(h), float(V), float(gam), p)
    except ZeroDivisionError:
        return _spherical(h, V, gam, p)


def _spherical(h: float, V: float, gam: float, p: Params) -> list[float]:
    r = p.radius + h
    g = p.gravity * (p.radius / r) ** 2
    d = drag_accel(h, V, p)
    c, s = math.cos(gam), math.sin(gam)
    return [p.radius * V * c / r, V * s, -d - g * s, (p.E * d - (g - V * V / r) * c) / V]


PlanetRHS: TypeAlias = "Callable[[float, Vector, Params], list[float]]"
"""A right-hand side of this module: (t, y, p) -> dy/dt."""

RHS: dict[str, PlanetRHS] = {"flat": flat_rhs, "spherical": spherical_rhs}


def spherical_altitude_rhs(eta: float, z: Vector, p: Params) -> list[float]:
    """The spherical equations (:func:`spherical_rhs`) with the altitude eta as the independent
    variable (eta' = u sin gamma < 0 on a re-entry), state z = (xi, tau, u, gamma), as Eqs. (45)
    are integrated for the flat validation of Sec. 5.3 (Eqs. 62 with the inclination free,
    :func:`glidecli.motion.equations.full_equations_altitude_rhs`); in the units of
    :func:`report_units_params`."""
    xi, tau, u, g = z
    f = spherical_rhs(tau, (xi, eta, u, g), p)
    rate = 1.0 / f[1]
    return [f[0] * rate, rate, f[2] * rate, f[3] * rate]


def deceleration_rate(model: str, y: Vector, p: Params) -> float:
    """d ln(decel)/dt = (d ln rho/dh) V sin gamma + 2 (dV/dt) / V, from the state derivatives:
    the event function whose falling zero is a maximum of the deceleration [1/s]."""
    _, h, V, gam = y
    dV = RHS[model](0.0, y, p)[2]
    return p.atmosphere.dlog_density(h) * V * math.sin(gam) + 2.0 * dV / V


def specific_energy(model: str, y: Vector, p: Params) -> float:
    """Mechanical energy per unit mass [J/kg]: V^2/2 + g0 h (flat), V^2/2 - g0 R^2 / r
    (spherical); constant when there is no drag."""
    _, h, V, _ = y
    if model == "flat":
        return 0.5 * V * V + p.gravity * h
    return 0.5 * V * V - p.gravity * p.radius ** 2 / (p.radius + h)


def speed_acceleration(model: str, y: Vector, p: Params) -> float:
    """d^2V/dt^2 along the equations of ``model``, from the state: with dV/dt = -D/m - g sin g,
    d(D/m)/dt = (D/m) ((d ln rho/dh) V sin gamma + 2 (dV/dt)/V), dg/dt = -2 g V sin gamma / r
    (spherical; 0 flat) and dgamma/dt from the right-hand side.  Its zero is an extremum of the
    deceleration -dV/dt (gravity component included) [m/s^3]."""
    _, h, V, gam = y
    f = RHS[model](0.0, y, p)
    d = drag_accel(h, V, p)
    s, c = math.sin(gam), math.cos(gam)
    d_rate = d * (p.atmosphere.dlog_density(h) * V * s + 2.0 * f[2] / V)
    if model == "flat":
        g, g_rate = p.gravity, 0.0
    else:
        r = p.radius + h
        g = p.gravity * (p.radius / r) ** 2
        g_rate = -2.0 * g * V * s / r
    return -d_rate - g_rate * s - g * c * f[3]


def report_units_params(K_D: float, E: float, radius: float) -> Params:
    """:class:`Params` in the units of the report's Sec. 5 (lengths over lambda, speeds over
    sqrt(lambda g), times over sqrt(lambda/g)): the exponential atmosphere sigma = exp(-eta)
    (rho0 = 1, H = 1), unit gravity, beta = 1/(2 K_D) so that D/m = K_D u^2 sigma (Eqs. 45-47),
    E = K_L/K_D, and ``radius`` = R/lambda [1].  With these, :func:`flat_rhs` is Eqs. (45)
    and :func:`spherical_rhs` their spherical-Earth form in the state (xi, eta, u, gamma)."""
    return Params(beta=0.5 / K_D, E=E, gravity=1.0, g_unit=1.0, radius=radius,
                  atmosphere=Atmosphere("exponential", 1.0, 1.0))


def flat_vertical_rhs(t: float, y: Vector, p: Params) -> list[float]:
    """The report's Eqs. (1)-(4) on a vertical path without lift (gamma = +-pi/2 exactly, the
    up- and downward legs of a vertical climb, Sec. 4.3): dx/dt = 0, dh/dt = V sin gamma,
    dV/dt = -D/m - g0 sin gamma, dgamma/dt = 0.  Unlike :func:`flat_rhs` it holds at V = 0,
    the apex, where the flight-path angle turns from +90 to -90 deg."""
    _, h, V, gam = y
    s = math.sin(gam)
    return [0.0, V * s, -drag_accel(h, V, p) - p.gravity * s, 0.0]


def spherical_vertical_rhs(t: float, y: Vector, p: Params) -> list[float]:
    """:func:`spherical_rhs` on a vertical path without lift (see :func:`flat_vertical_rhs`):
    inverse-square gravity along the radius, no downrange, no turning."""
    _, h, V, gam = y
    g = p.gravity * (p.radius / (p.radius + h)) ** 2
    s = math.sin(gam)
    return [0.0, V * s, -drag_accel(h, V, p) - g * s, 0.0]


VERTICAL_RHS: dict[str, PlanetRHS] = {"flat": flat_vertical_rhs,
                                     "spherical": spherical_vertical_rhs}


def drag_deceleration(h: float, V: float, p: Params) -> float:
    """The drag deceleration D / (m g_unit) = rho V^2 / (2 beta g_unit) [g]."""
    return drag_accel(h, V, p) / p.g_unit


def load_factor(h: float, V: float, p: Params) -> float:
    """The aerodynamic load factor |aerodynamic force| / (m g_unit) = D sqrt(1 + E^2) /
    (m g_unit) [g]: the report's "total acceleration" (Eq. 98), what entry codes call the
    aerodynamic load.  For a constant L/D it peaks where the drag deceleration does."""
    return drag_accel(h, V, p) * math.sqrt(1.0 + p.E * p.E) / p.g_unit
