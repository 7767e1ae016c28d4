# Development run (instances 200-204, scenarios from seed 1000; never the evaluation's), code of commit 53b41bb
# (thirteenth round, DECLARED-thirteenth.txt R13-C). Recompute:
# hindsched compare DIR docs/data/ho-2026-12-18/dev26-margin docs/data/ho-2026-12-17/dev-base --pick ...
name: ho-dev-26-variants
description: >
  dev seeds (instances 200-204, scenarios seed 1000), paper regime, 26 tasks: five variants of
  the default ho (R13-C): the most visited action's cost at inner states (backup: visits), the
  exploration constant doubled and more than halved (ucb_c 0.1, 0.02), half the exploration
  calls (10), twice the recovery calls (80); paired with dev26-margin's default ho (20 / 40).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: dev26, domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 200}, instances: 5}
searches:
  - {name: ho, label: ho-visits, exploration_calls: 20, exploitation_calls: 40, backup: visits}
  - {name: ho, label: ho-ucb10, exploration_calls: 20, exploitation_calls: 40, ucb_c: 0.1}
  - {name: ho, label: ho-ucb02, exploration_calls: 20, exploitation_calls: 40, ucb_c: 0.02}
  - {name: ho, label: ho-explore10, exploration_calls: 10, exploitation_calls: 40}
  - {name: ho, label: ho-exploit80, exploration_calls: 20, exploitation_calls: 80}
runs: 100
seed: 1000
proposed: ho-visits
executor: {name: process, workers: 1}
