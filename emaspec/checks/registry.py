"""The registry of rules: one class a rule, a stable code, its docstring is its documentation.

A rule is either *emitted* by the loader (syntax, structure, units: the loader names the
rule's code) or a *check* that reads a validated spec and yields findings. Both kinds are
declared the same way, so ``emaspec rules`` lists every code emaspec can report.

Each docstring says what the rule checks, why, and gives a failing example after a line
``Failing example:``; tests read those examples and assert the rule fires on them.
"""

from __future__ import annotations

import difflib
import inspect
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar

from emaspec.checks.findings import Finding, Level
from emaspec.errors import UsageError
from emaspec.spec.shown import Shown
from emaspec.spec.yamlsource import MAX_CODES, path_text

if TYPE_CHECKING:
    from emaspec.spec.model import Spec
    from emaspec.spec.yamlsource import Mark, SourceMap

RULES: dict[str, type[Rule]] = {}


@dataclass(frozen=True)
class CheckContext:
    """What a check sees: the validated spec, where its values stand, run options, and the
    analyses of the spec (computed once, on first use, whichever rule asks first)."""

    spec: Spec
    source: SourceMap
    file: str
    folder: Path
    allow_outside: bool = False
    deep: bool = False
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    def analysis(self, name: str, compute):
        """The result of ``compute()`` under ``name``, computed once per spec."""
        if name not in self._cache:
            self._cache[name] = compute()
        return self._cache[name]

    def where(self, path: tuple) -> str:
        """``file:line:col`` of the value at ``path``, for messages that name other requirements."""
        mark = self.source.value(path)
        return f"{self.file}:{mark.line}:{mark.column}"

    # ---- how messages say things: one name an item, numbers in the spec's own units ----

    @staticmethod
    def name(path: tuple) -> str:
        """The one name of an item: ``dynamics.steps[1]`` (0-based, as ``drivers`` says it)."""
        return path_text(path)

    def show(self, path: tuple | None, si: float, unit: str | None = None) -> str:
        """An SI value as the spec writes it at ``path`` (``"5 mm"``); ``unit`` (an SI label,
        "m/s") names its kind where path is None or holds another kind (emaspec.spec.shown)."""
        return self._shown().show(path, si, unit)

    def range(self, path: tuple, low: float, high: float) -> str:
        """``[-5 mm, 5 mm]``: the pair at ``path`` in the spec's units."""
        return self._shown().range(path, low, high)

    def stated(self, path: tuple) -> str:
        """The value at ``path`` as the user wrote it (``"-75 deg"``)."""
        written = self.source.written.get(tuple(path))
        return str(written) if written is not None else "(default)"

    def _shown(self) -> Shown:
        return self.analysis("shown", lambda: Shown.of(self.spec, self.source))

    def dynamics(self):
        """The dynamic drivers (emaspec.analyses.dynamics), or None without dynamics."""
        from emaspec.analyses.dynamics import analyse_dynamics

        return self.analysis("dynamics", lambda: analyse_dynamics(self.spec))

    def kinematics(self):
        """The mechanism over its hinge range and the actuator drivers (emaspec.analyses.kinematics)."""
        from emaspec.analyses.kinematics import analyse_kinematics

        return self.analysis("kinematics", lambda: analyse_kinematics(self.spec, self.dynamics()))

    def architecture(self):
        """Architecture indications (emaspec.analyses.architecture), or None without force and speed."""
        from emaspec.analyses.architecture import analyse_architecture

        return self.analysis(
            "architecture", lambda: analyse_architecture(self.spec, self.dynamics(), self.kinematics())
        )

    def strength(self):
        """The transmission's part limits against the transient load (emaspec.analyses.strength), or None."""
        from emaspec.analyses.strength import analyse_strength

        return self.analysis("strength", lambda: analyse_strength(self.spec, self.kinematics()))

    def motor(self):
        """The spec motor at the output, against the limits and the steps (emaspec.analyses.motor), or None."""
        from emaspec.analyses.motor import analyse_motor

        return self.analysis("motor", lambda: analyse_motor(self.spec, self.architecture()))

    def reduction(self):
        """The reduced mission (emaspec.reduction.reduce_spec), once per spec; None when it cannot be made
        (a profile that cannot be read is EMA-MIS-001's finding). Deep stage only: it reads the data."""
        from emaspec.errors import EmaspecError
        from emaspec.reduction import reduce_spec

        def compute():
            if self.spec.mission is None:
                return None
            dynamics, limits = self.dynamics(), None
            if dynamics is not None and dynamics.feasible and dynamics.natural_frequency is not None:
                from emaspec.analyses.verification import filter_limits

                limits = filter_limits(self.spec, dynamics, self.verification())  # the verification, once
            try:
                return reduce_spec(
                    self.spec,
                    self.folder / Path(self.file).name,
                    dynamics,
                    limits=limits,
                    allow_outside=self.allow_outside,
                )
            except EmaspecError:
                return None

        return self.analysis("reduction", compute)

    def motor_duty(self):
        """The spec motor under the reduced mission (emaspec.analyses.motor.MotorDuty), or None (deep stage)."""
        from emaspec.reduction import motor_duty_of

        return self.analysis(
            "motor_duty", lambda: motor_duty_of(self.spec, self.reduction()) if self.reduction() else None
        )

    def verification(self):
        """The time-domain verification of the dynamic drivers, or None (deep stage only)."""
        from emaspec.analyses.verification import verify_dynamics

        result = self.dynamics()
        return self.analysis("verification", lambda: verify_dynamics(self.spec, result) if result else None)


class Rule:
    """Base of every rule. Subclasses set code, name, level and a docstring."""

    code: ClassVar[str]
    name: ClassVar[str]
    level: ClassVar[Level]
    #: "spec" checks run on every validated spec; "analysis" ones only when no spec-stage
    #: error was found (an analysis of a broken spec would mislead); "deep" ones only
    #: under ``check --deep`` (time-domain simulation, data files).
    stage: ClassVar[str] = "spec"
    #: the check options (emaspec.runner.CheckOptions fields) under which the rule can fire
    #: at all, for its failing example: ``{"skip_non_specs": True}``
    example_options: ClassVar[dict] = {}
    #: the text of a ``.emaspec.yaml`` written beside the failing example (found by the search
    #: upward, so ``example_options`` should keep ``use_config``), for a rule about configuration
    example_config: ClassVar[str] = ""
    #: False for a rule whose finding means the spec did not load (syntax, structure, units,
    #: values): no ``ignore:``, ``# emaspec: ignore[...]``, ``--ignore``, ``--select`` or
    #: configuration hides it, as ruff never lets a noqa comment hide a syntax error. A spec without its
    #: model cannot pass: every command would run on nothing.
    suppressible: ClassVar[bool] = True

    def __init_subclass__(cls, **kwargs) -> None:
        super().__init_subclass__(**kwargs)
        if cls.code in RULES:
            raise RuntimeError(f"rule code {cls.code} declared twice")
        RULES[cls.code] = cls

    @classmethod
    def summary(cls) -> str:
        return inspect.getdoc(cls).split("\n", 1)[0]

    @classmethod
    def doc(cls) -> str:
        """The docstring; for a rule that cannot be suppressed, a paragraph that says so, before its example."""
        doc = inspect.getdoc(cls)
        if cls.suppressible:
            return doc
        head, marker, example = doc.partition("Failing example:\n")
        note = (
            "Cannot be ignored: a spec with this finding did not load (or cannot be used), so no "
            "``ignore:``, ``# emaspec: ignore[...]``, --ignore, --select or configuration hides it."
        )
        return f"{head.rstrip()}\n\n{note}\n\n{marker}{example}" if marker else f"{doc}\n\n{note}"

    @classmethod
    def failing_example(cls) -> str:
        """The YAML after ``Failing example:`` in the docstring (dedented)."""
        doc = cls.doc()
        _, _, example = doc.partition("Failing example:\n")
        return inspect.cleandoc(example) + "\n" if example else ""

    @classmethod
    def finding(
        cls,
        file: str,
        mark: Mark,
        message: str,
        *,
        value: float | None = None,
        limit: float | None = None,
        unit: str | None = None,
    ) -> Finding:
        return Finding(cls.code, cls.level, file, mark.line, mark.column, message, cls.name, value, limit, unit)

    @classmethod
    def at(cls, ctx: CheckContext, path: tuple, message: str, **numbers) -> Finding:
        """A finding at the value that ``path`` names in the spec."""
        return cls.finding(ctx.file, ctx.source.value(path), message, **numbers)

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        """Findings on a validated spec; loader-emitted rules have none to add here."""
        return iter(())


def matches(code: str, patterns: tuple[str, ...]) -> bool:
    """Whether ``code`` is one of ``patterns``, codes or prefixes (``EMA-SPEC`` is every EMA-SPEC rule)."""
    return any(code == p or code.startswith(p.rstrip("-") + "-") for p in patterns)


@dataclass(frozen=True)
class CodeSet:
    """Codes and prefixes matched through sets, as :func:`matches` says: a finding is judged in the
    time of its code's few prefixes, not of the list's length (10 000 codes against each finding
    took 31 s)."""

    exact: frozenset[str] = frozenset()
    prefixes: frozenset[str] = frozenset()

    @classmethod
    def of(cls, *lists: Iterable[str]) -> CodeSet:
        codes = frozenset(c for codes in lists for c in codes)
        return cls(codes, frozenset(c.rstrip("-") for c in codes))

    def __contains__(self, code: str) -> bool:
        # p matches when code == p, or when p less its trailing "-" is code's part before one of its "-"
        return code in self.exact or any(code[:i] in self.prefixes for i, ch in enumerate(code) if ch == "-")

    def __bool__(self) -> bool:
        return bool(self.exact)


def _names() -> tuple[frozenset[str], tuple[str, ...]]:
    """The prefixes of the codes (``EMA``, ``EMA-SPEC``), and every code and prefix, the suggestions for a typo."""
    key = len(RULES)  # rules register on import: a late one makes the cache stale
    if _NAMES.get("key") != key:
        prefixes = {c[:i] for c in RULES for i, ch in enumerate(c) if ch == "-"}
        _NAMES.update(key=key, prefixes=frozenset(prefixes), near=tuple(sorted(RULES) + sorted(prefixes)))
    return _NAMES["prefixes"], _NAMES["near"]


_NAMES: dict = {}


def known_pattern(pattern: str) -> bool:
    """Whether a code or prefix (of --select, --ignore, ``ignore:``, ``# emaspec: ignore[...]``) names a
    rule: whether :func:`matches` holds for some code, through sets."""
    return pattern in RULES or pattern.rstrip("-") in _names()[0]


def _padded(code: str) -> str:
    """``EMA-SPEC-4`` -> ``EMA-SPEC-004``: a number written short is the likeliest typo."""
    family, _, number = code.upper().rpartition("-")
    return f"{family}-{number.zfill(3)}" if number.isdigit() and len(number) < 3 else code


def valid_codes(values: Iterable[str], where) -> tuple[str, ...]:
    """The codes of a list given to emaspec (``--select``, a configuration's ``ignore``), each checked:
    an unknown one, or more than MAX_CODES, is a UsageError that says where (``where``: the option,
    or ``where(i)`` the place of item i, ``where(None)`` of the list) and the nearest code. The
    command line and the configuration files share it, so both refuse the same lists alike."""
    place = where if callable(where) else (lambda i: where)
    codes = tuple(values)
    if len(codes) > MAX_CODES:
        raise UsageError(f"{place(None)}: {len(codes)} codes, at most {MAX_CODES} (there are {len(RULES)} rules)")
    for i, code in enumerate(codes):
        if not known_pattern(code):
            near = [padded] if (padded := _padded(code)) in RULES else []
            near = near or sorted(difflib.get_close_matches(code.upper(), _names()[1], n=2, cutoff=0.6))
            hint = f"; did you mean {' or '.join(map(repr, near))}?" if near else ""
            raise UsageError(f"{place(i)}: unknown rule code {code!r}{hint} (see `emaspec rules`)")
    return codes


def run_checks(ctx: CheckContext) -> list[Finding]:
    """Run every rule's check on a validated spec, stage by stage (see Rule.stage)."""
    findings: list[Finding] = []
    stages = ("spec", "analysis", "deep") if ctx.deep else ("spec", "analysis")
    ran: list[str] = []
    for stage in stages:
        if any(f.level == "error" for f in findings):
            break
        ran.append(stage)
        for code in sorted(RULES):
            if RULES[code].stage == stage:
                findings.extend(RULES[code]().check(ctx))
    ctx._cache["stages run"] = tuple(ran)
    return findings


def stages_run(ctx: CheckContext | None) -> tuple[str, ...]:
    """The stages whose rules ``run_checks`` ran on ``ctx`` (none before it ran)."""
    return ctx._cache.get("stages run", ()) if ctx is not None else ()
