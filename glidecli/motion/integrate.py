"""The one door to the numerical integrator.

Every numerical integration of glidecli (verify, --overlay, claims, simulate) goes through
:func:`integrate`.  It owns the tolerance profiles, builds the events from named
:class:`Event` objects, and turns every run that did not really reach its end into an
:class:`IntegrationError`: solver failure (``sol.success`` false), a required event that did not
occur, an evaluation budget exhausted, a non-finite state.  A :class:`Trajectory` refuses to
evaluate its dense output outside the interval it integrated (no silent extrapolation).

A terminal event may stop the run only where a condition on the state holds (``stop_if``: an
apogee ends a run only at or above a ceiling): at its other occurrences the run resumes from
the event's state, one integration after the other, and the pieces are one :class:`Trajectory`
(its samples, events and dense output joined).

scipy.integrate is imported inside :func:`integrate`, so importing this module stays cheap.

The explicit Runge-Kutta methods (DOP853, RK45, RK23) are driven step by step here, by the
loop of ``solve_ivp`` with less machinery per step (the same solver object, so the same steps
and the same numbers, bit for bit): the right-hand side is called through one counting
function, the events are evaluated once per step (from one shared state computation where the
caller gives ``event_values``), and a step's dense output is built only when something
evaluates it (an event's root, the caller's Trajectory); a Trajectory evaluated at many t
evaluates DOP853's interpolants in one numpy pass (:class:`_Steps`, the same floats).  The
evaluation budget still counts the dense output's evaluations of every step, as
``solve_ivp``'s built them all: a budget ends the same runs as before.  Other methods, and
``t_eval``, go through ``solve_ivp`` itself.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

# The tolerance profiles, set here and nowhere else.  "tight*" check a closed form against its
# own model (verification, ~1e-10 agreement expected); "full"/"validation" run the unsimplified
# equations, whose deviation from a closed form is a percentage, so 1e-9 to 1e-11 is ample.
PROFILES = {
    "tight": {"method": "DOP853", "rtol": 1e-12, "atol": 1e-13},
    "tight_small": {"method": "DOP853", "rtol": 1e-12, "atol": 1e-14},   # states near 0
    "tight_dimensional": {"method": "DOP853", "rtol": 1e-12, "atol": 1e-9},   # ft, ft/s, s
    "full": {"method": "DOP853", "rtol": 1e-11, "atol": 1e-12},
    "overlay": {"method": "DOP853", "rtol": 1e-10, "atol": 1e-14},    # drawn, not measured
    "validation": {"method": "DOP853", "rtol": 1e-9, "atol": 1e-14},
}
DEFAULT_BUDGET = 2_000_000     # right-hand-side evaluations per integration
DEFAULT_SECONDS = 120.0        # CPU seconds of one integration (load does not count)
_CLOCK_EVERY = 512             # evaluations between two looks at the clock


class IntegrationError(RuntimeError):
    """A numerical integration that did not reach what it was asked for.  The message names
    what was integrated (``what``: figure, curve) and the reason."""

    def __init__(self, reason: str, what: str = "") -> None:
        self.reason, self.what = reason, what
        super().__init__(f"{what}: {reason}" if what else reason)


@dataclass(frozen=True)
class Event:
    """A named event g(t, y) = 0 of an integration.

    ``terminal``: stop there.  ``direction``: +1 rising, -1 falling, 0 both.  ``required``: the
    integration must meet it, else :class:`IntegrationError`.  ``stop_if`` (terminal events
    with a direction only): ``stop_if(t, y, *args)`` says at each occurrence whether it ends
    the run; where it does not, the run resumes from that state (the occurrence is recorded,
    and the event is armed again only past it)."""
    name: str
    function: Callable[..., float]      # g(t, y, *args)
    terminal: bool = False
    direction: float = 0.0
    required: bool = False
    stop_if: Callable[..., bool] | None = None


def event(name: str, function: Callable[..., float], terminal: bool = False,
          direction: float = 0.0, required: bool = False,
          stop_if: Callable[..., bool] | None = None) -> Event:
    """An :class:`Event` (the one factory of events)."""
    if stop_if is not None and not (terminal and direction in (1, -1, 1.0, -1.0)):
        raise ValueError(f"event '{name}': stop_if needs a terminal event with a direction")
    return Event(name, function, terminal, direction, required, stop_if)


class _BudgetExceeded(Exception):
    pass


class _SolverEvent:
    """An :class:`Event` as ``solve_ivp`` takes it: ``g(t, y, *args)`` carrying ``terminal``
    and ``direction``."""

    def __init__(self, ev: Event, offset: float = 0.0) -> None:
        self.function, self.terminal, self.direction = ev.function, ev.terminal, ev.direction
        self.offset = offset

    def __call__(self, t: float, y: np.ndarray, *args: Any) -> float:
        value = self.function(t, y, *args)
        return value - self.offset if self.offset else value


def _rearmed(ev: Event, t: float, y: np.ndarray, args: Sequence[Any]) -> _SolverEvent:
    """``ev`` for a run resumed at its own occurrence (t, y): its function shifted by its value
    there and one unit in the last place beyond, so that it starts on the far side of its zero
    (solve_ivp counts a step from exactly 0 as a crossing) and the same occurrence is not found
    again; the shift is a few 1e-16 of the function's scale."""
    value = float(ev.function(t, y, *args))
    return _SolverEvent(ev, value + math.ulp(value) if ev.direction < 0
                        else value - math.ulp(value))


class _Pieces:
    """The dense outputs of the integrations of one resumed run, as one function of t."""

    def __init__(self, pieces: list[tuple[float, float, Callable[..., np.ndarray]]]) -> None:
        self.pieces = pieces

    def __call__(self, t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        scalar = t.ndim == 0
        flat = np.atleast_1d(t)
        out: np.ndarray | None = None
        for lo, hi, dense in self.pieces:
            mask = (flat >= lo) & (flat <= hi)
            if mask.any():
                values = np.asarray(dense(flat[mask])).reshape(-1, int(mask.sum()))
                if out is None:
                    out = np.empty((values.shape[0], flat.size))
                out[:, mask] = values
        assert out is not None
        return out[:, 0] if scalar else out


@dataclass
class Trajectory:
    """The result of :func:`integrate`: samples, named events and a guarded dense output."""
    t: np.ndarray
    y: np.ndarray
    # name -> (times, states) arrays, in order of occurrence
    events: dict[str, tuple[np.ndarray, np.ndarray]]
    terminated_by: str | None         # the terminal event that ended the run, or None
    what: str = ""
    evaluations: int = 0
    _dense: Callable[[np.ndarray], np.ndarray] | None = field(default=None, repr=False)

    @property
    def t_final(self) -> float:
        return float(self.t[-1])

    @property
    def y_final(self) -> np.ndarray:
        return self.y[:, -1]

    def occurred(self, name: str) -> bool:
        return len(self.events[name][0]) > 0

    def first(self, name: str) -> tuple[float, np.ndarray]:
        """(t, state) of the first occurrence of event ``name``; IntegrationError if none."""
        times, states = self.events[name]
        if not len(times):
            raise IntegrationError(f"event '{name}' did not occur", self.what)
        return float(times[0]), states[0]

    def __call__(self, t: ArrayLike) -> np.ndarray:
        """The dense-output state at times ``t`` (inside the integrated interval only)."""
        if self._dense is None:
            raise IntegrationError("no dense output was asked for", self.what)
        t = np.asarray(t, dtype=float)
        lo, hi = sorted((float(self.t[0]), float(self.t[-1])))
        slack = 1e-12 * max(1.0, abs(lo), abs(hi))
        if t.size and (np.min(t) < lo - slack or np.max(t) > hi + slack):
            raise IntegrationError(f"dense output asked at t outside the integrated interval "
                                   f"[{lo:.6g}, {hi:.6g}]", self.what)
        return self._dense(np.clip(t, lo, hi))


def integrate(rhs: Callable[..., Any], t_span: Sequence[float], y0: ArrayLike, *,
              args: Sequence[Any] = (), events: Sequence[Event] = (), profile: str = "tight",
              dense: bool = False, what: str = "", max_step: float = math.inf,
              budget: int = DEFAULT_BUDGET, seconds: float = DEFAULT_SECONDS,
              require_terminal: bool = False, t_eval: ArrayLike | None = None,
              event_values: Callable[..., Sequence[float]] | None = None,
              **overrides: Any) -> Trajectory:
    """Integrate ``y' = rhs(t, y, *args)`` over ``t_span`` from ``y0``; a :class:`Trajectory`.

    Parameters
    ----------
    profile : str
        A key of :data:`PROFILES` (method and tolerances); ``overrides`` may replace single
        settings (e.g. ``rtol``) for a documented reason.
    events : sequence of Event
        Named events; each ``required`` one must occur.
    require_terminal : bool
        The run must end on a terminal event, not at the end of ``t_span``.
    budget : int
        Largest number of right-hand-side evaluations; past it, IntegrationError.
    seconds : float
        Largest CPU time of the integration, in seconds of this process's work (a stiff
        problem can spend minutes inside its evaluation budget); past it, IntegrationError.
    event_values : callable, optional
        ``event_values(t, y, *args)`` -> the values of all ``events``' functions at (t, y), in
        their order and equal to them bit for bit (one computation of what they share,
        evaluated once per step); the events' own functions still find their roots.

    Raises
    ------
    IntegrationError
        Whenever the solver reports failure, the budget is exhausted, the state stops being
        finite, a required event did not occur, or no terminal event ended a run that needed one.
    """
    import time

    from scipy.integrate import solve_ivp

    settings = dict(PROFILES[profile])
    settings.update(overrides)
    count = [0]
    deadline = time.process_time() + seconds
    method = _stepped_method(settings["method"]) if t_eval is None else None
    args = tuple(args)

    def counted(t: float, y: np.ndarray, *a: Any) -> Any:
        count[0] += 1
        if count[0] > budget:
            raise _BudgetExceeded(f"more than {budget:,} evaluations of the equations (stiff or "
                                  "endless run)")
        if count[0] % _CLOCK_EVERY == 0 and time.process_time() > deadline:
            raise _BudgetExceeded(f"more than {seconds:g} s of work after {count[0]:,} "
                                  "evaluations of the equations (a stiff run)")
        return rhs(t, y, *a)

    def charge(n: int) -> None:
        """Count ``n`` evaluations not made (a dense output built only when used)."""
        count[0] += n
        if count[0] > budget:
            raise _BudgetExceeded(f"more than {budget:,} evaluations of the equations (stiff or "
                                  "endless run)")

    def solver_fun(t: float, y: np.ndarray) -> np.ndarray:
        """The solver's right-hand side: :func:`counted` without solve_ivp's wrappers."""
        n = count[0] = count[0] + 1
        if n > budget or n % _CLOCK_EVERY == 0:
            count[0] -= 1
            return np.asarray(counted(t, y, *args), dtype=float)
        return np.asarray(rhs(t, y, *args), dtype=float)

    def plain_fun(t: float, y: np.ndarray) -> np.ndarray:
        """The right-hand side of a dense output built after its step (not counted)."""
        return np.asarray(rhs(t, y, *args), dtype=float)

    names = [ev.name for ev in events]
    wrapped = [_SolverEvent(ev) for ev in events]
    start, state = float(t_span[0]), np.asarray(y0, dtype=float)
    segments: list[Any] = []
    sol: Any
    while True:
        window = t_eval if t_eval is None or not segments else _window(t_eval, start,
                                                                       t_span[1])
        try:
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                if method is None:
                    sol = solve_ivp(counted, (start, t_span[1]), state, args=args,
                                    events=wrapped or None, dense_output=dense,
                                    max_step=max_step, t_eval=window, **settings)
                else:
                    sol = _stepped(method, solver_fun, plain_fun, charge, (start, t_span[1]),
                                   state, args, wrapped, event_values, dense,
                                   dict(settings, max_step=max_step))
        except _BudgetExceeded as exceeded:
            raise IntegrationError(str(exceeded), what) from None
        if not sol.success:
            raise IntegrationError(f"the integrator failed: {sol.message}", what)
        if not np.all(np.isfinite(sol.y)):
            raise IntegrationError("the state became non-finite", what)
        segments.append(sol)
        k = _stopped_by(sol, events)
        stop_if = None if k is None else events[k].stop_if
        if k is None or stop_if is None:
            break
        start, state = float(sol.t_events[k][-1]), np.asarray(sol.y_events[k][-1])
        if stop_if(start, state, *args):
            break
        if len(segments) > _MAX_RESUMES:
            raise IntegrationError(f"event '{events[k].name}' occurred more than "
                                   f"{_MAX_RESUMES} times without ending the run", what)
        wrapped = [_rearmed(ev, start, state, args) if j == k else _SolverEvent(ev)
                   for j, ev in enumerate(events)]
    last = segments[-1]
    if len(segments) == 1:
        found = {name: (np.asarray(last.t_events[k]), np.asarray(last.y_events[k]))
                 for k, name in enumerate(names)}
    else:
        found = {name: (np.concatenate([np.asarray(s.t_events[k]) for s in segments]),
                        _stacked([s.y_events[k] for s in segments], len(state)))
                 for k, name in enumerate(names)}
    k = _stopped_by(last, events)
    terminated = None if k is None else events[k].name
    for ev in events:
        if ev.required and not len(found[ev.name][0]):
            raise IntegrationError(f"the expected event '{ev.name}' did not occur by "
                                   f"t = {last.t[-1]:.6g}", what)
    if require_terminal and terminated is None:
        terminals = ", ".join(e.name for e in events if e.terminal)
        raise IntegrationError(f"no terminal event ({terminals}) "
                               f"occurred by the end t = {last.t[-1]:.6g}", what)
    if len(segments) == 1:
        return Trajectory(last.t, last.y, found, terminated, what, count[0],
                          last.sol if dense else None)
    t = np.concatenate([s.t for s in segments])
    y = np.concatenate([s.y for s in segments], axis=1)
    pieces = _Pieces([(s.sol.t_min, s.sol.t_max, s.sol)
                      for s in segments]) if dense else None
    if t_eval is None:             # each resumed piece starts at the previous one's end
        keep = np.concatenate([[True], np.diff(t) != 0])
        t, y = t[keep], y[:, keep]
    return Trajectory(t, y, found, terminated, what, count[0], pieces)


_MAX_RESUMES = 1000     # occurrences of a stop_if event that did not end the run


def _window(t_eval: ArrayLike, start: float, end: float) -> np.ndarray:
    """The points of ``t_eval`` that a resumed piece from ``start`` to ``end`` gives (not its
    start: the previous piece ended there)."""
    points = np.asarray(t_eval, dtype=float)
    lo, hi = sorted((start, float(end)))
    return points[(points >= lo) & (points <= hi) & (points != start)]


def _stopped_by(sol: Any, events: Sequence[Event]) -> int | None:
    """The index of the terminal event that ended ``sol`` (a terminal event's occurrence
    ends the integration, so at most one has occurred), or None."""
    if sol.status != 1:
        return None
    for k, ev in enumerate(events):
        if ev.terminal and len(sol.t_events[k]):
            return k
    return None


def _stacked(states: list[Any], n: int) -> np.ndarray:
    arrays = [np.asarray(s) for s in states if len(s)]
    return np.concatenate(arrays) if arrays else np.empty((0, n))


# --------------------------------------------------------------------------- the stepped loop
# solve_ivp's loop (scipy.integrate._ivp.ivp, scipy 1.15-1.17) for the explicit Runge-Kutta
# methods, step for step: the same solver object takes the same steps, the events are found
# by the same root finder on the same interpolants, so every float is the same.

# The scipy releases whose solve_ivp loop and solver state the stepped loop reproduces (its
# lazy dense output replays the solver's attributes): with another release solve_ivp drives
# every method, the slower path, never a loop that may have drifted from scipy's own.
STEPPED_SCIPY = ((1, 15), (1, 17))


def _scipy_release(version: str) -> tuple[int, int] | None:
    """(major, minor) of a scipy version string, or None if it is not of that form."""
    parts = version.split(".")
    try:
        return int(parts[0]), int(parts[1])
    except (IndexError, ValueError):
        return None


def _stepped_method(method: Any) -> Any:
    """The scipy solver class of an explicit Runge-Kutta ``method`` (name or class), or None
    (another method, or a scipy release outside :data:`STEPPED_SCIPY`: solve_ivp drives it)."""
    import scipy
    from scipy.integrate import DOP853, RK23, RK45

    release = _scipy_release(scipy.__version__)
    if release is None or not STEPPED_SCIPY[0] <= release <= STEPPED_SCIPY[1]:
        return None
    classes = {"DOP853": DOP853, "RK45": RK45, "RK23": RK23}
    if isinstance(method, str):
        return classes.get(method)
    return method if method in classes.values() else None


@dataclass
class _Run:
    """What :func:`integrate` reads of a ``solve_ivp`` result, from :func:`_stepped`."""
    t: np.ndarray
    y: np.ndarray
    sol: Any
    t_events: list[np.ndarray] | None
    y_events: list[np.ndarray] | None
    status: int
    message: str
    success: bool


class _LazyDense:
    """The dense output of one accepted step, built when first evaluated: the solver's state
    after the step (its stages copied), replayed into a solver object of the same class whose
    own ``dense_output`` builds the interpolant (the solver's code, so its numbers)."""

    __slots__ = ("cls", "fun", "state", "built")

    def __init__(self, solver: Any, fun: Callable[..., np.ndarray]) -> None:
        self.cls, self.fun, self.built = type(solver), fun, None
        self.state: tuple[Any, ...] | None
        stages = getattr(solver, "K_extended", None)
        self.state = (solver.t_old, solver.t, solver.y, solver.y_old, solver.f,
                      solver.h_previous, solver.n, solver.K.shape[0],
                      (solver.K if stages is None else stages).copy())

    def __call__(self, t: Any) -> np.ndarray:
        return self.build()(t)

    def build(self) -> Any:
        """The step's interpolant (built on the first call)."""
        if self.built is None:
            assert self.state is not None
            t_old, t_new, y, y_old, f, h, n, rows, stages = self.state
            replay = object.__new__(self.cls)
            replay.t_old, replay.t, replay.y, replay.y_old, replay.f = t_old, t_new, y, y_old, f
            replay.h_previous, replay.n, replay.fun = h, n, self.fun
            replay.K_extended, replay.K = stages, stages[:rows]
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                self.built = replay.dense_output()
            self.state = None
        return self.built


class _Steps:
    """The dense output of a stepped run: ``OdeSolution(ts, interpolants)`` (its attributes
    t_min, t_max; its choice of the step of each t), which evaluates DOP853's interpolants at
    many t in one pass of numpy instead of one call per step: each point the same operations
    on the same numbers as its step's own interpolant (``Dop853DenseOutput``'s polynomial in
    x = (t - t_old) / h, element by element), so the same floats.  A scalar t, and the other
    methods' interpolants, go to the OdeSolution itself."""

    def __init__(self, ts: np.ndarray, interpolants: list[Any]) -> None:
        from scipy.integrate import OdeSolution

        self.solution = OdeSolution(ts, interpolants)
        self.t_min, self.t_max = self.solution.t_min, self.solution.t_max
        self.interpolants = interpolants
        self.coefficients: np.ndarray | None = None     # per step: F, then y_old, t_old, h
        self.ready = np.zeros(len(interpolants), dtype=bool)

    def _segments(self, t: np.ndarray) -> np.ndarray:
        """OdeSolution.__call__'s step of each t."""
        sol = self.solution
        segments = np.searchsorted(sol.ts_sorted, t, side=sol.side) - 1
        segments[segments < 0] = 0
        segments[segments > sol.n_segments - 1] = sol.n_segments - 1
        return segments if sol.ascending else sol.n_segments - 1 - segments

    def __call__(self, t: Any) -> np.ndarray:
        from scipy.integrate._ivp.rk import Dop853DenseOutput

        t = np.asarray(t)
        if t.ndim != 1 or not t.size or not self.interpolants:
            return self.solution(t)
        segments = self._segments(t)
        wanted = np.unique(segments)
        missing = wanted[~self.ready[wanted]]
        for k in missing:
            piece = self.interpolants[k]
            built = piece.build() if isinstance(piece, _LazyDense) else piece
            if type(built) is not Dop853DenseOutput:
                return self.solution(t)
            F = built.F
            if self.coefficients is None:
                rows, n = F.shape
                self.coefficients = np.empty((len(self.interpolants), rows + 3, n))
            c = self.coefficients
            c[k, :-3], c[k, -3] = F, built.y_old
            c[k, -2], c[k, -1] = built.t_old, built.h
            self.ready[k] = True
        assert self.coefficients is not None
        c = self.coefficients[segments]
        x = ((t - c[:, -2, 0]) / c[:, -1, 0])[:, None]
        y = np.zeros((len(t), c.shape[2]))
        for i, row in enumerate(range(c.shape[1] - 4, -1, -1)):
            y += c[:, row]
            if i % 2 == 0:
                y *= x
            else:
                y *= 1 - x
        y += c[:, -3]
        return y.T


def _dense_evaluations(solver: Any) -> int:
    """Right-hand-side evaluations of the solver's dense output of its last step."""
    if solver.t == solver.t_old:
        return 0
    stages = getattr(solver, "K_extended", None)
    return 0 if stages is None else stages.shape[0] - solver.K.shape[0]


def _active(g: Sequence[float], g_new: Sequence[float],
            directions: Sequence[float]) -> list[int]:
    """solve_ivp's find_active_events on Python floats: the events whose function changed
    sign (or reached zero) in their direction over the step."""
    out = []
    for k, (a, b, d) in enumerate(zip(g, g_new, directions)):
        up = a <= 0 and b >= 0
        down = a >= 0 and b <= 0
        if (up and d > 0) or (down and d < 0) or ((up or down) and d == 0):
            out.append(k)
    return out


def _stepped(method: Any, fun: Callable[..., np.ndarray], plain: Callable[..., np.ndarray],
             charge: Callable[[int], None], t_span: tuple[float, float], y0: np.ndarray,
             args: tuple[Any, ...], events: list[_SolverEvent],
             event_values: Callable[..., Sequence[float]] | None, dense: bool,
             options: dict[str, Any]) -> _Run:
    """``solve_ivp(fun, t_span, y0, method, dense_output=dense, events=events, args=args,
    **options)`` for an explicit Runge-Kutta ``method``, as :class:`_Run`."""
    from scipy.optimize import brentq

    options = {key: value for key, value in options.items() if key != "method"}
    t0, tf = map(float, t_span)
    solver = method(fun, t0, y0, tf, vectorized=False, **options)
    solver.fun = fun            # past its first evaluations: without the solver's wrappers
    ts: list[Any] = [t0]
    ys: list[Any] = [y0]
    interpolants: list[Any] = []
    eps4 = 4 * float(np.finfo(float).eps)

    def values(t: Any, y: np.ndarray) -> list[float]:
        if event_values is None:
            return [ev(t, y, *args) for ev in events]
        return [v - ev.offset if ev.offset else v
                for v, ev in zip(event_values(t, y, *args), events)]

    t_events: list[list[Any]] = [[] for _ in events]
    y_events: list[list[Any]] = [[] for _ in events]
    if events:
        directions = [float(ev.direction) for ev in events]
        max_events = np.array([1.0 if ev.terminal else np.inf for ev in events])
        event_count = np.zeros(len(events))
        g = values(t0, y0)
    status = None
    message = None
    while status is None:
        message = solver.step()
        if solver.status == "finished":
            status = 0
        elif solver.status == "failed":
            status = -1
            break
        t_old, t, y = solver.t_old, solver.t, solver.y
        sol: Any = None
        if dense:
            charge(_dense_evaluations(solver))
            sol = _LazyDense(solver, plain)
            interpolants.append(sol)
        if events:
            g_new = values(t, y)
            active = _active(g, g_new, directions)
            if active:
                if sol is None:
                    sol = solver.dense_output()
                found = np.asarray(active)
                event_count[found] += 1
                roots = np.asarray([brentq(lambda s, ev=events[k], sol=sol: ev(s, sol(s), *args),
                                           t_old, t, xtol=eps4, rtol=eps4) for k in active])
                terminate = False
                if np.any(event_count[found] >= max_events[found]):
                    order = np.argsort(roots) if t > t_old else np.argsort(-roots)
                    found, roots = found[order], roots[order]
                    last = np.nonzero(event_count[found] >= max_events[found])[0][0]
                    found, roots = found[:last + 1], roots[:last + 1]
                    terminate = True
                for k, te in zip(found, roots):
                    t_events[k].append(te)
                    y_events[k].append(sol(te))
                if terminate:
                    status = 1
                    t = roots[-1]
                    y = sol(t)
            g = g_new
        if not (len(ts) > 1 and ts[-1] == t and dense):
            ts.append(t)
            ys.append(y)
        elif interpolants:
            interpolants.pop()
    messages = {0: "The solver successfully reached the end of the integration interval.",
                1: "A termination event occurred."}
    t_array = np.array(ts)
    return _Run(t_array, np.vstack(ys).T, _Steps(t_array, interpolants) if dense else None,
                [np.asarray(te) for te in t_events] if events else None,
                [np.asarray(ye) for ye in y_events] if events else None,
                status, messages.get(status, message or ""), status >= 0)
