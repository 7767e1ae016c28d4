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
from hindsched.experiments.store import read_runs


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
        "bound": b.lower_bound,
        "makespan": b.makespan,
        "optimal": b.optimal,
        "failing": [f"{t}@{a}" for t, a in b.failing],
        "cases": b.cases,
        "time_s": round(time.perf_counter() - began, 3),
    }


def _drop_partial_line(path: Path) -> None:
    """Cut a half-written last line (a run killed while writing) before appending."""
    if not path.exists():
        return
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        path.write_bytes(data[: data.rfind(b"\n") + 1])


def _ignore_sigint() -> None:
    """Workers leave Ctrl-C to the main process, which stops them."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def compare(bounds: list[dict[str, Any]], rows: list[dict[str, Any]], baseline: str) -> None:
    """Per case: each method's mean beside the mean bound of the same runs."""
    by_run = {(b["case"], b["run"]): b["bound"] for b in bounds}
    print(
        f"| case | method | runs | mean makespan | mean bound | above bound | {baseline}'s room |"
    )
    print("|---|---|---:|---:|---:|---:|---:|")
    for case, method in dict.fromkeys((r["case"], r["method"]) for r in rows):
        rs = [r for r in rows if (r["case"], r["method"]) == (case, method)]
        rs = [r for r in rs if (case, r["run"]) in by_run]
        if not rs:
            continue
        base = {
            r["run"]: r["makespan"]
            for r in rows
            if (r["case"], r["method"]) == (case, baseline) and (case, r["run"]) in by_run
        }
        mean = statistics.fmean(r["makespan"] for r in rs)
        bound = statistics.fmean(by_run[case, r["run"]] for r in rs)
        room = "-"
        if all(r["run"] in base for r in rs):
            b_mean = statistics.fmean(base[r["run"]] for r in rs)
            room = f"{(b_mean - bound) / b_mean:.1%}"
        print(
            f"| {case} | {method} | {len(rs)} | {mean:.1f} | {bound:.1f} "
            f"| {(mean - bound) / bound:+.1%} | {room} |"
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
        done = read_runs(args.output) if args.output.exists() else []
    except (InputError, OSError) as err:
        print(f"clairvoyant.py: {err}", file=sys.stderr)
        sys.exit(2)
    first = exp.searches[0].label or exp.searches[0].name
    have = {(b["case"], b["run"]) for b in done}
    todo = [s for s in expand(exp) if s.method == first and (s.case, s.run) not in have]
    args.output.parent.mkdir(parents=True, exist_ok=True)
    _drop_partial_line(args.output)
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
    wanted = {(s.case, s.run) for s in expand(exp)}
    bounds = [b for b in done if (b["case"], b["run"]) in wanted]
    for case in dict.fromkeys(b["case"] for b in bounds):
        bs = [b for b in bounds if b["case"] == case]
        mean = statistics.fmean(b["bound"] for b in bs)
        optimal = sum(b["optimal"] for b in bs)
        print(f"case {case}: {len(bs)} runs, mean bound {mean:.1f}, {optimal} proven optimal")
    if rows:
        compare(bounds, rows, args.baseline)


if __name__ == "__main__":
    main()
