# Sixteenth round, R16-C (docs/data/exact-2026-12-22/DECLARED.txt).
name: mild-small-75
description: >
  R16-A's 14-task cell in the mild regime (every other option the same), runs 75-99
  (scenario seed 75): does ho stay level with reactive where little can be gained?
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: true
cases:
  - {label: mild-14, domain: {regime: mild, name: incapacitated, seed: 100, subassemblies: 3, subassembly_tasks: 3, external_tasks: 2, robots: 3, human_only: 2, failable: 3, redo_can_fail: false}, instances: 5}
searches:
  - {name: reactive}
  - {name: exact}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
  - {name: static-hedge}
runs: 25
seed: 75
proposed: ho
gantt: []
executor: {name: process, workers: 1}
