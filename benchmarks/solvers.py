"""Time to proven optimum of the exact solvers, and dispatch's makespan against the optimum.

On generated assembly problems (the `assembly` domain: the satellite-assembly
HTN template, 4 robots and a human, 1-2 capable agents per task, durations
10-25, a human 1.5x slower) of 10, 20 and 40 tasks, every exact solver (cpsat,
highs, pyomo) solves the same determinized problem with the same time limit and
the same number of threads, one after the other in this process; dispatch's
makespan is compared to the proven optimum. A benchmark: numbers are printed
(and optionally written as JSON), never asserted.

    python benchmarks/solvers.py --sizes 10 20 40 --seeds 0 1 2 3 4 --time-limit 60 --threads 2
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from importlib.metadata import version
from pathlib import Path
from typing import Any

from hindsched.core.plugins import registry
from hindsched.core.scheduling import SchedulingProblem, determinize
from hindsched.core.state import State
from hindsched.domains.assembly import AssemblyDomain

EXACT = ("cpsat", "highs", "pyomo")


def problem_of(tasks: int, seed: int, **team: Any) -> SchedulingProblem:
    """An assembly problem of ``tasks`` tasks: one assembly up to 26 tasks, more beyond."""
    assemblies = -(-tasks // 26)
    options = {"assemblies": assemblies, "tasks": tasks, **team}
    return determinize(State.initial(AssemblyDomain(options).generate(seed)))


def solver_options(name: str, limit: float, threads: int) -> dict[str, Any]:
    fields = registry()["solver"][name].cls.Options.model_fields
    options: dict[str, Any] = {"time_limit_s": limit}
    options["workers" if "workers" in fields else "threads"] = threads
    return options


def run(name: str, problem: SchedulingProblem, limit: float, threads: int) -> dict[str, Any]:
    cls = registry()["solver"][name].cls
    options = solver_options(name, limit, threads) if name in EXACT else {"time_limit_s": limit}
    began = time.perf_counter()
    result = cls(options).solve(problem)
    return {
        "status": str(result.status),
        "makespan": result.makespan,
        "bound": result.lower_bound,
        "seconds": round(time.perf_counter() - began, 3),
    }


def cell(r: dict[str, Any], limit: float) -> str:
    """Seconds to the proven optimum, or ``>limit`` when not proven."""
    text = f"{r['seconds']:.2f}s" if r["status"] == "optimal" else f">{limit:g}s"
    return f"{text:>8}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="*", default=[10, 20, 40])
    parser.add_argument("--seeds", type=int, nargs="*", default=[0, 1, 2, 3, 4])
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--threads", type=int, default=2, help="workers/threads per solver")
    parser.add_argument("--robots", type=int, default=4)
    parser.add_argument("--humans", type=int, default=1)
    parser.add_argument(
        "--shared-fraction", type=float, default=0.5, help="robot tasks a human can do too"
    )
    parser.add_argument("--json", type=Path, help="also write the rows here")
    args = parser.parse_args()
    team = {"robots": args.robots, "humans": args.humans, "shared_fraction": args.shared_fraction}

    load_before = os.getloadavg()
    print(
        f"# {platform.platform()}, {os.cpu_count()} cpus, python {platform.python_version()}; "
        f"ortools {version('ortools')}, highspy {version('highspy')}, pyomo {version('pyomo')}"
    )
    print(f"# load average at start: {' '.join(f'{x:.2f}' for x in load_before)}; team {team}")
    print(
        f"{'tasks':>5} {'seed':>4} {'opt':>5} | "
        + " ".join(f"{n:>8}" for n in EXACT)
        + f" | {'dispatch':>8} {'ratio':>6}"
    )
    warm = problem_of(10, 0, **team)
    for n in (*EXACT, "dispatch"):  # imports and first-call setup are not timed below
        run(n, warm, args.time_limit, args.threads)
    rows = []
    for size in args.sizes:
        for seed in args.seeds:
            problem = problem_of(size, seed, **team)
            results = {n: run(n, problem, args.time_limit, args.threads) for n in EXACT}
            results["dispatch"] = run("dispatch", problem, args.time_limit, 1)
            optimum = min(
                (results[n]["makespan"] for n in EXACT if results[n]["status"] == "optimal"),
                default=None,
            )
            ratio = results["dispatch"]["makespan"] / optimum if optimum else None
            rows.append(
                {"tasks": len(problem.tasks), "seed": seed, "optimum": optimum, "ratio": ratio}
                | results
            )
            print(
                f"{len(problem.tasks):>5} {seed:>4} {optimum if optimum else '?':>5} | "
                + " ".join(cell(results[n], args.time_limit) for n in EXACT)
                + f" | {results['dispatch']['makespan']:>8} "
                + (f"{ratio:>6.3f}" if ratio else f"{'?':>6}"),
                flush=True,
            )
    print("\nper size: median seconds to proven optimum (proven/runs), dispatch / optimum")
    for size in args.sizes:
        group = [r for r in rows if r["tasks"] == size]
        parts = []
        for n in EXACT:
            done = [r[n]["seconds"] for r in group if r[n]["status"] == "optimal"]
            med = f"{statistics.median(done):.2f}s" if done else "-"
            parts.append(f"{n} {med} ({len(done)}/{len(group)})")
        ratios = [r["ratio"] for r in group if r["ratio"]]
        mean = f"{statistics.mean(ratios):.3f}" if ratios else "-"
        print(f"  {size:>3} tasks: " + ", ".join(parts) + f"; dispatch x{mean}")
    load_after = os.getloadavg()
    print(f"# load average at end: {' '.join(f'{x:.2f}' for x in load_after)}")
    if args.json:
        meta = {"args": {k: str(v) for k, v in vars(args).items()}}
        meta["load"] = {"start": load_before, "end": load_after}
        args.json.write_text(json.dumps({**meta, "rows": rows}, indent=2))


if __name__ == "__main__":
    sys.exit(main())
