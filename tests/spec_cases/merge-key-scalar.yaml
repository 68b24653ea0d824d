# expect: EMA-SPEC-001 6:7
# a YAML merge key must name a mapping (was an internal error: ConstructorError)
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  <<: 1
