"""``glidecli simulate`` as a batch: every case file read and checked, every output name
checked, then every case run, all in memory; the caller writes the outputs in two phases.

:func:`run_cases` and :func:`run_map` return ``({file name: bytes}, summary text)``; they raise
:class:`glidecli.inputs.CaseFileError` for a bad case file or colliding outputs (exit status 2) and
:class:`glidecli.motion.IntegrationError` for a run that fails (exit status 1), before any file
is written.  No click here: the command line is :mod:`glidecli.cli`.
"""
from __future__ import annotations

import os
import re
from typing import Any

from .. import SIMULATE_DPI
from ..inputs import CaseFileError
from ..progress import SILENT

# Names glidecli itself writes into an output folder: a case must not take them.
_RESERVED = re.compile(r"fig\d\d(-overlay)?|verify|report|flat-earth-validity|"
                       r"\.glidecli-manifest", re.IGNORECASE)


def output_names(stem, formats, corridor=True):
    """The files one case writes: its time histories, its summary and one image per format;
    with the corridor, its CSV and images too (counted for every case: a name is refused if it
    could collide)."""
    names = [f"{stem}.csv", f"{stem}-summary.csv"] + [f"{stem}.{fmt}" for fmt in formats]
    if corridor:
        names += [f"{stem}-corridor.csv"] + [f"{stem}-corridor.{fmt}" for fmt in formats]
    return names


def check_outputs(case_files, formats):
    """Refuse, before any work, case files whose outputs would overwrite each other (``x.yaml``
    and ``x-summary.yaml`` both write ``x-summary.csv``) or glidecli's own files in a shared
    folder (a case named ``fig05``)."""
    owner: dict[str, Any] = {}       # output name -> the case file that writes it
    for path in case_files:
        stem = os.path.splitext(os.path.basename(os.fspath(path)))[0]
        if _RESERVED.fullmatch(stem):
            raise CaseFileError(f"its outputs ({stem}.csv, ...) would overwrite glidecli's own "
                            "files in the output folder: rename the case file", file=path)
        for name in output_names(stem, formats):
            if name in owner:
                other = owner[name]
                what = ("is given twice" if os.path.abspath(other) == os.path.abspath(path)
                        else f"and {other} would both write {name}")
                raise CaseFileError(f"{what} (the output names come from the file names: rename "
                                "one)", file=path)
            owner[name] = path


def _case_outputs(case, runs, pred, base, formats, dpi, summary, width=None):
    from .output import history_csv, render_image, summary_csv, summary_rows, summary_text

    rows = summary_rows(case, runs, pred)
    outputs = {f"{base}.csv": history_csv(case, runs).encode("utf-8"),
               f"{base}-summary.csv": summary_csv(rows).encode("utf-8")}
    for fmt in formats:
        outputs[f"{base}.{fmt}"] = render_image(case, runs, pred, fmt, dpi)
    return outputs, summary_text(case, runs, pred, rows, summary, width)


def prediction_of(case):
    from .closed_form import Prediction, groups_for, predict
    from .second_order import attach

    try:
        pred = predict(case)
    except (ValueError, ArithmeticError) as err:    # the closed form cannot take this case
        pred = Prediction(groups=groups_for(case))
        pred.notes.append(f"no closed form: the report's formulas cannot take this case "
                          f"({' '.join(str(err).split())[:160]})")
    attach(case, pred)                  # Chapman's second-order theory, beside it
    return pred


def _corridor_outputs(case, stem, formats, dpi, max_load, summary, text):
    """The corridor's files, and the summary ``text`` with the corridor added in the same
    format (text, markdown, json; the csv summary is the case's rows only: the corridor's
    CSV is its file)."""
    from .corridor import (
        corridor,
        corridor_csv,
        corridor_data,
        corridor_markdown,
        corridor_text,
        render_corridor,
    )

    result = corridor(case, max_load)
    files = {f"{stem}-corridor.csv": corridor_csv(result).encode("utf-8")}
    for fmt in formats:
        files[f"{stem}-corridor.{fmt}"] = render_corridor(case, result, fmt, dpi)
    if summary == "text":
        text += "\n" + corridor_text(result, case.units)
    elif summary == "markdown":
        text += "\n" + corridor_markdown(result)
    elif summary == "json":
        import json

        data = json.loads(text)
        data["corridor"] = corridor_data(result)
        text = json.dumps(data, indent=2) + "\n"
    return files, text


def run_cases(case_files, formats=("png",), dpi=SIMULATE_DPI, summary="text", progress=SILENT,
              max_load=None, width=None):
    """Every case of ``case_files``: ({file name: bytes}, the summaries as text); the file
    names come from the case files' names.  ``max_load`` [g]: search each case's entry
    corridor for that peak load factor (a case's own ``corridor`` block asks for it too).
    ``width``: a text summary's lines fit a terminal that wide (None: whole lines)."""
    from .case import load_case
    from .run import simulate_case

    check_outputs(case_files, formats)
    cases = [load_case(path) for path in case_files]        # every file checked first
    progress.phase("simulate", len(cases))
    outputs, texts = {}, []
    for path, case in zip(case_files, cases):
        runs = simulate_case(case)
        stem = os.path.splitext(os.path.basename(os.fspath(path)))[0]
        files, text = _case_outputs(case, runs, prediction_of(case), stem, formats, dpi,
                                    summary, width)
        limit = max_load if max_load is not None else case.corridor_max_load
        if limit is not None:
            more, text = _corridor_outputs(case, stem, formats, dpi, limit, summary, text)
            files.update(more)
        outputs.update(files)
        texts.append(text if summary != "text" else _fitted(text, width))
        progress.advance()
    if summary == "json" and len(texts) > 1:
        import json

        return outputs, json.dumps([json.loads(t) for t in texts], indent=2) + "\n"
    return outputs, "\n".join(texts)


def run_map(formats=("png",), dpi=SIMULATE_DPI, summary="text", jobs=1, progress=SILENT, **grid):
    """The flat-Earth validity map: ({file name: bytes}, its summary as text)."""
    from ..processes import parallel_map
    from .validity import map_outputs

    def mapper(function, cells):
        cells = list(cells)
        progress.phase("flat-Earth map", len(cells))
        return parallel_map(function, [(c,) for c in cells], jobs, on_done=progress.step,
                            on_wait=progress.beat)

    outputs, text = map_outputs("", formats, dpi=dpi, summary=summary, mapper=mapper, **grid)
    if not grid:                # the default map: Chapman's second-order map beside it
        from . import second_order as so

        def cell_mapper(function, cells):
            cells = list(cells)
            progress.phase("second-order map", len(cells))
            return parallel_map(function, cells, jobs, on_done=progress.step,
                                on_wait=progress.beat)

        found = so.second_order_map(dpi=dpi, mapper=cell_mapper)
        outputs["second-order-validity.csv"] = found.csv
        for fmt in formats:
            outputs[f"second-order-validity.{fmt}"] = (
                found.png if fmt == "png" else so.render_map(found.cells, fmt, dpi))
        if summary == "text":
            text += "\n" + so.map_text(found.cells)
    return {name: data if isinstance(data, bytes) else data.encode("utf-8")
            for name, data in outputs.items()}, text


def _fitted(text, width):
    """A text summary (the case's, then its corridor's) on a terminal ``width`` wide."""
    from ..writers import tables

    return tables.reflow(text, width)
