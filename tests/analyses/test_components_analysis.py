"""The component drivers that read a reduced mission (emaspec.analyses.components), on a hand-made reduction.

A reduction is stood in for by the few fields these drivers read (a rainflow count of the load, the
equivalent dynamic load), so that each figure can be worked out by hand beside the assertion.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest

from emaspec.analyses.components import analyse_components
from emaspec.checks.loading import load_spec
from emaspec.physics import power_electronics as pe

BASE = """emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
motor: {torque_constant: 0.1 N*m/A}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
"""


def _spec(tmp_path, text):
    path = tmp_path / "s.yaml"
    path.write_text(BASE + text, encoding="utf-8")
    loaded = load_spec(path)
    assert not loaded.findings, loaded.findings
    return loaded.spec


def _reduction(cells, width=1024.0, f_rmc=4000.0, distance=1e5):
    count = SimpleNamespace(width=width, cells=cells, cycles=sum(c[2] for c in cells))
    mission = SimpleNamespace(
        cycles=SimpleNamespace(load=count), dynamic_load=SimpleNamespace(f_rmc=f_rmc, distance=distance)
    )
    return SimpleNamespace(mission=mission)


def test_housing_fatigue_by_hand(tmp_path):
    spec = _spec(tmp_path, "housing: {section_area: 100 mm^2, sn_range: 100 MPa, sn_cycles: 1000000, sn_slope: 3}\n")
    # range bin 9 of width 1024 N, at its upper edge: 10 240 N over 100 mm^2 = 102.4 MPa;
    # N = 1e6 (100 / 102.4)^3 = 931 323; 1e5 cycles: D = 0.107374 (tolerance 1e-9: exact arithmetic)
    d = analyse_components(spec, reduction=_reduction([[9, 16, 1e5]])).get("housing_fatigue")
    assert d.demand == pytest.approx(1e5 / (1e6 * (100 / 102.4) ** 3), rel=1e-9)
    assert d.demand == pytest.approx(0.107374, rel=1e-5)


def test_thermal_cycling_by_hand(tmp_path):
    spec = _spec(
        tmp_path,
        "power_electronics: {threshold_voltage: 1 V, on_resistance: 10 mohm, foster_resistances: [0.5 K/W],\n"
        "                    foster_time_constants: [1 s], coolant_temperature: 60 degC, heating_time: 2 s}\n",
    )
    # one cell: range bin 9 (upper edge 10 240 N), mean bin 21 (centre (21 - 15.5) 1024 = 5632 N): the load
    # goes from 512 N to 10 752 N, no sign change; c = k / (eta K_m) = (0.005 / (2 pi 12)) / (0.9 * 0.1) =
    # 7.3682e-4 A/N: currents 0.37725 A and 7.9223 A; losses V_0 I + r I^2: 0.37867 W and 8.5499 W;
    # Z_th(2 s) = 0.5 (1 - e^-2) = 0.43233 K/W: dT = 3.5326 K from T_min = 333.15 + 0.37867 * 0.5 = 333.34 K
    d = analyse_components(spec, reduction=_reduction([[9, 21, 1000.0]])).get("pe_cycling")
    c = 0.005 / (2 * math.pi * 12) / (0.9 * 0.1)
    assert c == pytest.approx(7.3682e-4, rel=1e-4)
    assert d.detail("largest_swing") == pytest.approx(3.5326, rel=1e-4)  # tolerance: the hand figures' 5 digits
    swing, t_min = (8.5499 - 0.37867) * 0.43233, 333.15 + 0.37867 * 0.5
    assert d.demand == pytest.approx(1000.0 / pe.cips08_cycles(swing, t_min, 2.0), rel=1e-3)


def test_rod_end_wear_by_hand(tmp_path):
    spec = _spec(
        tmp_path,
        "limits:\n  hinge: {travel: [-25 deg, 20 deg]}\n"
        "rod_end: {ball_diameter: 30 mm, friction_coefficient: 0.1, wear_rate: 1e-15 m^3/(N*m),\n"
        "          wear_allowance: 1 mm}\n"
        "kinematics:\n  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, "
        "actuator_pivot: [-350 mm, 40 mm]}\n",
    )
    # the rod end's projected area (transmission.rod_end_area, 300 mm^2) set on the validated spec
    spec = spec.model_copy(update={"transmission": spec.transmission.model_copy(update={"rod_end_area": 300e-6})})
    from emaspec.analyses.dynamics import analyse_dynamics
    from emaspec.analyses.kinematics import analyse_kinematics

    kin = analyse_kinematics(spec, analyse_dynamics(spec))
    lam = float(min(abs(kin.ratio)))
    # sum p ds = d_k / (2 A lambda) F_RMC x = 0.03 / (2 * 300e-6 * lambda) * 4000 N * 1e5 m; h = 1e-15 of it
    d = analyse_components(spec, kinematics=kin, reduction=_reduction([[1, 16, 1.0]])).get("rod_end_wear")
    assert d.demand == pytest.approx(1e-15 * 0.03 / (2 * 300e-6 * lam) * 4000 * 1e5, rel=1e-12)
    assert 0.065 < lam < 0.075  # the aileron's 3-bar: its least ratio near 69 mm/rad (the spec's comment)


def test_thermal_cycling_reads_the_streamed_junction_history(tmp_path):
    # a reduction carrying the junction history (emaspec.reduced.JunctionCycles): the driver is its damage
    # against max_damage, its largest class the requirement's figures (exact: read, not computed)
    spec = _spec(
        tmp_path,
        "power_electronics: {threshold_voltage: 1 V, foster_resistances: [0.5 K/W], foster_time_constants: [1 s],\n"
        "                    max_damage: 0.5}\n",
    )
    junction = SimpleNamespace(
        model="LESIT",
        damage=0.25,
        cycles=1234.0,
        highest=400.0,
        coolant=333.15,
        classes=[SimpleNamespace(swing=30.0, mean=352.65, cycles=100.0, heating_time=2.0)],
    )
    reduction = _reduction([[9, 21, 1000.0]])
    reduction.mission.junction = junction
    d = analyse_components(spec, reduction=reduction).get("pe_cycling")
    assert (d.demand, d.capacity, d.formula) == (0.25, 0.5, "LESIT")
    assert d.margin == 1.0
    assert d.detail("largest_swing") == 30.0 and d.detail("largest_swing_cycles") == 100.0
    assert d.classes == ((30.0, 352.65, 100.0, 2.0),)
