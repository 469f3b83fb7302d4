"""The Python API's objects in a notebook: one-line reprs (at most 300 characters: what, how
big, the headline number), HTML that parses (every element closed, every text escaped) and
holds the caption, the columns with their units and the marks, PNGs of a plausible size; and a
real Jupyter kernel (nbclient) showing a figure, a figure's plot() and a simulation as images
and HTML without pyplot.  The numbers the reprs must state are read from the CSV and the time
histories, not from the repr code."""
import base64
import csv
import html.parser
import io
import json
import pathlib
import re
import sys

import pytest

import glidecli
from glidecli import api

# the cheapest of the example cases shipped in the package (glidecli examples writes them)
CAPSULE = pathlib.Path(glidecli.__file__).parent / "data" / "examples" / "capsule.yaml"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
VOID = {"img", "br", "hr", "meta", "input", "col", "wbr"}


@pytest.fixture(scope="module")
def fig19():
    return api.figure(19)


@pytest.fixture(scope="module")
def capsule():
    return api.simulate(CAPSULE)


class Parsed(html.parser.HTMLParser):
    """An HTML fragment as the browser's tokenizer reads it: the element tree must close
    (every end tag matches the open element; nothing left open), and it keeps the text, the
    table rows (cells as text), the list items and the images."""

    def __init__(self, text):
        super().__init__(convert_charrefs=True)
        self.stack, self.errors, self.tags = [], [], []
        self.text, self.rows, self.items, self.images = [], [], [], []
        self._row = self._cell = self._item = None
        self.feed(text)
        self.close()
        if self.stack:
            self.errors.append(f"left open: {self.stack}")

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        if tag == "img":
            self.images.append(dict(attrs))
        if tag in VOID:
            return
        self.stack.append(tag)
        if tag == "tr":
            self._row = []
        elif tag in ("td", "th"):
            self._cell = []
        elif tag == "li":
            self._item = []

    def handle_endtag(self, tag):
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.stack[-1:] or 'nothing'}")
            return
        self.stack.pop()
        if tag in ("td", "th") and self._row is not None:
            self._row.append("".join(self._cell).strip())
        elif tag == "tr":
            self.rows.append(self._row)
        elif tag == "li":
            self.items.append("".join(self._item).strip())

    def handle_data(self, data):
        self.text.append(data)
        for part in (self._cell, self._item):
            if part is not None:
                part.append(data)

    @property
    def all_text(self):
        return " ".join(" ".join(self.text).split())


def parsed(fragment):
    page = Parsed(fragment)
    assert not page.errors, page.errors[:5]
    return page


def png_image(data):
    """The decoded image (rows, columns, channels) of PNG bytes."""
    import matplotlib.image

    assert data[:8] == PNG_SIGNATURE
    return matplotlib.image.imread(io.BytesIO(data), format="png")


def simulation_size(run):
    """(width, height) in pixels of a simulation's figure at 100 dpi, as matplotlib sizes it
    (three or four panels, the legend's rows under them)."""
    width, height = run.plot().get_size_inches()
    return round(100 * width), round(100 * height)


def plausible(image, width, height):
    """An image about ``width`` x ``height`` pixels (a tight crop takes off a margin) that
    shows something (many colours, not a blank page)."""
    rows, columns = image.shape[:2]
    assert 0.6 * width <= columns <= 1.05 * width and 0.6 * height <= rows <= 1.05 * height, \
        image.shape
    colours = {tuple(p) for p in (image[::7, ::7, :3] * 255).astype(int).reshape(-1, 3)}
    assert len(colours) > 20


# --------------------------------------------------------------------------- text reprs
def _csv(fig):
    rows = list(csv.reader(io.StringIO(fig.csv_text())))
    return rows[0], rows[1:]


def test_a_figures_repr_is_one_short_line_with_its_size_family_and_knee(fig19):
    text = repr(fig19)
    head, body = _csv(fig19)                       # the size, as glidecli fig writes the CSV
    assert len(text) <= 300 and "\n" not in text, (len(text), text)
    assert text.startswith("<FigureData Fig. 19 ") and text.endswith(">")
    assert "Envelope of the largest decelerations" in text
    assert f"{len(body)} rows x {len(head)} columns" in text
    family = sorted({float(r[head.index("C")]) for r in body})      # the curves: C values
    assert f"{len(family)} curves, C = " + ", ".join(f"{c:g}" for c in family) in text
    # the headline: the knee of the smallest C, where its maximum reaches sea level (the
    # CSV's K_B_knee column, Eq. 74)
    knee = {float(r[head.index("K_B_knee")]) for r in body if float(r[head.index("C")]) == 30}
    assert len(knee) == 1 and f"sea level at ({knee.pop():.4g}, " in text


def test_every_figures_repr_fits_in_300_characters():
    for n in (1, 6, 9, 20, 21, 24, 28):            # long captions, marks, twin axes, no family
        fig = api.figure(n)
        text = repr(fig)
        head, body = _csv(fig)
        assert len(text) <= 300 and f"{len(body)} rows x {len(head)} columns" in text, text


def test_a_simulations_repr_states_its_runs_peak_load_and_range(capsule):
    text = repr(capsule)
    assert len(text) <= 300 and "\n" not in text, (len(text), text)
    assert text.startswith("<Simulation 'capsule' (SI units, closed form Sec. 5.3)")
    history = capsule.history
    models = [str(m) for m in history["model"]]
    for model in ("flat", "spherical"):
        rows = [k for k, m in enumerate(models) if m == model]
        assert f"{model} ({len(rows)} points)" in text
        # the headline numbers, from the time history: the largest load factor, the range
        load = max(history["load_factor_g"][k] for k in rows)
        shown = float(re.search(rf"([0-9.e+-]+) g {model}\b", text).group(1))
        assert abs(shown - load) <= 1e-3 * load, (shown, load)
        far = max(history["downrange_m"][k] for k in rows) / 1e3
        shown = float(re.search(rf"([0-9.e+-]+) km {model}\b", text).group(1))
        assert abs(shown - far) <= 1e-3 * far, (shown, far)
    assert f"; {len(capsule.notes)} notes>" in text


def test_a_tables_repr_says_rows_and_columns_and_fits_however_wide():
    wide = api.Table([f"a_rather_long_column_name_{k}" for k in range(40)],
                     {f"a_rather_long_column_name_{k}": [0.5] * 7 for k in range(40)})
    text = repr(wide)
    assert len(text) <= 300 and text.startswith("<Table 7 rows x 40 columns: "), text
    assert "a_rather_long_column_name_0, " in text and "more)" in text
    assert repr(api.Table(["x"], {"x": [1, 2]})) == "<Table 2 rows x 1 columns: x>"


# --------------------------------------------------------------------------- HTML
def test_a_figures_html_has_caption_image_columns_with_units_and_marks(fig19):
    page = parsed(fig19._repr_html_())
    assert "Fig. 19. Envelope of the largest decelerations occurring in a re-entry path." \
        in page.all_text
    assert "Eqs. (74)-(77)" in page.all_text and "Sec. 5.3" in page.all_text
    head, body = _csv(fig19)
    by_column = {r[0]: r for r in page.rows if r and r[0] in head}
    assert set(by_column) == set(head)                        # every CSV column, once
    assert by_column["h_at_max_ft"][1] == "ft" and by_column["C"][1] == "1"
    assert "integration constant of Eq. (66)" in by_column["C"][2]
    assert f"{len(body)} rows × {len(head)} columns" in page.all_text
    knee = [r for r in page.rows if r and r[-1] == "knee: maximum reaches sea level"]
    assert len(knee) == 1 and abs(float(knee[0][0]) - 1.0928) < 1e-4
    (img,) = page.images
    assert img["alt"].startswith("Fig. 19.")
    data = base64.b64decode(img["src"].removeprefix("data:image/png;base64,"))
    assert data == fig19._repr_png_()
    plausible(png_image(data), 700, 500)


def test_html_escapes_the_texts_it_shows():
    odd = api.figure(5, overrides={"caption": "A < B & <script>alert(1)</script> \"q\""})
    page = parsed(odd._repr_html_())
    assert "script" not in page.tags
    assert 'A < B & <script>alert(1)</script> "q"' in page.all_text
    table = api.Table(["name</th>", "v"], {"name</th>": ["<b>x</b>"], "v": [float("nan")]})
    page = parsed(table._repr_html_())
    assert page.rows[0] == ["name</th>", "v"] and page.rows[1] == ["<b>x</b>", ""]
    assert "b" not in page.tags


def test_a_tables_html_shows_units_and_the_ends_of_a_long_table(fig19, capsule):
    page = parsed(fig19.table._repr_html_())
    head, body = _csv(fig19)
    assert page.rows[0] == head
    units = page.rows[1]
    assert units[head.index("h_at_max_ft")] == "ft" and units[head.index("K_B")] == "1"
    data = page.rows[2:]
    assert len(data) == 10 + 1 + 5 and data[10] == ["…"] * len(head)
    from glidecli.writers.csvfile import format_number

    def same(shown, written):        # shown to 6 digits, the CSV's 12
        return shown == written == "" or abs(float(shown) - float(written)) <= 5e-6 * abs(
            float(written))
    for shown, written in zip(data[:10] + data[11:], body[:10] + body[-5:]):
        assert all(same(s, w) for s, w in zip(shown, written)), (shown, written)
    assert format_number(float(data[0][0])) == body[0][0]
    page = parsed(capsule.summary._repr_html_())
    assert len(page.rows) == 1 + len(capsule.summary)           # short: every row


def test_a_simulations_html_has_its_summary_notes_and_image(capsule):
    page = parsed(capsule._repr_html_())
    assert "capsule (SI units)" in page.all_text and "Sec. 5.3" in page.all_text
    assert page.rows[0] == ["quantity", "unit", "closed_form", "flat", "spherical",
                            "second_order"]
    rows = {r[0]: r for r in page.rows[1:]}
    assert len(rows) == len(capsule.summary)
    peak = rows["peak_load_factor_g"]
    loads = capsule.history["load_factor_g"]
    models = [str(m) for m in capsule.history["model"]]
    flat = max(v for v, m in zip(loads, models) if m == "flat")
    assert peak[1] == "g" and abs(float(peak[3]) - flat) <= 1e-3 * flat
    assert rows["range_km"][1] == "km"
    assert page.items == list(capsule.notes) and len(page.items) >= 3
    (img,) = page.images
    data = base64.b64decode(img["src"].removeprefix("data:image/png;base64,"))
    assert data == capsule._repr_png_()
    plausible(png_image(data), *simulation_size(capsule))


# --------------------------------------------------------------------------- images
def test_the_png_reprs_are_the_figures_at_100_dpi(fig19, capsule):
    plausible(png_image(fig19._repr_png_()), 700, 500)
    plausible(png_image(capsule._repr_png_()), *simulation_size(capsule))


def test_what_plot_returns_shows_itself_as_an_image(fig19, capsule):
    import matplotlib.axes
    import matplotlib.figure

    ax = fig19.plot()
    assert isinstance(ax, matplotlib.axes.Axes) and len(ax.get_lines()) >= 4
    # the figure glidecli fig writes (test_api: the same image): its title above the axes
    assert "Fig. 19" in " ".join(t.get_text() for t in ax.figure.texts)
    plausible(png_image(ax._repr_png_()), 700, 500)
    figure = capsule.plot()
    assert isinstance(figure, matplotlib.figure.Figure) and len(figure.axes) == 3
    plausible(png_image(figure._repr_png_()), *simulation_size(capsule))


# --------------------------------------------------------------------------- a real kernel
@pytest.mark.slow
def test_a_jupyter_kernel_shows_figures_and_simulations_without_pyplot(tmp_path, monkeypatch,
                                                                      capsule):
    """An nbclient-executed notebook, its kernel this Python (a kernel spec of our own, so a
    system-wide "python3" cannot stand in): the last value of each cell is displayed as
    Jupyter displays it, and nothing imports pyplot."""
    import nbclient
    import nbformat

    spec_dir = tmp_path / "jupyter" / "kernels" / "glidecli-test"
    spec_dir.mkdir(parents=True)
    (spec_dir / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "glidecli test", "language": "python"}))
    monkeypatch.setenv("JUPYTER_PATH", str(tmp_path / "jupyter"))
    monkeypatch.setenv("JUPYTER_RUNTIME_DIR", str(tmp_path / "runtime"))
    monkeypatch.setenv("IPYTHONDIR", str(tmp_path / "ipython"))
    monkeypatch.delenv("MPLBACKEND", raising=False)
    cells = ["import glidecli",
             "glidecli.figure(19)",
             "glidecli.figure(19).plot()",
             f"run = glidecli.simulate({str(CAPSULE)!r})\nrun",
             "run.plot()",
             "run.summary",
             "import sys\n'matplotlib.pyplot' in sys.modules"]
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
    nbclient.NotebookClient(notebook, timeout=300, kernel_name="glidecli-test",
                            resources={"metadata": {"path": str(tmp_path)}}).execute()
    shown = []
    for cell in notebook.cells:
        results = [o for o in cell.outputs if o.output_type == "execute_result"]
        errors = [o for o in cell.outputs if o.output_type == "error"]
        assert not errors, errors
        shown.append(results[0]["data"] if results else {})
    figure, plotted, simulation, simulation_plot, summary, pyplot = shown[1:]
    sim = simulation_size(capsule)              # the module's run of the same case
    for data, size in ((figure, (700, 500)), (plotted, (700, 500)), (simulation, sim),
                       (simulation_plot, sim)):
        plausible(png_image(base64.b64decode(data["image/png"])), *size)
    for data in (figure, simulation, summary):
        assert "text/html" in data and not parsed(data["text/html"]).errors
    assert "Fig. 19. Envelope" in parsed(figure["text/html"]).all_text
    assert parsed(figure["text/html"]).images            # the image inside the HTML too
    assert "peak_load_factor_g" in parsed(simulation["text/html"]).all_text
    assert len(figure["text/plain"]) <= 300 and len(simulation["text/plain"]) <= 300
    assert pyplot["text/plain"] == "False"
