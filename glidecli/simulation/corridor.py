"""The entry corridor of a case: for its vehicle and entry speed, the *set* of entry
flight-path angles whose entry is captured (does not skip back out through the ceiling) and
whose peak load factor stays at or below N g, on the flat and the spherical model and in
closed form.  The set may be one interval, several, or none.

The search (each angle is one run of :func:`.run.run_model`: the case's own equations,
events and tolerances; an apogee at or above the ceiling is a skip-out):

1. :data:`GRID_POINTS` angles, log-spaced in |gamma| from :data:`SHALLOWEST_DEG` to
   :data:`STEEPEST_DEG` (neighbours :data:`GRID_STEP_PCT` % apart), each classified as
   ``skip`` (skips out), ``within`` (captured, peak load <= N) or ``over`` (captured, peak
   load > N);
2. every change of class between two neighbours is an edge, found inside its bracket: a skip
   flip by bisection on "skips out" to :data:`ANGLE_TOL_DEG`, a load edge by Brent's method
   on peak load - N (to 1e-12 deg); an angle probed on the way whose class differs from both
   ends of its bracket opens a bracket of its own, so nothing the search has seen is lost;
3. the captured intervals are the runs of ``within`` between the edges.

Each edge is named for its two sides (shallower | steeper): ``overshoot`` (skip | within: a
shallower entry skips out), ``undershoot`` (within | over: a steeper entry exceeds N),
``skip_band_start`` (within or over | skip: steeper entries skip out), ``skip_band_end``
(skip | over), ``load_band_end`` (over | within).  An interval that reaches the end of the
search is bounded there by a ``search_limit``, not by a boundary: its width is then not
known, only a lower bound.  A band of another class narrower than the grid's step between
two neighbours of the same class can be missed (the step is stated in the outputs).

The closed forms (the report's): the peak load factor of Sec. 5.3 (Eq. 74, zero lift) or of
Sec. 5.4 (Eq. 98, with lift) at each angle, and Sec. 5.4's skip condition (K_L > 1 + C, E21:
an entry whose skip path clears the ground skips out; every entry without lift is captured),
searched on the same grid; where Sec. 5.4 calls every entry a skip, the angle where its peak
load is N is still given (``load_limit``), the report's estimate of the undershoot boundary.

The second-order theory (model ``second_order``: Chapman's Eq. C8 over the spherical planet,
:mod:`.second_order`), searched on the same grid with the same root-finders: at each angle
its peak load factor, and its skip-out (its solution stopped by ``ceiling``: the density back
at the ceiling's, Chapman's "Z returns to Z1", before any other stop: one pulse only).  Every
edge and search limit of it carries the theory's domain verdict at its angle
(:func:`.second_order.judge`: ``inside`` True, False or None, and the sentence in its note),
so that a boundary outside the theory's measured domain is seen as such.  Where the theory
cannot be evaluated (no atmosphere, a homogeneous one) its corridor is "not determined", the
reason said.

Every search is bounded: at most :data:`MAX_RUNS` integrations and :data:`MAX_SECONDS` of work
per model; a search that ends early is a note, and an empty corridor is a result, not an
error.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, Callable, Sequence

from .. import SIMULATE_DPI

if TYPE_CHECKING:
    from .case import Case, Units

SHALLOWEST_DEG = 0.25
STEEPEST_DEG = 89.0
GRID_POINTS = 121
GRID_DEG = tuple(-SHALLOWEST_DEG * (STEEPEST_DEG / SHALLOWEST_DEG) ** (k / (GRID_POINTS - 1))
                 for k in range(GRID_POINTS))
GRID_STEP_PCT = 100.0 * ((STEEPEST_DEG / SHALLOWEST_DEG) ** (1.0 / (GRID_POINTS - 1)) - 1.0)
ANGLE_TOL_DEG = 1e-7
LOAD_TOL_DEG = 1e-12
JUMP_TOL = 1e-6         # a load edge whose peak load is further from N is a jump, said so
JUMP_STEP_DEG = 1e-9
MAX_RUNS = 600
MAX_SECONDS = 120.0

SKIP, WITHIN, OVER, NONE = "skip", "within", "over", "none"
EDGE_KINDS = {(SKIP, WITHIN): "overshoot", (WITHIN, OVER): "undershoot",
              (WITHIN, SKIP): "skip_band_start", (OVER, SKIP): "skip_band_start",
              (SKIP, OVER): "skip_band_end", (OVER, WITHIN): "load_band_end"}
EDGE_NAMES = {"overshoot": "overshoot", "undershoot": "undershoot",
              "skip_band_start": "skip band start", "skip_band_end": "skip band end",
              "load_band_end": "load band end", "search_limit": "search limit",
              "load_limit": "load limit", "closed_form_edge": "closed-form edge",
              "no_solution_edge": "no-solution edge"}
MODEL_NAMES = {"flat": "flat", "spherical": "spherical", "closed_form": "closed form",
               "second_order": "second order"}
HEADER = ("boundary", "model", "gamma_deg", "peak_load_factor_g", "skipped_out", "shallower",
          "steeper", "bracket_deg", "interval", "from_deg", "from_edge", "to_deg", "to_edge",
          "width_deg", "width_at_least_deg", "second_order_in_domain", "note")
DOMAIN_WORDS = {True: "inside its domain", False: "outside its domain",
                None: "domain not judged"}


class SearchExhausted(Exception):
    """The budget of one model's search is spent."""


@dataclass
class Boundary:
    """One edge of the corridor's classes: its kind (see the module docstring), its model,
    the angle [deg] (the captured side of a skip flip), the peak load factor there [g],
    whether that entry skips out, the classes on its shallower and steeper sides, and
    ``bracket``: the other side of the final bracket (a skip flip: within ANGLE_TOL_DEG);
    ``inside``: the second-order theory's domain verdict at the angle (its model only: True,
    False, or None where not judged; its sentence is in ``note``)."""
    kind: str
    model: str
    gamma_deg: float = math.nan
    peak_load: float = math.nan
    skipped: bool | None = None
    note: str = ""
    bracket: float = math.nan
    shallower: str = ""
    steeper: str = ""
    inside: bool | None = None


@dataclass
class Interval:
    """One captured interval of a model: ``index`` (1, 2, ... from the shallowest), its
    shallow and steep ends (a :class:`Boundary`; kind ``search_limit`` at the end of the
    search), ``width`` [deg] only between two boundaries found (NaN otherwise), and
    ``at_least`` [deg]: the width up to a search limit, a lower bound (NaN otherwise)."""
    model: str
    index: int
    shallow: Boundary
    steep: Boundary
    width: float = math.nan
    at_least: float = math.nan
    note: str = ""


@dataclass
class Corridor:
    """The corridor of a case: the edges found, the captured intervals per model (none: no
    corridor, with its reason in ``empty``), the classified samples (for the plot) and notes."""
    max_load: float
    boundaries: list[Boundary] = field(default_factory=list)
    intervals: list[Interval] = field(default_factory=list)
    # model -> [(gamma_deg, load, skipped)], every angle probed
    samples: dict[str, list[tuple[float, float, bool | None]]] = field(default_factory=dict)
    empty: dict[str, str] = field(default_factory=dict)      # model -> why no corridor
    undetermined: dict[str, str] = field(default_factory=dict)   # model -> why not known
    sections: list[str] = field(default_factory=list)   # the closed forms used
    notes: list[str] = field(default_factory=list)
    models: list[str] = field(default_factory=list)
    grid: tuple[float, ...] = ()        # the angles searched first [deg]

    def of(self, model: str) -> list[Interval]:
        """The captured intervals of ``model``, shallowest first."""
        return [i for i in self.intervals if i.model == model]


@dataclass(frozen=True)
class _Sample:
    gamma: float
    load: float
    skipped: bool
    cls: str


class _Probe:
    """Classified runs of one model at chosen entry angles, cached, within the budget."""

    def __init__(self, case, model, max_load):
        self.case, self.model, self.max_load = case, model, max_load
        self.runs, self.cache = 0, {}
        self.deadline = time.process_time() + MAX_SECONDS
        self.skip_root: Callable[[float], float] | None = None

    def evaluate(self, gamma_deg):
        """(peak load [g], skips out) at ``gamma_deg``."""
        from .run import run_model

        run = run_model(at_angle(self.case, gamma_deg), self.model, samples=2)
        return run.peak["load"], run.terminated_by == "ceiling"

    def __call__(self, gamma_deg):
        if gamma_deg in self.cache:
            return self.cache[gamma_deg]
        if self.runs >= MAX_RUNS or time.process_time() > self.deadline:
            raise SearchExhausted(f"{self.model}: the corridor search stopped after "
                                  f"{self.runs} runs (its budget: {MAX_RUNS} runs, "
                                  f"{MAX_SECONDS:g} s of work)")
        self.runs += 1
        load, skipped = self.evaluate(gamma_deg)
        if skipped:
            cls = SKIP
        elif not math.isfinite(load):
            cls = NONE
        else:
            cls = WITHIN if load <= self.max_load else OVER
        sample = _Sample(gamma_deg, load, skipped, cls)
        self.cache[gamma_deg] = sample
        return sample


class _ClosedFormProbe(_Probe):
    """The closed forms at chosen angles: the peak load of the closed form that
    :func:`.closed_form.predict` chooses, and Sec. 5.4's skip condition (with lift in the
    exponential atmosphere; without lift nothing skips)."""

    def __init__(self, case, max_load):
        super().__init__(case, "closed_form", max_load)
        self.sections: list[str] = []
        if case.E > 0 and case.atmosphere.kind == "exponential":
            from ..solver import skip as s54
            from .closed_form import groups

            G = groups(case)

            def margin(g):
                return float(s54.ground_clearance_margin(math.radians(g), G["K_L"], G["eta1"]))

            self.skip_root = margin

    def evaluate(self, gamma_deg):
        from .closed_form import predict

        try:
            pred = predict(at_angle(self.case, gamma_deg))
            load = float(pred.values["peak_load"])
            if pred.section and math.isfinite(load) and pred.section not in self.sections:
                self.sections.append(pred.section)
        except (ValueError, ArithmeticError):
            load = math.nan
        skipped = self.skip_root is not None and self.skip_root(gamma_deg) > 0
        return (load if math.isfinite(load) else math.nan), skipped


class _SecondOrderProbe(_Probe):
    """Chapman's second-order solution at chosen angles (:func:`.second_order.
    predict_second_order`, the ``second_order`` column's own): its peak load factor, and a
    skip-out where its solution stops at ``ceiling`` (one pulse only); the domain verdict at
    each angle kept for the edges (``verdicts``: angle -> (inside, sentence))."""

    def __init__(self, case, max_load):
        super().__init__(case, "second_order", max_load)
        self.verdicts: dict[float, tuple[bool | None, str]] = {}

    def evaluate(self, gamma_deg):
        from .second_order import predict_second_order, sentence

        so = predict_second_order(at_angle(self.case, gamma_deg))
        if not so.evaluated:            # no solution at this angle: its notes say why
            self.verdicts[gamma_deg] = (None, "; ".join(so.notes))
            return math.nan, False
        self.verdicts[gamma_deg] = (so.inside, sentence(so))
        return float(so.values["peak_load"]), so.stop == "ceiling"


def at_angle(case: Case, gamma_deg: float) -> Case:
    """``case`` entered at ``gamma_deg`` (descending): its default ceiling is the entry
    altitude, as for any descending entry."""
    ceiling = case.ceiling if case.ceiling_given else case.h1
    return replace(case, gamma1=math.radians(gamma_deg), ceiling=ceiling)


class _Interrupted(Exception):
    """Brent's method met an angle whose class is neither of its bracket's."""

    def __init__(self, sample):
        self.sample = sample


def _edges(probe, a, b):
    """Every edge between the samples ``a`` (shallower) and ``b`` (steeper) of different
    classes, as :class:`Boundary` objects, shallowest first."""
    if a.cls == b.cls:
        return []
    if SKIP in (a.cls, b.cls):
        return _skip_edges(probe, a, b)
    if NONE in (a.cls, b.cls):
        return _class_edges(probe, a, b)
    return _load_edges(probe, a, b)


def _skip_edges(probe, a, b):
    """A skip flip: bisection on "skips out" (or Brent's method on the closed form's skip
    margin); the brackets the probes open on the way are searched too."""
    pending = []
    if probe.skip_root is not None:           # the closed form's margin: continuous
        from scipy.optimize import brentq

        root = brentq(probe.skip_root, b.gamma, a.gamma, xtol=LOAD_TOL_DEG, rtol=1e-15)
        captured_end = b if a.skipped else a
        toward = math.copysign(min(ANGLE_TOL_DEG, 0.5 * abs(captured_end.gamma - root)),
                               captured_end.gamma - root)
        near, far = probe(root + toward), probe(root - toward)
        if near.cls != captured_end.cls and not near.skipped:
            pending.append((near, captured_end) if captured_end is b else (captured_end, near))
        a, b = (far, near) if captured_end is b else (near, far)
    while abs(a.gamma - b.gamma) > ANGLE_TOL_DEG:
        m = probe(0.5 * (a.gamma + b.gamma))
        if m.skipped == a.skipped:
            if m.cls != a.cls:
                pending.append((a, m))
            a = m
        else:
            if m.cls != b.cls:
                pending.append((m, b))
            b = m
    captured, skipping = (b, a) if a.skipped else (a, b)
    edge = Boundary(EDGE_KINDS.get((a.cls, b.cls), "closed_form_edge"), probe.model,
                    captured.gamma, captured.load, False, bracket=skipping.gamma,
                    shallower=a.cls, steeper=b.cls)
    found = [edge]
    for lo, hi in pending:
        found += _edges(probe, lo, hi)
    return sorted(found, key=lambda e: abs(e.gamma_deg))


def _load_edges(probe, a, b):
    """A load edge between two captured samples: Brent's method on peak load - N; a probe
    that skips out splits the bracket in two."""
    from scipy.optimize import brentq

    def excess(g):
        s = probe(g)
        if s.cls not in (WITHIN, OVER):
            raise _Interrupted(s)
        return s.load - probe.max_load

    try:
        root = brentq(excess, b.gamma, a.gamma, xtol=LOAD_TOL_DEG, rtol=1e-15, maxiter=200)
    except _Interrupted as hit:
        return _edges(probe, a, hit.sample) + _edges(probe, hit.sample, b)
    at = probe(root)
    return [Boundary(EDGE_KINDS[(a.cls, b.cls)], probe.model, root, at.load, at.skipped,
                     shallower=a.cls, steeper=b.cls, note=_jump(probe, root, at))]


def _jump(probe, root, at):
    """The note of a load edge: empty where its peak load is N (to :data:`JUMP_TOL`), else
    one naming the jump across N that Brent's method converged to (a guard: a model whose peak
    load is discontinuous in the entry angle, as the second-order theory's over us1976 was with
    the local scale height at its peak, must not give a root that is none)."""
    if abs(at.load / probe.max_load - 1.0) <= JUMP_TOL:
        return ""
    sides = [probe(root + step).load for step in (JUMP_STEP_DEG, -JUMP_STEP_DEG)]
    return (f"not a root: the peak load jumps across {probe.max_load:g} g here, from "
            f"{sides[0]:.6g} to {sides[1]:.6g} g (shallower, steeper by {JUMP_STEP_DEG:g} "
            "deg): no angle nearby has it exactly")


def _class_edges(probe, a, b):
    """An edge where the closed form (or the second-order theory) stops (or starts) giving a
    value: bisection."""
    while abs(a.gamma - b.gamma) > ANGLE_TOL_DEG:
        m = probe(0.5 * (a.gamma + b.gamma))
        if m.cls == a.cls:
            a = m
        elif m.cls == b.cls:
            b = m
        else:
            return _edges(probe, a, m) + _edges(probe, m, b)
    defined = a if a.cls != NONE else b
    kind, what = (("closed_form_edge", "the closed form") if probe.model == "closed_form"
                  else ("no_solution_edge", "the second-order theory"))
    return [Boundary(kind, probe.model, defined.gamma, defined.load,
                     defined.skipped, note=f"{what} gives no peak load beyond",
                     bracket=(b if defined is a else a).gamma, shallower=a.cls,
                     steeper=b.cls)]


def _search(probe, result):
    """The grid, its edges and the captured intervals of one probe's model."""
    model = probe.model
    grid = []
    try:
        grid = [probe(g) for g in GRID_DEG]
        edges = []
        for a, b in zip(grid, grid[1:]):
            edges += _edges(probe, a, b)
    except SearchExhausted as stop:
        result.undetermined[model] = f"not determined: {stop}"
        edges = []
    result.samples[model] = sorted(((s.gamma, s.load, s.skipped)
                                    for s in probe.cache.values()), key=lambda s: abs(s[0]))
    result.boundaries += edges
    if model in result.undetermined:
        return grid, edges
    _intervals(model, grid, edges, result)
    return grid, edges


def _limit(model, sample, where):
    return Boundary("search_limit", model, sample.gamma, sample.load, sample.skipped,
                    note=f"the {where} angle searched", shallower=sample.cls,
                    steeper=sample.cls)


def _intervals(model, grid, edges, result):
    """The runs of ``within`` between the edges: the captured intervals, their widths."""
    shallow = _limit(model, grid[0], "shallowest") if grid[0].cls == WITHIN else None
    count = 0
    for edge in edges:
        if edge.steeper == WITHIN:
            shallow = edge
        elif edge.shallower == WITHIN and shallow is not None:
            count += 1
            result.intervals.append(_interval(model, count, shallow, edge, result))
            shallow = None
    if shallow is not None:
        count += 1
        result.intervals.append(_interval(model, count, shallow,
                                          _limit(model, grid[-1], "steepest"), result))
    if not count:
        classes = {s.cls for s in grid} | {e.shallower for e in edges} | {
            e.steeper for e in edges}
        result.empty[model] = _empty_reason(classes, result, model)


def _span(result):
    return f"{abs(result.grid[0]):g} to {abs(result.grid[-1]):g} deg"


def _empty_reason(classes, result, model):
    span, max_load = _span(result), result.max_load
    if classes <= {SKIP}:
        return f"every entry searched ({span}) skips out"
    if classes <= {OVER}:
        return f"every entry searched ({span}) exceeds {max_load:g} g"
    if classes <= {NONE}:
        what = "the closed form" if model == "closed_form" else "the second-order theory"
        return f"{what} gives no peak load on the angles searched ({span})"
    return (f"every entry searched ({span}) either skips out or exceeds {max_load:g} g "
            "(no captured entry within the load)")


def _interval(model, index, shallow, steep, result):
    interval = Interval(model, index, shallow, steep)
    span = abs(steep.gamma_deg) - abs(shallow.gamma_deg)
    if shallow.kind != "search_limit" and steep.kind != "search_limit":
        interval.width = span
        return interval
    interval.at_least = span
    unknown = []
    if shallow.kind == "search_limit":
        unknown.append(f"the overshoot, if there is one, is shallower than "
                       f"{abs(result.grid[0]):g} deg, the shallowest angle searched")
    if steep.kind == "search_limit":
        unknown.append(f"the undershoot, if there is one, is steeper than "
                       f"{abs(result.grid[-1]):g} deg, the steepest angle searched")
    interval.note = f"width at least {span:.4f} deg: " + " and ".join(unknown)
    return interval


def _closed_form(case, max_load, result):
    probe = _ClosedFormProbe(case, max_load)
    grid, edges = _search(probe, result)
    result.sections = sorted(probe.sections)
    if probe.skip_root is None or not grid:
        return
    # Sec. 5.4 calls these entries skips; its peak load still gives the report's estimate of
    # the undershoot boundary: the angle where Eq. (98) reaches N
    from scipy.optimize import brentq

    def excess(g):
        return probe(g).load - max_load

    for a, b in zip(grid, grid[1:]):
        if not (a.skipped or b.skipped) or not (math.isfinite(a.load) and math.isfinite(b.load)):
            continue
        if (a.load - max_load) * (b.load - max_load) < 0 or a.load == max_load:
            try:
                root = brentq(excess, b.gamma, a.gamma, xtol=LOAD_TOL_DEG, rtol=1e-15)
            except ValueError:          # the closed form stopped giving a value inside
                continue
            at = probe(root)
            if at.skipped:
                result.boundaries.append(Boundary(
                    "load_limit", "closed_form", root, at.load, True,
                    note=f"Sec. 5.4 (Eq. 98): the peak load reaches {max_load:g} g here; Sec. 5.4 "
                         "calls the entry a skip (its path clears the ground: K_L > 1 + C, E21)",
                    shallower=a.cls, steeper=b.cls))


def _second_order(case, max_load, result):
    """The second-order theory's corridor (:class:`_SecondOrderProbe`), each of its edges and
    interval ends with the theory's domain verdict at its angle; "not determined" where the
    theory cannot be evaluated for the case."""
    from .second_order import not_evaluated

    why = not_evaluated(at_angle(case, GRID_DEG[0]))
    if why is not None:
        result.undetermined["second_order"] = (
            f"not determined: the second-order theory (Chapman) is not evaluated: {why}")
        result.samples["second_order"] = []
        return
    probe = _SecondOrderProbe(case, max_load)
    _, edges = _search(probe, result)
    ends = [end for i in result.of("second_order") for end in (i.shallow, i.steep)]
    for b in {id(b): b for b in [*edges, *ends]}.values():
        inside, words = probe.verdicts.get(b.gamma_deg, (None, ""))
        b.inside = inside
        b.note = "; ".join(n for n in (b.note, words) if n)
    if case.atmosphere.kind == "us1976":
        result.notes.append("second order (Chapman): us1976 taken as exponential with its "
                            "secant scale height over one scale height either side of the theory's "
                            "peak, at each angle")


def corridor(case: Case, max_load: float, models: Sequence[str] | None = None) -> Corridor:
    """The :class:`Corridor` of ``case`` for a peak load factor of at most ``max_load`` g:
    on ``models`` (None: the case's own models, the closed form and the second-order theory;
    else a subset of those, in their order)."""
    every = [*case.models, "closed_form", "second_order"]
    if models is not None:
        unknown = sorted(set(models) - set(every))
        if unknown:
            raise ValueError(f"corridor models: {', '.join(unknown)} not among this case's "
                             f"{', '.join(every)}")
        every = [m for m in every if m in models]
    result = Corridor(max_load, models=every, grid=tuple(GRID_DEG))
    for model in case.models:
        if model in every:
            _search(_Probe(case, model, max_load), result)
    if "closed_form" in every:
        _closed_form(case, max_load, result)
    if "second_order" in every:
        _second_order(case, max_load, result)
    order = {m: k for k, m in enumerate(result.models)}
    result.boundaries.sort(key=lambda b: (order[b.model], abs(b.gamma_deg)))
    return result


# --------------------------------------------------------------------------- outputs
def search_sentence(result: Corridor) -> str:
    """What was searched, in one sentence (every format says it)."""
    g = result.grid
    step = 100.0 * (max(b / a for a, b in zip(g, g[1:])) - 1.0) if len(g) > 1 else math.nan
    return (f"{len(g)} entry angles log-spaced from {g[0]:g} to {g[-1]:g} deg (at most "
            f"{step:.1f}% apart), each edge then found to "
            f"{ANGLE_TOL_DEG:g} deg (a skip flip) or {LOAD_TOL_DEG:g} deg (the load); a band "
            f"narrower than the grid's step between two angles of the same class can be missed")


def _boundary_row(b):
    from ..writers.csvfile import format_number

    skipped = "" if b.skipped is None else str(bool(b.skipped)).lower()
    return [b.kind, b.model, format_number(b.gamma_deg), format_number(b.peak_load), skipped,
            b.shallower, b.steeper, format_number(b.bracket), "", "", "", "", "", "", "",
            _in_domain(b), b.note]


def _in_domain(b):
    """The CSV's second_order_in_domain: 1 or 0, empty where not judged (or another model)."""
    return "" if b.inside is None else str(int(b.inside))


def _interval_row(i):
    from ..writers.csvfile import format_number

    return ["corridor", i.model, "", "", "", "", "", "", str(i.index),
            format_number(i.shallow.gamma_deg), i.shallow.kind, format_number(i.steep.gamma_deg),
            i.steep.kind, format_number(i.width), format_number(i.at_least), "", i.note]


def corridor_csv(result: Corridor) -> str:
    """``CASE-corridor.csv``: per model, one row per edge found, then one ``corridor`` row per
    captured interval (or one without an interval: no corridor, and why)."""
    from ..writers import tables

    rows = []
    for model in result.models:
        rows += [_boundary_row(b) for b in result.boundaries if b.model == model]
        rows += [_interval_row(i) for i in result.of(model)]
        if model in result.empty:
            rows.append(["corridor", model] + [""] * 14 + [f"no corridor: {result.empty[model]}"])
        if model in result.undetermined:
            rows.append(["corridor", model] + [""] * 14
                        + [f"corridor {result.undetermined[model]}"])
    return tables.csv_text(HEADER, rows)


def _deg(value):
    return f"{value:.4f} deg"


def _interval_text(i):
    text = (f"corridor {i.index}: {_deg(i.shallow.gamma_deg)} ({EDGE_NAMES[i.shallow.kind]}) to "
            f"{_deg(i.steep.gamma_deg)} ({EDGE_NAMES[i.steep.kind]})")
    return text + (f", width {i.width:.4f} deg" if math.isfinite(i.width) else f", {i.note}")


def _edges_text(result, model):
    return ", ".join(f"{EDGE_NAMES[b.kind]} {_deg(b.gamma_deg)} ({b.peak_load:.4g} g"
                     + (f", {DOMAIN_WORDS[b.inside]})" if b.model == "second_order" else ")")
                     for b in result.boundaries if b.model == model) or "none"


def _edge_notes(result):
    return [f"{MODEL_NAMES[b.model]} {EDGE_NAMES[b.kind]}: {b.note}"
            for b in result.boundaries if b.note]


def corridor_text(result: Corridor, units: Units | None = None) -> str:
    """The corridor in a few lines for the terminal."""
    out = [f"entry corridor (captured, peak load factor <= {result.max_load:g} g):"]
    for model in result.models:
        name = f"  {MODEL_NAMES[model]:<12} "
        lines = [_interval_text(i) for i in result.of(model)]
        if model in result.empty:
            lines.append(f"no corridor: {result.empty[model]}")
        if model in result.undetermined:
            lines.append(f"corridor {result.undetermined[model]}")
        lines.append(f"edges: {_edges_text(result, model)}")
        out += [(name if k == 0 else " " * len(name)) + line for k, line in enumerate(lines)]
    out += [f"  note: {n}" for n in [*_edge_notes(result), *result.notes]]
    out.append(f"  searched: {search_sentence(result)}")
    return "\n".join(out) + "\n"


def corridor_markdown(result: Corridor) -> str:
    """The corridor as a Markdown table (one row per interval, or per model without one)."""
    from ..writers import tables

    rows = []
    for model in result.models:
        for i in result.of(model):
            width = f"{i.width:.4f}" if math.isfinite(i.width) else f"(at least {i.at_least:.4f})"
            rows.append([MODEL_NAMES[model], str(i.index),
                         f"{i.shallow.gamma_deg:.4f} ({EDGE_NAMES[i.shallow.kind]})",
                         f"{i.steep.gamma_deg:.4f} ({EDGE_NAMES[i.steep.kind]})", width,
                         i.note])
        if model in result.empty:
            rows.append([MODEL_NAMES[model], "", "", "", "",
                         f"no corridor: {result.empty[model]}"])
        if model in result.undetermined:
            rows.append([MODEL_NAMES[model], "", "", "", "",
                         f"corridor {result.undetermined[model]}"])
        rows.append([MODEL_NAMES[model], "edges", _edges_text(result, model), "", "", ""])
    head = ("model", "interval", "from [deg]", "to [deg]", "width [deg]", "note")
    return (f"#### entry corridor (captured, peak load factor <= {result.max_load:g} g)\n\n"
            + tables.markdown(head, rows) + "\n"
            + "".join(f"- {n}\n" for n in [*_edge_notes(result), *result.notes,
                                            f"searched: {search_sentence(result)}"]))


def _number(value):
    return value if math.isfinite(value) else None


def corridor_data(result: Corridor) -> dict[str, Any]:
    """The corridor as plain data (the JSON summary's ``corridor``): no NaN, None instead."""
    def boundary(b):
        return {"boundary": b.kind, "gamma_deg": _number(b.gamma_deg),
                "peak_load_factor_g": _number(b.peak_load), "skipped_out": b.skipped,
                "shallower": b.shallower, "steeper": b.steeper,
                "bracket_deg": _number(b.bracket), "second_order_in_domain": b.inside,
                "note": b.note}

    models = {}
    for model in result.models:
        models[model] = {
            "edges": [boundary(b) for b in result.boundaries if b.model == model],
            "intervals": [{"interval": i.index, "from": boundary(i.shallow),
                           "to": boundary(i.steep), "width_deg": _number(i.width),
                           "width_at_least_deg": _number(i.at_least), "note": i.note}
                          for i in result.of(model)],
            "no_corridor": result.empty.get(model),
            "undetermined": result.undetermined.get(model)}
    return {"max_load_g": result.max_load, "models": models, "notes": list(result.notes),
            "searched": search_sentence(result)}


# --------------------------------------------------------------------------- the plot
STYLES: dict[str, dict[str, Any]] = {"flat": dict(color="C0", ls="-", marker="o"),
                                     "spherical": dict(color="C3", ls="--", marker="s"),
                                     "closed_form": dict(color="k", ls=":", marker="x"),
                                     "second_order": dict(color="C2", ls="-.", marker="^")}
HATCHES = ("//", "\\\\", "..", "xx")
EDGE_STYLES = ("-", "--", "-.", (0, (6, 2, 1, 2, 1, 2)))
ANGLE_TICKS = (0.3, 0.5, 1, 2, 3, 5, 10, 20, 30, 50, 90)


SECTION_EQUATIONS = {"5.4": "Sec. 5.4, Eq. 98", "5.3": "Sec. 5.3, Eq. 74",
                     "5.1": "Sec. 5.1, equilibrium glide", "4.2": "Sec. 4.2", "4.3": "Sec. 4.3"}


def closed_form_name(result: Corridor) -> str:
    """"closed form (Sec. 5.4, Eq. 98)": the closed forms whose peak loads were searched."""
    used = "; ".join(SECTION_EQUATIONS.get(s, f"Sec. {s}") for s in result.sections)
    return f"closed form ({used})" if used else "closed form (none applies)"


def draw_corridor(fig, case: Case, result: Corridor):
    """Peak load factor against |entry angle| for each model (filled markers: captured; open:
    skipped out), N marked, each captured interval shaded, each edge a named line, a search
    limit drawn as a limit; the legend outside the axes."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

    ax = fig.add_axes((0.08, 0.11, 0.50, 0.78))
    names = {"closed_form": closed_form_name(result), "flat": "flat Earth",
             "spherical": "spherical Earth", "second_order": "second order (Chapman)"}
    lanes = {m: k for k, m in enumerate(MODEL_NAMES)}     # a model looks the same in any plot
    for model in result.models:
        st = STYLES[model]
        pts = [(abs(g), v, s) for g, v, s in result.samples.get(model, ())
               if math.isfinite(v) and v > 0]
        if not pts:
            continue
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color=st["color"], ls=st["ls"],
                lw=1.0, label=f"{names[model]}: peak load factor")
        captured = [p for p in pts if not p[2]]
        skipped = [p for p in pts if p[2]]
        marker = st["marker"]
        if captured:
            ax.plot([p[0] for p in captured], [p[1] for p in captured], ls="none",
                    marker=marker, ms=3, color=st["color"],
                    label=f"{names[model]}: captured" if model != "closed_form"
                    else f"{names[model]}: no skip")
        if skipped:
            ax.plot([p[0] for p in skipped], [p[1] for p in skipped], ls="none",
                    marker=marker if marker != "x" else "D", ms=3.5, mfc="none",
                    color=st["color"], label=f"{names[model]}: skips out (open)")
    ax.axhline(result.max_load, color="0.3", lw=0.8, ls="-.",
               label=f"N = {result.max_load:g} g")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(abs(result.grid[0]) / 1.15, abs(result.grid[-1]) * 1.15)
    low, high = ax.get_ylim()
    for model in result.models:
        color, lane = STYLES[model]["color"], lanes[model]
        for i in result.of(model):
            ax.axvspan(abs(i.shallow.gamma_deg), abs(i.steep.gamma_deg), facecolor=color,
                       alpha=0.12, lw=0, hatch=HATCHES[lane % len(HATCHES)],
                       edgecolor=color,
                       label=f"{names[model]} corridor {i.index}: "
                             f"{i.shallow.gamma_deg:.2f} to {i.steep.gamma_deg:.2f} deg")
            for end in (i.shallow, i.steep):
                if end.kind == "search_limit":
                    ax.axvline(abs(end.gamma_deg), color=color, lw=1.4, ls=(0, (1, 2)),
                               label=f"{names[model]}: search limit {end.gamma_deg:.2f} deg "
                                     "(not a boundary)")
        for b in result.boundaries:
            if b.model == model:
                verdict = f" ({DOMAIN_WORDS[b.inside]})" if model == "second_order" else ""
                ax.axvline(abs(b.gamma_deg), color=color, lw=1.0, alpha=0.8,
                           ls=EDGE_STYLES[lane % len(EDGE_STYLES)],
                           label=f"{names[model]} {EDGE_NAMES[b.kind]} {b.gamma_deg:.2f} deg"
                                 + verdict)
        for why, what in ((result.empty, "no corridor"),
                          (result.undetermined, "corridor not determined")):
            if model in why:
                ax.plot([], [], ls="none", color=color, label=f"{names[model]}: {what}")
    ax.set_ylim(low, high)
    ax.xaxis.set_major_locator(FixedLocator(ANGLE_TICKS))
    ax.xaxis.set_minor_locator(NullLocator())
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.set_xlabel("|entry flight-path angle| [deg]")
    ax.set_ylabel("peak load factor [g]")
    ax.set_title(_corridor_title(case), loc="left")
    ax.grid(True, which="both", lw=0.3, alpha=0.5)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=True, fontsize=6.5,
              borderaxespad=0.0)
    return ax


def render_corridor(case: Case, result: Corridor, fmt: str = "png",
                    dpi: int = SIMULATE_DPI) -> bytes:
    """The plot of :func:`draw_corridor` as bytes (Agg, no pyplot, no metadata)."""
    from ..writers.plot import image_bytes, new_figure, rc_style

    with rc_style({"svg.hashsalt": "glidecli-corridor", "font.size": 8,
                   "path.simplify": False}):
        fig = new_figure(dpi, (10.0, 5.0))
        draw_corridor(fig, case, result)
        return image_bytes(fig, fmt, dpi)


def _corridor_title(case):
    """The case as the simulate figure's title writes it: symbols and units typeset, numbers
    as every drawn number (grouped thousands, a true minus), the user's name as written."""
    from ..results import display_number as num
    from ..writers.notation import mathtext

    u = case.units
    name = case.name.replace("$", r"\$")
    return (f"Entry corridor: {name}  ({mathtext('V1')} = {num(case.V1 / u.length, 6)} "
            f"{u.speed_unit}, {mathtext('m/(C_D S)')} = {num(case.beta / u.areal_mass, 4)} "
            f"{mathtext(u.unit('areal_mass'))}, {mathtext('L/D')} = {num(case.E, 3)})")
