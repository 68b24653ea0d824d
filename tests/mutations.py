"""The inputs of the adversarial campaign: spec mutations, damaged data files, hostile texts.

Each generator takes a ``random.Random`` and returns what to feed emaspec: the suite draws
a bounded, seeded number of them through hypothesis (``st.randoms``), and
``benchmarks/campaign.py`` draws thousands. Nothing here knows what emaspec should answer;
:func:`contract_breaches` states the contract every answer must keep.
"""

from __future__ import annotations

import csv
import gzip
import io
import json
import random
import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"
SHIPPED = {name: (SPECS / name).read_text(encoding="utf-8") for name in ("tvc.yaml", "aileron.yaml")}
#: one row in PROFILE_STEP of the shipped synthetic flight: 10 Hz for 75 min -> 0.5 Hz, 2 250 rows
PROFILE_STEP = 20

NUMBERS = [
    "0", "-0", "-1", "1", "0.5", "1e9", "-1e9", "1e-9", "1e300", "-1e300", "1e400", "5e-324", "1e-310",
    ".nan", ".inf", "-.inf", "nan", "inf", "0x10", "0o17", "1_000", "99999999999999999999999999", "1e",
    "3.", ".5", "+7", "--1", "1e+308", "-1e-300",
]  # fmt: skip
UNITS = [
    "mm", "m", "deg", "rad", "s", "ms", "min", "Hz", "%", "dB", "kN", "N", "N*m", "kN*m", "m/s", "mm/s",
    "m/s^2", "deg/s", "rpm", "rev", "degC", "K", "A", "V", "kg*m^2", "", "fortnight", "m**2**99", "m**(2)",
    "(m", "m)", "s" * 30 + "-", "*".join(["m"] * 300), "µm", "°", "1/0", "m^999", "m^-1000", "e", "NaN",
    "m s", "m//s", "m^^2", "Ω", "%%", "dB dB",
]  # fmt: skip
HOSTILE = [
    "\n", "\r\n", "\t", "\\n", '"', "'", "{", "}", "[", "]", ": ", "#", "&a", "*a", "!!python/object:os.system",
    "!!binary AAAA", "<script>alert(1)</script>", "<img src=x onerror=alert(1)>", "javascript:alert(1)",
    "![x](https://example.invalid/x.png)", "\n# Forged heading\n\n### REQ-1 The actuator shall nothing\n",
    "\u202e", "\u2028", "\ufeff", "\U0001f4a5", "a" * 5000, "%0A", "::error::forged", "</failure>", "]]>",
    "{{ 7*7 }}", "{% raw %}", "${HOME}", "$(id)", "`id`", "../../etc/passwd", "/etc/passwd", "C:\\x", "\\",
    "%s%n", "\x7f", "é\u0301", "Élévateur gauche", "null", "~", "yes", "on", "0777", "1e999",
]  # fmt: skip
KEYS = ["emaspec", "actuator", "dynamics", "limits", "motor", "steps", "bands", "travel", "id", "name", "<<", "?"]


def yaml_string(text: str) -> str:
    """``text`` as a YAML double-quoted scalar (a JSON string is one)."""
    return json.dumps(text)


# ---- spec mutations ----------------------------------------------------------------------

_NUMBER_RE = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
_UNIT_RE = re.compile(r"(?<=\d )[A-Za-z%°µ][\w*/^%°µ]*")
_SCALAR_RE = re.compile(r"(?<=: )[^\s{}\[\],#][^,}\]\n#]*")
_KEY_RE = re.compile(r"(?m)^(\s*-?\s*)([A-Za-z_][\w]*)(?=:)|(?<=[{,] )([A-Za-z_]\w*)(?=:)")


def _replace_match(rng: random.Random, text: str, pattern: re.Pattern, make) -> str:
    found = list(pattern.finditer(text))
    if not found:
        return text
    m = rng.choice(found)
    return text[: m.start()] + make(m.group(0)) + text[m.end() :]


def _lines_op(rng: random.Random, text: str) -> str:
    lines = text.split("\n")
    i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
    op = rng.choice(["delete", "duplicate", "swap", "indent", "dedent", "insert-key", "move"])
    if op == "delete":
        del lines[i]
    elif op == "duplicate":
        lines.insert(i, lines[i])
    elif op == "swap":
        lines[i], lines[j] = lines[j], lines[i]
    elif op == "indent":
        lines[i] = "  " + lines[i]
    elif op == "dedent":
        lines[i] = lines[i][2:] if lines[i].startswith("  ") else lines[i]
    elif op == "insert-key":
        indent = re.match(r"\s*", lines[i]).group(0)
        lines.insert(i, f"{indent}{rng.choice([*KEYS, 'colour', 'max_sped', 'motoin'])}: {rng.choice(NUMBERS)}")
    else:
        lines.insert(j, lines.pop(i))
    return "\n".join(lines)


def _typo(rng: random.Random, key: str) -> str:
    if len(key) < 2:
        return key + "x"
    i = rng.randrange(len(key))
    return rng.choice([key[:i] + key[i + 1 :], key[:i] + key[i] + key[i:], key[:i] + "x" + key[i + 1 :]])


def _hostile_value(rng: random.Random) -> str:
    text = rng.choice(HOSTILE) if rng.random() < 0.8 else "".join(rng.choice(HOSTILE) for _ in range(3))
    return yaml_string(text) if rng.random() < 0.7 else text


def mutate_spec(rng: random.Random, text: str | None = None) -> str:
    """A shipped spec (or ``text``) with 1 to 4 mutations of its values, units, structure or text."""
    text = text if text is not None else SHIPPED[rng.choice(sorted(SHIPPED))]
    for _ in range(rng.randint(1, 4)):
        op = rng.choice(
            ["number", "number", "number", "unit", "unit", "lines", "lines", "key", "value", "hostile", "shape",
             "truncate", "alias", "bytes"]
        )  # fmt: skip
        if op == "number":
            text = _replace_match(rng, text, _NUMBER_RE, lambda _: rng.choice([*NUMBERS, repr(rng.uniform(-1e3, 1e3))]))
        elif op == "unit":
            text = _replace_match(rng, text, _UNIT_RE, lambda _: rng.choice(UNITS))
        elif op == "lines":
            text = _lines_op(rng, text)
        elif op == "key":
            text = _replace_match(rng, text, re.compile(r"(?<=[\s{,])[a-z_]+(?=:)"), lambda k: _typo(rng, k))
        elif op == "value":
            text = _replace_match(rng, text, _SCALAR_RE, lambda _: rng.choice(NUMBERS + UNITS + ["[]", "{}", "[1, 2]"]))
        elif op == "hostile":
            text = _replace_match(rng, text, _SCALAR_RE, lambda _: _hostile_value(rng))
        elif op == "shape":
            text = _replace_match(rng, text, _SCALAR_RE, lambda _: rng.choice(["[a, b]", "{x: 1}", "null", "~", "''"]))
        elif op == "truncate":
            text = text[: rng.randrange(len(text) + 1)]
        elif op == "alias":
            text = "x: &a [1, 2]\n" + text.replace("emaspec: 1", "emaspec: 1\nbomb: [*a, *a]", 1)
        else:  # a byte the YAML reader must refuse (control character, lone surrogate escape)
            i = rng.randrange(len(text) + 1)
            text = text[:i] + rng.choice(["\x00", "\x01", "\x1b", '"\\ud800"', "\ufffe", "\x85"]) + text[i:]
    return text


def hostile_spec(rng: random.Random) -> str:
    """A valid spec whose free texts (name, description, ids, keys) are hostile."""
    name = "".join(rng.choice(HOSTILE) for _ in range(rng.randint(1, 3)))
    key = rng.choice(HOSTILE).replace("\n", "\\n")
    return (
        "emaspec: 1\n"
        f"actuator: {{id: A-1, name: {yaml_string(name)}, motion: linear, description: {yaml_string(name)}}}\n"
        "limits:\n"
        f"  actuator: {{travel: [-40 mm, 40 mm], {yaml_string(key)}: 1}}\n"
        "dynamics:\n"
        f"  steps:\n    - {{id: {yaml_string(rng.choice(HOSTILE))}, from: 0 mm, to: 1 mm, response_time: 0.1 s}}\n"
    )


# ---- damaged data files ------------------------------------------------------------------

PROFILE_SPEC = """emaspec: 1
actuator: {id: P, name: Profile, motion: linear}
limits:
  hinge: {travel: [-25 deg, 20 deg]}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
mission:
  profiles:
    - id: flight
      file: FILE
      count: 10
      columns: {time: t, position: beta, load: moment, phase: phase}
      units: {position: deg}
      adapt: {dynamics: false}
  equivalents: {step_phase: cruise}
"""


def base_profile() -> dict[str, list]:
    """The shipped synthetic flight, one row in PROFILE_STEP: columns t, beta, moment, phase."""
    with gzip.open(SPECS / "profiles" / "aileron-flight.csv.gz", "rt", newline="") as handle:
        rows = list(csv.DictReader(handle))[::PROFILE_STEP]
    return {
        "t": [float(r["t"]) for r in rows],
        "beta": [float(r["beta"]) for r in rows],
        "moment": [float(r["moment"]) for r in rows],
        "phase": [r["phase"] for r in rows],
    }


_BASE: dict[str, list] | None = None
FORMATS = (".csv", ".csv.gz", ".parquet", ".h5")
BAD_CELLS = ["", "abc", "nan", "NaN", "inf", "-inf", "1e308", "-1e308", "1e999", "0x1F", "1,5", "1 2", '"', "\x00"]


def _damage_columns(rng: random.Random, data: dict[str, list]) -> dict[str, list]:
    data = {k: list(v) for k, v in data.items()}
    for _ in range(rng.randint(1, 3)):
        op = rng.choice(["cell", "nan", "huge", "time", "drop-column", "rename", "short", "label", "empty", "type"])
        column = rng.choice(["t", "beta", "moment"])
        n = min(len(v) for v in data.values())  # an earlier op may have shortened a column
        if n == 0:
            break
        i = rng.randrange(n)
        if op == "cell":
            data[column][i] = rng.choice(BAD_CELLS)
        elif op == "nan":
            data[column][i] = float("nan")
        elif op == "huge":
            data[column][i] = rng.choice([1e307, -1e307, 1e300, 3e38])
        elif op == "time":
            data["t"][i] = rng.choice([data["t"][0], -1.0, 1e15, data["t"][max(i - 1, 0)]])
        elif op == "drop-column":
            del data[rng.choice(sorted(data))]
            break
        elif op == "rename":
            key = rng.choice(sorted(data))
            data[key + "_x"] = data.pop(key)
            break
        elif op == "short":
            data[column] = data[column][: rng.randrange(n)]
        elif op == "label":
            data["phase"][i] = rng.choice(['"cruise', "x" * rng.choice([100, 5000, 200_000]), "", "\n", "crui\x00se"])
        elif op == "empty":
            data = {k: v[:0] for k, v in data.items()}
            break
        else:
            data[column] = [str(x) for x in data[column]]
    return data


def _csv_bytes(data: dict[str, list]) -> bytes:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    names = list(data)
    writer.writerow(names)
    for row in zip(*(data[k] for k in names), strict=False):
        writer.writerow(row)
    return out.getvalue().encode("utf-8", "surrogatepass")


def _damage_bytes(rng: random.Random, raw: bytes) -> bytes:
    op = rng.choice(["truncate", "flip", "garbage", "zero", "keep", "keep"])
    if op == "truncate":
        return raw[: rng.randrange(len(raw) + 1)]
    if op == "flip" and raw:
        i = rng.randrange(len(raw))
        return raw[:i] + bytes([raw[i] ^ (1 << rng.randrange(8))]) + raw[i + 1 :]
    if op == "garbage":
        return bytes(rng.randrange(256) for _ in range(rng.randint(0, 512)))
    if op == "zero":
        return b""
    return raw


def _csv_text_damage(rng: random.Random, raw: bytes) -> bytes:
    op = rng.choice(["unclosed-quote", "bom", "crlf", "extra-field", "missing-field", "none", "none"])
    lines = raw.split(b"\n")
    i = rng.randrange(1, max(len(lines) - 1, 2))
    if op == "unclosed-quote" and i < len(lines):  # the label field opens a quote it never closes
        lines[i] = lines[i].rsplit(b",", 1)[0] + b',"cruise'
    elif op == "bom":
        return b"\xef\xbb\xbf" + raw
    elif op == "crlf":
        return raw.replace(b"\n", b"\r\n")
    elif op == "extra-field" and i < len(lines):
        lines[i] += b",1,2"
    elif op == "missing-field" and i < len(lines):
        lines[i] = lines[i].rsplit(b",", 1)[0]
    return b"\n".join(lines)


def damaged_profile(rng: random.Random, folder: Path) -> Path:
    """Write a damaged copy of the shipped flight under ``folder`` and a spec that reads it; return the spec."""
    global _BASE
    if _BASE is None:
        _BASE = base_profile()
    suffix = rng.choice(FORMATS)
    data = _damage_columns(rng, _BASE) if rng.random() < 0.8 else {k: list(v) for k, v in _BASE.items()}
    target = folder / f"flight{suffix}"
    if suffix in (".csv", ".csv.gz"):
        raw = _csv_text_damage(rng, _csv_bytes(data))
        if suffix == ".csv.gz":
            raw = gzip.compress(raw, mtime=0)
        raw = _damage_bytes(rng, raw) if rng.random() < 0.3 else raw
        target.write_bytes(raw)
    else:
        _write_binary(data, target, suffix)
        if rng.random() < 0.4:
            target.write_bytes(_damage_bytes(rng, target.read_bytes()))
    spec = folder / "profile-spec.yaml"
    spec.write_text(PROFILE_SPEC.replace("FILE", target.name))
    return spec


def _column(values: list) -> np.ndarray:
    try:
        return np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        return np.asarray([str(v) for v in values], dtype=object)


def _write_binary(data: dict[str, list], target: Path, suffix: str) -> None:
    if suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        columns = {}
        for name, values in data.items():
            array = _column(values) if name != "phase" else np.asarray(values, dtype=object)
            columns[name] = pa.array(array.tolist() if array.dtype == object else array)
        if len({len(v) for v in columns.values()}) > 1:  # a table needs equal lengths: pad with nulls
            n = max(len(v) for v in columns.values())
            columns = {k: pa.concat_arrays([v, pa.nulls(n - len(v), v.type)]) for k, v in columns.items()}
        pq.write_table(pa.table(columns), target)
    else:
        import h5py

        with h5py.File(target, "w") as handle:
            for name, values in data.items():
                array = _column(values) if name != "phase" else np.asarray(values, dtype=object)
                if array.dtype == object:
                    # HDF5 variable-length strings cannot hold a NUL: the label loses it
                    text = [str(v).replace("\x00", "").encode("utf-8", "replace") for v in array]
                    handle.create_dataset(name, data=text)
                else:
                    handle.create_dataset(name, data=array)


# ---- the contract ------------------------------------------------------------------------

LOCATED = re.compile(r"^.+:\d+:\d+: \[(error|warning|info)\] EMA-[A-Z]+-\d{3} ")


def contract_breaches(code: int, stdout: str, stderr: str, json_report: dict | None = None) -> list[str]:
    """What breaks the contract in one run: an exit code other than 0, 1, 2; a traceback; an
    internal error; a finding without file:line:col (``json_report``: ``check -f json``'s)."""
    breaches = []
    if code not in (0, 1, 2):
        breaches.append(f"exit code {code}")
    for stream, text in (("stdout", stdout), ("stderr", stderr)):
        if "Traceback (most recent call last)" in text:
            breaches.append(f"traceback on {stream}")
        if "internal error" in text:
            breaches.append(f"internal error on {stream}: {text.strip().splitlines()[-1][:300]}")
    if code == 2 and not stderr.strip():
        breaches.append("exit 2 without a word on stderr")
    for f in (json_report or {}).get("findings", ()):
        if not (f.get("file") and isinstance(f.get("line"), int) and f["line"] >= 1 and f.get("column", 0) >= 1):
            breaches.append(f"finding without a location: {f}")
    return breaches
