# benchmarks/decisions.py config: the first decision of the default ho on run 4 (instance s104,
# scenario seed 4) of Table II's 52-task case, paper regime, mitigation blocks as disjunctions.
name: ho-52-first-disjunctions
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0, block_intervals: false}
bound: false
cases:
  - {label: paper-52, domain: {name: incapacitated, regime: paper, assemblies: 2, seed: 100}, instances: 5}
searches:
  - {name: ho, exploration_calls: 20, exploitation_calls: 40}
runs: 5
seed: 0
proposed: ho
gantt: []
