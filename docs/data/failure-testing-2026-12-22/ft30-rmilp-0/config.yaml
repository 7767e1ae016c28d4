# Seventeenth round, R17-A (docs/data/failure-testing-2026-12-22/DECLARED.txt).
name: ft30-rmilp-0
description: >
  Table III's 30-task case (failure testing, paper regime, instance seed 3), runs 0-99 of the 100 sampled scenarios of docs/data/ho-2026-12-18/table3-30-sampled (scenario seed = run): r-milp (the paper's reactive MILP: highs, 10 s a call, 1 thread), reactive for pairing; no bounds (the committed ones of the same scenarios are used).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: "30", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 30, seed: 3}}
searches:
  - {name: reactive}
  - {name: reactive, label: r-milp, solver: {name: highs, time_limit_s: 10, threads: 1}}
runs: 100
seed: 0
scenarios: random
gantt: []
executor: {name: process, workers: 1}
