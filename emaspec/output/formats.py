"""Findings to text in the formats CI systems read. Each format is a contract (README).

- text: ``file:line:col: [level] CODE message (value, limit, unit)``, then a summary line
- parsable: ``file:line:col: [level] message (CODE)``, yamllint's parsable form, no summary
- github: workflow commands, ``::error file=F,line=L,col=C,title=CODE::message``
- json: one document with every finding and a summary
- sarif: SARIF 2.1.0, one run, the rules that fired in ``tool.driver.rules``
- junit: one test case per spec file, failed when the file fails the check

Text from the spec (a key, a file name) can hold a newline or a control character; in a
line format it would forge a second finding, in XML it would make the document invalid.
:func:`one_line` escapes it once for every format that is read line by line or as XML;
JSON and SARIF escape through json.dumps.
"""

from __future__ import annotations

import re
from collections.abc import Callable

from emaspec import __version__
from emaspec.checks import RULES
from emaspec.checks.findings import Finding
from emaspec.runner import Report

FORMATS = ("text", "parsable", "github", "json", "sarif", "junit")


def render(report: Report, fmt: str, colour: bool = False) -> str:
    """The report in format ``fmt`` (one of FORMATS), ending with a newline unless empty.

    ``colour``: the level words of the text format in ANSI colours (a terminal: emaspec.commands.
    wants_colour); every other format is read by a program and never has them.
    """
    if colour and fmt == "text":
        return _text(report, colour=True)
    return _RENDERERS[fmt](report)


#: the level words' colours on a terminal: bold red, yellow, cyan (SGR codes)
_COLOURS = {"error": "1;31", "warning": "33", "info": "36"}


_SHORT_ESCAPES = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def _escape_char(ch: str) -> str:
    if ch in _SHORT_ESCAPES:
        return _SHORT_ESCAPES[ch]
    code = ord(ch)
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}" if code < 0x10000 else f"\\U{code:08x}"


# what str.isprintable() refuses: controls, format characters (bidirectional overrides),
# surrogates, private use, unassigned code points (U+FFFE), line and paragraph separators
def one_line(text: str) -> str:
    """``text`` on one line of printable characters: every other character as a Python-style escape.

    The result holds no line break, no control character and nothing XML 1.0 refuses.
    """
    if text.isprintable():
        return text
    return "".join(ch if ch.isprintable() else _escape_char(ch) for ch in text)


def _line(f: Finding, code_last: bool = False, colour: bool = False) -> str:
    """One finding as one line: ``file:line:col: [level] CODE message (numbers)``."""
    where = f"{one_line(f.file)}:{f.line}:{f.column}"
    said = one_line(f.message + f.numbers)
    level = f"\x1b[{_COLOURS[f.level]}m{f.level}\x1b[0m" if colour else f.level
    return f"{where}: [{level}] {said} ({f.code})" if code_last else f"{where}: [{level}] {f.code} {said}"


def summary(report: Report) -> str:
    counts = [(report.count(level), level) for level in ("error", "warning", "info")]
    said = ", ".join(f"{n} {level}{'s' if n != 1 else ''}" for n, level in counts)
    files = len(report.files)
    return f"{said} in {files} file{'s' if files != 1 else ''}"


def _text(report: Report, colour: bool = False) -> str:
    lines = [_line(f, colour=colour) for f in report.findings]
    lines.append(summary(report))
    return "\n".join(lines) + "\n"


def _parsable(report: Report) -> str:
    return "".join(_line(f, code_last=True) + "\n" for f in report.findings)


def _github_escape(text: str, prop: bool = False) -> str:
    """A workflow-command value: one line (one_line), then GitHub's own % escapes."""
    text = one_line(text).replace("%", "%25")
    return text.replace(":", "%3A").replace(",", "%2C") if prop else text


_GITHUB_LEVEL = {"error": "error", "warning": "warning", "info": "notice"}


def _github(report: Report) -> str:
    lines = [
        f"::{_GITHUB_LEVEL[f.level]} file={_github_escape(f.file, True)},line={f.line},col={f.column},"
        f"title={_github_escape(f.code, True)}::{_github_escape(f.message + f.numbers)}"
        for f in report.findings
    ]
    return "".join(line + "\n" for line in lines)


def _finding_dict(f: Finding) -> dict:
    return {
        "code": f.code,
        "level": f.level,
        "file": f.file,
        "line": f.line,
        "column": f.column,
        "message": f.message,
        "rule": f.rule,
        "value": f.value,
        "limit": f.limit,
        "unit": f.unit,
    }


def _json(report: Report) -> str:
    doc = {
        "tool": {"name": "emaspec", "version": __version__},
        "files": [{"file": r.file, "failed": r.failed, "suppressed": r.suppressed} for r in report.files],
        "findings": [_finding_dict(f) for f in report.findings],
        "summary": {
            "errors": report.count("error"),
            "warnings": report.count("warning"),
            "infos": report.count("info"),
            "files": len(report.files),
            "exit_code": report.exit_code,
        },
    }
    return _dumps(doc)


# a lone surrogate (a file name that is not UTF-8, read with surrogateescape) cannot be
# written as UTF-8: JSON carries it as its \u escape
_SURROGATE = re.compile("[\ud800-\udfff]")


def _dumps(doc: dict) -> str:
    import json  # here: the text formats, the common ones, do without its import

    text = json.dumps(doc, indent=2, ensure_ascii=False)
    return _SURROGATE.sub(lambda m: f"\\u{ord(m.group()):04x}", text) + "\n"


_SARIF_LEVEL = {"error": "error", "warning": "warning", "info": "note"}


def _sarif(report: Report) -> str:
    fired = sorted({f.code for f in report.findings})
    index = {code: i for i, code in enumerate(fired)}
    rules = [
        {
            "id": code,
            "name": RULES[code].name,
            "shortDescription": {"text": RULES[code].summary()},
            "fullDescription": {"text": RULES[code].doc()},
            "defaultConfiguration": {"level": _SARIF_LEVEL[RULES[code].level]},
        }
        for code in fired
    ]
    results = [
        {
            "ruleId": f.code,
            "ruleIndex": index[f.code],
            "level": _SARIF_LEVEL[f.level],
            "message": {"text": f.message + f.numbers},
            "locations": [
                {
                    "physicalLocation": {
                        "artifactLocation": {"uri": f.file.replace("\\", "/")},
                        "region": {"startLine": f.line, "startColumn": f.column},
                    }
                }
            ],
        }
        for f in report.findings
    ]
    doc = {
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [{"tool": {"driver": {"name": "emaspec", "version": __version__, "rules": rules}}, "results": results}],
    }
    return _dumps(doc)


def _junit(report: Report) -> str:
    from html import escape  # here: the other formats do without its import

    failures = sum(r.failed for r in report.files)
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<testsuites name="emaspec" tests="{len(report.files)}" failures="{failures}" errors="0">',
        f'  <testsuite name="emaspec check" tests="{len(report.files)}" failures="{failures}" errors="0" skipped="0">',
    ]
    for r in report.files:
        out.append(f'    <testcase classname="emaspec.check" name="{escape(one_line(r.file))}" time="0">')
        body = "\n".join(_line(f) for f in r.findings)
        if r.failed:
            n = sum(f.level == "error" for f in r.findings)
            out.append(f'      <failure message="{n} error(s)" type="emaspec">{escape(body)}</failure>')
        elif body:
            out.append(f"      <system-out>{escape(body)}</system-out>")
        out.append("    </testcase>")
    out += ["  </testsuite>", "</testsuites>"]
    return "\n".join(out) + "\n"


_RENDERERS: dict[str, Callable[[Report], str]] = {
    "text": _text,
    "parsable": _parsable,
    "github": _github,
    "json": _json,
    "sarif": _sarif,
    "junit": _junit,
}
