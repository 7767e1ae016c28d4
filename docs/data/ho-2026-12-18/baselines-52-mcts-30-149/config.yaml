# Code of commit bf063c8. Twelfth round, R12-D (docs/data/ho-2026-12-18/DECLARED-twelfth.txt): mcts-52's config with seed 30, 120 runs (runs 30-149).
name: baselines-52-mcts-30-149
description: >
  Table II's 52-task case in the paper regime, runs 30-149 of docs/data/table2-room/paper-52
  (the 5 Table II instances, seeds 100-104, scenario seed 0), MCTS at full strength (300
  iterations, the defaults: exploration scaled by the spread of returns, tree reuse, safe
  rollouts) beside the default ho of ho52.yaml; reactive rerun to check the pairing.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: mcts, iterations: 300}
runs: 120
seed: 30
proposed: mcts
gantt: []
executor: {name: process, workers: 1}
