name: table3-paper-50-lookahead
description: 'Table III, 50 tasks, paper regime: 1-step lookahead on the same 11 predefined
  scenarios as paper-50/ (reactive rerun beside it to check the pairing); bounds in
  room-paper-50/.'
solver:
  name: cpsat
  workers: 1
  time_limit_s: 60
  max_deterministic_time: 1.0
cases:
- label: '50'
  domain:
    name: failure_testing
    regime: paper
    assemblies: 4
    tasks: 50
    seed: 3
searches:
- name: reactive
- name: lookahead
runs: 11
scenarios: predefined
proposed: lookahead
gantt:
- reactive
- lookahead
paper:
  '50':
    makespan:
      lookahead: 427
bound: false
executor:
  name: process
  workers: 1
