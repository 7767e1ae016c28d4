# Development run (instances 200-204, scenarios from seed 1000; never the evaluation's), code of commit 3940e87.
# Recompute: python docs/data/ho-2026-12-17/room.py DIR docs/data/ho-2026-12-17/dev-base
name: ho-dev-26-margin
description: >
  dev seeds (instances 200-204, scenarios seed 1000), paper regime, 26 tasks: the default ho
  and switch_margin 0.02 and 0.05 (keep the optimistic plan's action unless another is
  cheaper by that share of its value), Table II's budgets
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: dev26, domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 200}, instances: 5}
searches:
  - {name: ho, label: ho, exploration_calls: 20, exploitation_calls: 40}
  - {name: ho, label: ho-margin2, exploration_calls: 20, exploitation_calls: 40, switch_margin: 0.02}
  - {name: ho, label: ho-margin5, exploration_calls: 20, exploitation_calls: 40, switch_margin: 0.05}
runs: 100
seed: 1000
proposed: ho
executor: {name: process, workers: 2}
