name: table2
description: >
  Paper Table II: the incapacitated-robot domain (4 robots, 1 human; a robot that
  fails waits for the human's reset), 26 and 52 tasks (one and two assemblies),
  30 runs per method on common random numbers: 5 generated instances per size,
  6 scenarios each, in the paper regime (`regime: paper`; `regime: mild` for the
  domain's defaults). `ho` is hindsight optimization with this project's
  defaults; `ho-paper` is Algorithm 2 as written (unexplored outcomes left
  out of the backup, a fresh tree per decision, no path-probability floor, the
  paper's unscaled UCB term). The paper prints HO's
  improvement over R-MILP as 13.4 % (26) and 10.2 % (52).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 100}, instances: 5}
  - {label: "52", domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: mcts, iterations: 300}
  - {name: lookahead}
  - {name: ho, label: ho-paper, exploration_calls: 20, exploitation_calls: 40,
     value: tree, unexplored: ignore, reuse_tree: false, min_path_prob: 0,
     ucb_relative: false, prevention_base: path, leaf_priority: probability}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
runs: 30
seed: 0
proposed: ho
gantt: [reactive, ho]
paper:
  "26": {makespan: {reactive: 264, mcts: 245, lookahead: 237, ho-paper: 231, ho: 231},
         improvement: {reactive: 13.4, mcts: 5.7, lookahead: 2.5}}
  "52": {makespan: {reactive: 350, mcts: 343, lookahead: 332, ho-paper: 314, ho: 314},
         improvement: {reactive: 10.2, mcts: 8.4, lookahead: 5.4}}
executor: {name: process, workers: 2}
