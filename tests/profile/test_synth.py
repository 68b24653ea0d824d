"""emaspec synth: the committed example flight is what the command writes, and missing load phases are named."""

from __future__ import annotations

from emaspec.analyses.load import load_model
from emaspec.checks.loading import load_spec
from emaspec.profile.synth import PHASES, missing_phases
from tests.conftest import SPECS


def test_synth_reproduces_the_committed_flight(cli, tmp_path):
    # the comment in specs/aileron.yaml says how the profile was made; it must stay true
    out = tmp_path / "flight.csv.gz"
    run = cli("synth", str(SPECS / "aileron.yaml"), "-o", str(out))
    assert run.code == 0, run.err
    assert out.read_bytes() == (SPECS / "profiles" / "aileron-flight.csv.gz").read_bytes()
    assert "warning" not in run.err  # the aileron's load model has every phase of the flight


def test_synth_warns_of_the_phases_the_load_model_lacks(cli, tmp_path):
    text = (SPECS / "aileron.yaml").read_text(encoding="utf-8")
    lines = [line for line in text.splitlines() if "{name: taxi," not in line and "{name: approach," not in line]
    spec = tmp_path / "aileron.yaml"
    spec.write_text("\n".join(lines) + "\n", encoding="utf-8")
    (tmp_path / "profiles").mkdir()
    (tmp_path / "profiles" / "aileron-flight.csv.gz").write_bytes(b"")
    run = cli("synth", str(spec), "-o", str(tmp_path / "f.csv"), "--scale", "0.01")
    assert run.code == 0
    (warning,) = [line for line in run.err.splitlines() if "warning" in line]
    assert "no phase taxi, approach" in warning and warning.startswith(f"{spec}:")
    assert missing_phases(load_model(load_spec(spec).spec)) == ("taxi", "approach")
    assert missing_phases(None) == tuple(p.name for p in PHASES)


def test_a_profile_name_that_fits_is_written_though_its_temporary_name_is_longer(cli, tmp_path):
    # issue 19: the hidden ".<name>.<32 hex>.tmp" is 38 bytes longer than the profile's name
    target = tmp_path / ("f" * 251 + ".csv")
    run = cli("synth", str(SPECS / "aileron.yaml"), "-o", str(target))
    assert run.code == 0, run.err
    assert [p.name for p in tmp_path.iterdir()] == [target.name] and target.stat().st_size > 0
