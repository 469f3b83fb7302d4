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

A check of a typed figure (re-entry, Sec. 5.3) declares its validation inputs as a frozen
parameter class (``validation=EntryState``, fields :func:`glidecli.inputs.validators.declared`);
it then receives, as do its conditions and its overlay, a :class:`Checked`: the figure's
validated entry and that second typed value, which only the check sees (the figure's builder
gets the entry alone, validated without the check: :func:`glidecli.figures.figure_entry`).
"""
from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from importlib import import_module
from typing import TYPE_CHECKING, Any, Callable, Generic, NoReturn, TypeVar, Union

from .. import SECTION_MODULES
from ..options import debugging
from ..results import Check, Curve

if TYPE_CHECKING:
    from ..spec import Constants, FigureSpec, Schema, Spec, Validator

VERIFICATION_LIMIT = 1e-7   # above this the closed form and its own model disagree: a bug
EVALUATIONS_PER_SECOND = 1e5   # right-hand-side evaluations an integration makes a second
# In a check's ``check`` sequence: where the figure's own conditions (its schema's ``check``)
# run; without it they run first.
FIGURE_CONDITIONS = "the figure's own conditions"

# (fig, constants) -> the rows of ``glidecli verify``; (fig, constants) -> the --overlay curves
# (a typed figure's check: (Checked, constants))
VerifyFunction = Callable[[Any, "Constants"], Iterable[Check]]
OverlayFunction = Callable[[Any, "Constants"], Sequence[Curve]]
# A condition on a validated entry or a Checked (raises its SpecError), or where the figure's
# own run
Condition = Callable[[Any], None]
Step = Union[Condition, str, None]
F = TypeVar("F", bound=Callable[..., Any])
EntryT = TypeVar("EntryT", bound="FigureSpec")
InputsT = TypeVar("InputsT")


@dataclass(frozen=True)
class Checked(Generic[EntryT, InputsT]):
    """What the check of a typed figure receives: the figure's validated entry (``entry``,
    the builder's) and the check's own validation inputs (``inputs``, a value of the class
    its :func:`verifies` declares)."""
    entry: EntryT
    inputs: InputsT

    @property
    def number(self) -> int:
        return self.entry.number

    def fail(self, message: str, *path: Any) -> NoReturn:
        """Raise a SpecError located at ``figures.N.path...`` (:meth:`FigureSpec.fail`)."""
        self.entry.fail(message, *path)


@dataclass(frozen=True)
class Budget:
    """What the validation runs of one figure may spend together: ``cost(fig)`` estimates
    their right-hand-side evaluations from the validated entry (a typed figure's
    :class:`Checked`); above ``limit`` the spec is
    refused (SpecError at ``key``, under ``figures.N``) before any work, naming the
    ``equations`` integrated and a ``remedy``."""
    cost: Callable[[Any], float]
    limit: int
    key: tuple[Any, ...]
    equations: str
    remedy: str

    def enforce(self, fig: FigureSpec | Checked[Any, Any]) -> None:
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
    validation: dict[str, Validator] | type[Any] = field(default_factory=dict)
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


def verifies(*numbers: int, validation: Mapping[str, Validator] | type[Any] | None = None,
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
    inputs = validation if isinstance(validation, type) else dict(validation or {})
    return _register(_VERIFY, "verify", numbers,
                     CheckDef(validation=inputs, check=steps, budget=budget))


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
    if isinstance(declared.validation, type):
        raise RuntimeError("typed validation inputs are read by checked(), not in the schema")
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
    the figure's schema together with what its check declares (:func:`validated_schema`; for
    a typed figure, its own schema and then its check's inputs, :func:`checked`).  The one
    door of every command that checks (verify, overlays, claims, the report); a
    :class:`~glidecli.spec.SpecError` at the key otherwise."""
    from ..figures import figure_def, figure_entry
    from ..spec import apply_schema

    fig = spec.figure(number)        # the loader admits only the report's figures
    definition = figure_def(number)
    if definition.schema.typed:
        entry = figure_entry(spec, number)
        checked(entry)
        return entry
    return apply_schema(fig, validated_schema(definition.schema, check_def(number)))


def checked(entry: FigureSpec) -> Checked[FigureSpec, Any]:
    """A typed figure's validated ``entry`` with its check's validation inputs read from the
    entry's ``validation`` mapping (by the class its check declares) and its check's
    conditions and budget applied, in the order declared; a SpecError at the key otherwise."""
    from ..spec import NoParams, read_section, rules_of, typed_value

    declared = check_def(entry.number)
    kind = declared.validation if isinstance(declared.validation, type) else NoParams
    if declared.validation and not isinstance(declared.validation, type):
        raise RuntimeError(f"figure {entry.number}: a typed figure's check declares its "
                           "validation inputs as a parameter class")
    inputs = typed_value(kind, read_section(entry, "validation", rules_of(kind)))
    subject: Checked[FigureSpec, Any] = Checked(entry, inputs)
    for step in declared.check:
        if callable(step):
            step(subject)
    if declared.budget is not None:
        declared.budget.enforce(subject)
    return subject


def check_subject(spec: Spec, number: int) -> FigureSpec | Checked[FigureSpec, Any]:
    """What the check and the overlay of figure ``number`` receive: a :class:`Checked` for a
    typed figure, the validated FigureSpec otherwise."""
    fig = validated_figure(spec, number)
    from ..figures import figure_def

    return checked(fig) if figure_def(number).schema.typed else fig


def overlay_curves(spec: Spec, number: int) -> list[Curve] | None:
    """The ``--overlay`` curves of figure ``number`` (its check's inputs validated first), or
    None where it has no overlay."""
    draw = overlay_function(number)
    return None if draw is None else list(draw(check_subject(spec, number), spec.constants))


def verify_figure(spec: Spec, number: int) -> list[Check]:
    """The Checks of one figure (a single explanatory row where it has no verify function).
    An :class:`~glidecli.motion.IntegrationError` becomes one failed row that names it."""
    from ..motion import IntegrationError

    subject = check_subject(spec, number)
    function = verify_function(number)
    if function is None:
        return [Check(number, "all", "-", None, None, note="no numerical check implemented")]
    try:
        checks = list(function(subject, spec.constants))
    except IntegrationError as err:
        return [Check(number, "all", "-", float("nan"), None, measure="error",
                      note=f"integration failed: {err}")]
    from .spherical import add_spherical

    return add_spherical(number, subject, spec.constants, checks)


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

