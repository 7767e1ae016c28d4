name: osco-26-a
description: >
  Issue 11 (osco): the online stochastic optimization family and the hedges against
  reactive replanning on the 26-task incapacitated domain with resets of 30-50 (a proxy
  for the paper regime), 5 instances x 10 scenarios. Part a: reactive and expectation
  (part b, osco-26-b.yaml, runs the others on the same instances and scenarios).
solver: {name: cpsat, workers: 1, time_limit_s: 30, max_deterministic_time: 0.5}
cases:
  - label: "26"
    domain: {name: incapacitated, assemblies: 1, seed: 11, recovery_range: [30, 50]}
    instances: 5
searches:
  - {name: reactive}
  - {name: expectation, scenarios: 10, candidates: 4}
runs: 50
seed: 0
proposed: expectation
gantt: [reactive, expectation]
executor: {name: process, workers: 1}
