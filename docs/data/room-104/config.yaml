name: room-104
description: >
  Room of the incapacitated domain at four assemblies (104 tasks; issue 13.4),
  paper regime: reactive replanning alone on configs/paper/table2-104.yaml's
  case (5 instances of seeds 100-104, 2 scenarios each, its solver), the clairvoyant bound of every
  run by room accounting with 1 deterministic second of CP-SAT work per case (the
  default 20 took over 600 s for one 78-task bound that 1 s proves optimal).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "104", domain: {name: incapacitated, regime: paper, assemblies: 4, seed: 100}, instances: 5}
searches:
  - {name: reactive}
runs: 10
seed: 0
proposed: reactive
gantt: []
bound_deterministic_time: 1.0
bound_time_limit_s: 300
executor: {name: process, workers: 1}
