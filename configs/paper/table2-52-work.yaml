name: table2-52-work
description: >
  Table II's 52-task case in the paper regime (the 5 Table II instances, seeds 100-104,
  scenario seed 0: the runs of docs/data/table2-room/paper-52, whose reactive runs and
  clairvoyant bounds it is compared with) with ho at Table II's budgets (20 / 40 calls)
  and the per-call work limit set as the paper set its low level's limit: "To determine
  the time limit for lower-level computations, we referred to the results mentioned in
  Table I" (Sec. VII-C). table1-work-52.yaml measures it on these instances: from
  scratch, the least work that reaches a schedule within 5 % of the best known is
  0.01-0.02 deterministic s, 0.011 on average (Table I's "on average, 95 % of an optimal
  solution"); the ladder's rung at or above that mean is 0.02. A declared variant: the
  studies keep 1.0 per call, fifty times more. The first 15 of the 150 runs.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 0.02}
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
runs: 15
seed: 0
proposed: ho
gantt: [ho, ho]
executor: {name: process, workers: 1}
