"""Integration of a case over a flat and a spherical Earth, through the project's one door
:func:`glidecli.motion.integrate.integrate`, with named events:

- ``ground``: the altitude falls through ``stop.altitude`` (terminal);
- ``slow``: the speed falls through ``stop.speed`` (terminal, when given);
- ``ceiling``: the altitude climbs through the ceiling (terminal): the vehicle skipped out;
- ``apogee``: the flight-path angle falls through zero (a local maximum of the altitude,
  located by the root finder on the dense output): at or above the ceiling it ends the run as
  a skip-out (``terminated_by`` is then ``ceiling`` too, with a note), below it the run goes
  on (:func:`~glidecli.motion.integrate.event`'s ``stop_if``).  A climb above the ceiling
  shorter than a step (a grazing skip: tens of metres for ten seconds) starts and ends between
  two steps, unseen by the ceiling event; its apogee is not;
- ``peak``: d(decel)/dt falls through zero, computed from the state derivatives
  (:func:`~glidecli.motion.planet.deceleration_rate`): each local maximum of the drag
  deceleration D/(m g0), located by the integrator's root finder on its dense output, not read
  off a grid.  With a constant L/D and C_D the load factor (D sqrt(1 + E^2)/(m g0)) and the
  dynamic pressure q = rho V^2/2 = beta D/m peak at the same instants;
- ``heating`` (with a nose radius): d ln(heat flux)/dt falls through zero
  (:func:`~glidecli.motion.heating.heat_flux_rate`); the heat load is a fifth state of the
  integration (:func:`~glidecli.motion.heating.with_heat_load`);
- ``apex``: on a vertical climb without lift (gamma1 = +90 deg) the speed falls through zero
  (terminal): the climb ends and a second leg falls from the apex at gamma = -90 deg (the
  flight-path angle of a vertical path is not defined at V = 0; Sec. 4.3 treats the two legs
  apart), on the vertical form of the equations (:data:`~glidecli.motion.planet.VERTICAL_RHS`).

The time limit ``stop.time`` (default 3 h) ends any other run, with a note.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..motion.heating import equations as heated
from ..motion.heating import heat_flux_rate, stagnation_heat_flux
from ..motion.integrate import event, integrate
from ..motion.planet import (
    RHS,
    VERTICAL_RHS,
    Params,
    deceleration_rate,
    drag_deceleration,
    load_factor,
)

if TYPE_CHECKING:
    from .case import Case

WORK_SECONDS = 15.0     # CPU seconds of one model's run: a stiff case ends in a clear error

STOP_REASONS = {
    "ground": "reached the stop altitude",
    "slow": "slowed to the stop speed",
    "ceiling": "climbed back through the ceiling altitude: skipped out of the atmosphere",
    None: "reached the time limit (stop.time) without meeting a stop condition",
}


@dataclass
class ModelRun:
    """One model's run: samples (SI) and the peaks and end of the run.

    ``decel`` is the drag deceleration D/(m g0), ``load`` the aerodynamic load factor
    |aerodynamic force|/(m g0) = decel sqrt(1 + E^2) (both in g), ``q`` the dynamic pressure
    [Pa], ``heat_flux`` the stagnation-point heat flux [W/m^2] (None without a nose radius).
    ``peak``: the state at the largest drag deceleration (t, x, h, V, gamma, decel, load, q),
    which is also the largest load factor and dynamic pressure; ``peak_kind`` says whether it
    is an interior maximum ("maximum") or an end point of the run ("entry", "stop");
    ``heat_peak`` the same for the heat flux (value ``flux``), ``heat_load`` [J/m^2]."""
    model: str
    t: np.ndarray
    x: np.ndarray
    h: np.ndarray
    V: np.ndarray
    gamma: np.ndarray
    decel: np.ndarray
    q: np.ndarray
    peak: dict[str, float]
    peaks: list[tuple[float, float]]    # every local maximum found by the event, (t, decel)
    end: dict[str, float]               # t, x, h, V, gamma at the stop
    terminated_by: str | None
    evaluations: int
    notes: list[str] = field(default_factory=list)
    load: np.ndarray | None = None
    heat_flux: np.ndarray | None = None
    heat_peak: dict[str, Any] | None = None     # the state, "flux" and "kind" (as peak_kind)
    heat_load: float | None = None
    peak_kind: str = "maximum"

    @property
    def stop_reason(self) -> str:
        return STOP_REASONS[self.terminated_by]


def params_for(case, gravity=None, radius=None):
    """The :class:`.models.Params` of a case (overrides for the tests' limits)."""
    return Params(beta=case.beta, E=case.E, gravity=case.g0 if gravity is None else gravity,
                  g_unit=case.g0, radius=case.radius if radius is None else radius,
                  atmosphere=case.atmosphere)


class Legs:
    """One path made of one or two integrations (a vertical climb and its fall): the dense
    state at any time, the events of every leg, and how the last leg ended."""

    def __init__(self, legs):
        self.legs = legs
        last = legs[-1]
        self.t_final, self.y_final = last.t_final, last.y_final
        self.terminated_by = last.terminated_by
        self.evaluations = sum(leg.evaluations for leg in legs)
        self.events: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        for leg in legs:
            for name, (times, states) in leg.events.items():
                if name in self.events:
                    t0, s0 = self.events[name]
                    times = np.concatenate([t0, times])
                    states = np.concatenate([s0, states]) if len(s0) else states
                self.events[name] = (times, states)

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        out = np.empty((len(self.y_final), t.size))
        lower = -np.inf
        for k, leg in enumerate(self.legs):
            upper = leg.t_final if k + 1 < len(self.legs) else np.inf
            mask = (t > lower) & (t <= upper) if k else t <= upper
            if mask.any():
                out[:, mask] = leg(t[mask])
            lower = upper
        return out


def _events(case, model, vertical):
    """The named events of a run (see the module docstring); the state may carry the heat
    load as a fifth component."""
    events = [event("ground", lambda t, y, p: y[1] - case.stop_altitude, terminal=True,
                    direction=-1),
              event("ceiling", lambda t, y, p: y[1] - case.ceiling, terminal=True, direction=1)]
    if not vertical:        # a vertical path does not turn: its apex is the "apex" event
        events.append(event("apogee", lambda t, y, p: y[3], terminal=True, direction=-1,
                            stop_if=lambda t, y, p: y[1] >= case.ceiling))
    if case.stop_speed is not None:
        events.append(event("slow", lambda t, y, p: y[2] - case.stop_speed, terminal=True,
                            direction=-1))
    if not case.atmosphere.vacuum:
        if vertical:      # times V^2 > 0: the same zeros, and defined at the apex (V = 0)
            events.append(event("peak", lambda t, y, p: y[2] ** 2 * _log_rate(model, y, p),
                                direction=-1))
        else:
            events.append(event("peak", lambda t, y, p: deceleration_rate(model, y[:4], p),
                                direction=-1))
        if case.nose_radius is not None:
            equations = VERTICAL_RHS[model] if vertical else RHS[model]
            events.append(event("heating", lambda t, y, p: y[2] ** 2 * heat_flux_rate(
                equations(0.0, y[:4], p)[2], y, p) if y[2] else 0.0, direction=-1))
    return events


def _event_values(case, model):
    """``event_values`` of a run that is not a vertical climb: the values of
    :func:`_events`' functions, in their order and equal to them bit for bit, from one
    evaluation of the equations, of d ln rho/dh and of sin gamma per state (the peak and the
    heating events share them)."""
    stop_speed = case.stop_speed
    air = not case.atmosphere.vacuum
    heating = air and case.nose_radius is not None
    equations = RHS[model]

    def values(t, y, p):
        h = y[1]
        out = [h - case.stop_altitude, h - case.ceiling, y[3]]
        if stop_speed is not None:
            out.append(y[2] - stop_speed)
        if air:
            y4 = y[:4]
            _, h, V, gam = y4
            dV = equations(0.0, y4, p)[2]
            dlog, sine = p.atmosphere.dlog_density(h), math.sin(gam)
            # deceleration_rate's and heat_flux_rate's own expressions, term by term
            out.append(dlog * V * sine + 2.0 * dV / V)
            if heating:
                out.append(y[2] ** 2 * (0.5 * dlog * V * sine + 3.0 * dV / V)
                           if y[2] else 0.0)
        return out
    return values


def _log_rate(model, y, p):
    """d ln(decel)/dt on a vertical path, 0 at V = 0 (times V^2 it is the rate of V^2)."""
    _, h, V, gam = y[:4]
    if V == 0.0:
        return 0.0
    dV = VERTICAL_RHS[model](0.0, y[:4], p)[2]
    return p.atmosphere.dlog_density(h) * V * math.sin(gam) + 2.0 * dV / V


def is_vertical_climb(case):
    return case.E == 0 and case.gamma1 == math.pi / 2


def initial_state(case):
    return [0.0, case.h1, case.V1, case.gamma1] + ([0.0] if case.nose_radius else [])


def _integrate(case, model, p, profile, overrides):
    """The path of one model: one integration, or a vertical climb's two legs."""
    y0 = initial_state(case)
    what = f"simulate {case.name}, {model} Earth"
    overrides.setdefault("seconds", WORK_SECONDS)
    if not is_vertical_climb(case):
        rhs = heated(RHS[model], case.nose_radius, case.heat_k)
        return Legs([integrate(rhs, (0.0, case.stop_time), y0, args=(p,),
                               events=_events(case, model, False),
                               event_values=_event_values(case, model), profile=profile,
                               dense=True, what=what, **overrides)]), []
    rhs = heated(VERTICAL_RHS[model], case.nose_radius, case.heat_k)
    apex = event("apex", lambda t, y, p: y[2], terminal=True, direction=-1)
    climb = integrate(rhs, (0.0, case.stop_time), y0, args=(p,),
                      events=[*_events(case, model, True), apex], profile=profile, dense=True,
                      what=what + " (the climb)", **overrides)
    if climb.terminated_by != "apex":
        return Legs([climb]), []
    t_apex, y_apex = climb.t_final, climb.y_final
    top = [y_apex[0], y_apex[1], 0.0, -math.pi / 2, *y_apex[4:]]
    fall = integrate(rhs, (t_apex, case.stop_time), top, args=(p,),
                     events=_events(case, model, True), profile=profile, dense=True,
                     what=what + " (the fall from the apex)", **overrides)
    note = (f"{model}: the vertical climb reaches its apex (V = 0) at t = {t_apex:.6g} s, "
            f"h = {y_apex[1] / case.units.length:.6g} {case.units.length_unit}, and falls "
            "back vertically")
    return Legs([climb, fall]), [note]


def _largest(traj, name, value, y0):
    """(t, state, kind) of the largest ``value(state)`` among the end points of the run and
    the occurrences of event ``name`` (its local maxima); kind: "maximum", "entry", "stop"."""
    candidates = [(0.0, np.asarray(y0, dtype=float), "entry"),
                  (traj.t_final, np.asarray(traj.y_final, dtype=float), "stop")]
    if name in traj.events:
        candidates += [(float(tp), yp, "maximum") for tp, yp in zip(*traj.events[name])]
    return max(candidates, key=lambda c: value(c[1]))


def _state_dict(t, y, **values):
    return dict(t=float(t), x=float(y[0]), h=float(y[1]), V=float(y[2]), gamma=float(y[3]),
                **{k: float(v) for k, v in values.items()})


def run_model(case: Case, model: str, p: Params | None = None, samples: int | None = None,
              profile: str = "tight_dimensional", **overrides: Any) -> ModelRun:
    """Integrate one model ('flat' or 'spherical') of ``case``; a :class:`ModelRun`."""
    p = p or params_for(case)
    y0 = initial_state(case)
    traj, leg_notes = _integrate(case, model, p, profile, overrides)
    t_end = traj.t_final
    y_end = np.array(traj.y_final, dtype=float)
    terminated_by = traj.terminated_by
    if terminated_by == "apogee":               # a skip-out seen at its apogee
        terminated_by = "ceiling"
        above = (y_end[1] - case.ceiling) / case.units.length
        leg_notes = [*leg_notes, f"{model}: its apogee, {above:.6g} {case.units.length_unit} "
                     f"above the ceiling at t = {t_end:.6g} s, ends the run: a skip-out (the "
                     "climb above the ceiling fell between two steps of the integrator)"]
    if traj.terminated_by == "ground":          # the root of h = stop altitude, to round-off
        y_end[1] = case.stop_altitude
    nose_radius = case.nose_radius
    heating = nose_radius is not None

    def heat(y):
        assert nose_radius is not None      # called only when heating
        return stagnation_heat_flux(p.atmosphere.density(y[1]), y[2], nose_radius,
                                    case.heat_k)

    best_t, best_y, kind = _largest(traj, "peak", lambda y: drag_deceleration(y[1], y[2], p),
                                    y0)
    best_y = y_end if kind == "stop" else best_y
    exact = {0.0: np.asarray(y0, dtype=float), t_end: y_end, best_t: np.asarray(best_y)}
    heat_peak = None
    if heating:
        ht, hy, hkind = _largest(traj, "heating", heat, y0)
        hy = y_end if hkind == "stop" else hy
        exact[ht] = np.asarray(hy)
        heat_peak = _state_dict(ht, hy, flux=heat(hy))
        heat_peak["kind"] = hkind
    t = np.union1d(np.linspace(0.0, t_end, samples or case.samples), list(exact))
    y = traj(t)
    for when, state in exact.items():            # the exact states, not interpolated
        y[:, int(np.searchsorted(t, when))] = state
    rho = np.array([p.atmosphere.density(h) for h in y[1]])
    q = 0.5 * rho * y[2] ** 2
    decel = q / (p.beta * p.g_unit)
    load = decel * math.sqrt(1.0 + p.E ** 2)
    peak = _state_dict(best_t, best_y, decel=drag_deceleration(best_y[1], best_y[2], p),
                       load=load_factor(best_y[1], best_y[2], p),
                       q=0.5 * p.atmosphere.density(best_y[1]) * best_y[2] ** 2)
    peaks = [(float(tp), drag_deceleration(yp[1], yp[2], p))
             for tp, yp in zip(*traj.events.get("peak", ((), ())))]
    end = _state_dict(t_end, y_end)
    run = ModelRun(model, t, y[0], y[1], y[2], y[3], decel, q, peak, peaks, end,
                   terminated_by, traj.evaluations, list(leg_notes), load=load,
                   heat_flux=np.array([heat(state) for state in y.T]) if heating else None,
                   heat_peak=heat_peak, heat_load=float(y_end[4]) if heating else None,
                   peak_kind=kind)
    if terminated_by is None:
        run.notes.append(f"{model}: {STOP_REASONS[None]} ({case.stop_time:g} s)")
    elif terminated_by == "ceiling":
        run.notes.append(f"{model}: {STOP_REASONS['ceiling']}")
    if kind != "maximum" and peaks:
        run.notes.append(f"{model}: the largest deceleration is at the "
                         f"{'entry' if kind == 'entry' else 'stop'}, not at an interior maximum")
    return run


def simulate_case(case: Case, samples: int | None = None) -> dict[str, ModelRun]:
    """Run every model of the case; {model: ModelRun}."""
    return {model: run_model(case, model, samples=samples) for model in case.models}
