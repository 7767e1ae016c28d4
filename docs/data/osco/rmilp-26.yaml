name: rmilp-26
description: >
  Issue 11.3 (osco): reactive replanning with exact CP-SAT and as the paper's R-MILP
  (highs, 10 s per call) on the 50 runs of osco-26-a.yaml (same instances and
  scenarios). A wall-clock-limited MILP is not bit-reproducible.
solver: {name: cpsat, workers: 1, time_limit_s: 30, max_deterministic_time: 0.5}
cases:
  - label: "26"
    domain: {name: incapacitated, assemblies: 1, seed: 11, recovery_range: [30, 50]}
    instances: 5
searches:
  - {name: reactive}
  - {name: reactive, label: r-milp, solver: {name: highs, time_limit_s: 10, threads: 1}}
runs: 50
seed: 0
proposed: reactive
gantt: []
executor: {name: process, workers: 1}
