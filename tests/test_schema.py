"""The JSON Schema: the committed copy matches the model, and it accepts the shipped specs."""

from __future__ import annotations

import datetime
import json

import jsonschema
import yaml

from emaspec.spec.schema import SCHEMA_FILE, spec_schema, spec_schema_text
from tests.conftest import SPECS


def test_committed_schema_is_in_sync():
    committed = (SPECS / SCHEMA_FILE).read_text(encoding="utf-8")
    assert committed == spec_schema_text(), "run: emaspec schema -o specs/emaspec.schema.json"


def test_cli_prints_the_same_schema(cli):
    assert cli("schema").out == spec_schema_text()


def _as_json(data):
    """YAML data as an editor's YAML 1.2 reading gives it: a date (2026-03-02) is a string there."""
    if isinstance(data, dict):
        return {k: _as_json(v) for k, v in data.items()}
    if isinstance(data, list):
        return [_as_json(v) for v in data]
    return data.isoformat() if isinstance(data, datetime.date) else data


def test_schema_accepts_the_shipped_specs_and_names_units():
    schema = spec_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    for path in sorted(SPECS.glob("*.yaml")):
        jsonschema.validate(_as_json(yaml.safe_load(path.read_text())), schema)
    steps = schema["$defs"]["Step"]["properties"]
    assert "[s]" in steps["response_time"]["description"]
    assert set(schema["properties"]) >= {
        "emaspec",
        "actuator",
        "dynamics",
        "limits",
        "motor",
        "transmission",
        "thermal",
        "endurance",
        "kinematics",
        "load",
        "mission",
    }


def test_schema_rejects_unknown_keys():
    schema = spec_schema()
    bad = {"emaspec": 1, "actuator": {"id": "A", "name": "n", "motion": "linear", "motoin": 1}}
    try:
        jsonschema.validate(bad, schema)
    except jsonschema.ValidationError:
        return
    raise AssertionError("schema accepted an unknown key")


def test_schema_is_plain_json():
    json.loads(spec_schema_text())
