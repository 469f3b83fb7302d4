import numpy as np
import pytest

from glidecli.pipeline import compute
from glidecli.spec import load_spec


@pytest.fixture(scope="session")
def spec():
    return load_spec()


@pytest.fixture(scope="session")
def figure(spec):
    """figure(N) -> (FigureSpec, FigureResult) for the default spec, computed once."""
    cache = {}

    def get(n):
        if n not in cache:
            cache[n] = compute(spec, n)
        return cache[n]

    return get


def curves_of(result, family_column):
    """{family value: row mask} of a long-format result."""
    fam = result.column(family_column)
    return {v: fam == v for v in dict.fromkeys(fam.tolist())}


def rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300))
