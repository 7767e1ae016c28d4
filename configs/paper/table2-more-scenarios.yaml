name: table2-more-scenarios
description: >
  Table II's 26-task case with five times the scenarios: 150 runs (the same 5
  generated instances, 30 scenarios each) of reactive, lookahead and the two
  hindsight optimizations, to tell the methods apart from scenario noise (with 6
  scenarios per instance, whether a failure-prone attempt happens to fail
  decides most of the differences). MCTS is left out: it is far behind at 30 runs.
  Paper regime (`regime: paper`); `ho-paper` as in table2.yaml.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: lookahead}
  - {name: ho, label: ho-paper, exploration_calls: 20, exploitation_calls: 40,
     value: tree, unexplored: ignore, reuse_tree: false, min_path_prob: 0,
     ucb_relative: false, prevention_base: path, leaf_priority: probability}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
runs: 150
seed: 0
proposed: ho
gantt: [reactive, ho]
paper:
  "26": {makespan: {reactive: 264, lookahead: 237, ho-paper: 231, ho: 231},
         improvement: {reactive: 13.4, lookahead: 2.5}}
executor: {name: process, workers: 2}
