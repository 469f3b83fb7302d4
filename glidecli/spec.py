"""The figure spec (``figures.yaml``): its structure, loading and the per-figure schemas.

Reading, YAML with lines, the errors and the validators are the input toolkit's
(:mod:`glidecli.inputs`, shared with the case files of ``glidecli simulate``); this module says
what a spec holds: the constants, the report's figures and, per figure, the keys every entry
has (caption, section, equations, plot, notes) and the :class:`Schema` of its figure-specific
fields (family, grid, params, validation), applied by :func:`apply_schema`.  Every error is a
:class:`SpecError` that names the file, the line and the key path.

This module imports neither numpy nor matplotlib, so ``glidecli list`` stays instant.
"""
from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field, fields, replace
from importlib import resources
from typing import Any, Generic, NoReturn, TypeVar

from . import FIRST_FIGURE, LAST_FIGURE, REPORT_FIGURES
from .inputs import loader as _loader
from .inputs.describe import describe, key_text, short_repr
from .inputs.errors import MAX_KEY_CHARS, MAX_MESSAGE_CHARS, SpecError, escape_control
from .inputs.files import STDIN, InputPath, read_input_file
from .inputs.validators import (
    MAX_FAMILY,
    MAX_GRID_POINTS,
    MAX_LIMIT,
    POSITIVE,
    Bounded,
    Choice,
    Flag,
    Grid,
    GridSpec,
    NoParams,
    Number,
    NumberList,
    Pair,
    Text,
    Validator,
    declared,
    fields_of,
    typed_value,
)
from .inputs.validators import Where as _Where

# The validators and errors a figure module declares its schema with, importable from here.
__all__ = ["Bounded", "Choice", "FigureSpec", "Grid", "GridSpec", "MAX_FAMILY", "MAX_GRID_POINTS",
           "MAX_KEY_CHARS", "MAX_LIMIT", "MAX_MESSAGE_CHARS", "NoParams", "Number", "NumberList",
           "POSITIVE", "Pair", "Schema", "Spec", "SpecError", "Text", "UndeclaredFigure",
           "Validator", "Where", "apply_schema", "declared", "default_spec_text", "describe",
           "escape_control", "key_text", "load_spec", "parse_yaml", "read_section",
           "read_spec_file", "rules_of", "short_repr", "typed_value"]

DEFAULT_SPEC_NAME = "figures.yaml"
FIGURE_KEYS = ("caption", "section", "equations", "family", "grid", "params", "plot",
               "validation", "notes")
PLOT_KEYS = ("xlabel", "ylabel", "y2label", "xscale", "yscale", "y2scale", "xlim", "ylim",
             "y2lim", "legend_title", "legend_loc", "invert_x", "note")
MAX_SPEC_BYTES = 1_000_000    # the default spec is 20 kB; a spec past this is refused at once
MAX_CAPTION_CHARS = 400       # the title is wrapped at 80 characters a line
LOG_SCALED = (("xscale", "xlim"), ("yscale", "ylim"), ("y2scale", "y2lim"))


class UndeclaredFigure(SpecError):
    """A figure asked for that the spec does not declare (a claim about it is skipped)."""


def parse_yaml(text: str, file: str) -> Any:
    """The spec's YAML (figure numbers with leading zeros read as decimals); SpecError."""
    return _loader.parse_yaml(text, file, SpecError, decimal_keys_under=(("figures",),))


class Where(_Where):
    """A place in a spec file (its errors are SpecErrors)."""

    def __init__(self, file: str | None, line: int | None, path: str,
                 error: type[SpecError] = SpecError) -> None:
        super().__init__(file, line, path, error)


def where_in(file: str) -> Where:
    """The top of a spec file, for errors."""
    return Where(file, 1, "")


# --------------------------------------------------------------------------- the spec
@dataclass(frozen=True)
class Constants(Mapping[str, float]):
    """The report's constants (the spec's ``constants``), a frozen value: ``const.lambda_ft``.
    Each field is declared by its validator (:func:`declared`); a Mapping too ({name: value},
    the canonical form of the build keys and the sections whose builders still index it)."""
    g_ft_s2: float = declared(POSITIVE, "acceleration of gravity (ft/s^2)")
    lambda_ft: float = declared(POSITIVE, "scale height of the exponential atmosphere (ft)")

    def __getitem__(self, key: str) -> float:
        if key not in CONSTANT_KEYS:
            raise KeyError(key)
        return float(getattr(self, key))

    def __iter__(self) -> Iterator[str]:
        return iter(CONSTANT_KEYS)

    def __len__(self) -> int:
        return len(CONSTANT_KEYS)


# {name: description} of the constants, in the order of Constants
CONSTANT_KEYS = {f.name: f.metadata["what"] for f in fields(Constants)}


@dataclass(frozen=True)
class Schema:
    """What one figure's spec entry holds: the family (one name -> NumberList), the grid
    variables and the scalar parameters, each a frozen parameter class whose fields are
    declared by their validators (:func:`glidecli.inputs.validators.declared`: the entry's
    ``grid`` and ``params`` are then values of them, ``entry.params.u1``), and the figure's
    own conditions between them (``check``, run after the fields; it gets the FigureSpec).
    The validation inputs are its check's own (:func:`glidecli.checks.verifies`)."""
    grid: type[Any]
    params: type[Any] = NoParams
    family: tuple[str, Validator] | None = None          # (name, validator)
    check: Callable[[Any], None] | None = None


def rules_of(declaration: type[Any]) -> Mapping[str, Validator]:
    """{key: validator} of a parameter class's fields (:func:`fields_of`)."""
    return fields_of(declaration)


GridT = TypeVar("GridT")
ParamsT = TypeVar("ParamsT")


@dataclass
class FigureSpec(Generic[GridT, ParamsT]):
    """One figure's entry: the keys every entry has, checked at loading, and (after
    :func:`apply_schema`) its family, grid and params.  Generic in the grid and params values
    (the classes of its :class:`Schema`)."""
    number: int
    caption: str
    section: str
    equations: str
    family_name: str | None = None
    family: tuple[float, ...] = ()
    grid: GridT = field(default_factory=dict)  # type: ignore[assignment]
    params: ParamsT = field(default_factory=dict)  # type: ignore[assignment]
    plot: dict[str, Any] = field(default_factory=dict)
    notes: str = ""
    where: _Where | None = None
    raw: dict[Any, Any] | None = None

    def located(self) -> tuple[_Where, dict[Any, Any]]:
        """(where, raw): the place of the entry in its file and the entry as written (every
        FigureSpec the loader makes has both)."""
        if self.where is None or self.raw is None:
            raise RuntimeError(f"figure {self.number}: a FigureSpec not read from a spec file")
        return self.where, self.raw

    def fail(self, message: str, *path: Any) -> NoReturn:
        """Raise a SpecError located at ``figures.N.path...``."""
        where: _Where
        node: Any
        where, node = self.located()
        for key in path:
            if isinstance(node, dict) and key in node:
                where, node = where.key(node, key), node[key]
            else:
                where = Where(where.file, where.line, f"{where.path}.{key_text(key)}",
                              SpecError)
                node = None
        where.fail(message)


@dataclass
class Spec:
    """A loaded spec: its file, the constants and the figures it declares."""
    file: str
    constants: Constants
    figures: dict[int, FigureSpec]          # number -> FigureSpec (schema not yet applied)

    def figure(self, number: int) -> FigureSpec:
        if number not in self.figures:
            known = ", ".join(str(n) for n in sorted(self.figures))
            raise UndeclaredFigure(f"figure {number} is not declared in the spec (it declares: "
                                   f"{known})", file=self.file)
        return self.figures[number]


def default_spec_text() -> str:
    return resources.files("glidecli").joinpath(DEFAULT_SPEC_NAME).read_text(encoding="utf-8")


def read_spec_file(path: InputPath) -> str:
    """Read a spec file's text (see :func:`glidecli.inputs.files.read_input_file`: regular
    files only, at most :data:`MAX_SPEC_BYTES`, UTF-8); ``-`` reads standard input."""
    return read_input_file(path, "spec file", MAX_SPEC_BYTES, SpecError, stdin=True,
                           empty_hint=" (name a spec file, or leave --spec out for the "
                                      "default spec)", empty_name="--spec")


def load_spec(path: InputPath | None = None) -> Spec:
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
    top = where_in(file)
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
        figures[number] = figure_spec(number, entry, where)
    return Spec(file=file, constants=constants, figures=dict(sorted(figures.items())))


def _constants(node: Any, where: _Where) -> Constants:
    if not isinstance(node, dict):
        where.fail("expected a mapping")
    for key in node:
        if key not in CONSTANT_KEYS:
            where.key(node, key).fail(f"unknown constant (allowed: {', '.join(CONSTANT_KEYS)})")
    out = {}
    for key, check in fields_of(Constants).items():
        if key not in node:
            where.fail(f"missing key {key!r}")
        out[key] = check(node[key], where.key(node, key))
    return typed_value(Constants, out)


def figure_spec(number: int, entry: Any, where: _Where) -> FigureSpec:
    if not isinstance(entry, dict):
        where.fail("expected a mapping")
    for key in entry:
        if key not in FIGURE_KEYS:
            where.key(entry, key).fail(f"unknown key (allowed: {', '.join(FIGURE_KEYS)})")
    for key in ("caption", "section", "equations"):
        if key not in entry:
            where.fail(f"missing key {key!r}")
    text = {k: Text()(_section_text(entry, where) if k == "section" else entry[k],
                      where.key(entry, k))
            for k in ("caption", "section", "equations")}
    for key in ("family", "grid", "params", "validation", "plot"):
        if key in entry and not isinstance(entry[key], dict):
            where.key(entry, key).fail("expected a mapping")
    plot = entry.get("plot", {})
    plot_where = where.key(entry, "plot")
    checked_plot: dict[str, Any] = {}
    for key, value in plot.items():
        w = plot_where.key(plot, key)
        if key not in PLOT_KEYS:
            w.fail(f"unknown key (allowed: {', '.join(PLOT_KEYS)})")
        if key.endswith("lim"):
            checked_plot[key] = Pair()(value, w)
        elif key.endswith("scale"):
            checked_plot[key] = Choice(("linear", "log"))(value, w)
        elif key == "invert_x":
            checked_plot[key] = Flag()(value, w)
        else:
            checked_plot[key] = Text()(value, w)
    check_plot_limits(checked_plot, lambda message, key: plot_where.key(plot, key).fail(message))
    notes = Text()(entry.get("notes", ""), where.key(entry, "notes"))
    return FigureSpec(number=number, caption=text["caption"], section=text["section"],
                      equations=text["equations"], plot=checked_plot, notes=notes, where=where,
                      raw=entry)


def _section_text(entry: Any, where: _Where) -> Any:
    """The section as written: a section written as a YAML number (``4.2``) reads as its
    source text, so ``4.10`` stays "4.10" (the number would be 4.1) and ``4.0`` stays "4.0"."""
    value = entry["section"]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return value
    if isinstance(value, int) and value.bit_length() > 64:
        where.key(entry, "section").fail(f"number too large, got {describe(value)}")
    return getattr(entry, "texts", {}).get("section", str(value))


def check_plot_limits(plot: Mapping[str, Any], fail: Callable[[str, str], Any]) -> None:
    """Conditions between a figure's ``plot`` fields (after each field's own check): a log
    scale needs positive limits.  ``fail(message, key)`` raises at the key."""
    for scale_key, lim_key in LOG_SCALED:
        if plot.get(scale_key) == "log" and lim_key in plot and min(plot[lim_key]) <= 0:
            fail(f"{scale_key} is log: both limits must be > 0, got "
                 f"{short_repr(list(plot[lim_key]))}", lim_key)


def apply_schema(fig: FigureSpec, schema: Schema) -> FigureSpec:
    """A new FigureSpec: ``fig`` with its family, grid and params checked against its schema
    (values of its classes; ``fig`` itself is not changed).  The entry's ``validation``
    mapping is its check's to read (:func:`glidecli.checks.checked`)."""
    family_rules = {schema.family[0]: schema.family[1]} if schema.family else {}
    sections: dict[str, Mapping[str, Validator]] = {
        "family": family_rules, "grid": rules_of(schema.grid),
        "params": rules_of(schema.params)}
    checked = {section: read_section(fig, section, rules) for section, rules in sections.items()}
    family: dict[str, Any] = {}
    if schema.family:
        family = {"family_name": schema.family[0], "family": checked["family"][schema.family[0]]}
    out = replace(fig, grid=typed_value(schema.grid, checked["grid"]),
                  params=typed_value(schema.params, checked["params"]), **family)
    if schema.check is not None:
        schema.check(out)
    return out


def read_section(fig: FigureSpec, section: str,
                 rules: Mapping[str, Validator]) -> dict[str, Any]:
    """{key: checked value} of the mapping ``section`` of ``fig``'s entry as written
    (``validation``, ``params``, ...) by ``rules`` ({key: validator}): every key required,
    unknown keys refused (SpecError at the key)."""
    where, raw = fig.located()
    node = raw.get(section, {})
    w = where.key(raw, section)
    moved = _moved_to_params(raw, section, rules)
    if rules and section not in raw:
        where.fail(f"missing key {section!r}" + _moved_hint(moved))
    for key in node:
        if key not in rules:
            allowed = ", ".join(rules) or "nothing"
            w.key(node, key).fail(f"unknown key (allowed: {allowed})")
    return {key: rule(node[key], w.key(node, key)) if key in node else w.fail(
        f"missing key {key!r}" + _moved_hint([key] if key in moved else []))
        for key, rule in rules.items()}


def _moved_to_params(raw: Mapping[str, Any], section: str,
                     rules: Mapping[str, Validator]) -> list[str]:
    """The keys a spec of glidecli 0.2 wrote under ``validation`` that ``params`` holds now
    (the figure draws from them: Figs. 1, 3, 4's reference_speed_ft_s, 20-21's u1, 25-31's
    V1_ft_s), where the entry still has them there."""
    validation = raw.get("validation")
    if section != "params" or not isinstance(validation, Mapping):
        return []
    return [key for key in rules if key in validation]


def _moved_hint(keys: list[str]) -> str:
    if not keys:
        return ""
    return (f" ({', '.join(keys)} is under 'validation', where glidecli 0.2 read it: it "
            "belongs under 'params' now, with the figure's own values)")
