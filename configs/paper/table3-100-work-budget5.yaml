name: table3-100-work-budget5
description: >
  table3-100-work.yaml's ho (the per-call work limit set from Table I, 0.1) under a
  5 s wall-clock budget per decision (max_time_s), the twin issue 13 compares with the
  call-budget result: same search, same solver, only the budget differs. Wall-clock
  budgets make the results depend on the machine and its load: not reproducible bit
  for bit, unlike table3-100-work.yaml.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 0.1}
cases:
  - {label: "100", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 100, seed: 3}}
searches:
  - {name: ho, exploration_calls: 10, exploitation_calls: 30, max_time_s: 5}
runs: 11
scenarios: predefined
proposed: ho
executor: {name: process, workers: 2}
