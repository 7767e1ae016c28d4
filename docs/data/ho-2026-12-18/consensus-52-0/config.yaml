# Code of commit 53b41bb. runs 0-4 of docs/data/table2-room/paper-52 (thirteenth round,
# DECLARED-thirteenth.txt R13-A). Recompute: hindsched compare DIR docs/data/table2-room/paper-52
name: consensus-52-seed0
description: >
  Table II's 52-task case in the paper regime, runs 0-4 of docs/data/table2-room/paper-52
  (instance = 100 + run mod 5, scenario seed = run): the OSCO consensus rule with the options of
  docs/data/baselines-paper; reactive rerun to check the pairing.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: consensus, scenarios: 10, candidates: 4}
runs: 5
seed: 0
proposed: consensus
gantt: []
executor: {name: process, workers: 1}
