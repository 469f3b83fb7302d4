"""Checks of Figs. 7-11 (Secs. 5.1-5.2) against numerical integrations, and their ``--overlay``
curves.

Figs. 7-9: the shallow-path closed forms (49)-(52) against Eqs. (48) integrated as a
differential-algebraic system (verification) and against the unsimplified Eqs. (45) started on
the shallow path (validation: what the shallow-path model costs).  Figs. 10-11: the peak of the
corrected Eq. (61) (E12) against Eqs. (57) integrated in time to the apex (verification) and
against Eqs. (45) with gamma = 90 deg and K_L = 0 (validation; the same model, exact for
vertical flight).  Every integration goes through :func:`glidecli.motion.integrate`, with an
evaluation budget fitted to what the bounded spec needs, and a ``what`` that names the spec keys
which set the run's length (an IntegrationError then says which key to change).
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Union

import numpy as np

from ..figures.shallow_sounding import (
    FLAT_LIMIT,
    LIFT,
    LIFT_DRAG,
    U_LOW,
    U_MAX,
    Fig7,
    Fig10,
    Fig11,
    SpeedFromZeroGrid,
    SpeedGrid,
    fig07_start,
    fig10,
    fig11,
    floor_speed,
)
from ..motion import event, integrate
from ..motion.equations import exponential_timed_rhs, shallow_dae_rhs, vertical_rhs
from ..results import OVERLAY_LABEL, Check, grid, overlay_curve
from ..solver import shallow as sh
from ..spec import Constants, FigureSpec, NoParams, Number, declared
from ..units import DEG, max_relative_deviation
from . import Budget, Checked, overlays, verifies

if TYPE_CHECKING:
    from ..figures.shallow_sounding import Fig10, Fig11
    from ..motion import Trajectory
    from ..results import Curve, FigureResult
    from ..spec import Constants

SAMPLES = 3000          # dense-output samples of a run, from its start to its end
FULL_T_MAX = 1e5        # time limit of an Eqs. (45) run from the shallow path
DAE_T_MAX = 1e6         # time limit of an Eqs. (48) run
# Right-hand-side evaluations: a run of Eqs. (45) from the shallow path needs about
# 4,000 E / u_low^2 (390,000 at the spec's bounds E = 100, u_low = 0.05; ~110,000 a second);
# a vertical climb to the apex at most ~1,500 (u1 = 30, K_D = 100).
SHALLOW_BUDGET = 1_000_000
APEX_BUDGET = 100_000
MAX_CHECK_POINTS = 101        # u1 values per curve at which Figs. 10-11 integrate two paths
K_L_GROUND_MAX = 400          # 1/sqrt(400) = U_LOW: the ground speed of a validation run


# --------------------------------------------------------------------------- validation inputs
START_SPEED = Number(gt=0, le=U_MAX,
                     why=f"the validation run starts on the shallow path at this u, at most 30: "
                     f"{FLAT_LIMIT}")
LIFT_GROUND = Number(gt=0, le=K_L_GROUND_MAX,
                     why=f"K_L of Eq. (47) up to {K_L_GROUND_MAX}: the validation run ends on the "
                     f"ground at u = 1/sqrt(K_L), which must stay >= {U_LOW} (below, the runs "
                     "take minutes)")


@dataclass(frozen=True)
class ShallowFamilyInputs:
    """Fig. 7: the lift-to-drag ratio of the validation runs and the speed they start at."""
    E: float = declared(LIFT_DRAG)
    u_start: float = declared(START_SPEED)


@dataclass(frozen=True)
class GroundInputs:
    """Fig. 8: the lift factor of the validation runs (they end on the ground) and their
    start."""
    K_L: float = declared(LIFT_GROUND)
    u_start: float = declared(START_SPEED)


@dataclass(frozen=True)
class ShallowInputs:
    """Fig. 9: the lift factor and lift-to-drag ratio of the validation run and its start."""
    K_L: float = declared(LIFT)
    E: float = declared(LIFT_DRAG)
    u_start: float = declared(START_SPEED)


@dataclass(frozen=True)
class PeakInputs:
    """Figs. 10-11: the u1 values per curve at which two paths are integrated to the apex."""
    n_points: int = declared(Number(ge=2, le=MAX_CHECK_POINTS, integer=True,
                                    why=f"u1 values per curve at which two paths are integrated "
                                    f"to the apex: 2 to {MAX_CHECK_POINTS}"))

# A validation run of Eqs. (45) from the shallow path down to speed u_low costs about
# RUN_COST * E / u_low^2 evaluations (measured: 390,000 at E = 100, u_low = 0.05, ~4 s); the
# runs of one figure together stay below MAX_VALIDATION_EVALUATIONS (~30 s).
RUN_COST = 10.0
MAX_VALIDATION_EVALUATIONS = 3_000_000


Fig7Check = Checked[Fig7, ShallowFamilyInputs]
Fig8Check = Checked[FigureSpec[SpeedFromZeroGrid, NoParams], GroundInputs]
Fig9Check = Checked[FigureSpec[SpeedGrid, NoParams], ShallowInputs]
PeakCheck = Union[Checked[Fig10, PeakInputs], Checked[Fig11, PeakInputs]]


def _runs_cost(runs: Sequence[tuple[float, float]]) -> float:
    """The evaluations of validation runs ``runs`` ((E, u_low) each) together."""
    return sum(RUN_COST * E / u_low ** 2 for E, u_low in runs)


def _shallow_budget(runs: Callable[[Any], Sequence[tuple[float, float]]], *key: str) -> Budget:
    """The :class:`~glidecli.checks.Budget` of the validation runs ``runs(fig)`` of Figs. 7-9,
    refused at ``key``."""
    return Budget(lambda fig: _runs_cost(runs(fig)), MAX_VALIDATION_EVALUATIONS, key,
                  "Eqs. (45)", "fewer values, a smaller E or a higher grid start")


def validation_low(chk: Fig8Check | Fig9Check) -> float:
    """Figs. 8-9: the speed where the validation runs end, the grid start or the ground
    (Eq. 49 at eta = 0), whichever is higher."""
    fig, v = chk.entry, chk.inputs
    ground = float(sh.shallow_speed_at_altitude(0.0, v.K_L))
    return max(fig.grid.u.start, ground)


def _runs_fig07(chk: Fig7Check) -> list[tuple[float, float]]:
    """Fig. 7: one validation run per K_L, from u_start down to the curve's first speed."""
    fig, v = chk.entry, chk.inputs
    return [(v.E, max(floor_speed(fig, K_L), fig.grid.u.start))
            for K_L in fig.family]


def _runs_fig08(chk: Fig8Check) -> list[tuple[float, float]]:
    """Fig. 8: one validation run per E of the family, down to :func:`validation_low`."""
    fig = chk.entry
    return [(E, validation_low(chk)) for E in fig.family]


def _runs_fig09(chk: Fig9Check) -> list[tuple[float, float]]:
    """Fig. 9: one validation run at validation.E, down to :func:`validation_low`."""
    v = chk.inputs
    return [(v.E, validation_low(chk))]


def _check_start_fig07(chk: Fig7Check) -> None:
    """Fig. 7: the validation runs start above the first speed of every curve."""
    fig, v = chk.entry, chk.inputs
    for K_L in fig.family:
        first = max(floor_speed(fig, K_L), fig.grid.u.start)
        if v.u_start <= first:
            fig.fail(f"must be above the first speed of every curve ({first:.4g}"
                     f" for K_L = {K_L:g})", "validation", "u_start")


def _check_low_end(chk: Fig8Check | Fig9Check) -> None:
    """Figs. 8-9: the validation run starts above the grid start and above the ground."""
    fig, v = chk.entry, chk.inputs
    low = validation_low(chk)
    if v.u_start <= low:
        fig.fail(f"must be above {low:.4g} (the grid start and the ground speed 1/sqrt(K_L))",
                 "validation", "u_start")


def _check_points_fig10_11(chk: PeakCheck) -> None:
    """Figs. 10-11: the check points are grid points."""
    fig, v = chk.entry, chk.inputs
    if v.n_points > fig.grid.u1.n:
        fig.fail("cannot exceed the grid's n", "validation", "n_points")


def keys(number: int, *names: str) -> str:
    """The suffix of an integration's ``what`` naming the spec keys that set its length."""
    return " (keys: " + ", ".join(f"figures.{number}.{name}" for name in names) + ")"


# --------------------------------------------------------------------------- integrations
def _samples(traj: Trajectory, n: int = SAMPLES) -> np.ndarray:
    """The dense output of a run at n times from its start to its end."""
    return traj(np.linspace(traj.t[0], traj.t[-1], n))


def _full_path(state: Sequence[float], K_L: float, K_D: float, what: str,
               u_end: float | None = None, t_max: float = FULL_T_MAX,
               eta_floor: float | None = None, apex_required: bool = False,
               **limits: Any) -> Trajectory:
    """Integrate Eqs. (45) from ``state`` = (xi, eta, u, gamma) until u falls to ``u_end``, eta
    falls to ``eta_floor`` (the ground), or u reaches 0 (the apex of a vertical climb),
    whichever comes first; the run must end on one of them.  ``limits`` (``budget``,
    ``max_step``) go to :func:`integrate`."""
    events = [event("apex", lambda t, y, *a: y[2], terminal=True, direction=-1,
                    required=apex_required)]
    if u_end is not None:
        events.append(event("u_end", lambda t, y, *a: y[2] - u_end, terminal=True, direction=-1))
    if eta_floor is not None:
        events.append(event("ground", lambda t, y, *a: y[1] - eta_floor, terminal=True,
                            direction=-1))
    y0 = [*map(float, state), 0.0]
    limits.setdefault("budget", SHALLOW_BUDGET)
    return integrate(exponential_timed_rhs, (0.0, t_max), y0, args=(K_L, K_D), events=events,
                     profile="tight", dense=True, what=what, require_terminal=True, **limits)


def shallow_start(u0: float, K_L: float, E: float) -> tuple[float, float, float, float]:
    """A state (xi, eta, u, gamma) on the shallow path at speed u0: Eqs. (49), (50)."""
    return (0.0, float(sh.shallow_altitude(u0, K_L)), u0, float(sh.shallow_inclination(u0, E)))


def full_run(u0: float, u_end: float, K_L: float, E: float, eta_floor: float | None, what: str,
             **limits: Any) -> np.ndarray:
    """Eqs. (45) from the shallow-path state at u0 down to u_end (or the ground), sampled:
    rows (xi, eta, u, gamma, tau)."""
    return _samples(_full_path(shallow_start(u0, K_L, E), K_L, K_L / E, what, u_end=u_end,
                               eta_floor=eta_floor, **limits))


def dae_run(u0: float, u_end: float, K_L: float, E: float, what: str, t_max: float = DAE_T_MAX,
            **limits: Any) -> np.ndarray:
    """Eqs. (48) (:func:`glidecli.motion.equations.shallow_dae_rhs`) from a consistent state at
    speed u0 (xi = 0, sigma = 1/(K_L u0^2), tau = 0) until u falls to ``u_end`` (required),
    sampled: rows (xi, sigma, u, tau)."""
    reach = event("u_end", lambda t, y, *a: y[2] - u_end, terminal=True, direction=-1,
                  required=True)
    y0 = [0.0, 1.0 / (K_L * u0 * u0), float(u0), 0.0]
    limits.setdefault("budget", SHALLOW_BUDGET)
    traj = integrate(shallow_dae_rhs, (0.0, t_max), y0, args=(K_L, K_L / E), events=[reach],
                     profile="tight", dense=True, what=what, **limits)
    return _samples(traj)


def vertical_apex(u1: float, K_D: float, eta1: float, what: str, **limits: Any) -> float:
    """Eqs. (57) (:func:`glidecli.motion.equations.vertical_rhs`) integrated in time from
    (eta1, u1) to the apex (event u = 0, required); eta there."""
    if u1 == 0:
        return float(eta1)
    apex = event("apex", lambda t, y, *a: y[1], terminal=True, direction=-1, required=True)
    limits.setdefault("budget", APEX_BUDGET)
    traj = integrate(vertical_rhs, (0.0, 10.0 * u1 + 10.0), [float(eta1), float(u1)],
                     args=(float(K_D),), events=[apex], profile="tight", what=what, **limits)
    return float(traj.first("apex")[1][0])


def full_apex(u1: float, K_D: float, eta1: float, what: str, **limits: Any) -> float:
    """The apex of Eqs. (45) with gamma = 90 deg and K_L = 0 (event u = 0, required): eta
    there."""
    limits.setdefault("budget", APEX_BUDGET)
    traj = _full_path((0.0, eta1, u1, np.pi / 2), 0.0, K_D, what, t_max=10.0 * u1 + 10.0,
                      apex_required=True, **limits)
    return float(traj.y_final[1])


# --------------------------------------------------------------------------- Figs. 7-9
@verifies(7, validation=ShallowFamilyInputs, check=_check_start_fig07,
          budget=_shallow_budget(_runs_fig07, "validation", "E"))
def verify07(chk: Fig7Check, const: Constants) -> list[Check]:
    """Eq. (49) against Eqs. (48) as a DAE and against Eqs. (45), one row per K_L."""
    fig, v = chk.entry, chk.inputs
    E, u0 = v.E, v.u_start
    checks, why = [], keys(7, "validation", "grid.u.start")
    for K_L in fig.family:
        low, eta_min = fig07_start(fig, K_L), fig.params.eta_min
        xi, sigma, u, tau = dae_run(u0, low, K_L, E,
                                    f"fig 7, K_L = {K_L:g}: Eqs. (48) as a DAE{why}")
        ver = np.max(np.abs(-np.log(sigma) - sh.shallow_altitude(u, K_L)))
        full = full_run(u0, low, K_L, E, eta_min, f"fig 7, K_L = {K_L:g}: Eqs. (45){why}")
        val = np.max(np.abs(full[1] - sh.shallow_altitude(full[2], K_L)))
        checks.append(Check(7, f"K_L = {K_L:g}", "eta(u)", float(ver), float(val),
                            measure="max abs dev in eta", family_value=float(K_L), key="eta",
                            note=f"E = {E:g}; from u = {u0:g} on the shallow path down to "
                                 f"u = {max(low, full[2, -1]):.3g}; verification: Eqs. (48) as a "
                                 f"DAE, validation: Eqs. (45)"))
    return checks


@verifies(8, validation=GroundInputs, check=_check_low_end,
          budget=_shallow_budget(_runs_fig08, "family", "E"))
def verify08(chk: Fig8Check, const: Constants) -> list[Check]:
    """Eq. (50) against the algebraic gamma of Eqs. (48) as a DAE and against Eqs. (45), one
    row per E."""
    fig, v = chk.entry, chk.inputs
    K_L, u0 = v.K_L, v.u_start
    low, checks, why = validation_low(chk), [], keys(8, "family.E", "validation")
    for E in fig.family:
        xi, sigma, u, tau = dae_run(u0, low, K_L, E, f"fig 8, E = {E:g}: Eqs. (48) as a DAE{why}")
        gamma_dae = sh.dae_inclination(u, sigma, K_L / E)
        ver = max_relative_deviation(gamma_dae, sh.shallow_inclination(u, E))
        full = full_run(u0, low, K_L, E, 0.0, f"fig 8, E = {E:g}: Eqs. (45){why}")
        val = max_relative_deviation(full[3], sh.shallow_inclination(full[2], E))
        checks.append(Check(8, f"E = {E:g}", "gamma(u)", ver, val, family_value=float(E),
                            key="gamma_deg",
                            note=f"K_L = {K_L:g}; from u = {u0:g} down to u = {low:.3g}; "
                                 f"verification: Eqs. (48) as a DAE, validation: Eqs. (45)"))
    return checks


@verifies(9, validation=ShallowInputs,
          check=_check_low_end, budget=_shallow_budget(_runs_fig09, "validation", "E"))
def verify09(chk: Fig9Check, const: Constants) -> list[Check]:
    """Eqs. (51)-(52): xi/E and tau/E along Eqs. (48) as a DAE and along Eqs. (45) against
    alpha(u) and beta(u), relative to the functions' range."""
    v = chk.inputs
    K_L, E, u0 = v.K_L, v.E, v.u_start
    low, why = validation_low(chk), keys(9, "validation", "grid.u.start")
    dae = dae_run(u0, low, K_L, E, f"fig 9, K_L = {K_L:g}, E = {E:g}: Eqs. (48) as a DAE{why}")
    full = full_run(u0, low, K_L, E, 0.0, f"fig 9, K_L = {K_L:g}, E = {E:g}: Eqs. (45){why}")
    checks = []
    # rows of xi and tau: (xi, sigma, u, tau) in the DAE run, (xi, eta, u, gamma, tau) in Eqs. (45)
    for name, func, dae_row, full_row in (("alpha", sh.alpha_function, 0, 0),
                                          ("beta", sh.beta_function, 3, 4)):
        def dev(run: np.ndarray, row: int, func: Callable[[Any], Any] = func) -> float:
            law = func(run[2]) - func(u0)
            return float(np.max(np.abs((run[row] - run[row][0]) / E - law)) / np.max(np.abs(law)))
        quantity = "xi/E - alpha(u)" if name == "alpha" else "tau/E - beta(u)"
        checks.append(Check(9, name, quantity, dev(dae, dae_row), dev(full, full_row),
                            measure="max abs dev / range of the function", key=name,
                            note=f"K_L = {K_L:g}, E = {E:g}; from u = {u0:g} down to "
                                 f"u = {low:.3g}; verification: Eqs. (48) as a DAE, "
                                 f"validation: Eqs. (45)"))
    return checks


@overlays(7)
def overlay07(chk: Fig7Check, const: Constants) -> list[Curve]:
    """Eqs. (45) from the shallow path at u_start, eta against u, one curve per K_L."""
    fig, v = chk.entry, chk.inputs
    E, u0 = v.E, v.u_start
    curves = []
    for k, K_L in enumerate(fig.family):
        run = full_run(u0, fig07_start(fig, K_L), K_L, E, fig.params.eta_min,
                       f"fig 7 overlay, K_L = {K_L:g}: Eqs. (45)"
                       + keys(7, "validation", "grid.u.start"))
        curves.append(overlay_curve(run[2], run[1], OVERLAY_LABEL if k == 0 else None, group=k))
    return curves


@overlays(8)
def overlay08(chk: Fig8Check, const: Constants) -> list[Curve]:
    """Eqs. (45) from the shallow path at u_start, gamma (deg) against u, one curve per E."""
    fig, v = chk.entry, chk.inputs
    K_L, u0 = v.K_L, v.u_start
    curves = []
    for k, E in enumerate(fig.family):
        run = full_run(u0, validation_low(chk), K_L, E, 0.0,
                       f"fig 8 overlay, E = {E:g}: Eqs. (45)" + keys(8, "family.E", "validation"))
        curves.append(overlay_curve(run[2], run[3] / DEG, OVERLAY_LABEL if k == 0 else None,
                                    group=k))
    return curves


@overlays(9)
def overlay09(chk: Fig9Check, const: Constants) -> list[Curve]:
    """Eqs. (45) from the shallow path at u_start: xi/E and tau/E shifted to alpha and beta at
    u_start."""
    v = chk.inputs
    u0 = v.u_start
    run = full_run(u0, validation_low(chk), v.K_L, v.E, 0.0,
                   f"fig 9 overlay, K_L = {v.K_L:g}, E = {v.E:g}: Eqs. (45)"
                   + keys(9, "validation", "grid.u.start"))
    return [overlay_curve(run[2], (run[0] - run[0][0]) / v.E + sh.alpha_function(u0),
                          OVERLAY_LABEL, group=0),
            overlay_curve(run[2], (run[4] - run[4][0]) / v.E + sh.beta_function(u0),
                          None, group=1)]


# --------------------------------------------------------------------------- Figs. 10-11
def _check_points(chk: PeakCheck) -> tuple[np.ndarray, np.ndarray]:
    """Grid indices (u1 > 0) at which the peak is integrated for verify and the overlay."""
    fig, v = chk.entry, chk.inputs
    u1 = grid(fig.grid.u1)
    idx = np.unique(np.linspace(0, len(u1) - 1, v.n_points).round().astype(int))
    return u1, idx[u1[idx] > 0]


def _peak_keys(number: int, family_col: str) -> str:
    drag = "family.K_D" if family_col == "K_D" else "params.K_D"
    return keys(number, "grid.u1", drag)


def _verify_peaks(number: int, chk: PeakCheck, res: FigureResult, family_col: str,
                  cases: Sequence[tuple[float, float, float]]) -> list[Check]:
    u1, idx = _check_points(chk)
    checks, why = [], _peak_keys(number, family_col)
    for fam, K_D, eta1 in cases:
        m = res.column(family_col) == fam
        table = res.column("eta2")[m][idx]
        curve = f"fig {number}, {family_col} = {fam:g}"
        ode = np.array([vertical_apex(u1[k], K_D, eta1,
                                      f"{curve}, u1 = {u1[k]:g}: Eqs. (57) to the apex{why}")
                        for k in idx])
        full = np.array([full_apex(u1[k], K_D, eta1,
                                   f"{curve}, u1 = {u1[k]:g}: Eqs. (45) to the apex{why}")
                         for k in idx])
        checks.append(Check(number, f"{family_col} = {fam:g}", "eta2(u1)",
                            max_relative_deviation(table, ode),
                            max_relative_deviation(table, full),
                            family_value=float(fam), key="eta2",
                            note=f"{len(idx)} values of u1; verification: Eqs. (57) in time to "
                                 "u = 0; validation: Eqs. (45) with gamma = 90 deg, K_L = 0, "
                                 "the same model (exact for vertical flight, g constant)"))
    return checks


@verifies(10, validation=PeakInputs, check=_check_points_fig10_11)
def verify10(chk: Checked[Fig10, PeakInputs], const: Constants) -> list[Check]:
    """The peak of Fig. 10 against Eqs. (57) and Eqs. (45) integrated to the apex, per K_D."""
    fig = chk.entry
    eta1 = fig.params.eta1
    return _verify_peaks(10, chk, fig10(fig, const), "K_D", [(K, K, eta1) for K in fig.family])


@verifies(11, validation=PeakInputs, check=_check_points_fig10_11)
def verify11(chk: Checked[Fig11, PeakInputs], const: Constants) -> list[Check]:
    """The peak of Fig. 11 against Eqs. (57) and Eqs. (45) integrated to the apex, per eta1."""
    fig = chk.entry
    K_D = fig.params.K_D
    return _verify_peaks(11, chk, fig11(fig, const), "eta1", [(e, K_D, e) for e in fig.family])


def _overlay_peaks(number: int, chk: PeakCheck, family_col: str,
                   cases: Sequence[tuple[float, float, float]]) -> list[Curve]:
    u1, idx = _check_points(chk)
    return [overlay_curve(u1[idx], [full_apex(u1[j], K_D, eta1,
                                              f"fig {number} overlay, {family_col} = {fam:g}, "
                                              f"u1 = {u1[j]:g}: Eqs. (45) to the apex"
                                              + _peak_keys(number, family_col))
                                    for j in idx],
                          OVERLAY_LABEL if k == 0 else None, group=k)
            for k, (fam, K_D, eta1) in enumerate(cases)]


@overlays(10)
def overlay10(chk: Checked[Fig10, PeakInputs], const: Constants) -> list[Curve]:
    """Eqs. (45) with gamma = 90 deg, K_L = 0 to the apex at the check points, per K_D."""
    fig = chk.entry
    eta1 = fig.params.eta1
    return _overlay_peaks(10, chk, "K_D", [(K, K, eta1) for K in fig.family])


@overlays(11)
def overlay11(chk: Checked[Fig11, PeakInputs], const: Constants) -> list[Curve]:
    """Eqs. (45) with gamma = 90 deg, K_L = 0 to the apex at the check points, per eta1."""
    fig = chk.entry
    K_D = fig.params.K_D
    return _overlay_peaks(11, chk, "eta1", [(e, K_D, e) for e in fig.family])
