# rule: EMA-CMP-013
# expect: EMA-CMP-013 8:84
# 28 kN driven 10 min from 70 degC: 212.8 W, 2.5 K/W x (1 - e^-(600/900)) = 0.4866: 328.9 degC against 145 degC.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN}
motor: {torque_constant: 0.1 N*m/A, winding_resistance: 0.5 ohm, insulation_class: F}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
thermal: {model: one_body, time_constant: 15 min, ambient_temperature: 70 degC, resistance: 2.5 K/W,
          transient_duration: 10 min}
