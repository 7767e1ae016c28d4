"""Record every low-level call of ho's first decision at 100 tasks (paper budgets)."""
import pickle, sys, time
from hindsched.core.plugins import get_plugin
from hindsched.core.state import State
from hindsched.searches import parallel
from hindsched.solvers.cpsat import CpSatSolver

work = float(sys.argv[1]); out = sys.argv[2]
domain = get_plugin("domain", "failure_testing")({"regime": "paper", "assemblies": 4, "tasks": 100, "seed": 3})
state = State.initial(domain.generate())
rec = []
orig = parallel._solve
def _solve(solver, job):
    t = time.perf_counter(); s = orig(solver, job); rec.append((job, s, time.perf_counter() - t)); return s
parallel._solve = _solve
solver = CpSatSolver({"workers": 1, "time_limit_s": 60, "max_deterministic_time": work})
ho = get_plugin("search", "ho")({"exploration_calls": 10, "exploitation_calls": 30})
t = time.perf_counter()
import inspect
action = ho.decide(state, domain, solver) if hasattr(ho, "decide") else None
print("decision", time.perf_counter() - t, "calls", len(rec), action, flush=True)
pickle.dump(rec, open(out, "wb"))
