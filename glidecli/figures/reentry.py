"""Figs. 12-21: re-entry of a ballistic missile (Sec. 5.3 of the report).

Figs. 12-13 velocity and Fig. 16 deceleration along the path against pi = K_B sigma (Eqs. 69,
73; light body Eqs. 80, 82 dotted); Figs. 14-15 and 17-18 the velocity and deceleration maxima
against C (roots of Eqs. 70 and 74, values Eqs. 71 and 75); Fig. 19 the envelope of the largest
decelerations against K_B (Eqs. 74-77, boundary alpha = 1/(K_B - 1), light body Eqs. 84-85);
Figs. 20-21 the light body against altitude (Eqs. 81, 83).  The science is in
:mod:`glidecli.solver.reentry`; the checks against numerical integrations (``verify``,
``--overlay``) are in :mod:`glidecli.checks.reentry`.
"""
from __future__ import annotations

import math

import numpy as np

from ..model import DASHDOT, DOTTED, Curve, family_label, grid, long_table
from ..solver import reentry as rs
from ..spec import POSITIVE, Grid, Number, NumberList, Schema
from ..units import reference_speed_sec5
from . import figure


# --------------------------------------------------------------------------- spec checks
def _check_entry(fig, Cs, K_B_min, key_path):
    """Every C must give a real entry speed at the validation entry point (eps1 > 0)."""
    pi1 = K_B_min * math.exp(-fig.validation["eta1"])
    eps1 = rs.entry_energy(np.asarray(Cs, dtype=float), pi1)
    if np.any(eps1 <= 0):
        bad = np.asarray(Cs)[eps1 <= 0][0]
        fig.fail(f"C = {bad:g} has no real entry speed at eta1 = {fig.validation['eta1']:g} "
                 f"(C + Ei(pi1) <= 0): raise C or lower eta1", *key_path)


def _check_distribution(fig):
    _check_entry(fig, fig.family, fig.validation["K_B"], ("validation", "eta1"))
    g = fig.grid["pi"]
    if min(g.start, g.stop) >= fig.validation["K_B"]:
        fig.fail("validation K_B (sea level, pi = K_B) must lie above the grid's first pi",
                 "validation", "K_B")


def _check_maxima(fig):
    v = fig.validation
    Cs = grid(v["C"])
    _check_entry(fig, Cs, v["K_B"], ("validation", "eta1"))
    pi1 = v["K_B"] * math.exp(-v["eta1"])
    if np.any(rs.velocity_max_point(Cs) <= pi1):
        fig.fail("the velocity maximum must lie below the entry altitude: raise eta1",
                 "validation", "eta1")
    if np.any(rs.deceleration_max_point(Cs) >= v["K_B"]):
        fig.fail("the deceleration maximum must lie above sea level: K_B must exceed the root "
                 "of Eq. (74) for every validation C", "validation", "K_B")


def _check_envelope(fig):
    g = fig.grid["K_B"]
    _check_entry(fig, fig.family, min(g.start, g.stop), ("validation", "eta1"))


def _check_light(fig):
    g = fig.grid["eta"]
    if fig.validation["eta1"] < max(g.start, g.stop):
        fig.fail("the entry altitude must be at or above the grid's highest eta",
                 "validation", "eta1")


C_VALUE = Number(ge=1, le=1e4)            # the roots of Eqs. (70), (74) are bracketed for these
ENTRY_ANGLE = Number(gt=-90, lt=0)        # a re-entry descends
ENTRY = {"K_B": POSITIVE, "eta1": POSITIVE, "gamma1_deg": ENTRY_ANGLE}
PI_GRID = Grid(POSITIVE, default_spacing="log")
C_GRID = Grid(C_VALUE, default_spacing="log")

DISTRIBUTION = Schema(family=("C", NumberList(C_VALUE)), grid={"pi": PI_GRID},
                      validation=ENTRY, check=_check_distribution)
MAXIMA = Schema(grid={"C": C_GRID}, validation={"C": C_GRID, **ENTRY}, check=_check_maxima)
ENVELOPE = Schema(family=("C", NumberList(C_VALUE)), grid={"K_B": PI_GRID},
                  validation={"eta1": POSITIVE, "gamma1_deg": ENTRY_ANGLE,
                              "K_B_stride": Number(ge=1, integer=True)},
                  check=_check_envelope)
LIGHT = Schema(family=("K_B", NumberList(POSITIVE)), grid={"eta": Grid(Number(ge=0))},
               validation={"u1": POSITIVE, "eta1": POSITIVE, "gamma1_deg": ENTRY_ANGLE},
               check=_check_light)


# --------------------------------------------------------------------------- CSV columns
_C = ("1", "C, the integration constant of Eq. (66) (about the entry kinetic energy u1^2/2, "
           "Eq. 68)")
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
@figure(12, schema=DISTRIBUTION, columns=VELOCITY_COLUMNS)
@figure(13, schema=DISTRIBUTION, columns=VELOCITY_COLUMNS)
def velocity_distribution(fig, const):
    """Figs. 12 and 13 (one C each): u/sqrt(2C) of Eq. (69) and the light body Eq. (80)."""
    pi = grid(fig.grid["pi"])
    unit = reference_speed_sec5(const)
    light = rs.light_velocity_ratio(pi)
    blocks, curves = [], []
    for k, C in enumerate(fig.family):
        ratio = rs.velocity_ratio(pi, C)
        scale = math.sqrt(2.0 * C)
        blocks.append({"C": C, "pi": pi, "u_over_sqrt2C": ratio, "u_over_sqrt2C_light": light,
                       "u": ratio * scale, "u_light": light * scale,
                       "V_ft_s": ratio * scale * unit, "V_light_ft_s": light * scale * unit})
        curves.append(Curve(pi, ratio, family_label(fig, C) + ", heavy body (Eq. 69)", group=k))
    # the light body does not depend on C: one dotted curve for the whole family
    curves.append(Curve(pi, light, "light body (Eq. 80)", style=DOTTED, guide=True))
    return long_table(fig.number, tuple(blocks[0]), blocks, curves)


# --------------------------------------------------------------------------- Figs. 14, 15
@figure(14, schema=MAXIMA, columns={"C": _C, "pi_umax": _PI_UMAX, "u_max": _U_MAX,
                                    "V_max_ft_s": _V_MAX})
def velocity_maximum_point(fig, const):
    """Fig. 14: pi at the velocity maximum, the root of Eq. (70)."""
    C = grid(fig.grid["C"])
    pi_umax = rs.velocity_max_point(C)
    u_max = np.sqrt(2.0 / pi_umax)
    block = {"C": C, "pi_umax": pi_umax, "u_max": u_max,
             "V_max_ft_s": u_max * reference_speed_sec5(const)}
    return long_table(14, tuple(block), [block], [Curve(C, pi_umax, "root of Eq. (70)")])


@figure(15, schema=MAXIMA, columns={
    "C": _C, "u_max": _U_MAX,
    "u_max_over_sqrt2C": ("1", "u_max/sqrt(2C), the plotted maximum speed ratio, Eq. (71)"),
    "pi_umax": _PI_UMAX, "V_max_ft_s": _V_MAX})
def velocity_maximum(fig, const):
    """Fig. 15: the velocity maximum, Eq. (71), plotted as u_max/sqrt(2C)."""
    C = grid(fig.grid["C"])
    pi_umax = rs.velocity_max_point(C)
    u_max = np.sqrt(2.0 / pi_umax)
    ratio = u_max / np.sqrt(2.0 * C)
    block = {"C": C, "u_max": u_max, "u_max_over_sqrt2C": ratio, "pi_umax": pi_umax,
             "V_max_ft_s": u_max * reference_speed_sec5(const)}
    return long_table(15, tuple(block), [block], [Curve(C, ratio, "Eq. (71)")])


# --------------------------------------------------------------------------- Fig. 16
@figure(16, schema=DISTRIBUTION, columns={
    "C": _C, "pi": _PI,
    "alpha_over_C": ("1", "alpha/C, heavy-body deceleration over C, Eq. (73)"),
    "alpha_over_C_light": ("1", "alpha/C = pi exp(-pi) of the light body, Eq. (82) (corrected "
                                "per E19)"),
    "alpha": ("1", "alpha = (dV/dt)/(g sin gamma), deceleration in g per |sin gamma|, "
                   "Eqs. (72)-(73)"),
    "alpha_light": ("1", "alpha = C pi exp(-pi) of the light body, Eq. (82)")})
def deceleration_distribution(fig, const):
    """Fig. 16: alpha/C of Eq. (73) for each C and the light body Eq. (82) (corrected, E19)."""
    pi = grid(fig.grid["pi"])
    light = rs.light_deceleration_ratio(pi)
    blocks, curves = [], []
    for k, C in enumerate(fig.family):
        alpha = rs.deceleration(pi, C)
        blocks.append({"C": C, "pi": pi, "alpha_over_C": alpha / C, "alpha_over_C_light": light,
                       "alpha": alpha, "alpha_light": light * C})
        curves.append(Curve(pi, alpha / C, family_label(fig, C) + ", heavy body (Eq. 73)", group=k))
    curves.append(Curve(pi, light, "light body (Eq. 82), every C", style=DOTTED, guide=True))

    return long_table(16, tuple(blocks[0]), blocks, curves)


# --------------------------------------------------------------------------- Figs. 17, 18
@figure(17, schema=MAXIMA, columns={"C": _C, "pi_alphamax": _PI_ALPHAMAX,
                                    "alpha_max": _ALPHA_MAX})
def deceleration_maximum_point(fig, const):
    """Fig. 17: pi at the deceleration maximum, the root pi > 1 of Eq. (74)."""
    C = grid(fig.grid["C"])
    d = rs.deceleration_max_excess(C)
    block = {"C": C, "pi_alphamax": 1.0 + d, "alpha_max": 1.0 / d}
    return long_table(17, tuple(block), [block], [Curve(C, 1.0 + d, "root π > 1 of Eq. (74)")])


@figure(18, schema=MAXIMA, columns={
    "C": _C, "alpha_max": _ALPHA_MAX,
    "alpha_max_over_C": ("1", "alpha_max/C, Eq. (75) over C (tends to 1/e, Eq. 84)"),
    "pi_alphamax": _PI_ALPHAMAX})
def deceleration_maximum(fig, const):
    """Fig. 18: the deceleration maximum, Eq. (75)."""
    C = grid(fig.grid["C"])
    d = rs.deceleration_max_excess(C)
    block = {"C": C, "alpha_max": 1.0 / d, "alpha_max_over_C": 1.0 / (d * C),
             "pi_alphamax": 1.0 + d}
    return long_table(18, tuple(block), [block], [Curve(C, 1.0 / d, "Eq. (75)")])


# --------------------------------------------------------------------------- Fig. 19
@figure(19, schema=ENVELOPE, columns={
    "C": _C, "K_B": _K_B,
    "alpha_env": ("1", "largest alpha along the path: Eq. (75) where the maximum lies above "
                       "sea level, else the sea-level value Eq. (77)"),
    "alpha_env_light": ("1", "largest alpha of the light body: C/e (Eq. 84) or C K_B exp(-K_B) "
                             "(Eq. 85)"),
    "at_sea_level": ("1", "1 where the largest deceleration occurs at sea level, 0 where above "
                          "(inequality 76 with K_B > 1, per E18)"),
    "alpha_boundary": ("1", "alpha = 1/(K_B - 1) on the dot-dash boundary line, empty for "
                            "K_B <= 1 (per E18)"),
    "pi_at_max": ("1", "pi = K_B sigma where the largest deceleration occurs (K_B at sea level)"),
    "eta_at_max": ("1", "eta = h/lambda = ln(K_B/pi) where the largest deceleration occurs"),
    "h_at_max_ft": ("ft", "h = eta lambda, altitude of the largest deceleration"),
    "K_B_knee": ("1", "K_B where this C's maximum reaches sea level: root pi > 1 of Eq. (74)")})
def largest_deceleration_envelope(fig, const):
    """Fig. 19: the largest deceleration against K_B (Eqs. 74-77), the boundary line (E18) and
    the light body (Eqs. 84-85)."""
    K_B = grid(fig.grid["K_B"])
    boundary = rs.boundary_deceleration(K_B)
    blocks, curves = [], []
    for k, C in enumerate(fig.family):
        alpha, at_sea, pi_at = rs.largest_deceleration(C, K_B)
        light = C * rs.light_largest_deceleration_ratio(K_B)
        eta_at = np.log(K_B / pi_at)
        blocks.append({"C": C, "K_B": K_B, "alpha_env": alpha, "alpha_env_light": light,
                       "at_sea_level": at_sea.astype(float), "alpha_boundary": boundary,
                       "pi_at_max": pi_at, "eta_at_max": eta_at,
                       "h_at_max_ft": eta_at * const["lambda_ft"],
                       "K_B_knee": rs.deceleration_max_point(C)})
        curves.append(Curve(K_B, alpha, family_label(fig, C), group=k))
        curves.append(Curve(K_B, light, "light body (Eqs. 84-85)" if k == 0 else None,
                            style=DOTTED, group=k))
    # the boundary is drawn through the knees too (where it meets each envelope), which the
    # K_B grid does not hit exactly
    knees = rs.deceleration_max_point(np.asarray(fig.family, dtype=float))
    K_line = np.union1d(K_B[K_B > 1.0], knees[(knees >= K_B.min()) & (knees <= K_B.max())])
    curves.append(Curve(K_line, rs.boundary_deceleration(K_line), "boundary α = 1/(K_B − 1)",
                        style=DASHDOT, guide=True))
    return long_table(19, tuple(blocks[0]), blocks, curves)


# --------------------------------------------------------------------------- Figs. 20, 21
def _light_body_altitude(fig, const, column, closed_form):
    """Figs. 20-21: a light-body distribution against altitude, one dotted curve per K_B."""
    eta = grid(fig.grid["eta"])
    blocks, curves = [], []
    for k, K_B in enumerate(fig.family):
        ratio = closed_form(eta, K_B)
        blocks.append({"K_B": K_B, "eta": eta, column: ratio, "pi": K_B * np.exp(-eta),
                       "h_ft": eta * const["lambda_ft"]})
        curves.append(Curve(ratio, eta, family_label(fig, K_B), style=DOTTED, group=k))
    return long_table(fig.number, tuple(blocks[0]), blocks, curves)


@figure(20, schema=LIGHT, columns={
    "K_B": _K_B, "eta": _ETA,
    "u_over_sqrt2C": ("1", "u/sqrt(2C) of the light body against altitude, Eq. (81)"),
    **LIGHT_ALTITUDE_TAIL})
def light_velocity_altitude(fig, const):
    """Fig. 20: u/sqrt(2C) of the light body against altitude, Eq. (81)."""
    return _light_body_altitude(fig, const, "u_over_sqrt2C", rs.light_velocity_ratio_altitude)


@figure(21, schema=LIGHT, columns={
    "K_B": _K_B, "eta": _ETA,
    "alpha_over_C": ("1", "alpha/C of the light body against altitude, Eq. (83) (alpha per E19)"),
    **LIGHT_ALTITUDE_TAIL})
def light_deceleration_altitude(fig, const):
    """Fig. 21: alpha/C of the light body against altitude, Eq. (83)."""
    return _light_body_altitude(fig, const, "alpha_over_C", rs.light_deceleration_ratio_altitude)
