# Code of commit bf063c8. Twelfth round, R12-B (docs/data/ho-2026-12-18/DECLARED-twelfth.txt).
name: table3-50-sampled-0
description: >
  Table III's 50-task case (failure testing, paper regime, the instance of seed 3) on
  sampled scenarios (scenario seed 0 + run: runs 0-9 of 100 sampled with seed 0),
  as configs/paper/table3-30-sampled.yaml at 50 tasks: reactive, the default ho at the
  failure-testing budgets (10 / 30 calls per decision), the clairvoyant bound of every run.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "50", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 50, seed: 3}}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30}
runs: 10
seed: 0
scenarios: random
proposed: ho
gantt: []
executor: {name: process, workers: 1}
