"""The documents the requirements document may cite, each with its edition (section 2 lists them).

Every place that cites a document writes its ``ref`` (``f"... ({ISO_3408_5.ref})"``); the builder
lists in "Applicable documents" exactly the documents whose ``ref`` the rendered text contains
(``cited``), so a document that cites nothing from a standard does not list it, and a cited one is
never missing. The paper is cited as "paper" ("paper eq 17", "paper fig 7").
"""

from __future__ import annotations

import re
from dataclasses import dataclass


@dataclass(frozen=True)
class Citable:
    """A document the text may cite: ``ref`` as the text cites it, its full reference with its edition."""

    ref: str  # as the text writes it, e.g. "ISO 3408-5"
    kind: str  # the first column of the applicable-documents table: "Standard", "Method"
    reference: str  # title, edition, publisher: what a reader needs to obtain the very edition

    @property
    def pattern(self) -> re.Pattern[str]:
        # a whole word: "ISO 3408-5" is not found inside "ISO 3408-50"
        return re.compile(rf"(?<![\w-]){re.escape(self.ref)}(?![\w-])")


PAPER = Citable(
    "paper",
    "Method",
    'A. Reysset, M. Budinger, J.-C. Maré, "Mission profiles analysis: guidelines to aircraft actuators new '
    'technology specification", conference paper, September 2014, Université de Toulouse, INSA/UPS, '
    'Institut Clément Ader (cited as "paper")',
)
ISO_3408_5 = Citable(
    "ISO 3408-5",
    "Standard",
    "ISO 3408-5:2006, Ball screws — Part 5: Static and dynamic axial load ratings and operational life "
    "(first edition, 2006)",
)
ASTM_E1049 = Citable(
    "ASTM E1049-85",
    "Standard",
    "ASTM E1049-85 (reapproved 2017), Standard Practices for Cycle Counting in Fatigue Analysis (rainflow "
    "counting, section 5.4.4)",
)
IEC_60085 = Citable(
    "IEC 60085",
    "Standard",
    "IEC 60085:2007, Electrical insulation — Thermal evaluation and designation (edition 4.0, 2007)",
)
IEC_60034_1 = Citable(
    "IEC 60034-1",
    "Standard",
    "IEC 60034-1:2022, Rotating electrical machines — Part 1: Rating and performance (edition 14.0, 2022)",
)
IEC_60068_1 = Citable(
    "IEC 60068-1",
    "Standard",
    "IEC 60068-1:2013, Environmental testing — Part 1: General and guidance (edition 7.0, 2013; 4.3, standard "
    "atmospheric conditions for measurements and tests)",
)

ISO_12240_1 = Citable(
    "ISO 12240-1",
    "Standard",
    "ISO 12240-1:1998, Spherical plain bearings — Part 1: Radial spherical plain bearings (first edition, 1998)",
)
CIPS_2008 = Citable(
    "CIPS 2008",
    "Method",
    'R. Bayerer, T. Herrmann, T. Licht, J. Lutz, M. Feller, "Model for power cycling lifetime of IGBT modules - '
    'various factors influencing lifetime", 5th International Conference on Integrated Power Electronics Systems '
    "(CIPS 2008), Nuremberg, March 2008",
)
LESIT = Citable(
    "LESIT",
    "Method",
    'M. Held, P. Jacob, G. Nicoletti, P. Scacco, M.-H. Poech, "Fast power cycling test for IGBT modules in '
    'traction application", Proceedings of the International Conference on Power Electronics and Drive '
    "Systems (PEDS), 1997, pp. 425-430 (the LESIT power-cycling lifetime fit)",
)

# in the order section 2 lists them
REGISTRY: tuple[Citable, ...] = (
    PAPER,
    ISO_3408_5,
    ISO_12240_1,
    CIPS_2008,
    LESIT,
    ASTM_E1049,
    IEC_60085,
    IEC_60034_1,
    IEC_60068_1,
)


def cited(texts) -> tuple[Citable, ...]:
    """The registry's documents that any of ``texts`` cites, in the registry's order."""
    texts = list(texts)
    return tuple(c for c in REGISTRY if any(c.pattern.search(t) for t in texts))
