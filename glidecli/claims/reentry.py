"""The claims of Sec. 5.3 (ballistic re-entry): each claim's analysis, numbers and verdict together."""
from __future__ import annotations

import math

from . import CONDITIONAL, FAILS, HOLDS, Claim, Finding, fig_params as _fig_params

# --------------------------------------------------------------------------- Sec. 5.3
ENTRY_ETA1_200KFT = 200000.0   # ft: the report's "initial altitudes in the order of 200,000 ft"


def claim_entry_C(spec):
    import numpy as np

    from ..solver import reentry as rs

    lam, g = spec.constants["lambda_ft"], spec.constants["g_ft_s2"]
    eta1 = ENTRY_ETA1_200KFT / lam
    V, R = rs.claim_entry_speed(np.array([100.0, 300.0]), eta1, 10.0, lam, g)
    return Finding(f"C = 100: V1 = {V[0]:,.0f} ft/s (minimum-energy range ~{R[0]:,.0f} nmi); "
                   f"C = 300: V1 = {V[1]:,.0f} ft/s (~{R[1]:,.0f} nmi)", CONDITIONAL,
                   "as an order of magnitude (entry at 200,000 ft, K_B = 10; the 1,500 and 5,500 nmi "
                   "missiles of the time correspond to C = 166 and 383)")


def claim_alpha_over_C(spec):
    from ..solver import reentry as rs

    frac, m100, m300 = rs.claim_alpha_over_C_independent()
    return Finding(f"alpha/C for C = 100 and 300 differ by at most {frac:.1%} of the peak; "
                   f"alpha_max/C = {m100:.4f} and {m300:.4f}", HOLDS if frac < 0.05 else FAILS,
                   "over Fig. 16's range of pi")


def claim_light_body_pi(spec):
    from ..solver import reentry as rs

    r100, r300 = rs.claim_light_body_distribution(100.0), rs.claim_light_body_distribution(300.0)
    return Finding(f"on the plotted axes, deviation <= {r100['velocity_abs']:.3f} (velocity) and "
                   f"{r100['decel_abs']:.3f} (alpha/C) for C = 100; relative deceleration error at "
                   f"pi = 0.2: {r100['decel_rel_at_pi_min']:.1%} (C = 100), "
                   f"{r300['decel_rel_at_pi_min']:.1%} (C = 300)", CONDITIONAL,
                   f"graphically only: within 5% (relative) only up to pi = "
                   f"{r300['pi_within_tol']:.1f} for C = 300; at pi = 10 the velocity is off by "
                   f"{r100['velocity_rel']:.0%} (the light body stops, the heavy one falls at "
                   "terminal speed)")


def claim_light_body_K_B(spec):
    from ..solver import reentry as rs

    fig = _fig_params(spec, 19)
    devs = {C: rs.claim_light_body_envelope(C)[0] for C in fig.family}
    text = ", ".join(f"{d:.1%} (C = {C:g})" for C, d in devs.items())
    ok_C = [C for C, d in devs.items() if d < 0.1]
    return Finding(f"largest deviation for K_B >= 0.2 (at K_B = 0.2): {text}",
                   CONDITIONAL if ok_C else FAILS,
                   f"within 10% only for C >= {min(ok_C):g}" if ok_C else "")


def claim_velocity_loss(spec):
    from ..solver import reentry as rs

    loss = float(rs.claim_velocity_loss(0.1))
    return Finding(f"velocity loss at sea level for K_B = 0.1: {loss:.2%} (light body, Eq. 81)",
                   HOLDS if loss < 0.05 else FAILS, "the loss grows with K_B: below 5% for all K_B < 0.1")


def claim_variable_geometry(spec):
    import math

    from ..solver import reentry as rs

    K_B1, C, out = 10.0, 100.0, []
    for h_ft in (ENTRY_ETA1_200KFT, 12 * spec.constants["lambda_ft"]):
        eta1 = h_ft / spec.constants["lambda_ft"]
        u1 = math.sqrt(2.0 * float(rs.entry_energy(C, K_B1 * math.exp(-eta1))))
        r, rule, _ = rs.claim_variable_geometry(0.4, K_B1, u1, eta1)
        x_max, _ = rs.variable_geometry_rule_validity(K_B1, u1, eta1)
        out.append((h_ft, r, x_max))
    ok = all(abs(r / 0.6 - 1) < 0.1 for _, r, _ in out)
    return Finding("; ".join(f"r = {r:.3f} at entry {h:,.0f} ft" for h, r, _ in out),
                   CONDITIONAL if ok else FAILS,
                   f"K_B1 = 10, C = 100; r ~ 1 - x holds within 5% only for x <= "
                   + " / ".join(f"{x:.2f}" for _, _, x in out)
                   + " (while the transformed entry pi1 stays below ~0.1); at x = 0.9, r > 5")


CLAIMS = [
    Claim("reentry-C", "5.3", "typical values are C = 100 for intermediate range missiles and "
          "C = 300 for long range missiles", claim_entry_C),
    Claim("alpha-over-C", "5.3", "the function alpha/C ... is roughly independent of C in the range "
          "of values of the constant which are characteristic of intermediate range and long range "
          "missiles", claim_alpha_over_C),
    Claim("light-body-pi", "5.3.1", "for values of pi > 0.2, the light body approximation is "
          "sufficiently precise in the prediction of both the velocity distribution and the "
          "acceleration distribution", claim_light_body_pi),
    Claim("light-body-K_B", "5.3.1", "concerning the largest deceleration occurring in flight, ... "
          "the light-body approximation is also sufficiently precise, provided the ballistic factor "
          "exceeds 0.2", claim_light_body_K_B),
    Claim("velocity-loss", "5.3.1", "values of K_B < 0.1 yield re-entry paths characterized by "
          "velocity drops of less than 5% of the initial velocity", claim_velocity_loss),
    Claim("variable-geometry", "5.3.2", "the maximum deceleration occurring in a variable geometry "
          "missile such that x = 0.4, is about 60% of the maximum deceleration occurring in a "
          "constant geometry missile", claim_variable_geometry),
]
