"""The exported FMU as an attachment of the requirements document (issue 21), and the sentence naming it.

``render --with-fmu`` attaches the FMU of the specified actuator (emaspec.model.fmu) beside
the document and adds to section 3 one sentence naming it as the reference model of the
dynamic requirements, with its file name, SHA-256, FMI version and platforms. Without the
option ``render`` compiles nothing (a document is rendered on machines without a C compiler,
and its bytes must not depend on one). Kept apart from emaspec.report.build: a function of a
finished Document, which it returns with the attachment and the sentence added.
"""

from __future__ import annotations

import dataclasses
import hashlib
from dataclasses import dataclass

from emaspec.report.model import Attachment, Document

FMI_VERSION = "2.0"


@dataclass(frozen=True)
class FmuAttachment:
    """The FMU file beside the document: its name, SHA-256, FMI version and binaries' platforms (empty: sources)."""

    name: str
    sha256: str
    fmi_version: str
    platforms: tuple[str, ...]
    data: bytes = dataclasses.field(repr=False)

    def attachment(self) -> Attachment:
        return Attachment(self.name, self.data)


def fmu_attachment(model, compile: bool = True) -> FmuAttachment:
    """The FMU of an emaspec.model.ActuatorModel as an attachment (compiled for this platform where it can be)."""
    from emaspec.model.fmu import build_fmu

    built = build_fmu(model, compile)
    stem = "".join(c if c.isalnum() or c in "-_." else "_" for c in model.actuator_id).lstrip(".") or "actuator"
    return FmuAttachment(
        f"{stem}.fmu", hashlib.sha256(built.data).hexdigest(), FMI_VERSION, built.platforms, built.data
    )


def reference_sentence(att: FmuAttachment) -> str:
    """Section 3's sentence naming the FMU as the reference model of the dynamic requirements."""
    where = f"binaries for {', '.join(att.platforms)} and C sources" if att.platforms else "C sources only"
    return (
        f"The attached FMU {att.name} (FMI {att.fmi_version}, Co-Simulation and Model Exchange; {where}; "
        f"SHA-256 {att.sha256}) is the reference model of the dynamic requirements: the nested loops of the "
        "natural frequency, damping and verified speed and acceleration limits below, with the kinematics and the "
        "load model, against which the supplier's model may be checked in the aircraft loop."
    )


def with_reference_model(doc: Document, att: FmuAttachment) -> Document:
    """``doc`` with the FMU attached and section 3 naming it (after its own paragraphs)."""
    sections = tuple(
        dataclasses.replace(s, paragraphs=(*s.paragraphs, reference_sentence(att))) if s.number == "3" else s
        for s in doc.sections
    )
    return dataclasses.replace(doc, sections=sections, attachments=(*doc.attachments, att.attachment()))


def attach_fmu(doc: Document, spec, drivers, where, spec_file: str, spec_sha256: str) -> Document:
    """``doc`` with the FMU of its spec where the spec has a feasible dynamic model; else ``doc`` as it is."""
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
    return with_reference_model(doc, fmu_attachment(model))
