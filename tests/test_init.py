"""emaspec init: a starter that passes `check --strict`, named after the actuator in ASCII."""

from __future__ import annotations

import datetime

from emaspec import load_spec_text
from emaspec.spec.starter import file_name, identifier, starter_text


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
