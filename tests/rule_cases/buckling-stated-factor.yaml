# rule: EMA-TRN-002
# expect: none
# The same 50 kN with the factor of safety on limit loads (CS 25.303), 1.5: 48 kN, met.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, stall_load: 32 kN}
transmission: {buckling_load: 50 kN}
screw: {buckling_safety_factor: 1.5}
