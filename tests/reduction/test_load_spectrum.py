"""The load-spectrum figures a bench engineer asks for (issue 23): damage-equivalent loads, Palmgren-Miner
damage against an S-N curve with a knee, and rainflow bins stated per quantity.

References: the cycles of the `rainflow` package (ASTM E1049-85) on the record; the
damage-equivalent load as wetb's ``eq_load`` computes it, L_eq = (sum n_i S_i^m / N_ref)^(1/m)
(wetb.fatigue_tools.fatigue, written out below: wetb is no PyPI package for this Python);
fatpack's ``BiLinearEnduranceCurve`` (a test extra) for the S-N curve and Miner's sum.
Tolerances: rtol 1e-12 where the same products are summed in another order (a few ulp a sum of
thousands of cycles, and a root), exact where the figures are counts.
"""

from __future__ import annotations

import math

import fatpack
import numpy as np
import pytest
import rainflow

import emaspec
from emaspec.physics import fatigue
from emaspec.physics import rainflow as rf
from emaspec.profile.readers import write_parquet
from emaspec.reduction import reduce_spec


def wetb_eq_load(cycles, m: float, neq: float) -> float:
    """wetb's eq_load for counted cycles (range, count): (sum n S^m / neq)^(1/m), written out independently."""
    return (sum(n * s**m for s, n in cycles) / neq) ** (1.0 / m)


def _cycles(x):
    return [(r, n) for r, _, n, _, _ in rainflow.extract_cycles(x)]


def _load(n: int = 4000, seed: int = 5) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 0.01
    return 8e3 * np.sin(2 * np.pi * 0.05 * t) + 1.5e3 * rng.standard_normal(n).cumsum() / math.sqrt(n) * 10


# ---- physics: the formulas against their independent implementations -------------------------------


def test_damage_equivalent_load_is_wetbs():
    x = _load()
    cycles = _cycles(x)
    for m, n_ref in ((3.0, 1e6), (4.0, 1e7), (10.0, 2e6)):
        total = sum(n * s**m for s, n in cycles)
        assert fatigue.damage_equivalent_load(total, m, n_ref) == pytest.approx(
            wetb_eq_load(cycles, m, n_ref), rel=1e-12
        )
    # a constant range S over N_ref cycles is its own equivalent load (the definition), to the rounding of a root
    assert fatigue.damage_equivalent_load(1e6 * 250.0**4, 4.0, 1e6) == pytest.approx(250.0, rel=1e-15)


@pytest.mark.parametrize("m2", [None, 5.0])
def test_basquin_curve_and_miner_damage_are_fatpacks(m2):
    # fatpack's bilinear curve: N = Nc (S / Sc)^-m1 above its knee (Sd, Nd), slope m2 below; one slope: m2 = m1
    m1, knee_cycles = 3.0, 5e6
    curve = fatpack.BiLinearEnduranceCurve(9e3)  # detail category Sc = 9 kN at Nc = 2e6
    curve.m1, curve.m2, curve.Nd = m1, m1 if m2 is None else m2, knee_cycles
    knee = curve.Sd  # the range at the knee
    s = np.array([100.0, 0.5 * knee, knee, 1.7 * knee, 12e3, 3e4])
    got = fatigue.basquin_cycles(s, knee, knee_cycles, m1, m2)
    assert got == pytest.approx(curve.get_endurance(s), rel=1e-12)
    # Miner's sum over the record's cycles: the two range-power sums of the rainflow count, against
    # fatpack's endurance of each cycle (half cycles weigh 0.5)
    x = _load()
    bands = [rf.RangeLaw(mm, lo, hi) for mm, lo, hi in fatigue.sn_bands(knee, m1, m2)]
    c = rf.Rainflow(laws=tuple(bands))
    c.add(x)
    c.finish()
    c = c.final()
    damage = fatigue.miner_damage(c.sums[0], c.sums[1], knee, knee_cycles, m1, m2)
    ranges, counts = (np.array(v) for v in zip(*_cycles(x), strict=True))
    want = float(np.sum(counts / curve.get_endurance(ranges)))
    assert damage == pytest.approx(want, rel=1e-12)
    assert 0.0 < c.sums[1] and 0.0 < c.sums[0]  # both bands hold cycles: the knee is exercised


# ---- through the reduction: the spec's fields change the document ------------------------------------

SPEC = """emaspec: 1
actuator: {{id: LS, name: Spectrum, motion: linear}}
limits: {{actuator: {{travel: [-40 mm, 40 mm]}}}}
mission:
  profiles:
    - {{id: fleet, {files}, at: actuator, columns: {{time: t, position: x, load: f}}, adapt: {{dynamics: false}}}}
  equivalents:
    step_phase: null
{extra}"""

FIGURES = """    rainflow: {load: {bins: 64, width: 500 N}, stroke: {bins: 16}}
    equivalent_loads: [{exponent: 3, cycles: 1000000}, {exponent: 8, cycles: 10000000}]
    sn_curve: {exponent: 4, knee_range: 6 kN, knee_cycles: 2000000, exponent_below: 7}
"""


def _reduce(folder, name, files, extra="", **kw):
    path = folder / name
    path.write_text(SPEC.format(files=files, extra=extra))
    r = emaspec.compute_drivers(path, verify=False)
    assert not [f for f in r.check.findings if f.level == "error"], r.check.findings
    return reduce_spec(r.check.loaded.spec, path, r.dynamics, **kw)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("spectrum")
    x = _load()
    t = np.arange(x.size) * 0.01
    stroke = 0.01 * np.sin(2 * np.pi * 0.07 * t)
    write_parquet(folder / "one.parquet", {"t": t, "x": stroke, "f": x})
    (folder / "cut").mkdir()
    for i, rows in enumerate(np.split(np.arange(x.size), [700, 2100, 2900])):
        write_parquet(folder / "cut" / f"p{i}.parquet", {"t": t[rows], "x": stroke[rows], "f": x[rows]})
    return folder, x


def test_the_figures_asked_for_are_in_the_document(folder):
    path, x = folder
    doc = _reduce(path, "one.yaml", "file: one.parquet, count: 1", FIGURES)
    cy = doc.mission.cycles
    cycles = _cycles(x)
    assert [e.exponent for e in cy.equivalent_loads] == [3.0, 8.0]
    for e in cy.equivalent_loads:
        assert e.load == pytest.approx(wetb_eq_load(cycles, e.exponent, e.cycles), rel=1e-12)
    ranges, counts = (np.array(v) for v in zip(*cycles, strict=True))
    n = fatigue.basquin_cycles(ranges, 6e3, 2e6, 4.0, 7.0)
    assert cy.miner.damage == pytest.approx(float(np.sum(counts / n)), rel=1e-12)
    above = float(np.sum((counts / n)[ranges >= 6e3]))
    assert cy.miner.above_knee == pytest.approx(above / cy.miner.damage, rel=1e-12)
    # the stated bins: 64 of 500 N for the load (edges k 500 N), 16 of a power of two for the stroke
    assert cy.load.width == 500.0 and len(cy.load.range_edges) == 65 and cy.load.mean_edges[0] == -16e3
    assert len(cy.stroke.range_edges) == 17 and math.log2(cy.stroke.width).is_integer()
    assert doc.settings["sn_curve"]["knee_range"] == 6e3
    assert doc.settings["rainflow"] == {"load": {"bins": 64, "width": 500.0}, "stroke": {"bins": 16}}


def test_every_field_changes_an_output(folder):
    path, _ = folder
    base = _reduce(path, "one.yaml", "file: one.parquet, count: 1", FIGURES).mission.cycles
    changes = {
        "bins: 64, width: 500 N": ("bins: 32, width: 500 N", lambda c: len(c.load.range_edges)),
        "width: 500 N": ("width: 400 N", lambda c: c.load.width),
        "stroke: {bins: 16}": ("stroke: {bins: 16, width: 1 mm}", lambda c: c.stroke.width),
        "exponent: 3,": ("exponent: 3.5,", lambda c: c.equivalent_loads[0].load),
        "cycles: 1000000}": ("cycles: 2000000}", lambda c: c.equivalent_loads[0].load),
        "exponent: 4,": ("exponent: 5,", lambda c: c.miner.damage),
        "knee_range: 6 kN": ("knee_range: 5 kN", lambda c: c.miner.damage),
        "knee_cycles: 2000000": ("knee_cycles: 3000000", lambda c: c.miner.damage),
        "exponent_below: 7": ("exponent_below: 9", lambda c: c.miner.damage),
    }
    for old, (new, figure) in changes.items():
        assert old in FIGURES
        other = _reduce(path, "one.yaml", "file: one.parquet, count: 1", FIGURES.replace(old, new)).mission.cycles
        assert figure(other) != figure(base), old


def test_stated_bins_are_the_same_across_a_fleet(folder):
    # the record cut into 4 flights: the same edges (stated), the same matrix and figures as the one file
    # (counts exact; the equivalent loads to 1e-12: the same products summed in another grouping)
    path, _ = folder
    one = _reduce(path, "one.yaml", "file: one.parquet, count: 1", FIGURES).mission.cycles
    cut = _reduce(path, "cut.yaml", 'files: ["cut/*.parquet"], count: 1', FIGURES).mission.cycles
    assert cut.load == one.load and cut.stroke == one.stroke
    for a, b in zip(cut.equivalent_loads, one.equivalent_loads, strict=True):
        assert a.load == pytest.approx(b.load, rel=1e-12)
    assert cut.miner.damage == pytest.approx(one.miner.damage, rel=1e-12)


def test_bad_settings_are_refused_where_written(folder):
    from emaspec.spec.load import parse_spec_text

    for figures, said in [
        ("    rainflow: {load: {bins: 33}}\n", "must be even"),
        ("    rainflow: {load: {bins: 2048}}\n", "less than or equal to 1024"),
        ("    rainflow: {stroke: {width: 5 N}}\n", "must be"),
        ("    equivalent_loads: [{exponent: 0, cycles: 10}]\n", "must be above 0"),
        ("    sn_curve: {exponent: 4, knee_range: 6 kN}\n", "knee_cycles"),
    ]:
        text = SPEC.format(files="file: one.parquet, count: 1", extra=figures)
        parsed = parse_spec_text(text, "s.yaml")
        assert not parsed.ok and said in str(parsed.problems[0]), (figures, parsed.problems)
        assert parsed.problems[0].mark.line == 9, parsed.problems[0].mark


def test_the_rendered_document_shows_the_figures(tmp_path):
    # the aileron with the figures asked for, reduced, written, read back and rendered: the table
    # shows the reduced document's values (nothing recomputed by the renderer)
    import shutil

    from emaspec.reduced import to_yaml
    from emaspec.render import build, load_reduced
    from emaspec.report.display import _g, show
    from tests.conftest import SPECS

    shutil.copytree(SPECS / "profiles", tmp_path / "profiles")
    text = (SPECS / "aileron.yaml").read_text(encoding="utf-8")
    asked = (
        "  equivalents:\n    equivalent_loads: [{exponent: 4, cycles: 10000000}]\n"
        "    sn_curve: {exponent: 5, knee_range: 8 kN, knee_cycles: 2000000}\n"
    )
    assert text.count("  equivalents:\n") == 1
    (tmp_path / "aileron.yaml").write_text(text.replace("  equivalents:\n", asked), encoding="utf-8")
    d = emaspec.compute_drivers(tmp_path / "aileron.yaml", verify=False)
    assert d.check.loaded.spec is not None, d.check.findings
    reduced = reduce_spec(d.check.loaded.spec, tmp_path / "aileron.yaml", d.dynamics)
    (tmp_path / "r.yaml").write_text(to_yaml(reduced), encoding="utf-8")
    back = load_reduced(tmp_path / "r.yaml")
    _, doc = build(tmp_path / "aileron.yaml", reduced=back, figures=False)
    tables = [t for s in doc.sections for s in (s, *s.subsections) for t in s.tables]
    (table,) = [t for t in tables if t.title.startswith("Load spectrum figures")]
    life = back.mission.cycles
    lu = back.load_unit
    rows = [tuple(r) for r in table.rows]
    assert (
        "life",
        f"damage-equivalent load range, m = 4, N_ref = {_g(1e7)}",
        show(life.equivalent_loads[0].load, lu),
    ) in rows
    assert any(r[0] == "life" and r[2].startswith(_g(life.miner.damage)) for r in table.rows)
    assert "m = 5 above the knee, 5 below" in table.title
