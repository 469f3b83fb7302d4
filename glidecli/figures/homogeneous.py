"""Figs. 1-6: homogeneous atmosphere (Sec. 4 of the report).

Figs. 1-4: zero-lift paths, Eqs. (34)-(35).  Figs. 5-6: level-flight deceleration with a
parabolic polar, Eqs. (41)-(44).  Each builder turns a validated FigureSpec into a
FigureResult; the science is in :mod:`glidecli.solver.homogeneous`, the checks against
numerical integrations in :mod:`glidecli.checks.homogeneous`.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..results import (
    DASHDOT,
    DASHED,
    DOTTED,
    Annotation,
    Curve,
    FigureResult,
    Mark,
    Span,
    display_number,
    family_label,
    grid,
    long_table,
)
from ..solver import homogeneous as hom
from ..solver.atmosphere import density_slug_ft3
from ..solver.numerics import bisect
from ..spec import (
    Bounded,
    Constants,
    FigureSpec,
    Grid,
    GridSpec,
    NoParams,
    NumberList,
    Schema,
    declared,
)
from ..units import DEG, FT_PER_MILE
from . import figure

# --------------------------------------------------------------------------- bounds
# (points per curve and curves per figure are bounded for every figure by spec.Grid and
# spec.NumberList)


def _checks(*more: Callable[[Any], object]) -> Callable[[Any], None]:
    """A schema ``check`` that runs each of ``more`` (``check(fig)``) in turn."""
    def check(fig: Any) -> None:
        for extra in more:
            extra(fig)
    return check


C_FIG1 = Bounded("C in [-100, 100]: |C| = 100 puts the asymptote gamma_a at 84 deg from the "
                 "horizontal, and a horizontal launch C = 1/u1^2 at u1 = 0.1", ge=-100, le=100)
C_FIG2 = Bounded("C in [-10000, 10000]: beyond, gamma_a lies within 0.6 deg of +-90 deg",
                 ge=-10000, le=10000)
U1_PATH = Bounded("u1 in [0.3, 10]: slower, the path is vertical before eta = -4 and faster, "
                  "the peak of u^2 at the launch is narrower than the grid; Eq. (35) is then "
                  "not integrated to 1e-9", ge=0.3, le=10)
ETA_CUT = Bounded("eta_cut in [-4, 0): deeper, the path is within 0.1 deg of the vertical, where "
                  "the quadrature of Eq. (35-2) loses accuracy", ge=-4, lt=0)
U1_LAUNCH = Bounded("u1 in [0.01, 100]: C = 1/u1^2 between 1e-4 and 1e4", ge=0.01, le=100)
U_LEVEL = Bounded("u = V/V_R in [0, 100]: a level-flight deceleration spans speeds of the "
                  "order of V_R; beyond, u^4 in Eqs. (41)-(42) grows past 1e8", ge=0, le=100)
# V_R of Eq. (29) of Figs. 1, 3, 4 (their notes' example, their checks' exponential atmosphere):
# above 1,000 ft/s the density of the exponential atmosphere changes by orders of magnitude
# along the fall (s = V_R^2/(g lambda) > 1.3), the validation deviation exceeds 50%.
REFERENCE_SPEED = Bounded(
    "V_R of Eq. (29) in (0, 1000] ft/s: faster, the validation's exponential atmosphere "
    "varies by orders of magnitude over the fall and the deviation exceeds 50%", gt=0,
    le=1000)
SPEED_FIG6 = "a speed in [1, 3000] ft/s: Sec. 4.4 takes a polar with constant coefficients"


# --------------------------------------------------------------------------- typed entries
@dataclass(frozen=True)
class Fig1Grid:
    """Fig. 1: the inclination gamma (the stop optional: each curve ends at u = u_clip)."""
    gamma_deg: GridSpec = declared(Grid(Bounded("an inclination in [-90, 90) deg", ge=-90,
                                                lt=90), stop_optional=True))


@dataclass(frozen=True)
class Fig1Params:
    """Fig. 1: where the curves are cut, and the reference speed of the note's example."""
    u_clip: float = declared(Bounded(
        "u_clip in (1, 100]: the curves leave u = 1 at the vertical dive; beyond 100 they are "
        "vertical lines at their asymptotes", gt=1, le=100))
    reference_speed_ft_s: float = declared(REFERENCE_SPEED)


@dataclass(frozen=True)
class Fig2Grid:
    """Fig. 2: the constant C of Eq. (34)."""
    C: GridSpec = declared(Grid(C_FIG2))


@dataclass(frozen=True)
class Fig3Grid:
    """Fig. 3: the inclination gamma from the horizontal launch (the stop optional)."""
    gamma_deg: GridSpec = declared(Grid(Bounded(
        "an inclination in (-90, 0] deg: the path falls from the horizontal launch", le=0,
        gt=-90), stop_optional=True))


@dataclass(frozen=True)
class Fig3Params:
    """Fig. 3: the altitude where the paths are cut, and the reference speed of the note."""
    eta_cut: float = declared(ETA_CUT)
    reference_speed_ft_s: float = declared(REFERENCE_SPEED)


@dataclass(frozen=True)
class Fig4Grid:
    """Fig. 4: the launch speed u1."""
    u1: GridSpec = declared(Grid(U1_LAUNCH))


@dataclass(frozen=True)
class Fig4Params:
    """Fig. 4: the reference speed of the note's example."""
    reference_speed_ft_s: float = declared(REFERENCE_SPEED)


@dataclass(frozen=True)
class Fig5Grid:
    """Fig. 5: the speed u of Eqs. (41)-(42)."""
    u: GridSpec = declared(Grid(U_LEVEL))


@dataclass(frozen=True)
class Fig6Grid:
    """Fig. 6: the altitude of the level flight."""
    h_ft: GridSpec = declared(Grid(Bounded("an altitude of the standard atmosphere, 0 to "
                                           "65,616 ft", ge=0, le=65616)))


@dataclass(frozen=True)
class Fig6Params:
    """Fig. 6: the aircraft (wing loading, polar, maximum lift) and the two speeds."""
    wing_loading_lb_ft2: float = declared(Bounded(
        "W/S in [1, 500] lb/ft^2 (gliders about 5, jet transports about 100)", ge=1, le=500))
    CD0: float = declared(Bounded("C_D0 of the polar C_D = C_D0 + K C_L^2 in [0.001, 1]",
                                  ge=0.001, le=1))
    K: float = declared(Bounded("K of the polar C_D = C_D0 + K C_L^2 in [0.001, 1]",
                                ge=0.001, le=1))
    V1_ft_s: float = declared(Bounded(SPEED_FIG6, ge=1, le=3000))
    V2_ft_s: float = declared(Bounded(SPEED_FIG6, ge=1, le=3000))
    CL_max: float = declared(Bounded("a maximum lift coefficient in (0, 5] (transports: about "
                                     "1.5 clean, 2.5-3 with flaps)", gt=0, le=5))


def reference_speed_note(fig: Fig1 | Fig3 | Fig4, const: Constants, length: bool = True) -> str:
    """The note of Figs. 1-4: the reference speed, the terminal speed of Eq. (29), and what
    the nondimensional scales are for a body of the figure's params.reference_speed_ft_s (the
    one their checks integrate): the unit of length V_R^2/g of xi and eta (``length``), else
    the speed V of u."""
    V_R = fig.params.reference_speed_ft_s
    speed = f"$V_R$ = {display_number(V_R)} ft/s"
    example = (f"$\\xi$ and $\\eta$ in units of $V_R^2/g$ (for example "
               f"{display_number(round(V_R ** 2 / const.g_ft_s2))} ft at {speed})" if length
               else f"for example $V = {display_number(V_R)}\\,u$ ft/s at {speed}")
    return (f"$u = V/V_R$, $V_R = \\sqrt{{2W/(C_D\\rho S)}}$, the terminal speed, Eq. (29); "
            f"{example}")


Fig1 = FigureSpec[Fig1Grid, Fig1Params]
Fig3 = FigureSpec[Fig3Grid, Fig3Params]
Fig4 = FigureSpec[Fig4Grid, Fig4Params]
Fig6 = FigureSpec[Fig6Grid, Fig6Params]


# --------------------------------------------------------------------------- Fig. 1
def clip_inclination(C: float, u_clip: float, samples: int = 4001) -> float:
    """The inclination where u(gamma) of Eq. (34) first exceeds ``u_clip`` going up from
    -pi/2 (the curve is then cut there); gamma_a(C) itself if it never does."""
    gamma_a = float(hom.asymptotic_inclination(C))
    dense = np.linspace(-np.pi / 2, gamma_a, samples)[:-1]
    above = np.nonzero(hom.velocity_zero_lift(dense, C) > u_clip)[0]
    if above.size == 0:
        return gamma_a
    i = above[0]
    return float(bisect(lambda g: hom.velocity_zero_lift(g, C) - u_clip, dense[i - 1], dense[i]))


def fig01_ends(fig: Fig1) -> list[float]:
    """The last inclination [deg] of each Fig. 1 curve: where u reaches u_clip, or the grid's
    stop when the spec gives one below that.  A curve that would end at or below the grid's
    start is a SpecError at the start."""
    g, u_clip = fig.grid.gamma_deg, fig.params.u_clip
    ends = []
    for C in fig.family:
        end = clip_inclination(C, u_clip) / DEG
        if g.stop is not None:
            end = min(end, g.stop)
        if end <= g.start:
            fig.fail(f"the curve C = {C:g} ends at gamma = {end:.4g} deg (u = {u_clip:g}, or "
                     f"the grid's stop): start must lie below it", "grid", "gamma_deg", "start")
        ends.append(end)
    return ends


@figure(1, schema=Schema(family=("C", NumberList(C_FIG1)), grid=Fig1Grid, params=Fig1Params,
                         check=_checks(fig01_ends)),
        columns={
            "C": ("1", "C, the integration constant of Eq. (34) (C = 1/u1^2 for a horizontal "
                       "launch)"),
            "gamma_deg": ("deg", "gamma, the path inclination (positive climbing)"),
            "u": ("1", "u = V/V_R, the velocity over the reference speed of Eq. (29), from "
                       "Eq. (34)"),
        }, required=3)
def fig01(fig: Fig1, const: Constants) -> FigureResult:
    """Fig. 1: u(gamma) of Eq. (34) for each C, from the vertical dive up to u = u_clip; the
    asymptote gamma_a(C) of each curve as a thin vertical line in its colour."""
    u_clip = fig.params.u_clip
    blocks, curves = [], []
    gamma_a = hom.asymptotic_inclination(np.array(fig.family)) / DEG
    for k, (C, end) in enumerate(zip(fig.family, fig01_ends(fig))):
        gamma_deg = grid(fig.grid.gamma_deg, stop=end)
        u = hom.velocity_zero_lift(gamma_deg * DEG, C)
        blocks.append({"C": C, "gamma_deg": gamma_deg, "u": u})
        # C > 0 is also a horizontal start, at u1 = 1/sqrt(C) (Eq. (34) at gamma = 0)
        start = f" ($u_1$ = {display_number(C ** -0.5, 3)})" if C > 0 else ""
        curves.append(Curve(gamma_deg, u, family_label(fig, C) + start, group=k))
        curves.append(Curve(np.full(2, gamma_a[k]), np.array([0.0, u_clip]), style=DOTTED,
                            group=k, width=0.8))
    locus = np.linspace(-90.0, 0.0, 181)
    curves.append(Curve(locus, np.sqrt(np.maximum(-np.sin(locus * DEG), 0.0)),
                        "minimum speed,\n$u = \\sqrt{-\\sin\\gamma}$", style=DASHDOT, guide=True))
    curves.append(Curve(np.array([-90.0, 90.0]), np.ones(2), "terminal speed, $u = 1$",
                        style=DOTTED, guide=True))
    result = long_table(1, ("C", "gamma_deg", "u"), blocks, curves)
    start = "; a horizontal start at $u_1$ has $C = 1/u_1^2$" if any(
        C > 0 for C in fig.family) else ""
    result.note = (f"{reference_speed_note(fig, const, length=False)}{start}; dotted: "
                   "asymptotes $\\gamma_a(C)$ (Fig. 2)")
    return result


# --------------------------------------------------------------------------- Fig. 2
@figure(2, schema=Schema(grid=Fig2Grid, params=NoParams, check=_checks()),
        columns={
            "C": ("1", "C, the integration constant of Eq. (34)"),
            "gamma_a_deg": ("deg", "gamma_a, the asymptotic path inclination: the root of "
                                   "C = sin g/cos^2 g + ln tan(pi/4 + g/2) (Sec. 4.2)"),
        }, required=2)
def fig02(fig: FigureSpec[Fig2Grid, NoParams], const: Constants) -> FigureResult:
    """Fig. 2: the asymptotic inclination gamma_a(C) (Sec. 4.2); exactly 0 at C = 0."""
    C = grid(fig.grid.C)
    gamma_a = hom.asymptotic_inclination(C) / DEG
    result = long_table(2, ("C", "gamma_a_deg"), [{"C": C, "gamma_a_deg": gamma_a}],
                        [Curve(C, gamma_a)])
    result.note = (r"$\gamma_a$: the inclination that a zero-lift path of Eq. (34) approaches "
                   r"as $u \to \infty$ (backwards in time); $\gamma_a$ = 0 at $C$ = 0")
    return result


# --------------------------------------------------------------------------- Fig. 3
def _check_fig03(fig: Fig3) -> None:
    if fig.grid.gamma_deg.start != 0:
        fig.fail("must be 0: the launch is horizontal (gamma1 = 0)", "grid", "gamma_deg", "start")
    if fig.grid.gamma_deg.n < 20:
        fig.fail(f"at least 20 points: Eq. (35) is integrated between neighbouring points, got "
                 f"{fig.grid.gamma_deg.n}", "grid", "gamma_deg", "n")


def fig03_ends(fig: Fig3) -> list[float]:
    """The last inclination [deg] of each Fig. 3 path: where eta reaches eta_cut, or the
    grid's stop when the spec gives one above that.  A root that cannot be bracketed is a
    SpecError at eta_cut."""
    eta_cut, stop = fig.params.eta_cut, fig.grid.gamma_deg.stop
    ends = []
    for u1 in fig.family:
        try:
            end = float(hom.drop_inclination(u1, eta_cut)) / DEG
        except ValueError:
            fig.fail(f"the path of u1 = {u1:g} does not reach eta = {eta_cut:g} before it "
                     f"turns vertical (within the accuracy of Eq. (35-2))", "params", "eta_cut")
        ends.append(end if stop is None else max(end, stop))
    return ends


@figure(3, schema=Schema(family=("u1", NumberList(U1_PATH)), grid=Fig3Grid, params=Fig3Params,
                         check=_checks(_check_fig03)),
        columns={
            "u1": ("1", "u1 = V1/V_R, the launch velocity of the horizontal launch (C = 1/u1^2)"),
            "gamma_deg": ("deg", "gamma, the path inclination along the path (0 at the launch)"),
            "xi": ("1", "xi = X g/V_R^2, the nondimensional horizontal distance, Eq. (35-1)"),
            "eta": ("1", "eta = h g/V_R^2, the nondimensional altitude from the launch point "
                         "(negative: the body falls), Eq. (35-2)"),
        }, required=4)
def fig03(fig: Fig3, const: Constants) -> FigureResult:
    """Fig. 3: the path (xi, eta) of Eqs. (34)-(35) after a horizontal launch, cut at eta_cut;
    drawn with equal scales (xi and eta are the same length unit V_R^2/g)."""
    blocks, curves = [], []
    for k, (u1, end) in enumerate(zip(fig.family, fig03_ends(fig))):
        gamma_deg = grid(fig.grid.gamma_deg, stop=end)
        xi, eta = hom.path_horizontal_launch(gamma_deg * DEG, u1)
        blocks.append({"u1": u1, "gamma_deg": gamma_deg, "xi": xi, "eta": eta})
        curves.append(Curve(xi, eta, family_label(fig, u1), group=k))
    result = long_table(3, ("u1", "gamma_deg", "xi", "eta"), blocks, curves)
    result.aspect = "equal"
    result.note = f"{reference_speed_note(fig, const)}; equal scales"
    return result


# --------------------------------------------------------------------------- Fig. 4
@figure(4, schema=Schema(grid=Fig4Grid, params=Fig4Params, check=_checks()),
        columns={
            "u1": ("1", "u1 = V1/V_R, the launch velocity of the horizontal launch"),
            "xi_lim": ("1", "xi_lim, the limiting horizontal distance as the path turns "
                            "vertical: the integral of u^2 dgamma from -pi/2 to 0, Eq. (35-1)"),
        }, required=2)
def fig04(fig: Fig4, const: Constants) -> FigureResult:
    """Fig. 4: the limiting distance xi_lim(u1) of a horizontal launch (Eq. (35-1))."""
    u1 = grid(fig.grid.u1)
    xi_lim = hom.limiting_distance(u1)
    # labelled so that --overlay (a second labelled curve) gets a legend; alone, it has none
    result = long_table(4, ("u1", "xi_lim"), [{"u1": u1, "xi_lim": xi_lim}],
                        [Curve(u1, xi_lim, "homogeneous, Eq. (35-1)")])
    result.note = reference_speed_note(fig, const)
    return result


# --------------------------------------------------------------------------- Fig. 5
@figure(5, schema=Schema(grid=Fig5Grid, params=NoParams, check=_checks()),
        columns={
            "u": ("1", "u = V/V_R, the velocity over the reference speed of Sec. 4.4"),
            "A": ("1", "A(u) = 1/2 ln(1 + u^4), Eq. (41)"),
            "B": ("1", "B(u), Eq. (42) with the continuous arctangent branch"),
        }, required=3)
def fig05(fig: FigureSpec[Fig5Grid, NoParams], const: Constants) -> FigureResult:
    """Fig. 5: the functions A(u) and B(u), Eqs. (41)-(42)."""
    u = grid(fig.grid.u)
    A, B = hom.A_function(u), hom.B_function(u)
    curves = [Curve(u, A, "$A(u)$, Eq. (41)", group=0),
              Curve(u, B, "$B(u)$, Eq. (42)", group=1)]
    result = long_table(5, ("u", "A", "B"), [{"u": u, "A": A, "B": B}], curves)
    result.note = (r"$u = V/V_R$, $V_R = \sqrt{2W/(\rho S)}\,(K/C_{D0})^{1/4}$ of Sec. 4.4: "
                   r"$u$ = 1 is the speed of the largest $L/D$ in level flight")
    return result


# --------------------------------------------------------------------------- Fig. 6
def _check_fig06(fig: Fig6) -> None:
    if fig.params.V2_ft_s >= fig.params.V1_ft_s:
        fig.fail("V2_ft_s must be below V1_ft_s (the glider decelerates)", "params", "V2_ft_s")
    g = fig.grid.h_ft
    if max(g.start, g.end) > 65616:
        fig.fail("the standard atmosphere here ends at 65,616 ft (20 km geopotential)",
                 "grid", "h_ft")


@figure(6, schema=Schema(grid=Fig6Grid, params=Fig6Params, check=_checks(_check_fig06)),
        columns={
            "h_ft": ("ft", "h, the (geopotential) altitude of the level flight"),
            "X_mi": ("mi", "X2 - X1, the deceleration distance in statute miles, Eq. (43)"),
            "t_s": ("s", "t2 - t1, the deceleration time, Eq. (44)"),
            "X_ft": ("ft", "X2 - X1, the deceleration distance in feet, Eq. (43)"),
            "rho_slug_ft3": ("slug/ft^3", "rho, the air density of the standard atmosphere "
                                          "(1959 ARDC) at h"),
            "V_R_ft_s": ("ft/s", "V_R = sqrt(2 W/(rho S)) (K/C_D0)^(1/4), the reference speed "
                                 "of Sec. 4.4"),
            "u1": ("1", "u1 = V1/V_R, the initial velocity over the reference speed"),
            "u2": ("1", "u2 = V2/V_R, the final velocity over the reference speed"),
            "CL2": ("1", "C_L at the final speed V2, 2 (W/S)/(rho V2^2) (Eq. (38), lift equal to "
                         "the weight); above C_L,max the aircraft cannot fly level at V2"),
        }, required=3)
def fig06(fig: Fig6, const: Constants) -> FigureResult:
    """Fig. 6: distance and time of a level-flight deceleration against altitude,
    Eqs. (43)-(44) with the standard-atmosphere density; the maxima of both marked
    (:func:`~glidecli.solver.homogeneous.deceleration_maxima`) and the altitudes where the
    lift coefficient at V2 (Eq. (38)) exceeds CL_max shaded."""
    p = fig.params
    WS, CD0, K, V1, V2 = p.wing_loading_lb_ft2, p.CD0, p.K, p.V1_ft_s, p.V2_ft_s
    g_ft = const.g_ft_s2
    h = grid(fig.grid.h_ft)
    rho = density_slug_ft3(h)
    X_ft, t_s = hom.level_deceleration(V1, V2, rho, WS, CD0, K, g_ft)
    VR = hom.reference_speed_level(WS, rho, CD0, K)
    X_mi = X_ft / FT_PER_MILE
    curves = [Curve(h, X_mi, "distance, Eq. (43) (left)", group=0),
              Curve(h, t_s, "time, Eq. (44) (right)", style=DASHED, group=1, axis=1)]
    block = {"h_ft": h, "X_mi": X_mi, "t_s": t_s, "X_ft": X_ft, "rho_slug_ft3": rho,
             "V_R_ft_s": VR, "u1": V1 / VR, "u2": V2 / VR,
             "CL2": hom.lift_coefficient_level(WS, rho, V2)}
    result = long_table(6, tuple(block), [block], curves)
    lo, hi = min(h[0], h[-1]), max(h[0], h[-1])
    found = []
    for axis, h_max in enumerate(hom.deceleration_maxima(V1, V2, WS, CD0, K)):
        if np.isfinite(h_max) and lo <= h_max <= hi:
            X_m, t_m = hom.level_deceleration(V1, V2, density_slug_ft3(h_max), WS, CD0, K, g_ft)
            y = float(X_m / FT_PER_MILE if axis == 0 else t_m)
            result.marks.append(Mark(h_max, y, group=axis, axis=axis))
            found.append(f"largest {'$X_2 - X_1$' if axis == 0 else '$t_2 - t_1$'} = "
                         f"{y:.1f} {'mi' if axis == 0 else 's'} at {h_max:,.0f} ft")
    if found:
        result.annotations.append(Annotation(0.03, 0.9, "circles: " + ",\n".join(found),
                                             align="left"))
    h_stall = hom.stall_altitude(V2, WS, p.CL_max)
    if np.isfinite(h_stall) and h_stall < hi:
        result.spans.append(Span(max(h_stall, lo), hi))
        result.annotations.append(Annotation(
            0.985, 0.08, f"shaded: $C_L$ at $V_2$ above\n$C_{{L,\\max}}$ = "
                         f"{display_number(p.CL_max)}, Eq. (38)", align="right"))
    result.note = (f"Level flight from $V_1$ = {display_number(V1)} ft/s to $V_2$ = "
                   f"{display_number(V2)} ft/s; $W/S$ = {display_number(WS)} lb/ft$^2$, polar "
                   f"$C_D = {display_number(CD0)} + {display_number(K)}\\,C_L^2$\n"
                   f"$V_R = \\sqrt{{2W/(\\rho S)}}\\,(K/C_{{D0}})^{{1/4}}$ (Sec. 4.4): "
                   f"{VR[np.argmin(h)]:.0f} ft/s at {lo:,.0f} ft, {VR[np.argmax(h)]:.0f} ft/s at "
                   f"{hi:,.0f} ft; $E_{{\\max}}$ = {float(hom.max_lift_to_drag(CD0, K)):.1f}")
    return result
