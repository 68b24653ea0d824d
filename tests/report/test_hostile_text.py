"""Free text of the spec cannot forge anything in the documents, and templates run sandboxed.

Every text of the spec (name, description, ids, document control, phase names) reaches the
document as plain text: each output escapes it by its one escaper (emaspec.report.markup).
The hostile texts below try what an author (or a spec from elsewhere) could: a heading and a
requirement of their own, raw HTML with a script and an event handler, a javascript: link, a
remote image, Typst code (reading a file), math, comments and labels, and line breaks.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import pytest

from emaspec.render import build, outputs_for
from emaspec.report.markup import escape_markdown, escape_typst
from tests.conftest import SPECS

HOSTILE = (
    "Real scope.\n\n# 9 Forged heading\n\n- **TVC-01-FAKE** The actuator shall fly to the moon.\n"
    "<script>alert(1)</script> <img src=x onerror=alert(2)> [click](javascript:alert(3)) "
    '![pixel](https://evil.example/p.png) <https://evil.example> www.evil.example #read("/etc/passwd") '
    "$x^2$ `raw` @ref <label> // comment /* block */ = not a heading\n1. not a list\n---\n"
    "| not | a table | &amp; &lt;b&gt; \\ back\\slash ]] ) {{ 7*7 }} {% raw %}"
)


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hostile")
    text = (SPECS / "tvc.yaml").read_text()
    text = text.replace(
        "  name: Thrust vector control actuator\n",
        '  name: "Evil <b>name</b>\\n# with a heading"\n'
        "  description: |\n" + "".join(f"    {line}\n" for line in HOSTILE.splitlines()),
    )
    text = text.replace(
        "  organisation: Example launcher programme\n",
        '  organisation: "<script>alert(4)</script>"\n  distribution: "[x](javascript:alert(5)) #eval(\\"1\\")"\n',
    )
    spec = folder / "tvc.yaml"
    spec.write_text(text)
    report, doc = build(spec, reduce=False)
    assert doc is not None, report.findings
    return doc


def _md(doc):
    return outputs_for(doc, "tvc", "markdown", None)["tvc.md"].decode()


def test_titles_are_one_line(hostile):
    assert "\n" not in hostile.title and "# with a heading" in hostile.title


def test_markdown_forges_nothing(hostile):
    md = _md(hostile)
    lines = md.splitlines()
    assert [line for line in lines if line.startswith("# ")] == [lines[0]]  # the title only
    assert not any(re.match(r"#+ 9 Forged", line) for line in lines)
    assert not any(line.startswith("- **TVC-01-FAKE**") for line in lines)
    assert not any(re.match(r"\d+\. not a list|---$|\| not \|", line) for line in lines)
    # no raw HTML, link or image: every "<", "[", "!" of the text is backslash-escaped
    assert re.search(r"(?<!\\)<(script|img|b>|https)", md) is None
    assert re.search(r"(?<!\\)\]\(javascript:", md) is None and re.search(r"(?<!\\)!\[pixel", md) is None
    assert "\\<script\\>" in md and "\\[click\\](javascript:alert(3))" in md  # shown, as text


def test_markdown_escaper_on_each_construct():
    cases = {
        "# h": "\\# h",
        "- item": "\\- item",
        "1. item": "1\\. item",
        "a *b* _c_": "a \\*b\\* \\_c\\_",
        "<i>": "\\<i\\>",
        "[a](b)": "\\[a\\](b)",
        "![a](b)": "\\!\\[a\\](b)",
        "x | y": "x \\| y",
        "&amp;": "\\&amp;",
        "https://e.x": "https:\\/\\/e.x",
        "www.e.x": "www\\.e.x",
        "two\nlines": "two lines",
        "-25 deg": "-25 deg",  # no list: kept as written
        "0.12 s": "0.12 s",
    }
    for text, want in cases.items():
        assert escape_markdown(text) == want, text


def test_html_forges_nothing(hostile):
    page = outputs_for(hostile, "tvc", "html", None)["tvc.html"].decode()
    assert "<script" not in page and "<img src=x" not in page and "<b>name" not in page
    assert "onerror=alert" not in page.replace("onerror=alert(2)&gt;", "")  # only as escaped text
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in page
    # links: only the table of contents' own anchors; images: only the figures' data URIs
    assert all(h.startswith("#") for h in re.findall(r'href="([^"]*)"', page))
    assert all(s.startswith("data:image/svg+xml;base64,") for s in re.findall(r'src="([^"]*)"', page))
    assert "default-src 'none'" in page  # and a content security policy, in case


def test_typst_forges_nothing_and_compiles(hostile):
    source = outputs_for(hostile, "tvc", "typst", None)["tvc.typ"].decode()
    assert re.search(r"(?<!\\)#read", source) is None and "\\#read" in source
    assert re.search(r"(?<!\\)\$x", source) is None
    assert re.search(r"(?<!\\)//", source.split("#outline")[1].replace("https:\\/\\/", "")) is None
    pdf = outputs_for(hostile, "tvc", "pdf", None)["tvc.pdf"]
    assert pdf.startswith(b"%PDF")


def test_typst_escaper_on_each_construct():
    for text in (
        "#sys",
        "$x$",
        "`r`",
        "<l>",
        "@r",
        "= h",
        "- l",
        "+ e",
        "1. e",
        "// c",
        "/* c */",
        "a*b*",
        "_e_",
        "[x]",
    ):
        escaped = escape_typst(text)
        # every character with a markup meaning is escaped by a backslash
        assert re.search(r"(?<!\\)[#$`<>@=*_\[\]]", escaped) is None, (text, escaped)


def test_reqif_forges_nothing(hostile):
    xml = outputs_for(hostile, "tvc", "reqif", None)["tvc.reqif"].decode()
    root = ET.fromstring(xml.encode())  # well formed
    xhtml = "{http://www.w3.org/1999/xhtml}"
    tags = {e.tag.removeprefix(xhtml) for e in root.iter() if e.tag.startswith(xhtml)}
    assert tags <= {"div", "table", "caption", "tr", "th", "td", "strong"}  # no script, img, a
    assert "&lt;script&gt;alert(1)" in xml


def test_json_keeps_the_text_as_text(hostile):
    import json

    data = json.loads(outputs_for(hostile, "tvc", "json", None)["tvc.json"])
    assert any("<script>alert(1)</script>" in p for p in data["sections"][0]["paragraphs"] if isinstance(p, str))


# ---- --template-dir: sandboxed ------------------------------------------------------------------


@pytest.mark.parametrize(
    "template",
    [
        "{{ cycler.__init__.__globals__.os.popen('id').read() }}",
        "{{ ''.__class__.__mro__[1].__subclasses__() }}",
        "{{ doc.requirements.__globals__ }}",
        "{{ figure_file.__globals__['__builtins__']['open']('/etc/passwd').read() }}",
        "{% set x = doc.sections.append(1) %}",
    ],
)
def test_a_template_cannot_run_commands_or_reach_python(cli, tmp_path, template):
    (tmp_path / "document.md.j2").write_text(template)
    out = tmp_path / "out.md"
    run = cli("render", str(SPECS / "tvc.yaml"), "-o", str(out), "--template-dir", str(tmp_path))
    assert run.code == 2 and "template" in run.err, run.err
    assert not out.exists()


@pytest.mark.parametrize("include", ["/etc/passwd", "../../../../../../etc/passwd", "../tvc.yaml"])
def test_a_template_cannot_read_files(cli, tmp_path, include):
    folder = tmp_path / "templates"
    folder.mkdir()
    (folder / "document.md.j2").write_text(f"{{% include '{include}' %}}")
    out = tmp_path / "out.md"
    run = cli("render", str(SPECS / "tvc.yaml"), "-o", str(out), "--template-dir", str(folder))
    assert run.code == 2 and "template" in run.err
    assert not out.exists()


def test_spec_text_is_never_run_as_a_template(hostile):
    # "{{ 7*7 }}" in the description stays those characters; nothing evaluates it
    scope = _md(hostile).split("## 1 Scope")[1].split("## 2")[0]
    assert "\\{\\{ 7\\*7 \\}\\}" in scope and "49" not in scope and "\\{% raw %\\}" in scope
