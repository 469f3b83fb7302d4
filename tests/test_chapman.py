"""Chapman's second-order theory (glidecli.solver.chapman, its integration in
glidecli.simulation.second_order): its exact limits, its universality, the convergence as
Z1 -> 0, the inverse maps, and its accuracy against an independent integration of the
spherical equations written here (scipy's solve_ivp, not the project's integrator)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from glidecli.simulation.second_order import solve
from glidecli.solver import chapman as ch

R, G0, H, RHO0 = 6371000.0, 9.80665, 7200.0, 1.225
H1 = 120000.0
R1 = R + H1
G1 = G0 * (R / R1) ** 2
K = math.sqrt(R1 / H)


V_CIRCULAR = math.sqrt(G0 * R * R / R1)


def _peak(traj, k, E=0.0, gravity=True):
    """(u, D/(m g)) at the largest interior deceleration of a solution."""
    from glidecli.motion.chapman import chapman_state

    best = None
    for u, y in zip(*traj.events["peak"]):
        Z, _, _, _, c = chapman_state(float(u), y, k, E, gravity)
        n = float(ch.deceleration(float(u), Z, c, k))
        if best is None or n > best[1]:
            best = (float(u), n)
    assert best is not None
    return best


# --------------------------------------------------------------------------- exact limits
@pytest.mark.parametrize("gamma_deg", [-1.0, -5.0, -30.0, -60.0])
def test_without_gravity_it_is_allen_and_eggers(gamma_deg):
    """No gravity or centrifugal term, zero lift: Z(u) is Allen and Eggers' straight path,
    and the peak deceleration V1^2 |sin gamma1| exp(-2a/b) / (2 e g H) at
    u1 exp(-1/2 - a/b), to 1e-7 (a = Z1/u1, b = k sin gamma1)."""
    g1 = math.radians(gamma_deg)
    V1 = 7500.0
    u1 = float(ch.speed_ratio(V1, g1, G1, R1))
    Z1 = float(ch.density_group(RHO0 * math.exp(-H1 / H), u1, 1000.0, R1, H))
    traj = solve(u1, Z1, g1, K, 0.0, gravity=False, u_end=0.05 * u1)
    u = np.linspace(u1, 0.05 * u1, 200)
    Z = traj(u)[0]
    assert np.allclose(Z, ch.gravity_free_Z(u, u1, Z1, g1, K), rtol=1e-9, atol=1e-14)
    u_star, n_star = _peak(traj, K, gravity=False)
    a, b = Z1 / u1, K * math.sin(g1)
    allen_eggers = V1 ** 2 * abs(math.sin(g1)) * math.exp(-2 * a / b) / (2 * math.e * G1 * H)
    assert n_star == pytest.approx(allen_eggers, rel=1e-7)
    assert u_star == pytest.approx(u1 * math.exp(-0.5 - a / b), rel=1e-7)
    # Z1 -> 0: the classical formula at u1 e^(-1/2)
    traj = solve(u1, 1e-12, g1, K, 0.0, gravity=False, u_end=0.1 * u1)
    u_star, n_star = _peak(traj, K, gravity=False)
    assert n_star == pytest.approx(V1 ** 2 * abs(math.sin(g1)) / (2 * math.e * G1 * H),
                                   rel=1e-7)
    assert u_star == pytest.approx(u1 * math.exp(-0.5), rel=1e-7)


def test_the_equilibrium_glide_is_the_limit_of_a_large_planet():
    """Started on Z_II = (1 - u^2)/(u sqrt(R/H) E) near circular speed, with its slope, the
    solution stays on it to O(H/R): the deviation falls tenfold for each tenfold R/H."""
    E, u1 = 0.5, 0.95
    errors = []
    for k2 in (8.85e3, 8.85e4, 8.85e5):
        k = math.sqrt(k2)
        Z1 = float(ch.equilibrium_glide_Z(u1, k, E))
        dZ1 = -(1 + u1 * u1) / (u1 * u1 * k * E)          # d Z_II / du
        gamma1 = math.asin(float(ch.flight_path_sine(u1, Z1, dZ1, k)))
        traj = solve(u1, Z1, gamma1, k, E, u_end=0.1)
        u = np.linspace(0.9, 0.2, 60)
        errors.append(float(np.max(np.abs(traj(u)[0] / ch.equilibrium_glide_Z(u, k, E) - 1))))
    assert errors[-1] < 1e-3
    assert errors[1] < 0.15 * errors[0] and errors[2] < 0.15 * errors[1]


def test_a_lifting_entry_from_circular_speed_settles_on_the_equilibrium_glide():
    """A lifting entry at circular speed, -1 deg: after its first dip the solution oscillates
    about Z_II and approaches it (L/D = 1: within 2% at u = 0.3, against +28% at u = 0.8)."""
    E, u1 = 1.0, 0.999
    Z1 = float(ch.density_group(RHO0 * math.exp(-H1 / H), u1, 400.0, R1, H))
    traj = solve(u1, Z1, math.radians(-1.0), K, E, u_end=0.05)
    rel = [float(traj(u)[0] / ch.equilibrium_glide_Z(u, K, E) - 1) for u in (0.8, 0.3)]
    assert abs(rel[1]) < 0.02 < abs(rel[0])


def test_universality_the_ballistic_coefficient_enters_only_through_Z1():
    """Two vehicles of m/(C_D S) 100 and 10,000 kg/m^2 entering where rho1 / (m/(C_D S)) is
    the same (the second 33 km lower, H ln 100): the same Z1, so the same Z(u) and the same
    peak load in g, to round-off, with the peak altitudes H ln(100) apart."""
    g1 = math.radians(-5.0)
    u1 = float(ch.speed_ratio(7000.0, g1, G1, R1))
    results = []
    for beta, h1 in ((100.0, 80000.0), (10000.0, 80000.0 - H * math.log(100.0))):
        Z1 = float(ch.density_group(RHO0 * math.exp(-h1 / H), u1, beta, R1, H))
        traj = solve(u1, Z1, g1, K, 0.0, u_end=0.2 * u1)
        u_star, n_star = _peak(traj, K)
        Z_star = float(traj(u_star)[0])
        h_star = float(ch.altitude_exponential(ch.density(Z_star, u_star, beta, R1, H), RHO0, H))
        results.append((n_star, u_star, h_star, traj(np.linspace(0.9 * u1, 0.2 * u1, 50))[0]))
    (n0, u0, h0, Z0), (n1, u1_, h1_, Zb) = results
    assert n0 == pytest.approx(n1, rel=1e-10) and u0 == pytest.approx(u1_, rel=1e-10)
    assert np.allclose(Z0, Zb, rtol=1e-10)
    assert h0 - h1_ == pytest.approx(H * math.log(100.0), rel=1e-9)


@pytest.mark.parametrize("gamma_deg", [-2.0, -5.0])
def test_where_the_vehicle_matters_it_matters_to_the_theory_as_to_the_integration(gamma_deg):
    """At the same entry (120 km, 0.8 of circular speed) m/(C_D S) = 100 and 10,000 kg/m^2
    differ in Z1 only, yet their peak loads differ by 12-16%: below circular speed gravity
    bends the path longer before the pulse for the lighter wing loading's thinner air.  The
    theory's ratio of the two peaks is the spherical integration's to 0.6%."""
    g1, V1 = math.radians(gamma_deg), 0.8 * V_CIRCULAR
    exact = [_spherical_peak(V1, g1, b, 0.0) for b in (100.0, 10000.0)]
    theory = [_second_order_peak(V1, g1, b, 0.0) for b in (100.0, 10000.0)]
    assert 0.835 <= exact[0] / exact[1] <= 0.885        # 12-16% (docs/SIMULATE.md)
    assert theory[0] / theory[1] == pytest.approx(exact[0] / exact[1], rel=0.006)


def test_the_results_converge_as_the_entry_density_goes_to_zero():
    """Z1 -> 0 (the entry moved to the edge of the atmosphere) at circular horizontal speed,
    u1 = 1: the peak deceleration of the full equation converges, its change falling about
    eightfold with each tenfold smaller Z1 (9.1387, 9.1601, 9.1632, 9.16365, 9.16370 g ...).
    Below u1 = 1 a thinner entry at the same angle is a different path (gravity bends it
    longer before the pulse) and the peak drifts by ~0.1% per decade of Z1."""
    g1 = math.radians(-2.0)
    peaks = [_peak(solve(1.0, Z1, g1, K, 0.0, u_end=0.2), K)[1]
             for Z1 in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)]
    assert peaks[:5] == pytest.approx([9.1387, 9.1601, 9.1632, 9.16365, 9.16370], abs=6e-5)
    steps = np.abs(np.diff(peaks))
    assert np.all(steps[1:] < 0.2 * steps[:-1])
    assert steps[-1] < 1e-6 * peaks[-1]


def test_the_entry_state_maps_back_to_the_entry():
    """The inverse maps of Eqs. (C4), (C5), (C7) at the first point of a solution give back the
    entry's altitude, speed and flight-path angle."""
    from glidecli.motion.chapman import chapman_state

    beta, V1, g1 = 500.0, 7200.0, math.radians(-3.0)
    u1 = float(ch.speed_ratio(V1, g1, G1, R1))
    Z1 = float(ch.density_group(RHO0 * math.exp(-H1 / H), u1, beta, R1, H))
    traj = solve(u1, Z1, g1, K, 0.3, u_end=0.5 * u1)
    Z, _, _, s, c = chapman_state(u1, traj.y[:, 0], K, 0.3)
    assert math.asin(s) == pytest.approx(g1, rel=1e-12)
    assert float(ch.speed(u1, c, G1, R1)) == pytest.approx(V1, rel=1e-12)
    h = float(ch.altitude_exponential(ch.density(Z, u1, beta, R1, H), RHO0, H))
    assert h == pytest.approx(H1, rel=1e-12)


def test_the_singular_start_is_refused():
    with pytest.raises(ValueError, match="Z1 > 0"):
        ch.initial_state(1.0, 0.0, -0.1, K)


# --------------------------------------------------------------------------- accuracy
def _spherical_peak(V1, gamma1, beta, E):
    """The peak drag deceleration D/(m g0) of the spherical, non-rotating equations (point
    mass, inverse-square gravity, exponential atmosphere), integrated here by solve_ivp to the
    ground or back out through the entry altitude, the peak refined on the dense output."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import minimize_scalar

    def rhs(t, y):
        h, V, gam = y
        r = R + h
        g = G0 * (R / r) ** 2
        d = RHO0 * math.exp(-h / H) * V * V / (2 * beta)
        return [V * math.sin(gam), -d - g * math.sin(gam),
                (E * d - (g - V * V / r) * math.cos(gam)) / V]

    ground = lambda t, y: y[0]                      # noqa: E731
    ground.terminal, ground.direction = True, -1
    out = lambda t, y: y[0] - H1 - 1.0              # noqa: E731
    out.terminal, out.direction = True, 1
    sol = solve_ivp(rhs, (0, 10800), [H1, V1, gamma1], method="DOP853", rtol=1e-10,
                    atol=1e-8, dense_output=True, events=[ground, out])

    def decel(t):
        h, V, _ = sol.sol(t)
        return RHO0 * math.exp(-h / H) * V * V / (2 * beta * G0)

    t = np.linspace(sol.t[0], sol.t[-1], 20001)
    h, V, _ = sol.sol(t)                            # the scan at once: one call, not 20001
    n = RHO0 * np.exp(-h / H) * V * V / (2 * beta * G0)
    i = int(np.argmax(n))
    lo, hi = t[max(i - 1, 0)], t[min(i + 1, len(t) - 1)]
    return -minimize_scalar(lambda x: -decel(x), bounds=(lo, hi), method="bounded",
                            options={"xatol": 1e-9}).fun


def _second_order_peak(V1, gamma1, beta, E):
    u1 = float(ch.speed_ratio(V1, gamma1, G1, R1))
    Z1 = float(ch.density_group(RHO0 * math.exp(-H1 / H), u1, beta, R1, H))
    rho_entry = RHO0 * math.exp(-H1 / H) / (2 * beta) * math.sqrt(R1 * H)
    traj = solve(u1, Z1, gamma1, K, E, ceiling=rho_entry,
                 ground=RHO0 / (2 * beta) * math.sqrt(R1 * H))
    return _peak(traj, K, E)[1] * G1 / G0


@pytest.mark.parametrize("gamma_deg", [-0.5, -1.0, -2.0, -5.0, -10.0, -20.0, -45.0])
def test_ballistic_entries_at_circular_speed_within_2_percent(gamma_deg):
    g1 = math.radians(gamma_deg)
    exact = _spherical_peak(V_CIRCULAR, g1, 1000.0, 0.0)
    assert _second_order_peak(V_CIRCULAR, g1, 1000.0, 0.0) == pytest.approx(exact, rel=0.02)


@pytest.mark.parametrize("E, gamma_deg", [(0.3, -2.0), (0.3, -5.0), (0.3, -12.0),
                                          (1.0, -5.0), (1.0, -8.0)])
def test_lifting_entries_with_a_small_lift_tangent_within_5_percent(E, gamma_deg):
    """|(L/D) tan gamma1| <= 0.15, at circular speed."""
    g1 = math.radians(gamma_deg)
    assert abs(E * math.tan(g1)) <= 0.15
    exact = _spherical_peak(V_CIRCULAR, g1, 1000.0, E)
    assert _second_order_peak(V_CIRCULAR, g1, 1000.0, E) == pytest.approx(exact, rel=0.05)


def test_steep_lifting_entries_are_off_by_more_than_5_percent():
    """The second assumption fails: L/D = 1 at -45 deg is 21% low (the measured map)."""
    g1 = math.radians(-45.0)
    exact = _spherical_peak(V_CIRCULAR, g1, 1000.0, 1.0)
    rel = _second_order_peak(V_CIRCULAR, g1, 1000.0, 1.0) / exact - 1
    assert -0.25 < rel < -0.15


@pytest.mark.parametrize("E, gamma_deg, u1", [(0.0, -2.0, 0.97), (0.3, -5.0, 1.0),
                                               (1.0, -3.0, 0.9)])
def test_the_integration_is_eq_c8_as_documented(E, gamma_deg, u1):
    """Eq. (C8) as docs/SIMULATE.md prints it, integrated here by solve_ivp from the same
    entry: the module's Z(u), and its time (C6), agree to 1e-8."""
    from scipy.integrate import solve_ivp

    g1 = math.radians(gamma_deg)
    Z1 = float(ch.density_group(RHO0 * math.exp(-H1 / H), u1, 500.0, R1, H))

    def c8(u, y):
        Z, dZ, _ = y
        s = (dZ - Z / u) / K                                  # (C7)
        c = math.sqrt(1 - s * s)
        d2Z = ((dZ - Z / u) + (1 - u * u) * c ** 4 / (u * Z) - K * E * c ** 3) / u
        return [dZ, d2Z, -c / (u * Z)]                        # (C8), (C6)

    u_end = 0.3
    ref = solve_ivp(c8, (u1, u_end), [Z1, Z1 / u1 + K * math.sin(g1), 0.0], method="DOP853",
                    rtol=1e-12, atol=1e-14, dense_output=True)
    traj = solve(u1, Z1, g1, K, E, u_end=u_end)
    assert traj.terminated_by is None
    u = np.linspace(u1, u_end, 40)
    assert np.allclose(traj(u)[0], ref.sol(u)[0], rtol=1e-8, atol=0)
    assert np.allclose(traj(u)[2], ref.sol(u)[2], rtol=1e-8, atol=1e-12)


# --------------------------------------------------------------------------- the two forms
@pytest.mark.parametrize("E, gravity", [(0.0, True), (0.5, True), (0.0, False)])
def test_the_integrated_scalar_forms_are_the_solvers_numpy_forms(E, gravity):
    """glidecli.motion.chapman evaluates Eqs. (C6)-(C8) in Python's math; glidecli.solver.chapman
    derives them with numpy: the right-hand side (Z', Z'', dtau/du, dtheta/du, dw/du) and the
    state's (sin gamma, cos gamma) agree to a few ulps along a solution."""
    from glidecli.motion.chapman import chapman_rhs, chapman_state

    u1, g1 = 0.95, math.radians(-4.0)
    Z1 = float(ch.density_group(RHO0 * math.exp(-H1 / H), u1, 500.0, R1, H))
    traj = solve(u1, Z1, g1, K, E, gravity=gravity, u_end=0.4)
    for u in np.linspace(u1, 0.4, 9):
        y = traj(float(u))
        Z, dZ = float(y[0]), float(y[1])
        c = float(ch.cosine(ch.flight_path_sine(u, Z, dZ, K)))
        solver = [dZ, ch.second_derivative(u, Z, dZ, K, E, gravity), ch.time_rate(u, Z, c),
                  ch.range_rate(Z, c, K), ch.heat_load_rate(u, Z, c)]
        assert chapman_rhs(float(u), y, K, E, gravity) == pytest.approx(solver, rel=1e-13)
        _, _, _, s, c_state = chapman_state(float(u), y, K, E, gravity)
        assert (s, c_state) == pytest.approx((float(ch.flight_path_sine(u, Z, dZ, K)), c),
                                             rel=1e-13)


def test_the_log_slopes_are_the_derivatives_of_the_deceleration_and_the_heat_flux():
    """log_deceleration_slope and log_heat_flux_slope (whose zeros are the peaks) against
    central differences of ln(D/(m g)) and ln q along an integrated solution."""
    u1, g1, E = 0.95, math.radians(-4.0), 0.3
    Z1 = float(ch.density_group(RHO0 * math.exp(-H1 / H), u1, 500.0, R1, H))
    traj = solve(u1, Z1, g1, K, E, u_end=0.3)

    def logs(u):
        Z, dZ = (float(v) for v in traj(u)[:2])
        c = float(ch.cosine(ch.flight_path_sine(u, Z, dZ, K)))
        return (math.log(float(ch.deceleration(u, Z, c, K))),
                math.log(float(ch.heat_flux_group(u, Z, c))))

    h = 1e-4
    for u in (0.9, 0.7, 0.5, 0.35):
        Z, dZ = (float(v) for v in traj(u)[:2])
        d2Z = ch.second_derivative(u, Z, dZ, K, E)
        (d_plus, q_plus), (d_minus, q_minus) = logs(u + h), logs(u - h)
        assert ch.log_deceleration_slope(u, Z, dZ, d2Z, K) == pytest.approx(
            (d_plus - d_minus) / (2 * h), rel=1e-5)
        assert ch.log_heat_flux_slope(u, Z, dZ, d2Z, K) == pytest.approx(
            (q_plus - q_minus) / (2 * h), rel=1e-5)


def test_the_gravity_free_peak_is_the_largest_deceleration_of_its_solution():
    """gravity_free_peak against the largest k u Z / cos^2 gamma1 of gravity_free_Z on a fine
    grid (sin gamma = sin gamma1 along the gravity-free path)."""
    for u1, Z1, g_deg in ((1.0, 1e-4, -5.0), (0.8, 1e-3, -30.0)):
        g1 = math.radians(g_deg)
        u = np.linspace(1e-3, u1, 400_001)
        n = ch.deceleration(u, ch.gravity_free_Z(u, u1, Z1, g1, K), math.cos(g1), K)
        u_star, n_max = ch.gravity_free_peak(u1, Z1, g1, K)
        assert n_max == pytest.approx(float(np.max(n)), rel=1e-9)
        assert u_star == pytest.approx(float(u[np.argmax(n)]), abs=2 * (u[1] - u[0]))
