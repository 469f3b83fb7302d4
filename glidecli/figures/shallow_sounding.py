"""Figs. 7-11: exponential atmosphere, shallow paths (Sec. 5.1) and the sounding rocket (Sec. 5.2).

Figs. 7-9: the shallow quasi-steady path, Eqs. (48)-(52).  Figs. 10-11: the peak altitude of a
vertical climb from Eq. (61) corrected per E12, solved exactly.  The science is in
:mod:`glidecli.solver.shallow` and :mod:`glidecli.solver.sounding`; the numerical checks and
the ``--overlay`` curves in :mod:`glidecli.checks.shallow_sounding`.

Extra CSV columns after the contract's give physical units: V = u sqrt(lambda g) in ft/s and
h = eta lambda in ft.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from ..model import DOTTED, Curve, family_label, grid, long_table
from ..solver import shallow as sh
from ..solver import sounding as snd
from ..spec import POSITIVE, Grid, Number, NumberList, Schema
from ..units import DEG, reference_speed_sec5
from . import figure

DRAG = Number(ge=0, le=100)        # pi1 = 2 K_D sigma1 <= 200: exp(pi1) stays far from overflow
SPEED_GRID = {"u": Grid(POSITIVE)}
PEAK_CHECKS = {"n_points": Number(ge=2, le=1000, integer=True)}

SPEED = ("1", "u = V / sqrt(lambda g), nondimensional velocity (Sec. 5)")
V_FT_S = ("ft/s", "V = u sqrt(lambda g), the velocity")


# --------------------------------------------------------------------------- checks of the spec
def _check_increasing(fig, name):
    g = fig.grid[name]
    if g.stop <= g.start:
        fig.fail("stop must be above start", "grid", name, "stop")


def _check_fig07(fig):
    _check_increasing(fig, "u")
    stop = fig.grid["u"].stop
    for i, K_L in enumerate(fig.family):
        u0 = float(sh.shallow_speed_at_altitude(fig.params["eta_min"], K_L))
        if u0 >= stop:
            fig.fail(f"K_L = {K_L:g}: the shallow path is below eta_min over the whole grid "
                     f"(eta >= eta_min needs u >= {u0:.4g})", "family", "K_L", i)
        first = max(u0, fig.grid["u"].start)
        if fig.validation["u_start"] <= first:
            fig.fail(f"must be above the first speed of every curve ({first:.4g}"
                     f" for K_L = {K_L:g})", "validation", "u_start")


def validation_low(fig):
    """Figs. 8-9: the speed where the validation runs end, the grid start or the ground
    (Eq. 49 at eta = 0), whichever is higher."""
    ground = float(sh.shallow_speed_at_altitude(0.0, fig.validation["K_L"]))
    return max(fig.grid["u"].start, ground)


def _check_low_end(fig):
    """Figs. 8-9: the validation run starts above the grid start and above the ground."""
    _check_increasing(fig, "u")
    low = validation_low(fig)
    if fig.validation["u_start"] <= low:
        fig.fail(f"must be above {low:.4g} (the grid start and the ground speed 1/sqrt(K_L))",
                 "validation", "u_start")


def _check_fig10_11(fig):
    _check_increasing(fig, "u1")
    if fig.validation["n_points"] > fig.grid["u1"].n:
        fig.fail("cannot exceed the grid's n", "validation", "n_points")


# --------------------------------------------------------------------------- Fig. 7
def fig07_start(fig, K_L):
    """The first speed of the K_L curve of Fig. 7: the grid start, or the speed where the
    shallow path is at eta_min (the ground, Eq. 49 inverted) if that is higher; nudged up by
    rounding steps so that Eq. (49) gives eta >= eta_min there exactly."""
    eta_min = fig.params["eta_min"]
    u0 = max(fig.grid["u"].start, float(sh.shallow_speed_at_altitude(eta_min, K_L)))
    while sh.shallow_altitude(u0, K_L) < eta_min:
        u0 = float(np.nextafter(u0, np.inf))
    return u0


FIG07_COLUMNS = {
    "K_L": ("1", "K_L, the lift factor of Eq. (47): one curve each"),
    "u": SPEED,
    "eta": ("1", "eta = h / lambda, nondimensional altitude of the shallow path, Eq. (49)"),
    "V_ft_s": V_FT_S,
    "h_ft": ("ft", "h = eta lambda, the altitude"),
}


@figure(7, schema=Schema(family=("K_L", NumberList(POSITIVE)), grid=SPEED_GRID,
                         params={"eta_min": Number(ge=0)},
                         validation={"E": POSITIVE, "u_start": POSITIVE}, check=_check_fig07),
        columns=FIG07_COLUMNS)
def fig07(fig, const):
    """Eq. (49), eta(u) of the shallow path, one curve per K_L, only where eta >= eta_min."""
    g, VR = fig.grid["u"], reference_speed_sec5(const)
    blocks, curves = [], []
    for k, K_L in enumerate(fig.family):
        u = grid(dataclasses.replace(g, start=fig07_start(fig, K_L)))
        eta = sh.shallow_altitude(u, K_L)
        blocks.append({"K_L": K_L, "u": u, "eta": eta, "V_ft_s": u * VR,
                       "h_ft": eta * const["lambda_ft"]})
        curves.append(Curve(u, eta, family_label(fig, K_L), group=k))
    return long_table(7, tuple(FIG07_COLUMNS), blocks, curves)


# --------------------------------------------------------------------------- Fig. 8
FIG08_COLUMNS = {
    "E": ("1", "E = K_L / K_D, the lift-to-drag ratio: one curve each"),
    "u": SPEED,
    "gamma_deg": ("deg", "gamma, inclination of the shallow path, Eq. (50); negative: descending"),
    "V_ft_s": V_FT_S,
}


@figure(8, schema=Schema(family=("E", NumberList(POSITIVE)), grid={"u": Grid(Number(ge=0))},
                         validation={"K_L": POSITIVE, "u_start": POSITIVE}, check=_check_low_end),
        columns=FIG08_COLUMNS)
def fig08(fig, const):
    """Eq. (50), gamma(u) of the shallow path in degrees, one curve per E."""
    u, VR = grid(fig.grid["u"]), reference_speed_sec5(const)
    blocks, curves = [], []
    for k, E in enumerate(fig.family):
        gamma_deg = sh.shallow_inclination(u, E) / DEG
        blocks.append({"E": E, "u": u, "gamma_deg": gamma_deg, "V_ft_s": u * VR})
        curves.append(Curve(u, gamma_deg, family_label(fig, E), group=k))
    return long_table(8, tuple(FIG08_COLUMNS), blocks, curves)


# --------------------------------------------------------------------------- Fig. 9
FIG09_COLUMNS = {
    "u": SPEED,
    "alpha": ("1", "alpha(u) = -(2 ln u + u^2/2): xi / E = alpha(u) + const, Eq. (51)"),
    "beta": ("1", "beta(u) = 2/u - u: tau / E = beta(u) + const, Eq. (52)"),
    "V_ft_s": V_FT_S,
}


@figure(9, schema=Schema(grid=SPEED_GRID,
                         validation={"K_L": POSITIVE, "E": POSITIVE, "u_start": POSITIVE},
                         check=_check_low_end),
        columns=FIG09_COLUMNS)
def fig09(fig, const):
    """Eqs. (51)-(52), the range and time functions alpha(u) and beta(u)."""
    u = grid(fig.grid["u"])
    alpha, beta = sh.alpha_function(u), sh.beta_function(u)
    curves = [Curve(u, alpha, "α(u), Eq. (51)", group=0),
              Curve(u, beta, "β(u), Eq. (52)", group=1)]
    block = {"u": u, "alpha": alpha, "beta": beta, "V_ft_s": u * reference_speed_sec5(const)}
    return long_table(9, tuple(FIG09_COLUMNS), [block], curves)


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


def _peak_block(u1, K_D, eta1, const):
    """The columns of Figs. 10-11 after the family column, from the corrected Eq. (61)."""
    peak, lam = snd.peak_solution(u1, K_D, eta1), const["lambda_ft"]
    return {"u1": u1, "eta2": peak["eta2"], "V1_ft_s": u1 * reference_speed_sec5(const),
            "h1_ft": eta1 * lam, "h2_ft": peak["eta2"] * lam, "pi2": peak["pi2"],
            "eta2_vacuum": snd.vacuum_peak(u1, eta1),
            "climb_over_vacuum": peak["climb_over_vacuum"]}


@figure(10, schema=Schema(family=("K_D", NumberList(DRAG)), grid={"u1": Grid(Number(ge=0))},
                          params={"eta1": Number(ge=0)}, validation=PEAK_CHECKS,
                          check=_check_fig10_11),
        columns=FIG10_COLUMNS)
def fig10(fig, const):
    """Corrected Eq. (61): peak altitude against launch speed, one curve per K_D."""
    u1, eta1 = grid(fig.grid["u1"]), fig.params["eta1"]
    blocks, curves = [], []
    for k, K_D in enumerate(fig.family):
        block = _peak_block(u1, K_D, eta1, const)
        blocks.append({"K_D": K_D, **block})
        label = family_label(fig, K_D) + (" (vacuum)" if K_D == 0 else "")
        curves.append(Curve(u1, block["eta2"], label, group=k))
    return long_table(10, tuple(FIG10_COLUMNS), blocks, curves, notes=[PEAK_NOTE])


@figure(11, schema=Schema(family=("eta1", NumberList(Number(ge=0))),
                          grid={"u1": Grid(Number(ge=0))}, params={"K_D": DRAG},
                          validation=PEAK_CHECKS, check=_check_fig10_11),
        columns=FIG11_COLUMNS)
def fig11(fig, const):
    """Corrected Eq. (61): absolute peak altitude against launch speed, one curve per launch
    altitude eta1, with the vacuum peak dotted."""
    u1, K_D = grid(fig.grid["u1"]), fig.params["K_D"]
    blocks, curves = [], []
    for k, eta1 in enumerate(fig.family):
        block = _peak_block(u1, K_D, eta1, const)
        blocks.append({"eta1": eta1, **block})
        curves.append(Curve(u1, block["eta2"], family_label(fig, eta1), group=k))
        curves.append(Curve(u1, block["eta2_vacuum"],
                            "vacuum, η2 = η1 + u1²/2" if k == 0 else None, style=DOTTED,
                            group=k, width=0.9))
    return long_table(11, tuple(FIG11_COLUMNS), blocks, curves, notes=[PEAK_NOTE])
