"""The rendered document's F_RMC requirement, rainflow tables and load-spectrum figures (issue 14 item 3).

The reference for every number shown is the reduced document itself (written by
``emaspec reduce``, read back as the renderer reads it): the document must show its values,
not recompute them, and the cycle counts to the digit (whole and half cycles).
"""

from __future__ import annotations

import math

import pytest
import yaml

import emaspec
from emaspec.reduced import to_yaml
from emaspec.reduction import reduce_spec
from emaspec.render import build, load_reduced, outputs_for
from emaspec.report import spectra
from emaspec.report.display import _g, show, superscript
from emaspec.report.markup import escape_markdown
from emaspec.spec.ids import requirement_ids
from tests.conftest import SPECS


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """(the reduced document's data as written, the rendered document built from that file)."""
    d = emaspec.compute_drivers(SPECS / "aileron.yaml", verify=False)
    reduced = reduce_spec(d.check.loaded.spec, SPECS / "aileron.yaml", d.dynamics)
    path = tmp_path_factory.mktemp("reduced") / "aileron.reduced.yaml"
    path.write_text(to_yaml(reduced), encoding="utf-8")
    report, doc = build(SPECS / "aileron.yaml", reduced=load_reduced(path), figures=False)
    assert doc is not None, report.findings
    return yaml.safe_load(path.read_text(encoding="utf-8")), doc


def _section(doc, title):
    return next(s for s in doc.sections for s in (s, *s.subsections) if s.title == title)


def _table(section, start):
    return next(t for t in section.tables if t.title.startswith(start))


def test_rating_requirement_shows_the_reduced_value(written):
    data, doc = written
    dl = data["mission"]["dynamic_load"]
    # ISO 3408-5: L10 = (C_a / F_m)^3 10^6 rev, so C_a = F_m (L / 10^6)^(1/3); the written figures
    # (6 significant digits each) agree with it to their rounding
    assert dl["rating"] == pytest.approx(dl["f_rmc"] * (dl["revolutions"] / 1e6) ** (1 / 3), rel=2e-6)
    (req,) = [r for r in doc.requirements() if r.id == "AIL-01-TRN-DYNAMIC-LOAD"]
    assert req.value == show(dl["rating"], "N") and req.bound == "at least" and req.si == dl["rating"]
    assert req.text.count(" shall ") == 1
    assert f"at least {show(dl['rating'], 'N')}" in req.text
    assert f"F_RMC = {show(dl['f_rmc'], 'N')}" in req.text and f"{_g(dl['revolutions'])} screw revolutions" in req.text
    assert req.derived_from == ("AIL-01-LIFE-FLIGHTS",)
    # the screw the spec states (transmission.dynamic_load_rating: 30 kN): its L10 and margin
    life = (30e3 / dl["f_rmc"]) ** 3 * 1e6  # ISO 3408-5 at the equivalent load [revolutions]
    assert f"has C_a = {show(30e3, 'N')}: L10 = {_g(life)} revolutions" in req.rationale
    assert f"a margin of {100 * (30e3 / dl['rating'] - 1):+.1f} % on the rating" in req.rationale
    # its verification-matrix row and its traceability entry
    md = outputs_for(doc, "aileron", "markdown", None)["aileron.md"].decode()
    (row,) = [line for line in md.splitlines() if line.startswith("| AIL-01-TRN-DYNAMIC-LOAD | analysis | ")]
    # conditions: the equivalent load and revolutions it is analysed at; acceptance: the catalogue C_a against the value
    assert escape_markdown(f"F_RMC = {show(dl['f_rmc'], 'N')} over {_g(dl['revolutions'])} revolutions") in row
    assert escape_markdown(f"rating C_a (ISO 3408-5) is at least {show(dl['rating'], 'N')}") in row
    assert md.count("AIL-01-TRN-DYNAMIC-LOAD") >= 3  # the requirement, the matrix, the trace
    # the identifier is one the spec's id check knows (a user id that collides is refused)
    assert "AIL-01-TRN-DYNAMIC-LOAD" in {r.id for r in requirement_ids(doc_spec())}


def doc_spec():
    return emaspec.compute_drivers(SPECS / "aileron.yaml", verify=False).check.loaded.spec


def test_dynamic_load_table_per_phase_and_life(written):
    data, doc = written
    t = _table(_section(doc, "Mission profiles"), "Equivalent dynamic load")
    rows = {r[0]: r for r in t.rows}
    life = data["mission"]["dynamic_load"]
    assert rows["life"][4:] == (show(life["f_rmc"], "N"), show(life["rating"], "N"))
    assert rows["life"][3] == _g(life["revolutions"])
    for p in data["profiles"]:
        for ph in p["phases"]:
            row = rows[f"{p['id']}: {ph['phase']}"]
            assert row[4] == show(ph["dynamic_load"]["f_rmc"], "N")
            assert row[5] == show(ph["dynamic_load"]["rating"], "N")
    assert len(t.rows) == 2 + sum(len(p["phases"]) for p in data["profiles"])


@pytest.mark.parametrize(("what", "unit"), [("load", "N"), ("stroke", "m")])
def test_spectrum_tables_to_the_digit(written, what, unit):
    data, doc = written
    c = data["mission"]["cycles"][what]
    t = _table(_section(doc, "Mission profiles"), f"Rainflow count of the actuator {what}")
    by_range: dict[int, float] = {}
    for i, _j, n in c["cells"]:
        by_range[int(i)] = by_range.get(int(i), 0.0) + n
    assert [r[0] for r in t.rows] == [
        f"{show(c['range_edges'][k], unit)} to {show(c['range_edges'][k + 1], unit)}" for k in sorted(by_range)
    ]

    def number(text):
        return float(text.replace("\u2009", ""))

    # the counts shown parse back to the document's exactly (whole and half cycles)
    assert [number(r[1]) for r in t.rows] == [by_range[k] for k in sorted(by_range)]
    assert [number(r[2]) for r in t.rows] == [c["spectrum"][k] for k in sorted(by_range)]
    assert number(t.rows[0][2]) == c["cycles"]  # the spectrum's first edge (0) counts every cycle
    # the bin width stated exactly (a power of two in SI units)
    assert f"(2{superscript(int(math.log2(c['width'])))} {unit})" in t.title


def test_bin_edges_are_stated(written):
    data, doc = written
    text = " ".join(_section(doc, "Mission profiles").paragraphs)
    for what, unit in (("load", "N"), ("stroke", "m")):
        c = data["mission"]["cycles"][what]
        assert f"the {what}'s ({spectra.count(c['cycles'])} cycles)" in text
        assert f"w = {spectra.width_text(c['width'], unit)} (edges k w, k = 0 to 32)" in text
    assert "(edges (k − 16) w)" in text


def test_count_is_exact():
    # ASTM E1049-85 counts half cycles 0.5: a count is a multiple of 0.5, written in full
    assert spectra.count(3.5) == "3.5"
    assert spectra.count(1234567.0) == "1\u2009234\u2009567"
    assert spectra.count(0.5) == "0.5"
    assert spectra.width_text(2.0**-9, "m") == "1.953 mm (2⁻⁹ m)"
    assert spectra.width_text(1024.0, "N") == "1.024 kN (2¹⁰ N)"


def test_no_rating_without_revolutions(written):
    """A rotary actuator or a linear one without a screw lead: F_RMC shown, no rating required."""
    from emaspec.reduced import ReducedDocument

    data, _doc = written
    changed = {**data, "mission": {**data["mission"]}}
    changed["mission"]["dynamic_load"] = {**data["mission"]["dynamic_load"], "revolutions": None, "rating": None}
    report, doc = build(SPECS / "aileron.yaml", reduced=ReducedDocument.model_validate(changed), figures=False)
    assert doc is not None, report.findings
    assert "AIL-01-TRN-DYNAMIC-LOAD" not in {r.id for r in doc.requirements()}
    row = _table(_section(doc, "Mission profiles"), "Equivalent dynamic load").rows[0]
    assert row[0] == "life" and row[3] == "—" and row[5] == "—"


def test_a_given_id_may_not_take_the_ratings(cli, tmp_path):
    """The derived identifier is one the duplicate check knows: a spec id equal to it is a located error."""
    import shutil

    shutil.copytree(SPECS / "profiles", tmp_path / "profiles")
    text = (SPECS / "aileron.yaml").read_text()
    text = text.replace("  equivalents:\n", "  equivalents:\n    sine_id: AIL-01-TRN-DYNAMIC-LOAD\n", 1)
    (tmp_path / "aileron.yaml").write_text(text)
    run = cli("check", str(tmp_path / "aileron.yaml"))
    assert run.code == 1 and "EMA-SPEC-017" in run.out and "AIL-01-TRN-DYNAMIC-LOAD" in run.out


def test_bin_widths_and_edges_are_written_exactly():
    # six digits made 2^-9 m "0.00195312": the edges k w were then off their multiples
    from emaspec.reduced import _round

    for n in (-40, -9, 0, 13):
        w = 2.0**n
        assert _round(w) == w
        assert [_round(k * w) for k in range(33)] == [k * w for k in range(33)]
        assert float(repr(_round(w))) == w  # what YAML and JSON write reads back the same
    assert _round(0.1234567) == 0.123457  # other numbers keep six significant digits
    assert _round(1 / 3) == 0.333333
