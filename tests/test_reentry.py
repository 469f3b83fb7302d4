"""Figs. 12-21 (Sec. 5.3, re-entry of a ballistic missile) against independent numerical
solutions written here:

* Eq. (62-3) (Eqs. 45 with the inclination held fixed) integrated in altitude from a high entry,
  du/d eta = -K_D sigma u / sin g - 1/u, with events at the velocity maximum (du/d eta = 0)
  and at the deceleration maximum (d(u^2 sigma)/d eta = 0), brute-force maxima over each path;
* the unsimplified Eqs. (45) (gamma free, zero lift) integrated in time;
* Ei(x) by quadrature, gamma_E + ln x + int_0^x (e^t - 1)/t dt (not scipy.special.expi).

The right-hand sides are written here; they are integrated through glidecli's one door to the
integrator, :func:`glidecli.motion.integrate` (DOP853, named events, no silent failure).

The entry state of a curve with constant C is eps1 = [C + Ei(pi1)] exp(-pi1) at pi1 = K_B sigma1
(ERRATA on Eq. 68).  Nothing here takes an expected value from glidecli's solver.
"""
import math

import numpy as np
import pytest
from helpers import curves_of
from scipy.integrate import quad

from glidecli.checks import check_subject, overlay_function, verify_function
from glidecli.motion import IntegrationError, event, integrate
from glidecli.pipeline import validate_all
from glidecli.solver import reentry as rs
from glidecli.spec import Constants, SpecError, load_spec
from glidecli.statements import reentry as claims_53

TIGHT = "tight_small"     # DOP853, rtol 1e-12, atol 1e-14
ETA1 = 14.0               # entry altitude of the fixed-inclination runs: pi1 = K_B e^-14
GAMMA1 = math.radians(-30.0)


def ei_ref(x):
    """Ei(x), x > 0, by quadrature (independent of scipy.special.expi)."""
    return np.euler_gamma + math.log(x) + quad(lambda t: math.expm1(t) / t if t else 1.0,
                                               0.0, x, epsabs=0.0, epsrel=1e-13, limit=200)[0]


def entry_speed(C, pi1):
    return math.sqrt(2.0 * (C + ei_ref(pi1)) * math.exp(-pi1))


def fixed_inclination_run(C, K_B, eta1=ETA1, gamma1=GAMMA1, x=0.0, light=False):
    """Eq. (62-3) in altitude, inclination fixed at gamma1, K_B = K_B1 / sigma^x (x = 0:
    constant), from the entry state of constant C (pi1 = K_B1 sigma1^(1-x)/(1-x) for x > 0);
    the state is ln u (relative accuracy where a light body's speed falls to e^-50).
    Events: "vmax" velocity maximum, "amax" extremum of K_B(sigma) sigma u^2 (the
    deceleration)."""
    s1 = math.exp(-eta1)
    if x == 0.0:
        u1 = entry_speed(C, K_B * s1)
    else:
        p1 = K_B * s1 ** (1 - x) / (1 - x)
        u1 = math.sqrt(2.0 * (C + ei_ref(p1)) * math.exp(-p1) / (1 - x))
    if light:
        u1 = math.sqrt(2.0 * C * math.exp(-K_B * s1))

    def rhs(eta, y):               # d ln u / d eta = -K_D sigma / sin g - 1/u^2
        sigma = math.exp(-eta)
        K_D = -0.5 * K_B * sigma ** (-x) * math.sin(gamma1)
        return [-K_D * sigma / math.sin(gamma1) - (0.0 if light else math.exp(-2.0 * y[0]))]

    def vmax(eta, y):
        return rhs(eta, y)[0]

    def amax(eta, y):            # d/d eta of ln(sigma^(1-x) u^2)
        return 2.0 * rhs(eta, y)[0] - (1.0 - x)

    return integrate(rhs, (eta1, 0.0), [math.log(u1)], dense=True, profile=TIGHT,
                     events=[event("vmax", vmax), event("amax", amax)],
                     what=f"test: Eq. (62-3), C = {C:g}, K_B = {K_B:g}, x = {x:g}")


def speed(run, eta):
    """u at altitudes ``eta`` of a :func:`fixed_inclination_run`."""
    return np.exp(run(np.asarray(eta, dtype=float))[0])


def alpha_of(run, eta, K_B, x=0.0):
    """alpha = u'/sin g = -1 - K_D u^2 sigma / sin g (Eq. 72) along a fixed-inclination run."""
    eta = np.asarray(eta, dtype=float)
    return -1.0 + 0.5 * K_B * np.exp(-eta) ** (1 - x) * speed(run, eta) ** 2


def largest_alpha(run, K_B, x=0.0):
    """Brute force: the largest alpha over the events and both ends of a run; also whether it
    lies at the sea-level end."""
    etas = np.concatenate([run.events["amax"][0], [run.t[0], run.t[-1]]])
    vals = alpha_of(run, etas, K_B, x)
    k = int(np.argmax(vals))
    return float(vals[k]), etas[k] == run.t[-1]


def full_run(C, K_B, gamma1, eta1=12.0, t_end=200.0):
    """Eqs. (45), zero lift, gamma free, in time: xi' = u cos g, eta' = u sin g,
    u' = -sin g - K_D u^2 sigma, u g' = -cos g; from the entry state of C, to the ground.
    Events: ground (terminal), velocity maximum, extremum of the deceleration."""
    K_D = -0.5 * K_B * math.sin(gamma1)
    u1 = entry_speed(C, K_B * math.exp(-eta1))

    def rhs(t, y):
        xi, eta, u, g = y
        return [u * math.cos(g), u * math.sin(g), -math.sin(g) - K_D * u * u * math.exp(-eta),
                -math.cos(g) / u]

    def ground(t, y):
        return y[1]

    def vmax(t, y):
        return rhs(t, y)[2]

    def decel_rate(t, y):
        xi, eta, u, g = y
        sigma, up = math.exp(-eta), rhs(t, y)[2]
        return math.cos(g) ** 2 / u - K_D * sigma * (2 * u * up - u**3 * math.sin(g))

    # require_terminal: an IntegrationError if the run did not reach the ground
    sol = integrate(rhs, (0.0, t_end), [0.0, eta1, u1, gamma1], dense=True, profile=TIGHT,
                    events=[event("ground", ground, terminal=True), event("vmax", vmax),
                            event("decel", decel_rate)],
                    require_terminal=True, what=f"test: Eqs. (45), C = {C:g}, K_B = {K_B:g}")
    decel = [(math.sin(y[3]) + K_D * y[2] ** 2 * math.exp(-y[1])) / -math.sin(gamma1)
             for y in sol.events["decel"][1]]
    return sol, max(y[2] for y in sol.events["vmax"][1]), max(decel)


def rows(res, family_col, value):
    return curves_of(res, family_col)[value]


# --------------------------------------------------------------------------- Ei and extremes
def test_scaled_exponential_integral_is_accurate_to_the_far_end():
    """exp(-x) Ei(x) against the quadrature Ei up to x = 40, then beyond the overflow of
    exp(x) by integrating its own ODE y' = 1/x - y from x = 40 to 1000 (the asymptotic series
    of the solver takes over at 50)."""
    for x in (1e-4, 0.2, 0.3725, 1.0, 3.0, 10.0, 40.0):
        assert rs.expi_scaled(x) == pytest.approx(ei_ref(x) * math.exp(-x), rel=2e-14, abs=1e-300)
    # tighter than every profile: the values fall to 1e-3 and are compared at 1e-11
    sol = integrate(lambda x, y: [1.0 / x - y[0]], (40.0, 1000.0), [ei_ref(40.0) * math.exp(-40.0)],
                    dense=True, profile="tight", rtol=1e-13, atol=1e-16,
                    what="test: y' = 1/x - y, y = exp(-x) Ei(x)")
    xs = np.array([49.0, 50.0, 51.0, 80.0, 300.0, 1000.0])
    np.testing.assert_allclose(rs.expi_scaled(xs), sol(xs)[0], rtol=1e-11)
    # the gravity part of Eq. (73) where it would cancel: x e^-x Ei(x) - 1 -> 1/x + 2/x^2 + 6/x^3
    big = np.array([200.0, 1000.0, 1e5])
    np.testing.assert_allclose(rs.expi_scaled_excess(big),
                               1 / big + 2 / big**2 + 6 / big**3 + 24 / big**4, rtol=1e-7)
    assert np.all(np.isfinite(rs.deceleration(np.array([700.0, 800.0, 1e4]), 1e4)))


@pytest.mark.parametrize("C", [1.0, 10.0, 1e3, 1e4])
def test_roots_of_eqs_70_and_74_hold_for_C_from_1_to_1e4(C):
    """The roots satisfy the printed Eqs. (70) and (74) with the quadrature Ei, and pi - 1 keeps
    its relative precision when pi -> 1 (C = 1e4: pi - 1 ~ e/C)."""
    p = float(rs.velocity_max_point(C))
    assert math.exp(p) / p - ei_ref(p) == pytest.approx(C, rel=1e-12)
    d = float(rs.deceleration_max_excess(C))
    pi = 1.0 + d
    assert d > 0
    assert math.exp(pi) / d - ei_ref(pi) == pytest.approx(C, rel=1e-12)
    # at large C the root approaches e/(C + Ei(1) - e)  (expansion of Eq. 74 about pi = 1)
    if C >= 1e3:
        assert d == pytest.approx(math.e / (C + ei_ref(1.0) - math.e), rel=30 / C)


# --------------------------------------------------------------------------- Figs. 12, 13
@pytest.mark.parametrize("n", [12, 13])
def test_fig12_13_velocity_matches_eq62_integrated_from_high_entry(figure, n):
    """Eq. (62-3) at fixed inclination from eta1 = 14 (K_B = 10): u/sqrt(2C) at every CSV point
    of the path (pi from 8e-6 to 10) against Eq. (69), and the light body (ODE without gravity)
    against Eq. (80)."""
    fig, res = figure(n)
    (C,) = fig.family
    K_B = 10.0
    pi = res.column("pi")
    run = fixed_inclination_run(C, K_B)
    u = speed(run, np.log(K_B / pi))
    np.testing.assert_allclose(res.column("u_over_sqrt2C"), u / math.sqrt(2 * C), rtol=1e-9)
    light = fixed_inclination_run(C, K_B, light=True)
    np.testing.assert_allclose(res.column("u_over_sqrt2C_light"),
                               speed(light, np.log(K_B / pi)) / math.sqrt(2 * C), rtol=1e-9)
    unit = math.sqrt(23200 * 32.174)
    np.testing.assert_allclose(res.column("V_ft_s"), u * unit, rtol=1e-9)


def test_fig16_deceleration_matches_eq62_integrated_from_high_entry(figure):
    """alpha/C (Eq. 73) and the light body alpha/C (Eq. 82 corrected) against alpha = u'/sin g
    along the integrated paths; alpha crosses zero at the velocity maximum, so compared in
    absolute terms (its peak is ~1/e; the ODE's own global error at rtol 1e-12 is ~1e-11)."""
    fig, res = figure(16)
    K_B = 10.0
    for C in fig.family:
        m = rows(res, "C", C)
        pi = res.column("pi")[m]
        run = fixed_inclination_run(C, K_B)
        alpha = alpha_of(run, np.log(K_B / pi), K_B)
        np.testing.assert_allclose(res.column("alpha_over_C")[m], alpha / C, rtol=0, atol=1e-10)
        light = fixed_inclination_run(C, K_B, light=True)
        alpha_l = 0.5 * pi * speed(light, np.log(K_B / pi)) ** 2        # no gravity term
        np.testing.assert_allclose(res.column("alpha_over_C_light")[m], alpha_l / C,
                                   rtol=0, atol=1e-10)
        # alpha vanishes where the velocity is largest (alpha = eps pi - 1, eps = 1/pi there)
        eta_v = run.events["vmax"][0][0]
        assert abs(alpha_of(run, eta_v, K_B)) < 1e-9


# --------------------------------------------------------------------------- Figs. 14-18
def _csv_C_points(res, k=6):
    C = res.column("C")
    return np.unique(np.r_[np.linspace(0, C.size - 1, k).astype(int), [1, C.size - 2]])


def test_fig14_15_velocity_maximum_by_event_location(figure):
    """The velocity maximum located by an event on the integrated path (entry at pi1 = 0.01/C,
    well above the maximum at pi ~ 1/C, with a real entry speed even for C = 10): its pi
    against the root of Eq. (70) (Fig. 14), its speed against Eq. (71) (Fig. 15)."""
    _, r14 = figure(14)
    _, r15 = figure(15)
    K_B = 1.0
    for i in _csv_C_points(r14):
        C = r14.column("C")[i]
        run = fixed_inclination_run(C, K_B, eta1=math.log(K_B * C / 1e-2))   # pi1 = 0.01/C
        eta_v, u_v = run.events["vmax"][0][0], math.exp(run.events["vmax"][1][0][0])
        assert r14.column("pi_umax")[i] == pytest.approx(K_B * math.exp(-eta_v), rel=1e-9)
        assert r15.column("C")[i] == C
        assert r15.column("u_max")[i] == pytest.approx(u_v, rel=1e-10)
        assert r15.column("u_max_over_sqrt2C")[i] == pytest.approx(u_v / math.sqrt(2 * C),
                                                                   rel=1e-10)


def test_fig17_18_deceleration_maximum_by_event_location(figure):
    """The deceleration maximum located by an event: pi (> 1) against the root of Eq. (74)
    (Fig. 17) and alpha against Eq. (75) (Fig. 18)."""
    _, r17 = figure(17)
    _, r18 = figure(18)
    K_B = 5.0
    for i in _csv_C_points(r17):
        C = r17.column("C")[i]
        run = fixed_inclination_run(C, K_B, eta1=math.log(K_B * C / 1e-2))
        (eta_a,) = run.events["amax"][0]
        pi_a = K_B * math.exp(-eta_a)
        a = float(alpha_of(run, eta_a, K_B))
        assert pi_a > 1
        assert r17.column("pi_alphamax")[i] == pytest.approx(pi_a, rel=1e-9)
        assert r18.column("alpha_max")[i] == pytest.approx(a, rel=1e-9)
        assert r18.column("alpha_max_over_C")[i] == pytest.approx(a / C, rel=1e-9)
        assert a == pytest.approx(1 / (pi_a - 1), rel=1e-8)      # Eq. (75)
    # alpha_max/C tends to 1/e from below (light-body limit, Eq. 84)
    ratio = r18.column("alpha_max_over_C")
    assert np.all(np.diff(ratio) > 0) and ratio[-1] < math.exp(-1) and ratio[-1] > 0.3675


# --------------------------------------------------------------------------- Fig. 19
def test_fig19_envelope_against_brute_force_on_both_sides_of_the_boundary(figure):
    """For every C: CSV points far left, near the knee on both sides, and far right against the
    brute-force largest alpha over the integrated path; at_sea_level against where it occurs;
    alpha_boundary = 1/(K_B - 1), empty for K_B <= 1."""
    fig, res = figure(19)
    for C in fig.family:
        m = rows(res, "C", C)
        K_B = res.column("K_B")[m]
        knee = K_B[np.argmax(res.column("at_sea_level")[m] == 0)]   # first K_B with a maximum aloft
        i_knee = int(np.searchsorted(K_B, knee))
        picks = sorted({0, 40, i_knee - 2, i_knee - 1, i_knee, i_knee + 1, 250, K_B.size - 1})
        for i in picks:
            run = fixed_inclination_run(C, K_B[i])
            alpha, at_sea = largest_alpha(run, K_B[i])
            assert res.column("alpha_env")[m][i] == pytest.approx(alpha, rel=1e-9)
            assert res.column("at_sea_level")[m][i] == float(at_sea)
        b = res.column("alpha_boundary")[m]
        assert np.all(np.isnan(b[K_B <= 1]))
        np.testing.assert_allclose(b[K_B > 1], 1 / (K_B[K_B > 1] - 1), rtol=1e-14)


@pytest.mark.parametrize("C", [30.0, 100.0, 1000.0])
def test_fig19_just_below_and_just_above_the_knee(C):
    """The knee is where the deceleration maximum reaches sea level: K_B* = pi of the maximum
    (from an event on a run with a large K_B).  At K_B*(1 -+ 1e-4) the brute-force maximum lies
    at sea level / aloft, and equals the envelope; at the knee it lies on the boundary line
    alpha = 1/(K_B - 1) (ERRATA on Eq. 76)."""
    run = fixed_inclination_run(C, 20.0)
    knee = 20.0 * math.exp(-run.events["amax"][0][0])
    for K_B, sea in ((knee * (1 - 1e-4), True), (knee * (1 + 1e-4), False)):
        alpha, at_sea = largest_alpha(fixed_inclination_run(C, K_B), K_B)
        env, flag, _ = rs.largest_deceleration(C, K_B)
        assert at_sea == sea and bool(flag) == sea
        assert float(env) == pytest.approx(alpha, rel=1e-9)
    alpha, _ = largest_alpha(fixed_inclination_run(C, knee), knee)
    assert alpha == pytest.approx(1 / (knee - 1), rel=1e-8)


def test_fig19_light_envelope_against_the_light_body_ode(figure):
    """alpha_env_light: the largest drag deceleration of the light-body run (no gravity), which
    is C/e at pi = 1 for K_B >= 1 and C K_B e^-K_B at sea level below (Eqs. 84-85)."""
    fig, res = figure(19)
    for C in fig.family:
        m = rows(res, "C", C)
        K_B = res.column("K_B")[m]
        for i in (0, 120, 180, 300, K_B.size - 1):
            run = fixed_inclination_run(C, K_B[i], light=True)
            # the maximum aloft, or sea level
            etas = np.concatenate([run.events["amax"][0], [run.t[-1]]])
            best = np.max(0.5 * K_B[i] * np.exp(-etas) * speed(run, etas) ** 2)
            assert res.column("alpha_env_light")[m][i] == pytest.approx(best, rel=1e-9)
            assert (run.events["amax"][0].size == 1) == (K_B[i] > 1)


def test_erratum_inequality_76_alone_also_holds_without_a_maximum_aloft():
    """As printed, (76) C - exp(K_B)/(K_B - 1) + Ei(K_B) > 0 holds at K_B = 0.5, C = 100 (the
    first term dominates), yet the brute-force largest deceleration lies at sea level there:
    the test needs K_B > 1 as well (ERRATA)."""
    C, K_B = 100.0, 0.5
    assert C - math.exp(K_B) / (K_B - 1) + ei_ref(K_B) > 0
    assert rs.inequality_76(C, K_B) > 0
    alpha, at_sea = largest_alpha(fixed_inclination_run(C, K_B), K_B)
    assert at_sea
    assert not bool(rs.maximum_above_sea_level(C, K_B))
    # and with K_B > 1 it is the right test: K_B = 3 gives a maximum aloft, K_B = 1.01 not
    for K_B, aloft in ((3.0, True), (1.01, False)):
        lhs = C - math.exp(K_B) / (K_B - 1) + ei_ref(K_B)
        assert (lhs > 0) == aloft == (not largest_alpha(fixed_inclination_run(C, K_B), K_B)[1])


# --------------------------------------------------------------------------- Figs. 20, 21
@pytest.mark.parametrize("n", [20, 21])
def test_fig20_21_light_body_against_its_ode(figure, n):
    """The light-body ODE (Eq. 62-3 without gravity) from eta1 = 14 with C = eps1 exp(pi1):
    u/sqrt(2C) (Eq. 81) and alpha/C = K_D sigma u^2 / (-sin g) / C (Eq. 83) at the CSV points."""
    fig, res = figure(n)
    for K_B in fig.family:
        m = rows(res, "K_B", K_B)
        eta = res.column("eta")[m]
        C = 200.0
        run = fixed_inclination_run(C, K_B, light=True)
        u = speed(run, eta)
        if n == 20:
            np.testing.assert_allclose(res.column("u_over_sqrt2C")[m], u / math.sqrt(2 * C),
                                       rtol=1e-9)
        else:
            np.testing.assert_allclose(res.column("alpha_over_C")[m],
                                       0.5 * K_B * np.exp(-eta) * u * u / C, rtol=1e-9, atol=1e-300)
        np.testing.assert_allclose(res.column("h_ft")[m], eta * 23200, rtol=1e-14)


def test_claim_velocity_loss_below_5_percent_for_K_B_below_0_1(figure):
    """Fig. 20: "values of K_B < 0.1 yield ... velocity drops of less than 5%": at sea level
    (the largest drop) the K_B = 0.1 curve has lost 4.877%, K_B = 1 39%.  Holds."""
    _, res = figure(20)
    m = rows(res, "K_B", 0.1)
    assert 1 - res.column("u_over_sqrt2C")[m][0] == pytest.approx(0.0487705755, rel=1e-9)
    loss = claims_53.sea_level_velocity_loss(np.array([0.01, 0.05, 0.0999, 0.1, 0.1026, 1.0]))
    assert np.all(loss[:4] < 0.05) and loss[4] > 0.05
    assert loss[5] == pytest.approx(0.393469, rel=1e-5)
    run = fixed_inclination_run(100.0, 0.1, light=True)          # the ODE agrees
    assert 1 - math.exp(run.y[0][-1] - run.y[0][0]) == pytest.approx(0.04877, abs=1e-5)


# --------------------------------------------------------------------------- Sec. 5.3.2
@pytest.mark.parametrize("x", [0.2, 0.4, 0.6])
def test_variable_geometry_transformation_against_direct_integration(x):
    """Eq. (62-3) with K_B = K_B1 / sigma^x along the path, integrated directly: the transformed
    variables pi = K_B1 sigma^(1-x)/(1-x), eps = (1-x) u^2/2 satisfy Eq. (66) with the exact C
    of the entry state, and the largest alpha along the path is the solver's."""
    K_B1, C = 10.0, 100.0
    run = fixed_inclination_run(C, K_B1, x=x)
    eta = np.linspace(0.0, ETA1, 301)
    sigma = np.exp(-eta)
    u = speed(run, eta)
    p, eps = rs.variable_geometry_coordinates(sigma, u, K_B1, x)
    np.testing.assert_allclose(eps, [(C + ei_ref(pp)) * math.exp(-pp) for pp in p], rtol=1e-9)
    alpha, _ = largest_alpha(run, K_B1, x)
    u1 = math.exp(run.y[0][0])
    got, _, C_got = rs.variable_geometry_largest_deceleration(x, K_B1, u1, ETA1)
    assert C_got == pytest.approx(C, rel=1e-11)
    assert got == pytest.approx(alpha, rel=1e-9)


@pytest.mark.slow
def test_claim_x_0_4_gives_about_60_percent():
    """Sec. 5.3.2: x = 0.4 -> r ~ 0.6.  Exact ratios from direct integrations with K_B varying
    (K_B1 = 10, C = 100 at entry eta1 = 12 and at 200,000 ft, eta1 = 8.62): 0.587 and 0.635.
    Holds within 6%.  Range of validity: r/(1-x) stays within 5% only while the transformed
    entry pi1 = K_B1 sigma1^(1-x)/(1-x) is small (<~0.1); beyond, the spoilers brake the missile
    hardest at entry and r exceeds 1 (x = 0.9: r = 7.5 and 10.9)."""
    K_B1 = 10.0
    for eta1, expect in ((12.0, 0.58705), (8.62, 0.63472)):
        u1 = entry_speed(100.0, K_B1 * math.exp(-eta1))
        const = largest_alpha(fixed_inclination_run(100.0, K_B1, eta1=eta1), K_B1)[0]
        runs = {}
        for x in (0.4, 0.9):
            # the variable-geometry missile with the same u1 at eta1: find its transformed C
            p1 = K_B1 * math.exp(-eta1 * (1 - x)) / (1 - x)
            Cx = (1 - x) * 0.5 * u1 * u1 * math.exp(p1) - ei_ref(p1)
            runs[x] = largest_alpha(fixed_inclination_run(Cx, K_B1, eta1=eta1, x=x), K_B1, x)[0]
        r = runs[0.4] / const
        assert r == pytest.approx(expect, rel=1e-4)
        assert abs(r - 0.6) < 0.04
        r_fn, rule, p1 = claims_53.variable_geometry_rule(0.4, K_B1, u1, eta1)
        assert r_fn == pytest.approx(r, rel=1e-8) and rule == 0.6
        assert runs[0.9] / const > 5                                 # the rule fails there
    u1 = entry_speed(100.0, K_B1 * math.exp(-12.0))
    x_max, p1 = claims_53.variable_geometry_rule_validity(K_B1, u1, 12.0)
    assert 0.5 < x_max < 0.6 and 0.05 < p1 < 0.15


def test_erratum_eq86_is_the_small_pi1_form_of_the_exact_constant():
    """Eq. (86) (corrected) against the exact C of the transformed entry state: close when pi1
    is small, off when x grows (pi1 = K_B1 sigma1^(1-x)/(1-x) -> K_B1/(1-x))."""
    K_B1, u1, eta1 = 10.0, 13.5, 12.0
    for x, tol in ((0.0, 1e-4), (0.4, 2e-2), (0.9, None)):
        p1 = K_B1 * math.exp(-eta1 * (1 - x)) / (1 - x)
        exact = (1 - x) * 0.5 * u1 * u1 * math.exp(p1) - ei_ref(p1)
        approx = float(rs.variable_geometry_constant_approx(u1, eta1, K_B1, x))
        exact_fn = float(rs.variable_geometry_constant(u1, eta1, K_B1, x))
        assert exact_fn == pytest.approx(exact, rel=1e-12)
        if tol:
            assert approx == pytest.approx(exact, rel=tol)
        else:
            assert abs(approx / exact - 1) > 0.9


def test_erratum_eq68_needs_small_eps1_pi1():
    """Eq. (68) (corrected) is the eps1 pi1 -> 0 form of C = eps1 exp(pi1) - Ei(pi1): at
    200,000 ft with K_B = 10 it is off by 0.17 (0.2%), at 100,000 ft (eps1 pi1 ~ 12) by 13."""
    for eta1, small in ((8.62, True), (4.31, False)):
        u1, K_B = 13.5, 10.0
        pi1 = K_B * math.exp(-eta1)
        exact = 0.5 * u1 * u1 * math.exp(pi1) - ei_ref(pi1)
        approx = float(rs.integration_constant_approx(u1, eta1, K_B))
        assert float(rs.integration_constant(0.5 * u1 * u1, pi1)) == pytest.approx(exact, rel=1e-13)
        assert (abs(approx - exact) < 0.2) == small
    # and the exact C reproduces the ODE run's later state
    run = fixed_inclination_run(100.0, 10.0, eta1=4.31)
    u_sea = math.exp(run.y[0][-1])
    assert u_sea == pytest.approx(float(rs.velocity(10.0, 100.0)), rel=1e-9)


# --------------------------------------------------------------------------- fixed inclination
@pytest.mark.parametrize("C, gamma1_deg, u_dev, a_dev", [
    (100.0, -20.0, (5e-4, 1e-3), (0.28, 0.35)),
    (100.0, -30.0, (2e-4, 5e-4), (0.12, 0.15)),
    (100.0, -60.0, (2e-5, 6e-5), (0.013, 0.018)),
    (300.0, -30.0, (1e-5, 5e-5), (0.040, 0.050)),
])
def test_cost_of_the_fixed_inclination_assumption(C, gamma1_deg, u_dev, a_dev):
    """Eqs. (45) with gamma free (K_B = 10 at the entry angle, eta1 = 12) against the closed
    forms: measured relative deviations (full minus closed, over closed) of u_max / alpha_max:
    C = 100: -20 deg 7.6e-4 / 31%, -30 deg 3.2e-4 / 13%, -60 deg 3.8e-5 / 1.6%;
    C = 300, -30 deg: 2.6e-5 / 4.6%.  The path steepens (gamma at the ground -66 deg from
    -30 deg), so the real maximum deceleration is higher; the velocity maximum is hardly
    affected.  The cost falls roughly as 1/C and with steeper entries."""
    _, u_max, a_max = full_run(C, 10.0, math.radians(gamma1_deg))
    du = u_max / float(rs.velocity_max(C)) - 1
    da = a_max / float(rs.deceleration_max(C)) - 1
    assert u_dev[0] < du < u_dev[1]
    assert a_dev[0] < da < a_dev[1]


# --------------------------------------------------------------------------- verify / overlay
def test_verify_numbers_are_small_and_catch_a_perturbed_closed_form(spec, monkeypatch):
    fig = check_subject(spec, 12)   # the figure's entry and its check's inputs
    checks = verify_function(12)(fig, spec.constants)
    assert all(c.verification < 1e-8 for c in checks)
    original = rs.velocity_ratio
    monkeypatch.setattr(rs, "velocity_ratio", lambda pi, C: original(pi, C) * (1 + 1e-4))
    perturbed = verify_function(12)(fig, spec.constants)
    assert perturbed[0].verification > 1e-6
    monkeypatch.undo()
    fig = check_subject(spec, 18)   # the figure's entry and its check's inputs
    original = rs.deceleration_max_excess
    monkeypatch.setattr(rs, "deceleration_max_excess", lambda C: original(C) * (1 + 1e-4))
    assert max(c.verification for c in verify_function(18)(fig, spec.constants)) > 1e-6


def test_verify_validation_number_matches_an_integration_here(spec):
    """Fig. 18, C = 100: the validation number is |closed/full - 1| of alpha_max with the full
    Eqs. (45) from (eta1 = 12, gamma1 = -30 deg, K_B = 10): 0.1178 here too."""
    fig = check_subject(spec, 18)   # the figure's entry and its check's inputs
    checks = {c.curve: c for c in verify_function(18)(fig, spec.constants)}
    _, _, a_full = full_run(100.0, 10.0, math.radians(-30.0))
    expect = abs(float(rs.deceleration_max(100.0)) / a_full - 1)
    assert checks["C = 100"].validation == pytest.approx(expect, rel=1e-6)
    assert 0.11 < expect < 0.13


@pytest.mark.slow
def test_overlay_curves_are_dashed_and_finite(spec):
    for n in (12, 16, 19, 20):
        fig = check_subject(spec, n)   # the figure's entry and its check's inputs
        curves = overlay_function(n)(fig, spec.constants)
        assert curves and all(c.style == "dashed" and c.width == 0.8 for c in curves)
        assert all(np.all(np.isfinite(c.y)) for c in curves)


def test_a_failed_integration_of_the_checks_names_the_figure(spec, monkeypatch):
    """An integration of the checks that does not reach its end raises IntegrationError naming
    the figure, the curve and the equations; ``glidecli verify`` shows it as one failed row
    (never as a number).  Here: a budget of 50 evaluations, and a run that ends (pi = 1e-3)
    before the velocity maximum that a maxima check requires."""
    from glidecli.checks import is_failure, verify_figure
    from glidecli.checks import reentry as checks_53

    fig = check_subject(spec, 18)   # the figure's entry and its check's inputs
    with pytest.raises(IntegrationError, match=r"^fig 18, C = 10 \(change figures\.18\.validation"
                       r": C, K_B, eta1, gamma1_deg\): Eq\. \(65\): more than 50 "):
        checks_53._maxima_runs(fig, budget=50)
    with pytest.raises(IntegrationError, match=r"fig 14, C = 100: .*'velocity maximum' did not"):
        checks_53.simplified_path(1e-5, 100.0, 1e-3, "fig 14, C = 100: Eq. (65)",
                                  require=checks_53.BOTH_MAXIMA)
    original = checks_53.full_path
    monkeypatch.setattr(checks_53, "full_path", lambda *a, **k: original(*a, budget=50, **k))
    (row,) = verify_figure(spec, 12)
    assert is_failure(row) and row.measure == "error"
    assert row.note.startswith("integration failed: fig 12, C = 100 (change figures.12.validation: "
                               "K_B, eta1, gamma1_deg): full Eqs. (45): more than 50")


# --------------------------------------------------------------------------- claims
def test_claim_C_100_intermediate_and_300_long_range():
    """C = 100 means V1 = 11,850 ft/s at 200,000 ft (K_B = 10): a minimum-energy ballistic range
    of ~800 nmi on a spherical Earth; C = 300: 20,940 ft/s, ~3,470 nmi.  Holds as an
    order-of-magnitude statement (an intermediate-range missile of the time flew 1,500 nmi,
    C = 166 by the same measure; an ICBM 5,500 nmi, C = 383).  C >~ 440 is beyond circular
    speed (no ballistic range: NaN)."""
    const = Constants(lambda_ft=23200.0, g_ft_s2=32.174)
    V, R = claims_53.entry_speed_and_range(np.array([100.0, 300.0]), 8.62, 10.0, const)
    unit = math.sqrt(23200 * 32.174)
    for C, v in zip((100.0, 300.0), V):
        assert v == pytest.approx(entry_speed(C, 10 * math.exp(-8.62)) * unit, rel=1e-12)
    assert V[0] == pytest.approx(11852, rel=1e-3) and V[1] == pytest.approx(20940, rel=1e-3)
    assert 700 < R[0] < 900 and 3300 < R[1] < 3600
    # the ranges of the missiles of the time, by the same measure
    V2, R2 = claims_53.entry_speed_and_range(np.array([166.24, 382.61, 1000.0]), 8.62, 10.0, const)
    np.testing.assert_allclose(R2[:2], [1500, 5500], rtol=2e-3)
    assert np.isnan(R2[2]) and V2[2] ** 2 > 32.174 * 20.9e6          # above circular speed


def test_claim_alpha_over_C_roughly_independent_of_C(figure):
    """Fig. 16: alpha/C for C = 100 and 300 differ by at most 2.1% of the peak 1/e over
    pi in [1e-3, 10]; alpha_max/C = 0.3650 and 0.3669.  Holds."""
    _, res = figure(16)
    a = {C: res.column("alpha_over_C")[m] for C, m in curves_of(res, "C").items()}
    diff = np.max(np.abs(a[100.0] - a[300.0])) * math.e
    frac, m100, m300 = claims_53.alpha_over_C_spread()
    assert diff == pytest.approx(frac, rel=2e-2) and 0.015 < frac < 0.025
    assert m100 == pytest.approx(0.364987, rel=1e-5) and m300 == pytest.approx(0.366885, rel=1e-5)


def test_claim_light_body_precise_for_pi_above_0_2():
    """Sec. 5.3.1: for pi > 0.2 the light body is "sufficiently precise".  Over [0.2, 10]:
    on the figures' normalised axes the deviation is at most 0.028 (u/sqrt(2C), C = 100) and
    0.011 (alpha/C, 3% of the peak); relative to the local value it is 0.41% (velocity) and 7.4%
    (deceleration) at pi = 0.2 for C = 100 (0.14% / 2.4% for C = 300), but it grows without
    bound in the terminal phase (80% at pi = 10, where the light body stops and the heavy one
    falls at terminal speed).  Holds graphically; relatively only up to pi ~ 4.7 (C = 300,
    5% tolerance) and, for C = 100, not even at pi = 0.2 for the deceleration."""
    r100 = claims_53.light_body_distribution_error(100.0)
    r300 = claims_53.light_body_distribution_error(300.0)
    assert r100["velocity_abs"] == pytest.approx(0.02757, rel=1e-3)
    assert r100["decel_abs"] == pytest.approx(0.011346, rel=1e-3)
    assert r100["decel_rel_at_pi_min"] == pytest.approx(0.07445, rel=1e-3)
    assert r300["decel_rel_at_pi_min"] == pytest.approx(0.02364, rel=1e-3)
    assert r100["velocity_rel"] > 0.7 and math.isnan(r100["pi_within_tol"])
    assert r300["pi_within_tol"] == pytest.approx(4.70, rel=1e-2)
    # the number at pi = 0.2 from the ODE runs, independent of the closed forms
    run, light = fixed_inclination_run(100.0, 10.0), fixed_inclination_run(100.0, 10.0, light=True)
    eta = math.log(10.0 / 0.2)
    heavy_a = float(alpha_of(run, eta, 10.0))
    light_a = 0.5 * 0.2 * float(speed(light, eta)) ** 2
    assert light_a / heavy_a - 1 == pytest.approx(r100["decel_rel_at_pi_min"], rel=1e-6)


def test_claim_light_body_envelope_for_K_B_above_0_2():
    """Fig. 19: "the light-body approximation is also sufficiently precise, provided the
    ballistic factor exceeds 0.2": for K_B >= 0.2 the light envelope deviates by at most 30%
    (C = 30), 7.4% (C = 100), 2.4% (C = 300), 0.7% (C = 1000), always largest at K_B = 0.2,
    and by under 3% for K_B >= 1 at every C.  Holds for C >~ 100 (long-range missiles)."""
    expect = {30.0: 0.3003, 100.0: 0.07445, 300.0: 0.02364, 1000.0: 0.006977}
    for C, dev in expect.items():
        got, at = claims_53.light_body_envelope_error(C)
        assert got == pytest.approx(dev, rel=2e-3) and at == pytest.approx(0.2)
        alpha, _ = largest_alpha(fixed_inclination_run(C, 0.2), 0.2)
        assert C * 0.2 * math.exp(-0.2) / alpha - 1 == pytest.approx(dev, rel=2e-3)
        assert claims_53.light_body_envelope_error(C, K_B_min=1.0)[0] < 0.03


# --------------------------------------------------------------------------- spec validation
def _spec_with(tmp_path, old, new):
    from glidecli.spec import default_spec_text
    text = default_spec_text()
    assert text.count(old) >= 1
    path = tmp_path / "spec.yaml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return load_spec(path)


@pytest.mark.parametrize("number, old, new, key", [
    (19, "family: {C: [30, 100, 300, 1000]}", "family: {C: [0.5, 100]}", "family.C[0]"),
    (20, "validation: {eta1: 12, gamma1_deg: -30}\n",      # Fig. 20's, the first
     "validation: {eta1: 5, gamma1_deg: -30}\n", "validation.eta1"),
    (12, "validation: {K_B: 10, eta1: 12, gamma1_deg: -30}   # entry",
     "validation: {K_B: 10, eta1: 12, gamma1_deg: 30}   # entry", "validation.gamma1_deg"),
])
def test_spec_errors_name_the_key(tmp_path, number, old, new, key):
    spec = _spec_with(tmp_path, old, new)
    with pytest.raises(SpecError) as info:
        validate_all(spec, [number])
    assert key in str(info.value) and "spec.yaml:" in str(info.value)


# --------------------------------------------------------------------------- presentation
def test_marks_are_the_solvers_points(figure):
    """Every mark is a solver value: the velocity maximum (Figs. 12-13), the deceleration
    maxima, the zero of alpha at the velocity maximum and the light body's 1/e (Fig. 16),
    the knees of Fig. 19 (on the boundary alpha = 1/(K_B - 1)) and the light-body maxima of
    Fig. 21 (1/e at eta = ln K_B)."""
    for n in (12, 13):
        fig, res = figure(n)
        (C,) = fig.family
        (m,) = res.marks
        assert (m.x, m.y) == (float(rs.velocity_max_point(C)),
                              float(rs.velocity_max(C)) / math.sqrt(2 * C))
        # against Eq. (70) with the quadrature Ei: the mark is where the speed is largest
        assert math.exp(m.x) / m.x - ei_ref(m.x) == pytest.approx(C, rel=1e-12)
    fig, res = figure(16)
    marks = iter(res.marks)
    for C in fig.family:
        top, zero = next(marks), next(marks)
        assert (top.x, top.y) == (float(rs.deceleration_max_point(C)),
                                  float(rs.deceleration_max(C)) / C)
        assert top.y == pytest.approx(1 / ((top.x - 1) * C), rel=1e-12)       # Eq. (75)
        assert zero.x == float(rs.velocity_max_point(C)) and zero.y == 0.0
        assert abs(float(rs.deceleration(zero.x, C))) < 1e-12           # alpha = 0 there
    light = next(marks)
    assert (light.x, light.y) == (1.0, math.exp(-1.0))
    fig, res = figure(19)
    assert len(res.marks) == len(fig.family)
    for C, m in zip(fig.family, res.marks):
        assert m.x == float(rs.deceleration_max_point(C)) == rows_value(res, C, "K_B_knee")
        assert m.y == float(rs.deceleration_max(C))
        assert m.y == pytest.approx(1 / (m.x - 1), rel=1e-12)      # on the boundary line
    fig, res = figure(21)
    assert [m.y for m in res.marks] == [math.log(k) for k in fig.family if k >= 1]
    assert all(m.x == math.exp(-1.0) for m in res.marks)


def rows_value(res, C, column):
    (value,) = np.unique(res.column(column)[rows(res, "C", C)])
    return value


def test_exact_zeros(figure):
    """Values that are zero in the mathematics are written as 0, not as a rounding residue:
    the altitude of a sea-level maximum (Fig. 19), the zero of alpha at the velocity maximum
    (Fig. 16), the K_B = 1 light-body maximum at sea level (Fig. 21), h at eta = 0."""
    _, res = figure(19)
    sea = res.column("at_sea_level") == 1
    assert sea.any() and (~sea).any()
    assert np.all(res.column("eta_at_max")[sea] == 0.0)
    assert np.all(res.column("h_at_max_ft")[sea] == 0.0)
    assert np.all(res.column("eta_at_max")[~sea] > 0)
    assert float(rs.altitude_of(3.0, 3.0)) == 0.0 and rs.light_deceleration_max_altitude(1) == 0
    _, res = figure(16)
    assert sum(m.y == 0.0 for m in res.marks) == 2
    fig, res = figure(21)
    assert res.marks[0].y == 0.0 and fig.family[2] == 1.0
    for n in (20, 21):
        _, res = figure(n)
        ground = res.column("eta") == 0
        assert ground.sum() == 5 and np.all(res.column("h_ft")[ground] == 0.0)
        np.testing.assert_array_equal(res.column("pi")[ground], res.column("K_B")[ground])


def test_secondary_scales_are_physical(figure):
    """Figs. 14-15: the entry speed V1 = sqrt(2 C lambda g) on top (C = 100 is 12,218 ft/s,
    and back); Figs. 20-21: the altitude in thousands of ft on the right (eta = 1 is 23,200
    ft)."""
    for n in (14, 15):
        _, res = figure(n)
        (top,) = res.secondary
        v1 = float(top.forward(100.0))
        assert top.side == "x" and v1 == pytest.approx((2 * 100 * 23200 * 32.174) ** 0.5,
                                                        rel=1e-14)
        assert round(v1) == 12218 and float(top.inverse(v1)) == pytest.approx(100.0, rel=1e-14)
    for n in (20, 21):
        _, res = figure(n)
        # Fig. 20 also has the entry's speed on top (ft/s, as V1 times u/sqrt(2C))
        assert sorted(a.side for a in res.secondary) == (["x", "y"] if n == 20 else ["y"])
        (right,) = [a for a in res.secondary if a.side == "y"]
        # eta = 1 is h = lambda = 23,200 ft, drawn in thousands of ft
        assert float(right.forward(1.0)) == pytest.approx(23.2, rel=1e-15)
        assert float(right.inverse(23.2)) == pytest.approx(1.0, rel=1e-15)


def test_notes_follow_the_constants(spec):
    """The reference speed in the notes is computed from the constants: sqrt(lambda g) =
    864 ft/s by default, 1,000 ft/s with g = 1e6/23200; Fig. 20's V1 from params u1."""
    from glidecli.pipeline import compute

    assert "= 864 ft/s" in compute(spec, 12)[1].note
    assert "19,007 ft/s" in compute(spec, 20)[1].note
    from dataclasses import replace

    changed = load_spec()
    changed = replace(changed, constants=replace(changed.constants, g_ft_s2=1e6 / 23200))
    assert "= 1,000 ft/s" in compute(changed, 14)[1].note
    assert "22,000 ft/s" in compute(changed, 20)[1].note


# --------------------------------------------------------------------------- bounds
_WIDE_C = "family: {C: [" + ", ".join(str(10 + i) for i in range(51)) + "]}"


@pytest.mark.parametrize("number, old, new, key", [
    (12, "pi: {start: 1.0e-4, stop: 10, n: 401, spacing: log}",
     "pi: {start: 1.0e-4, stop: 10, n: 1000000, spacing: log}", "figures.12.grid.pi.n"),
    (12, "pi: {start: 1.0e-4, stop: 10, n: 401, spacing: log}",
     "pi: {start: 1.0e-300, stop: 10, n: 401, spacing: log}", "figures.12.grid.pi.start"),
    (12, "family: {C: [100]}", "family: {C: [1.0e+300]}", "figures.12.family.C[0]"),
    (16, "family: {C: [100, 300]}", _WIDE_C, "figures.16.family.C"),
    (12, "validation: {K_B: 10, eta1: 12, gamma1_deg: -30}   # entry",
     "validation: {K_B: 1.0e+300, eta1: 12, gamma1_deg: -30}   # entry",
     "figures.12.validation.K_B"),
    (12, "validation: {K_B: 10, eta1: 12, gamma1_deg: -30}   # entry",
     "validation: {K_B: 10, eta1: 1.0e+300, gamma1_deg: -30}   # entry",
     "figures.12.validation.eta1"),
    (12, "validation: {K_B: 10, eta1: 12, gamma1_deg: -30}   # entry",
     "validation: {K_B: 10, eta1: 1.0e-6, gamma1_deg: -30}   # entry",
     "figures.12.validation.eta1"),
    (12, "validation: {K_B: 10, eta1: 12, gamma1_deg: -30}   # entry",
     "validation: {K_B: 10, eta1: 12, gamma1_deg: -1.0e-300}   # entry",
     "figures.12.validation.gamma1_deg"),
    (20, "params: {u1: 22}  ", "params: {u1: 1.0e+300}  ", "figures.20.params.u1"),
    (20, "eta: {start: 0, stop: 10, n: 401}", "eta: {start: 0, stop: 1.0e+300, n: 401}",
     "figures.20.grid.eta.stop"),
    (20, "family: {K_B: [0.01, 0.1, 1, 10, 100]}", "family: {K_B: [0.01, 1.0e+300]}",
     "figures.20.family.K_B[1]"),
    (19, "validation: {eta1: 12, gamma1_deg: -30, K_B_stride: 16}",
     "validation: {eta1: 12, gamma1_deg: -30, K_B_stride: 1}", "figures.19.validation.K_B_stride"),
    (19, "family: {C: [30, 100, 300, 1000]}\n    grid:\n      K_B: {start: 0.05,",
     "family: {C: [5, 100, 300, 1000]}\n    grid:\n      K_B: {start: 1.0e-3,",
     "figures.19.grid.K_B.start"),
    (14, "C: {start: 10, stop: 1000, n: 9, spacing: log}",
     "C: {start: 10, stop: 1000, n: 1000, spacing: log}", "figures.14.validation.C.n"),
])
def test_bounds_fail_at_their_key(tmp_path, number, old, new, key):
    spec = _spec_with(tmp_path, old, new)
    with pytest.raises(SpecError) as info:
        validate_all(spec, [number])
    assert f" {key}: " in str(info.value), str(info.value)


def test_a_pi_grid_above_the_real_states_fails_at_its_start(tmp_path):
    """C = 20 has no real speed at pi = 1e-12 (C + Ei(pi) < 0): the grid's start is named."""
    spec = _spec_with(tmp_path, "pi: {start: 1.0e-4, stop: 10, n: 401, spacing: log}\n"
                      "    validation: {K_B: 10, eta1: 12, gamma1_deg: -30}   # entry",
                      "pi: {start: 1.0e-12, stop: 10, n: 401, spacing: log}\n"
                      "    validation: {K_B: 10, eta1: 1, gamma1_deg: -30}   # entry")
    spec.figures[12].raw["family"]["C"][0] = 20
    with pytest.raises(SpecError, match=r"figures\.12\.grid\.pi\.start: C = 20 has no real"):
        validate_all(spec, [12])


def test_cli_exits_2_with_one_line_naming_the_key(tmp_path, capsys):
    from glidecli.cli import main

    old = "params: {u1: 22}  "
    from glidecli.spec import default_spec_text
    path = tmp_path / "spec.yaml"
    path.write_text(default_spec_text().replace(old, "params: {u1: 1.0e-300}  ", 1), "utf-8")
    with pytest.raises(SystemExit) as done:
        main(["fig", "20", "--spec", str(path), "--out", str(tmp_path / "out"), "-q"])
    err = capsys.readouterr().err.strip().splitlines()
    assert done.value.code == 2 and len(err) == 1 and "figures.20.params.u1" in err[0]
    assert not (tmp_path / "out").exists()


def test_fig19_entry_must_lie_above_every_deceleration_maximum(tmp_path):
    """With the entry below a maximum (pi1 = K_B exp(-eta1) >= 1), the envelope of Eqs.
    (74)-(77) does not describe the integrated path (verification 22x off at eta1 = 2): a spec
    error at the key, not a failed verification.  eta1 = 4 (pi1 = 0.92 at K_B = 50) passes."""
    import pathlib

    import glidecli
    from glidecli.pipeline import validate_all
    from glidecli.spec import SpecError

    text = pathlib.Path(glidecli.__file__).with_name("figures.yaml").read_text(encoding="utf-8")
    line = "    validation: {eta1: 12, gamma1_deg: -30, K_B_stride: 16}"
    assert line in text
    for eta1, ok in ((2, False), (3, False), (4, True)):
        path = tmp_path / f"s{eta1}.yaml"
        path.write_text(text.replace(line, line.replace("eta1: 12", f"eta1: {eta1}")),
                        encoding="utf-8")
        if ok:
            validate_all(load_spec(path), [19])
        else:
            with pytest.raises(SpecError, match=r"figures\.19\.validation\.eta1: .*pi1"):
                validate_all(load_spec(path), [19])


def test_the_velocity_loss_keeps_its_digits_where_it_is_small():
    """Fig. 20's inset: 1 - u/sqrt(2C) of Eq. (81) down to 1e-7.  Against the series
    x - x^2/2 + x^3/6 (x = (K_B/2) e^-eta) where the loss is small, and against 1 minus the
    ratio where it is not."""
    import math

    from glidecli.solver import reentry as rs

    for K_B, eta in ((2e-7, 0.0), (1e-3, 2.0), (0.5, 6.0)):
        x = 0.5 * K_B * math.exp(-eta)
        series = x - x * x / 2 + x ** 3 / 6
        assert float(rs.light_velocity_loss_altitude(eta, K_B)) == pytest.approx(series,
                                                                                 rel=1e-9)
    eta = np.linspace(0.0, 3.0, 7)
    loss = rs.light_velocity_loss_altitude(eta, 10.0)
    assert np.allclose(loss, 1.0 - rs.light_velocity_ratio_altitude(eta, 10.0), rtol=1e-12)
