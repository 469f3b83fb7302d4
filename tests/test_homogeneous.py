"""Figs. 1-6 (Sec. 4) against independent numerical solutions of the equations of motion.

Figs. 1-4: Eq. (31) with zero lift (xi' = u cos g, eta' = u sin g, u' = -sin g - u^2,
g' = -cos g / u), integrated in time.  Figs. 5-6: quadrature of A' and B', and the
constant-altitude deceleration integrated in time in feet and seconds.  The ODEs are written
here, not taken from glidecli.
"""
import numpy as np
import pytest
from helpers import curves_of
from scipy.integrate import quad, solve_ivp

DEG = np.pi / 180
TIGHT = dict(method="DOP853", rtol=1e-12, atol=1e-13, dense_output=True)


def zero_lift(t, y):
    """Eq. (31) with E = 0 (zero lift), reference speed Eq. (29)."""
    xi, eta, u, g = y
    return [u * np.cos(g), u * np.sin(g), -np.sin(g) - u * u, -np.cos(g) / u]


def integrate_zero_lift(u0, g0, t_end, direction=1):
    return solve_ivp(zero_lift, (0.0, direction * t_end), [0.0, 0.0, u0, g0], **TIGHT)


def state_at_inclination(sol, gammas):
    """The dense solution at the times where gamma(t) equals each of ``gammas`` (gamma is
    monotonic in time since g' = -cos g / u < 0): vectorised bisection on t."""
    lo = np.full(len(gammas), sol.t[0])
    hi = np.full(len(gammas), sol.t[-1])
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        g = sol.sol(mid)[3]
        later = g > gammas            # gamma still above target: the target is later
        if sol.t[-1] < sol.t[0]:
            later = ~later
        lo, hi = np.where(later, mid, lo), np.where(later, hi, mid)
    return sol.sol(0.5 * (lo + hi))


# --------------------------------------------------------------------------- Fig. 1
@pytest.mark.parametrize("C", [0.25, 1.0, 4.0])
def test_fig01_horizontal_launch_curves_match_time_integration(figure, C):
    """For C > 0 the curve passes gamma = 0 at u1 = 1/sqrt(C) (Sec. 4.2): launch there and
    compare u at the figure's inclinations below 0 (the part of the curve the launch reaches)."""
    _, res = figure(1)
    mask = curves_of(res, "C")[C]
    g = res.column("gamma_deg")[mask] * DEG
    u = res.column("u")[mask]
    sel = (g < -1e-9) & (g > -89.5 * DEG)
    sol = integrate_zero_lift(1 / np.sqrt(C), 0.0, 40.0)
    ode = state_at_inclination(sol, g[sel])
    assert sel.sum() > 50
    assert np.max(np.abs(ode[2] / u[sel] - 1)) < 1e-8


@pytest.mark.parametrize("C", [-2.0, -1.0, 0.0])
def test_fig01_curves_without_horizontal_point_satisfy_the_ode(figure, C):
    """C <= 0: the curve never reaches gamma = 0.  Start the ODE at the figure's first point
    above -60 deg and integrate both ways; every other point of the curve must lie on it."""
    _, res = figure(1)
    mask = curves_of(res, "C")[C]
    g = res.column("gamma_deg")[mask] * DEG
    u = res.column("u")[mask]
    k = np.argmax(g > -60 * DEG)
    fwd = integrate_zero_lift(u[k], g[k], 40.0)            # gamma decreasing
    back = integrate_zero_lift(u[k], g[k], 5.0, direction=-1)
    down = (g < g[k]) & (g > -89.5 * DEG)
    up = (g > g[k]) & (u < 2.9)
    assert np.max(np.abs(state_at_inclination(fwd, g[down])[2] / u[down] - 1)) < 1e-8
    assert np.max(np.abs(state_at_inclination(back, g[up])[2] / u[up] - 1)) < 1e-8


def test_fig01_terminal_speed_and_clip(figure):
    """Every curve starts at the vertical dive with u = 1 and ends at the clip u = 3 (report:
    the velocity tends to the terminal speed as gamma -> -pi/2)."""
    fig, res = figure(1)
    for mask in curves_of(res, "C").values():
        u = res.column("u")[mask]
        assert res.column("gamma_deg")[mask][0] == -90 and u[0] == 1.0
        assert abs(u[-1] - fig.params.u_clip) < 1e-9
        assert mask.sum() >= 200
    # and the time integration reaches the terminal speed
    sol = integrate_zero_lift(0.5, 0.0, 40.0)
    assert abs(sol.y[2, -1] - 1) < 1e-6


def test_fig01_minimum_speed_lies_on_locus(figure):
    """Sec. 4.2: the velocity is minimum where gamma = -arcsin(u^2)."""
    _, res = figure(1)
    for C in (0.25, 1.0, 4.0):
        mask = curves_of(res, "C")[C]
        g, u = res.column("gamma_deg")[mask] * DEG, res.column("u")[mask]
        k = np.argmin(u)
        assert 0 < k < len(u) - 1
        assert abs(np.sin(g[k]) + u[k] ** 2) < 0.02     # grid resolution (0.2 deg)


# --------------------------------------------------------------------------- Fig. 2
def test_fig02_asymptote_is_the_backward_limit_of_the_motion(figure):
    """Integrating Eq. (31) backwards in time, u -> infinity and gamma -> gamma_a(C)."""
    _, res = figure(2)
    C, ga = res.column("C"), res.column("gamma_a_deg") * DEG
    for k in (0, 60, 150, 200, 300):
        # a state on the curve of constant C: at gamma0 = ga - 10 deg, u from the first
        # integral 1/psi^2 = C - sin g/cos^2 g - ln tan(pi/4 + g/2)
        g0 = ga[k] - 10 * DEG
        f = np.sin(g0) / np.cos(g0) ** 2 + np.log(np.tan(np.pi / 4 + g0 / 2))
        u0 = 1 / (np.cos(g0) * np.sqrt(C[k] - f))
        stop = lambda t, y: y[2] - 1e4  # noqa: E731
        stop.terminal = True
        sol = solve_ivp(zero_lift, (0, -50), [0, 0, u0, g0], events=stop, method="DOP853",
                        rtol=1e-12, atol=1e-14)
        assert sol.status == 1
        assert abs(sol.y[3, -1] - ga[k]) < 1e-6


def test_fig02_root_of_the_printed_equation(figure):
    _, res = figure(2)
    from scipy.optimize import brentq
    for C, ga in zip(res.column("C")[::37], res.column("gamma_a_deg")[::37]):
        f = lambda g: np.sin(g) / np.cos(g) ** 2 + np.log(np.tan(np.pi / 4 + g / 2)) - C  # noqa
        root = brentq(f, -np.pi / 2 + 1e-9, np.pi / 2 - 1e-9, xtol=1e-15)
        assert abs(root / DEG - ga) < 1e-9
    at_zero = res.column("gamma_a_deg")[np.argmin(np.abs(res.column("C")))]
    assert at_zero == pytest.approx(0, abs=1e-9)


# --------------------------------------------------------------------------- Fig. 3
@pytest.mark.parametrize("u1", [0.5, 1.0, 2.0])
def test_fig03_path_matches_time_integration(figure, u1):
    _, res = figure(3)
    mask = curves_of(res, "u1")[u1]
    g = res.column("gamma_deg")[mask] * DEG
    xi, eta = res.column("xi")[mask], res.column("eta")[mask]
    sol = integrate_zero_lift(u1, 0.0, 60.0)
    ode = state_at_inclination(sol, g[1:])
    assert np.max(np.abs(ode[0] - xi[1:])) < 1e-9 * max(1, np.max(xi))
    assert np.max(np.abs(ode[1] - eta[1:])) < 1e-9 * 3
    assert xi[0] == 0 and eta[0] == 0
    assert eta[-1] == pytest.approx(-3, abs=1e-9)          # cut at eta = -3
    assert np.all(np.diff(xi) > 0) and np.all(np.diff(eta) < 0)


# --------------------------------------------------------------------------- Fig. 4
def test_fig04_limiting_distance_is_the_range_of_the_vertical_limit(figure):
    _, res = figure(4)
    u1, xil = res.column("u1"), res.column("xi_lim")
    for k in (0, 40, 120, 250, 399):
        sol = solve_ivp(zero_lift, (0, 80), [0, 0, u1[k], 0.0], method="DOP853", rtol=1e-12,
                        atol=1e-14)
        assert abs(sol.y[3, -1] + np.pi / 2) < 1e-9          # the path has turned vertical
        assert sol.y[0, -1] == pytest.approx(xil[k], rel=1e-8)
    assert np.all(np.diff(xil) > 0)


# --------------------------------------------------------------------------- Fig. 5
def test_fig05_A_and_B_are_the_integrals_of_Sec_4_4(figure):
    """A(u) = int_0^u 2v^3/(1+v^4) dv, B(u) = int_0^u 2v^2/(1+v^4) dv (Eqs. 39-40)."""
    _, res = figure(5)
    u, A, B = res.column("u"), res.column("A"), res.column("B")
    for k in range(0, len(u), 25):
        qa = quad(lambda v: 2 * v**3 / (1 + v**4), 0, u[k], epsabs=1e-14)[0]
        qb = quad(lambda v: 2 * v**2 / (1 + v**4), 0, u[k], epsabs=1e-14)[0]
        assert qa == pytest.approx(A[k], rel=1e-10, abs=1e-14)
        assert qb == pytest.approx(B[k], rel=1e-10, abs=1e-14)
    assert np.all(np.diff(B) > 0)


def test_erratum_eq42_principal_arctan_jumps_at_u_equal_1():
    """ERRATA Eq. (42): with the principal arctan, B jumps by -pi/sqrt(2) at u = 1, so
    decelerations across the reference speed get negative times.  The continuous branch
    (atan2) is the antiderivative."""
    from glidecli.solver.homogeneous import B_function

    def B_printed(u):
        r2 = np.sqrt(2)
        return (np.arctan(u * r2 / (1 - u**2))
                - 0.5 * np.log((1 + u**2 + u * r2) / (1 + u**2 - u * r2))) / r2

    below, above = 1 - 1e-7, 1 + 1e-7
    assert B_printed(above) - B_printed(below) == pytest.approx(-np.pi / np.sqrt(2), rel=1e-6)
    assert abs(B_function(above) - B_function(below)) < 1e-6
    exact = quad(lambda v: 2 * v**2 / (1 + v**4), 0.5, 2.0)[0]
    assert B_function(2.0) - B_function(0.5) == pytest.approx(exact, rel=1e-12)
    assert B_printed(2.0) - B_printed(0.5) < 0           # the printed form: negative time


# --------------------------------------------------------------------------- Fig. 6
def _decelerate(h_rows, rho, g=32.174, WS=60.0, CD0=0.015, K=0.042, V1=750.0, V2=300.0):
    """Level flight at constant altitude: dV/dt = -g D/W, D/W = (CD0 q + K (W/S)^2 / q)/(W/S),
    q = rho V^2 / 2; dX/dt = V; stop at V = V2."""
    def rhs(t, y):
        X, V = y
        q = 0.5 * rho * V * V
        return [V, -g * (CD0 * q + K * WS**2 / q) / WS]
    hit = lambda t, y: y[1] - V2  # noqa: E731
    hit.terminal = True
    sol = solve_ivp(rhs, (0, 5000), [0, V1], events=hit, method="DOP853", rtol=1e-12, atol=1e-9)
    return sol.y_events[0][0][0], sol.t_events[0][0]


def test_fig06_distance_and_time_match_time_integration(figure):
    _, res = figure(6)
    h, X_mi, t_s = res.column("h_ft"), res.column("X_mi"), res.column("t_s")
    rho = res.column("rho_slug_ft3")
    for k in (0, 100, 200, 300, 400):
        X, t = _decelerate(h[k], rho[k])
        assert X / 5280 == pytest.approx(X_mi[k], rel=1e-8)
        assert t == pytest.approx(t_s[k], rel=1e-8)


def test_fig06_standard_atmosphere_values():
    """Density against published 1976 US Standard Atmosphere values (geopotential altitude):
    1.2250 kg/m^3 at sea level, 0.36392 at 11 km, 0.088035 at 20 km."""
    from glidecli.solver.atmosphere import density_slug_ft3
    to_si = 1 / 0.0019403203
    assert density_slug_ft3(0.0) * to_si == pytest.approx(1.2250, rel=1e-4)
    assert density_slug_ft3(11000 / 0.3048) * to_si == pytest.approx(0.36392, rel=1e-4)
    assert density_slug_ft3(20000 / 0.3048) * to_si == pytest.approx(0.088035, rel=1e-4)


def test_fig06_report_claims_15_and_24_miles(figure):
    """Report, Sec. 4.4: 'about 15 miles at sea level and about 24 miles at 30,000 ft', and
    'both the distance and the time increase with the altitude'."""
    _, res = figure(6)
    h, X = res.column("h_ft"), res.column("X_mi")
    assert X[h == 0][0] == pytest.approx(15.13, abs=0.01)
    assert X[h == 30000][0] == pytest.approx(24.19, abs=0.01)
    assert abs(X[h == 0][0] / 15 - 1) < 0.02 and abs(X[h == 30000][0] / 24 - 1) < 0.02
    # 'both increase with the altitude' holds only below about 34,500 ft: above it the final
    # speed V2 = 300 ft/s lies ever further below the reference speed of Sec. 4.4 and both
    # turn over (time at 34,500 ft, distance at 37,800 ft, on the 100-ft grid)
    t = res.column("t_s")
    low = h <= 34000
    assert np.all(np.diff(X[low]) > 0) and np.all(np.diff(t[low]) > 0)
    assert h[np.argmax(t)] == pytest.approx(34500, abs=200)
    assert h[np.argmax(X)] == pytest.approx(37800, abs=200)
    assert X[-1] < X.max() and t[-1] < t.max()


def test_erratum_eq14_the_scale_factor_is_g(figure):
    """ERRATA Eq. (14): xi = X g / V_R^2 (not X E / V_R^2).  Integrate the dimensional Eqs.
    (1)-(4) at zero lift (D/W = V^2/V_R^2 by Eq. 29) in feet and seconds and scale the range
    with g: it is Fig. 4's xi_lim.  With the printed factor E (= 0 at zero lift) xi would vanish."""
    _, res = figure(4)
    g, VR = 32.174, 300.0
    for k in (50, 199, 350):
        u1, xi_lim = res.column("u1")[k], res.column("xi_lim")[k]

        def rhs(t, y):
            X, h, V, gam = y
            return [V * np.cos(gam), V * np.sin(gam), -g * np.sin(gam) - g * V**2 / VR**2,
                    -g * np.cos(gam) / V]

        sol = solve_ivp(rhs, (0, 200 * VR / g), [0, 0, u1 * VR, 0], method="DOP853",
                        rtol=1e-12, atol=1e-10)
        assert sol.y[0, -1] * g / VR**2 == pytest.approx(xi_lim, rel=1e-8)



# --------------------------------------------------------------------------- the checks' door
def test_a_failed_integration_in_the_checks_raises_naming_the_figure(figure, spec, monkeypatch):
    """The checks of Figs. 1-6 integrate through glidecli.motion.integrate: a run that does not
    reach its end (here: an evaluation budget far too small) is an IntegrationError that names
    the figure and curve, and verify turns it into a failed row, never a number."""
    import glidecli.checks.homogeneous as checks
    from glidecli.checks import check_subject, failures, verify_figure
    from glidecli.motion import IntegrationError

    fig = check_subject(spec, 2)      # what the check receives
    with pytest.raises(IntegrationError, match=r"^fig 2, C = -5: more than 50 evaluations"):
        checks.verify02(fig, spec.constants, budget=50)
    fig = check_subject(spec, 4)      # what the check receives
    with pytest.raises(IntegrationError, match=r"^fig 4, u1 = 0\.01: more than 50 "):
        checks.verify04(fig, spec.constants, budget=50)
    fig = check_subject(spec, 6)      # what the check receives
    with pytest.raises(IntegrationError, match=r"^fig 6, h = 0 ft: more than 50 evaluations"):
        checks.verify06(fig, spec.constants, budget=50)

    door = checks.integrate
    monkeypatch.setattr(checks, "integrate", lambda *a, **k: door(*a, **{**k, "budget": 50}))
    rows = verify_figure(spec, 1)
    assert len(rows) == 1 and failures(rows) == rows and rows[0].measure == "error"
    assert "integration failed: fig 1, C = -2, forwards: more than 50 evaluations" in rows[0].note


# --------------------------------------------------------------------------- exact zeros
def test_fig02_asymptote_is_exactly_zero_at_C_0(figure):
    """Issue "The newcomer's path": gamma_a(0) = 0 exactly (the right side of the asymptote
    equation is odd in gamma), not -3.6e-59 from a bisection bracket closing around it; and
    the CSV writes it as 0."""
    from glidecli.solver.homogeneous import asymptotic_inclination
    from glidecli.writers.csvfile import csv_text

    _, res = figure(2)
    C, ga = res.column("C"), res.column("gamma_a_deg")
    assert C[100] == 0.0 and ga[100] == 0.0
    assert np.all(ga[C < 0] < 0) and np.all(ga[C > 0] > 0)
    assert asymptotic_inclination(0.0) == 0.0
    assert asymptotic_inclination(np.array([-0.0, 0.0, 1.0]))[:2].tolist() == [0.0, 0.0]
    assert "\n0,0\n" in csv_text(res).replace("\r\n", "\n")


def test_other_exact_zeros_of_the_section(figure):
    """The other points of Figs. 1-6 that are exactly 0 (or 1) by construction: the launch
    point of Fig. 3, A(0) = B(0) = 0 in Fig. 5, u = 1 at the vertical dive of Fig. 1."""
    _, res = figure(3)
    for mask in curves_of(res, "u1").values():
        assert res.column("xi")[mask][0] == 0.0 and res.column("eta")[mask][0] == 0.0
        assert res.column("gamma_deg")[mask][0] == 0.0
    _, res = figure(5)
    assert res.column("u")[0] == 0 and res.column("A")[0] == 0.0 and res.column("B")[0] == 0.0
    _, res = figure(1)
    locus = [c for c in res.curves if c.label and c.label.startswith("minimum speed")][0]
    assert locus.y[-1] == 0.0 and not np.signbit(locus.y[-1])      # sqrt(-sin 0), not -0.0


# --------------------------------------------------------------------------- presentation
def test_fig01_asymptote_guides_at_gamma_a_of_each_curve(figure):
    """Fig. 1: a thin vertical line in each curve's colour at its asymptote gamma_a(C), the
    solver's value (Fig. 2), and every curve ends left of it."""
    from glidecli.solver.homogeneous import asymptotic_inclination

    fig, res = figure(1)
    lines = [c for c in res.curves if c.label is None]
    assert len(lines) == len(fig.family)
    for k, (C, line) in enumerate(zip(fig.family, lines)):
        assert line.group == k and line.width < 1 and line.style == "dotted"
        assert np.all(line.x == asymptotic_inclination(C) / DEG)
        assert res.column("gamma_deg")[res.column("C") == C][-1] < line.x[0]
    assert "asymptotes" in res.note and "300 ft/s" in res.note


def test_fig03_is_drawn_with_equal_scales(figure):
    _, res = figure(3)
    assert res.aspect == "equal"


def test_fig06_marks_are_the_solvers_maxima(figure, spec):
    """Fig. 6: the marked maxima of the distance and the time are the solver's
    (deceleration_maxima: roots of the derivative of Eqs. 43-44 over V_R), they are maxima of
    the closed form, and they agree with the claims' dense 1-ft scan (37,827 and 34,491 ft)."""
    from glidecli.solver.atmosphere import density_slug_ft3
    from glidecli.solver.homogeneous import deceleration_maxima, level_deceleration
    from glidecli.statements.homogeneous import jet_transport_turnover

    fig, res = figure(6)
    p = fig.params
    hX, ht = deceleration_maxima(p.V1_ft_s, p.V2_ft_s, p.wing_loading_lb_ft2, p.CD0,
                                 p.K)
    mX, mt = res.marks
    assert (mX.x, mX.axis, mX.group) == (hX, 0, 0) and (mt.x, mt.axis, mt.group) == (ht, 1, 1)

    def Xt(h):
        return level_deceleration(p.V1_ft_s, p.V2_ft_s, density_slug_ft3(np.asarray(h)),
                                  p.wing_loading_lb_ft2, p.CD0, p.K, 32.174)

    assert mX.y == Xt(hX)[0] / 5280 and mt.y == Xt(ht)[1]
    X, _ = Xt([hX - 10, hX, hX + 10])
    _, t = Xt([ht - 10, ht, ht + 10])
    assert X[1] > X[0] and X[1] > X[2] and t[1] > t[0] and t[1] > t[2]
    scan_X, scan_t = jet_transport_turnover(spec)
    assert abs(hX - scan_X) <= 1 and abs(ht - scan_t) <= 1
    assert hX == pytest.approx(37827, abs=1) and ht == pytest.approx(34491, abs=1)
    assert np.max(res.column("X_mi")) <= mX.y and np.max(res.column("t_s")) <= mt.y


def test_fig06_shading_where_CL_at_V2_exceeds_CL_max(figure):
    """Fig. 6: the band above the altitude where level flight at V2 needs C_L = CL_max
    (Eq. 38); the new CSV column CL2 is that lift coefficient, 2 (W/S)/(rho V2^2)."""
    from glidecli.solver.atmosphere import density_slug_ft3
    from glidecli.solver.homogeneous import stall_altitude

    fig, res = figure(6)
    p = fig.params
    assert p.CL_max == 1.5
    h, rho, CL2 = res.column("h_ft"), res.column("rho_slug_ft3"), res.column("CL2")
    assert res.columns[-1] == "CL2"
    np.testing.assert_allclose(CL2, 2 * 60 / (rho * 300.0**2), rtol=1e-14)
    (span,) = res.spans
    h_stall = stall_altitude(p.V2_ft_s, p.wing_loading_lb_ft2, p.CL_max)
    assert (span.lo, span.hi, span.axis) == (h_stall, h[-1], "x")
    assert 2 * 60 / (density_slug_ft3(h_stall) * 300.0**2) == pytest.approx(1.5, rel=1e-12)
    assert h_stall == pytest.approx(30012, abs=1)
    assert np.all(CL2[h > h_stall] > 1.5) and np.all(CL2[h < h_stall] < 1.5)


def test_notes_state_the_reference_speed(figure, tmp_path):
    """Each figure states its normalisation and reference speed; the number comes from the
    spec (a changed reference speed in the params changes the note)."""
    for n in (1, 2, 3, 4, 5, 6):
        assert figure(n)[1].note
    assert "V_R$ = 300 ft/s" in figure(4)[1].note
    assert "291 ft/s at 0 ft" in figure(6)[1].note
    _, res = _compute_with(tmp_path, 4, "    params: {reference_speed_ft_s: 300}\n    plot: "
                           "{xlabel: 'initial", "    params: {reference_speed_ft_s: 250}\n"
                           "    plot: {xlabel: 'initial")
    assert "V_R$ = 250 ft/s" in res.note


# --------------------------------------------------------------------------- hardening
def _spec_with(tmp_path, old, new):
    from glidecli.spec import default_spec_text, load_spec

    text = default_spec_text()
    assert text.count(old) == 1, old
    path = tmp_path / "spec.yaml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    return load_spec(path), path


def _compute_with(tmp_path, n, old, new):
    from glidecli.pipeline import compute

    spec, _ = _spec_with(tmp_path, old, new)
    return compute(spec, n)


FAMILY1 = "    family: {C: [-2, -1, 0, 0.25, 1, 4]}"
GRID1 = "      gamma_deg: {start: -90, n: 400}"
BAD = [
    (1, FAMILY1, "    family: {C: [1e300]}", "family.C[0]", "<= 100"),
    (1, FAMILY1, "    family: {C: [%s]}" % ", ".join(str(i / 10) for i in range(51)), "family.C",
     "at most 50 curves"),
    (1, GRID1, "      gamma_deg: {start: -90, n: 1000000}", "grid.gamma_deg.n", "at most 20,000"),
    (1, GRID1, "      gamma_deg: {start: 0, n: 400}", "grid.gamma_deg.start", "C = -2 ends at"),
    (1, "    params: {u_clip: 3,", "    params: {u_clip: 1e6,", "params.u_clip", "<= 100"),
    (1, "reference_speed_ft_s: 300}   #", "reference_speed_ft_s: 1e6}   #",
     "params.reference_speed_ft_s", "<= 1000"),
    (2, "      C: {start: -5, stop: 10, n: 301}", "      C: {start: -5, stop: 1e300, n: 301}",
     "grid.C.stop", "<= 10000"),
    (3, "    params: {eta_cut: -3,", "    params: {eta_cut: -1e300,", "params.eta_cut", ">= -4"),
    (3, "    family: {u1: [0.5, 1, 2]}", "    family: {u1: [1e-300]}", "family.u1[0]", ">= 0.3"),
    (3, "      gamma_deg: {start: 0, n: 400}", "      gamma_deg: {start: 0, n: 5}",
     "grid.gamma_deg.n", "at least 20"),
    (4, "      u1: {start: 0.01, stop: 5, n: 400}", "      u1: {start: 0.01, stop: 1e300, n: 400}",
     "grid.u1.stop", "<= 100"),
    (5, "      u: {start: 0, stop: 3, n: 301}", "      u: {start: 0, stop: 1e300, n: 301}",
     "grid.u.stop", "<= 100"),
    (6, "      CD0: 0.015", "      CD0: 1e-320", "params.CD0", ">= 0.001"),
    (6, "      K: 0.042", "      K: 1e300", "params.K", "<= 1"),
    (6, "      V1_ft_s: 750", "      V1_ft_s: 1e300", "params.V1_ft_s", "<= 3000"),
    (6, "      V2_ft_s: 300", "      V2_ft_s: 1e-300", "params.V2_ft_s", ">= 1"),
    (6, "      wing_loading_lb_ft2: 60", "      wing_loading_lb_ft2: 1e-300",
     "params.wing_loading_lb_ft2", ">= 1"),
    (6, "      CL_max: 1.5 ", "      CL_max: 0 ", "params.CL_max", "> 0"),
    (6, "      h_ft: {start: 0, stop: 40000, n: 401}", "      h_ft: {start: 0, stop: 40000, "
     "n: 30000}", "grid.h_ft.n", "at most 20,000"),
]


@pytest.mark.parametrize("n, old, new, key, text", BAD, ids=[f"{b[0]}-{b[3]}" for b in BAD])
def test_bounds_are_spec_errors_at_their_key(tmp_path, n, old, new, key, text):
    """Issue "Hardening": each value where the closed forms overflow or lose their accuracy, or
    the work explodes, is a SpecError at its key that says the range (and the default spec
    passes: see the figure tests above)."""
    from glidecli.pipeline import compute
    from glidecli.spec import SpecError

    spec, _ = _spec_with(tmp_path, old, new)
    with pytest.raises(SpecError) as info:
        compute(spec, n)
    assert info.value.key == f"figures.{n}.{key}"
    assert text in info.value.message


def test_a_bad_value_exits_2_with_one_line_naming_the_key(tmp_path, capsys):
    from glidecli.cli import main

    _, path = _spec_with(tmp_path, "      wing_loading_lb_ft2: 60",
                         "      wing_loading_lb_ft2: 1e-300")
    with pytest.raises(SystemExit) as done:
        main(["fig", "6", "--spec", str(path), "--out", str(tmp_path / "out"), "-q"])
    err = capsys.readouterr().err.strip().splitlines()
    assert done.value.code == 2 and len(err) == 1
    assert "figures.6.params.wing_loading_lb_ft2: must be >= 1" in err[0]
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("n, old, new", [
    (1, FAMILY1 + "\n    grid:\n" + GRID1 + "     # stop: where u reaches u_clip (before the "
     "asymptote)\n    params: {u_clip: 3,", "    family: {C: [-100, 100]}\n    grid:\n"
     "      gamma_deg: {start: -90, n: 400}\n    params: {u_clip: 100,"),
    (2, "      C: {start: -5, stop: 10, n: 301}", "      C: {start: -10000, stop: 10000, n: 21}"),
    (3, "    family: {u1: [0.5, 1, 2]}\n    grid:\n      gamma_deg: {start: 0, n: 400}       "
     "# stop: where eta reaches eta_cut\n    params: {eta_cut: -3,",
     "    family: {u1: [0.3, 10]}\n    grid:\n      gamma_deg: {start: 0, n: 20}\n"
     "    params: {eta_cut: -4,"),
    (4, "      u1: {start: 0.01, stop: 5, n: 400}", "      u1: {start: 0.01, stop: 100, n: 50}"),
    (5, "      u: {start: 0, stop: 3, n: 301}", "      u: {start: 0, stop: 100, n: 50}"),
    (6, "      wing_loading_lb_ft2: 60\n      CD0: 0.015\n      K: 0.042\n      V1_ft_s: 750\n"
     "      V2_ft_s: 300", "      wing_loading_lb_ft2: 1\n      CD0: 1\n      K: 0.001\n"
     "      V1_ft_s: 3000\n      V2_ft_s: 1"),
    (6, "      wing_loading_lb_ft2: 60\n      CD0: 0.015\n      K: 0.042\n      V1_ft_s: 750\n"
     "      V2_ft_s: 300", "      wing_loading_lb_ft2: 500\n      CD0: 0.001\n      K: 1\n"
     "      V1_ft_s: 3000\n      V2_ft_s: 2999"),
], ids=["1", "2", "3", "4", "5", "6-light", "6-heavy"])
def test_the_corners_of_the_bounds_compute(tmp_path, n, old, new):
    """At the ends of the admitted ranges every figure still computes finite values."""
    _, res = _compute_with(tmp_path, n, old, new)
    assert np.isfinite(res.data[~np.isnan(res.data)]).all() and len(res.data)
    if n == 3:       # eta reaches the cut to 1e-8 even at the corners
        for mask in curves_of(res, "u1").values():
            assert res.column("eta")[mask][-1] == pytest.approx(-4, abs=1e-8)
    if n == 2:
        assert np.all(np.abs(res.column("gamma_a_deg")) < 90)


@pytest.mark.slow
def test_fig04_overlay_stops_at_the_vertical_and_matches_verify(figure, spec):
    """'fig 4 --overlay made fast': each overlay run stops at the vertical (an event) instead
    of integrating to t = 200 (about 1,300 evaluations instead of 46,000), and gives the
    range of verify's runs to plot accuracy (1e-8)."""
    import glidecli.checks.homogeneous as checks

    fig, _ = figure(4)
    s = checks._density_scale(fig, spec.constants)
    for u1 in (0.01, 1.0, 5.0):
        fast = checks._vertical_range_overlay(u1, s, "test")
        assert fast == pytest.approx(checks._vertical_range(u1, s, "test"), rel=1e-8)
    # a budget of 3,000 evaluations is enough for one overlay run
    monkey = checks.OVERLAY_BUDGET
    try:
        checks.OVERLAY_BUDGET = 3000
        checks._vertical_range_overlay(5.0, s, "test")
    finally:
        checks.OVERLAY_BUDGET = monkey
    from glidecli.checks import check_subject

    curves = checks.overlay04(check_subject(spec, 4), spec.constants)
    assert len(curves) == 1 and len(curves[0].x) == 40


def test_verify_runs_stop_where_the_checked_inclinations_end(figure, spec):
    """Verify's zero-lift runs of Figs. 1, 3 and 4 end at the lowest inclination they are
    checked at, not at t = 200: a validation path run on past the vertical falls into ever
    denser air, where it is stiff (Fig. 4's took ~46,000 evaluations each, its whole verify
    seconds).  The same answers within 5,000 evaluations per run, where those runs needed
    more than 20,000."""
    import glidecli.checks.homogeneous as checks

    fig, _ = figure(4)
    s = checks._density_scale(fig, spec.constants)
    for u1 in (0.01, 1.0, 5.0, 100.0):
        for scale in (0.0, s):
            assert np.isfinite(checks._vertical_range(u1, scale, "test", budget=5000))
    gammas = np.radians([-10.0, -45.0, -89.0])
    out = checks.runs_through(1.0, 0.0, gammas, s, "test", budget=5000)
    assert np.all(np.isfinite(out))
    # the states are those of the run integrated to t = 200 (and bisected on its dense output)
    path = checks.zero_lift_path(1.0, 0.0, 200.0, s)
    np.testing.assert_allclose(out, checks.states_at_inclinations(path, gammas), rtol=1e-10)


def test_a_given_grid_stop_cuts_the_curves(tmp_path):
    """Figs. 1 and 3 compute where each curve ends; a stop in the spec cuts them earlier
    (it was silently ignored before)."""
    _, res = _compute_with(tmp_path, 1, GRID1, "      gamma_deg: {start: -90, stop: -50, n: 50}")
    for C, mask in curves_of(res, "C").items():
        end = res.column("gamma_deg")[mask][-1]
        assert end == -50 or (C == -2 and end < -50)
    _, res = _compute_with(tmp_path, 3, "      gamma_deg: {start: 0, n: 400}",
                           "      gamma_deg: {start: 0, stop: -45, n: 400}")
    for mask in curves_of(res, "u1").values():
        assert res.column("gamma_deg")[mask][-1] == -45
