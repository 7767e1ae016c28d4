name: table3-100-work
description: >
  table3-100.yaml (Table III's 100-task row, paper regime, the paper's predefined
  scenarios and call budgets: ho 10 exploration / 30 exploitation calls per decision)
  with the per-call work limit set as the paper set its low level's limit: "To
  determine the time limit for lower-level computations, we referred to the results
  mentioned in Table I" (Sec. VII-C). table1-work-100.yaml measures it on this
  instance and four others of its generator: from scratch, the least work that
  reaches a schedule within 5 % of the best known is 0.01-0.2 deterministic s, 0.084
  on average (Table I's "on average, 95 % of an optimal solution"); the ladder's rung
  at or above that mean is 0.1. A declared variant: table3-100.yaml keeps the studies'
  1.0, ten times more per call.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 0.1}
cases:
  - {label: "100", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 100, seed: 3}}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30}
  - {name: ho, label: ho-topup, exploration_calls: 10, exploitation_calls: 30, reuse_budget: true}
runs: 11
scenarios: predefined
proposed: ho
gantt: [reactive, ho]
paper:
  "100": {makespan: {ho: 648}}
executor: {name: process, workers: 2}
