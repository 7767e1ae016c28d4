# A run config for `hindsched plan` and `hindsched simulate` on the imaging cell.
domain: {name: imaging, assemblies: 2, subassembly_tasks: 3, external_tasks: 2, insertions: 3,
         scans: 1, seed: 1}
solver: {name: cpsat, time_limit_s: 2, workers: 1, max_deterministic_time: 0.5}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 4, exploitation_calls: 8}
simulation: {runs: 3, seed: 0}
executor: {name: local}
