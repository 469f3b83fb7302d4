"""The claims of Sec. 5.4 (skipping paths): each claim's analysis, numbers and verdict together."""
from __future__ import annotations

import math

from . import CONDITIONAL, FAILS, HOLDS, Claim, Finding, fig_params as _fig_params

# --------------------------------------------------------------------------- Sec. 5.4
def _gamma1_grid(fig):
    import numpy as np

    g = fig.grid["gamma1_deg"]
    return np.radians(np.linspace(g.start, g.stop, g.n))


def claim_skip_range(spec):
    import numpy as np

    from ..solver import skip as sk

    fig = _fig_params(spec, 24)
    eta1, K_L = fig.params["eta1"], np.array(sorted(fig.family))
    trends = sk.claim_range_trends(_gamma1_grid(fig), np.geomspace(K_L[0], K_L[-1], 41), eta1)
    peaks = [np.degrees(sk.range_peak_entrance_angle(K, eta1)) for K in K_L]
    ok = all(v < 0 for v in trends.values())
    peak_text = ", ".join(f"{p:.2f} deg (K_L = {K:g})" for p, K in zip(peaks, K_L))
    return Finding(f"range falls along |gamma1| and K_L everywhere on Fig. 24 "
                   f"(largest step {max(trends.values()):.3g}); largest range at |gamma1| = {peak_text}",
                   CONDITIONAL if ok else FAILS,
                   f"for |gamma1| above the angle of largest range ({peak_text}); below it the "
                   "range falls again")


def claim_skip_distance(spec):
    import numpy as np

    from ..solver import skip as sk

    fig = _fig_params(spec, 22)
    g1 = np.radians(np.array(sorted(fig.family)))
    miles = sk.skip_distance_miles(g1, fig.params["K_L"], fig.params["eta1"],
                                   spec.constants["lambda_ft"])
    ok = bool(np.all((miles > 30) & (miles < 3000)))
    return Finding(", ".join(f"{m:.0f} mi at {np.degrees(g):g} deg" for g, m in zip(g1, miles)),
                   HOLDS if ok else FAILS, f"Fig. 22 paths (K_L = {fig.params['K_L']:g}, eta1 = "
                                           f"{fig.params['eta1']:g}), exact Eq. (93)")


def claim_acceleration_trends(spec):
    import numpy as np

    from ..solver import skip as sk

    fig = _fig_params(spec, 26)
    E = np.geomspace(min(fig.family), max(fig.family), 50)
    out = sk.claim_acceleration_trends(_gamma1_grid(fig), E)
    ok = out["min_rel_step_alpha_n_max"] > 0 and out["max_rel_step_alpha_t_max"] < 0
    return Finding(f"smallest step of alpha_n,max in E: {out['min_rel_step_alpha_n_max']:+.2g}; "
                   f"largest step of alpha_t,max: {out['max_rel_step_alpha_t_max']:+.2g}",
                   HOLDS if ok else FAILS, f"E from {E[0]:g} to {E[-1]:g}, Figs. 26-27 range of gamma1")


def claim_optimal_E(spec):
    import numpy as np

    from ..solver import skip as sk

    E20, a20 = sk.optimal_lift_to_drag(np.radians(-20.0))
    others = {g: sk.optimal_lift_to_drag(np.radians(-g))[0] for g in (10, 30, 40)}
    ok = 0.8 <= E20 <= 1.25
    return Finding(f"E_opt = {E20:.3f} at 20 deg (alpha_max/u1^2 = {a20:.4f}); "
                   + ", ".join(f"{v:.2f} at {g} deg" for g, v in others.items()),
                   HOLDS if ok else FAILS, "about one at 20 deg only; the optimum E falls as the "
                                           "entry steepens")


def claim_twenty_to_thirty_g(spec):
    from ..solver import skip as sk

    fig = _fig_params(spec, 28)
    lam, g = spec.constants["lambda_ft"], spec.constants["g_ft_s2"]
    parts, reached = [], False
    for V in fig.validation["entry_speeds_ft_s"]:
        out = sk.claim_twenty_to_thirty_g(V, 1.0, lam, g)
        lo, hi = out["abs_gamma1_deg_at_band"]
        reached |= lo == lo
        parts.append(f"V1 = {V:,.0f} ft/s: 20-30 g for |gamma1| = {lo:.1f}-{hi:.1f} deg "
                     f"({out['alpha_g_at_max_angle']:.0f} g at 40 deg)")
    return Finding("; ".join(parts), HOLDS if reached else FAILS,
                   "E = 1, report's normalisation (K_L sigma1 dropped), gravity neglected")


def claim_descending_branch(spec):
    import numpy as np

    from ..solver import skip as sk

    fig = _fig_params(spec, 25)
    out = sk.claim_descending_branch(_gamma1_grid(fig), np.array(fig.family))
    ok = out["max_gamma_star"] < 0 and out["min_gamma_star_minus_gamma1"] > 0
    return Finding(f"gamma* between gamma1 and 0 everywhere (max gamma* = "
                   f"{np.degrees(out['max_gamma_star']):.2g} deg)", HOLDS if ok else FAILS,
                   "Fig. 25's families and range")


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
          "maximum total acceleration] occurs for a lift to drag ratio of about one", claim_optimal_E),
    Claim("skip-20-30g", "5.4", "accelerations in the order of 20-30 g are not impossible during "
          "the skipping phase", claim_twenty_to_thirty_g),
]
