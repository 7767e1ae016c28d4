import time, sys, json
from hindsched.core.plugins import get_plugin
from hindsched.core.state import State
from hindsched.core.domain import Scenario
from hindsched.core.simulator import simulate

searches = sys.argv[1].split(",")
budgets = [float(x) for x in sys.argv[2].split(",")]
sizes = [int(x) for x in sys.argv[3].split(",")]
solver = get_plugin("solver", "cpsat")({"time_limit_s": 10, "workers": 1, "max_deterministic_time": 0.5})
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
                el = time.perf_counter() - t
                print(json.dumps({"tasks": len(problem.tasks), "search": name, "budget": b, "wall": round(el, 4), "over": round(el - b, 4), "fallback": d.stats.get("fallback"), "iters": d.stats.get("iterations")}), flush=True)
            except Exception as e:
                print(name, b, "ERROR", repr(e), flush=True)
