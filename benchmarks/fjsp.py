"""Brandimarte (or any .fjs) benchmark of the cpsat solver beside PyJobShop's CP-SAT model.

Measures, per instance and seed, the makespan, the proven bound and the gap to
the best known value of ``bks.csv``, with the same time limit and workers for
both models, run one after the other in this process. A benchmark: numbers are
printed (and optionally written as JSON), never asserted.

    python benchmarks/fjsp.py --time-limit 10 --workers 2 --seeds 0 1 2
"""

from __future__ import annotations

import argparse
import csv
import json
import statistics
import sys
import time
from pathlib import Path

from hindsched.core.scheduling import determinize
from hindsched.core.state import State
from hindsched.domains.fjs import read_fjs
from hindsched.solvers.cpsat import CpSatSolver

DEFAULT_DIR = Path(__file__).resolve().parents[2] / "shared" / "benchmarks" / "fjsp"


def bks_table(root: Path) -> dict[str, int]:
    """Best known makespans by instance path (``brandimarte/mk01``)."""
    with open(root / "bks.csv", newline="") as fh:
        return {row["instance"]: int(row["ub"]) for row in csv.DictReader(fh)}


def run_cpsat(path: Path, limit: float, workers: int, seed: int, **opts: object) -> tuple[int, int]:
    problem = determinize(State.initial(read_fjs(path)))
    solver = CpSatSolver({"time_limit_s": limit, "workers": workers, "seed": seed, **opts})
    result = solver.solve(problem)
    return int(result.makespan or 0), int(result.lower_bound or 0)


def run_pyjobshop(path: Path, limit: float, workers: int, seed: int) -> tuple[int, int]:
    import pyjobshop

    data = pyjobshop.read(path)
    result = pyjobshop.solve(data, time_limit=limit, num_workers=workers, random_seed=seed)
    return int(result.objective), int(result.lower_bound)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dir", type=Path, default=DEFAULT_DIR)
    parser.add_argument(
        "--instances", nargs="*", default=[f"brandimarte/mk{i:02d}" for i in range(1, 11)]
    )
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seeds", type=int, nargs="*", default=[0, 1, 2])
    parser.add_argument("--no-pyjobshop", action="store_true")
    parser.add_argument("--json", type=Path, help="also write the rows here")
    args = parser.parse_args()

    bks = bks_table(args.dir)
    rows = []
    print(
        f"{'instance':<20} {'bks':>5} | {'cpsat':>7} {'bound':>6} {'gap%':>6} | "
        f"{'pyjobshop':>9} {'bound':>6} {'gap%':>6}"
    )
    for name in args.instances:
        path = args.dir / f"{name}.fjs"
        ours, theirs = [], []
        for seed in args.seeds:
            t0 = time.perf_counter()
            ms, lb = run_cpsat(path, args.time_limit, args.workers, seed)
            ours.append((ms, lb, time.perf_counter() - t0))
            if not args.no_pyjobshop:
                t0 = time.perf_counter()
                pms, plb = run_pyjobshop(path, args.time_limit, args.workers, seed)
                theirs.append((pms, plb, time.perf_counter() - t0))
        best = bks[name]
        row = {
            "instance": name,
            "bks": best,
            "cpsat": [o[0] for o in ours],
            "cpsat_bound": [o[1] for o in ours],
            "cpsat_gap": statistics.mean(100 * (o[0] - best) / best for o in ours),
            "pyjobshop": [t[0] for t in theirs],
            "pyjobshop_bound": [t[1] for t in theirs],
            "pyjobshop_gap": (
                statistics.mean(100 * (t[0] - best) / best for t in theirs) if theirs else None
            ),
        }
        rows.append(row)
        pj = (
            (
                f"{statistics.mean(row['pyjobshop']):>9.1f} {max(row['pyjobshop_bound']):>6} "
                f"{row['pyjobshop_gap']:>6.2f}"
            )
            if theirs
            else f"{'-':>9} {'-':>6} {'-':>6}"
        )
        print(
            f"{name:<20} {best:>5} | {statistics.mean(row['cpsat']):>7.1f} "
            f"{max(row['cpsat_bound']):>6} {row['cpsat_gap']:>6.2f} | {pj}",
            flush=True,
        )
    mean_gap = statistics.mean(r["cpsat_gap"] for r in rows)
    print(f"mean gap: cpsat {mean_gap:.2f}%", end="")
    if not args.no_pyjobshop:
        pj_gap = statistics.mean(r["pyjobshop_gap"] for r in rows)
        at_or_below = sum(
            statistics.mean(r["cpsat"]) <= statistics.mean(r["pyjobshop"]) for r in rows
        )
        print(
            f", pyjobshop {pj_gap:.2f}%; cpsat at or below pyjobshop on {at_or_below}/"
            f"{len(rows)} instances",
            end="",
        )
    reached = sum(statistics.mean(r["cpsat"]) <= r["bks"] for r in rows)
    print(f"; cpsat reaches BKS (mean over seeds) on {reached}/{len(rows)}")
    if args.json:
        args.json.write_text(
            json.dumps({"args": {k: str(v) for k, v in vars(args).items()}, "rows": rows}, indent=2)
        )


if __name__ == "__main__":
    sys.exit(main())
