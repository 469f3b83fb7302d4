"""The figure spec (``figures.yaml``): loading with line numbers, and validation.

Loading uses ``yaml.SafeLoader`` semantics (nothing is evaluated as code) with three changes:
duplicate keys are errors, every mapping and sequence remembers the line of each entry, and
``1e3`` (YAML 1.1 wants ``1.0e+3``) reads as a number.  Every error is a :class:`SpecError`
that names the file, the line and the key path.

This module imports neither numpy nor matplotlib, so ``glidecli list`` stays instant.
"""
from __future__ import annotations

import math
import os
import re
import stat
from dataclasses import dataclass, field
from importlib import resources

import yaml

from . import FIRST_FIGURE, LAST_FIGURE, REPORT_FIGURES

DEFAULT_SPEC_NAME = "figures.yaml"
FIGURE_KEYS = ("caption", "section", "equations", "family", "grid", "params", "plot",
               "validation", "notes")
PLOT_KEYS = ("xlabel", "ylabel", "y2label", "xscale", "yscale", "y2scale", "xlim", "ylim",
             "y2lim", "legend_title", "legend_loc", "invert_x", "note")
CONSTANT_KEYS = {"g_ft_s2": "acceleration of gravity (ft/s^2)",
                 "lambda_ft": "scale height of the exponential atmosphere (ft)"}
MAX_GRID_POINTS = 20_000   # points of one curve (a figure: at most 50 curves, 1e6 rows)
MAX_FAMILY = 50            # values of a family (curves of one figure)
MAX_SPEC_CHARS = 10_000_000
MAX_MESSAGE_CHARS = 300       # the message of a SpecError, once escaped
MAX_KEY_CHARS = 120           # a key path in a SpecError
MAX_INT_CHARS = 4300          # an integer literal (Python's int-string limit): "number too large"
MAX_CAPTION_CHARS = 400       # the title is wrapped at 80 characters a line
MAX_LIMIT = 1e12              # |axis limit|
LOG_SCALED = (("xscale", "xlim"), ("yscale", "ylim"), ("y2scale", "y2lim"))

# C0, DEL and C1 controls, and the Unicode line separators and bidirectional overrides (a
# message is one line, and must not reorder or repaint the terminal).
_CONTROL = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029\u202a-\u202e\u2066-\u2069]")


def _escape_one(match):
    code = ord(match.group())
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


def escape_control(text):
    """``text`` safe for a terminal, on one line: every C0/C1 control character and DEL
    (``\\t`` and ``\\n`` too) becomes ``\\xNN``; U+2028/U+2029 and the bidirectional
    overrides become ``\\uNNNN``.  Everything else (accents, Greek, ``\\``) is kept."""
    return _CONTROL.sub(_escape_one, str(text))


def _cap(text, limit):
    return text if len(text) <= limit else text[:limit - 3] + "..."


class SpecError(Exception):
    """An invalid spec: ``file:line: key.path: message``, on one line, control characters
    escaped (:func:`escape_control`), key and message capped in length."""

    def __init__(self, message, file=None, line=None, key=None):
        self.message, self.file, self.line, self.key = _cap(str(message), 4000), file, line, key
        super().__init__(self.message)

    def __str__(self):
        where = escape_control(self.file if self.file is not None else "<spec>")
        if self.line is not None:
            where += f":{self.line}"
        key = f" {_cap(escape_control(self.key), MAX_KEY_CHARS)}:" if self.key else ""
        return f"{where}:{key} {_cap(escape_control(self.message), MAX_MESSAGE_CHARS)}"


# --------------------------------------------------------------------------- describing values
_KINDS = {bool: "boolean", int: "integer", float: "number", str: "text", type(None): "null"}
_REPR_BUDGET = 80


class _Full(Exception):
    pass


def _int_text(value):
    """An int as text, without Python's int-string limit (ValueError) or a slow conversion."""
    bits = abs(value).bit_length()
    if bits > 200:
        return f"<{'-' if value < 0 else ''}integer of {bits} bits>"
    return repr(value)


def short_repr(value, budget=_REPR_BUDGET):
    """``repr(value)`` cut at about ``budget`` characters, built by a walk that stops when the
    budget is spent: never the whole repr (a YAML alias bomb has billions of leaves), never
    Python's int-to-text conversion of a huge integer."""
    parts, left = [], [budget]

    def emit(text):
        if len(text) >= left[0]:
            parts.append(text[:left[0]])
            raise _Full
        parts.append(text)
        left[0] -= len(text)

    def walk(v):
        if v is None or isinstance(v, (bool, float)):
            emit(repr(v))
        elif isinstance(v, int):
            emit(_int_text(v))
        elif isinstance(v, (str, bytes)):
            emit(repr(v[:budget + 1]))
        elif isinstance(v, dict):
            emit("{")
            for i, (k, item) in enumerate(v.items()):
                emit(", " if i else "")
                walk(k)
                emit(": ")
                walk(item)
            emit("}")
        elif isinstance(v, (list, tuple, set, frozenset)):
            opening, closing = "[]" if isinstance(v, list) else "()" if isinstance(
                v, tuple) else "{}"
            emit(opening)
            for i, item in enumerate(v):
                emit(", " if i else "")
                walk(item)
            emit(closing)
        elif type(v).__module__ == "datetime":
            emit(str(v))
        else:
            emit(f"<{type(v).__name__}>")

    try:
        walk(value)
    except _Full:
        return "".join(parts) + "..."
    return "".join(parts)


def describe(value):
    """A short description of a spec value for an error message: its kind, its size, and a
    repr capped at about 80 characters (:func:`short_repr`), e.g. ``list of 9 items [[...``."""
    kind = _KINDS.get(type(value))
    if kind is None:
        if isinstance(value, dict):
            kind = "mapping"
        elif isinstance(value, (list, tuple)):
            kind = "list"
        else:
            kind = type(value).__name__
    if isinstance(value, (dict, list, tuple, set, frozenset)):
        n = len(value)
        kind += f" of {n} {'key' if isinstance(value, dict) else 'item'}{'' if n == 1 else 's'}"
    elif isinstance(value, str) and len(value) > _REPR_BUDGET:
        kind += f" of {len(value):,} characters"
    return f"{kind} {short_repr(value)}"


def key_text(key):
    """A mapping key as it appears in a key path (``figures.5.grid``), capped in length."""
    if isinstance(key, str):
        return _cap(key, MAX_KEY_CHARS)
    if isinstance(key, int) and not isinstance(key, bool):
        return _int_text(key)
    return short_repr(key, 40)


# --------------------------------------------------------------------------- YAML with lines
class LineDict(dict):
    """A mapping that remembers the (1-based) line of each key and of itself."""
    line: int = 0
    lines: dict


class LineList(list):
    """A sequence that remembers the line of each item and of itself."""
    line: int = 0
    lines: list


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):   # libyaml parser when present
    pass


# YAML 1.1 floats need a dot and a signed exponent; accept 1e3, 2E-5, .5, 5. as well.
_Loader.yaml_implicit_resolvers = {k: list(v)
                                   for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}
_FLOAT_RE = re.compile(r"""^[-+]?(?:(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                        |[0-9][0-9_]*[eE][-+]?[0-9]+
                        |\.(?:inf|Inf|INF)|[-+]\.(?:inf|Inf|INF)
                        |\.(?:nan|NaN|NAN))$""", re.X)
_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_RE, list("-+0123456789."))


def _path_text(path):
    """``["figures", 5, "[0]"]`` -> ``figures.5[0]`` (the key path of a node being built)."""
    out = ""
    for token in path:
        if isinstance(token, str) and token.startswith("[") and token.endswith("]") \
                and token[1:-1].isdigit():
            out += token
        else:
            out += ("." if out else "") + key_text(token)
    return out


def _stack(loader):
    """The key path of the node the loader is building (keys, and ``[i]`` for items)."""
    if not hasattr(loader, "_glide_path"):
        loader._glide_path = []
    return loader._glide_path


_LEADING_ZERO = re.compile(r"0[0-9_]*[0-9]")


def _construct_mapping(loader, node):
    result = LineDict()
    result.line = node.start_mark.line + 1
    result.lines = {}
    path = _stack(loader)
    loader.flatten_mapping(node)
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        line = key_node.start_mark.line + 1
        if path == ["figures"] and isinstance(key_node, yaml.ScalarNode) \
                and not key_node.style and _LEADING_ZERO.fullmatch(key_node.value):
            # YAML 1.1 reads 05 as octal 5, 010 as octal 8 and 08 as text: a figure number
            # with leading zeros is read as the decimal number it looks like.
            key = int(key_node.value.replace("_", ""), 10)
        try:
            hash(key)
        except TypeError:
            raise SpecError("a mapping key must be a plain value", line=line,
                            key=_path_text(path) or None) from None
        if key in result:
            raise SpecError(f"duplicate key (first on line {result.lines[key]})", line=line,
                            key=_path_text(path + [key]))
        path.append(key)
        try:
            result[key] = loader.construct_object(value_node, deep=True)
        finally:
            path.pop()
        result.lines[key] = line
    return result


def _construct_sequence(loader, node):
    result = LineList()
    path = _stack(loader)
    for i, child in enumerate(node.value):
        path.append(f"[{i}]")
        try:
            result.append(loader.construct_object(child, deep=True))
        finally:
            path.pop()
    result.line = node.start_mark.line + 1
    result.lines = [child.start_mark.line + 1 for child in node.value]
    return result


def _construct_int(loader, node):
    """YAML integers, refusing literals too long for Python's int-string limit (4,300 digits:
    a ValueError inside PyYAML) before any conversion (a long ``1:2:3...`` is slow)."""
    line, key = node.start_mark.line + 1, _path_text(_stack(loader)) or None
    if len(str(node.value)) > MAX_INT_CHARS:
        raise SpecError(f"number too large (an integer of {len(node.value):,} characters)",
                        line=line, key=key)
    try:
        return yaml.constructor.SafeConstructor.construct_yaml_int(loader, node)
    except ValueError:
        raise SpecError("number too large", line=line, key=key) from None


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)
_Loader.add_constructor("tag:yaml.org,2002:int", _construct_int)


def parse_yaml(text, file):
    """Parse YAML text into LineDict/LineList trees; raise SpecError with the line."""
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506 - _Loader derives from SafeLoader
    except SpecError as err:
        err.file = file
        raise
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        line = mark.line + 1 if mark else None
        msg = " ".join(str(p) for p in (err.context, err.problem) if p)
        lines = text.splitlines()
        bad_line = lines[mark.line] if mark and mark.line < len(lines) else ""
        if "\t" in bad_line or "found character '\\t'" in str(err):
            msg += " (YAML forbids tabs for indentation; use spaces)"
        raise SpecError(f"malformed YAML: {msg}", file=file, line=line) from None
    except yaml.YAMLError as err:
        raise SpecError(f"malformed YAML: {err}", file=file) from None
    except RecursionError:
        raise SpecError("malformed YAML: nested too deeply", file=file) from None


# --------------------------------------------------------------------------- validators
@dataclass(frozen=True)
class Number:
    """A real number with optional bounds (``gt``, ``ge``, ``lt``, ``le``)."""
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None
    integer: bool = False
    what: str = "a number"
    why: str = ""          # said after a bound's failure: why the range is what it is

    def __call__(self, value, where):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            where.fail(f"expected {'an integer' if self.integer else 'a number'}, "
                       f"got {describe(value)}")
        if isinstance(value, int):
            try:
                float(value)
            except OverflowError:    # math.isfinite would raise it too
                where.fail(f"number too large, got {describe(value)}")
        elif not math.isfinite(value):
            where.fail(f"expected a finite number, got {describe(value)}")
        if self.integer and not (isinstance(value, int) or float(value).is_integer()):
            where.fail(f"expected an integer, got {describe(value)}")
        for bound, ok, text in ((self.gt, lambda b: value > b, "> {}"),
                                (self.ge, lambda b: value >= b, ">= {}"),
                                (self.lt, lambda b: value < b, "< {}"),
                                (self.le, lambda b: value <= b, "<= {}")):
            if bound is not None and not ok(bound):
                why = f" ({self.why})" if self.why else ""
                where.fail(f"must be {text.format(bound)}, got {short_repr(value)}{why}")
        return int(value) if self.integer else float(value)


POSITIVE = Number(gt=0)


def Bounded(why, **bounds):
    """A :class:`Number` with bounds whose failure also says why the range is what it is."""
    return Number(**bounds, why=why)


@dataclass(frozen=True)
class Text:
    def __call__(self, value, where):
        if not isinstance(value, str):
            where.fail(f"expected text, got {describe(value)}")
        return value


@dataclass(frozen=True)
class Choice:
    options: tuple

    def __call__(self, value, where):
        if isinstance(value, (list, dict)) or value not in self.options:
            where.fail(f"must be one of {', '.join(map(str, self.options))}, "
                       f"got {describe(value)}")
        return value


@dataclass(frozen=True)
class NumberList:
    """A non-empty list of numbers, each checked by ``item``; no repeats."""
    item: Number = Number()
    min_len: int = 1
    max_len: int = MAX_FAMILY

    def __call__(self, value, where):
        if not isinstance(value, list):
            where.fail(f"expected a list of numbers, got {describe(value)}")
        if len(value) > self.max_len:
            where.fail(f"at most {self.max_len} curves per figure (one per value), got "
                       f"{len(value)}")
        if len(value) < self.min_len:
            where.fail(f"needs at least {self.min_len} value(s), got {len(value)}")
        out = [self.item(v, where.item(value, i)) for i, v in enumerate(value)]
        if len(set(out)) != len(out):
            where.fail("values repeat")
        return tuple(out)


@dataclass(frozen=True)
class Pair:
    """Two numbers ``[lo, hi]`` with lo < hi, each within ``bound`` in magnitude (axis
    limits: matplotlib's locators and formatters misbehave far beyond 1e12)."""
    bound: float | None = MAX_LIMIT

    def __call__(self, value, where):
        if not isinstance(value, list) or len(value) != 2:
            where.fail(f"expected [low, high], got {describe(value)}")
        lo, hi = (Number()(v, where.item(value, i)) for i, v in enumerate(value))
        if not lo < hi:
            where.fail(f"low must be below high, got {short_repr(value)}")
        if self.bound is not None:
            for i, v in enumerate((lo, hi)):
                if abs(v) > self.bound:
                    where.item(value, i).fail(f"an axis limit must lie within +-{self.bound:g}, "
                                              f"got {v:g}")
        return (lo, hi)


@dataclass(frozen=True)
class Grid:
    """The variable along a curve: ``{start, stop, n, spacing}``.

    ``item`` checks start and stop (the domain of the variable); ``spacing`` is ``linear`` or
    ``log`` (log needs positive bounds).  ``stop`` may be omitted where the figure computes the
    end itself (``stop_optional``).
    """
    item: Number = Number()
    stop_optional: bool = False
    default_spacing: str = "linear"
    magnitude_log: bool = False   # log spacing in |value| (negative angles)
    max_n: int = MAX_GRID_POINTS

    def __call__(self, value, where):
        if not isinstance(value, dict):
            where.fail("expected a mapping with start, stop, n, spacing")
        allowed = ("start", "stop", "n", "spacing")
        for key in value:
            if key not in allowed:
                where.key(value, key).fail(f"unknown key (allowed: {', '.join(allowed)})")
        required = ("start", "n") if self.stop_optional else ("start", "stop", "n")
        for key in required:
            if key not in value:
                where.fail(f"missing key {key!r}")
        start = self.item(value["start"], where.key(value, "start"))
        stop = value.get("stop")
        if stop is not None:
            stop = self.item(stop, where.key(value, "stop"))
            if stop == start:
                where.key(value, "stop").fail("stop must differ from start")
        n = Number(ge=2, integer=True)(value["n"], where.key(value, "n"))
        if n > self.max_n:
            where.key(value, "n").fail(f"at most {self.max_n:,} points per curve, got {n:,}")
        spacing = Choice(("linear", "log"))(value.get("spacing", self.default_spacing),
                                            where.key(value, "spacing"))
        if spacing == "log":
            bounds = [start] + ([stop] if stop is not None else [])
            if self.magnitude_log:
                if any(b == 0 for b in bounds) or len({b > 0 for b in bounds}) > 1:
                    where.fail("log spacing needs start and stop of one sign, not zero")
            elif any(b <= 0 for b in bounds):
                where.fail("log spacing needs positive start and stop")
        return GridSpec(start, stop, n, spacing)


@dataclass(frozen=True)
class GridSpec:
    start: float
    stop: float | None
    n: int
    spacing: str


class Where:
    """Where a value sits in the spec (file, line, key path), for error messages."""

    def __init__(self, file, line, path):
        self.file, self.line, self.path = file, line, path

    def fail(self, message):
        raise SpecError(message, file=self.file, line=self.line, key=self.path)

    def key(self, mapping, key):
        lines = getattr(mapping, "lines", {})
        name = key_text(key)
        return Where(self.file, lines.get(key, self.line),
                     f"{self.path}.{name}" if self.path else name)

    def item(self, seq, index):
        lines = getattr(seq, "lines", [])
        line = lines[index] if index < len(lines) else self.line
        return Where(self.file, line, f"{self.path}[{index}]")


# --------------------------------------------------------------------------- the spec
@dataclass(frozen=True)
class Schema:
    """What one figure's spec entry holds: the family (one name -> NumberList), the grid
    variables (name -> Grid), scalar parameters and validation inputs (name -> validator).
    ``check`` runs after the fields, for conditions between them; it gets the FigureSpec."""
    family: tuple | None = None          # (name, validator)
    grid: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    validation: dict = field(default_factory=dict)
    check: object = None


@dataclass
class FigureSpec:
    number: int
    caption: str
    section: str
    equations: str
    family_name: str | None = None
    family: tuple = ()
    grid: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    plot: dict = field(default_factory=dict)
    validation: dict = field(default_factory=dict)
    notes: str = ""
    where: Where | None = None
    raw: dict | None = None

    def fail(self, message, *path):
        """Raise a SpecError located at ``figures.N.path...``."""
        where, node = self.where, self.raw
        for key in path:
            if isinstance(node, dict) and key in node:
                where, node = where.key(node, key), node[key]
            else:
                where = Where(where.file, where.line, f"{where.path}.{key_text(key)}")
                node = None
        where.fail(message)


@dataclass
class Spec:
    file: str
    constants: dict
    figures: dict          # number -> FigureSpec (schema not yet applied)

    def figure(self, number):
        if number not in self.figures:
            known = ", ".join(str(n) for n in sorted(self.figures))
            raise SpecError(f"figure {number} is not declared in the spec (it declares: {known})",
                            file=self.file)
        return self.figures[number]


def default_spec_text():
    return resources.files("glidecli").joinpath(DEFAULT_SPEC_NAME).read_text(encoding="utf-8")


STDIN = "-"
_KINDS_OF_FILE = ((stat.S_ISDIR, "is a folder, not a spec file"),
                  (stat.S_ISFIFO, "is a named pipe (FIFO), not a spec file"),
                  (stat.S_ISCHR, "is a device, not a spec file"),
                  (stat.S_ISBLK, "is a device, not a spec file"),
                  (stat.S_ISSOCK, "is a socket, not a spec file"))


def _not_regular(mode):
    """Why a file of this ``st_mode`` is not read as a spec (None for a regular file)."""
    for test, why in _KINDS_OF_FILE:
        if test(mode):
            return why
    return None if stat.S_ISREG(mode) else "is not a regular file"


def _decode(data, file):
    if len(data) > MAX_SPEC_CHARS:
        raise SpecError(f"longer than {MAX_SPEC_CHARS:,} bytes: not a spec file", file=file)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise SpecError(f"not UTF-8 text ({err.reason} at byte {err.start})", file=file) from None


def read_spec_file(path):
    """Read a spec file's text; an unusable path is a one-line SpecError naming it.

    Only regular files are read: a folder, a named pipe (which would block forever), a device
    (``/dev/zero`` never ends), or a socket is refused from its ``os.stat``, before any open.
    The open itself is non-blocking and checked again on the descriptor, so a file swapped for
    a pipe in between cannot block either.  ``-`` reads the spec from standard input (write
    ``./-`` for a file of that name).  An empty path is an error of its own.
    """
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    if path == STDIN:
        return _read_stdin()
    name = os.fspath(path)
    if name == "":
        raise SpecError("empty path (name a spec file, or leave --spec out for the "
                        "default spec)", file="--spec")
    file = str(name)
    try:
        why = _not_regular(os.stat(name).st_mode)
    except FileNotFoundError:
        raise SpecError("no such spec file", file=file) from None
    except (OSError, ValueError) as err:      # ValueError: a NUL byte in the path
        raise SpecError(f"cannot read: {getattr(err, 'strerror', None) or err}",
                        file=file) from None
    if why:
        raise SpecError(why, file=file)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(name, flags)
    except FileNotFoundError:
        raise SpecError("no such spec file", file=file) from None
    except OSError as err:
        raise SpecError(f"cannot read: {err.strerror}", file=file) from None
    try:
        why = _not_regular(os.fstat(fd).st_mode)
        if why:
            raise SpecError(why, file=file)
        with os.fdopen(fd, "rb", closefd=False) as handle:
            data = handle.read(MAX_SPEC_CHARS + 1)
    except OSError as err:
        raise SpecError(f"cannot read: {err.strerror}", file=file) from None
    finally:
        os.close(fd)
    return _decode(data, file)


def _read_stdin():
    import sys

    stream = getattr(sys.stdin, "buffer", sys.stdin)
    if stream is None:
        raise SpecError("no standard input to read the spec from", file="<stdin>")
    try:
        data = stream.read(MAX_SPEC_CHARS + 1)
    except OSError as err:
        raise SpecError(f"cannot read: {err.strerror}", file="<stdin>") from None
    if isinstance(data, str):
        data = data.encode("utf-8", "surrogateescape")
    return _decode(data, "<stdin>")


def load_spec(path=None):
    """Load and structurally validate a spec (the default one when ``path`` is None; ``-``
    for standard input, see :func:`read_spec_file`).

    Figure-specific fields are checked later by :func:`apply_schema`, which needs the figure's
    module; this keeps ``glidecli list`` free of numerical imports.
    """
    if path is None:
        file, text = f"<default>/{DEFAULT_SPEC_NAME}", default_spec_text()
    else:
        text = read_spec_file(path)
        file = "<stdin>" if path == STDIN else str(os.fspath(path))
    tree = parse_yaml(text, file)
    top = Where(file, 1, "")
    if not isinstance(tree, dict):
        top.fail("the spec must be a mapping with 'constants' and 'figures'")
    for key in tree:
        if key not in ("constants", "figures"):
            top.key(tree, key).fail("unknown key (allowed: constants, figures)")
    for key in ("constants", "figures"):
        if key not in tree:
            top.fail(f"missing key {key!r}")
    constants = _constants(tree["constants"], top.key(tree, "constants"))
    figs_where = top.key(tree, "figures")
    figs = tree["figures"]
    if not isinstance(figs, dict) or not figs:
        figs_where.fail("expected a non-empty mapping from figure number to its entry")
    figures = {}
    for number, entry in figs.items():
        where = figs_where.key(figs, number)
        if isinstance(number, bool) or not isinstance(number, int) or (
                number not in REPORT_FIGURES):
            where.fail(f"a figure number must be an integer {FIRST_FIGURE}-{LAST_FIGURE}, got "
                       f"{describe(number)}")
        figures[number] = _figure(number, entry, where)
    return Spec(file=file, constants=constants, figures=dict(sorted(figures.items())))


def _constants(node, where):
    if not isinstance(node, dict):
        where.fail("expected a mapping")
    out = {}
    for key in node:
        if key not in CONSTANT_KEYS:
            where.key(node, key).fail(f"unknown constant (allowed: {', '.join(CONSTANT_KEYS)})")
    for key in CONSTANT_KEYS:
        if key not in node:
            where.fail(f"missing key {key!r}")
        out[key] = Number(gt=0)(node[key], where.key(node, key))
    return out


def _figure(number, entry, where):
    if not isinstance(entry, dict):
        where.fail("expected a mapping")
    for key in entry:
        if key not in FIGURE_KEYS:
            where.key(entry, key).fail(f"unknown key (allowed: {', '.join(FIGURE_KEYS)})")
    for key in ("caption", "section", "equations"):
        if key not in entry:
            where.fail(f"missing key {key!r}")
    text = {k: Text()(_section_text(entry[k], where.key(entry, k)) if k == "section"
                      else entry[k], where.key(entry, k))
            for k in ("caption", "section", "equations")}
    for key in ("family", "grid", "params", "validation", "plot"):
        if key in entry and not isinstance(entry[key], dict):
            where.key(entry, key).fail("expected a mapping")
    plot = entry.get("plot", {})
    plot_where = where.key(entry, "plot")
    checked_plot = {}
    for key, value in plot.items():
        w = plot_where.key(plot, key)
        if key not in PLOT_KEYS:
            w.fail(f"unknown key (allowed: {', '.join(PLOT_KEYS)})")
        if key.endswith("lim"):
            checked_plot[key] = Pair()(value, w)
        elif key.endswith("scale"):
            checked_plot[key] = Choice(("linear", "log"))(value, w)
        elif key == "invert_x":
            if not isinstance(value, bool):
                w.fail(f"expected true or false, got {describe(value)}")
            checked_plot[key] = value
        else:
            checked_plot[key] = Text()(value, w)
    check_plot_limits(checked_plot, lambda message, key: plot_where.key(plot, key).fail(message))
    notes = Text()(entry.get("notes", ""), where.key(entry, "notes"))
    return FigureSpec(number=number, plot=checked_plot, notes=notes, where=where, raw=entry, **text)


def _section_text(value, where):
    """A section number written as a YAML number (``4.2``) reads as its text."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return value
    if isinstance(value, int) and value.bit_length() > 64:
        where.fail(f"number too large, got {describe(value)}")
    return str(value)


def check_plot_limits(plot, fail):
    """Conditions between a figure's ``plot`` fields (after each field's own check): a log
    scale needs positive limits.  ``fail(message, key)`` raises at the key."""
    for scale_key, lim_key in LOG_SCALED:
        if plot.get(scale_key) == "log" and lim_key in plot and min(plot[lim_key]) <= 0:
            fail(f"{scale_key} is log: both limits must be > 0, got "
                 f"{short_repr(list(plot[lim_key]))}", lim_key)


def apply_schema(fig: FigureSpec, schema: Schema) -> FigureSpec:
    """Check a figure's family, grid, params and validation entries against its schema."""
    raw, where = fig.raw, fig.where
    sections = {"family": {schema.family[0]: schema.family[1]} if schema.family else {},
                "grid": schema.grid, "params": schema.params, "validation": schema.validation}
    checked = {}
    for section, rules in sections.items():
        node = raw.get(section, {})
        w = where.key(raw, section)
        if rules and section not in raw:
            where.fail(f"missing key {section!r}")
        for key in node:
            if key not in rules:
                allowed = ", ".join(rules) or "nothing"
                w.key(node, key).fail(f"unknown key (allowed: {allowed})")
        checked[section] = {}
        for key, rule in rules.items():
            if key not in node:
                w.fail(f"missing key {key!r}")
            checked[section][key] = rule(node[key], w.key(node, key))
    if schema.family:
        fig.family_name = schema.family[0]
        fig.family = checked["family"][schema.family[0]]
    fig.grid, fig.params, fig.validation = checked["grid"], checked["params"], checked["validation"]
    if schema.check is not None:
        schema.check(fig)
    return fig
