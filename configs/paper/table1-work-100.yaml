kind: scalability
name: table1-work-100
description: >
  The per-call work limit for the 100-task failure-testing case (Table III's instance,
  domain seed 3, and four other seeds; paper regime), set as the paper set its low level's limit: "To determine
  the time limit for lower-level computations, we referred to the results mentioned in
  Table I" (Sec. VII-C), i.e. the least computation that reaches, on average, a schedule
  within 5 % of the best known. Measured on a ladder of deterministic work (machine
  independent), warm-started from the presolved start state's schedule as the searches
  warm-start their calls, on the three most likely states the first joint action leads
  to. Best known: a 120 s cpsat run (the paper: 10 minutes).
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
  - {name: cpsat, workers: 1}
