"""Table I's criterion on ho's own calls: per recorded call, the work needed (warm-started
as ho warm-started it) to come within 5 % of the reference (best of the recorded w1.0
answer and a w2.0 answer)."""
import pickle, sys, time, json
from hindsched.solvers.cpsat import CpSatSolver
rec = pickle.load(open(sys.argv[1], "rb"))
ladder = [0.02, 0.05, 0.1, 0.2, 0.5]
out = []
for i, ((problem, hint, limit), s1, wall) in enumerate(rec):
    ref = s1.makespan
    s2 = CpSatSolver({"workers": 1, "time_limit_s": 120, "max_deterministic_time": 2.0}).solve(problem, hint)
    if s2.makespan is not None and (ref is None or s2.makespan < ref): ref = s2.makespan
    row = {"i": i, "n": len(problem.tasks) if hasattr(problem, "tasks") else None, "ref": ref, "w1": s1.makespan, "w1_wall": round(wall, 2), "hinted": hint is not None, "status1": str(s1.status), "ladder": {}}
    for w in ladder:
        t = time.perf_counter()
        s = CpSatSolver({"workers": 1, "time_limit_s": 60, "max_deterministic_time": w}).solve(problem, hint)
        row["ladder"][w] = (s.makespan, round(time.perf_counter() - t, 2))
    out.append(row); print(json.dumps(row), flush=True)
