# Stopped at 04:40 UTC as declared (DECLARED.txt): expectation finished runs 0-11 and 13; static-hedge, consensus and regret did not start. No summary.md (the experiment was stopped before its report).
# Code of commit 8fba510. Bounds: the committed ones (docs/data/table2-room/paper-52); recompute the
# table: python docs/data/ho-2026-12-17/room.py DIR docs/data/table2-room/paper-52 docs/data/ho-2026-12-18/paper-52-calls-30
name: baselines-52-osco-hedge
description: >
  Table II's 52-task case in the paper regime, runs 0-29 of docs/data/table2-room/paper-52
  (the 5 Table II instances, seeds 100-104, scenario seed 0), beside the default ho of
  ho52.yaml: the OSCO expectation rule (options as docs/data/baselines-paper), the static
  hedge (its defaults: the best fixed set trained on 10 scenarios of its own seed stream),
  and the consensus and regret rules; reactive rerun to check the pairing.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: reactive}
  - {name: expectation, scenarios: 10, candidates: 4}
  - {name: static-hedge}
  - {name: consensus, scenarios: 10, candidates: 4}
  - {name: regret, scenarios: 10, candidates: 4}
runs: 30
seed: 0
proposed: expectation
gantt: [expectation, expectation]
executor: {name: process, workers: 2}
