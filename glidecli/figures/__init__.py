"""The figure builders: spec -> FigureResult, one module per section of the report.

Each figure is declared beside its builder with :func:`figure` (``@figure(19, schema=...,
columns=..., required=...)``), which registers it here; the schema holds family, grid, params
and the figure's own conditions, the validation inputs are declared by its check
(:func:`glidecli.checks.verifies`).  A figure is validated here by its own part alone
(:func:`figure_entry`), so building it imports no check.  The section modules are
imported only when a figure is asked for, so listing figures stays instant.  Adding a figure
to a section touches only that section's modules (builder, checks, solver;
motion/equations.py for new equations of motion), the spec, its golden CSV and its test.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping
from importlib import import_module
from typing import TYPE_CHECKING, Any, TypeVar

from .. import SECTION_MODULES
from ..results import Column, FigureDef, FigureResult

if TYPE_CHECKING:
    from ..spec import Constants, FigureSpec, Schema, Spec

# A builder: (entry, constants) -> FigureResult, the entry typed by its figure's schema
Builder = TypeVar("Builder", bound="Callable[[Any, Constants], FigureResult]")
Definition = FigureDef["Schema", "FigureSpec", "Constants"]
_REGISTRY: dict[int, Definition] = {}


def figure(number: int, schema: Schema, columns: Mapping[str, tuple[str, str]],
           required: int) -> Callable[[Builder], Builder]:
    """Decorator: register ``builder(entry, constants) -> FigureResult`` as figure ``number``.

    ``columns``: {CSV column name: (unit, description)} for every column the builder writes,
    in the CSV's order (the data dictionary; unit "1" for a nondimensional value).
    ``required``: how many of them, from the first, are the CSV contract's required leading
    columns (the family parameter first where the schema has a family, then the variable along
    the curve, then the plotted values); :data:`glidecli.datadict.REQUIRED` is derived from
    it."""
    def register(builder: Builder) -> Builder:
        if number in _REGISTRY:
            raise RuntimeError(f"figure {number} is registered twice")
        if not 0 <= required <= len(columns):
            raise RuntimeError(f"figure {number}: {required} required columns of "
                               f"{len(columns)}")
        described = {name: Column(*spec) for name, spec in columns.items()}
        _REGISTRY[number] = FigureDef(schema, builder, columns=described,
                                      required=tuple(columns)[:required])
        return builder
    return register


def registry() -> dict[int, Definition]:
    """Every registered figure: {number: FigureDef}, in figure order."""
    for name in SECTION_MODULES:
        import_module(f"glidecli.figures.{name}")
    return dict(sorted(_REGISTRY.items()))


def figure_def(number: int) -> Definition:
    """The FigureDef of figure ``number`` (KeyError if no module provides it)."""
    return registry()[number]


def figure_entry(spec: Spec, number: int) -> FigureSpec:
    """The entry of figure ``number`` validated by its own schema alone (family, grid,
    params, its conditions; the validation inputs are its check's to validate:
    :func:`glidecli.checks.checked`); a :class:`~glidecli.spec.SpecError` at the key
    otherwise."""
    from ..spec import apply_schema

    return apply_schema(spec.figure(number), figure_def(number).schema)
