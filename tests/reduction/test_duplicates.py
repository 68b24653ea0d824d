"""Records as they end (issue 23): a block-after-block record whose joints repeat the time with a value
that differs by float noise, read with ``duplicates`` (keep-first, keep-last: pandas' words) or a
drop-exact ``duplicate_tolerance``; refused by default, the message naming the options that read it.

References: the same record with exact joints (issue 14's six blocks, whose F_RMC is tested
against its closed form in test_equivalent_loads): a dropped noisy copy leaves exactly its samples.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import emaspec
from emaspec.profile.readers import ProfileError, write_csv
from emaspec.reduction import reduce_spec
from tests.reduction.test_equivalent_loads import SPEC, six_blocks, written_block_after_block

NOISE = -4.08e-15  # [m] the joint as a block's formula writes it, against the next block's 0


def _noisy() -> tuple[dict[str, np.ndarray], list[np.ndarray], int]:
    """The six blocks at 1 kHz written block after block, the second copy of the first joint off by NOISE."""
    table, rows = written_block_after_block(1000.0)
    joint = rows[0].size  # index of the second copy of the first joint (data row joint + 1)
    table["x"][joint] += NOISE
    return table, rows, joint


def _reduce(folder, options: str = "", file: str = "file: joints.csv", chunk_rows: int = 50_000):
    (folder / "bench.yaml").write_text(SPEC.replace("file: blocks.csv", file + options))
    r = emaspec.compute_drivers(folder / "bench.yaml", verify=False)
    assert not [f for f in r.check.findings if f.level == "error"], r.check.findings
    return reduce_spec(r.check.loaded.spec, folder / "bench.yaml", r.dynamics, chunk_rows=chunk_rows)


def test_a_noisy_joint_is_refused_by_default_naming_the_options(tmp_path):
    table, _, joint = _noisy()
    write_csv(tmp_path / "joints.csv", table)
    with pytest.raises(ProfileError) as info:
        _reduce(tmp_path)
    assert (info.value.column, info.value.row) == ("t", joint + 1)
    text = str(info.value)
    assert "with another value in column 'x' (-4.08e-15 here, 0 there)" in text
    assert "keep-first or keep-last" in text and "duplicate_tolerance" in text


def test_the_cli_refuses_it_in_one_line_exit_2_nothing_written(tmp_path):
    table, _, joint = _noisy()
    write_csv(tmp_path / "joints.csv", table)
    (tmp_path / "bench.yaml").write_text(SPEC.replace("file: blocks.csv", "file: joints.csv"))
    out = tmp_path / "reduced.yaml"
    run = subprocess.run(
        [sys.executable, "-m", "emaspec", "reduce", str(tmp_path / "bench.yaml"), "-o", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 2, run.stderr
    lines = [line for line in run.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "joints.csv" in lines[0] and f"row {joint + 1}" in lines[0], run.stderr
    assert "Traceback" not in run.stderr and not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary file left


@pytest.mark.parametrize(
    "options",
    [
        "\n      duplicates: keep-first",
        "\n      duplicate_tolerance: {position: 1.0e-12}",  # [m]: the column's unit
        "\n      duplicate_tolerance: {relative: 1.0e-12}",  # of the position's range so far, 0.06 m
    ],
)
def test_keep_first_or_a_tolerance_reads_the_clean_record(tmp_path, options):
    # the dropped copy is the noisy one: the very samples of the clean file, so F_RMC is equal (==)
    table, _, _ = _noisy()
    write_csv(tmp_path / "joints.csv", table)
    write_csv(tmp_path / "blocks.csv", six_blocks(1000.0))
    clean = _reduce(tmp_path, file="file: blocks.csv").profiles[0]
    one = _reduce(tmp_path, options).profiles[0]
    assert one.dynamic_load.f_rmc == clean.dynamic_load.f_rmc
    assert one.provenance.samples == clean.provenance.samples
    reading = one.provenance.reading
    assert reading.duplicates_dropped == 5
    # the largest difference dropped: the noise, exactly (|0 - (0 + NOISE)|)
    assert reading.duplicate_differences == {"x": abs(NOISE)}


def test_a_tolerance_too_small_still_refuses(tmp_path):
    table, _, joint = _noisy()
    write_csv(tmp_path / "joints.csv", table)
    with pytest.raises(ProfileError) as info:
        _reduce(tmp_path, "\n      duplicate_tolerance: {position: 1.0e-16}")
    assert info.value.row == joint + 1 and "within 1e-16 (SI)" in str(info.value)


@pytest.mark.parametrize("chunk_rows", [50_000, 10_001, 1_000])
def test_keep_last_keeps_the_later_copy_across_chunks_and_segments(tmp_path, chunk_rows):
    # 10 001: the chunk ends on the first copy of the first joint, the second opens the next chunk;
    # the same record as six files (each joint in the two it joins), the later copy the noisy one
    table, rows, _ = _noisy()
    write_csv(tmp_path / "joints.csv", table)
    whole = _reduce(tmp_path, "\n      duplicates: keep-last", chunk_rows=chunk_rows).profiles[0]
    base = 0
    for k, index in enumerate(rows):
        write_csv(tmp_path / f"block-{k + 1}.csv", {c: v[base : base + index.size] for c, v in table.items()})
        base += index.size
    seg = _reduce(tmp_path, "\n      duplicates: keep-last", "segments: [block-*.csv]", chunk_rows).profiles[0]
    assert seg.dynamic_load == whole.dynamic_load and seg.cycles == whole.cycles
    for p in (whole, seg):
        assert p.provenance.reading.duplicates_dropped == 5 and p.provenance.samples == six_blocks(1000.0)["t"].size
        assert p.provenance.reading.duplicate_differences == {"x": abs(NOISE)}
    # keep-last kept the noisy copy: its stroke minimum is the noise, keep-first's is 0
    assert whole.extremes.stroke_min == NOISE
    first = _reduce(tmp_path, "\n      duplicates: keep-first", chunk_rows=chunk_rows).profiles[0]
    assert first.extremes.stroke_min == 0.0
    if chunk_rows == 1_000:  # the result does not depend on the chunking
        again = _reduce(tmp_path, "\n      duplicates: keep-last").profiles[0]
        assert again.dynamic_load == whole.dynamic_load and again.cycles == whole.cycles


def test_a_tolerance_is_drop_exacts_and_takes_one_form():
    from emaspec.spec.load import parse_spec_text

    base = SPEC.replace("file: blocks.csv", "file: joints.csv")
    # located: the profile (line 7) for a conflict between two of its keys, else the option's line (9)
    for options, said, line in [
        ("\n      duplicates: keep-last\n      duplicate_tolerance: {relative: 0.001}", "keep-last keeps one", 7),
        ("\n      duplicate_tolerance: {relative: 0.001, load: 1.0}", "not both", 9),
        ("\n      duplicate_tolerance: {}", "give relative", 9),
        ('\n      duplicate_tolerance: {load: "1 N"}', "a number in the column's own unit", 9),
        ("\n      duplicate_tolerance: {q: 1.0}", "columns maps no q", 7),
    ]:
        parsed = parse_spec_text(base.replace("file: joints.csv", "file: joints.csv" + options), "bench.yaml")
        assert not parsed.ok and len(parsed.problems) == 1, (options, parsed.problems)
        problem = parsed.problems[0]
        assert said in str(problem) and problem.mark.line == line, (options, str(problem), problem.mark)


def test_keep_last_holding_a_sample_back_changes_nothing_else(tmp_path):
    # the record without a repeated time: keep-last's one sample held at each chunk joint gives the
    # default's document, every figure (chunks of 7 000 rows: eight joints), the policy's name aside
    from emaspec import reduced as out

    write_csv(tmp_path / "joints.csv", six_blocks(1000.0))
    a = out.as_data(_reduce(tmp_path, chunk_rows=7000))
    b = out.as_data(_reduce(tmp_path, "\n      duplicates: keep-last", chunk_rows=7000))
    for data in (a, b):
        data.pop("content_sha256")
        data["spec"] = {}  # the spec's own digest: its text differs
        assert data["profiles"][0]["provenance"]["reading"].pop("duplicates") in ("drop-exact", "keep-last")
    assert a == b
