# rule: EMA-CMP-008
# expect: none
# 840 Hz, 10 times is 8.4 kHz against 16 kHz.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_speed: 70 mm/s}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12}
power_electronics: {switching_frequency: 16 kHz, pole_pairs: 5}
