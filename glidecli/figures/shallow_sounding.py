"""Figs. 7-11: exponential atmosphere, shallow paths (Sec. 5.1) and the sounding rocket (Sec. 5.2).

Figs. 7-9: the shallow quasi-steady path, Eqs. (48)-(52).  Figs. 10-11: the peak altitude of a
vertical climb from Eq. (61) corrected per E12, solved exactly, with a second panel (inset) of
the climb as a fraction of the climb in a vacuum, where the curves separate.  The science is in
:mod:`glidecli.solver.shallow` and :mod:`glidecli.solver.sounding`; the numerical checks and
the ``--overlay`` curves in :mod:`glidecli.checks.shallow_sounding`.

Presentation: every text is matplotlib mathtext; the marks (where the curves of Fig. 7 start
on the ground, the zeros of alpha and beta in Fig. 9) are computed by the solver; the physical
scales (V in ft/s on top, h in thousands of ft on the right) and the note under the axes
(sqrt(lambda g), lambda) are computed from the spec's constants, so a changed constant changes
them.  Extra CSV columns after the contract's give physical units: V = u sqrt(lambda g) in ft/s
and h = eta lambda in ft.

Bounds: every number of these figures' spec entries is bounded where the closed forms lose
meaning or the checks' integrations would run long (the ``Ranged`` validators below: a
validation run of Eqs. (45) from the shallow path costs about E / u_low^2, so u_low >= 0.05
and E <= 100 keep one run under ~5 s); conditions between fields are the schemas' ``check``
functions; all fail as SpecError at the key (exit 2).  The ``validation`` inputs, their
conditions and the budget of the validation runs are declared by the checks
(:mod:`glidecli.checks.shallow_sounding`).
"""
from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..results import (
    DOTTED,
    Annotation,
    Curve,
    FigureResult,
    Inset,
    Mark,
    SecondaryAxis,
    display_number,
    family_label,
    grid,
    long_table,
)
from ..solver import shallow as sh
from ..solver import sounding as snd
from ..spec import (
    Constants,
    FigureSpec,
    Grid,
    GridSpec,
    NoParams,
    Number,
    NumberList,
    Schema,
    declared,
)
from ..units import DEG, reference_speed_sec5
from . import figure

U_LOW = 0.05                  # lowest end of a Figs. 7-9 validation run (see the docstring)
U_MAX = 30                    # about orbital speed, 26,000 ft/s


# --------------------------------------------------------------------------- validators
FLAT_LIMIT = "above 30 (orbital speed, 26,000 ft/s) a flat Earth is meaningless"
SPEED_LOG = Number(ge=U_LOW, le=U_MAX,
                   why=f"u = V/sqrt(lambda g) from {U_LOW} to 30: below {U_LOW} the validation "
                   f"runs "
                   f"of Eqs. (45) take minutes (their cost grows as E/u^2); {FLAT_LIMIT}")
SPEED_ZERO = Number(ge=0, le=U_MAX, why=f"u = V/sqrt(lambda g) from 0 to 30: {FLAT_LIMIT}")
LAUNCH_SPEED = Number(ge=0, le=U_MAX, why=f"u1 = V1/sqrt(lambda g) from 0 to 30: {FLAT_LIMIT}")
LIFT = Number(gt=0, le=10_000,
              why="K_L of Eq. (47) up to 10,000, a wing loading near 0.1 lb/ft^2 at C_L = 1 (the "
              "report's curves: 5 to 200)")
LIFT_DRAG = Number(ge=1, le=100,
                   why="E = K_L/K_D from 1 to 100: below 1 the path is not shallow (|gamma| near "
                   "1/E rad), above 100 the validation runs of Eqs. (45) take minutes")
DRAG = Number(ge=0, le=100,
              why="K_D of Eq. (46) from 0 (vacuum) to 100: pi1 = 2 K_D sigma1 <= 200 keeps "
              "exp(pi1) "
              "of Eq. (61) far from overflow")
ALTITUDE = Number(ge=0, le=50,
                  why="eta = h/lambda from 0 (the ground) to 50 (sigma = 2e-22: no atmosphere "
                  "left)")


# --------------------------------------------------------------------------- typed entries
@dataclass(frozen=True)
class SpeedGrid:
    """Figs. 7, 9: the speed u along the shallow path (from U_LOW: the validation runs)."""
    u: GridSpec = declared(Grid(SPEED_LOG))


@dataclass(frozen=True)
class SpeedFromZeroGrid:
    """Fig. 8: the speed u along the shallow path, from 0."""
    u: GridSpec = declared(Grid(SPEED_ZERO))


@dataclass(frozen=True)
class LaunchGrid:
    """Figs. 10, 11: the launch speed u1 of the vertical sounding."""
    u1: GridSpec = declared(Grid(LAUNCH_SPEED))


@dataclass(frozen=True)
class FloorParams:
    """Fig. 7: the floor eta_min (the curves are drawn only where eta >= eta_min)."""
    eta_min: float = declared(ALTITUDE)


@dataclass(frozen=True)
class LaunchAltitude:
    """Fig. 10: the launch altitude eta1 of every curve."""
    eta1: float = declared(ALTITUDE)


@dataclass(frozen=True)
class LaunchDrag:
    """Fig. 11: the drag factor K_D of every curve."""
    K_D: float = declared(DRAG)



Fig7 = FigureSpec[SpeedGrid, FloorParams]
Fig10 = FigureSpec[LaunchGrid, LaunchAltitude]
Fig11 = FigureSpec[LaunchGrid, LaunchDrag]

SPEED = ("1", "u = V / sqrt(lambda g), nondimensional velocity (Sec. 5)")
V_FT_S = ("ft/s", "V = u sqrt(lambda g), the velocity")


# --------------------------------------------------------------------------- presentation
def speed_note(const: Constants) -> str:
    """The note under the axes: the reference speed and the scale height of Sec. 5, from the
    constants."""
    return (r"$u = V/\sqrt{\lambda g}$, $\sqrt{\lambda g}$ = "
            f"{reference_speed_sec5(const):,.0f} ft/s; "
            rf"$\eta = h/\lambda$, $\lambda$ = {const.lambda_ft:,.0f} ft")


def speed_axis(const: Constants, symbol: str = "V") -> SecondaryAxis:
    """Top axis: V = u sqrt(lambda g) in ft/s."""
    return SecondaryAxis("x", reference_speed_sec5(const), f"velocity ${symbol}$ (ft/s)")


def altitude_axis(const: Constants, label: str = "altitude $h$ (1,000 ft)") -> SecondaryAxis:
    """Right axis: h = eta lambda in thousands of ft."""
    return SecondaryAxis("y", const.lambda_ft / 1000.0, label)


# --------------------------------------------------------------------------- checks of the spec
def _check_increasing(fig: FigureSpec, g: GridSpec, name: str) -> None:
    """The grid ``g`` (key ``name``) must run upwards."""
    if g.end <= g.start:
        fig.fail("stop must be above start", "grid", name, "stop")


def _check_u(fig: FigureSpec[SpeedGrid | SpeedFromZeroGrid, Any]) -> None:
    _check_increasing(fig, fig.grid.u, "u")


def _check_u1(fig: FigureSpec[LaunchGrid, Any]) -> None:
    _check_increasing(fig, fig.grid.u1, "u1")


def floor_speed(fig: Fig7, K_L: float) -> float:
    """Fig. 7: the speed where the shallow path of ``K_L`` is at eta_min, Eq. (49) inverted."""
    return float(sh.shallow_speed_at_altitude(fig.params.eta_min, K_L))


def _check_fig07(fig: Fig7) -> None:
    _check_increasing(fig, fig.grid.u, "u")
    stop = fig.grid.u.end
    for i, K_L in enumerate(fig.family):
        u0 = floor_speed(fig, K_L)
        if u0 >= stop:
            fig.fail(f"K_L = {K_L:g}: the shallow path is below eta_min over the whole grid "
                     f"(eta >= eta_min needs u >= {u0:.4g})", "family", "K_L", i)


# --------------------------------------------------------------------------- Fig. 7
def fig07_start(fig: Fig7, K_L: float) -> float:
    """The first speed of the K_L curve of Fig. 7: the grid start, or the speed where the
    shallow path is at eta_min (Eq. (49) inverted: the ground for eta_min = 0) if that is
    higher."""
    return max(fig.grid.u.start, floor_speed(fig, K_L))


def fig07_floor_marks(fig: Fig7) -> dict[int, Mark]:
    """Fig. 7: the points (u, eta_min) where a curve starts on the floor, Eq. (49) inverted
    (not where the grid start cuts it): {family index: Mark}."""
    eta_min = fig.params.eta_min
    return {k: Mark(floor_speed(fig, K_L), eta_min, group=k)
            for k, K_L in enumerate(fig.family) if floor_speed(fig, K_L) >= fig.grid.u.start}


FIG07_COLUMNS = {
    "K_L": ("1", "K_L, the lift factor of Eq. (47): one curve each"),
    "u": SPEED,
    "eta": ("1", "eta = h / lambda, nondimensional altitude of the shallow path, Eq. (49); "
                 "exactly eta_min where a curve starts on it"),
    "V_ft_s": V_FT_S,
    "h_ft": ("ft", "h = eta lambda, the altitude"),
}


@figure(7, schema=Schema(family=("K_L", NumberList(LIFT)), grid=SpeedGrid, params=FloorParams,
                         check=_check_fig07),
        columns=FIG07_COLUMNS, required=3)
def fig07(fig: Fig7, const: Constants) -> FigureResult:
    """Eq. (49), eta(u) of the shallow path, one curve per K_L, only where eta >= eta_min; a
    curve that starts on the floor starts at exactly eta = eta_min
    (:func:`glidecli.solver.shallow.shallow_altitude_above`)."""
    g, VR, eta_min = fig.grid.u, reference_speed_sec5(const), fig.params.eta_min
    blocks, curves = [], []
    for k, K_L in enumerate(fig.family):
        u = grid(dataclasses.replace(g, start=fig07_start(fig, K_L)))
        eta = sh.shallow_altitude_above(u, K_L, eta_min)
        blocks.append({"K_L": K_L, "u": u, "eta": eta, "V_ft_s": u * VR,
                       "h_ft": eta * const.lambda_ft})
        curves.append(Curve(u, eta, family_label(fig, K_L), group=k))
    result = long_table(7, tuple(FIG07_COLUMNS), blocks, curves)
    result.marks = list(fig07_floor_marks(fig).values())
    if result.marks:
        where = (r"on the ground, $u = 1/\sqrt{K_L}$" if eta_min == 0 else
                 rf"at $\eta_{{\min}}$ = {display_number(eta_min)}, "
                 r"$u = e^{\eta_{\min}/2}/\sqrt{K_L}$")
        # upper left: above every curve (eta rises with u, the lowest speeds are low)
        result.annotations.append(Annotation(0.03, 0.94, f"○ start {where}, Eq. (49)",
                                             align="left"))
    # a curve that would reach the floor below the lowest speed drawn starts in mid-air
    airborne = [(K_L, floor_speed(fig, K_L)) for K_L in fig.family
                if floor_speed(fig, K_L) < g.start]
    if airborne:
        ground = "the ground" if eta_min == 0 else r"$\eta_{\min}$"
        names = ", ".join(f"$K_L$ = {display_number(K_L)}" for K_L, _ in airborne)
        reach = ", ".join(f"{u0:.3f}" for _, u0 in airborne)
        result.annotations.append(Annotation(
            0.03, 0.84, f"{names}: no circle, starts in mid-air at the\nlowest speed drawn, "
                        f"$u$ = {display_number(g.start)} ({ground} at\n$u$ = {reach})",
            align="left"))
    result.secondary = [speed_axis(const), altitude_axis(const)]
    result.note = speed_note(const)
    return result


# --------------------------------------------------------------------------- Fig. 8
FIG08_COLUMNS = {
    "E": ("1", "E = K_L / K_D, the lift-to-drag ratio: one curve each"),
    "u": SPEED,
    "gamma_deg": ("deg", "gamma, inclination of the shallow path, Eq. (50); negative: descending"),
    "V_ft_s": V_FT_S,
}


@figure(8, schema=Schema(family=("E", NumberList(LIFT_DRAG)), grid=SpeedFromZeroGrid,
                         params=NoParams, check=_check_u),
        columns=FIG08_COLUMNS, required=3)
def fig08(fig: FigureSpec[SpeedFromZeroGrid, NoParams], const: Constants) -> FigureResult:
    """Eq. (50), gamma(u) of the shallow path in degrees, one curve per E."""
    u, VR = grid(fig.grid.u), reference_speed_sec5(const)
    blocks, curves = [], []
    for k, E in enumerate(fig.family):
        gamma_deg = sh.shallow_inclination(u, E) / DEG
        blocks.append({"E": E, "u": u, "gamma_deg": gamma_deg, "V_ft_s": u * VR})
        curves.append(Curve(u, gamma_deg, family_label(fig, E), group=k))
    result = long_table(8, tuple(FIG08_COLUMNS), blocks, curves)
    result.secondary = [speed_axis(const)]
    result.note = speed_note(const).split(";")[0] + r"; $\gamma \to {-1/E}$ rad as $u \to 0$"
    return result


# --------------------------------------------------------------------------- Fig. 9
FIG09_COLUMNS = {
    "u": SPEED,
    "alpha": ("1", "alpha(u) = -(2 ln u + u^2/2): xi / E = alpha(u) + const, Eq. (51)"),
    "beta": ("1", "beta(u) = 2/u - u: tau / E = beta(u) + const, Eq. (52)"),
    "V_ft_s": V_FT_S,
}


def fig09_marks() -> list[Mark]:
    """Fig. 9: the zeros of alpha (u = sqrt(2 W(1/2))) and beta (u = sqrt 2), from the
    solver."""
    ua, ub = sh.alpha_zero(), sh.beta_zero()
    return [Mark(ua, 0.0, rf"$\alpha = 0$ at $u$ = {ua:.3f}", group=0, offset=(-5.0, -11.0),
                 align="right"),
            Mark(ub, 0.0, r"$\beta(\sqrt{2}) = 0$", group=1, offset=(-5.0, 9.0), align="right")]


@figure(9, schema=Schema(grid=SpeedGrid, params=NoParams, check=_check_u),
        columns=FIG09_COLUMNS, required=3)
def fig09(fig: FigureSpec[SpeedGrid, NoParams], const: Constants) -> FigureResult:
    """Eqs. (51)-(52), the range and time functions alpha(u) and beta(u)."""
    u = grid(fig.grid.u)
    alpha, beta = sh.alpha_function(u), sh.beta_function(u)
    curves = [Curve(u, alpha, r"$\alpha(u)$, Eq. (51)", group=0),
              Curve(u, beta, r"$\beta(u)$, Eq. (52)", group=1)]
    block = {"u": u, "alpha": alpha, "beta": beta, "V_ft_s": u * reference_speed_sec5(const)}
    result = long_table(9, tuple(FIG09_COLUMNS), [block], curves)
    lo, hi = u[0], u[-1]
    result.marks = [m for m in fig09_marks() if lo <= m.x <= hi]
    result.secondary = [speed_axis(const)]
    result.note = (speed_note(const).split(";")[0]
                   + r"; $\xi/E = \alpha(u)$ + const, $\tau/E = \beta(u)$ + const")
    return result


# --------------------------------------------------------------------------- Figs. 10-11
PEAK_COLUMNS = {
    "u1": ("1", "u1 = V1 / sqrt(lambda g), nondimensional launch velocity (vertical climb)"),
    "eta2": ("1", "eta2 = h2 / lambda, nondimensional peak altitude, Eq. (61) corrected per E12"),
    "V1_ft_s": ("ft/s", "V1 = u1 sqrt(lambda g), the launch velocity"),
    "h1_ft": ("ft", "h1 = eta1 lambda, the launch altitude"),
    "h2_ft": ("ft", "h2 = eta2 lambda, the peak altitude"),
    "pi2": ("1", "pi2 = 2 K_D exp(-eta2), the report's pi at the peak, Eq. (61); 0 in a vacuum"),
    "eta2_vacuum": ("1", "eta1 + u1^2/2, the peak altitude in a vacuum (Sec. 5.2)"),
    "climb_over_vacuum": ("1", "(eta2 - eta1) / (u1^2/2), the climb as a fraction of the climb "
                               "in a vacuum; 1 at u1 = 0"),
}
PEAK_NOTE = "climb_over_vacuum = (eta2 - eta1) / (u1^2/2); its limit 1 at u1 = 0"
FIG10_COLUMNS = {"K_D": ("1", "K_D, the drag factor of Eq. (46): one curve each; 0 is flight "
                              "in a vacuum"), **PEAK_COLUMNS}
FIG11_COLUMNS = {"eta1": ("1", "eta1 = h1 / lambda, nondimensional launch altitude: one curve "
                               "each"), **PEAK_COLUMNS}


def _peak_block(u1: np.ndarray, K_D: float, eta1: float, const: Constants
                ) -> dict[str, Any]:
    """The columns of Figs. 10-11 after the family column, from the corrected Eq. (61)."""
    peak, lam = snd.peak_solution(u1, K_D, eta1), const.lambda_ft
    return {"u1": u1, "eta2": peak["eta2"], "V1_ft_s": u1 * reference_speed_sec5(const),
            "h1_ft": eta1 * lam, "h2_ft": peak["eta2"] * lam, "pi2": peak["pi2"],
            "eta2_vacuum": snd.vacuum_peak(u1, eta1),
            "climb_over_vacuum": peak["climb_over_vacuum"]}


INSET_BOUNDS = (0.09, 0.5, 0.38, 0.42)   # upper left: every curve is below 40% of its top there


def fraction_inset(u1: np.ndarray, fractions: Sequence[tuple[int, np.ndarray]],
                   vacuum_guide: bool) -> Inset:
    """Figs. 10-11, the second panel: the climb as a fraction of the climb in a vacuum against
    u1 (the report's "about 80%" and "about 15%" of Sec. 5.2), one curve per family member
    (``fractions``: (group, values)); ``vacuum_guide`` adds the vacuum, fraction 1, dotted."""
    curves = [Curve(u1, values, group=k) for k, values in fractions]
    if vacuum_guide:
        curves.append(Curve(u1, np.ones_like(u1), style=DOTTED, group=None))
    # no ylabel: the inset's label lands on its tick labels; the note under the axes says it
    return Inset(INSET_BOUNDS, curves, xlabel=r"$u_1$")


LAUNCH_NOTE = r"inset: $(\eta_2 - \eta_1)/(u_1^2/2)$, climb over vacuum climb"


@figure(10, schema=Schema(family=("K_D", NumberList(DRAG)),
                          grid=LaunchGrid, params=LaunchAltitude, check=_check_u1),
        columns=FIG10_COLUMNS, required=3)
def fig10(fig: Fig10, const: Constants) -> FigureResult:
    """Corrected Eq. (61): peak altitude against launch speed, one curve per K_D."""
    u1, eta1 = grid(fig.grid.u1), fig.params.eta1
    blocks, curves = [], []
    for k, K_D in enumerate(fig.family):
        block = _peak_block(u1, K_D, eta1, const)
        blocks.append({"K_D": K_D, **block})
        label = family_label(fig, K_D) + (" (vacuum)" if K_D == 0 else "")
        curves.append(Curve(u1, block["eta2"], label, group=k))
    result = long_table(10, tuple(FIG10_COLUMNS), blocks, curves, notes=[PEAK_NOTE])
    result.insets = [fraction_inset(u1, [(k, b["climb_over_vacuum"]) for k, b in
                                         enumerate(blocks)], vacuum_guide=False)]
    result.secondary = [speed_axis(const, "V_1"),
                        altitude_axis(const, "peak altitude $h_2$ (1,000 ft)")]
    result.note = (f"launch at $\\eta_1$ = {display_number(eta1)}; {speed_note(const)}; "
                   f"{LAUNCH_NOTE}")
    return result


@figure(11, schema=Schema(family=("eta1", NumberList(ALTITUDE)),
                          grid=LaunchGrid, params=LaunchDrag, check=_check_u1),
        columns=FIG11_COLUMNS, required=3)
def fig11(fig: Fig11, const: Constants) -> FigureResult:
    """Corrected Eq. (61): the absolute peak altitude against launch speed, one curve per
    launch altitude eta1; the second panel (inset) the climb as a fraction of the vacuum climb,
    where the curves separate (the vacuum peaks eta1 + u1^2/2 of the old dotted curves crowd
    the main panel into eta2 = 41-54; in the inset the vacuum is the dotted line 1)."""
    u1, K_D = grid(fig.grid.u1), fig.params.K_D
    blocks, curves = [], []
    for k, eta1 in enumerate(fig.family):
        block = _peak_block(u1, K_D, eta1, const)
        blocks.append({"eta1": eta1, **block})
        curves.append(Curve(u1, block["eta2"], family_label(fig, eta1), group=k))
    result = long_table(11, tuple(FIG11_COLUMNS), blocks, curves, notes=[PEAK_NOTE])
    result.insets = [fraction_inset(u1, [(k, b["climb_over_vacuum"]) for k, b in
                                         enumerate(blocks)], vacuum_guide=True)]
    result.secondary = [speed_axis(const, "V_1"),
                        altitude_axis(const, "peak altitude $h_2$ (1,000 ft)")]
    result.note = (f"$K_D$ = {display_number(K_D)} (drag factor, Eq. (46)) for every curve; "
                   f"{speed_note(const)}; {LAUNCH_NOTE} (dotted: 1)")
    return result
