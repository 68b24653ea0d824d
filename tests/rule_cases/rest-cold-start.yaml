# rule: EMA-THM-001
# expect: EMA-THM-001 6:63
# A stated rest under start: cold changes no peak.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
thermal: {model: one_body, time_constant: 15 min, rest_share: 50 %, start: cold}
