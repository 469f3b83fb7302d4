"""The entry corridor and the skip-out it rests on, held to integrations written here.

The reference (:func:`_reference`) is independent of glidecli: the flat and spherical
point-mass equations typed out again, integrated by scipy's solve_ivp (DOP853, rtol 1e-10,
max step 5 s), with every apogee (the flight-path angle falling through zero) recorded on
the dense output; an entry skips out when it climbs through the ceiling or has an apogee at or
above it.  Its peak load factor is the largest of the end points and of the roots of
d ln(rho V^2)/dt = 0.  A boundary of the product's is held to it by :func:`_brackets`: the
reference integrated just either side of the product's angle, within the tolerance, has the
classes the boundary names (two runs, where a bisection of the reference to 1e-9 deg took
thirty: the same check, a root of the reference within the tolerance of the product's).
"""
import csv
import io
import json
import math
import pathlib
import re

import numpy as np
import pytest
from helpers import legend_overlaps
from scipy.integrate import solve_ivp

from glidecli.simulation.case import load_case
from glidecli.simulation.corridor import (
    at_angle,
    corridor,
    corridor_csv,
    corridor_data,
    corridor_markdown,
    corridor_text,
)
from glidecli.simulation.run import run_model

ROOT = pathlib.Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "glidecli" / "data" / "examples"
G0, RHO0, H, R = 9.80665, 1.225, 7200.0, 6371000.0


# --------------------------------------------------------------------------- the reference
def _reference(beta, E, h1, V1, gamma_deg, spherical=True):
    """(skips out, highest apogee - h1 [m], peak load factor [g]) of an independent run."""
    def rhs(t, y):
        _, h, V, gam = y
        d = RHO0 * math.exp(-h / H) * V * V / (2.0 * beta)
        if spherical:
            r = R + h
            g = G0 * (R / r) ** 2
            return [R * V * math.cos(gam) / r, V * math.sin(gam), -d - g * math.sin(gam),
                    (E * d - (g - V * V / r) * math.cos(gam)) / V]
        return [V * math.cos(gam), V * math.sin(gam), -d - G0 * math.sin(gam),
                (E * d - G0 * math.cos(gam)) / V]

    def apogee(t, y):
        return y[3]

    def ground(t, y):
        return y[1]

    def ceiling(t, y):
        return y[1] - h1

    def drag_rate(t, y):        # d ln(rho V^2)/dt
        return -y[2] * math.sin(y[3]) / H + 2.0 * rhs(t, y)[2] / y[2]

    apogee.direction, ground.direction, ceiling.direction = -1, -1, 1
    ground.terminal = ceiling.terminal = True
    drag_rate.direction = -1
    y0 = [0.0, h1, V1, math.radians(gamma_deg)]
    sol = solve_ivp(rhs, (0.0, 5000.0), y0, method="DOP853", rtol=1e-10, atol=1e-9,
                    max_step=5.0, events=[apogee, ground, ceiling, drag_rate])
    assert sol.success and sol.status == 1, sol.message
    tops = sol.y_events[0][:, 1] if len(sol.t_events[0]) else np.array([-np.inf])
    if len(sol.t_events[0]) and len(sol.t_events[1]):      # apogees before the ground only
        tops = sol.y_events[0][sol.t_events[0] < sol.t_events[1][0], 1]
    skipped = len(sol.t_events[2]) > 0 or (tops.size > 0 and tops.max() >= h1)
    states = [y0, sol.y[:, -1]] + list(sol.y_events[3])
    load = max(RHO0 * math.exp(-s[1] / H) * s[2] ** 2 / (2 * beta) for s in states)
    return skipped, float(tops.max()) - h1, load * math.sqrt(1 + E * E) / G0


def _classes(args, gamma_deg, max_load, **kw):
    """The reference's class at ``gamma_deg``: "skip", "within" or "over" (``max_load``)."""
    skipped, _, load = _reference(*args, gamma_deg, **kw)
    return "skip" if skipped else ("within" if load <= max_load else "over")


def _brackets(args, edge, max_load, tol=1e-5, **kw):
    """The reference's boundary is within ``tol`` of the product's ``edge`` (a Boundary):
    integrated at its angle +- d, d = tol - |bracket - angle| (a skip flip's other side;
    0 for a load edge), the reference has the edge's shallower and steeper classes, so its
    own boundary lies between, within d of the angle and within tol of the bracket."""
    offset = abs(edge.bracket - edge.gamma_deg) if math.isfinite(edge.bracket) else 0.0
    d = tol - offset
    assert d > 0.5 * tol, (edge, tol)
    shallower = _classes(args, edge.gamma_deg + d, max_load, **kw)
    steeper = _classes(args, edge.gamma_deg - d, max_load, **kw)
    assert (shallower, steeper) == (edge.shallower, edge.steeper), (edge, shallower, steeper)


LUNAR = (5500.0 / (12.0 * 1.3), 0.3, 122000.0, 11000.0)      # beta, L/D, h1, V1
# the models these tests hold to the reference (the second order's corridor is held to its own
# in tests/test_corridor_second_order.py)
NUMERICAL = ("flat", "spherical", "closed_form")
SKIP_VEHICLE = (400.0, 1.5, 100000.0, 7000.0)


@pytest.fixture(scope="module")
def lunar(examples_at_once):
    """The lunar return's corridor at 12 g: examples/entry_corridor.yaml is the lunar return
    (the same vehicle, entry, planet, atmosphere and ceiling; no nose radius, so no heating,
    which no class or load depends on), and the session's ``glidecli simulate
    examples/*.yaml`` searched it already (conftest ``examples_at_once``: its flat, spherical
    and closed-form searches are corridor()'s own, model by model)."""
    lunar_case = load_case(EXAMPLES / "lunar_return.yaml")
    case = load_case(EXAMPLES / "entry_corridor.yaml")
    same = ("units", "models", "radius", "g0", "atmosphere", "beta", "E", "h1", "V1",
            "stop_altitude", "stop_speed", "ceiling", "ceiling_given")
    assert all(getattr(case, k) == getattr(lunar_case, k) for k in same)
    assert (case.beta, case.E, case.h1, case.V1) == LUNAR
    max_load, result = examples_at_once.corridors["entry_corridor"]
    assert max_load == 12.0 and set(NUMERICAL) <= set(result.models)
    return lunar_case, result


# --------------------------------------------------------------------------- the door
def test_integrate_resumes_where_a_stop_condition_does_not_hold():
    """x'' - 0.2 x' + 1.01 x = 0, x = exp(t/10) sin t: the maxima (x' falling through 0)
    grow; the run stops at the first one at or above x = 2 and resumes past the others,
    which are recorded; the joined dense output is the exact solution across the pieces."""
    from glidecli.motion import event, integrate

    def rhs(t, y):
        return [y[1], 0.2 * y[1] - 1.01 * y[0]]

    top = event("top", lambda t, y: y[1], terminal=True, direction=-1,
                stop_if=lambda t, y: y[0] >= 2.0)
    run = integrate(rhs, (0.0, 100.0), [0.0, 1.0], events=[top], dense=True,
                    profile="tight", what="test growth")
    times = run.events["top"][0]
    exact = [math.pi - math.atan(10.0) + 2 * k * math.pi for k in range(6)]   # tan t = -10
    first = next(k for k, t in enumerate(exact) if math.exp(t / 10) * math.sin(t) >= 2.0)
    assert first == 1 and run.terminated_by == "top" and len(times) == first + 1
    assert np.allclose(times, exact[:first + 1], rtol=1e-10, atol=0)
    t = np.linspace(0.0, run.t_final, 777)
    assert np.allclose(run(t)[0], np.exp(t / 10) * np.sin(t), rtol=0, atol=1e-9)
    with pytest.raises(ValueError, match="stop_if needs a terminal event"):
        event("bad", lambda t, y: y[0], stop_if=lambda t, y: True)


# --------------------------------------------------------------------------- the skip-out
@pytest.mark.slow        # conftest ``examples_at_once``: every example simulated (shared)
def test_a_skip_under_a_metre_above_the_ceiling_is_a_skip(lunar):
    """Just shallower than the lunar return's grazing angle the capsule climbs less than a
    metre above 122 km (a second or two there): a skip-out, though no step ends above the
    ceiling; just steeper, its apogee stays below and it is captured.  (The angles: 2e-6 deg
    either side of the corridor's overshoot; the reference says what they are.)"""
    case, result = lunar
    (interval,) = result.of("spherical")
    captured, skipping = interval.shallow.gamma_deg, interval.shallow.bracket
    shallow, steep = skipping + 2e-6, captured - 2e-6
    skips, above, _ = _reference(*LUNAR, shallow)
    assert skips and 0.0 <= above < 1.0, above          # the case the test is about
    skips, below, _ = _reference(*LUNAR, steep)
    assert not skips and -1.0 < below < 0.0, below
    run = run_model(at_angle(case, shallow), "spherical", samples=2)
    assert run.terminated_by == "ceiling", run.stop_reason
    assert 0.0 <= run.end["h"] - case.ceiling < 1.0
    assert run_model(at_angle(case, steep), "spherical", samples=2).terminated_by == "ground"


@pytest.mark.slow        # conftest ``examples_at_once``: every example simulated (shared)
def test_the_lunar_return_overshoot_is_the_reference_s(lunar):
    case, result = lunar
    (interval,) = result.of("spherical")
    over = interval.shallow
    assert over.kind == "overshoot" and over.shallower == "skip" and over.steeper == "within"
    assert abs(over.bracket - over.gamma_deg) <= 1e-7
    _brackets(LUNAR, over, 12.0)            # the reference's flip within 1e-5 of both sides
    assert math.isfinite(interval.width) and interval.steep.kind == "undershoot"
    _brackets(LUNAR, interval.steep, 12.0)  # the reference's 12 g within 1e-5
    assert abs(interval.steep.peak_load / 12.0 - 1.0) < 1e-9
    fig = _figure(case, result)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "spherical Earth overshoot -7.14 deg" in labels and not legend_overlaps(fig)
    assert "spherical Earth corridor 1: -7.14 to -7.36 deg" in labels
    assert "flat Earth: no corridor" in labels


def _figure(case, result):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from glidecli.simulation.corridor import draw_corridor

    fig = Figure(figsize=(10.0, 5.0), dpi=100)
    FigureCanvasAgg(fig)
    draw_corridor(fig, case, result)
    return fig


# --------------------------------------------------------------------------- skip_vehicle
# the skip vehicle's search on 15 of the span's angles instead of the product's 121 (~2.5x
# fewer runs): one or more angles of each class between every two of its edges (-3.53, -5.66,
# -6.48, -74.5, -75.4 deg), so that the same edges are found by the same bisections and Brent
# steps, from wider brackets (to the same tolerances: on the full grid they agree within
# 1e-7 deg, the load edge within 1e-10 deg); the full grid is examples_at_once's search
SKIP_VEHICLE_GRID = (-0.25, -0.5, -1.0, -2.0, -3.0, -4.0, -5.0, -6.0, -7.0, -10.0, -20.0,
                     -40.0, -70.0, -80.0, -89.0)


@pytest.fixture(scope="module")
def skip_vehicle():
    import glidecli.simulation.corridor as module

    case = load_case(EXAMPLES / "skip_vehicle.yaml")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(module, "GRID_DEG", SKIP_VEHICLE_GRID)
        return case, corridor(case, 10.0, models=NUMERICAL)


@pytest.mark.slow        # a corridor search of two models (~5 CPU-s)
def test_skip_vehicle_at_10_g_has_its_captured_intervals(skip_vehicle):
    """The vehicle (L/D 1.5) skips out only in a band of angles; the entries shallower than
    the band are captured within 10 g (spherical, to -3.526 deg) or up to the load (flat,
    -5.664 deg).  Both edges held to the reference, and its classes at the angles between."""
    case, result = skip_vehicle
    (sph,) = result.of("spherical")
    assert sph.shallow.kind == "search_limit" and sph.shallow.gamma_deg == -0.25
    assert sph.steep.kind == "skip_band_start"
    assert abs(sph.steep.bracket - sph.steep.gamma_deg) <= 1e-7
    _brackets(SKIP_VEHICLE, sph.steep, 10.0)        # within | skip, 1e-5 apart
    assert abs(sph.steep.gamma_deg + 3.526) < 1e-3
    (flat,) = result.of("flat")
    assert flat.shallow.kind == "search_limit" and flat.steep.kind == "undershoot"
    _brackets(SKIP_VEHICLE, flat.steep, 10.0, spherical=False)     # within | over
    assert abs(flat.steep.peak_load / 10.0 - 1.0) < 1e-9
    assert abs(flat.steep.gamma_deg + 5.664) < 1e-3
    for g, spherical in ((-0.25, True), (-1.0, True), (-3.4, True), (-0.25, False),
                         (-3.0, False)):
        skips, _, load = _reference(*SKIP_VEHICLE, g, spherical=spherical)
        assert not skips and load <= 10.0, (g, spherical)
    # the band: skips out on both models between the interval and its steep end
    for g in (-4.0, -20.0, -60.0):
        assert _reference(*SKIP_VEHICLE, g)[0]
    (end,) = [b for b in result.boundaries if b.model == "spherical"
              and b.kind == "skip_band_end"]
    assert (end.shallower, end.steeper) == ("skip", "over")
    _brackets(SKIP_VEHICLE, end, 10.0)              # skip | over, 1e-5 apart
    skips, _, load = _reference(*SKIP_VEHICLE, end.gamma_deg - 1e-3)
    assert not skips and load > 10.0                   # captured beyond, over the load
    assert "no corridor" not in corridor_text(result).split("closed form")[0]
    # the product's own grid brackets the edges as the 15 angles do: between every two
    # neighbouring edges (the classes change only there) either grid has an angle, or
    # neither has (-75.4 to -74.5 deg lies inside one step of both), so the searches start
    # from the same pattern of classes and this search stands for the product's
    import glidecli.simulation.corridor as module

    edges = sorted({b.gamma_deg for b in result.boundaries if b.kind != "search_limit"})
    assert len(edges) >= 4 and module.GRID_DEG[0] == SKIP_VEHICLE_GRID[0]
    assert module.GRID_DEG[-1] == SKIP_VEHICLE_GRID[-1]
    for steep, shallow in zip(edges, edges[1:]):
        assert (any(steep < g < shallow for g in module.GRID_DEG)
                == any(steep < g < shallow for g in SKIP_VEHICLE_GRID)), (steep, shallow)


@pytest.mark.slow        # reads the skip_vehicle search
def test_no_width_from_a_search_limit_in_any_format(skip_vehicle):
    """The shallow edge of skip_vehicle's intervals is the search's own limit: no width, in
    the CSV, the text, the markdown, the JSON data and the API's object; a lower bound,
    named as one."""
    _, result = skip_vehicle
    for interval in result.intervals:
        if interval.model == "closed_form":
            continue
        assert math.isnan(interval.width) and interval.at_least > 0
        assert interval.note.startswith(f"width at least {interval.at_least:.4f} deg: the "
                                        "overshoot, if there is one, is shallower than 0.25 deg")
    rows = [r for r in csv.DictReader(io.StringIO(corridor_csv(result)))
            if r["boundary"] == "corridor" and r["interval"]]
    assert {r["model"] for r in rows} == {"flat", "spherical"}
    for r in rows:
        assert r["width_deg"] == "" and float(r["width_at_least_deg"]) > 3
        assert r["from_edge"] == "search_limit" and "width at least" in r["note"]
    text, markdown = corridor_text(result), corridor_markdown(result)
    assert not re.search(r"width \d", text) and text.count("width at least") == 2
    assert markdown.count("(at least ") == 2 and "| 3.2764 |" not in markdown
    data = json.loads(json.dumps(corridor_data(result)))
    for model in ("flat", "spherical"):
        (interval,) = data["models"][model]["intervals"]
        assert interval["width_deg"] is None and interval["width_at_least_deg"] > 3
        assert interval["from"]["boundary"] == "search_limit"


def test_every_summary_format_carries_the_corridor(tmp_path, monkeypatch):
    """Three angles, all captured within 5 g on the spherical Earth: one interval from one
    search limit to the other, a width in no format."""
    import glidecli.simulation.corridor as module
    from glidecli.simulation.batch import run_cases

    monkeypatch.setattr(module, "GRID_DEG", (-1.0, -2.0, -3.0))
    path = tmp_path / "c.yaml"
    path.write_text("planet: {model: spherical}\n"
                    "vehicle: {ballistic_coefficient: 400, lift_to_drag: 1.5}\n"
                    "entry: {altitude: 100000, speed: 7000, flight_path_angle_deg: -6}\n")
    outputs = {fmt: run_cases([path], (), summary=fmt, max_load=5.0) for fmt in
               ("text", "markdown", "json")}
    data = json.loads(outputs["json"][1])["corridor"]["models"]["spherical"]
    (interval,) = data["intervals"]
    assert interval["width_deg"] is None and interval["width_at_least_deg"] == pytest.approx(2)
    assert (interval["from"]["boundary"], interval["to"]["boundary"]) == ("search_limit",) * 2
    assert "width at least 2.0000 deg" in outputs["text"][1]
    assert "(at least 2.0000)" in outputs["markdown"][1]
    rows = list(csv.DictReader(io.StringIO(outputs["text"][0]["c-corridor.csv"].decode())))
    (row,) = [r for r in rows if r["boundary"] == "corridor" and r["model"] == "spherical"]
    assert row["width_deg"] == "" and float(row["width_at_least_deg"]) == pytest.approx(2)


# --------------------------------------------------------------------------- the plot
@pytest.mark.slow        # reads the skip_vehicle search
def test_the_corridor_plot_reads_alone(skip_vehicle):
    case, result = skip_vehicle
    fig = _figure(case, result)
    ax = fig.axes[0]
    fig.canvas.draw()
    legend = ax.get_legend()
    labels = [t.get_text() for t in legend.get_texts()]
    for wanted in ("spherical Earth skip band start -3.53 deg", "flat Earth undershoot -5.66 deg",
                   "spherical Earth: search limit -0.25 deg (not a boundary)",
                   "closed form (Sec. 5.4, Eq. 98): no corridor",
                   "spherical Earth corridor 1: -0.25 to -3.53 deg",
                   "spherical Earth: skips out (open)"):
        assert wanted in labels, (wanted, labels)
    named = [a for a in ax.get_lines() + ax.patches if not a.get_label().startswith("_")]
    assert len(labels) == len(named)          # every line, marker set and shading named
    box = legend.get_window_extent()
    for line in ax.get_lines():
        xy = np.column_stack(line.get_data()).astype(float)
        if not len(xy):
            continue
        x, y = line.get_transform().transform(xy).T      # axvline: x data, y axes
        inside = (x >= box.x0) & (x <= box.x1) & (y >= box.y0) & (y <= box.y1)
        assert not inside.any(), line.get_label()
    assert not legend_overlaps(fig)           # the project's check: lines, patches, texts
    ticks = {t.get_text() for t in ax.get_xticklabels()}
    assert {"0.3", "1", "3", "10", "30", "90"} <= ticks and not any("^" in t for t in ticks)
    title = ax.get_title(loc="left")        # typeset as the simulate figure's title
    for tex in (r"$V_{1}$ = 7,000 m/s", r"$m/(C_{D}\,S)$ = 400 ", r"$\mathrm{kg}/\mathrm{m}^{2}$"):
        assert tex in title, (tex, title)
    from matplotlib.mathtext import MathTextParser

    MathTextParser("path").parse(title, dpi=72)           # raises if it does not parse
    opened = [line for line in ax.get_lines() if "skips out" in line.get_label()]
    assert opened and all(line.get_markerfacecolor() == "none" for line in opened)


# --------------------------------------------------------------------------- the docs
def test_the_corridor_csv_columns_are_documented():
    """glidecli/data/SIMULATE.md is the source (docs/SIMULATE.md points at it): its corridor
    section names every column of CASE-corridor.csv and every edge's kind."""
    from glidecli.simulation.corridor import EDGE_NAMES, HEADER

    text = (ROOT / "glidecli" / "data" / "SIMULATE.md").read_text(encoding="utf-8")
    section = text[text.index("## The entry corridor"):]
    section = section[:section.index("\n## ", 5)]
    missing = [c for c in (*HEADER, *EDGE_NAMES) if f"`{c}`" not in section]
    assert not missing, missing
    assert "glidecli/data/SIMULATE.md" in (ROOT / "docs" / "SIMULATE.md").read_text()
