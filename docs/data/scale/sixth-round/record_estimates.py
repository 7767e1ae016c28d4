"""Record the states ho estimates and the (state, action) pairs it expands in its first 100-task decision (code of the commit run), into a pickle: python record_estimates.py OUT.pkl. The pickle holds Python objects of that commit and is not committed."""
import pickle, sys, time
from hindsched.core.plugins import get_plugin
from hindsched.core.state import State
from hindsched.solvers.cpsat import CpSatSolver
from hindsched.searches import planner as pl, tree as tr
domain = get_plugin("domain", "failure_testing")({"regime": "paper", "assemblies": 4, "tasks": 100, "seed": 3})
state = State.initial(domain.generate())
solver = CpSatSolver({"workers": 1, "time_limit_s": 60, "max_deterministic_time": 0.05, "parameters": {"linearization_level": 0}})
ho = get_plugin("search", "ho")({"exploration_calls": 10, "exploitation_calls": 30})
states, expands = [], []
orig_ms = pl.Planner.makespan
def ms(self, s):
    states.append(s); return orig_ms(self, s)
pl.Planner.makespan = ms
orig_exp = tr.PolicyTree._expand
def ex(self, node, action, schedule):
    expands.append((node.state, action)); return orig_exp(self, node, action, schedule)
tr.PolicyTree._expand = ex
t = time.perf_counter(); d = ho.decide(state, domain, solver); print("decide", time.perf_counter() - t, d.action)
pickle.dump({"states": states, "expands": expands, "action": d.action, "stats": d.stats}, open(sys.argv[1], "wb"))
print(len(states), len(expands))
