"""Regression guard: every declared figure's CSV matches tests/golden/figNN.csv within a relative
tolerance of 1e-9 (regenerate deliberately with ``make golden``).  Correctness is shown by the
independent tests of each section, not here."""
import csv
import pathlib

import numpy as np
import pytest

from glidecli.spec import load_spec
from glidecli.writers.csvfile import csv_text

GOLDEN = pathlib.Path(__file__).parent / "golden"
NUMBERS = list(load_spec().figures)


def _read(text):
    rows = list(csv.reader(text.splitlines()))
    head, body = rows[0], rows[1:]
    data = np.array([[float(c) if c else np.nan for c in r] for r in body])
    return head, data


@pytest.mark.parametrize("n", NUMBERS)
def test_matches_golden(n, figure):
    path = GOLDEN / f"fig{n:02d}.csv"
    assert path.exists(), f"no golden file for figure {n}: run `make golden` deliberately"
    head_g, gold = _read(path.read_text(encoding="utf-8"))
    head_n, new = _read(csv_text(figure(n)[1]))
    assert head_n == head_g
    assert new.shape == gold.shape
    assert np.array_equal(np.isnan(new), np.isnan(gold)), "empty fields moved"
    ok = ~np.isnan(gold)
    np.testing.assert_allclose(new[ok], gold[ok], rtol=1e-9, atol=1e-14)
