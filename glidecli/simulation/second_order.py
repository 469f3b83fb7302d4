"""Chapman's second-order theory for a case of ``glidecli simulate`` (the ``second_order``
column): Eq. (C8) of :mod:`glidecli.solver.chapman` integrated once in u, from the entry to
the first stop condition, and mapped back to altitude, speed, time, deceleration and heat flux.

The reference radius and gravity of Chapman's variables (his first assumption holds r
constant) are the entry's, r = R + h1 and g = g0 (R/r)^2, so that u1 is the entry's
horizontal speed over the circular speed there; the exponential
atmosphere's scale height is H.  The entry state is (u1, Z1) from the entry density, Z1 > 0.
Stop conditions, as named events of the one integration (:func:`glidecli.motion.integrate.
integrate`): ``ceiling`` (the density falls back to the ceiling's: Chapman's "Z returns to
Z1" read for the density, Z/u, since u has fallen meanwhile; a skip-out, one pulse only),
``ground`` (the density reaches the stop altitude's), ``slow`` (the mapped speed falls to
stop.speed), ``vertical`` (the theory's path turns vertical, cos gamma -> 0, where u no longer
measures the speed), and u = u1 / 1000 as the last resort.

Not evaluated (a note says why, nothing else changes): no atmosphere, a homogeneous one (no
scale height: Eq. C7 needs the exponential law), an entry with no horizontal speed
(|gamma1| = 90 deg: u1 = 0).  The us1976 atmosphere is taken as exponential with its secant
scale height over the theory's peak h, the fixed point of H = 2 H / ln(rho(h - H) / rho(h + H))
(:func:`us1976_scale_height`), the altitudes from its density.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import SIMULATE_DPI
from ..motion.chapman import chapman_rhs, chapman_state
from ..motion.heating import stagnation_heat_flux
from ..motion.integrate import Event, IntegrationError, Trajectory, event, integrate
from ..solver import chapman as ch

if TYPE_CHECKING:
    from .case import Case

U_END_FRACTION = 1e-3          # the integration ends at u1 / 1000 if nothing stops it first
VERTICAL_SINE = 1.0 - 1e-9     # |sin gamma| at which the theory's path counts as vertical
QUANTITIES = ("peak_load", "peak_decel", "peak_q", "h_final", "h_peak", "V_peak", "t_peak",
              "x_peak", "heat_peak", "h_heat", "V_heat", "t_heat", "heat_load", "range",
              "time", "V_final")
STOPS = {"ceiling": "the density fell back to the ceiling's: a skip-out (one pulse only)",
         "ground": "reached the stop altitude", "slow": "slowed to the stop speed",
         "vertical": "its path turned vertical (cos gamma -> 0), where u no longer measures "
                     "the speed",
         None: f"u fell to u1/{1 / U_END_FRACTION:g} without meeting a stop condition"}


@dataclass
class SecondOrder:
    """The second-order prediction of a case (SI; NaN where none).  ``evaluated``: whether the
    theory could be evaluated at all (else ``notes`` say why); ``groups``: u1, Z1,
    sqrt(R/H); ``inside``/``reasons``: the domain verdict (see :func:`judge`)."""
    evaluated: bool = False
    values: dict[str, float] = field(default_factory=lambda: dict.fromkeys(QUANTITIES, math.nan))
    groups: dict[str, float] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    inside: bool | None = None
    reasons: list[str] = field(default_factory=list)
    stop: str | None = None
    peak_interior: bool = False
    lift_tangent: float = math.nan     # max |E tan gamma| from the entry to the peak
    solution: Any = field(default=None, repr=False)     # (Scales, Trajectory) for the curve

    def curve(self, case: Case, points: int = 400) -> dict[str, np.ndarray]:
        """The solution sampled uniformly in u (t, x, h, V, gamma, decel, load, flux; SI),
        for the figure; {} where the theory was not evaluated."""
        if self.solution is None:
            return {}
        sc, traj = self.solution
        u = np.linspace(float(traj.t[0]), traj.t_final, points)
        pts = [_point(case, sc, float(x), y) for x, y in zip(u, traj(u).T)]
        return {key: np.array([p[key] for p in pts]) for key in pts[0]}


@dataclass(frozen=True)
class Scales:
    """The dimensional constants of one case: the reference radius and gravity of Chapman's
    variables, the scale height, beta, g0 (for loads in g0), rho0."""
    r: float
    g: float
    H: float
    beta: float
    g0: float
    rho0: float
    atmosphere: Any = None      # us1976: its density inverted for the altitude

    @property
    def k(self) -> float:
        return math.sqrt(self.r / self.H)

    def density(self, Z, u):
        return ch.density(Z, u, self.beta, self.r, self.H)

    def altitude_of(self, rho: float) -> float:
        """The altitude of the density rho: the exponential law inverted, or the us1976
        density by brentq in ln rho (it falls monotonically with altitude)."""
        if self.atmosphere is None:
            return float(ch.altitude_exponential(rho, self.rho0, self.H))
        from scipy.optimize import brentq

        target = math.log(rho)
        f = lambda h: math.log(self.atmosphere.density(h)) - target    # noqa: E731
        lo, hi = -5000.0, 300000.0
        if f(lo) < 0 or f(hi) > 0:
            raise ArithmeticError(f"the density {rho:.6g} kg/m^3 lies outside the us1976 "
                                  "table's -5 to 300 km")
        return float(brentq(f, lo, hi, xtol=1e-9, rtol=1e-14))

    def rho_group(self, rho):
        """Z/u for the density rho (Eq. C5): the density in the state's terms."""
        return rho / (2.0 * self.beta) * math.sqrt(self.r * self.H)


def scales(case: Case, H: float | None = None) -> Scales:
    """The :class:`Scales` of a case (r = R + h1, g = g0 (R/r)^2): the exponential
    atmosphere's H, or for us1976 the scale height ``H`` given (:func:`predict_second_order`
    finds it) with the standard's density for the altitudes."""
    atm = case.atmosphere
    r = case.radius + case.h1
    g = case.g0 * (case.radius / r) ** 2
    if atm.kind == "exponential":
        return Scales(r, g, atm.H, case.beta, case.g0, atm.rho0)
    assert H is not None
    return Scales(r, g, H, case.beta, case.g0, atm.density(0.0), atm)


# us1976: the scale height of the standard over the theory's own pulse, found by iteration
US1976_TOL = 1e-6          # relative change of H at which the iteration has converged
US1976_MAX_ITERATIONS = 12  # it contracts by about 1/13 a step: 5 to 7 steps from the entry's


def us1976_scale_height(atmosphere: Any, h: float, H: float) -> float:
    """The secant scale height of the standard over h -+ H, 2 H / ln(rho(h - H) / rho(h + H)):
    continuous in h (the local -1/(d ln rho/dh) jumps at every layer boundary, where dT/dh
    does, and the theory's peak load with it), and the mean over the pulse's core (Allen and
    Eggers' ballistic pulse is above half its peak from 1.0 H below to 1.5 H above it).  Equal
    to H itself in an exponential atmosphere of scale height H."""
    return 2.0 * H / math.log(atmosphere.density(h - H) / atmosphere.density(h + H))


def us1976_fixed_point(case: Case) -> tuple[float, float, int]:
    """(H, the last step |dH| [m], steps): the fixed point H = :func:`us1976_scale_height` at
    the theory's own peak altitude for that H, by iteration from the entry's local scale
    height; ArithmeticError if it has not converged to :data:`US1976_TOL` of H."""
    atm = case.atmosphere
    H = -1.0 / atm.dlog_density(case.h1)
    for step in range(1, US1976_MAX_ITERATIONS + 1):
        sc, traj = _solve_case(case, scales(case, H))
        peak = _largest(case, sc, traj, "peak", "decel")
        new = us1976_scale_height(atm, peak["h"], H)
        residual, H = abs(new - H), new
        if residual <= US1976_TOL * H:
            return H, residual, step
    raise ArithmeticError(f"the us1976 scale height did not converge in "
                          f"{US1976_MAX_ITERATIONS} steps (last step {residual:.3g} m)")


def solve(u1: float, Z1: float, gamma1: float, k: float, E: float, *, gravity: bool = True,
          ceiling: float | None = None, ground: float | None = None,
          slow: float | None = None, u_end: float | None = None, what: str = "Chapman",
          profile: str = "tight") -> Trajectory:
    """Integrate Eq. (C8) from (u1, Z1) downwards in u; a Trajectory of (Z, Z', tau, theta, w)
    with the events ``peak`` (deceleration maximum), ``heating`` (heat-flux maximum) and the
    terminal ``ceiling`` (Z/u falls to ``ceiling``), ``ground`` (Z/u rises to ``ground``),
    ``slow`` (u / cos gamma falls to ``slow`` = V_stop / sqrt(g r)) and ``vertical``."""
    Z, dZ = ch.initial_state(u1, Z1, gamma1, k)
    args = (k, E, gravity)

    def turn(u, state):
        """(Z, Z', tan gamma dgamma/du) from :func:`chapman_state` (the event functions'
        scalar form of :func:`~glidecli.solver.chapman.log_deceleration_slope`)."""
        Z_, dZ_, d2Z, s_, c_ = state
        curvature = d2Z - dZ_ / u + Z_ / (u * u)
        return Z_, dZ_, s_ * curvature / (k * c_ * c_) if c_ else math.inf

    def decel_slope(u, state, y):     # d ln(D/(m g))/du
        Z_, dZ_, t = turn(u, state)
        return dZ_ / Z_ + 1.0 / u + 2.0 * t

    def heat_slope(u, state, y):      # d ln q/du
        Z_, dZ_, t = turn(u, state)
        return 0.5 * dZ_ / Z_ + 2.5 / u + 3.0 * t

    # each event a function f(u, state, y) of the point and its chapman_state: each alone
    # finds its root, and all of them at once (event_values) from one chapman_state per step
    # (name, f, terminal, direction)
    functions = [("peak", decel_slope, False, 1), ("heating", heat_slope, False, 1),
                 ("vertical", lambda u, state, y: state[3] + VERTICAL_SINE, True, -1)]
    if ceiling is not None:
        # just below the entry's own value, so that the start (exactly on it) is no crossing
        level = ceiling * (1.0 - 1e-12)
        functions.append(("ceiling", lambda u, state, y: y[0] / u - level, True, -1))
    if ground is not None:
        functions.append(("ground", lambda u, state, y: y[0] / u - ground, True, 1))
    if slow is not None:
        functions.append(("slow", lambda u, state, y: u / state[4] - slow, True, -1))

    def alone(f):
        return lambda u, y, *a: f(u, chapman_state(u, y, *a), y)

    def values(u, y, *a):
        state = chapman_state(u, y, *a)
        return [f(u, state, y) for _, f, _, _ in functions]

    events: list[Event] = [event(name, alone(f), terminal=terminal, direction=direction)
                           for name, f, terminal, direction in functions]
    end = u1 * U_END_FRACTION if u_end is None else u_end
    return integrate(chapman_rhs, (u1, end), [Z, dZ, 0.0, 0.0, 0.0], args=args,
                     events=events, event_values=values, profile=profile, dense=True,
                     what=what)


def not_evaluated(case: Case) -> str | None:
    """Why the theory cannot be evaluated for ``case``, or None."""
    atm = case.atmosphere
    if atm.vacuum:
        return "no atmosphere"
    if atm.kind == "homogeneous":
        return "a homogeneous atmosphere has no scale height (Eq. C7 needs rho ~ exp(-h/H))"
    if atm.kind not in ("exponential", "us1976"):
        return f"the theory needs an exponential-like atmosphere (this case: {atm.kind})"
    if abs(case.gamma1) >= 0.5 * math.pi * (1.0 - 1e-12):
        return "a vertical entry has no horizontal speed (u1 = 0)"
    return None


def predict_second_order(case: Case) -> SecondOrder:
    """The second-order prediction of ``case`` (:class:`SecondOrder`)."""
    out = SecondOrder()
    why = not_evaluated(case)
    if why is not None:
        out.notes.append(f"second order (Chapman): not evaluated: {why}")
        return out
    H: float | None = None
    residual, steps = math.nan, 0
    try:
        if case.atmosphere.kind == "us1976":
            # Eq. (C8) needs one scale height: the standard's secant one over the theory's
            # own peak -+ H, found by iteration
            H, residual, steps = us1976_fixed_point(case)
        sc, traj = _solve_case(case, scales(case, H))
    except (IntegrationError, ValueError, ArithmeticError) as err:
        out.notes.append(f"second order (Chapman): no solution: {err}")
        return out
    k = sc.k
    u1 = float(traj.t[0])
    Z1 = float(traj.y[0, 0])
    out.groups = {"u1_chapman": u1, "Z1": Z1, "sqrt_R_over_H": k}
    if case.atmosphere.kind == "us1976":
        out.notes.append(f"second order (Chapman): us1976 taken as exponential with its secant "
                         f"scale height over the theory's peak -+ H, H = {sc.H:.6g} m "
                         f"(converged in {steps} steps, last {residual:.1g} m; the altitudes "
                         "from the standard's density)")
    out.evaluated = True
    out.stop = traj.terminated_by
    out.notes.append(f"second order (Chapman): u1 = {u1:.6g}, Z1 = {Z1:.6g}, "
                     f"sqrt(R/H) = {k:.6g} (r = R + h1)")
    _fill(case, sc, traj, out)
    judge(case, out)
    return out


def _solve_case(case, sc):
    """(sc, the Trajectory of Eq. C8) for ``case`` with the scales ``sc``."""
    rho = case.atmosphere.density
    u1 = float(ch.speed_ratio(case.V1, case.gamma1, sc.g, sc.r))
    Z1 = float(ch.density_group(rho(case.h1), u1, sc.beta, sc.r, sc.H))
    traj = solve(u1, Z1, case.gamma1, sc.k, case.E, ceiling=sc.rho_group(rho(case.ceiling)),
                 ground=sc.rho_group(rho(case.stop_altitude)),
                 slow=None if case.stop_speed is None
                 else case.stop_speed / math.sqrt(sc.g * sc.r),
                 what=f"second order (Chapman), {case.name}",
                 # a theory of a few percent: rtol 1e-11 moves its peaks by 1e-11 of the
                 # "tight" profile's at 4/5 of the cost (every Monte Carlo sample runs it);
                 # 1e-9 would part an SI case from its english twin by 4e-12
                 profile="full")
    return sc, traj


def _point(case, sc, u, y):
    """The dimensional state at one point of the solution: dict t, x, h, V, gamma, decel,
    load, flux."""
    Z, _, _, s, c = chapman_state(u, y, sc.k, case.E)
    tau, theta = float(y[2]), float(y[3])
    rho = float(sc.density(Z, u))
    V = float(ch.speed(u, c, sc.g, sc.r))
    decel = float(ch.deceleration(u, Z, c, sc.k)) * sc.g / sc.g0
    flux = (stagnation_heat_flux(rho, V, case.nose_radius, case.heat_k)
            if case.nose_radius is not None else math.nan)
    return {"t": tau * math.sqrt(sc.H / sc.g), "x": case.radius * theta,
            "h": sc.altitude_of(rho), "V": V,
            "gamma": math.asin(max(-1.0, min(1.0, s))), "decel": decel,
            "load": decel * math.sqrt(1.0 + case.E ** 2), "flux": flux}


def _value(case, sc, u, y, key):
    """``_point(case, sc, u, y)[key]`` for "decel" or "flux", computed as it computes it but
    without the rest of the point (the us1976 altitude is a root search)."""
    Z, _, _, _, c = chapman_state(u, y, sc.k, case.E)
    if key == "decel":
        return float(ch.deceleration(u, Z, c, sc.k)) * sc.g / sc.g0
    assert key == "flux"
    if case.nose_radius is None:
        return math.nan
    return stagnation_heat_flux(float(sc.density(Z, u)), float(ch.speed(u, c, sc.g, sc.r)),
                                case.nose_radius, case.heat_k)


def _largest(case, sc, traj, name, key):
    """The point (:func:`_point`, with u and kind) of the largest ``key`` among the event
    ``name``'s occurrences and the two ends (the first of equals)."""
    candidates = [(float(traj.t[0]), traj.y[:, 0], "entry"),
                  (traj.t_final, traj.y_final, "stop")]
    candidates += [(u, y, "maximum") for u, y in zip(*traj.events[name])]
    values = [_value(case, sc, float(u), y, key) for u, y, _ in candidates]
    u, y, kind = candidates[max(range(len(candidates)), key=values.__getitem__)]
    return dict(_point(case, sc, float(u), y), u=float(u), kind=kind)


def _fill(case, sc, traj, out):
    v = out.values
    peak = _largest(case, sc, traj, "peak", "decel")
    end = _point(case, sc, traj.t_final, traj.y_final)
    v.update(peak_load=peak["load"], peak_decel=peak["decel"], h_peak=peak["h"],
             V_peak=peak["V"], t_peak=peak["t"], x_peak=peak["x"],
             peak_q=peak["decel"] * case.beta * case.g0)
    if out.stop in ("ground", "ceiling", "slow"):     # the simulation's own stops
        v.update(range=end["x"], time=end["t"], V_final=end["V"], h_final=end["h"])
    else:
        out.notes.append("second order (Chapman): its solution ends before the simulation's "
                         "stop (range, flight time and final state not shown)")
    if case.nose_radius is not None:
        heat = _largest(case, sc, traj, "heating", "flux")
        v.update(heat_peak=heat["flux"], h_heat=heat["h"], V_heat=heat["V"], t_heat=heat["t"])
        c_q = case.heat_k * math.sqrt(2.0 * sc.beta / (case.nose_radius * math.sqrt(
            sc.r * sc.H))) * (sc.g * sc.r) ** 1.5
        if out.stop in ("ground", "ceiling", "slow"):
            v["heat_load"] = c_q * math.sqrt(sc.H / sc.g) * float(traj.y_final[4])
    out.solution = (sc, traj)
    out.notes.append(f"second order (Chapman): {STOPS[out.stop]}")
    out.peak_interior = peak["kind"] == "maximum"
    if not out.peak_interior:
        out.notes.append("second order (Chapman): the largest deceleration is at an end of "
                         "the solution, not at an interior maximum")
    # Chapman's second assumption along the path, from the entry to the peak
    u_to_peak = np.linspace(float(traj.t[0]), peak["u"], 100)
    sines = [chapman_state(float(x), y, sc.k, case.E)[3] for x, y in zip(u_to_peak,
                                                                          traj(u_to_peak).T)]
    out.lift_tangent = max(abs(case.E * math.tan(math.asin(max(-1.0, min(1.0, s_)))))
                           if abs(s_) < 1.0 else math.inf for s_ in sines)


# The verdict, from the measured map (docs/SIMULATE.md, tests/test_second_order.py): 600 cells
# against the spherical integration (V1 / V_circ(h1) 0.3-1.5, gamma1 -0.5 to -45 deg, L/D 0,
# 0.3, 1, 1.5, m/(C_D S) 1000 kg/m^2; and 10, 1e5 kg/m^2 at L/D 0 and 0.3), entry at 120 km,
# Earth (R 6,371 km, g0 9.80665 m/s^2, H 7,200 m).  Inside the three criteria below, the 217
# cells are within 7% of the spherical peak load factor and peak heat flux (at zero lift
# within 2.2% and 3.5%).
LIFT_TANGENT_MAX = 0.1        # Chapman's second assumption, |E tan gamma|, entry to peak
GRAZING_ANGLE_DEG = 8.0       # above circular speed: |gamma1| at least this
ACCURACY = "within 7% of the spherical peak load and peak heat flux (2.2% and 3.5% at zero lift)"
GRID_SPEED_RATIO = (0.3, 1.5)      # V1 / V_circ(h1)
GRID_ANGLE_DEG = (0.5, 45.0)       # |gamma1|, descending
GRID_MAX_E = 1.5
GRID_MAX_Z1 = 1e-3
GRID_SLACK = 1e-9                  # the map's own edge cells, through unit conversions
EARTH = {"radius": 6371000.0, "g0": 9.80665, "H": 7200.0}


def circular_ratio(case: Case) -> float:
    """V1 over the circular speed at the entry altitude, sqrt(g0 R^2 / (R + h1))."""
    return case.V1 / math.sqrt(case.g0 * case.radius ** 2 / (case.radius + case.h1))


def outside_grid(case: Case, out: SecondOrder) -> list[str]:
    """Why the case lies outside the measured map (empty when inside it)."""
    why = []
    if case.atmosphere.kind != "exponential":
        why.append(f"measured in the exponential atmosphere (this case: "
                   f"{case.atmosphere.kind})")
    elif not (abs(case.radius / EARTH["radius"] - 1) <= 0.1 and abs(case.g0 / EARTH["g0"] - 1)
              <= 0.1 and abs(case.atmosphere.H / EARTH["H"] - 1) <= 0.2):
        why.append("not an Earth-like planet (radius and g0 within 10%, H within 20% of "
                   "6,371 km, 9.80665 m/s^2, 7,200 m)")
    ratio, angle = circular_ratio(case), abs(math.degrees(case.gamma1))
    lo, hi = GRID_SPEED_RATIO
    if not lo * (1 - GRID_SLACK) <= ratio <= hi * (1 + GRID_SLACK):
        why.append(f"V1 / V_circ = {ratio:.3g} outside the map's [{lo:g}, {hi:g}]")
    lo, hi = GRID_ANGLE_DEG
    if not (lo * (1 - GRID_SLACK) <= angle <= hi * (1 + GRID_SLACK) and case.gamma1 < 0):
        why.append(f"gamma1 = {math.degrees(case.gamma1):.3g} deg outside the map's "
                   f"[-{hi:g}, -{lo:g}] deg")
    if case.E > GRID_MAX_E:
        why.append(f"L/D = {case.E:.3g} above the map's {GRID_MAX_E:g}")
    if out.groups.get("Z1", 0.0) > GRID_MAX_Z1:
        why.append(f"Z1 = {out.groups['Z1']:.3g} above the map's {GRID_MAX_Z1:g} (an entry "
                   "deep in the atmosphere)")
    return why


def judge(case: Case, out: SecondOrder) -> None:
    """``out.inside`` and ``out.reasons``: None outside the measured map (the reasons say
    where), else True when all three criteria hold, False naming each that fails:

    - Chapman's second assumption along the theory's own path, |E tan gamma| <= 0.1 from the
      entry to the peak (:data:`LIFT_TANGENT_MAX`);
    - the theory's largest deceleration an interior maximum (a shallow lifting entry from
      circular speed has it at the end, where the equilibrium glide tends to 1/E);
    - at or below circular speed, or |gamma1| >= 8 deg: above it, within a few degrees of the
      grazing angle, the theory's capture and the integration's differ (+16% at 1.3 of
      circular speed, -5 deg, zero lift; a factor of 25 at 1.1, -3 deg).
    """
    grid = outside_grid(case, out)
    if grid:
        out.inside, out.reasons = None, ["outside the measured map: " + "; ".join(grid)]
        return
    failing = []
    if not out.lift_tangent <= LIFT_TANGENT_MAX:
        failing.append(f"|(L/D) tan gamma| reaches {out.lift_tangent:.3g} before the peak "
                       f"(> {LIFT_TANGENT_MAX:g}: Chapman's second assumption)")
    if not out.peak_interior:
        failing.append("the theory's largest deceleration is at an end of its solution, not "
                       "at an interior maximum")
    if circular_ratio(case) > 1.0 and abs(math.degrees(case.gamma1)) < GRAZING_ANGLE_DEG:
        failing.append(f"above circular speed at |gamma1| < {GRAZING_ANGLE_DEG:g} deg (near "
                       "the grazing angle the theory's capture is not the integration's)")
    out.inside = not failing
    out.reasons = failing or [f"measured {ACCURACY}"]


def sentence(out: SecondOrder) -> str:
    """The verdict in words, for the notes."""
    head = {True: " is inside its domain", False: " is outside its domain",
            None: ": domain not judged"}[out.inside]
    return f"second order (Chapman){head}: " + "; ".join(out.reasons)


def attach(case: Case, pred: Any) -> SecondOrder:
    """The second-order prediction carried by a closed-form Prediction (computed once)."""
    if getattr(pred, "second_order", None) is None:
        pred.second_order = predict_second_order(case)
    return pred.second_order


SCALE_OF = {"peak_load": "1", "peak_decel": "1", "peak_q": "q", "h_peak": "h", "V_peak": "V",
            "t_peak": "1", "x_peak": "range", "heat_peak": "flux", "h_heat": "h", "V_heat": "V",
            "t_heat": "1", "heat_load": "flux", "range": "range", "time": "1", "V_final": "V",
            "h_final": "h"}


def second_order_value(out: SecondOrder, key: str | None) -> tuple[float, str]:
    """(the SI value of ``key``, the name of its unit's scale) for a summary row; NaN where
    the theory has none (not evaluated, no such quantity, or a quantity of the run's end when
    the theory ended at another stop than the spherical integration would)."""
    if key is None or not out.evaluated:
        return math.nan, "1"
    return float(out.values.get(key, math.nan)), SCALE_OF[key]


# --------------------------------------------------------------------------- the measured map
MAP_SPEED_RATIOS = tuple(round(0.3 + 0.1 * k, 6) for k in range(13))     # 0.3 ... 1.5
MAP_ANGLES_DEG = (-0.5, -1.0, -2.0, -3.0, -5.0, -8.0, -12.0, -18.0, -27.0, -45.0)
MAP_LIFT_TO_DRAG = (0.0, 0.3, 1.0, 1.5)
MAP_BETA = 1000.0                 # kg/m^2; the map adds 10 and 1e5 at L/D 0 and 0.3
MAP_EXTRA = ((10.0, (0.0, 0.3), (0.5, 1.0)), (1e5, (0.0, 0.3), (0.5, 1.0)))
MAP_ENTRY_M = 120000.0


def map_case(ratio: float, gamma_deg: float, E: float, beta: float = MAP_BETA) -> Case:
    """A cell of the measured map: Earth, H = 7,200 m, entry at 120 km at ``ratio`` of the
    circular speed there, a nose radius of 1 m (for the heat flux), down to the ground."""
    from .case import parse_case

    V1 = ratio * math.sqrt(9.80665 * 6371000.0 ** 2 / (6371000.0 + MAP_ENTRY_M))
    return parse_case(
        "atmosphere: {model: exponential, rho0: 1.225, scale_height: 7200}\n"
        f"vehicle: {{ballistic_coefficient: {beta!r}, lift_to_drag: {E!r}, nose_radius: 1.0}}\n"
        f"entry: {{altitude: {MAP_ENTRY_M!r}, speed: {V1!r}, "
        f"flight_path_angle_deg: {gamma_deg!r}}}\n"
        "stop: {altitude: 0, time: 10800}\n", "<second-order map>")


def map_cell(ratio: float, gamma_deg: float, E: float, beta: float = MAP_BETA,
             prediction: SecondOrder | None = None) -> dict[str, Any]:
    """One cell: the theory's peak load and heat flux against the spherical integration's
    (:func:`.run.run_model`, validation tolerances), and the verdict; ``prediction``: the
    cell's :func:`predict_second_order`, when the caller has it already."""
    from .run import run_model

    case = map_case(ratio, gamma_deg, E, beta)
    so = predict_second_order(case) if prediction is None else prediction
    load, flux = math.nan, math.nan
    try:
        sph = run_model(case, "spherical", samples=2, profile="validation")
        load = sph.peak["load"]
        flux = sph.heat_peak["flux"] if sph.heat_peak else math.nan
    except IntegrationError:        # an empty cell, never a number
        pass
    return {"speed_ratio": ratio, "gamma1_deg": gamma_deg, "E": E, "beta": beta,
            "second_order": so.values["peak_load"], "spherical": load,
            "rel_load": so.values["peak_load"] / load - 1.0,
            "rel_heat": so.values["heat_peak"] / flux - 1.0, "inside": so.inside}


def map_cells() -> list[tuple[float, float, float, float]]:
    """(ratio, gamma1_deg, E, beta) of every cell of the measured map (600)."""
    cells = [(r, g, E, MAP_BETA) for E in MAP_LIFT_TO_DRAG for r in MAP_SPEED_RATIOS
             for g in MAP_ANGLES_DEG]
    for beta, lifts, ratios in MAP_EXTRA:
        cells += [(r, g, E, beta) for E in lifts for r in ratios for g in MAP_ANGLES_DEG]
    return cells


# --------------------------------------------------------------------------- simulate --map
MAP_HEADER = ("speed_ratio", "gamma1_deg", "lift_to_drag", "ballistic_coefficient_kg_m2",
              "second_order_peak_load_g", "spherical_peak_load_g", "rel_load", "rel_heat_flux",
              "second_order_in_domain")
COARSE_SPEED_RATIOS = (0.3, 0.5, 0.7, 0.9, 1.0, 1.2, 1.4)
COARSE_LIFT_TO_DRAG = (0.0, 0.3, 1.0)


def coarse_cells(speed_ratios=COARSE_SPEED_RATIOS, angles_deg=MAP_ANGLES_DEG,
                 lifts=COARSE_LIFT_TO_DRAG) -> list[tuple[float, float, float]]:
    """(ratio, gamma1_deg, E) of the map ``simulate --map`` draws (210 cells by default)."""
    return [(float(r), float(g), float(E)) for E in lifts for g in angles_deg
            for r in speed_ratios]


def map_csv(cells: list[dict[str, Any]]) -> str:
    """``second-order-validity.csv``: one row per cell, :data:`MAP_HEADER` order."""
    from ..writers import tables
    from ..writers.csvfile import format_number

    rows = []
    for c in cells:
        verdict = "" if c["inside"] is None else str(int(c["inside"]))
        rows.append([format_number(c[k]) for k in ("speed_ratio", "gamma1_deg", "E", "beta",
                                                    "second_order", "spherical", "rel_load",
                                                    "rel_heat")] + [verdict])
    return tables.csv_text(MAP_HEADER, rows)


# The map's picture: the relative error of each quantity (a row of panels), a column per L/D
MAP_QUANTITIES = (("rel_load", "peak load"), ("rel_heat", "peak heat flux"))
MAP_CONTOURS = (0.01, 0.07)     # 1%, and the verdict's measured accuracy (ACCURACY: 7%)
CONTOUR_COLOURS = ("k", "r")
CONTOUR_STYLES = ("solid", "dashed")
COLOUR_LABEL = r"$\log_{10}\,|\mathrm{second\ order}/\mathrm{spherical} - 1|$"
ANGLE_TICKS = (0.5, 1, 2, 5, 10, 20, 45)      # degrees, on the log axis of |entry angle|
OUTSIDE_LABEL = "outside its domain"


def contour_labels() -> list[str]:
    """What the contours are, in :data:`MAP_CONTOURS` order ("1%", "7%")."""
    return [f"{100 * level:g}%" for level in MAP_CONTOURS]


def map_grid(cells: list[dict[str, Any]], E: float,
             key: str) -> tuple[list[float], list[float], np.ndarray]:
    """(speed ratios, |gamma1| [deg], log10 |``key``| on them: rows angles, NaN where no
    value) of the cells at L/D = ``E``: what a panel of :func:`draw_map` colours."""
    mine = [c for c in cells if c["E"] == E]
    ratios = sorted({c["speed_ratio"] for c in mine})
    angles = sorted({-c["gamma1_deg"] for c in mine})
    Z = np.full((len(angles), len(ratios)), np.nan)
    for c in mine:
        if c[key] == c[key]:
            Z[angles.index(-c["gamma1_deg"]), ratios.index(c["speed_ratio"])] = \
                math.log10(max(abs(c[key]), 1e-6))
    return ratios, angles, Z


def draw_map(figure: Any, cells: list[dict[str, Any]]) -> np.ndarray:
    """Draw the map into a matplotlib Figure or SubFigure: a row per quantity
    (:data:`MAP_QUANTITIES`: the peak load, the peak heat flux), a column per L/D, each cell
    coloured by log10 |second order / spherical - 1| (one colour bar), the
    :data:`MAP_CONTOURS` (1% black, 7% red dashed), a dot on every cell outside the verdict's
    domain, and a legend of the contours above.  Returns the panels (rows, columns)."""
    from matplotlib import patheffects
    from matplotlib.lines import Line2D
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

    lifts = sorted({c["E"] for c in cells})
    grid = figure.add_gridspec(len(MAP_QUANTITIES), len(lifts) + 1,
                               width_ratios=[1.0] * len(lifts) + [0.045],
                               left=0.06, right=0.95, bottom=0.1, top=0.88, wspace=0.12,
                               hspace=0.32)
    axes = np.empty((len(MAP_QUANTITIES), len(lifts)), dtype=object)
    halo = [patheffects.withStroke(linewidth=3.0, foreground="w")]
    mesh = None
    for row, (key, what) in enumerate(MAP_QUANTITIES):
        for col, E in enumerate(lifts):
            ax = figure.add_subplot(grid[row, col], sharex=axes[0, 0] if row or col else None,
                                    sharey=axes[0, 0] if row or col else None)
            axes[row, col] = ax
            ratios, angles, Z = map_grid(cells, E, key)
            # (each cell's edge in its own colour: no seam between two cells in a PDF viewer)
            mesh = ax.pcolormesh(ratios, angles, np.ma.masked_invalid(Z), shading="nearest",
                                 vmin=-4, vmax=1, cmap="viridis", edgecolors="face",
                                 linewidth=0.3)
            if len(ratios) > 1 and len(angles) > 1 and np.sum(np.isfinite(Z)) >= 4:
                ax.contour(ratios, angles, np.ma.masked_invalid(Z),
                           levels=[math.log10(v) for v in MAP_CONTOURS],
                           colors=CONTOUR_COLOURS, linewidths=1.2, linestyles=CONTOUR_STYLES
                           ).set(path_effects=halo)      # black and red on white: on any cell
            out = [c for c in cells if c["E"] == E and c["inside"] is False]
            ax.plot([c["speed_ratio"] for c in out], [-c["gamma1_deg"] for c in out], "k.",
                    ms=3)
            ax.grid(False)            # the cells' own edges, no grid across them
            ax.set_yscale("log")      # |gamma1| on a log axis, labelled in degrees
            ax.yaxis.set_major_locator(FixedLocator(
                [t for t in ANGLE_TICKS if min(angles) / 1.5 <= t <= max(angles) * 1.5]
                or angles))
            ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
            ax.yaxis.set_minor_locator(NullLocator())
            ax.set_title(f"{what}, L/D = {E:g}", fontsize="medium")
            if row == len(MAP_QUANTITIES) - 1:
                ax.set_xlabel("entry speed / circular speed")
            else:
                ax.tick_params(labelbottom=False)
            if col == 0:
                ax.set_ylabel("|entry angle| [deg]")
            else:
                ax.tick_params(labelleft=False)
    bar = figure.colorbar(mesh, cax=figure.add_subplot(grid[:, -1]))
    bar.set_label(COLOUR_LABEL)
    handles = [Line2D([], [], color=c, linewidth=1.2, linestyle=s)      # type: ignore[arg-type]
               for c, s in zip(CONTOUR_COLOURS, CONTOUR_STYLES)]
    handles.append(Line2D([], [], color="k", marker=".", linestyle="", markersize=5))
    figure.legend(handles, [f"contour {t}" for t in contour_labels()] + [OUTSIDE_LABEL],
                  loc="upper center", bbox_to_anchor=(0.5, 1.0), ncol=len(handles),
                  frameon=False, fontsize="medium")
    return axes


def render_map(cells: list[dict[str, Any]], fmt: str = "png",
               dpi: int = SIMULATE_DPI) -> bytes:
    """The picture of :func:`draw_map` (deterministic bytes)."""
    from ..writers.plot import image_bytes, new_figure, rc_style

    lifts = len({c["E"] for c in cells})
    with rc_style({"svg.hashsalt": "glidecli-second-order", "font.size": 8}):
        fig = new_figure(dpi, (1.2 + 3.7 * lifts, 6.2))
        draw_map(fig, cells)
        return image_bytes(fig, fmt, dpi)


def map_text(cells: list[dict[str, Any]]) -> str:
    """The map's errors [%] as text, a block per L/D (rows |gamma1|, columns V1/V_circ; a *
    marks a cell outside the verdict's domain)."""
    lines = []
    for E in sorted({c["E"] for c in cells}):
        mine = [c for c in cells if c["E"] == E]
        ratios = sorted({c["speed_ratio"] for c in mine})
        lines.append(f"second order (Chapman), L/D = {E:g}: peak load / spherical - 1 [%] "
                     "(* outside its domain)")
        lines.append("gamma1_deg " + "".join(f"{r:>9g}" for r in ratios) + "   (V1/V_circ)")
        for g in sorted({c["gamma1_deg"] for c in mine}, reverse=True):
            row = {c["speed_ratio"]: c for c in mine if c["gamma1_deg"] == g}
            lines.append(f"{g:>10g} " + "".join(
                f"{100 * row[r]['rel_load']:>8.2f}{'*' if row[r]['inside'] is False else ' '}"
                for r in ratios))
        lines.append("")
    return "\n".join(lines)


def _percent(value: float) -> str:
    """A relative error as the map's sentences print it: 100 |value| to one decimal, "%"."""
    return f"{100 * abs(value):.1f}%"


def _largest_error(cells: list[dict[str, Any]], key: str) -> float:
    """max |``key``| over the cells that have a value (NaN if none has)."""
    values = [abs(c[key]) for c in cells if c[key] == c[key]]
    return max(values) if values else math.nan


def verdict_rule() -> str:
    """The three criteria of ``second_order_in_domain`` (:func:`judge`), in words."""
    return (f"|(L/D) tan gamma| <= {LIFT_TANGENT_MAX:g} from the entry to the peak, the largest "
            "deceleration an interior maximum, and at or below circular speed or "
            f"|gamma1| >= {GRAZING_ANGLE_DEG:g} deg")


def map_statements(cells: list[dict[str, Any]]) -> list[str]:
    """The map in sentences, computed from its cells: for each L/D, how many cells have the
    theory's peak load and peak heat flux within each of :data:`MAP_CONTOURS` of the spherical
    integration's; then the verdict: its criteria, how many cells it puts inside, and how far
    the theory is from the integration there (the accuracy it buys) and outside."""
    out = []
    for E in sorted({c["E"] for c in cells}):
        mine = [c for c in cells if c["E"] == E]
        parts = []
        for key, what in MAP_QUANTITIES:
            valued = [c for c in mine if c[key] == c[key]]
            counts = [sum(abs(c[key]) <= level for c in valued) for level in MAP_CONTOURS]
            parts.append(f"the {what} " + " and ".join(
                f"within {t} in {n}" for t, n in zip(contour_labels(), counts))
                + f" of its {len(valued)} cells")
        out.append(f"L/D = {E:g}: " + "; ".join(parts) + ".")
    inside = [c for c in cells if c["inside"]]
    judged = [c for c in cells if c["inside"] is not None]
    text = (f"The verdict second_order_in_domain ({verdict_rule()}) puts {len(inside)} of "
            f"{len(judged)} cells inside the theory's domain")
    if inside:
        text += (": there the peak load is within "
                 f"{_percent(_largest_error(inside, 'rel_load'))} and the peak heat flux within "
                 f"{_percent(_largest_error(inside, 'rel_heat'))} of the spherical integration")
        per = []
        for E in sorted({c["E"] for c in inside}):
            mine = [c for c in inside if c["E"] == E]
            per.append(f"L/D = {E:g}: {_percent(_largest_error(mine, 'rel_load'))} and "
                       f"{_percent(_largest_error(mine, 'rel_heat'))} in {len(mine)} cells")
        text += " (" + "; ".join(per) + ")"
    out.append(text + ".")
    outside = [c for c in cells if c["inside"] is False]
    if outside:
        out.append(f"Outside it (the {len(outside)} cells with a dot) the errors reach "
                   f"{_percent(_largest_error(outside, 'rel_load'))} in the peak load and "
                   f"{_percent(_largest_error(outside, 'rel_heat'))} in the peak heat flux.")
    empty = [c for c in cells if not c["rel_load"] == c["rel_load"]]
    if empty:
        out.append(f"{len(empty)} of {len(cells)} cells have no value (the spherical "
                   "integration failed).")
    return out


@dataclass
class SecondOrderMap:
    """The second-order map as ``simulate --map`` writes it and the report shows it: its
    cells (:func:`map_cell`), CSV text, PNG image and sentences."""
    cells: list[dict[str, Any]]
    csv: str
    png: bytes
    statements: list[str]


def second_order_map(cells: list[tuple[float, float, float]] | None = None,
                     dpi: int = SIMULATE_DPI,
                     mapper: Any = None) -> SecondOrderMap:
    """The :class:`SecondOrderMap` of ``cells`` (ratio, gamma1_deg, E; default
    :func:`coarse_cells`, the 210 of ``simulate --map``).  ``mapper(function, cells)`` ->
    ``[function(*cell) for cell in cells]`` (the report's and ``simulate``'s worker
    processes); in this process without one."""
    cells = coarse_cells() if cells is None else list(cells)
    found = (list(mapper(map_cell, cells)) if mapper is not None
             else [map_cell(*c) for c in cells])
    return SecondOrderMap(found, map_csv(found), render_map(found, "png", dpi),
                          map_statements(found))
