"""The flat-Earth validity map: how far the report's flat-Earth closed forms are from the full
equations over a spherical Earth, over entry speed (fraction of circular speed) and angle.

Reference vehicles (stated in docs/SIMULATE.md), SI, exponential atmosphere rho0 = 1.225 kg/m^3,
H = 7200 m, R = 6371 km, g0 = 9.80665 m/s^2, entry at 120 km:

- re-entry: zero lift, m/(C_D S) = 1000 kg/m^2; the quantity is the peak deceleration, the
  report's Sec. 5.3 (Eq. 74, via :func:`.closed_form.predict`) against the spherical model;
- skip: L/D = 1.5, m/(C_D S) = 400 kg/m^2; the quantity is the range of the skipping phase,
  Sec. 5.4 Eq. (93) against the spherical model flown until it climbs back through the entry
  altitude.  Where the closed form has no skip (the path would not clear the ground) or the
  spherical vehicle does not skip out, the cell is empty and ``status`` says why.

Long-format CSV ``flat-earth-validity.csv``: quantity, speed_ratio (V1 / sqrt(g0 (R + h1))),
gamma1_deg, V1_m_s, closed_form, spherical, flat, rel_closed_vs_spherical (closed/spherical -
1), rel_flat_vs_spherical (the flat full equations, for reference), status.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import SIMULATE_DPI
from ..writers import tables
from ..writers.csvfile import format_number

SPEED_RATIOS = tuple(np.round(np.linspace(0.3, 1.0, 8), 6))
ANGLES_DEG = (-1.0, -2.0, -3.0, -5.0, -8.0, -12.0, -18.0, -27.0, -40.0, -60.0)
ENTRY_ALTITUDE_M = 120000.0
REENTRY_BETA, SKIP_BETA, SKIP_E = 1000.0, 400.0, 1.5
HEADER = ("quantity", "speed_ratio", "gamma1_deg", "V1_m_s", "closed_form", "spherical", "flat",
          "rel_closed_vs_spherical", "rel_flat_vs_spherical", "status")
QUANTITIES = ("reentry_peak_deceleration_g", "skip_range_km")


def _case_text(V1, gamma_deg, beta, E):
    return (f"atmosphere: {{model: exponential, rho0: 1.225, scale_height: 7200}}\n"
            f"vehicle: {{ballistic_coefficient: {beta!r}, lift_to_drag: {E!r}}}\n"
            f"entry: {{altitude: {ENTRY_ALTITUDE_M!r}, speed: {V1!r}, "
            f"flight_path_angle_deg: {gamma_deg!r}}}\n"
            f"stop: {{altitude: 0, time: 10800}}\n")


def circular_speed(h=ENTRY_ALTITUDE_M, R=6371000.0, g0=9.80665):
    """sqrt(g0 R^2 / r) [m/s] at altitude h, the speed of a circular orbit there."""
    return math.sqrt(g0 * R * R / (R + h))


def _cell(args):
    """Both quantities at one (speed ratio, angle): a list of two row tuples."""
    from ..motion.integrate import IntegrationError
    from .case import parse_case
    from .closed_form import predict
    from .run import run_model

    ratio, gamma_deg = args
    V1 = ratio * circular_speed()
    rows = []
    case = parse_case(_case_text(V1, gamma_deg, REENTRY_BETA, 0.0), "<validity map>")
    closed = predict(case).values["peak_decel"]
    try:
        sph = run_model(case, "spherical", samples=2, profile="validation").peak["decel"]
        flat = run_model(case, "flat", samples=2, profile="validation").peak["decel"]
        status = "ok"
    except IntegrationError as err:
        sph = flat = math.nan
        status = f"integration failed: {err.reason}"
    rows.append(("reentry_peak_deceleration_g", ratio, gamma_deg, V1, closed, sph, flat, status))

    case = parse_case(_case_text(V1, gamma_deg, SKIP_BETA, SKIP_E), "<validity map>")
    pred = predict(case)
    closed = pred.values["range"] / 1000.0 if pred.section == "5.4" else math.nan
    sph = flat = math.nan
    status = "ok"
    if pred.section != "5.4":
        status = "no Sec. 5.4 closed form (the skip path would not clear the ground)"
    else:
        try:
            rs = run_model(case, "spherical", samples=2, profile="validation")
            rf = run_model(case, "flat", samples=2, profile="validation")
            if rs.terminated_by == "ceiling":
                sph = rs.end["x"] / 1000.0
            else:
                status = "the spherical vehicle does not skip out"
            if rf.terminated_by == "ceiling":
                flat = rf.end["x"] / 1000.0
        except IntegrationError as err:
            status = f"integration failed: {err.reason}"
    rows.append(("skip_range_km", ratio, gamma_deg, V1, closed, sph, flat, status))
    return rows


def validity_map(speed_ratios=SPEED_RATIOS, angles_deg=ANGLES_DEG, jobs=1, mapper=None):
    """The validity table: a list of rows (HEADER order, NaN where no value), by quantity,
    then angle, then speed ratio.  ``mapper(function, cells)`` -> results in order replaces
    the process pool (the report passes its forked workers)."""
    cells = [(float(r), float(g)) for g in angles_deg for r in speed_ratios]
    if mapper is not None:
        results = list(mapper(_cell, cells))
    elif jobs > 1:
        import multiprocessing

        with multiprocessing.get_context("spawn").Pool(jobs) as pool:
            results = pool.map(_cell, cells)
    else:
        results = [_cell(c) for c in cells]
    table = []
    for q in QUANTITIES:
        for rows in results:
            for row in rows:
                if row[0] == q:
                    name, ratio, g, V1, closed, sph, flat, status = row
                    rel = closed / sph - 1 if sph == sph and closed == closed else math.nan
                    relf = flat / sph - 1 if sph == sph and flat == flat else math.nan
                    table.append((name, ratio, g, V1, closed, sph, flat, rel, relf, status))
    return table


def table_csv(table):
    """``flat-earth-validity.csv``: the table in :data:`HEADER` order, numbers %.12g, empty
    where there is no value."""
    return tables.csv_text(HEADER, [[row[0]] + [format_number(v) for v in row[1:9]] + [row[9]]
                                    for row in table])


def boundaries(table, quantity, tol):
    """{gamma1_deg: the speed ratios whose |rel_closed_vs_spherical| <= tol}."""
    out: dict[float, list[float]] = {}
    for row in table:
        if row[0] == quantity:
            out.setdefault(row[2], [])
            if row[7] == row[7] and abs(row[7]) <= tol:
                out[row[2]].append(row[1])
    return out


def map_text(table):
    """A readable matrix of the relative errors (percent), one block per quantity: a row per
    entry angle, a column (8 characters at least) per speed ratio, blank where no value."""
    lines = []
    ratios = sorted({r[1] for r in table})
    head = ["gamma1_deg"] + [f"{r:.3g}" for r in ratios]
    for q in QUANTITIES:
        rows = []
        for g in sorted({r[2] for r in table}, reverse=True):
            cells = {r[1]: r[7] for r in table if r[0] == q and r[2] == g}
            rows.append([f"{g:g}"] + [f"{100 * cells[r]:.2f}" if cells.get(r) == cells.get(r)
                                      else "" for r in ratios])
        # blank cells at the end of a line keep their place: no stripping
        block = tables.text(head, rows, "r" * len(head), gap=" ",
                            min_widths=[10] + [8] * len(ratios), strip=False).splitlines()
        lines.append(f"{q}: closed form / spherical full equations - 1 [%]")
        lines.append(block[0] + "   (V1/V_circ)")
        lines += block[1:]
        lines.append("")
    return "\n".join(lines)


TITLES = {"reentry_peak_deceleration_g": "Sec. 5.3 peak deceleration",
          "skip_range_km": "Sec. 5.4 skip range"}
TOLERANCES = (0.01, 0.10)


ANGLE_TICKS = (1, 5, 10, 20, 40, 60)      # degrees, on the log axis of |entry angle|


def _degree_axis(ax, angles):
    """The log axis of |entry angle| labelled in degrees (1, 5, 10, ... 60), not in powers of
    ten."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

    ax.set_yscale("log")
    low, high = min(angles), max(angles)
    ticks = [t for t in ANGLE_TICKS if low / 1.5 <= t <= high * 1.5] or sorted(angles)
    ax.yaxis.set_major_locator(FixedLocator(ticks))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_locator(NullLocator())


# The colour bar: what a cell's colour is (mathtext); the contours' colours (1%, 10%)
COLOUR_LABEL = r"$\log_{10}\,|\mathrm{closed}/\mathrm{spherical} - 1|$"
CONTOUR_COLOURS = ("k", "r")


def draw_map(figure, table):
    """Draw the two panels of the map (log10 |relative error|, 1% and 10% contours) into a
    matplotlib Figure or SubFigure."""
    ratios = sorted({r[1] for r in table})
    angles = sorted({-r[2] for r in table})
    axes = figure.subplots(1, 2)
    for ax, q in zip(axes, QUANTITIES):
        Z = np.full((len(angles), len(ratios)), np.nan)
        for r in table:
            if r[0] == q and r[7] == r[7]:
                Z[angles.index(-r[2]), ratios.index(r[1])] = math.log10(max(abs(r[7]), 1e-6))
        mesh = ax.pcolormesh(ratios, angles, np.ma.masked_invalid(Z), shading="nearest",
                             vmin=-4, vmax=1, cmap="viridis")
        if np.sum(np.isfinite(Z)) >= 4 and len(ratios) > 1 and len(angles) > 1:
            from matplotlib import patheffects

            halo = [patheffects.withStroke(linewidth=3.0, foreground="w")]
            ax.contour(ratios, angles, np.ma.masked_invalid(Z), levels=[-2, -1],
                       colors=CONTOUR_COLOURS, linewidths=1.2, linestyles=["solid", "dashed"]
                       ).set(path_effects=halo)     # black and red on white: seen on any cell
        _degree_axis(ax, angles)
        ax.set_xlabel("entry speed / circular speed")
        ax.set_ylabel("|entry angle| [deg]")
        ax.set_title(TITLES[q] + " against the spherical model\n(contours: 1% black, 10% red "
                     "dashed; blank: no value)", fontsize="medium")
        figure.colorbar(mesh, ax=ax).set_label(COLOUR_LABEL)
    figure.subplots_adjust(left=0.07, right=0.98, bottom=0.12, top=0.88, wspace=0.25)
    return axes


def render_map(table, fmt="png", dpi=SIMULATE_DPI):
    """Two panels of log10 |relative error| with the 1% and 10% contours (deterministic bytes)."""
    from ..writers.plot import image_bytes, new_figure, rc_style

    with rc_style({"svg.hashsalt": "glidecli-validity", "font.size": 8}):
        fig = new_figure(dpi, (10.0, 4.2))
        draw_map(fig, table)
        return image_bytes(fig, fmt, dpi)


def _spans(values, grid):
    """Grid values as runs of neighbours on ``grid``: "0.6-1", "1" (sorted)."""
    index = sorted(grid.index(v) for v in values)
    runs, start = [], None
    for k, i in enumerate(index):
        start = i if start is None else start
        if k + 1 == len(index) or index[k + 1] != i + 1:
            runs.append(f"{grid[start]:g}" if start == i else f"{grid[start]:g}-{grid[i]:g}")
            start = None
    return ", ".join(runs)


def statements(table, tolerances=TOLERANCES):
    """The map in sentences, computed from the table: for each quantity and each tolerance,
    how many cells have the closed form within it of the spherical full equations, and where
    (by |entry angle|, the runs of speed ratios V1/V_circ)."""
    ratios = sorted({r[1] for r in table})
    out = []
    for q in QUANTITIES:
        rows = [r for r in table if r[0] == q]
        valued = [r for r in rows if r[7] == r[7]]
        for tol in tolerances:
            good = boundaries(rows, q, tol)
            where = [f"{abs(g):g} deg at {_spans(good[g], ratios)}"
                     for g in sorted(good, key=abs) if good[g]]
            count = sum(len(v) for v in good.values())
            text = (f"{TITLES[q]}: within {100 * tol:g}% of the full equations over a "
                    f"spherical Earth in {count} of {len(valued)} cells")
            text += (": |gamma1| = " + "; ".join(where) + " (V1/V_circ)") if where else ""
            out.append(text + ".")
        empty = len(rows) - len(valued)
        if empty:
            out.append(f"{TITLES[q]}: {empty} of {len(rows)} cells have no value (no closed "
                       "form, or the spherical vehicle does not skip out).")
    return out


@dataclass
class ValidityMap:
    """The map as the report shows it: its table, CSV text, PNG image and sentences."""
    table: list[tuple[Any, ...]]        # rows in HEADER order
    csv: str
    png: bytes
    statements: list[str]


def validity_report(jobs=1, dpi=SIMULATE_DPI, mapper=None, **grid):
    """The :class:`ValidityMap` of the default (coarse) grid, or of ``grid``."""
    table = validity_map(jobs=jobs, mapper=mapper, **grid)
    return ValidityMap(table, table_csv(table), render_map(table, "png", dpi), statements(table))


def map_outputs(out_dir, formats=("png",), jobs=1, summary="text", dpi=SIMULATE_DPI, mapper=None,
                **grid):
    """({path: data}, stdout text) of the validity map: its CSV and one image per format."""
    import json
    import os

    table = validity_map(jobs=jobs, mapper=mapper, **grid)
    base = os.path.join(out_dir, "flat-earth-validity")
    outputs = {f"{base}.csv": table_csv(table)}
    for fmt in formats:
        outputs[f"{base}.{fmt}"] = render_map(table, fmt, dpi)
    if summary == "csv":
        text = outputs[f"{base}.csv"]
    elif summary == "json":
        text = json.dumps([dict(zip(HEADER, (None if isinstance(v, float) and v != v else v
                                             for v in row))) for row in table], indent=1) + "\n"
    else:
        text = map_text(table)
    return outputs, text
