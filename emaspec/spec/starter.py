"""``emaspec init``: a commented starter spec that passes ``emaspec check --strict``.

The actuator's identifier and the file name come from the name given: accents and other
marks transliterated to ASCII (``Élévateur gauche`` -> ``Elevateur-gauche``, file
``elevateur-gauche.yaml``), anything else that an identifier cannot hold a dash, at most
the 64 characters an identifier takes.

The name itself is the actuator's name as the document shows it: its runs of white space
(line breaks, tabs) one space, and characters a document cannot show (control and format
characters, lone surrogates from undecodable command-line bytes, unassigned code points)
left out. A name with nothing left, or longer than NAME_MAX, is refused (UsageError): every
starter ``init`` writes passes ``check --strict`` (a hypothesis test over names holds it).
"""

from __future__ import annotations

import datetime
import json
import re
import unicodedata
from importlib.resources import files
from string import Template

from emaspec.errors import UsageError
from emaspec.sourcedate import source_date
from emaspec.spec.model import IDENTIFIER_MAX

NAME_MAX = 200  # characters: the document's title (document.title takes at most 200), its default


def display_name(name: str) -> str:
    """The actuator's name as the starter writes it (see the module docstring); UsageError if none is left."""
    shown = " ".join("".join(ch for ch in name if unicodedata.category(ch)[0] != "C" or ch.isspace()).split())
    if not shown:
        raise UsageError(
            f"init needs the actuator's name, got {name!r}: nothing a document can show; "
            'e.g. emaspec init "Elevator left"'
        )
    if len(shown) > NAME_MAX:
        raise UsageError(
            f"init: the actuator's name has {len(shown)} characters, at most {NAME_MAX} (it is the document's "
            "title); give a shorter one and write the rest as actuator.description"
        )
    return shown


def identifier(name: str) -> str:
    """An actuator identifier made from a name: ASCII, a letter first, at most IDENTIFIER_MAX characters."""
    ascii_name = unicodedata.normalize("NFKD", name).encode("ascii", "ignore").decode("ascii")
    ident = re.sub(r"[^A-Za-z0-9_.-]+", "-", ascii_name).strip("-.") or "actuator"
    if not re.match(r"[A-Za-z_]", ident):
        ident = f"A-{ident}"
    return ident[:IDENTIFIER_MAX].rstrip("-.")


def file_name(name: str) -> str:
    """The starter's file name: the identifier in lower case, ``.yaml``."""
    return f"{identifier(name).lower()}.yaml"


def starter_text(name: str, today: datetime.date | None = None) -> str:
    """The starter spec for an actuator called ``name``, its document dated ``today``; UsageError
    for a name with nothing a document can show, or too long (see display_name)."""
    template = Template(files("emaspec.spec").joinpath("starter.yaml").read_text(encoding="utf-8"))
    name = display_name(name)
    ident = identifier(name)
    day = (today or source_date() or datetime.date.today()).isoformat()  # SOURCE_DATE_EPOCH: reproducible
    # a JSON string is a valid YAML scalar, whatever the name holds
    number = f"{ident[: IDENTIFIER_MAX - 7].rstrip('-.')}-RS-001"  # the document number's 64 characters too
    shown = json.dumps(name, ensure_ascii=False)
    return template.substitute(ident=ident, name=shown, date=day, number=number)
