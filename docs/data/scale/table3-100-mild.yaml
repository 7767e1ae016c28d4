name: table3-100-mild
description: >
  Paper Table III's 100-task row alone (failure-testing domain, the paper's
  predefined scenarios: 10 with 1 to 8 failing tasks and one with none), the same
  case, solver and budgets as table3.yaml (ho: 10 exploration / 30 exploitation
  calls per decision; `ho-topup` counts the calls a reused subtree already holds
  against them, as MCTS with tree reuse does: not the paper's budget), in the mild
  regime (the domain's defaults), so its runs are table3-mild.yaml's runs of case
  100; table3-100.yaml is the paper regime.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "100", domain: {name: failure_testing, regime: mild, assemblies: 4, tasks: 100, seed: 3}}
searches:
  - {name: reactive}
  - {name: mcts, iterations: 300}
  - {name: lookahead}
  - {name: ho, label: ho-paper, exploration_calls: 10, exploitation_calls: 30,
     value: tree, unexplored: ignore, reuse_tree: false, min_path_prob: 0,
     ucb_relative: false, prevention_base: path, leaf_priority: probability}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30}
  - {name: ho, label: ho-topup, exploration_calls: 10, exploitation_calls: 30, reuse_budget: true}
runs: 11
scenarios: predefined
proposed: ho
gantt: [reactive, ho]
paper:
  "100": {reactive: 726, mcts: 710, lookahead: 670, ho-paper: 648, ho: 648}
executor: {name: process, workers: 2}
