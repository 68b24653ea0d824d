# Editor completion: run `emaspec schema -o emaspec.schema.json` beside this file.
# yaml-language-server: $$schema=emaspec.schema.json
# A starter emaspec spec: fill in your actuator's requirements, then run `emaspec check`.
# Values take units ("70 mm/s", "-75 deg", "0.12 s", "13 %", "0.7 dB"): a bare number is refused
# where a unit is expected; dimensionless values (a damping, a ratio, a count) are bare numbers.
# `emaspec schema` prints the full format; the README explains every section.
emaspec: 1

actuator:
  id: $ident
  name: $name
  motion: linear            # the actuator's own output: linear (rod) or rotary (shaft)

document:                   # document control: the title block and revision history of the document
  number: $number
  status: draft
  revisions:                # oldest first; the last entry is this revision and its date
    - {revision: A, date: $date, description: First draft.}
  # organisation: your company
  # classification: Company confidential
  # distribution: For the actuator supplier's engineering team.
  # prepared_by: {name: Your name, role: Actuation systems engineer}
  # checked_by: {name: ..., role: ...}
  # approved_by: {name: ..., role: ...}

dynamics:
  damping: 0.7              # optional: leave it out and emaspec derives it
  harmonic:
    amplitude: 0.5 mm       # sine demand amplitude of the Bode table
    bands:
      - {from: 0 Hz, to: 1 Hz, gain: {min: -1 dB, max: 1 dB}, phase: {min: -20 deg}}
      - {from: 1 Hz, to: 3 Hz, gain: {min: -3 dB, max: 1 dB}, phase: {min: -60 deg}}
  steps:
    - {id: small-step, from: 0 mm, to: 1 mm, response_time: 0.15 s, overshoot: 5 %}

limits:
  actuator:
    max_load: 20 kN
    max_speed: 70 mm/s
    travel: [-40 mm, 40 mm]

endurance:
  life_flights: 20000       # fatigue j = 3, k = 1 and wear j = 1, k = 1 unless given
