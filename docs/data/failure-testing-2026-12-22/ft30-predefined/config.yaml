# Seventeenth round, R17-G (docs/data/failure-testing-2026-12-22/DECLARED.txt).
name: ft30-predefined
description: >
  Table III's 30-task case (failure testing, paper regime, instance seed 3) on the paper's
  11 predefined scenarios, as docs/data/table3-2026-12-17/paper-30 at the current code:
  every search of issue 11 at the failure-testing budgets; no bounds (the committed ones
  of paper-30 are used).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: "30", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 30, seed: 3}}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30}
  - {name: lookahead}
  - {name: prevent-all}
  - {name: static-hedge}
  - {name: reactive, label: r-milp, solver: {name: highs, time_limit_s: 10, threads: 1}}
  - {name: mcts, iterations: 300}
  - {name: consensus, scenarios: 10, candidates: 4}
  - {name: regret, scenarios: 10, candidates: 4}
  - {name: expectation, scenarios: 10, candidates: 4}
runs: 11
scenarios: predefined
proposed: ho
gantt: []
executor: {name: process, workers: 1}
