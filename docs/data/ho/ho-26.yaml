name: ho-26
description: >
  Issue 11 proxy of the paper regime: the 26-task incapacitated domain with
  resets of 30-50, 5 instances (seeds 100-104) x 30 scenarios, reported seed 0
  (development ran on seed 1000). Reactive replanning against hindsight
  optimization with its root plans valued on common sampled scenarios (ho:
  64 scenarios, 32 to select and race, 32 to confirm a switch; 80 recovery calls).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, assemblies: 1, seed: 100, recovery_range: [30, 50]}, instances: 5}
searches:
  - {name: reactive}
  - {name: ho, scenarios: 64, exploitation_calls: 80}
runs: 150
seed: 0
proposed: ho
executor: {name: process, workers: 2}
