name: table3-paper-50
description: >
  Table III, 50 tasks, paper regime (failure_testing, regime: paper): the paper's
  11 predefined scenarios (10 with 1-8 failing tasks, one with none) of the
  four-assembly HTN cut to 50 tasks (seed 3); reactive replanning (exact CP-SAT),
  the paper's R-MILP (highs, 10 s per call), 1-step lookahead, Algorithm 2 as
  written (ho-paper) and ho (10 / 30 calls), ho-paper last. Room accounting is off here: the room
  row of the same runs of reactive is in room-paper-50/ (its bounds are long).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "50", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 50, seed: 3}}
searches:
  - {name: reactive}
  - {name: reactive, label: r-milp, solver: {name: highs, time_limit_s: 10, threads: 1}}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30}
  - {name: lookahead}
  - {name: ho, label: ho-paper, exploration_calls: 10, exploitation_calls: 30,
     value: tree, unexplored: ignore, reuse_tree: false, min_path_prob: 0,
     ucb_relative: false}
runs: 11
scenarios: predefined
proposed: ho
gantt: [reactive, ho]
paper:
  "50": {makespan: {r-milp: 461, lookahead: 427, ho-paper: 394, ho: 394},
         improvement: {r-milp: 14.5, lookahead: 4.5}}
bound: false
executor: {name: process, workers: 1}
