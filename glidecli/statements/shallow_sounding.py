"""The claims of Secs. 5.1-5.2 (shallow paths, sounding rocket): each claim's analysis, numbers
and verdict together."""
from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from . import CONDITIONAL, FAILS, HOLDS, Claim, Finding
from . import fig_params as _fig_params

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from ..spec import Spec


# --------------------------------------------------------------------------- Sec. 5.1.2
def flattest_and_slowest_descent(CD0: float, K: float) -> dict[str, float]:
    """Sec. 5.1.2 with a parabolic polar C_D = C_D0 + K C_L^2: the range of a quasi-steady
    descent is proportional to E and its time to E sqrt(C_L).  Returns the lift coefficients
    of the flattest descent (max E: C_L = sqrt(C_D0/K)) and of the slowest descent (max
    E sqrt(C_L) = C_L^(3/2)/C_D: C_L = sqrt(3 C_D0/K)), and the speed ratio of the two at the
    same altitude, V_flattest / V_slowest = (C_L,slowest / C_L,flattest)^(1/2) = 3^(1/4), from
    K_L u^2 sigma = 1 (Eq. 48-4)."""
    cl_flat = np.sqrt(CD0 / K)
    cl_slow = np.sqrt(3.0 * CD0 / K)
    return {"CL_flattest": cl_flat, "CL_slowest": cl_slow,
            "speed_ratio": np.sqrt(cl_slow / cl_flat)}


def claim_flattest_descent(spec: Spec) -> Finding:
    p = _fig_params(spec, 6).params
    d = flattest_and_slowest_descent(p.CD0, p.K)
    return Finding(f"C_L = {d['CL_flattest']:.3f} (flattest) vs {d['CL_slowest']:.3f} (slowest); "
                   f"speed ratio {d['speed_ratio']:.3f} = 3^(1/4)", HOLDS,
                   f"parabolic polar of Fig. 6 (C_D0 = {p.CD0:g}, K = {p.K:g})")


# --------------------------------------------------------------------------- Sec. 5.2
def vacuum_fraction(u1: ArrayLike, K_D: float, eta1: float = 0.0) -> Any:
    """(eta2 - eta1) / (u1^2 / 2) from the corrected Eq. (61) (E12): the climb as a fraction of
    the climb in a vacuum (for eta1 = 0 the report's "peak altitude ... of that which would be
    obtained in a vacuum", E29).  Its limit 1 is returned at u1 = 0; it falls monotonically to
    exp(-pi1) as u1 grows (large-u1 form exp(-pi1) + (gamma_E + ln pi1 + E1(pi1)) / (u1^2/2))."""
    from ..solver.sounding import peak_solution

    return peak_solution(u1, K_D, eta1)["climb_over_vacuum"]


def fraction_band(K_D: float, target: float, half_width: float, u1_max: float,
                  eta1: float = 0.0, samples: int = 4001) -> tuple[float, float]:
    """The range of u1 in (0, u1_max] where the vacuum fraction lies within target +- half_width.

    The fraction decreases monotonically in u1, so the band is one interval; its ends are
    located on a dense grid and refined by bisection.  Returns (u1_low, u1_high), NaN for both
    if the band is empty.
    """
    from ..solver.numerics import bisect

    lo_f, hi_f = target - half_width, target + half_width
    u = np.linspace(0.0, u1_max, samples)
    f = vacuum_fraction(u, K_D, eta1)
    inside = (f >= lo_f) & (f <= hi_f)
    if not inside.any():
        return (np.nan, np.nan)
    i, j = np.nonzero(inside)[0][[0, -1]]

    def edge(k_out: int, k_in: int, level: float) -> float:
        return float(bisect(lambda x: vacuum_fraction(x, K_D, eta1) - level, u[k_out], u[k_in],
                            iterations=100))

    u_low = u[0] if i == 0 else edge(i - 1, i, hi_f)
    u_high = u[-1] if j == samples - 1 else edge(j, j + 1, lo_f)
    return (float(u_low), float(u_high))


def claim_sounding(K_D: float, target: float) -> Callable[[Spec], Finding]:
    """The peak as a fraction of the vacuum peak, for Fig. 10 (eta1 = 0, u1 up to its grid end)."""
    def evaluate(spec: Spec) -> Finding:
        fig = _fig_params(spec, 10)
        u_top = fig.grid.u1.stop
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


CLAIMS = [
    Claim("flattest-descent", "5.1.2", "the flattest descent requires a lower angle of attack, and "
          "consequently, a higher flight velocity than the slowest descent",
          claim_flattest_descent),
    Claim("sounding-80", "5.2", "for a sounding rocket whose drag factor is K_D = 0.1, the peak "
          "altitude is about 80% of that which would be obtained in a vacuum",
          claim_sounding(0.1, 0.80)),
    Claim("sounding-15", "5.2", "for K_D = 1 the peak altitude becomes about 15% of that "
          "corresponding to flight in a vacuum", claim_sounding(1.0, 0.15)),
]
