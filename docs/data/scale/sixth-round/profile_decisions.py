"""cProfile of decisions LO..HI-1 of run 0 of table3-100-work-lin0-2cores.yaml (the simulator path, both workers): python profile_decisions.py LO HI OUT.prof (from the repository root)."""
import cProfile, json, pstats, sys, time
sys.path.insert(0, "benchmarks")
from hindsched.core.plugins import get_plugin
from hindsched.core.simulator import simulate
from hindsched.experiments.config import load_experiment
from hindsched.experiments.specs import expand, instance
from hindsched.core.search import Search

class Stop(Exception): pass

class Prof(Search):
    def __init__(self, inner, lo, hi, pr):
        self.inner, self.lo, self.hi, self.pr, self.k = inner, lo, hi, pr, 0
        self.name = inner.name
    def reset(self, seed=0): self.inner.reset(seed)
    def decide(self, state, domain, solver):
        if self.k >= self.hi: raise Stop
        on = self.k >= self.lo
        w = time.perf_counter(); c = time.process_time()
        if on: self.pr.enable()
        try: return self.inner.decide(state, domain, solver)
        finally:
            if on: self.pr.disable()
            print(self.k, sum(1 for t in state.tasks if t.phase.name != "DONE"), round(time.perf_counter() - w, 2), round(time.process_time() - c, 2), file=sys.stderr)
            self.k += 1

def main():
    exp = load_experiment("configs/paper/table3-100-work-lin0-2cores.yaml", cases=["100"])
    spec = [s for s in expand(exp) if s.method == "ho" and s.run == 0][0]
    domain, problem = instance(spec)
    solver = get_plugin("solver", spec.solver[0])(json.loads(spec.solver[1]))
    inner = get_plugin("search", spec.search[0])(json.loads(spec.search[1]))
    pr = cProfile.Profile()
    try:
        simulate(problem, domain, Prof(inner, int(sys.argv[1]), int(sys.argv[2]), pr), solver, spec.scenario)
    except Stop:
        pass
    finally:
        inner.close()
    pr.dump_stats(sys.argv[3])
    pstats.Stats(pr).sort_stats("cumtime").print_stats(60)

if __name__ == "__main__":
    main()
