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


class Hung(BaseException):
    """Raised by the alarm of :class:`no_hang`; not an OSError (which a loader would catch)."""


class no_hang:
    """Fail a test whose body blocks (a FIFO opened for reading, a runaway loop) for more than
    ``seconds``, instead of hanging the suite."""

    def __init__(self, seconds=5):
        self.seconds = seconds

    def __enter__(self):
        import signal

        def alarm(signum, frame):
            raise Hung(f"blocked for {self.seconds} s")

        self.old = signal.signal(signal.SIGALRM, alarm)
        signal.alarm(self.seconds)

    def __exit__(self, *exc):
        import signal

        signal.alarm(0)
        signal.signal(signal.SIGALRM, self.old)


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


# `make test-fast` runs `pytest -m "not slow"`: the tests below cost most of the suite's CPU
# (real processes, the whole report, every figure in every format); `make test` runs them all.
SLOW_MODULES = {"test_integrity.py"}
SLOW_FIXTURES = {"full"}
SLOW_TESTS = {  # module::test (all its parameters): a few seconds of CPU each
    "test_cli.py::test_overlay_draws_full_equations_and_notes_figures_without_one",
    "test_cli.py::test_installed_entry_point_in_unrelated_folder",
    "test_hostile.py::test_random_mutations_of_the_default_spec",
    "test_shallow_sounding.py::test_verify_catches_a_perturbed_closed_form",
    "test_shallow_sounding.py::test_fig08_shallow_path_against_full_equations",
    "test_shallow_sounding.py::test_worst_validation_run_within_the_bounds_fits_its_budget",
    "test_verify_claims.py::test_fig04_validation_matches_an_independent_integration",
    "test_verify_claims.py::test_claims_command_formats",
    "test_report.py::test_small_pdf_page_count_outline_and_determinism",
    "test_homogeneous.py::test_fig04_overlay_stops_at_the_vertical_and_matches_verify",
    "test_reentry.py::test_overlay_curves_are_dashed_and_finite",
    "test_incremental.py::test_a_corrupted_manifest_means_a_full_rebuild",
    "test_incremental.py::test_force_and_options_rebuild",
    "test_spherical.py::test_column_tends_to_the_flat_validation_as_the_radius_grows",
    "test_simulate.py::test_every_example_at_once_and_one_bad_case_writes_nothing",
}


def pytest_collection_modifyitems(config, items):
    for item in items:
        if (item.path.name in SLOW_MODULES or SLOW_FIXTURES & set(item.fixturenames)
                or f"{item.path.name}::{item.originalname}" in SLOW_TESTS):
            item.add_marker(pytest.mark.slow)
