"""The component design drivers of paper section 2 in the document (issue 22): derived without the
components, compared with margins where they are stated.

Reference values are hand calculations written beside each (emaspec.physics' formulas are tested
against theirs in tests/physics/test_screw.py and test_components.py); tolerances are the 4
significant digits the document shows.
"""

from __future__ import annotations

import pytest

from emaspec.render import build
from emaspec.report import citations

BASE = """emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, max_speed: 70 mm/s}
motor: {torque_constant: 0.1 N*m/A, max_voltage: 270 V}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
"""

STATED = """screw: {root_diameter: 20 mm, free_length: 300 mm, end_fixity: fixed-pinned, column_fixity: pinned-pinned,
        yield_strength: 800 MPa, nominal_diameter: 25 mm, max_dn: 160000 mm*rpm}
rod_end: {ball_diameter: 30 mm, friction_coefficient: 0.1, transient_swing: 45 deg, heat_capacity: 80 J/K,
          max_temperature: 163 degC, ambient_temperature: 70 degC}
housing: {section_area: 864 mm^2, section_modulus: 10980 mm^3, yield_strength: 390 MPa, safety_factor: 1.5}
power_electronics: {breakdown_voltage: 600 V, bus_overshoot: 20 %, current_rating: 50 A, switching_frequency: 16 kHz,
                    pole_pairs: 4}
"""


def _doc(tmp_path, text):
    path = tmp_path / "a.yaml"
    path.write_text(text, encoding="utf-8")
    report, doc = build(path, figures=False)
    assert doc is not None, [f.message for f in report.findings]
    return doc


def _section(doc):
    return next(s for s in doc.all_sections() if s.title == "Component design drivers")


def test_without_components_the_requirements_are_derived(tmp_path):
    doc = _doc(tmp_path, BASE)
    reqs = {r.id: r for r in _section(doc).requirements}
    # 70 mm/s on a 5 mm lead: 14 rev/s = 840 rpm; at 80 % the critical speed must be 1 050 rpm
    assert "The screw shall reach 840 rpm without whirling" in reqs["A-CMP-SCREW-SPEED"].text
    assert reqs["A-CMP-SCREW-SPEED"].value == "1\u2009050 rpm"
    # 2 x 28 kN against buckling
    assert reqs["A-CMP-SCREW-BUCKLING"].value == "56 kN"
    # 28 kN * (5 mm / (2 pi 12)) / 0.9 = 2.063 N*m, / 0.1 N*m/A = 20.63 A
    assert reqs["A-CMP-PE-CURRENT"].value == "20.63 A"
    assert reqs["A-CMP-PE-VOLTAGE"].value == "270 V"
    assert set(reqs) == {"A-CMP-SCREW-SPEED", "A-CMP-SCREW-BUCKLING", "A-CMP-PE-VOLTAGE", "A-CMP-PE-CURRENT"}
    assert not _section(doc).tables  # nothing stated, nothing compared
    assert all(r.verification == "analysis" and " shall " in r.text for r in reqs.values())


def test_stated_components_are_compared_with_their_margins(tmp_path):
    doc = _doc(tmp_path, BASE + STATED)
    section = _section(doc)
    (table,) = section.tables
    assert table.informative
    rows = {row[0]: row for row in table.rows}
    # Johnson (slenderness 0.3 / 0.005 = 60 under sqrt(2 pi^2 206e9 / 800e6) = 71.3):
    # pi 0.02^2 / 4 (800e6 - (800e6 * 60 / (2 pi))^2 / 206e9) = 3.1416e-4 * 516.7e6 = 162.3 kN
    assert rows["A-CMP-SCREW-BUCKLING"][2].startswith("162.3 kN") and rows["A-CMP-SCREW-BUCKLING"][4] == "Johnson"
    # 162.3 / 56 - 1 = 189.9 %
    assert rows["A-CMP-SCREW-BUCKLING"][3] == "189.9 %"
    # 28 kN / 864 mm^2 = 32.41 MPa, + 0.1 * 28 kN * 15 mm = 42 N*m over 10 980 mm^3 = 3.825 MPa -> 36.23 MPa;
    # times 1.5: 54.35 MPa
    assert rows["A-CMP-HOUSING-STRESS"][1] == "54.35 MPa"
    # 42 N*m over 45 deg (0.7854 rad) = 32.99 J into 80 J/K: 0.4123 K against 163 - 70 = 93 K
    assert rows["A-CMP-ROD-END-HEAT"][1] == "0.4123 K"
    # 270 V + 20 % = 324 V against 600 V: 85.19 %
    assert rows["A-CMP-PE-VOLTAGE"][3] == "85.19 %"
    # 840 rpm * 12 = 10 080 rpm, 4 pole pairs: 672 Hz, 10 times: 6 720 Hz
    assert rows["A-CMP-PE-FREQUENCY"][1] == "6\u2009720 Hz"
    # the screw speed's row compares what its shall states: the critical speed asked, 840 rpm (70 mm/s over
    # 5 mm) / 80 % = 1 050 rpm, with the stated screw's, 3.9266^2 / 0.3^2 m^2 (0.02 m / 4) sqrt(206 GPa /
    # 7 850 kg/m^3) = 4 388 rad/s = 41 900 rpm (fixed-pinned whirling), not 80 % of either
    assert rows["A-CMP-SCREW-SPEED"][1] == "1\u2009050 rpm" and rows["A-CMP-SCREW-SPEED"][2].startswith(
        "41\u2009900 rpm"
    )
    by_id = {r.id: r for r in section.requirements}
    assert (
        by_id["A-CMP-SCREW-SPEED"].value == "1\u2009050 rpm"
        and "41\u2009900 rpm" in by_id["A-CMP-SCREW-SPEED"].rationale
    )
    assert "Johnson" in by_id["A-CMP-SCREW-BUCKLING"].rationale
    assert "margin" in by_id["A-CMP-SCREW-SPEED"].rationale


def test_the_formulas_sources_are_applicable_documents(tmp_path):
    doc = _doc(tmp_path, BASE + STATED)
    applicable = next(s for s in doc.sections if s.number == "2")
    listed = {row[1] for row in applicable.tables[0].rows}
    assert citations.ISO_12240_1.reference in listed  # the rod end's friction moment
    assert citations.ISO_3408_5.reference in listed  # the screws' catalogue form


@pytest.mark.parametrize("section", ["screw", "rod_end", "housing"])
def test_a_rotary_actuator_refuses_the_linear_sections(tmp_path, section):
    from emaspec.runner import CheckOptions, check_file

    body = {
        "screw": "{root_diameter: 20 mm, free_length: 300 mm, end_fixity: fixed-pinned}",
        "rod_end": "{ball_diameter: 30 mm, friction_coefficient: 0.1}",
        "housing": "{section_area: 864 mm^2}",
    }[section]
    path = tmp_path / "r.yaml"
    path.write_text(f"emaspec: 1\nactuator: {{id: R, name: Rudder, motion: rotary}}\n{section}: {body}\n")
    report = check_file(path, CheckOptions(use_config=False))
    assert [(f.code, f.line) for f in report.findings if f.code == "EMA-CMP-009"] == [("EMA-CMP-009", 3)]


def test_coil_transient_by_hand(tmp_path):
    from emaspec.analyses.components import analyse_components
    from emaspec.checks.loading import load_spec

    # 28 kN driven through 5 mm / 12 at 90 %: 2.063 N*m, 20.63 A, 0.5 ohm: 212.8 W; one body of 900 s for
    # 600 s: 1 - exp(-2/3) = 0.48658; 2.5 K/W * 212.8 W * 0.48658 = 258.9 K (tolerance: 4 digits of the hand
    # figures); the class F limit 145 degC leaves 75 K from 70 degC
    path = tmp_path / "c.yaml"
    path.write_text(
        BASE.replace(
            "motor: {torque_constant: 0.1 N*m/A, max_voltage: 270 V}",
            "motor: {torque_constant: 0.1 N*m/A, winding_resistance: 0.5 ohm, insulation_class: F}",
        )
        + "thermal: {model: one_body, time_constant: 15 min, ambient_temperature: 70 degC, resistance: 2.5 K/W,\n"
        "          transient_duration: 10 min}\n"
    )
    d = analyse_components(load_spec(path).spec).get("coil_transient")
    assert d.demand == pytest.approx(258.9, rel=2e-4)
    assert d.capacity == pytest.approx(75.0)


def test_aileron_thermal_cycling_from_the_junction_history():
    # specs/aileron.yaml states its module (1 V + 10 mOhm, 2 mJ at 50 A and 16 kHz, three Foster cells):
    # the reduction streams its flight through it, 20 000 times over the life. Reference: this
    # implementation's figures (the physics is hand-checked on the square wave of
    # tests/physics/test_power_junction.py); what holds by construction: a finite, positive damage, the
    # largest class's mean between the coolant (70 degC) and the hottest junction, and 20 000 flights'
    # ground-air-ground cycles (each flight starts at rest) in the largest class
    from pathlib import Path

    from emaspec.render import build

    _, doc = build(Path(__file__).parents[2] / "specs" / "aileron.yaml", figures=False)
    section = _section(doc)
    req = next(r for r in section.requirements if r.id.endswith("PE-CYCLING"))
    assert "shall withstand 20\u2009000 junction cycles of dT_j = 15 K at T_j,mean = 77.5 °C" in req.text
    # 4 digits as the document shows them; the mission filtered at the document's 70 mm/s and 615.3 mm/s^2
    # (0.0001466 when it was filtered with the least pair, 18.68 mm/s and 129 mm/s^2)
    assert "the Miner damage is 0.0001468" in req.rationale
    table = next(t for t in section.tables if t.title.startswith("Junction-temperature cycles"))
    assert table.rows[0][:3] == ("15 K", "77.5 °C", "20\u2009000")
    assert 3 <= len(table.rows) <= 12
