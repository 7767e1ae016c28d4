name: table3-100-budget5-lin0
description: >
  table3-100-budget5.yaml's ho under a 5 s wall-clock budget per decision, with the low
  level of table3-100-work-lin0-2cores.yaml: CP-SAT's linear relaxation off and the
  per-call work its Table I measurement gives (0.05, table1-work-100-lin0.yaml), so
  that the 5 s budget and the paper's call budget run the same low level (issue 13:
  "the mean makespan is within 1 % of the call-budget result"). Wall-clock budgets make
  the results depend on the machine and its load: not reproducible bit for bit.
solver:
  name: cpsat
  workers: 1
  time_limit_s: 60
  max_deterministic_time: 0.05
  parameters: {linearization_level: 0}
cases:
  - {label: "100", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 100, seed: 3}}
searches:
  - {name: ho, exploration_calls: 10, exploitation_calls: 30, max_time_s: 5}
runs: 11
scenarios: predefined
proposed: ho
executor: {name: process, workers: 2}
