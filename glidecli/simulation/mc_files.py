"""The files of ``glidecli montecarlo``: the per-sample table, staged in the output folder
as the run writes it (:func:`staged_table`: its size grows with the samples, so it never is
in memory), and the statistics, the probabilities and the figure, in memory (the caller
writes them all with the staged table, all or nothing)."""
from __future__ import annotations

import os
from collections.abc import Sequence

from .. import SIMULATE_DPI
from ..writers.atomic import StagedFile
from .mc_plot import render
from .montecarlo import Outcome, probabilities_csv, statistics_csv, sweep_csv


def staged_table(out: str, stem: str) -> StagedFile:
    """``DIR/STEM-mc.csv``'s temporary, written by the run (its ``sink``) and renamed in by
    :func:`glidecli.pipeline.write_files` (``staged``) with the other files."""
    return StagedFile(os.path.join(os.fspath(out), f"{stem}-mc.csv"))


def outputs(outcome: Outcome, stem: str, formats: Sequence[str] = ("png",),
            dpi: int = SIMULATE_DPI) -> dict[str, bytes]:
    """{file name: bytes} of a run but its per-sample table (:func:`staged_table`), written
    by the caller with it, all or nothing."""
    files = {f"{stem}-mc-summary.csv": statistics_csv(outcome).encode("utf-8"),
             f"{stem}-mc-probabilities.csv": probabilities_csv(outcome).encode("utf-8")}
    if outcome.plan.sweep is not None:
        files[f"{stem}-mc-sweep.csv"] = sweep_csv(outcome).encode("utf-8")
    for fmt in formats:
        files[f"{stem}-mc.{fmt}"] = render(outcome, fmt, dpi)
    return files
