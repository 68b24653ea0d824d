# expect: EMA-SPEC-011 9:21
# expect: EMA-SPEC-030 9:21
# expect: EMA-SPEC-011 10:21
# paths no system opens: a NUL byte, a name too long (were internal errors from Path.resolve)
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
mission:
  profiles:
    - {id: a, file: "a\0b.csv", count: 1}
    - {id: b, file: "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx.csv", count: 1}
