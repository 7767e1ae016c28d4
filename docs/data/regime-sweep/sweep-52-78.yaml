# 52 tasks: 30 runs of reset-30-50; 78 tasks: the first 10 (reset-30-50) and 5 (with
# failable_at: bottleneck) runs completed before the sweep was stopped (78-task bounds take
# 1-2 minutes each on the loaded machine). Bounds of this file: time_limit_s 30 per case.
domain: {name: incapacitated, seed: 200}
instances: 5
runs: 30
time_limit_s: 30
settings:
  - {label: reset-30-50, recovery_range: [30, 50]}
  - {label: reset-30-50+bottleneck, recovery_range: [30, 50], failable_at: bottleneck}
sizes: [2, 3]
