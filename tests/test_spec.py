"""The spec loader: safe YAML, line numbers and key paths in every error, 1e3 as a number."""
import os
import textwrap

import pytest
from helpers import no_hang

from glidecli.pipeline import prepared
from glidecli.spec import SpecError, load_spec

GOOD = textwrap.dedent("""\
    constants:
      g_ft_s2: 32.174
      lambda_ft: 23200
    figures:
      2:
        caption: Asymptotic value
        section: "4.2"
        equations: Eq. x
        grid:
          C: {start: -5, stop: 1e1, n: 301}
    """)


def load_text(tmp_path, text, name="spec.yaml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return load_spec(path), str(path)


def error_of(tmp_path, text, figure=None):
    with pytest.raises(SpecError) as info:
        spec, _ = load_text(tmp_path, text)
        if figure is not None:
            prepared(spec, figure)
    return info.value


def test_good_spec_and_exponent_without_dot(tmp_path):
    spec, path = load_text(tmp_path, GOOD)
    fig, _ = prepared(spec, 2)
    assert fig.grid.C.stop == 10.0 and isinstance(fig.grid.C.stop, float)
    assert spec.constants["lambda_ft"] == 23200


def test_default_spec_declares_valid_figures():
    spec = load_spec()
    assert set(range(1, 7)) <= set(spec.figures)
    for n in range(1, 7):
        prepared(spec, n)


@pytest.mark.parametrize("old,new,line,key,words", [
    ("n: 301", "n: 1", 10, "figures.2.grid.C.n", ">= 2"),
    ("n: 301", "n: 2000000", 10, "figures.2.grid.C.n", "at most 20,000 points per curve"),
    ("n: 301", "n: many", 10, "figures.2.grid.C.n", "expected an integer"),
    ("n: 301", "n: 30.5", 10, "figures.2.grid.C.n", "expected an integer"),
    ("stop: 1e1", "stop: -5", 10, "figures.2.grid.C.stop", "differ"),
    ("lambda_ft: 23200", "lambda_ft: -1", 3, "constants.lambda_ft", "> 0"),
    ("lambda_ft: 23200", "lambda_ft: '23200'", 3, "constants.lambda_ft", "expected a number"),
    ("g_ft_s2: 32.174", "g_ft_s2: 32.174\n  g_si: 9.8", 3, "constants.g_si", "unknown constant"),
    ("    grid:", "    colour: red\n    grid:", 9, "figures.2.colour", "unknown key"),
    ("C: {start", "D: {start", 10, "figures.2.grid.D", "unknown key"),
    ("  2:", "  32:", 5, "figures.32", "integer 1-31"),
])
def test_errors_name_line_and_key(tmp_path, old, new, line, key, words):
    err = error_of(tmp_path, GOOD.replace(old, new), figure=2 if "32:" not in new else None)
    assert err.line == line, str(err)
    assert err.key == key, str(err)
    assert words in err.message
    assert str(err).startswith(f"{tmp_path / 'spec.yaml'}:{line}: {key}:")


def test_duplicate_key_names_both_lines(tmp_path):
    err = error_of(tmp_path, GOOD.replace("  lambda_ft: 23200",
                                          "  lambda_ft: 23200\n  lambda_ft: 1"))
    assert err.line == 4 and err.key == "constants.lambda_ft"
    assert err.message == "duplicate key (first on line 3)"


def test_tabs_and_malformed_yaml(tmp_path):
    err = error_of(tmp_path, GOOD.replace("  g_ft_s2", "\tg_ft_s2"))
    assert err.line == 2 and "tab" in err.message
    err = error_of(tmp_path, GOOD.replace("n: 301}", "n: 301"))
    assert "malformed YAML" in err.message and err.line is not None


def test_missing_and_unknown_top_level(tmp_path):
    assert "missing key 'figures'" in error_of(tmp_path, GOOD.split("figures:")[0]).message
    err = error_of(tmp_path, GOOD + "extra: 1\n")
    assert err.line == 11 and err.key == "extra"
    assert "mapping" in error_of(tmp_path, "- 1\n- 2\n").message


def test_no_code_is_evaluated(tmp_path):
    err = error_of(tmp_path, "!!python/object/apply:os.system ['echo pwned']\n")
    assert "malformed YAML" in err.message


def test_missing_file_and_folder(tmp_path):
    with pytest.raises(SpecError, match="no such spec file"):
        load_spec(tmp_path / "nope.yaml")
    with pytest.raises(SpecError, match="is a folder"):
        load_spec(tmp_path)


def test_cross_field_check_names_key(tmp_path):
    spec = load_spec()
    fig = spec.figures[6]
    fig.raw["params"]["V2_ft_s"] = 800
    with pytest.raises(SpecError) as info:
        prepared(spec, 6)
    assert info.value.key == "figures.6.params.V2_ft_s" and "below V1_ft_s" in info.value.message


# --------------------------------------------------------------------------- hardening
def test_describe_is_short_and_never_builds_the_whole_repr():
    """A DAG of shared lists with 9**12 leaves: its repr would need terabytes."""
    from glidecli.spec import describe, short_repr

    node = ["lol"] * 9
    for _ in range(12):
        node = [node] * 9
    text = describe(node)
    assert text.startswith("list of 9 items [[[") and text.endswith("...") and len(text) < 120
    assert describe("x" * 10**6).startswith("text of 1,000,000 characters 'xxx")
    assert len(describe("x" * 10**6)) < 130
    assert describe(None) == "null None" and describe(True) == "boolean True"
    assert describe({"a": 1}) == "mapping of 1 key {'a': 1}"
    assert describe(2.5) == "number 2.5" and describe([]) == "list of 0 items []"
    huge = 1 << 100_000                  # str() of it raises ValueError (int-string limit)
    assert describe(huge) == "integer <integer of 100001 bits>"
    assert short_repr([1, [2, (3, {4})]]) == "[1, [2, (3, {4})]]"


def test_spec_error_is_one_short_escaped_line():
    from glidecli.spec import MAX_MESSAGE_CHARS, escape_control

    err = SpecError("bad \x1b[2J\n" + "x" * 5000, file="f\x07.yaml", line=3,
                    key="figures.5.\x1b[31m" + "k" * 500)
    text = str(err)
    assert "\x1b" not in text and "\x07" not in text and "\n" not in text
    assert text.startswith("f\\x07.yaml:3: figures.5.\\x1b[31mkkk")
    assert len(text) < 20 + 120 + MAX_MESSAGE_CHARS + 5 and text.endswith("...")
    assert escape_control("\x1b[2J\x1b]0;pwn\x07") == "\\x1b[2J\\x1b]0;pwn\\x07"
    assert escape_control("\t\n\r\x00\x7f\x85\x9f") == "\\x09\\x0a\\x0d\\x00\\x7f\\x85\\x9f"
    assert escape_control("a\u2028b\u202ec") == "a\\u2028b\\u202ec"
    assert escape_control("γ1 = -2° \\$ ü") == "γ1 = -2° \\$ ü"


@pytest.mark.parametrize("old,new,line,key", [
    ("lambda_ft: 23200", f"lambda_ft: {2**1024}", 3, "constants.lambda_ft"),
    ("lambda_ft: 23200", f"lambda_ft: -{2**1030}", 3, "constants.lambda_ft"),
    ("lambda_ft: 23200", "lambda_ft: 0x" + "f" * 300, 3, "constants.lambda_ft"),
    ("lambda_ft: 23200", "lambda_ft: " + "9" * 5000, 3, "constants.lambda_ft"),
    ("caption: Asymptotic value", "caption: " + "1" * 4301, 6, "figures.2.caption"),
    ("n: 301", "n: " + "7" * 400, 10, "figures.2.grid.C.n"),
    ("start: -5", "start: " + "7" * 5000, 10, "figures.2.grid.C"),
    ("  2:", "  ? " + "2" * 5000 + "\n  :", 5, "figures"),   # (a plain key has <= 1024)
])
def test_huge_integers_are_too_large_numbers(tmp_path, old, new, line, key):
    """2**1024 made math.isfinite raise OverflowError; 4,300+ digits made PyYAML's int()
    raise ValueError (Python's int-string limit): both escaped as internal errors."""
    err = error_of(tmp_path, GOOD.replace(old, new), figure=2)
    assert err.line == line and err.key.startswith(key) and "number too large" in err.message
    assert len(str(err)) < 500


def test_huge_integers_in_lists_and_limits(tmp_path):
    from glidecli.spec import NumberList, Pair, Where

    w = Where("f", 7, "figures.1.family.C")
    for rule, value, key in ((NumberList(), [1, 2**1024], "figures.1.family.C[1]"),
                             (Pair(), [0, 2**2000], "figures.1.family.C[1]")):
        with pytest.raises(SpecError, match="number too large") as info:
            rule(value, w)
        assert info.value.key == key
    text = GOOD.replace("    grid:", "    plot: {xlim: [0, " + "1" * 4400 + "]}\n    grid:")
    err = error_of(tmp_path, text)
    assert err.line == 9 and err.key == "figures.2.plot.xlim[1]"
    assert "number too large" in err.message


@pytest.mark.parametrize("plot,key,words", [
    ("{xlim: [0, 1e13]}", "figures.2.plot.xlim[1]", "within +-1e+12"),
    ("{ylim: [-2e12, 0]}", "figures.2.plot.ylim[0]", "within +-1e+12"),
    ("{xscale: log, xlim: [0, 10]}", "figures.2.plot.xlim", "both limits must be > 0"),
    ("{xlim: [-1, 10], xscale: log}", "figures.2.plot.xlim", "both limits must be > 0"),
    ("{y2scale: log, y2lim: [-3, 1]}", "figures.2.plot.y2lim", "y2scale is log"),
    ("{yscale: symlog}", "figures.2.plot.yscale", "must be one of linear, log"),
    ("{ylim: [1, 1]}", "figures.2.plot.ylim", "low must be below high"),
    ("{ylim: [0, .inf]}", "figures.2.plot.ylim[1]", "finite"),
])
def test_plot_limits_without_matplotlib(tmp_path, plot, key, words):
    err = error_of(tmp_path, GOOD.replace("    grid:", f"    plot: {plot}\n    grid:"))
    assert err.line == 9 and err.key == key and words in err.message, str(err)


def test_log_scale_with_positive_limits_is_fine(tmp_path):
    spec, _ = load_text(tmp_path, GOOD.replace(
        "    grid:", "    plot: {xscale: log, xlim: [1.0e-4, 10], ylim: [-3, 0]}\n    grid:"))
    assert spec.figures[2].plot["xlim"] == (1e-4, 10.0)


FIFTH = GOOD.replace("  2:", "  5:")


@pytest.mark.parametrize("first,second,key", [
    ("5", "05", "figures.5"),
    ("5", "5", "figures.5"),
    ("10", "010", "figures.10"),      # YAML 1.1 alone reads 010 as octal 8
    ("8", "0_8", "figures.8"),
])
def test_duplicate_figures_name_the_key_path(tmp_path, first, second, key):
    entry = FIFTH.split("figures:\n")[1]
    text = FIFTH.split("figures:\n")[0] + "figures:\n" + entry.replace("  5:", f"  {first}:") \
        + entry.replace("  5:", f"  {second}:")
    err = error_of(tmp_path, text)
    assert err.key == key and err.message == "duplicate key (first on line 5)", str(err)
    assert err.line == 5 + entry.count("\n")
    assert str(err).endswith(f"{key}: duplicate key (first on line 5)")


@pytest.mark.parametrize("written,number", [("05", 5), ("08", 8), ("010", 10), ("031", 31)])
def test_figure_numbers_with_leading_zeros_read_as_decimal(tmp_path, written, number):
    spec, _ = load_text(tmp_path, FIFTH.replace("  5:", f"  {written}:"))
    assert list(spec.figures) == [number]


def test_nested_duplicate_names_the_full_path(tmp_path):
    err = error_of(tmp_path, GOOD.replace("C: {start: -5,", "C: {start: -5, start: 1,"))
    assert err.key == "figures.2.grid.C.start" and err.line == 10
    assert err.message == "duplicate key (first on line 10)"


def test_empty_spec_path_is_named(tmp_path):
    from glidecli.spec import read_spec_file

    for call in (lambda: load_spec(""), lambda: read_spec_file("")):
        with pytest.raises(SpecError) as info:
            call()
        assert str(info.value).startswith("--spec: empty path")


def _socket_file(tmp_path):
    import socket

    path = tmp_path / "sock"
    with socket.socket(socket.AF_UNIX) as sock:
        sock.bind(str(path))
    return path


@pytest.mark.parametrize("make,words", [
    (lambda tmp: (os.mkfifo(tmp / "fifo"), tmp / "fifo")[1], "named pipe (FIFO)"),
    (lambda tmp: "/dev/null", "is a device"),
    (lambda tmp: "/dev/zero", "is a device"),
    (_socket_file, "is a socket"),
    (lambda tmp: tmp, "is a folder"),
    (lambda tmp: (os.mkfifo(tmp / "fifo"), os.symlink(tmp / "fifo", tmp / "link"),
                  tmp / "link")[2], "named pipe (FIFO)"),
])
def test_only_regular_files_are_read(tmp_path, make, words):
    """A FIFO used to block open() forever; now every non-regular file is refused at once."""
    path = make(tmp_path)
    if not os.path.exists(path):
        pytest.skip(f"{path} does not exist here")
    with no_hang():
        with pytest.raises(SpecError) as info:
            load_spec(path)
    assert words in info.value.message and info.value.file == str(path)
    assert str(info.value) == f"{path}: {info.value.message}"


def test_spec_from_standard_input(monkeypatch):
    import io
    import sys

    from glidecli.spec import default_spec_text

    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(
        default_spec_text().encode("utf-8"))))
    spec = load_spec("-")
    assert spec.file == "<stdin>" and list(spec.figures) == list(load_spec().figures)
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(b"\xff")))
    with pytest.raises(SpecError, match="^<stdin>: not UTF-8"):
        load_spec("-")


def test_a_file_named_dash_is_read_as_a_file(tmp_path, monkeypatch):
    (tmp_path / "-").write_text(GOOD, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    assert list(load_spec("./-").figures) == [2]


def test_quoted_figure_key_with_leading_zero_stays_text(tmp_path):
    err = error_of(tmp_path, FIFTH.replace("  5:", "  '010':"))
    assert err.key == "figures.010" and "integer 1-31, got text '010'" in err.message


@pytest.mark.parametrize("number, key", [(25, "V1_ft_s"), (20, "u1"), (1, "reference_speed_ft_s")])
def test_a_key_left_under_validation_by_a_spec_of_0_2_says_where_it_belongs(tmp_path, number,
                                                                           key):
    """Figs. 1, 3, 4, 20, 21, 25-31 draw from values that glidecli 0.2's spec kept under
    ``validation``; such a spec is refused at the figure with the key and where it goes."""
    import yaml

    from glidecli.spec import default_spec_text

    tree = yaml.safe_load(default_spec_text())
    entry = tree["figures"][number]
    entry.setdefault("validation", {})[key] = entry["params"].pop(key)
    if not entry["params"]:
        del entry["params"]
    path = tmp_path / "old.yaml"
    path.write_text(yaml.safe_dump(tree, allow_unicode=True), encoding="utf-8")
    spec = load_spec(path)
    with pytest.raises(SpecError) as caught:
        prepared(spec, number)            # the figure checked against its schema
    message = str(caught.value)
    assert f"figures.{number}" in message and "missing key" in message
    assert f"{key} is under 'validation'" in message and "belongs under 'params'" in message
