"""Time ho's first decisions on Table III's 100-task instance under the paper's call budget.

    python first_decisions.py WORKERS DECISIONS ['{"exploit_leaves": 2}'] > decisions.json

`ho` (10 / 30 calls, `workers` WORKERS, the JSON adds options) decides DECISIONS times on
`failure_testing` (paper regime, 4 assemblies cut to 100 tasks, seed 3), from the start
state and then from the most likely next state of each decision's action, with cpsat as
`configs/paper/table3-100-work-lin0-2cores.yaml` has it (1 worker per call, work 0.05,
linear relaxation off) and garbage collection held as the simulator holds it. Prints each
decision's wall and main-process CPU time on stderr and the decisions (action and the
stats that are not wall-clock times) as JSON on stdout: equal JSON from two code versions
means they made the same decisions.
"""

import json
import sys
import time

from hindsched.core.collection import held
from hindsched.core.dynamics import apply_action, transitions
from hindsched.core.plugins import get_plugin
from hindsched.core.search import WALL_CLOCK_STATS
from hindsched.core.state import State


def main() -> None:
    domain = get_plugin("domain", "failure_testing")(
        {"regime": "paper", "assemblies": 4, "tasks": 100, "seed": 3}
    )
    state = State.initial(domain.generate())
    solver = get_plugin("solver", "cpsat")(
        {
            "workers": 1,
            "time_limit_s": 60,
            "max_deterministic_time": 0.05,
            "parameters": {"linearization_level": 0},
        }
    )
    options = {"exploration_calls": 10, "exploitation_calls": 30, "workers": int(sys.argv[1])}
    if len(sys.argv) > 3:
        options.update(json.loads(sys.argv[3]))
    ho = get_plugin("search", "ho")(options)
    out = []
    try:
        for k in range(int(sys.argv[2])):
            with held():
                wall, cpu = time.perf_counter(), time.process_time()
                decision = ho.decide(state, domain, solver)
                wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
            print(f"decision {k}: wall {wall:.2f} s cpu {cpu:.2f} s", file=sys.stderr)
            stats = {
                key: value
                for key, value in decision.stats.items()
                if key not in WALL_CLOCK_STATS and key != "alternatives"
            }
            out.append({"action": [list(a) for a in decision.action], "stats": stats})
            state = transitions(apply_action(state, decision.action), domain)[0].state
    finally:
        ho.close()
    print(json.dumps(out, sort_keys=True, default=str))


if __name__ == "__main__":
    main()
