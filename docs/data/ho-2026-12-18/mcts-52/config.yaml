# Code of commit 8fba510. Bounds: the committed ones (docs/data/table2-room/paper-52); recompute the
# table: python docs/data/ho-2026-12-17/room.py DIR docs/data/table2-room/paper-52 docs/data/ho-2026-12-18/paper-52-calls-30
name: baselines-52-mcts
description: >
  Table II's 52-task case in the paper regime, runs 0-29 of docs/data/table2-room/paper-52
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
runs: 30
seed: 0
proposed: mcts
gantt: [mcts, mcts]
executor: {name: process, workers: 2}
