name: ho-26
description: >
  Issue 11 proxy of the paper regime: the 26-task incapacitated domain with
  resets of 30-50, 5 instances (seeds 100-104) x 30 scenarios, reported seed 0
  (development ran on seed 1000). Reactive replanning against hindsight
  optimization with its root plans valued on common sampled scenarios (ho, the
  defaults) and the tree-valued variant as it was before (ho-tree).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, assemblies: 1, seed: 100, recovery_range: [30, 50]}, instances: 5}
searches:
  - {name: reactive}
  - {name: ho}
  - {name: ho, label: ho-tree, value: tree}
runs: 150
seed: 0
proposed: ho
executor: {name: process, workers: 2}
