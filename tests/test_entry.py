"""simulate, the entry engineer's numbers: the Sec. 5.4 closed-form time against an
independent high-precision quadrature, the load factor and the drag deceleration, heating
(recomputed from the time history, the heat load by the trapezoid rule, Allen and Eggers' peak),
the dynamic pressure, the corridor re-run at its boundaries, the domain verdicts against the
validity map, the ratios of the text summary, and the bad input of the new keys."""
import csv
import io
import math
import pathlib

import numpy as np
import pytest
from helpers import run_cli

from glidecli.motion.heating import SUTTON_GRAVES_K_EARTH
from glidecli.simulation.case import parse_case
from glidecli.simulation.closed_form import predict, skip_time
from glidecli.simulation.run import params_for, run_model

ROOT = pathlib.Path(__file__).resolve().parent.parent
HEATED = ("vehicle: {{ballistic_coefficient: {beta}, lift_to_drag: {E}, nose_radius: {Rn}}}\n"
          "entry: {{altitude: 150000, speed: {V}, flight_path_angle_deg: {gamma}}}\n"
          "planet: {{model: {model}}}\n")


def heated(beta=300, E=0, Rn=1.0, V=11000, gamma=-60, model="flat", samples=None):
    text = HEATED.format(beta=beta, E=E, Rn=Rn, V=V, gamma=gamma, model=model)
    return parse_case(text + (f"samples: {samples}\n" if samples else ""))


# --------------------------------------------------------------------------- Sec. 5.4 time
def _mp_skip_time(gamma1, s, E, u1):
    """The integral of Eq. (88) over the whole skip, by mpmath at 30 digits, on the original
    variable gamma, the end peaks resolved by breakpoints at geometric distances."""
    import mpmath as mp

    mp.mp.dps = 30
    g1, s, E, u1 = (mp.mpf(x) for x in (gamma1, s, E, u1))

    def f(gam):
        return 1 / ((s + mp.cos(gam) - mp.cos(g1)) * u1 * mp.exp((g1 - gam) / E))

    a = s / abs(mp.sin(g1))
    steps = [a * mp.mpf(10) ** k for k in range(-2, 40) if a * mp.mpf(10) ** k < abs(g1)]
    points = [g1] + [g1 + d for d in steps] + [mp.mpf(0)] + [-g1 - d for d in reversed(steps)]
    return float(mp.quad(f, points + [-g1]))


@pytest.mark.parametrize("gamma1,s,E,u1", [(-0.12, 2e-7, 0.3, 36.0),     # a = 1.7e-6 rad
                                            (-0.35, 1e-9, 1.5, 25.0),     # a = 2.9e-9 rad
                                            (-0.05, 3e-3, 2.0, 30.0)])    # a broad peak
def test_sec54_time_against_an_independent_high_precision_quadrature(gamma1, s, E, u1):
    exact = _mp_skip_time(gamma1, s, E, u1)
    assert abs(skip_time(gamma1, gamma1, -gamma1, s, E, u1) / exact - 1) < 1e-9


def test_the_apollo_like_time_is_the_closed_forms_own():
    """m 5500 kg, S 12 m^2, C_D 1.3, L/D 0.3, 11 km/s at -6.5 deg from 122 km: the closed
    form's flight time is 213.99 s (the 40-panel rule gave 190.87 s)."""
    case = parse_case("vehicle: {mass: 5500, area: 12, cd: 1.3, lift_to_drag: 0.3}\n"
                      "entry: {altitude: 122000, speed: 11000, flight_path_angle_deg: -6.5}\n")
    pred = predict(case)
    assert pred.section == "5.4" and abs(pred.values["time"] / 213.99 - 1) < 5e-5
    # and the peak time is the time up to the peak's inclination, the same integral
    G = pred.groups
    s = G["K_L"] * math.exp(-G["eta1"])
    assert 0 < pred.values["t_peak"] < pred.values["time"]
    assert abs(skip_time(case.gamma1, case.gamma1, -case.gamma1, s, case.E, G["u1"])
               * math.sqrt(case.atmosphere.H / case.g0) / pred.values["time"] - 1) < 1e-12


# --------------------------------------------------------------------------- loads
def test_load_factor_is_the_drag_deceleration_times_sqrt_1_plus_E2():
    for E in (0.0, 0.3, 1.5):
        case = heated(beta=400, E=E, V=7000, gamma=-6, model="spherical")
        run = run_model(case, "spherical")
        assert np.allclose(run.load, run.decel * math.sqrt(1 + E * E), rtol=1e-14, atol=0)
        assert abs(run.peak["load"] / run.peak["decel"] - math.sqrt(1 + E * E)) < 1e-13
        pred = predict(case)
        if pred.section:
            v = pred.values
            assert abs(v["peak_load"] / v["peak_decel"] - math.sqrt(1 + E * E)) < 1e-13
            q = v["peak_decel"] * case.beta * case.g0
            assert abs(v["peak_q"] / q - 1) < 1e-13


def test_at_zero_lift_both_rows_are_equal(tmp_path):
    path = ROOT / "examples" / "ballistic_missile.yaml"
    status, out, err = run_cli("simulate", path, "--out", tmp_path, "--summary", "csv", "-q")
    assert status == 0, err
    rows = {r[0]: r for r in csv.reader(io.StringIO(out))}
    for column in (2, 3, 4):
        assert rows["peak_load_factor_g"][column] == rows["peak_deceleration_g"][column] != ""
        for what in ("altitude", "speed"):
            assert (rows[f"{what}_at_peak_load_factor"][column]
                    == rows[f"{what}_at_peak_deceleration"][column])


def test_the_dynamic_pressure_peak_is_the_time_historys_maximum():
    case = heated(beta=300, V=7000, gamma=-30, samples=20001)
    run = run_model(case, "flat")
    k = int(np.argmax(run.q))
    assert abs(run.q[k] / run.peak["q"] - 1) < 1e-9 and run.peak["q"] >= run.q.max() * (
        1 - 1e-12)
    assert abs(run.peak["q"] / (run.peak["decel"] * case.beta * case.g0) - 1) < 1e-13


# --------------------------------------------------------------------------- heating
def test_heat_flux_recomputed_from_the_time_historys_rho_and_V(tmp_path):
    """From the CSV alone: rho = 2 q / V^2, then Sutton-Graves with k and R_n."""
    path = tmp_path / "hot.yaml"
    path.write_text(HEATED.format(beta=300, E=0.3, Rn=2.5, V=9000, gamma=-20, model="both"))
    assert run_cli("simulate", path, "--out", tmp_path, "-q")[0] == 0
    rows = list(csv.DictReader(open(tmp_path / "hot.csv")))
    checked = 0
    for row in rows:
        V, q, flux = (float(row[k]) for k in ("speed_m_s", "q_Pa", "heat_flux_W_cm2"))
        if V > 0 and q > 0:
            rho = 2 * q / V ** 2
            expected = SUTTON_GRAVES_K_EARTH * math.sqrt(rho / 2.5) * V ** 3 / 1e4
            assert abs(flux / expected - 1) < 1e-9, row
            checked += 1
    assert checked > 1000


def test_heat_load_is_the_trapezoid_of_the_flux():
    case = heated(beta=300, E=0.3, Rn=1.5, V=9000, gamma=-20, samples=200000)
    run = run_model(case, "flat")
    trapezoid = float(np.sum(0.5 * (run.heat_flux[1:] + run.heat_flux[:-1]) * np.diff(run.t)))
    assert abs(trapezoid / run.heat_load - 1) < 1e-6
    assert run.heat_peak["flux"] >= run.heat_flux.max() * (1 - 1e-12)


def test_allen_eggers_heating_peak():
    """V* / V1 = exp(-1/6 + K_B sigma1 / 2): exact for the gravity-free flat model (to 1e-9);
    against the full flat model of a steep (-89 deg), fast (11 km/s) entry measured within
    1.5% on the speed (0.96%) and 5% on the flux (3.2%): gravity adds speed on the way down."""
    case = heated(beta=1000, V=11000, gamma=-89)
    ae = predict(case).allen_eggers
    K_B = predict(case).groups["K_B"]
    sigma1 = math.exp(-case.h1 / case.atmosphere.H)
    assert abs(ae["V_heat"] / case.V1 - math.exp(-1 / 6 + K_B * sigma1 / 2)) < 1e-15
    assert abs(ae["V_heat"] / case.V1 / math.exp(-1 / 6) - 1) < 1e-3       # sigma1 ~ 0
    free = run_model(case, "flat", p=params_for(case, gravity=0.0), samples=2)
    for key, closed in (("V", ae["V_heat"]), ("flux", ae["heat_peak"]), ("h", ae["h_heat"])):
        assert abs(free.heat_peak[key] / closed - 1) < 1e-9, key
    full = run_model(case, "flat", samples=2)
    assert abs(full.heat_peak["V"] / ae["V_heat"] - 1) < 0.015
    assert abs(full.heat_peak["flux"] / ae["heat_peak"] - 1) < 0.05


# --------------------------------------------------------------------------- the corridor
@pytest.mark.slow
def test_the_corridor_boundaries_hold_when_re_run(examples_at_once):
    """The corridor that `glidecli simulate examples/*.yaml` searched for entry_corridor.yaml
    at its 12 g (the session's run: conftest ``examples_at_once``), its boundaries re-run."""
    from glidecli.simulation.case import load_case
    from glidecli.simulation.corridor import ANGLE_TOL_DEG, at_angle

    case = load_case(ROOT / "examples" / "entry_corridor.yaml")
    max_load, result = examples_at_once.corridors[case.name]
    assert max_load == 12.0 == case.corridor_max_load
    (interval,) = result.of("spherical")
    over, under = interval.shallow, interval.steep
    assert (over.kind, under.kind) == ("overshoot", "undershoot")
    run = run_model(at_angle(case, under.gamma_deg), "spherical", samples=2)
    assert abs(run.peak["load"] / 12.0 - 1) < 1e-6
    captured = run_model(at_angle(case, over.gamma_deg), "spherical", samples=2)
    skipping = run_model(at_angle(case, over.bracket), "spherical", samples=2)
    assert captured.terminated_by != "ceiling" and skipping.terminated_by == "ceiling"
    assert 0 < over.bracket - over.gamma_deg <= ANGLE_TOL_DEG
    assert abs(interval.width - (abs(under.gamma_deg) - abs(over.gamma_deg))) < 1e-12
    assert "flat" in result.empty and not result.of("flat")
    (cf,) = [b for b in result.boundaries if b.model == "closed_form"]
    assert cf.kind == "load_limit"
    assert abs(predict(at_angle(case, cf.gamma_deg)).values["peak_load"] / 12.0 - 1) < 1e-9


@pytest.mark.slow        # a corridor search, two angles (~1 CPU-s)
def test_an_empty_corridor_is_a_note_not_an_error(tmp_path, monkeypatch):
    """At 1 g nothing is captured within the load: the flat Earth and the second-order theory
    exceed it at both angles (the theory's skip band starts at -3.566 deg), the spherical
    Earth exceeds it at -3 deg and skips out at -3.55 (its skip band starts at -3.526 deg:
    one edge, found in a bracket of 0.55 deg), the closed form calls both skips.  Every
    model: no corridor, and why."""
    import glidecli.simulation.corridor as corridor

    monkeypatch.setattr(corridor, "GRID_DEG", (-3.0, -3.55))
    path = tmp_path / "c.yaml"
    path.write_text("vehicle: {ballistic_coefficient: 400, lift_to_drag: 1.5}\n"
                    "entry: {altitude: 100000, speed: 7000, flight_path_angle_deg: -6}\n"
                    "corridor: {max_load: 1}\n")
    status, out, err = run_cli("simulate", path, "--out", tmp_path / "o")
    assert status == 0, err
    assert "no corridor" in out and (tmp_path / "o" / "c-corridor.csv").is_file()
    rows = list(csv.DictReader(open(tmp_path / "o" / "c-corridor.csv")))
    empty = [r for r in rows if r["boundary"] == "corridor"]
    assert {r["model"] for r in empty} == {"flat", "spherical", "closed_form", "second_order"}
    assert all(r["note"].startswith("no corridor: ") and not r["width_deg"] for r in empty)
    why = {r["model"]: r["note"] for r in empty}
    for model in ("flat", "second_order"):
        assert "every entry searched (3 to 3.55 deg) exceeds 1 g" in why[model], why
    assert "every entry searched (3 to 3.55 deg) skips out" in why["closed_form"]
    assert "either skips out or exceeds 1 g" in why["spherical"], why
    (edge,) = [r for r in rows if r["boundary"] != "corridor" and r["model"] != "closed_form"]
    assert (edge["model"], edge["boundary"]) == ("spherical", "skip_band_start"), edge
    assert abs(float(edge["gamma_deg"]) + 3.526) < 1e-3


# --------------------------------------------------------------------------- domains
def test_domain_verdicts_of_the_capsule_and_of_a_steep_fast_entry():
    """The capsule (-2 deg) is outside Sec. 5.3's and Allen-Eggers' domains (gravity turns
    its path between the entry and the peak), a steep fast entry inside; the verdicts held
    to the integrations on grids: tests/test_domains.py."""
    from glidecli.simulation.case import load_case
    from glidecli.simulation.domain import judge

    capsule = load_case(ROOT / "examples" / "capsule.yaml")
    (sec53, allen) = judge(capsule, predict(capsule))
    assert sec53.inside is False and allen.inside is False
    steep = heated(beta=1000, V=7300, gamma=-60, model="spherical")
    assert judge(steep, predict(steep))[0].inside is True


def test_relative_differences_beyond_ten_print_as_ratios():
    from glidecli.simulation.output import _fmt

    assert _fmt(0.0521, True) == "+5.21%" and _fmt(-0.5, True) == "-50.00%"
    assert _fmt(5.21e237, True) == "x5.2e+237" and _fmt(10.0, True) == "x11"
    assert _fmt(-1.0, True) == "<1e-6" and _fmt(-0.95, True) == "x0.05"


# --------------------------------------------------------------------------- bad input
BASE = ("vehicle: {ballistic_coefficient: 300, lift_to_drag: 0.3%s}\n"
        "entry: {altitude: 120000, speed: 7000, flight_path_angle_deg: -30}\n")


@pytest.mark.parametrize("extra,key,words", [
    (BASE % ", nose_radius: 0", "vehicle.nose_radius", "must be > 0"),
    (BASE % ", nose_radius: 1.0e+8", "vehicle.nose_radius", "must lie in [0.001, 100] m"),
    (BASE % "" + "planet: {sutton_graves_k: 0}\n", "planet.sutton_graves_k", "must be > 0"),
    (BASE % "" + "planet: {sutton_graves_k: .inf}\n", "planet.sutton_graves_k", "finite"),
    (BASE % "" + "corridor: {max_load: 0}\n", "corridor.max_load", "must be > 0"),
    (BASE % "" + "corridor: {max_load: .nan}\n", "corridor.max_load", "finite"),
    (BASE % "" + "corridor: {max_load: 5, angles: 3}\n", "corridor.angles", "unknown key"),
    (BASE % "" + "corridor: 5\n", "corridor", "expected a mapping"),
])
def test_the_new_keys_are_bounded_at_their_key(tmp_path, extra, key, words):
    path = tmp_path / "bad.yaml"
    path.write_text(extra)
    status, _, err = run_cli("simulate", path, "--out", tmp_path / "o")
    line = err.strip().splitlines()[-1]
    assert status == 2 and "bad.yaml:" in line and f" {key}: " in line and words in line, err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("args,words", [(["--corridor"], "--corridor needs --max-load"),
                                        (["--max-load", "0"], "max-load"),
                                        (["--max-load", "inf"], "max-load")])
def test_corridor_options(tmp_path, args, words):
    path = tmp_path / "ok.yaml"
    path.write_text(BASE % "")
    status, _, err = run_cli("simulate", path, "--out", tmp_path / "o", *args)
    assert status == 2 and words in err and not (tmp_path / "o").exists()


# --------------------------------------------------------------------------- labels
def _summary(case, fmt):
    from glidecli.simulation.output import summary_rows, summary_text
    from glidecli.simulation.run import simulate_case

    runs, pred = simulate_case(case, samples=2), predict(case)
    rows = summary_rows(case, runs, pred)
    return rows, summary_text(case, runs, pred, rows, fmt)


def test_allen_eggers_heating_rows_are_named_for_it():
    """The closed-form heating peak is Allen and Eggers', not the report's Sec. 5.3: its rows
    carry the suffix (as the deceleration rows do) and hold its values; the runs' own heating
    rows have no closed-form cell."""
    case = heated(beta=1000, V=11000, gamma=-89, model="both")
    ae = predict(case).allen_eggers
    rows = {r[0]: r for r in _summary(case, "csv")[0]}
    for name in ("peak_heat_flux", "altitude_at_peak_heat_flux", "speed_at_peak_heat_flux",
                 "heat_load"):
        assert math.isnan(rows[name][2]) and rows[name][4] > 0, name
    assert abs(rows["peak_heat_flux_allen_eggers"][2] / (ae["heat_peak"] / 1e4) - 1) < 1e-15
    assert rows["altitude_at_peak_heat_flux_allen_eggers"][2] == ae["h_heat"]
    assert rows["speed_at_peak_heat_flux_allen_eggers"][2] == ae["V_heat"]
    assert rows["peak_heat_flux_allen_eggers"][4] == rows["peak_heat_flux"][4]


@pytest.mark.parametrize("fmt", ["text", "markdown", "csv", "json"])
def test_an_underflowed_allen_eggers_final_speed_is_no_number(fmt):
    """The capsule's gravity-free final speed is V1 x 1.56e-238 (1.2e-234 m/s): not printed as
    a number in any format, and the text formats say why."""
    import json

    case = parse_case((ROOT / "examples" / "capsule.yaml").read_text())
    rows, text = _summary(case, fmt)
    row = next(r for r in rows if r[0] == "final_speed_allen_eggers")
    assert math.isnan(row[2]) and row[3] > 1.0          # the runs' speeds stay
    assert "e-234" not in text and "x5.2e+235" not in text      # 1.18e-234 m/s, its ratio
    if fmt == "json":
        out = json.loads(text)
        cell = next(r for r in out["rows"] if r["quantity"] == "final_speed_allen_eggers")
        assert cell["closed_form"] is None and cell["spherical_vs_closed"] is None
        text = " ".join(out["notes"])
    if fmt == "csv":
        assert "final_speed_allen_eggers,m/s,,61.6" in text
    else:
        assert "Allen-Eggers final speed is not a result" in text and "V1 x 1.56e-238" in text


def test_a_skipping_runs_heat_load_is_said_to_end_at_the_skip_out():
    case = parse_case((ROOT / "examples" / "lunar_return.yaml").read_text())
    rows, text = _summary(case, "text")
    line = next(n for n in text.splitlines() if n.startswith("note: heat_load:"))
    assert "the spherical run's at its skip-out (t = 238.16" in line
    assert "the flat run's at the stop altitude (t = 467.9" in line
    landing = heated(beta=1000, V=11000, gamma=-89, model="both")
    assert "heat_load:" not in _summary(landing, "text")[1]


def test_the_documented_heating_figures_are_as_measured():
    """glidecli/data/SIMULATE.md states the BTU it converts with (International Table,
    1055.05585262 J) and the heating figures of the entry it names, as measured here."""
    import re

    from glidecli.simulation.output import W_M2_PER_BTU_FT2_S

    doc = " ".join((ROOT / "glidecli" / "data" / "SIMULATE.md").read_text().split())
    assert "International Table BTU, 1 BTU = 1055.05585262 J" in doc
    assert W_M2_PER_BTU_FT2_S == 1055.05585262 / 0.3048 ** 2
    assert ("from 150 km, zero lift, m/(C_D S) = 1000 kg/m^2, R_n = 1 m, k = 1.7415e-4" in doc)
    found = []
    for V, gamma in ((11000, -89), (7000, -60)):
        case = heated(beta=1000, V=V, gamma=gamma, model="both")
        ae = predict(case).allen_eggers
        for model in ("flat", "spherical"):
            peak = run_model(case, model, samples=2).heat_peak
            found += [100 * (peak["V"] / ae["V_heat"] - 1),
                      100 * (peak["flux"] / ae["heat_peak"] - 1)]
    text = re.search(r"at a speed (\S+)% above V\* and a flux (\S+)% above q_max \(the "
                     r"spherical model: (\S+)% and (\S+)%; .*? at 7 km/s and -60 deg the "
                     r"differences are (\S+)% and (\S+)% \(spherical (\S+)% and (\S+)%\)", doc)
    assert text, "the heating figures' sentence changed"
    documented = [float(x) for x in text.groups()]
    # flat V, flat q, spherical V, spherical q at 11 km/s; the same at 7 km/s
    for doc_value, measured_value in zip(documented, found):
        assert abs(doc_value - measured_value) < 0.006, (documented, found)
