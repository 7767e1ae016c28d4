name: table3-mild
description: >
  Paper Table III: the failure-testing domain (Tester, Rework, 3 robots, 1 human;
  failures are latent until the assembly's next test, then rework, reassembly and
  a re-test), 30, 50 and 100 tasks cut from a four-assembly HTN, on the paper's
  predefined scenarios: 10 with 1 to 8 failing tasks and one with none. The mild
  regime (`regime: mild`, the domain's defaults: reworks as long as a task);
  table3.yaml runs the paper regime.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "30", domain: {name: failure_testing, regime: mild, assemblies: 4, tasks: 30, seed: 3}}
  - {label: "50", domain: {name: failure_testing, regime: mild, assemblies: 4, tasks: 50, seed: 3}}
  - {label: "100", domain: {name: failure_testing, regime: mild, assemblies: 4, tasks: 100, seed: 3}}
searches:
  - {name: reactive}
  - {name: mcts, iterations: 300}
  - {name: lookahead}
  - {name: ho, label: ho-paper, exploration_calls: 10, exploitation_calls: 30,
     value: tree, unexplored: ignore, reuse_tree: false, min_path_prob: 0,
     ucb_relative: false, prevention_base: path, leaf_priority: probability}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30}
runs: 11
scenarios: predefined
proposed: ho
gantt: [reactive, ho]
paper:
  "30": {makespan: {reactive: 368, mcts: 352, lookahead: 341, ho-paper: 339, ho: 339},
         improvement: {reactive: 7.9, mcts: 3.7, lookahead: 0.6}}
  "50": {makespan: {reactive: 461, mcts: 446, lookahead: 427, ho-paper: 394, ho: 394},
         improvement: {reactive: 14.5, mcts: 11.7, lookahead: 4.5}}
  "100": {makespan: {reactive: 726, mcts: 710, lookahead: 670, ho-paper: 648, ho: 648},
          improvement: {reactive: 12.0, mcts: 8.4, lookahead: 5.2}}
executor: {name: process, workers: 2}
