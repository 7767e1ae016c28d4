name: osco-26-c
description: >
  Issue 11 (osco), part c: expectation and regret with non-delay candidates, on the
  instances and scenarios of osco-26-a.yaml (run i: instance seed 11 + i mod 5,
  scenario seed i).
solver: {name: cpsat, workers: 1, time_limit_s: 30, max_deterministic_time: 0.5}
cases:
  - label: "26"
    domain: {name: incapacitated, assemblies: 1, seed: 11, recovery_range: [30, 50]}
    instances: 5
searches:
  - {name: expectation, label: expectation-nd, scenarios: 10, candidates: 4, non_delay: true}
  - {name: regret, label: regret-nd, scenarios: 10, candidates: 4, non_delay: true}
runs: 50
seed: 0
proposed: expectation-nd
gantt: []
executor: {name: process, workers: 1}
