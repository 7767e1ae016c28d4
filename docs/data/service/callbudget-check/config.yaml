# Run at integration commit ec8191a (2026-12-16), when `{name: ho}` meant `value: scenarios`;
# `ho-tree` here is `value: tree`, the default `ho` since. Recompute the tables with
# `python benchmarks/paired.py DIR` (DIR = this folder).
name: table2-paper-26-150
description: >
  Table II's 26-task case in the paper regime over 150 runs (the 5 Table II
  instances, seeds 100-104, x 30 scenarios, common random numbers): reactive
  replanning, ho (scenario valuation, the default) and ho-tree (the policy tree),
  Table II's budgets, room accounting on.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: ho, value: scenarios, exploration_calls: 20, exploitation_calls: 40}  # what `ho` meant then
  - {name: ho, label: ho-tree, value: tree, exploration_calls: 20, exploitation_calls: 40}
runs: 150
seed: 0
proposed: ho
gantt: [reactive, ho]
executor: {name: process, workers: 2}
