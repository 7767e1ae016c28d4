# Code of commit 82caa9b (its speculate option, on by default, was taken out again in the next commit: it saved no time). Thirteenth round, R13-D (docs/data/ho-2026-12-18/DECLARED-thirteenth.txt).
name: ho-52-timing-speculate
description: >
  The time per decision of the default ho with workers: 2 (both cores) and its speculative calls
  (speculate, on by default) at 52 tasks, over every decision: runs 0-9 of
  docs/data/ho-2026-12-18/paper-52-calls-30 (Table II's 52-task case, paper regime, the 5
  Table II instances, seeds 100-104, scenario seed 0 + run; reactive and the default ho at
  Table II's budgets, 20 / 40 calls, 1.0 deterministic s per call), rerun with the code
  that records every decision's planning time. The makespans must equal the committed ones.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40, workers: 2}
runs: 10
seed: 0
proposed: ho
gantt: []
executor: {name: process, workers: 1}
