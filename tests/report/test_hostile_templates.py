"""A ``--template-dir`` is hostile input (issue 19, item 3): it may not read a file outside its
folder, nor run or grow without bound; each refusal is a one-line UsageError naming the
template and what was refused (exit 2), and nothing is written."""

from __future__ import annotations

import os

import pytest

from emaspec.errors import UsageError
from emaspec.render import build
from emaspec.report import render, templates
from tests.conftest import SPECS


@pytest.fixture(scope="module")
def tvc_doc():
    report, doc = build(SPECS / "tvc.yaml", figures=False)  # the templates, not the figures, are tested
    assert doc is not None, report.findings
    return doc


def _refused(doc, folder, *words: str) -> str:
    with pytest.raises(UsageError) as err:
        render.markdown(doc, "tvc", folder)
    message = str(err.value)
    assert "\n" not in message and message.startswith("template document.md.j2"), message
    for word in words:
        assert word in message, message
    return message


def _folder(tmp_path, text: str):
    folder = tmp_path / "tpl"
    folder.mkdir(exist_ok=True)
    (folder / "document.md.j2").write_text(text)
    return folder


# ---- files outside the folder ---------------------------------------------------------------


def test_a_symlink_to_the_environment_is_refused(tvc_doc, tmp_path, monkeypatch):
    # the reproducer: env -> /proc/self/environ put the CI's secrets into the document, exit 0
    monkeypatch.setenv("EMASPEC_TEST_SECRET", "hunter2")
    folder = _folder(tmp_path, "{% include 'env' %}")
    os.symlink("/proc/self/environ", folder / "env")
    message = _refused(tvc_doc, folder, "env", "outside the template folder")
    assert "hunter2" not in message
    # "ignore missing" and a list of names do not turn the refusal into a silent skip
    for text in ("{% include 'env' ignore missing %}", "{% include ['env', 'other'] %}", "{% import 'env' as e %}"):
        (folder / "document.md.j2").write_text(text)
        assert "hunter2" not in _refused(tvc_doc, folder, "outside the template folder")


def test_a_symlinked_subfolder_and_a_symlinked_template_are_refused(tvc_doc, tmp_path):
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "secret.txt").write_text("the secret")
    folder = _folder(tmp_path, "{% include 'sub/secret.txt' %}")
    os.symlink(outside, folder / "sub")
    _refused(tvc_doc, folder, "sub/secret.txt", "outside the template folder")
    # the document template itself a symlink out of the folder: refused before it is read
    (folder / "document.md.j2").unlink()
    os.symlink(outside / "secret.txt", folder / "document.md.j2")
    _refused(tvc_doc, folder, "outside the template folder")


def test_parent_and_absolute_names_never_leave_the_folder(tvc_doc, tmp_path):
    (tmp_path / "secret.txt").write_text("the secret")
    folder = _folder(tmp_path, "{% include '../secret.txt' %}")
    message = _refused(tvc_doc, folder)
    assert "the secret" not in message
    # an absolute name is a name inside the folders ("etc/passwd"): not found, never /etc/passwd
    _folder(tmp_path, "{% include '/etc/passwd' %}")
    message = _refused(tvc_doc, folder, "etc/passwd")
    assert "root:" not in message


def test_a_symlink_inside_the_folder_is_followed(tvc_doc, tmp_path):
    folder = _folder(tmp_path, "{% include 'alias.j2' %}")
    (folder / "part.j2").write_text("part {{ doc.actuator_id }}")
    os.symlink("part.j2", folder / "alias.j2")
    assert render.markdown(tvc_doc, "tvc", folder)[0] == "part TVC-01"


def test_a_fifo_and_a_huge_template_are_refused(tvc_doc, tmp_path):
    folder = _folder(tmp_path, "{% include 'pipe' %}")
    os.mkfifo(folder / "pipe")  # reading it would block for ever: refused without opening it for long
    _refused(tvc_doc, folder, "pipe", "not a regular file")
    (folder / "big.j2").write_text("x" * (templates.MAX_TEMPLATE_BYTES + 1))
    _folder(tmp_path, "{% include 'big.j2' %}")
    _refused(tvc_doc, folder, "big.j2", f"larger than {templates.MAX_TEMPLATE_BYTES} bytes")
    (folder / "latin1.j2").write_bytes(b"caf\xe9")
    _folder(tmp_path, "{% include 'latin1.j2' %}")
    _refused(tvc_doc, folder, "latin1.j2", "not UTF-8")


# ---- work without end -----------------------------------------------------------------------


@pytest.mark.parametrize(
    "text",
    [
        "{% include 'document.md.j2' %}",  # includes itself
        "{% extends 'document.md.j2' %}",  # extends itself
        "{% macro f() %}{{ f() }}{% endmacro %}{{ f() }}",  # a macro calling itself
    ],
    ids=["include", "extends", "macro"],
)
def test_a_template_that_recurses_is_stopped(tvc_doc, tmp_path, text):
    _refused(tvc_doc, _folder(tmp_path, text), "refused", "itself")


@pytest.mark.parametrize(
    "text",
    [
        "{% for i in range(100000) %}{% for j in range(100000) %}{% endfor %}{% endfor %}",
        "{% set s = 'x' * 100000 %}{% for a in s %}{% for b in s %}{% endfor %}{% endfor %}",
        # a macro calling itself twice: 2^40 calls, no loop
        "{% macro f(n) %}{% if n %}{{ f(n - 1) }}{{ f(n - 1) }}{% endif %}{% endmacro %}{{ f(40) }}",
        "{% for x in [1] recursive %}{{ loop(range(100000)) }}{% endfor %}",
        # 10^10 items two levels deep: each level's items counted, not only the calls
        "{% for x in [2] recursive %}{% if x %}{{ loop([x - 1] * 100000) }}{% endif %}{% endfor %}",
        "{{ [1] | batch(3) | list }}{% for x in range(99999) %}{{ 'ab'.upper() }}{{ range(99) | list }}{% endfor %}",
    ],
    ids=["nested-range", "nested-strings", "macro-twice", "recursive-range", "recursive-items", "calls"],
)
def test_work_without_end_spends_the_step_budget(tvc_doc, tmp_path, text):
    _refused(tvc_doc, _folder(tmp_path, text), f"more than {templates.MAX_STEPS} steps")


# ---- values without bound -------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "what"),
    [
        ("{{ 'x' * 10**9 }}", "'*'"),
        ("{{ 10**9 * 'x' }}", "'*'"),
        ("{{ [1, 2] * 10**9 }}", "'*'"),
        ("{{ 10 ** 1000000 }}", "'**'"),  # jinja2's ** binds left: not 10 ** 10 ** 6
        ("{{ '%1000000000d' % 1 }}", "'%' formatting"),
        ("{{ '%*d' % (1000000000, 1) }}", "'%' formatting"),
        ("{{ '%1000000000d' | format(1) }}", "format filter"),
        ("{{ '{:>1000000000}'.format(1) }}", "str.format"),
        ("{{ 'x'.ljust(1000000000) }}", "str.ljust"),
        ("{{ 'x'.zfill(1000000000) }}", "str.zfill"),
        ("{{ 'x'.encode().ljust(1000000000) }}", "str.ljust"),
        ("{{ 'x' | center(1000000000) }}", "center filter"),
        ("{{ 'x' | indent(1000000000, true) }}", "indent filter"),
        ("{{ [1] | batch(1000000000, 0) | list }}", "batch filter"),
        ("{% set s = 'x' * 10000000 %}{{ s ~ s ~ s }}", "~ concatenation"),
        ("{% set s = 'x' * 10000000 %}{{ [s, s, s] | join }}", "join filter"),
        ("{% set s = 'x' * 10000000 %}{{ ''.join([s, s, s]) }}", "str.join"),
        ("{% set s = 'x' * 10000000 %}{{ s | replace('x', 'yy') }}", "replace filter"),
        ("{% set s = 'x' * 10000000 %}{{ s.replace('x', 'yy') }}", "str.replace"),
        ("{% set s = 'x' * 10000000 %}{{ (s + s) | upper }}", "upper filter"),
        ("{% set s = 'x' * 10000000 %}{% for i in range(10) %}{{ s }}{% endfor %}", "the document passes"),
        ("{{ '{a:{b}}'.format_map({'a': 1, 'b': 1000000000}) }}", "str.format"),
        ("{% set s = 'y' * 10000000 %}{{ s.join('abc') }}", "str.join"),
        ("{% set s = 'y' * 10000000 %}{{ 'abc' | join(s) }}", "join filter"),
        ("{% set s = [1] * 10000000 %}{{ [s, s] | sum(start=[]) | length }}", "sum filter"),
        ("{% set s = 'x' * 10000000 %}{{ ('a\n' * 100) | indent(s) }}", "indent filter"),
        ("{{ ('a\n' * 100000) | indent(1000) }}", "indent filter"),
        # what a macro or a {% set %} block prints is joined at once: bounded before the join
        ("{% set s = 'x' * 10000000 %}{% macro m() %}{{ s }}{{ s }}{% endmacro %}{{ m() | length }}", "macro or block"),
        ("{% set s = 'x' * 10000000 %}{% set t %}{{ s }}{{ s }}{% endset %}{{ t | length }}", "macro or block"),
    ],
)
def test_a_value_too_big_is_refused_before_it_is_made(tvc_doc, tmp_path, text, what):
    _refused(tvc_doc, _folder(tmp_path, text), "refused", what)


def test_a_templates_own_error_is_located_not_a_traceback(tvc_doc, tmp_path):
    _refused(tvc_doc, _folder(tmp_path, "line one\n{{ 1 / 0 }}"), "document.md.j2:2", "ZeroDivisionError")
    # lipsum (megabytes of filler on request) is not there at all; odd names are refused, not a traceback
    _refused(tvc_doc, _folder(tmp_path, "{{ lipsum(10000000) }}"), "lipsum", "undefined")
    _refused(tvc_doc, _folder(tmp_path, "{% include 'a\\x00b' %}"), "not a template name")
    _refused(tvc_doc, _folder(tmp_path, "{% include [42] %}"), "not a template name")
    _refused(tvc_doc, _folder(tmp_path, "{% include 42 %}"), "document.md.j2:1", "TypeError")


def test_ordinary_template_work_stays_allowed(tvc_doc, tmp_path):
    # (the padded values by their length: Markdown's escaping folds their spaces)
    text = (
        "{% for r in doc.requirements() %}{{ loop.index }}{% endfor %}|{{ ('%5.1f' % 3.14159) | length }}"
        "|{{ '{:>4}'.format(7) | length }}|{{ 'ab' * 3 }}|{{ 2 ** 10 }}|{{ 'x' | center(5) | length }}"
        "|{{ ['a', 'b'] | join('-') }}|{{ 'aa' | replace('a', 'b') }}|{{ 'a' ~ 'b' }}"
    )
    out = render.markdown(tvc_doc, "tvc", _folder(tmp_path, text))[0]
    n = len(tvc_doc.requirements())
    assert out == "".join(str(i) for i in range(1, n + 1)) + "|5|4|ababab|1024|5|a-b|bb|ab"


# ---- end to end: exit 2, one line, nothing written -------------------------------------------


def test_render_refuses_exit_2_and_writes_nothing(cli, tmp_path):
    folder = _folder(tmp_path, "{% include 'env' %}")
    os.symlink("/proc/self/environ", folder / "env")
    out = tmp_path / "out"
    out.mkdir()
    run = cli("render", str(SPECS / "tvc.yaml"), "-o", str(out / "tvc.md"), "--template-dir", str(folder))
    assert run.code == 2, run.out + run.err
    assert "outside the template folder" in run.err and len(run.err.strip().splitlines()) == 1
    assert "PATH=" not in run.out + run.err
    assert list(out.iterdir()) == []
