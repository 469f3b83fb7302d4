"""The spherical-Earth column of ``glidecli verify`` (Figs. 12-31): the closed forms of Secs. 5.3
and 5.4 against the full equations of motion over a *spherical*, non-rotating Earth, from the
same entry state as the figure's validation row.

The equations are those of :func:`glidecli.motion.planet.spherical_rhs` (inverse-square
gravity g = g0 (R/r)^2, the centrifugal term V^2/r, downrange measured along the surface),
written in the units of the report's Sec. 5 by :func:`glidecli.motion.planet.report_units_params`:
the only new number is R/lambda, with the report-era Earth radius R = 20.9e6 ft
(:data:`glidecli.units.EARTH_RADIUS_FT`) and the spec's lambda (23,200 ft: R/lambda = 900.9).
Each figure's entry state is its validation state: (eta1, gamma1, u1 from C or u1) for Sec. 5.3,
(eta1, gamma1, u1 = V1/sqrt(lambda g), E) for Sec. 5.4.  Every quantity is measured on the
spherical path exactly as the validation row measures it on the flat one, with the same
measure; as R -> infinity the column tends to the validation column.

:func:`add_spherical` is the hook of :func:`glidecli.checks.verify_figure`: it fills
``Check.spherical`` on the rows that each check declares with its function here
(``@verifies(..., spherical=SphericalColumn(function, keys))``), found by figure,
``Check.family_value`` and ``Check.key`` (never by their display text), and leaves None
elsewhere.  A spherical run is
cached per (entry state, R/lambda) within a process, so that figures sharing entries
(14, 15, 17, 18; 20, 21; 22, 23; 25-31) integrate each path once.
Every integration goes through :func:`glidecli.motion.integrate`.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np

from ..figures.skip import Fig22Params, plotted
from ..motion import IntegrationError, event, integrate
from ..motion.planet import (
    deceleration_rate,
    report_units_params,
    speed_acceleration,
    spherical_altitude_rhs,
    spherical_rhs,
)
from ..results import grid
from ..solver import reentry as rs
from ..solver import skip as sk
from ..units import DEG, EARTH_RADIUS_FT, max_relative_deviation, reference_speed_sec5

if TYPE_CHECKING:
    from ..motion import Trajectory
    from ..results import Check
    from ..spec import Constants

# {(family value, Check.key): deviation}: the spherical numbers of one figure
Table = dict[tuple[float, str], float]
# What a figure's check receives (a glidecli.checks.Checked of its section's entry and inputs)
# and a check's declared column (a glidecli.checks.SphericalColumn), named, not imported:
# glidecli.checks imports this module
Subject = Any
Column = Any
Array = np.ndarray

PROFILE = "full"          # rtol 1e-11, atol 1e-12: as the flat validation of Sec. 5.3
SKIP_PROFILE = "tight_small"     # as checks.skip.skip_path runs the flat validation


def radius_ratio(const: Mapping[str, float]) -> float:
    """R/lambda [1]: the Earth radius :data:`glidecli.units.EARTH_RADIUS_FT` over the spec's
    lambda."""
    return EARTH_RADIUS_FT / const["lambda_ft"]


# --------------------------------------------------------------------------- Sec. 5.3 runs
def _state(eta: float, z: Array) -> tuple[float, float, float, float]:
    return (z[0], eta, z[2], z[3])


# du/dtau = 0: a velocity extremum
def _speed_rate(eta: float, z: Array, p: Any) -> float:
    return spherical_rhs(0.0, _state(eta, z), p)[2]


# d(du/dtau)/dtau = 0: an extremum of the deceleration
def _deceleration_rate(eta: float, z: Array, p: Any) -> float:
    return speed_acceleration("spherical", _state(eta, z), p)


def deceleration(eta: Any, z: Any, p: Any) -> Any:
    """-du/dtau on the spherical Earth: the deceleration in g0 (gravity component included),
    the quantity whose value per |sin gamma1| is the report's alpha (Eq. 72)."""
    z = np.asarray(z, dtype=float)
    if z.ndim == 1:
        return -spherical_rhs(0.0, _state(eta, z), p)[2]
    return np.array([-spherical_rhs(0.0, _state(e, z[:, k]), p)[2]
                     for k, e in enumerate(np.atleast_1d(eta))])


@lru_cache(maxsize=256)
def reentry_run(u1: float, gamma1: float, eta1: float, K_D: float, radius: float
                ) -> tuple[Trajectory, Any]:
    """The zero-lift spherical path from (eta1, u1, gamma1) down to sea level, in altitude:
    the :class:`~glidecli.motion.Trajectory` (dense) with the events "velocity maximum" and
    "deceleration maximum", and its Params.  Cached per entry state and R/lambda."""
    p = report_units_params(K_D, 0.0, radius)
    events = [event("velocity maximum", _speed_rate),
              event("deceleration maximum", _deceleration_rate)]
    what = (f"spherical Earth (R/lambda = {radius:.4g}), zero lift, u1 = {u1:.6g}, "
            f"gamma1 = {gamma1 / DEG:.4g} deg, K_D = {K_D:.6g}")
    run = integrate(spherical_altitude_rhs, (eta1, 0.0), [0.0, 0.0, u1, gamma1], args=(p,),
                    events=events, profile=PROFILE, dense=True, what=what)
    return run, p


def _entry(C: float, K_B: float, eta1: float, gamma1_deg: float) -> tuple[float, float]:
    """(u1, K_D) of the heavy body with constant C entering at eta1 (Eq. 66 at pi1)."""
    pi1 = K_B * math.exp(-eta1)
    return math.sqrt(2.0 * float(rs.entry_energy(C, pi1))), -0.5 * K_B * math.sin(gamma1_deg * DEG)


def _reentry_from(C: float, K_B: float, v: Any, radius: float) -> tuple[Trajectory, Any]:
    """The spherical run of the heavy body with constant C from the entry ``v`` (a re-entry
    check's inputs: eta1, gamma1_deg)."""
    u1, K_D = _entry(C, K_B, v.eta1, v.gamma1_deg)
    return reentry_run(u1, v.gamma1_deg * DEG, v.eta1, K_D, radius)


def _maxabs(a: Any, b: Any) -> float:
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def _distribution(chk: Subject, const: Constants, keys: tuple[str, ...], velocity: bool
                  ) -> Table:
    """Figs. 12, 13, 16: u/sqrt(2C) (``velocity``) or alpha/C along the path at the grid pi,
    the heavy and the light body's closed forms under ``keys``."""
    fig, v, radius = chk.entry, chk.inputs, radius_ratio(const)
    K_B, s1 = v.K_B, abs(math.sin(v.gamma1_deg * DEG))
    out = {}
    heavy, light = keys
    for C in fig.family:
        run, p = _reentry_from(C, K_B, v, radius)
        pi1 = K_B * math.exp(-v.eta1)
        pi = grid(fig.grid.pi)
        pi = pi[(pi >= pi1) & (pi <= K_B)]
        eta = np.log(K_B / pi)
        state = run(eta)
        if velocity:
            u = state[2] / math.sqrt(2.0 * C)
            out[(C, heavy)] = max_relative_deviation(rs.velocity_ratio(pi, C), u)
            out[(C, light)] = max_relative_deviation(rs.light_velocity_ratio(pi), u)
        else:
            alpha = deceleration(eta, state, p) / s1 / C
            out[(C, heavy)] = _maxabs(rs.deceleration(pi, C) / C, alpha)
            out[(C, light)] = _maxabs(rs.light_deceleration_ratio(pi), alpha)
    return out


def velocities(chk: Subject, const: Constants, keys: tuple[str, ...]) -> Table:
    """Figs. 12, 13: u/sqrt(2C) along the path at the grid pi (Eqs. (69), (80))."""
    return _distribution(chk, const, keys, velocity=True)


def decelerations(chk: Subject, const: Constants, keys: tuple[str, ...]) -> Table:
    """Fig. 16: alpha/C along the path at the grid pi (Eqs. (73), (82))."""
    return _distribution(chk, const, keys, velocity=False)


def _best(run: Trajectory, name: str, value: Callable[[float, Array], float]
          ) -> tuple[float, Array]:
    """The occurrence of event ``name`` where ``value(eta, z)`` is largest (eta, z)."""
    etas, states = run.events[name]
    if not len(etas):
        raise IntegrationError(f"the event '{name}' did not occur", run.what)
    k = int(np.argmax([value(e, z) for e, z in zip(etas, states)]))
    return etas[k], states[k]


def maxima(chk: Subject, const: Constants, keys: tuple[str, ...]) -> Table:
    """Figs. 14, 15, 17, 18: the maxima of the spherical path against Eqs. (70)-(75), the one
    of ``keys``: pi_umax, u_max, pi_alphamax or alpha_max."""
    v, radius = chk.inputs, radius_ratio(const)
    K_B, s1 = v.K_B, abs(math.sin(v.gamma1_deg * DEG))
    (key,) = keys
    out = {}
    for C in grid(v.C):
        run, p = _reentry_from(C, K_B, v, radius)
        e_u, z_u = _best(run, "velocity maximum", lambda e, z: z[2])
        e_a, z_a = _best(run, "deceleration maximum",           # (called at once: this p)
                         lambda e, z: deceleration(e, z, p))  # noqa: B023
        pi_u = float(rs.velocity_max_point(C))
        excess = float(rs.deceleration_max_excess(C))
        closed = {"pi_umax": pi_u, "u_max": math.sqrt(2.0 / pi_u), "pi_alphamax": 1.0 + excess,
                  "alpha_max": 1.0 / excess}[key]
        found = {"pi_umax": K_B * math.exp(-e_u), "u_max": z_u[2],
                 "pi_alphamax": K_B * math.exp(-e_a),
                 "alpha_max": deceleration(e_a, z_a, p) / s1}[key]
        out[(float(C), key)] = max_relative_deviation(closed, found)
    return out


def envelope(chk: Subject, const: Constants, keys: tuple[str, ...]) -> Table:
    """Fig. 19: the brute-force largest alpha of each spherical path (deceleration-maximum
    events and end points) against Eqs. (74)-(77) and (84)-(85)."""
    v, radius = chk.inputs, radius_ratio(const)
    K_B = grid(chk.entry.grid.K_B)[::v.K_B_stride]
    s1 = abs(math.sin(v.gamma1_deg * DEG))
    out = {}
    for C in chk.entry.family:
        maxima = []
        for kb in K_B:
            run, p = _reentry_from(C, kb, v, radius)
            e = np.concatenate([run.events["deceleration maximum"][0], run.t[[0, -1]]])
            maxima.append(np.max(deceleration(e, run(e), p)) / s1)
        largest = np.array(maxima)
        heavy, light = keys
        out[(C, heavy)] = max_relative_deviation(rs.largest_deceleration(C, K_B)[0], largest)
        out[(C, light)] = max_relative_deviation(C * rs.light_largest_deceleration_ratio(K_B),
                                                 largest)
    return out


def light_body(chk: Subject, const: Constants, keys: tuple[str, ...]) -> Table:
    """Figs. 20, 21: u/sqrt(2C) (key u_over_sqrt2C) or alpha/C (alpha_over_C) of the spherical
    path at the grid eta (the entry speed u1 the figure's params)."""
    fig, v, radius = chk.entry, chk.inputs, radius_ratio(const)
    u1, eta1, g1 = fig.params.u1, v.eta1, v.gamma1_deg * DEG
    out, (key,) = {}, keys
    for K_B in fig.family:
        eta = grid(fig.grid.eta)
        eta = eta[eta <= eta1]
        C = float(rs.light_integration_constant(0.5 * u1 * u1, K_B * math.exp(-eta1)))
        run, p = reentry_run(u1, g1, eta1, -0.5 * K_B * math.sin(g1), radius)
        state = run(eta)
        if key == "u_over_sqrt2C":
            out[(K_B, key)] = max_relative_deviation(
                rs.light_velocity_ratio_altitude(eta, K_B), state[2] / math.sqrt(2.0 * C))
        else:
            alpha = deceleration(eta, state, p) / abs(math.sin(g1)) / C
            out[(K_B, key)] = _maxabs(rs.light_deceleration_ratio_altitude(eta, K_B), alpha)
    return out


# --------------------------------------------------------------------------- Sec. 5.4 runs
@dataclass(frozen=True)
class SkipEnd:
    """What a spherical skipping path gives the checks: the states (xi, eta, u, gamma) at the
    exit (eta back to eta1, climbing), at the lowest point (gamma = 0 rising) and at the largest
    aerodynamic load (Eq. 97), each None where it did not occur."""
    exit: tuple[float, ...] | None
    low: tuple[float, ...] | None
    peak: tuple[float, ...] | None


def _lowest(t: float, y: Array, p: Any) -> float:
    return y[3]


def _ground(t: float, y: Array, p: Any) -> float:
    return y[1]


# d ln(sigma u^2)/dtau falls through 0 at the peak load
def _load_rate(t: float, y: Array, p: Any) -> float:
    return deceleration_rate("spherical", y, p)


@lru_cache(maxsize=512)
def skip_run(u1: float, gamma1: float, K_L: float, K_D: float, eta1: float, radius: float
             ) -> SkipEnd:
    """The lifting spherical path from (0, eta1, u1, gamma1) in time tau, ended by the exit
    (eta = eta1 climbing), an apex below eta1 (gamma back to 0 from above: no exit) or the
    ground, as :func:`glidecli.checks.skip.skip_path` runs the flat one.  Cached."""
    p = report_units_params(K_D, K_L / K_D, radius)

    def leave(t: float, y: Array, p: Any) -> float:
        return y[1] - eta1

    t_end = 50.0 * (eta1 / (u1 * max(abs(math.sin(gamma1)), 1e-3)) + 10.0 / u1) / min(
        1.0, math.exp(2.0 * gamma1 * K_D / K_L))
    events = [event("low", _lowest, direction=1), event("peak", _load_rate, direction=-1),
              event("exit", leave, terminal=True, direction=1),
              event("ground", _ground, terminal=True, direction=-1),
              event("apex", _lowest, terminal=True, direction=-1)]
    what = (f"spherical Earth (R/lambda = {radius:.4g}), u1 = {u1:.6g}, "
            f"gamma1 = {gamma1 / DEG:.4g} deg, K_L = {K_L:g}, E = {K_L / K_D:g}")
    run = integrate(spherical_rhs, (0.0, t_end), [0.0, eta1, u1, gamma1], args=(p,),
                    events=events, profile=SKIP_PROFILE, what=what, require_terminal=True)
    peaks = run.events["peak"][1]
    peak = None
    if len(peaks):
        peak = tuple(peaks[int(np.argmax(np.exp(-peaks[:, 1]) * peaks[:, 2] ** 2))])

    def first(name: str) -> tuple[float, ...] | None:
        states = run.events[name][1]
        return tuple(states[0]) if len(states) else None

    return SkipEnd(first("exit"), first("low"), peak)


def _skip_entry(V1_ft_s: float, const: Constants, K_L: float, E: float, gamma1_deg: float,
                eta1: float) -> SkipEnd:
    u1 = float(V1_ft_s / reference_speed_sec5(const))
    return skip_run(u1, gamma1_deg * DEG, K_L, K_L / E, eta1, radius_ratio(const))


def _rel(a: Any, b: Any) -> float:
    return abs(float(a) / float(b) - 1.0)


def paths(chk: Subject, const: Constants, keys: tuple[str, ...]) -> Table:
    """Figs. 22, 23: lowest altitude, total range (Eqs. 93, 94) and exit angle (the rows of
    :data:`PATH_KEYS`)."""
    fig = chk.entry
    eta1, E = fig.params.eta1, chk.inputs.E
    out = {}
    for value in fig.family:
        p = fig.params                       # Fig. 22: a K_L for every angle; Fig. 23: v.v.
        g1_deg, K_L = ((value, p.K_L) if isinstance(p, Fig22Params) else (p.gamma1_deg, value))
        g1 = g1_deg * DEG
        end = _skip_entry(chk.inputs.V1_ft_s, const, K_L, E, g1_deg, eta1)
        if end.low is not None:
            out[(value, "eta")] = _rel(end.low[1], sk.lowest_altitude(g1, K_L, eta1))
        if end.exit is not None:
            out[(value, "xi_exact")] = _rel(end.exit[0], sk.total_range_exact(g1, K_L, eta1))
            out[(value, "xi")] = _rel(end.exit[0], sk.total_range_eq94(g1, K_L, eta1))
            out[(value, "gamma2")] = _rel(-end.exit[3], g1)
    return out


def total_range(chk: Subject, const: Constants, keys: tuple[str, ...]) -> Table:
    """Fig. 24: total range at the validation entrance angles (Eqs. 93, 95)."""
    from ..figures.skip import curve_end_fig24

    fig, val = chk.entry, chk.inputs
    eta1, E = fig.params.eta1, val.E
    out = {}
    for K_L in fig.family:
        end_angle = curve_end_fig24(fig.grid.gamma1_deg, K_L, eta1)
        d93, d95 = [], []
        for g1_deg in [g for g in val.gamma1_deg if abs(g) <= abs(end_angle)]:
            end = _skip_entry(val.V1_ft_s, const, K_L, E, g1_deg, eta1)
            if end.exit is None:
                continue
            g1 = g1_deg * DEG
            d93.append(_rel(sk.total_range_exact(g1, K_L, eta1), end.exit[0]))
            d95.append(_rel(sk.total_range_report(g1, K_L, eta1), end.exit[0]))
        if d93:
            out[(K_L, "xi_total_exact")], out[(K_L, "xi_total")] = max(d93), max(d95)
    return out


def accelerations(chk: Subject, const: Constants, keys: tuple[str, ...]) -> Table:
    """Figs. 25-31: the plotted quantity (K_L sigma1 dropped; the row of ``keys``) against
    its value measured on the spherical path (aerodynamic loads, Eq. 97, per u1^2; gamma at
    the peak load)."""
    fig = chk.entry
    q = plotted(fig.number)
    (key,) = keys
    p, val = fig.params, chk.inputs
    out = {}
    for E in fig.family:
        K_L = p.K_L
        K_D = K_L / E
        devs = []
        for g1_deg in val.gamma1_deg:
            g1 = g1_deg * DEG
            end = _skip_entry(p.V1_ft_s, const, K_L, E, g1_deg, p.eta1)
            u1 = float(p.V1_ft_s / reference_speed_sec5(const))
            if q.is_angle:
                closed = float(sk.max_acceleration_inclination(g1, E, 0.0))
                found = None if end.peak is None else end.peak[3]
            else:
                an = (sk.max_normal_acceleration(g1, E, 0.0) if q.point == "max"
                      else sk.lowest_point_normal_acceleration(g1, E, 0.0))
                closed = float(q.from_normal(an, E))
                state = end.low if q.point == "low" else end.peak
                factor = {"normal": K_L, "tangential": K_D,
                          "total": math.hypot(K_L, K_D)}[str(q.component)]
                found = (None if state is None
                         else factor * math.exp(-state[1]) * state[2] ** 2 / u1 ** 2)
            if found is not None:
                devs.append(_rel(closed, found))
        if devs:
            out[(E, key)] = max(devs)
    return out


# --------------------------------------------------------------------------- the rows
# The keys of Figs. 22-23's spherical rows: Eqs. (91), (93), (94), the exit angle
PATH_KEYS = ("eta", "xi_exact", "xi", "gamma2")


def add_spherical(column: Column | None, fig: Subject, constants: Constants,
                  checks: Iterable[Check]) -> list[Check]:
    """``checks`` with ``Check.spherical`` filled where ``column`` (the figure's check's
    :class:`~glidecli.checks.SphericalColumn`: Figs. 12-31; None: no column) applies: the rows
    of its keys get ``column.compute(fig, constants, keys)``, found by
    (:attr:`Check.family_value`, :attr:`Check.key`); None elsewhere.  A spherical integration
    that fails gives NaN on those rows and names the error in their notes; a figure whose
    checks already failed is left as it is.  A spherical number that matches no row is a bug
    (RuntimeError), never silently dropped."""
    checks = list(checks)
    keys = () if column is None else column.keys
    if (column is None or any(c.measure == "error" for c in checks)
            or not any(c.key in keys for c in checks)):
        return checks
    try:
        table = column.compute(fig, constants, keys)
    except IntegrationError as err:
        return [replace(c, spherical=math.nan, note=f"{c.note}; spherical Earth: integration "
                        f"failed: {err}".lstrip("; "))
                if c.key in keys else c for c in checks]
    rows = {(c.family_value, c.key) for c in checks if c.key in keys}
    orphans = [row for row in table if row not in rows]
    if orphans:
        raise RuntimeError(f"figure {fig.number}: spherical numbers {orphans} match no verify "
                           "row (Check.family_value, Check.key)")
    out = []
    for c in checks:
        dev = (table.get((c.family_value, c.key))
               if c.key in keys and c.family_value is not None else None)   # (no None key)
        out.append(replace(c, spherical=None if dev is None else float(dev)))
    return out
