# hindsched assess input (developer base, 2026-12-17): the 26-task incapacitated cell of
# Table II's first instance in the paper regime, with Table II's solver. Measured with
#   /work/bin/slot -2 hindsched assess inc26.yaml --workers 2 --output inc26.json
domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 100}
solver: {name: cpsat, workers: 1, time_limit_s: 60, max_deterministic_time: 1.0}
