"""Hostile input to glidecli montecarlo (the armour of tests/test_hostile.py for the
``dispersions:`` and ``montecarlo:`` blocks and the command's options): every fault is exit 2
with one line on stderr, ``file:line: key: message`` where the fault is in the file, before
any run, and no output folder created."""
from __future__ import annotations

import re

import pytest
from helpers import run_cli

CASE = """\
name: hostile
units: SI
planet: {model: both}
atmosphere: {model: exponential, rho0: 1.225, scale_height: 7200}
vehicle: {mass: 2000, area: 2, cd: 1.2, lift_to_drag: 0.2}
entry: {altitude: 120000, speed: 7000, flight_path_angle_deg: -30}
stop: {altitude: 0, speed: 300}
"""

# (id, the blocks appended to CASE, the key the error names, words of the message)
BAD = [
    ("unknown-key", "dispersions:\n  entry.speeed: {dist: normal, sigma: 1}\n",
     "dispersions.entry.speeed", "unknown key (dispersible: "),
    ("unknown-block", "dispersions:\n  name.x: {dist: normal, sigma: 1}\n",
     "dispersions.name.x", "unknown key"),
    ("no-path", "dispersions:\n  speed: {dist: normal, sigma: 1}\n",
     "dispersions.speed", "unknown key"),
    ("planet-model", "dispersions:\n  planet.model: {dist: choice, values: [flat]}\n",
     "dispersions.planet.model", "unknown key"),
    ("not-a-mapping", "dispersions: [entry.speed]\n", "dispersions", "expected a mapping"),
    ("empty", "dispersions: {}\n", "dispersions", "expected a mapping"),
    ("no-dist", "dispersions:\n  entry.speed: {sigma: 1}\n", "dispersions.entry.speed",
     "expected a mapping with dist"),
    ("unknown-dist", "dispersions:\n  entry.speed: {dist: gauss, sigma: 1}\n",
     "dispersions.entry.speed.dist", "must be one of normal, truncnormal"),
    ("unknown-parameter", "dispersions:\n  entry.speed: {dist: normal, sigam: 1}\n",
     "dispersions.entry.speed.sigam", "unknown key (allowed: dist, sigma, sigma_rel)"),
    ("negative-sigma", "dispersions:\n  entry.speed: {dist: normal, sigma: -1}\n",
     "dispersions.entry.speed.sigma", "must be >= 0"),
    ("negative-sigma-rel", "dispersions:\n  entry.speed: {dist: normal, sigma_rel: -0.1}\n",
     "dispersions.entry.speed.sigma_rel", "must be >= 0"),
    ("both-sigmas", "dispersions:\n  entry.speed: {dist: normal, sigma: 1, sigma_rel: 0.1}\n",
     "dispersions.entry.speed", "exactly one of sigma, sigma_rel"),
    ("nan-sigma", "dispersions:\n  entry.speed: {dist: normal, sigma: .nan}\n",
     "dispersions.entry.speed.sigma", "finite"),
    ("text-sigma", "dispersions:\n  entry.speed: {dist: normal, sigma: ten}\n",
     "dispersions.entry.speed.sigma", "expected a number"),
    ("crossed-bounds", "dispersions:\n  vehicle.mass: {dist: uniform, low: 2100, high: 1900}\n",
     "dispersions.vehicle.mass.high", "the bounds cross"),
    ("crossed-truncnormal", "dispersions:\n  entry.flight_path_angle_deg: {dist: truncnormal, "
     "sigma: 1, low: -20, high: -40}\n", "dispersions.entry.flight_path_angle_deg.high",
     "the bounds cross"),
    ("nominal-outside", "dispersions:\n  entry.flight_path_angle_deg: {dist: truncnormal, "
     "sigma: 1, low: -29, high: -20}\n", "dispersions.entry.flight_path_angle_deg",
     "nominal value -30 lies outside"),
    ("missing-high", "dispersions:\n  vehicle.mass: {dist: uniform, low: 1900}\n",
     "dispersions.vehicle.mass", "missing key 'high'"),
    ("rel-and-bounds", "dispersions:\n  vehicle.mass: {dist: uniform, rel: 0.1, low: 1}\n",
     "dispersions.vehicle.mass.rel", "not both"),
    ("normal-leaves-angle", "dispersions:\n  entry.flight_path_angle_deg: {dist: normal, "
     "sigma: 10}\n", "dispersions.entry.flight_path_angle_deg",
     "the normal draw reaches -112.924, outside the key's bounds (must be >= -90"),
    ("normal-leaves-speed", "dispersions:\n  entry.speed: {dist: normal, sigma_rel: 0.2}\n",
     "dispersions.entry.speed", "outside the key's bounds"),
    ("uniform-leaves-mass", "dispersions:\n  vehicle.mass: {dist: uniform, rel: 1.5}\n",
     "dispersions.vehicle.mass", "the uniform draw reaches -1000.0, outside"),
    ("lognormal-leaves-rho0", "dispersions:\n  atmosphere.rho0: {dist: lognormal, sigma: 5}\n",
     "dispersions.atmosphere.rho0", "outside the key's bounds"),
    ("lognormal-negative", "dispersions:\n  entry.flight_path_angle_deg: {dist: lognormal, "
     "sigma: 0.1}\n", "dispersions.entry.flight_path_angle_deg", "positive nominal"),
    ("choice-bad-value", "dispersions:\n  atmosphere.model: {dist: choice, values: "
     "[exponential, jupiter]}\n", "dispersions.atmosphere.model.values[1]", "must be one of"),
    ("choice-repeats", "dispersions:\n  vehicle.cd: {dist: choice, values: [1.2, 1.2]}\n",
     "dispersions.vehicle.cd.values", "values repeat"),
    ("choice-weights", "dispersions:\n  vehicle.cd: {dist: choice, values: [1.1, 1.2], "
     "weights: [1]}\n", "dispersions.vehicle.cd.weights", "a list of 2 weights"),
    ("choice-negative-weight", "dispersions:\n  vehicle.cd: {dist: choice, values: [1.1, 1.2],"
     " weights: [1, -1]}\n", "dispersions.vehicle.cd.weights[1]", "must be > 0"),
    ("model-not-choice", "dispersions:\n  atmosphere.model: {dist: normal, sigma: 1}\n",
     "dispersions.atmosphere.model.dist", "takes dist: choice"),
    ("other-model-key", "dispersions:\n  atmosphere.rho: {dist: normal, sigma: 1}\n",
     "dispersions.atmosphere.rho", "unknown key"),
    ("absent-nominal", "dispersions:\n  vehicle.cl: {dist: normal, sigma: 0.01}\n",
     "dispersions.vehicle.cl", "gives no vehicle.cl to disperse about"),
    ("a-draw-breaks-a-rule", "dispersions:\n  stop.speed: {dist: uniform, low: 300, "
     "high: 9000}\n", "dispersions", "is not a valid case: stop.speed: must be below the "
     "entry speed"),
    ("samples-over-cap", "montecarlo: {samples: 2000000}\n", "montecarlo.samples",
     "must be <= 1000000"),
    ("samples-zero", "montecarlo: {samples: 0}\n", "montecarlo.samples", "must be >= 1"),
    ("seed-negative", "montecarlo: {seed: -1}\n", "montecarlo.seed", "must be >= 0"),
    ("seed-fraction", "montecarlo: {seed: 1.5}\n", "montecarlo.seed", "expected an integer"),
    ("montecarlo-unknown", "montecarlo: {sample: 10}\n", "montecarlo.sample", "unknown key"),
    ("limits-unknown", "montecarlo: {limits: {max_g: 3}}\n", "montecarlo.limits.max_g",
     "unknown key"),
    ("limit-negative", "montecarlo: {limits: {max_load: -3}}\n", "montecarlo.limits.max_load",
     "must be > 0"),
    ("heat-limit-without-nose", "montecarlo: {limits: {max_heat_flux: 100}}\n",
     "montecarlo.limits.max_heat_flux", "needs the vehicle's nose_radius"),
    # a reach beyond every float: was an internal error (the CSV's rounding of an infinity)
    ("sigma-overflows", "dispersions:\n  entry.speed: {dist: normal, sigma: 1.0e+308}\n",
     "dispersions.entry.speed", "the normal draw reaches -inf, outside the key's bounds"),
    ("sigma-rel-overflows", "dispersions:\n  entry.speed: {dist: normal, sigma_rel: 1.0e+308}\n",
     "dispersions.entry.speed", "the normal draw reaches -inf, outside the key's bounds"),
    ("lognormal-overflows", "dispersions:\n  entry.speed: {dist: lognormal, sigma: 700}\n",
     "dispersions.entry.speed", "the lognormal draw reaches 0.0, outside the key's bounds"),
    # the same value twice (1 is 1.0): was two choices of one value
    ("choice-repeats-numerically", "dispersions:\n  vehicle.cd: {dist: choice, values: [1, "
     "1.0]}\n", "dispersions.vehicle.cd.values", "values repeat"),
    # sample 0, the nominal, outside what the distribution draws: was accepted
    ("uniform-excludes-nominal", "dispersions:\n  entry.speed: {dist: uniform, low: 6000, "
     "high: 6500}\n", "dispersions.entry.speed", "nominal value 7000 lies outside"),
    ("choice-excludes-nominal", "dispersions:\n  vehicle.cd: {dist: choice, values: [1.3, "
     "1.4]}\n", "dispersions.vehicle.cd.values", "value 1.2 is not among them"),
]


@pytest.mark.parametrize("blocks,key,words", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_a_bad_block_is_one_line_at_its_key_and_nothing_is_written(tmp_path, blocks, key,
                                                                   words):
    path = tmp_path / "hostile.yaml"
    text = CASE + blocks
    path.write_text(text)
    out = tmp_path / "out"
    status, stdout, err = run_cli("montecarlo", path, "--out", out, "--samples", "30",
                                  "--jobs", "1")
    assert status == 2, err
    assert stdout == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    match = re.match(rf"glidecli: error: {re.escape(str(path))}(:(\d+))?: (\S+): (.*)$",
                     lines[0])
    assert match, lines[0]
    assert match.group(3) == key, lines[0]
    assert words in match.group(4), lines[0]
    first_line = len(CASE.splitlines()) + 1
    if key != "dispersions" or "not a valid case" not in words:
        assert match.group(2) is not None and int(match.group(2)) >= first_line, lines[0]
    assert not out.exists()


@pytest.mark.parametrize("args,words", [
    (["--samples", "0"], "'--samples'"),
    (["--samples", "1000001"], "'--samples'"),
    (["--seed", "-1"], "'--seed'"),
    (["--batch", "0"], "'--batch'"),
    (["--scheduler", "localhost:8786"], "--scheduler: 'localhost:8786' is not a scheduler"),
    (["--scheduler", "tcp://host:99999"], "is not a scheduler"),
    # a host that no machine can have: was a connection attempt (exit 1, after the case)
    (["--scheduler", "tcp://" + "a" * 10_000 + ":8786"], "aaa... is not a scheduler"),
    (["--scheduler", "tcp://" + "a" * 64 + ".example:8786"], "is not a scheduler"),
    (["--scheduler", "tcp://[:::::]:8786"], "is not a scheduler"),
    (["--scheduler", "tcp://a..b:8786"], "is not a scheduler"),
    (["--scheduler", "tcp://999.1.1.1:8786"], "is not a scheduler"),
    (["--scheduler", "tcp://1.2.3:8786"], "is not a scheduler"),
    (["--scheduler", "tcp://-x:8786"], "is not a scheduler"),
    (["--scheduler", "tcp://h:1", "--scheduler-file", "f.json"], "not both"),
])
def test_bad_options_are_usage_errors(tmp_path, args, words):
    path = tmp_path / "ok.yaml"
    path.write_text(CASE)
    status, _, err = run_cli("montecarlo", path, "--out", tmp_path / "out", *args)
    assert status == 2 and words in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "out").exists()


def test_simulate_ignores_the_blocks_it_does_not_run(tmp_path):
    path = tmp_path / "ok.yaml"
    path.write_text(CASE + "dispersions:\n  entry.speed: {dist: normal, sigma: 10}\n")
    status, _, err = run_cli("simulate", path, "--out", tmp_path / "out", "-q", "--format",
                             "svg")
    assert status == 0, err


@pytest.mark.parametrize("sweep,words", [
    ("entry.flight_path_angle_deg=-8:-5:0", "--sweep: the step is zero"),
    ("entry.flight_path_angle_deg=-8:-5:-0.1", "goes away from stop"),
    ("entry.flight_path_angle_deg=-8:-5", "expected KEY=start:stop:step"),
    ("entry.flight_path_angle_deg=a:b:c", "must be numbers"),
    ("entry.flight_path_angle_deg=-8:-5:nan", "must be finite"),
    ("entry.flight_path_angle_deg=-8:-5:1e-9", "more than 100,000"),
    ("entry.foo=1:2:1", "--sweep: entry.foo: not a numeric key"),
    ("atmosphere.model=1:2:1", "not a numeric key"),
    ("entry.flight_path_angle_deg=-100:-5:1", "the grid reaches -100.0, outside the key's "
     "bounds (must be >= -90"),
    # stop - start overflows: was an internal error (an infinity has no integer)
    ("entry.speed=1e308:-1e308:-1e307", "(stop - start)/step = inf: more than 100,000"),
    ("entry.speed=7000:7001:1e-300", "(stop - start)/step = 1e+300: more than 100,000"),
    # points closer than the 12 digits they are written (and run) with: were repeated points
    ("entry.speed=7000:7000.000000005:1e-9", "a step of 1e-09 is below the 12 significant "
     "digits a grid point is written with near 7000: points would repeat"),
])
def test_a_bad_sweep_is_a_usage_error(tmp_path, sweep, words):
    path = tmp_path / "ok.yaml"
    path.write_text(CASE)
    status, _, err = run_cli("montecarlo", path, "--out", tmp_path / "out", "--sweep", sweep)
    assert status == 2 and words in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "out").exists()


def test_a_sweep_of_too_many_samples_is_refused(tmp_path):
    path = tmp_path / "ok.yaml"
    path.write_text(CASE)
    status, _, err = run_cli("montecarlo", path, "--sweep", "entry.speed=7000:7100:1",
                             "--samples", "100000", "--out", tmp_path / "out")
    assert status == 2 and "101 grid points of 100,000 samples: more than 1,000,000" in err
    assert not (tmp_path / "out").exists()


def test_a_point_truncnormal_draws_the_nominal(tmp_path):
    """low == high == the nominal: every draw is the nominal (was an internal error: the
    inverse CDF of a zero-width truncation is NaN)."""
    from glidecli.simulation.dispersions import load_plan

    path = tmp_path / "point.yaml"
    path.write_text(CASE + "dispersions:\n  entry.flight_path_angle_deg: {dist: truncnormal, "
                    "sigma: 1, low: -30, high: -30}\n")
    plan = load_plan(path)
    assert {plan.dispersions[0].draw(7, i) for i in range(50)} == {-30}


def test_choice_weights_near_the_largest_float_are_their_ratios(tmp_path):
    """Weights of 1e308 (their sum overflows: was an internal error) draw as 1:1, as 1:3 as
    1:3 does."""
    from glidecli.simulation.dispersions import load_plan

    for weights, edges in (("[1.0e+308, 1.0e+308]", (0.5, 1.0)),
                           ("[4.0e+307, 1.2e+308]", (0.25, 1.0)),
                           ("[1.0e-320, 3.0e-320]", (0.25, 1.0))):
        path = tmp_path / "w.yaml"
        path.write_text(CASE + "dispersions:\n  vehicle.cd: {dist: choice, values: [1.2, 1.3],"
                        f" weights: {weights}}}\n")
        d = load_plan(path).dispersions[0]
        assert d.cumulative == pytest.approx(edges, rel=1e-15), weights
        drawn = [d.draw(3, i) for i in range(1, 400)]
        assert set(drawn) == {1.2, 1.3}, weights


@pytest.fixture
def scheduler_files(tmp_path):
    """Files that are no scheduler file: (name, path, words of the message)."""
    import json
    import os

    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    files = {"junk.json": b"{not json", "noaddress.json": json.dumps({"id": "x"}).encode(),
             "list.json": b"[1, 2]", "badaddress.json": b'{"address": "tcp://[::1:5"}',
             "latin1.json": b'{"address": "tcp://h\xff:1"}', "huge.json": b" " * (2 << 20)}
    for name, data in files.items():
        (tmp_path / name).write_bytes(data)
    words = {"junk.json": "not a scheduler file (not JSON", "list.json": 'no "address"',
             "noaddress.json": 'no "address" string in it', "fifo.json": "a named pipe, not a "
             "scheduler file", "badaddress.json": "its address: 'tcp://[::1:5' is not a "
             "scheduler", "latin1.json": "not JSON: 'utf-8' codec", "huge.json":
             "larger than 1 MB"}
    return [(name, tmp_path / name, words[name]) for name in words]


def test_a_scheduler_file_that_is_not_one_is_one_line(tmp_path, scheduler_files):
    """Read by glidecli itself, never opened when it is no regular file (a named pipe would
    block): was an internal error (AssertionError) for a file that is not JSON, 'no such
    scheduler file' for a named pipe."""
    pytest.importorskip("distributed")
    path = tmp_path / "ok.yaml"
    path.write_text(CASE + "dispersions:\n  entry.speed: {dist: normal, sigma: 10}\n")
    for name, file, words in scheduler_files:
        status, _, err = run_cli("montecarlo", path, "--out", tmp_path / "out", "--samples",
                                 "2", "--scheduler-file", file)
        lines = err.strip().splitlines()
        assert status == 1 and len(lines) == 1, (name, err)
        assert lines[0].startswith(f"glidecli: error: {file}: ") and words in lines[0], lines
        assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("kwargs,words", [
    ({"jobs": None}, "jobs: an integer from 1 to 64, got None"),      # was a TypeError
    ({"samples": True}, "samples: an integer"),
    ({"scheduler": 5}, "expected a string (dask-local or tcp://HOST:PORT), got int"),
    ({"scheduler_file": 5}, "scheduler_file: expected a path, got int"),
    ({"scheduler": "tcp://" + "h" * 300 + ":1"}, "is not a scheduler"),
])
def test_the_api_refuses_what_the_options_refuse(kwargs, words):
    import glidecli

    with pytest.raises(ValueError, match=re.escape(words)):
        glidecli.montecarlo(CASE_TREE, **kwargs)


CASE_TREE = {"units": "SI", "planet": {"model": "flat"},
             "atmosphere": {"model": "exponential", "rho0": 1.225, "scale_height": 7200},
             "vehicle": {"mass": 2000, "area": 2, "cd": 1.2, "lift_to_drag": 0.2},
             "entry": {"altitude": 120000, "speed": 7000, "flight_path_angle_deg": -30},
             "stop": {"altitude": 0, "speed": 300},
             "dispersions": {"entry.speed": {"dist": "normal", "sigma": 10}}}


def test_the_api_takes_numpys_integers():
    """np.int64 samples (what arithmetic on an array gives): was refused as no integer,
    while the same number in the montecarlo block was taken."""
    import numpy as np

    import glidecli

    result = glidecli.montecarlo(CASE_TREE, samples=np.int64(2), seed=np.uint8(3), jobs=1)
    assert result.table["sample"].tolist() == [0, 0, 1, 1]


def test_a_run_holds_no_case_per_sample(tmp_path):
    """The memory a run holds when its batches go out does not grow with the samples' cases
    (~1 KB each: --samples 1000000, the cap, held 1 GB of cases before the first run).
    Measured with tracemalloc at the engine's map, whose rows are stood in for."""
    import tracemalloc

    from glidecli.simulation.dispersions import load_plan
    from glidecli.simulation.montecarlo import quantities, run_plan

    path = tmp_path / "many.yaml"
    path.write_text(CASE + "dispersions:\n  entry.speed: {dist: normal, sigma: 10}\n"
                    "  vehicle.mass: {dist: uniform, rel: 0.01}\n")
    plan = load_plan(path)
    plan.sample_case(0, 1)                        # the modules a draw imports, before
    samples, held = 1000, []

    def mapper(function, batches):
        held.append(tracemalloc.get_traced_memory()[0] - base)
        columns = [c for c, _, _, _ in quantities(plan.case)]
        models = (*plan.case.models, "closed_form")
        for b in batches:
            yield [{"sample": i, "model": m, "order": k, "drawn": dict.fromkeys(plan.keys, 1.0),
                    "values": dict.fromkeys(columns, 1.0), "skipped_out": 0.0,
                    "terminated_by": "altitude", "error": ""}
                   for i in range(b.start, b.stop) for k, m in enumerate(models)]

    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        run_plan(plan, samples, 0, mapper=mapper, engine="stub")
    finally:
        tracemalloc.stop()
    assert held and held[0] < 100_000, held           # was 963 KB (1000 cases); now 5 KB


def test_a_long_check_of_the_draws_is_a_phase_of_its_own(tmp_path, monkeypatch):
    """From SHOWN_DRAWS samples on, the check of every draw (a third of a millisecond each:
    minutes for a million) shows as a phase before the runs', not as silence."""
    from glidecli.progress import Progress
    from glidecli.simulation import montecarlo
    from glidecli.simulation.dispersions import load_plan

    class Recorded(Progress):
        def __init__(self):
            self.seen = []

        def phase(self, label, total):
            self.seen.append((label, total, 0))

        def advance(self, steps=1):
            label, total, done = self.seen[-1]
            self.seen[-1] = (label, total, done + steps)

    path = tmp_path / "c.yaml"
    path.write_text(CASE + "dispersions:\n  entry.speed: {dist: normal, sigma: 10}\n")
    plan = load_plan(path)
    monkeypatch.setattr(montecarlo, "SHOWN_DRAWS", 2000)
    for samples, phases in ((1999, []), (2500, [("montecarlo draws", 2500, 2000)])):
        progress = Recorded()
        montecarlo.check_all(plan, samples, 0, progress)
        assert progress.seen == phases, samples


def test_a_tls_scheduler_without_dasks_tls_configuration_is_one_line(tmp_path):
    """tls:// without certificates in the Dask config: was an internal error (distributed's
    TypeError for a missing ssl_context)."""
    pytest.importorskip("distributed")
    path = tmp_path / "ok.yaml"
    path.write_text(CASE + "dispersions:\n  entry.speed: {dist: normal, sigma: 10}\n")
    status, _, err = run_cli("montecarlo", path, "--out", tmp_path / "out", "--samples", "2",
                             "--scheduler", "tls://127.0.0.1:1")
    assert status == 1 and len(err.strip().splitlines()) == 1, err
    assert "tls://127.0.0.1:1: a tls:// scheduler needs Dask's TLS configuration" in err, err
    assert not (tmp_path / "out").exists()
