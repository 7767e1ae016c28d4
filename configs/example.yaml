# The bundled example cell under the generic domain (a failed task is done again),
# with every built-in search.
problem: ../examples/cell.yaml
solver: {name: cpsat, time_limit_s: 2, workers: 1}
searches:
  - {name: reactive}
  - {name: lookahead}
  - {name: mcts, iterations: 200}
  - {name: ho, exploration_calls: 10, exploitation_calls: 30}
simulation: {runs: 10, seed: 0}
