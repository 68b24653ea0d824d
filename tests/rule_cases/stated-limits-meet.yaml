# rule: EMA-DYN-008
# expect: none
# deep
# With 100 mm/s and 10 m/s^2 the model meets the step: the filter takes the stated limits.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_speed: 100 mm/s, max_acceleration: 10 m/s^2}
dynamics:
  steps:
    - {from: 0 mm, to: 1 mm, response_time: 0.2 s, overshoot: 5 %}
