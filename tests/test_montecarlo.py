"""glidecli montecarlo: the draws against independent computations (numpy's generator, scipy's
distributions), the statistics and Wilson intervals against scipy and hand formulas, zero-width
dispersions against glidecli simulate, results identical whatever the jobs, batches and engine,
failed runs kept as rows, and the Dask cluster for real (slow)."""
from __future__ import annotations

import csv
import math
import os
import pathlib
import socket
import subprocess
import sys
import time
import zlib

import numpy as np
import pytest
import yaml
from helpers import (
    PROCESS_TIMEOUT,
    cheap_case_text,
    child_env,
    glidecli_argv,
    leftover_processes,
    run_cli,
)
from scipy import stats
from scipy.special import ndtri

import glidecli
from glidecli.simulation import montecarlo as mc
from glidecli.simulation.dispersions import (
    U_STEPS,
    Z_MAX,
    draw_index,
    load_plan,
    normal_z,
)

ROOT = pathlib.Path(__file__).resolve().parents[1]
LUNAR = ROOT / "examples" / "lunar_return.yaml"

# a cheap case (a steep ballistic capsule with heating): a sample costs little
CHEAP = cheap_case_text()
CHEAP_DISPERSIONS = """\
dispersions:
  entry.flight_path_angle_deg: {dist: truncnormal, sigma: 2, low: -40, high: -25}
  entry.speed: {dist: normal, sigma: 30}
  vehicle.mass: {dist: uniform, rel: 0.05}
  atmosphere.rho0: {dist: lognormal, sigma: 0.1}
  vehicle.cd: {dist: choice, values: [1.1, 1.2, 1.3], weights: [1, 2, 1]}
montecarlo: {samples: 6, seed: 7, limits: {max_load: 100, max_heat_flux: 1000}}
"""


def write(tmp_path, text, name="cheap.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


# --------------------------------------------------------------------------- the draws
def test_a_draw_is_numpys_generator_seeded_by_seed_sample_and_key(tmp_path):
    plan = load_plan(write(tmp_path, CHEAP + CHEAP_DISPERSIONS))
    by_key = {d.key: d for d in plan.dispersions}
    for i in (1, 2, 17):
        rng = np.random.default_rng([7, i, zlib.crc32(b"entry.speed")])
        u = (int(rng.integers(0, 2 ** 53)) + 0.5) / 2 ** 53
        expected = 7000 + 30 * stats.norm.ppf(u)
        # the draws are rounded to the 12 digits the CSV writes
        assert by_key["entry.speed"].draw(7, i) == pytest.approx(expected, rel=6e-12)
        m = draw_index(7, i, "vehicle.mass")
        low, high = 2000 * 0.95, 2000 * 1.05
        assert by_key["vehicle.mass"].draw(7, i) == pytest.approx(
            low + (high - low) * (m + 0.5) / 2 ** 53, rel=6e-12)  # rounded to 12 digits
        a, b = (-40 + 30) / 2, (-25 + 30) / 2
        m = draw_index(7, i, "entry.flight_path_angle_deg")
        angle = by_key["entry.flight_path_angle_deg"].draw(7, i)
        assert -40 <= angle <= -25
        assert angle == pytest.approx(stats.truncnorm.ppf((m + 0.5) / 2 ** 53, a, b, loc=-30,
                                                          scale=2), rel=6e-12)
    assert all(d.draw(7, 0) == d.nominal for d in plan.dispersions)     # sample 0: nominal


def test_the_draws_do_not_depend_on_the_order_of_the_keys(tmp_path):
    lines = CHEAP_DISPERSIONS.splitlines()
    reordered = "\n".join([lines[0], *reversed(lines[1:6]), lines[6]]) + "\n"
    one = load_plan(write(tmp_path, CHEAP + CHEAP_DISPERSIONS, "a.yaml"))
    two = load_plan(write(tmp_path, CHEAP + reordered, "b.yaml"))
    assert [d.key for d in one.dispersions] != [d.key for d in two.dispersions]
    for i in range(1, 20):
        assert one.sample_tree(7, i)[1] == two.sample_tree(7, i)[1]


def test_the_reach_of_a_normal_draw_is_the_stated_bound():
    assert abs(normal_z(0)) <= Z_MAX and abs(normal_z(U_STEPS - 1)) <= Z_MAX
    assert normal_z(0) == -normal_z(U_STEPS - 1)
    assert Z_MAX - abs(float(ndtri(0.5 / 2 ** 53))) < 1e-3
    # the upper tail by scipy's inverse survival function at the exact 1 - u (u itself is
    # not representable there: 1 - 1.5/2^53 rounds)
    for m in (0, 12345, U_STEPS // 2 - 1):
        assert normal_z(m) == pytest.approx(stats.norm.ppf((m + 0.5) / U_STEPS), rel=1e-12)
    for m in (U_STEPS // 2, U_STEPS - 2, U_STEPS - 1):
        assert normal_z(m) == pytest.approx(stats.norm.isf((U_STEPS - m - 0.5) / U_STEPS),
                                            rel=1e-12)


def test_the_draws_follow_their_distributions(tmp_path):
    """2,000 draws of each distribution against its CDF (Kolmogorov-Smirnov); fixed seeds,
    so the statistic is a fixed number, not a flaky one."""
    plan = load_plan(write(tmp_path, CHEAP + CHEAP_DISPERSIONS))
    by_key = {d.key: d for d in plan.dispersions}
    n = 2000
    draws = {k: np.array([d.draw(7, i) for i in range(1, n + 1)]) for k, d in by_key.items()}
    a, b = -5.0, 2.5
    cdfs = {"entry.speed": stats.norm(7000, 30).cdf,
            "vehicle.mass": stats.uniform(1900, 200).cdf,
            "atmosphere.rho0": stats.lognorm(0.1, scale=1.225).cdf,
            "entry.flight_path_angle_deg": stats.truncnorm(a, b, loc=-30, scale=2).cdf}
    for key, cdf in cdfs.items():
        assert stats.kstest(draws[key], cdf).pvalue > 1e-3, key
    counts = {v: int(np.sum(draws["vehicle.cd"] == v)) for v in (1.1, 1.2, 1.3)}
    assert sum(counts.values()) == n
    assert stats.chisquare(list(counts.values()), [n / 4, n / 2, n / 4]).pvalue > 1e-3


# --------------------------------------------------------------------------- statistics
def test_percentiles_are_scipys_on_known_samples():
    rng = np.random.default_rng(1)
    for values in (rng.normal(size=1001), np.arange(10.0), np.array([3.0]), rng.random(7)):
        expected = [stats.scoreatpercentile(values, p) for p in mc.PERCENTILES]
        assert mc.percentiles(values) == pytest.approx(expected, rel=1e-14, abs=1e-15)
    # by hand: 1..5, the 50th is 3, the 97.725th is 5 - (1 - 0.97725) * 4 * 1
    assert mc.percentiles([1.0, 2.0, 3.0, 4.0, 5.0])[2] == 3.0
    assert mc.percentiles([1.0, 2.0, 3.0, 4.0, 5.0])[3] == pytest.approx(4.909, abs=1e-12)


@pytest.mark.parametrize("k,n", [(0, 10), (10, 10), (3, 10), (1, 2000), (1999, 2000), (50, 97)])
def test_wilson_intervals_are_scipys(k, n):
    expected = stats.binomtest(k, n).proportion_ci(0.95, method="wilson")
    low, high = mc.wilson(k, n)
    assert low == pytest.approx(expected.low, abs=1e-12)
    assert high == pytest.approx(expected.high, abs=1e-12)


def test_wilson_by_hand():
    # 0 of n: [0, z^2 / (n + z^2)]
    z = 1.959963984540054
    assert mc.wilson(0, 10) == (0.0, pytest.approx(z * z / (10 + z * z), rel=1e-14))
    assert mc.wilson(0, 10)[1] == pytest.approx(0.2775, abs=1e-4)    # the textbook value
    low, high = mc.wilson(5, 10)
    assert low + high == pytest.approx(1.0, abs=1e-15)                # symmetric at 1/2


@pytest.fixture(scope="module")
def cheap_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("mc")
    case = write(tmp, CHEAP + CHEAP_DISPERSIONS)
    status, out, err = run_cli("montecarlo", case, "--out", tmp / "out", "--jobs", "1",
                               "--summary", "json")
    assert status == 0, err
    return case, tmp / "out", out


def test_the_summary_recomputed_from_the_per_sample_csv(cheap_run):
    """What a reader of the CSVs can check: every statistic and probability from the rows."""
    _, out, _ = cheap_run
    head, rows = read_csv(out / "cheap-mc.csv")
    assert len(rows) == 6 * 3
    assert [int(r[0]) for r in rows] == sorted(int(r[0]) for r in rows)
    col = {h: j for j, h in enumerate(head)}
    assert {r[col["seed"]] for r in rows} == {"7"} and {r[col["samples"]] for r in rows} == {"6"}
    assert {r[col["numpy_version"]] for r in rows} == {np.__version__}
    shead, srows = read_csv(out / "cheap-mc-summary.csv")
    assert len(srows) == 6 * 3
    for s in srows:
        quantity, model = s[0], s[2]
        values = np.array([float(r[col[quantity]]) for r in rows
                           if r[col["model"]] == model and r[col[quantity]]])
        assert int(s[3]) == len(values)
        if not len(values):
            assert s[4:] == [""] * 9
            continue
        got = np.array([float(x) for x in s[4:]])
        want = np.array([values.mean(), values.std(ddof=1), values.min(),
                         *[stats.scoreatpercentile(values, p) for p in mc.PERCENTILES],
                         values.max()])
        assert got == pytest.approx(want, rel=1e-10, abs=1e-12), (quantity, model)
    _, prows = read_csv(out / "cheap-mc-probabilities.csv")
    for model, event, _, k, n, _, low, high in prows:
        mine = [r for r in rows if r[col["model"]] == model]
        hits = {"captured": [r[col["skipped_out"]] == "0" for r in mine],
                "within_load_limit": [float(r[col["peak_load_factor_g"]]) <= 100 for r in mine],
                "within_heat_limit": [float(r[col["peak_heat_flux_W_cm2"]]) <= 1000
                                      for r in mine]}
        hits["all"] = [all(h) for h in zip(*hits.values())]
        assert int(k) == sum(hits[event]) and int(n) == 6
        ci = stats.binomtest(int(k), 6).proportion_ci(method="wilson")
        assert (float(low), float(high)) == pytest.approx((ci.low, ci.high), abs=1e-11)


def test_the_json_summary_matches_the_files(cheap_run):
    import json

    _, out, text = cheap_run
    data = json.loads(text)
    assert data["samples"] == 6 and data["seed"] == 7 and data["failed_runs"] == 0
    _, prows = read_csv(out / "cheap-mc-probabilities.csv")
    assert [(p["model"], p["event"], p["k"]) for p in data["probabilities"]] == [
        (r[0], r[1], int(r[3])) for r in prows]


def test_a_sample_reruns_through_simulate_to_the_same_numbers(cheap_run, tmp_path):
    """A sample's written inputs are the inputs it ran with: put them in a case file and
    glidecli simulate gives the very numbers of its rows."""
    case, out, _ = cheap_run
    head, rows = read_csv(out / "cheap-mc.csv")
    col = {h: j for j, h in enumerate(head)}
    tree = yaml.safe_load(CHEAP)
    sample = [r for r in rows if r[0] == "4"]
    for key in ("entry.flight_path_angle_deg", "entry.speed", "vehicle.mass",
                "atmosphere.rho0", "vehicle.cd"):
        block, name = key.split(".")
        tree[block][name] = float(sample[0][col[key]])
    (tmp_path / "four.yaml").write_text(yaml.safe_dump(tree))
    status, _, err = run_cli("simulate", tmp_path / "four.yaml", "--out", tmp_path / "s", "-q",
                             "--format", "svg")
    assert status == 0, err
    _, srows = read_csv(tmp_path / "s" / "four-summary.csv")
    summary = {r[0]: r for r in srows}
    for row in sample:
        j = {"closed_form": 2, "flat": 3, "spherical": 4}[row[col["model"]]]
        for column, name in (("peak_load_factor_g", "peak_load_factor_g"),
                             ("range_km", "range_km"), ("flight_time_s", "flight_time_s"),
                             ("peak_heat_flux_W_cm2", "peak_heat_flux"),
                             ("altitude_at_peak_load_factor_m", "altitude_at_peak_load_factor")):
            assert row[col[column]] == summary[name][j], (row[col["model"]], column)


# --------------------------------------------------------------------------- zero width
def test_a_zero_width_dispersion_gives_n_copies_of_simulate(tmp_path):
    text = LUNAR.read_text().split("dispersions:")[0] + """\
dispersions:
  entry.flight_path_angle_deg: {dist: normal, sigma: 0}
  entry.speed: {dist: uniform, low: 11000, high: 11000}
  atmosphere.rho0: {dist: lognormal, sigma: 0}
"""
    case = write(tmp_path, text, "lunar.yaml")
    status, _, err = run_cli("montecarlo", case, "--samples", "3", "--out", tmp_path / "mc",
                             "-q", "--jobs", "1")
    assert status == 0, err
    status, _, err = run_cli("simulate", case, "--out", tmp_path / "sim", "-q", "--format",
                             "svg")
    assert status == 0, err
    head, rows = read_csv(tmp_path / "mc" / "lunar-mc.csv")
    col = {h: j for j, h in enumerate(head)}
    _, srows = read_csv(tmp_path / "sim" / "lunar-summary.csv")
    summary = {r[0]: r for r in srows}
    assert len(rows) == 9
    for row in rows:
        j = {"closed_form": 2, "flat": 3, "spherical": 4}[row[col["model"]]]
        assert row[col["peak_load_factor_g"]] == summary["peak_load_factor_g"][j]
        assert row[col["heat_load_J_cm2"]] == summary["heat_load"][j]
        assert row[col["range_km"]] == summary["range_km"][j]
        assert row[col["flight_time_s"]] == summary["flight_time_s"][j]
    stem = [r[col["sample"] + 2:col["error"] + 1] for r in rows]
    assert stem[0::3] == [stem[0]] * 3 and stem[1::3] == [stem[1]] * 3


# --------------------------------------------------------------------------- engines
def test_identical_results_whatever_the_jobs_and_the_batches(tmp_path):
    plan = load_plan(write(tmp_path, CHEAP + CHEAP_DISPERSIONS))
    one = mc.run_plan(plan, samples=7, jobs=1, batch=7)
    two = mc.run_plan(plan, samples=7, jobs=2, batch=2)
    three = mc.run_plan(plan, samples=7, jobs=2, batch=3)
    assert mc.digest(one) == mc.digest(two) == mc.digest(three)
    assert mc.per_sample_csv(one) == mc.per_sample_csv(three)


def test_a_failed_integration_is_a_row_not_a_dropped_sample(tmp_path, monkeypatch):
    from glidecli.motion.integrate import IntegrationError
    from glidecli.simulation import run

    plan = load_plan(write(tmp_path, CHEAP + CHEAP_DISPERSIONS))
    _, bad = plan.sample_case(7, 2)
    real = run.run_model

    def flaky(case, model, *args, **kwargs):
        if model == "spherical" and case.V1 == bad["entry.speed"]:
            raise IntegrationError("spherical: the integrator gave up (a test)")
        return real(case, model, *args, **kwargs)

    monkeypatch.setattr(run, "run_model", flaky)
    outcome = mc.run_plan(plan, samples=4, jobs=1)
    rows = [r for r in outcome.rows if r["model"] == "spherical"]
    assert [r["sample"] for r in rows] == [0, 1, 2, 3]
    assert rows[2]["error"].startswith("spherical: the integrator gave up")
    assert math.isnan(rows[2]["values"]["peak_load_factor_g"]) and not rows[1]["error"]
    assert mc.failures(outcome) == 1
    captured = [p for p in mc.probabilities(outcome) if p[:2] == ("spherical", "captured")][0]
    assert captured[4] == 4 and captured[3] <= 3          # the failure counts against it
    text = mc.per_sample_csv(outcome)
    line = [ln for ln in text.splitlines() if ln.startswith("2,spherical,")][0]
    assert "the integrator gave up" in line
    stat = [s for s in mc.statistics(outcome) if s[:3] == ("peak_load_factor_g", "g",
                                                            "spherical")][0]
    assert stat[3] == 3


def test_the_api_gives_the_command_lines_results(tmp_path, cheap_run):
    case, out, _ = cheap_run
    result = glidecli.montecarlo(case, jobs=1)
    assert result.digest == mc.digest(mc.run_plan(load_plan(case), jobs=1))
    head, rows = read_csv(out / "cheap-mc.csv")
    assert list(result.table.columns) == head and len(result.table) == len(rows)
    assert result.table["peak_load_factor_g"][4] == float(rows[4][head.index(
        "peak_load_factor_g")])
    tree = yaml.safe_load(case.read_text())
    assert glidecli.montecarlo(tree, jobs=1).digest == result.digest
    assert len(result.plot().axes) == 6
    assert set(result.probabilities["event"]) == {"captured", "within_load_limit",
                                                  "within_heat_limit", "all"}


def test_the_shipped_example_runs(tmp_path):
    status, out, err = run_cli("montecarlo", LUNAR, "--samples", "3", "--out", tmp_path, "-q",
                               "--jobs", "1")
    assert status == 0, err
    assert "spherical  captured" in out
    head, rows = read_csv(tmp_path / "lunar_return-mc.csv")
    assert len(rows) == 9 and head[2] == "entry.flight_path_angle_deg"
    assert (tmp_path / "lunar_return-mc.png").read_bytes()[:4] == b"\x89PNG"


def test_a_missing_dask_is_a_clear_message(tmp_path, monkeypatch):
    from glidecli.simulation import engines

    monkeypatch.setitem(sys.modules, "distributed", None)
    plan = load_plan(write(tmp_path, CHEAP + CHEAP_DISPERSIONS))
    with pytest.raises(engines.SchedulerError, match=r"pip install 'glidecli\[dask\]'"):
        engines.execute(plan, samples=2, scheduler="dask-local")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_an_unreachable_scheduler_is_an_error_not_a_hang(tmp_path):
    pytest.importorskip("distributed")
    case = write(tmp_path, CHEAP + CHEAP_DISPERSIONS)
    port = free_port()
    status, _, err = run_cli("montecarlo", case, "--scheduler", f"tcp://127.0.0.1:{port}",
                             "--out", tmp_path / "out")
    assert status == 1
    assert f"cannot reach the Dask scheduler at tcp://127.0.0.1:{port} within 5 s" in err
    assert not (tmp_path / "out").exists()
    status, _, err = run_cli("montecarlo", case, "--scheduler-file", tmp_path / "none.json",
                             "--out", tmp_path / "out")
    assert status == 1 and "no such scheduler file" in err


def _dask_bin():
    """``dask scheduler`` and ``dask worker`` of this interpreter's environment."""
    return [sys.executable, "-m", "dask", "scheduler"], [sys.executable, "-m", "dask", "worker"]


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore:This process .* is multi-threaded:DeprecationWarning")
def test_a_real_dask_cluster_gives_the_local_results(tmp_path):
    """`dask scheduler` and `dask worker` started as processes on 127.0.0.1; the per-sample
    table through them, through a LocalCluster of two workers and locally (--jobs 1): the
    same bytes.  Five samples in batches of two (three batches, the last one short, spread
    over the LocalCluster's two workers) are the fewest that part the work as a bigger run
    does; the worker without a nanny (one process fewer: what runs the samples is the same
    worker).  The LocalCluster's two workers are forked from this process (Dask's
    ``distributed.worker.multiprocessing-method: fork``), not spawned: real processes behind
    their nannies all the same, without importing numpy, scipy and glidecli again each (~6
    CPU-s); the command-line worker is the fresh interpreter that proves a worker needs no
    state of the client's.  Jobs and batches in this process: test_identical_results_
    whatever_the_jobs_and_the_batches."""
    pytest.importorskip("distributed")
    import dask
    samples = 5
    case = write(tmp_path, CHEAP + CHEAP_DISPERSIONS.replace("samples: 6",
                                                             f"samples: {samples}"))
    scheduler_file = tmp_path / "scheduler.json"
    scheduler_cmd, worker_cmd = _dask_bin()
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    log = open(tmp_path / "dask.log", "wb")
    procs = []
    try:
        procs.append(subprocess.Popen([*scheduler_cmd, "--scheduler-file", scheduler_file,
                                       "--host", "127.0.0.1", "--port", "0",
                                       "--no-dashboard"], stdout=log, stderr=log, env=env))
        deadline = time.monotonic() + 60
        while not scheduler_file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        assert scheduler_file.exists(), (tmp_path / "dask.log").read_text()
        procs.append(subprocess.Popen([*worker_cmd, "--scheduler-file", scheduler_file,
                                       "--nworkers", "1", "--nthreads", "1", "--no-nanny",
                                       "--no-dashboard"], stdout=log, stderr=log, env=env))
        digests = {}
        for name, args in (("cluster", ["--scheduler-file", scheduler_file, "--batch", "2"]),
                           ("local-cluster", ["--scheduler", "dask-local", "--jobs", "2",
                                              "--batch", "2"]),
                           ("jobs1", ["--jobs", "1"])):
            with dask.config.set({"distributed.worker.multiprocessing-method": "fork"}):
                status, _, err = run_cli("montecarlo", case, "--out", tmp_path / name, "-q",
                                         "--format", "svg", *args)
            assert status == 0, (name, err)
            data = (tmp_path / name / "cheap-mc.csv").read_bytes()
            assert data.count(b"\n") == 1 + samples * 3
            digests[name] = data
        assert len(set(digests.values())) == 1
    finally:
        for proc in reversed(procs):
            proc.terminate()
        for proc in reversed(procs):
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(timeout=20)
        log.close()


def test_a_sweep_runs_one_sample_per_grid_point(tmp_path):
    case = write(tmp_path, CHEAP + CHEAP_DISPERSIONS)
    status, out, err = run_cli("montecarlo", case, "--sweep",
                               "entry.flight_path_angle_deg=-40:-30:5", "--out", tmp_path / "o",
                               "--jobs", "1", "-q")
    assert status == 0, err
    assert "a sweep of entry.flight_path_angle_deg over 3 points" in out
    head, rows = read_csv(tmp_path / "o" / "cheap-mc.csv")
    assert head[2] == "entry.flight_path_angle_deg" and head[3] == "peak_load_factor_g"
    assert [r[2] for r in rows] == ["-40"] * 3 + ["-35"] * 3 + ["-30"] * 3
    # the last point is the nominal case: the nominal rows of the Monte Carlo run
    nominal = mc.run_plan(load_plan(case), samples=1, jobs=1)
    assert [row[3] for row in rows[6:]] == [
        mc.per_sample_csv(nominal).splitlines()[k + 1].split(",")[7] for k in range(3)]


def test_a_worker_of_other_versions_is_refused():
    from glidecli.simulation import engines

    mine = engines.worker_versions()

    class Client:
        def __init__(self, found):
            self.found = found

        def run(self, function):
            assert function is engines.worker_versions
            return {"tcp://10.0.0.2:4000": self.found}

    engines._check_versions(Client(mine))            # the same versions: accepted
    with pytest.raises(engines.SchedulerError, match=r"runs glidecli 0\.0\.1, numpy"):
        engines._check_versions(Client(("0.0.1", *mine[1:])))
    with pytest.raises(engines.SchedulerError, match="install the same versions"):
        engines._check_versions(Client((mine[0], "1.0.0", mine[2])))


def test_a_dispersed_atmosphere_model_drops_the_other_models_parameters(tmp_path):
    # (below the top of the us1976 atmosphere, 86 km: a draw of it above would be refused)
    text = CHEAP.replace("altitude: 120000", "altitude: 80000") + (
        "dispersions:\n  atmosphere.model: {dist: choice, values: [exponential, us1976]}\n")
    plan = load_plan(write(tmp_path, text))
    kinds = {plan.sample_case(0, i)[0].atmosphere.kind for i in range(12)}
    assert kinds == {"exponential", "us1976"}
    tree, drawn = next(plan.sample_tree(0, i) for i in range(1, 12)
                       if plan.sample_tree(0, i)[1]["atmosphere.model"] == "us1976")
    assert tree["atmosphere"] == {"model": "us1976"}


def test_the_corridor_under_dispersions(tmp_path):
    """--sweep with --samples N: at each grid point the same N draws of the other keys (draw
    0 the nominal); DIR/CASE-mc-sweep.csv's probabilities recomputed from the per-sample rows,
    and the draw-0 rows equal the sweep without draws."""
    case = write(tmp_path, CHEAP + CHEAP_DISPERSIONS)
    status, out, err = run_cli("montecarlo", case, "--sweep",
                               "entry.flight_path_angle_deg=-40:-30:10", "--samples", "3",
                               "--out", tmp_path / "o", "--jobs", "1", "-q")
    assert status == 0, err
    assert "a sweep of entry.flight_path_angle_deg over 2 points, 3 samples each" in out
    head, rows = read_csv(tmp_path / "o" / "cheap-mc.csv")
    col = {h: j for j, h in enumerate(head)}
    assert len(rows) == 2 * 3 * 3 and head[2] == "entry.flight_path_angle_deg"
    angle = [r[2] for r in rows]
    assert angle == ["-40"] * 9 + ["-30"] * 9
    speeds = [r[col["entry.speed"]] for r in rows]
    assert speeds[:9] == speeds[9:] and speeds[0] == "7000" and len(set(speeds)) == 3
    _, sweep = read_csv(tmp_path / "o" / "cheap-mc-sweep.csv")
    for value, model, event, _, k, n, _, low, high in sweep:
        mine = [r for r in rows if r[2] == value and r[col["model"]] == model]
        hits = {"captured": [r[col["skipped_out"]] == "0" for r in mine],
                "within_load_limit": [float(r[col["peak_load_factor_g"]]) <= 100 for r in mine],
                "within_heat_limit": [float(r[col["peak_heat_flux_W_cm2"]]) <= 1000
                                      for r in mine]}
        hits["all"] = [all(h) for h in zip(*hits.values())]
        assert (int(k), int(n)) == (sum(hits[event]), 3)
        ci = stats.binomtest(int(k), 3).proportion_ci(method="wilson")
        assert (float(low), float(high)) == pytest.approx((ci.low, ci.high), abs=1e-11)
    status, _, err = run_cli("montecarlo", case, "--sweep",
                             "entry.flight_path_angle_deg=-40:-30:10", "--out", tmp_path / "g",
                             "--jobs", "1", "-q")
    assert status == 0, err
    _, grid = read_csv(tmp_path / "g" / "cheap-mc.csv")
    by_angle = [r for r in rows if r[col["sample"]] in ("0", "3")]
    assert [r[:2] for r in grid] == [["0", m] for m in ("flat", "spherical", "closed_form")] + [
        ["1", m] for m in ("flat", "spherical", "closed_form")]
    assert [r[2] + r[3] for r in grid] == [r[2] + r[col["peak_load_factor_g"]] for r in by_angle]


@pytest.mark.slow
@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="finds leftover workers in /proc")
def test_ctrl_c_stops_the_pool_and_writes_nothing(tmp_path):
    """Ctrl-C while the pool's two workers run samples: exit 130, one line, no worker left,
    no output folder.  (The deadlines are hang guards, not measurements.)"""
    import signal

    case = write(tmp_path, CHEAP + CHEAP_DISPERSIONS)
    folder = tmp_path / "out"
    proc = subprocess.Popen(glidecli_argv("montecarlo", case, "--samples", "500", "--jobs",
                                          "2", "--out", folder), stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, env=child_env())
    deadline = time.monotonic() + PROCESS_TIMEOUT
    while (len(leftover_processes(str(folder))) < 3 and proc.poll() is None
           and time.monotonic() < deadline):
        time.sleep(0.02)
    assert proc.poll() is None, "the run ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    rest = proc.stderr.read()
    assert proc.wait(timeout=PROCESS_TIMEOUT) == 130
    lines = [line for line in rest.splitlines() if not line.startswith("montecarlo ")]
    assert lines == ["glidecli: interrupted"], rest
    deadline = time.monotonic() + 60
    while leftover_processes(str(folder)) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not leftover_processes(str(folder)), "worker processes outlived the run"
    assert not folder.exists()


def test_the_figure_draws_what_it_says(tmp_path):
    """The histograms count every sample of each model, the scatter draws the load limit,
    the ratio panel histograms closed form / spherical per sample."""
    plan = load_plan(write(tmp_path, CHEAP + CHEAP_DISPERSIONS))
    outcome = mc.run_plan(plan, samples=5, jobs=1)
    from glidecli.simulation.mc_plot import figure

    axes = figure(outcome).axes
    load, heat, rng, scatter, ratio, _ = axes
    labels = [t.get_text() for t in load.get_legend().get_texts()]
    assert labels == ["flat Earth (5)", "spherical Earth (5)", "closed form (5)"]
    # the heat flux: each model that has one, with its count (the closed form has one only
    # where Allen and Eggers' heating peak applies)
    names = {"flat": "flat Earth", "spherical": "spherical Earth", "closed_form": "closed form"}
    counts = {m: sum(v == v for v in outcome.collected.column(m, "peak_heat_flux_W_cm2"))
              for m in outcome.models}
    assert counts["flat"] == counts["spherical"] == 5
    assert [t.get_text() for t in heat.get_legend().get_texts()] == [
        f"{names[m]} ({n})" for m, n in counts.items() if n]
    assert [t.get_text() for t in rng.get_legend().get_texts()] == labels
    limits = [line for line in scatter.get_lines() if list(line.get_ydata()) == [100, 100]]
    assert len(limits) == 1
    assert [t.get_text() for t in ratio.get_legend().get_texts()] == [
        "peak load factor (5)", "range (5)"]
