kind: scalability
name: table1
description: >
  Paper Table I: time for the low-level solver to reach a schedule within 5 % of
  the best known, for 40 / 70 / 120-task problems at low / medium / high
  constraint levels, from scratch and warm-started from the presolved start
  state's schedule, on the states the first joint action can lead to. The paper
  presolved for 120 s and took a 10-minute run as the best known; on two cores
  we presolve 20 s and take a 60 s run (both cpsat with 2 workers), on the most
  likely state the first joint action leads to (raise max_states for more).
domain: {name: incapacitated, regime: paper}
tasks: [40, 70, 120]
constraint_levels: [low, medium, high]
seeds: [0]
presolve_s: 20
best_known_s: 60
best_known_solver: {name: cpsat, workers: 2}
ladder_s: [0.1, 0.2, 0.5, 1, 2, 5, 10, 20]
within: 0.05
max_states: 1
solvers:
  - {name: cpsat, workers: 2}
  - {name: highs, threads: 2}
paper:
  "40": {low-cold: 0.2, low-warm: 0.1, medium-cold: 0.9, medium-warm: 0.25, high-cold: 0.1, high-warm: 0.1}
  "70": {low-cold: 3.2, low-warm: 0.1, medium-cold: 10.0, medium-warm: 2.8, high-cold: 1.4, high-warm: 0.5}
  "120": {low-cold: 7.2, low-warm: 0.9, medium-cold: 16.3, medium-warm: 4.1, high-cold: 10.8, high-warm: 3.2}
