# Seventeenth round, R17-B (docs/data/failure-testing-2026-12-22/DECLARED.txt).
name: ft50-cheap-50
description: >
  Table III's 50-task case (failure testing, paper regime, instance seed 3), runs 50-99 of the 100 sampled scenarios of docs/data/ho-2026-12-18/table3-50-sampled-* (scenario seed = run): the hedges and r-milp, reactive for pairing; no bounds (the committed ones of the same scenarios are used).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: "50", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 50, seed: 3}}
searches:
  - {name: reactive}
  - {name: prevent-all}
  - {name: static-hedge}
  - {name: reactive, label: r-milp, solver: {name: highs, time_limit_s: 10, threads: 1}}
runs: 50
seed: 50
scenarios: random
gantt: []
executor: {name: process, workers: 1}
