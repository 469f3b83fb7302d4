"""The first minute of a new user: bare ``glidecli``, help for every option, shell completion
from a real bash, pipes closed by their reader, options from the environment, the README's
commands, the examples and documents shipped in the package, and text tables that never break
a word.  Real processes where the process is the point (completion, pipes, the bare command,
an installed wheel); in-process otherwise."""
import os
import re
import shutil
import subprocess
import sys
import textwrap
import zipfile

import click
import pytest
from helpers import EXE, ROOT, Recorder, run_cli

import glidecli
from glidecli.cli import cli

HANG = 120          # a hang guard for real processes, not a speed limit


def process(*args, env=None, **kwargs):
    assert EXE.exists(), "the glidecli console script is not installed"
    return subprocess.run([str(EXE), *map(str, args)], capture_output=True, text=True,
                          timeout=HANG, env=env, **kwargs)


def path_env():
    return {**os.environ, "PATH": f"{EXE.parent}{os.pathsep}{os.environ.get('PATH', '')}"}


# --------------------------------------------------------------------------- help
@pytest.mark.slow
def test_bare_glidecli_prints_the_whole_help_on_several_lines():
    proc = process()
    text = proc.stderr + proc.stdout
    assert proc.returncode == 2                     # click: a group without a command
    assert len(text.splitlines()) > 10, text
    assert text.startswith("Usage: glidecli [OPTIONS] COMMAND") and "Commands:" in text
    for name in cli.commands:
        assert re.search(rf"^  {name}\s", text, re.M), name
    assert "glidecli: error" not in text


def test_help_and_version_behave_as_click_documents():
    status, out, err = run_cli("--help")
    assert status == 0 and out.startswith("Usage: glidecli") and err == ""
    status, out, err = run_cli("--version")
    assert status == 0 and out == f"glidecli {glidecli.__version__}\n"
    status, out, err = run_cli("fig", "--nosuch")
    assert status == 2 and "No such option '--nosuch'" in err and len(err.splitlines()) == 1


def test_every_option_of_every_command_has_a_help_text():
    ctx = click.Context(cli, info_name="glidecli")
    for name, command in cli.commands.items():
        text = command.get_help(click.Context(command, info_name=name, parent=ctx))
        for param in command.params:
            if isinstance(param, click.Option):
                assert param.help and param.help.strip(), f"{name} {param.opts}"
                for opt in param.opts:
                    assert opt in text, f"{name} --help does not name {opt}"
        assert command.help and command.short_help, name


# --------------------------------------------------------------------------- completion
BASH = shutil.which("bash")


@pytest.mark.slow
@pytest.mark.skipif(BASH is None, reason="no bash")
def test_bash_completion_from_the_sourced_script():
    """The script click generates, sourced in a real bash, completes commands, options,
    formats and figure numbers (COMP_WORDS/COMP_CWORD as bash sets them)."""
    script = textwrap.dedent("""\
        eval "$(_GLIDECLI_COMPLETE=bash_source glidecli)"
        complete -p glidecli
        ask() { COMPREPLY=(); COMP_WORDS=("$@"); COMP_CWORD=$(( $# - 1 ));
                _glidecli_completion glidecli; echo "${COMPREPLY[*]}"; }
        ask glidecli f
        ask glidecli fig --format ''
        ask glidecli verify --format ''
        ask glidecli fig 2
        ask glidecli fig --ov
        ask glidecli docs ''
        """)
    proc = subprocess.run([BASH, "--norc", "--noprofile", "-c", script], capture_output=True,
                          text=True, timeout=HANG, env=path_env())
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("complete ") and "_glidecli_completion" in lines[0]
    assert lines[1].split() == ["fig"]
    assert lines[2].split() == ["png", "svg", "pdf"]
    assert lines[3].split() == ["text", "markdown", "csv"]
    assert lines[4].split() == ["2"] + [str(n) for n in range(20, 30)]
    assert lines[5].split() == ["--overlay"]
    assert lines[6].split() == ["csv", "simulate", "nomenclature", "errata"]


@pytest.mark.slow
@pytest.mark.parametrize("shell", ["zsh", "fish"])
def test_zsh_and_fish_completion_scripts(shell):
    proc = process(env={**os.environ, "_GLIDECLI_COMPLETE": f"{shell}_source"})
    assert proc.returncode == 0 and proc.stderr == ""
    assert f"_GLIDECLI_COMPLETE={shell}_complete" in proc.stdout


# --------------------------------------------------------------------------- pipes
def _pipe_runs(command, times, tmp_path):
    """``times`` runs of ``COMMAND | head -1`` in a real shell: [(glidecli's status, its
    stderr)]."""
    script = tmp_path / "pipe.sh"
    script.write_text(f'for i in $(seq {times}); do\n'
                      f'  {command} 2>"$ERR" | head -1 >/dev/null\n'
                      '  echo "${PIPESTATUS[0]}"; cat "$ERR"; echo "--"\n'
                      'done\n')
    env = {**path_env(), "ERR": str(tmp_path / "stderr")}
    proc = subprocess.run([BASH, str(script)], capture_output=True, text=True, timeout=HANG * 3,
                          env=env, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    runs = [block.strip().split("\n", 1) for block in proc.stdout.split("--\n") if block.strip()]
    return [(int(r[0]), r[1] if len(r) > 1 else "") for r in runs]


@pytest.mark.slow
@pytest.mark.skipif(BASH is None, reason="no bash")
def test_a_closed_pipe_ends_quietly_every_time(tmp_path):
    """`glidecli list | head -1` and `glidecli verify --format text | head -1`, 20 times each:
    nothing on stderr (verify's summary line aside), status 0 whatever the timing."""
    runs = _pipe_runs("glidecli list", 20, tmp_path)
    assert runs == [(0, "")] * 20, runs
    assert run_cli("verify", "5", "--out", tmp_path / "v", "-q")[0] == 0    # cached below
    runs = _pipe_runs(f"glidecli verify 5 --format text -q --out {tmp_path / 'v'}", 20, tmp_path)
    assert runs == [(0, "")] * 20, runs


@pytest.mark.slow
@pytest.mark.parametrize("args", [["list"], ["docs", "csv"], ["--help"], ["columns"]])
def test_a_pipe_closed_before_the_first_write(args):
    """The reader is gone before glidecli writes a byte: every write fails (EPIPE), and still
    no message and status 0."""
    proc = subprocess.Popen([str(EXE), *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()
    err = proc.stderr.read()
    assert proc.wait(timeout=HANG) == 0 and err == b"", err


def test_a_closed_pipe_keeps_the_commands_own_status(monkeypatch, tmp_path):
    """A failed verification still exits 1 when the table's reader has gone (the verdict does
    not depend on the reader)."""
    import glidecli.cli.console as cli_module
    import glidecli.pipeline as pipeline
    from glidecli.results import Check

    def broken_echo(*args, err=False, **kwargs):
        if not err:
            raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(cli_module.click, "echo", broken_echo)
    bad = [Check(5, "A", "A", 1.0, None)]
    monkeypatch.setattr(pipeline, "verify_cached",
                        lambda *a, **k: (bad, pipeline.Outcome(rebuilt=[5])))
    status, out, err = run_cli("verify", "5", "--out", tmp_path)
    assert status == 1


# --------------------------------------------------------------------------- environment
def test_options_from_the_environment(monkeypatch, tmp_path):
    out = tmp_path / "from-env"
    monkeypatch.setenv("GLIDECLI_OUT", str(out))
    monkeypatch.setenv("GLIDECLI_FIG_DPI", "40")             # click's auto_envvar_prefix
    status, _, err = run_cli("fig", "5", "-q")
    assert status == 0, err
    png = (out / "fig05.png").read_bytes()
    assert int.from_bytes(png[16:20], "big") == 7 * 40       # 7 x 5 in at 40 dpi
    other = tmp_path / "flag"
    status, _, err = run_cli("fig", "5", "-q", "--out", other, "--dpi", "30")   # flag wins
    assert status == 0 and int.from_bytes((other / "fig05.png").read_bytes()[16:20], "big") == 210
    monkeypatch.setenv("GLIDECLI_FIG_DPI", "zero")
    status, _, err = run_cli("fig", "5")
    assert status == 2 and "dpi" in err.lower()


@pytest.mark.parametrize("variable, value, argv, option", [
    ("GLIDECLI_FIG_DPI", "zero", ("fig", "5"), "--dpi"),              # click's automatic name
    ("GLIDECLI_JOBS", "abc", ("all",), "--jobs"),                     # a shared, declared name
    ("GLIDECLI_SIMULATE_MAX_LOAD", "-1", ("simulate", "x.yaml"), "--max-load"),
    ("GLIDECLI_FIG_FORMAT", "jpg", ("fig", "5"), "--format"),
])
def test_a_bad_value_from_the_environment_names_its_variable(monkeypatch, tmp_path, variable,
                                                             value, argv, option):
    """The one error line names the variable that gave the bad value; the same value typed
    names the option alone (click would name a declared variable there too)."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv(variable, value)
    status, out, err = run_cli(*argv)
    assert status == 2 and out == ""
    assert f"'{option}' (from the environment variable {variable})" in err
    assert len(err.strip().splitlines()) == 1
    monkeypatch.delenv(variable)
    status, _, err = run_cli(*argv, f"{option}={value}")
    assert status == 2 and f"'{option}':" in err and "environment" not in err


def test_glidecli_out_moves_results_but_not_the_examples(monkeypatch, tmp_path):
    """GLIDECLI_OUT is the folder of results (figures, simulations); the examples, files of
    another kind, go to ./examples unless their own GLIDECLI_EXAMPLES_OUT or --out says."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("GLIDECLI_OUT", str(tmp_path / "results"))
    status, _, err = run_cli("examples", "-q")
    assert status == 0, err
    assert (tmp_path / "examples" / "capsule.yaml").is_file()
    assert not (tmp_path / "results").exists()
    monkeypatch.setenv("GLIDECLI_EXAMPLES_OUT", str(tmp_path / "mine"))
    status, _, err = run_cli("examples", "-q")
    assert status == 0 and (tmp_path / "mine" / "capsule.yaml").is_file()


# --------------------------------------------------------------------------- README
def _readme_commands():
    """(line, subcommand, [options]) of every command line of the README that runs glidecli:
    a code-block line or an inline code span starting with it (``$ ``, ``.venv/bin/`` or an
    environment assignment before it allowed), and a ``glidecli`` after ``|``, ``&&``, ``;``
    or ``$(`` in such a line."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    lines = []
    for block in re.findall(r"```[a-z]*\n(.*?)```", text, re.S):
        for line in block.splitlines():
            if re.match(r"\s+\[", line) and lines:      # a synopsis continued: [--opt] ...
                lines[-1] += " " + line.strip()
            else:
                lines.append(line)
    lines += re.findall(r"`([^`\n]*glidecli [^`\n]*)`", text)
    start = re.compile(r"^\s*(?:\$ )?(?:[A-Z_]+=\S+ )*(?:\S*/)?glidecli(\s.*)?$")
    found = []
    for line in lines:
        pieces = re.split(r"\s\|\s|&&|;|\$\(", line.split("  #")[0])
        for piece in pieces:
            m = start.match(piece)
            if not m or not m.group(1):
                continue
            words = m.group(1).split()
            if not re.fullmatch(r"[a-z][a-z-]*", words[0]):      # `glidecli --version`,
                continue                                          # `glidecli > file`
            options = [re.split(r"[=\]]", w.strip("[]"))[0] for w in words[1:]
                       if re.match(r"\[?-{1,2}[a-zA-Z]", w)]
            options = [o for part in options for o in part.split("|")]
            found.append((line.strip(), words[0], options))
    return found


def test_the_readme_names_only_commands_and_options_that_exist():
    found = _readme_commands()
    assert len(found) > 20
    names = {c.name for c in cli.commands.values()}
    for line, name, options in found:
        assert name in names, f"README: {line!r}: no command {name!r}"
        command = cli.commands[name]
        known = {o for p in command.params for o in (*p.opts, *p.secondary_opts)}
        known |= {"-h", "--help"}
        for option in options:
            assert option in known, f"README: {line!r}: {name} has no option {option}"
    mentioned = {name for _, name, _ in found}
    assert mentioned == names, names - mentioned       # every command is in the README


# --------------------------------------------------------------------------- shipped files
def test_examples_command_writes_the_shipped_case_files(tmp_path):
    from glidecli.resources import example_files

    shipped = example_files()
    assert sorted(shipped) == sorted(p.name for p in (ROOT / "examples").iterdir()
                                     if p.suffix in (".yaml", ".py"))
    out = tmp_path / "cases"
    status, _, err = run_cli("examples", "--out", out)
    assert status == 0, err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == shipped
    edited = out / "capsule.yaml"
    edited.write_text("# mine\n")
    status, _, err = run_cli("examples", "--out", out)
    assert status == 1 and "capsule.yaml" in err and "--force" in err
    assert edited.read_text() == "# mine\n"
    status, _, err = run_cli("examples", "--out", out, "--force", "-q")
    assert status == 0 and err == "" and edited.read_bytes() == shipped["capsule.yaml"]


def test_docs_command_prints_the_shipped_documents():
    from glidecli.datadict import csv_markdown
    from glidecli.resources import html_documentation

    status, out, _ = run_cli("docs")
    topics, site = out.split("\n\n")
    assert status == 0 and [line.split()[0] for line in topics.splitlines()] == [
        "csv", "simulate", "nomenclature", "errata"]
    assert site == html_documentation() + "\n"
    assert run_cli("docs", "csv")[1] == csv_markdown()
    for topic, path in (("simulate", "SIMULATE.md"), ("nomenclature", "NOMENCLATURE.md"),
                        ("errata", "ERRATA.md")):
        text = (ROOT / "glidecli" / "data" / path).read_text(encoding="utf-8")
        assert run_cli("docs", topic)[1] == text
    assert run_cli("docs", "nosuch")[0] == 2


def test_docs_says_where_the_html_documentation_is(tmp_path, monkeypatch):
    from glidecli import resources

    tree = tmp_path / "src"
    (tree / "docs" / "site").mkdir(parents=True)
    (tree / "docs" / "site" / "conf.py").write_text("")
    assert resources.html_documentation(tree) == (
        f"HTML documentation: not built yet; 'make docs-html' in {tree} builds it")
    index = tree / "docs" / "_build" / "html" / "index.html"
    index.parent.mkdir(parents=True)
    index.write_text("<html></html>")
    assert resources.html_documentation(tree) == f"HTML documentation: {index}"
    # installed (no source tree around the package): the declared URL, or how to build it
    monkeypatch.setattr(resources, "_declared_documentation_url", lambda: None)
    assert "'make docs-html'" in resources.html_documentation(tmp_path / "site-packages")
    monkeypatch.setattr(resources, "_declared_documentation_url", lambda: "https://d.example")
    assert resources.html_documentation(tmp_path / "site-packages") == (
        "HTML documentation: https://d.example")


def test_the_declared_documentation_url_is_the_metadatas(monkeypatch):
    from importlib import metadata

    from glidecli import resources

    class Meta:
        def __init__(self, urls):
            self.urls = urls

        def get_all(self, key):
            assert key == "Project-URL"
            return self.urls

    for urls, expected in ((None, None), (["Source, https://s.example"], "https://s.example"),
                           (["Source, https://s.example", "Documentation, https://d.example"],
                            "https://d.example")):
        monkeypatch.setattr(metadata, "metadata", lambda name, urls=urls: Meta(urls))
        assert resources._declared_documentation_url() == expected


@pytest.mark.slow
def test_an_installed_wheel_alone_runs_the_examples(tmp_path):
    """Build the wheel, install it into a folder of its own (no checkout on the path), then in
    an unrelated folder: `glidecli examples`, `glidecli simulate` on one of them, `docs`.  (The
    build is the one `pip wheel --no-build-isolation` runs: pyproject.toml's build backend,
    the test environment's setuptools (a test dependency), called in a process of its own
    from the checkout, without pip around it: no isolated build environment to create, no
    network.)"""
    wheels = tmp_path / "wheels"
    wheels.mkdir()
    backend = re.search(r'(?m)^build-backend = "([\w.]+)"',
                        (ROOT / "pyproject.toml").read_text()).group(1)
    build = subprocess.run([sys.executable, "-c",
                            f"import sys, {backend} as backend; backend.build_wheel(sys.argv[1])",
                            str(wheels)], cwd=ROOT, capture_output=True, text=True,
                           timeout=HANG * 3)
    assert build.returncode == 0, build.stderr
    (wheel,) = wheels.glob("glidecli-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    data = ROOT / "glidecli" / "data"
    for path in [*data.rglob("*.md"), *data.rglob("*.yaml"), ROOT / "glidecli" / "figures.yaml"]:
        assert str(path.relative_to(ROOT)) in names, path
    assert any(n.endswith("licenses/LICENSE") for n in names)
    site = tmp_path / "site"
    install = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q",
                              "--target", str(site), str(wheel)], capture_output=True,
                             text=True, timeout=HANG * 3)
    assert install.returncode == 0, install.stderr
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {**os.environ, "PYTHONPATH": str(site)}

    def glide(*args):
        return subprocess.run([sys.executable, "-m", "glidecli", *args], cwd=work, env=env,
                              capture_output=True, text=True, timeout=HANG)

    probe = glide("docs", "simulate")
    assert probe.returncode == 0 and "ballistic_coefficient" in probe.stdout, probe.stderr
    assert glide("examples", "-q").returncode == 0
    run = glide("simulate", "examples/capsule.yaml", "--summary", "csv", "-q")
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("quantity,unit,closed_form,flat,spherical")
    assert (work / "out" / "capsule-summary.csv").is_file()
    origin = glide("list")
    assert origin.returncode == 0 and "Sec. 4.4" in origin.stdout


# --------------------------------------------------------------------------- text tables
def _checks():
    from glidecli.results import Check

    long = ("validation: full Eqs. (45) from eta1 = 10, V1 = 26000 ft/s (u1 = 30.09), "
            "aerodynamic loads (Eq. 97); by gamma1: -40: 0.0435, -30: 0.0643, -20: 0.117")
    return [Check(1, "C = -2", "u(gamma)", 4.29e-12, 0.228, note="short"),
            Check(31, "E = 4", "alpha_low/u1^2 (plotted, K_L sigma1 dropped)", 5.86e-13, 0.602,
                  0.59, measure="max rel. dev.", note=long),
            Check(22, "gamma1 = -5 deg", "xi_total (Eq. 93)", 1e-11, 0.03, 0.02, note=long)]


@pytest.mark.parametrize("width", [50, 59, 60, 72, 80, 100, 120, 160])
def test_the_verify_table_wraps_at_spaces_only(width):
    from glidecli.writers import verify_table

    checks = _checks()
    text = verify_table.render(checks, "text", width=width)
    words_in = {w for row in verify_table.rows(checks) for cell in row for w in cell.split()}
    words_in |= {w for h in (verify_table.HEAD, verify_table.SHORT_HEAD) for w in h}
    words_out = {w for line in text.splitlines()[2:] for w in line.split()} - {"---"}
    assert words_out <= words_in, sorted(words_out - words_in)    # no word cut in two
    assert max(len(line) for line in text.splitlines()) <= width


def test_verify_prints_one_line_per_check_when_not_on_a_terminal(tmp_path):
    status, out, err = run_cli("verify", "5", "--out", tmp_path)    # stdout: not a terminal
    assert status == 1 or status == 0, err
    lines = out.splitlines()
    assert lines[0].startswith("fig  curve") and len(lines) == 2 + len(
        (tmp_path / "verify.csv").read_text().splitlines()) - 1


# --------------------------------------------------------------------------- progress
def test_progress_appears_only_on_a_terminal_and_never_with_quiet(monkeypatch, tmp_path):
    """A bar on a terminal; off one, a run shorter than the log's interval prints its summary
    alone (the log's lines: test_progress)."""
    import glidecli.cli.console as cli_module
    import glidecli.progress

    monkeypatch.setattr(glidecli.progress, "LOG_INTERVAL", 1e9)    # (a busy machine is slow)
    status, _, err = run_cli("fig", "5", "6", "--out", tmp_path / "a")
    assert status == 0 and err.splitlines() == [err.strip()] and "2 figures: 2 rebuilt" in err
    monkeypatch.setattr(cli_module, "isatty", lambda stream: True)
    status, _, err = run_cli("fig", "5", "6", "--out", tmp_path / "b")
    assert status == 0 and err.splitlines()[0].startswith("figures")    # click's bar
    status, _, err = run_cli("fig", "5", "6", "--out", tmp_path / "c", "-q")
    assert status == 0 and err == ""


def test_the_flat_earth_map_reports_its_progress():
    from glidecli.simulation.batch import run_map

    recorder = Recorder()
    files, text = run_map(summary="csv", progress=recorder, speed_ratios=(0.6, 1.0),
                          angles_deg=(-40.0,))
    assert recorder.phases == [["flat-Earth map", 2, 2]]
    assert sorted(files) == ["flat-earth-validity.csv", "flat-earth-validity.png"]


@pytest.mark.slow        # reads the session's report builds (conftest ``small``, ``full``)
def test_the_report_reports_every_phase(small, full):
    """A report hears of every phase, each step of it counted: the small report's build
    (helpers.SMALL: two figures, no map; its claims are the session's, reported done one by
    one as evaluate_all does) and the full report's PDF: its layout (each block of the
    errata, each table) and its pages."""
    from glidecli import report
    from glidecli.statements import all_claims

    recorder = small[3]
    labels = [p[0] for p in recorder.phases]
    assert labels == ["report: figures", "report: checks", "report: claims"]
    assert recorder.phases[0][1:] == [2, 2] and recorder.phases[1][1:] == [2, 2]
    assert recorder.phases[2][1:] == [len(all_claims())] * 2
    from glidecli.report.markdown import report_errata

    pages = report.pdf_page_count(full[0])
    layout = len(report_errata(full[0].errata)) + len(report.pdf_tables(full[0]))  # blocks, tables
    assert full.recorder.phases == [["report: PDF layout", layout, layout],
                                    ["report: PDF pages", pages, pages]]
