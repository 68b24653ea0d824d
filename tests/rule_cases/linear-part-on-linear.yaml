# rule: EMA-TRN-004
# expect: none
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
transmission: {buckling_load: 50 kN, reducer_ratio: 12}
