"""Brandimarte (or any .fjs) benchmark of the cpsat solver beside PyJobShop's CP-SAT model.

Measures, per instance and seed, the makespan, the proven bound and the gap to
the best known value of ``bks.csv``, with the same time limit and workers for
both models, run one after the other in this process. A benchmark: numbers are
printed (and optionally written as JSON or a markdown table), never asserted.
Every cpsat schedule goes through the schedule checker.

    python benchmarks/fjsp.py --time-limit 10 --workers 2 --seeds 0 1 2 --json out.json
    python benchmarks/fjsp.py --from-json out.json --markdown    # the table again
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import statistics
import sys
import time
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

from hindsched.core.schedule import check_schedule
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
    """Makespan and bound of cpsat on one instance; exits if the schedule is invalid."""
    problem = determinize(State.initial(read_fjs(path)))
    solver = CpSatSolver({"time_limit_s": limit, "workers": workers, "seed": seed, **opts})
    result = solver.solve(problem)
    errors = check_schedule(problem, result)
    if errors or not result.has_solution:
        sys.exit(f"{path}: cpsat gave no valid schedule ({result.status}): {errors[:3]}")
    return int(result.makespan or 0), int(result.lower_bound or 0)


def run_pyjobshop(path: Path, limit: float, workers: int, seed: int) -> tuple[int, int]:
    """Makespan and bound of PyJobShop's OR-Tools model on one instance."""
    import pyjobshop

    data = pyjobshop.read(path)
    result = pyjobshop.solve(data, time_limit=limit, num_workers=workers, random_seed=seed)
    return int(result.objective), int(result.lower_bound)


def _version(package: str) -> str:
    try:
        return version(package)
    except PackageNotFoundError:
        return "not installed"


def _gap(values: list[int], best: int) -> float:
    return statistics.mean(100 * (v - best) / best for v in values)


def measure(args: argparse.Namespace) -> dict[str, Any]:
    """Run every instance and seed; the rows and how they were measured."""
    bks = bks_table(args.dir)
    options = json.loads(args.cpsat_options)
    rows = []
    started = os.getloadavg()
    print(
        f"{'instance':<20} {'bks':>5} | {'cpsat':>7} {'bound':>6} {'gap%':>6} | "
        f"{'pyjobshop':>9} {'bound':>6} {'gap%':>6} | load"
    )
    for name in args.instances:
        path = args.dir / f"{name}.fjs"
        load = os.getloadavg()[0]
        ours, theirs = [], []
        for seed in args.seeds:
            t0 = time.perf_counter()
            ms, lb = run_cpsat(path, args.time_limit, args.workers, seed, **options)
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
            "cpsat_wall_s": [round(o[2], 2) for o in ours],
            "cpsat_gap": _gap([o[0] for o in ours], best),
            "pyjobshop": [t[0] for t in theirs],
            "pyjobshop_bound": [t[1] for t in theirs],
            "pyjobshop_gap": _gap([t[0] for t in theirs], best) if theirs else None,
            "load_1min_before": round(load, 2),
        }
        rows.append(row)
        pj = (
            f"{statistics.mean(row['pyjobshop']):>9.1f} {max(row['pyjobshop_bound']):>6} "
            f"{row['pyjobshop_gap']:>6.2f}"
            if theirs
            else f"{'-':>9} {'-':>6} {'-':>6}"
        )
        print(
            f"{name:<20} {best:>5} | {statistics.mean(row['cpsat']):>7.1f} "
            f"{max(row['cpsat_bound']):>6} {row['cpsat_gap']:>6.2f} | {pj} | {load:.2f}",
            flush=True,
        )
    return {
        "args": {k: str(v) for k, v in vars(args).items()},
        "rows": rows,
        "load_1min": {"start": round(started[0], 2), "end": round(os.getloadavg()[0], 2)},
        "machine": {"cpus": os.cpu_count(), "python": platform.python_version()},
        "versions": {p: _version(p) for p in ("ortools", "pyjobshop", "hindsched")},
    }


def summary(result: dict[str, Any]) -> str:
    """The mean gaps and the per-instance comparison, in one line."""
    rows = result["rows"]
    text = f"mean gap: cpsat {statistics.mean(r['cpsat_gap'] for r in rows):.2f}%"
    if all(r["pyjobshop"] for r in rows):
        pj_gap = statistics.mean(r["pyjobshop_gap"] for r in rows)
        at_or_below = sum(
            statistics.mean(r["cpsat"]) <= statistics.mean(r["pyjobshop"]) for r in rows
        )
        text += (
            f", pyjobshop {pj_gap:.2f}%; cpsat at or below pyjobshop on {at_or_below}/"
            f"{len(rows)} instances"
        )
    reached = sum(statistics.mean(r["cpsat"]) <= r["bks"] for r in rows)
    return text + f"; cpsat reaches BKS (mean over seeds) on {reached}/{len(rows)}"


def markdown(result: dict[str, Any]) -> str:
    """The rows as a markdown table, per seed and mean, with the summary below."""
    rows = result["rows"]
    with_pj = all(r["pyjobshop"] for r in rows)
    head = "| instance | BKS | cpsat per seed | cpsat mean | cpsat bound | cpsat gap % |"
    rule = "|---|---:|---|---:|---:|---:|"
    if with_pj:
        head += " PyJobShop per seed | PyJobShop mean | PyJobShop gap % | cpsat ≤ PyJobShop |"
        rule += "---|---:|---:|:---:|"
    lines = [head, rule]
    for r in rows:
        ours = statistics.mean(r["cpsat"])
        line = (
            f"| {r['instance'].split('/')[-1]} | {r['bks']} | "
            f"{', '.join(map(str, r['cpsat']))} | {ours:.1f} | {max(r['cpsat_bound'])} | "
            f"{r['cpsat_gap']:.2f} |"
        )
        if with_pj:
            theirs = statistics.mean(r["pyjobshop"])
            line += (
                f" {', '.join(map(str, r['pyjobshop']))} | {theirs:.1f} | "
                f"{r['pyjobshop_gap']:.2f} | {'yes' if ours <= theirs else 'no'} |"
            )
        lines.append(line)
    mean_ours = statistics.mean(r["cpsat_gap"] for r in rows)
    tail = f"| **mean** | | | | | **{mean_ours:.2f}** |"
    if with_pj:
        mean_pj = statistics.mean(r["pyjobshop_gap"] for r in rows)
        tail += f" | | **{mean_pj:.2f}** | |"
    lines.append(tail)
    return "\n".join(lines) + "\n\n" + summary(result) + "\n"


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
    parser.add_argument(
        "--cpsat-options",
        default="{}",
        help="further cpsat options as JSON, e.g. '{\"lns\": false}'",
    )
    parser.add_argument("--json", type=Path, help="also write the rows here")
    parser.add_argument("--markdown", action="store_true", help="also print a markdown table")
    parser.add_argument("--from-json", type=Path, help="print a previous run instead of running")
    args = parser.parse_args()

    if args.from_json:
        result = json.loads(args.from_json.read_text())
    else:
        result = measure(args)
        if args.json:
            args.json.write_text(json.dumps(result, indent=2))
    print(summary(result))
    if args.markdown:
        print()
        print(markdown(result))


if __name__ == "__main__":
    sys.exit(main())
