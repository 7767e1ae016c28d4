# Sixteenth round, R16-E (docs/data/exact-2026-12-22/DECLARED.txt): R16-A's config on 250 more runs.
name: exact-small-more-150
description: >
  How much of the room any policy can capture: a 14-task incapacitated cell in the paper
  regime (3 subassemblies x 3 tasks, 2 external parts, 3 robots, 1 human, 2 human-only and 3
  failable tasks, redos that cannot fail), instances seeds 100-104, runs 150-399 (scenario
  seed 150). exact is the optimal policy of the MMDP; the bound is the clairvoyant one.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: true
cases:
  - {label: small-14, domain: {name: incapacitated, regime: paper, seed: 100, subassemblies: 3, subassembly_tasks: 3, external_tasks: 2, robots: 3, human_only: 2, failable: 3, redo_can_fail: false}, instances: 5}
searches:
  - {name: reactive}
  - {name: exact}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
  - {name: static-hedge}
  - {name: prevent-all}
  - {name: lookahead}
runs: 250
seed: 150
proposed: ho
gantt: []
executor: {name: process, workers: 1}
