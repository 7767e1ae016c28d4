# Sixteenth round, R16-G (docs/data/exact-2026-12-22/DECLARED.txt).
name: ft30-all-0
description: >
  Table III's 30-task case (failure testing, paper regime, instance seed 3) on runs
  0-49 of the 100 sampled scenarios of docs/data/ho-2026-12-18/table3-30-sampled
  (scenario seed 0): every search of issue 11 at the failure-testing budgets.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: true
cases:
  - {label: "30", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 30, seed: 3}}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30}
  - {name: lookahead}
  - {name: prevent-all}
  - {name: static-hedge}
  - {name: expectation, scenarios: 10, candidates: 4}
  - {name: consensus, scenarios: 10, candidates: 4}
  - {name: regret, scenarios: 10, candidates: 4}
  - {name: mcts, iterations: 300}
  - {name: reactive, label: r-milp, solver: {name: highs, time_limit_s: 10, threads: 1}}
runs: 50
seed: 0
scenarios: random
proposed: ho
gantt: []
executor: {name: process, workers: 1}
