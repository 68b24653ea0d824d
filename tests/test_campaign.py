"""The adversarial campaign, bounded: spec mutations, damaged data files and hostile texts.

Seeded and derandomized (the same inputs every run), a few dozen examples a property so
the suite stays fast; benchmarks/campaign.py runs the same generators by the ten thousand.
Every run must keep the contract (tests/mutations.py: exit 0, 1 or 2, no traceback, a
file:line:col on every finding) and a run that fails leaves old outputs byte-identical.
"""

from __future__ import annotations

import json
import shutil
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from emaspec.cli import app
from tests import mutations
from tests.conftest import SPECS


def campaign(examples: int) -> settings:
    """Seeded (derandomize), no example database, a bounded number of examples."""
    return settings(
        max_examples=examples,
        derandomize=True,
        deadline=None,
        database=None,
        suppress_health_check=[HealthCheck.too_slow],
        print_blob=True,
    )


OLD = b"the previous, complete output\n"


def _run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(app, list(args), env={"GITHUB_ACTIONS": ""}, catch_exceptions=True)
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise AssertionError(f"{type(result.exception).__name__}: {result.exception}") from result.exception
    return result.exit_code, result.stdout, result.stderr


def _folder() -> tempfile.TemporaryDirectory:
    folder = tempfile.TemporaryDirectory(prefix="emaspec-campaign-")
    shutil.copytree(SPECS / "profiles", Path(folder.name) / "profiles")
    return folder


def _check_json(spec: Path, *options: str) -> None:
    """check -f json -o over an old report: the contract, and the old report kept if the run fails."""
    out = spec.parent / "report.json"
    out.write_bytes(OLD)
    code, stdout, stderr = _run("check", "--no-config", "-f", "json", "-o", str(out), *options, str(spec))
    report = json.loads(out.read_bytes()) if code in (0, 1) else None
    assert mutations.contract_breaches(code, stdout, stderr, report) == [], (code, stdout, stderr)
    if code == 2:
        assert out.read_bytes() == OLD


@campaign(80)
@given(rng=st.randoms(use_true_random=False))
def test_spec_mutations_keep_the_contract(rng):
    with _folder() as folder:
        spec = Path(folder) / "mutant.yaml"
        spec.write_bytes(mutations.mutate_spec(rng).encode("utf-8", "surrogatepass"))
        _check_json(spec)


@campaign(30)
@given(rng=st.randoms(use_true_random=False))
def test_hostile_texts_forge_nothing(rng):
    with _folder() as folder:
        spec = Path(folder) / "hostile.yaml"
        spec.write_text(mutations.hostile_spec(rng), encoding="utf-8")
        code, text, err = _run("check", "--no-config", "-f", "text", str(spec))
        assert mutations.contract_breaches(code, text, err) == []
        *findings, summary = text.splitlines()
        assert all(mutations.LOCATED.match(line) for line in findings), findings
        assert summary.endswith("in 1 file")
        code, junit, err = _run("check", "--no-config", "-f", "junit", str(spec))
        ET.fromstring(junit.encode("utf-8"))
        assert junit.count("<testcase ") == 1


@campaign(20)
@given(rng=st.randoms(use_true_random=False))
def test_damaged_profiles_keep_the_contract(rng):
    with tempfile.TemporaryDirectory(prefix="emaspec-campaign-") as folder:
        spec = mutations.damaged_profile(rng, Path(folder))
        _check_json(spec, "--deep")
        out = Path(folder) / "reduced.yaml"
        out.write_bytes(OLD)
        code, stdout, stderr = _run("reduce", "--no-config", "-o", str(out), str(spec))
        assert mutations.contract_breaches(code, stdout, stderr) == [], (code, stdout, stderr)
        if code != 0:
            assert out.read_bytes() == OLD


@campaign(8)
@given(rng=st.randoms(use_true_random=False))
def test_a_failed_render_leaves_the_old_document(rng):
    # the tvc spec (no mission: nothing to reduce) mutated, rendered over a complete old one
    with tempfile.TemporaryDirectory(prefix="emaspec-campaign-") as folder:
        spec = Path(folder) / "tvc.yaml"
        spec.write_bytes(mutations.mutate_spec(rng, mutations.SHIPPED["tvc.yaml"]).encode("utf-8", "surrogatepass"))
        out = Path(folder) / "out"
        out.mkdir()
        (out / "tvc.md").write_bytes(OLD)
        (out / "tvc.json").write_bytes(OLD)
        code, stdout, stderr = _run("render", "--no-config", "-o", str(out), "-f", "markdown,json", str(spec))
        assert mutations.contract_breaches(code, stdout, stderr) == [], (code, stdout, stderr)
        if code != 0:
            assert (out / "tvc.md").read_bytes() == OLD and (out / "tvc.json").read_bytes() == OLD
        else:
            assert (out / "tvc.md").read_bytes() != OLD


# ---- the gate's attack surfaces (tests/attacks.py): a wrong answer there is a bypass -------


def _attack(rng, surface: str, *, subprocess_timeout: float | None = None) -> None:
    """Write one attack of ``surface`` into a fresh folder, run its command lines there, judge each."""
    import contextlib
    import os
    import subprocess
    import sys

    from tests import attacks

    with tempfile.TemporaryDirectory(prefix="emaspec-attack-") as folder:
        attack = attacks.SURFACES[surface](rng, Path(folder))
        for argv in attack.commands:
            if subprocess_timeout is None:
                with contextlib.chdir(folder):
                    code, stdout, stderr = _run(*argv)
            else:  # a run that may never end if the bound is missing: a process of its own, time-boxed
                try:
                    done = subprocess.run(
                        [sys.executable, "-m", "emaspec", *argv], cwd=folder, capture_output=True, text=True,
                        timeout=subprocess_timeout, env={**os.environ, "GITHUB_ACTIONS": ""},
                    )  # fmt: skip
                except subprocess.TimeoutExpired:
                    raise AssertionError(f"{surface}: {argv} ran past {subprocess_timeout} s") from None
                code, stdout, stderr = done.returncode, done.stdout, done.stderr
            assert attack.judge(code, stdout, stderr) == [], (surface, argv, code, stdout[-2000:], stderr[-2000:])


@campaign(25)
@given(rng=st.randoms(use_true_random=False))
def test_no_suppression_hides_a_spec_that_did_not_load(rng):
    _attack(rng, "suppression")


@campaign(25)
@given(rng=st.randoms(use_true_random=False))
def test_no_configuration_in_the_tree_talks_the_gate_past(rng):
    _attack(rng, "configuration")


@campaign(15)
@given(rng=st.randoms(use_true_random=False))
def test_no_committed_journal_moves_a_file_render_did_not_write(rng):
    _attack(rng, "journal")


@campaign(6)
@given(rng=st.randoms(use_true_random=False))
def test_no_template_reaches_out_of_its_folder_or_runs_unbounded(rng):
    _attack(rng, "template", subprocess_timeout=120)


@campaign(12)
@given(rng=st.randoms(use_true_random=False))
def test_no_identifier_blinds_compare(rng):
    _attack(rng, "compare")
