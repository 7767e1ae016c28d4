# Sixteenth round, R16-B (docs/data/exact-2026-12-22/DECLARED.txt).
name: baselines-small-125
description: >
  The rest of issue 11's searches on R16-A's 14-task cell (exact-small-125/), runs 125-149
  (scenario seed 125); reactive again to check the pairing; the bounds are R16-A's.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: small-14, domain: {regime: paper, name: incapacitated, seed: 100, subassemblies: 3, subassembly_tasks: 3, external_tasks: 2, robots: 3, human_only: 2, failable: 3, redo_can_fail: false}, instances: 5}
searches:
  - {name: reactive}
  - {name: mcts, iterations: 300}
  - {name: expectation, scenarios: 10, candidates: 4}
  - {name: consensus, scenarios: 10, candidates: 4}
  - {name: regret, scenarios: 10, candidates: 4}
  - {name: reactive, label: r-milp, solver: {name: highs, time_limit_s: 10, threads: 1}}
runs: 25
seed: 125
proposed: mcts
gantt: []
executor: {name: process, workers: 1}
