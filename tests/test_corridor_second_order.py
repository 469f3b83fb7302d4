"""The entry corridor of Chapman's second-order theory (model ``second_order`` of
glidecli.simulation.corridor), held to Eq. (C8) integrated here, and its boundaries compared
with the spherical integration's.

The reference (:func:`_chapman`) is Eq. (C8) as docs/SIMULATE.md prints it, typed out again
and integrated by scipy's solve_ivp (DOP853, rtol 1e-12) from the documented entry state
(r = R + h1, g = g0 (R/r)^2, u1 = V1 cos gamma1 / sqrt(g r), Z1 = rho1 sqrt(r H) u1 / (2 beta),
Z1' = Z1/u1 + sqrt(r/H) sin gamma1) to the documented stops: ``ceiling`` (Z/u falls back to the
entry's: a skip-out), ``ground``, ``vertical`` and u1/1000.  Its peak load factor is the
largest of sqrt(r/H) u Z / cos^2 gamma (g/g0) sqrt(1 + E^2) on the dense output, refined by a
bounded scalar search.

The corridors searched here use a few angles only (``GRID``): a boundary is a root inside its
bracket, the same wherever the grid puts the bracket; the grid's own role (what it can miss) is
tested in tests/test_corridor.py.  ``examples/entry_corridor.yaml``'s corridor is read from the
session's ``glidecli simulate examples/*.yaml`` (conftest ``examples_at_once``).
"""
from __future__ import annotations

import csv
import io
import json
import math
import pathlib

import numpy as np
import pytest
from helpers import legend_overlaps
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from glidecli.simulation.case import load_case, parse_case
from glidecli.simulation.corridor import (
    at_angle,
    corridor,
    corridor_csv,
    corridor_data,
    corridor_text,
)
from glidecli.simulation.run import run_model

ROOT = pathlib.Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "glidecli" / "data" / "examples"
GRID = (-0.25, -1.0, -2.0, -3.0, -5.0, -10.0, -89.0)
# the map's promise inside the domain (glidecli/data/SIMULATE.md, "Its domain, measured"):
# the peak load factor within 2.2% of the spherical integration's at zero lift, 7% with lift
PROMISE = {0.0: 0.022, "lift": 0.07}


# --------------------------------------------------------------------------- the reference
def _chapman(case, gamma_deg):
    """(skips out, peak load factor [g]) of Eq. (C8) integrated here for ``case`` entered at
    ``gamma_deg`` (its exponential atmosphere, ceiling at the entry, its stop altitude)."""
    R, g0 = case.radius, case.g0
    rho0, H = case.atmosphere.rho0, case.atmosphere.H
    beta, E, h1, V1 = case.beta, case.E, case.h1, case.V1
    r = R + h1
    g = g0 * (R / r) ** 2
    k = math.sqrt(r / H)
    g1 = math.radians(gamma_deg)
    group = math.sqrt(r * H) / (2.0 * beta)             # Z/u = rho sqrt(r H) / (2 beta)
    u1 = V1 * math.cos(g1) / math.sqrt(g * r)
    Z1 = rho0 * math.exp(-h1 / H) * group * u1

    def rhs(u, y):
        Z, dZ = y
        s = (dZ - Z / u) / k                                       # (C7)
        c = math.sqrt(max(0.0, (1.0 - s) * (1.0 + s)))
        return [dZ, ((dZ - Z / u) + (1.0 - u * u) * c ** 4 / (u * Z) - k * E * c ** 3) / u]

    def ceiling(u, y):
        return y[0] / u - rho0 * math.exp(-h1 / H) * group

    def ground(u, y):
        return y[0] / u - rho0 * math.exp(-case.stop_altitude / H) * group

    def vertical(u, y):
        return (y[1] - y[0] / u) / k + (1.0 - 1e-9)

    ceiling.terminal = ground.terminal = vertical.terminal = True
    ceiling.direction, ground.direction, vertical.direction = -1, 1, -1
    sol = solve_ivp(rhs, (u1, 1e-3 * u1), [Z1, Z1 / u1 + k * math.sin(g1)], method="DOP853",
                    rtol=1e-12, atol=1e-14, dense_output=True,
                    events=[ceiling, ground, vertical])
    assert sol.success, sol.message

    def load(u):
        Z, dZ = sol.sol(u)
        s = (dZ - Z / u) / k
        return k * u * Z / ((1.0 - s) * (1.0 + s)) * g / g0 * math.sqrt(1.0 + E * E)

    u = np.linspace(sol.t[0], sol.t[-1], 4001)
    n = load(u)
    i = int(np.argmax(n))
    lo, hi = sorted((u[max(i - 1, 0)], u[min(i + 1, len(u) - 1)]))
    best = minimize_scalar(lambda x: -load(x), bounds=(lo, hi), method="bounded",
                           options={"xatol": 1e-13})
    return len(sol.t_events[0]) > 0, max(float(n[i]), -float(best.fun))


def _searched(case, max_load, models=("spherical", "second_order")):
    with pytest.MonkeyPatch.context() as mp:
        import glidecli.simulation.corridor as module

        mp.setattr(module, "GRID_DEG", GRID)
        return corridor(case, max_load, models=models)


def _edges(result, model):
    return [b for b in result.boundaries if b.model == model]


@pytest.fixture(scope="module")
def capsule():
    """examples/capsule.yaml (zero lift, 0.97 of circular speed) at 10 g."""
    case = load_case(EXAMPLES / "capsule.yaml")
    return case, _searched(case, 10.0)


LIFTING = ("atmosphere: {model: exponential, rho0: 1.225, scale_height: 7200}\n"
           "planet: {model: spherical}\n"
           "vehicle: {ballistic_coefficient: 400, lift_to_drag: 0.3}\n"
           "entry: {altitude: 120000, speed: 7500, flight_path_angle_deg: -3}\n")


@pytest.fixture(scope="module")
def lifting():
    """L/D 0.3 at 7.5 km/s from 120 km (0.96 of circular speed) at 8 g."""
    case = parse_case(LIFTING, "<lifting>")
    return case, _searched(case, 8.0)


def _entry_corridor_rows(examples_at_once):
    _, out = examples_at_once
    text = (out / "entry_corridor-corridor.csv").read_text(encoding="utf-8")
    return list(csv.DictReader(io.StringIO(text)))


def _row(rows, boundary, model):
    (row,) = [r for r in rows if r["boundary"] == boundary and r["model"] == model]
    return row


# --------------------------------------------------------------------------- the conditions
@pytest.mark.parametrize("which", ["capsule", "lifting"])
def test_at_the_steep_boundary_the_peak_load_is_the_limit(which, request):
    """The second-order undershoot: Eq. (C8) integrated here reaches the limit there to
    1e-6, under it 0.01 deg shallower, over it 0.01 deg steeper; captured on all three."""
    case, result = request.getfixturevalue(which)
    (under,) = _edges(result, "second_order")
    assert under.kind == "undershoot" and under.peak_load == pytest.approx(result.max_load,
                                                                           rel=1e-9)
    skipped, load = _chapman(case, under.gamma_deg)
    assert not skipped and abs(load / result.max_load - 1.0) < 1e-6, load
    for step, over in ((+0.01, False), (-0.01, True)):        # + is shallower
        skipped, load = _chapman(case, under.gamma_deg + step)
        assert not skipped and (load > result.max_load) is over, (step, load)


@pytest.mark.slow        # conftest ``examples_at_once``: every example simulated (shared)
def test_the_lifting_example_s_boundaries_hold_in_eq_c8(examples_at_once):
    """examples/entry_corridor.yaml (12 g): the second-order overshoot is a skip flip of
    Eq. (C8) integrated here (0.01 deg shallower it skips out, 0.01 deg steeper it is captured),
    the undershoot its peak load of 12 g to 1e-6."""
    case = load_case(EXAMPLES / "entry_corridor.yaml")
    rows = _entry_corridor_rows(examples_at_once)
    over = float(_row(rows, "overshoot", "second_order")["gamma_deg"])
    under = float(_row(rows, "undershoot", "second_order")["gamma_deg"])
    assert _chapman(case, over + 0.01)[0] and not _chapman(case, over - 0.01)[0]
    skipped, load = _chapman(case, under)
    assert not skipped and abs(load / 12.0 - 1.0) < 1e-6, load
    corridor_row = _row(rows, "corridor", "second_order")
    assert (corridor_row["from_edge"], corridor_row["to_edge"]) == ("overshoot", "undershoot")
    assert float(corridor_row["width_deg"]) == pytest.approx(abs(under) - abs(over), abs=1e-9)


# --------------------------------------------------------------------------- against spherical
@pytest.mark.parametrize("which, promise", [("capsule", PROMISE[0.0]),
                                            ("lifting", PROMISE["lift"])])
def test_inside_its_domain_the_steep_boundary_is_the_spherical_one_within_the_promise(
        which, promise, request):
    """Inside the domain the theory's peak load is the spherical integration's within the
    map's promise p (2.2% at zero lift, 7% with lift).  At the theory's undershoot gamma_so
    (peak load N), the spherical peak load is then N/(1+e), |e| <= p; the spherical peak load
    rising with |gamma|, the two boundaries are |ln(1+e)| / s apart, s the mean slope of its
    ln(peak load) between them: at most ln(1/(1-p)) / s.  Measured: the capsule's theory 0.67%
    low at its boundary, 0.0510 deg steeper (-2.0816 against -2.0306 deg; the bound 0.17 deg),
    the lifting case's 0.45% low, 0.0187 deg (-4.9114 against -4.8928; the bound 0.30 deg)."""
    case, result = request.getfixturevalue(which)
    (so,) = _edges(result, "second_order")
    (sph,) = _edges(result, "spherical")
    assert so.inside is True and "inside its domain" in so.note
    assert (so.kind, sph.kind) == ("undershoot", "undershoot")
    spherical_at_so = run_model(at_angle(case, so.gamma_deg), "spherical", samples=2).peak["load"]
    error = result.max_load / spherical_at_so - 1.0
    assert abs(error) <= promise, error
    slope = math.log(spherical_at_so / result.max_load) / (abs(so.gamma_deg)
                                                          - abs(sph.gamma_deg))
    assert slope > 0                                    # the peak load rises with |gamma|
    bound = math.log(1.0 / (1.0 - promise)) / slope
    assert abs(so.gamma_deg - sph.gamma_deg) <= bound, (so.gamma_deg, sph.gamma_deg, bound)


def test_outside_its_domain_the_lifting_example_s_boundary_is_not_the_spherical_one(
        examples_at_once):
    """examples/entry_corridor.yaml enters at 1.4 of circular speed, shallower than 8 deg:
    both second-order boundaries are outside the theory's domain (the grazing criterion), and
    rightly so: the spherical integration skips out at the theory's overshoot (-7.0177 deg,
    0.119 deg shallower than the spherical -7.1370, more than half the corridor's 0.2202 deg).
    No bound is asserted on the difference (the map has none outside its domain)."""
    case = load_case(EXAMPLES / "entry_corridor.yaml")
    rows = _entry_corridor_rows(examples_at_once)
    for kind in ("overshoot", "undershoot"):
        row = _row(rows, kind, "second_order")
        assert row["second_order_in_domain"] == "0"
        assert "outside its domain" in row["note"] and "grazing angle" in row["note"]
        assert _row(rows, kind, "spherical")["second_order_in_domain"] == ""
    over = float(_row(rows, "overshoot", "second_order")["gamma_deg"])
    assert run_model(at_angle(case, over), "spherical", samples=2).terminated_by == "ceiling"


# --------------------------------------------------------------------------- edges and outputs
def test_without_skip_the_shallow_end_is_the_search_limit_in_every_format(capsule):
    """The capsule (no lift, below circular speed) never skips out: the second-order interval
    starts at the search limit (Eq. C8 integrated here: captured at -0.25 deg), so its width
    is a lower bound only; the CSV, the text and the JSON carry the edge and its verdict."""
    case, result = capsule
    (interval,) = result.of("second_order")
    assert interval.shallow.kind == "search_limit" and math.isnan(interval.width)
    assert not _chapman(case, -0.25)[0]
    assert interval.shallow.inside is None and "outside the measured map" in interval.shallow.note
    rows = list(csv.DictReader(io.StringIO(corridor_csv(result))))
    (edge,) = [r for r in rows if r["model"] == "second_order" and r["boundary"] != "corridor"]
    assert edge["boundary"] == "undershoot" and edge["second_order_in_domain"] == "1"
    assert float(edge["gamma_deg"]) == pytest.approx(interval.steep.gamma_deg, abs=1e-10)
    (row,) = [r for r in rows if r["model"] == "second_order" and r["boundary"] == "corridor"]
    assert row["width_deg"] == "" and row["from_edge"] == "search_limit"
    text = corridor_text(result)
    assert "second order corridor 1: -0.2500 deg (search limit) to -2.0816 deg" in text
    assert "undershoot -2.0816 deg (10 g, inside its domain)" in text
    data = json.loads(json.dumps(corridor_data(result)))["models"]["second_order"]
    assert data["edges"][0]["second_order_in_domain"] is True
    assert data["intervals"][0]["width_deg"] is None


def test_a_limit_never_reached_leaves_no_steep_boundary():
    """At 200 g the capsule's second-order peak load (156 g at 89 deg, 146 g by Eq. C8 here
    at -70 deg) never reaches the limit: no edge, the interval runs from one search limit to
    the other, named so, never a NaN boundary."""
    case = load_case(EXAMPLES / "capsule.yaml")
    with pytest.MonkeyPatch.context() as mp:
        import glidecli.simulation.corridor as module

        mp.setattr(module, "GRID_DEG", (-0.25, -10.0, -89.0))
        result = corridor(case, 200.0, models=("second_order",))
    assert result.models == ["second_order"] and not _edges(result, "second_order")
    (interval,) = result.of("second_order")
    assert (interval.shallow.kind, interval.steep.kind) == ("search_limit", "search_limit")
    assert interval.at_least == pytest.approx(88.75) and math.isnan(interval.width)
    assert "undershoot, if there is one, is steeper than 89 deg" in interval.note
    assert _chapman(case, -70.0)[1] < 200.0
    assert "edges: none" in corridor_text(result).split("second order")[1]


@pytest.mark.parametrize("atmosphere, why", [
    ("{model: homogeneous, rho: 1.0}", "no scale height"), ("{model: none}", "no atmosphere")])
def test_where_the_theory_cannot_be_evaluated_the_corridor_is_not_determined(atmosphere, why):
    case = parse_case(f"atmosphere: {atmosphere}\n"
                      "vehicle: {ballistic_coefficient: 400, lift_to_drag: 0.3}\n"
                      "entry: {altitude: 100000, speed: 7000, flight_path_angle_deg: -5}\n",
                      "<t>")
    result = corridor(case, 10.0, models=("second_order",))
    assert not result.of("second_order") and "second_order" not in result.empty
    assert why in result.undetermined["second_order"]
    rows = list(csv.DictReader(io.StringIO(corridor_csv(result))))
    (row,) = rows
    assert row["model"] == "second_order" and row["note"].startswith("corridor not determined")
    assert why in corridor_text(result)
    assert why in corridor_data(result)["models"]["second_order"]["undetermined"]


def test_an_unknown_model_is_refused():
    case = load_case(EXAMPLES / "capsule.yaml")
    with pytest.raises(ValueError, match="corridor models: warp not among"):
        corridor(case, 10.0, models=("warp",))


def test_a_jump_of_the_peak_load_across_the_limit_is_named_not_called_a_root(monkeypatch):
    """A model whose peak load jumps across N (the second-order theory over us1976 did, from
    9.51 to 10.20 g at -6.4885 deg for the capsule, while it took the local scale height at its
    peak; tests/test_second_order_us1976.py holds it continuous now): Brent's method converges
    to the jump; the edge says so, with the values on both sides, instead of a peak load of N.  Here
    a stand-in theory jumps from 9.5 to 10.5 g at -6.3 deg."""
    import glidecli.simulation.second_order as so

    def stand_in(case):
        g = math.degrees(case.gamma1)
        out = so.SecondOrder(evaluated=True, stop=None, inside=None,
                             reasons=["outside the measured map: a stand-in"])
        out.values["peak_load"] = (9.0 if g > -6.3 else 10.5) + 1e-3 * (g + 6.3)
        return out

    monkeypatch.setattr(so, "predict_second_order", stand_in)
    case = load_case(EXAMPLES / "capsule.yaml")
    with pytest.MonkeyPatch.context() as mp:
        import glidecli.simulation.corridor as module

        mp.setattr(module, "GRID_DEG", (-6.0, -7.0))
        result = corridor(case, 10.0, models=("second_order",))
    (edge,) = _edges(result, "second_order")
    assert edge.kind == "undershoot" and abs(edge.gamma_deg + 6.3) < 1e-9
    assert edge.note.startswith("not a root: the peak load jumps across 10 g here, from 9 to "
                                "10.5 g")
    assert "not a root" in corridor_text(result)


# --------------------------------------------------------------------------- the plot
def test_the_plot_draws_the_second_order_boundaries_with_their_verdicts(capsule):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from glidecli.simulation.corridor import draw_corridor

    case, result = capsule
    fig = Figure(figsize=(10.0, 5.0), dpi=100)
    FigureCanvasAgg(fig)
    ax = draw_corridor(fig, case, result)
    fig.canvas.draw()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    for wanted in ("second order (Chapman) undershoot -2.08 deg (inside its domain)",
                   "second order (Chapman) corridor 1: -0.25 to -2.08 deg",
                   "second order (Chapman): peak load factor",
                   "spherical Earth undershoot -2.03 deg"):
        assert wanted in labels, (wanted, labels)
    (line,) = [line for line in ax.get_lines() if line.get_label().startswith(
        "second order (Chapman) undershoot")]
    assert line.get_xdata()[0] == pytest.approx(2.0816, abs=1e-4) and line.get_color() == "C2"
    assert not legend_overlaps(fig)


# --------------------------------------------------------------------------- the docs
def test_the_documented_second_order_boundaries_are_the_computed_ones(capsule, lifting,
                                                                      examples_at_once):
    """glidecli/data/SIMULATE.md quotes these numbers; they are the code's."""
    text = " ".join((ROOT / "glidecli" / "data" / "SIMULATE.md").read_text().split())
    rows = _entry_corridor_rows(examples_at_once)
    quoted = []
    for kind in ("overshoot", "undershoot"):
        so, sph = (float(_row(rows, kind, m)["gamma_deg"]) for m in ("second_order", "spherical"))
        quoted += [f"{so:.4f}", f"{sph:.4f}", f"{abs(so - sph):.4f} deg"]
    quoted.append(f"{float(_row(rows, 'corridor', 'second_order')['width_deg']):.4f}")
    for _, result in (capsule, lifting):
        (theory,), (spherical,) = _edges(result, "second_order"), _edges(result, "spherical")
        quoted += [f"{theory.gamma_deg:.4f}", f"{spherical.gamma_deg:.4f}",
                   f"{abs(theory.gamma_deg - spherical.gamma_deg):.4f} deg"]
    missing = [q for q in quoted if q not in text]
    assert not missing, missing
