"""Check specs: load each file, run the rules, apply selection and suppression.

This is the library behind ``emaspec check``; it never prints and never exits.
"""

from __future__ import annotations

import copy
import functools
import re
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path

import yaml

from emaspec.checks import RULES
from emaspec.checks.findings import Finding
from emaspec.checks.loading import LoadedSpec, load_spec_bytes
from emaspec.checks.registry import CheckContext, known_pattern, matches, run_checks, stages_run
from emaspec.errors import UsageError
from emaspec.spec.load import read_spec_bytes
from emaspec.spec.yamlsource import Mark

SPEC_SUFFIXES = (".yaml", ".yml")
STDIN = "-"
#: a spec's top level holds ``emaspec:`` on a line of its own (block or flow style)
_SPEC_MARKER = re.compile(rb"^(?:\{\s*)?[\"']?emaspec[\"']?[ \t]*:", re.MULTILINE)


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
        """An error-level finding, or a warning when strict."""
        failing = ("error", "warning") if self.strict else ("error",)
        return any(f.level in failing for f in self.findings)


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


def spec_files(paths: list[str | Path]) -> list[Path]:
    """Expand directories into the spec files below them (sorted); a missing path is a UsageError."""
    files: list[Path] = []
    for raw in paths:
        path = Path(raw)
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


def check_paths(paths: list[str | Path], options: CheckOptions = CheckOptions()) -> Report:
    """Check every spec file in ``paths`` (files or directories). One file's failure hides no other's."""
    files = spec_files(paths)
    if not files:
        raise UsageError(f"no spec files (*.yaml, *.yml) in {', '.join(map(str, paths))}")
    return Report(tuple(check_file(f, options) for f in files))


def check_stdin(data: bytes, name: str | None, options: CheckOptions = CheckOptions()) -> Report:
    """Check a spec read from standard input. ``name`` (``--stdin-filename``) is the file the
    findings carry and the place its data files and configuration are looked for from."""
    return Report((check_file(Path(name or "<stdin>"), options, data),))


def check_file(path: str | Path, options: CheckOptions = CheckOptions(), data: bytes | None = None) -> FileReport:
    """Load, validate and cross-check one spec file (``data``: its bytes, when not read from ``path``)."""
    path = Path(path)
    options = _configured(options, path)
    if data is None:
        data = read_spec_bytes(path)
    if options.skip_non_specs and not _SPEC_MARKER.search(data):
        passed = RULES["EMA-SPEC-022"].finding(
            str(path), Mark(1, 1), "no top-level 'emaspec:' key: not a spec, passed over (--skip-non-specs)"
        )
        return FileReport(str(path), (passed,), strict=options.strict)
    loaded = load_spec_bytes(data, str(path))
    findings = list(loaded.findings)
    ctx = None
    if loaded.spec is not None:
        ctx = CheckContext(loaded.spec, loaded.source, loaded.file, path.parent, options.allow_outside, options.deep)
        findings.extend(run_checks(ctx))
    findings.extend(_unknown_inline_codes(loaded))
    findings.extend(_unused_inline_codes(loaded, findings, stages_run(ctx)))
    inline = _inline_suppressed(loaded)
    kept = [f for f in findings if _selected(f.code, options, loaded.ignore) and not inline(f)]
    kept.sort(key=Finding.sort_key)
    return FileReport(loaded.file, tuple(kept), len(findings) - len(kept), options.strict, loaded, ctx)


def _configured(options: CheckOptions, path: Path) -> CheckOptions:
    if options.config is not None:
        return merge_config(options, (options.config, read_config(options.config)))
    if options.use_config:
        return merge_config(options, find_config(path.resolve().parent))
    return options


def _inline_suppressed(loaded: LoadedSpec):
    """Whether a finding is suppressed by a ``# emaspec: ignore[...]`` comment on its line, or
    on the line of the key that names its value (for a value on the lines below its key)."""
    by_line: dict[int, tuple[str, ...]] = {}
    for comment in loaded.inline:
        by_line[comment.mark.line] = by_line.get(comment.mark.line, ()) + comment.codes
    if not by_line:
        return lambda finding: False

    def suppressed(f: Finding) -> bool:
        return any(matches(f.code, by_line.get(line, ())) for line in _comment_lines(loaded, f))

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
    rule = RULES["EMA-SPEC-015"]
    return [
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


def compute_drivers(path: str | Path, options: CheckOptions = CheckOptions(), verify: bool = True) -> DriversReport:
    """Check one spec; if it has no error-level finding, its drivers (and their time-domain verification)."""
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


def _selected(code: str, options: CheckOptions, spec_ignore: tuple[str, ...]) -> bool:
    if options.select and not matches(code, options.select):
        return False
    return not matches(code, options.ignore + spec_ignore)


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
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    except (yaml.YAMLError, OSError, UnicodeDecodeError) as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f":{mark.line + 1}:{mark.column + 1}" if mark else ""
        raise UsageError(f"{path}{where}: cannot read configuration: {exc}".splitlines()[0]) from None
    return _settings(path, data)


def _read_pyproject(path: Path) -> dict | None:
    try:
        stat = path.stat()
        section = _pyproject_section(str(path), stat.st_mtime_ns, stat.st_size)
    except (tomllib.TOMLDecodeError, OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"{path}: cannot read configuration: {exc}") from None
    return None if section is None else _settings(path, copy.deepcopy(section))


@functools.lru_cache(maxsize=32)
def _pyproject_section(path: str, mtime_ns: int, size: int) -> dict | None:
    """The ``[tool.emaspec]`` table of a pyproject.toml, parsed once for each (file, modification
    time, size): every spec of a folder finds the same file (a repository's pyproject is most of
    the parse), and an edited file is read again."""
    tool = tomllib.loads(Path(path).read_text(encoding="utf-8")).get("tool")
    return tool.get("emaspec") if isinstance(tool, dict) else None


def _settings(path: Path, data: object) -> dict:
    if not isinstance(data, dict):
        raise UsageError(f"{path}: the emaspec configuration must be a mapping")
    unknown = sorted(set(data) - CONFIG_KEYS)
    if unknown:
        raise UsageError(f"{path}: unknown configuration key {unknown[0]!r}; known: {', '.join(sorted(CONFIG_KEYS))}")
    for key in ("select", "ignore"):
        value = data.get(key, [])
        if not (isinstance(value, list) and all(isinstance(c, str) for c in value)):
            raise UsageError(f"{path}: {key} must be a list of rule codes")
    for key in ("strict", "allow_outside"):
        if not isinstance(data.get(key, False), bool):
            raise UsageError(f"{path}: {key} must be true or false")
    return data


def merge_config(options: CheckOptions, found: tuple[Path, dict] | None) -> CheckOptions:
    """Command-line options over configuration: select replaces, ignore adds up, flags or."""
    if not found:
        return options
    _, settings = found
    return replace(
        options,
        select=options.select or tuple(settings.get("select", ())),
        ignore=options.ignore + tuple(settings.get("ignore", ())),
        strict=options.strict or settings.get("strict", False),
        allow_outside=options.allow_outside or settings.get("allow_outside", False),
    )
