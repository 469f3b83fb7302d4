#!/usr/bin/env python3
"""``make bench``: time whole glidecli processes and print the performance table.

Every measurement is a fresh process (``glidecli`` as installed in this virtual environment),
timed from ``fork`` to ``wait``: one warm-up run, then ``--runs`` timed runs; the table gives
the median, min and max wall-clock time.  A few rows time calls inside this process instead
(after a warm-up call): checks that must stay cheap where no process is the point (the plot
validation of the default spec, the alias-bomb specs refused).  The tests prove what these
return, never how fast: tests/test_architecture.py forbids asserts on elapsed time.  Peak
memory is measured in a separate run of ``glidecli all`` (sampling slows a 2-core machine, so
it is kept out of the timings): the largest sum over the process tree of RSS and of PSS (PSS
shares the pages that the forked workers have in common with the parent fairly between them;
RSS counts them once per process).

The targets are the project's (the fast-feedback issue's among them: a no-change ``all`` and
``report`` within 4x of ``--help``, a cold ``verify`` within 4x of a cold ``all``, Ctrl-C acted
on within 1 s; plot validation within 20 ms a figure, the 21 alias bombs refused within 2 s);
a row that misses its target is marked FAIL.  With ``--strict`` the script exits 1 if any
target is missed.  ``--markdown FILE`` also writes the table and the machine description to
FILE.

Usage: python scripts/bench.py [--runs 5] [--seq-rounds 3] [--quick] [--in-process] [--strict]
       [--markdown FILE]
"""
from __future__ import annotations

import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXE = Path(sys.executable).with_name("glidecli")


def glidecli(*args):
    return [str(EXE), *args] if EXE.exists() else [sys.executable, "-m", "glidecli", *args]


# As on a user's machine, Python may cache compiled modules (__pycache__): a sandbox that sets
# PYTHONDONTWRITEBYTECODE would otherwise recompile glidecli's modules in every process.
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def run_once(cmd, env=ENV):
    """Wall-clock seconds of one process; raises if it fails."""
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"bench: {' '.join(cmd)} failed ({proc.returncode}): "
                         f"{proc.stderr.decode(errors='replace').strip()}")
    return dt


def interrupt_latency(cmd):
    """Seconds from SIGINT to the exit of a process interrupted in its compute phase (once its
    progress bar has appeared: stderr is a pseudo-terminal, as for a user who presses Ctrl-C);
    the exit status must be 130."""
    import pty
    import signal

    leader, follower = pty.openpty()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=follower, env=ENV)
    os.close(follower)
    seen = b""
    while b"%" not in seen:                     # the bar's first percentage
        seen += os.read(leader, 1024)
    t0 = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    status = proc.wait()
    dt = time.perf_counter() - t0
    try:
        while os.read(leader, 1024):
            pass
    except OSError:
        pass
    os.close(leader)
    if status != 130:
        raise SystemExit(f"bench: {' '.join(cmd)} interrupted exited {status}, not 130")
    return dt


def in_process(function, runs, warmup=1):
    """[seconds] of ``runs`` calls of ``function()`` in this process, after ``warmup`` untimed
    ones (the imports, the caches of a first call)."""
    for _ in range(warmup):
        function()
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        function()
        times.append(time.perf_counter() - t0)
    return times


def plot_validation(spec):
    """validate_plot of every figure of ``spec`` (what `fig` and `all` check before computing)."""
    from glidecli.pipeline import prepared
    from glidecli.writers.plot_validation import validate_plot

    figs = [prepared(spec, n)[0] for n in spec.figures]

    def run():
        for fig in figs:
            validate_plot(fig)
    return run


def integrations(cells=60):
    """Two calls: the second-order theory (:func:`predict_second_order`, Chapman's Eq. C8
    through the one door) and the spherical integration (``run_model``, validation profile)
    of every tenth cell of the measured second-order map (60 of its 600)."""
    from glidecli.simulation.run import run_model
    from glidecli.simulation.second_order import map_case, map_cells, predict_second_order

    cases = [map_case(*c) for c in map_cells()[::len(map_cells()) // cells]]

    def theory():
        for case in cases:
            predict_second_order(case)

    def spherical():
        for case in cases:
            run_model(case, "spherical", samples=2, profile="validation")
    return len(cases), theory, spherical


def alias_bombs(folder):
    """(refuse through main(), refuse through load_spec + the schema checks) for the specs of
    tests/helpers.py BOMB_FIELDS: each a ~400-byte spec whose value is a 9**9-leaf DAG of YAML
    aliases, which must be refused at its key (exit 2) without ever being expanded."""
    import contextlib
    import io

    sys.path.insert(0, str(ROOT / "tests"))
    try:
        from helpers import BOMB_FIELDS, bomb_spec
    finally:
        sys.path.pop(0)
    from glidecli.cli import main
    from glidecli.pipeline import validate_all
    from glidecli.spec import SpecError, load_spec

    cases = []
    for k, (fig, path, _) in enumerate(BOMB_FIELDS):
        spec = Path(folder) / f"bomb{k}.yaml"
        spec.write_text(bomb_spec(path), encoding="utf-8")
        cases.append((fig, spec, Path(folder) / f"bomb-out{k}"))

    def through_main():
        for fig, spec, out in cases:
            with contextlib.redirect_stderr(io.StringIO()):
                try:
                    main(["fig", str(fig), "--spec", str(spec), "--out", str(out)])
                except SystemExit as exc:
                    if exc.code != 2:
                        raise SystemExit(f"bench: the alias bomb {spec} exited "
                                         f"{exc.code}") from None

    def through_spec():
        for fig, spec, _ in cases:
            try:
                validate_all(load_spec(spec), [fig])
            except SpecError:
                continue
            raise SystemExit(f"bench: the alias bomb {spec} was not refused")
    return len(cases), through_main, through_spec


def timed(make_cmd, runs, warmup=1):
    """[seconds] of ``runs`` processes after ``warmup`` untimed ones; make_cmd(i) -> argv."""
    for i in range(warmup):
        run_once(make_cmd(-1 - i))
    return [run_once(make_cmd(i)) for i in range(runs)]


# --------------------------------------------------------------------------- memory
def _children_map():
    kids = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat", "rb") as handle:
                stat = handle.read()
        except OSError:
            continue
        ppid = int(stat[stat.rindex(b")") + 2:].split()[1])
        kids.setdefault(ppid, []).append(int(entry))
    return kids


def _tree(pid):
    kids, todo, out = _children_map(), [pid], []
    while todo:
        p = todo.pop()
        out.append(p)
        todo.extend(kids.get(p, ()))
    return out


def _mem_kb(pid):
    """(rss_kb, pss_kb) of one process, (0, 0) if it is gone."""
    try:
        with open(f"/proc/{pid}/smaps_rollup") as handle:
            fields = dict(line.split(":", 1) for line in handle
                          if ":" in line and "-" not in line[:9])
        return int(fields["Rss"].split()[0]), int(fields["Pss"].split()[0])
    except (OSError, KeyError, ValueError):
        return 0, 0


def peak_memory(cmd):
    """(peak RSS sum MB, peak PSS sum MB, max processes, seconds) of a process tree."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=ENV)
    peak_rss = peak_pss = procs = 0
    t0 = time.perf_counter()
    while proc.poll() is None:
        pids = _tree(proc.pid)
        mems = [_mem_kb(p) for p in pids]
        peak_rss = max(peak_rss, sum(m[0] for m in mems))
        peak_pss = max(peak_pss, sum(m[1] for m in mems))
        procs = max(procs, sum(1 for m in mems if m[0]))
        time.sleep(0.01)
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"bench: {' '.join(cmd)} failed ({proc.returncode})")
    return peak_rss / 1024, peak_pss / 1024, procs, dt


# --------------------------------------------------------------------------- machine
def machine():
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as handle:
            for line in handle:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    mem = ""
    try:
        with open("/proc/meminfo") as handle:
            kb = int(handle.readline().split()[1])
        mem = f", {kb / 1024 / 1024:.0f} GiB RAM"
    except (OSError, ValueError, IndexError):
        pass
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:
        cores = os.cpu_count()
    versions = []
    for mod in ("numpy", "scipy", "matplotlib"):
        try:
            versions.append(f"{mod} {__import__(mod).__version__}")
        except ImportError:
            pass
    return (f"{cores} cores ({cpu}){mem}; {platform.system()} {platform.release()}; "
            f"Python {platform.python_version()}; " + ", ".join(versions))


def loadavg():
    try:
        return "%.2f %.2f %.2f" % os.getloadavg()
    except OSError:
        return "n/a"


# --------------------------------------------------------------------------- main
def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=5, help="timed runs per row (default 5)")
    ap.add_argument("--seq-rounds", type=int, default=3,
                    help="rounds of one `glidecli fig N` process per figure (default 3)")
    ap.add_argument("--quick", action="store_true", help="3 runs, 1 sequence round")
    ap.add_argument("--in-process", action="store_true",
                    help="only the rows timed inside this process (the speed expectations that "
                         "were once asserts in the tests), in seconds instead of minutes")
    ap.add_argument("--strict", action="store_true", help="exit 1 if a target is missed")
    ap.add_argument("--markdown", metavar="FILE", help="also write the table to FILE")
    args = ap.parse_args(argv)
    if args.quick:
        args.runs, args.seq_rounds = 3, 1

    sys.path.insert(0, str(ROOT))
    from glidecli.spec import load_spec

    numbers = list(load_spec().figures)
    tmp = Path(tempfile.mkdtemp(prefix="glidecli-bench-"))
    counter = iter(range(10**9))

    def fresh():
        return str(tmp / f"o{next(counter)}")

    load_before = loadavg()
    t_start = time.perf_counter()
    rows = []   # (what, [seconds] or None, target text, ok or None, note)

    def row(what, times, target=None, note=""):
        ok = None if target is None else statistics.median(times) <= target
        rows.append((what, times, target, ok, note))
        print(f"  {what}: median {statistics.median(times):.3f} s", file=sys.stderr, flush=True)

    try:
        print(f"bench: {len(numbers)} figures declared; {args.runs} runs per row after a warm-up",
              file=sys.stderr)
        if not args.in_process:
            row("`glidecli --help`", timed(lambda i: glidecli("--help"), args.runs), 0.2)
            row("`glidecli list`", timed(lambda i: glidecli("list"), args.runs), 0.2)
            if 19 in numbers:
                row("`glidecli fig 19 --out DIR` (cold process)",
                    timed(lambda i: glidecli("fig", "19", "--out", fresh()), args.runs), 1.2)
            else:
                rows.append(("`glidecli fig 19 --out DIR` (cold process)", None, 1.2, None,
                             "Fig. 19 not declared in the spec yet"))
            all_times = timed(lambda i: glidecli("all", "--out", fresh()), args.runs)
            row(f"`glidecli all --out DIR` ({len(numbers)} PNG + CSV)", all_times,
                4.0 if len(numbers) == 31 else None,
                "" if len(numbers) == 31
                else f"target 4 s is for 31 figures; {len(numbers)} declared")
            seq = []
            run_once(glidecli("fig", str(numbers[0]), "--out", fresh()))      # warm-up
            for _ in range(args.seq_rounds):
                out = fresh()
                seq.append(sum(run_once(glidecli("fig", str(n), "--out", out)) for n in numbers))
            row(f"{len(numbers)} separate `glidecli fig N` processes (sum)", seq)
            ratio = statistics.median(all_times) / statistics.median(seq)
            rows.append(("ratio `all` / separate processes (medians)", None, "<= 1/8",
                         ratio <= 1 / 8, f"{ratio:.3f} = 1/{1 / ratio:.1f}"))
            help_median = statistics.median(rows[0][1])

            built = fresh()
            run_once(glidecli("all", "--out", built))
            nochange = timed(lambda i: glidecli("all", "--out", built), args.runs)
            row("`glidecli all` with nothing changed (incremental)", nochange)
            ratio = statistics.median(nochange) / help_median
            rows.append(("ratio no-change `all` / `--help` (medians)", None, "<= 4", ratio <= 4,
                         f"{ratio:.2f}"))

            verify_runs = max(1, min(args.runs, 2))
            cold_verify = timed(lambda i: glidecli("verify", "--out", fresh()), verify_runs, 0)
            row("`glidecli verify` cold (all figures, all cores)", cold_verify)
            ratio = statistics.median(cold_verify) / statistics.median(all_times)
            rows.append(("ratio cold `verify` / cold `all` (medians)", None, "<= 4", ratio <= 4,
                         f"{ratio:.2f}"))

            report_out = fresh()
            t0 = time.perf_counter()
            run_once(glidecli("report", "--out", report_out))
            rows.append(("`glidecli report` cold (one run)", [time.perf_counter() - t0], None, None,
                         ""))
            nochange_report = timed(lambda i: glidecli("report", "--out", report_out), args.runs)
            row("`glidecli report` with nothing changed", nochange_report)
            ratio = statistics.median(nochange_report) / help_median
            rows.append(("ratio no-change `report` / `--help` (medians)", None, "<= 4", ratio <= 4,
                         f"{ratio:.2f}"))

        n_figs = len(numbers)
        row(f"validate_plot of the {n_figs} figures of the default spec (in-process)",
            in_process(plot_validation(load_spec()), args.runs), 0.02 * n_figs)
        n_cells, theory, spherical = integrations()
        row(f"`predict_second_order` of {n_cells} map cells (in-process)",
            in_process(theory, args.runs))
        row(f"spherical `run_model` of the same {n_cells} cells (in-process)",
            in_process(spherical, args.runs))
        n_bombs, through_main, through_spec = alias_bombs(tmp)
        row(f"{n_bombs} alias-bomb specs refused by `glidecli fig` (in-process main())",
            in_process(through_main, args.runs), 2.0)
        row(f"{n_bombs} alias-bomb specs refused by load_spec + schema checks (in-process)",
            in_process(through_spec, args.runs), 2.0)

        if not args.in_process:
            latencies = [interrupt_latency(glidecli("all", "--out", fresh(), "--force"))
                         for _ in range(args.runs)]
            row("Ctrl-C during `glidecli all`: signal to exit", latencies, 1.0)
            rss, pss, procs, dt = peak_memory(glidecli("all", "--out", fresh()))
            rows.append(("peak memory of `glidecli all`", None, None, None,
                         f"{pss:.0f} MB PSS, {rss:.0f} MB RSS summed over {procs} processes"))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    lines = [f"Machine: {machine()}.",
             f"Load average before/after: {load_before} / {loadavg()}; bench took "
             f"{time.perf_counter() - t_start:.0f} s.",
             "",
             "| command | median (s) | min (s) | max (s) | target | met |",
             "|---|---:|---:|---:|---|---|"]
    for what, times, target, ok, note in rows:
        if target is None:
            tgt = ""
        elif isinstance(target, str):
            tgt = target
        else:
            tgt = f"<= {target:g} s"
        met = {True: "yes", False: "**FAIL**", None: ""}[ok]
        if times:
            cells = [f"{statistics.median(times):.3f}", f"{min(times):.3f}", f"{max(times):.3f}"]
        else:
            cells = [note, "", ""]
            note = ""
        if note:
            met = f"{met} ({note})" if met else note
        lines.append(f"| {what} | " + " | ".join(cells) + f" | {tgt} | {met} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if args.markdown:
        Path(args.markdown).write_text(text, encoding="utf-8")
    if args.strict and any(r[3] is False for r in rows):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
