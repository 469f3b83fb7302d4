"""Figs. 12-21: re-entry of a ballistic missile (Sec. 5.3 of the report).

Figs. 12-13 velocity and Fig. 16 deceleration along the path against pi = K_B sigma
(Eqs. (69), (73); light body Eqs. (80), (82) dotted); Figs. 14-15 and 17-18 the velocity and
deceleration maxima against C (roots of Eqs. (70) and (74), values Eqs. (71) and (75)); Fig. 19
the envelope of the largest decelerations against K_B (Eqs. (74)-(77), boundary
alpha = 1/(K_B - 1), light body Eqs. (84)-(85));
Figs. 20-21 the light body against altitude (Eqs. (81), (83)).  The science is in
:mod:`glidecli.solver.reentry`; the checks against numerical integrations (``verify``,
``--overlay``) are in :mod:`glidecli.checks.reentry`.

Presentation: every text is matplotlib mathtext; the marks (velocity and deceleration maxima,
the knees of Fig. 19, the light-body maxima of Fig. 21) are computed by the solver; the
physical scales (energy height, altitude, speed at the entry speed u1 of Fig. 20's params)
and the note under the axes (reference speed sqrt(lambda g), the normalisation of alpha) are
computed from the spec's constants and the figure's params, so a changed constant changes
them.

Bounds: every number of these figures' spec entries is bounded where the closed forms lose
meaning or the checks' integrations would run long (see the ``Ranged`` validators below);
conditions between fields are the schemas' ``check`` functions; all fail as SpecError at the
key (exit 2).  The schemas are typed: each figure's grid and params are frozen values of the
classes below, each field declared by its validator (``entry.grid.pi``, ``entry.params.u1``).
The ``validation`` inputs (the rest of the entry state of the checks) and their conditions
are declared by the checks (:mod:`glidecli.checks.reentry`), which alone receive them; the
entry speed u1 of Figs. 20-21 is a figure parameter (Fig. 20 draws V1 = u1 sqrt(lambda g)).
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..results import (
    DASHDOT,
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
from ..solver import reentry as rs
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
from ..units import reference_speed_sec5
from . import figure
from .shallow_sounding import altitude_axis

# --------------------------------------------------------------------------- validators
C_VALUE = Number(ge=1, le=1e4,
                 why="C of Eq. (66), about u1^2/2: from 1 to 1e4 the roots of Eqs. (70) and (74) "
                 "are "
                 "bracketed and u1 stays below ~140 sqrt(lambda g)")
PI_VALUE = Number(ge=1e-12, le=1e4,
                  why="pi = K_B sigma: K_B at most 1e4, sigma = exp(-eta) above 1e-12 (eta < 28)")
K_B_VALUE = Number(ge=1e-3, le=1e3,
                   why="ballistic factor from 1e-3 to 1e3: beyond, the full-equation checks get "
                   "stiff in the terminal phase")
ETA_VALUE = Number(ge=0, le=30, why="altitude eta = h/lambda from sea level to 30")
PI_GRID = Grid(PI_VALUE, default_spacing="log")
K_B_GRID = Grid(K_B_VALUE, default_spacing="log")
C_GRID = Grid(C_VALUE, default_spacing="log")
C_FAMILY = NumberList(C_VALUE)
U1 = Number(ge=0.1, le=50, why="u1 = V1/sqrt(lambda g) from 0.1 to 50 (escape speed is about 42)")


@dataclass(frozen=True)
class PiGrid:
    """The grid of Figs. 12, 13, 16: pi = K_B sigma along the path (Eq. 63)."""
    pi: GridSpec = declared(PI_GRID)


@dataclass(frozen=True)
class CGrid:
    """The grid of Figs. 14, 15, 17, 18: the constant C of Eq. (66)."""
    C: GridSpec = declared(C_GRID)


@dataclass(frozen=True)
class KBGrid:
    """The grid of Fig. 19: the ballistic factor K_B."""
    K_B: GridSpec = declared(K_B_GRID)


@dataclass(frozen=True)
class EtaGrid:
    """The grid of Figs. 20, 21: the altitude eta = h/lambda."""
    eta: GridSpec = declared(Grid(ETA_VALUE))


@dataclass(frozen=True)
class LightParams:
    """The params of Figs. 20, 21: the entry speed u1 = V1/sqrt(lambda g) of the light-body
    paths (Fig. 20's top scale is V = (u/sqrt(2C)) V1, Eq. 79; the checks enter there)."""
    u1: float = declared(U1)


Distribution = FigureSpec[PiGrid, NoParams]
Maxima = FigureSpec[CGrid, NoParams]
Envelope = FigureSpec[KBGrid, NoParams]
Light = FigureSpec[EtaGrid, LightParams]


# --------------------------------------------------------------------------- spec checks
def _check_speed_on_grid(fig: Distribution) -> None:
    """Figs. 12, 13, 16: every C must have a real speed at the grid's smallest pi (eps > 0)."""
    g = fig.grid.pi
    assert g.stop is not None      # the grid's stop is required
    lo = min(g.start, g.stop)
    eps = rs.energy(lo, np.asarray(fig.family, dtype=float))
    if np.any(eps <= 0):
        bad = np.asarray(fig.family)[eps <= 0][0]
        fig.fail(f"C = {bad:g} has no real speed at pi = {lo:g} (C + Ei(pi) <= 0: the body "
                 "would have had no speed that high): raise the grid's smallest pi or C",
                 "grid", "pi", "start" if g.start <= g.stop else "stop")


# The validation inputs (the entry state of the checks) and their conditions are declared by
# the checks, glidecli.checks.reentry (which read u1 of Figs. 20-21 from the params).
DISTRIBUTION = Schema(family=("C", C_FAMILY), grid=PiGrid, params=NoParams,
                      check=_check_speed_on_grid)
MAXIMA = Schema(grid=CGrid, params=NoParams)
ENVELOPE = Schema(family=("C", C_FAMILY), grid=KBGrid, params=NoParams)
LIGHT = Schema(family=("K_B", NumberList(K_B_VALUE)), grid=EtaGrid, params=LightParams)


# --------------------------------------------------------------------------- presentation
def _speed_note(const: Constants) -> str:
    """The reference speed of Sec. 5 from the constants, for the note under the axes."""
    return (r"$u = V/\sqrt{\lambda g}$, $\sqrt{\lambda g}$ = "
            f"{reference_speed_sec5(const):,.0f} ft/s")


ALPHA_NOTE = r"$\alpha$ = deceleration/($g\,|\sin\gamma|$), Eq. (72)"
# the two symbols of pi = K_B sigma (Eq. (63)), defined where a figure draws against them
K_B_SIGMA = (r"ballistic factor $K_B = -2K_D/\sin\gamma$ (Sec. 5.3); relative density "
             r"$\sigma = e^{-h/\lambda}$")
LIGHT_CURVES = "light body (gravity neglected)"
HEAVY_LIGHT = "solid: heavy body; dotted: light body"


def _energy_height_axis(const: Constants) -> SecondaryAxis:
    """Top axis of Figs. 14-15: the entry speed V1 = sqrt(2 C lambda g) [ft/s] that the
    constant C stands for (C ~ u1^2/2, Eq. (68), its kinetic-energy term)."""
    return SecondaryAxis("x", math.sqrt(2.0 * const.lambda_ft * const.g_ft_s2),
                         r"entry speed $V_1 \approx \sqrt{2C\lambda g}$ (ft/s)", power=0.5)


def _entry_speed(fig: Light, const: Constants) -> float:
    """V1 = u1 sqrt(lambda g) [ft/s] of the light-body entry (Figs. 20-21)."""
    return float(fig.params.u1 * reference_speed_sec5(const))


# --------------------------------------------------------------------------- CSV columns
_C = ("1", "C, the integration constant of Eq. (66) (about the entry kinetic energy u1^2/2, "
           "Eq. (68))")
_PI = ("1", "pi = K_B sigma, ballistic factor times relative density, Eq. (63)")
_K_B = ("1", "K_B = -2 K_D / sin(gamma), the ballistic factor (Sec. 5.3)")
_ETA = ("1", "eta = h/lambda, nondimensional altitude (sigma = exp(-eta))")
_U_MAX = ("1", "u_max = sqrt(2/pi), the largest speed over sqrt(lambda g), Eq. (71)")
_PI_UMAX = ("1", "pi = K_B sigma at the velocity maximum, root of Eq. (70)")
_V_MAX = ("ft/s", "V_max = u_max sqrt(lambda g), the largest speed, Eq. (71)")
_ALPHA_MAX = ("1", "alpha_max = 1/(pi - 1), the largest deceleration in g per |sin gamma|, "
                   "Eq. (75)")
_PI_ALPHAMAX = ("1", "pi = K_B sigma at the deceleration maximum, root pi > 1 of Eq. (74)")

VELOCITY_COLUMNS = {
    "C": _C,
    "pi": _PI,
    "u_over_sqrt2C": ("1", "u/sqrt(2C), heavy-body speed over sqrt(2C), Eq. (69)"),
    "u_over_sqrt2C_light": ("1", "u/sqrt(2C) of the light body (gravity neglected), Eq. (80)"),
    "u": ("1", "u = V/sqrt(lambda g), heavy-body speed, Eq. (69)"),
    "u_light": ("1", "u = V/sqrt(lambda g) of the light body, Eq. (80)"),
    "V_ft_s": ("ft/s", "V = u sqrt(lambda g), heavy-body speed, Eq. (69)"),
    "V_light_ft_s": ("ft/s", "V = u sqrt(lambda g) of the light body, Eq. (80)"),
}
LIGHT_ALTITUDE_TAIL = {
    "pi": ("1", "pi = K_B exp(-eta), ballistic factor times relative density, Eq. (63)"),
    "h_ft": ("ft", "h = eta lambda, altitude"),
}


# --------------------------------------------------------------------------- Figs. 12, 13
@figure(12, schema=DISTRIBUTION, columns=VELOCITY_COLUMNS, required=4)
@figure(13, schema=DISTRIBUTION, columns=VELOCITY_COLUMNS, required=4)
def velocity_distribution(fig: Distribution, const: Constants) -> FigureResult:
    """Figs. 12 and 13 (one C each): u/sqrt(2C) of Eq. (69) and the light body Eq. (80); the
    velocity maximum (root of Eq. (70), Eq. (71)) marked on each heavy-body curve."""
    pi = grid(fig.grid.pi)
    unit = reference_speed_sec5(const)
    light = rs.light_velocity_ratio(pi)
    blocks: list[dict[str, Any]] = []
    curves: list[Curve] = []
    marks: list[Mark] = []
    for k, C in enumerate(fig.family):
        ratio = rs.velocity_ratio(pi, C)
        scale = math.sqrt(2.0 * C)
        blocks.append({"C": C, "pi": pi, "u_over_sqrt2C": ratio, "u_over_sqrt2C_light": light,
                       "u": ratio * scale, "u_light": light * scale,
                       "V_ft_s": ratio * scale * unit, "V_light_ft_s": light * scale * unit})
        curves.append(Curve(pi, ratio, family_label(fig, C) + ", Eq. (69)", group=k))
        pi_u = float(rs.velocity_max_point(C))
        marks.append(Mark(pi_u, float(rs.velocity_max(C)) / scale,
                          r"$u_{\max}$, Eq. (71)" if k == 0 else None, group=k,
                          offset=(0.0, -13.0), align="center"))
    # the light body does not depend on C: one dotted curve for the whole family
    curves.append(Curve(pi, light, "light body, Eq. (80)", style=DOTTED, guide=True))
    result = long_table(fig.number, tuple(blocks[0]), blocks, curves)
    result.marks = marks
    result.note = f"{HEAVY_LIGHT}; {_speed_note(const)}\n{K_B_SIGMA}"
    return result


# --------------------------------------------------------------------------- Figs. 14, 15
@figure(14, schema=MAXIMA, columns={"C": _C, "pi_umax": _PI_UMAX, "u_max": _U_MAX,
                                    "V_max_ft_s": _V_MAX}, required=2)
def velocity_maximum_point(fig: Maxima, const: Constants) -> FigureResult:
    """Fig. 14: pi at the velocity maximum, the root of Eq. (70)."""
    C = grid(fig.grid.C)
    pi_umax = rs.velocity_max_point(C)
    u_max = np.sqrt(2.0 / pi_umax)
    block = {"C": C, "pi_umax": pi_umax, "u_max": u_max,
             "V_max_ft_s": u_max * reference_speed_sec5(const)}
    result = long_table(14, tuple(block), [block], [Curve(C, pi_umax, "root of Eq. (70)")])
    result.secondary = [_energy_height_axis(const)]
    result.note = _speed_note(const) + r"; $C \approx u_1^2/2$, Eq. (68)"
    return result


@figure(15, schema=MAXIMA, columns={
    "C": _C, "u_max": _U_MAX,
    "u_max_over_sqrt2C": ("1", "u_max/sqrt(2C), the plotted maximum speed ratio, Eq. (71)"),
    "pi_umax": _PI_UMAX, "V_max_ft_s": _V_MAX}, required=3)
def velocity_maximum(fig: Maxima, const: Constants) -> FigureResult:
    """Fig. 15: the velocity maximum, Eq. (71), plotted as u_max/sqrt(2C)."""
    C = grid(fig.grid.C)
    pi_umax = rs.velocity_max_point(C)
    u_max = np.sqrt(2.0 / pi_umax)
    ratio = u_max / np.sqrt(2.0 * C)
    block = {"C": C, "u_max": u_max, "u_max_over_sqrt2C": ratio, "pi_umax": pi_umax,
             "V_max_ft_s": u_max * reference_speed_sec5(const)}
    result = long_table(15, tuple(block), [block], [Curve(C, ratio, "Eq. (71)")])
    result.secondary = [_energy_height_axis(const)]
    result.note = (_speed_note(const) + r"; $C \approx u_1^2/2$, Eq. (68), so "
                   r"$u_{\max}/\sqrt{2C} \approx V_{\max}/V_1$")
    return result


# --------------------------------------------------------------------------- Fig. 16
@figure(16, schema=DISTRIBUTION, columns={
    "C": _C, "pi": _PI,
    "alpha_over_C": ("1", "alpha/C, heavy-body deceleration over C, Eq. (73)"),
    "alpha_over_C_light": ("1", "alpha/C = pi exp(-pi) of the light body, Eq. (82) (corrected "
                                "per E19)"),
    "alpha": ("1", "alpha = (dV/dt)/(g sin gamma), deceleration in g per |sin gamma|, "
                   "Eqs. (72)-(73)"),
    "alpha_light": ("1", "alpha = C pi exp(-pi) of the light body, Eq. (82)")}, required=4)
def deceleration_distribution(fig: Distribution, const: Constants) -> FigureResult:
    """Fig. 16: alpha/C of Eq. (73) for each C and the light body Eq. (82) (corrected, E19).
    Marked: each deceleration maximum (Eqs. (74)–(75)), the zero of alpha at the velocity maximum
    (Eq. (70): alpha = eps pi - 1 = 0 exactly there) and the light body's maximum 1/e at pi = 1
    (Eq. (84)), a cross; the peak magnified in an inset (:func:`peak_inset`)."""
    pi = grid(fig.grid.pi)
    light = rs.light_deceleration_ratio(pi)
    blocks: list[dict[str, Any]] = []
    curves: list[Curve] = []
    marks: list[Mark] = []
    for k, C in enumerate(fig.family):
        alpha = rs.deceleration(pi, C)
        blocks.append({"C": C, "pi": pi, "alpha_over_C": alpha / C, "alpha_over_C_light": light,
                       "alpha": alpha, "alpha_light": light * C})
        curves.append(Curve(pi, alpha / C, family_label(fig, C) + ", Eq. (73)", group=k))
        first = k == 0
        marks.append(Mark(float(rs.deceleration_max_point(C)), float(rs.deceleration_max(C)) / C,
                          r"$\alpha_{\max}$ (Eq. (75); inset)" if first else None, group=k,
                          offset=(-40.0, -3.0), align="right"))
        marks.append(Mark(float(rs.velocity_max_point(C)), 0.0,
                          r"$\alpha = 0$ at $u_{\max}$" if first else None, group=k,
                          offset=(4.0, -11.0)))
    curves.append(Curve(pi, light, "light body, Eq. (82)", style=DOTTED, guide=True))
    # a cross, not a circle: the maxima of every C lie within a few pixels of it, and a
    # hollow circle on top would hide them
    marks.append(Mark(1.0, float(rs.light_deceleration_ratio(1.0)), "$1/e$, Eq. (84)",
                      marker="+", offset=(8.0, -3.0)))
    result = long_table(16, tuple(blocks[0]), blocks, curves)
    result.insets = [peak_inset(pi, [b["alpha_over_C"] for b in blocks], light,
                                [m for m in marks if m.y > 0])]
    result.marks = marks
    result.note = f"{HEAVY_LIGHT} (every $C$); {ALPHA_NOTE}\n{K_B_SIGMA}"
    return result


PEAK_ZOOM = (0.8, 1.3)      # pi: Fig. 16's inset, where the maxima lie within 1% of 1/e


def peak_inset(pi: np.ndarray, ratios: Sequence[np.ndarray], light: np.ndarray,
               maxima: Sequence[Mark]) -> Inset:
    """Fig. 16's inset: the peak of alpha/C (Eqs. (73), (82)) magnified, where the maxima of every
    C (Eq. (75)) and the light body's 1/e (Eq. (84)), a few pixels apart on the main plot, are
    told apart.  Upper left, above every curve."""
    zoom = (pi >= PEAK_ZOOM[0]) & (pi <= PEAK_ZOOM[1])
    curves = [Curve(pi[zoom], ratio[zoom], group=k) for k, ratio in enumerate(ratios)]
    curves.append(Curve(pi[zoom], light[zoom], style=DOTTED, group=None, guide=True))
    marks = [Mark(m.x, m.y, "$1/e$" if m.group is None else None, group=m.group,
                  marker=m.marker, offset=(5.0, 2.0)) for m in maxima]
    top = max(m.y for m in maxima)
    return Inset((0.17, 0.5, 0.3, 0.4), curves, xlabel=r"the peak magnified, $\pi$",
                 marks=marks, xlim=PEAK_ZOOM, ylim=(top - 0.009, top + 0.0015))


# --------------------------------------------------------------------------- Figs. 17, 18
@figure(17, schema=MAXIMA, columns={"C": _C, "pi_alphamax": _PI_ALPHAMAX,
                                    "alpha_max": _ALPHA_MAX}, required=2)
def deceleration_maximum_point(fig: Maxima, const: Constants) -> FigureResult:
    """Fig. 17: pi at the deceleration maximum, the root pi > 1 of Eq. (74)."""
    C = grid(fig.grid.C)
    d = rs.deceleration_max_excess(C)
    block = {"C": C, "pi_alphamax": 1.0 + d, "alpha_max": 1.0 / d}
    result = long_table(17, tuple(block), [block],
                        [Curve(C, 1.0 + d, r"root $\pi > 1$ of Eq. (74)")])
    result.note = ALPHA_NOTE + r"; $C \approx u_1^2/2$, Eq. (68)"
    return result


@figure(18, schema=MAXIMA, columns={
    "C": _C, "alpha_max": _ALPHA_MAX,
    "alpha_max_over_C": ("1", "alpha_max/C, Eq. (75) over C (tends to 1/e, Eq. (84))"),
    "pi_alphamax": _PI_ALPHAMAX}, required=3)
def deceleration_maximum(fig: Maxima, const: Constants) -> FigureResult:
    """Fig. 18: the deceleration maximum, Eq. (75)."""
    C = grid(fig.grid.C)
    d = rs.deceleration_max_excess(C)
    block = {"C": C, "alpha_max": 1.0 / d, "alpha_max_over_C": 1.0 / (d * C),
             "pi_alphamax": 1.0 + d}
    result = long_table(18, tuple(block), [block], [Curve(C, 1.0 / d, "Eq. (75)")])
    result.note = ALPHA_NOTE + r"; $C \approx u_1^2/2$, Eq. (68)"
    return result


# --------------------------------------------------------------------------- Fig. 19
@figure(19, schema=ENVELOPE, columns={
    "C": _C, "K_B": _K_B,
    "alpha_env": ("1", "largest alpha along the path: Eq. (75) where the maximum lies above "
                       "sea level, else the sea-level value Eq. (77)"),
    "alpha_env_light": ("1", "largest alpha of the light body: C/e (Eq. (84)) or C K_B exp(-K_B) "
                             "(Eq. (85))"),
    "at_sea_level": ("1", "1 where the largest deceleration occurs at sea level, 0 where above "
                          "(inequality 76 with K_B > 1, per E18)"),
    "alpha_boundary": ("1", "alpha = 1/(K_B - 1) on the dot-dash boundary line, empty for "
                            "K_B <= 1 (per E18)"),
    "pi_at_max": ("1", "pi = K_B sigma where the largest deceleration occurs (K_B at sea level)"),
    "eta_at_max": ("1", "eta = h/lambda = ln(K_B/pi) where the largest deceleration occurs "
                        "(exactly 0 at sea level)"),
    "h_at_max_ft": ("ft", "h = eta lambda, altitude of the largest deceleration"),
    "K_B_knee": ("1", "K_B where this C's maximum reaches sea level: root pi > 1 of Eq. (74)")},
        required=6)
def largest_deceleration_envelope(fig: Envelope, const: Constants) -> FigureResult:
    """Fig. 19: the largest deceleration against K_B (Eqs. (74)–(77)), the boundary line (E18) and
    the light body (Eqs. (84)–(85)); marked: each C's knee, where its maximum reaches sea level
    (K_B = root pi > 1 of Eq. (74), alpha = Eq. (75) = 1/(K_B - 1) on the boundary)."""
    K_B = grid(fig.grid.K_B)
    boundary = rs.boundary_deceleration(K_B)
    blocks: list[dict[str, Any]] = []
    curves: list[Curve] = []
    marks: list[Mark] = []
    for k, C in enumerate(fig.family):
        alpha, at_sea, pi_at = rs.largest_deceleration(C, K_B)
        light = C * rs.light_largest_deceleration_ratio(K_B)
        eta_at = rs.altitude_of(pi_at, K_B)
        knee = float(rs.deceleration_max_point(C))
        blocks.append({"C": C, "K_B": K_B, "alpha_env": alpha, "alpha_env_light": light,
                       "at_sea_level": at_sea.astype(float), "alpha_boundary": boundary,
                       "pi_at_max": pi_at, "eta_at_max": eta_at,
                       "h_at_max_ft": eta_at * const.lambda_ft, "K_B_knee": knee})
        curves.append(Curve(K_B, alpha, family_label(fig, C), group=k))
        curves.append(Curve(K_B, light, style=DOTTED, group=k))
        if K_B.min() <= knee <= K_B.max():
            marks.append(Mark(knee, float(rs.deceleration_max(C)),
                              "knee: maximum reaches sea level" if k == 0 else None, group=k,
                              offset=(6.0, -10.0)))
    # the boundary is drawn through the knees too (where it meets each envelope), which the
    # K_B grid does not hit exactly
    knees = rs.deceleration_max_point(np.asarray(fig.family, dtype=float))
    K_line = np.union1d(K_B[K_B > 1.0], knees[(knees >= K_B.min()) & (knees <= K_B.max())])
    curves.append(Curve(K_line, rs.boundary_deceleration(K_line),
                        r"boundary $\alpha = 1/(K_B - 1)$", style=DASHDOT, guide=True))
    # the light body's line style, explained once in the legend after the C entries: a grey
    # sample (no data), each dotted curve is in its C's colour
    curves.append(Curve(np.empty(0), np.empty(0), "light body, Eqs.\u00a0(84)–(85)", style=DOTTED,
                        guide=True))
    result = long_table(19, tuple(blocks[0]), blocks, curves)
    result.marks, result.note = marks, f"{ALPHA_NOTE}; {K_B_SIGMA}"
    result.annotations = [Annotation(0.2, 0.05, "highest deceleration\nat sea level"),
                          Annotation(0.8, 0.35, "maximum above\nsea level")]
    return result


# --------------------------------------------------------------------------- Figs. 20, 21
def _light_body_altitude(fig: Light, const: Constants, column: str,
                         closed_form: Callable[[np.ndarray, float], np.ndarray]) -> FigureResult:
    """Figs. 20-21: a light-body distribution against altitude, one solid curve per K_B, with
    the altitude h in thousands of ft on the right."""
    eta = grid(fig.grid.eta)
    blocks: list[dict[str, Any]] = []
    curves: list[Curve] = []
    for k, K_B in enumerate(fig.family):
        ratio = closed_form(eta, K_B)
        blocks.append({"K_B": K_B, "eta": eta, column: ratio, "pi": K_B * np.exp(-eta),
                       "h_ft": eta * const.lambda_ft})
        curves.append(Curve(ratio, eta, family_label(fig, K_B), group=k))
    result = long_table(fig.number, tuple(blocks[0]), blocks, curves)
    result.secondary = [altitude_axis(const)]
    return result


def velocity_loss_inset(eta: np.ndarray, K_Bs: Sequence[float]) -> Inset:
    """Fig. 20's inset: the velocity loss 1 - u/sqrt(2C) of Eq. (81), -expm1(-(K_B/2) sigma),
    on a log scale against altitude, where the curves that merge against 1 on the main plot
    are parallel lines a decade of K_B apart.  Upper left, above every curve."""
    curves = [Curve(rs.light_velocity_loss_altitude(eta, K_B), eta, group=k)
              for k, K_B in enumerate(K_Bs)]
    return Inset((0.09, 0.53, 0.4, 0.41), curves, xlabel=r"velocity loss $1 - u/\sqrt{2C}$",
                 ylabel=r"$\eta$", xscale="log", xlim=(1e-7, 2.0))


@figure(20, schema=LIGHT, columns={
    "K_B": _K_B, "eta": _ETA,
    "u_over_sqrt2C": ("1", "u/sqrt(2C) of the light body against altitude, Eq. (81)"),
    **LIGHT_ALTITUDE_TAIL}, required=3)
def light_velocity_altitude(fig: Light, const: Constants) -> FigureResult:
    """Fig. 20: u/sqrt(2C) of the light body against altitude, Eq. (81); the note gives V1
    of the entry, params u1 (sqrt(2C) ~ u1, Eq. (79)): the abscissa times V1 is V."""
    result = _light_body_altitude(fig, const, "u_over_sqrt2C", rs.light_velocity_ratio_altitude)
    V1 = _entry_speed(fig, const)
    result.insets = [velocity_loss_inset(grid(fig.grid.eta), fig.family)]
    result.secondary.insert(0, SecondaryAxis(
        "x", V1, f"velocity $V$ (ft/s) for an entry at $V_1$ = {V1:,.0f} ft/s"))
    result.note = (f"{LIGHT_CURVES}; top scale: $V \\approx (u/\\sqrt{{2C}})\\,V_1$, Eq. (79), "
                   f"$V_1 = u_1\\sqrt{{\\lambda g}}$ = {V1:,.0f} ft/s for "
                   f"$u_1$ = {display_number(fig.params.u1)}")
    return result


@figure(21, schema=LIGHT, columns={
    "K_B": _K_B, "eta": _ETA,
    "alpha_over_C": ("1", "alpha/C of the light body against altitude, Eq. (83) (alpha per E19)"),
    **LIGHT_ALTITUDE_TAIL}, required=3)
def light_deceleration_altitude(fig: Light, const: Constants) -> FigureResult:
    """Fig. 21: alpha/C of the light body against altitude, Eq. (83); marked: the maximum 1/e
    at pi = 1, eta = ln K_B (Eq. (84)) for K_B >= 1 (at sea level, eta = 0 exactly, for
    K_B = 1), on the dotted line alpha/C = 1/e."""
    result = _light_body_altitude(fig, const, "alpha_over_C",
                                  rs.light_deceleration_ratio_altitude)
    eta = grid(fig.grid.eta)
    peak = float(rs.light_deceleration_ratio(1.0))
    for k, K_B in enumerate(fig.family):
        eta_max = rs.light_deceleration_max_altitude(K_B)
        if eta.min() <= eta_max <= eta.max():
            result.marks.append(Mark(peak, eta_max, group=k))
    result.curves.append(Curve(np.array([peak, peak]), np.array([eta.min(), eta.max()]),
                               r"maxima $1/e$, Eq. (84)", style=DOTTED, guide=True))
    result.note = f"{LIGHT_CURVES}; {ALPHA_NOTE}"
    return result
