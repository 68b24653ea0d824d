# expect: EMA-SPEC-004 8:63
# expect: EMA-SPEC-004 8:95
# expect: EMA-SPEC-004 10:30
# Issue 19: a temperature scale inside an expression is a difference (0.5 degC/W is 0.5 K/W,
# accepted); one that comes out a temperature is refused, and so is a power beyond the float
# range (1 um**-99 was an OverflowError) and an offset times a length (5 mm*degC).
emaspec: 1
thermal: {model: one_body, time_constant: 15 min, resistance: 5 mm*degC, ambient_temperature: 20 % degC}
actuator: {id: A, name: Aileron, motion: linear}
limits: {actuator: {travel: [-1 µm**-99, 40 mm]}}
