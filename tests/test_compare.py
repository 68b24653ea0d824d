"""emaspec compare: a requirements diff by identifier, with the direction of each change."""

from __future__ import annotations

import json
import re
import shutil

from tests.conftest import SPECS


def _spec(tmp_path, name: str, text: str):
    path = tmp_path / name
    path.write_text(text)
    return path


def _changes(cli, a, b, *extra):
    run = cli("compare", str(a), str(b), "--no-reduce", "-f", "json", *extra)
    assert run.code in (0, 1), run.err
    return {c["id"]: c for c in json.loads(run.out)["changes"]}, run


def _rendered_requirements(cli, tmp_path, spec) -> dict[str, str]:
    """{id: value as stated} of the document ``emaspec render`` writes for ``spec`` (its JSON)."""
    out = tmp_path / "rendered" / f"{spec.stem}.json"
    run = cli("render", str(spec), "-o", str(out))
    assert run.code == 0, run.err
    found = {}

    def walk(node):
        if isinstance(node, dict):
            if "requirements" in node:
                found.update({r["id"]: r["value"] or r["text"] for r in node["requirements"]})
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for value in node:
                walk(value)

    walk(json.loads(out.read_text()))
    return found


def test_a_shorter_response_time_is_more_severe(cli, tmp_path):
    b = _spec(
        tmp_path, "b.yaml", (SPECS / "tvc.yaml").read_text().replace("response_time: 0.12 s", "response_time: 0.10 s")
    )
    changes, _ = _changes(cli, SPECS / "tvc.yaml", b)
    c = changes["TVC-01-STEP-1-TIME"]
    assert (c["kind"], c["a"], c["b"], c["severity"]) == ("changed", "0.12 s", "0.1 s", "more severe")
    # what derives from it changes too. The paper's bound (eq 10: 4 * 0.5 deg / (0.1 s)^2 = 200 deg/s^2,
    # above the harmonic table's 193.4) is the model's figure, informative; the speed and acceleration
    # requirements are each document's verified least pair (emaspec.report.limits), as render states them
    assert not changes["model.max_acceleration"]["normative"] and "model.natural_frequency" not in changes
    model = changes["model.max_acceleration"]
    assert (model["a"], model["b"]) == ("193.4 deg/s²", "200 deg/s²")
    stated_a, stated_b = (
        _rendered_requirements(cli, tmp_path / "a", SPECS / "tvc.yaml"),
        _rendered_requirements(cli, tmp_path / "b", b),
    )
    for key in ("TVC-01-LIM-ACT-MAX-SPEED", "TVC-01-LIM-ACT-MAX-ACCELERATION"):
        assert (changes[key]["a"], changes[key]["b"]) == (stated_a[key], stated_b[key])
    # TVC's document states 189.1 deg/s^2, the verified pair rounded up (the paper's 193.4 is informative):
    # compare says the same
    assert changes["TVC-01-LIM-ACT-MAX-ACCELERATION"]["a"] == "189.1 deg/s²"
    # the least pair slides along the boundary TVC-01-STEP-4-TIME draws (the pass region is not
    # monotone): a faster least speed, a lower least acceleration, each judged on its own
    assert changes["TVC-01-LIM-ACT-MAX-SPEED"]["severity"] == "more severe"
    assert cli("compare", str(SPECS / "tvc.yaml"), str(b), "--no-reduce", "--fail-if-more-severe").code == 1
    same = cli("compare", str(SPECS / "tvc.yaml"), str(SPECS / "tvc.yaml"), "--no-reduce", "--fail-if-more-severe")
    assert same.code == 0 and "0 requirements differ (none)" in same.out


def test_compare_compares_what_the_rendered_document_states(cli, tmp_path):
    # issue 20 items 1-2: the normative speed and acceleration come from the time-domain verification;
    # compare once compiled its documents unverified (TVC's acceleration 193.4 deg/s^2 against the
    # document's 189). Now it compiles the document render writes: for each shipped spec, the very
    # JSON render writes (byte for byte), and every requirement's stated value
    from emaspec.compare import compile_spec
    from emaspec.report.render import document_json

    for name in ("tvc.yaml", "aileron.yaml"):
        spec = SPECS / name
        compiled = compile_spec(spec)
        stated = _rendered_requirements(cli, tmp_path / spec.stem, spec)
        assert {r.id: r.value or r.text for r in compiled.document.requirements()} == stated
        rendered = (tmp_path / spec.stem / "rendered" / f"{spec.stem}.json").read_text()
        assert document_json(compiled.document) == rendered


def test_life_limits_and_motor_changes_are_reported_in_the_specs_units(cli, tmp_path):
    shutil.copytree(SPECS, tmp_path / "specs")
    a = tmp_path / "specs" / "aileron.yaml"
    text = a.read_text()
    # a longer life, and the mission counted over it (EMA-LIFE-001 holds the two together)
    text = text.replace("life_flights: 20000", "life_flights: 25000").replace("count: 20000", "count: 25000")
    text = text.replace(
        "max_speed: {value: 70 mm/s, id: AIL-01-SPEED}", "max_speed: {value: 65 mm/s, id: AIL-01-SPEED}"
    )
    text = text.replace("torque_constant: 0.1 N*m/A", "torque_constant: 0.12 N*m/A")
    b = _spec(tmp_path / "specs", "aileron-v2.yaml", text)
    changes, run = _changes(cli, a, b, "--fail-if-more-severe")
    assert (
        changes["AIL-01-LIFE-FLIGHTS"]["a"] == "20\u2009000 flights"
        and changes["AIL-01-LIFE-FLIGHTS"]["b"] == "25\u2009000 flights"
    )
    assert changes["AIL-01-LIFE-FLIGHTS"]["severity"] == "more severe"
    assert (changes["AIL-01-SPEED"]["a"], changes["AIL-01-SPEED"]["b"]) == ("70 mm/s", "65 mm/s")
    assert changes["AIL-01-SPEED"]["severity"] == "less severe"
    motor = changes["motor.torque_constant"]
    assert (motor["a"], motor["b"], motor["normative"], motor["severity"]) == ("0.1 N*m/A", "0.12 N*m/A", False, None)
    # --fail-if-more-severe names what is more severe, and only that
    assert run.code == 1 and "AIL-01-LIFE-FLIGHTS" in run.err and "AIL-01-SPEED" not in run.err


def test_a_linear_and_a_rotary_actuator_are_not_comparable(cli, tmp_path):
    rotary = (SPECS / "tvc.yaml").read_text()
    # the same tables for a linear actuator: positions in mm (phases stay angles)
    linear = rotary.replace("motion: rotary", "motion: linear").replace("amplitude: 0.1 deg", "amplitude: 0.1 mm")
    linear = re.sub(r"(from|to): ([\d.]+) deg", r"\1: \2 mm", linear)
    b = _spec(tmp_path, "linear.yaml", linear)
    changes, _ = _changes(cli, SPECS / "tvc.yaml", b)
    speed = changes["TVC-01-LIM-ACT-MAX-SPEED"]
    assert speed["kind"] == "not comparable" and "rad/s against m/s" in speed["quantity"]
    assert speed["severity"] == "not comparable"  # never a ratio or a direction across dimensions
    # and a gate cannot pass what it could not judge: --fail-if-more-severe fails closed
    run = cli("compare", str(SPECS / "tvc.yaml"), str(b), "--no-reduce", "--fail-if-more-severe")
    assert run.code == 1 and "not comparable in" in run.err and "TVC-01-LIM-ACT-MAX-SPEED" in run.err


def test_markdown_is_a_table_for_a_pull_request(cli, tmp_path):
    b = _spec(tmp_path, "b.yaml", (SPECS / "tvc.yaml").read_text().replace("overshoot: 13 %", "overshoot: 10 %"))
    run = cli("compare", str(SPECS / "tvc.yaml"), str(b), "--no-reduce", "-f", "markdown")
    assert run.code == 0
    assert "| requirement | change | quantity | A | B | severity |" in run.out
    assert re.search(r"\| TVC-01-STEP-1-OVERSHOOT \| changed \| .* \| 13 % \| 10 % \| \*\*more severe\*\* \|", run.out)


# ---- issue 19, item 4: compare cannot be blinded by an identifier ---------------------------


def test_an_explicit_id_that_shadows_a_derived_one_is_refused_not_paired(cli, tmp_path):
    # the reproducer: id STEP-2 on the third step is the second step's TVC-01-STEP-2 without its
    # prefix; paired on the shortened identifier, step 1's tightened overshoot disappeared, exit 0
    text = (SPECS / "tvc.yaml").read_text()
    text = text.replace("- {from: 1 deg, to: 4.5 deg,", "- {id: STEP-2, from: 1 deg, to: 4.5 deg,")
    b = _spec(tmp_path, "b.yaml", text.replace("overshoot: 13 %", "overshoot: 5 %"))
    run = cli("compare", str(SPECS / "tvc.yaml"), str(b), "--no-reduce", "--fail-if-more-severe")
    assert run.code == 1
    assert "EMA-SPEC-017" in run.out and "b.yaml:27:" in run.out and '"TVC-01-STEP-2-TIME"' in run.out
    assert f"{b}: cannot be compared: 1 error" in run.err
    assert cli("check", "--no-config", str(b)).code == 1


def test_pairing_is_on_the_full_identifier(cli, tmp_path):
    # a given id without the prefix is its own requirement: B's STEP-1-TIME is not A's TVC-01-STEP-1-TIME
    text = (SPECS / "tvc.yaml").read_text()
    text = text.replace("- {from: 0 deg, to: 0.5 deg,", "- {id: STEP-1, from: 0 deg, to: 0.5 deg,")
    b = _spec(tmp_path, "b.yaml", text.replace("overshoot: 13 %", "overshoot: 5 %"))
    changes, run = _changes(cli, SPECS / "tvc.yaml", b, "--fail-if-more-severe")
    assert changes["TVC-01-STEP-1-OVERSHOOT"]["kind"] == "removed"
    assert changes["TVC-01-STEP-1-OVERSHOOT"]["severity"] == "less severe"
    assert (changes["STEP-1-OVERSHOOT"]["kind"], changes["STEP-1-OVERSHOOT"]["b"]) == ("added", "5 %")
    assert run.code == 1 and "STEP-1-OVERSHOOT" in run.err  # an added requirement is more severe


def test_a_renamed_actuator_is_reported_and_its_derived_ids_paired_across_the_prefix(cli, tmp_path):
    text = (SPECS / "tvc.yaml").read_text().replace("id: TVC-01", "id: TVC-02")
    assert "TVC-02" in text
    b = _spec(tmp_path, "b.yaml", text.replace("overshoot: 13 %", "overshoot: 10 %"))
    changes, run = _changes(cli, SPECS / "tvc.yaml", b, "--fail-if-more-severe")
    renamed = changes["actuator.id"]
    assert (renamed["kind"], renamed["a"], renamed["b"], renamed["normative"]) == ("renamed", "TVC-01", "TVC-02", False)
    over = changes["TVC-02-STEP-1-OVERSHOOT"]
    assert (over["kind"], over["a"], over["b"], over["severity"]) == ("changed", "13 %", "10 %", "more severe")
    assert "(was TVC-01-STEP-1-OVERSHOOT)" in over["quantity"]
    assert not [c for c in changes.values() if c["kind"] in ("added", "removed", "ambiguous")]
    assert run.code == 1 and "TVC-02-STEP-1-OVERSHOOT" in run.err
    assert json.loads(run.out)["summary"].startswith("actuator renamed TVC-01 -> TVC-02; 1 requirement differ")


def test_a_spec_that_did_not_load_is_never_0_errors(cli, tmp_path):
    # a pyproject's ignore names its load errors, which cannot be ignored (EMA-SPEC-001 stops the
    # load): compare shows them, located, says it cannot compare, exit 1
    folder = tmp_path / "pr"
    folder.mkdir()
    (folder / "pyproject.toml").write_text('[tool.emaspec]\nignore = ["EMA-SPEC"]\n')
    bad = _spec(folder, "bad.yaml", "emaspec: 1\nactuator: {id: A, name: x, motion: linear\n")
    good = shutil.copy(SPECS / "tvc.yaml", folder / "tvc.yaml")
    for a, b in ((good, bad), (bad, good), (bad, bad)):
        run = cli("compare", str(a), str(b), "--no-reduce", "--fail-if-more-severe")
        assert run.code == 1, run.out + run.err
        assert "0 errors" not in run.out + run.err and "Traceback" not in run.out + run.err
        assert "bad.yaml:3:1: [error] EMA-SPEC-001" in run.out and "cannot be ignored" in run.out
        assert f"emaspec: {bad}: cannot be compared: 1 error (above)" in run.err
    # without the configuration too; and no diff is written
    out = tmp_path / "diff.md"
    run = cli("compare", str(good), str(bad), "--no-reduce", "--no-config", "-f", "markdown", "-o", str(out))
    assert run.code == 1 and "bad.yaml:3:1: [error] EMA-SPEC-001" in run.out and not out.exists()


def test_a_removed_requirement_is_a_loosening(cli, tmp_path):
    text = (SPECS / "tvc.yaml").read_text()
    b = _spec(
        tmp_path,
        "b.yaml",
        text.replace("    - {from: 0 deg, to: 5.5 deg, response_time: 0.571 s, overshoot: 5 %}\n", ""),
    )
    changes, run = _changes(cli, SPECS / "tvc.yaml", b, "--fail-if-more-severe")
    for key in ("TVC-01-STEP-4-TIME", "TVC-01-STEP-4-OVERSHOOT"):
        assert (changes[key]["kind"], changes[key]["severity"]) == ("removed", "less severe")
    assert "TVC-01-STEP-4" not in run.err


# ---- the pairing itself, on documents made by hand -------------------------------------------


def _doc(actuator: str, *reqs):
    from types import SimpleNamespace

    from emaspec.report.model import Requirement

    made = [
        Requirement(
            id=i,
            text=f"{i} shall",
            value=f"{v} s",
            unit="s",
            bound="at most",
            rationale="",
            verification="test",
            source="x",
            line=1,
            derivation="stated",
            quantity="response time",
            si=v,
            si_unit="s",
            severity=-1,
        )
        for i, v in reqs
    ]
    return SimpleNamespace(actuator_id=actuator, requirements=lambda: made)


def test_an_identifier_twice_in_one_document_is_ambiguous_and_fails():
    from emaspec.compare import more_severe, requirement_changes

    # A holds X twice (its check would refuse it; compare does not pick one and hide the other)
    changes = requirement_changes(_doc("P", ("X", 0.2), ("X", 0.1)), _doc("P", ("X", 0.1)))
    (c,) = changes
    assert (c.kind, c.severity) == ("ambiguous", "ambiguous") and more_severe(changes) == [c]
    changes = requirement_changes(_doc("P", ("X", 0.2)), _doc("P", ("X", 0.3), ("X", 0.1)))
    assert [c.kind for c in changes] == ["ambiguous", "ambiguous"] and len(more_severe(changes)) == 2


def test_an_identifier_that_pairs_as_written_and_across_the_prefix_is_ambiguous():
    from emaspec.compare import more_severe, requirement_changes

    # renamed P1 -> P2: B's P2-T pairs with A's P2-T as written and with A's P1-T across the prefix
    changes = requirement_changes(_doc("P1", ("P1-T", 0.2), ("P2-T", 0.5)), _doc("P2", ("P2-T", 0.1)))
    kinds = {c.key: c for c in changes}
    assert kinds["P2-T"].kind == "ambiguous" and "could pair with P2-T, P1-T of A" in kinds["P2-T"].what
    assert kinds["actuator.id"].kind == "renamed" and more_severe(changes) == [kinds["P2-T"]]


def test_a_range_wider_at_one_end_is_more_severe():
    from types import SimpleNamespace

    from emaspec.compare import _direction

    def req(lo, hi):
        return SimpleNamespace(si_unit="m", text=f"{lo} {hi}", si=(lo, hi), severity=1)

    assert _direction(req(-1, 1), req(-0.5, 2)) == ("changed", "more severe")  # narrower below, wider above
    assert _direction(req(-1, 1), req(-0.5, 0.5)) == ("changed", "less severe")
    assert _direction(req(-1, 1), req(-2, 2)) == ("changed", "more severe")


def test_a_pairing_across_a_renamed_prefix_that_is_ambiguous_fails(cli, tmp_path):
    # A names its second step TVC-02-STEP-1; B renames the actuator TVC-02: B's derived
    # TVC-02-STEP-1-TIME is A's second step as written and A's first across the prefix
    text = (SPECS / "tvc.yaml").read_text()
    a = _spec(
        tmp_path,
        "a.yaml",
        text.replace("- {from: 0 deg, to: 1.0 deg,", "- {id: TVC-02-STEP-1, from: 0 deg, to: 1.0 deg,"),
    )
    b = _spec(tmp_path, "b.yaml", text.replace("id: TVC-01", "id: TVC-02"))
    assert cli("check", "--no-config", str(a)).code == 0
    changes, run = _changes(cli, a, b, "--fail-if-more-severe")
    for key in ("TVC-02-STEP-1-TIME", "TVC-02-STEP-1-OVERSHOOT"):
        assert (changes[key]["kind"], changes[key]["severity"]) == ("ambiguous", "ambiguous")
    assert "could pair with TVC-02-STEP-1-TIME, TVC-01-STEP-1-TIME of A" in changes["TVC-02-STEP-1-TIME"]["quantity"]
    assert run.code == 1 and "ambiguous in" in run.err and "TVC-02-STEP-1-TIME" in run.err
