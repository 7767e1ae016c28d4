# failure_testing, the predefined evaluation set of instances of seeds 10 and 11 (not Table
# III's seed 3), 50 tasks, the paper regime's reworks only: a check of the calibration made
# after Table III's 50-task room row came out at 13.3 % (not used to change the regime).
# 5 s of CP-SAT work per bound case, as room-paper-50.
domain: {name: failure_testing, assemblies: 4, seed: 10}
size_key: tasks
sizes: [50]
instances: 2
scenarios: predefined
time_limit_s: 900
deterministic_time: 5
settings:
  - {label: rework-60-90, rework_range: [60, 90]}
