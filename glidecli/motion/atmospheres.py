"""Atmospheres of ``glidecli simulate``, in SI (m, kg/m^3): density and its logarithmic
derivative d(ln rho)/dh at a geometric altitude h.

- ``exponential``: rho = rho0 exp(-h / H), the report's law of Sec. 5 (sigma = exp(-eta)).
- ``us1976``: the U.S. Standard Atmosphere, 1976 (NOAA/NASA/USAF, NOAA-S/T 76-1562), Table 4
  layers from 0 to 84.852 km geopotential (86 km geometric): base geopotential altitudes, lapse
  rates and base temperatures as tabulated; base pressures follow from the hydrostatic
  equation layer by layer (they reproduce the standard's 22632.06, 5474.889, 868.0187,
  110.9063, 66.93887, 3.956420 Pa, and 0.3734 Pa at the top).  Geometric altitude h is turned
  into geopotential altitude z = r0 h / (r0 + h) with the standard's r0 = 6,356,766 m.  The
  molecular-weight change above 80 km (M/M0 = 0.99974 at 86 km) is neglected (a 3e-4 effect).
  Below sea level the first layer continues; above 86 km the 86-km temperature is continued
  isothermally (outside the standard: used only while an integrator steps past the top).
- ``homogeneous``: rho constant (the report's Sec. 4).
- ``none``: vacuum, rho = 0.
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

G0_1976 = 9.80665                    # m/s^2
R_AIR_1976 = 8314.32 / 28.9644       # R*/M0, J/(kg K)
R0_1976 = 6356766.0                  # m, the radius of the geopotential conversion
P0_1976 = 101325.0                   # Pa
US1976_TOP_M = 86000.0               # geometric altitude of the standard's table top
# (base geopotential altitude [m], lapse rate [K/m], base temperature [K])
US1976_LAYERS = ((0.0, -0.0065, 288.15), (11000.0, 0.0, 216.65), (20000.0, 0.001, 216.65),
                 (32000.0, 0.0028, 228.65), (47000.0, 0.0, 270.65), (51000.0, -0.0028, 270.65),
                 (71000.0, -0.002, 214.65))
US1976_TOP_Z = 84852.0               # m geopotential = 86 km geometric


def _layer_pressure(pb: float, tb: float, lapse: float, dz: float) -> float:
    """Pressure dz above the base of a layer (hydrostatic equation, ideal gas)."""
    if lapse == 0.0:
        return pb * math.exp(-G0_1976 * dz / (R_AIR_1976 * tb))
    return pb * (tb / (tb + lapse * dz)) ** (G0_1976 / (R_AIR_1976 * lapse))


def _base_pressures() -> tuple[float, ...]:
    out = [P0_1976]
    for k in range(1, len(US1976_LAYERS)):
        zb, lapse, tb = US1976_LAYERS[k - 1]
        out.append(_layer_pressure(out[-1], tb, lapse, US1976_LAYERS[k][0] - zb))
    return tuple(out)


US1976_BASE_PRESSURES = _base_pressures()
_BASES = [layer[0] for layer in US1976_LAYERS]
_T_TOP = US1976_LAYERS[-1][2] + US1976_LAYERS[-1][1] * (US1976_TOP_Z - US1976_LAYERS[-1][0])
_P_TOP = _layer_pressure(US1976_BASE_PRESSURES[-1], US1976_LAYERS[-1][2], US1976_LAYERS[-1][1],
                         US1976_TOP_Z - US1976_LAYERS[-1][0])


def us1976_state(h: float) -> tuple[float, float, float, float]:
    """(temperature [K], pressure [Pa], density [kg/m^3], d ln rho / dh [1/m]) at geometric
    altitude ``h`` [m] of the 1976 U.S. Standard Atmosphere (see the module docstring)."""
    z = R0_1976 * h / (R0_1976 + h)
    dz_dh = (R0_1976 / (R0_1976 + h)) ** 2
    if z >= US1976_TOP_Z:                       # isothermal continuation above 86 km
        t, lapse = _T_TOP, 0.0
        p = _layer_pressure(_P_TOP, _T_TOP, 0.0, z - US1976_TOP_Z)
    else:
        k = max(bisect.bisect_right(_BASES, z) - 1, 0)
        zb, lapse, tb = US1976_LAYERS[k]
        t = tb + lapse * (z - zb)
        p = _layer_pressure(US1976_BASE_PRESSURES[k], tb, lapse, z - zb)
    rho = p / (R_AIR_1976 * t)
    dln = -(G0_1976 / (R_AIR_1976 * t) + lapse / t) * dz_dh
    return t, p, rho, dln


@dataclass(frozen=True)
class Atmosphere:
    """An atmosphere model in SI.  ``kind``: exponential | us1976 | homogeneous | none;
    ``rho0`` [kg/m^3] the sea-level (or constant) density; ``H`` [m] the scale height
    (exponential only, else NaN)."""
    kind: str
    rho0: float = 0.0
    H: float = math.nan

    def density(self, h: float) -> float:
        """rho [kg/m^3] at geometric altitude h [m].  Far below the ground, where an
        integrator's trial step may land (the ground event ends every real path above it),
        the exponent is held at 700 (rho0 e^700): a huge but finite density, so the step is
        rejected and shortened instead of raising OverflowError."""
        if self.kind == "exponential":
            return self.rho0 * math.exp(min(-h / self.H, 700.0))
        if self.kind == "us1976":
            return us1976_state(h)[2]
        if self.kind == "homogeneous":
            return self.rho0
        return 0.0

    def dlog_density(self, h: float) -> float:
        """d(ln rho)/dh [1/m] at h (0 for the homogeneous atmosphere and the vacuum)."""
        if self.kind == "exponential":
            return -1.0 / self.H
        if self.kind == "us1976":
            return us1976_state(h)[3]
        return 0.0

    @property
    def vacuum(self) -> bool:
        return self.kind == "none" or self.rho0 == 0.0
