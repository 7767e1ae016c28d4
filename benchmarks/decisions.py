"""Time per decision of one search on one run of an experiment config (issue 13).

Runs the (case, method, run) of an experiment's grid exactly as the experiment
would, times every decision, and writes one JSON line per decision (time, the
search's stats: low-level calls, cache hits, budget used) and a last line with
the run's makespan, so median, p95 and max per decision come from the file.
``--decisions N`` stops after N decisions (a first-decision measurement at 100
tasks needs no whole run); ``--profile FILE`` keeps a cProfile of the decisions
(``python -m pstats FILE``) and prints where the time went. A benchmark: nothing
is asserted.

    python benchmarks/decisions.py configs/paper/table3-100.yaml --case 100 --method ho \\
        --run 0 --output out/ho-100-run0.jsonl --profile out/ho-100-run0.prof
    python benchmarks/decisions.py --report out/*.jsonl
    python benchmarks/decisions.py --aggregate out/ho-100-run*.jsonl
    python benchmarks/decisions.py --runs out/ho-100-run*.jsonl --label ho > out/ho/runs.jsonl
"""

from __future__ import annotations

import argparse
import cProfile
import gzip
import io
import json
import math
import pstats
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from hindsched.core.domain import Domain
from hindsched.core.errors import HindschedError
from hindsched.core.plugins import get_plugin
from hindsched.core.search import Decision, Search
from hindsched.core.simulator import check_execution, simulate
from hindsched.core.solver import Solver
from hindsched.core.state import State
from hindsched.experiments.config import load_experiment
from hindsched.experiments.specs import expand, instance


class _Enough(Exception):
    """Raised by the timed search once it made the decisions asked for."""


class _Timed(Search):
    """Wraps a search: times each decision, writes it out, stops after ``limit``."""

    def __init__(
        self, inner: Search, out: Any, limit: int | None, profile: cProfile.Profile | None
    ):
        self.inner, self.out, self.limit, self.profile = inner, out, limit, profile
        self.name = inner.name
        self.count = 0

    def reset(self, seed: int = 0) -> None:
        self.inner.reset(seed)

    def decide(self, state: State, domain: Domain, solver: Solver) -> Decision:
        if self.limit is not None and self.count >= self.limit:
            raise _Enough
        began = time.perf_counter()
        cpu = time.process_time()
        if self.profile is not None:
            self.profile.enable()
        try:
            decision = self.inner.decide(state, domain, solver)
        finally:
            if self.profile is not None:
                self.profile.disable()
        row = {
            "decision": self.count,
            "time": state.time,
            "wall_s": round(time.perf_counter() - began, 4),
            "cpu_s": round(time.process_time() - cpu, 4),
            "tasks_left": sum(1 for t in state.tasks if t.phase.name != "DONE"),
            "action": [list(a) for a in decision.action],
            "stats": {k: v for k, v in decision.stats.items() if k != "alternatives"},
        }
        self.out.write(json.dumps(row) + "\n")
        self.out.flush()
        self.count += 1
        return decision


def measure(args: argparse.Namespace) -> None:
    exp = load_experiment(args.config, cases=[args.case])
    specs = [s for s in expand(exp) if s.method == args.method and s.run == args.run]
    if not specs:
        raise HindschedError(f"no run {args.run} of method {args.method} in case {args.case}")
    spec = specs[0]
    domain, problem = instance(spec)
    solver = get_plugin("solver", spec.solver[0])(json.loads(spec.solver[1]))
    inner = get_plugin("search", spec.search[0])(json.loads(spec.search[1]))
    profile = cProfile.Profile() if args.profile else None
    commit = (
        args.commit
        or subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=False
        ).stdout.strip()
    )
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    with open(args.output, "w", encoding="utf-8") as out:
        head = {
            "config": str(args.config),
            "case": args.case,
            "method": args.method,
            "run": args.run,
            "scenario": spec.scenario.name,
            "tasks": len(problem.tasks),
            "search": json.loads(spec.search[1]),
            "solver": [spec.solver[0], json.loads(spec.solver[1])],
            "commit": commit,
        }
        out.write(json.dumps({"header": head}) + "\n")
        timed = _Timed(inner, out, args.decisions, profile)
        began = time.perf_counter()
        try:
            result = simulate(problem, domain, timed, solver, spec.scenario)
        except _Enough:
            end = {"stopped_after": timed.count}
        else:
            errors = check_execution(result)
            end = {
                "makespan": result.makespan,
                "decisions": result.decisions,
                "errors": errors,
                # garbage collection made up for after the decisions, outside their wall_s
                "collection_s": round(sum(s.get("collection_s", 0.0) for s in result.stats), 2),
            }
        finally:
            close = getattr(inner, "close", None)
            if close is not None:
                close()
        end["wall_s"] = round(time.perf_counter() - began, 2)
        out.write(json.dumps({"end": end}) + "\n")
    if profile is not None:
        profile.dump_stats(args.profile)
        text = io.StringIO()
        pstats.Stats(profile, stream=text).sort_stats("cumulative").print_stats(30)
        print(text.getvalue())
    print(json.dumps(end))


def _rows(path: str) -> list[dict[str, Any]]:
    """The lines of a decision file, or a clear error for a missing or broken one."""
    try:
        if path.endswith(".gz"):
            with gzip.open(path, "rt", encoding="utf-8") as f:
                text = f.read()
        else:
            text = Path(path).read_text(encoding="utf-8")
        return [json.loads(line) for line in text.splitlines() if line.strip()]
    except (OSError, EOFError, json.JSONDecodeError) as err:
        raise HindschedError(f"cannot read decision file {path}: {err}") from None


def _pct(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, math.ceil(q * len(xs)) - 1)]


def report(paths: list[str]) -> None:
    """Per file: decisions, then first / median / p95 / max seconds per decision, in CPU
    time of the process (what a loaded machine does not inflate) and wall clock."""
    print(
        f"{'file':>28} {'dec':>4} | cpu: {'first':>6} {'median':>6} {'p95':>6} {'max':>6} "
        f"| wall: {'first':>6} {'median':>6} {'p95':>6} {'max':>6} | {'calls/dec':>9} makespan"
    )
    for p in paths:
        rows = _rows(p)
        decisions = [r for r in rows if "decision" in r]
        end = next((r["end"] for r in rows if "end" in r), {})
        if not decisions:
            continue
        cols = []
        for key in ("cpu_s", "wall_s"):
            xs = [r[key] for r in decisions]
            cols.append(
                f"{xs[0]:6.1f} {statistics.median(xs):6.1f} {_pct(xs, 0.95):6.1f} {max(xs):6.1f}"
            )
        calls = statistics.fmean(r["stats"].get("solver_calls", 0) for r in decisions)
        print(
            f"{Path(p).name:>28} {len(decisions):>4} | cpu: {cols[0]} | wall: {cols[1]} "
            f"| {calls:9.1f} {end.get('makespan', '-')}"
        )


def aggregate(paths: list[str]) -> None:
    """Over all the files (one run each, of one method): runs finished, decisions, median /
    p95 / max seconds per decision (wall clock and CPU), calls per decision, and the mean
    makespan of the finished runs with its standard error (issue 13's table)."""
    decisions: list[dict[str, Any]] = []
    makespans: list[float] = []
    for p in paths:
        rows = _rows(p)
        decisions += [r for r in rows if "decision" in r]
        # a file may hold several runs, concatenated: every end line counts
        makespans += [r["end"]["makespan"] for r in rows if "makespan" in r.get("end", {})]
    if not decisions:
        raise HindschedError("no decisions in the files")
    out: dict[str, Any] = {"files": len(paths), "runs_finished": len(makespans)}
    out["decisions"] = len(decisions)
    for key in ("wall_s", "cpu_s"):
        xs = [r[key] for r in decisions]
        out[key] = {
            "median": round(statistics.median(xs), 3),
            "p95": round(_pct(xs, 0.95), 3),
            "max": round(max(xs), 3),
        }
    calls = [r["stats"].get("solver_calls", 0) for r in decisions]
    out["calls_per_decision"] = round(statistics.fmean(calls), 2)
    if makespans:
        out["makespan_mean"] = round(statistics.fmean(makespans), 2)
        if len(makespans) > 1:
            out["makespan_se"] = round(statistics.stdev(makespans) / len(makespans) ** 0.5, 2)
        out["makespans"] = makespans
    print(json.dumps(out))


def runs(paths: list[str], label: str | None) -> None:
    """The finished runs of decision files (several runs per file allowed) as the records
    of a runs.jsonl (case, method, run, makespan) on stdout, for benchmarks/paired.py;
    ``label`` names the method instead of the config's label."""
    for p in paths:
        head: dict[str, Any] = {}
        for r in _rows(p):
            if "header" in r:
                head = r["header"]
            elif "end" in r and "makespan" in r["end"] and head:
                row = {
                    "case": head["case"],
                    "method": label or head["method"],
                    "run": head["run"],
                    "makespan": r["end"]["makespan"],
                }
                print(json.dumps(row))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("config", nargs="?")
    parser.add_argument("--case")
    parser.add_argument("--method")
    parser.add_argument("--run", type=int, default=0)
    parser.add_argument("--decisions", type=int, default=None)
    parser.add_argument("--output")
    parser.add_argument("--profile")
    parser.add_argument("--commit", help="the code's commit, when not run from a git clone")
    parser.add_argument("--report", nargs="+", help="summarise decision files")
    parser.add_argument(
        "--aggregate", nargs="+", help="one summary over decision files (runs of one method)"
    )
    parser.add_argument(
        "--runs", nargs="+", help="the finished runs of decision files, as runs.jsonl lines"
    )
    parser.add_argument("--label", help="with --runs: the method's name in those lines")
    args = parser.parse_args()
    try:
        if args.runs:
            runs(args.runs, args.label)
            return
        if args.report:
            report(args.report)
            return
        if args.aggregate:
            aggregate(args.aggregate)
            return
        if not (args.config and args.case and args.method and args.output):
            raise HindschedError("give CONFIG --case --method --output (or --report FILES)")
        measure(args)
    except HindschedError as err:
        print(f"decisions: {err}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
