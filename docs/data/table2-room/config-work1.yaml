name: table2-room
description: >
  Room rows of Table II: reactive replanning alone on the incapacitated domain
  in both regimes (paper: resets calibrated to the paper's margins; mild: the
  domain's defaults), 26, 52 and 78 tasks (one, two and three assemblies), the
  5 Table II instances (seeds 100-104) x 30 scenarios each; room accounting
  gives the clairvoyant bound of every run (bounds.jsonl). Run one case per
  output directory (--case); mild-52 was run with --runs 30 and paper-78 with
  --runs 10; the bounds of mild-52 and paper-78 are partial and 3 of paper-52 hit the 600 s limit (the
  deadline): benchmarks/clairvoyant.py with this config and --case resumes them.
# 2026-12-17, room: the same config with 1 deterministic second of CP-SAT work per
# case of a bound (config.yaml: the default 20, which took over 600 s for paper-78's
# run 0; 1 s proves the same bound, 385, in 47 s) and 300 s per bound. Run with
# --case paper-78 --runs 30, --case mild-78 --runs 30, --case mild-52 --runs 30
# (mild-52's runs resumed from 2026-12-15); the runs' config hash is config.yaml's.
bound_deterministic_time: 1.0
bound_time_limit_s: 300
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: paper-26, domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 100}, instances: 5}
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
  - {label: paper-78, domain: {name: incapacitated, regime: paper, assemblies: 3, seed: 100}, instances: 5}
  - {label: mild-26, domain: {name: incapacitated, regime: mild, assemblies: 1, seed: 100}, instances: 5}
  - {label: mild-52, domain: {name: incapacitated, regime: mild, assemblies: 2, seed: 100}, instances: 5}
  - {label: mild-78, domain: {name: incapacitated, regime: mild, assemblies: 3, seed: 100}, instances: 5}
searches:
  - {name: reactive}
runs: 150
seed: 0
proposed: reactive
gantt: [reactive, reactive]
executor: {name: process, workers: 2}
