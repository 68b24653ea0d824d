# rule: EMA-DYN-006
# expect: EMA-DYN-006 10:45
# deep
# The saturated model misses the step at the paper's bounds: the least pair is given.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
dynamics:
  damping: 0.7
  steps:
    - {from: 0 mm, to: 1 mm, response_time: 0.15 s, overshoot: 9 %}
