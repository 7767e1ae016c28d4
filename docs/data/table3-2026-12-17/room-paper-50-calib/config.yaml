name: table3-room-paper-50-calibration
description: >
  Is Table III's 50-task room (13.3 % on its instance, seed 3, below the 14.5 % the
  paper's margin over R-MILP needs) an unlucky instance or a thin calibration? The
  paper regime's calibration instances (failure_testing seeds 10-14, where five sampled
  scenarios gave 18.3 %) on the paper's 11 predefined scenarios each: reactive
  replanning and the clairvoyant bound only (no proactive search), 1 s of CP-SAT
  deterministic time per case of a bound and 120 s per bound (the room developer's
  setting for the 78- and 100-task rows). A bound not proven optimal is CP-SAT's
  proven lower bound; its record also keeps the best case found.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "s10", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 50, seed: 10}}
  - {label: "s11", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 50, seed: 11}}
  - {label: "s12", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 50, seed: 12}}
  - {label: "s13", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 50, seed: 13}}
  - {label: "s14", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 50, seed: 14}}
searches:
  - {name: reactive}
runs: 11
scenarios: predefined
proposed: reactive
gantt: []
bound_time_limit_s: 120
bound_deterministic_time: 1
executor: {name: process, workers: 2}
