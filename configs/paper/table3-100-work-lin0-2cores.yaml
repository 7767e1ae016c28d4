name: table3-100-work-lin0-2cores
description: >
  table3-100-work-2cores.yaml (Table III's 100-task row, paper regime, the paper's call
  budgets, both cores inside each decision) with CP-SAT's linear relaxation off
  (linearization_level 0, a solver setting the paper leaves open) and the per-call work
  limit measured for the low level so configured, as the paper set its limit: "To
  determine the time limit for lower-level computations, we referred to the results
  mentioned in Table I" (Sec. VII-C). table1-work-100-lin0.yaml measures it on this
  instance and four others of its generator: from scratch, the least work that reaches
  a schedule within 5 % of the best known is 0.01-0.05 deterministic s, 0.022 on average
  (0.084 with the relaxation on); the ladder's rung at or above that mean is 0.05. One
  run at a time.
solver:
  name: cpsat
  workers: 1
  time_limit_s: 60
  max_deterministic_time: 0.05
  parameters: {linearization_level: 0}
cases:
  - {label: "100", domain: {name: failure_testing, regime: paper, assemblies: 4, tasks: 100, seed: 3}}
searches:
  - {name: ho, exploration_calls: 10, exploitation_calls: 30, workers: 2}
runs: 11
scenarios: predefined
proposed: ho
paper:
  "100": {makespan: {ho: 648}}
executor: {name: process, workers: 1}
