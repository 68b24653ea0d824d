"""No input gives a traceback: number mutations of the shipped specs through every fast-path analysis."""

from __future__ import annotations

import random
import re
import shutil

import pytest

from emaspec.checks.loading import load_spec_text
from emaspec.runner import CheckOptions, check_file
from tests.conftest import SPECS

VALUES = ["0", "-1", "1e9", "1e-9", "0.5", "-0.0", "7", "360", "-5", "1e300"]


@pytest.mark.parametrize("name", ["aileron.yaml", "tvc.yaml"])
def test_number_mutations_never_raise(name, tmp_path):
    # a seeded fuzz of values (not syntax): what the analyses see when a spec says odd but
    # well-formed things; every outcome must be findings, never an exception
    shutil.copytree(SPECS / "profiles", tmp_path / "profiles")
    text = (SPECS / name).read_text()
    rng = random.Random(11)
    target = tmp_path / name
    for _ in range(60):
        mutant = text
        for _ in range(rng.randint(1, 3)):
            numbers = list(re.finditer(r"-?\d+(\.\d+)?", mutant))
            m = rng.choice(numbers)
            mutant = mutant[: m.start()] + rng.choice(VALUES) + mutant[m.end() :]
        target.write_text(mutant)
        check_file(target, CheckOptions(use_config=False))


def test_a_huge_gain_in_db_is_a_finding():
    # 10^(1e9/20) overflows a float: it used to escape as an OverflowError
    text = (SPECS / "tvc.yaml").read_text().replace("min: -5 dB", "min: 1e9 dB")
    (f,) = load_spec_text(text).findings
    assert f.code == "EMA-SPEC-004" and "physical range" in f.message
