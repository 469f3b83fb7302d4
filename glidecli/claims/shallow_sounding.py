"""The claims of Secs. 5.1-5.2 (shallow paths, sounding rocket): each claim's analysis, numbers and verdict together."""
from __future__ import annotations

import math

from . import CONDITIONAL, FAILS, HOLDS, Claim, Finding, fig_params as _fig_params

# --------------------------------------------------------------------------- Secs. 5.1-5.2
def claim_sounding(K_D, target):
    """The peak as a fraction of the vacuum peak, for Fig. 10 (eta1 = 0, u1 up to its grid end)."""
    def evaluate(spec):
        from ..solver.sounding import fraction_band, vacuum_fraction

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
    from ..solver.shallow import flattest_and_slowest_descent

    p = _fig_params(spec, 6).params
    d = flattest_and_slowest_descent(p["CD0"], p["K"])
    return Finding(f"C_L = {d['CL_flattest']:.3f} (flattest) vs {d['CL_slowest']:.3f} (slowest); "
                   f"speed ratio {d['speed_ratio']:.3f} = 3^(1/4)", HOLDS,
                   f"parabolic polar of Fig. 6 (C_D0 = {p['CD0']:g}, K = {p['K']:g})")


CLAIMS = [
    Claim("flattest-descent", "5.1.2", "the flattest descent requires a lower angle of attack, and "
          "consequently, a higher flight velocity than the slowest descent", claim_flattest_descent),
    Claim("sounding-80", "5.2", "for a sounding rocket whose drag factor is K_D = 0.1, the peak "
          "altitude is about 80% of that which would be obtained in a vacuum",
          claim_sounding(0.1, 0.80)),
    Claim("sounding-15", "5.2", "for K_D = 1 the peak altitude becomes about 15% of that "
          "corresponding to flight in a vacuum", claim_sounding(1.0, 0.15)),
]
