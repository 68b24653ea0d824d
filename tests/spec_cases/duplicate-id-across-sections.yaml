# expect: EMA-SPEC-017 9:46
# a limit's id that is a step's derived id, in another case and without the prefix
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
dynamics:
  steps:
    - {from: 0 mm, to: 1 mm, response_time: 0.1 s}
limits:
  actuator: {max_speed: {value: 70 mm/s, id: step-1-time}, travel: [-20 mm, 20 mm]}
