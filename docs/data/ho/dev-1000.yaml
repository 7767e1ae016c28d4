name: ho-dev26c
description: development runs (seed 1000), 26-task incapacitated with resets 30-50
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, assemblies: 1, seed: 100, recovery_range: [30, 50]}, instances: 5}
searches:
  - {name: reactive}
  - {name: ho, scenarios: 32}
runs: 40
seed: 1000
proposed: ho
executor: {name: process, workers: 2}
