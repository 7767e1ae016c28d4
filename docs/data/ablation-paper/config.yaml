name: ablation-paper
description: >
  The ablation's incapacitated-26 case in the paper regime: HO with recovery +
  mitigation only and with recovery + prevention only, on the 30 runs of
  docs/data/table2-paper (same instances and scenarios; full ho's runs are there).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 100}, instances: 5}
searches:
  - {name: ho, label: recovery+mitigation, prevention: false}
  - {name: ho, label: recovery+prevention, mitigation: false}
runs: 30
seed: 0
proposed: recovery+mitigation
bound: false
gantt: [recovery+mitigation, recovery+prevention]
executor: {name: process, workers: 2}
