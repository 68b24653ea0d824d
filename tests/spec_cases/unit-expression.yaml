# expect: EMA-SPEC-004 9:24
# expect: EMA-SPEC-004 10:25
# expect: EMA-SPEC-008 10:51
# unit expressions the old regex backtracked on (7.7 s at 26 letters, x4 every 2 more),
# that pint's tokenizer refused with TokenError, and a value beyond the float range once in m
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: "1 ssssssssssssssssssssssssssssssssssssssss-",
             max_speed: "1 (m/s", travel: [-1 mm, 1e308 km]}
