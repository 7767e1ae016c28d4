name: ho-52
description: >
  Issue 11/13 proxy at 52 tasks: the incapacitated domain with two assemblies and
  resets of 30-50, 5 instances (seeds 100-104) x 4 scenarios, seed 0. ho runs as an
  anytime search with a wall-clock budget of 10 s per decision (max_time_s), so its
  makespans depend on the machine's load (2 shared cores, loaded by 7 other
  developers when measured); reactive replanning beside it.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "52", domain: {name: incapacitated, assemblies: 2, seed: 100, recovery_range: [30, 50]}, instances: 5}
searches:
  - {name: reactive}
  - {name: ho, scenarios: 64, exploitation_calls: 80, max_time_s: 10}
runs: 20
seed: 0
proposed: ho
executor: {name: process, workers: 2}
