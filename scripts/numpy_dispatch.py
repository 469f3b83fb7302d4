"""Print the SIMD features numpy dispatches to on this CPU beyond its baseline, as a value for
``NPY_DISABLE_CPU_FEATURES`` (numpy's own switch, read when numpy is imported): ``make
test-baseline-cpu`` runs the fast suite with them disabled, so a test that holds only on this
CPU's kernels (e.g. ``np.exp`` equal to ``math.exp`` bit for bit, true without AVX-512 and false
with it) fails on this machine, not first on someone else's.

usage: python scripts/numpy_dispatch.py
"""
import sys


def dispatched():
    """The features numpy was built to dispatch to that this CPU has (none beyond the
    baseline: an empty list)."""
    try:
        from numpy._core import _multiarray_umath as umath  # numpy >= 2
    except ImportError:                                          # numpy 1.x
        from numpy.core import _multiarray_umath as umath
    found = umath.__cpu_features__
    return [name for name in umath.__cpu_dispatch__ if found.get(name)]


if __name__ == "__main__":
    print(" ".join(dispatched()))
    sys.exit(0)
