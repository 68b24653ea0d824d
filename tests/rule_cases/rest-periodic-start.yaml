# rule: EMA-THM-001
# expect: none
# A stated rest makes the default start periodic: it counts.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
thermal: {model: one_body, time_constant: 15 min, rest_share: 50 %}
