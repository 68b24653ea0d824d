"""The command line: parse options, call the library, format, exit. Nothing else.

Exit codes (a contract): 0 no error-level finding; 1 error-level findings (warnings too
with --strict); 2 the tool could not do its job (no such file, bad option, internal error);
130 interrupted (Ctrl-C).
"""

from __future__ import annotations

import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Optional

import typer
from typer.core import TyperCommand, TyperGroup

from emaspec import __version__, commands, extras
from emaspec.errors import EmaspecError, UsageError


def _summary(help_text: str | None) -> str:
    """The first paragraph of a command's help, whole, on one line."""
    return " ".join((help_text or "").strip().split("\n\n", 1)[0].split())


def _argument_name(param) -> str:
    name = param.metavar or param.name.upper()
    name += "..." if param.nargs != 1 else ""
    return name if param.required else f"[{name}]"


class _Group(TyperGroup):
    """The top-level help: every command with its whole one-line summary (never cut with "...")."""

    def format_commands(self, ctx, formatter) -> None:
        commands = [(name, self.get_command(ctx, name)) for name in self.list_commands(ctx)]
        rows = [(name, _summary(cmd.help)) for name, cmd in commands if cmd is not None and not cmd.hidden]
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


class _Command(TyperCommand):
    """A command's help as ruff's reads: ``PATH...`` in the usage line and beside its help, no types."""

    def collect_usage_pieces(self, ctx) -> list[str]:
        pieces = [self.options_metavar] if self.options_metavar else []
        return pieces + [_argument_name(p) for p in self.get_params(ctx) if p.param_type_name == "argument"]

    def format_options(self, ctx, formatter) -> None:
        params = self.get_params(ctx)
        arguments = [(_argument_name(p), p.help or "") for p in params if p.param_type_name == "argument"]
        options = [r for p in params if p.param_type_name == "option" and (r := p.get_help_record(ctx))]
        for title, rows in (("Arguments", arguments), ("Options", options)):
            if rows:
                with formatter.section(title):
                    formatter.write_dl(rows)


app = typer.Typer(
    name="emaspec",
    help="Specification compiler for aircraft electromechanical actuators.",
    cls=_Group,
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)


# options several commands share
NoConfig = Annotated[bool, typer.Option("--no-config", help="Ignore .emaspec.yaml and [tool.emaspec].")]
ConfigFile = Annotated[
    Optional[Path],
    typer.Option(
        "--config", metavar="FILE", help="Read the configuration from FILE (.emaspec.yaml form, or a pyproject.toml)."
    ),
]
AllowOutside = Annotated[
    bool,
    typer.Option(
        "--allow-outside",
        help="Let specs reference data files outside their own folder, and outputs go through a symlink "
        "that leads out of the working tree.",
    ),
]


Format = StrEnum("Format", [(name, name) for name in commands.CHECK_FORMATS])


def _version(value: bool) -> None:
    if value:
        typer.echo(f"emaspec {__version__}")
        raise typer.Exit(0)


@app.callback()
def _main(
    version: Annotated[
        bool, typer.Option("--version", "-V", callback=_version, is_eager=True, help="Print the version and exit.")
    ] = False,
) -> None:
    """Specification compiler for aircraft electromechanical actuators."""


def _fail(exc: EmaspecError) -> typer.Exit:
    return typer.Exit(commands.failed(exc))


def _wrote(output: Path | None, *more: str | None) -> None:
    """``wrote FILE`` on stderr once a document is in place, as render says it; nothing when the document
    went to standard output (the document is the output then)."""
    said = [str(output)] if output is not None else []
    said += [m for m in more if m]
    if said:
        typer.echo(f"wrote {', '.join(said)}", err=True)


def _need(extra: str, what: str) -> None:
    """Exit 2 naming the extra to install when ``extra`` is not (emaspec.extras), before any of it is imported."""
    try:
        extras.need(extra, what)
    except EmaspecError as exc:
        raise _fail(exc) from None


@app.command(cls=_Command)
def check(
    paths: Annotated[
        Optional[list[Path]],
        typer.Argument(metavar="PATH", help="Spec files or folders of specs (*.yaml, *.yml); - reads standard input."),
    ] = None,
    fmt: Annotated[
        Format,
        typer.Option("--format", "-f", help="Output format; auto is github on GitHub Actions, else text."),
    ] = Format.auto,
    output: Annotated[
        Optional[Path], typer.Option("--output", "-o", metavar="FILE", help="Write the report to FILE.")
    ] = None,
    strict: Annotated[bool, typer.Option("--strict", help="Warnings fail the check too.")] = False,
    select: Annotated[
        Optional[list[str]],
        typer.Option("--select", metavar="CODES", help="Only these codes or prefixes (comma-separated)."),
    ] = None,
    ignore: Annotated[
        Optional[list[str]], typer.Option("--ignore", metavar="CODES", help="Leave out these codes or prefixes.")
    ] = None,
    allow_outside: AllowOutside = False,
    config: ConfigFile = None,
    no_config: NoConfig = False,
    deep: Annotated[
        bool, typer.Option("--deep", help="Also the time-domain verification (saturated model simulation).")
    ] = False,
    stdin_filename: Annotated[
        Optional[str],
        typer.Option(
            "--stdin-filename",
            metavar="NAME",
            help="The file name of the spec read from standard input: findings carry it, its data files "
            "and configuration are looked for from its folder.",
        ),
    ] = None,
    skip_non_specs: Annotated[
        bool,
        typer.Option(
            "--skip-non-specs",
            help="Pass over YAML files with no top-level emaspec: key (an info), as the pre-commit hook does.",
        ),
    ] = False,
) -> None:
    """Validate and cross-check specs; findings at file:line:col.

    \b
    Exit codes:
      0    no error-level finding
      1    error-level findings (warnings too with --strict)
      2    emaspec could not run: no such file, bad option or configuration, internal error
      130  interrupted (Ctrl-C); outputs already in place are left as they were
    """
    code = commands.check(
        list(paths or ()),
        fmt.value,
        output,
        strict=strict,
        select=select,
        ignore=ignore,
        allow_outside=allow_outside,
        config=config,
        no_config=no_config,
        deep=deep,
        stdin_filename=stdin_filename,
        skip_non_specs=skip_non_specs,
    )
    raise typer.Exit(code)


class DriversFormat(StrEnum):
    text = "text"
    json = "json"
    yaml = "yaml"


@app.command(cls=_Command)
def drivers(
    specs: Annotated[list[Path], typer.Argument(metavar="SPEC", help="Spec files.")],
    fmt: Annotated[DriversFormat, typer.Option("--format", "-f", help="Output format.")] = DriversFormat.text,
    output: Annotated[Optional[Path], typer.Option("--output", "-o", metavar="FILE", help="Write to FILE.")] = None,
    no_verify: Annotated[
        bool, typer.Option("--no-verify", help="Skip the time-domain verification (saturated model).")
    ] = False,
    figures: Annotated[
        Optional[Path],
        typer.Option(
            "--figures", metavar="DIR", help="Write each spec's pass-region figure here, as <spec>.pass-region.png."
        ),
    ] = None,
    allow_outside: AllowOutside = False,
    config: ConfigFile = None,
    no_config: NoConfig = False,
) -> None:
    """The figures the actuator must reach, and what governs each.

    Each driver (natural frequency, damping, speed, acceleration, actuator figures through
    the kinematics, power) with the requirement that governs it. JSON: one document for
    one spec, a list for several.

    \b
    Exit codes:
      0    drivers written
      1    a spec has error-level findings (printed instead of its drivers)
      2    emaspec could not run
      130  interrupted (Ctrl-C)
    """
    _need("analysis", "emaspec drivers")
    from emaspec.output import drivers as out
    from emaspec.output.formats import render
    from emaspec.runner import Report, compute_drivers

    try:
        if figures is not None and no_verify:
            raise UsageError("--figures draws the time-domain verification: it cannot go with --no-verify")
        docs, failed, texts, checked, drawn = [], [], [], [], 0
        options = commands.options(no_config, config, allow_outside=allow_outside)
        plots = [] if figures is None else [figures / f"{spec.stem}.pass-region.png" for spec in specs]
        from emaspec.fileio import refuse_leaving_tree

        for path in [output, *plots]:  # before anything is computed or a folder made
            refuse_leaving_tree(path, allow_outside)
        for spec in specs:
            result = compute_drivers(spec, options, verify=not no_verify)
            checked.append(result.check)
            if figures is not None:
                commands.guard([figures / f"{spec.stem}.pass-region.png"], [result.check], options)
            if any(f.level == "error" for f in result.check.findings):
                failed.append(result.check)
            elif not result.has_drivers:
                docs.append(
                    {"spec": result.check.file, "drivers": {}, "note": "the spec states no requirement to drive"}
                )
            else:
                docs.append(
                    out.drivers_document(
                        result.check.file,
                        result.dynamics,
                        result.verification,
                        result.kinematics,
                        result.architecture,
                        spec=result.check.loaded.spec,
                    )
                )
                if figures is not None:
                    commands.make_folder(figures)
                    drawn += out.write_pass_region(result, figures / f"{spec.stem}.pass-region.png", allow_outside)
        if failed:
            texts.append(render(Report(tuple(failed)), "json" if fmt is DriversFormat.json else "text"))
        if docs:
            texts.append({"text": out.to_text, "json": out.to_json, "yaml": out.to_yaml}[fmt.value](docs))
        commands.guard([output], checked, options)
        commands.emit("".join(texts), output, allow_outside)
    except EmaspecError as exc:
        raise _fail(exc) from None
    figures_said = f"{drawn} pass-region figure{'s' * (drawn != 1)} to {figures}/" if drawn else None
    _wrote(output, figures_said)
    raise typer.Exit(1 if failed else 0)


class ReducedFormat(StrEnum):
    yaml = "yaml"
    json = "json"


@app.command(cls=_Command)
def reduce(
    spec: Annotated[Path, typer.Argument(metavar="SPEC", help="The spec whose mission profiles to reduce.")],
    output: Annotated[
        Optional[Path], typer.Option("--output", "-o", metavar="FILE", help="Write the reduced document to FILE.")
    ] = None,
    fmt: Annotated[ReducedFormat, typer.Option("--format", "-f", help="yaml or json (default: by extension).")] = None,
    test_profiles: Annotated[
        Optional[Path],
        typer.Option("--test-profiles", metavar="DIR", help="Write the equivalent profiles as time series to DIR."),
    ] = None,
    chunk_rows: Annotated[
        int, typer.Option("--chunk-rows", min=1000, metavar="N", help="Rows read at a time (at least 1000).")
    ] = 120_000,  # emaspec.profile.readers.CHUNK_ROWS (tests/test_cli.py holds them equal)
    workers: Annotated[
        Optional[int],
        typer.Option(
            "--workers",
            min=1,
            max=1024,
            metavar="N",
            help="Reduce the files in parallel on a local Dask cluster of N (at most one a file and one a core).",
        ),
    ] = None,
    scheduler: Annotated[
        Optional[str],
        typer.Option(
            "--scheduler",
            metavar="ADDRESS",
            envvar="DASK_SCHEDULER_ADDRESS",
            help="Reduce the files on the Dask cluster at ADDRESS, tcp://HOST:PORT (its workers must read the same "
            "paths).",
        ),
    ] = None,
    allow_outside: AllowOutside = False,
    config: ConfigFile = None,
    no_config: NoConfig = False,
) -> None:
    """Reduce recorded flights to equivalent simplified profiles.

    The reduced document holds the figures the reduction computes (extremes, damage,
    thermal, equivalent sine and step), never a raw sample.

    \b
    Exit codes:
      0    the reduced document written
      1    the spec has error-level findings (printed)
      2    emaspec could not run (a profile cannot be read: file, column and row)
      130  interrupted (Ctrl-C); nothing written
    """
    _need("analysis", "emaspec reduce")
    from emaspec import reduced as out
    from emaspec.output.formats import render
    from emaspec.runner import Report, compute_drivers

    try:
        if workers is not None or scheduler is not None:
            extras.need("parallel", f"emaspec reduce {'--workers' if workers is not None else '--scheduler'}")
        options = commands.options(no_config, config, allow_outside=allow_outside)
        from emaspec.fileio import refuse_leaving_tree
        from emaspec.reduction import BENCH_FILES

        bench = [] if test_profiles is None else [test_profiles / n for n in BENCH_FILES]
        for path in [output, *bench]:  # before the long reduction
            refuse_leaving_tree(path, allow_outside)
        checked = compute_drivers(spec, options, verify=False)
        if any(f.level == "error" for f in checked.check.findings):
            commands.emit(render(Report((checked.check,)), "text"), None)
            raise typer.Exit(1)
        from emaspec.profile.files import mission_files
        from emaspec.reduction import reduce_spec, write_test_profiles

        commands.guard([output, *bench], [checked.check], options)

        if workers is not None and scheduler is not None:
            raise UsageError("--workers starts a local cluster, --scheduler uses a running one: give one of them")
        data_files = mission_files(checked.check.loaded.spec, spec.parent)
        files = len(data_files)
        if workers is not None:
            from emaspec.reduction.parallel import workers_note

            note = workers_note(workers, files)
            if note:
                typer.echo(f"emaspec: {note}", err=True)
        with _progress("reducing", files, [n for f in data_files for n in f.names], spec.parent) as advance:
            document = reduce_spec(
                checked.check.loaded.spec,
                spec,
                checked.dynamics,
                chunk_rows,
                advance,
                allow_outside=allow_outside,
                workers=workers,
                scheduler=scheduler,
            )
        chosen = fmt.value if fmt else ("json" if output and output.suffix == ".json" else "yaml")
        text = out.to_json(document) if chosen == "json" else out.to_yaml(document)
        benched = []
        if test_profiles is not None:
            benched = write_test_profiles(document, test_profiles, checked.check.loaded.spec, allow_outside)
        commands.emit(text, output, allow_outside)
    except EmaspecError as exc:
        raise _fail(exc) from None
    _wrote(output, f"{len(benched)} test profile files to {test_profiles}/" if test_profiles is not None else None)


@app.command(cls=_Command)
def synth(
    spec: Annotated[Path, typer.Argument(metavar="SPEC", help="The spec whose load model and hinge range to use.")],
    output: Annotated[
        Path, typer.Option("--output", "-o", metavar="FILE", help="Profile file: .csv, .csv.gz or .parquet.")
    ],
    seed: Annotated[
        int, typer.Option("--seed", min=0, max=2**64 - 1, metavar="N", help="Seed of the generator, 0 to 2**64-1.")
    ] = 1,
    rate: Annotated[
        float, typer.Option("--rate", min=1.0, max=1e5, metavar="HZ", help="Sample rate, 1 Hz to 100 kHz. [Hz]")
    ] = 10.0,
    scale: Annotated[
        float,
        typer.Option(
            "--scale", min=0.01, max=1000.0, metavar="X", help="Stretch every phase's duration, 0.01 to 1000."
        ),
    ] = 1.0,
    config: ConfigFile = None,
    no_config: NoConfig = False,
) -> None:
    """Write a deterministic synthetic flight at the hinge.

    Columns t, beta, q, alpha, moment and phase, from the spec's load model and hinge range.

    \b
    Exit codes:
      0    written
      1    the spec has error-level findings (printed)
      2    emaspec could not run
      130  interrupted (Ctrl-C); nothing written
    """
    from emaspec.runner import check_file

    try:
        report = check_file(spec, commands.options(no_config, config))
        if report.loaded.spec is None:
            from emaspec.output.formats import render
            from emaspec.runner import Report

            commands.emit(render(Report((report,)), "text"), None)
            raise typer.Exit(1)
        from emaspec.fileio import refuse_leaving_tree, refuse_overwriting

        refuse_leaving_tree(output)  # a committed symlink must not choose what synth overwrites
        refuse_overwriting([output], [spec])  # synth reads the spec alone (its profile it may write again)
        from emaspec.analyses.load import load_model
        from emaspec.profile.synth import missing_phases, write_flight

        spec_ = report.loaded.spec
        model = load_model(spec_)
        n = write_flight(spec_, output, model, rate=rate, seed=seed, scale=scale)
    except EmaspecError as exc:
        raise _fail(exc) from None
    missing = missing_phases(model)
    if missing:
        where = report.loaded.source.value(("load", "phases") if model else ())
        typer.echo(
            f"{report.loaded.file}:{where.line}:{where.column}: warning: the load model has no phase "
            f"{', '.join(missing)}: the hinge moment is written as zero there",
            err=True,
        )
    typer.echo(f"wrote {output}: {n} samples at {rate:g} Hz (seed {seed})")


def _progress(label: str, files: int = 0, names: list[str] = (), folder: Path = Path()):
    """A rich progress display of samples done against the estimated total (emaspec.profile.estimate),
    files done and the time left, on stderr when it is a terminal; a no-op otherwise.

    It yields ``advance(samples, files)``; None where there is no terminal.
    """
    import contextlib

    if not sys.stderr.isatty():
        return contextlib.nullcontext(None)

    @contextlib.contextmanager
    def bar():
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

        from emaspec.profile.estimate import total_rows

        expected = total_rows(list(names), folder)
        with Progress(
            TextColumn("{task.description}"),
            BarColumn(bar_width=20),
            TextColumn("{task.completed:,.0f}/{task.fields[expected]} samples {task.fields[files]} files"),
            TimeElapsedColumn(),
            TextColumn("ETA"),
            TimeRemainingColumn(),
            console=Console(stderr=True),  # the document may go to standard output
            transient=True,
        ) as progress:
            shown = lambda total: f"~{total:,.0f}" if total else "?"  # noqa: E731
            task = progress.add_task(label, total=expected, expected=shown(expected), files=f"0/{files}")
            done = {"samples": 0, "files": 0}

            def advance(samples: int, finished: int = 0) -> None:
                done["samples"] += samples
                done["files"] += finished
                total = expected
                if total is not None and done["samples"] > total:  # the estimate was short: never past 100 %
                    total = done["samples"] * (1 + (files - done["files"]) / max(files, 1))
                if done["files"] == files:
                    total = done["samples"]
                progress.update(
                    task,
                    completed=done["samples"],
                    total=total,
                    expected=shown(total),
                    files=f"{done['files']}/{files}",
                )

            yield advance

    return bar()


@app.command(cls=_Command)
def render(
    specs: Annotated[list[Path], typer.Argument(metavar="PATH", help="Spec files or folders of specs.")],
    output: Annotated[
        list[Path],
        typer.Option(
            "--output", "-o", metavar="OUT", help="Output file (format from its extension) or folder; repeatable."
        ),
    ],
    fmt: Annotated[
        Optional[list[str]],
        typer.Option(
            "--format", "-f", metavar="FORMATS", help="markdown, html, pdf, typst, reqif, json (for a folder output)."
        ),
    ] = None,
    reduced: Annotated[
        Optional[Path], typer.Option("--reduced", metavar="FILE", help="A reduced document from emaspec reduce.")
    ] = None,
    reduced_mismatch_ok: Annotated[
        bool,
        typer.Option(
            "--reduced-mismatch-ok", help="Render with a --reduced document of another spec or revision (noted)."
        ),
    ] = False,
    no_reduce: Annotated[bool, typer.Option("--no-reduce", help="Do not reduce the mission profiles.")] = False,
    jobs: Annotated[
        Optional[int],
        typer.Option(
            "--jobs",
            min=1,
            metavar="N",
            help="Processes that draw the figures (default: one an idle core, at most 4; 1: this one). Same bytes.",
        ),
    ] = None,
    template_dir: Annotated[
        Optional[Path],
        typer.Option(
            "--template-dir",
            metavar="DIR",
            help="Templates that override the shipped ones by name (run sandboxed: no commands, no files).",
        ),
    ] = None,
    allow_outside: AllowOutside = False,
    config: ConfigFile = None,
    no_config: NoConfig = False,
    with_fmu: Annotated[
        bool,
        typer.Option(
            "--with-fmu", help="Attach the actuator's FMU, the dynamic requirements' reference model (runs cc)."
        ),
    ] = False,
) -> None:
    """Render the requirements document: Markdown, HTML, PDF, ReqIF, JSON.

    Every output of the run is written, or none (a failure or a kill leaves the old ones).

    \b
    Exit codes:
      0    written
      1    a spec has error-level findings (printed; nothing written)
      2    emaspec could not run (nothing written)
      130  interrupted (Ctrl-C)
    """
    _need("render", "emaspec render")
    from emaspec.output.formats import render as render_findings
    from emaspec.render import render_run
    from emaspec.runner import Report

    try:
        opts = commands.options(no_config, config)
        run = render_run(
            list(specs),
            list(output),
            fmt,
            reduced_path=reduced,
            reduced_mismatch_ok=reduced_mismatch_ok,
            reduce=not no_reduce,
            template_dir=template_dir,
            use_config=opts.use_config,
            config=opts.config,
            allow_outside=allow_outside,
            jobs=jobs,
            progress=_stages("render"),
            with_fmu=with_fmu,
        )
        if run.failed:
            commands.emit(render_findings(Report(tuple(run.failed)), "text"), None)
            typer.echo("emaspec: nothing written (a spec has errors)", err=True)
        else:
            for warning in run.warnings:  # a journal emaspec did not write: never obeyed (emaspec.transaction)
                typer.echo(f"emaspec: warning: {warning}", err=True)
            if run.written:
                typer.echo(_render_summary(run), err=True)
    except EmaspecError as exc:
        raise _fail(exc) from None
    raise typer.Exit(1 if run.failed else 0)


def _stages(command: str):
    """``progress(stage)``: a line on stderr a stage when it is a terminal, with the time since the start; else None."""
    if not sys.stderr.isatty():
        return None
    import time

    start = time.monotonic()

    def tell(stage: str) -> None:
        typer.echo(f"emaspec {command}: {stage} ({time.monotonic() - start:.0f} s)", err=True)

    return tell


def _render_summary(run) -> str:
    """``wrote 24 files to build/: 2 documents x 2 formats, 17 figures, 3 test profile files``."""

    def n(count: int, what: str) -> str:
        return f"{count} {what}{'s' if count != 1 else ''}"

    if len(run.written) == 1:  # as reduce and schema say it
        return f"wrote {run.written[0]}"
    folders = sorted({str(p.parent) for p in run.written})
    where = f"{folders[0].rstrip('/')}/" if len(folders) == 1 else f"{len(folders)} folders"
    stems, formats = {p.stem for p in run.documents}, {p.suffix for p in run.documents}
    grid = len(run.documents) == len(stems) * len(formats)
    docs = f"{n(len(stems), 'document')} x {n(len(formats), 'format')}" if grid else n(len(run.documents), "document")
    parts = [docs]
    figures = len(run.written) - len(run.documents) - len(run.attachments)
    if figures:
        parts.append(n(figures, "figure"))
    models = sum(p.suffix == ".fmu" for p in run.attachments)  # the rest: the test profiles the matrix cites
    if len(run.attachments) > models:
        parts.append(n(len(run.attachments) - models, "test profile file"))
    if models:
        parts.append(n(models, "FMU"))
    return f"wrote {n(len(run.written), 'file')} to {where}: {', '.join(parts)}"


@app.command(cls=_Command)
def export(
    spec: Annotated[Path, typer.Argument(metavar="SPEC", help="The spec file.")],
    output: Annotated[Path, typer.Option("--output", "-o", metavar="DIR", help="Output folder.")],
    fmt: Annotated[
        Optional[list[str]], typer.Option("--format", "-f", metavar="FORMATS", help="fmu, json (default fmu).")
    ] = None,
    limits: Annotated[
        str,
        typer.Option(
            "--limits", metavar="WHICH", help="verified (the document's verified pair, default) or stated (the spec's)."
        ),
    ] = "verified",
    no_compile: Annotated[
        bool, typer.Option("--no-compile", help="A source-only FMU: do not run the C compiler.")
    ] = False,
    allow_outside: AllowOutside = False,
) -> None:
    """Export the specified actuator as an FMU (FMI 2.0) or JSON.

    The FMU holds Co-Simulation and Model Exchange, its C sources always, and a binary
    for this platform where a C compiler (cc, gcc, clang or $CC) is found. Every output
    is written, or none.

    \b
    Exit codes:
      0    written
      1    the spec lacks what the model needs (said, located; nothing written)
      2    emaspec could not run (nothing written)
      130  interrupted (Ctrl-C)
    """
    _need("render", "emaspec export")
    from emaspec.model.actuator import ModelError
    from emaspec.model.export import export as run_export
    from emaspec.model.export import parse_formats

    try:
        run = run_export(spec, output, parse_formats(fmt), limits, not no_compile, allow_outside)
    except ModelError as exc:
        typer.echo(f"emaspec: {exc}", err=True)
        raise typer.Exit(1) from None
    except EmaspecError as exc:
        raise _fail(exc) from None
    for warning in run.warnings:
        typer.echo(f"emaspec: warning: {warning}", err=True)
    typer.echo(f"wrote {', '.join(str(p) for p in run.written)}", err=True)
    raise typer.Exit(0)


class CompareFormat(StrEnum):
    text = "text"
    markdown = "markdown"
    json = "json"


@app.command(cls=_Command)
def compare(
    a: Annotated[Path, typer.Argument(metavar="A", help="The reference spec (A).")],
    b: Annotated[Path, typer.Argument(metavar="B", help="The spec compared with it (B).")],
    fmt: Annotated[CompareFormat, typer.Option("--format", "-f", help="Output format.")] = CompareFormat.text,
    output: Annotated[Optional[Path], typer.Option("--output", "-o", metavar="FILE", help="Write to FILE.")] = None,
    fail_if_more_severe: Annotated[
        bool,
        typer.Option(
            "--fail-if-more-severe",
            help="Exit 1 when any requirement of B is more severe than A's, ambiguous or not comparable.",
        ),
    ] = False,
    no_reduce: Annotated[bool, typer.Option("--no-reduce", help="Leave the mission profiles out.")] = False,
    no_config: NoConfig = False,
) -> None:
    """Diff two specs' requirements, with the severity of each change.

    Requirements paired by their full identifier: added, removed, changed (A's value -> B's,
    in the document's units), each more or less severe; then the informative figures (derived
    model, motor, transmission, thermal, kinematics). Values of different dimension or frame
    are "not comparable"; a requirement that could pair with two is "ambiguous".

    \b
    Exit codes:
      0    compared
      1    B is more severe, ambiguous or not comparable somewhere (with --fail-if-more-severe;
           named on stderr), or a spec has errors or did not load
      2    emaspec could not run
      130  interrupted (Ctrl-C)
    """
    _need("analysis", "emaspec compare")
    from emaspec import compare as cmp
    from emaspec.output.formats import render as render_findings
    from emaspec.runner import Report

    try:
        ca = cmp.compile_spec(a, reduce=not no_reduce, use_config=not no_config)
        cb = cmp.compile_spec(b, reduce=not no_reduce, use_config=not no_config)
        bad = [(path, c) for path, c in ((a, ca), (b, cb)) if c.document is None]
        if bad:
            shown = tuple(c.report for _, c in bad if any(f.level == "error" for f in c.report.findings))
            if shown:  # a spec whose load errors are all suppressed has no "0 errors" line: stderr says why
                commands.emit(render_findings(Report(shown), "text"), None)
            for path, c in bad:
                typer.echo(f"emaspec: {cmp.why_not_compiled(path, c)}", err=True)
            raise typer.Exit(1)
        changes = cmp.compare(ca, cb)
        writer = {"text": cmp.to_text, "markdown": cmp.to_markdown, "json": cmp.to_json}[fmt.value]
        commands.guard([output], [ca.report, cb.report], commands.options(no_config, None))
        commands.emit(writer(str(a), str(b), changes), output)
    except EmaspecError as exc:
        raise _fail(exc) from None
    _wrote(output)
    worse = cmp.more_severe(changes)
    if fail_if_more_severe and worse:
        for c in worse:
            typer.echo(f"emaspec: {c.severity} in {b}: {c.key} {c.what}: {c.a or '—'} -> {c.b or '—'}", err=True)
        raise typer.Exit(1)
    raise typer.Exit(0)


@app.command(cls=_Command)
def rules(
    code: Annotated[Optional[str], typer.Argument(metavar="CODE", help="Show this rule in full.")] = None,
) -> None:
    """List the rules, or show one in full.

    The list: code, level, name and what each checks; with a CODE, its documentation and
    a failing example.
    """
    from emaspec.checks import RULES

    if code is not None:
        rule = RULES.get(code)
        if rule is None:
            raise _fail(UsageError(f"unknown rule code {code!r}"))
        typer.echo(f"{rule.code} {rule.name} [{rule.level}]\n\n{rule.doc()}")
        return
    for rule in (RULES[c] for c in sorted(RULES)):
        typer.echo(f"{rule.code}  {rule.level:<7}  {rule.name:<26}  {rule.summary()}")


class SchemaFormat(StrEnum):
    json = "json"
    markdown = "markdown"


@app.command(cls=_Command)
def schema(
    output: Annotated[
        Optional[Path], typer.Option("--output", "-o", metavar="FILE", help="Write the schema to FILE.")
    ] = None,
    fmt: Annotated[
        SchemaFormat, typer.Option("--format", "-f", help="json: JSON Schema; markdown: the format reference.")
    ] = SchemaFormat.json,
    reduced: Annotated[
        bool, typer.Option("--reduced", help="The schema of the reduced-profile document instead.")
    ] = False,
) -> None:
    """Print the JSON Schema of the spec format, or its reference.

    The schema is for yaml-language-server (completion and hover in editors); the
    reference (-f markdown) is the format's tables as in README.md.
    """
    from emaspec.spec.schema import spec_schema_text

    try:
        if reduced:
            from emaspec.reduced import reduced_schema_text

            text = reduced_schema_text()
        elif fmt is SchemaFormat.markdown:
            from emaspec.spec.reference import format_reference

            text = format_reference()
        else:
            text = spec_schema_text()
        commands.emit(text, output)
    except EmaspecError as exc:
        raise _fail(exc) from None
    _wrote(output)


@app.command(cls=_Command)
def init(
    name: Annotated[
        str, typer.Argument(metavar="NAME", help="Actuator name; the spec is written to NAME.yaml unless --output.")
    ],
    output: Annotated[
        Optional[Path], typer.Option("--output", "-o", metavar="FILE", help="Write the spec to FILE.")
    ] = None,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")] = False,
) -> None:
    """Write a commented starter spec that passes `check --strict`."""
    from emaspec.fileio import write_atomic
    from emaspec.spec.starter import file_name, starter_text

    try:
        text = starter_text(name)  # a name it cannot make a valid starter of is refused first
        target = output or Path(file_name(name))
        if target.exists() and not force:
            raise UsageError(f"{target}: exists already; use --force to overwrite")
        write_atomic(target, text)
    except EmaspecError as exc:
        raise _fail(exc) from None
    typer.echo(f"wrote {target}; next: emaspec check {target}")


def run() -> int:
    """The command line as the program runs it: its exit code (0, 1, 2; 130 is emaspec.interrupt's).

    Any unexpected exception is an internal error, exit 2, one line, no traceback.
    """
    from typer._click.exceptions import ClickException

    from emaspec import interrupt

    try:
        return app(standalone_mode=False) or 0
    except ClickException as exc:  # a usage error: its message and the usage line
        exc.show()
        return exc.exit_code
    except typer.Abort:
        return interrupt.EXIT if interrupt.interrupted() else 1
    except SystemExit as exc:
        return exc.code
    except Exception as exc:
        return commands.internal_error(exc)
