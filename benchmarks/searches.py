"""Benchmark of the high-level searches on the incapacitated domain (issue 5).

For each size, every search runs the same seeded scenarios; the script prints
mean makespan and standard error, planning time per decision (mean, median),
low-level solver calls per decision, cache hit rate and, for ho, the share of
trajectories that merged entirely into the existing tree. It is a benchmark:
numbers are printed (and kept in the output directory's runs.jsonl), never
asserted.

    python benchmarks/searches.py --runs 30 --sizes 1 2 --output out/bench-searches
    python benchmarks/searches.py --from-runs out/table2    # any experiment's records
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

from hindsched.core.config import PluginSpec
from hindsched.core.errors import InputError
from hindsched.experiments.config import CaseConfig, ExperimentConfig, resolve_experiment
from hindsched.experiments.runner import run_experiment
from hindsched.experiments.store import read_runs

SEARCHES = [
    {"name": "reactive"},
    {"name": "mcts"},
    {"name": "lookahead"},
    {"name": "ho"},
]


def report(rows: list[dict]) -> None:
    """The table, per case and method in the order they appear in ``rows``."""
    print(
        f"\n{'case':>5} {'method':>10} {'runs':>4} {'makespan':>16} {'s/decision':>11} "
        f"{'median':>8} {'calls/dec':>9} {'cache hit':>9} {'merged':>7}"
    )
    keys = list(dict.fromkeys((r["case"], r["method"]) for r in rows))
    for case, method in keys:
        rs = [r for r in rows if r["case"] == case and r["method"] == method]
        ms = [r["makespan"] for r in rs]
        se = statistics.stdev(ms) / len(ms) ** 0.5 if len(ms) > 1 else 0.0
        decisions = sum(r["decisions"] for r in rs)
        calls = sum(r["solver_calls"] for r in rs)
        hits = sum(r["cache_hits"] for r in rs)
        traj = sum(r["trajectories"] for r in rs)
        merged = f"{sum(r['merged'] for r in rs) / traj:.0%}" if traj else "-"
        print(
            f"{case:>5} {method:>10} {len(rs):>4} {statistics.fmean(ms):9.1f} ± {se:4.1f} "
            f"{statistics.fmean(r['planning_time_mean_s'] for r in rs):11.3f} "
            f"{statistics.median(r['planning_time_median_s'] for r in rs):8.3f} "
            f"{calls / max(decisions, 1):9.1f} "
            f"{hits / max(calls + hits, 1):9.0%} {merged:>7}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--sizes", type=int, nargs="*", default=[1, 2], help="assemblies (26 tasks each)"
    )
    parser.add_argument("--runs", type=int, default=30)
    parser.add_argument("--instance-seed", type=int, default=11)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--executor", default="process")
    parser.add_argument("--deterministic-time", type=float, default=1.0)
    parser.add_argument("--output", type=Path, default=Path("out/bench-searches"))
    parser.add_argument("--resume", action="store_true")
    parser.add_argument(
        "--from-runs",
        type=Path,
        nargs="*",
        help="print the table of finished experiments (runs.jsonl or their directories)",
    )
    args = parser.parse_args()
    if args.from_runs:
        try:
            rows = [r for p in args.from_runs for r in read_runs(p)]
        except InputError as err:
            print(f"searches.py: {err}", file=sys.stderr)
            sys.exit(2)
        report(rows)
        return

    cases = [
        CaseConfig(
            label=f"{26 * n}",
            domain=PluginSpec(name="incapacitated", assemblies=n, seed=args.instance_seed),
        )
        for n in args.sizes
    ]
    config = ExperimentConfig(
        name="bench-searches",
        cases=cases,
        solver=PluginSpec(
            name="cpsat", workers=1, time_limit_s=30, max_deterministic_time=args.deterministic_time
        ),
        searches=[PluginSpec(**s) for s in SEARCHES],
        runs=args.runs,
    )
    exp = resolve_experiment(config, Path.cwd() / "bench.yaml")
    run_experiment(exp, args.output, args.resume, args.executor, args.workers, figures=False)
    report(read_runs(args.output))


if __name__ == "__main__":
    main()
