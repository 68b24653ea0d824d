# rule: EMA-CMP-004
# expect: none
# the same transient into 60 J/K: 0.8 K from 70 degC.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN}
rod_end: {ball_diameter: 30 mm, friction_coefficient: 0.15, transient_swing: 45 deg,
          heat_capacity: 60 J/K, max_temperature: 120 degC, ambient_temperature: 70 degC}
