"""Clairvoyant bounds of an experiment's scenarios, and how much of the room above them
each method leaves.

A thin wrapper of the package's room accounting (``hindsched.experiments.room``,
which ``hindsched experiment`` runs into ``bounds.jsonl`` by itself): for every
(case, run) of the experiment, the best makespan any policy could reach knowing the
scenario's draws, solved by CP-SAT (one worker, deterministic work limit) in worker
processes, each record appended as it completes (an interrupted run resumes where
it stopped); with ``--compare``, the methods' runs are set beside the bounds: the
room reactive replanning leaves and each method's captured share. It is a
benchmark: numbers are printed, never asserted.

    python benchmarks/clairvoyant.py configs/paper/table2.yaml --output out/cv-table2.jsonl \\
        --compare out/table2
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path
from typing import Any

from hindsched.core.errors import HindschedError, InputError
from hindsched.experiments import executors
from hindsched.experiments.config import load_experiment
from hindsched.experiments.room import bound_specs, room_of, solve_bound
from hindsched.experiments.store import BoundStore, read_runs


def compare(exp: Any, bounds: list[dict[str, Any]], rows: list[dict[str, Any]]) -> None:
    """Per case: the room above the baseline and each method's captured share."""
    baseline = exp.config.room_baseline
    print(f"| case | runs | mean bound | {baseline}'s room | method | captured share | gain |")
    print("|---|---:|---:|---:|---|---:|---:|")
    methods = [s.title for s in exp.config.searches]
    for case in exp.config.cases:
        mine = [r for r in rows if r["case"] == case.label]
        room = room_of(mine, [b for b in bounds if b["case"] == case.label], methods, baseline)
        if not room or not room["runs"]:
            continue
        for m, cap in room["captured"].items():
            share = "-" if cap["share"] is None else f"{cap['share']:.1%}"
            print(
                f"| {case.label} | {room['runs']} | {room['bound']['mean']:.1f} "
                f"| {room['room']:.1%} | {m} | {share} "
                f"| {cap['diff_mean']:+.1f} ± {cap['diff_stderr']:.1f} |"
            )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", type=Path, help="an experiment configuration")
    parser.add_argument("--output", type=Path, required=True, help="bounds file (JSON lines)")
    parser.add_argument("--case", action="append", default=[], help="only this case")
    parser.add_argument("--runs", type=int, help="only the first N runs of each case")
    parser.add_argument("--time-limit", type=float, help="per bound, seconds (default: config)")
    parser.add_argument("--workers", type=int, default=2, help="processes")
    parser.add_argument("--compare", type=Path, nargs="*", default=[], help="results to compare")
    args = parser.parse_args()
    overrides = {} if args.time_limit is None else {"bound_time_limit_s": args.time_limit}
    try:
        exp = load_experiment(args.config, {**overrides, "bound": True}, args.case, args.runs)
        rows = [r for p in args.compare for r in read_runs(p)]
        store = BoundStore(args.output, resume=True)
    except (InputError, OSError) as err:
        print(f"clairvoyant.py: {err}", file=sys.stderr)
        sys.exit(2)
    wanted = bound_specs(exp)
    have = store.done()
    todo = [b for b in wanted if b.identity not in have]
    try:
        jobs = executors.run(todo, "process", args.workers, None, solve_bound)
        for n, record in enumerate(jobs, 1):
            store.append(record)
            print(
                f"[{n}/{len(todo)}] case {record['case']} run {record['run']}: "
                f"bound {record['bound']} ({record.get('cases', '-')} cases, "
                f"{record['time_s']} s)",
                file=sys.stderr,
            )
    except KeyboardInterrupt:
        print("clairvoyant.py: interrupted; rerun to resume", file=sys.stderr)
        sys.exit(130)
    except HindschedError as err:
        print(f"clairvoyant.py: {err}", file=sys.stderr)
        sys.exit(2)
    finally:
        store.close()
    bounds = [b for b in store.wanted({b.identity for b in wanted}) if b["status"] == "ok"]
    for case in dict.fromkeys(b["case"] for b in bounds):
        bs = [b for b in bounds if b["case"] == case]
        mean = statistics.fmean(b["bound"] for b in bs)
        optimal = sum(b["optimal"] for b in bs)
        print(f"case {case}: {len(bs)} runs, mean bound {mean:.1f}, {optimal} proven optimal")
    if rows:
        compare(exp, bounds, rows)


if __name__ == "__main__":
    main()
