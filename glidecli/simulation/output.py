"""The outputs of ``glidecli simulate``: the time-history CSV, the summary rows (CSV, text,
markdown, JSON) and the image.  Values are converted back to the case file's units (heat flux
W/cm^2 or BTU/ft^2/s, heat load J/cm^2 or BTU/ft^2).  Empty field where a value does not
exist, never ``nan``; a relative difference beyond a factor of ten is printed as a ratio."""
from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from .. import NOTEBOOK_DPI, SIMULATE_DPI
from ..inputs import escape_control
from ..units import DEG
from ..writers import tables
from ..writers.csvfile import format_number

if TYPE_CHECKING:
    import numpy as np
    from matplotlib.typing import RcKeyType

MODEL_ORDER = ("flat", "spherical")
SUMMARY_HEADER = ("quantity", "unit", "closed_form", "flat", "spherical", "second_order")
GROUP_ROWS = ("C", "C_skip", "K_B", "K_L", "K_D", "E", "u1", "eta1", "pi1", "V1_over_circular")
W_M2_PER_BTU_FT2_S = 1055.05585262 / 0.09290304     # 1 BTU (IT) / (ft^2 s) in W/m^2


def heat_units(units):
    """(heat flux per W/m^2 tag, factor, heat load tag, factor) in the file's units."""
    if units.name == "SI":
        return "W_cm2", "W/cm^2", 1e4, "J/cm^2"
    return "BTU_ft2_s", "BTU/ft^2/s", W_M2_PER_BTU_FT2_S, "BTU/ft^2"


def history_header(units, heating=False):
    L, S, P = units.length_tag, units.speed_tag, units.pressure_tag
    head = ("model", "t_s", f"downrange_{L}", f"altitude_{L}", f"speed_{S}", "gamma_deg",
            "load_factor_g", "decel_g", f"q_{P}")
    return head + ((f"heat_flux_{heat_units(units)[0]}",) if heating else ())


def history_columns(case: Any, runs: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """The long-format time histories as columns, in the case file's units (rows by model,
    then t; the columns of :func:`history_header`): ``model`` an array of text, the others
    float arrays, NaN where a value does not exist.  The one source of the time-history CSV
    (:func:`history_csv`) and of the Python API's ``Simulation.history``.  An infinite value
    is a bug upstream and raises (the CSV cannot hold it)."""
    import numpy as np

    u = case.units
    heating = case.nose_radius is not None
    head = history_header(u, heating)
    models = [m for m in MODEL_ORDER if m in runs]
    parts: list[list[np.ndarray]] = []
    for model in models:
        r = runs[model]
        cols = [r.t, r.x / u.length, r.h / u.length, r.V / u.length, r.gamma / DEG, r.load,
                r.decel, r.q / u.pressure]
        if heating:
            cols.append(r.heat_flux / heat_units(u)[2])
        parts.append([np.asarray(c, dtype=float) for c in cols])
    columns = {head[0]: np.array([m for m, p in zip(models, parts) for _ in p[0]], dtype=str)}
    for j, name in enumerate(head[1:]):
        values = np.concatenate([p[j] for p in parts]) if parts else np.empty(0)
        if np.isinf(values).any():
            raise ValueError(f"an infinite value in the time history's {name}: refusing to "
                             "write it to a CSV")
        columns[name] = values
    return columns


def history_csv(case: Any, runs: Mapping[str, Any]) -> str:
    """The long-format time histories (rows by model, then t) as CSV text: the columns of
    :func:`history_columns`, each number as :func:`~glidecli.writers.csvfile.format_number`
    prints it (an empty field for NaN)."""
    columns = history_columns(case, runs)
    names = list(columns)
    lines = [",".join(names)]
    numbers = [columns[c].tolist() for c in names[1:]]
    for model, *row in zip(columns[names[0]].tolist(), *numbers):
        lines.append(model + "," + ",".join(format_number(v) for v in row))
    return "\n".join(lines) + "\n"


# summary row -> (the second-order value's key in SecondOrder.values, its scale's name)
SECOND_ORDER_ROWS = {
    "peak_load_factor_g": "peak_load", "altitude_at_peak_load_factor": "h_peak",
    "speed_at_peak_load_factor": "V_peak", "time_at_peak_load_factor_s": "t_peak",
    "peak_deceleration_g": "peak_decel", "altitude_at_peak_deceleration": "h_peak",
    "speed_at_peak_deceleration": "V_peak", "time_at_peak_deceleration_s": "t_peak",
    "peak_dynamic_pressure": "peak_q", "altitude_at_peak_dynamic_pressure": "h_peak",
    "time_at_peak_dynamic_pressure_s": "t_peak", "range_km": "range", "range_mi": "range",
    "flight_time_s": "time", "final_speed": "V_final", "final_altitude": "h_final",
    "peak_heat_flux": "heat_peak", "time_at_peak_heat_flux_s": "t_heat",
    "altitude_at_peak_heat_flux": "h_heat", "speed_at_peak_heat_flux": "V_heat",
    "heat_load": "heat_load"}


def _second_order_column(case, rows, so):
    """Each row extended by Chapman's second-order value (NaN where the theory has none), in
    the row's unit; then its domain verdict (its groups u1, Z1, sqrt(R/H) are in a note)."""
    from .second_order import second_order_value

    u = case.units
    _, _, flux, _ = heat_units(u)
    scales = {"h": u.length, "V": u.length, "range": u.range_length, "q": u.pressure,
              "flux": flux, "1": 1.0}
    out = []
    for r in rows:
        value, scale = second_order_value(so, SECOND_ORDER_ROWS.get(r[0]))
        out.append(r + (value / scales[scale],))
    nan = math.nan
    if so.evaluated:
        out.append(("second_order_in_domain", "1", nan, nan, nan,
                    nan if so.inside is None else float(so.inside)))
    return out


def summary_rows(case, runs, pred):
    """[(quantity, unit, closed_form, flat, spherical, second_order)] with NaN for a missing
    value (the second-order column: Chapman's theory, :mod:`.second_order`)."""
    from .second_order import attach

    u = case.units
    L = u.length
    nan = math.nan

    def sim(model, fn):
        value = fn(runs[model]) if model in runs else nan
        return nan if value is None else value

    def row(name, unit, closed, fn, scale=1.0):
        return (name, unit, closed / scale if closed == closed else nan,
                sim("flat", fn) / scale, sim("spherical", fn) / scale)

    def at_peak(what, quantity, closed, key, scale=1.0, unit=None):
        return row(f"{quantity}_at_peak_{what}", unit or "s", closed, lambda r: r.peak[key],
                   scale)

    pv = pred.values
    rows = []
    for what, name, unit, value, key in (
            ("load_factor", "peak_load_factor_g", "g", pv["peak_load"], "load"),
            ("deceleration", "peak_deceleration_g", "g", pv["peak_decel"], "decel")):
        rows += [row(name, unit, value, lambda r, k=key: r.peak[k]),
                 at_peak(what, "altitude", pv["h_peak"], "h", L, u.length_unit),
                 at_peak(what, "speed", pv["V_peak"], "V", L, u.speed_unit),
                 row(f"time_at_peak_{what}_s", "s", pv["t_peak"], lambda r: r.peak["t"])]
    rows += [
        row("peak_dynamic_pressure", u.unit("pressure"), pv["peak_q"], lambda r: r.peak["q"],
            u.pressure),
        at_peak("dynamic_pressure", "altitude", pv["h_peak"], "h", L, u.length_unit),
        row("time_at_peak_dynamic_pressure_s", "s", pv["t_peak"], lambda r: r.peak["t"]),
        row(u.range_name, u.range_unit, pv["range"], lambda r: r.end["x"], u.range_length),
        row("flight_time_s", "s", pv["time"], lambda r: r.end["t"]),
        row("final_speed", u.speed_unit, pv["V_final"], lambda r: r.end["V"], L),
        row("final_altitude", u.length_unit, nan, lambda r: r.end["h"], L),
    ]
    ae = pred.allen_eggers
    if case.nose_radius is not None:
        rows += _heating_rows(case, row)
    if ae:
        rows += [
            row("peak_deceleration_g_allen_eggers", "g", ae["peak_decel"],
                lambda r: r.peak["decel"]),
            row("altitude_at_peak_deceleration_allen_eggers", u.length_unit, ae["h_peak"],
                lambda r: r.peak["h"], L),
            row("speed_at_peak_deceleration_allen_eggers", u.speed_unit, ae["V_peak"],
                lambda r: r.peak["V"], L),
            row("final_speed_allen_eggers", u.speed_unit, ae["V_final"], lambda r: r.end["V"], L),
        ]
    if "heat_peak" in ae:
        rows += _allen_eggers_heating_rows(case, row, ae)
    for name in GROUP_ROWS:
        if name in pred.groups:
            rows.append((name, "1", pred.groups[name], nan, nan))
    for verdict in pred.domains:
        key = verdict.name.lower().replace("sec. ", "sec").replace(".", "_").replace("-", "_")
        value = nan if verdict.inside is None else float(verdict.inside)
        rows.append((f"{key}_in_domain", "1", value, nan, nan))
    return _second_order_column(case, rows, attach(case, pred))


def _heat(key):
    return lambda r: r.heat_peak[key] if r.heat_peak else math.nan


def _heating_rows(case, row):
    """The heating rows of the runs: peak heat flux (its time, altitude, speed), heat load;
    no closed form of the report has them (Allen and Eggers' peak has rows of its own)."""
    u = case.units
    _, flux_unit, factor, load_unit = heat_units(u)
    nan = math.nan
    return [
        row("peak_heat_flux", flux_unit, nan, _heat("flux"), factor),
        row("time_at_peak_heat_flux_s", "s", nan, _heat("t")),
        row("altitude_at_peak_heat_flux", u.length_unit, nan, _heat("h"), u.length),
        row("speed_at_peak_heat_flux", u.speed_unit, nan, _heat("V"), u.length),
        row("heat_load", load_unit, nan, lambda r: r.heat_load, factor),
    ]


def _allen_eggers_heating_rows(case, row, ae):
    """Allen and Eggers' heating peak (gravity-free straight path) in the closed-form column,
    beside the runs' peaks: named for it, as the deceleration rows are."""
    u = case.units
    factor = heat_units(u)[2]
    return [
        row("peak_heat_flux_allen_eggers", heat_units(u)[1], ae["heat_peak"], _heat("flux"),
            factor),
        row("altitude_at_peak_heat_flux_allen_eggers", u.length_unit, ae["h_heat"],
            _heat("h"), u.length),
        row("speed_at_peak_heat_flux_allen_eggers", u.speed_unit, ae["V_heat"], _heat("V"),
            u.length),
    ]


def relative(a, b):
    """a/b - 1, NaN when either is missing or b is 0."""
    if not (a == a and b == b) or b == 0:
        return math.nan
    return a / b - 1.0


def with_relatives(rows):
    """Each row extended by flat/closed - 1, spherical/closed - 1, spherical/flat - 1 and
    second_order/spherical - 1."""
    return [r + (relative(r[3], r[2]), relative(r[4], r[2]), relative(r[4], r[3]),
                 relative(r[5], r[4])) for r in rows]


REL_HEADER = ("flat_vs_closed", "spherical_vs_closed", "spherical_vs_flat",
              "second_order_vs_spherical")


def summary_csv(rows, relatives=False):
    """The summary rows as CSV (numbers %.12g, empty where missing); ``relatives``: with the
    three relative differences."""
    header = SUMMARY_HEADER + (REL_HEADER if relatives else ())
    rows = with_relatives(rows) if relatives else rows
    return tables.csv_text(header, [[r[0], r[1]] + [format_number(v) for v in r[2:]]
                                    for r in rows])


def _fmt(v, rel=False):
    """A value for the text table; a relative difference v = a/b - 1 as a percentage, or,
    beyond a factor of ten (a/b > 10 or < 0.1), as the ratio a/b ("x4.7e+03", "<1e-6")."""
    if v != v:
        return ""
    if not rel:
        return f"{v:.6g}"
    ratio = v + 1.0
    if 0.1 <= ratio <= 10.0:
        return f"{100 * v:+.2f}%"
    if 0.0 <= ratio < 1e-6:
        return "<1e-6"
    return f"x{ratio:.2g}"


def summary_text(case, runs, pred, rows, fmt="text", width=None):
    """The stdout summary: 'text' (aligned table + notes), 'markdown', 'csv' or 'json'.
    ``width``: the text's lines fit a terminal that wide (a table too wide for it is a block
    of lines per quantity, :func:`_stacked`; every line wrapped at spaces); None: whole
    lines."""
    notes = notes_for(case, runs, pred)
    if fmt == "csv":
        return summary_csv(rows, relatives=True)
    full = with_relatives(rows)
    if fmt == "json":
        keys = SUMMARY_HEADER + REL_HEADER
        out = {"case": case.name, "units": case.units.name, "closed_form_section": pred.section,
               "rows": [{k: (v if not isinstance(v, float) or v == v else None)
                         for k, v in zip(keys, r)} for r in full],
               "stop": {m: r.stop_reason for m, r in runs.items()}, "notes": notes}
        return json.dumps(out, indent=2) + "\n"
    head = SUMMARY_HEADER + ("flat/closed-1", "sph/closed-1", "sph/flat-1", "2nd/sph-1")
    cells = [[r[0], r[1]] + [_fmt(v) for v in r[2:6]] + [_fmt(v, True) for v in r[6:]]
             for r in full]
    section = f"Sec. {pred.section}" if pred.section else "none"
    name = escape_control(case.name)             # the user's text on a terminal: escaped
    if fmt == "markdown":
        return (f"### {name}: closed form {section}\n\n" + tables.markdown(head, cells)
                + "\n" + "".join(f"- {n}\n" for n in notes))
    table = tables.text(head, cells, "ll" + "r" * (len(head) - 2))
    if width is not None and max(map(len, table.splitlines())) > width:
        table = _stacked(head, cells, width)
    return tables.reflow(f"{name} ({case.units.name} units); closed form: {section}\n"
                         + table + "".join(f"note: {n}\n" for n in notes), width)


def _stacked(head, cells, width):
    """The summary table on a terminal narrower than its columns: each quantity a line of its
    own (``name [unit]``), then its cells as ``column value`` pairs, each pair whole."""
    from ..writers import tables

    out = []
    for name, unit, *values in cells:
        out.append(f"{name} [{unit}]" if unit else name)
        out += tables.packed([f"{h} {v}" for h, v in zip(head[2:], values) if v], width)
    return "\n".join(out) + "\n"


def notes_for(case, runs, pred):
    notes = [f"{m}: {r.stop_reason} at t = {r.end['t']:.6g} s" for m, r in runs.items()]
    for r in runs.values():
        notes += [n for n in r.notes if "time limit" not in n and "skipped out" not in n]
    notes += pred.notes
    notes += [d.sentence() for d in pred.domains]
    notes += _heat_load_notes(case, runs)
    from .second_order import attach, sentence

    so = attach(case, pred)
    notes += so.notes + ([sentence(so)] if so.evaluated else [])
    return notes


def _heat_load_notes(case, runs):
    """A run that skipped out integrated its heat load only to the skip-out: said beside the
    comparison with a run that landed."""
    if case.nose_radius is None:
        return []
    skipped = [m for m in MODEL_ORDER if m in runs and runs[m].terminated_by == "ceiling"]
    if not skipped:
        return []
    where = {"ground": "the stop altitude", "slow": "the stop speed", None: "the time limit"}
    landed = [m for m in MODEL_ORDER if m in runs and m not in skipped]
    ends = "; ".join(f"the {m} run's at its skip-out (t = {runs[m].end['t']:.6g} s)"
                     for m in skipped)
    text = f"heat_load: {ends}: the heat of a later entry is not in it"
    if landed:
        text += "; " + "; ".join(
            f"the {m} run's at {where.get(runs[m].terminated_by, 'its end')} "
            f"(t = {runs[m].end['t']:.6g} s)" for m in landed)
        text += (": the relative differences compare the skipping phase's heat load with a "
                 "whole flight's")
    return [text]


CLOSED_FORM_LABELS = {"5.3": "closed-form peak load (Sec. 5.3, straight path)",
                      "5.4": "closed-form peak load (Sec. 5.4, Eq. 98)",
                      "5.1": "closed-form load (Sec. 5.1, equilibrium glide)",
                      "4.2": "closed form (Sec. 4.2)", "4.3": "closed form (Sec. 4.3)"}
PEAK_LABELS = {"maximum": "peak", "entry": "largest (at the entry)",
               "stop": "largest (at the stop)"}
# Layout (inches).  The legend is the figure's, under the panels, outside every axes: it never
# covers a curve or a mark, whatever the paths do (tests/test_simulate_pictures.py).  Fixed
# margins, as the report's figures have (writers.plot), not tight_layout().
PANEL_WIDTH, PANEL_HEIGHT = 4.0, 4.2        # the figure of 3 or 4 panels without its legend
TOP_ROOM, LABEL_ROOM = 0.67, 0.5            # the titles above the axes, tick and axis labels below
LEGEND_ROW, LEGEND_PAD = 0.16, 0.14         # a legend row at 6.5 pt, the frame and the edge
LEGEND_FONT = 6.5


def _legend_rows(heating):
    """Rows of the legend: five entries at most in one row for 3 panels (two curves, two peaks,
    the closed form), eight in two for 4 (with the heat-flux peaks and Allen-Eggers')."""
    return 2 if heating else 1


def _altitude_scale(units):
    """(factor from SI, label) of the plotted altitude: km, or thousands of feet."""
    return (1e3, "km") if units.name == "SI" else (1e3 * units.length, "1,000 ft")


def _math(text):
    """The project's plain notation typeset, as the report's texts are (writers.notation:
    ``gamma1`` -> $\\gamma_{1}$, ``kg/m^2`` -> $\\mathrm{kg}/\\mathrm{m}^{2}$)."""
    from ..writers.notation import mathtext

    return mathtext(text)


def _title(case):
    """The case in one line, as the figures write a value: ``<symbol> = <value> <unit>``, the
    symbols and units with a power typeset, the numbers as every drawn number (results.
    display_number: grouped thousands, a true minus); the altitude in the case file's unit
    (ft) or in km; the case's name (the user's text) as it is, only its dollar signs escaped."""
    from ..results import display_number as num

    u = case.units
    name = case.name.replace("$", r"\$")
    h1 = (f"{num(case.h1 / 1e3, 4)} km" if u.name == "SI"      # every foot up to 9,999,999
          else f"{num(case.h1 / u.length, 7)} {u.length_unit}")
    return (f"{name}:  {_math('m/(C_D S)')} = {num(case.beta / u.areal_mass, 4)} "
            f"{_math(u.unit('areal_mass'))}, {_math('L/D')} = {num(case.E, 3)};  entry "
            f"{_math('V1')} = {num(case.V1 / u.length, 6)} {u.speed_unit}, "
            f"{_math('gamma1')} = {num(math.degrees(case.gamma1), 3)}\u00b0, "
            f"{_math('h1')} = {h1}")


def render_image(case, runs, pred, fmt="png", dpi=SIMULATE_DPI):
    """The figure of :func:`draw_simulation` as bytes (Agg, matplotlib.figure.Figure, no
    pyplot state; no timestamps or version metadata: the same case gives the same bytes)."""
    from ..writers.plot import image_bytes, rc_style

    with rc_style(SIMULATE_RC):
        fig = simulation_figure(case, runs, pred, dpi)
        return image_bytes(fig, fmt, dpi)


SIMULATE_RC: dict[RcKeyType, Any] = {"svg.hashsalt": "glidecli-simulate", "font.size": 8,
                                     "path.simplify": False}


def simulation_figure(case, runs, pred, dpi=NOTEBOOK_DPI):
    """The simulate figure drawn (:func:`new_simulation_figure`, :func:`draw_simulation`):
    the Figure that :func:`render_image` saves (call it inside ``SIMULATE_RC``)."""
    fig = new_simulation_figure(case, dpi)
    draw_simulation(fig, case, runs, pred)
    return fig


def new_simulation_figure(case, dpi=NOTEBOOK_DPI):
    """A Figure (on its own Agg canvas, no pyplot) of the simulate figure's size: one panel
    more with a nose radius, and room under the panels for the legend's rows.  A notebook
    shows it (a ShownFigure: ``_repr_png_``)."""
    from ..writers.plot import new_figure

    heating = case.nose_radius is not None
    panels = 4 if heating else 3
    legend = LEGEND_ROW * _legend_rows(heating) + LEGEND_PAD
    return new_figure(dpi, (PANEL_WIDTH * panels, PANEL_HEIGHT + legend), shown=True)


def draw_simulation(fig, case, runs, pred):
    """Draw into ``fig``: altitude against downrange, altitude against speed, load factor
    against time, and heat flux against time when the case has a nose radius; one legend for
    all the panels, under them."""
    u = case.units
    rl = u.range_length
    A, alt_unit = _altitude_scale(u)
    heating = case.nose_radius is not None
    axes = fig.subplots(1, 4 if heating else 3)
    style = {"flat": dict(color="C0", ls="-", lw=1.2),
             "spherical": dict(color="C3", ls="--", lw=1.2)}
    entries = _Entries()
    for model in MODEL_ORDER:
        if model not in runs:
            continue
        r, st = runs[model], style[model]
        curve = f"{model} Earth"
        entries.add(0, curve, axes[0].plot(r.x / rl, r.h / A, label=curve, **st))
        entries.add(0, curve, axes[1].plot(r.V / u.length, r.h / A, label=curve, **st))
        entries.add(0, curve, axes[2].plot(r.t, r.load, label=curve, **st))
        label = f"{model}: {PEAK_LABELS[r.peak_kind]} load factor"
        entries.add(1, label, axes[2].plot([r.peak["t"]], [r.peak["load"]], "o", ms=3.5,
                                           color=st["color"], label=label))
        if heating:
            scale = heat_units(u)[2]
            entries.add(0, curve, axes[3].plot(r.t, r.heat_flux / scale, label=curve, **st))
            if r.heat_peak:
                label = f"{model}: {PEAK_LABELS[r.heat_peak['kind']]} heat flux"
                entries.add(2, label, axes[3].plot(
                    [r.heat_peak["t"]], [r.heat_peak["flux"] / scale], "o", ms=3.5,
                    color=st["color"], label=label))
    _second_order_curve(axes, case, pred, A, rl, entries)
    _closed_form_marks(axes, case, pred, A, rl, entries)
    _label_panels(axes, case, alt_unit, heating)
    fig.suptitle(_title(case), y=1.0 - 0.06 / fig.get_figheight(), va="top")
    _place(fig, entries, _legend_rows(heating))
    return axes


class _Entries:
    """The legend's entries, one per label (a label drawn on several panels is one entry; where
    it is drawn in two styles, an x and a line, the entry shows both), in groups: the curves,
    the load-factor peaks, the heat-flux peaks, the closed form's marks."""

    def __init__(self):
        self.handles: dict[str, tuple[int, list]] = {}

    def add(self, group, label, artists):
        artist = artists[0] if isinstance(artists, list) else artists
        _, handles = self.handles.setdefault(label, (group, []))
        look = (artist.get_marker(), artist.get_linestyle())
        if all((h.get_marker(), h.get_linestyle()) != look for h in handles):
            handles.append(artist)

    def legend_entries(self):
        order = sorted(self.handles, key=lambda label: self.handles[label][0])   # stable
        return ([self.handles[k][1][0] if len(self.handles[k][1]) == 1
                 else tuple(self.handles[k][1]) for k in order], order)


def _place(fig, entries, rows):
    """The panels between the titles and the legend, the legend under them, centred: as many
    columns as the entries need for ``rows`` rows (fixed margins in inches, whatever the
    figure's size)."""
    from matplotlib.legend_handler import HandlerTuple

    handles, labels = entries.legend_entries()
    height = fig.get_figheight()
    legend = LEGEND_ROW * rows + LEGEND_PAD
    fig.subplots_adjust(left=0.05, right=0.99, top=1.0 - TOP_ROOM / height,
                        bottom=(legend + LABEL_ROOM) / height, wspace=0.3)
    if handles:
        fig.legend(handles, labels, loc="lower center", bbox_to_anchor=(0.5, 0.04 / height),
                   ncols=-(-len(handles) // rows), frameon=True, fontsize=LEGEND_FONT,
                   handler_map={tuple: HandlerTuple(ndivide=None)})


SECOND_ORDER_LABEL = "second order (Chapman)"
SECOND_ORDER_STYLE = dict(color="C2", ls="-.", lw=1.0)


def _second_order_curve(axes, case, pred, A, rl, entries):
    """Chapman's second-order solution (:mod:`.second_order`) as a dash-dotted curve on every
    panel, where the theory was evaluated; its largest load marked with a + (one legend entry
    for both)."""
    from .second_order import attach

    so = attach(case, pred)
    c = so.curve(case)
    if not so.evaluated or not c:
        return
    u, st = case.units, SECOND_ORDER_STYLE
    label = SECOND_ORDER_LABEL
    entries.add(0, label, axes[0].plot(c["x"] / rl, c["h"] / A, label=label, **st))
    entries.add(0, label, axes[1].plot(c["V"] / u.length, c["h"] / A, label=label, **st))
    entries.add(0, label, axes[2].plot(c["t"], c["load"], label=label, **st))
    entries.add(0, label, axes[2].plot([so.values["t_peak"]], [so.values["peak_load"]], "+",
                                       ms=6, color=st["color"], label=label))
    if len(axes) > 3 and case.nose_radius is not None:
        entries.add(0, label, axes[3].plot(c["t"], c["flux"] / heat_units(u)[2], label=label,
                                           **st))


def _closed_form_marks(axes, case, pred, A, rl, entries):
    """The closed form's peak as an x on each panel where it has a place (a horizontal line
    where it has a value but no time), its legend naming what it is."""
    pv = pred.values
    label = CLOSED_FORM_LABELS.get(pred.section)
    if label is None:
        return
    u = case.units
    if pv["h_peak"] == pv["h_peak"] and pv["x_peak"] == pv["x_peak"]:
        entries.add(3, label, axes[0].plot([pv["x_peak"] / rl], [pv["h_peak"] / A], "kx", ms=7,
                                           label=label))
    if pv["h_peak"] == pv["h_peak"]:
        entries.add(3, label, axes[1].plot([pv["V_peak"] / u.length], [pv["h_peak"] / A], "kx",
                                           ms=7, label=label))
    if pv["peak_load"] == pv["peak_load"]:
        if pv["t_peak"] == pv["t_peak"]:
            entries.add(3, label, axes[2].plot([pv["t_peak"]], [pv["peak_load"]], "kx", ms=7,
                                               label=label))
        else:
            entries.add(3, label, axes[2].axhline(pv["peak_load"], color="k", lw=0.8, ls=":",
                                                  label=label))
    ae = pred.allen_eggers
    if len(axes) > 3 and ae.get("heat_peak") == ae.get("heat_peak") and "heat_peak" in ae:
        label = "Allen-Eggers heating peak"
        entries.add(3, label, axes[3].axhline(ae["heat_peak"] / heat_units(u)[2], color="k",
                                              lw=0.8, ls=":", label=label))


def _label_panels(axes, case, alt_unit, heating):
    """Axis labels and panel titles (the symbols and the units with a power typeset, as the
    title's), a grid, and the tick labels' thousands grouped as on the report's figures."""
    from ..results import display_number
    from ..writers.plot import group_thousands

    u = case.units
    st = u.speed_unit
    labels = [(f"downrange [{u.range_unit}]", f"altitude [{alt_unit}]",
               "altitude against downrange"),
              (f"speed [{st}]", f"altitude [{alt_unit}]", "altitude against speed"),
              ("t [s]", f"load factor: aerodynamic force / {_math('m g0')} [g]",
               "load factor against time")]
    if heating:
        labels.append(("t [s]", f"stagnation heat flux [{_math(heat_units(u)[1])}]",
                       f"heat flux against time ({_math('R_n')} = "
                       f"{display_number(case.nose_radius / u.length, 4)} {u.length_unit})"))
    for ax, (x, y, title) in zip(axes, labels):
        ax.set_title(title)
        ax.set_xlabel(x)
        ax.set_ylabel(y)
        ax.grid(True, lw=0.4, alpha=0.5)
        group_thousands(ax.xaxis, ax.yaxis)
