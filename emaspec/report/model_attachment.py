"""The exported FMU as an attachment of the requirements document (issue 21), and the sentence naming it.

``render --with-fmu`` attaches the FMU of the specified actuator (emaspec.model.fmu) beside
the document: section 4 lists it with the other attachments (size, SHA-256), section 3 names it
in one sentence as the reference model of the dynamic requirements (file name, SHA-256, FMI
version, platforms), and the verification matrix cites it: each dynamic requirement's test
conditions (harmonic bands, steps, speed and acceleration limits) name it as the model that gives
the expected response (emaspec.report.acceptance.cite_reference_model). Its speed and acceleration
limits are the ones the document states (its normative pair, met strictly by the saturated model:
emaspec.report.limits), so the model it cites meets the requirements it is cited for. Without the
option ``render`` compiles nothing (a document is rendered on machines without a C compiler,
and its bytes must not depend on one). Kept apart from emaspec.report.build: a function of a
finished Document, which it returns with the attachment, the sentence and the citations added.
"""

from __future__ import annotations

import dataclasses
import hashlib
from dataclasses import dataclass

from emaspec.report.model import Attachment, Document

FMI_VERSION = "2.0"
NORMATIVE = "normative"  # the limits of the attached FMU: the document's own (ActuatorModel.limits)


@dataclass(frozen=True)
class FmuAttachment:
    """The FMU file beside the document: its name, SHA-256, FMI version and binaries' platforms (empty: sources)."""

    name: str
    sha256: str
    fmi_version: str
    platforms: tuple[str, ...]
    data: bytes = dataclasses.field(repr=False)

    def attachment(self) -> Attachment:
        where = f"binaries for {', '.join(self.platforms)} and C sources" if self.platforms else "C sources only"
        return Attachment(
            self.name,
            self.data,
            f"the specified actuator as an FMU (FMI {self.fmi_version}, Co-Simulation and Model Exchange; {where}): "
            "the reference model of the dynamic requirements",
        )


def fmu_attachment(model, compile: bool = True) -> FmuAttachment:
    """The FMU of an emaspec.model.ActuatorModel as an attachment (compiled for this platform where it can be)."""
    from emaspec.model.fmu import build_fmu

    built = build_fmu(model, compile)
    stem = "".join(c if c.isalnum() or c in "-_." else "_" for c in model.actuator_id).lstrip(".") or "actuator"
    return FmuAttachment(
        f"{stem}.fmu", hashlib.sha256(built.data).hexdigest(), FMI_VERSION, built.platforms, built.data
    )


def reference_sentence(att: FmuAttachment, model=None) -> str:
    """Section 3's sentence naming the FMU as the reference model of the dynamic requirements
    (``model``: the emaspec.model.ActuatorModel it holds, for the parts it has)."""
    where = f"binaries for {', '.join(att.platforms)} and C sources" if att.platforms else "C sources only"
    limits = "speed and acceleration limits"
    if model is not None and model.limits == NORMATIVE:
        limits = f"speed and acceleration limits of {model.speed_limit.source} and {model.acceleration_limit.source}"
    parts = [
        p
        for p, has in (
            ("the kinematics", model is None or model.kinematics is not None),
            ("the load model", model is None or bool(model.load)),
        )
        if has
    ]
    with_parts = f", with {' and '.join(parts)}" if parts else ""
    return (
        f"The attached FMU {att.name} (FMI {att.fmi_version}, Co-Simulation and Model Exchange; {where}; "
        f"SHA-256 {att.sha256}) is the reference model of the dynamic requirements: the nested loops (paper fig 7) "
        f"of the natural frequency, damping and {limits} below{with_parts}, against which the supplier's model "
        "may be checked in the aircraft loop. The verification matrix (section 4) cites it for the expected "
        "response of each dynamic test."
    )


def with_reference_model(doc: Document, att: FmuAttachment, spec=None, model=None) -> Document:
    """``doc`` with the FMU attached (listed in section 4), section 3 naming it (after its own paragraphs),
    and, given ``spec``, the dynamic requirements' test conditions citing it."""
    from emaspec.report.acceptance import cite_reference_model
    from emaspec.report.build import attach

    frames = ()
    if spec is not None and model is not None:
        frames = (model.frame,) if model.kinematics is None else ("actuator", "hinge")

    def section(s):
        if s.number != "3":
            return s
        subs = cite_reference_model(s.subsections, spec, att.name, frames) if spec is not None else s.subsections
        return dataclasses.replace(s, paragraphs=(*s.paragraphs, reference_sentence(att, model)), subsections=subs)

    # attach() remakes section 4 from the requirements: its matrix shows the citations, its list the FMU
    return attach(dataclasses.replace(doc, sections=tuple(section(s) for s in doc.sections)), att.attachment())


def with_document_limits(model, doc: Document, spec):
    """``model`` with the speed and acceleration limits the document states in the model's frame (its
    normative pair), where it states both as numbers in that frame's unit; else ``model`` as it is."""
    from emaspec.model.actuator import Sourced
    from emaspec.spec import ids

    by_id = {r.id: r for r in doc.requirements()}
    found = [by_id.get(ids.limit_id(spec, model.frame, key)) for key in ("max_speed", "max_acceleration")]
    units = (f"{model.position_unit}/s", f"{model.position_unit}/s^2")
    if any(r is None or not isinstance(r.si, float) or r.si_unit != u for r, u in zip(found, units, strict=True)):
        return model
    note = "the value its requirement states"
    speed, accel = (Sourced(r.si, r.id, note) for r in found)
    return dataclasses.replace(
        model, speed_limit=speed, acceleration_limit=accel, limits=NORMATIVE, limits_source=NORMATIVE
    )


def attach_fmu(doc: Document, spec, drivers, where, spec_file: str, spec_sha256: str) -> Document:
    """``doc`` with the FMU of its spec where the spec has a feasible dynamic model; else ``doc`` as it is.

    The FMU's speed and acceleration limits are the document's normative ones (with_document_limits)."""
    from emaspec.model.actuator import ModelError, build_model
    from emaspec.report.build import document_date

    try:
        model = build_model(
            spec,
            drivers.dynamics,
            drivers.verification,
            file=spec_file,
            where=where,
            spec_sha256=spec_sha256,
            date=document_date(spec),
        )
    except ModelError:  # no dynamic requirements, or none feasible: nothing to attach as their model
        return doc
    model = with_document_limits(model, doc, spec)
    return with_reference_model(doc, fmu_attachment(model), spec, model)
