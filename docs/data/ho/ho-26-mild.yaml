name: ho-26-mild
description: >
  The mild regime (today's defaults of the incapacitated domain: resets drawn in
  the template's duration range) at 26 tasks, 5 instances (seeds 100-104) x 8
  scenarios, seed 0: is ho ever significantly worse than reactive replanning?
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26-mild", domain: {name: incapacitated, assemblies: 1, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: ho, scenarios: 64, exploitation_calls: 80}
runs: 40
seed: 0
proposed: ho
executor: {name: process, workers: 2}
