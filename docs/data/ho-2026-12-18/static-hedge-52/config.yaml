# Code of commit 3940e87 (hedge.py, reactive.py and planner.py as in 8fba510). runs 0-29 of table2-room/paper-52 (eleventh round,
# DECLARED-eleventh.txt R11-C). Recompute: python docs/data/ho-2026-12-17/room.py DIR docs/data/table2-room/paper-52
name: static-hedge-52
description: >
  Table II's 52-task case in the paper regime, runs 0-29 of docs/data/table2-room/paper-52
  (instance = 100 + run mod 5, scenario seed = run): the static hedge with its defaults (the
  best fixed set, trained greedily on 10 scenarios of its own seed stream), then reactive
  replanning; reactive rerun to check the pairing.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: static-hedge}
runs: 30
seed: 0
proposed: static-hedge
gantt: [static-hedge, static-hedge]
executor: {name: process, workers: 1}
