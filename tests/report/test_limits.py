"""The speed and acceleration the document makes normative agree with its own time-domain verification.

Issue 20, items 1 and 2. The reference is emaspec's own saturated model (paper fig 7), run
again here by emaspec.analyses.simulated.Simulator at the values the document states (its
requirements' SI values), apart from the document builder; a pass is strict
(``Check.strict``: no tolerance of the simulation, an exact linear check keeps 1e-9 of
rounding), so no tolerance is added here either.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from emaspec import load_spec_text
from emaspec.analyses.dynamics import analyse_dynamics
from emaspec.analyses.simulated import Simulator
from emaspec.render import build
from emaspec.report import limits
from emaspec.runner import CheckOptions, check_file
from tests.conftest import SPECS

DEG = math.pi / 180

# one step: fast to verify (a few seconds); its stated 2 mm/s cannot make 1 mm in 0.2 s
SMALL = """\
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
document: {requirements: REQUIREMENTS}
limits:
  actuator: {max_speed: 2 mm/s, max_acceleration: 1 m/s^2}
dynamics:
  steps:
    - {from: 0 mm, to: 1 mm, response_time: 0.2 s, overshoot: 5 %}
"""


def _doc(path: Path):
    report, doc = build(path, figures=False)
    assert doc is not None, report.findings
    return report.loaded.spec, doc


@pytest.fixture(scope="module")
def shipped():
    return {name: _doc(SPECS / f"{name}.yaml") for name in ("tvc", "aileron")}


def _normative(doc, frame: str) -> dict[str, float]:
    """The normative speed and acceleration of one frame, SI, by requirement quantity."""
    place = "hinge" if frame == "hinge" else "actuator output"
    by = {r.quantity: r.si for r in doc.requirements()}
    return {k: by[f"{k} at the {place}"] for k in ("speed", "acceleration") if f"{k} at the {place}" in by}


def test_no_normative_value_fails_its_own_verification(shipped):
    # done when (issue 20): both shipped specs render with no normative value their own verification
    # fails; the verification re-run at every normative speed/acceleration pair the document states
    for name, (spec, doc) in shipped.items():
        dynamics = analyse_dynamics(spec)
        at = spec.dynamics.at
        pair = _normative(doc, at)
        assert set(pair) == {"speed", "acceleration"}, name
        checks = Simulator(spec, dynamics).checks(pair["speed"], pair["acceleration"])
        missed = [(c.path, c.simulated, c.limit) for c in checks if not c.strict]
        assert checks and not missed, missed
        # one shall per quantity across frames: the other frame states no speed or acceleration of its own
        assert _normative(doc, "hinge" if at == "actuator" else "actuator") == {}, name


def _as_shown(value: str) -> float:
    """A displayed speed or acceleration ("9.609 deg/s", "1\u2009050 mm/s²") back in SI."""
    number, unit = value.replace("\u2009", "").split(" ", 1)
    return float(number) * {"deg/s": DEG, "deg/s²": DEG, "mm/s": 1e-3, "mm/s²": 1e-3}[unit]


def test_the_values_as_shown_meet_the_verification_too(shipped):
    # a supplier builds to the value the shall prints, four significant digits: it is rounded up, never
    # down, and the verification is re-run at it. TVC's pair once printed 9.608 deg/s and 189 deg/s^2
    # (9.608487 and 189.04 rounded down): there the saturated model misses TVC-01-STEP-4-TIME (0.5710222 s
    # against 0.571 s, emaspec.analyses.simulated, strict)
    spec, _ = shipped["tvc"]
    missed = Simulator(spec, analyse_dynamics(spec)).checks(9.608 * DEG, 189 * DEG)
    assert [c.path for c in missed if not c.strict] == ["dynamics.steps[3].response_time"]
    for name, (spec, doc) in shipped.items():
        place = "hinge" if spec.dynamics.at == "hinge" else "actuator output"
        by = {r.quantity: r for r in doc.requirements()}
        speed, accel = by[f"speed at the {place}"], by[f"acceleration at the {place}"]
        shown = _as_shown(speed.value), _as_shown(accel.value)
        assert shown == pytest.approx((speed.si, accel.si), rel=1e-12), name  # the SI value is the one shown
        assert shown[0] >= speed.si * (1 - 1e-12) and shown[1] >= accel.si * (1 - 1e-12)
        checks = Simulator(spec, analyse_dynamics(spec)).checks(*shown)
        assert checks and all(c.strict for c in checks), [
            (c.path, c.simulated, c.limit) for c in checks if not c.strict
        ]


def test_tvc_states_the_verified_pair_not_the_papers_bounds(shipped):
    # the paper's bounds (13.33 deg/s, 193.4 deg/s^2: paper 4.1.2, eq 8-11) miss TVC-01-STEP-2 in the
    # saturated model (0.191 s against 0.15 s, issue 20): informative, never normative
    spec, doc = shipped["tvc"]
    pair = _normative(doc, "actuator")
    assert pair["speed"] / DEG < 13.33 and pair["acceleration"] / DEG < 193.4
    at_paper = Simulator(spec, analyse_dynamics(spec)).checks(13.33 * DEG, 193.4 * DEG)
    assert not all(c.strict for c in at_paper)
    speed = [c for c in doc.candidates() if c.requirement == "TVC-01-LIM-ACT-MAX-SPEED"]
    paper = next(c for c in speed if c.value == "13.33 deg/s")
    assert not paper.governs and paper.informative and "TVC-01-STEP-2-TIME" in paper.derivation
    # the verified least speed (9.608487 deg/s), rounded up to the four digits the document shows (9.609)
    governs = next(c for c in speed if c.governs)
    assert governs.source == limits.RAISED and governs.value == "9.609 deg/s" and "9.608487 deg/s" in governs.derivation
    # every dynamic requirement's margin there is printed, in an informative table
    table = next(t for s in doc.all_sections() for t in s.tables if t.title == limits.MARGINS_TITLE)
    assert table.informative and len(table.rows) == 20  # 4 steps x 2 + 4 bands x 3 bounds


def test_aileron_acceleration_names_its_true_source(shipped):
    # the mission was filtered with the document's normative limits, so its acceleration extreme is
    # bounded by them: informative, not the source; the stated 80 mm/s^2 is raised, and the section says so
    _, doc = shipped["aileron"]
    accel = [c for c in doc.candidates() if c.requirement == "AIL-01-LIM-ACT-MAX-ACCELERATION"]
    mission = next(c for c in accel if c.source == "mission.profiles")
    assert not mission.governs and mission.informative
    assert "bounded by the filter's limits, not an independent source" in mission.derivation
    governs = next(c for c in accel if c.governs)
    assert governs.source in (limits.VERIFIED, limits.RAISED)
    section = next(s for s in doc.all_sections() if s.title == "Transient limits")
    raised = [p for p in section.paragraphs if "limits.actuator.max_acceleration of 80 mm/s² is raised" in str(p)]
    assert raised and governs.value in raised[0]
    assert any("supplier's own speed and acceleration limits" in str(p) for p in section.paragraphs)


def test_one_shall_across_frames(shipped):
    # the annex covers the hinge's speed, acceleration and load by the actuator's (through the
    # kinematics): no second shall, the hinge's value named in the actuator's requirement
    _, doc = shipped["aileron"]
    reqs = {r.id: r for r in doc.requirements()}
    for key in ("MAX-SPEED", "MAX-ACCELERATION", "MAX-LOAD"):
        assert f"AIL-01-LIM-HINGE-{key}" not in reqs
    assert "which covers 45 deg/s at the hinge" in reqs["AIL-01-SPEED"].text
    hinge = next(c for c in doc.candidates() if c.id == "AIL-01-LIM-HINGE-MAX-SPEED.limits.hinge.max_speed")
    assert hinge.requirement == "AIL-01-SPEED" and not hinge.governs
    # and no candidate, no relation, names the covered requirement's identifier as if it were one
    annex = next(t for s in doc.all_sections() for t in s.tables if t.title == "Candidates of the transient limits")
    assert not any("AIL-01-LIM-HINGE-MAX" in str(cell) for row in annex.rows for cell in row)
    assert not any(x.startswith("AIL-01-LIM-HINGE-MAX") for r in doc.requirements() for x in r.derived_from)
    # the travel is not one quantity across frames (the annex derives the stroke from the hinge range)
    assert "AIL-01-LIM-HINGE-TRAVEL" in reqs and "AIL-01-LIM-ACT-TRAVEL" in reqs


def test_one_shall_the_other_way_round():
    # where the hinge's limit through the kinematics governs the actuator's, the hinge's requirement
    # is the one shall, naming the actuator's value; the actuator's is informative
    spec = load_spec_text((SPECS / "aileron.yaml").read_text()).spec

    class _B:
        def __init__(self) -> None:
            self.spec = spec

        def cite_text(self, source: str) -> str:
            return source

    stated = limits._Cand(45 * DEG, "limits.hinge.max_speed", "stated", True)
    through = limits._Cand(0.09, "limits.hinge.max_speed", "V = lam beta_dot", False)
    hinge = limits._Built("hinge", "max_speed", [stated], stated)
    actuator = limits._Built("actuator", "max_speed", [through], through)
    limits._one_shall(_B(), {("hinge", "max_speed"): hinge, ("actuator", "max_speed"): actuator}, "max_speed")
    assert actuator.merged_into == "AIL-01-LIM-HINGE-MAX-SPEED" and not hinge.merged_into
    assert hinge.covers.startswith("90 mm/s at the actuator output")


@pytest.mark.parametrize("option", ["least-pair", "pass-region"])
def test_requirements_option(tmp_path, option):
    # document.requirements: least-pair (the default) states the pair; pass-region adds the region
    # as a joint requirement with its table, whose first row is the least pair
    path = tmp_path / "small.yaml"
    path.write_text(SMALL.replace("REQUIREMENTS", option))
    spec, doc = _doc(path)
    region = [r for r in doc.requirements() if r.id == "A-LIM-ACT-MAX-SPEED-REGION"]
    tables = [t for s in doc.all_sections() for t in s.tables if t.title == limits.REGION_TITLE]
    if option == "least-pair":
        assert not region and not tables
        return
    assert region and limits.REGION_TITLE in region[0].text and not tables[0].informative
    pair = _normative(doc, "actuator")
    first = tables[0].rows[0]
    assert first[0] == f"{pair['speed'] * 1e3:.4g} mm/s" and first[1].startswith("at least")
    # every row's least acceleration passes strictly at its speed (the table's own claim), re-simulated;
    # 1e-3 above the printed value: its 4 significant digits round by up to 5e-4
    sim = Simulator(spec, analyse_dynamics(spec))
    for speed, ranges in tables[0].rows:
        least = float(ranges.split("at least ")[-1].split(" ")[0].replace("\u2009", "")) * 1e-3
        assert all(c.strict for c in sim.checks(float(speed.split(" ")[0]) * 1e-3, least * (1 + 1e-3)))


def test_requirements_option_is_checked(tmp_path):
    # a value the option does not take: a located error naming the ones it does
    path = tmp_path / "bad.yaml"
    path.write_text(SMALL.replace("REQUIREMENTS", "region"))
    findings = check_file(path, CheckOptions(use_config=False)).findings
    bad = [f for f in findings if f.level == "error"]
    assert bad and bad[0].line == 3 and "least-pair" in bad[0].message and "pass-region" in bad[0].message


def test_stated_limits_raised_is_a_warning_naming_both_values(tmp_path):
    # EMA-DYN-008: the stated 2 mm/s and 1 m/s^2 miss the step; the document raises the speed
    path = tmp_path / "small.yaml"
    path.write_text(SMALL.replace("REQUIREMENTS", "least-pair"))
    found = [f for f in check_file(path, CheckOptions(use_config=False, deep=True)).findings if f.code == "EMA-DYN-008"]
    assert len(found) == 1 and found[0].level == "warning"
    message = found[0].message
    assert "(2 mm/s and 1 m/s^2)" in message and "the document and the mission filter raise them to" in message


def test_the_warning_quotes_the_documents_values(shipped):
    # EMA-DYN-008 says what the document states instead: the same values, rounded up to the digits shown
    # and verified there (emaspec.analyses.verification.shown_pair), not the unrounded raised pair (the
    # aileron's warning said 0.6152 m/s^2 where its shall says 615.3 mm/s^2)
    findings = check_file(SPECS / "aileron.yaml", CheckOptions(use_config=False, deep=True)).findings
    message = next(f.message for f in findings if f.code == "EMA-DYN-008")
    raised = message.split("raise them to ", 1)[1].split(" (", 1)[0]
    speed, accel = (_as_shown(v) for v in _milli(raised))
    pair = _normative(shipped["aileron"][1], "actuator")
    assert (speed, accel) == pytest.approx((pair["speed"], pair["acceleration"]), rel=1e-12), (message, pair)


def _milli(pair: str) -> tuple[str, str]:
    """ "2.6 mm/s and 1.5 m/s^2" as ("2.6 mm/s", "1500 mm/s²"): the display units _as_shown reads."""
    out = []
    for value in pair.split(" and "):
        number, unit = value.split(" ", 1)
        scale = {"mm/s": 1.0, "m/s": 1e3, "mm/s^2": 1.0, "m/s^2": 1e3}[unit]
        out.append(f"{float(number) * scale!r} {'mm/s' if unit in ('mm/s', 'm/s') else 'mm/s²'}")
    return out[0], out[1]


def test_the_filter_the_model_and_the_document_carry_one_pair(shipped):
    # one normative value per quantity: the pair the mission is filtered with where the stated limits
    # miss (emaspec.analyses.verification.document_limits, which export's FMU carries too) is the pair the
    # document's shalls state, to the bit (both are the rounded-up values the verification re-ran)
    from emaspec.analyses.verification import document_limits, verify_dynamics

    for name, (spec, doc) in shipped.items():
        dynamics = analyse_dynamics(spec)
        speed, accel, _ = document_limits(spec, dynamics, verify_dynamics(spec, dynamics))
        pair = _normative(doc, spec.dynamics.at)
        assert (speed, accel) == (pair["speed"], pair["acceleration"]), name
