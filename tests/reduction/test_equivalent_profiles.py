"""The equivalent fatigue profiles stay inside the stroke the mission used (issue 10 item 5).

Records at the actuator, no dynamic filter (speeds are backward differences), travel
[-35, 35] mm in 100 bins (0.7 mm): a "block" profile, holds at -20 and +20 mm joined by
ramps of 0.2 s, every 4 s for 200 s. Under a constant load its damage (k = 1) is uniform
over the 40 mm it strokes: the full-stroke sine matches it (before, the sine was 101 %
of the half stroke and went past the stroke's end by the bins' rounding). Under a load
proportional to the position (a hinge moment growing with the deflection) its damage
lies at the stroke's ends, which no sine inside the stroke reproduces: the two end sines
of emaspec.physics.fatigue.end_sine_amplitude do.

References: the closed form of eq 17-18 under a constant load (each cycle F^j 4 a for
k = 1, emaspec.physics.fatigue.sine_damage) and the same integrals run on the profile
(the proof); the band's closed form h = R - 2 a (1 - s) checked on fine bins.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from emaspec import reduced as out
from emaspec.checks.loading import load_spec, load_spec_text
from emaspec.physics import fatigue
from emaspec.reduction import reduce_spec, write_test_profiles

SPEC = """\
emaspec: 1
actuator: {id: A, name: Block, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm], max_load: 10 kN}
mission:
  profiles:
    - id: block
      file: block.csv
      count: 10
      at: actuator
      columns: {time: t, position: x, load: f}
      units: {time: s, position: m, load: N}
      adapt: {dynamics: false}
"""


def _block(tmp_path, name: str, load):
    folder = tmp_path / name
    folder.mkdir()
    t = np.arange(0.0, 200.0, 0.01)
    ph = (t % 4.0) / 4.0
    ramp_down = 0.02 - 0.04 * (ph - 0.45) / 0.05
    ramp_up = -0.02 + 0.04 * (ph - 0.95) / 0.05
    x = np.where(ph < 0.45, 0.02, np.where(ph < 0.5, ramp_down, np.where(ph < 0.95, -0.02, ramp_up)))
    rows = "".join(f"{a:.2f},{b:.17g},{c:.17g}\n" for a, b, c in zip(t, x, load(x), strict=True))
    (folder / "block.csv").write_text("t,x,f\n" + rows, encoding="utf-8")
    path = folder / "spec.yaml"
    path.write_text(SPEC, encoding="utf-8")
    loaded = load_spec(path)
    assert loaded.spec is not None, loaded.findings
    return reduce_spec(loaded.spec, path)


@pytest.fixture(scope="module")
def uniform(tmp_path_factory):
    return _block(tmp_path_factory.mktemp("uniform"), "u", lambda x: np.full_like(x, 5000.0))


@pytest.fixture(scope="module")
def at_the_ends(tmp_path_factory):
    return _block(tmp_path_factory.mktemp("ends"), "e", lambda x: 250_000.0 * x)  # +-5 kN at +-20 mm


def _inside(centre, amplitude, extremes):
    # the sine's range within the stroke used, to rounding
    return extremes.stroke_min - 1e-12 <= centre - amplitude and centre + amplitude <= extremes.stroke_max + 1e-12


def test_the_sine_never_leaves_the_stroke_used(uniform):
    m = uniform.mission
    s = m.equivalent_sine
    assert s.half_stroke_share <= 1.0 and _inside(s.centre, s.amplitude, m.extremes)
    # uniform damage: the full-stroke sine has the mission's band, to a 0.7 mm bin
    assert s.amplitude == pytest.approx(0.02, rel=1e-12)
    assert s.band_matched and s.note == "" and m.equivalent_two_level is None
    assert abs(s.proof.band_obtained[1] - s.proof.band_target[1]) <= 0.0007 + 1e-12
    assert s.proof.ratio == pytest.approx(1.0, rel=1e-6)  # trapezoid of 20 000 samples a cycle


def test_damage_at_the_ends_takes_the_two_level_profile(at_the_ends):
    m = at_the_ends.mission
    s, tl = m.equivalent_sine, m.equivalent_two_level
    assert not s.band_matched and "No sine inside the stroke the mission used matches its damage band" in s.note
    assert _inside(s.centre, s.amplitude, m.extremes)
    assert tl is not None and len(tl.levels) == 2
    (lo, hi) = tl.levels
    assert lo.amplitude == hi.amplitude and lo.cycles == hi.cycles == pytest.approx(tl.cycles / 2, rel=1e-12)
    for level in tl.levels:
        assert _inside(level.centre, level.amplitude, m.extremes)
    # at the two ends: centred at c -+ (R - a)
    c, r = 0.5 * (m.extremes.stroke_min + m.extremes.stroke_max), 0.5 * (m.extremes.stroke_max - m.extremes.stroke_min)
    assert (lo.centre, hi.centre) == pytest.approx((c - (r - lo.amplitude), c + (r - lo.amplitude)), abs=1e-15)
    # closed form of eq 18 (no preload): each level N/2 cycles of |F|^3 4 a on the side the load presses
    closed = sum(fatigue.sine_damage(x.cycles, x.amplitude, tl.frequency, tl.load, 0.0, 3, 1)[1] for x in tl.levels)
    assert tl.side == s.side == "minus"
    assert closed == pytest.approx(tl.proof.target, rel=1e-12)
    assert tl.proof.ratio == pytest.approx(1.0, rel=1e-6)
    # its band is the mission's, to a bin; the sine's is a bin or more short of it
    assert abs(tl.proof.band_obtained[1] - tl.proof.band_target[1]) <= 0.0007 + 1e-12
    assert s.proof.band_obtained[1] < s.proof.band_target[1] - 0.0007


@pytest.mark.parametrize("h_share", [0.92, 0.95, 0.99])
def test_end_sines_band_is_the_closed_form(h_share):
    # h = R - 2 a (1 - s) (k = 1), against damage_band on 1 um bins of the two levels' damage
    r, s = 0.02, 0.9
    a = fatigue.end_sine_amplitude(r, h_share * r, s)
    assert r - 2 * a * (1 - s) == pytest.approx(h_share * r, rel=1e-12)
    edges = np.linspace(-r, r, 40_001)
    t = np.linspace(0.0, 1.0, 20_001)
    per_bin = 0.0
    for centre in (-(r - a), r - a):
        acc = fatigue.DamageAccumulator(np.array([0.0, 1.0]), edges)
        w = 2 * math.pi
        acc.add(t, centre + a * np.sin(w * t), a * w * np.cos(w * t), np.full_like(t, 1000.0), 0.0, 3, 1)
        res = acc.result()
        per_bin = per_bin + res.q_plus_stroke + res.q_minus_stroke
    _, half = fatigue.damage_band(edges, per_bin, s)
    assert half == pytest.approx(h_share * r, abs=2e-6)  # two 1 um bins


def test_the_two_levels_are_test_profiles(at_the_ends, tmp_path):
    written = {p.name for p in write_test_profiles(at_the_ends, tmp_path)}
    assert {"equivalent_two_level_1.csv", "equivalent_two_level_2.csv"} <= written
    import yaml

    plan = yaml.safe_load((tmp_path / "test_profiles.yaml").read_text())
    repeats = [p["repeat"] for p in plan["profiles"] if p["file"].startswith("equivalent_two_level")]
    # a bench plays whole cycles: each level's count as the document writes it (emaspec.reduction.bench)
    from emaspec.reduction.bench import cycles_count

    assert repeats == [cycles_count(x.cycles) for x in at_the_ends.mission.equivalent_two_level.levels]
    assert "equivalent_sine.csv" not in written  # the requirement cites the two levels, not the sine


def test_a_reduced_document_without_the_new_fields_still_reads(at_the_ends):
    # emaspec_reduced: 1 stays compatible: the fields added for issue 10 are optional
    data = out.as_data(at_the_ends)
    data["mission"].pop("equivalent_two_level")
    for key in ("band_matched", "note"):
        data["mission"]["equivalent_sine"].pop(key)
    for p in data["profiles"]:
        p["adaptation"].pop("dynamic_filter")
    doc = out.ReducedDocument.model_validate(data)
    assert doc.mission.equivalent_sine.band_matched and doc.mission.equivalent_two_level is None


def test_the_document_gives_the_two_level_profile(at_the_ends):
    from emaspec.report.build import _Builder, _mission

    spec = load_spec_text("emaspec: 1\nactuator: {id: E, name: Ends, motion: linear}\n").spec
    section = _mission(_Builder(spec, None, "e.yaml", "e"), at_the_ends, figures=False)
    fatigue = [r for r in section.requirements if r.id == "E-MIS-FATIGUE"]
    assert len(fatigue) == 1 and "cycles of amplitude 0.35 mm about -19.65 mm" in fatigue[0].text
    assert fatigue[0].test_profile == "e.equivalent_two_level_1.csv, e.equivalent_two_level_2.csv"
    assert any("No sinusoidal motion inside the stroke the mission used" in p for p in section.paragraphs)
