"""glidecli verify and glidecli claims: the checks catch a wrong closed form, the validation
numbers match an integration written here, and every claim's number and verdict is asserted."""
import csv
import dataclasses
import math

import numpy as np
import pytest
from click.testing import CliRunner
from helpers import SMALL, evaluated_as, run_cli
from scipy.integrate import solve_ivp

from glidecli import statements as claims
from glidecli.checks import failures, verify_figure, verify_function
from glidecli.cli import cli
from glidecli.spec import load_spec
from glidecli.statements import homogeneous as claims_44
from glidecli.statements import reentry as claims_53
from glidecli.statements import shallow_sounding as claims_51
from glidecli.statements import skip as claims_54


@pytest.fixture()
def fresh_spec():
    return load_spec()


def test_verify_catches_a_perturbed_closed_form(monkeypatch, fresh_spec):
    from glidecli.solver import homogeneous as hom

    good = {c.curve: c.verification for c in verify_figure(fresh_spec, 5)}
    assert max(good.values()) < 1e-12
    original = hom.A_function
    monkeypatch.setattr(hom, "A_function", lambda u: original(u) * (1 + 1e-4))
    bad = {c.curve: c.verification for c in verify_figure(load_spec(), 5)}
    assert bad["A"] > 5e-5 and bad["B"] < 1e-12
    assert [c.curve for c in failures(verify_figure(load_spec(), 5))] == ["A"]


@pytest.mark.slow
def test_verify_catches_a_perturbed_velocity(monkeypatch, fresh_spec):
    """Fig. 3's check of Eqs. (34)-(35) on one curve (the perturbation moves every curve
    alike; each costs two integrations both ways to t = 200)."""
    from glidecli.checks import Checked
    from glidecli.pipeline import prepared
    from glidecli.solver import homogeneous as hom

    fig, _ = prepared(fresh_spec, 3)
    one = dataclasses.replace(fig, family=fig.family[:1])
    original = hom.velocity_zero_lift
    monkeypatch.setattr(hom, "velocity_zero_lift", lambda g, C: original(g, C * (1 + 1e-4)))
    (check,) = verify_function(3)(Checked(one, None), fresh_spec.constants)   # no inputs
    assert check.curve == f"u1 = {fig.family[0]:g}" and check.verification > 1e-6


@pytest.mark.slow
def test_fig04_validation_matches_an_independent_integration(fresh_spec, figure):
    """Validation of Fig. 4: the homogeneous-atmosphere xi_lim against the same launch in an
    exponential atmosphere, sigma = exp(-s eta) with s = V_R^2 / (g lambda)."""
    (check,) = verify_figure(fresh_spec, 4)
    assert check.verification < 1e-9
    fig, res = figure(4)
    s = 300.0**2 / (32.174 * 23200.0)
    u1, xil = res.column("u1"), res.column("xi_lim")
    idx = np.linspace(0, len(u1) - 1, 9).astype(int)

    def rhs(t, y):          # (scalar math: a third less time than numpy's scalars)
        xi, eta, u, g = y
        cos_g, sin_g = math.cos(g), math.sin(g)
        return [u * cos_g, u * sin_g, -sin_g - math.exp(-s * eta) * u * u, -cos_g / u]

    devs = []
    for k in idx:
        sol = solve_ivp(rhs, (0, 200), [0, 0, u1[k], 0], method="LSODA", rtol=1e-11, atol=1e-13)
        devs.append(abs(xil[k] / sol.y[0, -1] - 1))
    assert check.validation == pytest.approx(max(devs), rel=1e-4)
    assert 0.01 < check.validation < 0.2      # the homogeneous assumption costs a few percent


def test_verify_command_writes_the_table(tmp_path):
    r = CliRunner().invoke(cli, ["verify", "2", "5", "6", "--out", str(tmp_path), "--jobs", "1"])
    assert r.exit_code == 0, r.output
    rows = list(csv.DictReader((tmp_path / "verify.csv").open()))
    assert [row["figure"] for row in rows] == ["2", "5", "5", "6", "6"]
    assert all(float(row["verification"]) < 1e-9 for row in rows)
    assert "verification" in r.output and "fig" in r.output


def test_claims_jet_transport(fresh_spec):
    X0, X30 = claims_44.jet_transport_distances(fresh_spec)
    assert X0 == pytest.approx(15.135, abs=0.002) and X30 == pytest.approx(24.193, abs=0.002)
    f = claims_44.claim_jet_15_24(fresh_spec)
    assert f.verdict == claims.HOLDS
    hX, ht = claims_44.jet_transport_turnover(fresh_spec)
    assert hX == pytest.approx(37827, abs=5) and ht == pytest.approx(34491, abs=5)
    assert claims_44.claim_jet_increase(fresh_spec).verdict == claims.CONDITIONAL


@pytest.mark.slow
def test_claims_command_formats(claim_results, monkeypatch):
    """`glidecli claims` in each format, the evaluation (evaluate_all of the default spec, ~3
    CPU-s) done once for the session: what is checked here is the command and its output."""
    monkeypatch.setattr(claims, "evaluate_all", evaluated_as(load_spec().file, claim_results))
    outputs = {}
    for fmt in ("text", "markdown", "csv"):
        r = CliRunner().invoke(cli, ["claims", "--format", fmt])
        assert r.exit_code == 0, r.output
        assert "jet-15-24" in r.output
        outputs[fmt] = r.stdout
        assert outputs[fmt] == claims.render(claim_results, fmt)
    rows = list(csv.DictReader(outputs["csv"].splitlines()))
    assert len(rows) == len(claims.all_claims())
    assert {row["verdict"] for row in rows} <= {claims.HOLDS, claims.CONDITIONAL, claims.FAILS}


def test_claims_sounding_rocket(fresh_spec):
    """The 80% and 15% of Sec. 5.2 hold only at the fast end of Fig. 10 (measured: within
    +-5 points for u1 >= 3.48 with K_D = 0.1 and u1 >= 6.30 with K_D = 1)."""
    f80 = claims_51.claim_sounding(0.1, 0.80)(fresh_spec)
    f15 = claims_51.claim_sounding(1.0, 0.15)(fresh_spec)
    assert f80.verdict == f15.verdict == claims.CONDITIONAL
    assert "u1 >= 3.48" in f80.condition and "82.3% at u1 = 10" in f80.computed
    assert "u1 >= 6.30" in f15.condition and "16.2% at u1 = 10" in f15.computed
    # independent: the vertical climb (57) integrated in time, at u1 = 10
    def apex(u1, K_D):
        def rhs(t, y):
            return [y[1], -1 - K_D * y[1] ** 2 * np.exp(-y[0])]
        top = lambda t, y: y[1]  # noqa: E731
        top.terminal = True
        sol = solve_ivp(rhs, (0, 100), [0, u1], events=top, method="DOP853", rtol=1e-12, atol=1e-12)
        return sol.y_events[0][0][0]
    assert apex(10, 0.1) / 50 == pytest.approx(0.8225, abs=5e-4)
    assert apex(10, 1.0) / 50 == pytest.approx(0.1617, abs=5e-4)


def test_claim_flattest_descent(fresh_spec):
    f = claims_51.claim_flattest_descent(fresh_spec)
    assert f.verdict == claims.HOLDS and "0.598" in f.computed and "1.035" in f.computed


def test_claims_skipping_paths(fresh_spec):
    """Sec. 5.4 claims; the numbers behind them are checked against integrated paths in
    tests/test_skip.py (ranges, optimal E, the 20-30 g band)."""
    f = claims_54.claim_skip_distance(fresh_spec)
    assert f.verdict == claims.HOLDS
    assert "582 mi at -5 deg" in f.computed and "146 mi at -30" in f.computed
    f = claims_54.claim_skip_range(fresh_spec)
    assert f.verdict == claims.CONDITIONAL and "2.60 deg (K_L = 10)" in f.condition
    assert claims_54.claim_descending_branch(fresh_spec).verdict == claims.HOLDS
    assert claims_54.claim_acceleration_trends(fresh_spec).verdict == claims.HOLDS
    f = claims_54.claim_optimal_E(fresh_spec)
    assert f.verdict == claims.HOLDS and "E_opt = 1.104 at 20 deg" in f.computed
    f = claims_54.claim_twenty_to_thirty_g(fresh_spec)
    assert f.verdict == claims.HOLDS
    assert "12.3-15.8 deg" in f.computed and "17.1-22.3 deg" in f.computed


@pytest.mark.slow
def test_claims_reentry(fresh_spec, claim_results):
    """Sec. 5.3 claims; the numbers behind them are checked against integrations of Eq. (62-3),
    with K_B varying for Sec. 5.3.2, in tests/test_reentry.py."""
    f = claims_53.claim_entry_C(fresh_spec)
    assert f.verdict == claims.CONDITIONAL
    assert "11,852 ft/s" in f.computed and "20,940 ft/s" in f.computed
    f = claims_53.claim_alpha_over_C(fresh_spec)
    assert f.verdict == claims.HOLDS and "2.1% of the peak" in f.computed
    f = claims_53.claim_light_body_pi(fresh_spec)
    assert f.verdict == claims.CONDITIONAL and "7.4% (C = 100)" in f.computed
    f = claims_53.claim_light_body_K_B(fresh_spec)
    assert f.verdict == claims.CONDITIONAL and "30.0% (C = 30)" in f.computed
    assert "C >= 100" in f.condition
    f = claims_53.claim_velocity_loss(fresh_spec)
    assert f.verdict == claims.HOLDS and "4.88%" in f.computed
    assert 1 - np.exp(-0.05) == pytest.approx(0.04877, abs=1e-5)     # Eq. (81) at eta = 0
    f = dict((c.key, f) for c, f in claim_results)["variable-geometry"]   # (costs ~2 CPU-s)
    assert f.verdict == claims.CONDITIONAL
    assert "r = 0.635 at entry 200,000 ft" in f.computed and "r = 0.587" in f.computed


@pytest.mark.slow
def test_every_claim_evaluates(claim_results):
    results = claim_results                    # claims.evaluate_all of the default spec
    assert len(results) == len(claims.all_claims()) >= 17
    assert len({c.key for c, _ in results}) == len(results)
    for claim, finding in results:
        assert finding.computed
        assert finding.verdict in (claims.HOLDS, claims.CONDITIONAL, claims.FAILS)
        if finding.verdict == claims.CONDITIONAL:
            assert finding.condition, claim.key


@pytest.mark.slow
def test_claims_of_undeclared_figures_are_skipped_not_fatal(small_spec_file, small_claims,
                                                           monkeypatch):
    """A spec that declares only Figs. 5 and 6: the claims that need other figures are skipped
    (named on stderr), the others are evaluated, exit 0.  evaluate_all of that spec runs once
    for the session (conftest ``small_claims``, also the small report's claims)."""
    assert SMALL == (5, 6)
    results, skipped = small_claims
    assert "sounding-80" in [c.key for c in skipped]          # evaluate_all skipped it
    assert sorted([c.key for c in skipped] + [c.key for c, _ in results]) == \
        sorted(c.key for c in claims.all_claims())
    monkeypatch.setattr(claims, "evaluate_all", evaluated_as(small_spec_file, results, skipped))
    status, out, err = run_cli("claims", "--spec", small_spec_file, "--format", "csv")
    assert status == 0, err
    keys = [row["claim"] for row in csv.DictReader(out.splitlines())]
    assert "jet-15-24" in keys and "sounding-80" not in keys
    assert keys == [c.key for c, _ in results]
    assert "skipped: their figures are not in the spec" in err and "sounding-80" in err
