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
from dataclasses import dataclass, field
from importlib import resources

import yaml

DEFAULT_SPEC_NAME = "figures.yaml"
FIGURE_KEYS = ("caption", "section", "equations", "family", "grid", "params", "plot",
               "validation", "notes")
PLOT_KEYS = ("xlabel", "ylabel", "y2label", "xscale", "yscale", "y2scale", "xlim", "ylim",
             "y2lim", "legend_title", "legend_loc", "invert_x")
CONSTANT_KEYS = {"g_ft_s2": "acceleration of gravity (ft/s^2)",
                 "lambda_ft": "scale height of the exponential atmosphere (ft)"}
MAX_POINTS = 1_000_000
MAX_SPEC_CHARS = 10_000_000


class SpecError(Exception):
    """An invalid spec: ``file:line: key.path: message``."""

    def __init__(self, message, file=None, line=None, key=None):
        self.message, self.file, self.line, self.key = message, file, line, key
        super().__init__(str(self))

    def __str__(self):
        where = str(self.file or "<spec>")
        if self.line is not None:
            where += f":{self.line}"
        key = f" {self.key}:" if self.key else ""
        return f"{where}:{key} {self.message}"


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
_Loader.yaml_implicit_resolvers = {k: list(v) for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}
_FLOAT_RE = re.compile(r"""^[-+]?(?:(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                        |[0-9][0-9_]*[eE][-+]?[0-9]+
                        |\.(?:inf|Inf|INF)|[-+]\.(?:inf|Inf|INF)
                        |\.(?:nan|NaN|NAN))$""", re.X)
_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_RE, list("-+0123456789."))


def _construct_mapping(loader, node):
    result = LineDict()
    result.line = node.start_mark.line + 1
    result.lines = {}
    loader.flatten_mapping(node)
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            raise SpecError("a mapping key must be a plain value", line=key_node.start_mark.line + 1)
        if key in result:
            raise SpecError(f"duplicate key {key!r} (first on line {result.lines[key]})",
                            line=key_node.start_mark.line + 1, key=str(key))
        result[key] = loader.construct_object(value_node, deep=True)
        result.lines[key] = key_node.start_mark.line + 1
    return result


def _construct_sequence(loader, node):
    result = LineList(loader.construct_object(child, deep=True) for child in node.value)
    result.line = node.start_mark.line + 1
    result.lines = [child.start_mark.line + 1 for child in node.value]
    return result


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)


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

    def __call__(self, value, where):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            where.fail(f"expected {'an integer' if self.integer else 'a number'}, "
                       f"got {type(value).__name__} {value!r}")
        if self.integer and not (isinstance(value, int) or float(value).is_integer()):
            where.fail(f"expected an integer, got {value!r}")
        if not math.isfinite(value):
            where.fail(f"expected a finite number, got {value!r}")
        for bound, ok, text in ((self.gt, lambda b: value > b, "> {}"),
                                (self.ge, lambda b: value >= b, ">= {}"),
                                (self.lt, lambda b: value < b, "< {}"),
                                (self.le, lambda b: value <= b, "<= {}")):
            if bound is not None and not ok(bound):
                where.fail(f"must be {text.format(bound)}, got {value!r}")
        return int(value) if self.integer else float(value)


POSITIVE = Number(gt=0)


@dataclass(frozen=True)
class Text:
    def __call__(self, value, where):
        if not isinstance(value, str):
            where.fail(f"expected text, got {type(value).__name__} {value!r}")
        return value


@dataclass(frozen=True)
class Choice:
    options: tuple

    def __call__(self, value, where):
        if value not in self.options:
            where.fail(f"must be one of {', '.join(map(str, self.options))}, got {value!r}")
        return value


@dataclass(frozen=True)
class NumberList:
    """A non-empty list of numbers, each checked by ``item``; no repeats."""
    item: Number = Number()
    min_len: int = 1

    def __call__(self, value, where):
        if not isinstance(value, list):
            where.fail(f"expected a list of numbers, got {type(value).__name__} {value!r}")
        if len(value) < self.min_len:
            where.fail(f"needs at least {self.min_len} value(s), got {len(value)}")
        out = [self.item(v, where.item(value, i)) for i, v in enumerate(value)]
        if len(set(out)) != len(out):
            where.fail("values repeat")
        return tuple(out)


@dataclass(frozen=True)
class Pair:
    """Two numbers ``[lo, hi]`` with lo < hi (axis limits)."""

    def __call__(self, value, where):
        if not isinstance(value, list) or len(value) != 2:
            where.fail(f"expected [low, high], got {value!r}")
        lo, hi = (Number()(v, where.item(value, i)) for i, v in enumerate(value))
        if not lo < hi:
            where.fail(f"low must be below high, got {value!r}")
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
        n = Number(ge=2, le=MAX_POINTS, integer=True)(value["n"], where.key(value, "n"))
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
        return Where(self.file, lines.get(key, self.line), f"{self.path}.{key}" if self.path else str(key))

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
                where = Where(where.file, where.line, f"{where.path}.{key}")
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


def read_spec_file(path):
    """Read a spec file's text; an unreadable path is a SpecError naming it."""
    if os.path.isdir(path):
        raise SpecError("is a folder, not a spec file", file=path)
    try:
        with open(path, encoding="utf-8") as handle:
            text = handle.read(MAX_SPEC_CHARS + 1)   # /dev/zero must not fill the memory
    except FileNotFoundError:
        raise SpecError("no such spec file", file=path) from None
    except UnicodeDecodeError as err:
        raise SpecError(f"not UTF-8 text ({err.reason} at byte {err.start})", file=path) from None
    except OSError as err:
        raise SpecError(f"cannot read: {err.strerror}", file=path) from None
    if len(text) > MAX_SPEC_CHARS:
        raise SpecError(f"longer than {MAX_SPEC_CHARS:,} characters: not a spec file", file=path)
    return text


def load_spec(path=None):
    """Load and structurally validate a spec (the default one when ``path`` is None).

    Figure-specific fields are checked later by :func:`apply_schema`, which needs the figure's
    module; this keeps ``glidecli list`` free of numerical imports.
    """
    if path is None:
        file, text = f"<default>/{DEFAULT_SPEC_NAME}", default_spec_text()
    else:
        file, text = str(path), read_spec_file(path)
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
        if isinstance(number, bool) or not isinstance(number, int) or not 1 <= number <= 31:
            where.fail(f"a figure number must be an integer 1-31, got {number!r}")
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
    text = {k: Text()(str(entry[k]) if k == "section" and isinstance(entry[k], (int, float))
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
                w.fail(f"expected true or false, got {value!r}")
            checked_plot[key] = value
        else:
            checked_plot[key] = Text()(value, w)
    notes = Text()(entry.get("notes", ""), where.key(entry, "notes"))
    return FigureSpec(number=number, plot=checked_plot, notes=notes, where=where, raw=entry, **text)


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
