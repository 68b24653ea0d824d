# rule: EMA-CMP-004
# expect: EMA-CMP-004 9:52
# mu 0.15, 28 kN, 30 mm ball: 63 N*m; over 45 deg 49.5 J into 0.5 J/K: 99 K from 70 degC.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN}
rod_end: {ball_diameter: 30 mm, friction_coefficient: 0.15, transient_swing: 45 deg,
          heat_capacity: 0.5 J/K, max_temperature: 120 degC, ambient_temperature: 70 degC}
