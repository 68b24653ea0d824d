"""The document reads as one (issue 20 item 9): one number format, units on every numeric column,
one count of the severe points, legends by requirement ID, a split table marked continued, a PDF
whose text finds what it prints, figures as deterministic SVG."""

from __future__ import annotations

import re
from io import BytesIO

import pytest

from emaspec.render import build, outputs_for
from emaspec.report import display, drawing, spectra
from emaspec.report import figures as F
from emaspec.report.markup import escape_typst
from emaspec.report.model import plain
from tests.conftest import SPECS

# a number in e-notation as Python's "g" format writes one (1.56e+14, 2e-05; Markdown escapes the "+"):
# the sign is what tells it from a hexadecimal digest's digits (the attachments' SHA-256)
E_NOTATION = re.compile(r"\d(?:\.\d+)?e\\?[+-]\d")
# a table cell that is a bare number or a range of two (no unit): "0.7797", "20 000", "1–25", "1.5 × 10⁹"
NUMBER = r"[-−+]?\d[\d\u2009]*(?:\.\d+)?(?: × 10[⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+)?"
BARE = re.compile(rf"{NUMBER}(?:–{NUMBER})?")
# what says a column's or a row's unit: "[kN]", "[-]", "(dimensionless)"
UNIT = re.compile(r"\[[^\]]+\]|\(dimensionless\)")


@pytest.fixture(scope="module")
def texts(docs):
    """Each document's Markdown, HTML and PDF text (the PDF's as a reader's search sees it)."""
    pypdf = pytest.importorskip("pypdf")  # StrictDoc's dependency, in the test extra
    out = {}
    for name, doc in docs.items():
        md = outputs_for(doc, name, "markdown", None)[f"{name}.md"].decode()
        html = outputs_for(doc, name, "html", None)[f"{name}.html"].decode()
        pdf = pypdf.PdfReader(BytesIO(outputs_for(doc, name, "pdf", None)[f"{name}.pdf"]))
        out[name] = {"markdown": md, "html": html, "pdf": "\n".join(p.extract_text() for p in pdf.pages)}
    return out


# ---- the number format ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("x", "shown"),
    [
        (0.7797, "0.7797"),
        (4485.2, "4\u2009485"),
        (12345.0, "12\u2009340"),  # four significant digits, then grouped
        (999.96, "1\u2009000"),
        (1.56e14, "1.56 × 10¹⁴"),
        (-3.2e-6, "-3.2 × 10⁻⁶"),
        (0.0001234, "0.0001234"),
        (2.921e8, "292\u2009100\u2009000"),
        (1e9, "1 × 10⁹"),
        (0.0, "0"),
    ],
)
def test_one_number_format(x, shown):
    assert display._g(x) == shown
    assert not E_NOTATION.search(display._g(x))


def test_damage_integrals_carry_their_unit():
    # paper eq 17: Q = integral |F|^j |V|^k dt, in N^j (m/s)^k s (emaspec.physics.fatigue)
    assert display.damage_integral(1.56e14, 3, 1, "N", "m") == "156\u2009000 kN³·m"  # 1.56e14 N³·m
    assert display.damage_integral(1.539e7, 1, 1, "N", "m") == "15\u2009390\u2009000 N·m"
    assert display.damage_integral(5e3, 3, 1, "N*m", "rad") == "5\u2009000 (N·m)³·rad"
    assert display.damage_integral(5e3, 3, 2, "N", "m") == "5\u2009000 N³·m²·s⁻¹"  # (m/s)² s


def test_no_e_notation_in_any_document_text(texts):
    for name, by_format in texts.items():
        for fmt, text in by_format.items():
            found = E_NOTATION.findall(text)
            assert not found, (name, fmt, found[:5])


def test_counts_are_grouped(texts):
    md = texts["aileron"]["markdown"]
    # a number (not the tail of one written with plain spaces in the spec's own text) and what it counts
    count = r"(?<![\d\u2009.,])(?<!\d )(\d[\d\u2009]*) (samples|flights|cycles|occurrences|revolutions)\b"
    counted = re.findall(count, md)
    assert counted
    for number, _what in counted:
        assert number == display.grouped(int(number.replace("\u2009", ""))), number
    assert "44\u2009850 samples" in md and "(20\u2009000 flights)" in md


def test_every_numeric_column_says_its_unit(docs):
    """A column of bare numbers has its unit in the header (or says dimensionless), or each row in
    its label; a row number (#) is no quantity."""
    for name, doc in docs.items():
        for t in doc.tables():
            for c, header in enumerate(t.columns):
                if header == "#" or UNIT.search(header):
                    continue
                for row in t.rows:
                    cell = plain(row[c])
                    if BARE.fullmatch(cell.split(" (", 1)[0]) and not UNIT.search(cell):
                        assert UNIT.search(plain(row[0])), (name, t.caption, header, cell)


def test_damage_table_units(docs):
    t = next(t for t in docs["aileron"].tables() if t.title.startswith("Damage over the life"))
    fatigue, wear = t.rows
    assert fatigue[1].endswith(" kN³·m") and fatigue[2].endswith(" kN³·m")
    assert wear[1].endswith(" N·m") and wear[2].endswith(" N·m")


# ---- one count of the severe points ---------------------------------------------------------


def test_severe_points_counted_in_one_place(docs, monkeypatch):
    """The table lists the heaviest of the mission's severe points and the Van de Straete figure
    draws every one: both say how many there are from the same selection."""
    doc = docs["aileron"]
    table = next(t for t in doc.tables() if t.title.startswith("Severe points"))
    listed, total = map(int, re.search(r"the (\d+) of largest load of (\d+)", table.title).groups())
    assert len(table.rows) == listed == spectra.SEVERE_POINTS_LISTED < total
    drawn, _doc = _drawn("aileron", monkeypatch)
    (vds,) = [call for call in drawn if call[0] is F.van_de_straete]
    assert len(vds[1][0]) == total  # every severe point a curve
    assert f"the mission's {total} severe points" in vds[2]


# ---- legends and captions -------------------------------------------------------------------


def _drawn(name: str, monkeypatch) -> list[tuple]:
    """Every figure the document of ``name`` asks for: (function, its arguments, the figure's title),
    nothing drawn."""
    from emaspec.report import document_figures

    calls = []

    def record(ident, title, draw, *args, **kwargs):
        calls.append((draw, args, title))
        return document_figures.Figure(ident, title, f"{ident}.svg", b"<svg/>", "svg")

    monkeypatch.setattr(document_figures, "figure", record)
    _report, doc = build(SPECS / f"{name}.yaml", figures=True)
    assert doc is not None
    monkeypatch.undo()
    return calls, doc


@pytest.fixture(scope="module")
def tvc_figured():
    mp = pytest.MonkeyPatch()
    try:
        yield _drawn("tvc", mp)
    finally:
        mp.undo()


@pytest.fixture(scope="module")
def tvc_drawn(tvc_figured):
    return tvc_figured[0]


@pytest.fixture(scope="module")
def tvc_doc(tvc_figured):
    """The TVC document, its figures drawn for real (SVG)."""
    calls, doc = tvc_figured
    drawn = {}
    for draw, args, title in calls:
        drawn[title] = F.svg(draw, *args)
    import dataclasses

    def section(s):
        figs = tuple(dataclasses.replace(f, data=drawn[f.title]) for f in s.figures)
        return dataclasses.replace(s, figures=figs, subsections=tuple(section(x) for x in s.subsections))

    return dataclasses.replace(doc, sections=tuple(section(s) for s in doc.sections))


def test_legends_name_requirements_by_identifier(docs, tvc_drawn):
    ids = {r.id for r in docs["tvc"].requirements()}
    (region,) = [args for draw, args, _ in tvc_drawn if draw is F.pass_region]
    labels = [label for label, _mask in region[0].boundaries]
    assert labels and all(label in ids for label in labels), labels
    (steps,) = [args for draw, args, _ in tvc_drawn if draw is F.step_traces]
    assert steps[2] and all(n in ids for n in steps[2]), steps[2]


def test_captions_do_not_repeat_themselves(docs):
    for doc in docs.values():
        for f in doc.figures():
            inside = re.findall(r"\(([^()]{12,})\)", f.title)
            assert len(inside) == len(set(inside)), f.title


# ---- the PDF's text -------------------------------------------------------------------------


def test_pdf_text_has_no_zero_width_space_and_finds_the_spec_file(texts):
    for name, by_format in texts.items():
        pdf = by_format["pdf"]
        assert "\u200b" not in pdf, name
        printed = by_format["markdown"].count(f"{name}.yaml")
        assert printed > 10 and pdf.count(f"{name}.yaml") == printed, name


def test_typst_escape_breaks_spec_paths_only():
    t = escape_typst("aileron.yaml:36 and dynamics.harmonic.bands[0].gain.min")
    assert "\u200b" not in t
    assert "aileron\\.yaml:36" in t  # a file name never breaks
    assert t.count("#h(0.01pt)") == 4  # after each dot a name follows


def test_split_table_is_marked_continued(texts):
    pdf = texts["aileron"]["pdf"]
    # the trace runs over more than a page: its caption is repeated there, marked
    assert re.search(r"Table \d+ — Trace \(continued\)", pdf)
    assert "Documents (continued)" not in pdf  # a table that is not split is not


# ---- figures: vector, deterministic ---------------------------------------------------------


def test_figures_are_deterministic_svg(tvc_drawn):
    """Each figure of the document is an SVG, its text as paths, the same bytes drawn twice (and
    in a worker process as here)."""
    for draw, args, _title in tvc_drawn:
        first = F.svg(draw, *args)
        assert first.startswith(b"<?xml") and b"<svg" in first[:400]
        assert b"<text" not in first and b"<dc:date>" not in first
        assert F.svg(draw, *args) == first
    draw, args, _ = tvc_drawn[0]
    with drawing.workers(2):
        assert drawing._result(drawing.draw(F.svg, draw, *args)) == F.svg(draw, *args)
    assert draw(*args).startswith(b"\x89PNG")  # a PNG where one is asked for (drivers --figures)


def test_document_figures_are_svg_files_beside_it(tvc_doc):
    names = {f.name for f in tvc_doc.figures()}
    assert names and all(n.endswith(".svg") for n in names)
    files = outputs_for(tvc_doc, "tvc", "markdown", None)
    assert {f"tvc.{n}" for n in names} <= set(files)
    html = outputs_for(tvc_doc, "tvc", "html", None)["tvc.html"].decode()
    assert html.count('src="data:image/svg+xml;base64,') == len(names)
    typ = outputs_for(tvc_doc, "tvc", "typst", None)["tvc.typ"].decode()
    assert all(f'image("tvc.{n}"' in typ for n in names)
