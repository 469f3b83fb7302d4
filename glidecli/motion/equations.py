"""The equations of motion of the report, as right-hand sides for :func:`..integrate.integrate`.

These are the unsimplified (or only partly simplified) equations against which the closed forms
are checked.  Pure numpy, nondimensional, no integration here.
"""
from __future__ import annotations

import numpy as np


def zero_lift_rhs(t, y, density_scale=0.0):
    """Eq. (31) with zero lift (E = 0), in the variables of reference speed Eq. (29):
    xi' = u cos g, eta' = u sin g, u' = -sin g - sigma u^2, g' = -cos g / u.

    ``density_scale`` = V_R^2 / (g lambda) lets the density vary as sigma = exp(-s eta) (the
    exponential atmosphere of Sec. 5 seen in the units of Sec. 4); 0 is the homogeneous
    atmosphere of Sec. 4.2, where sigma = 1.
    """
    xi, eta, u, g = y
    sigma = np.exp(-density_scale * eta)
    return [u * np.cos(g), u * np.sin(g), -np.sin(g) - sigma * u * u, -np.cos(g) / u]


def exponential_rhs(t, y, K_L, K_D, gravity=1.0):
    """Eqs. (45), the unsimplified equations of motion in the exponential atmosphere, with the
    state y = (xi, eta, u, gamma) (eta = -ln sigma instead of sigma):
    xi' = u cos g, eta' = u sin g, u' = -w sin g - K_D u^2 sigma, u g' = -w cos g + K_L u^2 sigma.

    ``gravity`` w = 1 keeps the weight; w = 0 gives Eqs. (87)-(88) of the skipping analysis
    (Sec. 5.4), the same equations with the gravity components dropped.
    """
    xi, eta, u, g = y[:4]
    sigma = np.exp(-eta)
    sg, cg = np.sin(g), np.cos(g)
    return [u * cg, u * sg, -gravity * sg - K_D * u * u * sigma,
            K_L * u * sigma - gravity * cg / u]
