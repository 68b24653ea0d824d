"""EMA-SPEC rules: the spec file itself (syntax, structure, units, references, coherence)."""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path
from typing import ClassVar

from pydantic import BaseModel

from emaspec.analyses.constraints import path_text
from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule, known_pattern
from emaspec.fileio import PathProblem, is_within, real_path
from emaspec.spec.ids import RequirementId, identity, requirement_ids

# ---- emitted by the loader (emaspec.spec.load) --------------------------------------------
# Each of these but EMA-SPEC-022 leaves no model (ParsedSpec.spec None): none can be suppressed
# (Rule.suppressible), so no suppression in the checked tree makes a spec that did not load pass.


class YamlSyntax(Rule):
    """The file is not valid YAML.

    Why: nothing can be checked in a file that does not parse; the message gives the
    position where the parser stopped.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: "unclosed
    """

    code, name, level = "EMA-SPEC-001", "spec.yaml-syntax", "error"
    suppressible: ClassVar[bool] = False  # the spec did not load


class NotAMapping(Rule):
    """The file is empty, or its top level is not a mapping of sections.

    Why: a spec is a mapping that starts with ``emaspec: 1``; an empty file or a list
    is most likely the wrong file.

    Failing example:
        - emaspec: 1
    """

    code, name, level = "EMA-SPEC-002", "spec.not-a-mapping", "error"
    suppressible: ClassVar[bool] = False  # the spec did not load


class DuplicateKey(Rule):
    """A mapping repeats a key.

    Why: YAML keeps only the last value without a word, so one of the two
    requirements would silently disappear.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear, motion: rotary}
    """

    code, name, level = "EMA-SPEC-003", "spec.duplicate-key", "error"
    suppressible: ClassVar[bool] = False  # the spec did not load


class Quantity(Rule):
    """A value is not a quantity of the kind its field expects.

    Why: a value in the wrong dimension ("0.12 m" for a time) or in an unknown unit is a
    typo that would otherwise change every derived number. A linear value on a rotary
    actuator (or the reverse) is caught here too, and so is a bare number where a
    dimension is expected (``amplitude: 0.5`` would be half a metre if read as SI): the
    message names the unit to write.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        dynamics:
          steps:
            - {from: 0 mm, to: 1 mm, response_time: 0.12 m}
    """

    code, name, level = "EMA-SPEC-004", "spec.quantity", "error"
    suppressible: ClassVar[bool] = False  # the spec did not load

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        """The profiles' column units, which the loader keeps as text: each a unit of its column's kind."""
        from emaspec import units
        from emaspec.profile.columns import column_kinds

        for i, ref in enumerate(ctx.spec.mission.profiles if ctx.spec.mission else ()):
            for role, kind in column_kinds(ctx.spec, ref).items():
                unit = getattr(ref.units, role)
                if unit is None:
                    continue
                try:
                    units.to_si(f"1 {unit}", kind)
                except units.QuantityError:
                    unit_of = kind.example.split(" ", 1)[-1]
                    frame = (
                        f": the {role} of a record at the {ref.at} of a {ctx.spec.actuator.motion} actuator"
                        if role in ("position", "load")
                        else ""
                    )
                    yield self.at(
                        ctx,
                        ("mission", "profiles", i, "units", role),
                        f'units.{role}: "{unit}" is not a unit of {kind.name} (e.g. "{unit_of}"){frame}',
                    )


class UnknownKey(Rule):
    """A key that the format does not know.

    Why: nothing is silently ignored; a misspelt key would otherwise drop a requirement.
    The message suggests the nearest known key.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motoin: linear}
    """

    code, name, level = "EMA-SPEC-005", "spec.unknown-key", "error"
    suppressible: ClassVar[bool] = False  # the spec did not load


class MissingKey(Rule):
    """A required key is missing, or a section lacks the parameters its model needs.

    Why: a requirement without its value cannot be checked or sent to a supplier.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron}
    """

    code, name, level = "EMA-SPEC-006", "spec.missing-key", "error"
    suppressible: ClassVar[bool] = False  # the spec did not load


class InvalidValue(Rule):
    """A value has the wrong type or is not one of the allowed choices.

    Why: e.g. ``motion`` is ``linear`` or ``rotary``; a list where a mapping belongs
    means the structure is off.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: sideways}
    """

    code, name, level = "EMA-SPEC-007", "spec.invalid-value", "error"
    suppressible: ClassVar[bool] = False  # the spec did not load


class NonFinite(Rule):
    """A number is NaN or infinite.

    Why: such a value poisons every result computed from it.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        dynamics: {damping: .nan}
    """

    code, name, level = "EMA-SPEC-008", "spec.non-finite", "error"
    suppressible: ClassVar[bool] = False  # the spec did not load


class OutOfRange(Rule):
    """A value lies outside its physical range: a negative duration, an overshoot of 100 % or more.

    Why: such values have no physical meaning and are typos (a sign, a missing %).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        dynamics:
          steps:
            - {from: 0 mm, to: 1 mm, response_time: -0.12 s}
    """

    code, name, level = "EMA-SPEC-009", "spec.out-of-range", "error"
    suppressible: ClassVar[bool] = False  # the spec did not load


class Version(Rule):
    """The spec's format version is missing or not one this emaspec reads.

    Why: a spec written for another format could be misread field by field.

    Failing example:
        emaspec: 2
        actuator: {id: A, name: Aileron, motion: linear}
    """

    code, name, level = "EMA-SPEC-013", "spec.version", "error"
    suppressible: ClassVar[bool] = False  # the spec did not load


class NotASpec(Rule):
    """A YAML file with no top-level ``emaspec:`` key, passed over (``check --skip-non-specs``).

    Why: the pre-commit hook is handed every YAML file of a repository (workflows,
    compose files); those are not specs and must not block a commit. Under
    ``--skip-non-specs`` (the hook's default) such a file gets this info and nothing else;
    without it, a file given to ``check`` is a spec, and a missing version is EMA-SPEC-013.
    A spec is told on the parse, not the bytes: a mapping with an ``emaspec`` key however
    written (a BOM, CR or NEL line breaks, an escape, a tag, a ``? `` or merge key, indented)
    is checked as ``check`` checks it; a file YAML cannot read that spells ``emaspec`` is
    reported (EMA-SPEC-001), as a linter reports what it cannot parse.

    Failing example:
        name: CI
        on: [push]
        jobs: {}
    """

    code, name, level = "EMA-SPEC-022", "spec.not-a-spec", "info"
    example_options: ClassVar[dict] = {"skip_non_specs": True}


# ---- checks on a validated spec -----------------------------------------------------------


class BandOrder(Rule):
    """A harmonic band whose ``from`` is not below its ``to``, or bands that overlap.

    Why: an inverted band bounds nothing, and overlapping bands give two bounds for the
    same frequency, one of which is then meaningless. Bands must be listed in order.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        dynamics:
          harmonic:
            amplitude: 1 mm
            bands:
              - {from: 0 Hz, to: 2 Hz, gain: {min: -3 dB}}
              - {from: 1 Hz, to: 3 Hz, gain: {min: -3 dB}}
    """

    code, name, level = "EMA-SPEC-010", "spec.band-order", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        harmonic = ctx.spec.dynamics and ctx.spec.dynamics.harmonic
        if not harmonic:
            return
        previous, previous_index = None, 0
        for i, band in enumerate(harmonic.bands):
            path = ("dynamics", "harmonic", "bands", i)
            if not band.from_ < band.to:
                yield self.at(
                    ctx,
                    (*path, "to"),
                    f"{ctx.name(path)}: to ({ctx.show((*path, 'to'), band.to)}) must be above "
                    f"from ({ctx.show((*path, 'from'), band.from_)})",
                    value=band.to,
                    limit=band.from_,
                    unit="Hz",
                )
                continue
            if previous is not None and band.from_ < previous.to:
                before = (*path[:-1], previous_index)
                yield self.at(
                    ctx,
                    (*path, "from"),
                    f"{ctx.name(path)} starts at {ctx.show((*path, 'from'), band.from_)}, inside "
                    f"{ctx.name(before)} (which ends at {ctx.show((*before, 'to'), previous.to)}); "
                    "list bands in order, without overlap",
                    value=band.from_,
                    limit=previous.to,
                    unit="Hz",
                )
            previous, previous_index = band, i


class MissingFile(Rule):
    """A file the spec references does not exist, a pattern matches none, or a profile names a file twice.

    Why: the analyses that need it (mission profiles) would otherwise be skipped or fail
    late; the path is resolved from the spec's own folder. A file named twice in one
    profile (two patterns that overlap) would count its flight twice: give it a count.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        mission:
          profiles:
            - {id: nominal, file: no-such-flight.csv, count: 20000}
    """

    code, name, level = "EMA-SPEC-011", "spec.missing-file", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        from emaspec.profile.files import is_pattern, profile_entries, profile_files

        root = _root(ctx)
        for name, path, resolved in _referenced_files(ctx):
            if isinstance(resolved, PathProblem):
                yield self.at(ctx, path, f'referenced file "{name}" cannot be opened: {resolved}')
            elif (ctx.allow_outside or is_within(resolved, root)) and not resolved.is_file():
                yield self.at(ctx, path, f'referenced file "{name}" does not exist (looked for {resolved})')
        mission = ctx.spec.mission
        for i, ref in enumerate(mission.profiles if mission else ()):
            files = profile_files(ref, i, ctx.folder)
            parts = [part for f in files for part in f.parts]
            for name, _, path in profile_entries(ref, i):
                if is_pattern(name) and not any(pattern == name and at == path for _, at, pattern in parts):
                    yield self.at(ctx, path, f'no file in the spec\'s folder matches the pattern "{name}"')
            names = [f.name for f in files]
            for f in files:
                if names.count(f.name) > 1 and f is next(g for g in files if g.name == f.name):
                    yield self.at(
                        ctx, f.path, f'"{f.name}" is named twice in profile {ref.id}: give it a count instead'
                    )


class PathOutside(Rule):
    """A referenced file lies outside the spec's folder tree.

    Why: a spec from elsewhere must not make emaspec read arbitrary files (``../../``,
    absolute paths, or a symlink in the folder that points out of it; the readers also
    refuse what an HDF5 file links to outside the folder). Allow it explicitly with
    ``emaspec check --allow-outside``.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        mission:
          profiles:
            - {id: nominal, file: /etc/passwd, count: 1}
    """

    code, name, level = "EMA-SPEC-012", "spec.path-outside", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        if ctx.allow_outside:
            return
        root = _root(ctx)
        for name, path, resolved in _referenced_files(ctx):
            if not isinstance(resolved, PathProblem) and not is_within(resolved, root):
                yield self.at(
                    ctx,
                    path,
                    f'referenced file "{name}" is outside the spec\'s folder; use --allow-outside to read it',
                )


def _root(ctx: CheckContext) -> Path:
    return real_path(ctx.folder)


def _referenced_files(ctx: CheckContext):
    """(name, spec path, resolved) of each data file of the mission (emaspec.profile.files; a flight's
    segments each), resolved (symlinks and ``..``), or the PathProblem that stops it."""
    from emaspec.profile.files import mission_files

    for f in mission_files(ctx.spec, ctx.folder):
        for name, path, _ in f.parts:
            try:
                resolved = real_path(ctx.folder / name)
            except PathProblem as exc:
                resolved = exc
            yield name, path, resolved


class BoundsOrder(Rule):
    """A lower bound above its upper bound: gain or phase min above max, travel or range inverted.

    Why: no actuator can meet such a pair, so it is a typo (a sign, swapped values).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {travel: [40 mm, -40 mm]}
    """

    code, name, level = "EMA-SPEC-014", "spec.bounds-order", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        spec = ctx.spec
        pairs: list[tuple[tuple, float | None, float | None, str]] = []
        if spec.dynamics and spec.dynamics.harmonic:
            for i, band in enumerate(spec.dynamics.harmonic.bands):
                base = ("dynamics", "harmonic", "bands", i)
                if band.gain:
                    pairs.append(((*base, "gain"), band.gain.min, band.gain.max, "-"))
                if band.phase:
                    pairs.append(((*base, "phase"), band.phase.min, band.phase.max, "rad"))
        for frame in ("hinge", "actuator"):
            limits = spec.limits and getattr(spec.limits, frame)
            if limits and limits.travel:
                unit = "rad" if frame == "hinge" or spec.actuator.motion == "rotary" else "m"
                pairs.append((("limits", frame, "travel"), *limits.travel, unit))
        if spec.kinematics and spec.kinematics.three_bar:
            pairs.append((("kinematics", "three_bar", "hinge_range"), *spec.kinematics.three_bar.hinge_range, "rad"))
        for path, low, high, unit in pairs:
            if low is not None and high is not None and not low < high:
                named = path[-1] in ("gain", "phase")
                lower, upper = ((*path, "min"), (*path, "max")) if named else ((*path, 0), (*path, 1))
                yield self.at(
                    ctx,
                    upper,
                    f"{ctx.name(path)} [{ctx.show(lower, low)}, {ctx.show(upper, high)}]: "
                    "the upper bound must be above the lower one",
                    value=high,
                    limit=low,
                    unit=unit,
                )


class UnknownCode(Rule):
    """A suppression names a code that no rule has: the spec's ``ignore`` list or a
    ``# emaspec: ignore[...]`` comment (or a comment names more than 1000 codes).

    Why: a misspelt code suppresses nothing, and the finding it was meant for still fails.
    A prefix (``EMA-SPEC``) is fine where it names at least one rule. A comment of more codes
    than a list may hold (emaspec.spec.yamlsource.MAX_CODES; the spec's ``ignore`` list of as
    many is EMA-SPEC-009) is refused whole: it suppresses nothing.

    Failing example:
        emaspec: 1
        ignore: [EMA-SPEC-999]
        actuator: {id: A, name: Aileron, motion: linear}
    """

    code, name, level = "EMA-SPEC-015", "spec.unknown-code", "warning"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        for i, code in enumerate(ctx.spec.ignore):
            if not known_pattern(code):
                yield self.at(
                    ctx, ("ignore", i), f'ignore names "{code}", which is not a rule code (see `emaspec rules`)'
                )


class UnusedSuppression(Rule):
    """A ``# emaspec: ignore[...]`` comment names a code that finds nothing on its line.

    Why: a suppression outlives the finding it was written for (the value was corrected, the
    rule changed); left standing, it hides the next real finding on that line unseen. As
    ruff's unused ``# noqa`` (RUF100), an info, so ``--strict`` does not fail on it. A code
    whose rules did not run (``--deep`` ones in a fast check, analyses after an error) is
    not judged.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}  # emaspec: ignore[EMA-SPEC-016]
    """

    code, name, level = "EMA-SPEC-031", "spec.unused-suppression", "info"


class ConfigNotObeyed(Rule):
    """A configuration found beside the specs sets ``allow_outside: true``, which is not obeyed.

    Why: the configuration found by the search upward from a spec (``.emaspec.yaml``, or
    ``[tool.emaspec]`` in a pyproject.toml) may be the checked tree's own: a pull request could
    let its spec read data files outside its folder, which only the user may allow. It is
    obeyed from ``--allow-outside``, or from a file given with ``--config``; found, it is this
    warning, at the configuration's line.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
    """

    code, name, level = "EMA-SPEC-032", "spec.config-not-obeyed", "warning"
    example_options: ClassVar[dict] = {"use_config": True}
    example_config: ClassVar[str] = "allow_outside: true\n"


class ZeroStep(Rule):
    """A step whose ``from`` equals its ``to``.

    Why: a step of zero magnitude has no response time; the requirement is void.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        dynamics:
          steps:
            - {from: 1 mm, to: 1 mm, response_time: 0.1 s}
    """

    code, name, level = "EMA-SPEC-016", "spec.zero-step", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        for i, step in enumerate(ctx.spec.dynamics.steps if ctx.spec.dynamics else ()):
            if step.from_ == step.to:
                path = ("dynamics", "steps", i)
                yield self.at(
                    ctx,
                    (*path, "to"),
                    f"{ctx.name(path)} has zero magnitude: from and to are both {ctx.show((*path, 'to'), step.to)}",
                )


class DuplicateId(Rule):
    """Two items of one list share an ``id`` (bands, steps, profiles) or a ``name`` (load phases),
    or two requirements of the document would carry the same identifier.

    Why: IDs name requirements in the document and in requirement tools; they must be unique.
    A requirement's identifier is its own ``id:`` (a band's or step's, ``{value: ..., id: ...}``
    on a limit or a life, ``mission.equivalents.sine_id``/``step_id``) or one derived from its
    path (emaspec.spec.ids); a given id may not repeat another, given or derived, in any
    section, and two are the same when they differ only in case, in Unicode compatibility
    forms or by the actuator's prefix (``id: STEP-2`` on a third step is the second step's
    ``A-STEP-2``): ``compare`` pairs requirements by identifier, and a reader does too.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        dynamics:
          steps:
            - {id: small, from: 0 mm, to: 1 mm, response_time: 0.1 s}
            - {id: small, from: 0 mm, to: 5 mm, response_time: 0.3 s}
    """

    code, name, level = "EMA-SPEC-017", "spec.duplicate-id", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        spec = ctx.spec
        lists: list[tuple[tuple, list, str]] = []
        if spec.dynamics:
            lists.append((("dynamics", "steps"), spec.dynamics.steps, "id"))
            if spec.dynamics.harmonic:
                lists.append((("dynamics", "harmonic", "bands"), spec.dynamics.harmonic.bands, "id"))
        if spec.mission:
            lists.append((("mission", "profiles"), spec.mission.profiles, "id"))
        if spec.load:
            lists.append((("load", "phases"), spec.load.phases, "name"))
        reported: set[tuple] = set()
        for path, items, key in lists:
            seen: dict[str, int] = {}
            for i, item in enumerate(items):
                ident = getattr(item, key)
                if ident is None:
                    continue
                if ident in seen:
                    reported.add((*path, i, key))
                    yield self.at(
                        ctx, (*path, i, key), f'{key} "{ident}" is used already by {ctx.name((*path, seen[ident]))}'
                    )
                seen.setdefault(ident, i)
        first: dict[str, RequirementId] = {}
        for rid in requirement_ids(spec):
            earlier = first.setdefault(identity(rid.id, spec.actuator.id), rid)
            if earlier is rid or rid.id_path in reported or not (rid.given or earlier.given):
                continue
            reported.add(rid.id_path)
            at = rid if rid.given else earlier
            other = earlier if at is rid else rid
            alike = (
                ""
                if at.id == other.id
                else f' (written "{other.id}": identifiers are told apart regardless of case and of the '
                f'prefix "{spec.actuator.id}-")'
            )
            yield self.at(
                ctx,
                at.id_path,
                f'requirement identifier "{at.id}" of {path_text(at.path)} is the identifier of '
                f"{path_text(other.path)} too{alike} ({ctx.where(other.id_path)})",
            )


class EmptyBand(Rule):
    """A harmonic band that bounds neither gain nor phase.

    Why: the band states no requirement; most likely its bounds were forgotten.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        dynamics:
          harmonic:
            amplitude: 1 mm
            bands:
              - {from: 0 Hz, to: 2 Hz}
    """

    code, name, level = "EMA-SPEC-018", "spec.empty-band", "warning"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        harmonic = ctx.spec.dynamics and ctx.spec.dynamics.harmonic
        for i, band in enumerate(harmonic.bands if harmonic else ()):
            bounds = [b for b in (band.gain, band.phase) if b is not None]
            if all(b.min is None and b.max is None for b in bounds):
                path = ("dynamics", "harmonic", "bands", i)
                yield self.at(ctx, path, f"{ctx.name(path)} bounds neither gain nor phase")


class DemandOutsideTravel(Rule):
    """A step demand, or the harmonic amplitude, goes beyond the travel stated in the same frame.

    Why: the actuator could never be tested on that demand; either the demand or the
    travel is wrong. A step's ``from`` and ``to`` are positions; the harmonic demand is
    x0* sin(w t) about the zero position (paper eq 1), so it spans [-x0*, x0*].

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {travel: [-40 mm, 40 mm]}
        dynamics:
          harmonic:
            amplitude: 50 mm
            bands:
              - {from: 0 Hz, to: 1 Hz, gain: {min: -3 dB}}
          steps:
            - {from: 0 mm, to: 50 mm, response_time: 0.5 s}
    """

    code, name, level = "EMA-SPEC-019", "spec.demand-outside-travel", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        dynamics, limits = ctx.spec.dynamics, ctx.spec.limits
        frame_limits = limits and dynamics and getattr(limits, dynamics.at)
        if not frame_limits or not frame_limits.travel:
            return
        low, high = frame_limits.travel
        unit = "rad" if dynamics.at == "hinge" or ctx.spec.actuator.motion == "rotary" else "m"
        path = ("limits", dynamics.at, "travel")
        travel = f"{ctx.name(path)} {ctx.range(path, low, high)} ({ctx.where(path)})"
        if dynamics.harmonic:
            x0 = dynamics.harmonic.amplitude
            if x0 > high or -x0 < low:
                limit = high if x0 > high else -low
                amplitude = ("dynamics", "harmonic", "amplitude")
                yield self.at(
                    ctx,
                    amplitude,
                    f"the harmonic demand spans [{ctx.show(amplitude, -x0)}, {ctx.show(amplitude, x0)}] about "
                    f"zero (eq 1), beyond {travel}",
                    value=x0,
                    limit=limit,
                    unit=unit,
                )
        for i, step in enumerate(dynamics.steps):
            for key, x in (("from", step.from_), ("to", step.to)):
                if not low <= x <= high:
                    path = ("dynamics", "steps", i, key)
                    yield self.at(
                        ctx,
                        path,
                        f"{ctx.name(path)} {ctx.show(path, x)} lies outside {travel}",
                        value=x,
                        limit=high if x > high else low,
                        unit=unit,
                    )


class TorqueOrder(Rule):
    """The motor's nominal torque is above its peak torque.

    Why: the continuous rating is by definition at most the transient one (paper fig 2).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        motor: {peak_torque: 1 N*m, nominal_torque: 2 N*m}
    """

    code, name, level = "EMA-SPEC-020", "spec.torque-order", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        motor = ctx.spec.motor
        if motor and motor.peak_torque and motor.nominal_torque and motor.nominal_torque > motor.peak_torque:
            nominal, peak = ("motor", "nominal_torque"), ("motor", "peak_torque")
            yield self.at(
                ctx,
                nominal,
                f"nominal_torque {ctx.show(nominal, motor.nominal_torque)} must not exceed "
                f"peak_torque {ctx.show(peak, motor.peak_torque)}",
                value=motor.nominal_torque,
                limit=motor.peak_torque,
                unit="N*m",
            )


class KBetaTableOrder(Rule):
    """A ``k_beta_table`` whose dynamic pressures do not increase strictly.

    Why: k_beta = f(q) is interpolated in q (paper fig 12); a repeated or decreasing q
    makes the interpolation ambiguous, most likely a typo.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        load:
          phases:
            - name: cruise
              k_c: 0.02 N*m/Pa
              k_alpha: -0.1 N*m/Pa/rad
              k_beta_table: [[5 kPa, -0.7 N*m/Pa/rad], [4 kPa, -0.6 N*m/Pa/rad]]
    """

    code, name, level = "EMA-SPEC-021", "spec.k-beta-table-order", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        for i, phase in enumerate(ctx.spec.load.phases if ctx.spec.load else ()):
            table = phase.k_beta_table or []
            for j in range(1, len(table)):
                if not table[j][0] > table[j - 1][0]:
                    path = ("load", "phases", i, "k_beta_table")
                    yield self.at(
                        ctx,
                        (*path, j, 0),
                        f"q must increase along {ctx.name(path)} (phase {phase.name}): "
                        f"{ctx.show((*path, j, 0), table[j][0])} after {ctx.show((*path, j - 1, 0), table[j - 1][0])}",
                        value=table[j][0],
                        limit=table[j - 1][0],
                        unit="Pa",
                    )


class TextCharacters(Rule):
    """A text of the spec holds a character that XML 1.0 cannot carry (a control character, U+FFFE).

    Why: every text of the spec (names, descriptions, ids, document control) reaches the
    requirements document, and its ReqIF and HTML forms are XML: such a character makes
    them unreadable by a requirements tool. Found here, before anything is rendered.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: "Aileron\\x01", motion: linear}
    """

    code, name, level = "EMA-SPEC-030", "spec.text-characters", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        for path, text in _texts(ctx.spec, ()):
            bad = _NOT_XML_CHAR.search(text)
            if bad:
                yield self.at(
                    ctx,
                    path,
                    f"{path_text(path)} holds U+{ord(bad.group()):04X} (character {bad.start() + 1}), "
                    "which XML 1.0 cannot carry (ReqIF, HTML)",
                )


# Characters XML 1.0 cannot carry at all, not even as character references (XML 1.0, 2.2 Char).
_NOT_XML_CHAR = re.compile("[^\t\n\r\u0020-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def _texts(value, path: tuple) -> Iterator[tuple[tuple, str]]:
    """Every string in a validated spec with its spec path (YAML keys, list indices)."""
    if isinstance(value, str):
        yield path, value
    elif isinstance(value, BaseModel):
        for name, info in type(value).model_fields.items():
            yield from _texts(getattr(value, name), (*path, info.alias or name))
    elif isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            yield from _texts(item, (*path, i))
