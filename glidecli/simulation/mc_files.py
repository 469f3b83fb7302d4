"""The files of ``glidecli montecarlo``, all in memory (the caller writes them, all or
nothing): the per-sample table, the statistics, the probabilities and the figure."""
from __future__ import annotations

from collections.abc import Sequence

from .. import SIMULATE_DPI
from .mc_plot import render
from .montecarlo import Outcome, per_sample_csv, probabilities_csv, statistics_csv, sweep_csv


def outputs(outcome: Outcome, stem: str, formats: Sequence[str] = ("png",),
            dpi: int = SIMULATE_DPI) -> dict[str, bytes]:
    """{file name: bytes} of a run (written by the caller, all or nothing)."""
    files = {f"{stem}-mc.csv": per_sample_csv(outcome).encode("utf-8"),
             f"{stem}-mc-summary.csv": statistics_csv(outcome).encode("utf-8"),
             f"{stem}-mc-probabilities.csv": probabilities_csv(outcome).encode("utf-8")}
    if outcome.plan.sweep is not None:
        files[f"{stem}-mc-sweep.csv"] = sweep_csv(outcome).encode("utf-8")
    for fmt in formats:
        files[f"{stem}-mc.{fmt}"] = render(outcome, fmt, dpi)
    return files
