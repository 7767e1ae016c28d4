# Code of commit 3940e87. Runs 115-149 (eleventh round). No bounds (table2-room/mild-52 has runs 0-29 only); recompute the
# table: python docs/data/ho-2026-12-17/room.py DIR (reactive is in DIR)
name: ho-52-mild-seed115
description: >
  Table II's 52-task case in the mild regime (the domain's defaults), the 5 Table II
  instances (seeds 100-104), runs 115-149 (scenario seeds 115-149), beyond the 30 runs of
  docs/data/table2-room/mild-52 (which has no reactive runs or bounds for them: reactive runs
  here, no bound); the default ho at Table II's budgets
  (20 / 40 calls) and the studies' work (1.0 deterministic s per call). Issue 11's mild-regime
  goal at 52 tasks: ho never significantly worse than reactive.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: mild-52, domain: {name: incapacitated, regime: mild, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
runs: 35
seed: 115
proposed: ho
gantt: [reactive, ho]
executor: {name: process, workers: 1}
