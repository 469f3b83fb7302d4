"""Figs. 1-6: homogeneous atmosphere (Sec. 4 of the report).

Figs. 1-4: zero-lift paths, Eqs. (34)-(35).  Figs. 5-6: level-flight deceleration with a
parabolic polar, Eqs. (41)-(44).  Each builder turns a validated FigureSpec into a
FigureResult; the science is in :mod:`glidecli.solver.homogeneous`, the checks against
numerical integrations in :mod:`glidecli.checks.homogeneous`.
"""
from __future__ import annotations

import numpy as np

from ..model import DASHDOT, DASHED, DOTTED, Curve, family_label, grid, long_table
from ..solver import homogeneous as hom
from ..solver.atmosphere import density_slug_ft3
from ..solver.numerics import bisect
from ..spec import POSITIVE, Grid, Number, NumberList, Schema
from ..units import DEG, FT_PER_MILE
from . import figure

VALIDATION_SPEED = {"reference_speed_ft_s": POSITIVE}   # V_R of Eq. (29) for the validation


# --------------------------------------------------------------------------- Fig. 1
def clip_inclination(C, u_clip, samples=4001):
    """The inclination where u(gamma) of Eq. (34) first exceeds ``u_clip`` going up from
    -pi/2 (the curve is then cut there); gamma_a(C) itself if it never does."""
    gamma_a = float(hom.asymptotic_inclination(C))
    dense = np.linspace(-np.pi / 2, gamma_a, samples)[:-1]
    above = np.nonzero(hom.velocity_zero_lift(dense, C) > u_clip)[0]
    if above.size == 0:
        return gamma_a
    i = above[0]
    return float(bisect(lambda g: hom.velocity_zero_lift(g, C) - u_clip, dense[i - 1], dense[i]))


@figure(1, schema=Schema(family=("C", NumberList()),
                         grid={"gamma_deg": Grid(Number(ge=-90, lt=90), stop_optional=True)},
                         params={"u_clip": Number(gt=1)}, validation=VALIDATION_SPEED),
        columns={
            "C": ("1", "C, the integration constant of Eq. (34) (C = 1/u1^2 for a horizontal "
                       "launch)"),
            "gamma_deg": ("deg", "gamma, the path inclination (positive climbing)"),
            "u": ("1", "u = V/V_R, the velocity over the reference speed of Eq. (29), from "
                       "Eq. (34)"),
        })
def fig01(fig, const):
    """Fig. 1: u(gamma) of Eq. (34) for each C, from the vertical dive up to u = u_clip."""
    u_clip = fig.params["u_clip"]
    blocks, curves = [], []
    for k, C in enumerate(fig.family):
        end = clip_inclination(C, u_clip) / DEG
        gamma_deg = grid(fig.grid["gamma_deg"], stop=end)
        u = hom.velocity_zero_lift(gamma_deg * DEG, C)
        blocks.append({"C": C, "gamma_deg": gamma_deg, "u": u})
        curves.append(Curve(gamma_deg, u, family_label(fig, C), group=k))
    locus = np.linspace(-90.0, 0.0, 181)
    curves.append(Curve(locus, np.sqrt(-np.sin(locus * DEG)), "minimum speed, u = sqrt(-sin γ)",
                        style=DASHDOT, guide=True))
    curves.append(Curve(np.array([-90.0, 90.0]), np.ones(2), "terminal speed, u = 1",
                        style=DOTTED, guide=True))
    return long_table(1, ("C", "gamma_deg", "u"), blocks, curves)


# --------------------------------------------------------------------------- Fig. 2
@figure(2, schema=Schema(grid={"C": Grid()}),
        columns={
            "C": ("1", "C, the integration constant of Eq. (34)"),
            "gamma_a_deg": ("deg", "gamma_a, the asymptotic path inclination: the root of "
                                   "C = sin g/cos^2 g + ln tan(pi/4 + g/2) (Sec. 4.2)"),
        })
def fig02(fig, const):
    """Fig. 2: the asymptotic inclination gamma_a(C) (Sec. 4.2)."""
    C = grid(fig.grid["C"])
    gamma_a = hom.asymptotic_inclination(C) / DEG
    return long_table(2, ("C", "gamma_a_deg"), [{"C": C, "gamma_a_deg": gamma_a}],
                      [Curve(C, gamma_a)])


# --------------------------------------------------------------------------- Fig. 3
def _check_fig03(fig):
    if fig.grid["gamma_deg"].start != 0:
        fig.fail("must be 0: the launch is horizontal (gamma1 = 0)", "grid", "gamma_deg", "start")


@figure(3, schema=Schema(family=("u1", NumberList(POSITIVE)),
                         grid={"gamma_deg": Grid(Number(le=0, gt=-90), stop_optional=True)},
                         params={"eta_cut": Number(lt=0)}, validation=VALIDATION_SPEED,
                         check=_check_fig03),
        columns={
            "u1": ("1", "u1 = V1/V_R, the launch velocity of the horizontal launch (C = 1/u1^2)"),
            "gamma_deg": ("deg", "gamma, the path inclination along the path (0 at the launch)"),
            "xi": ("1", "xi = X g/V_R^2, the nondimensional horizontal distance, Eq. (35-1)"),
            "eta": ("1", "eta = h g/V_R^2, the nondimensional altitude from the launch point "
                         "(negative: the body falls), Eq. (35-2)"),
        })
def fig03(fig, const):
    """Fig. 3: the path (xi, eta) of Eqs. (34)-(35) after a horizontal launch, cut at eta_cut."""
    eta_cut = fig.params["eta_cut"]
    blocks, curves = [], []
    for k, u1 in enumerate(fig.family):
        end = float(hom.drop_inclination(u1, eta_cut)) / DEG
        gamma_deg = grid(fig.grid["gamma_deg"], stop=end)
        xi, eta = hom.path_horizontal_launch(gamma_deg * DEG, u1)
        blocks.append({"u1": u1, "gamma_deg": gamma_deg, "xi": xi, "eta": eta})
        curves.append(Curve(xi, eta, family_label(fig, u1), group=k))
    return long_table(3, ("u1", "gamma_deg", "xi", "eta"), blocks, curves)


# --------------------------------------------------------------------------- Fig. 4
@figure(4, schema=Schema(grid={"u1": Grid(POSITIVE)}, validation=VALIDATION_SPEED),
        columns={
            "u1": ("1", "u1 = V1/V_R, the launch velocity of the horizontal launch"),
            "xi_lim": ("1", "xi_lim, the limiting horizontal distance as the path turns "
                            "vertical: the integral of u^2 dgamma from -pi/2 to 0, Eq. (35-1)"),
        })
def fig04(fig, const):
    """Fig. 4: the limiting distance xi_lim(u1) of a horizontal launch (Eq. 35-1)."""
    u1 = grid(fig.grid["u1"])
    xi_lim = hom.limiting_distance(u1)
    return long_table(4, ("u1", "xi_lim"), [{"u1": u1, "xi_lim": xi_lim}], [Curve(u1, xi_lim)])


# --------------------------------------------------------------------------- Fig. 5
@figure(5, schema=Schema(grid={"u": Grid(Number(ge=0))}),
        columns={
            "u": ("1", "u = V/V_R, the velocity over the reference speed of Sec. 4.4"),
            "A": ("1", "A(u) = 1/2 ln(1 + u^4), Eq. (41)"),
            "B": ("1", "B(u), Eq. (42) with the continuous arctangent branch"),
        })
def fig05(fig, const):
    """Fig. 5: the functions A(u) and B(u), Eqs. (41)-(42)."""
    u = grid(fig.grid["u"])
    A, B = hom.A_function(u), hom.B_function(u)
    curves = [Curve(u, A, "A(u), Eq. (41)", group=0), Curve(u, B, "B(u), Eq. (42)", group=1)]
    return long_table(5, ("u", "A", "B"), [{"u": u, "A": A, "B": B}], curves)


# --------------------------------------------------------------------------- Fig. 6
def _check_fig06(fig):
    if fig.params["V2_ft_s"] >= fig.params["V1_ft_s"]:
        fig.fail("V2_ft_s must be below V1_ft_s (the glider decelerates)", "params", "V2_ft_s")
    g = fig.grid["h_ft"]
    if max(g.start, g.stop) > 65616:
        fig.fail("the standard atmosphere here ends at 65,616 ft (20 km geopotential)",
                 "grid", "h_ft")


@figure(6, schema=Schema(grid={"h_ft": Grid(Number(ge=0))},
                         params={"wing_loading_lb_ft2": POSITIVE, "CD0": POSITIVE, "K": POSITIVE,
                                 "V1_ft_s": POSITIVE, "V2_ft_s": POSITIVE},
                         check=_check_fig06),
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
        })
def fig06(fig, const):
    """Fig. 6: distance and time of a level-flight deceleration against altitude,
    Eqs. (43)-(44) with the standard-atmosphere density."""
    p = fig.params
    h = grid(fig.grid["h_ft"])
    rho = density_slug_ft3(h)
    X_ft, t_s = hom.level_deceleration(p["V1_ft_s"], p["V2_ft_s"], rho, p["wing_loading_lb_ft2"],
                                       p["CD0"], p["K"], const["g_ft_s2"])
    VR = hom.reference_speed_level(p["wing_loading_lb_ft2"], rho, p["CD0"], p["K"])
    X_mi = X_ft / FT_PER_MILE
    curves = [Curve(h, X_mi, "distance X (statute miles)", group=0),
              Curve(h, t_s, "time t (s)", style=DASHED, group=1, axis=1)]
    block = {"h_ft": h, "X_mi": X_mi, "t_s": t_s, "X_ft": X_ft, "rho_slug_ft3": rho,
             "V_R_ft_s": VR, "u1": p["V1_ft_s"] / VR, "u2": p["V2_ft_s"] / VR}
    return long_table(6, tuple(block), [block], curves)
