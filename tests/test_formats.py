"""Finding reports cannot be forged by text from the spec, and every XML report is XML 1.0."""

from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET

from hypothesis import given, settings
from hypothesis import strategies as st

from emaspec.checks.findings import Finding
from emaspec.output.formats import FORMATS, one_line, render
from emaspec.runner import CheckOptions, FileReport, Report, check_paths

# XML 1.0 (Fifth Edition) section 2.2, production [2] Char; written out here, independent
# of the code under test
_XML_CHAR = re.compile("^[\t\n\r\x20-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]*$")
LINE_FORMATS = ("text", "parsable", "github")


def _report(message: str, file: str = "spec.yaml") -> Report:
    finding = Finding("EMA-SPEC-005", "error", file, 2, 3, message, "spec.unknown-key")
    return Report((FileReport(file, (finding,)),))


def _assert_strict_xml(text: str) -> None:
    assert _XML_CHAR.match(text), "a character outside XML 1.0's Char production"
    ET.fromstring(text.encode("utf-8"))  # expat: well-formed, strict XML 1.0


def test_a_key_with_a_newline_forges_no_line(tmp_path):
    spec = tmp_path / "forge.yaml"
    key = "x\\n/etc/x.yaml:1:1: [error] EMA-FAKE\\x01\\uFFFE"
    spec.write_text(f'emaspec: 1\nactuator: {{id: A, name: n, motion: linear, "{key}": 1}}\n')
    report = check_paths([spec], CheckOptions(use_config=False))
    assert report.findings[0].message.count("\n") == 1  # the finding itself holds the raw key
    for fmt in LINE_FORMATS:
        lines = render(report, fmt).splitlines()
        finding_lines = [line for line in lines if "EMA-SPEC-005" in line]
        assert len(finding_lines) == 1 and "EMA-FAKE" in finding_lines[0], fmt
        assert not any(line.startswith("/etc/x.yaml") for line in lines), fmt
    _assert_strict_xml(render(report, "junit"))
    assert json.loads(render(report, "json"))["findings"][0]["message"] == report.findings[0].message


def test_one_line_escapes_as_python_does():
    assert one_line("a\nb\tc\x01\ufffe\u202e\u2028é") == "a\\nb\\tc\\x01\\ufffe\\u202e\\u2028é"
    assert one_line("plain: [text] 5 mm, Élévateur") == "plain: [text] 5 mm, Élévateur"


@settings(max_examples=200, derandomize=True, deadline=None)
@given(message=st.text(), file=st.text(min_size=1))
def test_no_text_breaks_a_report(message, file):
    # any spec text in the message and in the file name: one line a finding in the line
    # formats, a valid XML 1.0 JUnit, JSON that round-trips
    report = _report(message, file)
    for fmt in LINE_FORMATS:
        out = render(report, fmt)
        body = out.splitlines()
        assert len(body) == (2 if fmt == "text" else 1), fmt
        assert all(line.isprintable() for line in body), fmt
    _assert_strict_xml(render(report, "junit"))
    for fmt in ("json", "sarif"):
        json.loads(render(report, fmt))
    assert set(FORMATS) == {*LINE_FORMATS, "junit", "json", "sarif"}


def test_a_file_name_that_is_not_utf8_is_written_in_every_format():
    # os.fsdecode(b"\xff.yaml") holds a lone surrogate: every format must still encode as UTF-8
    report = _report("m", "\udcff.yaml")
    for fmt in FORMATS:
        out = render(report, fmt)
        out.encode("utf-8")
        if fmt in ("json", "sarif"):
            json.loads(out)
    _assert_strict_xml(render(report, "junit"))
