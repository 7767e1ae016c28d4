# Code of commit 3940e87 (the same ho as 8fba510's). Runs 105-149. Bounds: the committed ones (docs/data/table2-room/paper-52); recompute the
# table: python docs/data/ho-2026-12-17/room.py DIR docs/data/table2-room/paper-52
name: ho-52-calls-seed105
description: >
  Table II's 52-task case in the paper regime (the 5 Table II instances, seeds 100-104),
  runs 105-149 of docs/data/table2-room/paper-52 (scenario seeds 105-149), whose
  reactive runs and clairvoyant bounds it is compared with: the default ho at Table II's
  budgets (20 / 40 calls) and the studies' work (1.0 per call), as paper-52-calls-30 (runs 0-29).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
runs: 45
seed: 105
proposed: ho
gantt: [ho, ho]
executor: {name: process, workers: 1}
