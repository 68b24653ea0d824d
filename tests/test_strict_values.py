"""Counts, the format version and dates are read strictly, each refusal located (issue 19).

pydantic's lax mode took ``emaspec: true`` as version 1, ``count: true`` as 1, ``2**63``
flights (the README bounds every value at 1e15), ``"20000"`` as a number and ``date: 0`` as
1970-01-01. Each case here is the starter spec with one value changed; the finding must be
at that value's line and column, with its code.
"""

from __future__ import annotations

import pytest

from emaspec.spec.load import parse_spec_text
from emaspec.spec.model import MAX_COUNT
from emaspec.spec.starter import starter_text

BASE = starter_text("Strict")
LINES = BASE.splitlines()


def _line_of(text: str) -> int:
    return next(i for i, line in enumerate(LINES, 1) if text in line)


def _with(old: str, new: str) -> tuple[str, int, int]:
    """The starter with ``old`` replaced by ``new`` on its line, and where ``new``'s value starts."""
    line = _line_of(old)
    column = LINES[line - 1].index(old) + old.index(":") + 3
    return BASE.replace(old, new, 1), line, column


LIFE = "life_flights: 20000"


@pytest.mark.parametrize(
    "written, code, says",
    [
        ("true", "EMA-SPEC-007", "must be a whole number, e.g. 20000, got true"),
        ("false", "EMA-SPEC-007", "got false"),
        ("2.5", "EMA-SPEC-007", "got 2.5 (a fraction)"),
        ('"20000"', "EMA-SPEC-007", 'got "20000" (a string: write the integer 20000)'),
        ("2e4", "EMA-SPEC-007", "write the integer 20000"),  # YAML 1.1: a string without a dot and a signed exponent
        ('"20 k"', "EMA-SPEC-007", "a count takes no unit"),
        ("1.0e+30", "EMA-SPEC-009", "must be at most 1e15"),
        (str(2**63), "EMA-SPEC-009", "must be at most 1e15"),
        (str(MAX_COUNT + 1), "EMA-SPEC-009", "must be at most 1e15"),
        ("1" + "0" * 30, "EMA-SPEC-009", "got a number of 31 digits"),
        (".nan", "EMA-SPEC-008", "finite"),
        ("-.inf", "EMA-SPEC-008", "finite"),
        ("0", "EMA-SPEC-009", "greater than 0"),
        ("[1]", "EMA-SPEC-007", "must be a whole number"),
        ("{value: true, id: LIFE}", "EMA-SPEC-007", "got true"),
    ],
)
def test_a_count_refuses_what_is_not_a_whole_number_in_bounds(written, code, says):
    text, line, column = _with(LIFE, f"life_flights: {written}")
    parsed = parse_spec_text(text, "s.yaml")
    assert not parsed.ok
    got = [(p.code, p.mark.line, p.mark.column) for p in parsed.problems]
    assert got == [(code, line, column)], [p.message for p in parsed.problems]
    assert says in parsed.problems[0].message
    assert parsed.problems[0].message.startswith("endurance.life_flights ")


@pytest.mark.parametrize("written", ["20000", "2.0e+4", str(MAX_COUNT), "{value: 20000, id: LIFE}"])
def test_a_count_takes_a_whole_number(written):
    parsed = parse_spec_text(_with(LIFE, f"life_flights: {written}")[0], "s.yaml")
    assert parsed.ok, [p.message for p in parsed.problems]
    assert parsed.spec.endurance.life_flights in (20000, MAX_COUNT)
    assert type(parsed.spec.endurance.life_flights) is int


@pytest.mark.parametrize(
    "field, section",
    [
        ("count", "mission.profiles[0].count"),
        ("points_per_band", "dynamics.verification.points_per_band"),
        ("stroke_bins", "mission.equivalents.stroke_bins"),
        ("files_count", "mission.profiles[0].files[0].count"),
    ],
)
@pytest.mark.parametrize("written", ["true", "5.5", '"10"', str(2**63)])
def test_every_integer_field_is_strict(field, section, written):
    extra = {
        "count": f"mission:\n  profiles:\n    - {{id: p, file: p.csv, count: {written}}}\n",
        "points_per_band": None,
        "stroke_bins": f"mission:\n  profiles:\n    - {{id: p, file: p.csv, count: 1}}\n"
        f"  equivalents: {{stroke_bins: {written}}}\n",
        "files_count": f"mission:\n  profiles:\n    - {{id: p, files: [{{file: p.csv, count: {written}}}]}}\n",
    }[field]
    if extra is None:
        text = BASE.replace("  steps:", f"  verification: {{points_per_band: {written}}}\n  steps:", 1)
    else:
        text = BASE + extra
    parsed = parse_spec_text(text, "s.yaml")
    assert not parsed.ok
    messages = [p.message for p in parsed.problems]
    assert any(m.startswith(section + " must be") for m in messages), messages
    assert all(p.code in ("EMA-SPEC-007", "EMA-SPEC-009") for p in parsed.problems), messages
    where = next(p.mark for p in parsed.problems if p.message.startswith(section))
    assert written in text.splitlines()[where.line - 1][where.column - 1 :]


@pytest.mark.parametrize("written, shown", [("true", "true"), ("1.0", "1.0"), ('"1"', "'1'"), ("2", "2")])
def test_the_format_version_is_the_integer_1(written, shown):
    text, line, column = _with("emaspec: 1", f"emaspec: {written}")
    parsed = parse_spec_text(text, "s.yaml")
    assert [(p.code, p.mark.line, p.mark.column) for p in parsed.problems] == [("EMA-SPEC-013", line, column)]
    assert f"unsupported format version {shown};" in parsed.problems[0].message


@pytest.mark.parametrize(
    "written, shown",
    [
        ("0", "got 0"),  # was 1970-01-01
        ("1765000000", "got 1765000000"),
        ("true", "got true"),
        ("20260504", "got 20260504"),
        ('"2026-5-4"', 'got "2026-5-4"'),
        ("2026-05-04 10:00:00", "(a date and a time)"),
        ("2026-05-04T00:00:00", "(a date and a time)"),
    ],
)
def test_a_date_is_an_iso_date_never_a_number(written, shown):
    line = _line_of("revision: A, date:")
    old = LINES[line - 1]
    column = old.index("date: ") + 7
    day = old.split("date: ")[1].split(",")[0]
    parsed = parse_spec_text(BASE.replace(f"date: {day}", f"date: {written}", 1), "s.yaml")
    assert [(p.code, p.mark.line, p.mark.column) for p in parsed.problems] == [("EMA-SPEC-007", line, column)]
    message = parsed.problems[0].message
    assert message.startswith("document.revisions[0].date must be a date, ISO 8601 (e.g. 2026-05-04), ")
    assert shown in message


@pytest.mark.parametrize("written", ["2026-05-04", '"2026-05-04"'])
def test_a_date_takes_an_iso_date(written):
    line = LINES[_line_of("revision: A, date:") - 1]
    day = line.split("date: ")[1].split(",")[0]
    parsed = parse_spec_text(BASE.replace(f"date: {day}", f"date: {written}", 1), "s.yaml")
    assert parsed.ok, [p.message for p in parsed.problems]
    assert parsed.spec.document.revisions[0].date.isoformat() == "2026-05-04"


@pytest.mark.parametrize(
    "old, new",
    [
        ("damping: 0.7", "damping: true"),
        ("amplitude: 0.5 mm", "amplitude: true"),
        ("max_load: 20 kN", "max_load: false"),
        ("travel: [-40 mm, 40 mm]", "travel: [true, 40 mm]"),
        ("overshoot: 5 %", "overshoot: true"),
        ("gain: {min: -1 dB, max: 1 dB}", "gain: {min: true, max: 1 dB}"),
    ],
)
def test_a_boolean_is_never_a_number_or_a_quantity(old, new):
    parsed = parse_spec_text(BASE.replace(old, new, 1), "s.yaml")
    assert not parsed.ok
    assert [p.code for p in parsed.problems] == ["EMA-SPEC-004"], [p.message for p in parsed.problems]
    assert parsed.problems[0].mark.line == _line_of(old)


def test_through_the_cli_a_boolean_count_exits_1_located(cli, tmp_path):
    text, line, column = _with(LIFE, "life_flights: true")
    (tmp_path / "s.yaml").write_text(text)
    run = cli("check", "--no-config", str(tmp_path / "s.yaml"))
    assert run.code == 1
    assert "Traceback" not in run.out + run.err
    assert f"s.yaml:{line}:{column}: [error] EMA-SPEC-007 endurance.life_flights must be a whole number" in run.out
