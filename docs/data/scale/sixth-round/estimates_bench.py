"""Time the tree's hot paths on recorded first-decision data, best of 5, one core: python estimates_bench.py EST.pkl (from record_estimates.py). Prints transitions, hashing the new states, cold determinizations and cold estimates (dispatch eft), each with a fresh domain."""
import pickle, time, gc, sys
from hindsched.core.plugins import get_plugin
from hindsched.searches.planner import Planner
from hindsched.core.scheduling import determinize
from hindsched.core.dynamics import apply_action, transitions
gc.disable()
d = pickle.load(open(sys.argv[1], "rb"))
states, expands = d["states"], d["expands"]
best = {}
for rep in range(5):
    dom = get_plugin("domain", "failure_testing")({"regime": "paper", "assemblies": 4, "tasks": 100, "seed": 3})
    fresh = pickle.loads(pickle.dumps(expands))
    for s, a in fresh: hash(s)
    t = time.perf_counter(); out = [transitions(apply_action(s, a, check=False), dom) for s, a in fresh]; x = time.perf_counter() - t
    t = time.perf_counter(); [hash(tr.state) for o in out for tr in o]; y = time.perf_counter() - t
    dom2 = get_plugin("domain", "failure_testing")({"regime": "paper", "assemblies": 4, "tasks": 100, "seed": 3})
    p = Planner(dom2, get_plugin("solver", "dispatch")({"rule": "eft"}))
    ss = pickle.loads(pickle.dumps(states))
    t = time.perf_counter(); [determinize(s, dom2) for s in ss]; z = time.perf_counter() - t
    ss = pickle.loads(pickle.dumps(states))
    dom3 = get_plugin("domain", "failure_testing")({"regime": "paper", "assemblies": 4, "tasks": 100, "seed": 3})
    p = Planner(dom3, get_plugin("solver", "dispatch")({"rule": "eft"}))
    t = time.perf_counter(); [p.makespan(s) for s in ss]; w = time.perf_counter() - t
    for k, v in (("transitions", x), ("hash kids", y), ("determinize cold", z), ("estimator cold", w)):
        best[k] = min(best.get(k, 1e9), v)
print("  ".join(f"{k} {v:.3f}" for k, v in best.items()))
