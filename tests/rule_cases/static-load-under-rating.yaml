# rule: EMA-TRN-001
# expect: none
# The shipped aileron's figures: 32 kN under a 60 kN rating.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, stall_load: 32 kN}
transmission: {rolling_static_load: 60 kN}
