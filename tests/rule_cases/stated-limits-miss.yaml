# rule: EMA-DYN-008
# expect: EMA-DYN-008 8:25
# deep
# 2 mm/s cannot make 1 mm in 0.2 s: the mission filter will not use the stated limits.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_speed: 2 mm/s, max_acceleration: 1 m/s^2}
dynamics:
  steps:
    - {from: 0 mm, to: 1 mm, response_time: 0.2 s, overshoot: 5 %}
