"""Checks of Figs. 12-21 (Sec. 5.3, re-entry of a ballistic missile): ``glidecli verify`` and
the ``--overlay`` curves.

``verify`` compares each closed form with a numerical integration of its own simplified model
(Eq. 65 or its light-body form, in ln pi: :func:`simplified_path`) and with the unsimplified
equations (Eqs. 62 with gamma free, i.e. Eqs. 45 at zero lift, in altitude: :func:`full_path`)
from the entry state given in the figure's ``validation`` mapping; ``overlay`` draws the latter
as thin dashed curves.  For the full equations the deceleration is -u'/|sin gamma1|
(deceleration in g per |sin gamma1|, the alpha of Eq. 72 at the entry inclination).

Every integration goes through :func:`glidecli.motion.integrate`; the ``**options`` of the run
helpers (e.g. ``budget``, ``max_step``) are passed on to it.

The validation inputs are typed: each check declares the frozen class of its inputs (fields
declared by their validators) and receives a :class:`~glidecli.checks.Checked`, the figure's
entry (``chk.entry``, e.g. ``chk.entry.params.u1``) with those inputs (``chk.inputs.eta1``).
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Union

import numpy as np

from ..figures.reentry import (
    C_VALUE,
    K_B_VALUE,
    Distribution,
    Envelope,
    Light,
    Maxima,
)
from ..motion import event, integrate
from ..motion.equations import (
    full_equations_altitude_rhs,
    full_equations_deceleration,
    full_equations_deceleration_rate,
    full_equations_speed_rate,
    simplified_deceleration_max_condition,
    simplified_rhs,
    simplified_velocity_max_condition,
)
from ..motion.integrate import Trajectory
from ..results import OVERLAY_LABEL, Check, Curve, grid, overlay_curve
from ..solver import reentry as rs
from ..spec import MAX_GRID_POINTS, Constants, Grid, GridSpec, Number, declared
from ..units import DEG, max_relative_deviation, relative_deviation
from . import Checked, SphericalColumn, overlays, verifies
from . import spherical as sp

VELOCITY_MAX, DECELERATION_MAX = "velocity maximum", "deceleration maximum"
BOTH_MAXIMA = (VELOCITY_MAX, DECELERATION_MAX)
# Evaluations per run: the runs of the default spec take under 10,000, those at the schemas'
# bounds (K_B = 1e3, eta1 = 30) under 40,000; a run past this is stiff or wrong (~4 s).
CHECK_BUDGET = 200_000
MAX_VALIDATION_C = 50         # validation C of Figs. 14-18 (two integrations each)
MAX_ENVELOPE_RUNS = 200       # (C, K_B) pairs of Fig. 19's check (three integrations each)


# --------------------------------------------------------------------------- validation inputs
ETA1 = Number(gt=0, le=30,
              why="entry altitude eta1 = h1/lambda above sea level, at most 30 (sigma1 ~ 1e-13)")
ENTRY_ANGLE = Number(gt=-90, le=-1,
                     why="a re-entry descends steeply (Sec. 5.3): -90 < gamma1 <= -1 deg; at "
                     "gamma1 -> 0 the integration in altitude is singular")
VALIDATION_C_GRID = Grid(C_VALUE, default_spacing="log", max_n=MAX_VALIDATION_C)


@dataclass(frozen=True)
class EntryState:
    """The validation inputs of Figs. 12, 13, 16: the entry state of the checked paths, sea
    level at pi = K_B."""
    K_B: float = declared(K_B_VALUE)
    eta1: float = declared(ETA1)
    gamma1_deg: float = declared(ENTRY_ANGLE)


@dataclass(frozen=True)
class MaximaEntry:
    """The validation inputs of Figs. 14, 15, 17, 18: the C of the checked paths and their
    entry state."""
    C: GridSpec = declared(VALIDATION_C_GRID)
    K_B: float = declared(K_B_VALUE)
    eta1: float = declared(ETA1)
    gamma1_deg: float = declared(ENTRY_ANGLE)


@dataclass(frozen=True)
class EnvelopeEntry:
    """The validation inputs of Fig. 19: the entry (altitude, angle) of the checked paths and
    every how many grid K_B one is checked."""
    eta1: float = declared(ETA1)
    gamma1_deg: float = declared(ENTRY_ANGLE)
    K_B_stride: int = declared(Number(ge=1, le=MAX_GRID_POINTS, integer=True))


@dataclass(frozen=True)
class LightEntry:
    """The validation inputs of Figs. 20, 21: the entry altitude and angle of the checked paths
    (their entry speed is the figure's ``params.u1``)."""
    eta1: float = declared(ETA1)
    gamma1_deg: float = declared(ENTRY_ANGLE)


DistributionCheck = Checked[Distribution, EntryState]
MaximaCheck = Checked[Maxima, MaximaEntry]
EnvelopeCheck = Checked[Envelope, EnvelopeEntry]
LightCheck = Checked[Light, LightEntry]
AnyCheck = Union[DistributionCheck, MaximaCheck, EnvelopeCheck, LightCheck]
Options = Any                    # the keyword options of motion.integrate
Array = np.ndarray


def _check_entry(chk: AnyCheck, Cs: Sequence[float] | Array, K_B: float,
                 key_path: tuple[str, ...], remedy: str = "raise C or lower eta1") -> None:
    """Every C must give a real entry speed at the validation entry point (eps1 > 0)."""
    pi1 = K_B * math.exp(-chk.inputs.eta1)
    eps1 = rs.entry_energy(np.asarray(Cs, dtype=float), pi1)
    if np.any(eps1 <= 0):
        bad = np.asarray(Cs)[eps1 <= 0][0]
        chk.fail(f"C = {bad:g} has no real entry speed at eta1 = {chk.inputs.eta1:g} "
                 f"with K_B = {K_B:g} (C + Ei(pi1) <= 0): {remedy}", *key_path)


def _low(g: GridSpec) -> float:
    """The smaller end of a grid whose stop is required."""
    assert g.stop is not None
    return min(g.start, g.stop)


def _check_entry_speed(chk: DistributionCheck) -> None:
    """Figs. 12, 13, 16: a real entry speed for every C at the validation entry."""
    _check_entry(chk, chk.entry.family, chk.inputs.K_B, ("validation", "eta1"))


def _check_sea_level(chk: DistributionCheck) -> None:
    """Figs. 12, 13, 16: sea level (pi = K_B) lies above the grid's first pi."""
    if _low(chk.entry.grid.pi) >= chk.inputs.K_B:
        chk.fail("validation K_B (sea level, pi = K_B) must lie above the grid's first pi",
                 "validation", "K_B")


def _check_points_on_path(chk: DistributionCheck) -> None:
    """Figs. 12, 13, 16: at least 2 grid points on the checked path."""
    v = chk.inputs
    pi, pi1 = grid(chk.entry.grid.pi), v.K_B * math.exp(-v.eta1)
    if np.count_nonzero((pi >= pi1) & (pi <= v.K_B)) < 2:
        chk.fail(f"fewer than 2 grid points lie on the checked path, pi from pi1 = "
                 f"K_B exp(-eta1) = {pi1:.3g} to K_B = {v.K_B:g}: raise eta1 or widen the "
                 "grid", "validation", "eta1")


# the conditions of Figs. 12, 13, 16, in order (after the figure's own, its grid's speed)
DISTRIBUTION_CHECKS = (_check_entry_speed, _check_sea_level, _check_points_on_path)


def _check_maxima(chk: MaximaCheck) -> None:
    v = chk.inputs
    Cs = grid(v.C)
    _check_entry(chk, Cs, v.K_B, ("validation", "eta1"))
    pi1 = v.K_B * math.exp(-v.eta1)
    if np.any(rs.velocity_max_point(Cs) <= pi1):
        chk.fail("the velocity maximum must lie below the entry altitude: raise eta1",
                 "validation", "eta1")
    if np.any(rs.deceleration_max_point(Cs) >= v.K_B):
        chk.fail("the deceleration maximum must lie above sea level: K_B must exceed the root "
                 "of Eq. (74) for every validation C", "validation", "K_B")


def _check_envelope(chk: EnvelopeCheck) -> None:
    fig = chk.entry
    g = fig.grid.K_B
    assert g.stop is not None
    low_end = "start" if g.start <= g.stop else "stop"
    _check_entry(chk, fig.family, min(g.start, g.stop), ("grid", "K_B", low_end),
                 remedy="raise the grid's smallest K_B, raise C or lower validation.eta1")
    # the checks integrate from the entry down: it must lie above every deceleration maximum,
    # which is at pi > 1 (E18), so pi1 = K_B exp(-eta1) < 1 for the grid's largest K_B
    pi1 = max(abs(g.start), abs(g.stop)) * math.exp(-chk.inputs.eta1)
    if pi1 >= 1.0:
        chk.fail(f"the entry must lie above the deceleration maxima (pi1 = K_B exp(-eta1) < 1 "
                 f"for the largest K_B, per E18), got pi1 = {pi1:.3g}: raise eta1",
                 "validation", "eta1")
    stride = chk.inputs.K_B_stride
    runs = len(fig.family) * -(-g.n // stride)
    if runs > MAX_ENVELOPE_RUNS:
        chk.fail(f"the check integrates 3 paths for each C and every K_B_stride-th K_B: at "
                 f"most {MAX_ENVELOPE_RUNS} (C, K_B) pairs (~30 s), got {runs}: raise "
                 "K_B_stride", "validation", "K_B_stride")


def _check_light(chk: LightCheck) -> None:
    g = chk.entry.grid.eta
    assert g.stop is not None
    if chk.inputs.eta1 < max(g.start, g.stop):
        chk.fail("the entry altitude must be at or above the grid's highest eta",
                 "validation", "eta1")


def _label(chk: AnyCheck, curve: str, keys: str) -> str:
    """The start of an IntegrationError message: figure, curve and the spec keys to change."""
    return f"fig {chk.number}, {curve} (change figures.{chk.number}.{keys})"


# --------------------------------------------------------------------------- integrations
def simplified_path(pi1: float, eps1: float, pi_end: float, what: str, light: bool = False,
                    require: Sequence[str] = (), **options: Options) -> Trajectory:
    """Eq. (65), d eps/ds = 1 - pi eps (heavy body), or d eps/ds = -pi eps (light body,
    Sec. 5.3.1), integrated in s = ln pi and y = ln eps from (pi1, eps1 > 0) to ``pi_end``.

    Events :data:`VELOCITY_MAX` (pi eps = 1) and :data:`DECELERATION_MAX`
    (eps (1 - pi) + 1 = 0, i.e. d alpha/ds = 0); those named in ``require`` must occur.
    Returns the :class:`~glidecli.motion.Trajectory` in s with dense output of ln eps."""
    gravity = 0.0 if light else 1.0
    events = [event(VELOCITY_MAX, simplified_velocity_max_condition,
                    required=VELOCITY_MAX in require),
              event(DECELERATION_MAX, simplified_deceleration_max_condition,
                    required=DECELERATION_MAX in require)]
    return integrate(simplified_rhs, (math.log(pi1), math.log(pi_end)), [math.log(eps1)],
                     args=(gravity,), events=events, profile="tight_small", dense=True,
                     what=what, **{"budget": CHECK_BUDGET, **options})


def full_path(u1: float, gamma1: float, eta1: float, K_D: float, what: str,
              require: Sequence[str] = (), **options: Options) -> Trajectory:
    """Eqs. (62) with gamma free (Eqs. 45, zero lift) from the entry state (eta1, u1, gamma1)
    down to sea level, in altitude eta; events :data:`VELOCITY_MAX` (u' = 0) and
    :data:`DECELERATION_MAX` (d/dtau of -u' = 0), those named in ``require`` must occur.
    Returns the :class:`~glidecli.motion.Trajectory` in eta with dense output."""
    events = [event(VELOCITY_MAX, full_equations_speed_rate,
                    required=VELOCITY_MAX in require),
              event(DECELERATION_MAX, full_equations_deceleration_rate,
                    required=DECELERATION_MAX in require)]
    return integrate(full_equations_altitude_rhs, (eta1, 0.0), [0.0, 0.0, u1, gamma1],
                     args=(K_D,), events=events, profile="full", dense=True, what=what,
                     **{"budget": CHECK_BUDGET, **options})


def _entry(C: float, K_B: float, eta1: float, gamma1_deg: float) -> tuple[float, float, float]:
    """The entry state of the heavy body with constant C: pi1 = K_B exp(-eta1),
    eps1 from Eq. (66) at pi1, and the drag factor K_D = -K_B sin(gamma1)/2."""
    pi1 = K_B * math.exp(-eta1)
    eps1 = float(rs.entry_energy(C, pi1))
    K_D = -0.5 * K_B * math.sin(gamma1_deg * DEG)
    return pi1, eps1, K_D


def _eps(run: Trajectory, s: Array | float) -> Array:
    """eps at s = ln pi from a :func:`simplified_path` run (its state is ln eps)."""
    return np.exp(run(np.asarray(s, dtype=float))[0])


def _maxabs(a: Array | float, b: Array | float) -> float:
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def _full_alpha(state: Array, eta: Array | float, K_D: float, gamma1: float) -> Array:
    """-u'/|sin gamma1| of Eqs. (45) at the states ``state`` (deceleration in g per |sin g1|)."""
    return full_equations_deceleration(eta, state, K_D) / -math.sin(gamma1)


# --------------------------------------------------------------------------- Figs. 12, 13, 16
def _distribution_runs(chk: DistributionCheck, C: float, **options: Options
                       ) -> tuple[Array, Trajectory, Trajectory, Array, float, float]:
    """For one C of Figs. 12, 13, 16: the grid points on the path (pi1 <= pi <= K_B), the
    simplified-model runs (heavy, light) and the full-equation states from the entry state."""
    v = chk.inputs
    K_B, eta1, g1 = v.K_B, v.eta1, v.gamma1_deg
    pi1, eps1, K_D = _entry(C, K_B, eta1, g1)
    pi = grid(chk.entry.grid.pi)
    pi = pi[(pi >= pi1) & (pi <= K_B)]
    what = _label(chk, f"C = {C:g}", "validation: K_B, eta1, gamma1_deg")
    heavy = simplified_path(pi1, eps1, K_B, f"{what}: Eq. (65), heavy body", **options)
    light = simplified_path(pi1, C * math.exp(-pi1), K_B, f"{what}: light body", light=True,
                            **options)
    full = full_path(math.sqrt(2.0 * eps1), g1 * DEG, eta1, K_D, f"{what}: full Eqs. (45)",
                     **options)
    state = full(np.log(K_B / pi))
    return pi, heavy, light, state, K_D, g1 * DEG


@verifies(12, 13, validation=EntryState, check=DISTRIBUTION_CHECKS,
          spherical=SphericalColumn(sp.velocities, ("u_over_sqrt2C", "u_over_sqrt2C_light")))
def verify_velocity(chk: DistributionCheck, const: Constants) -> list[Check]:
    """Figs. 12-13: Eqs. (69) and (80) against Eq. (65) and the full Eqs. (45)."""
    fig, checks = chk.entry, []
    for C in fig.family:
        pi, heavy, light, state, _, _ = _distribution_runs(chk, C)
        s = np.log(pi)
        scale = math.sqrt(2.0 * C)
        full = state[2] / scale
        closed, closed_light = rs.velocity_ratio(pi, C), rs.light_velocity_ratio(pi)
        worst = pi[np.argmax(relative_deviation(closed, full))]
        checks.append(Check(fig.number, f"C = {C:g}", "u/sqrt(2C), heavy body (Eq. 69)",
                            max_relative_deviation(closed, np.sqrt(_eps(heavy, s) / C)),
                            max_relative_deviation(closed, full),
                            family_value=float(C), key="u_over_sqrt2C",
                            note=f"{pi.size} points, pi {pi[0]:.3g}-{pi[-1]:.3g}; full Eqs. (45) "
                                 f"worst at pi = {worst:.3g}"))
        worst = pi[np.argmax(relative_deviation(closed_light, full))]
        checks.append(Check(fig.number, f"C = {C:g}", "u/sqrt(2C), light body (Eq. 80)",
                            max_relative_deviation(closed_light, np.sqrt(_eps(light, s) / C)),
                            max_relative_deviation(closed_light, full),
                            family_value=float(C), key="u_over_sqrt2C_light",
                            note=f"full Eqs. (45) worst at pi = {worst:.3g} (terminal phase)"))
    return checks


@overlays(12, 13)
def overlay_velocity(chk: DistributionCheck, const: Constants) -> list[Curve]:
    """Figs. 12-13: u/sqrt(2C) along the full Eqs. (45)."""
    curves = []
    for k, C in enumerate(chk.entry.family):
        pi, _, _, state, _, _ = _distribution_runs(chk, C)
        curves.append(overlay_curve(pi, state[2] / math.sqrt(2.0 * C),
                                    OVERLAY_LABEL if k == 0 else None, group=k))
    return curves


@verifies(16, validation=EntryState, check=DISTRIBUTION_CHECKS,
          spherical=SphericalColumn(sp.decelerations, ("alpha_over_C", "alpha_over_C_light")))
def verify_deceleration(chk: DistributionCheck, const: Constants) -> list[Check]:
    """Fig. 16: Eqs. (73) and (82) against Eq. (65) and the full Eqs. (45)."""
    checks = []
    for C in chk.entry.family:
        pi, heavy, light, state, K_D, g1 = _distribution_runs(chk, C)
        s = np.log(pi)
        eta = np.log(chk.inputs.K_B / pi)
        full = _full_alpha(state, eta, K_D, g1) / C
        closed = rs.deceleration(pi, C) / C
        closed_light = rs.light_deceleration_ratio(pi)
        checks.append(Check(16, f"C = {C:g}", "alpha/C, heavy body (Eq. 73)",
                            _maxabs(closed, (pi * _eps(heavy, s) - 1.0) / C), _maxabs(closed, full),
                            measure="max abs. dev. of alpha/C (peak ~ 1/e)",
                            family_value=float(C), key="alpha_over_C"))
        checks.append(Check(16, f"C = {C:g}", "alpha/C, light body (Eq. 82)",
                            _maxabs(closed_light, pi * _eps(light, s) / C),
                            _maxabs(closed_light, full),
                            measure="max abs. dev. of alpha/C (peak ~ 1/e)",
                            family_value=float(C), key="alpha_over_C_light"))
    return checks


@overlays(16)
def overlay_deceleration(chk: DistributionCheck, const: Constants) -> list[Curve]:
    """Fig. 16: alpha/C along the full Eqs. (45)."""
    curves = []
    for k, C in enumerate(chk.entry.family):
        pi, _, _, state, K_D, g1 = _distribution_runs(chk, C)
        eta = np.log(chk.inputs.K_B / pi)
        curves.append(overlay_curve(pi, _full_alpha(state, eta, K_D, g1) / C,
                                    OVERLAY_LABEL if k == 0 else None, group=k))
    return curves


# --------------------------------------------------------------------------- Figs. 14, 15, 17, 18
def _best_event(run: Trajectory, name: str, value: Callable[[float, Array], float]
                ) -> tuple[float, Array]:
    """The occurrence of event ``name`` of a run where ``value(t, y)`` is largest (a run of
    the full equations also meets the deceleration minimum of the early, gravity-driven
    phase).  Returns (t, y)."""
    ts, ys = run.events[name]
    k = int(np.argmax([value(t, y) for t, y in zip(ts, ys)]))
    return ts[k], ys[k]


def _maxima_runs(chk: MaximaCheck, **options: Options
                 ) -> tuple[Array, dict[str, Array], dict[str, Array]]:
    """For Figs. 14, 15, 17, 18: per validation C, the simplified model's maxima (events of
    Eq. 65 in ln pi) and the full equations' maxima (events of Eqs. 45), from the entry state.
    Returns arrays C, and dicts of pi_umax, u_max, pi_alphamax, alpha_max for both."""
    v = chk.inputs
    Cs = grid(v.C)
    K_B, eta1, g1 = v.K_B, v.eta1, v.gamma1_deg
    simp: dict[str, list[float]] = {k: [] for k in ("pi_umax", "u_max", "pi_alphamax",
                                                    "alpha_max")}
    full: dict[str, list[float]] = {k: [] for k in simp}
    for C in Cs:
        pi1, eps1, K_D = _entry(C, K_B, eta1, g1)
        what = _label(chk, f"C = {C:g}", "validation: C, K_B, eta1, gamma1_deg")
        run = simplified_path(pi1, eps1, K_B, f"{what}: Eq. (65)", require=BOTH_MAXIMA,
                              **options)
        s_u, y_u = _best_event(run, VELOCITY_MAX, lambda t, y: y[0])
        s_a, y_a = _best_event(run, DECELERATION_MAX, lambda t, y: t + y[0])
        simp["pi_umax"].append(math.exp(s_u))
        simp["u_max"].append(math.sqrt(2.0 * math.exp(y_u[0])))
        simp["pi_alphamax"].append(math.exp(s_a))
        simp["alpha_max"].append(math.exp(s_a + y_a[0]) - 1.0)
        sol = full_path(math.sqrt(2.0 * eps1), g1 * DEG, eta1, K_D, f"{what}: full Eqs. (45)",
                        require=BOTH_MAXIMA, **options)
        e_u, y_u = _best_event(sol, VELOCITY_MAX, lambda t, y: y[2])
        # (called at once: the lambda's K_D is this C's)
        e_a, y_a = _best_event(sol, DECELERATION_MAX,
                               lambda t, y: float(full_equations_deceleration(t, y, K_D)))  # noqa: B023
        full["pi_umax"].append(K_B * math.exp(-e_u))
        full["u_max"].append(y_u[2])
        full["pi_alphamax"].append(K_B * math.exp(-e_a))
        full["alpha_max"].append(float(_full_alpha(y_a, e_a, K_D, g1 * DEG)))
    return Cs, {k: np.array(x) for k, x in simp.items()}, {k: np.array(x) for k, x in full.items()}


def _closed_maxima(C: Array) -> dict[str, Array]:
    pi_u = rs.velocity_max_point(C)
    d = rs.deceleration_max_excess(C)
    return {"pi_umax": pi_u, "u_max": np.sqrt(2.0 / pi_u), "pi_alphamax": 1.0 + d,
            "alpha_max": 1.0 / d}


_MAXIMA = {14: ("pi_umax", "pi at the velocity maximum (Eq. 70)"),
           15: ("u_max", "u_max (Eq. 71)"),
           17: ("pi_alphamax", "pi at the deceleration maximum (Eq. 74)"),
           18: ("alpha_max", "alpha_max (Eq. 75)")}


@verifies(14, 15, 17, 18, validation=MaximaEntry, check=_check_maxima,
          spherical={n: SphericalColumn(sp.maxima, (key,)) for n, (key, _) in _MAXIMA.items()})
def verify_maxima(chk: MaximaCheck, const: Constants) -> list[Check]:
    """Figs. 14-15, 17-18: the roots of Eqs. (70), (74) and Eqs. (71), (75) against events."""
    key, what = _MAXIMA[chk.number]
    Cs, simp, full = _maxima_runs(chk)
    closed = _closed_maxima(Cs)[key]
    return [Check(chk.number, f"C = {C:g}", what,
                  max_relative_deviation(closed[i], simp[key][i]),
                  max_relative_deviation(closed[i], full[key][i]), family_value=float(C), key=key,
                  note="events on Eq. (65) and on Eqs. (45), entry eta1 = "
                       f"{chk.inputs.eta1:g}, gamma1 = {chk.inputs.gamma1_deg:g} deg")
            for i, C in enumerate(Cs)]


@overlays(14, 15, 17, 18)
def overlay_maxima(chk: MaximaCheck, const: Constants) -> list[Curve]:
    """Figs. 14-15, 17-18: the maxima of the full Eqs. (45)."""
    key, _ = _MAXIMA[chk.number]
    Cs, _, full = _maxima_runs(chk)
    y = full[key]
    if chk.number == 15:
        y = y / np.sqrt(2.0 * Cs)
    return [overlay_curve(Cs, y, OVERLAY_LABEL)]


# --------------------------------------------------------------------------- Fig. 19
def _envelope_runs(chk: EnvelopeCheck, C: float, **options: Options
                   ) -> tuple[Array, Array, Array, Array]:
    """For one C of Fig. 19: the subsampled K_B, the brute-force largest alpha along the
    simplified model (Eq. 65 from the entry to sea level: events and end points) and along
    the full Eqs. (45); and the light body's largest drag deceleration along its own model."""
    v = chk.inputs
    K_B = grid(chk.entry.grid.K_B)[::v.K_B_stride]
    eta1, g1 = v.eta1, v.gamma1_deg
    simp: list[float] = []
    light: list[float] = []
    full: list[float] = []
    for kb in K_B:
        pi1, eps1, K_D = _entry(C, kb, eta1, g1)
        what = _label(chk, f"C = {C:g}, K_B = {kb:.4g}",
                      "validation: eta1, gamma1_deg, or grid.K_B")
        run = simplified_path(pi1, eps1, kb, f"{what}: Eq. (65), heavy body", **options)
        s = np.concatenate([run.events[DECELERATION_MAX][0], run.t[[0, -1]]])
        simp.append(np.max(np.exp(s) * _eps(run, s) - 1.0))
        run = simplified_path(pi1, C * math.exp(-pi1), kb, f"{what}: light body", light=True,
                              **options)
        s = np.concatenate([run.events[DECELERATION_MAX][0], run.t[[0, -1]]])
        light.append(np.max(np.exp(s) * _eps(run, s)))
        sol = full_path(math.sqrt(2.0 * eps1), g1 * DEG, eta1, K_D, f"{what}: full Eqs. (45)",
                        **options)
        e = np.concatenate([sol.events[DECELERATION_MAX][0], sol.t[[0, -1]]])
        full.append(np.max(_full_alpha(sol(e), e, K_D, g1 * DEG)))
    return K_B, np.array(simp), np.array(light), np.array(full)


@verifies(19, validation=EnvelopeEntry, check=_check_envelope,
          spherical=SphericalColumn(sp.envelope, ("alpha_env", "alpha_env_light")))
def verify_envelope(chk: EnvelopeCheck, const: Constants) -> list[Check]:
    """Fig. 19: Eqs. (74)-(77) and (84)-(85) against brute-force maxima of integrated paths."""
    checks = []
    for C in chk.entry.family:
        K_B, simp, light_num, full = _envelope_runs(chk, C)
        closed = rs.largest_deceleration(C, K_B)[0]
        checks.append(Check(19, f"C = {C:g}", "largest alpha along the path (Eqs. 74-77)",
                            max_relative_deviation(closed, simp),
                            max_relative_deviation(closed, full),
                            family_value=float(C), key="alpha_env",
                            note=f"{K_B.size} K_B from {K_B[0]:.3g} to {K_B[-1]:.3g}, brute-force "
                                 "maximum over each integrated path; full Eqs. (45) worst at "
                                 f"K_B = {K_B[np.argmax(relative_deviation(closed, full))]:.3g}"))
        light = C * rs.light_largest_deceleration_ratio(K_B)
        checks.append(Check(19, f"C = {C:g}", "light body, largest alpha (Eqs. 84-85)",
                            max_relative_deviation(light, light_num),
                            max_relative_deviation(light, full),
                            family_value=float(C), key="alpha_env_light",
                            note="light-body envelope against its own model and the full "
                                 "equations"))
    return checks


@overlays(19)
def overlay_envelope(chk: EnvelopeCheck, const: Constants) -> list[Curve]:
    """Fig. 19: the largest deceleration along the full Eqs. (45)."""
    curves = []
    for k, C in enumerate(chk.entry.family):
        K_B, _, _, full = _envelope_runs(chk, C)
        curves.append(overlay_curve(K_B, full, OVERLAY_LABEL if k == 0 else None, group=k))
    return curves


# --------------------------------------------------------------------------- Figs. 20, 21
def _light_runs(chk: LightCheck, K_B: float, **options: Options
                ) -> tuple[float, Array, Trajectory, Array, float, float]:
    """For one K_B of Figs. 20-21: the light-body constant C = eps1 exp(pi1) of the entry
    state (u1 of the figure's params), the grid eta below the entry, the light-body run (in
    ln pi) and the full states."""
    u1, eta1, g1 = chk.entry.params.u1, chk.inputs.eta1, chk.inputs.gamma1_deg
    eta = grid(chk.entry.grid.eta)
    eta = eta[eta <= eta1]
    pi1, eps1 = K_B * math.exp(-eta1), 0.5 * u1 * u1
    C = float(rs.light_integration_constant(eps1, pi1))
    what = _label(chk, f"K_B = {K_B:g}", "params.u1 or validation: eta1, gamma1_deg")
    light = simplified_path(pi1, eps1, K_B, f"{what}: light body", light=True, **options)
    K_D = -0.5 * K_B * math.sin(g1 * DEG)
    full = full_path(u1, g1 * DEG, eta1, K_D, f"{what}: full Eqs. (45)", **options)
    return C, eta, light, full(eta), K_D, g1 * DEG


@verifies(20, 21, validation=LightEntry, check=_check_light,
          spherical={20: SphericalColumn(sp.light_body, ("u_over_sqrt2C",)),
                     21: SphericalColumn(sp.light_body, ("alpha_over_C",))})
def verify_light(chk: LightCheck, const: Constants) -> list[Check]:
    """Figs. 20-21: Eqs. (81), (83) against the light-body model and the full Eqs. (45)."""
    checks = []
    for K_B in chk.entry.family:
        C, eta, light, state, K_D, g1 = _light_runs(chk, K_B)
        pi = K_B * np.exp(-eta)
        eps = _eps(light, np.log(pi))
        if chk.number == 20:
            closed = rs.light_velocity_ratio_altitude(eta, K_B)
            full = state[2] / math.sqrt(2.0 * C)
            worst = eta[np.argmax(relative_deviation(closed, full))]
            checks.append(Check(20, f"K_B = {K_B:g}", "u/sqrt(2C), light body (Eq. 81)",
                                max_relative_deviation(closed, np.sqrt(eps / C)),
                                max_relative_deviation(closed, full),
                                family_value=float(K_B), key="u_over_sqrt2C",
                                note=f"C = eps1 exp(pi1) = {C:.6g} from "
                                     f"u1 = {chk.entry.params.u1:g}; full Eqs. (45) worst at "
                                     f"eta = {worst:.3g}"))
        else:
            closed = rs.light_deceleration_ratio_altitude(eta, K_B)
            checks.append(Check(21, f"K_B = {K_B:g}", "alpha/C, light body (Eq. 83)",
                                _maxabs(closed, pi * eps / C),
                                _maxabs(closed, _full_alpha(state, eta, K_D, g1) / C),
                                measure="max abs. dev. of alpha/C (peak 1/e)",
                                family_value=float(K_B), key="alpha_over_C",
                                note=f"C = eps1 exp(pi1) = {C:.6g}"))
    return checks


@overlays(20, 21)
def overlay_light(chk: LightCheck, const: Constants) -> list[Curve]:
    """Figs. 20-21: u/sqrt(2C) or alpha/C along the full Eqs. (45), against altitude."""
    curves = []
    for k, K_B in enumerate(chk.entry.family):
        C, eta, _, state, K_D, g1 = _light_runs(chk, K_B)
        y = (state[2] / math.sqrt(2.0 * C) if chk.number == 20
             else _full_alpha(state, eta, K_D, g1) / C)
        curves.append(overlay_curve(y, eta, OVERLAY_LABEL if k == 0 else None, group=k))
    return curves
