"""Generated specs for the model tests: each linkage, each frame, with and without load model and motor.

The dynamics are the paper's thrust-vector-control tables (section 4.1.2) in degrees; what
varies is where they are stated (``dynamics.at``) and how the actuator drives the hinge.
"""

from __future__ import annotations

HEAD = """emaspec: 1
actuator: {{id: {id}, name: "{name}", motion: {motion}}}
document: {{number: X-RS-1, status: draft, revisions: [{{revision: A, date: 2026-05-04, description: x, author: x}}]}}
dynamics:
  at: {at}
  damping: 0.7
  harmonic:
    amplitude: 0.1 deg
    bands:
      - {{from: 0 Hz, to: 2 Hz, gain: {{min: -0.7 dB, max: 0.7 dB}}, phase: {{min: -36.5 deg}}}}
      - {{from: 5 Hz, to: 7 Hz, gain: {{min: -5 dB, max: 1.6 dB}}, phase: {{min: -75 deg}}}}
  steps:
    - {{from: 0 deg, to: 1.0 deg, response_time: 0.15 s, overshoot: 9 %}}
    - {{from: 1 deg, to: 4.5 deg, response_time: 0.38 s, overshoot: 6 %}}
"""

KINEMATICS = {
    "fixed_ratio": "kinematics:\n  fixed_ratio: {ratio: 3, hinge_range: [-12 deg, 12 deg]}\n",
    "four_bar": (
        "kinematics:\n  four_bar: {hinge_range: [-15 deg, 15 deg], crank: 60 mm, coupler: 200 mm, rocker: 60 mm,"
        " ground: 200 mm, crank_angle: 90 deg}\n"
    ),
    "three_bar": (
        "kinematics:\n  three_bar: {hinge_range: [-20 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg,"
        " actuator_pivot: [-350 mm, 40 mm]}\n"
    ),
}

LOAD = """load:
  phases:
    - {name: climb, k_c: 0.02 N*m/Pa, k_alpha: -0.10 N*m/Pa/rad, k_beta: -0.62 N*m/Pa/rad}
    - name: cruise
      k_c: 0.02 N*m/Pa
      k_alpha: -0.10 N*m/Pa/rad
      k_beta_table: [[5 kPa, -0.64 N*m/Pa/rad], [10 kPa, -0.60 N*m/Pa/rad], [15 kPa, -0.55 N*m/Pa/rad]]
"""

MOTOR = """motor: {torque_constant: 0.1 N*m/A, max_current: 25 A, rotor_inertia: 1.5e-5 kg*m^2, max_voltage: 270 V}
transmission: {reducer_ratio: 12, efficiency: 90 %%%s}
"""


def spec_text(kind: str, at: str, load: bool = False, motor: bool = False, name: str = "Generated actuator") -> str:
    """A spec with ``kind`` kinematics (three_bar, four_bar, fixed_ratio), dynamics at ``at``, and the options."""
    motion = "linear" if kind == "three_bar" else "rotary"
    ident = f"G-{kind.replace('_', '')[:5].upper()}-{at[:3].upper()}"
    text = HEAD.format(id=ident, name=name, motion=motion, at=at) + KINEMATICS[kind]
    if load:
        text += LOAD
    if motor:
        text += MOTOR % (", screw_pitch: 5 mm" if motion == "linear" else "")
    return text


CASES = (
    ("fixed_ratio", "hinge", True, True),
    ("fixed_ratio", "actuator", False, False),
    ("three_bar", "hinge", True, True),
    ("four_bar", "actuator", True, False),
    ("four_bar", "hinge", False, True),
)
