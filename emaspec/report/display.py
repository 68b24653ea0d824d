"""Display units of the document: SI inside, degrees, millimetres, kN and % at the edge."""

from __future__ import annotations

import math

DEG = 180.0 / math.pi


def _g(x: float, digits: int = 4) -> str:
    """4 significant digits, without an exponent between 1e-3 and 1e9 (thousands grouped by a thin space)."""
    if x != 0 and 1e3 <= abs(x) < 1e9:
        return f"{round(float(f'{x:.{digits}g}')):,}".replace(",", "\u2009")
    return f"{x:.{digits}g}"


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


def shown_unit(shown: str) -> str:
    """The unit of a displayed value: "70 mm/s" -> "mm/s", "-35 mm to 35 mm" -> "mm"."""
    last = shown.rsplit(" to ", 1)[-1]
    return last.split(" ", 1)[1] if " " in last else ""
