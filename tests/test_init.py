"""emaspec init: a starter that passes `check --strict`, named after the actuator in ASCII."""

from __future__ import annotations

import datetime
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from emaspec import load_spec_text
from emaspec.errors import UsageError
from emaspec.runner import CheckOptions, check_file
from emaspec.spec.starter import NAME_MAX, display_name, file_name, identifier, starter_text


def test_names_are_transliterated():
    assert identifier("Élévateur gauche") == "Elevateur-gauche"
    assert file_name("Élévateur gauche") == "elevateur-gauche.yaml"
    assert identifier("42 / “x”") == "A-42-x"  # an identifier starts with a letter
    assert identifier("日本") == "actuator"  # nothing transliterable left


def test_a_long_name_still_gives_a_valid_starter():
    name = "A" * 65
    assert len(identifier(name)) == 64
    loaded = load_spec_text(starter_text(name, datetime.date(2026, 5, 1)))
    assert loaded.findings == () and loaded.spec.actuator.name == name


def test_the_starter_fills_the_document_section():
    spec = load_spec_text(starter_text("Élévateur gauche", datetime.date(2026, 5, 1))).spec
    d = spec.document
    assert (d.number, d.status, d.current_revision, d.current_date) == (
        "Elevateur-gauche-RS-001",
        "draft",
        "A",
        datetime.date(2026, 5, 1),
    )


def test_init_writes_a_starter_that_passes_check_strict(cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    run = cli("init", "Élévateur gauche")
    assert run.code == 0 and (tmp_path / "elevateur-gauche.yaml").is_file()
    check = cli("check", "--strict", "elevateur-gauche.yaml")
    assert check.code == 0, check.out
    # the inertia share of a motor the user never gave is an indication, not a warning
    assert "[warning]" not in check.out
    assert cli("init", "Élévateur gauche").code == 2  # exists already
    long = cli("init", "B" * 65)
    assert long.code == 0 and cli("check", "--strict", f"{'b' * 64}.yaml").code == 0


# ---- issue 19: `init NAME` writes a starter that passes `check --strict`, or refuses ----------

DAY = datetime.date(2026, 5, 1)
STRICT = CheckOptions(use_config=False, strict=True)


def _passes_strict(text: str) -> list[str]:
    """The error and warning findings of ``check --strict`` on ``text`` as a file (none: it passes)."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "starter.yaml"
        path.write_text(text, encoding="utf-8")
        report = check_file(path, STRICT)
    return [f"{f.code} {f.message}" for f in report.findings if f.level in ("error", "warning")]


# names that a document cannot show: every character is dropped, or the name is too long
@pytest.mark.parametrize(
    "name, says",
    [
        ("", "needs the actuator's name"),  # issue 19: wrote a starter with name "" (EMA-SPEC-007)
        ("   ", "needs the actuator's name"),
        ("\t\n\r", "needs the actuator's name"),
        ("\x00\x01\u200b\ufeff", "needs the actuator's name"),  # control and format characters only
        ("\udcff\udcfe", "needs the actuator's name"),  # undecodable argv bytes (surrogateescape)
        ("x" * (NAME_MAX + 1), f"at most {NAME_MAX}"),
    ],
)
def test_a_name_with_nothing_to_show_or_too_long_is_refused(name, says):
    with pytest.raises(UsageError, match=says):
        starter_text(name, DAY)


@pytest.mark.parametrize(
    "name, shown",
    [
        ("a\nb", "a b"),
        ("  Elevator \t left  ", "Elevator left"),
        ("Ele\x07vator\u200b left", "Elevator left"),
        ("\ud800Aileron", "Aileron"),
        ("日本", "日本"),
        ("x" * NAME_MAX, "x" * NAME_MAX),
    ],
)
def test_a_name_is_shown_on_one_line_with_what_a_document_can_show(name, shown):
    assert display_name(name) == shown
    text = starter_text(name, DAY)
    assert load_spec_text(text).spec.actuator.name == shown
    assert _passes_strict(text) == []


@settings(max_examples=60, derandomize=True, deadline=None, database=None, suppress_health_check=list(HealthCheck))
@given(
    st.one_of(
        st.text(st.characters(codec=None), max_size=80),
        st.text(st.sampled_from(" \t\n-._/\\:\"'#&*!%@`|>{}[],?~é日\u2028\u0085\x00\x1f\ufffe"), max_size=40),
        st.text(max_size=3).map(lambda s: s * 70),  # long names
    )
)
def test_init_writes_what_passes_check_strict_or_refuses(name):
    try:
        text = starter_text(name, DAY)
    except UsageError as exc:
        assert "init" in str(exc) and "\n" not in str(exc)
        return
    assert _passes_strict(text) == [], (name, text.splitlines()[8:11])
    assert file_name(name).endswith(".yaml") and "/" not in file_name(name)


@pytest.mark.parametrize("name", ["", "  ", "\t"])
def test_init_refuses_an_empty_name_and_writes_nothing(cli, tmp_path, monkeypatch, name):
    monkeypatch.chdir(tmp_path)
    run = cli("init", name)
    assert run.code == 2
    assert "needs the actuator's name" in run.err and "Traceback" not in run.out + run.err
    assert list(tmp_path.iterdir()) == []


def test_init_dates_its_starter_by_source_date_epoch(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1765000000")
    assert load_spec_text(starter_text("A")).spec.document.current_date == datetime.date(2025, 12, 6)
