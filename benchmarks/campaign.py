"""The long adversarial campaign: thousands of generated inputs, each in a process of its own.

    .venv/bin/python benchmarks/campaign.py [--inputs 10000] [--seed 1] [--timeout 20] [--json out.json]

The inputs are those of tests/test_campaign.py (tests/mutations.py): mutated shipped specs
(values, units, structure, text), damaged profiles (CSV, CSV.gz, Parquet, HDF5: truncated,
wrong types, NaN, unclosed quotes, huge values) read by ``check --deep`` and ``reduce``,
and specs with hostile free text checked in every output format; and the gate's attack
surfaces of tests/attacks.py, each with its own judge: suppressions of a spec that did not
load, configurations in the checked tree, committed journals in the output folder, template
folders that reach out of themselves or never end, identifiers that blind ``compare``.

Each run is a child forked from a warm parent (the imports done once), so 10 000 runs take
minutes rather than hours; its exit status, stdout and stderr are kept, its wall time is
bounded (--timeout: a run still going then is killed and counted as a hang), and its peak
resident memory is read from the kernel (wait4's ru_maxrss, the child's alone; it includes
the ~250 MB the warm parent had at the fork). One run in --real-every goes through the real
console entry point (``python -m emaspec``) instead, start-up and Ctrl-C handling included.

Counted: inputs tried, runs that broke the contract (exit code other than 0/1/2, a
traceback, an internal error, a finding without file:line:col, an old output changed by a
failed run), gate bypasses (an attack's judge), hangs, and runs over --memory-limit MB.
Failures are grouped by what went wrong, each with a reproducer written under --keep
(default build/campaign/).
"""

from __future__ import annotations

import argparse
import json
import os
import random
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections import Counter, defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tests import attacks, mutations  # noqa: E402  (the generators the suite uses)

OLD = b"the previous, complete output\n"
FORMATS = ("text", "parsable", "github", "json", "sarif", "junit")


def _child(argv: list[str], folder: Path) -> None:
    """In the forked child: run the command line with its output to files, then exit with its code."""
    out = os.open(folder / "stdout", os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
    err = os.open(folder / "stderr", os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
    os.dup2(out, 1)
    os.dup2(err, 2)
    code = 3
    try:
        from emaspec.cli import run

        sys.argv = ["emaspec", *argv]
        code = run()
    except BaseException as exc:  # what main() would have shown as a traceback
        import traceback

        traceback.print_exception(exc)
        code = 99
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code if isinstance(code, int) else 98)


def run_one(argv: list[str], folder: Path, timeout: float, real: bool) -> dict:
    """One run: exit code, stdout, stderr, wall time [s], peak RSS [MB], hung."""
    start = time.monotonic()
    if real:
        with open(folder / "stdout", "wb") as out, open(folder / "stderr", "wb") as err:
            proc = subprocess.Popen([sys.executable, "-m", "emaspec", *argv], stdout=out, stderr=err, cwd=folder)
        pid = proc.pid
    else:
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            os.chdir(folder)
            _child(argv, folder)
    hung = False
    while True:
        done, status, usage = os.wait4(pid, os.WNOHANG)
        if done:
            break
        if time.monotonic() - start > timeout:
            os.kill(pid, signal.SIGKILL)
            _, status, usage = os.wait4(pid, 0)
            hung = True
            break
        time.sleep(0.002)
    code = os.waitstatus_to_exitcode(status)
    read = lambda name: (folder / name).read_text(encoding="utf-8", errors="replace")  # noqa: E731
    return {
        "code": code,
        "stdout": read("stdout"),
        "stderr": read("stderr"),
        "seconds": time.monotonic() - start,
        "rss_mb": usage.ru_maxrss / 1024,  # [kB] on Linux
        "hung": hung,
    }


#: the share of each family among the inputs: the contract families of tests/mutations.py, then
#: the gate's attack surfaces of tests/attacks.py (where a wrong answer is a bypass)
FAMILIES = {"spec": 55, "profile": 16, "hostile": 8} | {surface: 4.2 for surface in attacks.SURFACES}


def inputs(rng: random.Random, folder: Path, family: str) -> tuple[list[list[str]], list[Path]]:
    """One generated input of a contract family: the command lines to run on it, the outputs to watch."""
    if family == "profile":
        spec = mutations.damaged_profile(rng, folder)
        commands = [
            ["check", "--no-config", "--deep", "-f", "json", "-o", "report.json", spec.name],
            ["reduce", "--no-config", "-o", "reduced.yaml", spec.name],
        ]
        return commands, [Path("report.json"), Path("reduced.yaml")]
    spec = folder / "spec.yaml"
    shutil.copytree(mutations.SPECS / "profiles", folder / "profiles", dirs_exist_ok=True)
    if family == "hostile":
        spec.write_text(mutations.hostile_spec(rng), encoding="utf-8")
        fmt = rng.choice(FORMATS)
        return [["check", "--no-config", "-f", fmt, "-o", f"report.{fmt}", spec.name]], [Path(f"report.{fmt}")]
    spec.write_bytes(mutations.mutate_spec(rng).encode("utf-8", "surrogatepass"))
    return [["check", "--no-config", "-f", "json", "-o", "report.json", spec.name]], [Path("report.json")]


def judge(argv: list[str], result: dict, folder: Path, output: Path, memory_limit: float) -> list[str]:
    """What the run broke, from the contract of tests/mutations.py and the old output's bytes."""
    report = None
    target = folder / output
    if argv[0] == "check" and "json" in argv and result["code"] in (0, 1):
        try:
            report = json.loads(target.read_bytes())
        except (OSError, ValueError) as exc:
            return [f"check -f json wrote no JSON report: {exc}"]
    if result["hung"]:  # killed: its exit status says nothing more
        return ["hang"] + ([f"memory peak over {memory_limit:.0f} MB"] if result["rss_mb"] > memory_limit else [])
    breaches = mutations.contract_breaches(result["code"], result["stdout"], result["stderr"], report)
    failed = result["code"] == 2 or (argv[0] == "reduce" and result["code"] != 0)
    if failed and target.read_bytes() != OLD:
        breaches.append("a failed run changed the old output")
    if result["rss_mb"] > memory_limit:
        breaches.append(f"memory peak over {memory_limit:.0f} MB")
    return breaches


def _special_files(folder: str, names: list[str]) -> list[str]:
    """What a kept reproducer leaves out: FIFOs and devices (an attack's; copying one blocks or fails)."""
    import stat

    return [n for n in names if not stat.S_ISREG(m := os.lstat(os.path.join(folder, n)).st_mode)
            and not stat.S_ISDIR(m) and not stat.S_ISLNK(m)]  # fmt: skip


def _attack_breaches(attack_judge, result: dict, memory_limit: float) -> list[str]:
    """An attack's run: a hang or a memory peak, else what its own judge (tests/attacks.py) finds."""
    over = [f"memory peak over {memory_limit:.0f} MB"] if result["rss_mb"] > memory_limit else []
    if result["hung"]:
        return ["hang", *over]
    return attack_judge(result["code"], result["stdout"], result["stderr"]) + over


def signature(breach: str, result: dict) -> str:
    """Group failures by what went wrong: the breach and the last line of what was said."""
    lines = result["stderr"].strip().splitlines() or [""]
    said = next((line for line in lines if "internal error" in line), lines[-1])
    if breach.startswith(("internal error", "traceback")):
        return f"{breach.split(':')[0]}: {said[:160]}"
    return breach


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--inputs", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--timeout", type=float, default=20.0, help="wall time of one run before it is a hang [s]")
    parser.add_argument("--memory-limit", type=float, default=2048.0, help="peak RSS counted as a failure [MB]")
    parser.add_argument("--real-every", type=int, default=50, help="one run in N through python -m emaspec")
    parser.add_argument("--keep", type=Path, default=ROOT / "build" / "campaign", help="reproducers of failures")
    parser.add_argument("--json", type=Path, help="write the figures here")
    parser.add_argument("--only", help="these families alone, comma-separated (" + ", ".join(FAMILIES) + ")")
    args = parser.parse_args()
    weights = {f: w for f, w in FAMILIES.items() if not args.only or f in args.only.split(",")}
    if not weights:
        parser.error(f"--only names no family of {', '.join(FAMILIES)}")

    import emaspec.cli  # noqa: F401  warm the parent: every child starts with the imports done
    from emaspec.cli import run

    with tempfile.TemporaryDirectory() as warm:  # and the bytecode written
        spec = Path(warm) / "profile-spec.yaml"
        spec.write_text(
            mutations.PROFILE_SPEC.replace("FILE", str(mutations.SPECS / "profiles" / "aileron-flight.csv.gz"))
        )
        for argv in (
            ["check", "--no-config", "--deep", str(mutations.SPECS / "tvc.yaml")],
            ["reduce", "--no-config", "--allow-outside", "-o", str(Path(warm) / "r.yaml"), str(spec)],
        ):
            saved = sys.argv, sys.stdout
            with open(os.devnull, "w") as sink:
                sys.argv, sys.stdout = ["emaspec", *argv], sink
                try:
                    run()
                finally:
                    sys.argv, sys.stdout = saved

    rng = random.Random(args.seed)
    counts: Counter = Counter()
    families: Counter = Counter()
    groups: dict[str, list[str]] = defaultdict(list)
    peak, slowest, runs = 0.0, 0.0, 0
    started = time.monotonic()
    for n in range(args.inputs):
        with tempfile.TemporaryDirectory(prefix="campaign-") as tmp:
            folder = Path(tmp)
            family = rng.choices(list(weights), weights=list(weights.values()))[0]
            try:
                if family in attacks.SURFACES:
                    attack = attacks.SURFACES[family](rng, folder)
                    commands, judges = [list(c) for c in attack.commands], [attack.judge] * len(attack.commands)
                else:
                    commands, outputs = inputs(rng, folder, family)
                    judges = [None] * len(commands)
            except Exception as exc:  # a defect of the generator, not of emaspec: counted, and go on
                counts["generator errors"] += 1
                print(f"generator error: {type(exc).__name__}: {exc}", file=sys.stderr)
                continue
            families[family] += 1
            bad = []
            for i, (argv, attack_judge) in enumerate(zip(commands, judges, strict=True)):
                if attack_judge is None:
                    (folder / outputs[i]).write_bytes(OLD)
                real = args.real_every > 0 and runs % args.real_every == 0
                result = run_one(argv, folder, args.timeout, real)
                runs += 1
                peak, slowest = max(peak, result["rss_mb"]), max(slowest, result["seconds"])
                if attack_judge is None:
                    found = judge(argv, result, folder, outputs[i], args.memory_limit)
                else:
                    found = _attack_breaches(attack_judge, result, args.memory_limit)
                for breach in found:
                    bad.append((breach, argv, result))
            for breach, argv, result in bad:
                key = signature(breach, result)
                counts[breach.split(":")[0]] += 1
                if len(groups[key]) < 3:
                    where = args.keep / f"{list(groups).index(key) + 1}-{len(groups[key])}"
                    shutil.copytree(folder, where, dirs_exist_ok=True, symlinks=True, ignore=_special_files)
                    groups[key].append(f"cd {where} && emaspec {' '.join(argv)}")
            counts["inputs with a failure"] += bool(bad)
        if (n + 1) % 500 == 0:
            print(f"{n + 1} inputs, {runs} runs, {counts['inputs with a failure']} failing, "
                  f"{time.monotonic() - started:.0f} s", file=sys.stderr, flush=True)  # fmt: skip

    figures = {
        "inputs": args.inputs,
        "runs": runs,
        "families": dict(families),
        "seed": args.seed,
        "only": args.only,
        "seconds": round(time.monotonic() - started, 1),
        "generator_errors": counts["generator errors"],
        "inputs_failing": counts["inputs with a failure"],
        "tracebacks": counts["traceback on stdout"] + counts["traceback on stderr"],
        "internal_errors": counts["internal error on stdout"] + counts["internal error on stderr"],
        "bad_exit_codes": counts["exit code"],
        "unlocated_findings": counts["finding without a location"],
        "old_outputs_changed": counts["a failed run changed the old output"],
        "gate_bypasses": counts["gate bypass"],
        "hangs": counts["hang"],
        "memory_peaks": counts[f"memory peak over {args.memory_limit:.0f} MB"],
        "peak_rss_mb": round(peak, 1),
        "slowest_run_s": round(slowest, 2),
        "parent_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
        "failures": {key: repro for key, repro in sorted(groups.items())},
    }
    text = json.dumps(figures, indent=2)
    print(text)
    if args.json:
        args.json.write_text(text + "\n")
    return 1 if figures["inputs_failing"] else 0


if __name__ == "__main__":
    sys.exit(main())
