"""The figure of ``glidecli montecarlo`` (``CASE-mc.png``): histograms of the peak load
factor, the peak heat flux and the range per model; the entry angle against the peak load
factor with the limit drawn; the closed form's peak load and range over the spherical
integration's, sample by sample; the probabilities (with a sweep: each point's probability of
being captured within the limits, the corridor under dispersions).  Agg, no pyplot state, no
metadata (the same run gives the same bytes)."""
from __future__ import annotations

import math
from typing import Any

from .. import NOTEBOOK_DPI, SIMULATE_DPI

COLOURS = {"flat": "tab:blue", "spherical": "tab:red", "closed_form": "tab:green"}
LABELS = {"flat": "flat Earth", "spherical": "spherical Earth", "closed_form": "closed form"}
BINS = 30


def _finite(values):
    """The finite values of a float array, in their order (a new array)."""
    import numpy as np

    return values[np.isfinite(values)]


# The panels take the run's kept columns as float arrays (8 bytes a value: a figure of a
# million samples holds no list of them)
def _histogram(ax, outcome, column, title, unit):
    data = {m: _finite(outcome.collected.column(m, column)) for m in outcome.models}
    if not any(len(values) for values in data.values()):
        ax.text(0.5, 0.5, "no values (no heating: vehicle.nose_radius)" if "heat" in column
                else "no values", ha="center", va="center", transform=ax.transAxes)
    else:
        lo = min(float(values.min()) for values in data.values() if len(values))
        hi = max(float(values.max()) for values in data.values() if len(values))
        if hi == lo:
            lo, hi = lo - 0.5 * (abs(lo) or 1.0), hi + 0.5 * (abs(hi) or 1.0)
        for model, values in data.items():
            if len(values):
                ax.hist(values, bins=BINS, range=(lo, hi), histtype="step", linewidth=1.2,
                        color=COLOURS[model], label=f"{LABELS[model]} ({len(values)})")
        ax.legend(fontsize=6.5, loc="best")
    from ..writers.notation import mathtext

    ax.set_title(title)
    ax.set_xlabel(mathtext(unit))         # W/cm^2 typeset as the simulate figure's units
    ax.set_ylabel("samples")


def _scatter(ax, outcome):
    import numpy as np

    c = outcome.collected
    angles = (np.frombuffer(c.angle, dtype=float) if c.angle is not None
              else np.full(outcome.samples, math.degrees(outcome.case.gamma1)))
    for model in outcome.models:
        loads = c.column(model, "peak_load_factor_g")
        skipped = c.skipped_out(model) == 1.0
        ax.scatter(angles[~skipped], loads[~skipped], s=6, color=COLOURS[model],
                   label=LABELS[model], alpha=0.6, linewidths=0)
        if skipped.any():
            ax.scatter(angles[skipped], loads[skipped], s=10, marker="x",
                       color=COLOURS[model], label=f"{LABELS[model]}: skipped out",
                       linewidths=0.8)
    if outcome.max_load is not None:
        ax.axhline(outcome.max_load, color="k", linestyle="--", linewidth=1.0,
                   label=f"load limit {outcome.max_load:g} g")
    ax.set_title("entry angle against peak load factor")
    ax.set_xlabel("entry flight-path angle [deg]")
    ax.set_ylabel("peak load factor [g]")
    # under the axes, outside them: the legend never covers a point
    ax.legend(fontsize=6.0, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3,
              frameon=False)


def _ratios(ax, outcome):
    range_column = outcome.case.units.range_name
    shown = False
    if "spherical" in outcome.case.models:
        for column, label, colour in (("peak_load_factor_g", "peak load factor", "tab:purple"),
                                      (range_column, "range", "tab:orange")):
            closed = outcome.collected.column("closed_form", column)
            sph = outcome.collected.column("spherical", column)
            both = (sph == sph) & (closed == closed) & (sph != 0)
            ratios = _finite(closed[both] / sph[both])
            if len(ratios):
                ax.hist(ratios, bins=BINS, histtype="step", linewidth=1.2, color=colour,
                        label=f"{label} ({len(ratios)})")
                shown = True
    if shown:
        ax.axvline(1.0, color="k", linewidth=0.8)
        ax.legend(fontsize=6.5, loc="best")
    else:
        ax.text(0.5, 0.5, "no closed form or no spherical run", ha="center", va="center",
                transform=ax.transAxes)
    ax.set_title("closed form / spherical integration")
    ax.set_xlabel("ratio")
    ax.set_ylabel("samples")


def _probabilities(ax, outcome):
    from .montecarlo import probabilities

    ax.axis("off")
    lines = [f"{outcome.samples} samples, seed {outcome.seed}", ""]
    for model, event, limit, k, n, p, low, high in probabilities(outcome):
        what = event.replace("_", " ") + (f" ({limit:g})" if limit != "" else "")
        lines.append(f"{LABELS[model]}: {what}")
        lines.append(f"    {k}/{n} = {p:.4f}  [{low:.4f}, {high:.4f}]")
    ax.text(0.0, 1.0, "\n".join(lines), va="top", ha="left", family="monospace", fontsize=6.5,
            transform=ax.transAxes)
    ax.set_title("probabilities (95% Wilson)")


def _sweep(ax, outcome):
    """With a sweep: each point's probability of "all" (captured within the limits; without
    limits, captured) per integrated model, with its 95% Wilson band."""
    from .montecarlo import sweep_rows

    rows = sweep_rows(outcome)
    event = "all" if any(r[2] == "all" for r in rows) else "captured"
    for model in outcome.case.models:
        mine = [r for r in rows if r[1] == model and r[2] == event]
        x = [float(r[0]) for r in mine]
        ax.fill_between(x, [r[7] for r in mine], [r[8] for r in mine], color=COLOURS[model],
                        alpha=0.2, linewidth=0)
        ax.plot(x, [r[6] for r in mine], color=COLOURS[model], marker=".", label=LABELS[model])
    ax.set_ylim(-0.03, 1.03)
    ax.set_xlabel(outcome.plan.sweep.key)
    ax.set_ylabel("probability")
    ax.set_title("captured within the limits (95% Wilson)" if event == "all" else
                 "captured (95% Wilson)")
    ax.legend(fontsize=6.5, loc="best")


def figure(outcome: Any, dpi: int = NOTEBOOK_DPI):
    """The Monte Carlo figure (its own Agg canvas)."""
    from ..writers.plot import new_figure
    from .montecarlo import quantities

    fig = new_figure(dpi, (13.0, 8.0))
    axes = fig.subplots(2, 3)
    cols = quantities(outcome.case)
    _histogram(axes[0][0], outcome, cols[0][0], "peak load factor", "[g]")
    _histogram(axes[0][1], outcome, cols[2][0], "peak heat flux", f"[{cols[2][1]}]")
    _histogram(axes[0][2], outcome, cols[4][0], "range", f"[{cols[4][1]}]")
    _scatter(axes[1][0], outcome)
    _ratios(axes[1][1], outcome)
    if outcome.plan.sweep is not None:
        _sweep(axes[1][2], outcome)
    else:
        _probabilities(axes[1][2], outcome)
    sweep = outcome.plan.sweep
    fig.suptitle(f"{outcome.case.name}: Monte Carlo, {outcome.samples} samples" if sweep is None
                 else f"{outcome.case.name}: a sweep of {sweep.key}, {len(sweep.values)} points"
                 f" of {outcome.plan.per_point} samples")
    fig.subplots_adjust(left=0.06, right=0.98, bottom=0.15, top=0.92, wspace=0.28, hspace=0.32)
    return fig


def render(outcome: Any, fmt: str = "png", dpi: int = SIMULATE_DPI) -> bytes:
    import matplotlib

    from ..writers.plot import image_bytes
    from .output import SIMULATE_RC

    with matplotlib.rc_context(SIMULATE_RC):
        fig = figure(outcome, dpi)
        return image_bytes(fig, fmt, dpi)
