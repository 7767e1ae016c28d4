kind: scalability
name: table1-work-100-lin0
description: >
  table1-work-100.yaml with CP-SAT's linear relaxation off (linearization_level 0, a
  solver setting the paper leaves open): the same measurement of the per-call work limit
  ("To determine the time limit for lower-level computations, we referred to the
  results mentioned in Table I", Sec. VII-C; the least work that reaches, on average, a
  schedule within 5 % of the best known), for the low level configured this way. The
  best known is the same default 120 s run.
domain: {name: failure_testing, regime: paper}
tasks: [100]
constraint_levels: [default]
seeds: [3, 4, 5, 6, 7]
presolve_s: 20
best_known_s: 120
best_known_solver: {name: cpsat, workers: 1}
ladder_s: [60]
ladder_work: [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0]
within: 0.05
max_states: 3
solvers:
  - {name: cpsat, workers: 1, parameters: {linearization_level: 0}}
