# Code of commit 81aed0b. Recompute the tables: python docs/data/ho-2026-12-17/room.py DIR [committed baseline DIR].
name: ho-2026-12-17-paper-52-reactive-check
description: >
  Reactive replanning on runs 0-2 of Table II's 52-task case in the paper regime (the
  mapping of docs/data/table2-room/paper-52): equal makespans show that ho's runs
  (paper-52.yaml, without reactive) pair with the committed reactive runs and bounds.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: reactive}
runs: 3
seed: 0
proposed: reactive
gantt: [reactive, reactive]
executor: {name: process, workers: 1}
