name: table3-room
description: >
  Room rows of Table III: reactive replanning alone on the failure-testing
  domain (no regime: the domain's defaults), 30 and 50 tasks cut from a
  four-assembly HTN (seed 3), the paper's 11 predefined scenarios; the
  clairvoyant bound of each (latent failures) by room accounting.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "30", domain: {name: failure_testing, assemblies: 4, tasks: 30, seed: 3}}
  - {label: "50", domain: {name: failure_testing, assemblies: 4, tasks: 50, seed: 3}}
searches:
  - {name: reactive}
runs: 11
scenarios: predefined
proposed: reactive
gantt: [reactive, reactive]
bound_time_limit_s: 600
executor: {name: process, workers: 2}
