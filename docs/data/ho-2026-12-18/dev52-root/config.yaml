# Code of commit 8fba510 (the copy that ran differed from it only in the wording of root_solver's config error). Development seeds only.
# Recompute: python docs/data/ho-2026-12-17/room.py docs/data/ho-2026-12-18/dev52-root --baseline reactive
# Development runs (instances 200-204, scenarios from seed 1000; never the evaluation's).
name: ho-dev-52-root
description: >
  dev seeds (instances 200-204, scenario seed 1000), paper regime, 52 tasks; reactive at
  the studies' work (1.0 deterministic s per call); ho with Table I's per-call work (0.02,
  table2-52-work.yaml) everywhere, and the same with the root's solve at 1.0 (root_solver)
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: dev52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 200}, instances: 5}
searches:
  - {name: reactive}
  - name: ho
    label: ho-work
    exploration_calls: 20
    exploitation_calls: 40
    solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 0.02}
  - name: ho
    label: ho-root
    exploration_calls: 20
    exploitation_calls: 40
    root_solver: {max_deterministic_time: 1.0}
    solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 0.02}
runs: 10
seed: 1000
proposed: ho-root
gantt: [ho-root, ho-root]
executor: {name: process, workers: 2}
