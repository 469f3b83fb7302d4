#!/usr/bin/env python3
"""``make bench`` (its Monte Carlo part): samples per second of ``glidecli montecarlo`` on a
shipped example with ``--jobs 1``, ``--jobs 2`` and a Dask LocalCluster of two workers, side by
side, the start-up apart (the draws and checks of every sample's case; the LocalCluster's start
and connection), and the per-sample digest of each engine (they must agree).

The runs are in this process (the engines' own code, as the command calls it); the tests prove
what they return, never how fast.

Usage: python scripts/bench_montecarlo.py [--samples 2000] [--case examples/lunar_return.yaml]
       [--no-dask]
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--case", default=str(ROOT / "examples" / "lunar_return.yaml"))
    parser.add_argument("--no-dask", action="store_true")
    args = parser.parse_args()

    from glidecli.simulation import montecarlo as mc
    from glidecli.simulation.dispersions import load_plan

    plan = load_plan(args.case)
    mc.run_plan(plan, samples=2, jobs=1)        # a warm-up: the imports, scipy's first calls
    start = time.perf_counter()
    mc.draw_all(plan, args.samples, plan.settings.seed)
    draws = time.perf_counter() - start
    rows = []
    digests = {}
    for name, jobs in (("--jobs 1", 1), ("--jobs 2", 2)):
        start = time.perf_counter()
        outcome = mc.run_plan(plan, samples=args.samples, jobs=jobs)
        wall = time.perf_counter() - start
        rows.append((name, draws, wall - draws, args.samples / (wall - draws)))
        digests[name] = mc.digest(outcome)
    if not args.no_dask:
        try:
            from glidecli.simulation.engines import dask_client, dask_mapper
        except ImportError:
            dask_client = None
        if dask_client is not None:
            start = time.perf_counter()
            with dask_client("dask-local", jobs=2) as client:
                up = time.perf_counter() - start
                start = time.perf_counter()
                outcome = mc.run_plan(plan, samples=args.samples, jobs=2,
                                      mapper=dask_mapper(client), engine="dask-local")
                wall = time.perf_counter() - start
            rows.append(("dask-local (2 workers)", up + draws, wall - draws,
                         args.samples / (wall - draws)))
            digests["dask-local"] = mc.digest(outcome)
    print(f"glidecli montecarlo {Path(args.case).name}, {args.samples} samples "
          f"(models: {', '.join(plan.case.models)} and the closed form)")
    print(f"{'engine':<24} {'start-up s':>10} {'run s':>8} {'samples/s':>10}")
    for name, up, run, rate in rows:
        print(f"{name:<24} {up:>10.2f} {run:>8.2f} {rate:>10.2f}")
    same = len(set(digests.values())) == 1
    print(f"per-sample digests {'identical' if same else 'DIFFER'}: "
          f"{next(iter(digests.values()))[:16]}")
    if not same:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
