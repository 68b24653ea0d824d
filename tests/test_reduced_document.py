"""A `--reduced` document is read as strictly as a spec, and its content is held by its digest.

Issue 19: an edited ``q_plus``, a negative duration and ``.nan`` rendered with exit 0, only
the header being checked. Now ``reduce`` writes ``content_sha256`` (the SHA-256 of the rest,
canonical JSON) as its last key and ``render --reduced`` (emaspec.reduced.read_reduced)
refuses a document whose content does not match it, and before that every number that is
not finite, of the wrong sign, or a total that does not agree, at its line and column. The
cases that test the checks themselves recompute the digest after the edit (a careful
forger's document): the checks must stand without it.
"""

from __future__ import annotations

import json

import pytest
import yaml

from emaspec import reduced as out
from emaspec.errors import UsageError
from emaspec.reduced import DIGEST_KEY, content_digest, parse_reduced, read_reduced
from tests.conftest import SPECS


@pytest.fixture(scope="module")
def aileron_text():
    from emaspec.reduction import reduce_spec
    from emaspec.runner import CheckOptions, compute_drivers

    drivers = compute_drivers(SPECS / "aileron.yaml", CheckOptions(use_config=False), verify=False)
    document = reduce_spec(drivers.check.loaded.spec, SPECS / "aileron.yaml", drivers.dynamics)
    return out.to_yaml(document), out.to_json(document)


def _line(text: str, needle: str, after: str | None = None) -> tuple[int, int]:
    """The 1-based line and column where the value of the line holding ``needle`` starts
    (the first such line after the line holding ``after``)."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if after in line) if after else 0
    i = next(i for i in range(start, len(lines)) if needle in lines[i])
    return i + 1, lines[i].index(needle) + len(needle) + 1


def _resigned(text: str, edit) -> str:
    """``text`` as data, edited by ``edit``, dumped as reduce dumps it with its digest made again."""
    data = yaml.safe_load(text)
    edit(data)
    data.pop(DIGEST_KEY, None)
    data[DIGEST_KEY] = content_digest(data)
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100)


def test_the_digest_is_the_last_line_and_the_same_in_both_forms(aileron_text):
    text, as_json = aileron_text
    last = text.splitlines()[-1]
    assert last.startswith(f"{DIGEST_KEY}: ") and len(last.split(": ")[1]) == 64
    assert json.loads(as_json)[DIGEST_KEY] == yaml.safe_load(text)[DIGEST_KEY]
    # the rest is the document as it was written before the digest (byte for byte)
    data = yaml.safe_load(text)
    del data[DIGEST_KEY]
    assert text == yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100) + last + "\n"


def test_a_document_as_reduce_wrote_it_reads_back(aileron_text, tmp_path):
    text, as_json = aileron_text
    (tmp_path / "r.yaml").write_text(text)
    (tmp_path / "r.json").write_text(as_json)
    a, b = read_reduced(tmp_path / "r.yaml"), read_reduced(tmp_path / "r.json")
    assert a == b and a.mission.life_count == 20000


@pytest.mark.parametrize(
    "old, new",
    [
        ("    q_plus: 169434000000000.0", "    q_plus: 169434000000001.0"),  # below any total's tolerance
        ("  life_count: 20000", "  life_count: 20000 "),  # the same value: the digest is of the content
        ("    q_minus: 2.15964e+16", "    q_minus: 2.15965e+16"),
    ],
)
def test_an_edit_is_refused_by_the_digest_naming_the_file(aileron_text, old, new):
    text, _ = aileron_text
    edited = text.replace(old, new, 1)
    assert edited != text
    if old.strip() == new.strip():
        assert parse_reduced(edited, "r.yaml").mission.life_count == 20000  # white space is not content
        return
    with pytest.raises(UsageError, match=rf"^r\.yaml:\d+:\d+: its content does not match its {DIGEST_KEY}"):
        parse_reduced(edited, "r.yaml")


def test_a_document_without_its_digest_is_refused(aileron_text):
    text, _ = aileron_text
    bare = "\n".join(line for line in text.splitlines() if not line.startswith(DIGEST_KEY)) + "\n"
    with pytest.raises(UsageError, match=rf"^r\.yaml: has no {DIGEST_KEY}.*reduce the spec again"):
        parse_reduced(bare, "r.yaml")


@pytest.mark.parametrize(
    "old, new, where, says",
    [
        # the issue's three: a negative duration, a NaN, an edited q_plus (beyond the totals' tolerance)
        ("    duration: 4484.9", "    duration: -4484.9", "profiles.0.provenance.duration", "must not be negative"),
        ("    q_plus: 8471720000.0", "    q_plus: .nan", "profiles.0.fatigue.q_plus", "finite"),
        ("    q_plus: 169434000000000.0", "    q_plus: 969434000000000.0", "mission.fatigue.q_plus", "distribution"),
        ("    q_plus: 8471720000.0", "    q_plus: .inf", "profiles.0.fatigue.q_plus", "finite"),
        ("    q_plus: 8471720000.0", "    q_plus: -8471720000.0", "profiles.0.fatigue.q_plus", "must not be negative"),
        ("    q_plus: 8471720000.0", "    q_plus: true", "profiles.0.fatigue.q_plus", "must be a valid number"),
        ("    q_plus: 8471720000.0", "    q_plus: '8471720000.0'", "profiles.0.fatigue.q_plus", "valid number"),
        ("  life_count: 20000", "  life_count: 30000", "mission.life_count", "sum of the profiles' counts"),
        ("  life_count: 20000", "  life_count: 2.0e+4", "mission.life_count", "valid integer"),
    ],
)
def test_every_number_is_checked_at_its_line_even_with_its_digest_made_again(aileron_text, old, new, where, says):
    text, _ = aileron_text
    assert old in text
    path = tuple(int(p) if p.isdigit() else p for p in where.split("."))
    value = yaml.safe_load(new.split(": ", 1)[1])

    def edit(data):
        node = data
        for p in path[:-1]:
            node = node[p]
        node[path[-1]] = value

    try:
        forged = _resigned(text, edit)
    except ValueError:  # a NaN or an infinity: canonical JSON has none, so no digest can be made of it
        forged = text.replace(old, new, 1)
    key = path[-1]
    line, column = _line(forged, f"  {key}: ", after=None if path[0] == "profiles" else "mission:")
    with pytest.raises(UsageError) as refused:
        parse_reduced(forged, "r.yaml")
    message = str(refused.value)
    assert message.startswith(f"r.yaml:{line}:{column}: {where}: "), message
    assert says in message and "\n" not in message


@pytest.mark.parametrize(
    "edit, where, says",
    [
        (
            lambda d: d["mission"]["extremes"]["max_force"].update(value=1.0),
            "mission.extremes.max_force.value",
            "largest of the profiles'",
        ),
        (
            lambda d: d["mission"]["extremes"].update(stroke_used=1.0),
            "mission.extremes.stroke_used",
            "stroke_max - stroke_min",
        ),
        (
            lambda d: d["mission"]["equivalent_sine"]["proof"].update(ratio=2.0),
            "mission.equivalent_sine.proof.ratio",
            "obtained / target",
        ),
        (
            lambda d: d["mission"]["equivalent_step"].update(share_of_max=0.9),
            "mission.equivalent_step.share_of_max",
            "load / mission.extremes.max_force",
        ),
        (lambda d: d["profiles"][0]["provenance"].update(step=0.0), "profiles.0.provenance.step", "above 0"),
        (lambda d: d["profiles"][0]["provenance"].update(count=True), "profiles.0.provenance.count", "valid integer"),
        (lambda d: d["mission"]["distribution"]["edges"].reverse(), "mission.distribution.edges", "must increase"),
    ],
)
def test_totals_that_must_agree(aileron_text, edit, where, says):
    text, _ = aileron_text
    with pytest.raises(UsageError, match=r"^r\.yaml:\d+:\d+: " + where.replace(".", r"\.") + ": .*" + says):
        parse_reduced(_resigned(text, edit), "r.yaml")


@pytest.mark.parametrize(
    "text, says",
    [
        ("emaspec_reduced: true\n", "not a reduced document"),
        ("emaspec_reduced: 1.0\n", "not a reduced document"),
        ("[1, 2]\n", "not a reduced document"),
        ("emaspec_reduced: 1\nmission: {a: [\n", "r.yaml:3:1: YAML syntax error"),
        ("emaspec_reduced: 1\nx: !!python/object:os.system ls\n", "r.yaml:2:4:"),
        ("", "not a reduced document"),
        ("  \n", "the file is empty"),
    ],
)
def test_a_file_that_is_no_reduced_document(text, says):
    with pytest.raises(UsageError, match=says.replace(".", r"\.")):
        parse_reduced(text, "r.yaml")


@pytest.mark.parametrize(
    "old, new, says",
    [
        ("    duration: 4484.9", "    duration: -4484.9", "provenance.duration: must not be negative"),
        ("    q_plus: 8471720000.0", "    q_plus: 8471720001.0", "its content does not match its content_sha256"),
        ("    q_plus: 8471720000.0", "    q_plus: .nan", "profiles.0.fatigue.q_plus: must be a finite number"),
    ],
)
def test_render_refuses_an_edited_document_in_one_line_and_writes_nothing(cli, aileron_text, tmp_path, old, new, says):
    text, _ = aileron_text
    reduced = tmp_path / "r.yaml"
    reduced.write_text(text.replace(old, new, 1))
    folder = tmp_path / "out"
    folder.mkdir()
    run = cli("render", str(SPECS / "aileron.yaml"), "--reduced", str(reduced), "-o", str(folder / "a.json"))
    assert run.code == 2
    assert "Traceback" not in run.out + run.err
    (line,) = run.err.strip().splitlines()
    assert line.startswith(f"emaspec: {reduced}:") and says in line
    assert list(folder.iterdir()) == []
