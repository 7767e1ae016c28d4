# failure_testing, 50 tasks, sampled scenarios: reactive replanning and the clairvoyant bound only
# (benchmarks/regime_sweep.py); seeds 10-14, not Table III's seed 3.
domain: {name: failure_testing, assemblies: 4, seed: 10}
size_key: tasks
sizes: [50]
instances: 5
runs: 5                                      # one scenario per instance (compute)
scenarios: random
time_limit_s: 600
deterministic_time: 20
settings:
  - {label: mild}
  - {label: rework-40-60, rework_range: [40, 60]}
  - {label: rework-60-90, rework_range: [60, 90]}
