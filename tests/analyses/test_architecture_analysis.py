"""The aileron's architecture indications, as the paper's section 4.5.2 finds them."""

from __future__ import annotations

import math

import pytest

import emaspec
from emaspec.analyses.architecture import analyse_architecture
from emaspec.checks.loading import load_spec_text
from tests.conftest import SPECS


@pytest.fixture(scope="module")
def aileron():
    r = emaspec.compute_drivers(SPECS / "aileron.yaml", verify=False)
    return analyse_architecture(r.check.loaded.spec, r.dynamics, r.kinematics)


def test_peak_power_is_2_kw_at_70_mm_s(aileron):
    # paper 4.5.2: "For a 2 kW peak power and 70 mm/s maximum speed"; 28 kN x 70 mm/s = 1.96 kW
    assert aileron.peak_power == pytest.approx(2000, rel=0.03)
    assert aileron.speed.value == pytest.approx(0.070)


def test_high_speed_motor_with_spur_gears(aileron):
    # paper 4.5.2: "high speed motor coupled to a spur-gear reducer seems a suitable architecture"
    assert aileron.suitable == "spur"
    spur = next(t for t in aileron.technologies if t.name == "spur")
    assert spur.motor_speed * 60 / (2 * math.pi) > 10_000  # rpm
    direct = next(t for t in aileron.technologies if t.name == "direct")
    assert direct.motor_mass > 5 * spur.motor_mass  # direct drive: a heavy, slow motor


def test_inertia_under_one_percent(aileron):
    # paper 4.5.2: "Inertia load represents less than 1 % of motor maximum torque"
    assert aileron.inertia.share < 0.01


def test_a_bad_reference_motor_is_a_located_error():
    text = (
        "emaspec: 1\nactuator: {id: A, name: n, motion: linear}\n"
        "architecture:\n  reference_motor: {peak_torque: 0 N*m, rotor_inertia: 1e-5 kg*m^2, max_speed: 1000 rpm,"
        " mass: 1 kg}\n"
    )
    (f,) = load_spec_text(text).findings
    assert f.code == "EMA-SPEC-009" and f.line == 4
