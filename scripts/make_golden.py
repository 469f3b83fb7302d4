"""Regenerate the golden CSVs in tests/golden (``make golden``; deliberately, never in tests).

usage: python scripts/make_golden.py [N ...]   (default: every figure of the default spec)
"""
import pathlib
import sys

from glidecli.pipeline import compute
from glidecli.spec import load_spec
from glidecli.writers.csvfile import write_csv

GOLDEN = pathlib.Path(__file__).resolve().parent.parent / "tests" / "golden"


def main(argv):
    spec = load_spec()
    numbers = [int(a) for a in argv] or list(spec.figures)
    GOLDEN.mkdir(parents=True, exist_ok=True)
    for n in numbers:
        _, result = compute(spec, n)
        path = GOLDEN / f"fig{n:02d}.csv"
        write_csv(result, path)
        print(path)


if __name__ == "__main__":
    main(sys.argv[1:])
