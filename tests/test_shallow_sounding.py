"""Figs. 7-11 (Secs. 5.1-5.2) against independent numerical solutions written here.

Sec. 5.1: the shallow-path system Eqs. (48) is integrated as a differential-algebraic system
(gamma algebraic, fixed at each step by a 2x2 linear solve of Eq. 48-3 and the time derivative
of the constraint K_L u^2 sigma = 1), with the velocity as independent variable; the closed
forms (49)-(52), the corrected (55)-(56) and the 5.1.2 / 5.1.3 forms are compared with it.  The
unsimplified Eqs. (45) are integrated in time from the same state to measure what the shallow
path approximation costs.  Sec. 5.2: the vertical-flight equations (57) are integrated in time to
the apex (event u = 0) and, as a second method, the peak is found by quadrature of the linear
ODE d(u^2/2)/d eta = -1 - 2 K_D exp(-eta) u^2/2 that (57) reduces to.
"""

import dataclasses
import math

import numpy as np
import pytest
from helpers import curves_of
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq
from scipy.special import exp1

from glidecli.checks import check_subject, verify_function
from glidecli.pipeline import validate_all
from glidecli.spec import SpecError, default_spec_text, load_spec
from glidecli.units import DEG

TIGHT = dict(method="DOP853", rtol=1e-12, atol=1e-14)


# --------------------------------------------------------------------------- Eqs. (48) as a DAE
def dae_rates(u, sigma, K_D):
    """(du/dt, gamma) of Eqs. (48): Eq. (48-3) u' + gamma = -K_D u^2 sigma, and the time
    derivative of (48-4) with sigma' = -u sigma gamma (48-2): 2 sigma u u' - u^3 sigma gamma = 0."""
    A = np.array([[1.0, 1.0], [2 * sigma * u, -u**3 * sigma]])
    b = np.array([-K_D * u * u * sigma, 0.0])
    return np.linalg.solve(A, b)


def shallow_dae(u_from, u_to, K_L, E, u_eval):
    """Integrate Eqs. (48) with u as the independent variable from a consistent state
    (xi = tau = 0, sigma = 1/(K_L u_from^2)); returns xi, sigma, tau, gamma at ``u_eval``."""
    K_D = K_L / E

    def rhs(u, z):
        xi, sigma, tau = z
        du, gamma = dae_rates(u, sigma, K_D)
        return [u / du, -u * sigma * gamma / du, 1.0 / du]

    sol = solve_ivp(rhs, (u_from, u_to), [0.0, 1.0 / (K_L * u_from**2), 0.0], t_eval=u_eval,
                    **TIGHT)
    assert sol.status == 0
    xi, sigma, tau = sol.y
    gamma = np.array([dae_rates(u, s, K_D)[1] for u, s in zip(sol.t, sigma)])
    return xi, sigma, tau, gamma


# --------------------------------------------------------------------------- Eqs. (45)
def full_eqs(t, y, K_L, K_D):
    """Eqs. (45): xi' = u cos g, eta' = u sin g, u' = -sin g - K_D u^2 e^-eta,
    u g' = -cos g + K_L u^2 e^-eta (eta = -ln sigma), and tau' = 1.  (Scalar math: the runs
    of these tests take ~10^5 evaluations, a quarter less time than with numpy's scalars.)"""
    xi, eta, u, g, tau = y
    s, cos_g, sin_g = math.exp(-eta), math.cos(g), math.sin(g)
    return [u * cos_g, u * sin_g, -sin_g - K_D * u * u * s, (-cos_g + K_L * u * u * s) / u, 1.0]


_FULL_RUNS: dict = {}


def full_from_shallow_state(u0, u_end, K_L, E, samples=20000):
    """Eqs. (45) from the shallow-path state at u0 (eta from Eq. 49, gamma from Eq. 50, both
    written out here) until u = u_end or eta = 0; the run sampled densely in time.  Kept per
    arguments (read-only): Fig. 7's E = 5 run and its K_L = 100 curve (u from 1 to 0.1,
    E = 10) are Fig. 8's E = 5 and E = 10 runs."""
    key = tuple(float(a) for a in (u0, u_end, K_L, E)) + (samples,)
    if key not in _FULL_RUNS:
        run = _full_from_shallow_state(u0, u_end, K_L, E, samples)
        run.setflags(write=False)
        _FULL_RUNS[key] = run
    return _FULL_RUNS[key]


def _full_from_shallow_state(u0, u_end, K_L, E, samples):
    eta0 = np.log(K_L) + 2 * np.log(u0)
    g0 = -2 / (E * (2 + u0 * u0))
    slow = lambda t, y, *a: y[2] - u_end  # noqa: E731
    ground = lambda t, y, *a: y[1]  # noqa: E731
    slow.terminal = ground.terminal = True
    sol = solve_ivp(full_eqs, (0, 1e5), [0, eta0, u0, g0, 0], args=(K_L, K_L / E),
                    events=[slow, ground], dense_output=True, **TIGHT)
    assert sol.status == 1
    return sol.sol(np.linspace(0, sol.t[-1], samples))


# --------------------------------------------------------------------------- Fig. 7
def test_fig07_altitude_matches_the_dae(figure):
    """Eq. (49) at every CSV point against Eqs. (48) integrated from u = 1 (E = 10; eta(u) of
    the shallow path does not depend on E)."""
    fig, res = figure(7)
    for K_L, m in curves_of(res, "K_L").items():
        u, eta = res.column("u")[m], res.column("eta")[m]
        xi, sigma, tau, gamma = shallow_dae(u[-1], u[0], K_L, 10.0, u[::-1])
        assert np.max(np.abs(-np.log(sigma[::-1]) - eta)) < 1e-9
        assert np.max(np.abs(K_L * u**2 * sigma[::-1] - 1)) < 1e-10     # no constraint drift


def test_fig07_curves_only_above_the_ground(figure):
    """Each curve runs from u = 1/sqrt(K_L) (where eta = 0; the grid starts at 0.07, below
    K_L = 200's 0.0707) to u = 1, >= 200 points."""
    fig, res = figure(7)
    assert sorted(curves_of(res, "K_L")) == [5, 10, 20, 50, 100, 200]
    assert fig.grid.u.start < 1 / np.sqrt(200)
    for K_L, m in curves_of(res, "K_L").items():
        u, eta = res.column("u")[m], res.column("eta")[m]
        assert m.sum() >= 200 and np.all(eta >= 0) and np.all(np.diff(u) > 0)
        assert u[0] == pytest.approx(1 / np.sqrt(K_L), rel=1e-14) and u[-1] == 1
        assert eta[0] == 0 and res.column("h_ft")[m][0] == 0     # exactly: no log's residue
        assert eta[-1] == pytest.approx(np.log(K_L), rel=1e-14)     # at u = 1, sigma = 1/K_L


# --------------------------------------------------------------------------- Fig. 8
def test_fig08_inclination_matches_the_dae(figure):
    """Eq. (50) against the algebraic gamma of Eqs. (48), u from 1 down to the first u > 0."""
    fig, res = figure(8)
    assert sorted(curves_of(res, "E")) == [5, 10, 15, 20, 30, 40]
    for E, m in curves_of(res, "E").items():
        u, g = res.column("u")[m], res.column("gamma_deg")[m] * DEG
        assert m.sum() >= 200 and u[0] == 0 and u[-1] == 1 and np.all(g < 0)
        pos = u > 0
        *_, gamma = shallow_dae(1.0, u[pos][0], 50.0, E, u[pos][::-1])
        assert np.max(np.abs(gamma[::-1] / g[pos] - 1)) < 1e-9
        # u -> 0: the steady glide, tan(gamma) ~ gamma = -1/E
        assert g[0] == pytest.approx(-1 / E, rel=1e-14)


def test_altitude_and_velocity_decrease_along_a_shallow_path():
    """Sec. 5.1 after Eq. (50): gamma < 0 (the altitude decreases), so the velocity decreases
    too: du/dt < 0 along the DAE solution, and eta falls with u."""
    for E in (5.0, 40.0):
        for u in (0.05, 0.5, 1.0, 3.0):
            du, gamma = dae_rates(u, 1 / (20 * u * u), 20 / E)
            assert gamma < 0 and du < 0


# --------------------------------------------------------------------------- Fig. 9
def test_fig09_alpha_beta_are_range_and_time_of_the_dae(figure):
    """xi/E and tau/E along Eqs. (48) differ from alpha(u) and beta(u) of the CSV by constants
    (Eqs. 51-52), for K_L = 200 and E = 10 from u = 1.5 down to 0.1."""
    _, res = figure(9)
    u, a, b = res.column("u"), res.column("alpha"), res.column("beta")
    assert len(u) >= 200 and u[0] == pytest.approx(0.1) and u[-1] == pytest.approx(1.5)
    E = 10.0
    xi, sigma, tau, _ = shallow_dae(u[-1], u[0], 200.0, E, u[::-1])
    assert np.max(np.abs(xi[::-1] / E - (a - a[-1]))) < 1e-9 * np.ptp(a)
    assert np.max(np.abs(tau[::-1] / E - (b - b[-1]))) < 1e-9 * np.ptp(b)
    # the report's definitions fix the constants: alpha(1) = -1/2, beta(1) = 1, beta(sqrt 2) = 0
    k = np.argmin(np.abs(u - 1))
    assert u[k] == pytest.approx(1) and a[k] == pytest.approx(-0.5, abs=1e-14)
    assert b[k] == pytest.approx(1, abs=1e-14)


# --------------------------------------------------------------------------- Eqs. (53)-(56)
K_L_RUN, E_RUN = 30.0, 12.0
U_RUN = np.linspace(1.4, 0.2, 13)


@pytest.fixture(scope="module")
def run():
    """One DAE run of Eqs. (48), sampled at 13 speeds."""
    xi, sigma, tau, gamma = shallow_dae(U_RUN[0], U_RUN[-1], K_L_RUN, E_RUN, U_RUN)
    return dict(u=U_RUN, xi=xi, sigma=sigma, eta=-np.log(sigma), tau=tau)


def test_invariants_53_54_are_constant_along_the_dae(run):
    from glidecli.solver import shallow as sh

    e53 = sh.energy_invariant(run["xi"], run["eta"], run["u"], E_RUN)
    e54 = sh.time_invariant(run["tau"], run["sigma"], run["u"], E_RUN, K_L_RUN)
    assert np.ptp(e53) < 1e-10 and np.ptp(e54) < 1e-10


def test_corrected_55_56_against_the_dae_and_the_printed_forms_fail(run):
    """Corrected Eqs. (55)-(56) (E8, E9) between every pair of run points; the printed (55)
    (overall sign) and (56) (sign of E (u_f - u_i)) are off by the size of the quantity."""
    from glidecli.solver import shallow as sh

    i, f = np.triu_indices(len(U_RUN), 1)
    dxi = run["xi"][f] - run["xi"][i]
    dtau = run["tau"][f] - run["tau"][i]
    xi55 = sh.range_between(run["eta"][i], run["eta"][f], run["u"][i], run["u"][f], E_RUN)
    tau56 = sh.time_between(run["sigma"][i], run["sigma"][f], run["u"][i], run["u"][f], E_RUN,
                            K_L_RUN)
    assert np.max(np.abs(xi55 - dxi)) < 1e-9 * np.max(dxi)
    assert np.max(np.abs(tau56 - dtau)) < 1e-9 * np.max(dtau)
    printed55 = E_RUN * (run["eta"][f] - run["eta"][i] + (run["u"][f] ** 2 - run["u"][i] ** 2) / 2)
    printed56 = (2 * E_RUN * np.sqrt(K_L_RUN)
                 * (np.sqrt(run["sigma"][f]) - np.sqrt(run["sigma"][i]))
                 + E_RUN * (run["u"][f] - run["u"][i]))
    assert np.allclose(printed55, -dxi, rtol=1e-9)                 # exactly the wrong sign
    assert np.min(np.abs(printed56 - dtau) / dtau) > 0.05


def test_quasi_steady_5_1_2_against_its_own_model():
    """Sec. 5.1.2: drop (W/g) dV/dt from Eq. (3), i.e. u' from Eq. (48-3): gamma = -K_D u^2
    sigma = -1/E, u = 1/sqrt(K_L sigma).  Integrated in time here, from sigma = 0.01 down
    to the ground; the corrected range formula and the (right) time formula follow it, the
    printed range formula has the wrong sign."""
    from glidecli.solver import shallow as sh

    K_L, E = 2000.0, 15.0
    K_D = K_L / E

    def rhs(t, z):
        xi, eta = z
        sigma = np.exp(-eta)
        u = 1 / np.sqrt(K_L * sigma)
        gamma = -K_D * u * u * sigma
        return [u, u * gamma]

    ground = lambda t, z: z[1]  # noqa: E731
    ground.terminal = True
    sol = solve_ivp(rhs, (0, 1e4), [0, np.log(100)], events=ground, dense_output=True, **TIGHT)
    t = np.linspace(0, sol.t[-1], 9)
    xi, eta = sol.sol(t)
    sigma = np.exp(-eta)
    assert np.allclose(sh.range_quasi_steady(eta[0], eta, E), xi, rtol=1e-10, atol=1e-10)
    assert np.allclose(sh.time_quasi_steady(sigma[0], sigma, E, K_L), t, rtol=1e-10, atol=1e-10)
    printed = -E * (eta[0] - eta)       # xi2 - xi1 from the printed xi1 - xi2 = E (eta1 - eta2)
    assert np.allclose(printed[1:], -xi[1:], rtol=1e-10)           # exactly the wrong sign
    # and it is the limit of Eq. (55) when the kinetic energy changes little (here u < 0.25):
    # the kinetic term adds 1.3% to the range of the first eighth of the descent, 0.54% overall
    u = 1 / np.sqrt(K_L * sigma)
    full = sh.range_between(eta[0], eta, u[0], u, E)
    assert u.max() < 0.25 and np.max(np.abs(full[1:] / xi[1:] - 1)) < 0.015


def test_hypervelocity_5_1_3_against_its_own_model():
    """Sec. 5.1.3: drop W sin(gamma) from Eq. (3): u' = -K_D u^2 sigma with K_L u^2 sigma = 1
    kept (sigma follows from the differentiated constraint).  From u = 30 to u = 20: the
    corrected formulas follow the integration; Eqs. (55)-(56) tend to them at this speed."""
    from glidecli.solver import shallow as sh

    K_L, E = 2.0, 3.0
    K_D = K_L / E

    def rhs(t, z):
        xi, sigma, u = z
        du = -K_D * u * u * sigma
        return [u, -2 * sigma * du / u, du]

    slow = lambda t, z: z[2] - 20  # noqa: E731
    slow.terminal = True
    sol = solve_ivp(rhs, (0, 1e3), [0, 1 / (K_L * 900), 30.0], events=slow, dense_output=True,
                    **TIGHT)
    t = np.linspace(0, sol.t[-1], 9)
    xi, sigma, u = sol.sol(t)
    assert np.allclose(sh.range_hypervelocity(30.0, u, E), xi, rtol=1e-10, atol=1e-9)
    assert np.allclose(sh.time_hypervelocity(30.0, u, E), t, rtol=1e-10, atol=1e-10)
    eta = -np.log(sigma)
    full = sh.range_between(eta[0], eta, 30.0, u, E)
    assert np.max(np.abs(full[1:] / xi[1:] - 1)) < 0.01


def test_flattest_descent_is_faster_than_slowest_descent():
    """Sec. 5.1.2: range ~ E, time ~ E sqrt(C_L); the flattest descent needs a lower C_L (angle
    of attack) and a higher speed.  Parabolic polar of Fig. 6 (C_D0 = 0.015, K = 0.042):
    C_L = 0.598 (flattest) and 1.035 (slowest); speed ratio 3^(1/4) = 1.316."""
    from glidecli.statements.shallow_sounding import flattest_and_slowest_descent

    CD0, K = 0.015, 0.042
    cl = np.linspace(0.05, 3, 600001)
    E = cl / (CD0 + K * cl**2)
    got = flattest_and_slowest_descent(CD0, K)
    assert got["CL_flattest"] == pytest.approx(cl[np.argmax(E)], abs=1e-5)
    assert got["CL_slowest"] == pytest.approx(cl[np.argmax(E * np.sqrt(cl))], abs=1e-5)
    assert got["CL_flattest"] == pytest.approx(0.5976, abs=1e-4)
    assert got["CL_slowest"] == pytest.approx(1.0351, abs=1e-4)
    assert got["speed_ratio"] == pytest.approx(1.3161, abs=1e-4) and got["speed_ratio"] > 1


# --------------------------------------------------------------------------- Eqs. (45)
E_FIG8 = [5, 10, 15, 20, 30, 40]
# max |gamma_45 / gamma_50 - 1| along Eqs. (45) from the shallow state at u = 1 to the ground
# (K_L = 100, u = 0.1), measured: 6.12%, 3.13%, 2.10%, 1.58%, 1.06%, 0.79% (about 0.31/E). The
# maximum sits in the first phugoid swing after the start; below u = 0.5 it is under 1.3%.
MEASURED_GAMMA_DEV = [0.0612, 0.0313, 0.0210, 0.0158, 0.0106, 0.0079]


@pytest.mark.slow
def _subject(spec, number, **changes):
    """What figure ``number``'s check receives (its entry, with ``changes``, and its inputs)."""
    chk = check_subject(spec, number)
    return dataclasses.replace(chk, entry=dataclasses.replace(chk.entry, **changes))


@pytest.mark.parametrize("E,measured", list(zip(E_FIG8, MEASURED_GAMMA_DEV)))
def test_fig08_shallow_path_against_full_equations(figure, spec, E, measured):
    """How far the shallow path is from Eqs. (45) started on it: gamma within 0.35/E (relative)
    of Eq. (50) over u in [0.1, 1], and the verify validation number is this deviation (E = 10:
    verify's row of that curve, computed alone)."""
    run = full_from_shallow_state(1.0, 0.1, 100.0, E)
    dev = np.max(np.abs(run[3] / (-2 / (E * (2 + run[2] ** 2))) - 1))
    assert dev < 0.35 / E
    assert dev == pytest.approx(measured, abs=5e-4)
    assert run[2, -1] == pytest.approx(0.1, abs=1e-3)       # reached the ground near u = 0.1
    if E == 10:
        (check,) = verify_function(8)(_subject(spec, 8, family=(E,)), spec.constants)
        assert check.curve == "E = 10"
        assert check.validation == pytest.approx(dev, rel=0.01)
        assert check.verification < 1e-9


@pytest.mark.slow
def test_fig07_shallow_path_against_full_equations(figure):
    """Eqs. (45) from the shallow state at u = 1 with E = 10 down to each curve's end: eta stays
    within 0.0067 of Eq. (49) (measured 0.00667 for every K_L: eta - ln K_L is a function of u
    alone in both models).  With E = 5 it is 0.024, with E = 40 0.00045."""
    fig, res = figure(7)
    devs = []
    for K_L, m in curves_of(res, "K_L").items():
        run = full_from_shallow_state(1.0, res.column("u")[m][0], K_L, 10.0)
        devs.append(np.max(np.abs(run[1] - (np.log(K_L) + 2 * np.log(run[2])))))
    assert max(devs) < 0.0070 and min(devs) > 0.0060 and np.ptp(devs) < 1e-5
    run = full_from_shallow_state(1.0, 0.1, 100.0, 5.0)
    dev = np.max(np.abs(run[1] - (np.log(100) + 2 * np.log(run[2]))))
    assert dev == pytest.approx(0.0241, abs=2e-4)


@pytest.mark.slow
def test_fig09_shallow_path_against_full_equations():
    """alpha and beta of Eqs. (51)-(52) against xi/E, tau/E of Eqs. (45) (K_L = 200, E = 10,
    u from 1.5 to 0.1): deviation / range 0.095% for alpha and 0.43% for beta."""
    from glidecli.solver import shallow as sh

    run = full_from_shallow_state(1.5, 0.1, 200.0, 10.0)
    law_a = sh.alpha_function(run[2]) - sh.alpha_function(1.5)
    law_b = sh.beta_function(run[2]) - sh.beta_function(1.5)
    da = np.max(np.abs(run[0] / 10 - law_a)) / np.ptp(law_a)
    db = np.max(np.abs(run[4] / 10 - law_b)) / np.ptp(law_b)
    assert da == pytest.approx(0.00095, abs=5e-5) and db == pytest.approx(0.0043, abs=2e-4)


@pytest.mark.slow
def test_verify_catches_a_perturbed_closed_form(spec, monkeypatch):
    """Verify's rows of Figs. 8 and 10 are tight, and a closed form off by 1e-4 shows in them.
    Fig. 8's verification numbers come from Eqs. (48) as a DAE alone: its runs of Eqs. (45)
    (the validation, ~8 CPU-s, tested in test_fig08_shallow_path_against_full_equations) are
    stood in for here by a path far from the closed form, which must show in the validation
    column only.  Perturbed, Fig. 8 is checked on its cheapest curve alone (E = 5: its run of
    Eqs. (45) costs ~E; the perturbation moves every curve alike)."""
    from glidecli.checks import shallow_sounding as chk
    from glidecli.solver import shallow as sh
    from glidecli.solver import sounding as snd

    const = spec.constants
    fig8, fig10 = _subject(spec, 8), _subject(spec, 10)
    with monkeypatch.context() as patch:
        far = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.5], [1.0, 1.0], [0.0, 1.0]])
        patch.setattr(chk, "full_run", lambda *args, **kwargs: far)   # (xi, eta, u, gamma, tau)
        rows8 = verify_function(8)(fig8, const)
    assert [c.curve for c in rows8] == [f"E = {E:g}" for E in fig8.entry.family]
    assert min(c.validation for c in rows8) > 1             # the stand-in's, not the DAE's
    good8 = max(c.verification for c in rows8)
    good10 = max(c.verification for c in verify_function(10)(fig10, const))
    assert good8 < 1e-9 and good10 < 1e-9
    cheapest8 = _subject(spec, 8, family=(min(fig8.entry.family),))
    assert min(fig8.entry.family) == 5
    incl, climb = sh.shallow_inclination, snd.peak_climb
    monkeypatch.setattr(sh, "shallow_inclination", lambda u, E: incl(u, E) * (1 + 1e-4))
    monkeypatch.setattr(snd, "peak_climb", lambda *a: climb(*a) * (1 + 1e-4))
    (bad8,) = verify_function(8)(cheapest8, const)
    assert bad8.curve == "E = 5" and bad8.verification > 1e-6
    assert min(c.verification for c in verify_function(10)(fig10, const)) > 1e-6


def test_a_failed_integration_is_an_error_that_names_the_figure(figure, spec, monkeypatch):
    """An integration of the checks that cannot finish (here: a budget of 50 evaluations of the
    equations) raises IntegrationError naming the figure and curve, never a number; verify turns
    it into one failed row that says so."""
    from glidecli.checks import is_failure, verify_figure
    from glidecli.checks import shallow_sounding as chk
    from glidecli.motion import IntegrationError, integrate

    fig8 = _subject(spec, 8)
    const = spec.constants
    with pytest.raises(IntegrationError, match=r"^fig 8, E = 10: Eqs\. \(45\): more than 50 "):
        chk.full_run(1.0, 0.1, 100.0, 10.0, 0.0, "fig 8, E = 10: Eqs. (45)", budget=50)
    # a "climb" launched downwards (u1 < 0, vacuum) has no apex: the required event is missing
    with pytest.raises(IntegrationError, match=r"^fig 10, u1 = -0\.5: .*'apex' did not occur"):
        chk.vertical_apex(-0.5, 0.0, 0.0, "fig 10, u1 = -0.5: Eqs. (57)")
    monkeypatch.setattr(chk, "integrate", lambda *a, **k: integrate(*a, **{**k, "budget": 50}))
    with pytest.raises(IntegrationError, match=r"^fig 8, E = 5: "):
        verify_function(8)(fig8, const)
    for number in (7, 8, 9, 10, 11):
        (row,) = verify_figure(spec, number)
        assert is_failure(row) and row.measure == "error"
        assert row.note.startswith(f"integration failed: fig {number}")
        assert "more than 50 evaluations" in row.note


# --------------------------------------------------------------------------- Sec. 5.2
def vertical(t, y, K_D):
    """Eqs. (57) with eta = -ln sigma: eta' = u, u' = -1 - K_D u^2 exp(-eta)."""
    eta, u = y
    return [u, -1 - K_D * u * u * np.exp(-eta)]


def apex_by_time_integration(u1, K_D, eta1):
    top = lambda t, y, K: y[1]  # noqa: E731
    top.terminal, top.direction = True, -1
    sol = solve_ivp(vertical, (0, 2 * u1 + 5), [eta1, u1], args=(K_D,), events=top, **TIGHT)
    assert sol.status == 1
    return sol.y_events[0][0][0]


def apex_by_quadrature(u1, K_D, eta1):
    """(57) gives the linear ODE d eps / d eta = -1 - 2 K_D e^-eta eps (eps = u^2/2), whose
    solution vanishes where int_eta1^eta2 exp(2 K_D (e^-eta1 - e^-s)) ds = u1^2/2."""
    w = lambda s: np.exp(2 * K_D * (np.exp(-eta1) - np.exp(-s)))  # noqa: E731
    F = lambda e2: quad(w, eta1, e2, epsabs=0, epsrel=1.2e-14, limit=200)[0] - u1 * u1 / 2  # noqa
    return brentq(F, eta1, eta1 + u1 * u1 / 2 + 1e-300, xtol=1e-300, rtol=1e-15)


FIG10_POINTS = [1, 4, 40, 80, 120, 160, 200, 240, 280, 320, 360, 400]   # u1 = 0.025 ... 10


@pytest.mark.parametrize("K_D", [0.0, 0.01, 0.1, 1.0])
def test_fig10_peak_matches_time_integration_to_the_apex(figure, K_D):
    _, res = figure(10)
    m = curves_of(res, "K_D")[K_D]
    u1, eta2 = res.column("u1")[m], res.column("eta2")[m]
    assert m.sum() >= 200 and u1[0] == 0 and u1[-1] == 10 and eta2[0] == 0
    ode = np.array([apex_by_time_integration(u1[k], K_D, 0.0) for k in FIG10_POINTS])
    assert np.max(np.abs(eta2[FIG10_POINTS] / ode - 1)) < 1e-10


@pytest.mark.parametrize("K_D", [0.01, 0.1, 1.0])
def test_fig10_peak_matches_quadrature_to_rounding(figure, K_D):
    """A second, tighter method: at u1 = 0.025 the climb is 3e-4 and must still have 13 digits."""
    _, res = figure(10)
    m = curves_of(res, "K_D")[K_D]
    u1, eta2 = res.column("u1")[m], res.column("eta2")[m]
    q = np.array([apex_by_quadrature(u1[k], K_D, 0.0) for k in FIG10_POINTS])
    assert np.max(np.abs(eta2[FIG10_POINTS] / q - 1)) < 1e-13


def test_fig10_vacuum_is_exact_and_raises_nothing(spec):
    """K_D = 0: eta2 = u1^2/2 to rounding, computed without any division by zero."""
    from glidecli.pipeline import compute

    with np.errstate(all="raise"):
        _, res = compute(spec, 10)
    m = curves_of(res, "K_D")[0.0]
    u1 = res.column("u1")[m]
    assert np.array_equal(res.column("eta2")[m], u1 * u1 / 2)
    assert np.all(res.column("pi2")[m] == 0)


def test_fig10_tiny_pi2_at_u1_10(figure):
    """At u1 = 10 the peak pi2 is 1e-23 (K_D = 0.01) and 2.8e-19 (K_D = 0.1).  A root finder
    with the default absolute tolerance on pi2 (brentq, xtol 2e-12) would return garbage; the
    table holds the apex of the time integration there."""
    _, res = figure(10)
    for K_D, pi2_order in ((0.01, 1e-23), (0.1, 2.8e-19)):
        k = np.nonzero((res.column("K_D") == K_D) & (res.column("u1") == 10))[0][0]
        eta2, pi2 = res.column("eta2")[k], res.column("pi2")[k]
        assert pi2 == pytest.approx(pi2_order, rel=0.05)
        assert pi2 == pytest.approx(2 * K_D * np.exp(-eta2), rel=1e-12)
        assert eta2 == pytest.approx(apex_by_time_integration(10.0, K_D, 0.0), rel=1e-11)
        rhs = exp1(2 * K_D) + 50 * np.exp(-2 * K_D)
        naive = brentq(lambda p, rhs=rhs: exp1(p) - rhs, 1e-300, 2 * K_D)
        assert abs(np.log(2 * K_D / naive) - eta2) > 5         # garbage: not the peak


@pytest.mark.parametrize("eta1", [0.0, 1.0, 2.0, 4.0])
def test_fig11_absolute_peak_matches_integration(figure, eta1):
    fig, res = figure(11)
    K_D = fig.params.K_D
    assert K_D == 0.1
    m = curves_of(res, "eta1")[eta1]
    u1, eta2 = res.column("u1")[m], res.column("eta2")[m]
    assert m.sum() >= 200 and eta2[0] == eta1 and np.all(eta2 >= eta1)
    ode = np.array([apex_by_time_integration(u1[k], K_D, eta1) for k in FIG10_POINTS[1:]])
    q = np.array([apex_by_quadrature(u1[k], K_D, eta1) for k in FIG10_POINTS])
    assert np.max(np.abs(eta2[FIG10_POINTS[1:]] / ode - 1)) < 1e-10
    assert np.max(np.abs(eta2[FIG10_POINTS] / q - 1)) < 1e-13
    # eta2 is absolute: the climb from eta1 = 4 at u1 = 10 is nearly the vacuum climb (pi1 = 0.0037)
    if eta1 == 4:
        assert eta2[-1] == pytest.approx(4 + 50 * 0.99634, abs=0.01)


def test_report_80_and_15_percent_of_the_vacuum_peak(figure):
    """Sec. 5.2: eta2 / (u1^2/2) (eta1 = 0) is 'about 80%' for K_D = 0.1 and 'about 15%' for
    K_D = 1.  The ratio falls from 1 at u1 -> 0 towards exp(-2 K_D) = 0.819 and 0.135.
    Within +-5 points it holds for u1 >= 3.479 (K_D = 0.1; 0.823 at u1 = 10) and for u1 >= 6.296
    (K_D = 1; 0.162 at u1 = 10): the claims hold for the fast end of Fig. 10, not at low u1
    (at u1 = 2 the ratios are 0.897 and 0.468)."""
    from glidecli.statements.shallow_sounding import fraction_band

    _, res = figure(10)
    for K_D, target, edge, at10, at2 in ((0.1, 0.80, 3.4793, 0.8225, 0.8975),
                                         (1.0, 0.15, 6.2960, 0.1617, 0.4681)):
        m = curves_of(res, "K_D")[K_D]
        u1, eta2 = res.column("u1")[m][1:], res.column("eta2")[m][1:]
        ratio = eta2 / (u1 * u1 / 2)
        inside = np.abs(ratio - target) <= 0.05
        assert u1[inside].min() == pytest.approx(edge, abs=0.025) and u1[inside].max() == 10
        assert np.all(inside[u1 > edge + 0.025]) and not np.any(inside[u1 < edge - 0.025])
        assert ratio[-1] == pytest.approx(at10, abs=1e-4)
        assert ratio[u1 == 2][0] == pytest.approx(at2, abs=1e-4)
        assert np.all(np.diff(ratio) < 0) and ratio[-1] > np.exp(-2 * K_D)
        lo, hi = fraction_band(K_D, target, 0.05, 10.0)
        assert lo == pytest.approx(edge, abs=1e-4) and hi == 10
        # the band's edge from the time integration: ratio = target + 0.05 there
        for du, inside_expected in ((-0.01, False), (0.01, True)):
            r = apex_by_time_integration(edge + du, K_D, 0.0) / ((edge + du) ** 2 / 2)
            assert (abs(r - target) <= 0.05) == inside_expected


def test_printed_eq61_has_no_solution_beyond_u1_1p7():
    """E12: with the printed sign, Eq. (61) asks E1(pi2) = E1(pi1) - (u1^2/2) e^-pi1, which
    has no root once u1 > sqrt(2 E1(pi1) e^pi1) = 1.728 (K_D = 0.1, eta1 = 0); below that its
    root lies under the launch altitude (pi2 > pi1), not at the apex."""
    from glidecli.solver.sounding import printed_eq61_max_speed, printed_eq61_residual

    assert printed_eq61_max_speed(0.1) == pytest.approx(1.7282, abs=1e-4)
    pi1 = 0.2
    p = np.geomspace(1e-30, 1e3, 2000)
    for u1 in (1.75, 3.0, 10.0):
        assert np.all(printed_eq61_residual(p, pi1, u1) > 0)
    root = brentq(lambda q: printed_eq61_residual(q, pi1, 1.0), pi1, 50.0)
    assert root > pi1 and np.log(0.2 / root) < 0 < apex_by_time_integration(1.0, 0.1, 0.0)


def test_small_pi_approximation_error_is_about_pi2():
    """Sec. 5.2's eta2 ~ gamma_E + ln 2K_D + E1(pi1) + (u1^2/2) e^-pi1 (pi2 << 1) misses the
    exact root by about pi2: 0.12 at u1 = 1 for K_D = 0.1 and 1.03 for K_D = 1 (poor, E30);
    below 1e-13 at u1 = 10 for K_D = 0.1."""
    from glidecli.solver.sounding import peak_small_pi

    for K_D, u1, err in ((0.1, 1.0, 0.1201), (1.0, 1.0, 1.0288), (1.0, 3.0, 0.3861)):
        exact = apex_by_quadrature(u1, K_D, 0.0)
        pi2 = 2 * K_D * np.exp(-exact)
        assert peak_small_pi(u1, K_D) - exact == pytest.approx(err, abs=1e-4)
        assert 0.7 * pi2 < peak_small_pi(u1, K_D) - exact < pi2
    assert abs(peak_small_pi(10.0, 0.1) - apex_by_quadrature(10.0, 0.1, 0.0)) < 1e-13


# --------------------------------------------------------------------------- the spec
def spec_with(tmp_path, old, new):
    text = default_spec_text()
    assert text.count(old) == 1, old
    path = tmp_path / "spec.yaml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    return load_spec(path)


@pytest.mark.parametrize("number,old,new,key,words", [
    (7, "K_L: [5, 10, 20, 50, 100, 200]", "K_L: [0.5, 10]", "figures.7.family.K_L",
     "below eta_min"),
    (7, "validation: {E: 10, u_start: 1}", "validation: {E: 10, u_start: 0.3}",
     "figures.7.validation.u_start", "above the first speed"),
    (8, "E: [5, 10, 15, 20, 30, 40]", "E: [5, -10]", "figures.8.family.E[1]", ">= 1"),
    (8, "validation: {K_L: 100, u_start: 1}", "validation: {K_L: 100, u_start: 0.05}",
     "figures.8.validation.u_start", "ground speed"),
    (10, "K_D: [0, 0.01, 0.1, 1]", "K_D: [0, -0.1]", "figures.10.family.K_D[1]", ">= 0"),
    (11, "params: {K_D: 0.1}", "params: {K_D: 200}", "figures.11.params.K_D", "<= 100"),
    (10, "params: {eta1: 0}\n    validation: {n_points: 21}",
     "params: {eta1: 0}\n    validation: {n_points: 1}", "figures.10.validation.n_points", ">= 2"),
])
def test_spec_errors_name_the_key(tmp_path, number, old, new, key, words):
    spec = spec_with(tmp_path, old, new)
    with pytest.raises(SpecError) as info:
        validate_all(spec, [number])
    assert info.value.key.startswith(key) and words in info.value.message


# --------------------------------------------------------------------------- exact zeros
def test_fig07_ground_starts_are_exact_zeros(figure):
    """A curve that starts on the ground starts at eta = 0 and h = 0 exactly (Eq. 49 through
    its logarithms gave 4.4e-16 for K_L = 10 and 8.9e-16 for K_L = 100, h = 1e-11 ft), at the
    ground speed 1/sqrt(K_L) to rounding: every curve, K_L = 200 (u = 0.0707) too, is drawn
    down to its end on the ground."""
    _, res = figure(7)
    curves = curves_of(res, "K_L")
    assert sorted(curves) == [5, 10, 20, 50, 100, 200]
    for K_L, m in curves.items():
        u, eta, h = res.column("u")[m], res.column("eta")[m], res.column("h_ft")[m]
        assert eta[0] == 0.0 and h[0] == 0.0, K_L
        assert u[0] == pytest.approx(1 / np.sqrt(K_L), rel=2e-16)
        assert np.all(eta[1:] > 0)
    assert len(res.marks) == 6 and not [a for a in res.annotations if "mid-air" in a.text]


def test_exact_altitude_above_a_floor():
    """shallow_altitude_above: exactly the floor at the floor speed (also for eta_min > 0),
    Eq. (49) above it, never below the floor."""
    from glidecli.solver import shallow as sh

    for K_L in (5.0, 10.0, 100.0, 3.7):
        for floor in (0.0, 0.5, 2.0):
            uf = float(sh.shallow_speed_at_altitude(floor, K_L))
            u = np.linspace(uf, 3 * uf, 7)
            eta = sh.shallow_altitude_above(u, K_L, floor)
            assert eta[0] == floor and np.all(eta >= floor)
            assert np.array_equal(eta[1:], sh.shallow_altitude(u[1:], K_L))


def test_sounding_exact_at_u1_zero(figure):
    """u1 = 0: no climb at all, exactly (eta2 = eta1, climb 0, fraction of the vacuum climb 1,
    pi2 = pi1); the solver's climb is returned as solved, never eta2 - eta1 recomputed."""
    from glidecli.solver import sounding as snd

    for number, fam in ((10, "K_D"), (11, "eta1")):
        fig, res = figure(number)
        for value, m in curves_of(res, fam).items():
            k = np.nonzero(m)[0][0]
            assert res.column("u1")[k] == 0
            eta1 = value if fam == "eta1" else fig.params.eta1
            assert res.column("eta2")[k] == eta1 and res.column("h2_ft")[k] == eta1 * 23200
            assert res.column("climb_over_vacuum")[k] == 1.0
    peak = snd.peak_solution(np.array([0.0, 3.0]), 0.1, 1.7)
    assert peak["climb"][0] == 0.0
    assert peak["climb"][1] == snd.peak_climb(3.0, 0.1, 1.7)
    assert peak["eta2"][1] == 1.7 + peak["climb"][1]


# --------------------------------------------------------------------------- presentation
CONST = {"lambda_ft": 23200, "g_ft_s2": 32.174}


def test_fig07_marks_are_the_solvers_ground_speeds(figure):
    """One mark per curve that starts on the ground, at (1/sqrt(K_L), 0): the CSV's first
    point of that curve, and Eq. (49) gives 0 there to rounding."""
    fig, res = figure(7)
    curves = curves_of(res, "K_L")
    assert len(res.marks) == 6
    for mark in res.marks:
        K_L = fig.family[mark.group]
        assert mark.x == pytest.approx(1 / np.sqrt(K_L), rel=2e-16) and mark.y == 0.0
        m = curves[K_L]
        assert res.column("u")[m][0] == mark.x and res.column("eta")[m][0] == mark.y
        assert abs(np.log(K_L) + 2 * np.log(mark.x)) < 1e-15
    assert sorted(fig.family[mark.group] for mark in res.marks) == [5, 10, 20, 50, 100, 200]
    assert "1/\\sqrt{K_L}" in res.annotations[0].text


def test_fig09_marks_are_the_zeros_of_alpha_and_beta(figure):
    """alpha = 0 at u = sqrt(2 W(1/2)) = 0.83873 (checked by bracketing 2 ln u + u^2/2 = 0),
    beta = 0 at sqrt(2); the marks sit on the CSV's curves."""
    _, res = figure(9)
    a, b = res.marks
    root = brentq(lambda u: 2 * np.log(u) + u * u / 2, 0.5, 1.0, xtol=1e-16, rtol=1e-15)
    assert a.x == pytest.approx(root, rel=3e-15) and a.x == pytest.approx(0.8387296, abs=1e-7)
    assert b.x == np.sqrt(2) and a.y == b.y == 0.0
    assert abs(2 * np.log(a.x) + a.x**2 / 2) < 1e-15 and abs(2 / b.x - b.x) < 1e-15
    u = res.column("u")
    assert np.interp(a.x, u, res.column("alpha")) == pytest.approx(0, abs=1e-4)
    assert np.interp(b.x, u, res.column("beta")) == pytest.approx(0, abs=1e-4)


@pytest.mark.parametrize("number", [7, 8, 9, 10, 11])
def test_physical_scales_and_note_from_the_constants(spec, number):
    """V on top (u = 1 is 863.97 ft/s), h in thousands of ft on the right where the y axis is
    eta (eta = 1 is 23,200 ft); the note names sqrt(lambda g) = 864 ft/s; a changed constant
    changes both."""
    from dataclasses import replace

    from glidecli.pipeline import compute

    fig, res = compute(spec, number)
    sides = {extra.side: extra for extra in res.secondary}
    assert 1.0 * sides["x"].factor == pytest.approx(863.9657, abs=1e-4)
    assert "(ft/s)" in sides["x"].label
    assert "864 ft/s" in res.note and "$\\sqrt{\\lambda g}$" in res.note
    if number != 8 and number != 9:
        assert 1.0 * sides["y"].factor * 1000 == pytest.approx(23200, rel=1e-15)
        assert "(1,000 ft)" in sides["y"].label and "23,200 ft" in res.note
    else:
        assert "y" not in sides          # gamma in degrees, alpha and beta: no altitude
    other = replace(spec, constants=replace(spec.constants, lambda_ft=30000.0, g_ft_s2=32.174))
    _, changed = compute(other, number)
    assert changed.secondary[0].factor == pytest.approx(np.sqrt(30000 * 32.174), rel=1e-15)
    assert f"{np.sqrt(30000 * 32.174):,.0f} ft/s" in changed.note


@pytest.mark.parametrize("number,fam", [(10, "K_D"), (11, "eta1")])
def test_fig10_11_inset_is_the_climb_fraction(figure, number, fam):
    """The second panel: each curve is the CSV's climb_over_vacuum of its family member (Fig.
    11: eta1 = 0 ends at 0.8225 at u1 = 10, eta1 = 4 at 0.9963); Fig. 11 adds the vacuum 1."""
    fig, res = figure(number)
    (inset,) = res.insets
    curves = curves_of(res, fam)
    for curve in inset.curves[:len(fig.family)]:
        m = curves[fig.family[curve.group]]
        assert np.array_equal(curve.y, res.column("climb_over_vacuum")[m])
        assert np.array_equal(curve.x, res.column("u1")[m])
    if number == 11:
        assert len(inset.curves) == 5 and np.all(inset.curves[-1].y == 1)
        assert inset.curves[0].y[-1] == pytest.approx(0.8225, abs=1e-4)
        assert inset.curves[3].y[-1] == pytest.approx(0.99634, abs=1e-4)
    else:
        assert len(inset.curves) == 4 and np.all(inset.curves[0].y == 1)    # K_D = 0: vacuum


# --------------------------------------------------------------------------- bounds
FIG10_GRID = "K_D: [0, 0.01, 0.1, 1]}\n    grid:\n      u1: {start: 0, stop: 10, n: 401}"
FIG11_GRID = "eta1: [0, 1, 2, 4]}\n    grid:\n      u1: {start: 0, stop: 10, n: 401}"
FIG7_GRID = "u: {start: 0.07, stop: 1, n: 201}"
FIG7_VALIDATION = "validation: {E: 10, u_start: 1}"
FIG8_VALIDATION = "validation: {K_L: 100, u_start: 1}"
FIG9_VALIDATION = "validation: {K_L: 200, E: 10, u_start: 1.5}"
MANY = "[" + ", ".join(str(k + 1) for k in range(51)) + "]"

BOUNDS = [
    (7, FIG7_GRID, "u: {start: 1e-300, stop: 1, n: 201}", "grid.u.start", (">= 0.05", "E/u^2")),
    (7, FIG7_GRID, "u: {start: 0.1, stop: 1e300, n: 201}", "grid.u.stop", ("<= 30", "orbital")),
    (7, FIG7_GRID, "u: {start: 0.1, stop: 1, n: 20001}", "grid.u.n", ("at most 20,000",)),
    (7, "K_L: [5, 10, 20, 50, 100, 200]", "K_L: [5, 1e300]", "family.K_L[1]",
     ("<= 10000", "wing loading")),
    (7, "K_L: [5, 10, 20, 50, 100, 200]", f"K_L: {MANY}", "family.K_L", ("at most 50",)),
    (7, "params: {eta_min: 0}", "params: {eta_min: 1e300}", "params.eta_min", ("<= 50",)),
    (7, FIG7_VALIDATION, "validation: {E: 1e-6, u_start: 1}", "validation.E", (">= 1", "shallow")),
    (7, FIG7_VALIDATION, "validation: {E: 1e6, u_start: 1}", "validation.E", ("<= 100",)),
    (7, FIG7_VALIDATION, "validation: {E: 10, u_start: 1e300}", "validation.u_start", ("<= 30",)),
    (8, "u: {start: 0, stop: 1, n: 201}", "u: {start: 0, stop: 1e300, n: 201}", "grid.u.stop",
     ("<= 30",)),
    (8, "E: [5, 10, 15, 20, 30, 40]", "E: [5, 1e300]", "family.E[1]", ("<= 100",)),
    (8, FIG8_VALIDATION, "validation: {K_L: 2500, u_start: 1}", "validation.K_L",
     ("<= 400", "1/sqrt(K_L)")),
    (9, "u: {start: 0.1, stop: 1.5, n: 281}", "u: {start: 1e-300, stop: 1.5, n: 281}",
     "grid.u.start", (">= 0.05",)),
    (9, FIG9_VALIDATION, "validation: {K_L: 200, E: 0.5, u_start: 1.5}", "validation.E",
     (">= 1",)),
    (9, FIG9_VALIDATION, "validation: {K_L: 1e300, E: 10, u_start: 1.5}", "validation.K_L",
     ("<= 10000",)),
    (10, FIG10_GRID, FIG10_GRID.replace("stop: 10", "stop: 1e300"), "grid.u1.stop",
     ("<= 30", "orbital")),
    (10, FIG10_GRID, FIG10_GRID.replace("n: 401", "n: 1000000"), "grid.u1.n", ("at most 20,000",)),
    (10, "K_D: [0, 0.01, 0.1, 1]", "K_D: [0, 1e300]", "family.K_D[1]", ("<= 100", "overflow")),
    (10, "params: {eta1: 0}", "params: {eta1: 1e300}", "params.eta1", ("<= 50",)),
    (10, "params: {eta1: 0}\n    validation: {n_points: 21}",
     "params: {eta1: 0}\n    validation: {n_points: 1000}", "validation.n_points", ("<= 101",)),
    (11, "eta1: [0, 1, 2, 4]", "eta1: [0, -1]", "family.eta1[1]", (">= 0",)),
    (11, "eta1: [0, 1, 2, 4]", f"eta1: {MANY}", "family.eta1", ("at most 50",)),
    (11, FIG11_GRID, FIG11_GRID.replace("stop: 10", "stop: 31"), "grid.u1.stop", ("<= 30",)),
]


@pytest.mark.parametrize("number,old,new,key,words", BOUNDS)
def test_bounds_fail_at_their_key(tmp_path, number, old, new, key, words):
    """Each bound: a SpecError at figures.N.<key> saying the range and why, on one line."""
    spec = spec_with(tmp_path, old, new)
    with pytest.raises(SpecError) as info:
        validate_all(spec, [number])
    err = info.value
    assert err.key == f"figures.{number}.{key}", str(err)
    for word in words:
        assert word in err.message, str(err)
    assert "\n" not in str(err) and not str(err).endswith("...")


@pytest.mark.parametrize("number,old,new", [
    (7, FIG7_GRID, "u: {start: 0.05, stop: 30, n: 20000}"),
    (7, FIG7_VALIDATION, "validation: {E: 100, u_start: 30}"),
    (8, FIG8_VALIDATION, "validation: {K_L: 400, u_start: 30}"),
    (10, FIG10_GRID, FIG10_GRID.replace("stop: 10", "stop: 30")),
    (10, "K_D: [0, 0.01, 0.1, 1]", "K_D: [0, 100]"),
    (11, "eta1: [0, 1, 2, 4]", "eta1: [0, 50]"),
])
def test_values_at_the_bounds_compute_finite_figures(tmp_path, number, old, new):
    """The bounds themselves are accepted, and the figure is finite there (the other side of
    each bound test: the validators do not refuse what they allow)."""
    from glidecli.pipeline import compute

    spec = spec_with(tmp_path, old, new)
    with np.errstate(all="raise", under="ignore"):
        _, res = compute(spec, number)
    assert np.all(np.isfinite(res.data))


def test_cli_bad_bound_is_exit_2_on_one_line(tmp_path, capsys):
    """`u1.stop: 1e300` on Fig. 10 (it failed a bisect bracket with numpy warnings, exit 1):
    exit 2, one line naming figures.10.grid.u1.stop, no warning lines, nothing written."""
    from glidecli.cli import main

    text = default_spec_text()
    path = tmp_path / "spec.yaml"
    path.write_text(text.replace(FIG10_GRID, FIG10_GRID.replace("stop: 10", "stop: 1e300")),
                    encoding="utf-8")
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as done:
        main(["fig", "10", "--spec", str(path), "--out", str(out), "-q"])
    assert done.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "figures.10.grid.u1.stop" in err[0] and "<= 30" in err[0]
    assert not out.exists()


@pytest.mark.slow
def test_worst_validation_run_within_the_bounds_fits_its_budget():
    """The costliest Eqs. (45) run the bounds allow (E = 100 down to u = 0.05, K_L = 400)
    needs ~390,000 evaluations (~4 s), under SHALLOW_BUDGET; an exhausted budget names the
    spec keys to change."""
    from glidecli.checks import shallow_sounding as chk
    from glidecli.motion import IntegrationError

    traj = chk._full_path(chk.shallow_start(1.0, 400.0, 100.0), 400.0, 4.0, "worst",
                          u_end=0.05, eta_floor=0.0)
    assert traj.terminated_by in ("u_end", "ground")
    assert 1e5 < traj.evaluations < chk.SHALLOW_BUDGET / 2
    what = "fig 8, E = 100: Eqs. (45)" + chk.keys(8, "family.E", "validation")
    with pytest.raises(IntegrationError, match=r"keys: figures\.8\.family\.E, "
                                               r"figures\.8\.validation\): more than 1,000"):
        chk.full_run(1.0, 0.05, 400.0, 100.0, 0.0, what, budget=1000)


def test_verify_failure_names_the_keys(figure, spec, monkeypatch):
    """A verify row of a failed integration says which spec keys set the run's length."""
    from glidecli.checks import shallow_sounding as chk
    from glidecli.checks import verify_figure
    from glidecli.motion import integrate

    monkeypatch.setattr(chk, "integrate", lambda *a, **k: integrate(*a, **{**k, "budget": 50}))
    for number, words in ((7, "figures.7.validation, figures.7.grid.u.start"),
                          (8, "figures.8.family.E, figures.8.validation"),
                          (10, "figures.10.grid.u1, figures.10.family.K_D"),
                          (11, "figures.11.grid.u1, figures.11.params.K_D")):
        (row,) = verify_figure(spec, number)
        assert words in row.note, row.note


def test_the_validation_runs_of_a_figure_are_bounded_together(tmp_path):
    """Fig. 8 with 50 values of E near 100 and the runs ending at u = 0.05 would cost ~200 s
    of Eqs. (45): a spec error at family.E before any work; the default costs ~1e5."""
    import pathlib

    import glidecli
    from glidecli.checks.shallow_sounding import MAX_VALIDATION_EVALUATIONS, RUN_COST
    from glidecli.pipeline import validate_all
    from glidecli.spec import SpecError, load_spec

    text = pathlib.Path(glidecli.__file__).with_name("figures.yaml").read_text(encoding="utf-8")
    family = "    family: {E: [5, 10, 15, 20, 30, 40]}"
    assert family in text
    many = ", ".join(str(51 + k) for k in range(50))
    head, rest = text.split(family, 1)
    rest = rest.replace("u: {start: 0, stop: 1, n: 201}", "u: {start: 0.05, stop: 1, n: 201}", 1)
    rest = rest.replace("validation: {K_L: 100,", "validation: {K_L: 400,", 1)
    path = tmp_path / "s.yaml"
    path.write_text(head + f"    family: {{E: [{many}]}}" + rest, encoding="utf-8")
    assert RUN_COST * sum(51 + k for k in range(50)) / 0.05 ** 2 > MAX_VALIDATION_EVALUATIONS
    with pytest.raises(SpecError, match=r"figures\.8\.family\.E: the validation runs"):
        validate_all(load_spec(path), [8])
    validate_all(load_spec(), [7, 8, 9])


# The scalar forms and numpy's may differ only where numpy's exp, sin or cos (SIMD kernels chosen
# by the CPU: on AVX-512 numpy's exp is 1 ulp off math's on ~5% of arguments) round otherwise.
# Each of those functions is within ULPS_PER_FUNCTION ulps of the true value in either library;
# a component is a sum of terms, each a product holding at most one of them, so the two forms
# differ by at most 2 * ULPS_PER_FUNCTION * eps * (the sum of the absolute terms): the products'
# and sums' own roundings are the same in both.  A wrong term differs by far more.
ULPS_PER_FUNCTION = 2


def _within_ulps(scalar, vector, terms):
    """Each scalar component agrees with numpy's within the bound above (eps times the sum of
    the component's absolute terms)."""
    import numpy as np

    eps = float(np.finfo(float).eps)
    for a, b, magnitude in zip(scalar, vector, terms):
        bound = 2 * ULPS_PER_FUNCTION * eps * magnitude
        assert abs(a - float(b)) <= bound, (a, float(b), bound)


def _magnitudes(y, K_L, K_D, s):
    """The sums of each component's absolute terms of Eqs. (31), (45) and (57) at the state
    ``y`` = (xi, eta, u, g): the scale of their ulp bounds."""
    import math

    xi, eta, u, g = (float(v) for v in y)
    cg, sg = abs(math.cos(g)), abs(math.sin(g))
    return ([u * cg, u * sg, sg + math.exp(-s * eta) * u * u, cg / u],
            [u * cg, u * sg, sg + K_D * u * u * math.exp(-eta),
             K_L * u * math.exp(-eta) + cg / u],
            [u, 1.0 + K_D * u * u * math.exp(-eta)])


def test_the_scalar_right_hand_sides_agree_with_numpys_within_ulps():
    """Eqs. (31), (45) and (57) as the integrator calls them (Python's math on the state's
    floats) agree with numpy's forms on random states within a few ulps of their terms (never
    bit for bit: numpy's SIMD kernels depend on the CPU), and where math would raise (an
    overflow, a zero speed) the numpy form answers inf as before: the integrator's door then
    reports a non-finite state, never a traceback."""

    import numpy as np

    from glidecli.motion import equations as eq

    rng = np.random.default_rng(7)

    def numpy_forms(y, K_L, K_D, s):
        xi, eta, u, g = y[:4]
        sigma = np.exp(-eta)
        return ([u * np.cos(g), u * np.sin(g), -np.sin(g) - np.exp(-s * eta) * u * u,
                 -np.cos(g) / u],
                [u * np.cos(g), u * np.sin(g), -np.sin(g) - K_D * u * u * sigma,
                 K_L * u * sigma - np.cos(g) / u],
                [y[2], -1.0 - K_D * y[2] * y[2] * np.exp(-y[1])])

    for _ in range(2000):
        y = np.array([rng.uniform(-5, 5), rng.uniform(-30, 30), rng.uniform(0.01, 40),
                      rng.uniform(-3, 3)])
        K_L, K_D, s = rng.uniform(0, 5), rng.uniform(0, 5), rng.uniform(0, 2)
        zero, full, vertical = numpy_forms(y, K_L, K_D, s)
        m_zero, m_full, m_vertical = _magnitudes(y, K_L, K_D, s)
        _within_ulps(eq.zero_lift_rhs(0.0, y, s), zero, m_zero)
        _within_ulps(eq.exponential_rhs(0.0, y, K_L, K_D), full, m_full)
        _within_ulps(eq.vertical_rhs(0.0, y[1:3], K_D), vertical, m_vertical)
    with np.errstate(all="ignore"):
        assert eq.exponential_rhs(0.0, np.array([0.0, -1e6, 1.0, 0.1]), 1.0, 1.0)[2] == -np.inf
        assert eq.zero_lift_rhs(0.0, np.array([0.0, 0.0, 0.0, 0.1]))[3] == -np.inf
        assert eq.vertical_rhs(0.0, np.array([-1e6, 1.0]), 1.0)[1] == -np.inf


def test_the_ulp_bound_of_the_right_hand_sides_catches_a_wrong_term():
    """The bound above can be false: a drag term off by one part in 1e12 (far below any
    modelling error, far above rounding) fails it."""
    import math

    import pytest

    from glidecli.motion import equations as eq

    right = eq.vertical_rhs(0.0, [1.0, 3.0], 2.0)
    wrong = [right[0], -1.0 - 2.0 * (1 + 1e-12) * 9.0 * math.exp(-1.0)]
    _within_ulps(right, right, [3.0, 1.0 + 18.0 * math.exp(-1.0)])
    with pytest.raises(AssertionError):
        _within_ulps(right, wrong, [3.0, 1.0 + 18.0 * math.exp(-1.0)])


def test_each_equation_is_one_formula_for_one_state_and_for_a_trajectory():
    """Eqs. (31), (45) and (57) and the zero-lift speed rate, each written once: the path the
    integrator takes (one state, Python's math, Python floats out) and the vectorised path
    (states along a trajectory as an array of shape (n, m), numpy's ufuncs, arrays out) agree
    state by state on random states within the ulp bound above (they may differ only where
    numpy's exp, sin or cos round otherwise than math's)."""
    import numpy as np

    from glidecli.motion import equations as eq

    rng = np.random.default_rng(33)
    m = 400
    for K_L, K_D, s in rng.uniform(0, 5, size=(3, 3)).tolist():
        Y = np.vstack([rng.uniform(-5, 5, m), rng.uniform(-30, 30, m), rng.uniform(0.01, 40, m),
                       rng.uniform(-3, 3, m)])
        many = (eq.zero_lift_rhs(0.0, Y, s), eq.exponential_rhs(0.0, Y, K_L, K_D),
                eq.vertical_rhs(0.0, Y[1:3], K_D))
        assert [[np.shape(c) for c in rates] for rates in many] == [[(m,)] * 4, [(m,)] * 4,
                                                                     [(m,)] * 2]
        decelerations = eq.full_equations_deceleration(Y[1], Y[[0, 0, 2, 3]], K_D)
        assert decelerations.shape == (m,)
        for j in range(m):
            y = Y[:, j]
            one = (eq.zero_lift_rhs(0.0, y, s), eq.exponential_rhs(0.0, y, K_L, K_D),
                   eq.vertical_rhs(0.0, y[1:3], K_D))
            assert all(type(v) is float for rates in one for v in rates)     # math's path
            for single, rates, terms in zip(one, many, _magnitudes(y, K_L, K_D, s)):
                _within_ulps(single, [c[j] for c in rates], terms)
            # the speed rate (an event function, math) against the deceleration (numpy)
            _, eta, u, g = y.tolist()
            speed_rate = eq.full_equations_speed_rate(eta, [0.0, 0.0, u, g], K_D)
            assert type(speed_rate) is float
            _within_ulps([-speed_rate], [decelerations[j]], [_magnitudes(y, 0, K_D, s)[1][2]])

