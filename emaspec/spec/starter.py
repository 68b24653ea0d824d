"""``emaspec init``: a commented starter spec that passes ``emaspec check --strict``.

The actuator's identifier and the file name come from the name given: accents and other
marks transliterated to ASCII (``Élévateur gauche`` -> ``Elevateur-gauche``, file
``elevateur-gauche.yaml``), anything else that an identifier cannot hold a dash, at most
the 64 characters an identifier takes.
"""

from __future__ import annotations

import datetime
import json
import re
import unicodedata
from importlib.resources import files
from string import Template

from emaspec.spec.model import IDENTIFIER_MAX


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
    """The starter spec for an actuator called ``name``, its document dated ``today``."""
    template = Template(files("emaspec.spec").joinpath("starter.yaml").read_text(encoding="utf-8"))
    ident = identifier(name)
    day = (today or datetime.date.today()).isoformat()
    # a JSON string is a valid YAML scalar, whatever the name holds
    number = f"{ident[: IDENTIFIER_MAX - 7].rstrip('-.')}-RS-001"  # the document number's 64 characters too
    shown = json.dumps(" ".join(name.split()), ensure_ascii=False)
    return template.substitute(ident=ident, name=shown, date=day, number=number)
