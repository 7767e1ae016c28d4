name: room-ft100
description: >
  Room rows of Table III's 100-task case (issue 13.4): failure_testing, the
  four-assembly HTN cut to 100 tasks (seed 3), the paper's 11 predefined
  scenarios, reactive replanning alone, both regimes (paper: reworks of 60-90;
  mild: the domain's defaults); the clairvoyant bound of each run (latent
  failures) by room accounting, 1 deterministic second of CP-SAT work per case.
  A bound not proven optimal is CP-SAT's proven lower bound (the room an upper
  figure); its record also keeps the best case found (`makespan`).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: paper-100, domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 100, seed: 3}}
  - {label: mild-100, domain: {name: failure_testing, regime: mild, assemblies: 4, tasks: 100, seed: 3}}
searches:
  - {name: reactive}
runs: 11
scenarios: predefined
proposed: reactive
gantt: []
bound_deterministic_time: 1.0
bound_time_limit_s: 120
executor: {name: process, workers: 1}
