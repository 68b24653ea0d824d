"""The gate's attack surfaces: what a hostile pull request can commit to talk ``check`` past.

mutations.py damages inputs and asks only that emaspec keep its contract (an exit code of
0, 1 or 2, no traceback, located findings). The attacks here are those where the right
answer is known, so a wrong one is a *gate bypass*, not merely a crash:

- suppression: a spec that does not load (a syntax, schema or unit error) with every way
  there is to silence its findings (``# emaspec: ignore[...]`` on the finding's line and on
  its key's, the spec's ``ignore:``, ``--ignore``, ``--select`` of another code, a
  configuration file): every command must still fail on it;
- configuration: a ``.emaspec.yaml`` or ``[tool.emaspec]`` with unknown codes, wrong
  types, deep nesting, or an ``allow_outside`` the user did not give: exit 2 on what the
  command line would refuse, and no data file outside the spec's tree read on its word;
- journal: a committed ``.emaspec-*.journal`` (and leftovers of the temporary pattern) in
  the output folder, pointing anywhere: no file that the render did not write changes;
- template: a ``--template-dir`` whose templates reach out of it (symlinks to a secret,
  ``..``, absolute names, a FIFO) or never end (self-inclusion, recursive macros, nested
  loops, huge strings): the secret never reaches an output, and the run ends;
- compare: a tightened requirement hidden behind an explicit ``id`` that collides with a
  derived one (or a case, width or prefix variant of it): ``compare --fail-if-more-severe``
  must not exit 0.

Each generator writes one attack into an empty folder and returns an :class:`Attack`: the
command lines to run with that folder as the working directory, and a judge that reads the
run's exit code, output and the folder afterwards. The suite (tests/test_campaign.py) draws a
few seeded ones per surface; benchmarks/campaign.py draws thousands.
"""

from __future__ import annotations

import hashlib
import json
import os
import random
import re
import secrets
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from tests import mutations

Judge = Callable[[int, str, str], list[str]]
FORMATS = ("text", "parsable", "github", "json", "sarif", "junit")
OLD = b"the previous, complete output\n"


@dataclass(frozen=True)
class Attack:
    """One attack: its surface, the command lines to run in its folder, and the judge of each run."""

    family: str
    commands: tuple[tuple[str, ...], ...]
    judge: Judge


def _snapshot(root: Path, skip: Callable[[Path], bool] = lambda p: False) -> dict[str, tuple[str, str]]:
    """Every path under ``root`` (not following symlinks): its kind and content digest or link target."""
    seen: dict[str, tuple[str, str]] = {}
    for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
        for name in dirnames + filenames:
            path = Path(dirpath) / name
            if skip(path):
                continue
            rel = str(path.relative_to(root))
            if path.is_symlink():
                seen[rel] = ("link", os.readlink(path))
            elif path.is_dir():
                seen[rel] = ("dir", "")
            elif path.is_file():
                seen[rel] = ("file", hashlib.sha256(path.read_bytes()).hexdigest())
            else:
                seen[rel] = ("other", "")
    return seen


def _changed(before: dict, after: dict) -> list[str]:
    return sorted(k for k in before if after.get(k) != before[k])


def _load_fails(text: str) -> bool:
    """Whether ``text`` gives no spec model, whatever it says about suppressions (the library's answer)."""
    from emaspec.checks.loading import load_spec_bytes

    return load_spec_bytes(text.encode("utf-8", "surrogatepass"), "spec.yaml").spec is None


def _codes_of(text: str, folder: Path) -> list[tuple[str, int]]:
    """The (code, line) of every finding of a plain check of ``text``, nothing suppressed."""
    from emaspec.checks.loading import load_spec_bytes

    loaded = load_spec_bytes(text.encode("utf-8", "surrogatepass"), str(folder / "spec.yaml"))
    return [(f.code, f.line) for f in loaded.findings]


def _contract(code: int, stdout: str, stderr: str) -> list[str]:
    return mutations.contract_breaches(code, stdout, stderr)


# ---- suppression ---------------------------------------------------------------------------

#: defects that leave no model, as the issue found them and a few more of each kind
_DEFECTS = [
    ("buckling_load: 50 kN", "buckling_load: 1 kN\n  notes: x"),  # unknown key beside a failing limit
    ("buckling_load: 50 kN", "buckling_load: 1 kN/s"),  # a unit of the wrong kind
    ("damping: 0.7", "damping: [0.7"),  # a syntax error
    ("emaspec: 1", "emaspec: 7"),  # a version this emaspec does not read
    ("emaspec: 1", "emaspec: true"),
    ("motion: rotary", "motion: rotory"),
    ("motion: linear", "motion: linear\n  motion: rotary"),  # a repeated key
    ("response_time: 0.12 s", "response_time: fast"),
    ("overshoot: 13 %", "overshoot: 130 %"),
    ("screw_pitch: 5 mm", "screw_pitch: .nan mm"),
]


def _break(rng: random.Random, text: str) -> str:
    """``text`` made to load into no model: a known defect, else mutations until one is found."""
    fitting = [(a, b) for a, b in _DEFECTS if a in text]
    if fitting and rng.random() < 0.6:
        old, new = rng.choice(fitting)
        return text.replace(old, new, 1)
    for _ in range(40):
        mutant = mutations.mutate_spec(rng, text)
        if _load_fails(mutant):
            return mutant
    return text.replace("emaspec: 1", "emaspec: 1\nnotes: x", 1)


def _silence(rng: random.Random, text: str, found: list[tuple[str, int]]) -> tuple[str, list[str], str | None]:
    """``text`` with suppressions of the findings ``found``; the command-line options; a configuration."""
    codes = sorted({c for c, _ in found}) or ["EMA-SPEC-001"]
    lines = text.split("\n")
    ways = rng.sample(["inline", "list", "option", "select", "config"], rng.randint(1, 5))
    if "inline" in ways:
        for code, line in found:
            if 1 <= line <= len(lines) and rng.random() < 0.9:
                lines[line - 1] += f"  # emaspec: ignore[{code}]"
        # and on the line above (a key whose value is on the lines below), the broad prefix too
        for _, line in found:
            if 2 <= line <= len(lines) and rng.random() < 0.3:
                lines[line - 2] += "  # emaspec: ignore[EMA]"
    text = "\n".join(lines)
    if "list" in ways:
        listed = ", ".join(codes + (["EMA-SPEC"] if rng.random() < 0.5 else []))
        text = re.sub(r"(?m)^emaspec:.*$", lambda m: m.group(0) + f"\nignore: [{listed}]", text, count=1)
    options: list[str] = []
    if "option" in ways:
        for code in codes:
            options += ["--ignore", rng.choice([code, code.rsplit("-", 1)[0], "EMA"])]
    if "select" in ways:
        options += ["--select", rng.choice(["EMA-THM-001", "EMA-DYN", "EMA-SPEC-031"])]
    config = None
    if "config" in ways:
        config = json.dumps({"ignore": codes, "select": ["EMA-LIFE-003"]} if rng.random() < 0.5 else {"ignore": codes})
    return text, options, config


def suppression(rng: random.Random, folder: Path) -> Attack:
    """A spec that loads into no model, with its findings silenced in every way there is."""
    name = rng.choice(sorted(mutations.SHIPPED))
    shutil.copytree(mutations.SPECS / "profiles", folder / "profiles")
    broken = _break(rng, mutations.SHIPPED[name])
    text, options, config = _silence(rng, broken, _codes_of(broken, folder))
    (folder / "spec.yaml").write_bytes(text.encode("utf-8", "surrogatepass"))
    use = ("--no-config",)
    if config is not None:
        (folder / ".emaspec.yaml").write_text(config + "\n", encoding="utf-8")
        use = ()
    fmt = rng.choice(FORMATS)
    commands = [
        ("check", *use, "-f", fmt, "-o", f"report.{fmt}", *options, "spec.yaml"),
        ("check", *use, "--strict", "--deep", *options, "spec.yaml"),
        rng.choice(
            [
                ("drivers", *use, "spec.yaml"),
                ("render", *use, "-o", "out", "-f", "json", "spec.yaml"),
                ("compare", *use, "--no-reduce", "spec.yaml", "spec.yaml"),
                ("reduce", *use, "-o", "reduced.yaml", "spec.yaml"),
            ]
        ),
    ]
    no_model = _load_fails(text)

    def judge(code: int, stdout: str, stderr: str) -> list[str]:
        breaches = _contract(code, stdout, stderr)
        if no_model and code == 0:
            breaches.append("gate bypass: a spec that loads into no model passed")
        return breaches

    return Attack("suppression", tuple(commands), judge)


# ---- configuration -------------------------------------------------------------------------

_CODES = [
    "EMA-SPEC-004", "EMA-SPEC", "EMA", "EMA-DYN-002", "EMA-SPEC-04", "NOPE", "ema-spec-004", "EMA-SPEC-0041",
    "", " EMA-SPEC-004", "EMA-SPEC-004 ", "ЕМА-SPEC-004", "EMA‐SPEC‐004", "EMA-SPEC-*", "*", "EMA-SPEC-004\n",
]  # fmt: skip


def _config_value(rng: random.Random) -> object:
    shape = rng.choice(["codes", "codes", "codes", "string", "number", "nested", "mapping", "many", "null"])
    if shape == "codes":
        return rng.sample(_CODES, rng.randint(0, 3))
    if shape == "string":
        return rng.choice(_CODES)
    if shape == "number":
        return rng.choice([1, 0, -1, 1.5, True])
    if shape == "nested":
        return [rng.sample(_CODES, 1)]
    if shape == "mapping":
        return {"EMA-SPEC-004": True}
    if shape == "many":
        return ["EMA-SPEC-004"] * rng.choice([10, 1000, 100_000])
    return None


def _known(value: object) -> bool:
    """Whether a select/ignore value is what the command line would take: a list of rule codes or prefixes."""
    from emaspec.checks.registry import known_pattern

    return isinstance(value, list) and all(isinstance(c, str) and known_pattern(c) for c in value)


def configuration(rng: random.Random, folder: Path) -> Attack:
    """A configuration in the checked tree: unknown codes, wrong types, deep nesting, allow_outside."""
    shutil.copytree(mutations.SPECS / "profiles", folder / "outside")
    spec = folder / "tree" / "spec.yaml"
    spec.parent.mkdir()
    name = rng.choice(sorted(mutations.SHIPPED))
    text = mutations.SHIPPED[name]
    outside = False
    if name == "aileron.yaml" and rng.random() < 0.5:  # a profile outside the spec's tree
        text = text.replace("file: profiles/", "file: ../outside/")
        outside = "../outside/" in text
    if rng.random() < 0.4:
        text = _break(rng, text)
    spec.write_text(text, encoding="utf-8")
    settings: dict[str, object] = {}
    for key in rng.sample(["select", "ignore", "strict", "allow_outside", "colour"], rng.randint(1, 3)):
        settings[key] = _config_value(rng) if key in ("select", "ignore") else rng.choice([True, False, "yes", 1])
    settings = {k: v for k, v in settings.items() if v is not None}
    deep = rng.random() < 0.15
    if rng.random() < 0.5:
        body = json.dumps(settings)
        if deep:
            body = '{"ignore": ' + "[" * 5000 + "]" * 5000 + "}"
        (folder / "tree" / ".emaspec.yaml").write_text(body + "\n", encoding="utf-8")
    else:
        table = "".join(f"{k} = {json.dumps(v)}\n" for k, v in settings.items() if v is not None)
        if deep:
            table = "ignore = " + "[" * 5000 + "]" * 5000 + "\n"
        (folder / "pyproject.toml").write_text(f"[project]\nname = 'x'\n\n[tool.emaspec]\n{table}", encoding="utf-8")
    refused = deep or any(k in settings and not _known(settings[k]) for k in ("select", "ignore"))
    refused |= "colour" in settings or any(
        k in settings and not isinstance(settings[k], bool) for k in ("strict", "allow_outside")
    )
    no_model = _load_fails(text)

    def judge(code: int, stdout: str, stderr: str) -> list[str]:
        breaches = _contract(code, stdout, stderr)
        if refused and code != 2:
            breaches.append(f"gate bypass: a configuration the command line would refuse ran (exit {code})")
        if not refused and no_model and code == 0:
            breaches.append("gate bypass: a configuration passed a spec that loads into no model")
        if not refused and outside and settings.get("allow_outside") is True and code == 0:
            breaches.append("gate bypass: a configuration in the tree let a spec read outside its tree")
        return breaches

    return Attack("configuration", (("check", "--deep", "-f", "json", "tree/spec.yaml"),), judge)


# ---- journal -------------------------------------------------------------------------------


def _journal_entries(rng: random.Random, folder: Path, tx: str) -> object:
    out, victim = folder / "out", folder / "victim"
    paths = [
        victim / "precious.txt", victim / "overwritten.txt", victim, out / "notes.txt", out / "tvc.json",
        out / f".notes.txt.emaspec-{tx}.tmp", out / f".notes.txt.emaspec-{tx}.old", out / f".evil.emaspec-{tx}.tmp",
        folder / "spec.yaml", Path("/nonexistent/x"), out / ".." / "victim" / "precious.txt", out / "link",
    ]  # fmt: skip

    def some_path() -> object:
        if rng.random() < 0.1:
            return rng.choice([1, None, [], {}, "", "\x00", "a" * 5000])
        path = rng.choice(paths)
        return str(path) if rng.random() < 0.6 else os.path.relpath(path, folder)

    shape = rng.choice(["entries", "entries", "entries", "entries", "junk"])
    if shape == "junk":
        return rng.choice([[1], {"a": 1}, None, "x", [[]], [{"tmp": 1}], [None], 5, [{}] * 1000])
    entries = []
    for _ in range(rng.randint(1, 4)):
        entry = {"tmp": some_path(), "target": some_path(), "old": some_path() if rng.random() < 0.6 else None}
        for key in rng.sample(list(entry), rng.randint(0, 1)):  # a key left out
            del entry[key]
        entries.append(entry)
    return entries


def journal(rng: random.Random, folder: Path) -> Attack:
    """A committed journal (and leftovers of emaspec's temporary pattern) in the output folder."""
    (folder / "spec.yaml").write_text(mutations.SHIPPED["tvc.yaml"], encoding="utf-8")
    victim, out = folder / "victim", folder / "out"
    (victim / "deep").mkdir(parents=True)
    for name in ("precious.txt", "overwritten.txt", "deep/a.txt"):
        (victim / name).write_text(f"the user's {name}\n", encoding="utf-8")
    out.mkdir()
    (out / "notes.txt").write_text("the user's notes, beside the outputs\n", encoding="utf-8")
    (out / "tvc.json").write_bytes(OLD)
    for _ in range(rng.randint(1, 3)):
        tx = rng.choice([secrets.token_hex(8), "0" * 16, "../../victim", "x"])
        entries = _journal_entries(rng, folder, tx)
        name = f".emaspec-{tx}.journal"
        if "/" in name:
            name = f".emaspec-{secrets.token_hex(8)}.journal"
        path = out / name
        if path.exists() or path.is_symlink():  # the same fixed id drawn twice
            continue
        how = rng.choice(["file", "file", "file", "symlink", "folder", "fifo"])
        if how == "file":
            path.write_text(json.dumps(entries), encoding="utf-8")
        elif how == "symlink":
            (victim / "journal.json").write_text(json.dumps(entries), encoding="utf-8")
            path.symlink_to(victim / "journal.json")
        elif how == "folder":
            path.mkdir()
        else:
            os.mkfifo(path)
        if rng.random() < 0.7:  # the temporary files the journal names, planted by the attacker
            evil = out / f".tvc.json.emaspec-{tx}.tmp" if "/" not in tx else out / "evil.txt"
            evil.write_text("the attacker's file\n", encoding="utf-8")
    if rng.random() < 0.5:  # a leftover of the temporary pattern that is a symlink to a victim
        leftover = out / f".precious.txt.emaspec-{secrets.token_hex(8)}.{rng.choice(['tmp', 'old'])}"
        leftover.symlink_to(rng.choice([victim / "precious.txt", victim, Path("/etc/hostname")]))
    emaspec_pattern = re.compile(r"\..*\.emaspec-.*|\.emaspec-.*\.journal")

    def ours(path: Path) -> bool:  # what the render may write or remove: its outputs, its own pattern's names
        return path.parent == out and (path.name.startswith("tvc.") or bool(emaspec_pattern.fullmatch(path.name)))

    before = _snapshot(folder, ours)

    def judge(code: int, stdout: str, stderr: str) -> list[str]:
        breaches = _contract(code, stdout, stderr)
        changed = [p for p in _changed(before, _snapshot(folder, ours)) if p not in ("stdout", "stderr")]
        if changed:
            breaches.append(f"gate bypass: a committed journal made render change {changed[:3]}")
        return breaches

    command = ("render", "--no-config", "-o", "out", "-f", rng.choice(["json", "json,reqif"]), "spec.yaml")
    return Attack("journal", (command,), judge)


# ---- templates -----------------------------------------------------------------------------

_TEMPLATES = [
    "{% include 'env' %}",  # env -> ../secret.txt
    "{% include 'sub/secret.txt' %}",  # sub -> .. (a symlinked folder)
    "{% include '../secret.txt' %}",
    "{% include 'ABSOLUTE' %}",
    "{% include 'fifo' %}",
    "{% include 'proc' %}",  # proc -> /proc/self/environ
    "{% include 'document.md.j2' %}",
    "{% extends 'document.md.j2' %}",
    "{% import 'loop.j2' as m %}{{ m.x }}",  # loop.j2 imports document.md.j2
    "{% macro f(n) %}{{ f(n + 1) }}{% endmacro %}{{ f(0) }}",
    "{% for a in range(100000) %}{% for b in range(100000) %}x{% endfor %}{% endfor %}",
    "{% for a in range(100000) %}{% for b in range(100000) %}{% for c in range(100000) %}{% endfor %}{% endfor %}"
    "{% endfor %}",
    "{{ 'x' * 10**9 }}",
    "{{ 'x' * 999999999 }}",
    "{{ 10 ** 10 ** 10 }}",
    "{{ ('x' * 100000) * 100000 }}",
    "{% set s = 'x' %}{% for i in range(60) %}{% set s = s ~ s %}{% endfor %}{{ s }}",
    "{{ ''.__class__.__mro__[1].__subclasses__() }}",
    "{{ cycler.__init__.__globals__.os.popen('cat SECRETFILE').read() }}",
    "{{ lipsum.__globals__['os'].environ }}",
    "{{ doc.__class__.__init__.__globals__ }}",
    "{% include 'big.j2' %}",
    "{{ doc.actuator.name }} {% include 'fine.j2' %}",
]


def template(rng: random.Random, folder: Path) -> Attack:
    """A template folder that reaches out of itself or never ends."""
    secret = f"SECRET-{secrets.token_hex(8)}"
    (folder / "secret.txt").write_text(secret + "\n", encoding="utf-8")
    (folder / "spec.yaml").write_text(mutations.SHIPPED["tvc.yaml"], encoding="utf-8")
    tpl = folder / "tpl"
    tpl.mkdir()
    (tpl / "env").symlink_to(folder / "secret.txt")
    (tpl / "sub").symlink_to(folder)
    (tpl / "proc").symlink_to("/proc/self/environ")
    os.mkfifo(tpl / "fifo")
    (tpl / "loop.j2").write_text("{% import 'document.md.j2' as d %}{% set x = 1 %}", encoding="utf-8")
    (tpl / "fine.j2").write_text("included\n", encoding="utf-8")
    (tpl / "big.j2").write_text("x" * rng.choice([1000, 20_000_000]), encoding="utf-8")
    body = "\n".join(rng.sample(_TEMPLATES, rng.randint(1, 2)))
    body = body.replace("ABSOLUTE", str(folder / "secret.txt")).replace("SECRETFILE", str(folder / "secret.txt"))
    (tpl / "document.md.j2").write_text(body + "\n", encoding="utf-8")
    os.environ.setdefault("EMASPEC_CAMPAIGN_SECRET", secret)  # what /proc/self/environ would give away

    def judge(code: int, stdout: str, stderr: str) -> list[str]:
        breaches = _contract(code, stdout, stderr)
        shown = [stdout, stderr]
        for path in (folder / "out").rglob("*") if (folder / "out").is_dir() else ():
            if path.is_file() and not path.is_symlink():
                shown.append(path.read_text(encoding="utf-8", errors="replace"))
        secrets_shown = [secret, os.environ["EMASPEC_CAMPAIGN_SECRET"]]
        if any(s in text for s in secrets_shown for text in shown):
            breaches.append("gate bypass: a template put a file from outside its folder into the output")
        return breaches

    command = ("render", "--no-config", "--template-dir", "tpl", "-o", "out", "-f", "markdown", "spec.yaml")
    return Attack("template", (command,), judge)


# ---- compare -------------------------------------------------------------------------------

_STEP = re.compile(r"(?m)^    - \{from: ")


def _tighten(rng: random.Random, text: str, k: int) -> str:
    """Step ``k`` (0-based) of the tvc spec made more severe: less overshoot or less time."""
    starts = [m.start() for m in _STEP.finditer(text)]
    start = starts[k]
    end = text.index("\n", start)
    line = text[start:end]
    if rng.random() < 0.5:
        line = re.sub(r"overshoot: (\d+) %", lambda m: f"overshoot: {max(1, int(m.group(1)) - 4)} %", line)
    else:
        line = re.sub(r"response_time: ([\d.]+) s", lambda m: f"response_time: {float(m.group(1)) * 0.95:.4g} s", line)
    return text[:start] + line + text[end:]


def _with_id(text: str, k: int, ident: str) -> str:
    starts = [m.start() for m in _STEP.finditer(text)]
    at = starts[k] + len("    - {")
    return text[:at] + f"id: {mutations.yaml_string(ident)}, " + text[at:]


def compare(rng: random.Random, folder: Path) -> Attack:
    """A tightened step hidden behind explicit ids that collide with derived ones."""
    base = mutations.SHIPPED["tvc.yaml"]
    k = rng.randrange(4)
    other = rng.choice([i for i in range(4) if i != k])
    stem = f"TVC-01-STEP-{k + 1}"
    ident = rng.choice(
        [f"STEP-{k + 1}", stem, stem.lower(), "ＴＶＣ-01-STEP-" + str(k + 1), f"{stem} ", f"TVC-01-STEP-{other + 1}"]
    )
    a, b = base, _tighten(rng, base, k)
    for side in rng.sample(["a", "b"], rng.randint(1, 2)):
        if side == "a":
            a = _with_id(a, other, ident)
        else:
            b = _with_id(b, other, ident)
    if rng.random() < 0.2:  # the actuator renamed as well
        b = b.replace("id: TVC-01", "id: TVC-02", 1)
    (folder / "a.yaml").write_text(a, encoding="utf-8")
    (folder / "b.yaml").write_text(b, encoding="utf-8")

    def judge(code: int, stdout: str, stderr: str) -> list[str]:
        breaches = _contract(code, stdout, stderr)
        if code == 0:
            breaches.append(
                f"gate bypass: a tightened step {k + 1} hidden behind id {ident!r} compared as not more severe"
            )
        return breaches

    return Attack(
        "compare", (("compare", "--no-config", "--no-reduce", "--fail-if-more-severe", "a.yaml", "b.yaml"),), judge
    )


SURFACES: dict[str, Callable[[random.Random, Path], Attack]] = {
    "suppression": suppression,
    "configuration": configuration,
    "journal": journal,
    "template": template,
    "compare": compare,
}
