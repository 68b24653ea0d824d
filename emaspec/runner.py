"""Check specs: load each file, run the rules, apply selection and suppression.

This is the library behind ``emaspec check``; it never prints and never exits.
"""

from __future__ import annotations

import copy
import difflib
import functools
import os
import re
import tomllib
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path

from emaspec.checks import RULES
from emaspec.checks.findings import Finding
from emaspec.checks.loading import LoadedSpec, load_if_spec, load_spec_bytes
from emaspec.checks.registry import (
    CheckContext,
    CodeSet,
    known_pattern,
    matches,
    run_checks,
    stages_run,
    valid_codes,
)
from emaspec.errors import SourceError, UsageError
from emaspec.spec.load import read_spec_bytes
from emaspec.spec.yamlsource import MAX_CODES, Mark, load_yaml, path_text

SPEC_SUFFIXES = (".yaml", ".yml")
STDIN = "-"


@dataclass(frozen=True)
class CheckOptions:
    """What to report. Codes match by prefix: ``EMA-SPEC`` selects every EMA-SPEC rule."""

    select: tuple[str, ...] = ()
    ignore: tuple[str, ...] = ()
    strict: bool = False
    allow_outside: bool = False
    use_config: bool = True
    deep: bool = False
    #: a configuration file given by name (``--config``), instead of the nearest one
    config: Path | None = None
    #: pass over YAML files with no top-level ``emaspec:`` key (an info), as the pre-commit hook does
    skip_non_specs: bool = False


@dataclass(frozen=True)
class FileReport:
    """The findings of one spec file after selection and suppression."""

    file: str
    findings: tuple[Finding, ...]
    suppressed: int = 0
    strict: bool = False
    loaded: LoadedSpec | None = field(default=None, compare=False, repr=False)
    context: CheckContext | None = field(default=None, compare=False, repr=False)

    @property
    def failed(self) -> bool:
        """An error-level finding, or a warning when strict; always a spec that did not load (its
        findings cannot be suppressed, so this is belt and braces: nothing passes unloaded)."""
        failing = ("error", "warning") if self.strict else ("error",)
        unloaded = self.loaded is not None and self.loaded.spec is None
        return unloaded or any(f.level in failing for f in self.findings)


@dataclass(frozen=True)
class Report:
    """The findings of every checked file, in the order the files were given."""

    files: tuple[FileReport, ...]

    @property
    def findings(self) -> list[Finding]:
        return [f for r in self.files for f in r.findings]

    def count(self, level: str) -> int:
        return sum(f.level == level for f in self.findings)

    @property
    def exit_code(self) -> int:
        """0 clean, 1 errors (or warnings with strict). Exit 2 is for UsageError, raised instead."""
        return 1 if any(r.failed for r in self.files) else 0


def spec_files(paths: str | os.PathLike | Iterable[str | os.PathLike]) -> list[Path]:
    """Expand directories into the spec files below them (sorted); a missing path is a UsageError.
    One ``str`` or ``os.PathLike`` is one path (emaspec.fileio.as_paths)."""
    from emaspec.fileio import as_paths

    files: list[Path] = []
    for path in as_paths(paths):
        if path.is_dir():
            found = sorted(
                p
                for p in path.rglob("*")
                if p.suffix in SPEC_SUFFIXES
                and p.is_file()
                and not any(part.startswith(".") for part in p.relative_to(path).parts)
            )
            files.extend(found)
        elif path.is_file():
            files.append(path)
        else:
            raise UsageError(f"{path}: no such file or directory")
    return files


def check_paths(
    paths: str | os.PathLike | Iterable[str | os.PathLike], options: CheckOptions = CheckOptions()
) -> Report:
    """Check every spec file in ``paths`` (files or directories; one ``str`` or ``os.PathLike`` is one
    path), as ``emaspec check PATH...`` does with its defaults. One file's failure hides no other's."""
    from emaspec.fileio import as_paths

    paths = as_paths(paths)
    files = spec_files(paths)
    if not files:
        raise UsageError(f"no spec files (*.yaml, *.yml) in {', '.join(map(str, paths))}")
    # a generator into tuple(), not a list comprehension: a finding's exception keeps the frames above
    # it alive (its traceback's f_back chain), and a comprehension's frame holds the reports made
    reports = tuple(check_file(f, options) for f in files)
    return Report(_config_notes_once(reports))


def _config_notes_once(reports: tuple[FileReport, ...]) -> tuple[FileReport, ...]:
    """A folder's specs share their configuration: its warning (EMA-SPEC-032) once, on the first."""
    seen: set[str] = set()
    out = []
    for r in reports:
        notes = {f.location for f in r.findings if f.code == "EMA-SPEC-032"}
        if notes & seen:
            r = replace(r, findings=tuple(f for f in r.findings if f.code != "EMA-SPEC-032" or f.location not in seen))
        seen |= notes
        out.append(r)
    return tuple(out)


def check_stdin(data: bytes, name: str | None, options: CheckOptions = CheckOptions()) -> Report:
    """Check a spec read from standard input. ``name`` (``--stdin-filename``) is the file the
    findings carry and the place its data files and configuration are looked for from."""
    return Report((check_file(Path(name or "<stdin>"), options, data),))


def check_file(
    path: str | os.PathLike, options: CheckOptions = CheckOptions(), data: bytes | None = None
) -> FileReport:
    """Load, validate and cross-check one spec file (``data``: its bytes, when not read from ``path``)."""
    path = Path(path)
    options, notes = _configured(options, path)
    if data is None:
        data = read_spec_bytes(path)
    loaded = load_if_spec(data, str(path)) if options.skip_non_specs else load_spec_bytes(data, str(path))
    if loaded is None:
        passed = RULES["EMA-SPEC-022"].finding(
            str(path), Mark(1, 1), "no top-level 'emaspec:' key: not a spec, passed over (--skip-non-specs)"
        )
        return FileReport(str(path), (passed,), strict=options.strict)
    findings = list(loaded.findings) + notes
    ctx = None
    if loaded.spec is not None:
        ctx = CheckContext(loaded.spec, loaded.source, loaded.file, path.parent, options.allow_outside, options.deep)
        findings.extend(run_checks(ctx))
    findings.extend(_unknown_inline_codes(loaded))
    findings.extend(_unused_inline_codes(loaded, findings, stages_run(ctx)))
    kept = _kept(findings, options, loaded)
    if loaded.spec is not None and kept:  # the document's identifier beside each path a message names
        from emaspec.spec.ids import ids_by_path, with_ids

        table = ids_by_path(loaded.spec)
        kept = [replace(f, message=with_ids(f.message, loaded.spec, table)) for f in kept]
    kept.sort(key=Finding.sort_key)
    suppressed = sum(1 for f in findings if RULES[f.code].suppressible) - sum(
        1 for f in kept if RULES[f.code].suppressible
    )
    return FileReport(loaded.file, tuple(kept), suppressed, options.strict, loaded, ctx)


def _kept(findings: list[Finding], options: CheckOptions, loaded: LoadedSpec) -> list[Finding]:
    """The findings that selection and suppression leave. A finding of a rule that cannot be
    suppressed (the spec did not load) stays whatever they say, with a note when one named it."""
    select = CodeSet.of(options.select)
    ignore = CodeSet.of(options.ignore, loaded.ignore)
    inline = _inline_suppressed(loaded)
    why = ": the spec did not load" if loaded.spec is None else ""  # else a profile's unit (EMA-SPEC-004)
    kept = []
    for f in findings:
        hidden = (select and f.code not in select) or f.code in ignore or inline(f)
        if not hidden:
            kept.append(f)
        elif not RULES[f.code].suppressible:
            note = f"; {f.code} cannot be ignored{why} (see `emaspec rules {f.code}`)"
            kept.append(replace(f, message=f.message + note))
    return kept


def _configured(options: CheckOptions, path: Path) -> tuple[CheckOptions, list[Finding]]:
    """The options with the configuration's settings, and its warnings (a setting not obeyed)."""
    if options.config is not None:
        return merge_config(options, (options.config, read_config(options.config)), given=True), []
    if options.use_config:
        found = find_config(path.resolve().parent)
        return merge_config(options, found), config_notes(found, options)
    return options, []


def _inline_suppressed(loaded: LoadedSpec):
    """Whether a finding is suppressed by a ``# emaspec: ignore[...]`` comment on its line, or
    on the line of the key that names its value (for a value on the lines below its key)."""
    lines: dict[int, list[str]] = {}
    for comment in loaded.inline:
        lines.setdefault(comment.mark.line, []).extend(comment.codes)
    if not lines:
        return lambda finding: False
    by_line = {line: CodeSet.of(codes) for line, codes in lines.items()}
    nothing = CodeSet()

    def suppressed(f: Finding) -> bool:
        return any(f.code in by_line.get(line, nothing) for line in _comment_lines(loaded, f))

    return suppressed


def _comment_lines(loaded: LoadedSpec, f: Finding) -> set[int]:
    """The lines whose ``# emaspec: ignore[...]`` comment covers finding ``f``."""
    lines = {f.line}
    key = loaded.source.key_of_value_at(Mark(f.line, f.column)) if loaded.source else None
    if key is not None:
        lines.add(key.line)
    return lines


def _unused_inline_codes(loaded: LoadedSpec, findings: list[Finding], ran: tuple[str, ...]) -> list[Finding]:
    """An info for each code of a ``# emaspec: ignore[...]`` comment that covers no finding, as
    ruff's unused ``# noqa`` (RUF100). A code whose rules could have fired in a stage that did
    not run (``--deep`` ones in a fast check, analyses after an error) is not judged."""
    if not loaded.inline or not ran:
        return []
    covered: dict[int, list[str]] = {}
    for f in findings:
        for line in _comment_lines(loaded, f):
            covered.setdefault(line, []).append(f.code)
    rule = RULES["EMA-SPEC-031"]
    unused = []
    for comment in loaded.inline:
        for code in comment.codes:
            rules = [c for c in RULES if matches(c, (code,))]
            if not rules or any(RULES[c].stage not in ran for c in rules):
                continue
            if not any(matches(c, (code,)) for c in covered.get(comment.mark.line, ())):
                unused.append(
                    rule.finding(
                        loaded.file, comment.mark, f'# emaspec: ignore[...] names "{code}", which finds nothing here'
                    )
                )
    return unused


def _unknown_inline_codes(loaded: LoadedSpec) -> list[Finding]:
    """EMA-SPEC-015 for each code of a comment that no rule has, and for a comment refused whole
    for naming more than MAX_CODES codes (it suppresses nothing)."""
    rule = RULES["EMA-SPEC-015"]
    found = [
        rule.finding(
            loaded.file,
            comment.mark,
            f"# emaspec: ignore[...] names {comment.refused} codes, at most {MAX_CODES}: it suppresses nothing",
        )
        for comment in loaded.inline
        if comment.refused
    ]
    return found + [
        rule.finding(
            loaded.file,
            comment.mark,
            f'# emaspec: ignore[...] names "{code}", which is not a rule code (see `emaspec rules`)',
        )
        for comment in loaded.inline
        for code in comment.codes
        if not known_pattern(code)
    ]


@dataclass(frozen=True)
class DriversReport:
    """What ``emaspec drivers`` reports: the check of the spec, then its drivers if it has no error."""

    check: FileReport
    dynamics: object | None = None  # emaspec.analyses.dynamics.DynamicsResult
    verification: object | None = None  # emaspec.analyses.verification.VerificationResult
    kinematics: object | None = None  # emaspec.analyses.kinematics.KinematicsResult
    architecture: object | None = None  # emaspec.analyses.architecture.ArchitectureResult

    @property
    def has_drivers(self) -> bool:
        kinematics = bool(self.kinematics and self.kinematics.drivers)
        return self.dynamics is not None or kinematics or self.architecture is not None


def compute_drivers(
    path: str | os.PathLike, options: CheckOptions = CheckOptions(), verify: bool = True
) -> DriversReport:
    """Check one spec; if it has no error-level finding, its drivers (and their time-domain verification),
    as ``emaspec drivers SPEC`` computes them with its defaults (emaspec.output.drivers.drivers_document
    writes its JSON)."""
    report = check_file(path, options)
    if any(f.level == "error" for f in report.findings) or report.context is None:
        return DriversReport(report)
    dynamics = report.context.dynamics()
    verification = report.context.verification() if verify and dynamics else None
    ctx = report.context
    return DriversReport(report, dynamics, verification, ctx.kinematics(), ctx.architecture())


def inputs_of(report: FileReport, options: CheckOptions = CheckOptions()) -> list[Path]:
    """The files a run on this spec reads: the spec, its profiles, its configuration (for -o checks)."""
    path = Path(report.file)
    files = [path]
    spec = report.loaded.spec if report.loaded is not None else None
    if spec is not None and spec.mission is not None:
        from emaspec.profile.files import mission_files

        files += [path.parent / name for f in mission_files(spec, path.parent) for name in f.names]
    if options.config is not None:
        files.append(Path(options.config))
    elif options.use_config:
        found = find_config(path.resolve().parent)
        if found:
            files.append(found[0])
    return files


# ---- configuration: [tool.emaspec] in pyproject.toml, or .emaspec.yaml ---------------------

CONFIG_KEYS = {"select", "ignore", "strict", "allow_outside"}


def find_config(folder: Path) -> tuple[Path, dict] | None:
    """The nearest configuration at or above ``folder``: (file, settings), or None."""
    for directory in (folder, *folder.parents):
        candidate = directory / ".emaspec.yaml"
        if candidate.is_file():
            return candidate, _read_yaml_config(candidate)
        candidate = directory / "pyproject.toml"
        if candidate.is_file():
            settings = _read_pyproject(candidate)
            if settings is not None:
                return candidate, settings
    return None


def read_config(path: Path) -> dict:
    """The settings of a configuration file given by name: ``*.toml`` a ``[tool.emaspec]`` table, else YAML."""
    if not path.is_file():
        raise UsageError(f"{path}: no such configuration file")
    if path.suffix == ".toml":
        settings = _read_pyproject(path)
        if settings is None:
            raise UsageError(f"{path}: no [tool.emaspec] table")
        return settings
    return _read_yaml_config(path)


def _read_yaml_config(path: Path) -> dict:
    """Parsed as a spec is (emaspec.spec.yamlsource): safe, duplicate keys and tags refused, nesting
    bounded, every problem at its line and column."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"{path}: cannot read configuration: {exc}".splitlines()[0]) from None
    try:
        data, source = load_yaml(text)
    except SourceError as exc:
        if exc.code == "EMA-SPEC-002":  # empty, or comments only: no setting
            return {}
        raise UsageError(
            f"{path}:{exc.mark.line}:{exc.mark.column}: cannot read configuration: "
            + exc.message.replace(" in a spec", "").replace(" to be a spec", "")  # the spec's own words
        ) from None

    def at(*key, name: bool = False) -> str:
        mark = source.key(key) if name else source.value(key)
        return f"{path}:{mark.line}:{mark.column}: {path_text(key)}"

    return _settings(path, data, at)


def _read_pyproject(path: Path) -> dict | None:
    try:
        stat = path.stat()
        section = _pyproject_section(str(path), stat.st_mtime_ns, stat.st_size)
    except (tomllib.TOMLDecodeError, OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"{path}: cannot read configuration: {exc}") from None
    except RecursionError:  # tomllib reads nested arrays and tables recursively
        raise UsageError(f"{path}:{_deepest(path)}: cannot read configuration: nested too deep") from None
    if section is None:
        return None
    return _settings(path, copy.deepcopy(section), lambda *key, name=False: f"{path}: [tool.emaspec] {path_text(key)}")


def _deepest(path: Path, depth: int = 64) -> str:
    """``line:col`` where brackets first nest ``depth`` deep (strings not told apart: a close guess
    for a message, the parser having given up), or ``1:1``."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return "1:1"
    level = 0
    for match in re.finditer(r"[\[\]{}]", text):
        level += 1 if match.group() in "[{" else -1
        if level >= depth:
            line = text.count("\n", 0, match.start()) + 1
            return f"{line}:{match.start() - (text.rfind(chr(10), 0, match.start()) + 1) + 1}"
    return "1:1"


@functools.lru_cache(maxsize=32)
def _pyproject_section(path: str, mtime_ns: int, size: int) -> dict | None:
    """The ``[tool.emaspec]`` table of a pyproject.toml, parsed once for each (file, modification
    time, size): every spec of a folder finds the same file (a repository's pyproject is most of
    the parse), and an edited file is read again."""
    tool = tomllib.loads(Path(path).read_text(encoding="utf-8")).get("tool")
    return tool.get("emaspec") if isinstance(tool, dict) else None


def _settings(path: Path, data: object, at) -> dict:
    """The settings, each checked as the command line checks its options (``at(key, ...)``: where a
    value stands, ``name=True`` its key, for the message): a code no rule has is exit 2 here as it
    is for ``--select``."""
    if not isinstance(data, dict):
        raise UsageError(f"{path}: the emaspec configuration must be a mapping")
    unknown = sorted(set(data) - CONFIG_KEYS)
    if unknown:
        near = difflib.get_close_matches(unknown[0], sorted(CONFIG_KEYS), n=1, cutoff=0.6)
        hint = f'did you mean "{near[0]}"?' if near else f"known: {', '.join(sorted(CONFIG_KEYS))}"
        raise UsageError(f"{at(unknown[0], name=True)}: unknown configuration key; {hint}")
    for key in ("select", "ignore"):
        value = data.get(key, [])
        if not (isinstance(value, list) and all(isinstance(c, str) for c in value)):
            raise UsageError(f"{at(key)}: must be a list of rule codes")
        valid_codes(value, lambda i, key=key: at(key, i) if i is not None else at(key))
    for key in ("strict", "allow_outside"):
        if not isinstance(data.get(key, False), bool):
            raise UsageError(f"{at(key)}: must be true or false")
    return data


def merge_config(options: CheckOptions, found: tuple[Path, dict] | None, given: bool = False) -> CheckOptions:
    """Command-line options over configuration: select replaces, ignore adds up, flags or.

    ``allow_outside`` is obeyed only from a file given by name (``given``: ``--config``): one found
    by the search upward may be the checked tree's own, and a pull request must not let its
    spec read data outside its folder (:func:`config_notes` says so instead)."""
    if not found:
        return options
    _, settings = found
    return replace(
        options,
        select=options.select or tuple(settings.get("select", ())),
        ignore=options.ignore + tuple(settings.get("ignore", ())),
        strict=options.strict or settings.get("strict", False),
        allow_outside=options.allow_outside or (given and settings.get("allow_outside", False)),
    )


def config_notes(found: tuple[Path, dict] | None, options: CheckOptions) -> list[Finding]:
    """A warning for a found configuration's ``allow_outside: true``, which is not obeyed (see
    :func:`merge_config`), unless the command line allows it anyway."""
    if not found or found[1].get("allow_outside") is not True or options.allow_outside:
        return []
    path = found[0]
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        text = ""
    at = text.find("allow_outside")
    mark = Mark(text.count("\n", 0, at) + 1, at - (text.rfind("\n", 0, at) + 1) + 1) if at >= 0 else Mark(1, 1)
    return [
        RULES["EMA-SPEC-032"].finding(
            str(path),
            mark,
            "allow_outside: true is not obeyed from a configuration found beside the specs (it may be the "
            "checked tree's own); give --allow-outside, or this file with --config",
        )
    ]
