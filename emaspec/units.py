"""Quantities written in specs ("70 mm/s", "-75 deg", "13 %", "0.7 dB") to SI floats.

Units live only at the edges: a spec value is parsed here once and stored as an SI float.
The pint registry is built once per process from the trimmed definition set in
``units.txt`` (see the comments there for why angle is a base dimension).

Parsing is strict, bounded and never evaluates spec text. The number is read by a regular
expression without nested repetition; the unit part by the small recursive-descent parser
below (names, ``*`` or ``·``, ``/``, juxtaposition, ``^`` or ``**`` with a plain exponent,
parentheses), one pass over at most MAX_UNIT_LENGTH characters with at most MAX_FACTORS
factors and MAX_NESTING levels of parentheses: linear time, no recursion beyond that
bound. pint only ever sees one unit *name* at a time; the parser combines pint's units.

The fast path: every unit of ``units.txt`` (and its prefixed forms) is also in the table
TABLE below, a factor to SI and the exponents of the base dimensions, and the same parser
combines those; pint is imported only for a name outside it (a plural, an unusual form).
A test holds every entry equal to pint's own conversion. ``emaspec check`` of specs written
with the format's usual units then never imports pint (nor numpy through it).

Temperature scales (degC, degF, their offset from the kelvin) follow one rule on both paths:
a scale written alone ("155 degC") is a temperature, its offset applied; inside an expression
("0.5 degC/W", the datasheet spelling of a thermal resistance) it is a temperature
*difference*, its degree (delta_degC: 1 K, delta_degF: 5/9 K), as an engineer reads it. An
expression that comes out a temperature ("20 % degC", "(degC)") is refused: a difference
there would be taken for a temperature hundreds of kelvin off.

Every failure of a written value is a QuantityError, whatever the string: the pint path's
own exceptions (and an arithmetic overflow of a power: "1 um**-99") are turned into one.
A test fuzzes the parser with strings built from names, prefixes, operators and numbers.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import cache, lru_cache
from pathlib import Path

_NUMBER = r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?"
_NUMBER_RE = re.compile(_NUMBER)
_DB_RE = re.compile(rf"({_NUMBER})\s*dB")

# Bounds of a written quantity and of its unit expression; no unit a spec needs comes near
# them ("1.2e-4 kg*m^2/rad" is 17 characters and 4 factors), and they keep parsing linear.
MAX_QUANTITY_LENGTH = 200  # characters of a whole value, number and unit
MAX_UNIT_LENGTH = 100  # characters of the unit part
MAX_FACTORS = 32  # names and numbers in one unit expression
MAX_NESTING = 8  # levels of parentheses
MAX_EXPONENT = 99  # largest |exponent| of a power


class QuantityError(ValueError):
    """A spec value that is not a quantity of the expected kind."""


class OutOfRange(QuantityError):
    """A finite quantity outside the magnitudes physics here is done with (MAGNITUDE)."""


# Every value in SI is 0 or of a magnitude in this window. No actuator quantity comes near
# its ends (a life of 1e5 h is 3.6e8 s, a rotor inertia 1e-7 kg*m^2), and every closed form
# of the paper (squares, cubes, products of a few values, eq 10's 4 x0 / tm^2) stays far
# inside the float range; a response time of 1e-200 s made tm^2 underflow to 0.
MAGNITUDE = (1e-15, 1e15)


@cache
def registry():
    """The process-wide pint registry, built once from ``units.txt``."""
    import pint  # deferred: only specs with unit strings pay for it

    ureg = pint.UnitRegistry(
        str(Path(__file__).with_name("units.txt")),
        autoconvert_offset_to_baseunit=False,
        cache_folder=None,
    )
    return ureg


@dataclass(frozen=True)
class Kind:
    """A physical kind of value: its SI unit and how it is described to the user.

    ``fill`` names the angle unit that may be implied when the written value lacks
    (or carries one extra) angle dimension: a torque written "N*m/rad" or a screw lead
    written "5 mm" (per revolution). Where ``fill`` is None the angle exponent must match.
    """

    name: str  # "a speed"
    si: str  # pint expression of the SI unit the float is stored in
    example: str  # "70 mm/s"
    fill: str | None = None

    @property
    def unit_label(self) -> str:
        return self.si.replace("**", "^").replace(" ", "")


def _dims(expr: str):
    return registry().parse_units(expr).dimensionality


def _angle_exponent(dims) -> float:
    return float(dims.get("[angle]", 0))


@cache
def _si_dims(si: str):
    return _dims(si)


def split_number(text: str) -> tuple[float, str]:
    """Split ``"70 mm/s"`` into ``(70.0, "mm/s")``; raise QuantityError if no number leads."""
    if len(text) > MAX_QUANTITY_LENGTH:
        raise QuantityError(f"a quantity of {len(text)} characters is not a value (at most {MAX_QUANTITY_LENGTH})")
    stripped = text.strip()
    match = _NUMBER_RE.match(stripped)
    if not match and stripped.lower().lstrip("+-").startswith(("nan", "inf")):
        raise QuantityError(f"must be a finite number, got {text!r}")
    if not match:
        raise QuantityError(f'"{text}" is not a quantity (a number, then a unit)')
    return float(match.group(0)), stripped[match.end() :].strip()


def to_si(value: object, kind: Kind) -> float:
    """Convert a spec value (number or quantity string) to an SI float of ``kind``. [SI]

    A bare number is taken as already in SI. Raises QuantityError with a message fit for
    the user: what was expected, what was written.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise QuantityError(f'must be {kind.name} (e.g. "{kind.example}"), got {value!r}')
    if not isinstance(value, str):
        number = _as_float(value)
        _require_finite(number, value)
        return _in_window(number, value, kind)
    number, unit = split_number(value)
    _require_finite(number, value)
    if unit in ("", "1") and _kind_unit(kind)[0].dims == ONE.dims:
        return _in_window(number, value, kind)
    if not unit:
        raise QuantityError(
            f'must be {kind.name} (e.g. "{kind.example}"), got "{value}" without a unit; '
            "write the unit, or a bare number in SI"
        )
    if unit.lower() == "db":
        raise QuantityError(f'dB is only for Bode gains; must be {kind.name}, got "{value}"')
    try:
        fast = _fast_si(number, unit, value, kind)
    except _BadExpression as exc:
        raise QuantityError(f'"{unit}" is not a unit expression ({exc}) in "{value}"') from None
    if fast is not None:
        return _in_window(_not_flushed(fast, number, value), value, kind)
    try:
        si = _pint_si(number, unit, value, kind)
    except QuantityError:
        raise
    except Exception as exc:  # pint's own errors on a spelling it takes apart: a finding, never a traceback
        raise QuantityError(f'"{unit}" is not a unit of {kind.name} ({type(exc).__name__}) in "{value}"') from None
    return _in_window(_not_flushed(si, number, value), value, kind)


def _not_flushed(si: float, number: float, written: object) -> float:
    """``si``, unless a written non-zero value came out 0 (a factor that underflowed: "1 (um/m)^99")."""
    if si == 0.0 and number != 0.0:
        low, high = MAGNITUDE
        raise OutOfRange(f'must be 0 or of a magnitude from {low:g} to {high:g} (no actuator\'s), got "{written}"')
    return si


def _pint_si(number: float, unit: str, value: object, kind: Kind) -> float:
    """``number`` ``unit`` in SI by pint, for a name outside the table; QuantityError as to_si."""
    try:
        tokens = _tokens(unit)
        alone = len(tokens) == 1 and tokens[0][0] == "name"
        parsed = parse_unit(unit, None if alone else _difference)
    except _UnknownName as exc:
        raise QuantityError(f'unknown unit "{exc}" in "{value}"') from None
    except _BadExpression as exc:
        raise QuantityError(f'"{unit}" is not a unit expression ({exc}) in "{value}"') from None
    written = registry().Quantity(number, parsed)
    target = registry().parse_units(kind.si)
    have, want = written.dimensionality, target.dimensionality
    if have != want and kind.fill is not None:
        missing = _angle_exponent(want) - _angle_exponent(have)
        written = written * registry().parse_units(kind.fill) ** missing
        have = written.dimensionality
    if have != want:
        raise QuantityError(f'must be {kind.name} (e.g. "{kind.example}"), got "{value}"')
    if not alone and _is_temperature(want) and any(_is_scale(text) for k, text in tokens if k == "name"):
        raise _scale_in_expression(value, kind)
    si = float(written.to(target).magnitude)
    if not math.isfinite(si):
        raise QuantityError(f"must be a finite number, got {value!r} (beyond the float range in {kind.unit_label})")
    return si


def _is_temperature(dims) -> bool:
    """Whether pint dimensions ``dims`` are a temperature alone (K^1)."""
    return dict(dims) == {"[temperature]": 1}


def _scale_in_expression(value: object, kind: Kind) -> QuantityError:
    return QuantityError(
        f'must be {kind.name} (e.g. "{kind.example}"), got "{value}": a temperature scale (degC, degF) inside '
        'an expression is a temperature difference; write a temperature with its scale alone ("155 degC") or in K'
    )


def _is_scale(name: str) -> bool:
    """Whether ``name`` is a temperature scale with an offset (degC, degF), in the table or in pint."""
    try:
        return bool(table_unit(name).offset)
    except _NotInTable:
        pass
    try:
        return any(not registry()._is_multiplicative(n) for n in _unit(name)._units)
    except Exception:  # not a name pint knows: not a scale
        return False


@lru_cache(maxsize=1024)
def _difference(name: str):
    """One unit name as a pint Unit inside an expression: a temperature scale as its difference
    (degC -> delta_degC), so that "0.5 degC/W" is 0.5 K/W and never an offset times a watt."""
    unit = _unit(name)
    if not any(not registry()._is_multiplicative(n) for n in unit._units):
        return unit
    try:
        return registry().parse_units("delta_" + str(next(iter(unit._units))))
    except Exception:  # a prefixed or combined scale ("kdegC"): no difference of it
        raise _UnknownName(name) from None


def _in_window(si: float, written: object, kind: Kind) -> float:
    low, high = MAGNITUDE
    if si != 0.0 and not low <= abs(si) <= high:
        shown = f'"{written}"' if isinstance(written, str) else repr(written)
        unit = "" if kind.si == "1" else f" {kind.unit_label}"
        raise OutOfRange(f"must be 0 or of a magnitude from {low:g} to {high:g}{unit} (no actuator's), got {shown}")
    return si


def _as_float(value: int | float) -> float:
    try:
        return float(value)
    except OverflowError:  # an integer beyond the float range (about 1.8e308)
        raise QuantityError(f"must be a finite number, got an integer of {len(str(abs(value)))} digits") from None


# ---- unit expressions: a linear tokenizer and a bounded recursive-descent parser ----------

_NAME_START = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZµμΩ°π_%")
_NAME_REST = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789µμΩ°_")
_DIGITS = frozenset("0123456789")


class _BadExpression(ValueError):
    """The unit part is not a unit expression (the message says why)."""


class _UnknownName(ValueError):
    """A name the registry does not define (the message is the name)."""


def _tokens(text: str) -> list[tuple[str, str]]:
    """(kind, text) pairs: kinds name, number, "*", "/", "**", "(", ")", "-", "+"; one pass."""
    out: list[tuple[str, str]] = []
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch.isspace():
            i += 1
        elif ch in _NAME_START:
            j = i + 1
            # "%" is a name of its own ("%/s"); other names run on through letters and digits
            while ch != "%" and j < n and text[j] in _NAME_REST:
                j += 1
            out.append(("name", text[i:j]))
            i = j
        elif ch in _DIGITS or (ch == "." and i + 1 < n and text[i + 1] in _DIGITS):
            j = i
            while j < n and (text[j] in _DIGITS or text[j] == "."):
                j += 1
            out.append(("number", text[i:j]))
            i = j
        elif text.startswith("**", i):
            out.append(("**", "**"))
            i += 2
        elif ch in "^":
            out.append(("**", ch))
            i += 1
        elif ch in "*·":
            out.append(("*", ch))
            i += 1
        elif ch in "/()-+":
            out.append((ch, ch))
            i += 1
        else:
            raise _BadExpression(f"unexpected character {ch!r}")
    return out


class _Parser:
    """product := power (("*" | "/")? power)*; power := atom ("**" exponent)?;
    atom := name | number | "(" product ")"; exponent := sign? number | "(" sign? number ")".

    Left-associative as pint (and Python) read it: "W/m K" is W*K/m. Juxtaposition multiplies.
    """

    def __init__(self, tokens: list[tuple[str, str]], name=None, one=None) -> None:
        self.tokens = tokens
        self.at = 0
        self.factors = 0
        self.name = name or _unit  # a unit name -> a unit object that multiplies, divides and powers
        self.one = one  # the dimensionless unit (pint's by default)

    def peek(self) -> str | None:
        return self.tokens[self.at][0] if self.at < len(self.tokens) else None

    def take(self, kind: str) -> str:
        if self.peek() != kind:
            found = self.tokens[self.at][1] if self.at < len(self.tokens) else "the end"
            raise _BadExpression(f"expected {kind!r}, found {found!r}")
        self.at += 1
        return self.tokens[self.at - 1][1]

    def product(self, depth: int):
        unit = self.power(depth)
        while self.peek() in ("*", "/", "name", "number", "("):
            op = self.peek()
            if op in ("*", "/"):
                self.at += 1
            other = self.power(depth)
            unit = unit / other if op == "/" else unit * other
        return unit

    def power(self, depth: int):
        unit = self.atom(depth)
        if self.peek() == "**":
            self.at += 1
            unit = unit ** self.exponent()
        return unit

    def exponent(self) -> float:
        wrapped = self.peek() == "("
        if wrapped:
            self.at += 1
        sign = -1.0 if self.peek() == "-" else 1.0
        if self.peek() in ("-", "+"):
            self.at += 1
        value = sign * _number(self.take("number"))
        if wrapped:
            self.take(")")
        if abs(value) > MAX_EXPONENT:
            raise _BadExpression(f"an exponent beyond {MAX_EXPONENT}")
        return value

    def atom(self, depth: int):
        kind = self.peek()
        self.factors += 1
        if self.factors > MAX_FACTORS:
            raise _BadExpression(f"more than {MAX_FACTORS} factors")
        if kind == "name":
            return self.name(self.take("name"))
        if kind == "number":
            # only the 1 of "1/s": a scale inside the unit ("2 m") is a typo, not a unit
            if _number(self.take("number")) != 1.0:
                raise _BadExpression("a number inside the unit")
            return self.one if self.one is not None else registry().dimensionless
        if kind == "(":
            if depth >= MAX_NESTING:
                raise _BadExpression(f"parentheses nested deeper than {MAX_NESTING}")
            self.at += 1
            inner = self.product(depth + 1)
            self.take(")")
            return inner
        found = self.tokens[self.at][1] if kind else "the end"
        raise _BadExpression(f"expected a unit, found {found!r}")


def parse_unit(text: str, name=None, one=None):
    """A unit expression as a pint Unit (or, with ``name`` and ``one``, in that algebra), in one bounded pass."""
    if len(text) > MAX_UNIT_LENGTH:
        raise _BadExpression(f"{len(text)} characters, at most {MAX_UNIT_LENGTH}")
    parser = _Parser(_tokens(text), name, one)
    result = parser.product(0)
    if parser.at != len(parser.tokens):
        raise _BadExpression(f"unexpected {parser.tokens[parser.at][1]!r}")
    return result


# ---- the fast path: the format's units without pint ------------------------------------------

BASE = ("length", "time", "mass", "current", "temperature", "angle")


@dataclass(frozen=True)
class Unit:
    """A unit as its factor to SI and the exponents of BASE (offset: a temperature scale's zero, in K)."""

    factor: float
    dims: tuple[float, ...]
    offset: float = 0.0

    def __mul__(self, other: Unit) -> Unit:
        return Unit(
            _factor(self.factor * other.factor), tuple(a + b for a, b in zip(self.dims, other.dims, strict=True))
        )

    def __truediv__(self, other: Unit) -> Unit:
        dims = tuple(a - b for a, b in zip(self.dims, other.dims, strict=True))
        return Unit(_factor(self.factor / other.factor if other.factor else math.inf), dims)

    def __pow__(self, exponent: float) -> Unit:
        try:
            factor = self.factor**exponent
        except (OverflowError, ZeroDivisionError):  # "1 um**-99": 1e594 is beyond the float range
            factor = math.inf
        return Unit(_factor(factor), tuple(a * exponent for a in self.dims))


def _factor(factor: float) -> float:
    """A unit's factor to SI, which must stay a positive float: "pA**99" (1e-1188) flushes to 0,
    "um**-99" overflows; both are refused here rather than divided by or carried as inf."""
    if not 0.0 < factor < math.inf:
        raise _BadExpression("a factor beyond the float range (an exponent too large for its prefix)")
    return factor


def _base(*exponents: float, factor: float = 1.0, offset: float = 0.0) -> Unit:
    return Unit(factor, tuple(float(e) for e in exponents), offset)


_L, _T, _M, _I, _K, _A = (_base(*(1 if i == j else 0 for j in range(6))) for i in range(6))
ONE = _base(0, 0, 0, 0, 0, 0)
_PI = math.pi
_N = _M * _L / _T**2
_J = _N * _L
_W = _J / _T
_V = _W / _I
_INCH = Unit(0.0254, _L.dims)
_LBF = Unit(4.4482216152605, _N.dims)

# every name of units.txt, its factor to SI and dimensions (the prefixes below combine with them)
TABLE: dict[str, Unit] = {
    **dict.fromkeys(("meter", "m", "metre"), _L),
    **dict.fromkeys(("second", "s", "sec"), _T),
    **dict.fromkeys(("gram", "g"), Unit(1e-3, _M.dims)),
    **dict.fromkeys(("ampere", "A", "amp"), _I),
    **dict.fromkeys(("kelvin", "K"), _K),
    **dict.fromkeys(("degree_Celsius", "degC", "celsius", "degreeC", "°C"), Unit(1.0, _K.dims, 273.15)),
    **dict.fromkeys(
        ("degree_Fahrenheit", "degF", "fahrenheit", "degreeF", "°F"), Unit(5 / 9, _K.dims, 233.15 + 200 / 9)
    ),
    **dict.fromkeys(("delta_degree_Celsius", "delta_degC", "delta_celsius", "delta_degreeC"), _K),
    **dict.fromkeys(
        ("delta_degree_Fahrenheit", "delta_degF", "delta_fahrenheit", "delta_degreeF"), Unit(5 / 9, _K.dims)
    ),
    **dict.fromkeys(("radian", "rad"), _A),
    **dict.fromkeys(("pi", "π"), Unit(_PI, ONE.dims)),
    **dict.fromkeys(("degree", "deg", "°"), Unit(_PI / 180, _A.dims)),
    **dict.fromkeys(("arcminute", "arcmin"), Unit(_PI / 180 / 60, _A.dims)),
    **dict.fromkeys(("revolution", "rev", "turn", "cycle"), Unit(2 * _PI, _A.dims)),
    **dict.fromkeys(("percent", "pct", "%"), Unit(0.01, ONE.dims)),
    "ppm": Unit(1e-6, ONE.dims),
    **dict.fromkeys(("inch", "in"), _INCH),
    **dict.fromkeys(("foot", "ft"), Unit(12 * 0.0254, _L.dims)),
    **dict.fromkeys(("minute", "min"), Unit(60.0, _T.dims)),
    **dict.fromkeys(("hour", "h", "hr"), Unit(3600.0, _T.dims)),
    **dict.fromkeys(("day", "d"), Unit(86400.0, _T.dims)),
    **dict.fromkeys(("hertz", "Hz"), Unit(2 * _PI, (_A / _T).dims)),
    **dict.fromkeys(("revolutions_per_minute", "rpm"), Unit(2 * _PI / 60, (_A / _T).dims)),
    **dict.fromkeys(("newton", "N"), _N),
    **dict.fromkeys(("pound_force", "lbf"), _LBF),
    **dict.fromkeys(("joule", "J"), _J),
    **dict.fromkeys(("watt", "W"), _W),
    **dict.fromkeys(("pascal", "Pa"), _N / _L**2),
    "bar": Unit(1e5, (_N / _L**2).dims),
    "psi": Unit(4.4482216152605 / 0.0254**2, (_N / _L**2).dims),
    **dict.fromkeys(("volt", "V"), _V),
    **dict.fromkeys(("ohm", "Ω"), _V / _I),
    **dict.fromkeys(("coulomb", "C"), _I * _T),
    **dict.fromkeys(("farad", "F"), _I * _T / _V),
    **dict.fromkeys(("henry", "H"), _V * _T / _I),
}
PREFIXES = {
    **dict.fromkeys(("pico", "p"), 1e-12),
    **dict.fromkeys(("nano", "n"), 1e-9),
    **dict.fromkeys(("micro", "µ", "μ", "u"), 1e-6),
    **dict.fromkeys(("milli", "m"), 1e-3),
    **dict.fromkeys(("centi", "c"), 1e-2),
    **dict.fromkeys(("deci", "d"), 1e-1),
    **dict.fromkeys(("kilo", "k"), 1e3),
    **dict.fromkeys(("mega", "M"), 1e6),
    **dict.fromkeys(("giga", "G"), 1e9),
}


class _NotInTable(LookupError):
    """A name the fast table does not hold: pint decides."""


def table_unit(name: str) -> Unit:
    """A unit name as the table holds it: the name itself, else a prefix and a name (as pint reads them)."""
    if name == "%":
        return TABLE["%"]
    unit = TABLE.get(name)
    if unit is not None:
        return unit
    for prefix in sorted((p for p in PREFIXES if name.startswith(p)), key=len, reverse=True):
        base = TABLE.get(name[len(prefix) :])
        if base is not None and base.offset == 0.0 and name[len(prefix) :] not in ("%", "pi", "π"):
            return Unit(PREFIXES[prefix] * base.factor, base.dims)
    raise _NotInTable(name)


@cache
def _kind_unit(kind: Kind) -> tuple[Unit, Unit | None]:
    """The kind's SI unit and its fill unit in the table's algebra."""
    fill = parse_unit(kind.fill, table_unit, ONE) if kind.fill else None
    return parse_unit(kind.si.replace("**", "^"), table_unit, ONE), fill


@lru_cache(maxsize=1024)
def _table_form(unit: str) -> tuple[Unit, bool, bool] | None:
    """``unit`` in the table's algebra, whether it is a temperature scale alone (its offset
    applies) and whether a scale sits inside the expression (there its difference: Unit's
    products drop the offset), or None where a name is not in the table (pint decides);
    _BadExpression as parse_unit. Cached: a spec writes a few units many times."""
    try:
        tokens = _tokens(unit)
        if len(tokens) == 1 and tokens[0][0] == "name":
            only = table_unit(tokens[0][1])
            if only.offset:
                return only, True, False
            return parse_unit(unit, table_unit, ONE), False, False
        written = parse_unit(unit, table_unit, ONE)
        return written, False, any(table_unit(text).offset for k, text in tokens if k == "name")
    except _NotInTable:
        return None


def _fast_si(number: float, unit: str, value: object, kind: Kind) -> float | None:
    """``number`` ``unit`` in SI by the table, or None where a name is not in it (pint then decides)."""
    form = _table_form(unit)
    if form is None:
        return None
    written, scale, inner_scale = form
    si = number * written.factor + written.offset if scale else number * written.factor
    try:
        target, fill = _kind_unit(kind)
    except _NotInTable:
        return None
    have = written.dims
    if have != target.dims and fill is not None:
        missing = target.dims[5] - have[5]
        have = (fill**missing * written).dims
        si *= fill.factor**missing
    if have != target.dims:
        raise QuantityError(f'must be {kind.name} (e.g. "{kind.example}"), got "{value}"')
    if inner_scale and target.dims == _K.dims:
        raise _scale_in_expression(value, kind)
    si /= target.factor
    if not math.isfinite(si):
        raise QuantityError(f"must be a finite number, got {value!r} (beyond the float range in {kind.unit_label})")
    return si


def _number(text: str) -> float:
    if text.count(".") > 1 or len(text) > 12:
        raise _BadExpression(f"{text!r} is not a plain number")
    return float(text)


@lru_cache(maxsize=1024)
def _unit(name: str):
    """One unit name (with its prefix) as a pint Unit; "%" is the percent."""
    import pint

    if name == "%":
        name = "percent"
    try:
        unit = registry().parse_units(name)
    except (pint.errors.PintError, AttributeError, TypeError, ValueError, SyntaxError, AssertionError):
        raise _UnknownName(name) from None
    return unit


def _require_finite(number: float, written: object) -> None:
    if not math.isfinite(number):
        raise QuantityError(f"must be a finite number, got {written!r}")


def parse_gain(value: object) -> float:
    """A Bode gain as an amplitude ratio [-] from ``"-5 dB"`` or a bare ratio.

    Notes: the gain of a Bode diagram is G_dB = 20*log10(|x|/|x*|), an amplitude ratio;
    pint's dB is a power ratio (10*log10) and would give -5 dB = 0.316 instead of 0.5623.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise QuantityError(f'must be a gain (e.g. "0.7 dB" or a ratio 1.08), got {value!r}')
    if isinstance(value, str):
        match = _DB_RE.fullmatch(value.strip()) if len(value) <= MAX_QUANTITY_LENGTH else None
        if match:
            decibels = float(match.group(1))
            _require_finite(decibels, value)
            if abs(decibels) > 600:  # 10^(600/20) = 1e30: no actuator gain; beyond ~6000 dB the float overflows
                raise QuantityError(f"a gain of {value!r} is out of any physical range")
            return 10.0 ** (decibels / 20.0)
        try:
            ratio = to_si(value, DIMENSIONLESS)
        except QuantityError:
            raise QuantityError(f'must be a gain in dB (e.g. "0.7 dB") or an amplitude ratio, got "{value}"') from None
    else:
        ratio = _as_float(value)
        _require_finite(ratio, value)
    if ratio <= 0:
        raise QuantityError(f'must be a positive amplitude ratio, got {value!r}; for decibels write "{value} dB"')
    return ratio


DIMENSIONLESS = Kind("a dimensionless number", "1", "0.7")
FRACTION = Kind("a fraction or percentage", "1", "13 %")
LENGTH = Kind("a length", "m", "80 mm")
TIME = Kind("a duration", "s", "0.12 s")
FREQUENCY = Kind("a frequency", "Hz", "0.4 Hz")
ANGLE = Kind("an angle", "rad", "-75 deg")
ANGULAR_SPEED = Kind("an angular speed", "rad/s", "40 deg/s")
ANGULAR_ACCELERATION = Kind("an angular acceleration", "rad/s**2", "200 deg/s^2")
SPEED = Kind("a speed", "m/s", "70 mm/s")
ACCELERATION = Kind("an acceleration", "m/s**2", "0.5 m/s^2")
FORCE = Kind("a force", "N", "25 kN")
TORQUE = Kind("a torque", "N*m", "3 kN*m", fill="rad")
PRESSURE = Kind("a pressure", "Pa", "300 MPa")
CURRENT = Kind("a current", "A", "40 A")
VOLTAGE = Kind("a voltage", "V", "270 V")
POWER = Kind("a power", "W", "2 kW")
INERTIA = Kind("a moment of inertia", "kg*m**2", "1.2e-4 kg*m^2", fill="rad")
MASS = Kind("a mass", "kg", "3 kg")
TORQUE_CONSTANT = Kind("a torque constant", "N*m/A", "0.12 N*m/A", fill="rad")
SCREW_LEAD = Kind("a screw lead (travel per revolution)", "m/rev", "5 mm", fill="rev")
THERMAL_RESISTANCE = Kind("a thermal resistance", "K/W", "0.8 K/W")
THERMAL_CAPACITY = Kind("a thermal capacity", "J/K", "900 J/K")
HINGE_COEFFICIENT = Kind(
    "a hinge-moment coefficient (moment per dynamic pressure)", "N*m/Pa", "0.02 N*m/Pa", fill="rad"
)
AREA = Kind("an area", "m**2", "120 mm^2")
RESISTANCE = Kind("an electrical resistance", "ohm", "0.3 ohm")
TEMPERATURE = Kind("a temperature", "K", "155 degC")
DENSITY = Kind("a density", "kg/m**3", "7850 kg/m^3")
ENERGY = Kind("an energy", "J", "2 mJ")
WEAR_RATE = Kind("a specific wear rate (worn volume per load and sliding distance)", "m**2/N", "1e-15 m^3/(N*m)")
SECTION_MODULUS = Kind("a section modulus (a volume)", "m**3", "4300 mm^3")
# the catalogues' d·n (nut diameter times speed), written "160000 mm*rpm"
DN_PRODUCT = Kind("a d·n product (diameter times speed)", "m*rad/s", "160000 mm*rpm")
