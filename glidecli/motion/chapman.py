"""Chapman's second-order equation (NASA TR R-11, 1959) as a right-hand side for
:func:`.integrate.integrate`, with the independent variable u (Chapman's speed ratio, falling
along an entry) and the state y = (Z, Z', tau, theta, w): Z and dZ/du (Eq. C8 of
:mod:`glidecli.solver.chapman`), the time tau in sqrt(H/g) (Eq. C6), the central angle theta
and the heat-load integral w (:func:`~glidecli.solver.chapman.heat_load_rate`), all by the
same integration.  The theory's derivation and its variables are in
:mod:`glidecli.solver.chapman`.
"""
from __future__ import annotations

from ..solver import chapman as ch


def chapman_rhs(u, y, k, E, gravity=True):
    """d/du of (Z, Z', tau, theta, w) along Eq. (C8); ``k`` = sqrt(r/H), ``E`` = L/D,
    ``gravity`` False for the Allen-Eggers limit (no gravity or centrifugal term)."""
    Z, dZ = float(y[0]), float(y[1])
    c = float(ch.cosine(ch.flight_path_sine(u, Z, dZ, k)))
    return [dZ, ch.second_derivative(u, Z, dZ, k, E, gravity), ch.time_rate(u, Z, c),
            ch.range_rate(Z, c, k), ch.heat_load_rate(u, Z, c)]


def chapman_state(u, y, k, E, gravity=True):
    """(Z, Z', Z'', sin gamma, cos gamma) at one point of a solution of Eq. (C8)."""
    Z, dZ = float(y[0]), float(y[1])
    s = float(ch.flight_path_sine(u, Z, dZ, k))
    return Z, dZ, ch.second_derivative(u, Z, dZ, k, E, gravity), s, float(ch.cosine(s))
