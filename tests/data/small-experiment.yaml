name: small
description: Two searches on the example cell, for tests.
solver: {name: cpsat, time_limit_s: 10, workers: 1, max_deterministic_time: 0.5}
cases:
  - {label: cell, problem: ../../examples/cell.yaml}
  - {label: cell-fails-more, problem: ../../examples/cell.yaml, runs: 2}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 2, exploitation_calls: 4}
runs: 3
seed: 5
paper: {cell: {reactive: 100, ho: 90}}
