# expect: EMA-SPEC-017 8:12
# ids told apart by case only are one identifier to a reader and to compare
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
dynamics:
  steps:
    - {id: small, from: 0 mm, to: 1 mm, response_time: 0.1 s}
    - {id: SMALL, from: 0 mm, to: 5 mm, response_time: 0.3 s}
