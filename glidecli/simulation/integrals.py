"""The quadratures of the closed forms: an adaptive quadrature that raises instead of
returning a number it did not reach, and the integrals along the Sec. 5.4 skip path (its time,
Eq. 88, and any weighted integral over it, e.g. the turn the neglected gravity would cause,
for :mod:`.domain`).  Re-exported by :mod:`.closed_form`."""
from __future__ import annotations

import math


def quadrature(f, a, b, what, rtol=1e-11):
    """The integral of a smooth scalar ``f`` over [a, b] by adaptive quadrature (QUADPACK's
    QAGS to ``rtol``).  A result the quadrature did not reach (a non-finite value, or its own
    error estimate above 1e-9 of the value, or 100 rtol if that is larger) raises
    ArithmeticError naming ``what``: it never passes as a number."""
    from scipy.integrate import IntegrationWarning, quad

    from ..processes import warnings_filtered

    if a == b:
        return 0.0
    with warnings_filtered("ignore", IntegrationWarning):   # judged by the error estimate
        value, error = quad(f, a, b, epsabs=0.0, epsrel=rtol, limit=400)
    if not (math.isfinite(value) and error <= max(1e-9, 100.0 * rtol) * abs(value)):
        raise ArithmeticError(f"the quadrature of {what} did not converge (estimated error "
                              f"{error:.3g} of {value:.6g})")
    return value


def skip_time(gamma1, gamma_a, gamma_b, s, E, u1, weight=None, rtol=1e-11):
    """tau from gamma_a to gamma_b on the Sec. 5.4 skip path: the integral of Eq. (88),
    dtau = dgamma / (K_L sigma u), with K_L sigma = s + cos gamma - cos gamma1 (Eq. 90,
    s = K_L sigma1) and u = u1 exp((gamma1 - gamma)/E) (Eq. 92).  With ``weight(gamma, u,
    K_L sigma)`` the integral of weight dtau instead (e.g. the turn the neglected gravity
    would cause along the path, :mod:`.domain`, which asks for ``rtol`` 1e-6 only).

    Near the entry and the exit (gamma = +-gamma1) K_L sigma falls to s, which is tiny for a
    high entry: the integrand is a peak of width a = s/|sin gamma1| at each end (1e-5 rad and
    less), far narrower than any fixed rule's panels (a 40-panel Gauss-Legendre rule was 10.8%
    short on an Apollo-like entry).  Each half path is therefore integrated in z, with the
    distance from its end written a (e^z - 1): the end peak becomes flat in z, and the rest of
    the half is covered in a few units of z (:func:`quadrature`)."""
    g1 = abs(gamma1)
    a = s / max(abs(math.sin(gamma1)), 1e-300)

    def integrand(gam):       # cos gamma - cos gamma1 without cancellation near gamma1 = 0
        ks = s + 2.0 * math.sin(0.5 * (gam + gamma1)) * math.sin(0.5 * (gamma1 - gam))
        u = u1 * math.exp((gamma1 - gam) / E)
        return (1.0 if weight is None else weight(gam, u, ks)) / (ks * u)

    def from_end(end, direction, lo, hi):
        """The integral over the part [lo, hi] (distances from ``end``) of one half."""
        def f(z):
            d = a * math.expm1(z)
            return integrand(end + direction * d) * a * math.exp(z)
        return quadrature(f, math.log1p(lo / a), math.log1p(hi / a),
                          "the Sec. 5.4 time" if weight is None else "a Sec. 5.4 integral",
                          rtol=rtol)

    def piece(x, y):          # x <= y, both on one half of [-g1, g1]
        if y <= 0.0:          # the entry half: distances from gamma1 = -g1
            return from_end(-g1, +1.0, x + g1, y + g1)
        return from_end(g1, -1.0, g1 - y, g1 - x)   # the exit half, from +g1 downwards

    lo, hi = sorted((gamma_a, gamma_b))
    total = piece(lo, min(hi, 0.0)) if lo < 0.0 else 0.0
    if hi > 0.0:
        total += piece(max(lo, 0.0), hi)
    return total if gamma_b >= gamma_a else -total
