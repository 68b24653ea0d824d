# rule: EMA-CMP-013
# expect: none
# the same load for 30 s: 1 - e^-(30/900) = 0.0328, 87.4 degC.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN}
motor: {torque_constant: 0.1 N*m/A, winding_resistance: 0.5 ohm, insulation_class: F}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
thermal: {model: one_body, time_constant: 15 min, ambient_temperature: 70 degC, resistance: 2.5 K/W,
          transient_duration: 30 s}
