name: baselines
description: >
  Issue 11.3: MCTS and 1-step lookahead at full strength against their earlier
  versions and reactive replanning. The 26-task incapacitated domain with resets
  of 30-50 (recovery_range, a proxy for the paper regime), 5 generated instances
  (seeds 100-104; run i uses instance i mod 5) x 10 scenarios each (run i: scenario seed i), common random numbers.
  mcts-old and lookahead-old are the searches as they were before this branch.
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
cases:
  - {label: "26", domain: {name: incapacitated, assemblies: 1, seed: 100, recovery_range: [30, 50]}, instances: 5}
searches:
  - {name: reactive}
  - {name: lookahead, label: lookahead-old, delay_candidates: 0}
  - {name: lookahead}
  - {name: mcts, label: mcts-old, exploration: mean, ucb_c: 0.3, rollout: dispatch, reuse_tree: false}
  - {name: mcts}
runs: 50
seed: 0
proposed: reactive
executor: {name: process, workers: 2}
