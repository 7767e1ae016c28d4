# Code of commit 3940e87 (hedge.py, reactive.py and planner.py as in 8fba510). runs 30-149 of table2-room/paper-52 (eleventh round,
# DECLARED-eleventh.txt R11-D). Recompute: python docs/data/ho-2026-12-17/room.py DIR docs/data/table2-room/paper-52
name: baselines-52-runs-30-149
description: >
  Table II's 52-task case in the paper regime, runs 30-149 of docs/data/table2-room/paper-52
  (instance = 100 + run mod 5, scenario seed = run): the cheap baselines of baselines-52 and
  static-hedge-52 (prevent-all, the static hedge, 1-step lookahead; R-MILP left out), each
  followed by reactive replanning where it hedges; reactive rerun to check the pairing.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: prevent-all}
  - {name: static-hedge}
  - {name: lookahead}
runs: 120
seed: 30
proposed: lookahead
gantt: [lookahead, lookahead]
executor: {name: process, workers: 1}
