"""Sec. 5.1 of the report: exponential atmosphere, shallow quasi-steady paths.

Variables of Sec. 5: sigma = exp(-eta), eta = h / lambda, u = V / sqrt(lambda g),
tau = t g / sqrt(lambda g), xi = X / lambda.  The shallow-path model is Eqs. (48): small
inclination, negligible centripetal acceleration (lift balances weight, K_L u^2 sigma = 1),
constant K_L, K_D and E = K_L / K_D.  Every variable is then a function of the velocity alone,
Eqs. (49)-(52).  Angles are in radians.

Also here: the unsimplified equations of motion, Eqs. (45), which the closed forms of Sec. 5
are validated against (scipy.integrate is imported inside the functions that integrate).
"""
from __future__ import annotations

import numpy as np

from .motion import exponential_rhs

TIGHT = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-13}


# --------------------------------------------------------------------------- Eqs. (48)-(54)
def shallow_altitude(u, K_L):
    """Eq. (49): eta = ln K_L + 2 ln u (Fig. 7)."""
    u = np.asarray(u, dtype=float)
    return np.log(K_L) + 2.0 * np.log(u)


def shallow_speed_at_altitude(eta, K_L):
    """Eq. (49) solved for the velocity: u = exp(eta / 2) / sqrt(K_L).  At eta = 0 (sea level)
    this is u = 1 / sqrt(K_L), the lowest speed of a shallow path above the ground."""
    return np.exp(0.5 * np.asarray(eta, dtype=float)) / np.sqrt(K_L)


def shallow_inclination(u, E):
    """Eq. (50): gamma = -(1/E) 2 / (2 + u^2), in radians (negative: the path descends; Fig. 8)."""
    u = np.asarray(u, dtype=float)
    return -2.0 / (E * (2.0 + u * u))


def alpha_function(u):
    """alpha(u) = -(2 ln u + u^2 / 2) of Eq. (51), xi / E = alpha(u) + const (Fig. 9; the
    caption's "e(u)")."""
    u = np.asarray(u, dtype=float)
    return -(2.0 * np.log(u) + 0.5 * u * u)


def beta_function(u):
    """beta(u) = 2 / u - u of Eq. (52), tau / E = beta(u) + const (Fig. 9)."""
    u = np.asarray(u, dtype=float)
    return 2.0 / u - u


def energy_invariant(xi, eta, u, E):
    """The left side of Eq. (53), xi / E + eta + u^2 / 2: constant along a shallow path (the
    dimensionless form of Eq. 11)."""
    return np.asarray(xi, dtype=float) / E + np.asarray(eta, dtype=float) + 0.5 * np.asarray(u) ** 2


def time_invariant(tau, sigma, u, E, K_L):
    """The left side of Eq. (54), tau / E - 2 sqrt(K_L sigma) + u: constant along a shallow
    path."""
    return (np.asarray(tau, dtype=float) / E - 2.0 * np.sqrt(K_L * np.asarray(sigma, dtype=float))
            + np.asarray(u, dtype=float))


# --------------------------------------------------------------------------- Sec. 5.1.1-5.1.3
def range_between(eta_i, eta_f, u_i, u_f, E):
    """Corrected Eq. (55) (ERRATA: the printed form has the wrong overall sign):
    xi_f - xi_i = E (eta_i - eta_f + (u_i^2 - u_f^2) / 2)."""
    return E * (eta_i - eta_f + 0.5 * (np.square(u_i) - np.square(u_f)))


def time_between(sigma_i, sigma_f, u_i, u_f, E, K_L):
    """Corrected Eq. (56) (ERRATA: the second term is -E (u_f - u_i)):
    tau_f - tau_i = 2 E sqrt(K_L) (sqrt(sigma_f) - sqrt(sigma_i)) - E (u_f - u_i)."""
    return (2.0 * E * np.sqrt(K_L) * (np.sqrt(sigma_f) - np.sqrt(sigma_i))
            - E * (np.asarray(u_f, dtype=float) - u_i))


def range_quasi_steady(eta_1, eta_2, E):
    """Sec. 5.1.2, corrected (ERRATA): xi_2 - xi_1 = E (eta_1 - eta_2) (kinetic-energy change
    neglected, i.e. the term (W/g) dV/dt of Eq. 3 dropped)."""
    return E * (np.asarray(eta_1, dtype=float) - eta_2)


def time_quasi_steady(sigma_1, sigma_2, E, K_L):
    """Sec. 5.1.2 (right as printed): tau_2 - tau_1 = 2 E sqrt(K_L) (sqrt(sigma_2) - sqrt(sigma_1))."""
    return 2.0 * E * np.sqrt(K_L) * (np.sqrt(sigma_2) - np.sqrt(sigma_1))


def range_hypervelocity(u_1, u_2, E):
    """Sec. 5.1.3, corrected (ERRATA): xi_2 - xi_1 = (E / 2) (u_1^2 - u_2^2) (potential-energy
    change neglected, i.e. the term W sin(gamma) of Eq. 3 dropped)."""
    return 0.5 * E * (np.square(u_1) - np.square(u_2))


def time_hypervelocity(u_1, u_2, E):
    """Sec. 5.1.3, corrected (ERRATA): tau_2 - tau_1 = E (u_1 - u_2)."""
    return E * (np.asarray(u_1, dtype=float) - u_2)


# --------------------------------------------------------------------------- claims of 5.1.2
def flattest_and_slowest_descent(CD0, K):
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


# --------------------------------------------------------------------------- Eqs. (45)
def full_rhs(t, y, K_L, K_D):
    """Eqs. (45), the unsimplified equations of motion in the exponential atmosphere, with the
    state y = (xi, eta, u, gamma, tau) (eta instead of sigma = exp(-eta); tau rides along):
    xi' = u cos g, eta' = u sin g, u' = -sin g - K_D u^2 sigma, u g' = -cos g + K_L u^2 sigma."""
    return [*exponential_rhs(t, y, K_L, K_D), 1.0]


def full_path(state, K_L, K_D, u_end=None, t_max=1e5, eta_floor=None):
    """Integrate Eqs. (45) from ``state`` = (xi, eta, u, gamma) until u falls to ``u_end``, eta
    falls to ``eta_floor`` (the ground), or u reaches 0 (the apex of a vertical climb),
    whichever comes first.  Returns the solve_ivp solution (dense output; y[4] is tau)."""
    from scipy.integrate import solve_ivp

    events = [lambda t, y, *a: y[2]]                     # u = 0 (vertical apex)
    if u_end is not None:
        events.append(lambda t, y, *a: y[2] - u_end)
    if eta_floor is not None:
        events.append(lambda t, y, *a: y[1] - eta_floor)
    for ev in events:
        ev.terminal, ev.direction = True, -1
    y0 = [*map(float, state), 0.0]
    return solve_ivp(full_rhs, (0.0, t_max), y0, args=(K_L, K_D), events=events,
                     dense_output=True, **TIGHT)


# --------------------------------------------------------------------------- Eqs. (48) integrated
def shallow_dae_rhs(t, y, K_L, K_D):
    """Eqs. (48) as an index-reduced differential-algebraic system, state y = (xi, sigma, u,
    tau): gamma is the algebraic variable fixed by the time derivative of the constraint
    K_L u^2 sigma = 1 (Eq. 48-4), i.e. 2 u' / u + sigma' / sigma = 0 with u' from Eq. (48-3)
    and sigma' from Eq. (48-2), which gives gamma = -2 K_D u^2 sigma / (2 + u^2) with the
    integrated sigma (not Eq. 49)."""
    xi, sigma, u, _ = y
    gamma = -2.0 * K_D * u * u * sigma / (2.0 + u * u)
    return [u, -u * sigma * gamma, -gamma - K_D * u * u * sigma, 1.0]


def shallow_dae_path(u0, K_L, K_D, u_end, t_max=1e6):
    """Integrate :func:`shallow_dae_rhs` from a consistent state at speed ``u0`` (xi = 0,
    sigma = 1/(K_L u0^2), tau = 0) until u falls to ``u_end``."""
    from scipy.integrate import solve_ivp

    def reach(t, y, *a):
        return y[2] - u_end

    reach.terminal, reach.direction = True, -1
    y0 = [0.0, 1.0 / (K_L * u0 * u0), float(u0), 0.0]
    return solve_ivp(shallow_dae_rhs, (0.0, t_max), y0, args=(K_L, K_D), events=[reach],
                     dense_output=True, **TIGHT)
