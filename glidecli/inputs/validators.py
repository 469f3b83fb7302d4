"""The validators of the input files: small frozen callables ``check(value, where) -> value``
that return the value checked (numbers as float or int) or raise the error of ``where``
(:class:`Where`: file, line, key path) with a message that says what was expected and
describes what was found in bounded space (:func:`.describe.describe`).  Mappings are checked
by :func:`read_fields` from a table of :class:`Field` s: unknown keys refused, required keys
demanded, defaults filled in.  The figure spec and the case files use these and no others.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Callable, Generic, NoReturn, TypeVar

from .describe import describe, key_text, short_repr
from .errors import InputError

MAX_GRID_POINTS = 20_000   # points of one curve (a figure: at most 50 curves, 1e6 rows)
MAX_FAMILY = 50            # values of a family (curves of one figure)
MAX_LIMIT = 1e12           # |axis limit|

# A validator: ``check(value, where) -> value`` (the value checked, or the error of ``where``).
Validator = Callable[[Any, "Where"], Any]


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

    def __call__(self, value: Any, where: Where) -> float:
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


def Bounded(why: str, **bounds: Any) -> Number:
    """A :class:`Number` with bounds whose failure also says why the range is what it is."""
    return Number(**bounds, why=why)


@dataclass(frozen=True)
class Text:
    """A text; ``nonempty``: not blank; ``max_len``: at most that many characters."""
    nonempty: bool = False
    max_len: int | None = None

    def __call__(self, value: Any, where: Where) -> str:
        if not isinstance(value, str):
            where.fail(f"expected text, got {describe(value)}")
        if self.nonempty and not value.strip():
            where.fail("expected a non-empty text")
        if self.max_len is not None and len(value) > self.max_len:
            where.fail(f"at most {self.max_len:,} characters, got {len(value):,}")
        return value


@dataclass(frozen=True)
class Flag:
    """true or false."""

    def __call__(self, value: Any, where: Where) -> bool:
        if not isinstance(value, bool):
            where.fail(f"expected true or false, got {describe(value)}")
        return value


@dataclass(frozen=True)
class Choice:
    options: tuple[Any, ...]

    def __call__(self, value: Any, where: Where) -> Any:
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

    def __call__(self, value: Any, where: Where) -> tuple[float, ...]:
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

    def __call__(self, value: Any, where: Where) -> tuple[float, float]:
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

    def __call__(self, value: Any, where: Where) -> GridSpec:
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
        if stop is None and not self.stop_optional:     # "stop: null" is no stop either
            self.item(stop, where.key(value, "stop"))
        if stop is not None:
            stop = self.item(stop, where.key(value, "stop"))
            if stop == start:
                where.key(value, "stop").fail("stop must differ from start")
        n = int(Number(ge=2, integer=True)(value["n"], where.key(value, "n")))
        if n > self.max_n:
            where.key(value, "n").fail(f"at most {self.max_n:,} points per curve, got {n:,}")
        spacing = Choice(("linear", "log"))(value.get("spacing", self.default_spacing),
                                            where.key(value, "spacing"))
        if spacing == "log":
            self._check_log_bounds(start, stop, where)
        return GridSpec(start, stop, n, spacing)

    def _check_log_bounds(self, start: float, stop: float | None, where: Where) -> None:
        """Log spacing needs positive bounds, or with ``magnitude_log`` bounds of one sign."""
        bounds = [start] + ([stop] if stop is not None else [])
        if self.magnitude_log:
            if any(b == 0 for b in bounds) or len({b > 0 for b in bounds}) > 1:
                where.fail("log spacing needs start and stop of one sign, not zero")
        elif any(b <= 0 for b in bounds):
            where.fail("log spacing needs positive start and stop")


@dataclass(frozen=True)
class GridSpec:
    start: float
    stop: float | None
    n: int
    spacing: str

    @property
    def end(self) -> float:
        """The stop of a grid whose stop is required (its validator's ``stop_optional`` off)."""
        if self.stop is None:
            raise RuntimeError("an open grid (no stop) has no end")
        return self.stop


class Where:
    """Where a value sits in an input file (file, line, key path), and the error class to raise
    there (:class:`SpecError` for the spec, :class:`CaseFileError` for a case file)."""

    def __init__(self, file: str | None, line: int | None, path: str,
                 error: type[InputError] = InputError) -> None:
        self.file, self.line, self.path, self.error = file, line, path, error

    def fail(self, message: str) -> NoReturn:
        raise self.error(message, file=self.file, line=self.line, key=self.path)

    def key(self, mapping: Any, key: Any) -> Where:
        lines = getattr(mapping, "lines", {})
        name = key_text(key)
        return Where(self.file, lines.get(key, self.line),
                     f"{self.path}.{name}" if self.path else name, self.error)

    def item(self, seq: Any, index: int) -> Where:
        lines = getattr(seq, "lines", [])
        line = lines[index] if index < len(lines) else self.line
        return Where(self.file, line, f"{self.path}[{index}]", self.error)


# --------------------------------------------------------------------------- mappings
REQUIRED = object()      # a Field without a default
CheckT = TypeVar("CheckT")


@dataclass(frozen=True)
class Field(Generic[CheckT]):
    """One key of a mapping: its validator (``check(value, where) -> value``) and its default
    (:data:`REQUIRED`: the key must be there; None: absent means None).  Generic in the check:
    :func:`read_fields` takes validators; a table may hold checks still to be made validators
    (a case file's quantities, bound to the file's units)."""
    check: CheckT
    default: Any = REQUIRED


def mapping(node: Any, where: Where, allowed: Sequence[str]) -> dict[Any, Any]:
    """``node`` if it is a mapping whose keys are all in ``allowed``; else the error at the
    mapping or at the first unknown key."""
    if not isinstance(node, dict):
        where.fail(f"expected a mapping with keys {', '.join(allowed)}, got {describe(node)}")
    for key in node:
        if key not in allowed:
            where.key(node, key).fail(f"unknown key (allowed: {', '.join(allowed)})")
    return node


def read_fields(node: Any, where: Where,
                fields: Mapping[str, Field[Validator]]) -> dict[str, Any]:
    """{key: checked value} of mapping ``node`` by ``fields`` ({key: Field}): unknown keys
    refused, required keys demanded, defaults filled in (a default is not checked)."""
    mapping(node, where, tuple(fields))
    out = {}
    for key, spec in fields.items():
        if key in node:
            out[key] = spec.check(node[key], where.key(node, key))
        elif spec.default is REQUIRED:
            where.fail(f"missing key {key!r}")
        else:
            out[key] = spec.default
    return out


# --------------------------------------------------------------------------- typed values
ValueT = TypeVar("ValueT")


def declared(check: Validator, what: str = "") -> Any:
    """A field of a frozen parameter class, declared by its validator: the one declaration of
    a mapping's key, its type (the class's annotation) and its check (:func:`fields_of` reads
    it back, :func:`typed_value` builds the value), e.g.
    ``eta1: float = declared(Number(gt=0))``; ``what``: what it is, for the documentation."""
    return dataclasses.field(metadata={"check": check, "what": what})


def fields_of(cls: type[Any]) -> dict[str, Validator]:
    """{key: validator} of a frozen parameter class (:func:`declared` fields, in their
    order): the table :func:`read_fields` and the spec's schemas check a mapping by."""
    params = vars(cls).get("__dataclass_params__")
    if params is None or not params.frozen:
        raise TypeError(f"{cls.__name__}: a parameter class is a frozen dataclass")
    out = {}
    for f in dataclasses.fields(cls):
        if "check" not in f.metadata:
            raise TypeError(f"{cls.__name__}.{f.name}: declare it with declared(validator)")
        out[f.name] = f.metadata["check"]
    return out


def typed_value(cls: type[ValueT], checked: Mapping[str, Any]) -> ValueT:
    """The frozen value of ``cls`` from its checked fields ({key: value})."""
    return cls(**checked)


@dataclass(frozen=True)
class NoParams:
    """The parameter value of a figure that has none."""
