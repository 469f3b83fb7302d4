"""``glidecli claims``: every quantitative statement of the report, computed and judged.

The list of claims lives here and only here.  Each claim quotes the report, computes the
numbers behind it with tested functions of the solver (taking the figure parameters from the
spec), and gives a verdict: holds, holds with a stated condition, or does not hold.
"""
from __future__ import annotations

import math

from dataclasses import dataclass

HOLDS, CONDITIONAL, FAILS = "holds", "holds with a condition", "does not hold"


@dataclass(frozen=True)
class Finding:
    computed: str
    verdict: str
    condition: str = ""


@dataclass(frozen=True)
class Claim:
    key: str
    section: str
    statement: str          # the report's words
    evaluate: object        # (spec) -> Finding


def _fig_params(spec, number):
    from .pipeline import prepared

    return prepared(spec, number)[0]


# --------------------------------------------------------------------------- Sec. 4.4
def jet_transport_distances(spec):
    """The distance of the Fig. 6 deceleration at sea level and at 30,000 ft (statute miles)."""
    import numpy as np

    from .solver.atmosphere import density_slug_ft3
    from .solver.homogeneous import level_deceleration

    p, g = _fig_params(spec, 6).params, spec.constants["g_ft_s2"]
    X, _ = level_deceleration(p["V1_ft_s"], p["V2_ft_s"], density_slug_ft3(np.array([0.0, 30000.0])),
                              p["wing_loading_lb_ft2"], p["CD0"], p["K"], g)
    return X / 5280.0


def claim_jet_15_24(spec):
    X0, X30 = jet_transport_distances(spec)
    ok = abs(X0 / 15 - 1) < 0.05 and abs(X30 / 24 - 1) < 0.05
    return Finding(f"{X0:.2f} mi at sea level, {X30:.2f} mi at 30,000 ft",
                   HOLDS if ok else FAILS, "within 5% of the quoted values" if ok else "")


def jet_transport_turnover(spec):
    """Altitudes (ft) at which the Fig. 6 distance and time stop increasing (dense scan)."""
    import numpy as np

    from .solver.atmosphere import density_slug_ft3
    from .solver.homogeneous import level_deceleration

    p, g = _fig_params(spec, 6).params, spec.constants["g_ft_s2"]
    h = np.linspace(0.0, 65000.0, 65001)
    X, t = level_deceleration(p["V1_ft_s"], p["V2_ft_s"], density_slug_ft3(h),
                              p["wing_loading_lb_ft2"], p["CD0"], p["K"], g)
    return float(h[np.argmax(X)]), float(h[np.argmax(t)])


def claim_jet_increase(spec):
    hX, ht = jet_transport_turnover(spec)
    return Finding(f"distance peaks at {hX:,.0f} ft, time at {ht:,.0f} ft",
                   CONDITIONAL, f"both increase only below {min(hX, ht):,.0f} ft; Fig. 6 runs to "
                                f"40,000 ft, where both have started to fall")


# --------------------------------------------------------------------------- Secs. 5.1-5.2
def claim_sounding(K_D, target):
    """The peak as a fraction of the vacuum peak, for Fig. 10 (eta1 = 0, u1 up to its grid end)."""
    def evaluate(spec):
        from .solver.sounding import fraction_band, vacuum_fraction

        fig = _fig_params(spec, 10)
        u_top = fig.grid["u1"].stop
        lo, hi = fraction_band(K_D, target, 0.05, u_top)
        f_top = float(vacuum_fraction(u_top, K_D))
        f_2 = float(vacuum_fraction(2.0, K_D))
        computed = f"{f_top:.1%} at u1 = {u_top:g}, {f_2:.1%} at u1 = 2"
        if lo != lo:       # NaN: the band is empty
            return Finding(computed, FAILS, f"never within {target:.0%} +- 5 points on Fig. 10")
        return Finding(computed, CONDITIONAL,
                       f"within {target:.0%} +- 5 points only for u1 >= {lo:.2f} (Fig. 10 runs "
                       f"from 0); the fraction tends to exp(-2 K_D) = {math.exp(-2 * K_D):.1%}")
    return evaluate


def claim_flattest_descent(spec):
    from .solver.shallow import flattest_and_slowest_descent

    p = _fig_params(spec, 6).params
    d = flattest_and_slowest_descent(p["CD0"], p["K"])
    return Finding(f"C_L = {d['CL_flattest']:.3f} (flattest) vs {d['CL_slowest']:.3f} (slowest); "
                   f"speed ratio {d['speed_ratio']:.3f} = 3^(1/4)", HOLDS,
                   f"parabolic polar of Fig. 6 (C_D0 = {p['CD0']:g}, K = {p['K']:g})")


# --------------------------------------------------------------------------- Sec. 5.3
ENTRY_ETA1_200KFT = 200000.0   # ft: the report's "initial altitudes in the order of 200,000 ft"


def claim_entry_C(spec):
    import numpy as np

    from .solver import reentry as rs

    lam, g = spec.constants["lambda_ft"], spec.constants["g_ft_s2"]
    eta1 = ENTRY_ETA1_200KFT / lam
    V, R = rs.claim_entry_speed(np.array([100.0, 300.0]), eta1, 10.0, lam, g)
    return Finding(f"C = 100: V1 = {V[0]:,.0f} ft/s (minimum-energy range ~{R[0]:,.0f} nmi); "
                   f"C = 300: V1 = {V[1]:,.0f} ft/s (~{R[1]:,.0f} nmi)", CONDITIONAL,
                   "as an order of magnitude (entry at 200,000 ft, K_B = 10; the 1,500 and 5,500 nmi "
                   "missiles of the time correspond to C = 166 and 383)")


def claim_alpha_over_C(spec):
    from .solver import reentry as rs

    frac, m100, m300 = rs.claim_alpha_over_C_independent()
    return Finding(f"alpha/C for C = 100 and 300 differ by at most {frac:.1%} of the peak; "
                   f"alpha_max/C = {m100:.4f} and {m300:.4f}", HOLDS if frac < 0.05 else FAILS,
                   "over Fig. 16's range of pi")


def claim_light_body_pi(spec):
    from .solver import reentry as rs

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
    from .solver import reentry as rs

    fig = _fig_params(spec, 19)
    devs = {C: rs.claim_light_body_envelope(C)[0] for C in fig.family}
    text = ", ".join(f"{d:.1%} (C = {C:g})" for C, d in devs.items())
    ok_C = [C for C, d in devs.items() if d < 0.1]
    return Finding(f"largest deviation for K_B >= 0.2 (at K_B = 0.2): {text}",
                   CONDITIONAL if ok_C else FAILS,
                   f"within 10% only for C >= {min(ok_C):g}" if ok_C else "")


def claim_velocity_loss(spec):
    from .solver import reentry as rs

    loss = float(rs.claim_velocity_loss(0.1))
    return Finding(f"velocity loss at sea level for K_B = 0.1: {loss:.2%} (light body, Eq. 81)",
                   HOLDS if loss < 0.05 else FAILS, "the loss grows with K_B: below 5% for all K_B < 0.1")


def claim_variable_geometry(spec):
    import math

    from .solver import reentry as rs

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


# --------------------------------------------------------------------------- Sec. 5.4
def _gamma1_grid(fig):
    import numpy as np

    g = fig.grid["gamma1_deg"]
    return np.radians(np.linspace(g.start, g.stop, g.n))


def claim_skip_range(spec):
    import numpy as np

    from .solver import skip as sk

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

    from .solver import skip as sk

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

    from .solver import skip as sk

    fig = _fig_params(spec, 26)
    E = np.geomspace(min(fig.family), max(fig.family), 50)
    out = sk.claim_acceleration_trends(_gamma1_grid(fig), E)
    ok = out["min_rel_step_alpha_n_max"] > 0 and out["max_rel_step_alpha_t_max"] < 0
    return Finding(f"smallest step of alpha_n,max in E: {out['min_rel_step_alpha_n_max']:+.2g}; "
                   f"largest step of alpha_t,max: {out['max_rel_step_alpha_t_max']:+.2g}",
                   HOLDS if ok else FAILS, f"E from {E[0]:g} to {E[-1]:g}, Figs. 26-27 range of gamma1")


def claim_optimal_E(spec):
    import numpy as np

    from .solver import skip as sk

    E20, a20 = sk.optimal_lift_to_drag(np.radians(-20.0))
    others = {g: sk.optimal_lift_to_drag(np.radians(-g))[0] for g in (10, 30, 40)}
    ok = 0.8 <= E20 <= 1.25
    return Finding(f"E_opt = {E20:.3f} at 20 deg (alpha_max/u1^2 = {a20:.4f}); "
                   + ", ".join(f"{v:.2f} at {g} deg" for g, v in others.items()),
                   HOLDS if ok else FAILS, "about one at 20 deg only; the optimum E falls as the "
                                           "entry steepens")


def claim_twenty_to_thirty_g(spec):
    from .solver import skip as sk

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

    from .solver import skip as sk

    fig = _fig_params(spec, 25)
    out = sk.claim_descending_branch(_gamma1_grid(fig), np.array(fig.family))
    ok = out["max_gamma_star"] < 0 and out["min_gamma_star_minus_gamma1"] > 0
    return Finding(f"gamma* between gamma1 and 0 everywhere (max gamma* = "
                   f"{np.degrees(out['max_gamma_star']):.2g} deg)", HOLDS if ok else FAILS,
                   "Fig. 25's families and range")


CLAIMS = [
    Claim("jet-15-24", "4.4", "the distance covered by the aircraft while gliding is about 15 "
          "miles at sea level and about 24 miles at 30,000 ft", claim_jet_15_24),
    Claim("jet-increase", "4.4", "both the distance and the time increase with the altitude",
          claim_jet_increase),
    Claim("flattest-descent", "5.1.2", "the flattest descent requires a lower angle of attack, and "
          "consequently, a higher flight velocity than the slowest descent", claim_flattest_descent),
    Claim("sounding-80", "5.2", "for a sounding rocket whose drag factor is K_D = 0.1, the peak "
          "altitude is about 80% of that which would be obtained in a vacuum",
          claim_sounding(0.1, 0.80)),
    Claim("sounding-15", "5.2", "for K_D = 1 the peak altitude becomes about 15% of that "
          "corresponding to flight in a vacuum", claim_sounding(1.0, 0.15)),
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


def evaluate_all(spec):
    """[(Claim, Finding)] for every claim whose figures the spec declares."""
    return [(c, c.evaluate(spec)) for c in CLAIMS]


def render(results, fmt="text"):
    """The claims table as text, markdown or CSV."""
    if fmt == "csv":
        import csv
        import io

        buffer = io.StringIO()
        w = csv.writer(buffer, lineterminator="\n")
        w.writerow(["claim", "section", "statement", "computed", "verdict", "condition"])
        for c, f in results:
            w.writerow([c.key, c.section, c.statement, f.computed, f.verdict, f.condition])
        return buffer.getvalue()
    if fmt == "markdown":
        lines = ["| claim | Sec. | the report says | computed | verdict | condition |",
                 "|---|---|---|---|---|---|"]
        for c, f in results:
            cells = [c.key, c.section, f"“{c.statement}”", f.computed, f.verdict, f.condition]
            lines.append("| " + " | ".join(x.replace("|", "\\|") for x in cells) + " |")
        return "\n".join(lines) + "\n"
    lines = []
    for c, f in results:
        lines.append(f"[{f.verdict}] {c.key} (Sec. {c.section}): \"{c.statement}\"")
        lines.append(f"    computed: {f.computed}")
        if f.condition:
            lines.append(f"    condition: {f.condition}")
    return "\n".join(lines) + "\n"
