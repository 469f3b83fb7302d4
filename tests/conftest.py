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


def run_cli(*args):
    """Run ``glidecli ARGS`` in this process as the console script would (main() with its
    error mapping): returns (exit status, stdout, stderr).  The process is not the point of
    such a test; tests about the process itself start a real one."""
    import contextlib
    import io
    import signal

    from glidecli.cli import main

    out, err = io.StringIO(), io.StringIO()
    handlers = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                main([str(a) for a in args])
                status = 0
            except SystemExit as exit_:
                status = exit_.code if isinstance(exit_.code, int) else 1
    finally:
        signal.signal(signal.SIGINT, handlers[0])
        signal.signal(signal.SIGTERM, handlers[1])
    return status, out.getvalue(), err.getvalue()


@pytest.fixture(scope="session")
def rendered(tmp_path_factory):
    """One ``glidecli all`` of the default spec for the whole session (2 workers): the folder.
    Tests that only read outputs share it instead of rendering again."""
    out = tmp_path_factory.mktemp("rendered")
    status, _, err = run_cli("all", "--out", out, "--jobs", 2, "-q")
    assert status == 0, err
    return out


# `make test-fast` runs `pytest -m "not slow"`: the tests below cost most of the suite's CPU
# (real processes, the whole report, every figure in every format); `make test` runs them all.
SLOW_MODULES = {"test_integrity.py"}
SLOW_FIXTURES = {"full"}
SLOW_TESTS = {"test_overlay_draws_full_equations_and_notes_figures_without_one",
              "test_random_mutations_of_the_default_spec",
              "test_installed_entry_point_in_unrelated_folder"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        if (item.path.name in SLOW_MODULES or SLOW_FIXTURES & set(item.fixturenames)
                or item.originalname in SLOW_TESTS):
            item.add_marker(pytest.mark.slow)
