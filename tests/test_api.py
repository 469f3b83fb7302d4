"""The Python API (glidecli.api, re-exported from glidecli): the same data as the command line,
the same validation and messages, plots on the caller's Axes without pyplot, nothing written
unless asked; the example scripts run; the documentation site's generator and link checker."""
import csv
import os
import pathlib
import runpy
import sys

import helpers
import numpy as np
import pytest
import yaml
from helpers import evaluated_as, run_cli

import glidecli
from glidecli import api

ROOT = pathlib.Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"


def test_the_api_is_reexported_lazily_from_the_package():
    import subprocess

    code = ("import sys, glidecli; assert 'numpy' not in sys.modules; "
            "f = glidecli.figure; assert f is glidecli.api.figure; print('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.stdout.strip() == "ok", out.stderr
    for name in api.__all__:
        assert getattr(glidecli, name) is getattr(api, name)


def test_figure_to_pandas_equals_the_csv_of_glidecli_fig(tmp_path):
    status, _, err = run_cli("fig", "19", "--out", tmp_path, "-q")
    assert status == 0, err
    rows = list(csv.reader(open(tmp_path / "fig19.csv")))
    data = api.figure(19)
    frame = data.to_pandas()
    assert list(frame.columns) == rows[0] and len(frame) == len(rows) - 1
    from glidecli.writers.csvfile import format_number

    values = frame.to_numpy(dtype=float)
    for k, row in enumerate(rows[1:]):          # cell by cell: the CSV's 12 digits exactly
        assert [format_number(v) for v in values[k]] == row, k
        for j, cell in enumerate(row):
            if cell:
                assert abs(values[k, j] - float(cell)) <= 5e-12 * abs(float(cell))
    assert data.csv_text() == (tmp_path / "fig19.csv").read_text()
    assert data.units["h_at_max_ft"] == "ft" and data.units["C"] == "1"
    assert data.marks and all({"x", "y", "text"} <= set(m) for m in data.marks)


def test_plot_draws_on_the_given_axes_without_touching_pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    before = plt.get_fignums()
    figure = Figure()
    FigureCanvasAgg(figure)
    ax = figure.add_subplot(111)
    returned = api.figure(24).plot(ax)
    assert returned is ax and len(ax.get_lines()) >= 3 and ax.get_xscale() == "linear"
    assert ax.get_yscale() == "log" and "Fig. 24" in ax.get_title()
    assert plt.get_fignums() == before
    own = api.figure(5).plot()
    assert own.figure is not figure and own.get_lines()
    figure.canvas.draw()                       # it renders
    with pytest.raises(TypeError, match="ax"):
        api.figure(5).plot("axes")


def test_plot_without_axes_is_the_figure_glidecli_fig_writes(tmp_path):
    """FigureData.plot() draws through the writers' one figure factory: its Figure has the
    size and resolution of `glidecli fig 5`'s, and saved by matplotlib's own savefig (no
    glidecli style around it, savefig's default dpi: the figure's) it gives the very pixels
    of the PNG the command writes.  A notebook still shows it at NOTEBOOK_DPI."""
    import io

    import matplotlib.image

    status, _, err = run_cli("fig", "5", "--out", tmp_path, "-q")
    assert status == 0, err
    ax = api.figure(5).plot()
    assert ax.figure.dpi == glidecli.FIGURE_DPI and ax is ax.figure.axes[0]
    buffer = io.BytesIO()
    ax.figure.savefig(buffer, format="png")
    mine = matplotlib.image.imread(io.BytesIO(buffer.getvalue()), format="png")
    written = matplotlib.image.imread(tmp_path / "fig05.png")
    assert mine.shape == written.shape == (750, 1050, 4)      # 7 x 5 in at 150 dpi
    assert np.array_equal(mine, written)
    shown = matplotlib.image.imread(io.BytesIO(ax._repr_png_()), format="png")
    assert shown.shape[1] <= 700 < mine.shape[1]          # tight-cropped 7 in at 100 dpi


def test_the_dpi_defaults_are_the_packages_constants():
    """One source for each default resolution: `glidecli fig/all --help` shows FIGURE_DPI,
    `simulate/montecarlo --help` SIMULATE_DPI; the API's (FigureData.plot's Figure, above;
    MonteCarlo.plot's) and the run options' are the same constants."""
    import inspect
    import re

    from glidecli.options import RunOptions

    for command, dpi in (("fig", glidecli.FIGURE_DPI), ("all", glidecli.FIGURE_DPI),
                         ("simulate", glidecli.SIMULATE_DPI),
                         ("montecarlo", glidecli.SIMULATE_DPI)):
        status, out, err = run_cli(command, "--help")
        assert status == 0, err
        shown = re.search(r"--dpi\b.*?\[default:\s*(\d+)", out, re.S)
        assert shown and int(shown.group(1)) == dpi, (command, out)
    assert (glidecli.FIGURE_DPI, glidecli.SIMULATE_DPI, glidecli.NOTEBOOK_DPI) == (150, 120, 100)
    assert RunOptions().dpi == glidecli.FIGURE_DPI
    default = inspect.signature(api.MonteCarlo.plot).parameters["dpi"].default
    assert default == glidecli.NOTEBOOK_DPI


def test_simulate_history_is_the_time_history_csv_unrounded():
    """Simulation.history is built from the runs' arrays (no CSV written and parsed back):
    for the capsule (no lift), the lunar return (L/D 0.3, a heat-flux column) and the jet
    transport (a lifting glide, english units) every cell is the one of the time-history CSV
    `glidecli simulate` writes for these runs (history_csv; the files the command writes for
    every example: test_simulate_of_a_mapping_equals_glidecli_simulate_of_the_file), and each
    model's first row is the case file's entry, computed here from the file alone."""
    import io

    from glidecli.simulation.output import history_csv

    for name in ("capsule", "lunar_return", "jet_transport"):
        run = api.simulate(EXAMPLES / f"{name}.yaml")
        history_is_the_csv(run.history, list(csv.reader(io.StringIO(
            history_csv(run.case, run.runs)))), name)
        first_rows_are_the_entry(name, run.history)


def history_is_the_csv(history, rows, name):
    """A Simulation's history against its time-history CSV's ``rows``: the same columns in
    order, the model column's text, every number to the CSV's 12 printed digits (an empty
    field: NaN), both models there."""
    from glidecli.writers.csvfile import format_number

    assert list(history.columns) == rows[0] and len(history) == len(rows) - 1 > 100, name
    assert history["model"].tolist() == [r[0] for r in rows[1:]]
    assert {str(m) for m in history["model"]} == {"flat", "spherical"}
    for j, column in enumerate(rows[0][1:], start=1):
        values = history[column]
        assert values.dtype == np.float64, (name, column)
        cells = [r[j] for r in rows[1:]]
        assert [format_number(v) for v in values.tolist()] == cells, (name, column)
        printed = np.array([float(c) if c else np.nan for c in cells])
        assert np.allclose(values, printed, rtol=5e-12, atol=0, equal_nan=True), column


def first_rows_are_the_entry(name, history):
    """Each model's first row of a history, computed here from the case file alone (the
    units of the file, independently of glidecli): the entry state, q = rho V^2 / 2 of the
    exponential atmosphere, the deceleration D/W = q C_D S / W, the load factor
    sqrt(1 + E^2) D/W and the Sutton-Graves heat flux (k = 1.7415e-4 kg^0.5/m, W/cm^2)."""
    tree = yaml.safe_load((EXAMPLES / f"{name}.yaml").read_text())
    entry, vehicle, air = tree["entry"], tree["vehicle"], tree["atmosphere"]
    length, speed, pressure = {"SI": ("m", "m_s", "Pa"),
                               "english": ("ft", "ft_s", "lbf_ft2")}[tree["units"]]
    rho = air["rho0"] * np.exp(-entry["altitude"] / air["scale_height"])
    q = 0.5 * rho * entry["speed"] ** 2
    weight_per_area = vehicle.get("wing_loading") or (
        vehicle["mass"] * tree["planet"]["g0"] / vehicle["area"])
    decel = q * vehicle["cd"] / weight_per_area
    lift = vehicle.get("lift_to_drag", vehicle.get("cl", 0) / vehicle["cd"])
    expected = {"t_s": 0.0, f"downrange_{length}": 0.0, f"altitude_{length}": entry["altitude"],
                f"speed_{speed}": entry["speed"], "gamma_deg": entry["flight_path_angle_deg"],
                f"q_{pressure}": q, "decel_g": decel, "load_factor_g": decel * np.hypot(1, lift)}
    if "nose_radius" in vehicle:
        expected["heat_flux_W_cm2"] = (1.7415e-4 * np.sqrt(rho / vehicle["nose_radius"])
                                       * entry["speed"] ** 3 / 1e4)
    assert set(expected) == set(history.columns) - {"model"}, name
    for model in ("flat", "spherical"):
        first = history["model"].tolist().index(model)
        for column, value in expected.items():
            assert history[column][first] == pytest.approx(value, rel=1e-12, abs=1e-12), \
                (name, model, column)


def test_overrides_are_checked_as_the_spec_is():
    extra = api.figure(19, overrides={"family": {"C": [30, 3000]}})
    assert sorted(set(extra["C"])) == [30.0, 3000.0]
    with pytest.raises(api.SpecError) as info:
        api.figure(19, overrides={"family": {"C": [30, -5]}})
    assert info.value.key == "figures.19.family.C[1]" and "must be >= 1" in info.value.message
    with pytest.raises(TypeError, match="overrides"):
        api.figure(19, overrides=[1])


@pytest.mark.parametrize("call,words", [
    (lambda: api.figure("5"), "n: expected a figure number"),
    (lambda: api.figure(True), "n: expected a figure number"),
    (lambda: api.figure(5, spec=3), "spec: expected None, a path or a Spec"),
    (lambda: api.simulate(5), "case: expected a path or a mapping"),
    (lambda: api.verify("all"), "n: expected a figure number"),
])
def test_a_wrong_type_is_a_type_error_naming_the_parameter(call, words):
    with pytest.raises(TypeError, match=words):
        call()


def test_errors_are_the_clis_and_never_exit(tmp_path):
    with pytest.raises(ValueError, match="figure 32 does not exist"):
        api.figure(32)
    with pytest.raises(api.SpecError, match="no such spec file"):
        api.figure(5, spec=tmp_path / "missing.yaml")
    bad = {"vehicle": {"mass": -1, "area": 2, "cd": 1},
           "entry": {"altitude": 1e5, "speed": 7000, "flight_path_angle_deg": -30}}
    with pytest.raises(api.CaseFileError) as info:
        api.simulate(bad)
    assert str(info.value) == "<case>: vehicle.mass: must be > 0, got -1"
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump(bad))
    status, _, err = run_cli("simulate", tmp_path / "bad.yaml", "--out", tmp_path / "o")
    assert status == 2 and "vehicle.mass: must be > 0, got -1" in err
    assert issubclass(api.SpecError, api.InputError) and issubclass(api.CaseFileError,
                                                                     api.InputError)
    with pytest.raises(ValueError, match="max_load"):
        api.simulate(EXAMPLES / "capsule.yaml", max_load=0)


def test_nothing_is_written_unless_asked(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    api.figure(5)
    api.simulate(EXAMPLES / "homogeneous_zero_lift.yaml")
    assert list(tmp_path.iterdir()) == []
    path = api.figure(5).to_csv(tmp_path / "f.csv")
    assert pathlib.Path(path).read_text().startswith("u,A,B")


def test_to_pandas_without_pandas_says_how_to_get_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match=r"glidecli\[pandas\]"):
        api.figure(5).to_pandas()


@pytest.mark.slow
def test_simulate_of_a_mapping_equals_glidecli_simulate_of_the_file(examples_at_once):
    """Every shipped example, as a dict and as a file through the command line (all of them in
    one `glidecli simulate` for the session: conftest ``examples_at_once``): the same summary
    rows (the exact numbers of the summary CSV), and the history every cell of the
    time-history CSV the command wrote."""
    result, out = examples_at_once
    assert result.exit_code == 0, result.output
    from glidecli.writers.csvfile import format_number

    paths = sorted(EXAMPLES.glob("*.yaml"))
    assert paths == helpers.EXAMPLES and len(paths) >= 4
    for path in paths:
        tree = yaml.safe_load(path.read_text())
        tree.pop("corridor", None)       # its search is tested elsewhere; the summary is the same
        run = api.simulate(tree, name=tree.get("name", path.stem))
        written = list(csv.reader(open(out / f"{path.stem}-summary.csv")))
        got = [[q, u] + [format_number(float(v)) for v in values]     # every model's column
               for q, u, *values in zip(*(run.summary[k] for k in run.summary.columns))]
        assert written[0] == list(run.summary.columns)
        assert got == written[1:], path.stem
        history_is_the_csv(run.history, list(csv.reader(open(out / f"{path.stem}.csv"))),
                           path.stem)


def test_verify_and_claims_are_tables_with_structured_keys(spec, claim_results, monkeypatch):
    """The claims as evaluate_all gives them for the default spec (evaluated once for the
    session: conftest ``claim_results``), one row each, in its order.  Fig. 22's checks, the
    cheapest of a family with a spherical column (~1.7 CPU-s; Fig. 19's cost ~5)."""
    import glidecli.statements

    rows = api.verify(22)
    assert {"family_value", "key", "verification", "spherical"} <= set(rows.columns)
    assert set(rows["key"]) >= {"eta", "gamma2", "xi"} and np.all(rows["figure"] == 22)
    assert np.nanmax(rows["verification"].astype(float)) < 1e-7
    assert any(s is not None and s == s for s in rows["spherical"])
    monkeypatch.setattr(glidecli.statements, "evaluate_all",
                        evaluated_as(spec.file, claim_results))
    claims = api.claims()
    assert len(claims) == 17 and set(claims["verdict"]) <= {
        "holds", "holds with a condition", "does not hold"}
    assert list(claims["key"]) == [c.key for c, _ in claim_results]
    assert list(claims["computed"]) == [f.computed for _, f in claim_results]


def test_every_public_name_has_a_docstring_with_its_units():
    for name in api.__all__:
        obj = getattr(api, name)
        assert obj.__doc__ and len(obj.__doc__) > 80, name
        if not (isinstance(obj, type) and issubclass(obj, Exception)):
            assert "Units:" in obj.__doc__, name


# --------------------------------------------------------------------------- examples
@pytest.mark.slow
@pytest.mark.parametrize("script,words", [
    ("replot_fig19.py", ["C = 3000: largest deceleration alpha up to 11", "wrote"]),
    ("fig24_own_KL.py", ["Fig. 24 at K_L = 3: 400 entrance angles",
                         "xi_total = 41.6788 (report, Eq. 95), 41.634 (exact, Eq. 93)"]),
    ("capsule_dataframe.py", ["peak_load_factor_g", "largest load factor 9.96 g", "wrote"]),
])
def test_the_example_scripts_run(tmp_path, monkeypatch, capsys, script, words):
    out = tmp_path / ("result.csv" if "dataframe" in script else "result.png")
    monkeypatch.setattr(sys, "argv", [script, str(out)])
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(EXAMPLES / script), run_name="__main__")
    printed = capsys.readouterr().out
    for word in words:
        assert word in printed, printed
    if "wrote" in words:
        assert out.stat().st_size > 1000


# --------------------------------------------------------------------------- the docs site
def _make_site():
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import make_site
    finally:
        sys.path.pop(0)
    return make_site


def test_the_gallery_has_a_page_per_declared_figure(tmp_path):
    make_site = _make_site()
    from glidecli.spec import default_spec_text, load_spec

    keep = {1, 5, 26}
    tree = yaml.safe_load(default_spec_text())
    tree["figures"] = {n: e for n, e in tree["figures"].items() if n in keep}
    spec = tmp_path / "s.yaml"
    spec.write_text(yaml.safe_dump(tree, allow_unicode=True))
    out = tmp_path / "gallery"
    out.mkdir()
    (out / "fig02.md").write_text("a figure no longer declared")
    numbers = make_site.gallery(out, load_spec(spec))
    assert numbers == sorted(keep)
    index = (out / "index.md").read_text()
    assert [line.split()[1] for line in index.splitlines()
            if line.startswith(":link: ")] == [f"fig{n:02d}" for n in sorted(keep)]
    assert sorted(p.name for p in out.glob("*.md")) == sorted(
        ["index.md"] + [f"fig{n:02d}.md" for n in keep])
    for n in keep:
        stem = f"fig{n:02d}"
        page = (out / f"{stem}.md").read_text()
        assert page.splitlines()[1].startswith(f"# Fig. {n}. ")
        assert (out / f"{stem}.png").read_bytes()[:4] == b"\x89PNG"
        assert (out / f"{stem}-thumb.png").read_bytes()[:4] == b"\x89PNG"
        # the CSV to download is the API's, byte for byte
        assert (out / f"{stem}.csv").read_text(encoding="utf-8") == glidecli.figure(n).csv_text()
        assert f"glidecli.figure({n})" in page and f"glidecli fig {n}" in page
        # the snippet ran: its printed table names the figure's columns
        table = glidecli.figure(n).table
        assert f"```text\n{table}\n```" in page and f"<Table {len(table)} rows" in page
        for name in glidecli.figure(n).columns:
            assert f"| `{name}` |" in page
    fig01 = (out / "fig01.md").read_text()
    # the report's notation typeset (MathML), not its ASCII spelling
    assert "sqrt(" not in fig01 and "<msqrt>" in fig01 and "<mi>γ</mi>" in fig01


def test_a_gallery_snippet_that_raises_stops_the_build(tmp_path, monkeypatch, capsys):
    make_site = _make_site()
    monkeypatch.setattr(make_site, "snippet", lambda n: "import glidecli\nfig19.plot(ax)\n")
    with pytest.raises(make_site.SnippetError, match="NameError: name 'fig19'"):
        make_site.run_snippet(make_site.snippet(19), tmp_path)
    monkeypatch.setattr(make_site, "OUT", tmp_path / "gallery")
    assert make_site.main(["--out", str(tmp_path / "gallery")]) == 1
    assert "NameError" in capsys.readouterr().err
    assert not (tmp_path / "gallery" / "index.md").exists()
    with pytest.raises(make_site.SnippetError, match="no matplotlib Axes"):
        make_site.run_snippet("x = 1\n", tmp_path)


def test_the_link_checker_finds_a_broken_link(tmp_path):
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import check_site_links
    finally:
        sys.path.pop(0)
    (tmp_path / "a.html").write_text('<a href="b.html#x">b</a> <a href="#top" id="top">t</a>'
                                     '<img src="missing.png"> <a href="https://x.y">x</a>')
    (tmp_path / "b.html").write_text('<p id="y">no x here</p>')
    bad, external = check_site_links.broken_links(tmp_path)
    assert sorted((str(p), link, why) for p, link, why in bad) == [
        ("a.html", "b.html#x", "no such anchor"), ("a.html", "missing.png", "no such file")]
    assert external == ["https://x.y"]
    os.remove(tmp_path / "b.html")
    assert len(check_site_links.broken_links(tmp_path)[0]) == 2
