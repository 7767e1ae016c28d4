# Code of commit bf063c8. Twelfth round, R12-A (docs/data/ho-2026-12-18/DECLARED-twelfth.txt).
name: baselines-26-30-149
description: >
  Issue 11: every baseline at 26 tasks, paper regime, on runs 30-149 of
  docs/data/ho-2026-12-17/paper-26 (Table II's 26-task case, the 5 Table II instances,
  seeds 100-104, run i of this chunk = run 30 + i there: instance 100 + i mod 5, scenario
  seed 30 + i), with the options of docs/data/table2-paper-integrated/all-30 and
  docs/data/baselines-paper (runs 0-29). reactive is rerun to check the pairing; the
  bounds are paper-26's (compare pools them).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: prevent-all}
  - {name: static-hedge}
  - {name: lookahead}
  - {name: reactive, label: r-milp, solver: {name: highs, time_limit_s: 10, threads: 1}}
  - {name: mcts, iterations: 300}
  - {name: expectation, scenarios: 10, candidates: 4}
  - {name: consensus, scenarios: 10, candidates: 4}
  - {name: regret, scenarios: 10, candidates: 4}
runs: 120
seed: 30
proposed: static-hedge
gantt: []
bound: false
executor: {name: process, workers: 1}
