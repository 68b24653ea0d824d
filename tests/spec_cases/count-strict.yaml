# expect: EMA-SPEC-007 8:27
# expect: EMA-SPEC-009 11:35
# expect: EMA-SPEC-007 12:44
# Issue 19: a count is a whole number of at most 1e15, never a boolean (true was 1) nor a
# string; a date is an ISO date, never a number of seconds (0 was 1970-01-01).
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
endurance: {life_flights: true}
mission:
  profiles:
    - {id: p, file: p.csv, count: 9223372036854775808}
document: {revisions: [{revision: A, date: 0, description: First.}]}
