"""Checks of the closed forms against numerical integrations: ``glidecli verify`` and the
``--overlay`` curves, one module per section of the report, beside the figure builders.

For every curve family: *verification* (the closed form against a numerical integration of the
same simplified model: should agree to ~1e-8, anything worse is a bug) and *validation* (the
closed form against the unsimplified equations of motion from the same state: what the report's
approximation costs).  Every integration goes through :func:`glidecli.motion.integrate`; one
that fails becomes a failed check, never a number.

Register with ``@verifies(N, ..., validation=..., check=..., budget=..., spherical=...)``
(``(chk, constants) -> list[Check]``) and ``@overlays(N, ...)`` (``(chk, constants) ->
list[Curve]``).  A check declares what it needs and what it spends beside itself: the
``validation`` inputs of the figure's spec entry, as a frozen parameter class
(``validation=EntryState``, fields :func:`glidecli.inputs.validators.declared`), the
conditions on them (``check``), the evaluations its integrations may take together
(``budget``) and its rows' spherical-Earth column (``spherical``: a :class:`SphericalColumn`,
:mod:`glidecli.checks.spherical`).  The figure modules declare only family, grid, params and
their own conditions, validated without the checks (:func:`glidecli.figures.figure_entry`);
:func:`checked` then reads the check's inputs.  The check, its conditions, budget and
overlay receive a :class:`Checked`: the figure's validated entry and that second typed
value, which only the check sees.
"""
from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from importlib import import_module
from typing import TYPE_CHECKING, Any, Callable, Generic, NoReturn, TypeVar

from .. import SECTION_MODULES
from ..options import debugging
from ..results import Check, Curve

if TYPE_CHECKING:
    from ..spec import Constants, FigureSpec, Spec

VERIFICATION_LIMIT = 1e-7   # above this the closed form and its own model disagree: a bug
EVALUATIONS_PER_SECOND = 1e5   # right-hand-side evaluations an integration makes a second
# (Checked, constants) -> the rows of ``glidecli verify``; -> the --overlay curves
VerifyFunction = Callable[[Any, "Constants"], Iterable[Check]]
OverlayFunction = Callable[[Any, "Constants"], Sequence[Curve]]
# A condition on a Checked (raises its SpecError)
Condition = Callable[[Any], None]
# (Checked, constants, the column's keys) -> {(Check.family_value, Check.key): deviation}
SphericalFunction = Callable[[Any, "Constants", tuple[str, ...]], dict[tuple[float, str], float]]
F = TypeVar("F", bound=Callable[..., Any])
EntryT = TypeVar("EntryT", bound="FigureSpec")
InputsT = TypeVar("InputsT")


@dataclass(frozen=True)
class Checked(Generic[EntryT, InputsT]):
    """What a figure's check receives: the figure's validated entry (``entry``,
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
    their right-hand-side evaluations from the validated entry (its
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
class SphericalColumn:
    """The spherical-Earth column of a figure's verify rows (``Check.spherical``,
    :func:`glidecli.checks.spherical.add_spherical`): the rows that get a number, by their
    ``Check.key`` (with ``Check.family_value``), and ``compute(chk, constants, keys)``, their
    numbers measured on the spherical path."""
    compute: SphericalFunction
    keys: tuple[str, ...]


@dataclass(frozen=True)
class CheckDef:
    """A figure's check: its verify function, the class of the ``validation`` inputs it reads
    from the spec entry (its fields in the order they are checked and listed;
    :class:`~glidecli.spec.NoParams`: none), its conditions on them (``check``: callables
    ``(chk)`` run in order, after the figure's own), its :class:`Budget` (None: bounded by
    the validators) and its rows' :class:`SphericalColumn` (None: no such column)."""
    function: VerifyFunction | None = None
    validation: type[Any] | None = None
    check: tuple[Condition, ...] = ()
    budget: Budget | None = None
    spherical: SphericalColumn | None = None


NO_CHECK = CheckDef()
_VERIFY: dict[int, CheckDef] = {}
_OVERLAY: dict[int, OverlayFunction] = {}


def _register(table: dict[int, Any], kind: str, numbers: tuple[int, ...],
              entries: Mapping[int, CheckDef] | None = None) -> Callable[[F], F]:
    def register(function: F) -> F:
        for number in numbers:
            if number in table:
                raise RuntimeError(f"figure {number}: two {kind} functions")
            table[number] = (function if entries is None
                             else replace(entries[number], function=function))
        return function
    return register


def verifies(*numbers: int, validation: type[Any] | None = None,
             check: Condition | Sequence[Condition] = (),
             budget: Budget | None = None,
             spherical: SphericalColumn | Mapping[int, SphericalColumn] | None = None
             ) -> Callable[[F], F]:
    """Decorator: ``function(chk, constants) -> list[Check]`` checks figures ``numbers``.

    ``validation``: the frozen class of the inputs the check reads from the spec entry's
    ``validation`` mapping (the figure's schema declares none; None: no inputs); ``check``: a
    condition ``(chk)`` on them, or a sequence of conditions, run after the figure's own;
    ``budget``: the :class:`Budget` of its integrations together.  All are applied by
    :func:`checked` after the figure's own part and before any work.  ``spherical``: the
    :class:`SphericalColumn` of its rows, or {number: SphericalColumn} for every one of
    ``numbers`` where their keys differ (None: no spherical column)."""
    steps = tuple(check) if isinstance(check, (tuple, list)) else (check,)
    if isinstance(spherical, Mapping) and set(spherical) != set(numbers):
        raise RuntimeError(f"figures {numbers}: spherical columns for {sorted(spherical)}")
    columns = {n: spherical.get(n) if isinstance(spherical, Mapping) else spherical
               for n in numbers}
    return _register(_VERIFY, "verify", numbers,
                     {n: CheckDef(validation=validation, check=steps, budget=budget,
                                  spherical=columns[n]) for n in numbers})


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


def validated_figure(spec: Spec, number: int) -> FigureSpec:
    """The validated FigureSpec of figure ``number``: its own part (family, grid, params, its
    conditions: :func:`glidecli.figures.figure_entry`) and then its check's inputs
    (:func:`checked`).  The door of every command that checks (verify, overlays, claims, the
    report); a :class:`~glidecli.spec.SpecError` at the key otherwise."""
    return check_subject(spec, number).entry


def checked(entry: FigureSpec) -> Checked[FigureSpec, Any]:
    """The validated ``entry`` with its check's validation inputs read from the entry's
    ``validation`` mapping (by the class its check declares) and its check's conditions and
    budget applied, in the order declared; a SpecError at the key otherwise."""
    from ..spec import NoParams, read_section, rules_of, typed_value

    declared = check_def(entry.number)
    kind = declared.validation or NoParams
    inputs = typed_value(kind, read_section(entry, "validation", rules_of(kind)))
    subject: Checked[FigureSpec, Any] = Checked(entry, inputs)
    for step in declared.check:
        step(subject)
    if declared.budget is not None:
        declared.budget.enforce(subject)
    return subject


def check_subject(spec: Spec, number: int) -> Checked[FigureSpec, Any]:
    """What the check and the overlay of figure ``number`` receive (:class:`Checked`)."""
    from ..figures import figure_entry

    return checked(figure_entry(spec, number))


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

    return add_spherical(check_def(number).spherical, subject, spec.constants, checks)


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

