"""Chapman's second-order equation (NASA TR R-11, 1959) as a right-hand side for
:func:`.integrate.integrate`, with the independent variable u (Chapman's speed ratio, falling
along an entry) and the state y = (Z, Z', tau, theta, w): Z and dZ/du (Eq. C8 of
:mod:`glidecli.solver.chapman`), the time tau in sqrt(H/g) (Eq. C6), the central angle theta
and the heat-load integral w (:func:`~glidecli.solver.chapman.heat_load_rate`), all by the
same integration.  The theory's derivation and its variables are in
:mod:`glidecli.solver.chapman`; here the same formulas in Python's math on the state's floats
(the integrator calls them once per stage: numpy's scalar functions cost several times more),
held to the solver's numpy forms by tests/test_chapman.py.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..solver.types import Vector


def _sine_cosine(u: float, Z: float, dZ: float, k: float) -> tuple[float, float]:
    """(sin gamma, cos gamma) of Eq. (C7), cos gamma = 0 past the vertical."""
    s = (dZ - Z / u) / k
    if s <= -1.0 or s >= 1.0:
        return s, 0.0
    return s, math.sqrt((1.0 - s) * (1.0 + s))


def _second(u: float, Z: float, dZ: float, k: float, E: float, gravity: bool, c: float) -> float:
    """Z'' of Eq. (C8) at cos gamma = c."""
    c2 = c * c
    weight = (1.0 - u * u) * c2 * c2 / (u * Z) if gravity else 0.0
    return ((dZ - Z / u) + weight - k * E * c2 * c) / u


def chapman_rhs(u: float, y: Vector, k: float, E: float,
                gravity: bool = True) -> list[float]:
    """d/du of (Z, Z', tau, theta, w) along Eq. (C8); ``k`` = sqrt(r/H), ``E`` = L/D,
    ``gravity`` False for the Allen-Eggers limit (no gravity or centrifugal term).  ``u``
    is taken as a Python float (the integrator's is numpy's: the same number, a third of the
    cost); where a division by zero stops the floats, in its own type (numpy's give inf)."""
    Z, dZ = float(y[0]), float(y[1])
    try:
        return _derivatives(float(u), Z, dZ, k, E, gravity)
    except ZeroDivisionError:
        return _derivatives(u, Z, dZ, k, E, gravity)


def _derivatives(u: float, Z: float, dZ: float, k: float, E: float,
                 gravity: bool) -> list[float]:
    _, c = _sine_cosine(u, Z, dZ, k)
    return [dZ, _second(u, Z, dZ, k, E, gravity, c), -c / (u * Z), -c / (k * Z),
            -u * math.sqrt(u / Z) / (c * c) if c else -math.inf]


def chapman_state(u: float, y: Vector, k: float, E: float,
                  gravity: bool = True) -> tuple[float, float, float, float, float]:
    """(Z, Z', Z'', sin gamma, cos gamma) at one point of a solution of Eq. (C8) (``u`` as
    in :func:`chapman_rhs`)."""
    Z, dZ = float(y[0]), float(y[1])
    try:
        return _state(float(u), Z, dZ, k, E, gravity)
    except ZeroDivisionError:
        return _state(u, Z, dZ, k, E, gravity)


def _state(u: float, Z: float, dZ: float, k: float, E: float,
           gravity: bool) -> tuple[float, float, float, float, float]:
    s, c = _sine_cosine(u, Z, dZ, k)
    return Z, dZ, _second(u, Z, dZ, k, E, gravity, c), s, c
