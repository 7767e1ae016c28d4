# Sixteenth round, R16-D (docs/data/exact-2026-12-22/DECLARED.txt).
name: exact-10-25
description: >
  A smaller cell in the paper regime: 2 subassemblies x 3 tasks, 1 external part (10
  tasks), 2 robots, 1 human, 1 human-only and 2 failable tasks, redos that cannot fail,
  instances seeds 100-104, runs 25-49 (scenario seed 25).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: true
cases:
  - {label: small-10, domain: {name: incapacitated, regime: paper, seed: 100, subassemblies: 2, subassembly_tasks: 3, external_tasks: 1, robots: 2, human_only: 1, failable: 2, redo_can_fail: false}, instances: 5}
searches:
  - {name: reactive}
  - {name: exact}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
  - {name: static-hedge}
  - {name: prevent-all}
  - {name: lookahead}
runs: 25
seed: 25
proposed: ho
gantt: []
executor: {name: process, workers: 1}
