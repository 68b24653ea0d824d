# rule: EMA-THM-003
# expect: EMA-THM-003 8:27
# expect: EMA-THM-003 8:50
# expect: EMA-THM-003 9:72
# Limits and losses with nothing to compute them on.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
motor: {insulation_class: F, winding_resistance: 0.5 ohm}
thermal: {model: one_body, time_constant: 15 min, ambient_temperature: 70 degC}
