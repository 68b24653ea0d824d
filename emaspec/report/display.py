"""Display units and the one number format of the document: SI inside, degrees, millimetres, kN and % at the edge.

Every number the document prints goes through ``_g`` (or ``grouped`` for a count): four
significant digits, the digits of the integer part grouped by threes with a thin space
(20 000, 4 485 s; SI brochure 5.4.4), and a power of ten written as such, never as e-notation
(1.56 × 10¹⁴): Unicode superscripts, which every output (Markdown, HTML, Typst, ReqIF) shows
as they are, and which read the same in a figure.
"""

from __future__ import annotations

import math

from emaspec.reduction.bench import grouped  # the one count format, the reduced document's text's too

DEG = 180.0 / math.pi
_SUPERSCRIPT = str.maketrans("0123456789-+", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺")


def superscript(n: int | str) -> str:
    """An integer exponent in superscript digits: -9 -> "⁻⁹"."""
    return str(n).translate(_SUPERSCRIPT)


def _g(x: float, digits: int = 4) -> str:
    """``x`` to ``digits`` significant digits: plain from 1e-4 to 1e9 (the integer part grouped
    by a thin space from 1 000), else a mantissa times a power of ten (1.56 × 10¹⁴)."""
    x = float(x)
    if not math.isfinite(x):
        return "∞" if x > 0 else "−∞" if x < 0 else "not a number"
    if x == 0:
        return "0"
    if 1e-4 <= abs(x) < 1e9:
        text = f"{x:.{digits}g}"
        if "e" not in text and abs(float(text)) < 1e3:
            return text
        rounded = float(f"{x:.{digits}g}")  # 999.96 -> 1000, 12345 -> 12340
        if abs(rounded) < 1e9:
            return grouped(round(rounded))
    mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
    if "." in mantissa:
        mantissa = mantissa.rstrip("0").rstrip(".")
    return f"{mantissa} × 10{superscript(int(exponent))}"


def show(value: float, unit: str) -> str:
    """An SI value in a display unit: rad -> deg, m -> mm, N -> kN above 1 kN, shares in %."""
    if unit == "wn":  # a natural frequency [rad/s]: shown in rad/s and Hz, never as an angular speed
        return f"{_g(value)} rad/s ({_g(value / (2 * math.pi))} Hz)"
    if unit in ("rad", "rad/s", "rad/s^2"):
        return f"{_g(value * DEG)} {unit.replace('rad', 'deg').replace('^2', '²')}"
    if unit in ("m", "m/s", "m/s^2"):
        return f"{_g(value * 1e3)} m{unit.replace('^2', '²')}"
    if unit == "N" and abs(value) >= 1e3:
        return f"{_g(value / 1e3)} kN"
    if unit == "N*m" and abs(value) >= 1e3:
        return f"{_g(value / 1e3)} kN·m"
    if unit == "%":
        return f"{_g(100 * value)} %"
    if unit == "dB":
        return f"{_g(20 * math.log10(value), 3)} dB"
    if unit == "-":
        return _g(value)
    return f"{_g(value)} {unit.replace('*', '·')}"


def damage_integral(q: float, j: float, k: float, load_unit: str, position_unit: str) -> str:
    """A damage integral Q = integral |F|^j |V|^k dt (paper eq 17) with its unit, e.g. "156 000 kN³·m".

    ``q`` is in load_unit^j (position_unit/s)^k s (emaspec.physics.fatigue), N³·m for rolling
    fatigue of a linear actuator (j = 3, k = 1). The load is shown in kN (kN·m) where that keeps
    the number below 10⁹ and at least 1, so the powers of ten stay out of the text.
    """
    load = "N·m" if load_unit.replace(" ", "") in ("N*m", "N·m", "Nm") else load_unit
    # [position/s]^k [s] = position^k s^(1 - k): "m" for k = 1
    motion = position_unit if k == 1 else f"{position_unit}{_exp(k)}·s{_exp(1 - k)}"
    value = q
    if load in ("N", "N·m") and j > 0 and abs(q) >= 1e9 and abs(q) / 1e3**j >= 1:
        value, load = q / 1e3**j, "k" + load
    shown = load if j == 1 else f"({load}){_exp(j)}" if "·" in load else f"{load}{_exp(j)}"
    return f"{_g(value)} {shown}·{motion}"


def _exp(x: float) -> str:
    """An exponent: superscript digits where it is an integer, else "^" and its digits."""
    return superscript(int(x)) if float(x).is_integer() else f"^{_g(x)}"


def shown_unit(shown: str) -> str:
    """The unit of a displayed value: "70 mm/s" -> "mm/s", "-35 mm to 35 mm" -> "mm"."""
    last = shown.rsplit(" to ", 1)[-1]
    return last.split(" ", 1)[1] if " " in last else ""
