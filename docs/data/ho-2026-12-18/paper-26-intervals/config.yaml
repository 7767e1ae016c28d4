# Fourteenth round, R14-C (docs/data/ho-2026-12-18/DECLARED-fourteenth.txt); code of commit fcbbec9 (cpsat: mitigation blocks as intervals).
# Bounds: the committed ones, under this case label in docs/data/ho-2026-12-17/paper-26; compare with hindsched compare DIR --pick docs/data/ho-2026-12-17/paper-26:reactive
name: paper-26-intervals
description: >
  Table II's 26-task case in the paper regime over 150 runs (the 5 Table II instances, seeds
  100-104, x 30 scenarios, seed 0: the runs of docs/data/ho-2026-12-17/paper-26), the default
  ho at Table II's budgets with mitigation blocks as intervals, and reactive replanning
  again (its makespans must equal the committed ones).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: "26", domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
runs: 150
seed: 0
proposed: ho
gantt: []
executor: {name: process, workers: 1}
