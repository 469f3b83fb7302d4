"""The spherical-Earth column of ``glidecli verify`` (glidecli/checks/spherical.py) and the
flat-Earth validity map in the report: each number checked against an independent computation."""
import base64
import math
import re

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import glidecli.checks.spherical as sp
from glidecli import report
from glidecli.checks import check_def, check_subject, validated_figure, verify_function
from glidecli.results import Check, grid
from glidecli.solver import reentry as rs
from glidecli.solver import skip as sk
from glidecli.spec import load_spec
from glidecli.units import DEG, EARTH_RADIUS_FT
from glidecli.writers import verify_table


@pytest.fixture(scope="module")
def spec():
    return load_spec()


@pytest.fixture(autouse=True)
def fresh_cache():
    sp.reentry_run.cache_clear()
    sp.skip_run.cache_clear()
    yield
    sp.reentry_run.cache_clear()
    sp.skip_run.cache_clear()


def _rows(spec, number):
    fig = check_subject(spec, number)      # a re-entry figure's check gets a Checked
    checks = verify_function(number)(fig, spec.constants)
    return fig, sp.add_spherical(check_def(number).spherical, fig, spec.constants, checks)


def _row(rows, curve_value, word):
    found = [c for c in rows if c.family_value is not None
             and math.isclose(c.family_value, curve_value) and word in c.quantity]
    assert len(found) == 1, [(c.curve, c.quantity) for c in rows]
    return found[0]


# --------------------------------------------------------------------------- independent runs
def _sphere(t, y, K_L, K_D, rho):
    """Spherical non-rotating Earth, units of Sec. 5 (lambda, sqrt(lambda g)), written out:
    r = rho + eta, g = (rho/r)^2, xi along the surface."""
    xi, eta, u, gam = y
    r = rho + eta
    g = (rho / r) ** 2
    drag = K_D * u * u * math.exp(-eta)
    return [rho * u * math.cos(gam) / r, u * math.sin(gam), -drag - g * math.sin(gam),
            (K_L / K_D * drag - (g - u * u / r) * math.cos(gam)) / u]


def test_reentry_column_equals_an_independent_integration(spec):
    """Fig. 12, C = 100, heavy body: u/sqrt(2C) of a spherical path integrated here in time,
    read at the grid altitudes by events, against Eq. (69)."""
    chk, rows = _rows(spec, 12)
    v = chk.inputs
    C, K_B, eta1, g1 = 100.0, v.K_B, v.eta1, v.gamma1_deg * DEG
    rho = EARTH_RADIUS_FT / spec.constants["lambda_ft"]
    pi1 = K_B * math.exp(-eta1)
    u1 = math.sqrt(2.0 * float(rs.entry_energy(C, pi1)))
    K_D = -0.5 * K_B * math.sin(g1)
    def ground(t, y):
        return y[1]
    ground.terminal, ground.direction = True, -1

    sol = solve_ivp(lambda t, y: _sphere(t, y, 0.0, K_D, rho), (0.0, 1e3),
                    [0.0, eta1, u1, g1], method="DOP853", rtol=1e-12, atol=1e-13,
                    dense_output=True, events=ground)
    assert sol.status == 1                                  # reached the ground
    pi = grid(chk.entry.grid.pi)
    pi = pi[(pi >= pi1) & (pi <= K_B)]
    eta_target = np.log(K_B / pi)
    # the time at each altitude: eta decreases monotonically, invert the dense output
    t = np.linspace(0.0, sol.t_events[0][0], 20001)
    eta_t = sol.sol(t)[1]
    times = np.interp(-eta_target, -eta_t, t)
    for _ in range(3):                                      # Newton on eta(t) = target
        y = sol.sol(times)
        times -= (y[1] - eta_target) / (y[2] * np.sin(y[3]))
    u = sol.sol(times)[2] / math.sqrt(2.0 * C)
    expected = float(np.max(np.abs(rs.velocity_ratio(pi, C) / u - 1.0)))
    row = _row(rows, C, "heavy")
    assert row.spherical == pytest.approx(expected, abs=1e-6)
    assert abs(row.spherical - row.validation) > 1e-3       # the sphere does matter


def test_skip_column_equals_an_independent_integration(spec):
    """Fig. 22, gamma1 = -20 deg: the lowest altitude and the total range at the exit of a
    spherical skipping path integrated here, against Eqs. (91) and (93)."""
    chk, rows = _rows(spec, 22)
    g1_deg, K_L, eta1, E = -20.0, chk.entry.params.K_L, chk.entry.params.eta1, chk.inputs.E
    g1 = g1_deg * DEG
    rho = EARTH_RADIUS_FT / spec.constants["lambda_ft"]
    u1 = chk.inputs.V1_ft_s / math.sqrt(spec.constants["lambda_ft"]
                                        * spec.constants["g_ft_s2"])

    def low(t, y):
        return y[3]
    low.direction = 1

    def out(t, y):
        return y[1] - eta1
    out.terminal, out.direction = True, 1

    sol = solve_ivp(lambda t, y: _sphere(t, y, K_L, K_L / E, rho), (0.0, 1e3),
                    [0.0, eta1, u1, g1], method="DOP853", rtol=1e-12, atol=1e-14,
                    events=[low, out])
    assert sol.status == 1 and len(sol.t_events[1]) == 1
    eta_low, xi_exit = sol.y_events[0][0][1], sol.y_events[1][0][0]
    row = _row(rows, g1_deg, "(91)")
    assert row.spherical == pytest.approx(
        abs(eta_low / float(sk.lowest_altitude(g1, K_L, eta1)) - 1.0), abs=1e-6)
    row = _row(rows, g1_deg, "(93)")
    assert row.spherical == pytest.approx(
        abs(xi_exit / float(sk.total_range_exact(g1, K_L, eta1)) - 1.0), abs=1e-6)


# --------------------------------------------------------------------------- the flat limit
@pytest.mark.slow
@pytest.mark.parametrize("number", [12, 15, 22, 26])
def test_column_tends_to_the_flat_validation_as_the_radius_grows(spec, number, monkeypatch):
    """The spherical column of the same flat checks (verify's rows do not depend on the
    radius: computed once), at the Earth's radius and at 10^4 times it."""
    fig = check_subject(spec, number)
    flat = verify_function(number)(fig, spec.constants)
    near = sp.add_spherical(check_def(number).spherical, fig, spec.constants, flat)
    monkeypatch.setattr(sp, "EARTH_RADIUS_FT", 1e4 * EARTH_RADIUS_FT)
    far = sp.add_spherical(check_def(number).spherical, fig, spec.constants, flat)
    pairs = [(a.spherical, b.spherical, b.validation) for a, b in zip(near, far)
             if b.validation is not None]
    assert pairs and all(s is not None for _, s, _ in pairs)
    assert max(abs(s - v) for _, s, v in pairs) < 1e-4                 # R = 1e4 x: flat
    assert max(abs(s - v) for s, _, v in pairs) > 100 * max(abs(s - v) for _, s, v in pairs)


@pytest.mark.slow
def test_rows_without_a_flat_counterpart_get_none(spec):
    """Only the validation rows of Figs. 12-31 get the column: not the exact-column rows of
    Figs. 25-31, not Figs. 1-11."""
    _, rows = _rows(spec, 31)                # (of Figs. 25-31, the cheapest to verify)
    assert {c.spherical is not None for c in rows} == {True, False}
    assert all((c.spherical is not None) == ("plotted" in c.quantity) for c in rows)
    fig = validated_figure(spec, 8)
    checks = [Check(8, "E = 5", "gamma(u)", 1e-12, 0.1)]
    assert check_def(8).spherical is None
    assert sp.add_spherical(None, fig, spec.constants, checks)[0].spherical is None


def test_a_failed_spherical_run_is_nan_and_named(spec, monkeypatch):
    from glidecli.motion import IntegrationError

    def fail(*args, **kwargs):
        raise IntegrationError("budget exhausted (test)", kwargs.get("what", ""))

    monkeypatch.setattr(sp, "integrate", fail)
    _, rows = _rows(spec, 12)
    assert all(math.isnan(c.spherical) for c in rows)
    assert all("spherical Earth: integration failed" in c.note for c in rows)


def test_rows_are_found_by_their_keys_not_their_labels(spec):
    """The column is looked up by (Check.family_value, Check.key): rewording a row's curve or
    quantity text keeps its spherical number."""
    from dataclasses import replace

    chk, rows = _rows(spec, 22)
    fig = chk.entry
    assert all(c.family_value in fig.family and c.key for c in rows)
    reworded = [replace(c, curve="reworded", quantity="reworded", spherical=None) for c in rows]
    again = sp.add_spherical(check_def(22).spherical, chk, spec.constants, reworded)
    assert [c.spherical for c in again] == [c.spherical for c in rows]
    assert sum(c.spherical is not None for c in again) >= 3 * len(fig.family)


def test_verify_table_has_the_spherical_column():
    checks = [Check(12, "C = 100", "u", 1e-11, 0.366, spherical=0.352, note="n"),
              Check(5, "A", "A(u)", 1e-12, None)]
    csv_lines = verify_table.render(checks, "csv").splitlines()
    head = csv_lines[0].split(",")
    assert head[head.index("validation") + 1] == "spherical"
    assert csv_lines[1].split(",")[5] == "0.352" and csv_lines[2].split(",")[5] == ""
    md = verify_table.render(checks, "markdown").splitlines()
    assert "| spherical |" in md[0] and "| 0.352 |" in md[2]
    text = verify_table.render(checks, "text", width=80)
    assert "0.352" in text and max(len(line) for line in text.splitlines()) <= 80


# --------------------------------------------------------------------------- the report
@pytest.mark.slow
def test_report_section_numbers_come_from_the_map_table(small_map):
    table = small_map.table
    data = report.ReportData("x.yaml", [], [], [], "# Errata\n", validity=small_map)
    html = report.html_text(data)
    assert f"<h2>{report.VALIDITY_TITLE}</h2>" in html and 'id="validity"' in html
    # the 1% and 10% counts, recomputed here from the table's relative errors
    for q, title in (("reentry_peak_deceleration_g", "Sec. 5.3 peak deceleration"),
                     ("skip_range_km", "Sec. 5.4 skip range")):
        rel = [r[7] for r in table if r[0] == q and r[7] == r[7]]
        for tol in (1, 10):
            count = sum(abs(x) <= tol / 100 for x in rel)
            text = (f"{title}: within {tol}% of the full equations over a spherical Earth in "
                    f"{count} of {len(rel)} cells")
            assert text in html, text
    for statement in small_map.statements:
        assert report.notation.html(statement) in html     # typeset, as the report shows it
    csv64 = re.search(r'download="flat-earth-validity.csv" href="data:text/csv;base64,([^"]+)"',
                      html).group(1)
    assert base64.b64decode(csv64).decode("utf-8") == small_map.csv
    png64 = re.search(r'<img src="data:image/png;base64,([^"]+)" alt="Where', html).group(1)
    assert base64.b64decode(png64) == small_map.png
    # a different table gives different sentences: they are computed, not typed
    moved = [(*r[:7], 0.0 if r[7] == r[7] else r[7], *r[8:]) for r in table]
    from glidecli.simulation.validity import statements
    assert statements(moved) != small_map.statements


@pytest.mark.slow
def test_report_pdf_has_the_map_page_and_outline_entry(small_map):
    import io

    from pypdf import PdfReader

    data = report.ReportData("x.yaml", [], [], [], "# Errata\n", validity=small_map)
    reader = PdfReader(io.BytesIO(report.pdf_bytes(data)))
    titles = [o.title for o in reader.outline if not isinstance(o, list)]
    assert titles == [*report.OUTLINE_TABLES, report.VALIDITY_TITLE, report.DEVELOPER_TITLE]
    page = reader.get_destination_page_number(reader.outline[-2])
    text = " ".join(reader.pages[page].extract_text().split())
    assert report.VALIDITY_TITLE in text
    # each statement as the typeset text reads back: spaces aside, subscripts as digits
    def as_read(t):
        return re.sub(r"\s", "", t).translate(str.maketrans("₀₁₂₃₄₅₆₇₈₉", "0123456789"))

    for statement in small_map.statements:
        assert as_read(report.notation.plain(statement)) in as_read(text), statement
    none = report.ReportData("x.yaml", [], [], [], "# Errata\n")
    assert report.outline_tables(none) == list(report.OUTLINE_TABLES)
    assert 'id="validity"' not in report.html_text(none)


def test_each_check_declares_its_spherical_column():
    """Figs. 12-31's checks declare their column (the rows' keys and the function), the others
    none; Figs. 25-31's keys are the CSV columns of what the figure declares it plots
    (figures.skip.Plotted), and a column for one figure of a shared check is refused."""
    from glidecli.checks import SphericalColumn, verifies
    from glidecli.checks.skip import ROW_KEYS
    from glidecli.figures import figure_def
    from glidecli.figures.skip import acceleration_figures, plotted

    declared = {n: check_def(n).spherical for n in range(1, 32)}
    assert {n for n, c in declared.items() if c is not None} == set(range(12, 32))
    assert acceleration_figures() == tuple(range(25, 32)) == tuple(sorted(ROW_KEYS))
    for n in acceleration_figures():
        q = plotted(n)
        assert ROW_KEYS[n] == (q.column, q.exact_column)
        assert set(ROW_KEYS[n]) <= set(figure_def(n).columns)
        assert declared[n].keys == (q.column,) and declared[n].compute is sp.accelerations
    assert declared[20].keys != declared[21].keys and declared[22].keys == sp.PATH_KEYS
    with pytest.raises(RuntimeError, match="spherical columns for"):
        verifies(98, 99, spherical={98: SphericalColumn(sp.paths, ("eta",))})
