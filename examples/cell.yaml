# A small assembly cell: two robots and a human build one unit.
# Durations are per agent (who can do the task and how fast); failure gives the
# probability that an agent fails the task (the failed task is done again).
name: example-cell
agents:
  - {id: R1, kind: robot}
  - {id: R2, kind: robot}
  - {id: H1, kind: human}
tasks:
  - {id: frame.place,     durations: {R1: 12, H1: 18}}
  - {id: frame.fasten,    durations: {R1: 10, R2: 11}, failure: {R1: 0.10, R2: 0.15}}
  - {id: battery.pick,    durations: {R2: 8, H1: 12}}
  - {id: battery.insert,  durations: {R2: 14, H1: 21}, failure: {R2: 0.20}}
  - {id: harness.route,   durations: {H1: 20}}
  - {id: panel.glue,      durations: {R1: 16, R2: 15}, failure: {R1: 0.12}}
  - {id: panel.mount,     durations: {R1: 11, H1: 16}}
  - {id: merge,           durations: {R1: 18, R2: 18, H1: 27}}
  - {id: test.function,   durations: {H1: 10}}
  - {id: antenna.fit,     durations: {R2: 13, H1: 19}, failure: {R2: 0.10}}
  - {id: test.final,      durations: {H1: 12}}
htn:
  seq:
    - par:
        - {seq: [frame.place, frame.fasten]}
        - {seq: [battery.pick, battery.insert]}
        - harness.route
        - {seq: [panel.glue, panel.mount]}
    - merge
    - test.function
    - antenna.fit
    - test.final
