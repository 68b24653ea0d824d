"""The stated motor under the reduced mission: RMS torque and winding temperature against closed forms.

References (emaspec.physics.motor, derived there): T = F k / eta with k = lead / (2 pi N);
P_J = R_ll (T / K_m)^2; the thermal filters have unit DC gain on F^2, so a constant load held
long brings the winding to its steady state T_amb + R_th P_J exactly (paper eq 21-22 at
p = 0). The record: a constant 5 kN at the actuator for 20 000 s, far beyond every model's
time constant (the paper's envelope goes to 20 min: e^(-20000/1200) = 6e-8), so the filtered
F^2 peak and the equivalent stall step are F^2 and F to that accuracy. Tolerance 1e-6
relative: that decay, and the 1 s blocks at the record's start (1/20000 of its F^2 mean
is not at stake: every block is F^2).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from emaspec.checks.loading import load_spec
from emaspec.physics import motor as phys
from emaspec.reduction import reduce_spec
from emaspec.runner import CheckOptions, check_file

F, D = 5000.0, 20000.0
LEAD, N, ETA, KM, R, RTH, AMB = 0.005, 12.0, 0.9, 0.1, 0.5, 6.0, 343.15

SPEC = """\
emaspec: 1
actuator: {{id: A, name: Hold, motion: linear}}
limits:
  actuator: {{travel: [-50 mm, 50 mm]}}
motor: {{torque_constant: 0.1 N*m/A, winding_resistance: 0.5 ohm, nominal_torque: {nominal}, insulation_class: {klass}}}
transmission: {{screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}}
thermal: {{model: one_body, time_constant: 15 min, ambient_temperature: {ambient}, resistance: 6 K/W}}
mission:
  profiles:
    - {{id: hold, file: hold.csv, count: 1, at: actuator, adapt: {{dynamics: false}}}}
  equivalents: {{step_phase: null}}
"""


def _spec(tmp_path, nominal="0.9 N*m", klass="H", ambient="70 degC"):
    t = np.arange(0.0, D + 1.0, 1.0)
    (tmp_path / "hold.csv").write_text(
        "time,position,load\n" + "".join(f"{x:g},0,{F:g}\n" for x in t), encoding="utf-8"
    )
    path = tmp_path / "spec.yaml"
    path.write_text(SPEC.format(nominal=nominal, klass=klass, ambient=ambient), encoding="utf-8")
    return path


def test_a_constant_load_held_long_reaches_the_steady_winding_temperature(tmp_path):
    path = _spec(tmp_path)
    doc = reduce_spec(load_spec(path).spec, path)
    duty = doc.mission.motor
    k = LEAD / (2 * math.pi * N)
    torque = F * k / ETA
    losses = R * (torque / KM) ** 2
    assert duty.rms_load == pytest.approx(F, rel=1e-6)
    assert duty.rms_torque == pytest.approx(torque, rel=1e-6)
    assert duty.torque_margin == pytest.approx(0.9 / torque - 1, rel=1e-6)
    assert duty.step_losses == pytest.approx(losses, rel=1e-6)
    assert duty.steady_temperature == pytest.approx(AMB + RTH * losses, rel=1e-9)
    assert duty.peak_temperature == pytest.approx(AMB + RTH * losses, rel=1e-6)
    # class H: 180 degC less its 15 K hot-spot allowance (IEC 60034-1)
    assert duty.temperature_limit == pytest.approx(165 + 273.15) and "class H" in duty.temperature_limit_source
    assert duty.temperature_margin == pytest.approx(165 + 273.15 - duty.peak_temperature, rel=1e-9)


def test_the_deep_checks_fire_on_the_same_figures(tmp_path):
    k = LEAD / (2 * math.pi * N)
    losses = R * (F * k / ETA / KM) ** 2
    # a nominal torque just under the need, and a limit just under the steady temperature
    hot = 85 + 273.15
    path = _spec(tmp_path, nominal="0.36 N*m", klass="B", ambient="85 degC")
    assert F * k / ETA > 0.36 and hot + RTH * losses > 120 + 273.15 > hot
    report = check_file(path, CheckOptions(use_config=False, deep=True))
    found = {f.code: f for f in report.findings}
    assert found["EMA-MOT-006"].value == pytest.approx(F * k / ETA, rel=1e-6)
    assert found["EMA-MOT-006"].limit == pytest.approx(0.36)
    assert found["EMA-THM-002"].value == pytest.approx(hot + RTH * losses, rel=1e-6)
    assert found["EMA-THM-002"].limit == pytest.approx(120 + 273.15)


def test_insulation_classes():
    # IEC 60085 classes; IEC 60034-1 rises at 40 degC ambient: B 80, F 105, H 125 K
    for klass, rise in (("B", 80.0), ("F", 105.0), ("H", 125.0)):
        celsius, allowance, limit = phys.insulation_limit(klass)
        assert limit == pytest.approx(40.0 + rise + 273.15)
        assert celsius - allowance == pytest.approx(limit)
