# Sixteenth round, R16-F (docs/data/exact-2026-12-22/DECLARED.txt).
name: exact-team4-500
description: >
  R16-A's 14-task cell with the paper's team: 4 robots and a human (3 subassemblies x 3
  tasks, 2 external parts, 2 human-only and 3 failable tasks, redos that cannot fail),
  instances seeds 100-104, runs 500-999 (scenario seed 500).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: true
cases:
  - {label: team4-14, domain: {name: incapacitated, regime: paper, seed: 100, subassemblies: 3, subassembly_tasks: 3, external_tasks: 2, robots: 4, human_only: 2, failable: 3, redo_can_fail: false}, instances: 5}
searches:
  - {name: reactive}
  - {name: exact}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
  - {name: static-hedge}
  - {name: prevent-all}
  - {name: lookahead}
runs: 500
seed: 500
proposed: ho
gantt: []
executor: {name: process, workers: 1}
