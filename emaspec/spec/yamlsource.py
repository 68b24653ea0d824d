"""YAML text to plain Python data, keeping the line and column of every node.

Only PyYAML's safe machinery is used (CSafeLoader or SafeLoader composes, SafeConstructor builds
scalars); no tag can construct an arbitrary object. Duplicate keys, which PyYAML would
silently resolve to the last value, are reported. Aliases are expanded with a bound on
the node count, so an alias bomb is an error, not a hang.
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass, field

import yaml

from emaspec.errors import SourceError

Path = tuple[str | int, ...]

# libyaml's safe loader where PyYAML was built with it (5x faster on the check path), else
# the pure-Python one; both compose the same nodes with the same marks
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

MAX_NODES = 200_000
_LARGEST_FLOAT = sys.float_info.max
_TOO_LONG = object()
MAX_DEPTH = 64
_PLAIN_TAGS = ("tag:yaml.org,2002:map", "tag:yaml.org,2002:seq")


@dataclass(frozen=True)
class Mark:
    """A 1-based position in a source file."""

    line: int
    column: int


@dataclass
class SourceMap:
    """Where each value (and each mapping key) of a loaded document stands, and the text of
    each scalar as written (``"5 mm"``, ``"0.7"``): messages show values in the user's units."""

    values: dict[Path, Mark] = field(default_factory=dict)
    keys: dict[Path, Mark] = field(default_factory=dict)
    written: dict[Path, str] = field(default_factory=dict)
    #: (start, end) of every quoted or block scalar: a "#" inside one is not a comment
    quoted: list[tuple[Mark, Mark]] = field(default_factory=list)
    _at: dict[Mark, Path] | None = field(default=None, repr=False, compare=False)

    def value(self, path: Path) -> Mark:
        """The mark of the value at ``path``, or of its nearest ancestor that exists."""
        return self._nearest(self.values, path)

    def key(self, path: Path) -> Mark:
        """The mark of the key that names ``path`` (falls back to the value's mark)."""
        if path in self.keys:
            return self.keys[path]
        return self.value(path)

    def _nearest(self, marks: dict[Path, Mark], path: Path) -> Mark:
        path = tuple(path)
        while path and path not in marks:
            path = path[:-1]
        return marks.get(path, Mark(1, 1))

    def key_of_value_at(self, mark: Mark) -> Mark | None:
        """The mark of the nearest key above the value that starts at ``mark``, if one does."""
        if self._at is None:
            self._at = {}
            for p, m in self.values.items():
                self._at.setdefault(m, p)
        path = self._at.get(mark)
        while path:
            if isinstance(path[-1], str):
                return self.keys.get(path)
            path = path[:-1]
        return None

    def in_quoted(self, mark: Mark) -> bool:
        at = (mark.line, mark.column)
        return any((a.line, a.column) <= at < (b.line, b.column) for a, b in self.quoted)


def path_text(path: Path) -> str:
    """The one name of an item: ``("dynamics", "steps", 1, "to")`` -> ``dynamics.steps[1].to`` (0-based)."""
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def parse_path(text: str) -> Path:
    """``dynamics.steps[1].overshoot`` -> ``("dynamics", "steps", 1, "overshoot")``; the inverse of path_text.

    Anything after a space is ignored, so a source like ``limits.hinge.max_load x ...`` works.
    """
    out: list = []
    for part in text.split(" ")[0].replace("]", "").split("."):
        name, _, index = part.partition("[")
        out.append(name)
        if index:
            out.append(int(index))
    return tuple(out)


# ---- inline suppression: "# emaspec: ignore[EMA-SPEC-018, EMA-DYN-004]" ------------------

#: the most codes one list may hold: ``--select``, ``--ignore``, a configuration's ``select`` or
#: ``ignore`` (emaspec.checks.registry.valid_codes), a spec's ``ignore:`` (emaspec.spec.model), one
#: ``# emaspec: ignore[...]`` comment. There are under a hundred rules: a longer list repeats itself,
#: and each code is matched against each finding.
MAX_CODES = 1000

_INLINE_RE = re.compile(r"(?:^|(?<=\s))#\s*emaspec:\s*ignore\[([^\]\n]*)\]")


@dataclass(frozen=True)
class InlineIgnore:
    """A suppression comment: the codes (or prefixes) it names, where it stands."""

    mark: Mark
    codes: tuple[str, ...]
    #: the number of codes of a comment that names more than MAX_CODES: refused whole (``codes`` empty)
    refused: int = 0


def inline_ignores(text: str, smap: SourceMap | None = None) -> tuple[InlineIgnore, ...]:
    """Every ``# emaspec: ignore[...]`` comment of ``text`` (not those inside a quoted string)."""
    if "emaspec:" not in text:
        return ()
    found = []
    for number, line in enumerate(text.splitlines(), start=1):
        for match in _INLINE_RE.finditer(line):
            mark = Mark(number, match.start() + 1)
            if smap is not None and smap.in_quoted(mark):
                continue
            codes = tuple(c.strip() for c in match.group(1).split(",") if c.strip())
            if len(codes) > MAX_CODES:
                found.append(InlineIgnore(mark, (), refused=len(codes)))
            else:
                found.append(InlineIgnore(mark, codes))
    return tuple(found)


def top_level_keys(text: str) -> tuple[set[str], bool]:
    """The keys of the top-level mapping of each document of ``text``, as far as YAML reads it, and
    whether it stopped at an error (a syntax error, a character YAML refuses: the rest unread).

    For a file :func:`load_yaml` refuses, to tell whether it means to be a spec
    (``check --skip-non-specs``): read event by event, so the keys before a syntax error count,
    with escapes, tags and ``? `` keys as YAML gives them, merge keys (``<<``) and their aliases
    resolved, and no node built (no alias expanded, no nesting bound reached).
    """
    names: set[str] = set()
    anchors: dict[str, set[str]] = {}
    stack: list[_Frame] = []

    def done(keys: set[str], is_map: bool, scalar: str | None = None, merge: bool = False) -> None:
        if not stack:  # a document's root: only a mapping has top-level keys
            names.update(keys if is_map else ())
            return
        frame = stack[-1]
        if not frame.is_map:  # a list of mappings is a merge value's (``<<: [*a, *b]``)
            frame.keys |= keys if is_map else set()
        elif frame.expect_key:
            frame.merge = merge
            if scalar is not None and not merge:
                frame.keys.add(scalar)
            frame.expect_key = False
        else:
            if frame.merge:
                frame.keys |= keys
            frame.expect_key = True

    try:
        for event in yaml.parse(text, Loader=_LOADER):
            if isinstance(event, yaml.ScalarEvent):
                if event.anchor:
                    anchors[event.anchor] = set()
                plain_merge = event.tag is None and event.style is None
                merge = event.value == "<<" and (plain_merge or event.tag == "tag:yaml.org,2002:merge")
                done(set(), False, event.value, merge)
            elif isinstance(event, yaml.AliasEvent):
                done(anchors.get(event.anchor, set()), True)
            elif isinstance(event, yaml.CollectionStartEvent):
                stack.append(_Frame(isinstance(event, yaml.MappingStartEvent), event.anchor))
            elif isinstance(event, yaml.CollectionEndEvent):
                frame = stack.pop()
                if frame.anchor:
                    anchors[frame.anchor] = frame.keys
                done(frame.keys, frame.is_map or bool(frame.keys))
    except (yaml.YAMLError, RecursionError):
        return names, True
    return names, False


@dataclass
class _Frame:
    """An open mapping or list of :func:`top_level_keys`."""

    is_map: bool
    anchor: str | None
    keys: set[str] = field(default_factory=set)
    expect_key: bool = True
    merge: bool = False


def _mark(node_or_mark) -> Mark:
    m = getattr(node_or_mark, "start_mark", node_or_mark)
    return Mark(m.line + 1, m.column + 1)


def load_yaml(text: str) -> tuple[object, SourceMap]:
    """Parse one YAML document; return its data and source map.

    Raises SourceError (codes EMA-SPEC-001 syntax, -002 empty, -003 duplicate key).
    """
    try:
        loader = _LOADER(text)
    except yaml.reader.ReaderError as exc:  # pure-Python reader: a control character, before parsing
        raise _bad_character(text, exc) from None
    try:
        try:
            root = loader.get_single_node()
        except yaml.reader.ReaderError as exc:  # libyaml finds it while parsing
            raise _bad_character(text, exc) from None
        except yaml.MarkedYAMLError as exc:
            mark = exc.problem_mark or exc.context_mark
            problem = exc.problem or exc.context or "invalid YAML"
            raise SourceError(
                "EMA-SPEC-001", f"YAML syntax error: {problem}", _mark(mark) if mark else Mark(1, 1)
            ) from None
        except RecursionError:
            raise SourceError("EMA-SPEC-001", "YAML nesting too deep to be a spec", Mark(1, 1)) from None
        if root is None:
            raise SourceError("EMA-SPEC-002", "the file is empty; a spec starts with 'emaspec: 1'", Mark(1, 1))
        smap = SourceMap()
        builder = _Builder(loader, smap)
        data = builder.build(root, ())
        return data, smap
    finally:
        loader.dispose()


def _bad_character(text: str, exc: yaml.reader.ReaderError) -> SourceError:
    """The located error of a character YAML refuses (exc.position: an index into the text)."""
    pos = min(max(int(exc.position), 0), len(text))
    bad = next((i for i, ch in enumerate(text) if ch == chr(exc.character)), pos) if exc.character else pos
    line = text.count("\n", 0, bad) + 1
    column = bad - (text.rfind("\n", 0, bad) + 1) + 1
    return SourceError("EMA-SPEC-001", f"character #x{exc.character:04x} is not allowed in YAML", Mark(line, column))


class _Builder:
    def __init__(self, loader: yaml.SafeLoader, smap: SourceMap) -> None:
        self.loader = loader
        self.smap = smap
        self.count = 0

    def build(self, node: yaml.Node, path: Path) -> object:
        if len(path) > MAX_DEPTH:
            raise SourceError("EMA-SPEC-001", f"YAML nested deeper than {MAX_DEPTH} levels", _mark(node))
        self.count += 1
        if self.count > MAX_NODES:
            raise SourceError(
                "EMA-SPEC-001",
                f"document too large (over {MAX_NODES} nodes once aliases are expanded)",
                self.smap.value(path[:1]),
            )
        self.smap.values.setdefault(path, _mark(node))
        if isinstance(node, yaml.CollectionNode) and node.tag not in _PLAIN_TAGS:
            raise SourceError("EMA-SPEC-001", f"YAML tag {node.tag!r} is not allowed in a spec", _mark(node))
        if isinstance(node, yaml.MappingNode):
            return self._mapping(node, path)
        if isinstance(node, yaml.SequenceNode):
            return [self.build(item, (*path, i)) for i, item in enumerate(node.value)]
        if node.style in ('"', "'", "|", ">"):
            self.smap.quoted.append((_mark(node), Mark(node.end_mark.line + 1, node.end_mark.column + 1)))
        self.smap.written.setdefault(path, node.value)
        try:
            value = self.loader.construct_object(node, deep=True)
        except yaml.MarkedYAMLError as exc:
            raise SourceError(
                "EMA-SPEC-001", f"YAML error: {exc.problem or 'cannot construct value'}", _mark(node)
            ) from None
        except ValueError:  # an integer of more digits than Python converts (sys.get_int_max_str_digits)
            value = _TOO_LONG
        # every number of a spec becomes a float: an integer beyond the float range cannot be a value
        if value is _TOO_LONG or (
            isinstance(value, int) and not isinstance(value, bool) and abs(value) > _LARGEST_FLOAT
        ):
            name = next((str(p) for p in reversed(path) if isinstance(p, str)), "the value")
            message = f"{name} must be a finite number, got an integer of {len(node.value)} digits"
            raise SourceError("EMA-SPEC-008", message, _mark(node))
        return value

    def _mapping(self, node: yaml.MappingNode, path: Path) -> dict:
        try:
            self.loader.flatten_mapping(node)  # resolves "<<" merge keys
        except yaml.MarkedYAMLError as exc:  # a merge key on a scalar, or on a list of scalars
            mark = exc.problem_mark or exc.context_mark
            raise SourceError(
                "EMA-SPEC-001", f"YAML error: {exc.problem}", _mark(mark) if mark else _mark(node)
            ) from None
        out: dict[str, object] = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise SourceError("EMA-SPEC-001", "a mapping key must be a plain name", _mark(key_node))
            # the key's own text: YAML 1.1 would turn a key "on" or "no" into a boolean
            key = str(key_node.value)
            if key in out:
                first = self.smap.keys[(*path, key)]
                raise SourceError(
                    "EMA-SPEC-003",
                    f'duplicate key "{key}" (first at line {first.line}); YAML would keep only the last',
                    _mark(key_node),
                )
            self.smap.keys[(*path, key)] = _mark(key_node)
            out[key] = self.build(value_node, (*path, key))
        return out
