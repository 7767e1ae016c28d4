# Seventeenth round, R17-I (docs/data/failure-testing-2026-12-22/DECLARED.txt).
name: ft50-ho-blocks-1
description: >
  Table III's 50-task case (failure testing, paper regime, instance seed 3), run 1 of the 100 sampled scenarios of docs/data/ho-2026-12-18/table3-50-sampled-* (scenario seed = run): ho at the failure-testing budgets at the current code, the block-interval model (the default), side by side with ft50-ho-noblocks-1 under the same load; no bounds (the committed ones of the same scenarios are used).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: "50", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 50, seed: 3}}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30}
runs: 1
seed: 1
scenarios: random
gantt: []
executor: {name: process, workers: 1}
