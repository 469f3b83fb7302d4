"""The claims of Sec. 4.4 (the jet transport of Fig. 6): each claim's analysis, numbers and
verdict together."""
from __future__ import annotations

from typing import TYPE_CHECKING

from ..units import FT_PER_MILE
from . import CONDITIONAL, FAILS, HOLDS, Claim, Finding
from . import fig_params as _fig_params

if TYPE_CHECKING:
    import numpy as np

    from ..spec import Spec


# --------------------------------------------------------------------------- Sec. 4.4
def jet_transport_distances(spec: Spec) -> np.ndarray:
    """The distance of the Fig. 6 deceleration (Eq. 43) at sea level and at 30,000 ft
    (statute miles)."""
    import numpy as np

    from ..solver.atmosphere import density_slug_ft3
    from ..solver.homogeneous import level_deceleration

    p, g = _fig_params(spec, 6).params, spec.constants.g_ft_s2
    X, _ = level_deceleration(p.V1_ft_s, p.V2_ft_s,
                              density_slug_ft3(np.array([0.0, 30000.0])),
                              p.wing_loading_lb_ft2, p.CD0, p.K, g)
    return X / FT_PER_MILE


def claim_jet_15_24(spec: Spec) -> Finding:
    X0, X30 = jet_transport_distances(spec)
    ok = abs(X0 / 15 - 1) < 0.05 and abs(X30 / 24 - 1) < 0.05
    return Finding(f"{X0:.2f} mi at sea level, {X30:.2f} mi at 30,000 ft",
                   HOLDS if ok else FAILS, "within 5% of the quoted values" if ok else "")


def jet_transport_turnover(spec: Spec) -> tuple[float, float]:
    """Altitudes (ft) at which the Fig. 6 distance and time (Eqs. 43-44) stop increasing
    (dense scan; E28)."""
    import numpy as np

    from ..solver.atmosphere import density_slug_ft3
    from ..solver.homogeneous import level_deceleration

    p, g = _fig_params(spec, 6).params, spec.constants.g_ft_s2
    h = np.linspace(0.0, 65000.0, 65001)
    X, t = level_deceleration(p.V1_ft_s, p.V2_ft_s, density_slug_ft3(h),
                              p.wing_loading_lb_ft2, p.CD0, p.K, g)
    return float(h[np.argmax(X)]), float(h[np.argmax(t)])


def claim_jet_increase(spec: Spec) -> Finding:
    hX, ht = jet_transport_turnover(spec)
    return Finding(f"distance peaks at {hX:,.0f} ft, time at {ht:,.0f} ft",
                   CONDITIONAL, f"both increase only below {min(hX, ht):,.0f} ft; Fig. 6 runs to "
                                f"40,000 ft, where both have started to fall")


CLAIMS = [
    Claim("jet-15-24", "4.4", "the distance covered by the aircraft while gliding is about 15 "
          "miles at sea level and about 24 miles at 30,000 ft", claim_jet_15_24),
    Claim("jet-increase", "4.4", "both the distance and the time increase with the altitude",
          claim_jet_increase),
]
