# rule: EMA-DYN-006
# expect: EMA-DYN-006 10:45
# deep
# wn comes from this step's own response time: only the unsaturated loop makes it in time.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
dynamics:
  damping: 0.7
  steps:
    - {from: 0 mm, to: 1 mm, response_time: 0.5 s, overshoot: 9 %}
