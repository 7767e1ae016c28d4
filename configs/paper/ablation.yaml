name: ablation
description: >
  Paper Sec. VII-E: hindsight optimization with all three mechanisms, with
  recovery and mitigation only, and with recovery and prevention only, on the
  26-task incapacitated domain (30 runs) and the 30-task failure-testing domain
  (its 11 predefined scenarios). The paper reports, against full HO, +5.6 %
  (mitigation only) and +1.9 % (prevention only) on incapacitated-26, and +1.8 %
  and +6.8 % on failure-testing-30; its figures below are those percentages
  applied to its HO makespans (231 and 339). Both cases use the incapacitated
  budgets (20 and 40 calls).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: incapacitated-26, domain: {name: incapacitated, assemblies: 1, seed: 100},
     instances: 5}
  - {label: failure-testing-30,
     domain: {name: failure_testing, assemblies: 4, tasks: 30, seed: 3},
     scenarios: predefined, runs: 11}
searches:
  - {name: ho, label: ho}
  - {name: ho, label: recovery+mitigation, prevention: false}
  - {name: ho, label: recovery+prevention, mitigation: false}
runs: 30
proposed: ho
gantt: [recovery+mitigation, ho]
paper:
  incapacitated-26: {ho: 231, recovery+mitigation: 243.9, recovery+prevention: 235.4}
  failure-testing-30: {ho: 339, recovery+mitigation: 345.1, recovery+prevention: 362.1}
executor: {name: process, workers: 2}
