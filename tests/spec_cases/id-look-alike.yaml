# expect: EMA-SPEC-007 7:12
# a fullwidth look-alike of STEP-1 (U+FF33 ...) is not an identifier at all: ASCII only
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
dynamics:
  steps:
    - {id: ＳＴＥＰ-1, from: 0 mm, to: 1 mm, response_time: 0.1 s}
