name: table3-paper-30
description: >
  Table III, 30 tasks, paper regime (failure_testing, regime: paper): the paper's
  11 predefined scenarios (10 with 1-8 failing tasks, one with none) of the
  four-assembly HTN cut to 30 tasks (seed 3); reactive replanning (exact CP-SAT),
  the paper's R-MILP (highs, 10 s per call), 1-step lookahead, Algorithm 2 as
  written (ho-paper) and ho (10 / 30 calls); room accounting (the clairvoyant
  bound of latent failures) on every run.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "30", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 30, seed: 3}}
searches:
  - {name: reactive}
  - {name: reactive, label: r-milp, solver: {name: highs, time_limit_s: 10, threads: 1}}
  - {name: lookahead}
  - {name: ho, label: ho-paper, exploration_calls: 10, exploitation_calls: 30,
     value: tree, unexplored: ignore, reuse_tree: false, min_path_prob: 0,
     ucb_relative: false}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30}
runs: 11
scenarios: predefined
proposed: ho
gantt: [reactive, ho]
paper:
  "30": {makespan: {r-milp: 368, lookahead: 341, ho-paper: 339, ho: 339},
         improvement: {r-milp: 7.9, lookahead: 0.6}}
bound_time_limit_s: 600
executor: {name: process, workers: 1}
