"""Shared helpers for the tests."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from emaspec.cli import app

ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"
CASES = Path(__file__).resolve().parent / "spec_cases"


class Run:
    def __init__(self, result) -> None:
        self.code = result.exit_code
        self.out = result.stdout
        self.err = result.stderr
        self.exception = result.exception


@pytest.fixture
def cli():
    """Run the CLI in-process; fail the test on any exception other than a clean exit."""
    runner = CliRunner()

    def run(*args: str, env: dict | None = None, input: bytes | str | None = None) -> Run:
        result = runner.invoke(
            app,
            list(args),
            input=input,
            env=env or {"GITHUB_ACTIONS": "", "FORCE_COLOR": "", "NO_COLOR": ""},
            catch_exceptions=True,
        )
        if result.exception is not None and not isinstance(result.exception, SystemExit):
            raise result.exception
        return Run(result)

    return run


@pytest.fixture(scope="session")
def docs():
    """The shipped specs' documents (tvc, aileron) as render builds them, figures off: built once a session
    for the modules that read them (a module with a ``docs`` fixture of its own keeps it)."""
    from emaspec.render import build

    out = {}
    for name in ("tvc", "aileron"):
        report, doc = build(SPECS / f"{name}.yaml", figures=False)
        assert doc is not None, report.findings
        out[name] = doc
    return out
