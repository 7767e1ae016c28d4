"""Makespans and schedules of a rerun against committed runs, by (method, run).

python compare.py COMMITTED_RUNS RERUN_RUNS
"""

import sys
from pathlib import Path

from hindsched.experiments.store import read_runs

old = {(r["method"], r["run"]): r for r in read_runs(Path(sys.argv[1]))}
new = {(r["method"], r["run"]): r for r in read_runs(Path(sys.argv[2]))}
same = 0
for key in sorted(new):
    o, n = old.get(key), new[key]
    if o is None:
        print(key, "not in the committed runs")
        continue
    identical = o["schedule"] == n["schedule"]
    ok = o["makespan"] == n["makespan"] and o["problem"] == n["problem"] and identical
    same += ok
    verdict = "schedule identical" if identical else "SCHEDULE DIFFERS"
    print(key, n["problem"], "committed", o["makespan"], "rerun", n["makespan"], verdict)
print(f"{same} identical, {len(new) - same} different, of {len(new)}")
