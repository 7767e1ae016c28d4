name: table3-100
description: >
  Paper Table III's 100-task row alone (failure-testing domain, the paper's
  predefined scenarios: 10 with 1 to 8 failing tasks and one with none), the same
  case, solver and budgets as table3.yaml (ho: 10 exploration / 30 exploitation
  calls per decision; `ho-topup` counts the calls a reused subtree already holds
  against them, as MCTS with tree reuse does: not the paper's budget), in the paper
  regime (reworks of 60-90), so its runs are table3.yaml's runs of case 100;
  table3-100-mild.yaml is the mild twin.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "100", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 100, seed: 3}}
searches:
  - {name: reactive}
  - {name: reactive, label: r-milp, solver: {name: highs, time_limit_s: 10, threads: 1}}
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
  "100": {makespan: {r-milp: 726, mcts: 710, lookahead: 670, ho-paper: 648, ho: 648},
          improvement: {r-milp: 12.0, mcts: 8.4, lookahead: 5.2}}
executor: {name: process, workers: 2}
