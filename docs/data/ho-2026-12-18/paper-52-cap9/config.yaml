# Code of commit 3940e87. Bounds: the committed ones (docs/data/table2-room/paper-52); recompute the
# table: python docs/data/ho-2026-12-17/room.py DIR docs/data/table2-room/paper-52 docs/data/ho-2026-12-18/paper-52-calls-30
name: ho-52-calls-cap9
description: >
  Table II's 52-task case in the paper regime, runs 0-29 of docs/data/table2-room/paper-52
  (the 5 Table II instances, seeds 100-104, scenario seed 0): the default ho at Table II's
  budgets (20 / 40 calls, 1.0 deterministic s per call) as in paper-52-calls-30, with every
  decision also stopped at 9 s of wall clock (max_time_s: 9 = issue 11's p95 of 10 s less one
  call's work limit, 1.0 s): the configuration the time goal at 52 tasks asks for. Anytime:
  its makespans depend on the machine's load (one run per core, two at a time).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: ho, exploration_calls: 20, exploitation_calls: 40, max_time_s: 9.0}
runs: 30
seed: 0
proposed: ho
gantt: [ho, ho]
executor: {name: process, workers: 1}
