"""``emaspec export``: the specified actuator written as an FMU and/or its model as JSON, without typer.

The outputs of one run are written all or none (emaspec.transaction.write_files): a failed
compile raises before anything is written, so no partial archive is ever left. An output
onto an input of the run, a symlink or a device is refused as ``render`` refuses it.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from emaspec.errors import UsageError
from emaspec.model.actuator import ActuatorModel, model_of_file

FORMATS = ("fmu", "json")


@dataclass(frozen=True)
class ExportRun:
    """What an export wrote, and its warnings (one line each)."""

    written: tuple[Path, ...]
    warnings: tuple[str, ...] = ()
    model: ActuatorModel | None = field(default=None, compare=False)


def parse_formats(values: list[str] | None) -> tuple[str, ...]:
    """``-f fmu,json`` (repeatable, comma-separated) as a tuple; UsageError for an unknown one."""
    chosen = [f.strip() for v in values or ["fmu"] for f in v.split(",") if f.strip()]
    bad = [f for f in chosen if f not in FORMATS]
    if bad or not chosen:
        raise UsageError(f"--format {','.join(bad) or '(empty)'}: choose among {', '.join(FORMATS)}")
    return tuple(dict.fromkeys(chosen))


def model_json(model: ActuatorModel) -> str:
    """The model's parameters as JSON (SI units; infinities as null): for tools that do not read FMUs."""

    def clean(x):
        if isinstance(x, float):
            return None if not math.isfinite(x) else x
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        return x

    data = dataclasses.asdict(model)
    data["guid"] = model.guid
    return json.dumps(clean(data), indent=1, sort_keys=True) + "\n"


def export(
    spec: Path, folder: Path, formats=("fmu",), limits: str = "verified", compile: bool = True, allow_outside=False
) -> ExportRun:
    """Write ``folder``/<actuator id>.fmu (and .model.json) for the spec at ``spec``.

    ModelError (exit 1) where the spec lacks what the model needs; UsageError (exit 2) where an
    output cannot be written or the compile fails (nothing is written then).
    """
    from emaspec.fileio import refuse_leaving_tree, refuse_overwriting
    from emaspec.model.actuator import LIMIT_CHOICES
    from emaspec.model.fmu import build_fmu
    from emaspec.transaction import write_files

    if limits not in LIMIT_CHOICES:
        raise UsageError(f"--limits {limits}: choose {' or '.join(LIMIT_CHOICES)}")
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise UsageError(f"{folder}: is not a folder; export writes into a folder (-o DIR/)")
    refuse_leaving_tree(folder, allow_outside)
    model = model_of_file(spec, limits)
    stem = "".join(c if c.isalnum() or c in "-_." else "_" for c in model.actuator_id).lstrip(".") or "actuator"
    targets = {fmt: folder / f"{stem}.{'fmu' if fmt == 'fmu' else 'model.json'}" for fmt in formats}
    for target in targets.values():  # refused before the compile: a symlink or a device is never written through
        if target.is_symlink() or (target.exists() and not target.is_file()):
            what = "a symlink" if target.is_symlink() else "not a regular file"
            raise UsageError(f"{target}: is {what}; export writes regular files only and replaces nothing else")
    refuse_overwriting(list(targets.values()), [spec])
    files: dict[Path, bytes] = {}
    warnings: list[str] = []
    if "fmu" in targets:
        built = build_fmu(model, compile)
        files[targets["fmu"]] = built.data
        if built.warning:
            warnings.append(built.warning)
    if "json" in targets:
        files[targets["json"]] = model_json(model).encode("utf-8")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"{folder}: cannot create the output folder: {exc.strerror}") from None
    write_files(files)
    return ExportRun(tuple(files), tuple(warnings), model)
