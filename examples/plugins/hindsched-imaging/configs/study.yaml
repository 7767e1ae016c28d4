name: imaging-study
description: >
  Every search on the imaging cell (paper Sec. I, Fig. 2): two assemblies (36 tasks)
  sharing one mobile imaging agent, three robots and a close-up station. The 11
  predefined scenarios of one instance (1 to 8 of its 8 insertions failing with their robot,
  never at the station, and one where nothing fails), common random numbers. HO at
  the paper's incapacitated-domain budget (20 mitigation/prevention, 40 recovery
  calls), and its ablation: recovery with mitigation only, recovery with prevention
  only (Sec. VII-E). The paper has no figures for this domain. Room accounting:
  the clairvoyant bound of each scenario (bounds.jsonl), reactive's room above it
  and each search's captured share (summary.md).
solver: {name: cpsat, workers: 1, time_limit_s: 30, max_deterministic_time: 0.5}
cases:
  - {label: "36", domain: {name: imaging, assemblies: 2, tasks: 36, seed: 1},
     scenarios: predefined, runs: 11}
searches:
  - {name: reactive}
  - {name: lookahead}
  - {name: mcts, iterations: 200}
  - {name: ho}
  - {name: ho, label: recovery+mitigation, prevention: false}
  - {name: ho, label: recovery+prevention, mitigation: false}
runs: 11
seed: 0
proposed: ho
gantt: [reactive, ho]
bound_time_limit_s: 1200     # the 8-failure scenario has 256 ways to make or avoid them
executor: {name: process, workers: 2}
