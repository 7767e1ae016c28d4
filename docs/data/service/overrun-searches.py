"""Each search's decision time under a wall-clock budget, from a cell's first state.

    PYTHONPATH=src python docs/data/service/overrun-searches.py SEARCHES BUDGETS SIZES
    e.g. ho,reactive,lookahead 0.001,0.25,2.0 1,2    (sizes: assemblies, 26 tasks each)

One JSON line per (size, search, budget): wall time of ``decide`` and ``over`` = wall -
budget (cpsat with 1 worker, 10 s and 0.5 deterministic seconds per call; ho 20/40 calls,
the other searches' defaults).
"""

import json
import sys
import time

from hindsched.core.plugins import get_plugin
from hindsched.core.state import State

searches = sys.argv[1].split(",")
budgets = [float(x) for x in sys.argv[2].split(",")]
sizes = [int(x) for x in sys.argv[3].split(",")]
solver = get_plugin("solver", "cpsat")(
    {"time_limit_s": 10, "workers": 1, "max_deterministic_time": 0.5}
)
for asm in sizes:
    domain = get_plugin("domain", "incapacitated")({"assemblies": asm, "seed": 100})
    problem = domain.generate()
    s0 = State.initial(problem)
    for name in searches:
        opts = {"ho": {"exploration_calls": 20, "exploitation_calls": 40}}.get(name, {})
        for b in budgets:
            s = get_plugin("search", name)({**opts, "max_time_s": b})
            s.reset(0)
            t = time.perf_counter()
            try:
                d = s.decide(s0, domain, solver)
            except Exception as e:
                print(name, b, "ERROR", repr(e), flush=True)
                continue
            el = time.perf_counter() - t
            row = {"tasks": len(problem.tasks), "search": name, "budget": b}
            row |= {"wall": round(el, 4), "over": round(el - b, 4)}
            row |= {"fallback": d.stats.get("fallback"), "iters": d.stats.get("iterations")}
            print(json.dumps(row), flush=True)
