# failure_testing, the predefined evaluation set (10 scenarios with 1-8 failing tasks and one
# with none) of the instance of seed 10 (not Table III's seed 3), 30 tasks: reactive
# replanning and the clairvoyant bound only (benchmarks/regime_sweep.py).
domain: {name: failure_testing, assemblies: 4, seed: 10}
size_key: tasks
sizes: [30]
instances: 1
scenarios: predefined
time_limit_s: 600
deterministic_time: 20
settings:
  - {label: mild}
  - {label: rework-40-60, rework_range: [40, 60]}
  - {label: rework-60-90, rework_range: [60, 90]}
