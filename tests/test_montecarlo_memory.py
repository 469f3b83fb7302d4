"""The memory of a Monte Carlo run does not grow with its rows: each batch's rows go to the
per-sample table's file as they come back (in sample order, whatever order the batches
finish in), the summary keeps only its columns as 8-byte floats, and the engines hold only
the batches that finished before an earlier one, a bounded number.  The all-or-nothing
contract of the files: a run that fails after its table's temporary was begun leaves the
folder as it was."""
from __future__ import annotations

import os
import tracemalloc

import pytest
from helpers import cheap_case_text, run_cli

CASE = cheap_case_text("memory") + """\
dispersions:
  entry.flight_path_angle_deg: {dist: normal, sigma: 1}
  entry.speed: {dist: normal, sigma: 30}
  vehicle.mass: {dist: uniform, rel: 0.05}
"""


def stand_in_rows(plan, start, stop):
    """Rows as run_sample makes them (every field, a distinct value per sample and model),
    for samples start to stop - 1, at no cost of integration."""
    from glidecli.simulation.montecarlo import quantities

    columns = [c for c, _, _, _ in quantities(plan.case)]
    models = (*plan.case.models, "closed_form")
    return [{"sample": i, "model": m, "order": k,
             "drawn": {key: -30.0 - i * 1e-4 - j for j, key in enumerate(plan.keys)},
             "values": {c: 1.0 + i * 1e-3 + k + j * 0.1 for j, c in enumerate(columns)},
             "skipped_out": 0.0 if m != "closed_form" else float("nan"),
             "terminated_by": "altitude" if m != "closed_form" else "",
             "error": "" if i % 97 else f"{m}: the integrator gave up at sample {i} (a test)"}
            for i in range(start, stop) for k, m in enumerate(models)]


@pytest.fixture
def plan(tmp_path):
    from glidecli.simulation.dispersions import load_plan

    path = tmp_path / "memory.yaml"
    path.write_text(CASE)
    return load_plan(path)


def peak_of_a_run(plan, samples, monkeypatch):
    """The peak of tracemalloc's traced memory over run_plan of ``samples`` stand-in
    samples (batches of 100, mapped in order), above what was traced before it."""
    from glidecli.simulation import montecarlo as mc

    monkeypatch.setattr(mc, "check_all", lambda *args: None)    # the draws: not the point

    def mapper(function, batches):
        for b in batches:
            yield stand_in_rows(plan, b.start, b.stop)

    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        outcome = mc.run_plan(plan, samples, 0, batch=100, mapper=mapper, engine="stub")
        peak = tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
    return peak, outcome


def test_the_memory_of_a_run_grows_by_its_summary_columns_alone(plan, monkeypatch):
    """Ten times the samples: the peak grows by the summary's float arrays, 3 models x (6
    quantities + skipped_out) x 8 bytes + the angle + 3 flags = 179 bytes a sample (with
    the arrays' spare capacity, ~200; below 256); when the rows were held until the write
    (~1.2 KB each, 3.5 KB a sample) this grew by 3,100 bytes a sample.  The table still
    has every row."""
    from glidecli.simulation import montecarlo as mc

    peak_of_a_run(plan, 100, monkeypatch)        # the imports and caches of a first run
    small, _ = peak_of_a_run(plan, 200, monkeypatch)
    large, outcome = peak_of_a_run(plan, 2000, monkeypatch)
    per_sample = (large - small) / (2000 - 200)
    assert per_sample < 256, (small, large, per_sample)
    lines = mc.per_sample_csv(outcome).splitlines()
    assert len(lines) == 1 + 2000 * 3
    assert lines[1 + 3 * 1999 + 1].startswith("1999,spherical,")
    assert [s[3] for s in mc.statistics(outcome)][:3] == [2000] * 3
    assert mc.failures(outcome) == 2 * len(range(0, 2000, 97))


def test_the_table_streamed_is_the_table_of_the_rows(plan, monkeypatch):
    """The per-sample table written batch by batch, the batches coming back in any order
    from a pool, is the CSV of all the rows at once (csv_text of the sorted rows, as it was
    made before the table was streamed), and its digest their SHA-256; the summary from
    the kept columns equals numpy's on the rows' values."""
    import hashlib

    import numpy as np

    from glidecli.simulation import montecarlo as mc
    from glidecli.writers import tables

    monkeypatch.setattr(mc, "check_all", lambda *args: None)
    rows = stand_in_rows(plan, 0, 250)

    def mapper(function, batches):           # batch 2 first, then the others in order
        order = [2, *(k for k in range(len(batches)) if k != 2)]
        got = {k: stand_in_rows(plan, batches[k].start, batches[k].stop)[::-1] for k in order}
        return [got[k] for k in range(len(batches))]

    outcome = mc.run_plan(plan, 250, 0, batch=40, mapper=mapper, engine="stub")
    v = outcome.versions
    tail = [str(0), str(250), v["glidecli"], v["numpy"], v["scipy"]]
    columns = [c for c, _, _, _ in mc.quantities(plan.case)]
    body = [[str(r["sample"]), r["model"], *(mc._cell(r["drawn"][k]) for k in plan.keys),
             *(mc._cell(r["values"][c]) for c in columns), mc._cell(r["skipped_out"]),
             r["terminated_by"], r["error"], *tail] for r in rows]
    want = tables.csv_text(mc.per_sample_header(outcome), body)
    assert mc.per_sample_csv(outcome) == want
    assert mc.digest(outcome) == hashlib.sha256(want.encode()).hexdigest()
    stats = {(s[0], s[2]): s for s in mc.statistics(outcome)}
    for model in outcome.models:
        values = np.array([r["values"]["range_km"] for r in rows if r["model"] == model])
        assert stats["range_km", model][4] == float(np.mean(values))
        assert stats["range_km", model][5] == float(np.std(values, ddof=1))
    assert [r["error"] for r in outcome.rows] == [r["error"] for r in rows]


def test_the_pool_holds_a_bounded_number_of_results_ahead(tmp_path):
    """parallel_imap with two workers: while the first item takes long, at most ``ahead``
    items are handed out, so at most that many results wait for it (all twenty would
    without the bound); the results come in the order of the items."""
    from glidecli.processes import parallel_imap

    finished = []
    flag = tmp_path / "first-done"
    results = parallel_imap(_slow_first, [(k, str(flag)) for k in range(20)], jobs=2, ahead=3,
                            on_done=lambda item: finished.append(item[0]))
    first = next(results)
    assert first == 0 and finished[-1] == 0
    assert len(finished) <= 3, finished            # items 0 to 2: the window, no more
    assert [first, *results] == [k * k for k in range(20)]


def _slow_first(k, flag):
    import time

    if k == 0:                                     # long enough for the other worker to
        time.sleep(1.0)                            # run every item it could be given
    return k * k


def test_an_interrupted_run_leaves_the_folder_as_it_was(tmp_path, monkeypatch):
    """Interrupted after its first batch was written to the table's temporary (which is
    there, in the output folder): a new folder is gone again, an existing one keeps its old
    table and no temporary; a run that completes renames the table in, and a second run of
    the same inputs leaves it (the same bytes: not rewritten)."""
    from glidecli.simulation import montecarlo as mc

    case = tmp_path / "memory.yaml"
    case.write_text(CASE)
    real = mc.run_batch
    seen = []

    def stand_in(batch):
        if batch.start >= interrupt_at[0]:
            seen.extend(os.listdir(folder[0]))
            raise KeyboardInterrupt
        return stand_in_rows(batch.plan, batch.start, batch.stop)

    monkeypatch.setattr(mc, "run_batch", stand_in)
    monkeypatch.setattr(mc, "check_all", lambda *args: None)
    args = ["--samples", "30", "--batch", "10", "--jobs", "1", "--format", "svg", "-q"]
    folder, interrupt_at = [tmp_path / "new"], [20]
    status, _, err = run_cli("montecarlo", case, "--out", folder[0], *args)
    assert status == 130, err
    assert [n for n in seen if n.startswith(".memory-mc.csv.")], seen   # it was begun
    assert not folder[0].exists()
    folder[0] = tmp_path / "old"
    folder[0].mkdir()
    (folder[0] / "memory-mc.csv").write_text("old\n")
    seen.clear()
    status, _, err = run_cli("montecarlo", case, "--out", folder[0], *args)
    assert status == 130 and seen, err
    assert os.listdir(folder[0]) == ["memory-mc.csv"]
    assert (folder[0] / "memory-mc.csv").read_text() == "old\n"
    interrupt_at[0] = 10 ** 9
    status, _, err = run_cli("montecarlo", case, "--out", folder[0], *args)
    assert status == 0, err
    table = folder[0] / "memory-mc.csv"
    assert table.read_text().count("\n") == 1 + 30 * 3
    before = os.stat(table)
    status, _, err = run_cli("montecarlo", case, "--out", folder[0], *args)
    assert status == 0, err
    assert os.stat(table).st_ino == before.st_ino
    assert not [n for n in os.listdir(folder[0]) if n.endswith(".tmp")]
    assert real is not stand_in
