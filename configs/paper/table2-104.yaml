name: table2-104
description: >
  The incapacitated-robot domain of Table II at four assemblies (104 tasks; the
  paper stops at 52): 4 robots and 1 human, a robot that fails waits for the
  human's reset. Table II's solver and budgets (ho: 20 exploration / 40
  exploitation calls per decision); 5 generated instances, 6 scenarios each.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "104", domain: {name: incapacitated, regime: paper, assemblies: 4, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: lookahead}
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
runs: 30
seed: 0
proposed: ho
gantt: [reactive, ho]
executor: {name: process, workers: 2}
