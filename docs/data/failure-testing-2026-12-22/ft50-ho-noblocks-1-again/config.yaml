# Seventeenth round, R17-H (docs/data/failure-testing-2026-12-22/DECLARED.txt).
name: ft50-ho-noblocks-1
description: >
  Table III's 50-task case (failure testing, paper regime, instance seed 3), run 1 of the 100 sampled scenarios of docs/data/ho-2026-12-18/table3-50-sampled-* (scenario seed = run): ho at the failure-testing budgets with the solver's block_intervals off (the model of commit bf063c8), to see whether the block-interval model is why R17-C planned longer than R12-B; no bounds (the committed ones of the same scenarios are used).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0, block_intervals: false}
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
