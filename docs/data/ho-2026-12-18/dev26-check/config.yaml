# Development run (instances 200-204, scenarios from seed 1000; never the evaluation's), code of commit 53b41bb
# (thirteenth round, DECLARED-thirteenth.txt R13-B). Recompute:
# hindsched compare DIR docs/data/ho-2026-12-18/dev26-margin docs/data/ho-2026-12-17/dev-base --pick ...
name: ho-dev-26-check
description: >
  dev seeds (instances 200-204, scenarios seed 1000), paper regime, 26 tasks: ho at twice
  Table II's call budgets (40 mitigation/prevention, 80 recovery calls per decision), the
  other options the default's; paired with dev26-margin's default ho (20 / 40).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: dev26, domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 200}, instances: 5}
searches:
  - {name: ho, label: ho, exploration_calls: 20, exploitation_calls: 40}
runs: 10
seed: 1000
proposed: ho
executor: {name: process, workers: 1}
