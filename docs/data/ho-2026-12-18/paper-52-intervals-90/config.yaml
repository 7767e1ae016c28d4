# Fifteenth round, R15-B (docs/data/ho-2026-12-18/DECLARED-fifteenth.txt); code of commit fcbbec9 (cpsat: mitigation blocks as intervals).
# Runs 90-104 of docs/data/table2-room/paper-52 (scenario seed 90). Bounds: the committed ones (docs/data/table2-room/paper-52).
name: paper-52-intervals-90
description: >
  Table II's 52-task case in the paper regime (the 5 Table II instances, seeds 100-104),
  runs 90-104 of docs/data/table2-room/paper-52 (scenario seed 90), whose reactive runs and
  clairvoyant bounds it is compared with: the default ho at Table II's budgets (20 / 40 calls)
  with mitigation blocks as intervals, and reactive replanning again (its makespans must equal
  the committed ones).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
runs: 15
seed: 90
proposed: ho
gantt: []
executor: {name: process, workers: 1}
