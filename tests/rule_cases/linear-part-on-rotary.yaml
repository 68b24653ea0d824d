# rule: EMA-TRN-004
# expect: EMA-TRN-004 6:31
# A buckling load on a rotary actuator compares with nothing: refused.
emaspec: 1
actuator: {id: A, name: Rudder, motion: rotary}
transmission: {buckling_load: 50 kN, reducer_ratio: 100}
