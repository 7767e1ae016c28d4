"""Time ho's first decision on Table III's 100-task instance, and where the time goes.

    python first_decision.py WORK ['{"workers": 2}' ['{"linearization_level": 0}']]

`ho` (10 / 30 calls, defaults otherwise; the JSON adds options) decides once from the
start state of `failure_testing` (paper regime, 4 assemblies cut to 100 tasks, seed 3),
with cpsat (1 worker per call, 60 s wall cap) at `max_deterministic_time` WORK (the
second JSON: CP-SAT parameters, as the solver's `parameters` option). Prints the
decision's wall and CPU time, its action and root costs (equal across code versions and
worker counts: the search is deterministic under call budgets), and the wall time spent
in a few functions (inclusive, so nested ones overlap) and in garbage collection.
"""

import gc
import json
import sys
import time
from collections import defaultdict

from hindsched.core.plugins import get_plugin
from hindsched.core.state import State
from hindsched.searches import parallel, planner, tree
from hindsched.solvers.cpsat import CpSatSolver

SPENT: dict[str, float] = defaultdict(float)
COUNT: dict[str, int] = defaultdict(int)


def timed(owner, name, label):
    inner = getattr(owner, name)

    def wrapper(*args, **kwargs):
        began = time.perf_counter()
        try:
            return inner(*args, **kwargs)
        finally:
            SPENT[label] += time.perf_counter() - began
            COUNT[label] += 1

    setattr(owner, name, wrapper)


timed(planner.Planner, "makespan", "estimates (Planner.makespan)")
timed(parallel.SolvePool, "solve", "low-level calls (SolvePool.solve)")
timed(tree.PolicyTree, "_expand", "tree expansion, estimates included")
timed(planner, "extract_trajectory", "trajectory extraction")
timed(planner, "determinize", "determinizations (estimates' and calls')")

collections: list[list] = []


def on_gc(phase, info):
    if phase == "start":
        collections.append([time.perf_counter(), info["generation"]])
    else:
        collections[-1][0] = time.perf_counter() - collections[-1][0]


def main():
    domain = get_plugin("domain", "failure_testing")(
        {"regime": "paper", "assemblies": 4, "tasks": 100, "seed": 3}
    )
    state = State.initial(domain.generate())
    solver = CpSatSolver(
        {
            "workers": 1,
            "time_limit_s": 60,
            "max_deterministic_time": float(sys.argv[1]),
            "parameters": json.loads(sys.argv[3]) if len(sys.argv) > 3 else {},
        }
    )
    options = {"exploration_calls": 10, "exploitation_calls": 30}
    if len(sys.argv) > 2:
        options.update(json.loads(sys.argv[2]))
    ho = get_plugin("search", "ho")(options)
    gc.callbacks.append(on_gc)
    wall, cpu = time.perf_counter(), time.process_time()
    decision = ho.decide(state, domain, solver)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    print(f"wall {wall:.2f} s, cpu (this process) {cpu:.2f} s, action {decision.action}")
    print({k: decision.stats[k] for k in ("solver_calls", "cache_hits", "tree_states", "root_costs")})
    for label, spent in SPENT.items():
        print(f"  {label}: {spent:.2f} s in {COUNT[label]} calls")
    full = [c for c in collections if c[1] == 2]
    print(
        f"  garbage collection: {sum(c[0] for c in collections):.2f} s in {len(collections)};"
        f" full {sum(c[0] for c in full):.2f} s in {len(full)}"
    )


if __name__ == "__main__":
    main()
