# Seventeenth round, R17-D (docs/data/failure-testing-2026-12-22/DECLARED.txt).
name: ft50-la-mcts-0
description: >
  Table III's 50-task case (failure testing, paper regime, instance seed 3), runs 0-9 of the 100 sampled scenarios of docs/data/ho-2026-12-18/table3-50-sampled-* (scenario seed = run): lookahead and mcts (300 iterations), reactive for pairing; no bounds (the committed ones of the same scenarios are used).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: "50", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 50, seed: 3}}
searches:
  - {name: reactive}
  - {name: lookahead}
  - {name: mcts, iterations: 300}
runs: 10
seed: 0
scenarios: random
gantt: []
executor: {name: process, workers: 1}
