"""Figs. 22-31, skipping paths (Sec. 5.4): the closed forms against numerical integrations
written here.

The model of Sec. 5.4 is Eqs. (87)-(88) with the kinematics (45-1)-(45-2); the full model is
Eqs. (45).  Both are written below and integrated in time through the one door of glidecli
(:func:`glidecli.motion.integrate`, with the settings given here: DOP853, rtol 1e-12, atol
1e-14), with events for the lowest point (gamma = 0), the largest aerodynamic load
(d ln(sigma u^2)/dt = 0), the exit (eta back to eta1) and the ground.  The CSV columns of the
computed figures are compared with these integrations at several points of every curve.
"""

import numpy as np
import pytest
from helpers import curves_of
from scipy.integrate import quad
from scipy.optimize import brentq, minimize_scalar

from glidecli.checks import (
    check_subject,
    is_failure,
    overlay_function,
    verify_figure,
    verify_function,
)
from glidecli.checks.skip import skip_path
from glidecli.motion import IntegrationError, event
from glidecli.motion import integrate as door
from glidecli.pipeline import prepared, validate_all
from glidecli.solver import skip as sk
from glidecli.spec import SpecError, default_spec_text, load_spec
from glidecli.statements import skip as claims_54
from glidecli.units import DEG

LAMBDA, G = 23200.0, 32.174
CONST = {"lambda_ft": LAMBDA, "g_ft_s2": G}


# --------------------------------------------------------------------------- the integrator
def integrate(u1, g1, K_L, K_D, eta1, gravity=False):
    """(xi, eta, u, gamma) from (0, eta1, u1, g1) until the exit, the ground or t_end: a
    Trajectory with the events "lowest", "peak", "leave" (the exit) and "ground"."""
    w = 1.0 if gravity else 0.0

    def rhs(t, y):
        xi, eta, u, g = y
        sig = np.exp(-eta)
        return [u * np.cos(g), u * np.sin(g), -K_D * u * u * sig - w * np.sin(g),
                K_L * u * sig - w * np.cos(g) / u]

    def lowest(t, y):
        return y[3]

    def peak(t, y):
        u, g = y[2], y[3]
        return -u * np.sin(g) + 2 * (-K_D * u * u * np.exp(-y[1]) - w * np.sin(g)) / u

    def leave(t, y):
        return y[1] - eta1

    def ground(t, y):
        return y[1]

    t_end = 100 * (eta1 / (u1 * abs(np.sin(g1))) + 10 / u1) * np.exp(-2 * g1 * K_D / K_L)
    # the tolerances of this test, spelled out (not taken from the package's profiles)
    return door(rhs, (0, t_end), [0.0, eta1, u1, g1], method="DOP853", rtol=1e-12, atol=1e-14,
                dense=True, what="test_skip integration",
                events=[event("lowest", lowest, direction=1), event("peak", peak, direction=-1),
                        event("leave", leave, terminal=True, direction=1),
                        event("ground", ground, terminal=True, direction=-1)])


def brute_force_peak(sol, n=20001):
    """Largest sigma u^2 along the integrated path by a dense scan of the solution, refined by a
    bounded scalar search between the neighbouring samples: (t, state)."""
    t = np.linspace(0, sol.t[-1], n)
    y = sol(t)
    load = np.exp(-y[1]) * y[2] ** 2
    i = int(np.argmax(load))
    res = minimize_scalar(lambda s: -np.exp(-sol(s)[1]) * sol(s)[2] ** 2,
                          bounds=(t[max(i - 1, 0)], t[min(i + 1, n - 1)]), method="bounded",
                          options={"xatol": 1e-13})
    return res.x, sol(res.x)


def state_at_gamma(sol, gamma):
    """The integrated state where gamma (increasing in time in the model) equals ``gamma``."""
    if gamma <= sol.y[3, 0]:
        return sol.y[:, 0]
    if gamma >= sol.y[3, -1]:                 # the exit (gamma2 = -gamma1 to ~1e-13)
        return sol.y[:, -1]
    t = brentq(lambda s: sol(s)[3] - gamma, 0, sol.t[-1], xtol=1e-15, rtol=1e-15)
    return sol(t)


def rows_along(mask, k=9):
    idx = np.nonzero(mask)[0]
    return idx[np.linspace(0, idx.size - 1, k).astype(int)]


def nearest_row(res, E, g1_deg):
    m = np.nonzero(res.column("E") == E)[0]
    return m[np.argmin(np.abs(res.column("gamma1_deg")[m] - g1_deg))]


# --------------------------------------------------------------------------- Figs. 22-23
@pytest.mark.parametrize("n", [22, 23])
def test_path_geometry_against_integration(n, figure):
    """Eqs. (91) and (93) along the integrated path, at 9 CSV rows of every curve; the exit
    angle is -gamma1 and u2/u1 = exp(2 gamma1/E); Eq. (94) is off by about phi."""
    fig, res = figure(n)
    fam = "gamma1_deg" if n == 22 else "K_L"
    for value, mask in curves_of(res, fam).items():
        g1_deg = value if n == 22 else fig.params.gamma1_deg
        K_L = fig.params.K_L if n == 22 else value
        eta1, g1 = fig.params.eta1, g1_deg * DEG
        E = 1.7                                   # any E: the geometry does not depend on it
        sol = integrate(1.0, g1, K_L, K_L / E, eta1)
        xi_exit, eta_exit, u_exit, g_exit = sol.events["leave"][1][0]
        assert g_exit == pytest.approx(-g1, rel=1e-10)
        assert u_exit == pytest.approx(np.exp(2 * g1 / E), rel=1e-10)
        phi = K_L * np.exp(-eta1) / np.sin(g1) ** 2
        for i in rows_along(mask):
            xi_n, eta_n, _, _ = state_at_gamma(sol, res.column("gamma_deg")[i] * DEG)
            assert res.column("eta")[i] == pytest.approx(eta_n, rel=1e-9)
            assert abs(res.column("xi_exact")[i] - xi_n) < 1e-9 * xi_exit
            assert abs(res.column("xi")[i] - xi_n) < 1.5 * phi * xi_exit    # Eq. (94): O(phi)
        last = np.nonzero(mask)[0][-1]
        assert res.column("gamma_deg")[last] == pytest.approx(-g1_deg, rel=1e-14)
        assert res.column("xi_exact")[last] == pytest.approx(xi_exit, rel=1e-10)
        dev94 = res.column("xi")[last] / xi_exit - 1
        assert 0.5 * phi < dev94 < 1.5 * phi              # the expansion's error is real, O(phi)
        # lowest point: gamma = 0, eta = ln(K_L/(1 + C)) (Eq. 91), above the ground
        low = sol.events["lowest"][1][0]
        assert low[1] == pytest.approx(np.log(K_L / (K_L * np.exp(-eta1) + 1 - np.cos(g1))),
                                       rel=1e-10)
        assert low[1] > 0
        assert np.allclose(res.column("h_ft")[mask], res.column("eta")[mask] * LAMBDA, rtol=1e-14)


def test_range_closed_forms_against_quadrature():
    """Eq. (93) against quadrature of dxi/dgamma = cos g/(cos g + C) at the extremes: a shallow
    entry from far out (1 + C = 1.5e-6, C + cos g1 = 4e-18), a steep one, C near +1 (dense
    entry).  The integrand is written in y = g - g1 (so that y ~ 1e-15 is representable) as
    cos(g1 + y) / (s - 2 sin(g1 + y/2) sin(y/2)), and the peak at the entry is resolved by
    geometric breakpoints."""
    for g1_deg, K_L, eta1 in ((-0.1, 1, 40), (-0.1, 1, 10), (-89, 1.9, 10), (-20, 3.13, 0.5),
                              (-40, 1, 10)):
        g1 = g1_deg * DEG
        s = K_L * np.exp(-eta1)

        def dxi(y, g1=g1, s=s):
            return np.cos(g1 + y) / (s - 2 * np.sin(g1 + y / 2) * np.sin(y / 2))

        def from_entry(g, g1=g1, dxi=dxi):
            edges = np.concatenate([[0.0], (g - g1) * np.geomspace(1e-18, 1, 60)])
            return sum(quad(dxi, a, b, epsabs=0, epsrel=1e-13, limit=200)[0]
                       for a, b in zip(edges[:-1], edges[1:]))

        for frac in (0.999, 0.5, 0.0, -0.5, -1.0):
            g = frac * g1
            # past the lowest point the integrand (even in g) peaks again at the exit: use
            # int_g1^g = 2 int_g1^0 - int_g1^-g
            q = from_entry(g) if g <= 0 else 2 * from_entry(0.0) - from_entry(-g)
            assert sk.range_exact(g, g1, K_L, eta1) == pytest.approx(q, rel=1e-11)
        assert sk.altitude(-g1, g1, K_L, eta1) == eta1 and sk.range_exact(g1, g1, K_L, eta1) == 0
        assert sk.total_range_exact(g1, K_L, eta1) == pytest.approx(
            float(sk.range_exact(-g1, g1, K_L, eta1)), rel=1e-12)


# --------------------------------------------------------------------------- Fig. 24
def test_total_range_against_integration(figure):
    fig, res = figure(24)
    eta1 = fig.params.eta1
    dev95 = {}
    for K_L, mask in curves_of(res, "K_L").items():
        assert mask.sum() >= 200
        for i in rows_along(mask, 7):
            g1 = res.column("gamma1_deg")[i] * DEG
            xi_exit = integrate(1.0, g1, K_L, K_L, eta1).events["leave"][1][0][0]
            assert res.column("xi_total_exact")[i] == pytest.approx(xi_exit, rel=1e-10)
            phi = res.column("phi")[i]
            d = res.column("xi_total")[i] / xi_exit - 1
            dev95[(K_L, round(res.column("gamma1_deg")[i], 2))] = d
            assert abs(d) < 1.2 * phi                       # Eq. (95): an O(phi) expansion
    assert max(abs(v) for v in dev95.values()) == pytest.approx(0.0893, abs=0.001)   # K_L=10, 3 deg
    # Eq. (95) is Eq. (94) at the exit with ln((2 + phi)/phi) replaced by ln(2/phi):
    # xi94(-g1) - xi95 = -2 cot(g1) ln(1 + phi/2), an approximation of its own
    g1 = res.column("gamma1_deg") * DEG
    diff = res.column("xi_total_eq94") - res.column("xi_total")
    assert np.allclose(diff, -2 / np.tan(g1) * np.log1p(res.column("phi") / 2), rtol=1e-7,
                       atol=1e-12)


def test_fig24_curve_stops_where_the_path_would_reach_the_ground(figure):
    fig, res = figure(24)
    eta1 = fig.params.eta1
    m = res.column("K_L") == 0.1
    g_end = res.column("gamma1_deg")[m][-1]
    assert g_end == pytest.approx(-np.degrees(np.arccos(1 - 0.1 * (1 - np.exp(-eta1)))), rel=1e-12)
    assert g_end == pytest.approx(-25.8413, abs=1e-4)
    assert abs(res.column("eta_low")[m][-1]) < 1e-9
    assert np.all(res.column("eta_low")[m][:-1] > 0)
    inside = integrate(1.0, g_end * (1 - 1e-3) * DEG, 0.1, 0.1, eta1)
    beyond = integrate(1.0, g_end * (1 + 1e-3) * DEG, 0.1, 0.1, eta1)
    assert len(inside.events["leave"][0]) == 1 and len(inside.events["ground"][0]) == 0
    assert len(beyond.events["ground"][0]) == 1 and len(beyond.events["leave"][0]) == 0  # ground
    for K_L in (1.0, 10.0):                                # these clear the ground at 40 deg
        assert res.column("gamma1_deg")[res.column("K_L") == K_L][-1] == -40
    assert any("grazes the ground" in note for note in res.notes)


# --------------------------------------------------------------------------- Figs. 25-31
TARGETS = (-40, -25, -10, -3, -0.1)


@pytest.fixture(scope="module")
def peak_runs(figure):
    """For each E and target gamma1: integrations from eta1 = 40 (sigma1 -> 0: the report's
    normalisation) and from the spec's eta1 (the *_exact columns), u1 = 1."""
    fig, res = figure(26)
    K_L, eta1 = fig.params.K_L, fig.params.eta1
    out = {}
    for E in fig.family:
        for g in TARGETS:
            i = nearest_row(res, E, g)
            g1 = res.column("gamma1_deg")[i] * DEG
            out[(E, g)] = (g1, integrate(1.0, g1, K_L, K_L / E, 40.0),
                           integrate(1.0, g1, K_L, K_L / E, eta1))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("n", [25, 26, 27, 28])
def test_maxima_against_brute_force(n, figure, peak_runs):
    fig, res = figure(n)
    K_L = fig.params.K_L
    name = {25: "gamma_star_deg", 26: "alpha_n_max_over_u1sq", 27: "alpha_t_max_over_u1sq",
            28: "alpha_max_over_u1sq"}[n]
    for (E, g), (g1, far, near) in peak_runs.items():
        i = nearest_row(res, E, g)
        factor = {26: K_L, 27: K_L / E, 28: np.hypot(K_L, K_L / E)}.get(n)
        for sol, col in ((far, name), (near, name.replace("_deg", "_exact_deg") if n == 25
                                       else name + "_exact")):
            t_pk, y = brute_force_peak(sol)
            ev = sol.events["peak"][1][0]                 # the event d(sigma u^2)/dt = 0
            assert t_pk < sol.events["lowest"][0][0]      # before the lowest point: descending
            if n == 25:
                # a scan locates a flat maximum only to ~sqrt(eps) in time: 1e-9 rad in gamma
                assert res.column(col)[i] * DEG == pytest.approx(y[3], rel=1e-6, abs=1e-9)
                assert res.column(col)[i] * DEG == pytest.approx(ev[3], rel=1e-9)
                assert g1 < ev[3] < 0
            else:
                assert res.column(col)[i] == pytest.approx(factor * np.exp(-y[1]) * y[2] ** 2,
                                                           rel=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("n", [29, 30, 31])
def test_lowest_point_values(n, figure, peak_runs):
    fig, res = figure(n)
    K_L = fig.params.K_L
    name = {29: "alpha_n_low_over_u1sq", 30: "alpha_t_low_over_u1sq", 31: "alpha_low_over_u1sq"}[n]
    for (E, g), (_g1, far, near) in peak_runs.items():
        i = nearest_row(res, E, g)
        factor = {29: K_L, 30: K_L / E, 31: np.hypot(K_L, K_L / E)}[n]
        for sol, col in ((far, name), (near, name + "_exact")):
            low = sol.events["lowest"][1][0]
            assert res.column(col)[i] == pytest.approx(factor * np.exp(-low[1]) * low[2] ** 2,
                                                       rel=1e-9)


@pytest.mark.slow
def test_dropping_K_L_sigma1_matters_only_for_shallow_entries(figure, peak_runs):
    """The plotted (report) value and the model at eta1 = 10 differ by ~K_L sigma1/(1-cos g1):
    7e-4 at 20 deg, a factor 31 at 0.1 deg; the *_exact column follows the model."""
    fig, res = figure(29)
    i = nearest_row(res, 1.0, -0.1)
    ratio = res.column("alpha_n_low_over_u1sq_exact")[i] / res.column("alpha_n_low_over_u1sq")[i]
    s = np.exp(-10.0)
    assert ratio == pytest.approx(1 + s / (1 - np.cos(0.1 * DEG)), rel=1e-9)
    assert 29 < ratio < 31


def test_g_columns(figure):
    fig, res = figure(28)
    u1sq = 26000.0**2 / (LAMBDA * G)
    assert np.allclose(res.column("alpha_max_g"), res.column("alpha_max_over_u1sq_exact") * u1sq,
                       rtol=1e-13)


def test_normalisation_independent_of_u1_and_K_L():
    """alpha_n,max / u1^2 from the integration does not depend on u1; it depends on K_L only
    through K_L sigma1 (the term the report drops)."""
    g1, E = -20 * DEG, 1.0

    def peak_over_u1sq(u1, K_L, eta1):
        y = integrate(u1, g1, K_L, K_L / E, eta1).events["peak"][1][0]
        return K_L * np.exp(-y[1]) * y[2] ** 2 / u1**2

    by_u1 = [peak_over_u1sq(u1, 1.0, 10.0) for u1 in (0.3, 3.0, 30.0)]
    assert np.ptp(by_u1) / by_u1[0] < 1e-10
    by_KL = [peak_over_u1sq(1.0, K, 10.0) for K in (0.3, 1.0, 3.0)]
    spread = np.ptp(by_KL) / by_KL[0]
    assert 1e-4 < spread < 3 * 3 * np.exp(-10) / (1 - np.cos(g1))     # O(K_L sigma1/(1 - cos g1))
    same_s = [peak_over_u1sq(1.0, K, 10.0 + np.log(K)) for K in (0.3, 1.0, 3.0)]
    assert np.ptp(same_s) / same_s[0] < 1e-10
    report = float(sk.max_normal_acceleration(g1, E))
    assert report == pytest.approx(peak_over_u1sq(1.0, 1.0, 40.0), rel=1e-10)


# --------------------------------------------------------------------------- gravity
def test_cost_of_neglecting_gravity():
    """Full Eqs. (45) (flat Earth, no centrifugal relief) from the same entry, gamma1 = -20 deg,
    K_L = 1, E = 1, eta1 = 10.  Measured: alpha_n,max is 33%, 18%, 11% above the closed form at
    15,000, 20,000, 26,000 ft/s; the lowest point 12%, 7.4%, 4.5% lower; at 15,000 ft/s the
    vehicle does not leave the atmosphere; exit angles 7.5 and 15.1 deg instead of 20."""
    g1, K_L, E, eta1 = -20 * DEG, 1.0, 1.0, 10.0
    closed = float(sk.max_normal_acceleration(g1, E, K_L * np.exp(-eta1)))
    eta_low = float(sk.lowest_altitude(g1, K_L, eta1))
    xi2 = float(sk.total_range_exact(g1, K_L, eta1))
    measured = {}
    for V in (15000, 20000, 26000):
        u1 = V / np.sqrt(LAMBDA * G)
        sol = integrate(u1, g1, K_L, K_L / E, eta1, gravity=True)
        pk = max(sol.events["peak"][1], key=lambda y: np.exp(-y[1]) * y[2] ** 2)
        exits = sol.events["leave"][1]
        ex = exits[0] if len(exits) else None
        measured[V] = (K_L * np.exp(-pk[1]) * pk[2] ** 2 / u1**2 / closed - 1,
                       sol.events["lowest"][1][0][1] / eta_low - 1,
                       None if ex is None else ex[0] / xi2 - 1,
                       None if ex is None else ex[3] / DEG)
    a15, a20, a26 = (measured[V][0] for V in (15000, 20000, 26000))
    assert a15 == pytest.approx(0.327, abs=0.005) and a20 == pytest.approx(0.184, abs=0.005)
    assert a26 == pytest.approx(0.109, abs=0.005) and a15 > a20 > a26 > 0
    assert [round(measured[V][1], 3) for V in (15000, 20000, 26000)] == [-0.123, -0.074, -0.045]
    assert measured[15000][2] is None                      # falls back: no exit
    assert measured[20000][2] == pytest.approx(0.137, abs=0.003)
    assert measured[26000][2] == pytest.approx(0.0395, abs=0.002)
    assert measured[20000][3] == pytest.approx(7.54, abs=0.05)
    assert measured[26000][3] == pytest.approx(15.06, abs=0.05)


# --------------------------------------------------------------------------- verify / overlay
@pytest.fixture()
def fresh_spec():
    return load_spec()


def _verify(spec, n):
    fig = check_subject(spec, n)          # the figure's entry with its check's inputs
    return verify_function(n)(fig, spec.constants)


@pytest.mark.slow
def test_verify_is_tight_and_validation_matches_the_test_integration(fresh_spec, figure):
    checks = _verify(fresh_spec, 26)
    assert all(c.verification < 1e-10 for c in checks)
    fig, res = figure(26)
    u1 = fig.params.V1_ft_s / np.sqrt(LAMBDA * G)
    devs = []
    for g in check_subject(fresh_spec, 26).inputs.gamma1_deg:
        i = nearest_row(res, 1.0, g)
        sol = integrate(u1, res.column("gamma1_deg")[i] * DEG, 1.0, 1.0, 10.0, gravity=True)
        pk = max(sol.events["peak"][1], key=lambda y: np.exp(-y[1]) * y[2] ** 2)
        devs.append(abs(res.column("alpha_n_max_over_u1sq")[i]
                        / (np.exp(-pk[1]) * pk[2] ** 2 / u1**2) - 1))
    (check,) = [c for c in checks if c.curve == "E = 1" and "plotted" in c.quantity]
    assert check.validation == pytest.approx(max(devs), rel=1e-6)
    assert check.validation == pytest.approx(0.574, abs=0.002)        # at 5 deg: gravity matters
    path = _verify(fresh_spec, 22)
    assert max(c.verification for c in path if c.verification is not None) < 1e-9


@pytest.mark.slow
def test_verify_catches_perturbed_closed_forms(monkeypatch, fresh_spec):
    original = sk.max_normal_acceleration
    monkeypatch.setattr(sk, "max_normal_acceleration",
                        lambda *a, **k: original(*a, **k) * (1 + 1e-4))
    assert min(c.verification for c in _verify(load_spec(), 26)) > 1e-6
    monkeypatch.undo()
    alt = sk.altitude
    monkeypatch.setattr(sk, "altitude", lambda *a: alt(*a) * (1 + 1e-4))
    bad = [c for c in _verify(load_spec(), 23) if c.quantity.startswith("eta")]
    assert min(c.verification for c in bad) > 1e-6
    monkeypatch.undo()
    rng = sk.range_exact
    monkeypatch.setattr(sk, "range_exact", lambda *a: rng(*a) * (1 + 1e-4))
    bad = [c for c in _verify(load_spec(), 22) if "Eq. (93)" in c.quantity]
    assert min(c.verification for c in bad) > 1e-6


def test_overlay_curves(fresh_spec):
    fig = check_subject(fresh_spec, 22)
    curves = overlay_function(22)(fig, fresh_spec.constants)
    assert len(curves) == 4 and all(c.style == "dashed" and c.width == 0.8 for c in curves)
    assert [c.group for c in curves] == [0, 1, 2, 3]
    assert [c.label for c in curves].count("full Eqs. (45)") == 1
    assert np.all(np.isfinite(curves[2].y)) and curves[2].y[0] == pytest.approx(10.0)


def test_a_failed_integration_names_its_figure(monkeypatch, fresh_spec):
    """An integration of the checks that does not reach its end raises IntegrationError naming
    the figure and the curve (here: the evaluation budget of a skipping path cut to 50), and
    ``verify`` turns it into one failed row that says so.  A required event that does not occur
    (the exit of a path that hits the ground) is an IntegrationError too."""
    from glidecli.checks import skip as checks_skip

    monkeypatch.setattr(checks_skip, "BUDGET", 50)
    fig = check_subject(fresh_spec, 22)
    what = "^fig 22, gamma1 = -5 deg: Eqs\\. \\(87\\)-\\(88\\): "
    with pytest.raises(IntegrationError, match=what) as err:
        verify_function(22)(fig, fresh_spec.constants)
    assert "more than 50 evaluations" in err.value.reason
    (row,) = verify_figure(fresh_spec, 22)
    assert is_failure(row) and "integration failed: fig 22, " in row.note
    monkeypatch.undo()
    graze = float(sk.grazing_entrance_angle(0.1, 10.0))
    with pytest.raises(IntegrationError, match="fig 24, K_L = 0.1: .*'exit' did not occur"):
        skip_path(1.0, graze * (1 + 1e-3), 0.1, 0.1, 10.0, gravity=False, need=("exit",),
                  what="fig 24, K_L = 0.1: Eqs. (87)-(88)")
    assert skip_path(1.0, graze * (1 + 1e-3), 0.1, 0.1, 10.0, gravity=False,
                     what="fig 24").ground                  # without the need: ends on the ground


# --------------------------------------------------------------------------- claims
def test_claim_range_decreases_with_K_L_and_entrance_angle(figure):
    fig, res = figure(24)
    g = -np.linspace(3, 40, 400) * DEG
    out = claims_54.range_trends(g, np.geomspace(0.1, 10, 41), fig.params.eta1)
    assert all(v < 0 for v in out.values())                # holds on the figure's range
    # ... but only above the entrance angle of largest range (holds with a condition)
    peaks = [np.degrees(claims_54.range_peak_entrance_angle(K, 10.0)) for K in (0.1, 1.0, 10.0)]
    assert peaks == pytest.approx([0.2605, 0.8237, 2.6024], abs=2e-4)
    below = [float(sk.total_range_exact(-a * DEG, 10.0, 10.0)) for a in (1.0, 2.0, 2.6)]
    assert below[0] < below[1] < below[2]                  # increases with |gamma1| below it
    # independent: the integrated range also increases from 1 to 2 deg at K_L = 10
    r = [integrate(1.0, -a * DEG, 10.0, 10.0, 10.0).events["leave"][1][0][0] for a in (1.0, 2.0)]
    assert r[0] < r[1]
    miles = claims_54.skip_distance_miles(np.array([-5, -10, -20, -30, -40]) * DEG, 1.0, 10.0,
                                          LAMBDA)
    assert miles == pytest.approx([581.8, 359.5, 209.4, 146.2, 108.9], abs=0.1)   # "10^2 miles"


def test_claim_acceleration_trends_in_E():
    out = claims_54.acceleration_trends(-np.linspace(0.1, 40, 400) * DEG, np.geomspace(0.5, 4, 50))
    assert out["min_rel_step_alpha_n_max"] > 0 and out["max_rel_step_alpha_t_max"] < 0


@pytest.mark.slow
def test_claim_optimal_E_about_one():
    E_opt, a_opt = sk.optimal_lift_to_drag(-20 * DEG)
    assert E_opt == pytest.approx(1.1043, abs=1e-4) and a_opt == pytest.approx(0.047528, abs=1e-6)
    # independent: scan E on integrated paths (eta1 = 40) for the smallest alpha_max / u1^2
    Es = np.arange(0.9, 1.32, 0.02)
    amax = []
    for E in Es:
        y = integrate(1.0, -20 * DEG, 1.0, 1.0 / E, 40.0).events["peak"][1][0]
        amax.append(np.hypot(1.0, 1.0 / E) * np.exp(-y[1]) * y[2] ** 2)
    assert abs(Es[int(np.argmin(amax))] - E_opt) <= 0.011
    assert min(amax) == pytest.approx(a_opt, rel=1e-5)
    opt = [sk.optimal_lift_to_drag(-g * DEG)[0] for g in (10, 30, 40)]
    assert opt == pytest.approx([2.690, 0.5757, 0.3576], abs=1e-3)     # it is not one elsewhere


def test_claim_twenty_to_thirty_g(figure, spec):
    fig, res = figure(28)
    for mask in curves_of(res, "E").values():              # grows with |gamma1| (and as u1^2)
        assert np.all(np.diff(res.column("alpha_max_over_u1sq")[mask]) < 0)
    speeds = check_subject(spec, 28).inputs.entry_speeds_ft_s
    band = {V: claims_54.twenty_to_thirty_g_band(V, 1.0, CONST) for V in speeds}
    lo20, hi20 = band[20000]["abs_gamma1_deg_at_band"]
    lo26, hi26 = band[26000]["abs_gamma1_deg_at_band"]
    assert (lo20, hi20) == pytest.approx((17.06, 22.33), abs=0.01)
    assert (lo26, hi26) == pytest.approx((12.29, 15.80), abs=0.01)
    assert band[26000]["alpha_g_at_max_angle"] == pytest.approx(110.65, abs=0.05)
    # the CSV agrees (E = 1, V1 = 26000 ft/s): 20 g is reached at 12.29 deg
    m = res.column("E") == 1.0
    u1sq = 26000.0**2 / (LAMBDA * G)
    a = np.interp(lo26, -res.column("gamma1_deg")[m][::-1],
                  res.column("alpha_max_over_u1sq")[m][::-1]) * u1sq
    assert a == pytest.approx(20.0, abs=2e-3)
    # keeping K_L sigma1 (the *_g column) moves the band by 0.2% only
    exact = claims_54.twenty_to_thirty_g_band(26000, 1.0, CONST, s=np.exp(-10.0))
    assert exact["abs_gamma1_deg_at_band"] == pytest.approx((lo26, hi26), rel=2e-3)


def test_claim_maximum_on_descending_branch():
    out = claims_54.descending_branch(-np.linspace(0.1, 40, 400) * DEG, [0.25, 0.5, 1, 2, 4, 16])
    assert out["max_gamma_star"] < 0 and out["min_gamma_star_minus_gamma1"] > 0


# --------------------------------------------------------------------------- spec & speed
def _spec_with(tmp_path, old, new):
    text = default_spec_text()
    assert old in text
    path = tmp_path / "spec.yaml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    line = text.replace(old, new, 1)[: text.index(old)].count("\n") + 1
    return load_spec(path), line


@pytest.mark.parametrize("n, old, new, key", [
    (23, "family: {K_L: [0.1, 0.3, 1, 3, 10]}", "family: {K_L: [0.05, 0.3, 1, 3, 10]}",
     "figures.23.family.K_L"),
    (22, "family: {gamma1_deg: [-5, -10, -20, -30]}", "family: {gamma1_deg: [-5, -10, -20, 30]}",
     "figures.22.family.gamma1_deg[3]"),
    (24, "gamma1_deg: {start: -3, stop: -40, n: 400}", "gamma1_deg: {start: -40, stop: -3, n: 400}",
     "figures.24.grid.gamma1_deg.start"),
    (26, "params: {eta1: 10, K_L: 1, V1_ft_s: 26000}\n    validation: {gamma1_deg: [-40",
     "params: {eta1: 10, K_L: 0.1, V1_ft_s: 26000}\n    validation: {gamma1_deg: [-40",
     "figures.26.params.K_L"),
    (25, "family: {E: [0.5, 1, 2, 4]}", "family: {E: [0, 1, 2, 4]}", "figures.25.family.E[0]"),
])
def test_spec_rejects_unphysical_entries(tmp_path, n, old, new, key):
    spec, line = _spec_with(tmp_path, old, new)
    with pytest.raises(SpecError) as err:
        validate_all(spec, [n])
    assert err.value.key == key and err.value.line == line
    if n in (23, 26):
        assert "reaches the ground" in str(err.value)


def test_spec_rejects_dense_entry(tmp_path):
    """C = K_L sigma1 - cos gamma1 >= 1: the entry is not in the thin outer atmosphere."""
    text = default_spec_text().replace("family: {K_L: [0.1, 0.3, 1, 3, 10]}",
                                       "family: {K_L: [10]}")
    text = text.replace("params: {eta1: 10, gamma1_deg: -20}",
                        "params: {eta1: 0.5, gamma1_deg: -20}")
    path = tmp_path / "spec.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(SpecError, match="must be below 1") as err:
        prepared(load_spec(path), 23)
    assert err.value.key == "figures.23.family.K_L"


def test_every_value_exists(fresh_spec):
    """Figs. 22-31 have a value at every grid point (no empty field, no infinity)."""
    for n in range(22, 32):
        fig, definition = prepared(fresh_spec, n)
        res = definition.compute(fig, fresh_spec.constants)
        assert not np.isinf(res.data).any() and not np.isnan(res.data).any()


# --------------------------------------------------------------------------- presentation
def test_fig24_grazing_mark_is_the_solvers(figure):
    """The K_L = 0.1 curve ends where its path grazes the ground: the mark sits at the solver's
    grazing entrance angle (25.84 deg) on the Eq. (95) curve; the exact Eq. (93) is drawn."""
    fig, res = figure(24)
    (mark,) = res.marks
    graze = float(sk.grazing_entrance_angle(0.1, 10.0))
    assert mark.x == -graze / DEG and mark.x == pytest.approx(25.8413, abs=1e-4)
    assert mark.y == float(sk.total_range_report(graze, 0.1, 10.0)) == pytest.approx(
        47.7108, abs=1e-4)
    assert mark.text == "grazes the ground" and mark.group == 0
    m = res.column("K_L") == 0.1
    assert res.column("gamma1_deg")[m][-1] == -mark.x
    dashdot = [c for c in res.curves if c.style == "dashdot" and c.x.size]
    assert len(dashdot) == 3
    np.testing.assert_array_equal(dashdot[0].y, res.column("xi_total_exact")[m])
    assert "8.9% above Eq. (93)" in res.note          # Eq. (95) at 3 deg, K_L = 10


def test_fig28_inset_marks_the_solvers_optimum(figure):
    """The inset: alpha_max/u1^2 against E at 20 deg, its minimum (E = 1.104, the report's
    'about one') marked where the solver puts it and where the claim finds it."""
    fig, res = figure(28)
    (inset,) = res.insets
    (mark,) = inset.marks
    E_opt, a_opt = sk.optimal_lift_to_drag(-20 * DEG)
    assert (mark.x, mark.y) == (E_opt, a_opt)
    assert f"E_opt = {E_opt:.3f}" in claims_54.claim_optimal_E(None).computed   # the claim's
    assert E_opt == pytest.approx(1.1043, abs=1e-4)
    (curve,) = inset.curves
    assert curve.x[0] <= E_opt <= curve.x[-1] and curve.y.min() >= a_opt
    assert "1.10" in inset.xlabel
    # placed in the upper left, where no curve of the main plot is: below it every curve stays
    x0, y0, w, h = inset.bounds
    lo, hi = 0.0, 40.0                                   # plot xlim
    top = max(c.y.max() for c in res.curves)
    for c in res.curves:
        inside = (c.x >= lo + x0 * (hi - lo)) & (c.x <= lo + (x0 + w) * (hi - lo))
        assert np.all(c.y[inside] < y0 * top)


def test_secondary_scales_physical_units(figure):
    """Figs. 22-23: X in miles on top (xi = 1 is 4.394 mi), h in thousands of ft on the right
    (eta = 1 is 23,200 ft); Figs. 26-31: g at V1 = 26,000 ft/s (alpha/u1^2 = 0.1 is 90.56 g)."""
    for n in (22, 23):
        _, res = figure(n)
        top, right = res.secondary
        assert (top.side, right.side) == ("x", "y")
        assert 1.0 * top.factor == 23200 / 5280 and 1.0 * right.factor * 1000 == 23200.0
        assert 4.0 * right.factor / right.factor == 4.0
    assert not figure(24)[1].secondary and not figure(25)[1].secondary
    for n in range(26, 32):
        _, res = figure(n)
        (right,) = res.secondary
        assert right.side == "y" and "26,000 ft/s" in right.label
        assert right.factor == (26000 / np.sqrt(LAMBDA * G)) ** 2
        assert 0.1 * right.factor == pytest.approx(90.563, abs=1e-3)
        # the g column is the exact column times the same factor
        _, base = figure(n)
        name = [c for c in base.columns if c.endswith("_g")][0]
        np.testing.assert_allclose(base.column(name),
                                   base.column(name.replace("_g", "_over_u1sq_exact"))
                                   * right.factor, rtol=1e-15)


def test_notes_state_the_reference_speed_from_the_constants(tmp_path):
    """The note under Figs. 26-31 (whose u1 is a speed) gives sqrt(lambda g) = 864 ft/s,
    computed: another lambda changes it (and Figs. 22-24 state lambda); Fig. 25, angles only,
    names no speed that belongs to none of its curves."""
    from glidecli.pipeline import compute

    spec = load_spec()
    for n in range(26, 32):
        assert "= 864 ft/s" in compute(spec, n)[1].note
    assert "ft/s" not in compute(spec, 25)[1].note
    assert "23,200 ft" in compute(spec, 22)[1].note
    path = tmp_path / "spec.yaml"
    path.write_text(default_spec_text().replace("lambda_ft: 23200", "lambda_ft: 20000"),
                    encoding="utf-8")
    other = load_spec(path)
    assert f"= {round(np.sqrt(20000 * G))} ft/s" in compute(other, 26)[1].note
    assert "20,000 ft" in compute(other, 23)[1].note


# --------------------------------------------------------------------------- exact zeros
def test_exact_zeros_at_the_ends_of_the_path(figure):
    """xi = 0 at the entry by Eq. (94) exactly (its logarithm is formed as ln(1 + x) with x = 0
    there, not ln((2+phi)/phi) + ln(phi/(2+phi)), which left ~1e-14), and by Eq. (93); eta
    returns to eta1 exactly at the exit."""
    for g in np.linspace(-0.5, -80, 120):
        for K in (0.1, 0.3, 1, 3, 10, 100):
            for e in (5, 10, 20):
                g1 = g * DEG
                if sk.ground_clearance_margin(g1, K, e) <= 0:
                    continue
                assert sk.range_report(g1, g1, K, e) == 0.0, (g, K, e)
                assert sk.range_exact(g1, g1, K, e) == 0.0
                assert sk.altitude(-g1, g1, K, e) == e == sk.altitude(g1, g1, K, e)
    for n in (22, 23):
        _, res = figure(n)
        entry = res.column("gamma_deg") == res.column("gamma_deg")[0]
        first = np.r_[True, np.diff(res.column(res.columns[0])) != 0]
        for col in ("xi", "xi_exact", "X_mi", "X_exact_mi"):
            assert np.all(res.column(col)[first] == 0.0), col
        assert np.all(res.column("eta")[first] == 10.0) and entry[0]
        last = np.r_[first[1:], True]
        assert np.all(res.column("eta")[last] == 10.0)


def test_exact_zero_at_the_grazing_entry(tmp_path):
    """Where a Fig. 24 curve ends on the ground, eta_low is exactly 0 (the row is defined by
    eta_low = 0); before, the angle's trip through degrees and a logarithm left 9e-16 for some
    K_L (e.g. 0.1553 at eta1 = 5).  Near the ground eta_low keeps its relative accuracy."""
    from glidecli.pipeline import compute

    text = default_spec_text().replace("family: {K_L: [0.1, 1, 10]}",
                                       "family: {K_L: [0.02, 0.05, 0.1, 0.1553, 0.2]}")
    text = text.replace("gamma1_deg: {start: -3, stop: -40, n: 400}",
                        "gamma1_deg: {start: -10, stop: -40, n: 400}")
    text = text.replace("    params: {eta1: 10}\n    validation: {V1_ft_s: 26000, E: 1, gamma1",
                        "    params: {eta1: 5}\n    validation: {V1_ft_s: 26000, E: 1, gamma1")
    path = tmp_path / "spec.yaml"
    path.write_text(text, encoding="utf-8")
    _, res = compute(load_spec(path), 24)
    ends = 0
    for K, mask in curves_of(res, "K_L").items():
        if res.column("gamma1_deg")[mask][-1] != -40:
            ends += 1
            assert res.column("eta_low")[mask][-1] == 0.0, K
            assert np.all(res.column("eta_low")[mask][:-1] > 0)
    assert ends == 5
    g = -1e-3 + float(sk.grazing_entrance_angle(0.1, 10.0))    # just before the ground
    eta = float(sk.lowest_altitude(g + 2e-3, 0.1, 10.0))
    s = 0.1 * np.exp(-10.0)
    ref = np.log(0.1 / (s + 2 * np.sin(0.5 * (g + 2e-3)) ** 2))
    assert eta == pytest.approx(ref, rel=1e-13)


# --------------------------------------------------------------------------- bounds
@pytest.mark.parametrize("n, old, new, key, says", [
    (24, "gamma1_deg: {start: -3, stop: -40, n: 400}",
     "gamma1_deg: {start: -1e-300, stop: -40, n: 400}", "figures.24.grid.gamma1_deg.start",
     "(-90, -0.1]"),
    (24, "gamma1_deg: {start: -3, stop: -40, n: 400}",
     "gamma1_deg: {start: -0.5, stop: -40, n: 400}", "figures.24.grid.gamma1_deg.start",
     "phi = K_L sigma1/sin^2 gamma1"),
    (22, "{V1_ft_s: 26000, E: 1}   # full", "{V1_ft_s: 26000, E: 1e-6}   # full",
     "figures.22.validation.E", "[0.1, 100]"),
    (22, "{V1_ft_s: 26000, E: 1}   # full", "{V1_ft_s: 1e300, E: 1}   # full",
     "figures.22.validation.V1_ft_s", "escape speed"),
    (23, "family: {K_L: [0.1, 0.3, 1, 3, 10]}", "family: {K_L: [0.1, 0.3, 1, 3, 1e300]}",
     "figures.23.family.K_L[4]", "(0, 1000]"),
    (22, "family: {gamma1_deg: [-5, -10, -20, -30]}", "family: {gamma1_deg: [-0.2, -10]}",
     "figures.22.family.gamma1_deg", "phi"),
    (22, "gamma_over_gamma1: {start: 1, stop: -1, n: 401}",
     "gamma_over_gamma1: {start: 1, stop: -1, n: 1000000}",
     "figures.22.grid.gamma_over_gamma1.n", "20,000 points"),
    (22, "family: {gamma1_deg: [-5, -10, -20, -30]}",
     "family: {gamma1_deg: [" + ", ".join(str(-5 - 0.1 * i) for i in range(60)) + "]}",
     "figures.22.family.gamma1_deg", "at most 50 curves"),
    (25, "family: {E: [0.5, 1, 2, 4]}", "family: {E: [0.01, 1, 2, 4]}", "figures.25.family.E[0]",
     "stiff"),
    (25, "validation: {gamma1_deg: [-40, -30, -20, -10, -5]",
     "validation: {gamma1_deg: [" + ", ".join(str(-1 - i) for i in range(25))
     + "]", "figures.25.validation.gamma1_deg", "at most 20"),
    (25, "gamma1_deg: {start: -40, stop: -0.1, n: 400}",
     "gamma1_deg: {start: -40, stop: -1e-300, n: 400}", "figures.25.grid.gamma1_deg.stop",
     "underflow"),
    (28, "entry_speeds_ft_s: [20000, 26000]", "entry_speeds_ft_s: [20000, 1e300]",
     "figures.28.validation.entry_speeds_ft_s[1]", "[2000, 40000]"),
    (28, "inset_gamma1_deg: -20", "inset_gamma1_deg: -1e-300", "figures.28.params.inset_gamma1_deg",
     "[-60, -1]"),
    (26, "params: {eta1: 10, K_L: 1, V1_ft_s: 26000}\n    validation: {gamma1_deg: [-40, -30, "
         "-20, -10, -5], eta1_far: 40", "params: {eta1: 10, K_L: 1, V1_ft_s: 26000}\n    "
         "validation: {gamma1_deg: [-40, -30, -20, -10, -5], eta1_far: 1e300",
     "figures.26.validation.eta1_far", "(0, 200]"),
])
def test_spec_bounds(tmp_path, n, old, new, key, says):
    spec, line = _spec_with(tmp_path, old, new)
    with pytest.raises(SpecError) as err:
        validate_all(spec, [n])
    assert err.value.key == key and says in err.value.message
    assert line - 2 <= err.value.line <= line + 2


def test_spec_bounds_the_overlay_work(tmp_path):
    """--overlay integrates the full Eqs. (45) overlay_n times per curve: at most 2,000 runs."""
    text = default_spec_text().replace("family: {E: [0.5, 1, 2, 4]}",
                                       "family: {E: [0.5, 1, 2, 4, 8, 16]}", 1)
    text = text.replace("eta1_far: 40, overlay_n: 30}", "eta1_far: 40, overlay_n: 334}", 1)
    path = tmp_path / "spec.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(SpecError, match="2,004 integrations") as err:
        validate_all(load_spec(path), [25])
    assert err.value.key == "figures.25.validation.overlay_n"
    path.write_text(text.replace("overlay_n: 334}", "overlay_n: 333}", 1), encoding="utf-8")
    validate_all(load_spec(path), [25])                             # 1,998 runs: accepted


@pytest.mark.parametrize("args, old, new, key", [
    (["fig", "24"], "gamma1_deg: {start: -3, stop: -40, n: 400}",
     "gamma1_deg: {start: -1e-300, stop: -40, n: 400}", "figures.24.grid.gamma1_deg.start"),
    (["fig", "22", "--overlay"], "validation: {V1_ft_s: 26000, E: 1}   # full",
     "validation: {V1_ft_s: 26000, E: 1e-6}   # full", "figures.22.validation.E"),
])
def test_cli_refuses_the_reproductions(tmp_path, capsys, args, old, new, key):
    """The issue's reproductions of Sec. 5.4: exit 2, one line naming the key, no warning,
    no file written (fig 22 --overlay with E = 1e-6 ran past 300 s)."""
    from glidecli.cli import main

    path = tmp_path / "spec.yaml"
    path.write_text(default_spec_text().replace(old, new, 1), encoding="utf-8")
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as done:
        main([*args, "--spec", str(path), "--out", str(out), "-q"])
    assert done.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and key in err[0]
    assert not out.exists() or not any(out.iterdir())


def test_integration_budget_and_message_name_the_key(monkeypatch, fresh_spec):
    """Every skipping path has a budget of its own (200,000 evaluations); an exhausted run of the
    full equations names the spec section to change."""
    from glidecli.checks import skip as checks_skip

    assert checks_skip.BUDGET == 200_000
    monkeypatch.setattr(checks_skip, "BUDGET", 50)
    fig = check_subject(fresh_spec, 24)
    with pytest.raises(IntegrationError, match="more than 50 evaluations") as err:
        overlay_function(24)(fig, fresh_spec.constants)
    assert "change figures.24.validation" in str(err.value)


def test_figs25_31_entry_too_deep_for_the_checks_is_a_spec_error(tmp_path):
    """At eta1 = 3 (K_L = 1, E = 0.5) the load falls from the entry on at the checked angles,
    so verify's integration meets no maximum: a spec error at params.eta1, not a failed check.
    At eta1 = 4 the condition 2 K_L sigma1 / E < sin|gamma1| holds and verify passes."""
    import pathlib

    import glidecli
    from glidecli.pipeline import validate_all
    from glidecli.spec import SpecError, load_spec

    text = pathlib.Path(glidecli.__file__).with_name("figures.yaml").read_text(encoding="utf-8")
    head, tail = text.split("\n  26:\n", 1)
    block, rest = tail.split("\n  27:\n", 1)
    for eta1, ok in ((3, False), (4, True)):
        path = tmp_path / f"s{eta1}.yaml"
        edited = block.replace("params: {eta1: 10, K_L: 1,", f"params: {{eta1: {eta1}, K_L: 1,")
        assert edited != block
        path.write_text(head + "\n  26:\n" + edited + "\n  27:\n" + rest, encoding="utf-8")
        if ok:
            validate_all(load_spec(path), [26])
        else:
            with pytest.raises(SpecError, match=r"figures\.26\.params\.eta1: the entry is too"):
                validate_all(load_spec(path), [26])
