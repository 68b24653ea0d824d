"""A spec file as the checks see it: parsed (emaspec.spec.load), its problems as findings.

The spec layer locates every problem with a rule code; here each becomes a Finding of
the rule that owns the code (its level and name), so the spec layer needs no rule.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from emaspec.checks.findings import Finding
from emaspec.checks.registry import RULES
from emaspec.spec.load import ParsedSpec, parse_if_spec, parse_spec, parse_spec_bytes, parse_spec_text
from emaspec.spec.model import Spec
from emaspec.spec.yamlsource import InlineIgnore, SourceMap


@dataclass(frozen=True)
class LoadedSpec:
    """A spec file as loaded: the Spec when it validated, and the findings of loading it."""

    file: str
    spec: Spec | None
    source: SourceMap | None
    findings: tuple[Finding, ...] = ()
    ignore: tuple[str, ...] = field(default=())
    inline: tuple[InlineIgnore, ...] = field(default=())

    @property
    def ok(self) -> bool:
        return self.spec is not None


def _loaded(parsed: ParsedSpec) -> LoadedSpec:
    findings = tuple(RULES[p.code].finding(parsed.file, p.mark, p.message) for p in parsed.problems)
    return LoadedSpec(parsed.file, parsed.spec, parsed.source, findings, parsed.ignore, parsed.inline)


def load_spec(path: str | Path) -> LoadedSpec:
    """Read and validate the spec at ``path``. Raises UsageError only if it cannot be read."""
    return _loaded(parse_spec(path))


def load_spec_bytes(data: bytes, file: str) -> LoadedSpec:
    """Validate a spec given as bytes (standard input's); ``file`` is the name findings carry."""
    return _loaded(parse_spec_bytes(data, file))


def load_spec_text(text: str, file: str = "<string>") -> LoadedSpec:
    """Validate spec ``text``; ``file`` is the name findings carry."""
    return _loaded(parse_spec_text(text, file))


def load_if_spec(data: bytes, file: str) -> LoadedSpec | None:
    """Validate a file that may not be a spec (``check --skip-non-specs``); None when it is none
    (emaspec.spec.load.parse_if_spec says which is which)."""
    parsed = parse_if_spec(data, file)
    return None if parsed is None else _loaded(parsed)
