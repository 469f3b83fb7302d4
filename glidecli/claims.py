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
