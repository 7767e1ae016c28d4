name: table3-room-paper-50
description: >
  Room row of Table III, 50 tasks, paper regime (failure_testing, regime: paper):
  reactive replanning alone on the paper's 11 predefined scenarios of the
  four-assembly HTN cut to 50 tasks (seed 3); the clairvoyant bound of each
  (latent failures) by room accounting, with 5 s of CP-SAT deterministic time per
  case of a bound (compute: 20 s per case took 33 minutes for the mild row). A bound
  not proven optimal is CP-SAT's proven lower bound (the room an upper figure); its
  record also keeps the best case found (`makespan`: the room a lower figure).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "50", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 50, seed: 3}}
searches:
  - {name: reactive}
runs: 11
scenarios: predefined
proposed: reactive
gantt: []
bound_time_limit_s: 900
bound_deterministic_time: 5
executor: {name: process, workers: 1}
