"""Parse a spec file: YAML text -> located data -> validated Spec, every problem located.

Nothing here raises for what is *in* a file: syntax, structure, units and values all
become :class:`~emaspec.errors.SourceError` problems with a rule code, a message and a
line and column (``emaspec.checks.loading`` turns them into findings: the spec layer
never imports the checks). Only a file that cannot be read at all raises UsageError
(the tool cannot do its job: exit 2).
"""

from __future__ import annotations

import codecs
import difflib
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path

from pydantic import BaseModel, ValidationError

from emaspec.errors import SourceError, UsageError
from emaspec.spec.model import FORMAT_VERSION, LIST_BOUNDS, Spec
from emaspec.spec.yamlsource import (
    MAX_CODES,
    InlineIgnore,
    Mark,
    SourceMap,
    inline_ignores,
    load_yaml,
    path_text,
    top_level_keys,
)

# pydantic error type -> finding code
_CODES = {
    "quantity": "EMA-SPEC-004",
    "extra_forbidden": "EMA-SPEC-005",
    "missing": "EMA-SPEC-006",
    "incomplete": "EMA-SPEC-006",
    "non_finite": "EMA-SPEC-008",
    "finite_number": "EMA-SPEC-008",
    "out_of_range": "EMA-SPEC-009",
    "greater_than": "EMA-SPEC-009",
    "greater_than_equal": "EMA-SPEC-009",
    "less_than": "EMA-SPEC-009",
    "less_than_equal": "EMA-SPEC-009",
    "too_long": "EMA-SPEC-009",
}
_INVALID = "EMA-SPEC-007"


@dataclass(frozen=True)
class ParsedSpec:
    """A spec file as parsed: the Spec when it validated, and the located problems of parsing it."""

    file: str
    spec: Spec | None
    source: SourceMap | None
    problems: tuple[SourceError, ...] = ()
    ignore: tuple[str, ...] = field(default=())
    #: the ``# emaspec: ignore[...]`` comments of the text
    inline: tuple[InlineIgnore, ...] = field(default=())
    #: the text parsed as a mapping with an ``emaspec`` key (a spec, broken or not, for --skip-non-specs)
    declared: bool = False

    @property
    def ok(self) -> bool:
        return self.spec is not None


#: The most bytes a spec may hold, read from a file or from standard input: a spec is text a
#: person writes (the shipped ones are under 10 kB), and the YAML loader stops at 200 000
#: nodes anyway (emaspec.spec.yamlsource.MAX_NODES, about this many bytes of flow-style
#: items); past it the input is no spec (``check - < /dev/zero`` would read until memory
#: runs out), so at most this many bytes and one more are ever read.
MAX_SPEC_BYTES = 1 << 20  # 1 MiB


def read_spec_bytes(path: str | Path) -> bytes:
    """The bytes of the spec at ``path``; UsageError if it cannot be read (the tool cannot run),
    or holds more than MAX_SPEC_BYTES."""
    path = Path(path)
    try:
        with path.open("rb") as stream:
            return read_spec_stream(stream, str(path))
    except FileNotFoundError:
        raise UsageError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise UsageError(f"{path}: is a directory") from None
    except OSError as exc:
        raise UsageError(f"{path}: cannot read: {exc.strerror}") from None


def read_spec_stream(stream, name: str) -> bytes:
    """A spec's bytes from a binary ``stream`` (a file, standard input's buffer), ``name`` in messages.

    At most MAX_SPEC_BYTES + 1 bytes are read, never the whole input first: one byte more is
    a UsageError that gives the limit. ``stream`` None is standard input closed (fd 0 shut,
    ``emaspec check - <&-``: Python then has no sys.stdin).
    """
    if stream is None:
        raise UsageError(f"{name}: standard input is closed: there is no spec to read (give a file, or pipe one in)")
    chunks, size = [], 0
    while size <= MAX_SPEC_BYTES:  # a pipe or a terminal hands over what it has: read until the limit or EOF
        chunk = stream.read(MAX_SPEC_BYTES + 1 - size)
        if not chunk:
            break
        chunks.append(chunk)
        size += len(chunk)
    if size > MAX_SPEC_BYTES:
        raise UsageError(
            f"{name}: more than {MAX_SPEC_BYTES} bytes ({MAX_SPEC_BYTES >> 20} MiB), the most a spec may hold;"
            " not read further"
        )
    return b"".join(chunks)


def parse_spec(path: str | Path) -> ParsedSpec:
    """Read and validate the spec at ``path``. Raises UsageError only if it cannot be read."""
    return parse_spec_bytes(read_spec_bytes(path), str(path))


def parse_spec_bytes(data: bytes, file: str) -> ParsedSpec:
    """Validate a spec given as bytes (a file's, or standard input's); ``file`` is the name findings carry."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = text_line_of(data, exc.start)
        return _failed(file, SourceError("EMA-SPEC-001", "the file is not UTF-8 text", Mark(line, 1)))
    return parse_spec_text(text, file)


def text_line_of(data: bytes, offset: int) -> int:
    return data[:offset].count(b"\n") + 1


def parse_spec_text(text: str, file: str = "<string>") -> ParsedSpec:
    """Validate spec ``text``; ``file`` is the name findings carry."""
    try:
        data, source = load_yaml(text)
    except SourceError as exc:
        return ParsedSpec(file, None, None, (exc,), inline=inline_ignores(text))
    inline = inline_ignores(text, source)
    if not isinstance(data, dict):
        problem = SourceError(
            "EMA-SPEC-002", f"the top level must be a mapping of sections, not a {_yaml_type(data)}", source.value(())
        )
        return ParsedSpec(file, None, source, (problem,), inline=inline)
    ignore = _ignore_list(data)
    version = data.get("emaspec")
    if type(version) is not int or version != FORMAT_VERSION:  # true and 1.0 equal 1 in Python, not in the format
        mark = source.value(("emaspec",)) if "emaspec" in data else Mark(1, 1)
        message = (
            f"unsupported format version {str(version).lower() if isinstance(version, bool) else repr(version)}; "
            f"this emaspec reads 'emaspec: {FORMAT_VERSION}'"
            if "emaspec" in data
            else f"the spec must start with 'emaspec: {FORMAT_VERSION}' (its format version)"
        )
        problem = SourceError("EMA-SPEC-013", message, mark)
        return ParsedSpec(file, None, source, (problem,), ignore, inline, declared="emaspec" in data)
    try:
        spec = Spec.model_validate(data, context=_frames(data))
    except ValidationError as exc:
        problems = tuple(_problem(source, err) for err in _one_error_a_typo(exc.errors(include_url=False)))
        return ParsedSpec(file, None, source, problems, ignore, inline, declared=True)
    return ParsedSpec(file, spec, source, (), ignore, inline, declared=True)


def parse_if_spec(data: bytes, file: str) -> ParsedSpec | None:
    """The parse of a file that may not be a spec (``check --skip-non-specs``, the pre-commit hook's
    mode), as :func:`parse_spec_bytes` gives it, or None when the file is no spec.

    A spec is what YAML reads as a mapping with an ``emaspec`` key, decided on the parse, never on
    the bytes: after the BOM, CR, NEL or LS line breaks, escapes (``"em\\x61spec"``), tags, ``? ``
    keys, merge keys and indentation, so that whatever ``check`` calls an error in such a file it
    is here too. A file that does not parse as YAML (a syntax error, not UTF-8) and spells the key
    is reported, as a linter reports what it cannot read rather than guess it is none of its
    business (yamllint, pre-commit's check-yaml). Cheap: a text that holds neither ``emaspec`` nor a
    backslash (the only way an escape could spell it) cannot name the key and is not parsed at all;
    any other is parsed once, as a spec is, and read again event by event only when that parse fails.
    """
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        return parse_spec_bytes(data, file) if _may_name_the_key(_decoded_anyhow(data)) else None
    if not _may_name_the_key(text):
        return None
    parsed = parse_spec_text(text, file)
    if parsed.source is not None:  # YAML read it whole: decided on its top level
        return parsed if parsed.declared else None
    if parsed.problems[0].code == "EMA-SPEC-002":  # empty: nothing declares anything
        return None
    keys, unreadable = top_level_keys(text)
    return parsed if "emaspec" in keys or unreadable else None


def _may_name_the_key(text: str) -> bool:
    return "emaspec" in text or "\\" in text


def _decoded_anyhow(data: bytes) -> str:
    """Text to look for the key in, from bytes that are not UTF-8 (UTF-16 or -32 by their BOM, as YAML
    reads them; else each bad byte replaced)."""
    for bom, codec in (
        (codecs.BOM_UTF32_LE, "utf-32"),
        (codecs.BOM_UTF32_BE, "utf-32"),
        (codecs.BOM_UTF16_LE, "utf-16"),
        (codecs.BOM_UTF16_BE, "utf-16"),
    ):
        if data.startswith(bom):
            return data.decode(codec, "replace")
    return data.decode("utf-8", "replace")


def _failed(file: str, exc: SourceError) -> ParsedSpec:
    return ParsedSpec(file, None, None, (exc,))


def _ignore_list(data: dict) -> tuple[str, ...]:
    """The spec's ``ignore:`` codes; none from a list longer than MAX_CODES (refused: EMA-SPEC-009)."""
    ignore = data.get("ignore")
    if not isinstance(ignore, list) or len(ignore) > MAX_CODES:
        return ()
    return tuple(c for c in ignore if isinstance(c, str))


def _frames(data: dict) -> dict[str, str]:
    """The motion of each frame, for the fields whose kind follows it (see spec.quantity)."""
    actuator = data.get("actuator") if isinstance(data.get("actuator"), dict) else {}
    dynamics = data.get("dynamics") if isinstance(data.get("dynamics"), dict) else {}
    motion = actuator.get("motion") if actuator.get("motion") in ("linear", "rotary") else None
    context = {}
    if motion:
        context["actuator"] = motion
        context["actuator_why"] = f"actuator.motion is {motion}"
    if dynamics.get("at") == "hinge":
        context["dynamics"] = "rotary"
        context["dynamics_why"] = "dynamics are stated at the hinge (an angle)"
    elif motion:
        context["dynamics"] = motion
        context["dynamics_why"] = f"dynamics are stated at the actuator, and actuator.motion is {motion}"
    return context


def _one_error_a_typo(errors: list[dict]) -> list[dict]:
    """One typo, one error: an unknown key that is a close match of a key missing beside it
    is reported alone (unknown key, did you mean the missing one?), not with the missing twin."""
    missing = {(tuple(e["loc"][:-1]), e["loc"][-1]) for e in errors if e["type"] == "missing" and e["loc"]}
    twins = set()
    for e in errors:
        if e["type"] == "extra_forbidden" and e["loc"]:
            parent = tuple(e["loc"][:-1])
            names = [str(name) for where, name in missing if where == parent]
            near = difflib.get_close_matches(str(e["loc"][-1]), names, n=1, cutoff=0.6)
            if near:
                e["near"] = near[0]
                twins.add((parent, near[0]))
    return [e for e in errors if not (e["type"] == "missing" and (tuple(e["loc"][:-1]), e["loc"][-1]) in twins)]


def _problem(source: SourceMap, err: dict) -> SourceError:
    loc = tuple(err["loc"])
    kind = err["type"]
    code = _CODES.get(kind, _INVALID)
    name = _name(loc)
    if kind == "extra_forbidden":
        known = _known_keys(loc[:-1])
        near = [err["near"]] if "near" in err else difflib.get_close_matches(str(loc[-1]), known, n=1, cutoff=0.6)
        hint = f'; did you mean "{near[0]}"?' if near else f"; known keys: {', '.join(known)}"
        return SourceError(code, f'unknown key "{loc[-1]}" in {_name(loc[:-1])}{hint}', source.key(loc))
    if kind == "missing":
        return SourceError(code, f'{_name(loc[:-1])} needs "{loc[-1]}"', source.key(loc[:-1]))
    message = err["msg"].replace("Value error, ", "")
    if kind in ("incomplete",):
        return SourceError(code, f"{name}: {message}", source.key(loc))
    if kind == "too_long" and isinstance(err.get("ctx"), dict):
        bound = err["ctx"].get("max_length")
        count = err["ctx"].get("actual_length")
        why = f"; {LIST_BOUNDS[loc[-1]]}" if loc and loc[-1] in LIST_BOUNDS else ""
        return SourceError(code, f"{name} holds {count} items, at most {bound}{why}", source.value(loc))
    if message.startswith("Input should be"):
        message = message.replace("Input should be", "must be", 1) + f", got {_shown(err.get('input'))}"
    return SourceError(code, f"{name} {message}", source.value(loc))


def _name(loc: tuple) -> str:
    """The one name of a location, as every message says it: ``dynamics.steps[1].to`` (0-based)."""
    return path_text(loc) if loc else "the top level"


def _shown(value: object) -> str:
    return f'"{value}"' if isinstance(value, str) else repr(value)


def _yaml_type(value: object) -> str:
    return {list: "list", str: "string"}.get(type(value), type(value).__name__)


def _known_keys(loc: tuple) -> list[str]:
    """The keys the model accepts at ``loc`` (a path of names and indices)."""
    model: type[BaseModel] | None = Spec
    for part in loc:
        if model is None:
            return []
        if isinstance(part, int):
            continue
        info = next((f for n, f in model.model_fields.items() if (f.alias or n) == part), None)
        model = _model_in(info.annotation) if info else None
    if model is None:
        return []
    return sorted(f.alias or n for n, f in model.model_fields.items())


def _model_in(annotation) -> type[BaseModel] | None:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    if isinstance(annotation, types.UnionType) or typing.get_origin(annotation) is not None:
        for arg in typing.get_args(annotation):
            found = _model_in(arg)
            if found:
                return found
    return None
