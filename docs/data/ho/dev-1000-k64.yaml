name: ho-dev26d
description: development runs (seed 1000), 26-task incapacitated with resets 30-50
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, assemblies: 1, seed: 100, recovery_range: [30, 50]}, instances: 5}
searches:
  - {name: ho, label: ho-k64, scenarios: 64, exploitation_calls: 80}
  - {name: ho, label: ho-k64-z05, scenarios: 64, exploitation_calls: 80, confidence_z: 0.5}
runs: 40
seed: 1000
proposed: ho-k64
executor: {name: process, workers: 2}
