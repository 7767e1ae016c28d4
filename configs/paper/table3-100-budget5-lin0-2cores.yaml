name: table3-100-budget5-lin0-2cores
description: >
  table3-100-budget5-lin0.yaml's ho (a 5 s wall-clock budget per decision, CP-SAT's
  linear relaxation off, work 0.05 per call) on both cores inside each decision, one run
  at a time: the cores table3-100-work-lin0-2cores.yaml gives the paper's call budget,
  so that the two rows differ in the budget alone (issue 13: "With max_time_s: 5, every
  decision ends within 5.5 s and the mean makespan is within 1 % of the call-budget
  result", on 2 cores). A decision that makes all its calls within the 5 s is the
  call-budget decision (the same calls; 1 and 2 workers decide alike). Wall-clock budgets
  make the results depend on the machine and its load: not reproducible bit for bit.
solver:
  name: cpsat
  workers: 1
  time_limit_s: 60
  max_deterministic_time: 0.05
  parameters: {linearization_level: 0}
cases:
  - {label: "100", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 100, seed: 3}}
searches:
  - {name: ho, exploration_calls: 10, exploitation_calls: 30, max_time_s: 5, workers: 2}
runs: 11
scenarios: predefined
proposed: ho
paper:
  "100": {makespan: {ho: 648}}
executor: {name: process, workers: 1}
