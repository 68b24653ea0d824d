# expect: EMA-SPEC-017 9:12
# the third step's id STEP-2 is the second step's derived A-STEP-2 without its prefix (issue 19)
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
dynamics:
  steps:
    - {from: 0 mm, to: 1 mm, response_time: 0.1 s}
    - {from: 0 mm, to: 2 mm, response_time: 0.2 s}
    - {id: STEP-2, from: 0 mm, to: 5 mm, response_time: 0.3 s}
