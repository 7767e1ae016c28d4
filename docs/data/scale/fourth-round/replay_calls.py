"""Solve the low-level calls of a recorded decision again, to compare machine speed.

    python replay_calls.py CALLS.pkl [WORK ['{"linearization_level": 0}']]

CALLS.pkl is what `docs/data/scale/call-work/record_calls.py WORK CALLS.pkl` records (every
call of ho's first decision: problem, warm start, limit, answer, wall time). Each call is
solved again with cpsat at the recorded work limit (0.1 here: the file of record_calls.py
0.1), or at WORK with the given CP-SAT parameters; prints the replay's total wall time
and makespans beside the recorded ones.
"""

import json
import pickle
import sys
import time

from hindsched.solvers.cpsat import CpSatSolver

calls = pickle.load(open(sys.argv[1], "rb"))
solver = CpSatSolver(
    {
        "workers": 1,
        "time_limit_s": 60,
        "max_deterministic_time": float(sys.argv[2]) if len(sys.argv) > 2 else 0.1,
        "parameters": json.loads(sys.argv[3]) if len(sys.argv) > 3 else {},
    }
)
began = time.perf_counter()
answers = [solver.solve(problem, hint, limit) for (problem, hint, limit), _, _ in calls]
print(f"replayed {len(calls)} calls in {time.perf_counter() - began:.2f} s, makespans sum "
      f"{sum(a.makespan for a in answers)}")
print(f"recorded: {sum(c[2] for c in calls):.2f} s, makespans sum "
      f"{sum(c[1].makespan for c in calls)}")
