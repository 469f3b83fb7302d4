"""The spec loader: safe YAML, line numbers and key paths in every error, 1e3 as a number."""
import textwrap

import pytest

from glidecli.pipeline import prepared
from glidecli.spec import SpecError, load_spec, parse_yaml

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
    assert fig.grid["C"].stop == 10.0 and isinstance(fig.grid["C"].stop, float)
    assert spec.constants["lambda_ft"] == 23200


def test_default_spec_declares_valid_figures():
    spec = load_spec()
    assert set(range(1, 7)) <= set(spec.figures)
    for n in range(1, 7):
        prepared(spec, n)


@pytest.mark.parametrize("old,new,line,key,words", [
    ("n: 301", "n: 1", 10, "figures.2.grid.C.n", ">= 2"),
    ("n: 301", "n: 2000000", 10, "figures.2.grid.C.n", "<= 1000000"),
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
    err = error_of(tmp_path, GOOD.replace("  lambda_ft: 23200", "  lambda_ft: 23200\n  lambda_ft: 1"))
    assert err.line == 4 and "duplicate key 'lambda_ft'" in err.message and "line 3" in err.message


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
