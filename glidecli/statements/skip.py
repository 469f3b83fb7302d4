"""The claims of Sec. 5.4 (skipping paths): each claim's analysis, numbers and verdict together.

The analyses use the closed forms of :mod:`glidecli.solver.skip` (nondimensional); the
conversions to miles and to g are made here, with :mod:`glidecli.units`.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from ..solver import skip as sk
from ..units import FT_PER_MILE, reference_speed_sec5
from . import CONDITIONAL, FAILS, HOLDS, Claim, Finding
from . import check_inputs as _check_inputs
from . import fig_params as _fig_params

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from ..spec import FigureSpec, Spec


def _gamma1_grid(fig: FigureSpec) -> np.ndarray:
    g = fig.grid.gamma1_deg
    return np.radians(np.linspace(g.start, g.stop, g.n))


# --------------------------------------------------------------------------- skip-distance
def skip_distance_miles(gamma1: ArrayLike, K_L: float, eta1: float, lambda_ft: float
                        ) -> np.ndarray:
    """"The relatively short distance covered in the skipping phase (order of magnitude:
    10^2 miles)": the exact total range of Eq. (93) in statute miles, xi2 lambda / FT_PER_MILE."""
    return sk.total_range_exact(gamma1, K_L, eta1) * lambda_ft / FT_PER_MILE


def claim_skip_distance(spec: Spec) -> Finding:
    fig = _fig_params(spec, 22)
    g1 = np.radians(np.array(sorted(fig.family)))
    miles = skip_distance_miles(g1, fig.params.K_L, fig.params.eta1,
                                spec.constants.lambda_ft)
    ok = bool(np.all((miles > 30) & (miles < 3000)))
    return Finding(", ".join(f"{m:.0f} mi at {np.degrees(g):g} deg" for g, m in zip(g1, miles)),
                   HOLDS if ok else FAILS, f"Fig. 22 paths (K_L = {fig.params.K_L:g}, eta1 = "
                                           f"{fig.params.eta1:g}), exact Eq. (93)")


# --------------------------------------------------------------------------- skip-range
def range_trends(gamma1: ArrayLike, K_L: ArrayLike, eta1: float) -> dict[str, float]:
    """"The range flown during the skipping phase decreases as the lift factor and the modulus
    of the entrance angle increase" (Sec. 5.4, Figs. 22-24).

    ``gamma1`` (1-d, radians, monotone) and ``K_L`` (1-d, increasing) span the grid.  Returns
    the largest increase of the total range per step of |gamma1| and per step of K_L, for Eq. (95)
    and for the exact Eq. (93), over the points where the path clears the ground: the claim
    holds where these are negative."""
    g = np.asarray(gamma1, dtype=float)
    order = np.argsort(-g)                       # |gamma1| increasing
    g = g[order][:, None]
    K = np.asarray(K_L, dtype=float)[None, :]
    ok = sk.ground_clearance_margin(g, K, eta1) > 0
    out = {}
    for name, fun in (("eq95", sk.total_range_report), ("exact", sk.total_range_exact)):
        xi = np.where(ok, fun(g, K, eta1), np.nan)
        out[f"max_step_in_abs_gamma1_{name}"] = float(np.nanmax(np.diff(xi, axis=0)))
        out[f"max_step_in_K_L_{name}"] = float(np.nanmax(np.diff(xi, axis=1)))
    return out


def range_peak_entrance_angle(K_L: float, eta1: float) -> float:
    """The |gamma1| (radians) at which the exact total range (Eq. 93) is largest, for scalar
    K_L, eta1.  Below it the range falls again as the entry gets shallower (the path then runs
    ever closer to the entry density, phi = K_L sigma1 / sin^2 gamma1 is no longer small), so
    "the range decreases as |gamma1| increases" holds only above this angle (E32)."""
    from scipy.optimize import minimize_scalar

    s = float(sk.entry_lift(K_L, eta1))
    hi = min(1.5, 200.0 * np.sqrt(s))
    res = minimize_scalar(lambda a: -float(sk.total_range_exact(-a, K_L, eta1)),
                          bounds=(1e-3 * np.sqrt(s), hi), method="bounded",
                          options={"xatol": 1e-12})
    return float(res.x)


def claim_skip_range(spec: Spec) -> Finding:
    fig = _fig_params(spec, 24)
    eta1, K_L = fig.params.eta1, np.array(sorted(fig.family))
    trends = range_trends(_gamma1_grid(fig), np.geomspace(K_L[0], K_L[-1], 41), eta1)
    peaks = [np.degrees(range_peak_entrance_angle(K, eta1)) for K in K_L]
    ok = all(v < 0 for v in trends.values())
    peak_text = ", ".join(f"{p:.2f} deg (K_L = {K:g})" for p, K in zip(peaks, K_L))
    return Finding(f"range falls along |gamma1| and K_L everywhere on Fig. 24 "
                   f"(largest step {max(trends.values()):.3g}); largest range at "
                   f"|gamma1| = {peak_text}",
                   CONDITIONAL if ok else FAILS,
                   f"for |gamma1| above the angle of largest range ({peak_text}); below it the "
                   "range falls again")


# --------------------------------------------------------------------------- skip-descending
def descending_branch(gamma1: ArrayLike, E: ArrayLike, s: float = 0.0) -> dict[str, float]:
    """"The point of maximum acceleration occurs during the descending portion of the flight
    trajectory": returns the largest gamma* (must be < 0, before the lowest point) and the
    smallest gamma* - gamma1 (must be > 0, after the entry) over the grid (Eq. 99)."""
    g = np.asarray(gamma1, dtype=float)[:, None]
    gs = sk.max_acceleration_inclination(g, np.asarray(E, dtype=float)[None, :], s)
    return {"max_gamma_star": float(np.max(gs)),
            "min_gamma_star_minus_gamma1": float(np.min(gs - g))}


def claim_descending_branch(spec: Spec) -> Finding:
    fig = _fig_params(spec, 25)
    out = descending_branch(_gamma1_grid(fig), np.array(fig.family))
    ok = out["max_gamma_star"] < 0 and out["min_gamma_star_minus_gamma1"] > 0
    return Finding(f"gamma* between gamma1 and 0 everywhere (max gamma* = "
                   f"{np.degrees(out['max_gamma_star']):.2g} deg)", HOLDS if ok else FAILS,
                   "Fig. 25's families and range")


# --------------------------------------------------------------------------- skip-trends
def acceleration_trends(gamma1: ArrayLike, E: ArrayLike) -> dict[str, float]:
    """"The maximum normal acceleration increases with the lift to drag ratio, the maximum
    tangential deceleration decreases" (Sec. 5.4 and Conclusions).  Over the grid of
    ``gamma1`` (radians) and increasing ``E`` returns the smallest relative step of
    alpha_n,max and the largest relative step of alpha_t,max from one E to the next (report's
    normalisation, s = 0; Eqs. 98-99, E24-E25): the claim holds where the first is positive and
    the second negative."""
    g = np.asarray(gamma1, dtype=float)[:, None]
    E = np.asarray(E, dtype=float)[None, :]
    an = sk.max_normal_acceleration(g, E)
    at = sk.tangential_from_normal(an, E)
    return {"min_rel_step_alpha_n_max": float(np.min(np.diff(an, axis=1) / an[:, :-1])),
            "max_rel_step_alpha_t_max": float(np.max(np.diff(at, axis=1) / at[:, :-1]))}


def claim_acceleration_trends(spec: Spec) -> Finding:
    fig = _fig_params(spec, 26)
    E = np.geomspace(min(fig.family), max(fig.family), 50)
    out = acceleration_trends(_gamma1_grid(fig), E)
    ok = out["min_rel_step_alpha_n_max"] > 0 and out["max_rel_step_alpha_t_max"] < 0
    return Finding(f"smallest step of alpha_n,max in E: {out['min_rel_step_alpha_n_max']:+.2g}; "
                   f"largest step of alpha_t,max: {out['max_rel_step_alpha_t_max']:+.2g}",
                   HOLDS if ok else FAILS,
                   f"E from {E[0]:g} to {E[-1]:g}, Figs. 26-27 range of gamma1")


# --------------------------------------------------------------------------- skip-optimal-E
def claim_optimal_E(spec: Spec) -> Finding:
    E20, a20 = sk.optimal_lift_to_drag(np.radians(-20.0))
    others = {g: sk.optimal_lift_to_drag(np.radians(-g))[0] for g in (10, 30, 40)}
    ok = 0.8 <= E20 <= 1.25
    return Finding(f"E_opt = {E20:.3f} at 20 deg (alpha_max/u1^2 = {a20:.4f}); "
                   + ", ".join(f"{v:.2f} at {g} deg" for g, v in others.items()),
                   HOLDS if ok else FAILS, "about one at 20 deg only; the optimum E falls as the "
                                           "entry steepens")


# --------------------------------------------------------------------------- skip-20-30g
def acceleration_in_g(alpha_over_u1sq: ArrayLike, V1_ft_s: float, const: Mapping[str, float]
                      ) -> np.ndarray:
    """An acceleration in g from its value over u1^2: alpha is already in g (Eq. 96) and
    u1 = V1 / sqrt(lambda g), so alpha = (alpha/u1^2) V1^2 / (lambda g)."""
    return np.asarray(alpha_over_u1sq) * (V1_ft_s / reference_speed_sec5(const)) ** 2


def twenty_to_thirty_g_band(V1_ft_s: float, E: float, const: Mapping[str, float],
                            band: tuple[float, float] = (20.0, 30.0),
                            gamma1_max_deg: float = 40.0, s: float = 0.0) -> dict[str, Any]:
    """"Accelerations in the order of 20-30 g are not impossible during the skipping phase."

    For entry speed ``V1_ft_s`` and lift-to-drag ratio ``E`` (scalars), the total acceleration
    alpha_max (g; Eqs. 98-99 with E24-E25) grows monotonically with |gamma1|; returns the
    |gamma1| interval (deg) in which it lies in ``band`` (NaN ends where the band is not reached
    within ``gamma1_max_deg``) and the value at the steepest entry.  ``const``: the spec's
    constants (lambda_ft, g_ft_s2); ``s`` = K_L sigma1 (0: the report's normalisation)."""
    from ..solver.numerics import bisect

    def alpha_g(abs_deg: ArrayLike) -> np.ndarray:
        return acceleration_in_g(sk.total_acceleration_max(-np.radians(abs_deg), E, s),
                                 V1_ft_s, const)

    def crossing(level: float) -> float:
        return float(bisect(lambda d: alpha_g(d) - level, 1e-9, gamma1_max_deg))

    top = float(alpha_g(gamma1_max_deg))
    ends = [np.nan if top < level else crossing(level) for level in band]
    return {"abs_gamma1_deg_at_band": tuple(ends), "alpha_g_at_max_angle": top}


def claim_twenty_to_thirty_g(spec: Spec) -> Finding:
    parts, reached = [], False
    for V in _check_inputs(spec, 28).entry_speeds_ft_s:
        out = twenty_to_thirty_g_band(V, 1.0, spec.constants)
        lo, hi = out["abs_gamma1_deg_at_band"]
        reached |= lo == lo
        parts.append(f"V1 = {V:,.0f} ft/s: 20-30 g for |gamma1| = {lo:.1f}-{hi:.1f} deg "
                     f"({out['alpha_g_at_max_angle']:.0f} g at 40 deg)")
    return Finding("; ".join(parts), HOLDS if reached else FAILS,
                   "E = 1, report's normalisation (K_L sigma1 dropped), gravity neglected")


CLAIMS = [
    Claim("skip-distance", "5.4", "the relatively short distance covered in the skipping phase "
          "(order of magnitude: 10^2 miles)", claim_skip_distance),
    Claim("skip-range", "5.4", "the range flown during the skipping phase decreases as the lift "
          "factor and the modulus of the entrance angle increase", claim_skip_range),
    Claim("skip-descending", "5.4", "the point of maximum acceleration occurs during the "
          "descending portion of the flight trajectory", claim_descending_branch),
    Claim("skip-trends", "5.4", "the maximum normal acceleration increases with the lift to drag "
          "ratio, the maximum tangential acceleration decreases", claim_acceleration_trends),
    Claim("skip-optimal-E", "5.4", "for an entrance angle of twenty degrees, this minimum [of the "
          "maximum total acceleration] occurs for a lift to drag ratio of about one",
          claim_optimal_E),
    Claim("skip-20-30g", "5.4", "accelerations in the order of 20-30 g are not impossible during "
          "the skipping phase", claim_twenty_to_thirty_g),
]
