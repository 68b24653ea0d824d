# rule: EMA-TRN-001
# expect: EMA-TRN-001 8:37
# The stall load (32 kN) is the transient maximum: above the 30 kN rating.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, stall_load: 32 kN}
transmission: {rolling_static_load: 30 kN}
