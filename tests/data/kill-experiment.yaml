name: kill
description: Long enough to be interrupted half-way, for the resume test.
solver: {name: cpsat, time_limit_s: 10, workers: 1, max_deterministic_time: 0.5}
cases:
  - {label: cell, problem: ../../examples/cell.yaml}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 6, exploitation_calls: 12}
runs: 8
seed: 1
