"""Clairvoyant bounds of an experiment's scenarios, and how much of the room above them
each method leaves.

For every (case, run) of the experiment — the instance and scenario its methods
share — the best makespan any policy could reach knowing the scenario's draws
(``hindsched.experiments.clairvoyant``) is solved with CP-SAT, each result is
appended to the output as it completes (an interrupted run resumes where it
stopped) and, with ``--compare``, the methods' runs are set beside the bounds:
mean makespan, mean bound, the room reactive replanning leaves above the bound
(the most any policy could gain over it) and each method's excess over the bound.
It is a benchmark: numbers are printed, never asserted.

    python benchmarks/clairvoyant.py configs/paper/table2.yaml --output out/cv-table2.jsonl \\
        --compare out/table2
"""

from __future__ import annotations

import argparse
import functools
import json
import multiprocessing
import signal
import statistics
import sys
import time
from pathlib import Path
from typing import Any

from hindsched.core.errors import HindschedError, InputError
from hindsched.core.plugins import get_plugin
from hindsched.experiments.clairvoyant import clairvoyant_bound
from hindsched.experiments.config import load_experiment
from hindsched.experiments.specs import RunSpec, expand, instance
from hindsched.experiments.store import read_runs, repaired_runs


def bound_of(spec: RunSpec, time_limit_s: float) -> dict[str, Any]:
    """The clairvoyant bound of one run's instance and scenario, as a record."""
    domain, problem = instance(spec)
    solver = get_plugin("solver", "cpsat")({"workers": 1, "time_limit_s": time_limit_s})
    began = time.perf_counter()
    b = clairvoyant_bound(problem, domain, solver, spec.scenario)
    return {
        "case": spec.case,
        "run": spec.run,
        "seed": spec.scenario.seed,
        "problem": problem.name,
        "instance": _identity(spec),
        "bound": b.lower_bound,
        "makespan": b.makespan,
        "optimal": b.optimal,
        "failing": [f"{t}@{a}" for t, a in b.failing],
        "cases": b.cases,
        "time_s": round(time.perf_counter() - began, 3),
    }


def _ignore_sigint() -> None:
    """Workers leave Ctrl-C to the main process, which stops them."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _run_of(r: dict[str, Any]) -> tuple[str, int, int, str]:
    """What a bound and a method's run share when they are of the same instance and
    scenario (both records carry these)."""
    return (r["case"], r["run"], r["seed"], r["problem"])


def _identity(spec: RunSpec) -> str:
    """The full identity of a run's instance and scenario, kept with its bound."""
    return json.dumps([spec.case, spec.run, spec.scenario.seed, spec.domain, spec.problem])


def compare(bounds: list[dict[str, Any]], rows: list[dict[str, Any]], baseline: str) -> None:
    """Per case: each method's mean beside the mean bound of the same runs (runs of
    another instance or scenario are left out)."""
    bound = {_run_of(b): b["bound"] for b in bounds}
    rows = [r for r in rows if _run_of(r) in bound]
    base = {_run_of(r): r["makespan"] for r in rows if r["method"] == baseline}
    print(
        f"| case | method | runs | mean makespan | mean bound | above bound | {baseline}'s room |"
    )
    print("|---|---|---:|---:|---:|---:|---:|")
    for case, method in dict.fromkeys((r["case"], r["method"]) for r in rows):
        rs = [r for r in rows if (r["case"], r["method"]) == (case, method)]
        runs = [_run_of(r) for r in rs]
        mean = statistics.fmean(r["makespan"] for r in rs)
        lower = statistics.fmean(bound[k] for k in runs)
        room = "-"
        if all(k in base for k in runs):
            b_mean = statistics.fmean(base[k] for k in runs)
            room = f"{(b_mean - lower) / b_mean:.1%}"
        print(
            f"| {case} | {method} | {len(runs)} | {mean:.1f} | {lower:.1f} "
            f"| {(mean - lower) / lower:+.1%} | {room} |"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", type=Path, help="an experiment configuration")
    parser.add_argument("--output", type=Path, required=True, help="bounds file (JSON lines)")
    parser.add_argument("--case", action="append", default=[], help="only this case")
    parser.add_argument("--runs", type=int, help="only the first N runs of each case")
    parser.add_argument("--time-limit", type=float, default=120.0, help="per case, seconds")
    parser.add_argument("--workers", type=int, default=2, help="processes")
    parser.add_argument("--compare", type=Path, nargs="*", default=[], help="results to compare")
    parser.add_argument("--baseline", default="reactive")
    args = parser.parse_args()
    try:
        exp = load_experiment(args.config, cases=args.case, runs=args.runs)
        rows = [r for p in args.compare for r in read_runs(p)]
        done = repaired_runs(args.output) if args.output.exists() else []
    except (InputError, OSError) as err:
        print(f"clairvoyant.py: {err}", file=sys.stderr)
        sys.exit(2)
    first = exp.searches[0].label or exp.searches[0].name
    specs = [s for s in expand(exp) if s.method == first]
    have = {b.get("instance") for b in done}
    todo = [s for s in specs if _identity(s) not in have]
    args.output.parent.mkdir(parents=True, exist_ok=True)
    pool = multiprocessing.Pool(args.workers, initializer=_ignore_sigint)
    try:
        with args.output.open("a") as out:
            solve = functools.partial(bound_of, time_limit_s=args.time_limit)
            for n, record in enumerate(pool.imap_unordered(solve, todo), 1):
                out.write(json.dumps(record) + "\n")
                out.flush()
                done.append(record)
                print(
                    f"[{n}/{len(todo)}] case {record['case']} run {record['run']}: "
                    f"bound {record['bound']} ({record['cases']} cases, {record['time_s']} s)",
                    file=sys.stderr,
                )
        pool.close()
    except KeyboardInterrupt:
        pool.terminate()
        print("clairvoyant.py: interrupted; rerun to resume", file=sys.stderr)
        sys.exit(130)
    except HindschedError as err:
        pool.terminate()
        print(f"clairvoyant.py: {err}", file=sys.stderr)
        sys.exit(2)
    finally:
        pool.join()
    wanted = {_identity(s) for s in specs}
    bounds = [b for b in done if b.get("instance") in wanted]
    for case in dict.fromkeys(b["case"] for b in bounds):
        bs = [b for b in bounds if b["case"] == case]
        mean = statistics.fmean(b["bound"] for b in bs)
        optimal = sum(b["optimal"] for b in bs)
        print(f"case {case}: {len(bs)} runs, mean bound {mean:.1f}, {optimal} proven optimal")
    if rows:
        compare(bounds, rows, args.baseline)


if __name__ == "__main__":
    main()
