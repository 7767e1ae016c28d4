# Code of commit 3940e87 (osco.py, core and solvers as 8fba510's). run 12 of table2-room/paper-52 (eleventh round,
# DECLARED-eleventh.txt R11-B). Recompute: python docs/data/ho-2026-12-17/room.py DIR docs/data/table2-room/paper-52
name: expectation-52-seed12
description: >
  Table II's 52-task case in the paper regime, run 12 of docs/data/table2-room/paper-52
  (instance = 100 + run mod 5, scenario seed = run), the ones docs/data/ho-2026-12-18/osco-hedge-52
  did not finish: the OSCO expectation rule with its options; reactive rerun to check the pairing.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 102}, instances: 1}
searches:
  - {name: reactive}
  - {name: expectation, scenarios: 10, candidates: 4}
runs: 1
seed: 12
proposed: expectation
gantt: [expectation, expectation]
executor: {name: process, workers: 1}
