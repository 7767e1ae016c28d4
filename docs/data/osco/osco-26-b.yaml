name: osco-26-b
description: >
  Issue 11 (osco), part b: consensus, regret, prevent-all and static-hedge on the
  instances and scenarios of osco-26-a.yaml (run i: instance seed 11 + i mod 5,
  scenario seed i).
solver: {name: cpsat, workers: 1, time_limit_s: 30, max_deterministic_time: 0.5}
cases:
  - label: "26"
    domain: {name: incapacitated, assemblies: 1, seed: 11, recovery_range: [30, 50]}
    instances: 5
searches:
  - {name: consensus, scenarios: 10, candidates: 4}
  - {name: regret, scenarios: 10, candidates: 4}
  - {name: prevent-all}
  - {name: static-hedge, training_scenarios: 10, method: greedy}
runs: 50
seed: 0
proposed: regret
gantt: []
executor: {name: process, workers: 1}
