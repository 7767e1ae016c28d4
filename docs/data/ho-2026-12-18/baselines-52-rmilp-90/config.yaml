# Code of commit b56d189. Twelfth round, R12-F (docs/data/ho-2026-12-18/DECLARED-twelfth.txt).
name: baselines-52-rmilp-90
description: >
  The paper's R-MILP (reactive replanning with the highs MILP, 10 s per call, 1 thread:
  wall-clock limited, so not bit-reproducible) at 52 tasks, paper regime, on runs
  90-149 of docs/data/table2-room/paper-52 (the 5 Table II instances, seeds 100-104,
  scenario seed 90 + run), with baselines-52's options; reactive rerun to check the pairing.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: reactive, label: r-milp, solver: {name: highs, time_limit_s: 10, threads: 1}}
runs: 60
seed: 90
proposed: r-milp
gantt: []
executor: {name: process, workers: 1}
