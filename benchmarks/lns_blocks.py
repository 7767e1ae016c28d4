"""The cpsat LNS on mitigation and prevention problems of 50-100+ tasks (issue 13.3).

Mitigation problems (eq. 13) carry blocks: a robot down from the end of its
failing attempt until the human's reset ends; before the LNS modelled them, cpsat
left them to the whole model. For seeded incapacitated-robot instances and seeded
failing attempts, this solves each mitigation problem and its prevention problem
(eq. 14: the same attempts forbidden) with cpsat as the studies call it (one
worker, a work limit) with the LNS on and off, and writes one JSON line per solve:
makespan, bound, CPU and wall time, every schedule checked. ``--intervals off``
(or ``both``) states the blocks as one disjunction per task, as cpsat did before
they became intervals (``block_intervals``). A benchmark: numbers are printed,
never asserted. CPU time is the process's (the machine may be shared).

    python benchmarks/lns_blocks.py --assemblies 2 4 --instances 3 --work 1.0 \\
        --output docs/data/scale/lns-blocks.jsonl
    python benchmarks/lns_blocks.py --report docs/data/scale/lns-blocks.jsonl
"""

from __future__ import annotations

import argparse
import json
import random
import statistics
import sys
import time
from pathlib import Path

from hindsched.core.plugins import get_plugin
from hindsched.core.schedule import check_schedule
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.state import State
from hindsched.solvers.cpsat import CpSatSolver

INTERVALS = {"on": (True,), "off": (False,), "both": (False, True)}


def problems(assemblies: int, seed: int, failing: int) -> dict[str, SchedulingProblem]:
    """The mitigation and prevention problems of one instance and seeded failures."""
    domain = get_plugin("domain", "incapacitated")({"assemblies": assemblies, "seed": seed})
    cell = domain.generate()
    attempts = sorted((t.id, a) for t in cell.tasks for a in t.failure)
    chosen = random.Random(seed).sample(attempts, failing)
    root = State.initial(cell)
    return {
        "mitigation": determinize(root, domain, failing=chosen),
        "prevention": determinize(root, domain, forbidden=chosen),
    }


def solve(problem: SchedulingProblem, lns: bool, work: float, intervals: bool = True) -> dict:
    solver = CpSatSolver(
        {
            "workers": 1,
            "time_limit_s": 600,
            "max_deterministic_time": work,
            "lns": lns,
            "block_intervals": intervals,
        }
    )
    cpu, wall = time.process_time(), time.perf_counter()
    result = solver.solve(problem)
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    errors = check_schedule(problem, result)
    if errors:
        raise AssertionError(f"invalid schedule: {errors[:3]}")
    return {
        "status": str(result.status),
        "makespan": result.makespan,
        "lower_bound": result.lower_bound,
        "cpu_s": round(cpu, 3),
        "wall_s": round(wall, 3),
    }


def measure(args: argparse.Namespace) -> None:
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    with open(args.output, "a", encoding="utf-8") as out:
        for assemblies in args.assemblies:
            for seed in range(args.seed, args.seed + args.instances):
                for kind, problem in problems(assemblies, seed, args.failing).items():
                    for work in args.work:
                        for intervals in INTERVALS[args.intervals]:
                            for lns in (False, True):
                                row = {
                                    "assemblies": assemblies,
                                    "seed": seed,
                                    "kind": kind,
                                    "tasks": len(problem.tasks),
                                    "blocks": len(problem.blocks),
                                    "work": work,
                                    "lns": lns,
                                    "block_intervals": intervals,
                                    **solve(problem, lns, work, intervals),
                                }
                                out.write(json.dumps(row) + "\n")
                                out.flush()
                                print(json.dumps(row), flush=True)


def report(path: str) -> None:
    rows = [json.loads(x) for x in Path(path).read_text(encoding="utf-8").splitlines() if x]
    for r in rows:
        r.setdefault("block_intervals", False)  # rows written before the option
    groups = sorted({(r["kind"], r["tasks"], r["work"], r["block_intervals"]) for r in rows})
    print(
        "| problem | tasks | work | blocks as | n | makespan whole | makespan LNS "
        "| LNS better/same/worse | proven whole / LNS | CPU s whole | CPU s LNS |"
    )
    print("|---|---:|---:|---|---:|---:|---:|---|---|---:|---:|")
    for group in groups:
        kind, tasks, work, intervals = group
        pairs = {}
        for r in rows:
            if (r["kind"], r["tasks"], r["work"], r["block_intervals"]) == group:
                pairs.setdefault((r["assemblies"], r["seed"]), {})[r["lns"]] = r
        both = [p for p in pairs.values() if len(p) == 2]
        if not both:
            continue
        whole = [p[False]["makespan"] for p in both]
        lns = [p[True]["makespan"] for p in both]
        better = sum(b < a for a, b in zip(whole, lns, strict=True))
        worse = sum(b > a for a, b in zip(whole, lns, strict=True))
        cpu_w = statistics.fmean(p[False]["cpu_s"] for p in both)
        cpu_l = statistics.fmean(p[True]["cpu_s"] for p in both)
        proven = [sum(p[x]["status"] == "optimal" for p in both) for x in (False, True)]
        shape = "intervals" if intervals else "disjunctions"
        print(
            f"| {kind} | {tasks} | {work} | {shape} | {len(both)} | "
            f"{statistics.fmean(whole):.1f} | {statistics.fmean(lns):.1f} | "
            f"{better}/{len(both) - better - worse}/{worse} | {proven[0]} / {proven[1]} | "
            f"{cpu_w:.1f} | {cpu_l:.1f} |"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--assemblies", type=int, nargs="+", default=[2, 4])
    parser.add_argument("--instances", type=int, default=3)
    parser.add_argument("--seed", type=int, default=100)
    parser.add_argument("--failing", type=int, default=2)
    parser.add_argument("--work", type=float, nargs="+", default=[1.0])
    parser.add_argument("--intervals", choices=sorted(INTERVALS), default="on")
    parser.add_argument("--output")
    parser.add_argument("--report")
    args = parser.parse_args()
    if args.report:
        report(args.report)
    elif args.output:
        measure(args)
    else:
        print("lns_blocks: give --output FILE (or --report FILE)", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
