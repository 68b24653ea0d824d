"""The commands' shared steps, and the check command whole, without typer.

``emaspec check`` is the command a pre-commit hook and an editor run on every save, so the
program (emaspec.__main__) parses its common command lines here and runs it without
importing typer, click or rich (0.04-0.05 s of a 0.3 s run): :func:`check_argv` accepts a
command line only where it is sure to read it as typer would, and hands every other one
(``--help``, an unknown or malformed option, another command) to emaspec.cli, so typer's
messages, help and exit codes stay the only ones. Both entries run :func:`check`.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from emaspec.errors import EmaspecError, UsageError

#: ``check --format``: auto, then emaspec.output.formats.FORMATS (a test holds them equal)
CHECK_FORMATS = ("auto", "text", "parsable", "github", "json", "sarif", "junit")

#: the check command's options as emaspec.cli declares them (a test holds the two equal):
#: option -> (parameter, takes a value, repeatable)
CHECK_OPTIONS = {
    "--format": ("fmt", True, False),
    "-f": ("fmt", True, False),
    "--output": ("output", True, False),
    "-o": ("output", True, False),
    "--strict": ("strict", False, False),
    "--select": ("select", True, True),
    "--ignore": ("ignore", True, True),
    "--allow-outside": ("allow_outside", False, False),
    "--config": ("config", True, False),
    "--no-config": ("no_config", False, False),
    "--deep": ("deep", False, False),
    "--stdin-filename": ("stdin_filename", True, False),
    "--skip-non-specs": ("skip_non_specs", False, False),
}
_PATH_OPTIONS = ("output", "config")


def check_argv(argv: list[str]) -> dict | None:
    """:func:`check`'s arguments from ``argv`` (without the program name), or None for typer to parse.

    Accepted: ``check``, then spec paths (``-`` among them) and the options of CHECK_OPTIONS in
    any order, a value after its option or after ``=`` (long options), ``--`` before paths only;
    an option given twice keeps its last value, a repeatable one each. Passed on to typer:
    anything else (help, an unknown option, ``-fjson``, a missing, empty or dash-led value, a
    --format outside CHECK_FORMATS, text that is not UTF-8, Windows, whose shell leaves
    wildcards to the program).
    """
    if os.name == "nt" or not argv or argv[0] != "check":
        return None
    args: dict = {"paths": [], "select": None, "ignore": None}
    tokens = iter(argv[1:])
    only_paths = False
    for token in tokens:
        if not _plain(token):
            return None
        if only_paths or token == "-" or not token.startswith("-"):
            args["paths"].append(token)
            continue
        if token == "--":
            only_paths = True
            continue
        name, equals, value = token.partition("=") if token.startswith("--") else (token, "", "")
        if name not in CHECK_OPTIONS:
            return None
        key, takes_value, repeatable = CHECK_OPTIONS[name]
        if not takes_value:
            if equals:
                return None
            args[key] = True
            continue
        if not equals:
            value = next(tokens, "")
        if not _plain(value) or value.startswith("-"):
            return None
        if repeatable:
            args[key] = [*(args[key] or ()), value]
        else:
            args[key] = value
    if args.get("fmt", "auto") not in CHECK_FORMATS:
        return None
    for key in _PATH_OPTIONS:
        if key in args:
            args[key] = Path(args[key])
    return args


def _plain(token: str) -> bool:
    """Not empty and encodable as UTF-8 (typer validates its values; an undecodable argument it may refuse)."""
    try:
        token.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return bool(token)


def check(
    paths: list[str],
    fmt: str = "auto",
    output: Path | None = None,
    strict: bool = False,
    select: list[str] | None = None,
    ignore: list[str] | None = None,
    allow_outside: bool = False,
    config: Path | None = None,
    no_config: bool = False,
    deep: bool = False,
    stdin_filename: str | None = None,
    skip_non_specs: bool = False,
) -> int:
    """``emaspec check``: the report written, its exit code (0, 1; 2 when it could not run, said on stderr)."""
    from emaspec.output.formats import render
    from emaspec.runner import check_paths, check_stdin

    try:
        if deep:
            from emaspec import extras

            extras.need("analysis", "emaspec check --deep")
        opts = options(
            no_config,
            config,
            select=codes(select, "--select"),
            ignore=codes(ignore, "--ignore"),
            strict=strict,
            allow_outside=allow_outside,
            deep=deep,
            skip_non_specs=skip_non_specs,
        )
        paths = [str(Path(p)) for p in paths]
        if not paths and stdin_filename is None:
            raise UsageError("give spec files or folders to check, or - to read a spec from standard input")
        if paths in ([], ["-"]):
            report = check_stdin(read_stdin(stdin_filename), stdin_filename, opts)
        elif "-" in paths:
            raise UsageError("- (standard input) cannot be mixed with files")
        else:
            report = check_paths(paths, opts)
        if fmt == "auto":
            fmt = "github" if os.environ.get("GITHUB_ACTIONS") == "true" else "text"
        guard([output], report.files, opts)
        emit(render(report, fmt, colour=output is None and wants_colour(sys.stdout)), output, allow_outside)
    except EmaspecError as exc:
        return failed(exc)
    return report.exit_code


def wants_colour(stream) -> bool:
    """Whether text to ``stream`` is coloured: never with NO_COLOR (https://no-color.org), always
    with FORCE_COLOR (https://force-color.org), each when set and not empty, NO_COLOR first (as
    Python's own colours decide); else on a terminal that is not TERM=dumb."""
    if os.environ.get("NO_COLOR"):
        return False
    if os.environ.get("FORCE_COLOR"):
        return True
    if os.environ.get("TERM") == "dumb":
        return False
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(isatty and isatty())
    except ValueError:  # a closed stream
        return False


def read_stdin(name: str | None) -> bytes:
    """The spec on standard input, at most emaspec.spec.load.MAX_SPEC_BYTES (UsageError past it, or
    when standard input is closed or cannot be read)."""
    from emaspec.spec.load import read_spec_stream

    shown = name or "<stdin>"
    stream = getattr(sys.stdin, "buffer", None) if sys.stdin is not None else None
    try:
        return read_spec_stream(stream, f"{shown} (standard input)")
    except OSError as exc:
        raise UsageError(f"{shown} (standard input): cannot read: {exc.strerror or exc}") from None


def run_check(args: dict) -> int:
    """:func:`check` as the program runs it, its ends as typer's: an unexpected exception is an
    internal error (exit 2, one line), a broken pipe exit 1, end of input exit 1 after a newline."""
    import errno

    try:
        return check(**args)
    except EOFError:
        sys.stderr.write("\n")
        return 1
    except OSError as exc:
        if exc.errno != errno.EPIPE:
            return internal_error(exc)
        from typer._click.utils import PacifyFlushWrapper  # the reader left: flushing at exit must not fail

        sys.stdout, sys.stderr = PacifyFlushWrapper(sys.stdout), PacifyFlushWrapper(sys.stderr)
        return 1
    except Exception as exc:
        return internal_error(exc)


def internal_error(exc: Exception) -> int:
    """Exit 2 for an unexpected exception, in one line, no traceback (after Ctrl-C: its aftermath, unsaid)."""
    from emaspec import extras, interrupt

    missing = extras.missing_extra(exc)
    if missing is not None:  # an import of an extra the command's own need() did not foresee
        sys.stderr.write(f"emaspec: {missing}\n")
        return 2
    if not interrupt.interrupted():  # else it is the interrupt's aftermath
        said = " ".join(str(exc).split())  # one line, whatever the exception's text holds
        sys.stderr.write(f"emaspec: internal error: {type(exc).__name__}: {said} (please report it)\n")
    return 2


def failed(exc: EmaspecError) -> int:
    """Exit 2 for an error emaspec could not run past, said in one line on stderr."""
    from emaspec.output.formats import one_line

    sys.stderr.write(f"emaspec: {one_line(str(exc))}\n")
    sys.stderr.flush()
    return 2


# ---- steps every command shares ----------------------------------------------------------


def options(no_config: bool, config: Path | None, **others):
    """CheckOptions from the shared configuration options (--config and --no-config exclude each other)."""
    from emaspec.runner import CheckOptions

    if config is not None and no_config:
        raise UsageError("--config and --no-config exclude each other")
    return CheckOptions(use_config=not no_config, config=config, **others)


def codes(values: list[str] | None, option: str) -> tuple[str, ...]:
    """The rule codes of --select or --ignore (repeatable, comma-separated); an unknown one, or too
    many, is a UsageError (emaspec.checks.registry.valid_codes, which the configuration files share)."""
    from emaspec.checks.registry import valid_codes

    return valid_codes((c.strip() for v in values or () for c in v.split(",") if c.strip()), option)


def emit(text: str, output: Path | None, allow_outside: bool | None = None) -> None:
    """``text`` to stdout, or atomically to ``output`` (its folders made).

    ``allow_outside``: whether ``output`` may lead out of the working tree through a symlink
    (emaspec.fileio.refuse_leaving_tree; None: the command has no --allow-outside). Checked
    before a folder is made, so a linked folder gets no new subfolder either.
    """
    from emaspec import interrupt

    interrupt.check()  # a Ctrl-C that a library swallowed: write nothing
    if output is None:
        sys.stdout.write(text)
    else:
        from emaspec.fileio import refuse_leaving_tree, write_atomic

        refuse_leaving_tree(output, allow_outside)
        make_folder(output.parent)
        write_atomic(output, text, allow_outside)


def guard(outputs, reports, opts, *extra) -> None:
    """An output must not land on an input of the run (a spec, its profiles, its configuration): exit 2."""
    from emaspec.fileio import refuse_overwriting
    from emaspec.runner import inputs_of

    outputs = [o for o in outputs if o is not None]
    if outputs:
        inputs = [p for r in reports for p in inputs_of(r, opts)] + [e for e in extra if e is not None]
        refuse_overwriting(outputs, inputs)


def make_folder(folder: Path) -> None:
    """Create an output's missing folders, as render does for its output folder."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"{folder}: cannot create the output folder: {exc.strerror}") from None
