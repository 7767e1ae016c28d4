domain: {name: incapacitated, seed: 200}
instances: 5
runs: 150
settings:
  - {label: reset-35-55, recovery_range: [35, 55]}
  - {label: reset-30-60, recovery_range: [30, 60]}
sizes: [1]
