"""Checks of the closed forms against numerical integrations: ``glidecli verify`` and the
``--overlay`` curves, one module per section of the report, beside the figure builders.

For every curve family: *verification* (the closed form against a numerical integration of the
same simplified model: should agree to ~1e-8, anything worse is a bug) and *validation* (the
closed form against the unsimplified equations of motion from the same state: what the report's
approximation costs).  Every integration goes through :func:`glidecli.motion.integrate`; one
that fails becomes a failed check, never a number.

Register with ``@verifies(N, ..., validation=..., check=..., budget=...)``
(``(fig, constants) -> list[Check]``) and ``@overlays(N, ...)`` (``(fig, constants) ->
list[Curve]``).  A check declares what it needs and what it spends beside itself: the
``validation`` inputs of the figure's spec entry (name -> validator), the conditions on them
(``check``) and the evaluations its integrations may take together (``budget``).  The figure
modules declare only family, grid, params and their own conditions; :func:`validated_figure`
applies both, once, for every command.
"""
from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from importlib import import_module
from typing import TYPE_CHECKING, Any, Callable, TypeVar, Union

from .. import SECTION_MODULES
from ..options import debugging
from ..results import Check, Curve

if TYPE_CHECKING:
    from ..spec import FigureSpec, Schema, Spec, Validator

VERIFICATION_LIMIT = 1e-7   # above this the closed form and its own model disagree: a bug
EVALUATIONS_PER_SECOND = 1e5   # right-hand-side evaluations an integration makes a second
# In a check's ``check`` sequence: where the figure's own conditions (its schema's ``check``)
# run; without it they run first.
FIGURE_CONDITIONS = "the figure's own conditions"

# (fig, constants) -> the rows of ``glidecli verify``; (fig, constants) -> the --overlay curves
VerifyFunction = Callable[["FigureSpec", Mapping[str, float]], Iterable[Check]]
OverlayFunction = Callable[["FigureSpec", Mapping[str, float]], Sequence[Curve]]
# A condition on a validated entry (raises its SpecError), or where the figure's own run
Condition = Callable[["FigureSpec"], None]
Step = Union[Condition, str, None]
F = TypeVar("F", bound=Callable[..., Any])


@dataclass(frozen=True)
class Budget:
    """What the validation runs of one figure may spend together: ``cost(fig)`` estimates
    their right-hand-side evaluations from the validated entry; above ``limit`` the spec is
    refused (SpecError at ``key``, under ``figures.N``) before any work, naming the
    ``equations`` integrated and a ``remedy``."""
    cost: Callable[[FigureSpec], float]
    limit: int
    key: tuple[Any, ...]
    equations: str
    remedy: str

    def enforce(self, fig: FigureSpec) -> None:
        cost = self.cost(fig)
        if cost > self.limit:
            fig.fail(f"the validation runs of {self.equations} would take about {cost:,.0f} "
                     f"evaluations (~{cost / EVALUATIONS_PER_SECOND:.0f} s; at most "
                     f"{self.limit:,}): {self.remedy}", *self.key)


@dataclass(frozen=True)
class CheckDef:
    """A figure's check: its verify function, the ``validation`` inputs it reads from the spec
    entry (name -> validator, in the order they are checked and listed), its conditions on
    them (``check``: callables ``(fig)`` run in order, :data:`FIGURE_CONDITIONS` marking where
    the figure's own conditions run) and its :class:`Budget` (None: bounded by the
    validators)."""
    function: VerifyFunction | None = None
    validation: dict[str, Validator] = field(default_factory=dict)
    check: tuple[Step, ...] = ()
    budget: Budget | None = None


NO_CHECK = CheckDef()
_VERIFY: dict[int, CheckDef] = {}
_OVERLAY: dict[int, OverlayFunction] = {}


def _register(table: dict[int, Any], kind: str, numbers: tuple[int, ...],
              entry: CheckDef | None = None) -> Callable[[F], F]:
    def register(function: F) -> F:
        for number in numbers:
            if number in table:
                raise RuntimeError(f"figure {number}: two {kind} functions")
            table[number] = function if entry is None else replace(entry, function=function)
        return function
    return register


def verifies(*numbers: int, validation: Mapping[str, Validator] | None = None,
             check: Step | Sequence[Step] = (),
             budget: Budget | None = None) -> Callable[[F], F]:
    """Decorator: ``function(fig, constants) -> list[Check]`` checks figures ``numbers``.

    ``validation``: {name: validator} of the inputs the check reads from the spec entry's
    ``validation`` mapping (the figure's schema declares none); ``check``: a condition
    ``(fig)`` on them, or a sequence of conditions with :data:`FIGURE_CONDITIONS` where the
    figure's own conditions run (first, without it); ``budget``: the :class:`Budget` of its
    integrations together.  All are applied by :func:`validated_figure` after the figure's
    fields and before any work."""
    steps = tuple(check) if isinstance(check, (tuple, list)) else (check,)
    return _register(_VERIFY, "verify", numbers,
                     CheckDef(validation=dict(validation or {}), check=steps, budget=budget))


def overlays(*numbers: int) -> Callable[[F], F]:
    """Decorator: ``function(fig, constants) -> list[Curve]`` draws the full equations (with
    the validation inputs its figure's check declares)."""
    return _register(_OVERLAY, "overlay", numbers)


def _load() -> None:
    for name in SECTION_MODULES:
        import_module(f"glidecli.checks.{name}")


def check_def(number: int) -> CheckDef:
    """The :class:`CheckDef` of figure ``number`` (:data:`NO_CHECK` where it has none)."""
    _load()
    return _VERIFY.get(number, NO_CHECK)


def verify_function(number: int) -> VerifyFunction | None:
    """The verify function of figure ``number``, or None."""
    return check_def(number).function


def overlay_function(number: int) -> OverlayFunction | None:
    """The overlay function of figure ``number``, or None."""
    _load()
    return _OVERLAY.get(number)


def is_failure(check: Check, limit: float = VERIFICATION_LIMIT) -> bool:
    """A check whose verification number exceeds ``limit`` (NaN, an error, counts as one)."""
    return check.verification is not None and not (check.verification <= limit)


def failures(checks: Iterable[Check], limit: float = VERIFICATION_LIMIT) -> list[Check]:
    """The checks that fail (:func:`is_failure`)."""
    return [c for c in checks if is_failure(c, limit)]


def validated_schema(schema: Schema, declared: CheckDef) -> Schema:
    """The figure's :class:`~glidecli.spec.Schema` (family, grid, params, its conditions) with
    the validation inputs, conditions and budget its check declares (a :class:`CheckDef`):
    the fields in the order family, grid, params, validation, then the conditions in the
    order the check gives (the figure's own first unless it places them), then the budget."""
    if schema.validation:
        raise RuntimeError("a figure's schema declares no validation inputs: its check does")
    steps = declared.check
    if FIGURE_CONDITIONS not in steps:
        steps = (FIGURE_CONDITIONS, *steps)

    def conditions(fig: FigureSpec) -> None:
        for step in steps:
            if step is FIGURE_CONDITIONS:
                if schema.check is not None:
                    schema.check(fig)
            elif callable(step):         # None: no condition
                step(fig)
        if declared.budget is not None:
            declared.budget.enforce(fig)

    return replace(schema, validation=declared.validation, check=conditions)


def validated_figure(spec: Spec, number: int) -> FigureSpec:
    """The validated FigureSpec of figure ``number``: its spec entry checked, once, against
    the figure's schema together with what its check declares (:func:`validated_schema`).
    The one door of every command (pipeline, verify, overlays, claims, the report); a
    :class:`~glidecli.spec.SpecError` at the key otherwise."""
    from ..figures import figure_def
    from ..spec import apply_schema

    fig = spec.figure(number)        # the loader admits only the report's figures
    definition = figure_def(number)
    return apply_schema(fig, validated_schema(definition.schema, check_def(number)))


def verify_figure(spec: Spec, number: int) -> list[Check]:
    """The Checks of one figure (a single explanatory row where it has no verify function).
    An :class:`~glidecli.motion.IntegrationError` becomes one failed row that names it."""
    from ..motion import IntegrationError

    fig = validated_figure(spec, number)
    function = verify_function(number)
    if function is None:
        return [Check(number, "all", "-", None, None, note="no numerical check implemented")]
    try:
        checks = list(function(fig, spec.constants))
    except IntegrationError as err:
        return [Check(number, "all", "-", float("nan"), None, measure="error",
                      note=f"integration failed: {err}")]
    from .spherical import add_spherical

    return add_spherical(number, fig, spec.constants, checks)


def guarded_verify(spec: Spec, number: int) -> list[Check]:
    """The Checks of one figure; any exception gives one failed row (NaN verification) that
    names the error, so a report can show it instead of stopping."""
    from ..spec import SpecError

    try:
        return verify_figure(spec, number)
    except (SpecError, MemoryError):
        raise                 # the spec's values are the problem: exit 2 at their key
    except Exception as err:  # noqa: BLE001 - reported as a failed check
        if debugging():
            raise
        return [Check(number, "all", "-", float("nan"), None, measure="error",
                      note=f"verify raised {type(err).__name__}: {err}")]

