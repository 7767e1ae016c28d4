name: baselines-paper-consensus
description: >
  Issue 11 (base): the OSCO consensus rule, options as docs/data/osco/osco-26-b.yaml, on the 30 runs of
  docs/data/table2-paper-integrated/all-30 (Table II's 26-task case, paper regime, the 5
  Table II instances, seeds 100-104, x 6 scenarios, scenario seed 0 + run, common random
  numbers; same solver). reactive is rerun beside it to check the pairing: its makespans
  must equal all-30's run for run.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: consensus, scenarios: 10, candidates: 4}
runs: 30
seed: 0
proposed: consensus
gantt: []
executor: {name: process, workers: 1}
