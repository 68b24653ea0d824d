# expect: EMA-SPEC-011 6:27
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
mission:
  profiles:
    - {id: fleet, files: ["flights/*.parquet"], count: 1, at: actuator}
limits:
  actuator: {travel: [-1 m, 1 m]}
