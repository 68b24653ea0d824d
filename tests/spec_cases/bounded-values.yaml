# expect: EMA-SPEC-009 10:49
# expect: EMA-SPEC-009 11:12
# expect: EMA-SPEC-009 15:20
# values that made the tool hang or allocate without bound: a response time whose square
# underflows to 0 (ZeroDivisionError in eq 10), a damping of 1e-300 (check never returned),
# a stall step of 3e9 s (--test-profiles asked 22 GB)
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
dynamics:
  steps: [{from: 0 mm, to: 1 mm, response_time: 1e-200 s}]
  damping: 1e-300
mission:
  profiles: [{id: p, file: missing-file.yaml, count: 1, at: actuator}]
  equivalents:
    step_duration: 3e9 s
