# Code of commit 81aed0b. Recompute the tables: python docs/data/ho-2026-12-17/room.py DIR [committed baseline DIR].
name: ho-2026-12-17-mild-26
description: >
  Table II's 26-task case in the mild regime over 150 runs (the 5 Table II instances,
  seeds 100-104, x 30 scenarios, seed 0: the runs of docs/data/table2-room/mild-26),
  the default ho (value: tree) at Table II's budgets, and reactive
  replanning again (its makespans must equal the committed ones); the bounds are the
  committed ones (bounds.jsonl copied in, reused by identity on --resume).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: mild-26, domain: {name: incapacitated, regime: mild, assemblies: 1, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
runs: 150
seed: 0
proposed: ho
gantt: [reactive, ho]
executor: {name: process, workers: 1}
