import cProfile, pstats, sys
from hindsched.core.plugins import get_plugin
from hindsched.core.state import State
from hindsched.solvers.cpsat import CpSatSolver
domain = get_plugin("domain", "failure_testing")({"regime": "paper", "assemblies": 4, "tasks": 100, "seed": 3})
state = State.initial(domain.generate())
solver = CpSatSolver({"workers": 1, "time_limit_s": 60, "max_deterministic_time": float(sys.argv[1])})
ho = get_plugin("search", "ho")({"exploration_calls": 10, "exploitation_calls": 30})
cProfile.run("d = ho.decide(state, domain, solver)", "/work/scratch/dec.prof")
print(d.wall_time_s)
p = pstats.Stats("/work/scratch/dec.prof"); p.sort_stats("cumulative").print_stats(45)
