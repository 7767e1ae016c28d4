name: table2-paper
description: >
  Table II's 26-task case in the paper regime, the searches that fit the
  loaded machine before the deadline: the two hindsight optimizations,
  1-step lookahead and reactive replanning, 30 runs (the 5 Table II instances,
  seeds 100-104, x 6 scenarios), common random numbers, room accounting on.
  MCTS was left out: at 7 s per decision on the loaded machine its 30 runs
  alone would have taken most of the time left. Searches as in
  configs/paper/table2.yaml; ho as of commit e306bfb.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 100}, instances: 5}
searches:
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
  - {name: ho, label: ho-alg2-relucb, exploration_calls: 20, exploitation_calls: 40,
     unexplored: ignore, reuse_tree: false, min_path_prob: 0}
  - {name: lookahead}
  - {name: reactive}
runs: 30
seed: 0
proposed: ho
gantt: [reactive, ho]
paper:
  "26": {makespan: {reactive: 264, lookahead: 237, ho-alg2-relucb: 231, ho: 231},
         improvement: {reactive: 13.4, lookahead: 2.5}}
executor: {name: process, workers: 2}
