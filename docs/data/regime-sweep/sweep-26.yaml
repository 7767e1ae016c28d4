domain: {name: incapacitated, seed: 200}
instances: 5
runs: 150
time_limit_s: 60
settings:
  - {label: mild}
  - {label: reset-25-40, recovery_range: [25, 40]}
  - {label: reset-30-50, recovery_range: [30, 50]}
  - {label: reset-40-60, recovery_range: [40, 60]}
  - {label: reset-30-50+bottleneck, recovery_range: [30, 50], failable_at: bottleneck}
  - {label: reset-30-50+fail-0.25, recovery_range: [30, 50], failure_fraction: 0.25}
  - {label: reset-30-50+fail-0.75, recovery_range: [30, 50], failure_fraction: 0.75}
  - {label: reset-30-50+high, recovery_range: [30, 50], constraint_level: high}
  - {label: reset-30-50+low, recovery_range: [30, 50], constraint_level: low}
  - {label: reset-30-50+shared-0.25, recovery_range: [30, 50], shared_fraction: 0.25}
  - {label: reset-30-50+shared-0.75, recovery_range: [30, 50], shared_fraction: 0.75}
sizes: [1]
