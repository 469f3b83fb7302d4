"""Checks of Figs. 22-31 (skipping paths, Sec. 5.4): ``glidecli verify`` and ``--overlay``.

Verification integrates the model of Sec. 5.4, Eqs. (87)-(88) with the kinematics (45-1)-(45-2)
(gravity dropped), from the same entry; validation integrates the full Eqs. (45) (gravity kept)
from the entry state of the spec's ``validation`` (speed V1, lift-to-drag ratio E).  Every run
goes through :func:`glidecli.motion.integrate` (:func:`skip_path`).
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Union

import numpy as np

from ..figures.skip import (
    ACC_ANGLE,
    ANGLE,
    RATIO,
    SPEED,
    Acceleration,
    Fig28,
    Paths22,
    Paths23,
    Plotted,
    Ranges,
    acceleration_figures,
    check_entry,
    curve_end_fig24,
    plotted,
)
from ..motion import Trajectory, event, exponential_rhs, integrate
from ..results import OVERLAY_LABEL, Check, Curve, family_text, number_list, overlay_curve
from ..solver import skip as sk
from ..spec import Bounded, Constants, NumberList, declared
from ..units import DEG, reference_speed_sec5, relative_deviation
from . import Checked, SphericalColumn, overlays, verifies
from . import spherical as sp

MAX_SAMPLES = 20              # entrance angles (or speeds) of verify: 3 integrations each
MAX_OVERLAY_RUNS = 2_000      # integrations of the full Eqs. (45) for --overlay (~10 ms each)


# --------------------------------------------------------------------------- validation inputs
OVERLAY_N = Bounded("2 to 400 integrations of the full Eqs. (45) per curve", ge=2, le=400,
                    integer=True)
FAR = Bounded("eta1_far in (0, 200]: the entry of the sigma1 -> 0 check", gt=0, le=200)


@dataclass(frozen=True)
class PathInputs:
    """The validation inputs of Figs. 22-23: the entry speed and lift-to-drag ratio of the
    full Eqs. (45)."""
    V1_ft_s: float = declared(SPEED)
    E: float = declared(RATIO)


@dataclass(frozen=True)
class RangeInputs:
    """The validation inputs of Fig. 24: those of Figs. 22-23, the checked entrance angles and
    the integrations per --overlay curve."""
    V1_ft_s: float = declared(SPEED)
    E: float = declared(RATIO)
    gamma1_deg: tuple[float, ...] = declared(NumberList(ANGLE))
    overlay_n: int = declared(OVERLAY_N)


@dataclass(frozen=True)
class AccelerationInputs:
    """The validation inputs of Figs. 25-27, 29-31: the checked entrance angles, the entry of
    the sigma1 -> 0 check and the integrations per --overlay curve (the entry speed is the
    figure's params.V1_ft_s)."""
    gamma1_deg: tuple[float, ...] = declared(NumberList(ACC_ANGLE))
    eta1_far: float = declared(FAR)
    overlay_n: int = declared(OVERLAY_N)


@dataclass(frozen=True)
class Fig28Inputs:
    """Fig. 28: those of Figs. 25-31 and the entry speeds of the 20-30 g claim."""
    gamma1_deg: tuple[float, ...] = declared(NumberList(ACC_ANGLE))
    eta1_far: float = declared(FAR)
    overlay_n: int = declared(OVERLAY_N)
    entry_speeds_ft_s: tuple[float, ...] = declared(NumberList(SPEED))


PathCheck = Union[Checked[Paths22, PathInputs], Checked[Paths23, PathInputs]]
RangeCheck = Checked[Ranges, RangeInputs]
AccelerationCheck = Union[Checked[Acceleration, AccelerationInputs], Checked[Fig28, Fig28Inputs]]
AnyCheck = Union[RangeCheck, AccelerationCheck]
Array = np.ndarray


def _check_work(chk: AnyCheck) -> None:
    """Bounds on the integrations of verify and --overlay (points per curve and curves per
    figure are bounded for every figure by spec.Grid and spec.NumberList)."""
    fig, val = chk.entry, chk.inputs
    for key in ("gamma1_deg", "entry_speeds_ft_s"):
        if len(getattr(val, key, ())) > MAX_SAMPLES:
            fig.fail(f"at most {MAX_SAMPLES} values (each costs integrations of verify), got "
                     f"{len(getattr(val, key)):,}", "validation", key)
    n = getattr(val, "overlay_n", None)
    if n is not None and n * len(fig.family) > MAX_OVERLAY_RUNS:
        fig.fail(f"overlay_n x {len(fig.family)} curves = {n * len(fig.family):,} integrations "
                 f"of the full Eqs. (45); at most {MAX_OVERLAY_RUNS:,}", "validation",
                 "overlay_n")


def _check_checked_entries(chk: AccelerationCheck) -> None:
    """Figs. 25-31: every checked entrance angle enters the outer atmosphere, clears the
    ground and has a load that still rises after the entry; eta1_far lies far outside."""
    fig, val = chk.entry, chk.inputs
    p = fig.params
    for g1 in val.gamma1_deg:
        check_entry(fig, g1, p.K_L, p.eta1, "params", "K_L")
    # verify integrates Eqs. (87)-(88) from the spec's eta1 to the load's maximum: the load
    # K_L sigma u^2 must still rise after the entry, d ln(sigma u^2)/dt = u (sin|gamma1| -
    # 2 K_D sigma1) > 0 with K_D = K_L/E, at every checked entrance angle
    sigma1 = float(np.exp(-p.eta1))
    for E in fig.family:
        for g1 in val.gamma1_deg:
            if 2.0 * p.K_L / E * sigma1 >= np.sin(abs(g1) * DEG):
                fig.fail(f"the entry is too deep for the checked entry at gamma1 = {g1:g} deg "
                         f"(E = {E:g}): the load would fall from the start (2 K_L sigma1 / E >= "
                         f"sin|gamma1|, Eqs. 87-88): raise eta1 or lower K_L", "params", "eta1")
    if val.eta1_far < p.eta1 + 20:
        fig.fail("must be at least params.eta1 + 20 (K_L sigma1 negligible there)",
                 "validation", "eta1_far")


# the conditions of Figs. 24-31, after the figure's own: the work first
WORK_FIRST = (_check_work,)
ACC_CHECKS = (_check_work, _check_checked_entries)


# --------------------------------------------------------------------------- integration
# gamma = 0, rising: the lowest point
def _lowest(t: float, y: Array, K_L: float, K_D: float, w: float) -> float:
    return y[3]


def _load_rate(t: float, y: Array, K_L: float, K_D: float, w: float) -> float:
    """d ln(sigma u^2) / dt = -eta' + 2 u'/u by Eqs. (45-2), (45-3) (w = 1) or (87) (w = 0): it
    falls through 0 at the largest aerodynamic load K_L sigma u^2 (Eq. 97)."""
    xi, eta, u, g = y
    return -u * np.sin(g) + 2.0 * (-K_D * u * u * np.exp(-eta) - w * np.sin(g)) / u


def _ground(t: float, y: Array, K_L: float, K_D: float, w: float) -> float:
    return y[1]


# evaluations of one skipping path: the spec's bounds (E >= 0.1, V1 <= 40,000 ft/s, eta1 <= 200)
# keep every run below ~2,000; a run past this is a bug, stopped in well under a second
BUDGET = 200_000


@dataclass
class SkipRun:
    """One integrated skipping path: the states (xi, eta, u, gamma) at its events (None where
    it did not occur) and the :class:`~glidecli.motion.Trajectory`."""
    exit: np.ndarray | None      # eta back to eta1, climbing (the end of a skip)
    low: np.ndarray | None       # the first gamma = 0 crossing upwards (the lowest point)
    peak: np.ndarray | None      # the largest aerodynamic load K_L sigma u^2
    ground: bool                 # ended on the ground (eta = 0)
    apex: bool                   # ended at an apex below eta1: the skip failed
    path: Trajectory


def skip_path(u1: float, gamma1: float, K_L: float, K_D: float, eta1: float, *, gravity: bool,
              what: str, need: Sequence[str] = (), profile: str = "tight_small",
              dense: bool = False) -> SkipRun:
    """Integrate a skipping path in time from (xi, eta, u, gamma) = (0, eta1, u1, gamma1).

    The right-hand side is :func:`glidecli.motion.exponential_rhs`: with ``gravity`` False,
    Eqs. (87)-(88) with (45-1)-(45-2) (the model of Sec. 5.4); with ``gravity`` True, the full
    Eqs. (45).  The run stops at the exit (eta back to eta1, climbing), at an apex below eta1
    (gamma back to 0 from above: the vehicle does not leave the atmosphere, the skip has
    failed) or on the ground (eta = 0); one of them must end it.

    Parameters
    ----------
    u1 : float
        [1] entry speed V1 / sqrt(lambda g).
    gamma1 : float
        [rad] entrance angle (< 0).
    K_L, K_D : float
        [1] lift and drag factors, Eqs. (46)-(47).
    eta1 : float
        [1] entry altitude h1 / lambda.
    gravity : bool
        Keep the weight (full Eqs. 45) or drop it (Eqs. 87-88).
    what : str
        Names figure and curve in an :class:`~glidecli.motion.IntegrationError`.
    need : tuple of str
        The events ("exit", "low", "peak") the caller relies on: they must occur.
    profile : str
        "tight_small" (rtol 1e-12, atol 1e-14) for checks; "overlay" or "validation" for the
        drawn curves.
    dense : bool
        Keep the dense output (``SkipRun.path(t)``).

    Returns
    -------
    SkipRun
    """
    w = 1.0 if gravity else 0.0

    # eta back to eta1, climbing: the exit
    def leave(t: float, y: Array, *args: float) -> float:
        return y[1] - eta1

    # time scale: the descent in near vacuum plus the turn at the lowest point's speed
    t_end = 50.0 * (eta1 / (u1 * max(abs(np.sin(gamma1)), 1e-3)) + 10.0 / u1) / min(
        1.0, np.exp(2.0 * gamma1 * K_D / K_L))
    events = [event("low", _lowest, direction=1, required="low" in need),
              event("peak", _load_rate, direction=-1, required="peak" in need),
              event("exit", leave, terminal=True, direction=1, required="exit" in need),
              event("ground", _ground, terminal=True, direction=-1),
              event("apex", _lowest, terminal=True, direction=-1)]
    run = integrate(exponential_rhs, (0.0, t_end), [0.0, eta1, u1, gamma1], args=(K_L, K_D, w),
                    events=events, profile=profile, dense=dense, what=what, budget=BUDGET,
                    require_terminal=True)
    peaks = run.events["peak"][1]
    peak = None
    if len(peaks):
        loads = np.exp(-peaks[:, 1]) * peaks[:, 2] ** 2
        peak = peaks[int(np.argmax(loads))]
    exit_, low = run.events["exit"][1], run.events["low"][1]
    return SkipRun(exit_[0] if len(exit_) else None, low[0] if len(low) else None, peak,
                   run.occurred("ground"), run.occurred("apex"), run)


# Figs. 25-31 plot seven quantities of the same paths (the same E, K_L, eta1 and entrance
# angles in the default spec): verify integrates each path once per process, not once per
# figure (the runs of a figure that raises are not kept: the next figure integrates again
# and names itself).  Keyed by every input of the run, the budget and the functions it calls.
ACCELERATION_RUNS = 512         # runs kept (the default spec's seven figures share 100)
_acceleration_runs: dict[tuple[Any, ...], SkipRun] = {}


def _acceleration_path(u1: float, gamma1: float, K_L: float, K_D: float, eta1: float, *,
                       gravity: bool, what: str, need: Sequence[str] = ()) -> SkipRun:
    """:func:`skip_path` of verify's Figs. 25-31 (profile "tight_small", no dense output),
    each run integrated once per process; ``what`` names the figure whose call integrated it
    (only a failed run's message shows it).  The SkipRun is shared: read it, never change it."""
    key = (float(u1), float(gamma1), float(K_L), float(K_D), float(eta1), bool(gravity),
           tuple(need), BUDGET, integrate, exponential_rhs)
    run = _acceleration_runs.get(key)
    if run is None:
        run = skip_path(u1, gamma1, K_L, K_D, eta1, gravity=gravity, need=need, what=what)
        if len(_acceleration_runs) >= ACCELERATION_RUNS:
            _acceleration_runs.clear()
        _acceleration_runs[key] = run
    return run


def _validation_state(V1_ft_s: float, const: Constants, K_L: float, E: float
                      ) -> tuple[float, float]:
    """(u1, K_D) of the validation entry: V1 / sqrt(lambda g) and K_L / E."""
    return float(V1_ft_s / reference_speed_sec5(const)), K_L / E


def _rel(a: float | Array, b: float | Array) -> float:
    return float(relative_deviation(a, b))


def _model(number: int, curve: str) -> str:
    return f"fig {number}, {curve}: Eqs. (87)-(88)"


def _full(number: int, curve: str, V1_ft_s: float) -> str:
    """The ``what`` of a run of the full Eqs. (45): it names the validation keys to change."""
    return (f"fig {number}, {curve}: full Eqs. (45), V1 = {V1_ft_s:g} ft/s "
            f"(change figures.{number}.validation)")


# --------------------------------------------------------------------------- Figs. 22-23
def _verify_path(number: int, chk: PathCheck, const: Constants, label: str, value: float,
                 gamma1_deg: float, K_L: float) -> list[Check]:
    """The rows of one path of Figs. 22-23 (``value``: its family value, gamma1_deg or K_L)."""
    eta1, E, V1 = chk.entry.params.eta1, chk.inputs.E, chk.inputs.V1_ft_s
    g1 = gamma1_deg * DEG
    model = skip_path(1.0, g1, K_L, K_L / E, eta1, gravity=False, dense=True, need=("exit",),
                      what=_model(number, label))
    path = model.path
    t = np.linspace(0.0, path.t[-1], 4001)
    xi_n, eta_n, _, g_n = path(t)
    g_n = np.clip(g_n, g1, -g1)
    xi2 = float(sk.total_range_exact(g1, K_L, eta1))
    d_eta = float(np.max(np.abs(sk.altitude(g_n, g1, K_L, eta1) / eta_n - 1)))
    d_xi93 = float(np.max(np.abs(sk.range_exact(g_n, g1, K_L, eta1) - xi_n))) / xi2
    d_xi94 = float(np.max(np.abs(sk.range_report(g_n, g1, K_L, eta1) - xi_n))) / xi2
    assert model.exit is not None              # needed: an IntegrationError otherwise
    d_exit = _rel(-model.exit[3], g1)

    u1, K_D = _validation_state(V1, const, K_L, E)
    full = skip_path(u1, g1, K_L, K_D, eta1, gravity=True, what=_full(number, label, V1))
    where = (f"full Eqs. (45) from the same entry state, V1 = {V1:g} ft/s "
             f"(u1 = {u1:.4g}), E = {E:g}")
    fex, flow = full.exit, full.low
    eta_low = float(sk.lowest_altitude(g1, K_L, eta1))
    v_low = _rel(flow[1], eta_low) if flow is not None else None
    v_exit = _rel(-fex[3], g1) if fex is not None else None
    v93 = _rel(fex[0], xi2) if fex is not None else None
    v94 = _rel(fex[0], float(sk.total_range_eq94(g1, K_L, eta1))) if fex is not None else None
    lost = "" if fex is not None else ("; the full path does not leave the atmosphere (apex "
                                       "below eta1)")
    phi = float(sk.phi_parameter(g1, K_L, eta1))
    row: dict[str, Any] = {"family_value": float(value)}
    return [
        Check(number, label, "eta(gamma), Eq. (91)", d_eta, v_low, **row, key="eta",
              note=f"verification along the integrated path; validation: lowest altitude, "
                   f"{where}{lost}"),
        Check(number, label, "xi(gamma), exact Eq. (93)", d_xi93, v93, measure="max |dev| / xi2",
              **row, key="xi_exact",
              note=f"validation: total range at the exit (eta = eta1), {where}{lost}"),
        Check(number, label, "xi(gamma), Eq. (94) (plotted)", None, v94,
              measure="rel. dev. of xi2", **row, key="xi",
              note=f"Eq. (94) expands Eq. (93) in phi = {phi:.3g}: it differs from the "
                   f"integrated model by {d_xi94:.3g} of xi2; "
                   f"validation: {where}{lost}"),
        Check(number, label, "exit angle gamma2 = -gamma1", d_exit, v_exit, **row, key="gamma2",
              note=f"exit where eta returns to eta1; validation: {where}{lost}"),
    ]


@verifies(22, validation=PathInputs, spherical=SphericalColumn(sp.paths, sp.PATH_KEYS))
def verify22(chk: Checked[Paths22, PathInputs], const: Constants) -> list[Check]:
    fig = chk.entry
    return [c for g1 in fig.family
            for c in _verify_path(22, chk, const, family_text(fig, g1), g1, g1,
                                  fig.params.K_L)]


@verifies(23, validation=PathInputs, spherical=SphericalColumn(sp.paths, sp.PATH_KEYS))
def verify23(chk: Checked[Paths23, PathInputs], const: Constants) -> list[Check]:
    fig = chk.entry
    return [c for K_L in fig.family
            for c in _verify_path(23, chk, const, family_text(fig, K_L), K_L,
                                  fig.params.gamma1_deg, K_L)]


def _overlay_path(number: int, chk: PathCheck, const: Constants,
                  cases: Sequence[tuple[str, float, float]]) -> list[Curve]:
    curves = []
    V1 = chk.inputs.V1_ft_s
    for k, (label, g1_deg, K_L) in enumerate(cases):
        u1, K_D = _validation_state(V1, const, K_L, chk.inputs.E)
        run = skip_path(u1, g1_deg * DEG, K_L, K_D, chk.entry.params.eta1, gravity=True,
                        dense=True, profile="overlay", what=_full(number, label, V1))
        t = np.linspace(0.0, run.path.t[-1], 600)
        xi, eta = run.path(t)[:2]
        curves.append(overlay_curve(xi, eta, OVERLAY_LABEL if k == 0 else None, group=k))
    return curves


@overlays(22)
def overlay22(chk: Checked[Paths22, PathInputs], const: Constants) -> list[Curve]:
    fig = chk.entry
    return _overlay_path(22, chk, const, [(family_text(fig, g1), g1, fig.params.K_L)
                                          for g1 in fig.family])


@overlays(23)
def overlay23(chk: Checked[Paths23, PathInputs], const: Constants) -> list[Curve]:
    fig = chk.entry
    return _overlay_path(23, chk, const, [(family_text(fig, K), fig.params.gamma1_deg, K)
                                          for K in fig.family])


# --------------------------------------------------------------------------- Fig. 24
@verifies(24, validation=RangeInputs, check=WORK_FIRST,
          spherical=SphericalColumn(sp.total_range, ("xi_total_exact", "xi_total")))
def verify24(chk: RangeCheck, const: Constants) -> list[Check]:
    fig = chk.entry
    eta1, E, V1 = fig.params.eta1, chk.inputs.E, chk.inputs.V1_ft_s
    checks = []
    for K_L in fig.family:
        label = family_text(fig, K_L)
        end = curve_end_fig24(fig.grid.gamma1_deg, K_L, eta1)
        sample = [g for g in chk.inputs.gamma1_deg if abs(g) <= abs(end)]
        u1, K_D = _validation_state(V1, const, K_L, E)
        d93, d95, v93, v95, lost = [], [], [], [], []
        for g1_deg in sample:
            g1 = g1_deg * DEG
            curve = f"{label}, gamma1 = {g1_deg:g} deg"
            exit_m = skip_path(1.0, g1, K_L, K_L / E, eta1, gravity=False, need=("exit",),
                               what=_model(24, curve)).exit
            assert exit_m is not None          # needed: an IntegrationError otherwise
            xi_m = exit_m[0]
            x93 = float(sk.total_range_exact(g1, K_L, eta1))
            x95 = float(sk.total_range_report(g1, K_L, eta1))
            d93.append(_rel(x93, xi_m))
            d95.append(_rel(x95, xi_m))
            fex = skip_path(u1, g1, K_L, K_D, eta1, gravity=True,
                            what=_full(24, curve, V1)).exit
            if fex is None:
                lost.append(g1_deg)
                continue
            v93.append(_rel(x93, fex[0]))
            v95.append(_rel(x95, fex[0]))
        where = (f"{len(sample)} entrance angles {number_list(sample)} deg; validation: full "
                 f"Eqs. (45), V1 = {V1:g} ft/s, E = {E:g}")
        if lost:
            where += f"; no exit from the atmosphere at {number_list(lost)} deg"
        checks.append(Check(24, label, "xi_total_exact, Eq. (93)", max(d93),
                            max(v93) if v93 else None, note=where,
                            family_value=float(K_L), key="xi_total_exact"))
        checks.append(Check(24, label, "xi_total, Eq. (95) (plotted)", None,
                            max(v95) if v95 else None,
                            family_value=float(K_L), key="xi_total",
                            note=f"Eq. (95) differs from the integrated model by up to "
                                 f"{max(d95):.3g} (its phi expansion); {where}"))
    return checks


@overlays(24)
def overlay24(chk: RangeCheck, const: Constants) -> list[Curve]:
    fig, V1 = chk.entry, chk.inputs.V1_ft_s
    eta1, E, n = fig.params.eta1, chk.inputs.E, chk.inputs.overlay_n
    curves = []
    for k, K_L in enumerate(fig.family):
        end = curve_end_fig24(fig.grid.gamma1_deg, K_L, eta1)
        g1_deg = np.linspace(fig.grid.gamma1_deg.start, end, n)
        u1, K_D = _validation_state(V1, const, K_L, E)
        xi = []
        for g in g1_deg:
            curve = f"{family_text(fig, K_L)}, gamma1 = {g:g} deg"
            fex = skip_path(u1, g * DEG, K_L, K_D, eta1, gravity=True, profile="validation",
                            what=_full(24, curve, V1)).exit
            xi.append(np.nan if fex is None else fex[0])
        curves.append(overlay_curve(-g1_deg, np.array(xi), OVERLAY_LABEL if k == 0 else None,
                                    group=k))
    return curves


# --------------------------------------------------------------------------- Figs. 25-31
def _needed(q: Plotted) -> tuple[str, ...]:
    """The event a figure's quantity is measured at."""
    return ("low",) if q.point == "low" else ("peak",)


def _measured(run: SkipRun, K_L: float, K_D: float, q: Plotted) -> float | None:
    """What a figure plots, measured on an integrated path (aerodynamic loads, Eq. 97, per u1^2)."""
    u1 = run.path.y[2, 0]
    if q.is_angle:
        return None if run.peak is None else run.peak[3]
    state = run.low if q.point == "low" else run.peak
    if state is None:
        return None
    factor = {"normal": K_L, "tangential": K_D, "total": np.hypot(K_L, K_D)}[str(q.component)]
    return factor * np.exp(-state[1]) * state[2] ** 2 / u1**2


def _closed(q: Plotted, g1: float, E: float, s: float) -> float:
    if q.is_angle:
        return float(sk.max_acceleration_inclination(g1, E, s))
    an = (sk.max_normal_acceleration(g1, E, s) if q.point == "max"
          else sk.lowest_point_normal_acceleration(g1, E, s))
    return float(q.from_normal(an, E))


# The row keys of Figs. 25-31 (Check.key): the CSV columns of the plotted quantity (K_L sigma1
# dropped) and of its exact form (figures.skip.Plotted.column, .exact_column)
ROW_KEYS = {25: ("gamma_star_deg", "gamma_star_exact_deg"),
            26: ("alpha_n_max_over_u1sq", "alpha_n_max_over_u1sq_exact"),
            27: ("alpha_t_max_over_u1sq", "alpha_t_max_over_u1sq_exact"),
            28: ("alpha_max_over_u1sq", "alpha_max_over_u1sq_exact"),
            29: ("alpha_n_low_over_u1sq", "alpha_n_low_over_u1sq_exact"),
            30: ("alpha_t_low_over_u1sq", "alpha_t_low_over_u1sq_exact"),
            31: ("alpha_low_over_u1sq", "alpha_low_over_u1sq_exact")}


_WHAT = {25: "gamma*, Eq. (99)", 26: "alpha_n,max/u1^2", 27: "alpha_t,max/u1^2",
         28: "alpha_max/u1^2", 29: "alpha_n,low/u1^2, Eq. (100)", 30: "alpha_t,low/u1^2",
         31: "alpha_low/u1^2"}


@verifies(25, 26, 27, 29, 30, 31, validation=AccelerationInputs, check=ACC_CHECKS,
          spherical={n: SphericalColumn(sp.accelerations, ROW_KEYS[n][:1])
                     for n in (25, 26, 27, 29, 30, 31)})
@verifies(28, validation=Fig28Inputs,  # the entry speeds of the 20-30 g claim (claims.skip)
          check=ACC_CHECKS, spherical=SphericalColumn(sp.accelerations, ROW_KEYS[28][:1]))
def verify_acceleration(chk: AccelerationCheck, const: Constants) -> list[Check]:
    """Figs. 25-31: the plotted value (K_L sigma1 dropped) against Eqs. (87)-(88) integrated
    from far outside (eta1_far, sigma1 -> 0), the exact column from the spec's eta1, and the
    plotted value against the full Eqs. (45) (validation)."""
    fig = chk.entry
    number = fig.number
    p, val = fig.params, chk.inputs
    s = float(sk.entry_lift(p.K_L, p.eta1))
    q = plotted(number)
    what = _WHAT[number]
    far = val.eta1_far
    checks = []
    for E in fig.family:
        K_L = p.K_L
        K_D = K_L / E
        label = family_text(fig, E)
        u1, _ = _validation_state(p.V1_ft_s, const, K_L, E)
        d_rep, d_exact, v_rep, per = [], [], [], []
        for g1_deg in val.gamma1_deg:
            g1 = g1_deg * DEG
            curve = f"{label}, gamma1 = {g1_deg:g} deg"
            # the report's normalisation is the limit sigma1 -> 0: an entry from far outside
            m_far = _measured(_acceleration_path(1.0, g1, K_L, K_D, far, gravity=False,
                                                 need=_needed(q), what=_model(
                                                     number, f"{curve}, eta1 = {far:g}")),
                              K_L, K_D, q)
            m_exact = _measured(_acceleration_path(1.0, g1, K_L, K_D, p.eta1, gravity=False,
                                                   need=_needed(q), what=_model(number, curve)),
                                K_L, K_D, q)
            assert m_far is not None and m_exact is not None   # their events were needed
            d_rep.append(_rel(_closed(q, g1, E, 0.0), m_far))
            d_exact.append(_rel(_closed(q, g1, E, s), m_exact))
            m_full = _measured(_acceleration_path(u1, g1, K_L, K_D, p.eta1, gravity=True,
                                                  what=_full(number, curve, p.V1_ft_s)),
                               K_L, K_D, q)
            if m_full is not None:
                v = _rel(_closed(q, g1, E, 0.0), m_full)
                v_rep.append(v)
                per.append(f"{g1_deg:g}: {v:.3g}")
        where = (f"gamma1 = {number_list(val.gamma1_deg)} deg, K_L = {K_L:g}; validation: full "
                 f"Eqs. (45) from eta1 = {p.eta1:g}, V1 = {p.V1_ft_s:g} ft/s "
                 f"(u1 = {u1:.4g}), aerodynamic loads (Eq. 97); by gamma1: {', '.join(per)}")
        checks.append(Check(number, label, f"{what} (plotted, K_L sigma1 dropped)", max(d_rep),
                            max(v_rep) if v_rep else None,
                            family_value=float(E), key=ROW_KEYS[number][0],
                            note=f"verification: Eqs. (87)-(88) integrated from eta1 = {far:g} "
                                 f"(sigma1 -> 0); {where}"))
        checks.append(Check(number, label, f"{what} (exact column, with K_L sigma1)",
                            max(d_exact), None, family_value=float(E), key=ROW_KEYS[number][1],
                            note=f"Eqs. (87)-(88) integrated from eta1 = {p.eta1:g}"))
    return checks


@overlays(*acceleration_figures())
def overlay_acceleration(chk: AccelerationCheck, const: Constants) -> list[Curve]:
    """Figs. 25-31: the plotted quantity measured on the full Eqs. (45), at overlay_n entrance
    angles across the grid."""
    fig = chk.entry
    number = fig.number
    p, val = fig.params, chk.inputs
    g = fig.grid.gamma1_deg
    g1_deg = np.linspace(g.start, g.end, val.overlay_n)
    q = plotted(number)
    curves = []
    for k, E in enumerate(fig.family):
        K_L = p.K_L
        u1, K_D = _validation_state(p.V1_ft_s, const, K_L, E)
        label = family_text(fig, E)
        y = []
        for gd in g1_deg:
            run = skip_path(u1, gd * DEG, K_L, K_D, p.eta1, gravity=True, profile="validation",
                            what=_full(number, f"{label}, gamma1 = {gd:g} deg", p.V1_ft_s))
            m = _measured(run, K_L, K_D, q)
            y.append(np.nan if m is None else (-m / DEG if q.is_angle else m))
        curves.append(overlay_curve(-g1_deg, np.array(y), OVERLAY_LABEL if k == 0 else None,
                                    group=k))
    return curves
