name: imaging-smoke
description: >
  Seconds, for CI: the small imaging cell (34 tasks), reactive replanning and a tiny
  HO budget on two random scenarios, dispatching as the low level.
solver: {name: dispatch}
cases:
  - {label: small, domain: {name: imaging, assemblies: 2, subassembly_tasks: 3, external_tasks: 2,
     insertions: 3, scans: 1, seed: 1}}
searches:
  - {name: reactive}
  - {name: ho, exploration_calls: 2, exploitation_calls: 3}
runs: 2
seed: 0
executor: {name: local}
