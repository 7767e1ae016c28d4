# calls.yaml with ho on both cores inside each decision (workers: 2); run 0 timed with benchmarks/decisions.py, code b29c33d.
name: ho-2026-12-17-paper-52
description: >
  Table II's 52-task case in the paper regime over 150 runs (the 5 Table II instances,
  seeds 100-104, x 30 scenarios, seed 0: the runs of docs/data/table2-room/paper-52),
  the default ho (value: tree) at Table II's budgets (reactive: the committed runs, checked
  identical on runs 0-2 by reactive-check.yaml); the bounds are the
  committed ones (bounds.jsonl copied in, reused by identity on --resume).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: ho, exploration_calls: 20, exploitation_calls: 40, workers: 2}
runs: 150
seed: 0
proposed: ho
gantt: [ho, ho]
executor: {name: process, workers: 1}
