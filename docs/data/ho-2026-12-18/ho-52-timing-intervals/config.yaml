# Fourteenth round, R14-A (docs/data/ho-2026-12-18/DECLARED-fourteenth.txt); code of commit fcbbec9 (cpsat: mitigation blocks as intervals).
name: ho-52-timing-intervals
description: >
  The time per decision of the default ho with workers: 2 (both cores) at 52 tasks, over
  every decision, with mitigation blocks as intervals: runs 0-9 of
  docs/data/ho-2026-12-18/paper-52-calls-30 (Table II's 52-task case, paper regime, the 5
  Table II instances, seeds 100-104, scenario seed 0 + run), alone on the machine; R13-D's
  config without speculation.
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
