# Code of commit 8fba510; configs/paper/table3-30-sampled.yaml. Recompute the table: python docs/data/ho-2026-12-17/room.py docs/data/ho-2026-12-18/table3-30-sampled
name: table3-30-sampled
description: >
  Table III's 30-task case (failure testing, paper regime, the instance of seed 3) on 100
  sampled scenarios (scenario seed 0) beside the 11 predefined ones of table3.yaml, as
  issue 11 asks ("failure testing 30 and 50 on the predefined scenarios plus >= 100
  sampled ones"): reactive replanning (exact CP-SAT), the default ho at the paper's
  failure-testing budgets (10 mitigation/prevention, 30 recovery calls per decision), and
  the clairvoyant bound of every run (room accounting).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "30", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 30, seed: 3}}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30}
runs: 100
seed: 0
scenarios: random
proposed: ho
gantt: [reactive, ho]
executor: {name: process, workers: 2}
