"""Vectorised numerical building blocks: bracketed root finding and Gauss-Legendre quadrature.

These replace per-point Python loops of ``brentq``/``quad`` calls: every function works on
whole arrays at once.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .types import ArrayLike, FloatArray


def bisect(fun: Callable[[FloatArray], FloatArray], lo: ArrayLike, hi: ArrayLike,
           iterations: int = 200, xtol: float = 0.0) -> FloatArray:
    """Roots of ``fun`` in the brackets ``[lo, hi]`` (arrays), by vectorised bisection.

    ``fun(lo)`` and ``fun(hi)`` must differ in sign element-wise; a bracket where they do not is
    an error.  Bisection stops when every bracket has shrunk to adjacent floating-point numbers
    (or below ``xtol``), so the result is as exact as ``fun`` can be evaluated.
    """
    lo, hi = np.broadcast_arrays(np.asarray(lo, dtype=float), np.asarray(hi, dtype=float))
    lo, hi = lo.copy(), hi.copy()
    f_lo, f_hi = fun(lo), fun(hi)
    if np.any(np.sign(f_lo) * np.sign(f_hi) > 0):
        raise ValueError("bisect: a bracket does not change sign")
    neg_at_lo = f_lo < 0
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        done = (mid == lo) | (mid == hi) | (np.abs(hi - lo) <= xtol)
        if np.all(done):
            break
        f_mid = fun(mid)
        go_right = (f_mid < 0) == neg_at_lo          # root lies above mid
        lo = np.where(go_right & ~done, mid, lo)
        hi = np.where(~go_right & ~done, mid, hi)
    return 0.5 * (lo + hi)


_GL_CACHE: dict[int, tuple[FloatArray, FloatArray]] = {}


def gauss_legendre(n: int) -> tuple[FloatArray, FloatArray]:
    """Nodes and weights of the n-point Gauss-Legendre rule on [-1, 1] (cached)."""
    if n not in _GL_CACHE:
        _GL_CACHE[n] = np.polynomial.legendre.leggauss(n)
    return _GL_CACHE[n]


def integrate_panels(fun: Callable[[FloatArray], FloatArray], edges: ArrayLike,
                     order: int = 12) -> FloatArray:
    """Integral of ``fun`` over each panel ``[edges[..., i], edges[..., i+1]]``.

    ``edges`` has shape (..., m+1); the result has shape (..., m).  ``fun`` receives an array
    of shape (..., m, order) of abscissae and must return values of the same shape.  With
    panels fine enough for the integrand's smoothness the error is at rounding level.
    """
    edges = np.asarray(edges, dtype=float)
    x, w = gauss_legendre(order)
    a, b = edges[..., :-1, None], edges[..., 1:, None]
    half = 0.5 * (b - a)
    nodes = a + half * (x + 1.0)
    return np.sum(fun(nodes) * w * half, axis=-1)


def cumulative_integral(fun: Callable[[FloatArray], FloatArray], points: ArrayLike,
                        order: int = 12, subdivide: int = 4) -> FloatArray:
    """Running integral of ``fun`` from ``points[..., 0]`` to each of ``points`` (vectorised).

    Each interval between neighbouring points is split into ``subdivide`` panels integrated by
    Gauss-Legendre, then the panels are summed cumulatively.
    """
    points = np.asarray(points, dtype=float)
    frac = np.linspace(0.0, 1.0, subdivide + 1)
    a, b = points[..., :-1, None], points[..., 1:, None]
    sub = a + (b - a) * frac                                   # (..., m, subdivide+1)
    per_interval = integrate_panels(fun, sub, order).sum(axis=-1)
    zero = np.zeros(points.shape[:-1] + (1,))
    return np.concatenate([zero, np.cumsum(per_interval, axis=-1)], axis=-1)
