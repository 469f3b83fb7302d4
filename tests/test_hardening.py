"""Hardening, round three: the output folder, the case file, simulate's order of checks, the
signals and standard output, as an attacker sees them.  Each test fails on the code before the
fix; no wall-clock asserts (hang guards and memory caps instead)."""
import math
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

import pytest
from helpers import EXE, FUZZ, ROOT, alias_bomb, memory_cap, no_hang, run_cli

from glidecli.buildcache import MANIFEST_NAME

HANG = 60
CASE = ("vehicle: {ballistic_coefficient: 300}\n"
        "entry: {altitude: 120000, speed: 7000, flight_path_angle_deg: -30}\n")


def one_line(stderr):
    lines = [line for line in stderr.splitlines() if line.startswith("glidecli: error:")]
    assert len(lines) == 1 and "Traceback" not in stderr, stderr
    return lines[0]


def case_file(tmp_path, text, name="case.yaml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


# --------------------------------------------------------------------------- 1: the output folder
@pytest.fixture(scope="module")
def fig5_build(tmp_path_factory):
    """`glidecli fig 5` built once (in this process) for the tests that tamper with a build."""
    out = tmp_path_factory.mktemp("fig5_build") / "out"
    assert run_cli("fig", "5", "--out", out, "-q")[0] == 0
    return out


def _built(tmp_path, fig5_build):
    """A copy of :func:`fig5_build` in ``tmp_path`` (its files and manifest byte for byte:
    the manifest holds each file's size and SHA-256, not its folder) for a test to tamper
    with; the rebuild each test then asks for is its own."""
    out = tmp_path / "out"
    shutil.copytree(fig5_build, out)
    return out


@pytest.mark.parametrize("target", ["manifest", "png"])
def test_a_link_to_dev_zero_is_not_read(tmp_path, fig5_build, target):
    out = _built(tmp_path, fig5_build)
    name = MANIFEST_NAME if target == "manifest" else "fig05.png"
    (out / name).unlink()
    (out / name).symlink_to("/dev/zero")
    with memory_cap(), no_hang(HANG):
        status, _, err = run_cli("fig", "5", "--out", out)
    assert status == 0 and "1 rebuilt" in err, err
    assert not (out / name).is_symlink() and (out / name).is_file()


def test_a_huge_output_file_is_compared_by_size_not_read(tmp_path, fig5_build):
    out = _built(tmp_path, fig5_build)
    with open(out / "fig05.csv", "r+b") as handle:
        handle.truncate(4 << 30)                     # 4 GB, sparse
    with memory_cap(), no_hang(HANG):
        status, _, err = run_cli("fig", "5", "--out", out)
    assert status == 0 and "1 rebuilt" in err
    assert (out / "fig05.csv").stat().st_size < 1 << 20


def test_a_folder_in_the_way_of_an_output_is_one_line_naming_it(tmp_path):
    out = tmp_path / "out"
    (out / "fig05.png").mkdir(parents=True)
    status, _, err = run_cli("fig", "5", "--out", out)
    assert status == 1 and "fig05.png" in one_line(err) and ".tmp" not in err
    assert sorted(p.name for p in out.iterdir()) == ["fig05.png"]


@pytest.mark.parametrize("payload", [
    [{"figure": "5", "curve": 3}], [1, 2], "x", [{"figure": 5}],
    [{"figure": 5, "curve": "A", "quantity": "A", "verification": "1e-9", "validation": None,
      "spherical": None, "measure": "m", "note": ""}]])
def test_a_corrupted_verify_entry_means_verify_again(tmp_path, payload):
    import json

    out = tmp_path / "v"
    assert run_cli("verify", "5", "--out", out, "-q")[0] == 0
    manifest = json.loads((out / MANIFEST_NAME).read_text())
    good = manifest["entries"]["verify-5"]["payload"]
    manifest["entries"]["verify-5"]["payload"] = payload
    (out / MANIFEST_NAME).write_text(json.dumps(manifest))
    status, _, err = run_cli("verify", "5", "--out", out)
    assert status == 0 and "1 computed, 0 up to date" in err, err
    again = json.loads((out / MANIFEST_NAME).read_text())["entries"]["verify-5"]["payload"]
    assert again == good


def test_a_check_reads_back_from_its_dict_and_nothing_else():
    """Check.from_dict: what asdict wrote comes back equal (an int where a float belongs is a
    float); a wrong type, a missing or extra key, a non-mapping give None."""
    from dataclasses import asdict, fields

    from glidecli.results import CHECK_FIELDS, Check

    assert CHECK_FIELDS == {f.name for f in fields(Check)}
    full = Check(12, "C = 100", "u", 1e-11, None, spherical=0.352, measure="m", note="n",
                 family_value=100.0, key="u_over_sqrt2C")
    assert Check.from_dict(asdict(full)) == full
    whole = Check.from_dict({**asdict(full), "validation": 2, "family_value": None})
    assert whole is not None and whole.validation == 2.0 and type(whole.validation) is float
    for change in ({"figure": True}, {"figure": 12.0}, {"figure": "12"}, {"curve": 3},
                   {"verification": "1e-9"}, {"spherical": False}, {"key": None}):
        assert Check.from_dict({**asdict(full), **change}) is None, change
    assert Check.from_dict({k: v for k, v in asdict(full).items() if k != "key"}) is None
    assert Check.from_dict({**asdict(full), "extra": 1}) is None
    assert Check.from_dict([asdict(full)]) is None


# --------------------------------------------------------------------------- 12: leftovers
def test_a_failed_write_leaves_no_new_folder_and_no_temporary(tmp_path, monkeypatch):
    import glidecli.writers.atomic as atomic
    from glidecli.interrupts import Interrupted

    calls = []

    def replace(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise Interrupted()                    # Ctrl-C between two renames
        os.rename(src, dst)

    monkeypatch.setattr(atomic.os, "replace", replace)
    out = tmp_path / "new" / "folder"
    status, _, err = run_cli("fig", "5", "--out", out, "--format", "png", "--format", "svg")
    assert status == 130
    assert not (tmp_path / "new").exists() or not any(
        p.name.endswith(".tmp") for p in (tmp_path / "new").rglob("*"))
    monkeypatch.undo()
    full = tmp_path / "full"
    full.mkdir()
    (full / "fig05.csv").write_text("old")

    def no_space(fd, data):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "fdopen", lambda fd, mode: _Failing(fd))
    status, _, err = run_cli("fig", "5", "--out", tmp_path / "made")
    assert status == 1 and not (tmp_path / "made").exists()
    assert ".tmp" not in one_line(err) and "fig05" in err


def test_an_output_folder_that_cannot_be_made_is_named_as_such(tmp_path, monkeypatch):
    """The folder itself failing (mkdir: no space) is said so, and nothing is left; a failed
    file write (above) names its file instead."""
    import glidecli.writers.atomic as atomic

    def no_space(folder, *args, **kwargs):
        raise OSError(28, "No space left on device", folder)

    monkeypatch.setattr(atomic.os, "makedirs", no_space)
    status, _, err = run_cli("fig", "5", "--out", tmp_path / "made")
    assert status == 1 and not (tmp_path / "made").exists()
    line = one_line(err)
    assert "cannot create the output folder: No space left on device" in line, line
    assert "fig05" not in line


class _Failing:
    def __init__(self, fd):
        os.close(fd)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def write(self, data):
        raise OSError(28, "No space left on device")


def test_temporaries_of_a_killed_run_are_swept(tmp_path, fig5_build):
    out = _built(tmp_path, fig5_build)
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()
    stale = out / f".fig05.csv.{dead}.abcd1234.tmp"
    stale.write_text("half")
    past = time.time() - 3600
    os.utime(stale, (past, past))
    mine = out / f".fig05.csv.{os.getpid()}.abcd1234.tmp"      # this process: kept
    mine.write_text("mine")
    os.utime(mine, (past, past))
    assert run_cli("fig", "5", "--out", out, "--force", "-q")[0] == 0
    assert not stale.exists() and mine.exists()


# --------------------------------------------------------------------------- 2, 5, 8: the case file
@pytest.mark.parametrize("key", ["vehicle.ballistic_coefficient", "entry.speed", "name",
                                 "planet.model", "units", "samples", "stop.time"])
def test_an_alias_bomb_in_a_case_file_is_one_short_line(tmp_path, key):
    block, _, field = key.rpartition(".")
    lines = {"vehicle": "vehicle: {ballistic_coefficient: BOMB}",
             "entry": "entry: {altitude: 120000, speed: BOMB, flight_path_angle_deg: -30}"}
    text = CASE if block != "vehicle" and block != "entry" else ""
    if block == "vehicle":
        text = lines["vehicle"] + "\n" + CASE.splitlines()[1] + "\n"
    elif block == "entry":
        text = CASE.splitlines()[0] + "\n" + lines["entry"] + "\n"
    elif block:
        text += f"{block}: {{{field}: BOMB}}\n"
    else:
        text += f"{field}: BOMB\n"
    path = case_file(tmp_path, text.replace("BOMB", alias_bomb(levels=8)))
    assert len(path.read_text()) < 600
    with memory_cap(), no_hang(HANG):
        status, _, err = run_cli("simulate", path, "--out", tmp_path / "o")
    line = one_line(err)
    assert status == 2 and f"{key}:" in line and len(line) < len(str(path)) + 400, line
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("text,key", [
    ("vehicle: {ballistic_coefficient: " + "9" * 401 + "}\n" + CASE.splitlines()[1] + "\n",
     "vehicle.ballistic_coefficient"),
    (CASE + "samples: " + "9" * 401 + "\n", "samples"),
    (CASE + "stop: {time: " + "9" * 401 + "}\n", "stop.time"),
    (CASE + "stop: {time: 1.0e-300}\n", "stop.time"),
    (CASE + "name: " + "x" * 20_001 + "\n", "name"),
])
def test_allowed_looking_input_is_a_clear_error(tmp_path, text, key):
    with no_hang(HANG):
        status, _, err = run_cli("simulate", case_file(tmp_path, text), "--out", tmp_path / "o")
    assert status == 2 and f" {key}: " in one_line(err), err


def test_a_spec_or_case_file_too_large_is_refused_from_its_size(tmp_path):
    big = tmp_path / "big.yaml"
    with open(big, "w") as handle:
        handle.write("# " + "x" * 1_100_000 + "\n")
    with memory_cap(1 << 28), no_hang(HANG):
        status, _, err = run_cli("list", "--spec", big)
        assert status == 2 and "longer than 1,000,000 bytes" in one_line(err)
        status, _, err = run_cli("simulate", big, "--out", tmp_path / "o")
        assert status == 2 and "longer than 100,000 bytes" in one_line(err)


def test_a_case_name_that_is_not_mathtext_still_draws(tmp_path):
    path = case_file(tmp_path, "name: '$\\frac$ and $x'\n" + CASE)
    status, out, err = run_cli("simulate", path, "--out", tmp_path / "o", "-q")
    assert status == 0, err
    assert (tmp_path / "o" / "case.png").read_bytes()[:4] == b"\x89PNG"


def test_no_overflow_far_below_the_ground_and_no_infinite_closed_form(tmp_path):
    steep = ("atmosphere: {model: exponential, rho0: 1.225, scale_height: 100}\n"
             "vehicle: {ballistic_coefficient: 100}\n"
             "entry: {altitude: 20000, speed: 30000, flight_path_angle_deg: -90}\n")
    skip = (ROOT / "examples" / "skip_vehicle.yaml").read_text().replace(
        "altitude: 100000, speed", "altitude: 1000000, speed").replace(
        "flight_path_angle_deg: -6", "flight_path_angle_deg: -1.0e-9")
    assert "1000000" in skip
    for name, text in (("steep", steep), ("far", skip)):
        path = case_file(tmp_path, text, f"{name}.yaml")
        status, out, err = run_cli("simulate", path, "--out", tmp_path / name, "--summary",
                                   "csv", "-q")
        assert status == 0, err
        body = (tmp_path / name / f"{name}-summary.csv").read_text().lower()
        assert "inf" not in body and "nan" not in body


# --------------------------------------------------------------------------- 3: the apex
def test_a_vertical_climb_turns_over_at_its_apex_as_sec_4_3_says(tmp_path):
    """Zero lift, homogeneous atmosphere, straight up: the flat model against Sec. 4.3 worked
    out here from the report's (a) and (b): u = V/V_R with V_R^2 = 2 beta g/rho; to the apex
    tau = arctan u1, eta_apex - eta1 = ln(1 + u1^2)/2; falling from rest
    1 - u^2 = exp(-2 drop), tau = artanh u."""
    from glidecli.simulation.case import parse_case
    from glidecli.simulation.run import run_model

    beta, rho, g, h1, V1 = 100.0, 1.225, 9.80665, 1000.0, 100.0
    case = parse_case(f"atmosphere: {{model: homogeneous, rho: {rho}}}\n"
                      f"vehicle: {{ballistic_coefficient: {beta}}}\n"
                      f"entry: {{altitude: {h1}, speed: {V1}, flight_path_angle_deg: 90}}\n"
                      "planet: {model: flat}\nstop: {ceiling: 1.0e+6}\n")
    run = run_model(case, "flat")
    VR = math.sqrt(2 * beta * g / rho)
    u1, length, T = V1 / VR, VR ** 2 / g, VR / g
    h_apex = h1 + 0.5 * length * math.log(1 + u1 ** 2)
    t_apex = T * math.atan(u1)
    u_end = math.sqrt(-math.expm1(-2 * h_apex / length))
    t_end = t_apex + T * math.atanh(u_end)
    apex = [n for n in run.notes if "apex" in n]
    assert apex and run.terminated_by == "ground"
    assert abs(run.end["V"] / (u_end * VR) - 1) < 1e-9
    assert abs(run.end["t"] / t_end - 1) < 1e-9
    assert run.V.min() >= 0.0 and abs(run.h.max() / h_apex - 1) < 1e-6
    assert set(run.gamma.round(12)) == {round(math.pi / 2, 12), round(-math.pi / 2, 12)}
    assert run.x.max() == 0.0


# --------------------------------------------------------------------------- 6, 7: order, names
@pytest.fixture
def no_runs(monkeypatch):
    """Fail if any case is integrated or any map cell computed."""
    import glidecli.simulation.run as run
    import glidecli.simulation.validity as validity

    def forbidden(*a, **k):
        raise AssertionError("integrated before every input was checked")

    monkeypatch.setattr(run, "simulate_case", forbidden)
    monkeypatch.setattr(validity, "_cell", forbidden)


@pytest.mark.parametrize("out,status,words", [("", 2, "--out: empty path"),
                                              ("/dev/null", 1, "not a folder")])
def test_simulate_checks_the_output_path_first(tmp_path, no_runs, out, status, words):
    path = case_file(tmp_path, CASE)
    for args in ([path], ["--map"]):
        code, _, err = run_cli("simulate", *args, "--out", out)
        assert code == status and words in one_line(err)


def test_simulate_checks_every_case_file_first(tmp_path, no_runs):
    good = case_file(tmp_path, CASE, "good.yaml")
    bad = case_file(tmp_path, CASE.replace("300", "-1"), "bad.yaml")
    status, _, err = run_cli("simulate", good, bad, "--out", tmp_path / "o")
    assert status == 2 and "bad.yaml:1: vehicle.ballistic_coefficient" in one_line(err)


@pytest.mark.parametrize("names,words", [(("x.yaml", "x-summary.yaml"), "x-summary.csv"),
                                         (("fig05.yaml",), "glidecli's own files"),
                                         (("a.yaml", "a.yaml"), "given twice")])
def test_colliding_output_names_are_refused_before_any_work(tmp_path, no_runs, names, words):
    paths = [case_file(tmp_path, CASE, n) for n in dict.fromkeys(names)]
    paths += paths[:len(names) - len(paths)]
    status, _, err = run_cli("simulate", *paths, "--out", tmp_path / "o")
    line = one_line(err)
    assert status == 2 and words in line, line
    if len(set(names)) == 2:
        assert names[0] in line and names[1] in line


# --------------------------------------------------------------------------- 4: signals
def test_a_signal_python_swallowed_still_ends_the_run(tmp_path, monkeypatch):
    """A SIGINT whose KeyboardInterrupt-like exception is raised inside a weakref callback is
    printed-and-ignored by Python; the pending flag ends the run at the next checkpoint: exit
    130, nothing written, no 'Exception ignored' traceback."""
    import weakref

    import glidecli.interrupts as interrupts
    import glidecli.pipeline as pipeline

    real = pipeline.render_figure

    class Node:
        pass

    def render(*args, **kwargs):
        node = Node()
        # the handler raises inside the callback, as when Ctrl-C lands there: Python swallows
        ref = weakref.ref(node, lambda _: interrupts._handler(signal.SIGINT, None))
        del node
        assert ref() is None
        return real(*args, **kwargs)

    monkeypatch.setattr(pipeline, "render_figure", render)
    status, _, err = run_cli("fig", "5", "6", "--out", tmp_path / "o")
    assert status == 130 and "interrupted" in err and "Exception ignored" not in err, err
    assert not (tmp_path / "o").exists()


def _handles_sigterm(pid):
    """Whether process ``pid`` catches SIGTERM (glidecli's own handler: Python leaves it at
    the default), read from /proc/PID/status."""
    try:
        with open(f"/proc/{pid}/status") as status:
            caught = next(line for line in status if line.startswith("SigCgt:"))
    except (OSError, StopIteration):
        return False
    return bool(int(caught.split()[1], 16) >> (signal.SIGTERM - 1) & 1)


@pytest.mark.slow
@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="needs /proc")
def test_an_early_signal_never_prints_a_traceback(tmp_path):
    """SIGINT, SIGTERM and SIGHUP from the moment glidecli's handlers are in place (before it
    imports click, yaml, numpy): one line, 130/143/129 (or 0 had it finished), never a
    traceback.  (A signal while the interpreter itself starts is Python's, before any code
    of ours.)"""
    for k in range(12):
        sig = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)[k % 3]
        proc = subprocess.Popen([str(EXE), "fig", "5", "--out", str(tmp_path / f"o{k}")],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        with no_hang(HANG):
            while not _handles_sigterm(proc.pid) and proc.poll() is None:
                time.sleep(0.001)
        time.sleep(0.02 * k)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=HANG)
        assert proc.returncode in (0, 128 + sig), (k, proc.returncode, err)
        assert b"Traceback" not in err and b"Exception ignored" not in err, err


# --------------------------------------------------------------------------- 10: standard output
@pytest.mark.slow
@pytest.mark.parametrize("how", ["full", "latin-1"])
def test_standard_output_trouble_is_one_line(how):
    env = dict(os.environ)
    if how == "latin-1":
        env["PYTHONIOENCODING"] = "latin-1"
        stdout = subprocess.DEVNULL
    else:
        stdout = open("/dev/full", "w")
    proc = subprocess.run([str(EXE), "list"], stdout=stdout, stderr=subprocess.PIPE,
                          text=True, env=env, timeout=HANG)
    assert proc.returncode == 1
    assert "cannot write to standard output" in one_line(proc.stderr)


# --------------------------------------------------------------------------- 13: what shows
def test_the_section_as_written_is_what_shows_and_what_the_key_sees(tmp_path):
    from glidecli.spec import default_spec_text

    text = default_spec_text()
    first = text.index('section: "4.2"')
    spec = tmp_path / "s.yaml"
    spec.write_text(text[:first] + "section: 4.10" + text[first + len('section: "4.2"'):])
    status, out, _ = run_cli("list", "--spec", spec)
    assert status == 0 and "Sec. 4.10" in out.splitlines()[0]
    out_dir = tmp_path / "o"
    assert run_cli("fig", "1", "--spec", spec, "--out", out_dir, "-q")[0] == 0
    spec.write_text(text[:first] + "section: 4.100" + text[first + len('section: "4.2"'):])
    status, _, err = run_cli("fig", "1", "--spec", spec, "--out", out_dir)
    assert status == 0 and "1 rebuilt" in err           # 4.10 == 4.100 as numbers, not as text


# ------------------------------------------------------------------------ 5: a random-case fuzzer
def _log_uniform(lo, hi):
    from hypothesis import strategies as st

    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: float(f"{10 ** e:.6g}"))


def _cases():
    """Case files anywhere within the documented bounds (docs/SIMULATE.md), in SI."""
    from hypothesis import strategies as st

    atmosphere = st.one_of(
        st.builds(lambda r, h: f"{{model: exponential, rho0: {r!r}, scale_height: {h!r}}}",
                  _log_uniform(1e-9, 100.0), _log_uniform(100.0, 1e6)),
        st.builds(lambda r: f"{{model: homogeneous, rho: {r!r}}}", _log_uniform(1e-9, 100.0)),
        st.just("{model: us1976}"), st.just("{model: none}"))
    return st.builds(
        lambda planet, radius, g0, atm, beta, E, h, V, angle, time: (
            f"planet: {{model: {planet}, radius: {radius!r}, g0: {g0!r}}}\n"
            f"atmosphere: {atm}\nvehicle: {{ballistic_coefficient: {beta!r}, "
            f"lift_to_drag: {E!r}}}\nentry: {{altitude: {h!r}, speed: {V!r}, "
            f"flight_path_angle_deg: {angle!r}}}\nstop: {{time: {time!r}}}\nsamples: 21\n"),
        st.sampled_from(["flat", "spherical", "both"]), _log_uniform(1e5, 1e9),
        _log_uniform(0.01, 100.0), atmosphere, _log_uniform(1e-3, 1e7),
        st.sampled_from([0.0, 0.3, 1.5, 20.0]), _log_uniform(1.0, 1e7),
        _log_uniform(0.1, 3e4), st.sampled_from([-90.0, -60.0, -5.0, -1e-9, 0.0, 30.0, 90.0]),
        _log_uniform(1e-3, 3600.0))


@pytest.mark.slow
@pytest.mark.fuzz
def test_random_cases_within_the_bounds_never_end_in_an_internal_error(tmp_path, monkeypatch):
    """Hypothesis draws case files across every documented bound: each one runs (exit 0, a
    summary without nan or inf) or is refused or fails cleanly (one line, exit 2 or 1), never
    an internal error or a traceback.  Each model's run is held to 2 s of work here."""
    import tempfile

    from hypothesis import HealthCheck, given, settings

    import glidecli.simulation.run as run

    monkeypatch.setattr(run, "WORK_SECONDS", 2.0)
    seen = {0: 0, 1: 0, 2: 0}

    @settings(max_examples=12 * FUZZ, deadline=None, derandomize=True, database=None,
              suppress_health_check=[HealthCheck.too_slow])
    @given(_cases())
    def check(text):
        folder = pathlib.Path(tempfile.mkdtemp(dir=tmp_path))
        path = case_file(folder, text)
        with no_hang(HANG):
            status, out, err = run_cli("simulate", path, "--out", folder / "o", "--summary",
                                       "csv", "-q")
        assert status in seen and "internal error" not in err and "Traceback" not in err, (
            text, err)
        seen[status] += 1
        if status == 0:
            body = (folder / "o" / "case-summary.csv").read_text().lower()
            assert "nan" not in body and "inf" not in body, text
        else:
            one_line(err)

    check()
    assert seen[0] >= 3 * FUZZ, seen          # most drawn cases run to the end


def test_the_report_key_sees_the_section_as_shown():
    from glidecli.report.cache import report_key
    from glidecli.spec import default_spec_text, load_spec

    def key(section):
        text = default_spec_text().replace('section: "4.2"', f"section: {section}", 1)
        return report_key(load_spec_text(text))

    def load_spec_text(text):
        import tempfile

        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as handle:
            handle.write(text)
        try:
            spec = load_spec(handle.name)
        finally:
            os.unlink(handle.name)
        spec.file = "same"
        return spec

    assert key("4") != key("4.0") and key("4.10") != key("4.1") and key("4") == key("4")


def test_a_case_name_reaches_the_terminal_with_its_controls_escaped(tmp_path):
    path = case_file(tmp_path, 'name: "bad\\x1b[2Jname\\u202e"\n' + CASE)
    status, out, _ = run_cli("simulate", path, "--out", tmp_path / "o", "-q")
    assert status == 0 and "\x1b" not in out and "\u202e" not in out
    assert out.startswith("bad\\x1b[2Jname\\u202e (SI units)")


def test_a_null_where_a_number_belongs_is_a_spec_error_not_an_internal_one(tmp_path):
    """'stop: null' passed the grid check, and the figure's own conditions then raised
    TypeError (found by mutating every key of the default spec)."""
    import re

    from glidecli.pipeline import validate_all
    from glidecli.spec import SpecError, default_spec_text, load_spec

    text = default_spec_text()
    figures_at = text.index("\nfigures:\n")
    stops = list(re.finditer(r"stop: [-0-9.e+]+", text))
    assert len(stops) > 10 and all(m.start() > figures_at for m in stops)
    for k, m in enumerate(stops):
        # the figure whose block holds this stop is validated (all 31 for each of the stops
        # cost ~10 CPU-s, and the others' conditions see no null)
        n = int(re.findall(r"(?m)^  (\d+):\s*$", text[:m.start()])[-1])
        path = tmp_path / f"s{k}.yaml"
        path.write_text(text[:m.start()] + "stop: null" + text[m.end():])
        spec = load_spec(path)
        try:
            validate_all(spec, [n])
        except SpecError as err:
            assert "stop" in (err.key or "") or "stop" in err.message, str(err)


# =========================================================================== round four (issue 32)
# --------------------------------------------------------------------------- a path not a file
def _reader(path, into):
    """Read the FIFO ``path`` to its end in a thread (the writer's open blocks until then)."""
    import threading

    def read():
        with open(path, "rb") as handle:
            into.append(handle.read())

    thread = threading.Thread(target=read, daemon=True)
    thread.start()
    return thread


def test_to_csv_writes_through_a_fifo_and_never_replaces_it(tmp_path):
    import stat

    import glidecli

    data = glidecli.figure(5)
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got: list = []
    thread = _reader(fifo, got)
    with no_hang(HANG):
        assert data.to_csv(fifo) == str(fifo)
        thread.join()
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)          # still the pipe
    assert got == [data.csv_text().encode("utf-8")]
    assert os.listdir(tmp_path) == ["pipe"]                # no temporary, no file beside it


def test_to_csv_writes_through_a_character_device(tmp_path):
    import stat

    import glidecli

    null = tmp_path / "null"
    try:
        os.mknod(null, stat.S_IFCHR | 0o666, os.makedev(1, 3))   # a /dev/null of our own
    except (PermissionError, AttributeError):
        pytest.skip("making a device node needs root")
    glidecli.figure(5).to_csv(null)
    assert stat.S_ISCHR(os.lstat(null).st_mode)
    assert os.listdir(tmp_path) == ["null"]


@pytest.mark.parametrize("name", ["fig05.png", "fig05.csv"])
def test_an_output_that_is_a_fifo_is_refused_not_replaced(tmp_path, name):
    import stat

    out = tmp_path / "out"
    out.mkdir()
    os.mkfifo(out / name)
    with no_hang(HANG):
        status, _, err = run_cli("fig", "5", "--out", out)
    assert status == 1
    line = one_line(err)
    assert f"{out / name}: cannot write" in line and "named pipe (FIFO)" in line, line
    assert ".tmp" not in line
    assert stat.S_ISFIFO(os.lstat(out / name).st_mode)
    assert os.listdir(out) == [name]                       # nothing else written either


def test_a_fifo_as_the_manifest_is_neither_read_nor_replaced(tmp_path, fig5_build):
    import stat

    out = _built(tmp_path, fig5_build)
    (out / MANIFEST_NAME).unlink()
    os.mkfifo(out / MANIFEST_NAME)
    with no_hang(HANG):
        status, _, err = run_cli("fig", "5", "--out", out)
    assert status == 0 and "1 rebuilt" in err
    assert stat.S_ISFIFO(os.lstat(out / MANIFEST_NAME).st_mode)


# --------------------------------------------------------------------------- closed stdout
@pytest.mark.slow
@pytest.mark.parametrize("args", [("--version",), ("list",), ("docs",), ("docs", "csv"),
                                  ("examples", "--out", "{tmp}/ex"),
                                  ("fig", "5", "--out", "{tmp}/f")])
def test_a_closed_standard_output_is_no_error(tmp_path, args):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in args]
    proc = subprocess.run([str(EXE), *argv], stdin=subprocess.DEVNULL, stderr=subprocess.PIPE,
                          text=True, timeout=HANG, preexec_fn=lambda: os.close(1))
    assert proc.returncode == 0, proc.stderr
    assert "internal error" not in proc.stderr and "Traceback" not in proc.stderr
    if args[0] == "fig":
        assert sorted(os.listdir(tmp_path / "f")) == [MANIFEST_NAME, "fig05.csv", "fig05.png"]


# --------------------------------------------------------------------------- the manifest
def _manifest(out):
    import json

    return json.loads((out / MANIFEST_NAME).read_text())


def _save_manifest(out, data):
    import json

    (out / MANIFEST_NAME).write_text(json.dumps(data))


@pytest.mark.parametrize("keep", [["fig05.csv"], []])
def test_a_manifest_listing_fewer_files_never_hides_a_missing_one(tmp_path, fig5_build, keep):
    out = _built(tmp_path, fig5_build)
    data = _manifest(out)
    files = data["entries"]["5"]["files"]
    data["entries"]["5"]["files"] = {k: v for k, v in files.items() if k in keep}
    _save_manifest(out, data)
    (out / "fig05.png").unlink()
    status, _, err = run_cli("fig", "5", "--out", out)
    assert status == 0 and "1 rebuilt" in err, err
    assert (out / "fig05.png").is_file()


def test_a_manifest_without_the_overlay_csv_rebuilds_it(tmp_path):
    out = tmp_path / "out"
    assert run_cli("fig", "4", "--overlay", "--out", out, "-q")[0] == 0
    data = _manifest(out)
    del data["entries"]["4"]["files"]["fig04-overlay.csv"]
    _save_manifest(out, data)
    (out / "fig04-overlay.csv").unlink()
    status, _, err = run_cli("fig", "4", "--overlay", "--out", out)
    assert status == 0 and "1 rebuilt" in err, err
    assert (out / "fig04-overlay.csv").is_file()


@pytest.mark.parametrize("how", ["bytes", "entries"])
def test_a_tampered_manifest_larger_than_glidecli_writes_is_no_manifest(tmp_path, fig5_build, how):
    out = _built(tmp_path, fig5_build)
    data = _manifest(out)
    if how == "bytes":        # a valid entry, and 5 MB of padding beside it
        data["padding"] = "x" * (5 << 20)
    else:                     # 5000 entries: more than any build of glidecli has
        data["entries"].update({f"x{i}": data["entries"]["5"] for i in range(5000)})
    _save_manifest(out, data)
    with memory_cap(400 << 20):
        status, _, err = run_cli("fig", "5", "--out", out)
    assert status == 0 and "1 rebuilt" in err, err


# --------------------------------------------------------------------------- exit 0 with nonsense
@pytest.mark.parametrize("units,radius,shown", [
    ("SI", "1.0e-30", "must lie in [0.001, 100] m, got 1e-30"),
    ("SI", "5.0e-324", "must lie in [0.001, 100] m, got 4.94066e-324"),
    ("SI", "0.0009", "must lie in [0.001, 100] m"),
    ("SI", "101", "must lie in [0.001, 100] m"),
    ("english", "0.003", "must lie in [0.00328084, 328.084] ft"),
    ("english", "330", "must lie in [0.00328084, 328.084] ft"),
])
def test_the_nose_radius_is_bounded_physically_in_the_files_units(tmp_path, no_runs, units,
                                                                   radius, shown):
    text = (f"units: {units}\nvehicle: {{ballistic_coefficient: 300, nose_radius: {radius}}}\n"
            "entry: {altitude: 120000, speed: 7000, flight_path_angle_deg: -30}\n")
    status, _, err = run_cli("simulate", case_file(tmp_path, text), "--out", tmp_path / "o")
    line = one_line(err)
    assert status == 2 and " vehicle.nose_radius: " in line and shown in line, line
    assert "Sutton-Graves" in line                     # the reason, not only the range


@pytest.mark.parametrize("value", ["nan", "NaN", "inf", "-inf", "+Infinity", "1e400"])
@pytest.mark.parametrize("source", ["option", "environment"])
def test_a_float_option_refuses_nan_and_infinities(tmp_path, no_runs, monkeypatch, value,
                                                   source):
    args = ["simulate", case_file(tmp_path, CASE), "--out", tmp_path / "o"]
    if source == "option":
        args += ["--max-load", value]
    else:
        monkeypatch.setenv("GLIDECLI_SIMULATE_MAX_LOAD", value)
    status, out, err = run_cli(*args)
    line = one_line(err)
    assert status == 2 and "'--max-load'" in line and "not a finite number" in line, line
    if source == "environment":
        assert "GLIDECLI_SIMULATE_MAX_LOAD" in line
    assert out == "" and not (tmp_path / "o").exists()


# --------------------------------------------------------------------------- the Python API
@pytest.mark.parametrize("overrides,key,words", [
    ({"plot": {"xlabel": "$\\frac{$"}}, "figures.5.plot.xlabel", "not valid matplotlib mathtext"),
    ({"plot": {"legend_loc": "nowhere"}}, "figures.5.plot.legend_loc", "not a legend location"),
    ({"caption": "x" * 450}, "figures.5.caption", "at most 400"),
    ({"plot": {"xlabel": "$" + "{" * 60 + "x" + "}" * 60 + "$"}}, "figures.5.plot.xlabel",
     "mathtext nested too deeply"),
])
def test_overrides_are_validated_as_fig_validates_the_spec(overrides, key, words):
    import glidecli

    with pytest.raises(glidecli.SpecError) as caught:
        glidecli.figure(5, overrides=overrides)
    assert caught.value.key == key and words in str(caught.value), caught.value


def _shared_bomb(levels=12, width=10):
    node: list = ["lol"]
    for _ in range(levels):
        node = [node] * width                 # 10**12 leaves, a few hundred bytes in memory
    return node


def _cycle():
    node: dict = {"C": [30, 100]}
    node["family"] = node
    return node


CASE_TREE = {"vehicle": {"ballistic_coefficient": 300},
             "entry": {"altitude": 120000, "speed": 7000, "flight_path_angle_deg": -30}}


@pytest.mark.parametrize("call,words", [
    (lambda: __import__("glidecli").figure(5, overrides=_cycle()),
     "overrides['family'] contains itself"),
    (lambda: __import__("glidecli").figure(5, overrides={"notes": _shared_bomb()}),
     "overrides: more than 100,000 values"),
    (lambda: __import__("glidecli").simulate({**CASE_TREE, "notes": _shared_bomb()}),
     "case: more than 100,000 values"),
    (lambda: __import__("glidecli").simulate({**CASE_TREE, "vehicle": _cycle()}),
     "case['vehicle']['family'] contains itself"),
    (lambda: __import__("glidecli").figure(5, overrides={"notes": "x" * 10_000_000}),
     "overrides['notes']: more than 1,000,000 characters of text"),
    (lambda: __import__("glidecli").simulate({**CASE_TREE, "name": "n",
                                              "notes": ["y" * 600_000] * 2}),
     "case['notes'][1]: more than 1,000,000 characters of text"),
])
def test_cycles_and_shared_structure_bombs_are_refused_at_once(no_runs, call, words):
    with memory_cap(256 << 20), no_hang(HANG):
        with pytest.raises(ValueError) as caught:
            call()
    assert words in str(caught.value), caught.value


def test_threads_leave_the_warnings_filters_as_found():
    import warnings
    from concurrent.futures import ThreadPoolExecutor

    import glidecli

    glidecli.figure(6)                            # scipy's import adds its own filters once
    before = list(warnings.filters)
    with ThreadPoolExecutor(4) as pool:
        columns = list(pool.map(lambda n: glidecli.figure(n).columns, [5, 6] * 8))
    assert warnings.filters == before
    assert len({tuple(c) for c in columns}) == 2


@pytest.mark.parametrize("call,error,words", [
    (lambda g: g.simulate(CASE_TREE, name=""), ValueError, "name: expected a non-empty text"),
    (lambda g: g.simulate(CASE_TREE, name="   "), ValueError, "name: expected a non-empty"),
    (lambda g: g.simulate(CASE_TREE, name="x" * 201), ValueError, "name: at most 200"),
    (lambda g: g.simulate(CASE_TREE, name=5), TypeError, "name: expected text, got int"),
    (lambda g: g.simulate(CASE_TREE, max_load="5"), TypeError, "max_load: expected a number"),
    (lambda g: g.simulate(CASE_TREE, max_load=math.nan), ValueError, "max_load:"),
    (lambda g: g.verify(5, jobs=0), ValueError, "jobs: expected 1-64"),
    (lambda g: g.verify(5, jobs=True), TypeError, "jobs: expected an int"),
    (lambda g: g.verify(5, jobs=2.0), TypeError, "jobs: expected an int"),
    (lambda g: g.verify(5, jobs="2"), TypeError, "jobs: expected an int"),
    (lambda g: g.figure(__import__("numpy").array([5, 6])), TypeError, "n: expected a figure"),
])
def test_api_arguments_are_checked_as_the_docstrings_promise(no_runs, call, error, words):
    import glidecli

    with pytest.raises(error) as caught:
        call(glidecli)
    assert words in str(caught.value), caught.value


def test_simulation_plot_checks_its_figure_argument():
    import glidecli
    from glidecli.api import Simulation, Table

    empty = Table((), {})
    run = Simulation(None, {}, None, empty, empty, [])
    with pytest.raises(TypeError, match="figure: expected a matplotlib Figure or None"):
        run.plot(figure="fig.png")
    assert glidecli.Simulation is Simulation


def test_a_numpy_array_where_a_choice_is_expected_is_a_spec_error():
    import numpy as np

    import glidecli

    data = glidecli.figure(5, overrides={"plot": {"xscale": np.array("log")}})
    assert data.number == 5
    with pytest.raises(glidecli.SpecError) as caught:
        glidecli.figure(5, overrides={"plot": {"xscale": np.array(["log", "linear"])}})
    assert caught.value.key == "figures.5.plot.xscale"


# --------------------------------------------------------------------------- smaller ones
def _internal_error(monkeypatch):
    import glidecli.cli.common as cli

    def broken(*args, **kwargs):
        raise RuntimeError("a bug")

    monkeypatch.setattr(cli, "load_spec", broken)


@pytest.mark.parametrize("value", ["false", "no", "off", "0", "False", " OFF ", ""])
def test_glidecli_debug_false_keeps_tracebacks_off(monkeypatch, value):
    _internal_error(monkeypatch)
    monkeypatch.setenv("GLIDECLI_DEBUG", value)
    status, _, err = run_cli("list")
    assert status == 1 and "internal error: RuntimeError: a bug" in err, err
    assert "Traceback" not in err


@pytest.mark.parametrize("value", ["1", "true", "yes", "on", "Y"])
def test_glidecli_debug_true_shows_the_traceback(monkeypatch, value):
    _internal_error(monkeypatch)
    monkeypatch.setenv("GLIDECLI_DEBUG", value)
    with pytest.raises(RuntimeError, match="a bug"):
        run_cli("list")


@pytest.mark.parametrize("shell,words,cword", [
    *((shell, words, cword) for shell in ("bash", "zsh")
      for words, cword in (("glidecli fi", "x"), ("glidecli fi", ""), ("glidecli fi", None),
                           (None, "1"), (None, None))),
    ("fish", None, "fi"), ("fish", None, None)])      # fish: COMP_CWORD is the word's text
def test_completion_without_the_shells_variables_fails_silently(monkeypatch, shell, words,
                                                                cword):
    """(That completion itself works, through bash: tests/test_first_minute.py.)"""
    monkeypatch.setenv("_GLIDECLI_COMPLETE", f"{shell}_complete")
    for name, value in (("COMP_WORDS", words), ("COMP_CWORD", cword)):
        if value is None:
            monkeypatch.delenv(name, raising=False)
        else:
            monkeypatch.setenv(name, value)
    status, out, err = run_cli()
    assert (status, err) == (1, "") and "internal error" not in out


@pytest.mark.parametrize("instruction", ["tcsh_source", "bash_sourc", "bash", "x" * 500])
def test_completion_for_an_unknown_shell_is_one_line(monkeypatch, instruction):
    monkeypatch.setenv("_GLIDECLI_COMPLETE", instruction)
    status, out, err = run_cli()
    line = one_line(err)
    assert status == 1 and out == "" and "not a completion instruction" in line, line
    assert "_GLIDECLI_COMPLETE=" in line and len(line) < 300


def test_a_sighup_during_the_work_is_handled_as_sigterm(tmp_path, monkeypatch):
    """SIGHUP (a closed terminal) unwinds the run as SIGTERM does: status 129, one line,
    nothing written, no temporary."""
    import glidecli.interrupts as interrupts
    import glidecli.pipeline as pipeline

    real = pipeline.write_files

    def write_files(out, files, announce=None):
        handled = signal.getsignal(signal.SIGHUP) is interrupts._handler
        os.kill(os.getpid(), signal.SIGHUP if handled else signal.SIGTERM)   # (SIGHUP unhandled
        #                                                    would end the test run itself)
        return real(out, files, announce)

    monkeypatch.setattr(pipeline, "write_files", write_files)
    status, _, err = run_cli("fig", "5", "--out", tmp_path / "o")
    assert status == 129 and err.strip() == "glidecli: hung up", err
    assert not (tmp_path / "o").exists()
    assert signal.getsignal(signal.SIGHUP) is not interrupts._handler    # restored


@pytest.fixture
def no_figures(monkeypatch):
    """Fail if any figure is computed: the output path must be refused before the work."""
    import glidecli.pipeline as pipeline

    def forbidden(*a, **k):
        raise AssertionError("computed before the output folder was proven usable")

    monkeypatch.setattr(pipeline, "render_figure", forbidden)
    monkeypatch.setattr(pipeline, "parallel_map", forbidden)


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs /proc")
@pytest.mark.parametrize("out,words", [
    ("/proc/glidecli-x", "cannot create the output folder in /proc: "),
    ("/proc", "cannot write in the output folder: "),
    ("/proc/self/glidecli-x", "cannot create the output folder in /proc/self: "),
])
def test_a_kernel_file_system_is_refused_before_any_work(no_figures, out, words):
    status, _, err = run_cli("fig", "5", "--out", out)
    line = one_line(err)
    assert status == 1 and f"error: {out}: {words}" in line, line
    assert "File exists" not in line and ".tmp" not in line


def test_a_dangling_symlink_is_refused_before_any_work(tmp_path, no_figures):
    (tmp_path / "link").symlink_to(tmp_path / "gone")
    status, _, err = run_cli("fig", "5", "--out", tmp_path / "link")
    line = one_line(err)
    assert status == 1 and "a symbolic link to" in line and "which does not exist" in line, line
    assert "File exists" not in line
    assert sorted(os.listdir(tmp_path)) == ["link"]


def test_a_missing_folder_is_proven_and_left_missing(tmp_path, no_figures, monkeypatch):
    """The probe makes the missing folders and removes them again; a folder that cannot take
    a file (here: the probe file fails) is refused with the real reason before the work."""
    import tempfile

    def full(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(tempfile, "TemporaryFile", full)
    status, _, err = run_cli("fig", "5", "--out", tmp_path / "a" / "b")
    line = one_line(err)
    assert status == 1 and "cannot write in the output folder: No space left" in line, line
    assert os.listdir(tmp_path) == []


@pytest.mark.slow
@pytest.mark.skipif(not os.path.exists("/usr/bin/unshare"), reason="needs unshare(1)")
def test_a_read_only_mount_is_refused_before_any_work(tmp_path):
    """A read-only tmpfs in a mount namespace of the test's own (nothing on the machine)."""
    ro = tmp_path / "ro"
    ro.mkdir()
    script = (f"mount -t tmpfs -o ro tmpfs {ro} || exit 77; "
              f"{EXE} fig 5 --out {ro}/x; echo status $?; {EXE} fig 5 --out {ro}; echo status $?")
    proc = subprocess.run(["unshare", "-rm", "sh", "-c", script], capture_output=True,
                          text=True, timeout=HANG)
    if proc.returncode == 77 or "unshare failed" in proc.stderr:
        pytest.skip("no mount namespace here")
    assert proc.stdout.split() == ["status", "1", "status", "1"], proc.stdout + proc.stderr
    lines = proc.stderr.splitlines()
    assert lines == [f"glidecli: error: {ro}/x: cannot create the output folder in {ro}: "
                     "Read-only file system",
                     f"glidecli: error: {ro}: cannot write in the output folder: "
                     "Read-only file system"], lines


@pytest.mark.parametrize("args", [
    ("fig", "a" * 130_000),
    ("fig", "5", "--out", "o" * 130_000),
    ("fig", "5", "--format", "f" * 130_000),
    ("docs", "d" * 130_000),
    ("simulate", "c" * 130_000 + ".yaml"),
    ("list", "--spec", "s" * 130_000),
])
def test_an_error_line_is_capped_and_keeps_its_start_and_reason(tmp_path, no_runs, args):
    status, out, err = run_cli(*args)
    line = one_line(err)
    assert status in (1, 2) and len(line) <= 300 and "..." in line, len(line)
    assert line.startswith("glidecli: error: ") and out == ""


def test_a_capped_error_line_keeps_what_failed_and_why(tmp_path):
    status, _, err = run_cli("fig", "5", "--out", tmp_path / ("x" * 5000))
    line = one_line(err)
    assert status == 1 and len(line) <= 300, line
    assert "cannot create the output folder in" in line and "File name too long" in line


def test_a_temporary_that_cannot_be_made_is_never_named(tmp_path):
    import glidecli

    target = tmp_path / "missing" / "fig05.csv"
    with pytest.raises(FileNotFoundError) as caught:
        glidecli.figure(5).to_csv(target)
    assert caught.value.filename == str(target), caught.value.filename
    assert ".tmp" not in str(caught.value)


def test_a_case_file_whose_name_is_not_utf8_runs_with_the_name_escaped(tmp_path):
    name = os.fsdecode(b"caso\xff")                         # a Latin-1 name, as Python holds it
    path = case_file(tmp_path, CASE, name + ".yaml")
    out = tmp_path / "o"
    status, stdout, err = run_cli("simulate", path, "--out", out, "-q")
    assert status == 0, err
    assert "caso\\xff" in stdout and "internal error" not in err
    assert sorted(os.listdir(out)) == sorted(f"{name}{end}" for end in
                                             (".csv", ".png", "-summary.csv"))


@pytest.mark.slow
@pytest.mark.parametrize("command", ["simulate", "verify", "fig -v"])
def test_a_full_standard_output_leaves_the_folder_as_it_was(tmp_path, command):
    """The summary (the table), or -v's list of files, is printed and flushed before the
    files are written: a standard output that cannot take it (exit 1, one line) leaves no
    folder behind (issue 32: ``glidecli fig 5 -v --out D >/dev/full``)."""
    what = str(case_file(tmp_path, CASE)) if command == "simulate" else "5"
    command, *flags = command.split()
    with open("/dev/full", "w") as full:
        proc = subprocess.run([str(EXE), command, what, *flags, "--out", str(tmp_path / "o")],
                              stdout=full, stderr=subprocess.PIPE, text=True, timeout=HANG)
    assert proc.returncode == 1
    assert "cannot write to standard output: No space left on device" in one_line(proc.stderr)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("path,error,words", [
    (5, TypeError, "path: expected a str or os.PathLike, got int"),
    (None, TypeError, "path: expected a str or os.PathLike, got NoneType"),
    ("", ValueError, "path: expected a file name"),
    ("{tmp}", IsADirectoryError, "a folder: to_csv writes a file"),
])
def test_to_csv_checks_its_path(tmp_path, path, error, words):
    import glidecli

    data = glidecli.figure(5)
    with pytest.raises(error) as caught:
        data.to_csv(str(tmp_path) if path == "{tmp}" else path)
    assert words in str(caught.value)
    assert os.listdir(tmp_path) == []


def test_simulate_refuses_a_name_that_is_not_text_it_can_draw(no_runs):
    import glidecli

    with pytest.raises(ValueError, match="name: not valid text"):
        glidecli.simulate(CASE_TREE, name=os.fsdecode(b"caso\xff"))


def test_a_spec_whose_path_is_not_utf8_is_named_in_the_report_escaped():
    """The report named its spec as given: a path that is not UTF-8 failed the HTML's encode
    after the whole build (an internal error)."""
    from glidecli.report.content import provenance, spec_label

    path = os.fsdecode(b"/data/sp\xff.yaml")
    assert spec_label(path) == "/data/sp\\xff.yaml"
    assert dict(provenance(path))["spec"].encode("utf-8") == b"/data/sp\\xff.yaml"


def test_a_folder_another_run_makes_during_the_probe_is_no_error(tmp_path, monkeypatch):
    """Two runs into one missing folder: the other run's mkdir wins the race (here: it makes
    the folder just before ours), and ours goes on into it."""
    real = os.mkdir
    target = str(tmp_path / "o")
    raced = []

    def mkdir(path, *args, **kwargs):
        if os.fspath(path) == target and not raced:
            raced.append(path)
            real(path)                      # the other run
            raise FileExistsError(17, "File exists", path)
        return real(path, *args, **kwargs)

    monkeypatch.setattr(os, "mkdir", mkdir)
    status, _, err = run_cli("fig", "5", "--out", target, "-q")
    assert status == 0 and raced, err
    assert sorted(os.listdir(target)) == [MANIFEST_NAME, "fig05.csv", "fig05.png"]


def test_threads_leave_matplotlibs_rcparams_as_found():
    """The same class as warnings.filters: rc_context saves and restores all of rcParams,
    and overlapping threads left glidecli's style (font.size 9, svg.hashsalt) behind."""
    from concurrent.futures import ThreadPoolExecutor

    import matplotlib

    import glidecli

    data = glidecli.figure(5)
    data.plot()
    before = {k: str(v) for k, v in matplotlib.rcParams.items()}
    with ThreadPoolExecutor(4) as pool:
        axes = list(pool.map(lambda _: data.plot(), range(12)))
    after = {k: str(v) for k, v in matplotlib.rcParams.items()}
    assert {k for k in before if before[k] != after[k]} == set()
    assert len({ax.get_title() for ax in axes}) == 1
