# Development run (seeds 200-204, scenarios from seed 1000; never the evaluation's), code of commit 01824ac (leaf_priority: impact).
# Recompute: python docs/data/ho-2026-12-17/room.py docs/data/ho-2026-12-17/dev-base docs/data/ho-2026-12-17/dev-impact
name: ho-dev-26
description: dev seeds (instances 200-204, scenarios seed 1000), paper regime, 26 tasks
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: dev26, domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 200}, instances: 5}
searches:

  - {name: ho, label: ho-impact, exploration_calls: 20, exploitation_calls: 40}
runs: 100
seed: 1000
proposed: ho-impact
executor: {name: process, workers: 1}
