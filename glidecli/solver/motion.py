"""The equations of motion themselves, integrated numerically (for ``glidecli verify`` and the
``--overlay`` curves): the closed forms of the report are checked against these.

scipy.integrate is imported inside the functions, so importing this module stays cheap.
"""
from __future__ import annotations

import numpy as np

from .numerics import bisect

TIGHT = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-13}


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


def zero_lift_path(u0, gamma0, t_end, density_scale=0.0, u_stop=None):
    """Integrate :func:`zero_lift_rhs` from (xi, eta, u, gamma) = (0, 0, u0, gamma0) for a time
    ``t_end`` (negative: backwards), stopping early where u reaches ``u_stop`` (backwards in
    time towards the asymptote, u grows without bound); returns the solve_ivp solution with
    dense output."""
    from scipy.integrate import solve_ivp

    events = None
    if u_stop is not None:
        def events(t, y, s):
            return y[2] - u_stop
        events.terminal = True
    return solve_ivp(zero_lift_rhs, (0.0, t_end), [0.0, 0.0, u0, gamma0], dense_output=True,
                     events=events, args=(density_scale,), **TIGHT)


def states_at_inclinations(sol, gammas):
    """The states of a zero-lift solution where gamma equals each of ``gammas``.

    gamma is monotonic in time (g' = -cos g / u < 0), so the time of each is found by
    vectorised bisection on the dense output.  Inclinations outside the run are an error.
    """
    gammas = np.asarray(gammas, dtype=float)
    t0, t1 = sol.t[0], sol.t[-1]
    g_run = sol.sol(np.array([t0, t1]))[3]
    if gammas.size and (gammas.max() > g_run.max() + 1e-12 or gammas.min() < g_run.min() - 1e-12):
        raise ValueError("inclination outside the integrated run")
    times = bisect(lambda t: sol.sol(t)[3] - gammas, np.full(gammas.shape, t0),
                   np.full(gammas.shape, t1), iterations=100)
    return sol.sol(times)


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
