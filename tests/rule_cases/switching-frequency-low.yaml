# rule: EMA-CMP-008
# expect: EMA-CMP-008 9:42
# 10 080 rpm, 5 pole pairs: 840 Hz; 10 times is 8.4 kHz against 4 kHz.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_speed: 70 mm/s}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12}
power_electronics: {switching_frequency: 4 kHz, pole_pairs: 5}
