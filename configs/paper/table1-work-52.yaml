kind: scalability
name: table1-work-52
description: >
  The per-call work limit for Table II's 52-task case (the incapacitated domain, two
  assemblies, the five Table II instances: seeds 100-104; paper regime), set as the
  paper set its low level's limit: "To determine the time limit for lower-level
  computations, we referred to the results mentioned in Table I" (Sec. VII-C), i.e. the
  least computation that reaches, on average, a schedule within 5 % of the best known.
  Measured on a ladder of deterministic work (machine independent), from scratch and
  warm-started from the presolved start state's schedule, on up to three states the
  first joint action leads to. Best known: a 60 s cpsat run (the paper: 10 minutes).
domain: {name: incapacitated, regime: paper}
tasks: [52]
constraint_levels: [default]
seeds: [100, 101, 102, 103, 104]
presolve_s: 10
best_known_s: 60
best_known_solver: {name: cpsat, workers: 1}
ladder_s: [60]
ladder_work: [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0]
within: 0.05
max_states: 3
solvers:
  - {name: cpsat, workers: 1}
