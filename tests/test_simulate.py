"""glidecli simulate: the models against exact solutions, limits and invariants; units; the
peak event; bad input; the examples."""
from __future__ import annotations

import csv
import io
import math
import pathlib

import numpy as np
import pytest
from click.testing import CliRunner

from glidecli.cli import cli
from glidecli.motion.atmospheres import US1976_BASE_PRESSURES, us1976_state
from glidecli.motion.planet import specific_energy
from glidecli.simulation.case import UNITS, parse_case
from glidecli.simulation.closed_form import predict
from glidecli.simulation.output import summary_rows
from glidecli.simulation.run import params_for, run_model, simulate_case

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.yaml"))

BALLISTIC = """
units: SI
planet: {model: both, radius: 6371000, g0: 9.80665}
atmosphere: {model: exponential, rho0: 1.225, scale_height: 7200}
vehicle: {mass: 2000, area: 2, cd: 1.2, cl: 0}
entry: {altitude: 120000, speed: 7000, flight_path_angle_deg: %s}
stop: {altitude: 0}
"""


def test_flat_gravity_free_is_allen_eggers():
    """Zero gravity, zero lift: a straight path with V = V1 exp(-(K_B/2)(sigma - sigma1))."""
    case = parse_case(BALLISTIC % -30)
    p = params_for(case, gravity=0.0)
    run = run_model(case, "flat", p=p)
    H, rho0 = case.atmosphere.H, case.atmosphere.rho0
    K_B = rho0 * H / (case.beta * abs(math.sin(case.gamma1)))
    sig, sig1 = np.exp(-run.h / H), math.exp(-case.h1 / H)
    V_exact = case.V1 * np.exp(-0.5 * K_B * (sig - sig1))
    assert np.max(np.abs(run.V / V_exact - 1)) < 1e-9
    assert np.max(np.abs(run.gamma - case.gamma1)) < 1e-12
    x_exact = (case.h1 - run.h) / math.tan(abs(case.gamma1))
    assert np.max(np.abs(run.x - x_exact)) < 1e-9 * case.h1
    # peak at sigma = 1/K_B, n_max = V1^2 |sin g| exp(K_B sigma1) / (2 e g0 H)
    n_max = case.V1 ** 2 * 0.5 * math.exp(K_B * sig1) / (2 * math.e * case.g0 * H)
    assert abs(run.peak["decel"] / n_max - 1) < 1e-9
    assert abs(run.peak["h"] - H * math.log(K_B)) < 1e-9 * H
    # and the closed-form Allen-Eggers rows say the same
    ae = predict(case).allen_eggers
    assert abs(ae["peak_decel"] / n_max - 1) < 1e-12


def test_flat_vertical_entry_is_sec53_exactly():
    """The fixed-inclination limit: at gamma = -90 deg the path stays straight with gravity on,
    so the report's Sec. 5.3 (Eqs. 66, 69, 74) is the exact solution of the flat model."""
    case = parse_case(BALLISTIC % -90)
    run = run_model(case, "flat")
    pred = predict(case)
    assert pred.section == "5.3"
    v = pred.values
    assert abs(run.peak["decel"] / v["peak_decel"] - 1) < 1e-9
    assert abs(run.peak["h"] / v["h_peak"] - 1) < 1e-9
    assert abs(run.peak["V"] / v["V_peak"] - 1) < 1e-9
    assert abs(run.end["V"] / v["V_final"] - 1) < 1e-9
    assert abs(run.end["t"] / v["time"] - 1) < 1e-9


def test_spherical_tends_to_flat_as_one_over_radius():
    """peak_spherical(R) - peak_flat = O(1/R): ten times the radius, a tenth of the difference."""
    case = parse_case(BALLISTIC % -20)
    flat = run_model(case, "flat", samples=2).peak["decel"]
    diffs = []
    for R in (1e8, 1e9, 1e10):
        sph = run_model(case, "spherical", p=params_for(case, radius=R), samples=2)
        diffs.append(sph.peak["decel"] - flat)
    assert 9.0 < diffs[0] / diffs[1] < 11.0
    assert 9.0 < diffs[1] / diffs[2] < 11.0
    assert abs(diffs[2]) / flat < 1e-4


VACUUM = """
atmosphere: {model: none}
vehicle: {ballistic_coefficient: 100}
entry: {altitude: %s, speed: %s, flight_path_angle_deg: %s}
stop: {altitude: 0, time: %s, ceiling: 1.0e+8}
"""


@pytest.mark.parametrize("model", ["flat", "spherical"])
def test_energy_conserved_without_drag(model):
    case = parse_case(VACUUM % (100000, 5000, 10, 20000))
    run = run_model(case, model)
    assert run.terminated_by == "ground"
    p = params_for(case)
    e = np.array([specific_energy(model, (0, h, V, 0), p) for h, V in zip(run.h, run.V)])
    assert np.max(np.abs(e / e[0] - 1)) < 1e-9


def test_circular_orbit_stays_circular():
    R, g0, h = 6371000.0, 9.80665, 200000.0
    r = R + h
    V = math.sqrt(g0 * R * R / r)
    period = 2 * math.pi * r / V
    case = parse_case(VACUUM % (h, repr(V), 0, repr(period)))
    run = run_model(case, "spherical")
    assert run.terminated_by is None
    assert np.max(np.abs((run.h - h) / r)) < 1e-9
    assert np.max(np.abs(run.V / V - 1)) < 1e-9
    assert abs(run.end["x"] / (2 * math.pi * R) - 1) < 1e-9


def test_si_and_english_agree():
    si = parse_case(BALLISTIC % -30)
    ft, slug = UNITS["english"].length, UNITS["english"].mass
    english = parse_case(f"""
units: english
planet: {{model: both, radius: {6371000 / ft!r}, g0: {9.80665 / ft!r}}}
atmosphere: {{model: exponential, rho0: {1.225 / (slug / ft ** 3)!r}, scale_height: {7200 / ft!r}}}
vehicle: {{mass: {2000 / slug!r}, area: {2 / ft ** 2!r}, cd: 1.2, cl: 0}}
entry: {{altitude: {120000 / ft!r}, speed: {7000 / ft!r}, flight_path_angle_deg: -30}}
""")
    rows_si = summary_rows(si, simulate_case(si, samples=2), predict(si))
    rows_en = summary_rows(english, simulate_case(english, samples=2), predict(english))
    lbf = UNITS["english"].force
    factor = {"m": ft, "m/s": ft, "km": 5280 * ft / 1000, "g": 1, "s": 1, "1": 1,
              "Pa": lbf / ft ** 2}
    assert len(rows_si) == len(rows_en)
    for a, b in zip(rows_si, rows_en):
        assert a[0] == b[0] or (a[0], b[0]) == ("range_km", "range_mi")
        for x, y in zip(a[2:], b[2:]):
            if math.isnan(x):
                assert math.isnan(y)
            elif a[0] != "final_altitude":
                assert abs(y * factor[a[1]] - x) <= 1e-12 * abs(x), (a, b)


def test_peak_by_event_equals_fine_grid_maximum():
    case = parse_case(BALLISTIC % -15)
    run = run_model(case, "spherical", samples=200001)
    grid_max = np.max(np.delete(run.decel, np.searchsorted(run.t, run.peak["t"])))
    assert grid_max <= run.peak["decel"] * (1 + 1e-12)
    assert abs(grid_max / run.peak["decel"] - 1) < 1e-8


def test_us1976_against_the_standard_table():
    table = (22632.06, 5474.889, 868.0187, 110.9063, 66.93887, 3.956420)
    for p, ref in zip(US1976_BASE_PRESSURES[1:], table):
        assert abs(p / ref - 1) < 2e-6
    t, p, rho, _ = us1976_state(86000.0)
    assert abs(p / 0.37338 - 1) < 2e-3 and abs(rho / 6.958e-6 - 1) < 2e-3
    assert abs(us1976_state(0.0)[2] / 1.225 - 1) < 1e-4


GOOD = {"vehicle": "{mass: 2000, area: 2, cd: 1.2, cl: 0}",
        "entry": "{altitude: 120000, speed: 7000, flight_path_angle_deg: -30}"}
BAD = [
    ("vehicle: {mass: -5, area: 2, cd: 1.2}\n", "vehicle.mass", "must be > 0"),
    ("vehicle: {mass: 2000, area: 2, cd: 1.2, colour: red}\n", "vehicle.colour", "unknown key"),
    ("vehicle: {mass: 2000, area: two, cd: 1.2}\n", "vehicle.area", "expected a number"),
    ("entry: {altitude: 120000, speed: 7000, flight_path_angle_deg: -95}\n",
     "entry.flight_path_angle_deg", "must be >= -90"),
    ("entry: {altitude: 120000, speed: 0, flight_path_angle_deg: -30}\n", "entry.speed",
     "must be > 0"),
    ("entry: {altitude: 1000, speed: 7000, flight_path_angle_deg: -30}\nstop: {altitude: 5000}\n",
     "stop.altitude", "must be above the stop altitude"),
    ("planet: {radius: 0}\n", "planet.radius", "must be > 0"),
    ("planet: {model: round}\n", "planet.model", "must be one of"),
    ("atmosphere: {model: martian}\n", "atmosphere.model", "must be one of"),
    ("units: imperial\n", "units", "must be one of"),
    ("atmosphere: {model: us1976, rho0: 1.2}\n", "atmosphere.rho0", "unknown key"),
    ("entry: {altitude: 120000, speed: 7000, flight_path_angle_deg: -30}\n"
     "atmosphere: {model: us1976}\n", "entry.altitude", "above the top"),
    ("vehicle: {ballistic_coefficient: 300, cl: 0.3}\n", "vehicle.cl", "does not go with"),
    ("stop: {speed: 9000}\n", "stop.speed", "below the entry speed"),
    ("vehicle: {mass: 2000, area: 2, cd: 1.2, cl: 0}\nvehicle: {mass: 1}\n", "vehicle",
     "duplicate key"),
    # physical bounds (the fuzzed values that used to end in overflow or a math error)
    ("atmosphere: {model: exponential, rho0: 1.225, scale_height: 7}\n",
     "atmosphere.scale_height", "must lie in [100, 1e+06] m"),
    ("atmosphere: {model: exponential, rho0: 1000000, scale_height: 7200}\n",
     "atmosphere.rho0", "must lie in"),
    ("entry: {altitude: 120000, speed: 1.0e+300, flight_path_angle_deg: -30}\n",
     "entry.speed", "must lie in [0.1, 30000] m/s"),
    ("entry: {altitude: 1.0e+300, speed: 7000, flight_path_angle_deg: -30}\n",
     "entry.altitude", "must lie in"),
    ("entry: {altitude: 2000000, speed: 7000, flight_path_angle_deg: -30}\n",
     "entry.altitude", "scale heights up"),
    ("vehicle: {mass: 2000, area: 2, cd: 1000000}\n", "vehicle.cd", "must be <= 10"),
    ("vehicle: {ballistic_coefficient: 1.0e+12}\n", "vehicle.ballistic_coefficient",
     "ballistic coefficient"),
    ("planet: {radius: 1000}\n", "planet.radius", "must lie in"),
]


@pytest.mark.parametrize("text,key,message", BAD, ids=[b[1] + ":" + b[2] for b in BAD])
def test_bad_input_exit_2_with_file_line_key(tmp_path, text, key, message):
    top = [k for k in GOOD if not text.startswith(k + ":") and f"\n{k}:" not in text]
    body = "".join(f"{k}: {GOOD[k]}\n" for k in top) + text
    path = tmp_path / "bad.yaml"
    path.write_text(body)
    line = next(i for i, s in enumerate(body.splitlines(), 1)
                if s.startswith(key.split(".")[0] + ":") and (message != "duplicate key"
                                                               or i > 1 + len(top)))
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["simulate", str(path), "--out", str(out)])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1, result.output
    assert lines[0].startswith(f"Error: {path}:{line}: {key}: ") or \
        lines[0].startswith(f"{path}:{line}: {key}: "), lines[0]
    assert message in lines[0]
    assert not out.exists()


def test_not_a_regular_file(tmp_path):
    result = CliRunner().invoke(cli, ["simulate", str(tmp_path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2 and "is a folder, not a case file" in result.output


@pytest.mark.slow
@pytest.mark.parametrize("example", EXAMPLES, ids=[e.stem for e in EXAMPLES])
def test_every_example_runs(examples_at_once, example):
    result, out = examples_at_once
    assert result.exit_code == 0, result.output
    summary = (out / f"{example.stem}-summary.csv").read_text()
    assert "nan" not in summary.lower()
    assert summary.splitlines()[0] == "quantity,unit,closed_form,flat,spherical,second_order"
    names = [r.split(",")[0] for r in summary.splitlines()]
    for q in ("peak_deceleration_g", "altitude_at_peak_deceleration",
              "speed_at_peak_deceleration", "flight_time_s", "final_speed"):
        assert q in names
    assert "range_km" in names or "range_mi" in names
    history = (out / f"{example.stem}.csv").read_text()
    assert "nan" not in history.lower()
    assert (out / f"{example.stem}.png").read_bytes()[:4] == b"\x89PNG"


def test_summary_csv_on_stdout(tmp_path):
    """--summary csv prints the summary table as CSV (the example that is quickest to run):
    the rows of the -summary.csv file, with the relative deviations beside them (standard
    output only: the summary line of what was written goes to standard error)."""
    example = ROOT / "examples" / "ballistic_missile.yaml"
    result = CliRunner().invoke(cli, ["simulate", str(example), "--out", str(tmp_path),
                                      "--summary", "csv"])
    assert result.exit_code == 0, result.output
    assert "nan" not in result.stdout.lower()
    assert "1 case: 3 written" in result.stderr
    rows = list(csv.reader(io.StringIO(result.stdout)))
    assert rows[0][:6] == ["quantity", "unit", "closed_form", "flat", "spherical",
                           "second_order"]
    summary = (tmp_path / f"{example.stem}-summary.csv").read_text()
    assert list(csv.reader(io.StringIO(summary))) == [r[:6] for r in rows]


@pytest.mark.slow
def test_validity_map_small_grid(tmp_path):
    """A 2 x 2 corner of the map: steep and fast is where the flat closed form is good."""
    from glidecli.simulation.validity import HEADER, table_csv, validity_map

    table = validity_map(speed_ratios=(0.5, 1.0), angles_deg=(-5.0, -60.0))
    assert len(table) == 8 and all(len(r) == len(HEADER) for r in table)
    cell = {(r[0], r[1], r[2]): r for r in table}
    steep = cell[("reentry_peak_deceleration_g", 1.0, -60.0)]
    shallow = cell[("reentry_peak_deceleration_g", 0.5, -5.0)]
    assert abs(steep[7]) < 0.01 < 0.1 < abs(shallow[7])
    text = table_csv(table)
    assert text.splitlines()[0] == ",".join(HEADER) and "nan" not in text.lower()


@pytest.mark.parametrize("model", ["flat", "spherical"])
def test_speed_acceleration_is_the_time_derivative_of_dV_dt(model):
    """models.speed_acceleration (the deceleration-maximum event of the spherical verify
    column) against a central difference of dV/dt along the right-hand side."""
    from glidecli.motion.planet import RHS, report_units_params, speed_acceleration

    p = report_units_params(0.4, 1.5, 900.0)
    y = np.array([0.0, 3.0, 25.0, -0.3])
    f = np.array(RHS[model](0.0, y, p))
    h = 1e-6
    numeric = (RHS[model](0.0, y + h * f, p)[2] - RHS[model](0.0, y - h * f, p)[2]) / (2 * h)
    assert speed_acceleration(model, y, p) == pytest.approx(numeric, rel=1e-7)


def test_report_units_params_give_eqs_45_on_the_flat_earth():
    """In the report's units the flat model is Eqs. (45): D/m = K_D u^2 sigma, L/D = K_L/K_D."""
    from glidecli.motion import exponential_rhs
    from glidecli.motion.planet import flat_rhs, report_units_params

    y = [1.0, 2.0, 20.0, -0.2]
    p = report_units_params(0.3, 2.0, 900.0)
    assert flat_rhs(0.0, y, p) == pytest.approx(exponential_rhs(0.0, y, 0.6, 0.3), rel=1e-14)


HOMOGENEOUS = """
planet: {model: flat}
atmosphere: {model: homogeneous, rho: 1.225}
vehicle: {mass: 50, area: 0.1, cd: 0.5, cl: %s}
entry: {altitude: 3000, speed: %s, flight_path_angle_deg: %s}
stop: {altitude: 0%s}
"""
# V_R of Eq. (29) = sqrt(2 beta g0 / rho) = 126.5 m/s for beta = 1000 kg/m^2
HOMOGENEOUS_CASES = [(200, 0, ""), (20, 0, ""), (300, 30, ""), (40, 30, ""), (300, -30, ""),
                     (40, -30, ""), (2000, -10, ""), (60, -89.9, ""), (300, -90, ""),
                     (40, -90, ""), (600, 60, ", ceiling: 3500")]


@pytest.mark.parametrize("V1,gamma1,stop", HOMOGENEOUS_CASES,
                         ids=[f"V{c[0]}_g{c[1]}{'_ceiling' if c[2] else ''}"
                              for c in HOMOGENEOUS_CASES])
def test_flat_homogeneous_zero_lift_is_sec4_exactly(V1, gamma1, stop):
    """Zero lift in a homogeneous atmosphere: the flat model is Sec. 4's model, so Eqs. (34)-(35)
    (Sec. 4.2; Sec. 4.3 on the vertical) are its exact solution: horizontal, climbing and
    descending entries, u1 below and above the terminal speed, a stop at the ceiling."""
    case = parse_case(HOMOGENEOUS % (0, V1, gamma1, stop))
    pred = predict(case)
    assert pred.section == ("4.3" if gamma1 == -90 else "4.2")
    run = run_model(case, "flat", samples=2)
    v, end, peak = pred.values, run.end, run.peak
    assert run.terminated_by == ("ceiling" if stop else "ground")
    for closed, sim in ((v["time"], end["t"]), (v["V_final"], end["V"]),
                        (v["peak_decel"], peak["decel"]), (v["V_peak"], peak["V"])):
        assert abs(sim / closed - 1) < 1e-8, (closed, sim)
    assert abs(end["x"] - v["range"]) < 1e-8 * max(v["range"], case.h1)
    assert abs(peak["h"] - v["h_peak"]) < 1e-8 * case.h1
    assert abs(peak["t"] - v["t_peak"]) < 1e-8 * v["time"]
    if gamma1 != -90:
        assert abs(math.degrees(end["gamma"]) - pred.groups["gamma_final_deg"]) < 1e-7
    # the peak deceleration u^2 (V_R of Eq. 29) lies at the faster end of the path
    u_end = v["V_final"] / (case.V1 / pred.groups["u1"])
    assert v["t_peak"] == (0.0 if pred.groups["u1"] >= u_end else v["time"])


def test_homogeneous_path_is_the_solvers_eq34_and_eq35():
    """closed_form's Eq. (34) in s = gamma + pi/2 and its Eq. (35) from a horizontal launch
    against glidecli.solver.homogeneous (the curves of Figs. 1 and 3)."""
    from glidecli.simulation.closed_form import ZeroLiftPath
    from glidecli.solver.homogeneous import path_horizontal_launch, velocity_zero_lift

    u1 = 1.5
    path = ZeroLiftPath(0.0, u1, 1.0 / u1 ** 2)
    gammas = np.linspace(0.0, -1.4, 15)
    u_solver = velocity_zero_lift(gammas, 1.0 / u1 ** 2)
    u_here = np.array([path.u(g + math.pi / 2) for g in gammas])
    assert np.max(np.abs(u_here / u_solver - 1)) < 1e-12
    xi, eta = path_horizontal_launch(gammas, u1)
    xi_here = [path.xi(g + math.pi / 2) for g in gammas]
    eta_here = [path.eta_drop(g + math.pi / 2) for g in gammas]
    assert np.max(np.abs(xi_here - xi)) < 1e-8
    assert np.max(np.abs(eta_here - eta)) < 1e-8


def test_homogeneous_with_lift_has_no_closed_form_and_says_why():
    case = parse_case(HOMOGENEOUS % (0.3, 200, 0, ""))
    pred = predict(case)
    assert pred.section is None and all(math.isnan(x) for x in pred.values.values())
    from glidecli.simulation.output import summary_text
    runs = simulate_case(case, samples=2)
    text = summary_text(case, runs, pred, summary_rows(case, runs, pred))
    assert "closed form: none" in text
    assert ("Sec. 4 has closed forms for zero lift only (Sec. 4.2); Sec. 4.4's level flight "
            "needs a varying C_L") in text


def test_homogeneous_long_fall_turns_vertical_then_sec43():
    """A light body from high up: the Sec. 4.2 path is vertical to round-off (gamma + pi/2 <
    1e-100) long before the stop, and Sec. 4.3 carries it on at the terminal speed."""
    case = parse_case("""
planet: {model: flat}
atmosphere: {model: homogeneous, rho: 1.225}
vehicle: {ballistic_coefficient: 1}
entry: {altitude: 3000, speed: 30, flight_path_angle_deg: 20}
""")
    pred = predict(case)
    assert pred.section == "4.2" and pred.groups["gamma_final_deg"] == -90.0
    assert any("Sec. 4.3 continues it" in n for n in pred.notes)
    run = run_model(case, "flat", samples=2)
    v = pred.values
    for closed, sim in ((v["time"], run.end["t"]), (v["V_final"], run.end["V"]),
                        (v["range"], run.end["x"]), (v["peak_decel"], run.peak["decel"])):
        assert abs(sim / closed - 1) < 1e-8, (closed, sim)


@pytest.mark.slow
def test_every_example_at_once_and_one_bad_case_writes_nothing(examples_at_once, tmp_path):
    """`glidecli simulate examples/*.yaml` runs every case in one call (three files each, two
    more for a case with a corridor block);
    with a bad case among them, exit 2 naming it and no file written at all."""
    examples = EXAMPLES
    assert len(examples) >= 4
    result, out = examples_at_once
    assert result.exit_code == 0, result.output
    assert "nan" not in result.output.lower()
    with_corridor = [e for e in examples
                     if "\ncorridor:" in "\n" + e.read_text(encoding="utf-8")]
    assert [e.stem for e in with_corridor] == ["entry_corridor"]
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted([f"{e.stem}{tail}" for e in examples
                            for tail in (".csv", ".png", "-summary.csv")]
                           + [f"{e.stem}-corridor{ext}" for e in with_corridor
                              for ext in (".csv", ".png")])
    headers = [line for line in result.output.splitlines() if " units); closed form:" in line]
    assert [h.split(" (")[0] for h in headers] == [e.stem for e in examples]
    bad = tmp_path / "bad.yaml"
    bad.write_text(examples[0].read_text(encoding="utf-8").replace("mass: 1000", "mass: -1"),
                   encoding="utf-8")
    out2 = tmp_path / "out2"
    result = CliRunner().invoke(cli, ["simulate", str(examples[0]), str(bad), "--out",
                                                   str(out2)])
    assert result.exit_code == 2 and "bad.yaml:" in result.output
    assert not out2.exists()
