name: table3-100-work-2cores
description: >
  table3-100-work.yaml (Table III's 100-task row, paper regime, the paper's call
  budgets, per-call work 0.1 as Table I gives it) with both cores inside each decision:
  ho's independent low-level calls run in two worker processes (issue 13's "on 2
  cores"). Under call budgets the results are those of one worker (the search is
  deterministic; tests/searches check it), only faster; one run at a time.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 0.1}
cases:
  - {label: "100", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 100, seed: 3}}
searches:
  - {name: ho, exploration_calls: 10, exploitation_calls: 30, workers: 2}
runs: 11
scenarios: predefined
proposed: ho
paper:
  "100": {makespan: {ho: 648}}
executor: {name: process, workers: 1}
