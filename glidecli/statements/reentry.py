"""The claims of Sec. 5.3 (ballistic re-entry): each claim's analysis, numbers and verdict together.

The analyses use the closed forms of :mod:`glidecli.solver.reentry` (nondimensional); the
conversions to ft/s and nautical miles are made here, with :mod:`glidecli.units`.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..solver import reentry as rs
from ..units import EARTH_RADIUS_FT, FT_PER_NMI, reference_speed_sec5, relative_deviation
from . import CONDITIONAL, FAILS, HOLDS, Claim, Finding
from . import fig_params as _fig_params

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from ..spec import Constants, Spec

ENTRY_ETA1_200KFT = 200000.0   # ft: the report's "initial altitudes in the order of 200,000 ft"


# --------------------------------------------------------------------------- reentry-C
def entry_speed_and_range(C: ArrayLike, eta1: ArrayLike, K_B: ArrayLike, const: Constants
                          ) -> tuple[np.ndarray, np.ndarray]:
    """"Typical values are C = 100 for intermediate range missiles and C = 300 for long range
    missiles" (after Eq. 68).  The entry speed V1 (ft/s) that a constant C means at entry
    altitude eta1 for ballistic factor K_B (exact relation, Eq. 66 at pi1), and, to put a range
    on it, the minimum-energy ballistic range over a spherical, airless Earth for a burnout at
    that speed: sin(Phi/2) = nu / (2 - nu), nu = V^2 / (g R).  ``const``: the spec's constants
    (lambda_ft, g_ft_s2).  Returns (V1_ft_s, range_nmi); the range is NaN from nu = 1 up
    (circular speed: no ballistic range exists)."""
    pi1 = np.asarray(K_B, dtype=float) * np.exp(-np.asarray(eta1, dtype=float))
    V1 = np.sqrt(2.0 * rs.entry_energy(C, pi1)) * reference_speed_sec5(const)
    nu = V1**2 / (const.g_ft_s2 * EARTH_RADIUS_FT)
    ok = nu < 1.0
    phi = 2.0 * np.arcsin(np.where(ok, nu, 0.0) / (2.0 - np.where(ok, nu, 0.0)))
    return V1, np.where(ok, phi * EARTH_RADIUS_FT / FT_PER_NMI, np.nan)


def claim_entry_C(spec: Spec) -> Finding:
    eta1 = ENTRY_ETA1_200KFT / spec.constants.lambda_ft
    V, R = entry_speed_and_range(np.array([100.0, 300.0]), eta1, 10.0, spec.constants)
    return Finding(f"C = 100: V1 = {V[0]:,.0f} ft/s (minimum-energy range ~{R[0]:,.0f} nmi); "
                   f"C = 300: V1 = {V[1]:,.0f} ft/s (~{R[1]:,.0f} nmi)", CONDITIONAL,
                   "as an order of magnitude (entry at 200,000 ft, K_B = 10; the 1,500 and "
                   "5,500 nmi missiles of the time correspond to C = 166 and 383)")


# --------------------------------------------------------------------------- alpha-over-C
def alpha_over_C_spread(C_a: float = 100.0, C_b: float = 300.0,
                        pi_range: tuple[float, float] = (1e-3, 10.0), n: int = 4001
                        ) -> tuple[float, float, float]:
    """"alpha/C ... is roughly independent of C" (Fig. 16, C = 100 and 300): the largest
    difference of alpha/C (Eq. 73) between the two over the pi range of Fig. 16, as a fraction
    of the peak 1/e, and the two maxima alpha_max/C (Eq. 75).  Returns
    (max_diff_over_peak, alpha_max_over_C_a, alpha_max_over_C_b)."""
    lo, hi = pi_range
    pi = np.geomspace(lo, hi, n)
    diff = np.max(np.abs(rs.deceleration(pi, C_a) / C_a - rs.deceleration(pi, C_b) / C_b))
    return (float(diff * np.e), float(rs.deceleration_max(C_a) / C_a),
            float(rs.deceleration_max(C_b) / C_b))


def claim_alpha_over_C(spec: Spec) -> Finding:
    frac, m100, m300 = alpha_over_C_spread()
    return Finding(f"alpha/C for C = 100 and 300 differ by at most {frac:.1%} of the peak; "
                   f"alpha_max/C = {m100:.4f} and {m300:.4f}", HOLDS if frac < 0.05 else FAILS,
                   "over Fig. 16's range of pi")


# --------------------------------------------------------------------------- light-body-pi
def light_body_distribution_error(C: float, pi_min: float = 0.2, pi_max: float = 10.0,
                                  tol: float = 0.05, n: int = 4001) -> dict[str, float]:
    """"for values of pi > 0.2, the light body approximation is sufficiently precise in the
    prediction of both the velocity distribution and the acceleration distribution" (Sec. 5.3.1,
    E36): over pi_min <= pi <= pi_max, the largest deviation of Eq. (80) from Eq. (69) and of
    Eq. (82) from Eq. (73): relative, and absolute on the figures' normalised axes
    (u/sqrt(2C), alpha/C); and the largest pi up to which both relative deviations stay below
    ``tol``.  Returns a dict."""
    pi = np.geomspace(pi_min, pi_max, n)
    u, ul = rs.velocity_ratio(pi, C), rs.light_velocity_ratio(pi)
    a, al = rs.deceleration(pi, C) / C, rs.light_deceleration_ratio(pi)
    rel_u, rel_a = relative_deviation(ul, u), relative_deviation(al, a)
    bad = (rel_u > tol) | (rel_a > tol)
    first_bad = pi[np.argmax(bad)] if bad.any() else np.inf
    ok = pi < first_bad
    return {"velocity_rel": float(rel_u.max()), "velocity_abs": float(np.abs(ul - u).max()),
            "decel_rel": float(rel_a.max()), "decel_abs": float(np.abs(al - a).max()),
            "velocity_rel_at_pi_min": float(rel_u[0]), "decel_rel_at_pi_min": float(rel_a[0]),
            "pi_within_tol": float(pi[ok][-1]) if ok.any() else math.nan}


def claim_light_body_pi(spec: Spec) -> Finding:
    r100, r300 = light_body_distribution_error(100.0), light_body_distribution_error(300.0)
    return Finding(f"on the plotted axes, deviation <= {r100['velocity_abs']:.3f} (velocity) and "
                   f"{r100['decel_abs']:.3f} (alpha/C) for C = 100; relative deceleration error at "
                   f"pi = 0.2: {r100['decel_rel_at_pi_min']:.1%} (C = 100), "
                   f"{r300['decel_rel_at_pi_min']:.1%} (C = 300)", CONDITIONAL,
                   f"graphically only: within 5% (relative) only up to pi = "
                   f"{r300['pi_within_tol']:.1f} for C = 300; at pi = 10 the velocity is off by "
                   f"{r100['velocity_rel']:.0%} (the light body stops, the heavy one falls at "
                   "terminal speed)")


# --------------------------------------------------------------------------- light-body-K_B
def light_body_envelope_error(C: float, K_B_min: float = 0.2, K_B_max: float = 50.0,
                              n: int = 4001) -> tuple[float, float]:
    """"the light-body approximation is also sufficiently precise [for the largest deceleration,
    Fig. 19], provided the ballistic factor exceeds 0.2" (E36): the largest relative deviation
    of Eqs. (84)-(85) from the heavy-body envelope (Eqs. 74-77) for K_B in [K_B_min, K_B_max]
    (it is largest at K_B_min).  Returns (max_rel_dev, K_B_at_max)."""
    K_B = np.geomspace(K_B_min, K_B_max, n)
    heavy = rs.largest_deceleration(C, K_B)[0]
    dev = relative_deviation(C * rs.light_largest_deceleration_ratio(K_B), heavy)
    return float(dev.max()), float(K_B[np.argmax(dev)])


def claim_light_body_K_B(spec: Spec) -> Finding:
    fig = _fig_params(spec, 19)
    devs = {C: light_body_envelope_error(C)[0] for C in fig.family}
    text = ", ".join(f"{d:.1%} (C = {C:g})" for C, d in devs.items())
    ok_C = [C for C, d in devs.items() if d < 0.1]
    return Finding(f"largest deviation for K_B >= 0.2 (at K_B = 0.2): {text}",
                   CONDITIONAL if ok_C else FAILS,
                   f"within 10% only for C >= {min(ok_C):g}" if ok_C else "")


# --------------------------------------------------------------------------- velocity-loss
def sea_level_velocity_loss(K_B: ArrayLike) -> np.ndarray:
    """"values of K_B < 0.1 yield re-entry paths characterized by velocity drops of less than 5%
    of the initial velocity" (Fig. 20): the light-body velocity loss at sea level, where it is
    largest, 1 - exp(-K_B/2) (Eq. 81 at eta = 0)."""
    return 1.0 - rs.light_velocity_ratio_altitude(0.0, K_B)


def claim_velocity_loss(spec: Spec) -> Finding:
    loss = float(sea_level_velocity_loss(0.1))
    return Finding(f"velocity loss at sea level for K_B = 0.1: {loss:.2%} (light body, Eq. 81)",
                   HOLDS if loss < 0.05 else FAILS,
                   "the loss grows with K_B: below 5% for all K_B < 0.1")


# --------------------------------------------------------------------------- variable-geometry
def variable_geometry_rule(x: float, K_B1: float, u1: float, eta1: float
                           ) -> tuple[float, float, float]:
    """"the maximum deceleration occurring in a variable geometry missile such that x = 0.4 is
    about 60% of [that of] a constant geometry missile" (r ~ 1 - x, Sec. 5.3.2, E35): the exact
    ratio, the rule, and the transformed entry pi1 = K_B1 sigma1^(1-x)/(1-x) on whose
    smallness the rule depends.  Returns (r, 1 - x, pi1)."""
    pi1, _ = rs.variable_geometry_coordinates(math.exp(-eta1), u1, K_B1, x)
    return float(rs.deceleration_ratio(x, K_B1, u1, eta1)), 1.0 - x, float(pi1)


def variable_geometry_rule_validity(K_B1: float, u1: float, eta1: float, tol: float = 0.05,
                                    n: int = 181) -> tuple[float, float]:
    """The range of validity of r ~ 1 - x for one entry state (E35): the largest x (scanning
    0 < x <= 0.9) up to which |r/(1 - x) - 1| <= tol, and the transformed entry pi1 there.
    Returns (x_max, pi1_at_x_max)."""
    xs = np.linspace(0.005, 0.9, n)
    ok = np.array([abs(rs.deceleration_ratio(x, K_B1, u1, eta1) / (1.0 - x) - 1.0) <= tol
                   for x in xs])
    last = int(np.argmin(ok)) - 1 if not ok.all() else n - 1
    if last < 0:
        return math.nan, math.nan
    x = float(xs[last])
    return x, float(rs.variable_geometry_coordinates(math.exp(-eta1), u1, K_B1, x)[0])


def claim_variable_geometry(spec: Spec) -> Finding:
    K_B1, C = 10.0, 100.0
    out: list[tuple[float, float, float]] = []
    for h_ft in (ENTRY_ETA1_200KFT, 12 * spec.constants.lambda_ft):
        eta1 = h_ft / spec.constants.lambda_ft
        u1 = math.sqrt(2.0 * float(rs.entry_energy(C, K_B1 * math.exp(-eta1))))
        r, rule, _ = variable_geometry_rule(0.4, K_B1, u1, eta1)
        x_max, _ = variable_geometry_rule_validity(K_B1, u1, eta1)
        out.append((h_ft, r, x_max))
    ok = all(abs(r / 0.6 - 1) < 0.1 for _, r, _ in out)
    return Finding("; ".join(f"r = {r:.3f} at entry {h:,.0f} ft" for h, r, _ in out),
                   CONDITIONAL if ok else FAILS,
                   "K_B1 = 10, C = 100; r ~ 1 - x holds within 5% only for x <= "
                   + " / ".join(f"{x:.2f}" for _, _, x in out)
                   + " (while the transformed entry pi1 stays below ~0.1); at x = 0.9, r > 5")


CLAIMS = [
    Claim("reentry-C", "5.3", "typical values are C = 100 for intermediate range missiles and "
          "C = 300 for long range missiles", claim_entry_C),
    Claim("alpha-over-C", "5.3", "the function alpha/C ... is roughly independent of C in the "
          "range of values of the constant which are characteristic of intermediate range and "
          "long range missiles", claim_alpha_over_C),
    Claim("light-body-pi", "5.3.1", "for values of pi > 0.2, the light body approximation is "
          "sufficiently precise in the prediction of both the velocity distribution and the "
          "acceleration distribution", claim_light_body_pi),
    Claim("light-body-K_B", "5.3.1", "concerning the largest deceleration occurring in flight, "
          "... the light-body approximation is also sufficiently precise, provided the ballistic "
          "factor exceeds 0.2", claim_light_body_K_B),
    Claim("velocity-loss", "5.3.1", "values of K_B < 0.1 yield re-entry paths characterized by "
          "velocity drops of less than 5% of the initial velocity", claim_velocity_loss),
    Claim("variable-geometry", "5.3.2", "the maximum deceleration occurring in a variable geometry "
          "missile such that x = 0.4, is about 60% of the maximum deceleration occurring in a "
          "constant geometry missile", claim_variable_geometry),
]
