name: table3-100-budget5
description: >
  table3-100.yaml's reactive, ho, mcts and lookahead under a 5 s wall-clock budget per decision
  (max_time_s, issue 13's anytime goal). Wall-clock budgets make the results depend
  on the machine and its load: not reproducible bit for bit, unlike table3-100.yaml.
  In the paper regime; table3-100-budget5-mild.yaml is the mild twin.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "100", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 100, seed: 3}}
searches:
  - {name: reactive, max_time_s: 5}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30, max_time_s: 5}
  - {name: mcts, iterations: 300, max_time_s: 5}
  - {name: lookahead, max_time_s: 5}
runs: 11
scenarios: predefined
proposed: ho
executor: {name: process, workers: 2}
