name: table3-paper-30-ho-2026-12-17
description: 'Table III, 30 tasks, paper regime: ho with the default of 2026-12-17
  (leaf_priority: impact, prevention_base: incumbent) on the same 11 predefined scenarios
  as paper-30/ (reactive rerun beside it to check the pairing); bounds as paper-30/.'
solver:
  name: cpsat
  workers: 1
  time_limit_s: 60
  max_deterministic_time: 1.0
cases:
- label: '30'
  domain:
    name: failure_testing
    regime: paper
    assemblies: 4
    tasks: 30
    seed: 3
searches:
- name: reactive
- name: ho
  exploration_calls: 10
  exploitation_calls: 30
runs: 11
scenarios: predefined
proposed: ho
gantt:
- reactive
- ho
paper:
  '30':
    makespan:
      ho: 339
bound_time_limit_s: 600
executor:
  name: process
  workers: 1
