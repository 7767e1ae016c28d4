name: table3-100-budget5-mild
description: >
  table3-100-mild.yaml's reactive and ho under a 5 s wall-clock budget per decision
  (max_time_s, issue 13's anytime goal). Wall-clock budgets make the results depend
  on the machine and its load: not reproducible bit for bit, unlike table3-100.yaml.
  In the mild regime (the domain's defaults); table3-100-budget5.yaml is the paper
  regime.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "100", domain: {name: failure_testing, regime: mild, assemblies: 4, tasks: 100, seed: 3}}
searches:
  - {name: reactive, max_time_s: 5}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30, max_time_s: 5}
runs: 11
scenarios: predefined
proposed: ho
executor: {name: process, workers: 2}
