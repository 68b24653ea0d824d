"""The document model: what every renderer draws from (no rendering, no physics here).

A Document is sections numbered as the procurement specifications suppliers receive
(MIL-STD-961: 1 Scope, 2 Applicable documents, 3 Requirements, 4 Verification, 5 Packaging,
6 Notes), each holding paragraphs, tables, figures and requirements, and its document
control (number, revision, status, signatures, revision history) for the title block.

Every text here is plain text, whatever its origin (the spec's free text included): each
renderer escapes it for its own output (emaspec.report.markup). The only markup the model
carries is structural: ``Strong`` runs inside an ``Inline`` (the governing candidate in bold).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Strong:
    """Text set in bold (the governing figure among its candidates, as the paper underlines it)."""

    text: str


# A paragraph or a table cell: plain text, or runs of plain and strong text.
Inline = str | tuple[str | Strong, ...]


def plain(text: Inline) -> str:
    """The text of an Inline without its emphasis."""
    return text if isinstance(text, str) else "".join(p if isinstance(p, str) else p.text for p in text)


@dataclass(frozen=True)
class Requirement:
    """One requirement: an ID valid as an XML ID, one "shall" sentence, and its trace."""

    id: str
    text: str
    value: str  # the value with its display unit, e.g. "0.12 s"; "" where the text carries it
    unit: str  # the display unit of ``value`` ("mm/s", "deg", "kN"), "" if none
    bound: str  # "at most", "at least", "equal to", or ""
    rationale: str
    verification: str  # "test", "analysis", "inspection"
    source: str  # spec path, e.g. dynamics.steps[0].response_time
    line: int  # line of the spec file
    derivation: str  # the paper equation or "stated"
    test_profile: str = ""  # the equivalent test profile to use, where one applies
    acceptance: str = ""  # the acceptance criterion of that test
    quantity: str = ""  # what it bounds, e.g. "speed at the actuator output"
    si: float | tuple[float, ...] | None = None  # the value in SI units, for comparisons
    si_unit: str = ""  # "m/s", "rad", "N*m", "s", "-" ...
    severity: int = 0  # +1: a higher value is more demanding; -1: a lower one; 0: neither
    derived_from: tuple[str, ...] = ()  # identifiers of the requirements it is derived from
    # the test (or analysis, inspection) set-up: demand, frequency points, load, temperature, duration
    conditions: str = ""


@dataclass(frozen=True)
class Candidate:
    """A figure that could have set a requirement's value, and the requirement that covers it."""

    id: str  # stable: the requirement's id and the candidate's source
    requirement: str  # the requirement that governs (covers) it
    quantity: str
    value: str
    source: str  # the spec path or derivation it comes from
    derivation: str
    governs: bool  # the candidate whose value the requirement takes
    # not covered by the requirement, and not its source: a value shown for information only (the
    # paper's bounds the verification fails, a filtered mission's extreme: emaspec.report.limits)
    informative: bool = False


@dataclass(frozen=True)
class Table:
    title: str
    columns: tuple[str, ...]
    rows: tuple[tuple[Inline, ...], ...]
    number: int = 0  # "Table 3": numbered in reading order by the builder
    informative: bool = False  # analysis or data shown for information, not a requirement

    @property
    def caption(self) -> str:
        title = f"{self.title} (informative)" if self.informative else self.title
        return f"Table {self.number} — {title}" if self.number else title


FIGURE_MEDIA = {"svg": "image/svg+xml", "png": "image/png"}


@dataclass(frozen=True)
class Figure:
    """A figure: ``name`` is its file name beside the document (``fig-bode.svg``), ``data`` its bytes
    in ``format`` ("svg", vector graphics, or "png")."""

    id: str
    title: str
    name: str
    data: bytes = field(repr=False)
    format: str = "svg"
    number: int = 0
    informative: bool = True  # a figure draws an analysis: never a requirement

    @property
    def media_type(self) -> str:
        """The file's media type, for a data URI (HTML)."""
        return FIGURE_MEDIA[self.format]

    @property
    def caption(self) -> str:
        title = f"{self.title} (informative)" if self.informative else self.title
        return f"Figure {self.number} — {title}" if self.number else title


# the title of the table that lists Document.attachments (section 4); ReqIF writes each as an object instead
ATTACHMENTS_TABLE = "Attachments"


@dataclass(frozen=True)
class Attachment:
    """A file supplied beside the document, cited in it by ``name`` (an equivalent test profile, the play
    plan, a model). The document lists each with its size and SHA-256, so a reader can tell the very file."""

    name: str
    data: bytes = field(repr=False)
    description: str = ""  # what it is, in words, e.g. "fatigue-equivalent sine (AIL-01-MIS-FATIGUE)"

    @property
    def sha256(self) -> str:
        """The SHA-256 of ``data``, 64 lower-case hex digits."""
        return hashlib.sha256(self.data).hexdigest()

    @property
    def size(self) -> int:
        """The size of ``data``. [byte]"""
        return len(self.data)


@dataclass(frozen=True)
class Section:
    number: str
    title: str
    paragraphs: tuple[Inline, ...] = ()
    tables: tuple[Table, ...] = ()
    figures: tuple[Figure, ...] = ()
    requirements: tuple[Requirement, ...] = ()
    subsections: tuple[Section, ...] = ()
    candidates: tuple[Candidate, ...] = ()  # the derivation annex's entries (its table shows them too)

    def walk(self):
        yield self
        for s in self.subsections:
            yield from s.walk()


@dataclass(frozen=True)
class Signature:
    action: str  # "Prepared by", "Checked by", "Approved by"
    name: str
    role: str


@dataclass(frozen=True)
class RevisionEntry:
    revision: str
    date: str  # ISO date
    description: str
    author: str


@dataclass(frozen=True)
class Control:
    """Document control: what the title block and the revision history show."""

    number: str  # document number, "" if the spec gives none
    revision: str
    status: str
    organisation: str
    classification: str
    distribution: str
    signatures: tuple[Signature, ...] = ()
    history: tuple[RevisionEntry, ...] = ()


@dataclass(frozen=True)
class Document:
    title: str
    actuator_id: str
    spec_file: str
    spec_sha256: str
    emaspec_version: str
    date: str  # ISO date: the document section's, else SOURCE_DATE_EPOCH's, else today's
    sections: tuple[Section, ...]
    control: Control | None = None
    author: str = ""  # for the PDF metadata: who prepared it, else the organisation
    subject: str = ""  # for the PDF metadata
    attachments: tuple[Attachment, ...] = ()  # files the document cites, written beside it

    def all_sections(self):
        for s in self.sections:
            yield from s.walk()

    def requirements(self) -> list[Requirement]:
        return [r for s in self.all_sections() for r in s.requirements]

    def figures(self) -> list[Figure]:
        return [f for s in self.all_sections() for f in s.figures]

    def tables(self) -> list[Table]:
        return [t for s in self.all_sections() for t in s.tables]

    def candidates(self) -> list[Candidate]:
        return [c for s in self.all_sections() for c in s.candidates]
