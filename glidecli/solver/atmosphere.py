"""The standard atmosphere below 65,000 ft (1959 ARDC model; identical there to the 1962 and
1976 US Standard Atmospheres): a linear-temperature troposphere to 11 km geopotential, then
an isothermal layer to 20 km.  Used for the density of Fig. 6."""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .types import ArrayLike, FloatArray

FT = 0.3048                      # m per ft
SLUG_PER_FT3 = 0.0019403203      # slug/ft^3 per kg/m^3
G0 = 9.80665                     # m/s^2
R_AIR = 287.05287                # J/(kg K), R*/M0 of the 1976 standard
T0, P0 = 288.15, 101325.0        # K, Pa at sea level
LAPSE = -0.0065                  # K/m in the troposphere
H_TROPOPAUSE = 11000.0           # m geopotential
H_TOP = 20000.0                  # m geopotential: the isothermal layer ends here
RHO0 = P0 / (R_AIR * T0)         # 1.2250 kg/m^3


def density_ratio(h_ft: ArrayLike) -> FloatArray:
    """sigma = rho / rho0 of the standard atmosphere (the density of Fig. 6, Sec. 4.4):
    sigma = (T/T0)^(g0/(R L) - 1) in the troposphere (T = T0 - L H, L = 6.5 K/km), times
    exp(-g0 (H - 11 km) / (R T11)) in the isothermal layer above it (H geopotential).

    Parameters
    ----------
    h_ft : array_like
        [ft] geopotential altitude, 0 <= h <= 65,616 ft (20 km).

    Returns
    -------
    ndarray
        [1] density ratio rho / rho0 (rho0 = 1.2250 kg/m^3 at sea level).

    Raises
    ------
    ValueError
        For an altitude outside 0-65,616 ft, where this model does not hold.
    """
    H = np.asarray(h_ft, dtype=float) * FT
    if np.any(H < -1e-9) or np.any(H > H_TOP + 1e-6):
        raise ValueError("standard atmosphere: altitude outside 0-65,616 ft")
    expo = -G0 / (R_AIR * LAPSE)                        # 5.25588
    T11 = T0 + LAPSE * H_TROPOPAUSE
    trop = (1.0 + LAPSE * np.minimum(H, H_TROPOPAUSE) / T0) ** (expo - 1.0)
    strat = np.exp(-G0 * np.maximum(H - H_TROPOPAUSE, 0.0) / (R_AIR * T11))
    return trop * strat


def density_slug_ft3(h_ft: ArrayLike) -> FloatArray:
    """The density of the standard atmosphere, rho = rho0 sigma (:func:`density_ratio`).

    Parameters
    ----------
    h_ft : array_like
        [ft] geopotential altitude, 0 <= h <= 65,616 ft.

    Returns
    -------
    ndarray
        [slug/ft^3] air density.
    """
    return RHO0 * SLUG_PER_FT3 * density_ratio(h_ft)
