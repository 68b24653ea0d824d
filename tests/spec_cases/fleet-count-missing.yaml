# expect: EMA-SPEC-006 6:7
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
mission:
  profiles:
    - {id: fleet, files: [{file: profiles/aileron-flight.csv.gz, count: 2}, profiles/other.csv]}
