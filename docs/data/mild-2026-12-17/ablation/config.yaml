# Rerun 2026-12-17 (developer base): configs/paper/ablation.yaml with regime: mild.
name: ablation-mild
description: >
  Paper Sec. VII-E: hindsight optimization with all three mechanisms, with
  recovery and mitigation only, and with recovery and prevention only, on the
  26-task incapacitated domain (30 runs) and the 30-task failure-testing domain
  (its 11 predefined scenarios), incapacitated in the mild regime. The paper
  prints, against full HO, makespans 5.6 % worse with mitigation only and 1.9 %
  worse with prevention only on incapacitated-26, and 1.8 % and 6.8 % worse on
  failure-testing-30; it prints no makespans for the variants, so `paper:` has
  HO's (Tables II and III) and those printed percentages. Both cases use the incapacitated
  budgets (20 and 40 calls).
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: incapacitated-26, domain: {name: incapacitated, regime: mild, assemblies: 1, seed: 100},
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
  incapacitated-26: {makespan: {ho: 231},
                     improvement: {recovery+mitigation: 5.6, recovery+prevention: 1.9}}
  failure-testing-30: {makespan: {ho: 339},
                       improvement: {recovery+mitigation: 1.8, recovery+prevention: 6.8}}
executor: {name: process, workers: 1}
