"""The second_order column of ``glidecli simulate`` (Chapman's theory, glidecli.simulation.
second_order): in every summary format and the API, its verdict held against the spherical
integration on both sides of each criterion, and the cases it cannot evaluate."""
from __future__ import annotations

import csv
import io
import json
import math

import pytest

from glidecli.simulation.case import parse_case
from glidecli.simulation.closed_form import predict
from glidecli.simulation.output import summary_rows, summary_text
from glidecli.simulation.run import run_model, simulate_case
from glidecli.simulation.second_order import (
    ACCURACY,
    circular_ratio,
    map_case,
    predict_second_order,
)

V_CIRC_120 = math.sqrt(9.80665 * 6371000.0 ** 2 / 6491000.0)


def _case(ratio, gamma_deg, beta=1000.0, E=0.0, nose=1.0, atmosphere=None):
    atm = atmosphere or "{model: exponential, rho0: 1.225, scale_height: 7200}"
    return parse_case(
        f"atmosphere: {atm}\n"
        f"vehicle: {{ballistic_coefficient: {beta!r}, lift_to_drag: {E!r}, "
        f"nose_radius: {nose!r}}}\n"
        f"entry: {{altitude: 120000.0, speed: {ratio * V_CIRC_120!r}, "
        f"flight_path_angle_deg: {gamma_deg!r}}}\n"
        "stop: {altitude: 0, time: 10800}\n", "<test>")


def _against_spherical(case):
    so = predict_second_order(case)
    sph = run_model(case, "spherical", samples=2, profile="validation")
    return so, so.values["peak_load"] / sph.peak["load"] - 1, (
        so.values["heat_peak"] / sph.heat_peak["flux"] - 1)


# --------------------------------------------------------------------------- the verdict
@pytest.mark.parametrize("ratio, gamma_deg, E", [
    (1.0, -2.0, 0.0), (0.4, -0.5, 0.0), (0.5, -8.0, 0.3), (1.0, -3.0, 0.3),
    (0.8, -1.0, 1.0), (1.3, -12.0, 0.0), (1.5, -18.0, 0.3)])
def test_inside_its_domain_it_is_within_7_percent(ratio, gamma_deg, E):
    """Cells of the measured map on the inside (the worst ones among them: 0.4/-0.5 deg at zero
    lift is the -2.1% and -3.5% of the ballistic bound, 0.5/-8 deg at L/D 0.3 the -5.8% and
    -6.6% of the lifting one): peak load and peak heat flux within the promise."""
    so, load, heat = _against_spherical(_case(ratio, gamma_deg, E=E))
    assert so.inside is True, so.reasons
    assert abs(load) <= 0.07 and abs(heat) <= 0.07
    if E == 0:
        assert abs(load) <= 0.022 and abs(heat) <= 0.035


@pytest.mark.parametrize("ratio, gamma_deg, E, criterion, off", [
    (1.0, -27.0, 1.0, "second assumption", -0.121),
    (0.3, -0.5, 1.0, "second assumption", -0.136),
    (1.0, -1.0, 1.0, "not at an interior maximum", 0.154),
    (1.3, -5.0, 0.0, "grazing angle", 0.165),
])
def test_outside_its_domain_it_names_the_failing_criterion(ratio, gamma_deg, E, criterion,
                                                          off):
    """The cells docs/SIMULATE.md quotes for each criterion, off by more than the 7%."""
    so, load, _ = _against_spherical(_case(ratio, gamma_deg, E=E))
    assert so.inside is False
    assert any(criterion in r for r in so.reasons), so.reasons
    assert load == pytest.approx(off, abs=6e-4)


def test_outside_the_measured_map_it_is_not_judged():
    so = predict_second_order(_case(1.7, -20.0))
    assert so.evaluated and so.inside is None
    assert "outside the measured map" in so.reasons[0] and "V1 / V_circ" in so.reasons[0]
    assert circular_ratio(_case(1.7, -20.0)) == pytest.approx(1.7, rel=1e-12)


# --------------------------------------------------------------------------- the column
@pytest.fixture(scope="module")
def capsule():
    from pathlib import Path

    case = parse_case((Path(__file__).parents[1] / "examples" / "capsule.yaml").read_text(),
                      "capsule.yaml")
    return case, simulate_case(case, samples=101), predict(case)


def test_the_column_in_every_format(capsule):
    case, runs, pred = capsule
    rows = summary_rows(case, runs, pred)
    by = {r[0]: r for r in rows}
    so = pred.second_order
    assert so is not None and so.evaluated
    assert so.groups["Z1"] == pytest.approx(3.2155e-5, rel=1e-4)        # docs/SIMULATE.md
    assert by["peak_load_factor_g"][5] == so.values["peak_load"]
    assert by["altitude_at_peak_load_factor"][5] == so.values["h_peak"]
    assert by["second_order_in_domain"][5] == 1.0
    table = list(csv.reader(io.StringIO(summary_text(case, runs, pred, rows, "csv"))))
    assert table[0][5] == "second_order" and table[0][-1] == "second_order_vs_spherical"
    peak = next(r for r in table if r[0] == "peak_load_factor_g")
    assert float(peak[-1]) == pytest.approx(so.values["peak_load"] / runs["spherical"].peak[
        "load"] - 1, rel=1e-9)
    data = json.loads(summary_text(case, runs, pred, rows, "json"))
    row = next(r for r in data["rows"] if r["quantity"] == "peak_load_factor_g")
    assert row["second_order"] == pytest.approx(so.values["peak_load"], rel=1e-12)
    assert any("second order (Chapman) is inside its domain" in n for n in data["notes"])
    text = summary_text(case, runs, pred, rows, "text")
    assert "second_order" in text.splitlines()[1] and "2nd/sph-1" in text.splitlines()[1]
    assert ACCURACY in text
    assert "| second_order |" in summary_text(case, runs, pred, rows, "markdown")


def test_the_api_summary_has_the_column():
    from glidecli.api import simulate

    run = simulate({"atmosphere": {"model": "exponential"},
                    "vehicle": {"ballistic_coefficient": 500, "lift_to_drag": 0},
                    "entry": {"altitude": 100000, "speed": 6000,
                              "flight_path_angle_deg": -20},
                    "stop": {"altitude": 0}})
    assert "second_order" in run.summary.columns
    k = list(run.summary["quantity"]).index("peak_load_factor_g")
    assert run.summary["second_order"][k] == pytest.approx(
        run.prediction.second_order.values["peak_load"], rel=1e-12)


@pytest.mark.parametrize("atmosphere, why", [
    ("{model: homogeneous, rho: 1.0}", "no scale height"),
    ("{model: none}", "no atmosphere")])
def test_where_it_cannot_be_evaluated_a_note_says_why_and_nothing_else_changes(atmosphere,
                                                                            why):
    text = (f"atmosphere: {atmosphere}\nvehicle: {{ballistic_coefficient: 300, lift_to_drag: 0}}\n"
            "entry: {altitude: 80000, speed: 3000, flight_path_angle_deg: -30}\n"
            "stop: {altitude: 0}\nplanet: {model: spherical}\n")
    case = parse_case(text, "<test>")
    runs = simulate_case(case, samples=11)
    pred = predict(case)
    rows = summary_rows(case, runs, pred)
    assert all(math.isnan(r[5]) for r in rows)
    assert "second_order_in_domain" not in [r[0] for r in rows]
    from glidecli.simulation.output import notes_for

    chapman = [n for n in notes_for(case, runs, pred) if "Chapman" in n]
    assert len(chapman) == 1 and "not evaluated: " in chapman[0] and why in chapman[0]


def test_the_figure_draws_the_second_order_solution(capsule):
    """Each panel has the dash-dotted second-order curve; the load panel marks its peak at the
    column's time and load."""
    import matplotlib

    from glidecli.simulation.output import (
        SECOND_ORDER_LABEL,
        SIMULATE_RC,
        simulation_figure,
    )

    case, runs, pred = capsule
    with matplotlib.rc_context(SIMULATE_RC):
        fig = simulation_figure(case, runs, pred)
    so = pred.second_order
    for ax in fig.axes[:3]:
        assert any(line.get_label() == SECOND_ORDER_LABEL and line.get_linestyle() == "-."
                   for line in ax.get_lines())
    (mark,) = [line for line in fig.axes[2].get_lines()
               if line.get_label() == SECOND_ORDER_LABEL and line.get_marker() == "+"]
    assert mark.get_xdata()[0] == so.values["t_peak"]
    assert mark.get_ydata()[0] == so.values["peak_load"]
    load = [line for line in fig.axes[2].get_lines()
            if line.get_label() == SECOND_ORDER_LABEL and line.get_linestyle() == "-."][0]
    assert max(load.get_ydata()) <= so.values["peak_load"] * (1 + 1e-9)


def test_the_map_of_simulate_map_in_csv_text_and_image(small_second_order_map):
    """A corner of the map ``simulate --map`` writes (conftest ``small_second_order_map``,
    through second_order_map: the code of ``simulate --map`` and the report): its cells are
    map_cell's of the corner, in order; its CSV, text and image agree with the cells (the
    verdict column too)."""
    from conftest import SECOND_ORDER_CORNER

    from glidecli.simulation.second_order import MAP_CONTOURS, MAP_HEADER, coarse_cells, map_text

    assert len(coarse_cells()) == 210
    cells = small_second_order_map.cells
    assert [(c["speed_ratio"], c["gamma1_deg"], c["E"]) for c in cells] == \
        coarse_cells(*SECOND_ORDER_CORNER)
    table = list(csv.reader(io.StringIO(small_second_order_map.csv)))
    assert tuple(table[0]) == MAP_HEADER and len(table) == 9
    for row, cell in zip(table[1:], cells):
        assert float(row[6]) == pytest.approx(cell["rel_load"], rel=1e-9)
        assert row[8] == ("" if cell["inside"] is None else str(int(cell["inside"])))
    steep = next(c for c in cells if c["E"] == 1.0 and c["gamma1_deg"] == -27.0
                 and c["speed_ratio"] == 1.0)
    assert steep["inside"] is False and steep["rel_load"] == pytest.approx(-0.121, abs=6e-4)
    # the spherical integration's peak load, recomputed here at tight tolerances
    case = map_case(1.0, -27.0, 1.0)
    tight = run_model(case, "spherical", samples=2, profile="tight").peak["load"]
    assert steep["spherical"] == pytest.approx(tight, rel=1e-6)
    text = map_text(cells)
    assert "L/D = 1: peak load" in text and f"{100 * steep['rel_load']:.2f}*" in text
    assert small_second_order_map.png[:4] == b"\x89PNG"
    # inside the verdict's domain every cell is within the map's 7% contour (its accuracy)
    inside = [c for c in cells if c["inside"]]
    assert len(inside) == 5
    assert max(max(abs(c["rel_load"]), abs(c["rel_heat"])) for c in inside) <= MAP_CONTOURS[1]


def test_the_map_is_drawn_as_the_report_needs_it(small_second_order_map):
    """The one drawing of the map (simulate --map's image, the report's page): a row per
    quantity (peak load, peak heat flux), a column per L/D, each panel's colours the cells'
    log10 |relative error|, titles at the body's size, |entry angle| in degrees on a log axis,
    one typeset colour bar, the 1% and 7% contours' legend, a dot on each cell outside the
    domain."""
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from glidecli.simulation.second_order import COLOUR_LABEL, MAP_CONTOURS, draw_map

    cells = small_second_order_map.cells
    figure = Figure(figsize=(10, 6))
    FigureCanvasAgg(figure)
    axes = draw_map(figure, cells)
    figure.canvas.draw()
    assert axes.shape == (2, 2) and MAP_CONTOURS == (0.01, 0.07)
    for row, (key, what) in enumerate((("rel_load", "peak load"),
                                       ("rel_heat", "peak heat flux"))):
        for col, E in enumerate((0.0, 1.0)):
            ax = axes[row, col]
            assert ax.get_title() == f"{what}, L/D = {E:g}"
            assert ax.title.get_fontsize() == pytest.approx(ax.yaxis.label.get_fontsize())
            assert ax.get_yscale() == "log"
            labels = [t.get_text() for t in ax.get_yticklabels() if t.get_text()]
            assert (labels == ["5", "10", "20"]) == (col == 0), labels     # left column only
            mesh = ax.collections[0]
            shown = sorted(np.asarray(mesh.get_array()).ravel().tolist())
            mine = sorted(math.log10(abs(c[key])) for c in cells if c["E"] == E)
            assert shown == pytest.approx(mine, rel=1e-12)
            dots = [line for line in ax.get_lines() if line.get_marker() == "."]
            outside = sorted((c["speed_ratio"], -c["gamma1_deg"]) for c in cells
                             if c["E"] == E and c["inside"] is False)
            assert sorted(zip(dots[0].get_xdata(), dots[0].get_ydata())) == outside
    bars = [a for a in figure.axes if a not in axes.ravel().tolist()]
    assert len(bars) == 1 and bars[0].get_ylabel() == COLOUR_LABEL
    assert COLOUR_LABEL.startswith("$") and "log_{10}" in COLOUR_LABEL      # mathtext
    legend = [t.get_text() for t in figure.legends[0].get_texts()]
    assert legend == ["contour 1%", "contour 7%", "outside its domain"]


# The us1976 atmosphere: tests/test_second_order_us1976.py.


def test_simulate_map_writes_the_second_order_map_through_its_mapper(monkeypatch):
    """``simulate --map`` (batch.run_map, the default grid): the second-order map's cells
    computed through parallel_map as a phase of its own, in order, its CSV, image and text
    (here 2 cells, the flat-Earth map left out; one job: parallel_map's worker processes are
    tested in test_progress, the report's build maps through them in conftest ``full``)."""
    from helpers import Recorder

    import glidecli.simulation.validity
    from glidecli.simulation import second_order as so
    from glidecli.simulation.batch import run_map

    corner = [(0.5, -5.0, 0.0), (1.0, -27.0, 1.0)]
    monkeypatch.setattr(glidecli.simulation.validity, "map_outputs",
                        lambda *args, **kwargs: ({}, "(flat-Earth map)\n"))
    monkeypatch.setattr(so, "coarse_cells", lambda: list(corner))
    recorder = Recorder()
    files, text = run_map(formats=("png",), dpi=30, jobs=1, progress=recorder)
    assert recorder.phases == [["second-order map", 2, 2]]
    assert sorted(files) == ["second-order-validity.csv", "second-order-validity.png"]
    rows = list(csv.reader(io.StringIO(files["second-order-validity.csv"].decode("utf-8"))))
    assert [tuple(map(float, r[:3])) for r in rows[1:]] == corner
    assert rows[1][8] == "1" and rows[2][8] == "0"        # inside, outside (see the map test)
    cells = [dict(speed_ratio=float(r[0]), gamma1_deg=float(r[1]), E=float(r[2]),
                  beta=float(r[3]), second_order=float(r[4]), spherical=float(r[5]),
                  rel_load=float(r[6]), rel_heat=float(r[7]), inside=r[8] == "1") for r in rows[1:]]
    assert files["second-order-validity.png"][:4] == b"\x89PNG"
    assert text.startswith("(flat-Earth map)\n") and so.map_text(cells).splitlines()[0] in text
