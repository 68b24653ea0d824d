"""Escaping the document's text for each output: the one mechanism every renderer uses.

The document model holds plain text only (emaspec.report.model), much of it written by
whoever wrote the spec. Each output format has one escaper here; the templates apply it to
every value they print (the jinja2 ``finalize`` hook in emaspec.report.render, HTML's
autoescape), and the ReqIF writer applies the XHTML one. What a template or filter makes
as markup on purpose is a ``markupsafe.Markup`` and passes unescaped; nothing else does.

- Markdown (CommonMark/GFM): every character that opens an inline construct (emphasis,
  code, links and images, raw HTML, entities, tables, math, strike-through, autolinks) is
  backslash-escaped, and a text that would open a block (heading, list, quote, rule) at
  the start of a line has its marker escaped; text is always on one line.
- Typst: every markup character is backslash-escaped (code ``#``, math ``$``, raw, labels,
  references, comments, headings, lists, URLs), text on one line.
- HTML and XHTML: ``& < > " '`` as entities (markupsafe; the XML escaper also for ReqIF).
"""

from __future__ import annotations

import re

from markupsafe import Markup
from markupsafe import escape as _html_escape

from emaspec.report.model import Inline, Strong

FORMATS = ("markdown", "typst", "html", "xhtml")


def one_line(text: str) -> str:
    """Every run of white space (newlines included) one space: text can never start a new line.

    The spaces that join on one line (the thin space grouping a number's digits, the no-break
    spaces) are kept: "20 000" is one number, not two words.
    """
    return re.sub(r"[^\S\u2009\u202f\u00a0]+", " ", str(text))


_MD_INLINE = re.compile(r"([\\`*_{}\[\]<>#+!|~&$^@])")
# what opens a block at the start of a line once the inline characters are escaped: a bullet
# ("- "), an ordered item ("1. ", "1) ") or a rule ("- - -"); "-25 deg" or "0.2 s" open none
_MD_BLOCK_START = re.compile(r"^(?:-(?=\s|$)|\d{1,9}(?=[.)](?:\s|$))|-(?=[ \t]*-[ \t]*-[- \t]*$))")


def escape_markdown(text: str) -> str:
    """Plain text as Markdown that renders as that text and nothing else."""
    t = _MD_INLINE.sub(r"\\\1", one_line(text))
    t = re.sub(r"(?i)\b(www)\.", r"\1\\.", t).replace("://", ":\\/\\/")  # no GFM autolink
    m = _MD_BLOCK_START.match(t)
    if m:
        t = f"\\{t}" if t.startswith("-") else f"{t[: m.end()]}\\{t[m.end() :]}"
    return t


_TYPST_SPECIAL = re.compile(r"([\\#*_`$<>@\[\]~/=+\-.])")


# a spec path (``dynamics.harmonic.bands[0].gain.min``): at least three names joined by dots; a file
# name (``aileron.yaml``) or a version has fewer, and never breaks
_PATH = re.compile(r"[A-Za-z_][\w-]*(?:\[\d+\])*(?:\.[A-Za-z_][\w-]*(?:\[\d+\])*){2,}")
# where a line may break inside a spec path: after a dot that a name follows
_PATH_BREAK = re.compile(r"(?<=\.)(?=[A-Za-z_])")
# a line-break opportunity that prints nothing: a space too thin to see, which a PDF's text layer
# does not carry (a zero-width space would be there, and a search across it fails)
TYPST_BREAK = "#h(0.01pt)"


def escape_typst(text: str) -> str:
    """Plain text as Typst markup that typesets as that text.

    A long spec path (``dynamics.harmonic.bands[0].gain.min``) may wrap after its dots in a
    narrow table column (TYPST_BREAK: nothing in the PDF's text); nothing else gains a break.
    """
    t = one_line(text)
    out, at = [], 0
    for m in _PATH.finditer(t):
        out.append(_escape_typst(t[at : m.start()]))
        out.append(TYPST_BREAK.join(_escape_typst(part) for part in _PATH_BREAK.split(m.group(0))))
        at = m.end()
    out.append(_escape_typst(t[at:]))
    return "".join(out)


def _escape_typst(text: str) -> str:
    # a digit group's thin space as a narrow no-break one: the same width, and a number never
    # breaks across lines or stretches with the justification
    return _DIGIT_GROUP.sub("\u202f", _TYPST_SPECIAL.sub(r"\\\1", text))


_DIGIT_GROUP = re.compile(r"(?<=\d)\u2009(?=\d)")


def escape_typst_string(text: str) -> str:
    """Text inside a Typst string literal ("...")."""
    return str(text).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n").replace("\r", "\\r")


def escape_html(text: str) -> str:
    return str(_html_escape(str(text)))


def escape_xhtml(text: str) -> str:
    """Text as XML character data or attribute value (ReqIF XHTML)."""
    return (
        str(text)
        .replace("&", "&amp;")
        .replace("<", "&lt;")
        .replace(">", "&gt;")
        .replace('"', "&quot;")
        .replace("'", "&#39;")
    )


ESCAPE = {"markdown": escape_markdown, "typst": escape_typst, "html": escape_html, "xhtml": escape_xhtml}
_STRONG = {
    "markdown": "**{}**",
    "typst": "*{}*",
    "html": "<strong>{}</strong>",
    "xhtml": "<xhtml:strong>{}</xhtml:strong>",
}


def inline(fmt: str, value: Inline) -> Markup:
    """A model text (plain, or runs of plain and Strong) escaped for ``fmt``, its emphasis as markup."""
    escape = ESCAPE[fmt]
    if isinstance(value, Markup):
        return value
    if isinstance(value, tuple):
        parts = []
        for p in value:
            if isinstance(p, Strong):
                inner = escape(p.text)
                parts.append(_STRONG[fmt].format(inner) if inner else "")
            else:
                parts.append(escape(p))
        return Markup("".join(parts))
    return Markup(escape("" if value is None else value))


def code(fmt: str, text: str) -> Markup:
    """Text as inline code: a Markdown code span (fence longer than any backtick run), Typst raw, HTML code."""
    text = one_line(text)
    if fmt == "markdown":
        fence = "`" * (max((len(r) for r in re.findall(r"`+", text)), default=0) + 1)
        pad = " " if text.startswith("`") or text.endswith("`") else ""
        return Markup(f"{fence}{pad}{text}{pad}{fence}")
    if fmt == "typst":
        return Markup(f'#raw("{escape_typst_string(text)}")')
    return Markup(f"<code>{escape_html(text)}</code>")
