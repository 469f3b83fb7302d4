"""Stagnation-point convective heating of a blunt body, beside the equations of motion of
:mod:`glidecli.motion.planet` (SI).

The Sutton-Graves relation (K. Sutton and R. A. Graves, "A General Stagnation-Point
Convective Heating Equation for Arbitrary Gas Mixtures", NASA TR R-376, 1971)::

    q = k sqrt(rho / R_n) V^3          [W/m^2]

with R_n the nose radius [m] and k a constant of the gas: for Earth's air
k = 1.7415e-4 kg^0.5/m (:data:`SUTTON_GRAVES_K_EARTH`, the value of that report in SI; another
source gives 1.7623e-4, and other atmospheres have their own: a case file may set it).  The
heat load is the time integral of q, carried as a fifth state of the integration
(:func:`with_heat_load`), so it is integrated to the integrator's own tolerance.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..solver.types import Vector
    from .planet import Params, PlanetRHS

SUTTON_GRAVES_K_EARTH = 1.7415e-4     # kg^0.5 / m, Earth's air (Sutton and Graves 1971)


def stagnation_heat_flux(rho: float, V: float, nose_radius: float,
                         k: float = SUTTON_GRAVES_K_EARTH) -> float:
    """Sutton-Graves stagnation-point heat flux q = k sqrt(rho/R_n) |V|^3 [W/m^2]."""
    return k * math.sqrt(max(rho, 0.0) / nose_radius) * abs(V) ** 3


def with_heat_load(rhs: PlanetRHS, nose_radius: float, k: float) -> PlanetRHS:
    """The right-hand side ``rhs`` (state x, h, V, gamma) with the heat load Q [J/m^2] as a
    fifth state: dQ/dt = q (:func:`stagnation_heat_flux`)."""
    def heated(t: float, y: Vector, p: Params) -> list[float]:
        f = rhs(t, y[:4], p)
        h, V = float(y[1]), float(y[2])     # Python's floats: numpy's cost three times more
        return [*f, stagnation_heat_flux(p.atmosphere.density(h), V, nose_radius, k)]
    return heated


def equations(rhs: PlanetRHS, nose_radius: float | None,
              k: float = SUTTON_GRAVES_K_EARTH) -> PlanetRHS:
    """The equations to integrate: ``rhs`` itself without a nose radius, else ``rhs`` with the
    heat load as a fifth state (:func:`with_heat_load`)."""
    return rhs if nose_radius is None else with_heat_load(rhs, nose_radius, k)


def heat_flux_rate(dV: float, y: Vector, p: Params) -> float:
    """d ln q / dt = (1/2) (d ln rho/dh) V sin gamma + 3 (dV/dt) / V [1/s], with ``dV`` the
    speed's rate from the equations of motion: the event function whose falling zero is a
    maximum of the heat flux."""
    _, h, V, gam = y[:4]
    return 0.5 * p.atmosphere.dlog_density(h) * V * math.sin(gam) + 3.0 * dV / V
