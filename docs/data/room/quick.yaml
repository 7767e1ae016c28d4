name: quick
description: >
  A scaled-down Table II that runs in a few minutes on two cores: the 26-task
  incapacitated domain, 20 runs (4 instances x 5 scenarios), a smaller MCTS budget.
solver: {name: cpsat, workers: 1, time_limit_s: 30, max_deterministic_time: 0.5}
cases:
  - {label: "26", domain: {name: incapacitated, assemblies: 1, seed: 100}, instances: 4}
searches:
  - {name: reactive}
  - {name: mcts, iterations: 200}
  - {name: lookahead}
  - {name: ho}
runs: 20
seed: 0
paper:
  "26": {reactive: 264, mcts: 245, lookahead: 237, ho: 231}
executor: {name: process, workers: 2}
