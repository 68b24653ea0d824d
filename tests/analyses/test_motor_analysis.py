"""The stated motor against the steps (paper eq 10-11), for steps stated at the hinge."""

from __future__ import annotations

import math

import pytest

from emaspec.analyses.motor import analyse_motor
from emaspec.spec.load import parse_spec_text

HINGE_STEP = """\
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-5 kg*m^2, max_speed: 12000 rpm}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
dynamics:
  at: hinge
  steps:
    - {from: 0 deg, to: 10 deg, response_time: 0.5 s}
    - {from: 5 deg, to: -20 deg, response_time: 2 s}
"""


def _rod_length(beta_deg: float) -> float:
    """|AB| [m] by the law of cosines: arm tip at 80 mm, 90 deg + beta from C; pivot A at (-350, 40) mm."""
    arm, pivot = 0.080, (-0.350, 0.040)
    c = math.hypot(*pivot)
    angle = math.radians(90 + beta_deg) - math.atan2(pivot[1], pivot[0])
    return math.sqrt(arm**2 + c**2 - 2 * arm * c * math.cos(angle))


def test_a_hinge_step_is_the_rods_step_through_the_kinematics():
    spec = parse_spec_text(HINGE_STEP, "s.yaml").spec
    result = analyse_motor(spec)
    k = 0.005 / (2 * math.pi * 12)  # m per motor radian: lead / (2 pi N)
    a_motor = 2.5 * k / 1.5e-5  # eq 2, the rotor alone
    for check, (lo, hi, tm) in zip(result.steps, [(0, 10, 0.5), (5, -20, 2.0)], strict=True):
        x0 = _rod_length(hi) - _rod_length(lo)
        # closed-form geometry against the linkage's: both exact, so rounding only
        assert check.stroke == pytest.approx(x0, rel=1e-12)
        assert check.stated_at == "hinge"
        assert check.acceleration_needed == pytest.approx(4 * abs(x0) / tm**2, rel=1e-12)  # eq 10
        # eq 11: the least speed of the bang-bang motion at the motor's acceleration
        v = a_motor * (tm - math.sqrt(tm**2 - 4 * abs(x0) / a_motor)) / 2
        assert check.speed_needed == pytest.approx(v, rel=1e-9)


def test_a_hinge_step_without_kinematics_is_not_judged():
    text = HINGE_STEP.replace(
        "kinematics:\n  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, "
        "actuator_pivot: [-350 mm, 40 mm]}\n",
        "",
    )
    assert analyse_motor(parse_spec_text(text, "s.yaml").spec).steps == ()
