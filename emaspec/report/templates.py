"""The jinja2 environment the documents are rendered in: a loader that stays in its folders and
a sandbox with a budget.

A ``--template-dir`` comes from whoever wrote the pull request, and ``render`` runs in CI with
the CI's environment (its secrets) in reach: a template is hostile input. So:

- every template name is resolved through its symlinks (os.path.realpath) and refused unless
  the real file lies inside the real folder it was found in: ``env -> /proc/self/environ``
  or a symlinked subfolder cannot bring a file from elsewhere into the document; a file that
  is not a regular file (a FIFO, a device) and one larger than MAX_TEMPLATE_BYTES are refused;
- jinja2's sandbox already keeps Python's internals out of reach; on top of it every loop
  item, every call and every number a ``range`` yields spends one step of MAX_STEPS (a macro
  call MACRO_STEPS), so nested loops or a macro calling itself twice cannot run for hours; a template
  that includes, extends or calls itself without end is stopped by Python's recursion limit;
- a value is bounded to MAX_VALUE characters or items before it is made where its size can
  be told in advance (``'x' * 10**9``, ``**``, a format width, a padding width, a join, a
  ``~``), and after it is made everywhere else (every call's and filter's result); the
  document as a whole is bounded to MAX_OUTPUT characters while it is generated.

Each refusal is TemplateRefused (a jinja2 SecurityError): the caller turns it into a one-line
UsageError naming the template, and nothing is written.
"""

from __future__ import annotations

import os
import re
import stat
from pathlib import Path

import jinja2
from jinja2 import nodes
from jinja2.compiler import CodeGenerator
from jinja2.loaders import split_template_path
from jinja2.runtime import LoopContext, Macro
from jinja2.sandbox import ImmutableSandboxedEnvironment, SecurityError

MAX_TEMPLATE_BYTES = 1 << 20  # a template file (the shipped ones are about 4 kB)
MAX_STEPS = 250_000  # loop items, calls and range numbers of one render (the shipped templates: about 1 600)
MACRO_STEPS = 10  # a macro call runs a whole body: it spends this many
MAX_VALUE = 16 << 20  # characters (or items) of one value a template makes
MAX_OUTPUT = 64 << 20  # characters of one document (the HTML carries its figures inline: about 1 MB)


class TemplateRefused(SecurityError):
    """A template, or what it tried to do, is outside what the renderer allows."""


class FolderLoader(jinja2.BaseLoader):
    """Templates by name from ``folders`` (the first that has the name wins), never from outside them.

    Each folder is taken by its real path; a name's file must resolve inside the folder it was
    found in, be a regular file and be at most MAX_TEMPLATE_BYTES long.
    """

    def __init__(self, folders: list[str]):
        self.folders = [os.path.realpath(f) for f in folders]

    def get_source(self, environment, template):
        if not isinstance(template, str) or "\0" in template:
            raise TemplateRefused(f"{template!r} is not a template name")
        pieces = split_template_path(template)  # refuses ".." (TemplateNotFound)
        for folder in self.folders:
            candidate = os.path.join(folder, *pieces)
            if not os.path.lexists(candidate):
                continue
            real = os.path.realpath(candidate)
            if os.path.commonpath([real, folder]) != folder:
                raise TemplateRefused(f"{template} resolves to {real}, outside the template folder {folder}")
            return self._read(template, real)
        raise jinja2.TemplateNotFound(template)

    @staticmethod
    def _read(template: str, real: str):
        try:
            # O_NONBLOCK: a FIFO put in place of the file is refused below instead of blocking here
            fd = os.open(real, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOFOLLOW", 0))
        except OSError as exc:
            raise TemplateRefused(f"{template}: cannot be read ({exc.strerror})") from None
        with os.fdopen(fd, "rb") as f:
            st = os.fstat(f.fileno())
            if not stat.S_ISREG(st.st_mode):
                raise TemplateRefused(f"{template} is not a regular file ({real})")
            data = f.read(MAX_TEMPLATE_BYTES + 1)
        if len(data) > MAX_TEMPLATE_BYTES:
            raise TemplateRefused(f"{template} is larger than {MAX_TEMPLATE_BYTES} bytes")
        try:
            source = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise TemplateRefused(f"{template} is not UTF-8 text (byte {exc.start + 1})") from None
        mtime = st.st_mtime_ns
        return source, real, lambda: _mtime(real) == mtime


def _mtime(path: str):
    try:
        return os.stat(path).st_mtime_ns
    except OSError:
        return None


class _Generator(CodeGenerator):
    """jinja2's code generator, every ``for`` loop's items counted as steps and a ``~``
    concatenation's size checked before it is joined (here rather than as a pass over the
    tree: a render compiles its templates afresh, and a second pass costs a tenth of it)."""

    def visit_For(self, node, frame):
        node.iter = nodes.Call(nodes.EnvironmentAttribute("bounded_iter"), [node.iter], [], None, None)
        super().visit_For(node, frame)

    def visit_Concat(self, node, frame):
        if frame.eval_ctx.volatile:
            join = "(markup_join if context.eval_ctx.volatile else str_join)"
        else:
            join = "markup_join" if frame.eval_ctx.autoescape else "str_join"
        self.write(f"environment.bounded_join({join}, (")
        for arg in node.nodes:
            self.visit(arg, frame)
            self.write(", ")
        self.write("))")


# the widths of a printf-style (%10s, %.*f) or str.format ({:>10}) conversion
_PERCENT_WIDTH = re.compile(r"%[-+ #0]*(\d+|\*)?(?:\.(\d+|\*))?")
_FORMAT_WIDTH = re.compile(r"\{[^{}]*:[^{}\d]*(\d+)(?:\.(\d+))?")
_PADDING = {"ljust", "rjust", "center", "zfill", "expandtabs"}  # str methods whose int is a width
_WIDTH_FILTERS = {"center", "wordwrap", "truncate", "batch", "slice"}


class BoundedEnvironment(ImmutableSandboxedEnvironment):
    """jinja2's immutable sandbox with a step budget and bounded values (see the module docstring)."""

    code_generator_class = _Generator
    intercepted_binops = frozenset({"*", "**", "%"})

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.steps = 0
        self.globals["range"] = self.bounded_range
        del self.globals["lipsum"]  # lipsum(10**7): gigabytes of filler no document needs

    def concat(self, parts):
        """What a macro, a ``{% set %}`` block or a ``{% filter %}`` block printed, joined: bounded."""
        parts = parts if isinstance(parts, list) else list(parts)
        try:
            size = sum(map(len, parts))  # a buffer holds strings (the fast path)
        except TypeError:
            size = _joined_length(parts)
        if size > MAX_VALUE:
            raise TemplateRefused(f"a macro or block prints more than {MAX_VALUE} characters")
        return "".join(parts)

    # ---- the budget -------------------------------------------------------------------------
    def spend(self, n: int = 1) -> None:
        self.steps += n
        if self.steps > MAX_STEPS:
            raise TemplateRefused(f"more than {MAX_STEPS} steps (loop items, calls, range numbers)")

    def bounded_range(self, *args):
        rng = range(*args)
        self.spend(len(rng))
        return rng

    def bounded_iter(self, iterable):
        """``iterable``, its items spent: all at once where its length is known (a list, a
        range: the loop runs on it unchanged), else one by one as they come (a generator)."""
        if isinstance(iterable, (list, tuple, dict, str, range, set, frozenset)):
            self.spend(len(iterable))
            return iterable
        return self._counted(iterable)

    def _counted(self, iterable):
        for item in iterable:
            self.spend()
            yield item

    # ---- the sizes --------------------------------------------------------------------------
    @staticmethod
    def check_size(value, what: str):
        if isinstance(value, (str, bytes, list, tuple, dict, set)) and len(value) > MAX_VALUE:
            raise TemplateRefused(f"{what} makes a value of {len(value)} characters or items (limit {MAX_VALUE})")
        return value

    @staticmethod
    def _refuse_width(n, what: str):
        if isinstance(n, int) and not isinstance(n, bool) and n > MAX_VALUE:
            raise TemplateRefused(f"{what} with a width or count of {n} (limit {MAX_VALUE})")

    def _check_format(self, fmt: str, args, what: str):
        for m in _PERCENT_WIDTH.finditer(fmt) if "%" in what else _FORMAT_WIDTH.finditer(fmt):
            for group in m.groups():
                if group and group != "*":
                    self._refuse_width(int(group), what)
        for arg in args if isinstance(args, (tuple, list)) else (args,):
            self._refuse_width(arg, what)

    def bounded_join(self, join, parts):
        self.check_size(parts, "a ~ concatenation")
        if _joined_length(parts) > MAX_VALUE:
            raise TemplateRefused(f"a ~ concatenation longer than {MAX_VALUE} characters")
        return self.check_size(join(parts), "a ~ concatenation")

    def call_binop(self, context, operator, left, right):
        if operator == "*":
            for seq, n in ((left, right), (right, left)):
                if isinstance(seq, (str, bytes, list, tuple)) and isinstance(n, int) and len(seq) * n > MAX_VALUE:
                    raise TemplateRefused(f"'*' would make a value of {len(seq) * n} characters or items")
        elif operator == "**":
            if isinstance(left, int) and isinstance(right, int) and abs(left) > 1 and right > 0:
                if right * abs(left).bit_length() > 1 << 16:
                    raise TemplateRefused(f"'**' would make an integer of about {right * abs(left).bit_length()} bits")
        elif operator == "%" and isinstance(left, str):
            self._check_format(left, right, "'%' formatting")
        return self.check_size(super().call_binop(context, operator, left, right), f"'{operator}'")

    def call(__self, __context, __obj, *args, **kwargs):  # jinja2 names it __self: a keyword may be "self"
        if getattr(__obj, "__func__", None) is BoundedEnvironment.bounded_iter:  # every for loop: straight on
            return __obj(*args)
        if type(__obj) is Macro:  # the shipped templates' calls: the fast path
            __self.spend(MACRO_STEPS)
            return __self.check_size(super().call(__context, __obj, *args, **kwargs), "a macro")
        __self.spend()
        if isinstance(__obj, LoopContext) and args:  # loop(children) in a recursive loop: its items count too
            args = (__self.bounded_iter(args[0]), *args[1:])
        bound = getattr(__obj, "__wrapped__", __obj)  # the sandbox hands str.format out wrapped
        owner = getattr(bound, "__self__", None)
        name = getattr(bound, "__name__", "")
        if isinstance(owner, (str, bytes)):
            if name in _PADDING:
                for arg in (*args, *kwargs.values()):
                    __self._refuse_width(arg, f"str.{name}")
            elif name == "join" and args and isinstance(args[0], (list, tuple, str)):
                if _joined_length(args[0], owner) > MAX_VALUE:
                    raise TemplateRefused(f"str.join longer than {MAX_VALUE} characters")
            elif name == "replace" and len(args) >= 2 and isinstance(args[0], str) and isinstance(args[1], str):
                if (owner.count(args[0]) if args[0] else len(owner) + 1) * len(args[1]) > MAX_VALUE:
                    raise TemplateRefused(f"str.replace longer than {MAX_VALUE} characters")
        if name in ("format", "format_map") and isinstance(owner, str):
            values = [*args, *kwargs.values()]
            values += [v for a in args if isinstance(a, dict) for v in a.values()]  # format_map's
            __self._check_format(owner, values, "str.format")
        return __self.check_size(super().call(__context, __obj, *args, **kwargs), f"calling {name or __obj!r}")

    def bound_filters(self) -> None:
        """Every filter's result checked for size, and the widths of the widening ones before."""
        for fname, func in list(self.filters.items()):
            self.filters[fname] = _bounded_filter(self, fname, func)


def _bounded_filter(env: BoundedEnvironment, fname: str, func):
    skip = 1 if getattr(func, "jinja_pass_arg", None) is not None else 0  # the context jinja2 passes first

    def bounded(*args, **kwargs):
        env.spend()
        value, rest = (args[skip], args[skip + 1 :]) if len(args) > skip else (None, ())
        if fname in _WIDTH_FILTERS:
            for arg in (*rest, *kwargs.values()):
                env._refuse_width(arg, f"the {fname} filter")
        elif fname == "format" and isinstance(value, str):
            env._check_format(value, (*rest, *kwargs.values()), "the format filter (%)")
        elif fname in ("join", "sum") and isinstance(value, (list, tuple, str)):
            sep = str(rest[0]) if fname == "join" and rest else str(kwargs.get("d", ""))
            if _joined_length(value, sep) > MAX_VALUE:
                raise TemplateRefused(f"the {fname} filter would make more than {MAX_VALUE} characters or items")
        elif fname == "indent" and isinstance(value, str):
            width = rest[0] if rest else kwargs.get("width", 4)
            width = len(width) if isinstance(width, str) else width if isinstance(width, int) else 0
            if width * (value.count("\n") + 1) > MAX_VALUE:
                raise TemplateRefused(f"the indent filter would make more than {MAX_VALUE} characters")
        elif fname == "replace" and isinstance(value, str) and len(rest) >= 2:
            old, new = str(rest[0]), str(rest[1])
            if (value.count(old) if old else len(value) + 1) * len(new) > MAX_VALUE:
                raise TemplateRefused(f"the replace filter longer than {MAX_VALUE} characters")
        return env.check_size(func(*args, **kwargs), f"the {fname} filter")

    bounded.__name__ = getattr(func, "__name__", fname)
    bounded.__dict__.update(getattr(func, "__dict__", {}))  # keeps jinja2's pass_context/eval_context mark
    return bounded


def _joined_length(parts, sep: str = "") -> int:
    """The length of ``parts`` joined (strings and sequences alike, as ``join`` and ``sum`` make them)."""
    sizes = [len(p) if isinstance(p, (str, list, tuple)) else 1 for p in parts]
    return sum(sizes) + len(sep) * max(len(sizes) - 1, 0)


def generate_bounded(template, **context) -> str:
    """The template rendered, refused as soon as the text passes MAX_OUTPUT characters."""
    out, size = [], 0
    for chunk in template.generate(**context):
        size += len(chunk)
        if size > MAX_OUTPUT:
            raise TemplateRefused(f"the document passes {MAX_OUTPUT} characters")
        out.append(chunk)
    return "".join(out)


def template_line(exc: BaseException, folders: list[str]) -> str | None:
    """``file:line`` of the innermost template frame in ``exc``'s traceback (jinja2 maps its
    frames back to the template's file and line), or None."""
    import traceback

    found = None
    real = [os.path.realpath(f) for f in folders]
    for frame, lineno in traceback.walk_tb(exc.__traceback__):
        name = frame.f_code.co_filename
        if name.endswith(".j2") or any(name.startswith(f + os.sep) for f in real):
            found = f"{Path(name).name}:{lineno}"
    return found
