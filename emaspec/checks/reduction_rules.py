"""What ``reduce`` and ``render`` need of a spec, reported by ``check`` first and located.

Each rule stands for a refusal of the reduction (emaspec.reduction) that came only at
``reduce`` or ``render`` time, as exit 2 and no line: a spec that passes ``check`` reduces.
"""

from __future__ import annotations

from collections.abc import Iterator

from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule


def _profiles(ctx: CheckContext):
    return enumerate(ctx.spec.mission.profiles if ctx.spec.mission else ())


class MissionWithoutStroke(Rule):
    """A mission whose damage has no stroke to be binned over: no ``limits.actuator.travel`` and no kinematics.

    Why: the reduction distributes the fatigue and wear damage over the actuator stroke
    (paper fig 17) and places the equivalent sine in it; the stroke is the stated travel,
    else the one the kinematics give over the hinge range. Without either, ``reduce`` and
    ``render`` cannot run.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        mission:
          profiles:
            - {id: nominal, file: flight.csv, count: 1, at: actuator}
    """

    code, name, level = "EMA-SPEC-040", "mission.no-stroke", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        spec = ctx.spec
        if spec.mission is None:
            return
        actuator = spec.limits.actuator if spec.limits else None
        if (actuator and actuator.travel) or spec.kinematics is not None:
            return
        yield self.at(
            ctx,
            ("mission", "profiles"),
            "the mission's damage is binned over the actuator stroke: give limits.actuator.travel, or kinematics",
        )


class HingeProfileWithoutKinematics(Rule):
    """A profile recorded at the hinge in a spec without kinematics.

    Why: the reduction works at the actuator (its stroke, force and speed): a record of
    surface deflection and hinge moment is carried there through the mechanism (paper 4.3).
    ``at`` defaults to ``hinge``; a record already at the actuator says ``at: actuator``.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {travel: [-10 mm, 10 mm]}
        mission:
          profiles:
            - {id: nominal, file: flight.csv, count: 1}
    """

    code, name, level = "EMA-SPEC-041", "mission.hinge-without-kinematics", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        if ctx.spec.kinematics is not None:
            return
        for i, ref in _profiles(ctx):
            if ref.at == "hinge":
                stated = ("mission", "profiles", i, "at") in ctx.source.values
                yield self.at(
                    ctx,
                    ("mission", "profiles", i, "at" if stated else "id"),
                    f"profile {ref.id} is at the hinge{'' if stated else ' (the default of at)'}: the spec needs"
                    " kinematics to carry it to the actuator, or write at: actuator",
                )


class LoadModelWithoutInputs(Rule):
    """A profile asks ``adapt.load_model`` without what the load model needs.

    Why: recomputing the hinge moment (paper eq 12, T = q (k_c + k_alpha alpha + k_beta
    beta) per flight phase) takes the dynamic pressure, the angle of attack and the phase
    label of every sample (``columns.q``, ``columns.alpha``, ``columns.phase``), the
    coefficients of ``load.phases``, and a record at the hinge (where beta and T are).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {travel: [-10 mm, 10 mm]}
        mission:
          profiles:
            - {id: nominal, file: flight.csv, count: 1, at: actuator, adapt: {load_model: true}}
    """

    code, name, level = "EMA-SPEC-042", "mission.load-model-inputs", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        for i, ref in _profiles(ctx):
            if not ref.adapt.load_model:
                continue
            columns = ref.columns
            missing = [c for c in ("q", "alpha", "phase") if columns is None or getattr(columns, c) is None]
            lacks = [f"columns.{c}" for c in missing]
            if ctx.spec.load is None:
                lacks.append("the spec's load section")
            if ref.at != "hinge":
                lacks.append("a record at the hinge (at: hinge)")
            if lacks:
                yield self.at(
                    ctx,
                    ("mission", "profiles", i, "adapt", "load_model"),
                    f"profile {ref.id}: adapt.load_model needs {', '.join(lacks)} (paper eq 12)",
                )


class ResampleTooFine(Rule):
    """A profile's ``resample`` step finer than a record is read at (error), or than its flight holds (warning).

    Why: resampling interpolates every channel onto a grid of that step, and the reduction
    then runs on every grid sample: ``resample: 1 ns`` on a 300 s record never finished
    (``1 us`` took 107 s). A step under 10 us (100 kHz, the highest rate ``emaspec synth``
    writes, past any flight record's actuator channels) is refused here; the one the record
    allows, 1/100 of its finest clock's step, ``reduce`` and ``check --deep`` refuse before
    the grid is made (EMA-MIS-001). With ``endurance.flight_duration``, a typical flight on
    the grid past the 500 000 000 samples the reduction resamples is a warning (a record of
    that length would be refused).

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        limits:
          actuator: {travel: [-10 mm, 10 mm]}
        mission:
          profiles:
            - {id: nominal, file: flight.csv, count: 1, at: actuator, resample: 1 ns}
    """

    code, name, level = "EMA-SPEC-043", "mission.resample-too-fine", "error"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        from emaspec.profile.grid import MAX_RESAMPLED, MIN_RESAMPLE

        duration = ctx.spec.endurance.flight_duration if ctx.spec.endurance else None
        for i, ref in _profiles(ctx):
            if ref.resample is None:
                continue
            path = ("mission", "profiles", i, "resample")
            if ref.resample < MIN_RESAMPLE * (1 - 1e-9):  # "10 us" is 9.999999999999999e-06 s
                yield self.at(
                    ctx,
                    path,
                    f"profile {ref.id}: resample {ctx.show(path, ref.resample)} is finer than "
                    f"{ctx.show(path, MIN_RESAMPLE)}, the step of 100 kHz, the highest rate a record is read at "
                    "(and emaspec synth writes); give a longer step",
                    value=ref.resample,
                    limit=MIN_RESAMPLE,
                    unit="s",
                )
            elif duration is not None and duration / ref.resample > MAX_RESAMPLED:
                f = self.at(
                    ctx,
                    path,
                    f"profile {ref.id}: a {ctx.show(('endurance', 'flight_duration'), duration)} flight "
                    f"(endurance.flight_duration {ctx.where(('endurance', 'flight_duration'))}) at resample "
                    f"{ctx.show(path, ref.resample)} is {duration / ref.resample:.3g} samples, past the "
                    f"{MAX_RESAMPLED} the reduction resamples: a record that long would be refused",
                    value=duration / ref.resample,
                    limit=float(MAX_RESAMPLED),
                    unit="-",
                )
                yield Finding(**{**f.__dict__, "level": "warning"})
