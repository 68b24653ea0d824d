# expect: EMA-SPEC-004 11:35
# A column unit of the wrong kind: the record's load at the actuator of a linear actuator is a force.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
mission:
  profiles:
    - id: flight
      file: column-unit.yaml
      units: {position: mm, load: N*m}
      count: 1
      at: actuator
