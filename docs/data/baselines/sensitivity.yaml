name: baselines-sensitivity
description: >
  Sensitivity of the new MCTS to its exploration constant: c = 0.5 instead of
  UCB1's sqrt(2), on the first 25 runs of baselines.yaml (same instances and
  scenarios, so they pair with its runs). Not used to choose the default.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, assemblies: 1, seed: 100, recovery_range: [30, 50]}, instances: 5}
searches:
  - {name: mcts, label: mcts-c0.5, ucb_c: 0.5}
runs: 25
seed: 0
proposed: mcts-c0.5
executor: {name: process, workers: 2}
