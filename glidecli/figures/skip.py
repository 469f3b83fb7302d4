"""Figs. 22-31: skipping paths (Sec. 5.4 of the report).

Eqs. (87)-(88) with the kinematics (45-1)-(45-2), constant K_L, K_D, E, gravity neglected.
Figs. 22-24: the geometry of the path, Eqs. (91), (93)-(95).  Figs. 25-31: the accelerations
divided by u1^2 (Eqs. 98-100 corrected per E25), which then depend on gamma1 and E alone.  The
science is in :mod:`glidecli.solver.skip`; the checks against numerical integrations are in
:mod:`glidecli.checks.skip`.
"""
from __future__ import annotations

import numpy as np

from ..model import Curve, family_label, grid, long_table
from ..solver import skip as sk
from ..spec import POSITIVE, Grid, Number, NumberList, Schema
from ..units import DEG, FT_PER_MILE, reference_speed_sec5
from . import figure


# --------------------------------------------------------------------------- schemas
def _check_entry(fig, gamma1_deg, K_L, eta1, *path):
    """Ground clearance K_L > 1 + C (Sec. 5.4, E21) and C < 1 (entry in the outer atmosphere)."""
    g1 = gamma1_deg * DEG
    if sk.ground_clearance_margin(g1, K_L, eta1) <= 0:
        fig.fail(f"the path with gamma1 = {gamma1_deg:g} deg, K_L = {K_L:g}, eta1 = {eta1:g} "
                 f"reaches the ground: it needs K_L > 1 + C = 1 + K_L sigma1 - cos gamma1 = "
                 f"{1 + float(sk.integration_constant(g1, K_L, eta1)):.6g}", *path)
    C = float(sk.integration_constant(g1, K_L, eta1))
    if C >= 1:
        fig.fail(f"C = K_L sigma1 - cos gamma1 = {C:.6g} must be below 1: the entry must lie "
                 "in the thin outer atmosphere (K_L sigma1 < 1 + cos gamma1)", *path)


def _check_fig22(fig):
    for g1 in fig.family:
        _check_entry(fig, g1, fig.params["K_L"], fig.params["eta1"], "family", "gamma1_deg")


def _check_fig23(fig):
    for K_L in fig.family:
        _check_entry(fig, fig.params["gamma1_deg"], K_L, fig.params["eta1"], "family", "K_L")


def _check_fig24(fig):
    g = fig.grid["gamma1_deg"]
    if abs(g.start) >= abs(g.stop):
        fig.fail("start must be the shallower end (|start| < |stop|): a curve runs from start "
                 "until stop or until its path would reach the ground", "grid", "gamma1_deg",
                 "start")
    for K_L in fig.family:
        _check_entry(fig, g.start, K_L, fig.params["eta1"], "family", "K_L")
        end = curve_end_fig24(g, K_L, fig.params["eta1"])
        _check_entry(fig, end * (1 - 1e-12), K_L, fig.params["eta1"], "family", "K_L")


def _check_acceleration(fig):
    g = fig.grid["gamma1_deg"]
    p = fig.params
    for g1 in (g.start, g.stop, *fig.validation["gamma1_deg"]):
        _check_entry(fig, g1, p["K_L"], p["eta1"], "params", "K_L")
    if fig.validation["eta1_far"] < p["eta1"] + 20:
        fig.fail("must be at least params.eta1 + 20 (K_L sigma1 negligible there)",
                 "validation", "eta1_far")


ANGLE = Number(gt=-90, lt=0, what="an entrance angle (deg)")
ETA1 = Number(gt=0, le=100)
OVERLAY_N = Number(ge=2, le=400, integer=True)
PATH_GRID = {"gamma_over_gamma1": Grid(Number(ge=-1, le=1))}
PATH_VALIDATION = {"V1_ft_s": POSITIVE, "E": POSITIVE}


def _acceleration_schema(**extra_validation):
    """The schema of Figs. 25-31 (Fig. 28 adds the entry speeds of its 20-30 g claim)."""
    return Schema(family=("E", NumberList(POSITIVE)),
                  grid={"gamma1_deg": Grid(ANGLE, magnitude_log=True)},
                  params={"eta1": ETA1, "K_L": POSITIVE},
                  validation={"V1_ft_s": POSITIVE, "gamma1_deg": NumberList(ANGLE),
                              "eta1_far": Number(gt=0, le=200), "overlay_n": OVERLAY_N,
                              **extra_validation},
                  check=_check_acceleration)


# --------------------------------------------------------------------------- Figs. 22-23
PATH_COLUMNS = {
    "gamma_deg": ("deg", "gamma, path inclination, running from gamma1 to -gamma1"),
    "xi": ("1", "xi = X/lambda, nondimensional range from the entry, Eq. (94) (plotted)"),
    "eta": ("1", "eta = h/lambda, nondimensional altitude, Eq. (91)"),
    "xi_exact": ("1", "xi = X/lambda from the exact Eq. (93)"),
    "h_ft": ("ft", "h = eta lambda, altitude, Eq. (91)"),
    "X_mi": ("mi", "X = xi lambda, range from the entry by Eq. (94), statute miles"),
    "X_exact_mi": ("mi", "X = xi lambda, range from the entry by the exact Eq. (93), "
                         "statute miles"),
}


def _path_block(gamma1_deg, K_L, eta1, ratio, const):
    """One skipping path from gamma1 to -gamma1: Eq. (91) altitude, Eq. (94) and Eq. (93) range."""
    g1 = gamma1_deg * DEG
    gamma_deg = gamma1_deg * ratio
    g = gamma_deg * DEG
    xi, xi_exact = sk.range_report(g, g1, K_L, eta1), sk.range_exact(g, g1, K_L, eta1)
    eta = sk.altitude(g, g1, K_L, eta1)
    lam = const["lambda_ft"]
    return {"gamma_deg": gamma_deg, "xi": xi, "eta": eta, "xi_exact": xi_exact,
            "h_ft": eta * lam, "X_mi": xi * lam / FT_PER_MILE,
            "X_exact_mi": xi_exact * lam / FT_PER_MILE}


@figure(22, schema=Schema(family=("gamma1_deg", NumberList(ANGLE)), grid=PATH_GRID,
                          params={"eta1": ETA1, "K_L": POSITIVE}, validation=PATH_VALIDATION,
                          check=_check_fig22),
        columns={"gamma1_deg": ("deg", "gamma1, entrance angle of the path (the family)"),
                 **PATH_COLUMNS})
def fig22(fig, const):
    p, ratio = fig.params, grid(fig.grid["gamma_over_gamma1"])
    blocks, curves = [], []
    for k, g1 in enumerate(fig.family):
        block = {"gamma1_deg": g1, **_path_block(g1, p["K_L"], p["eta1"], ratio, const)}
        blocks.append(block)
        curves.append(Curve(block["xi"], block["eta"], family_label(fig, g1), group=k))
    return long_table(22, ("gamma1_deg",) + tuple(PATH_COLUMNS), blocks, curves)


@figure(23, schema=Schema(family=("K_L", NumberList(POSITIVE)), grid=PATH_GRID,
                          params={"eta1": ETA1, "gamma1_deg": ANGLE}, validation=PATH_VALIDATION,
                          check=_check_fig23),
        columns={"K_L": ("1", "K_L, lift factor of Eq. (47) (the family)"), **PATH_COLUMNS})
def fig23(fig, const):
    p, ratio = fig.params, grid(fig.grid["gamma_over_gamma1"])
    blocks, curves = [], []
    for k, K_L in enumerate(fig.family):
        block = {"K_L": K_L, **_path_block(p["gamma1_deg"], K_L, p["eta1"], ratio, const)}
        blocks.append(block)
        curves.append(Curve(block["xi"], block["eta"], family_label(fig, K_L), group=k))
    return long_table(23, ("K_L",) + tuple(PATH_COLUMNS), blocks, curves)


# --------------------------------------------------------------------------- Fig. 24
def curve_end_fig24(spec_grid, K_L, eta1):
    """Where the Fig. 24 curve of ``K_L`` ends (deg): the grid's stop, or the entrance angle at
    which the path grazes the ground (K_L = 1 + C, E21) if that comes first."""
    graze = float(sk.grazing_entrance_angle(K_L, eta1)) / DEG
    if np.isnan(graze) or abs(graze) >= abs(spec_grid.stop):
        return spec_grid.stop
    return graze


@figure(24, schema=Schema(family=("K_L", NumberList(POSITIVE)),
                          grid={"gamma1_deg": Grid(ANGLE, magnitude_log=True)},
                          params={"eta1": ETA1},
                          validation={**PATH_VALIDATION, "gamma1_deg": NumberList(ANGLE),
                                      "overlay_n": OVERLAY_N},
                          check=_check_fig24),
        columns={
            "K_L": ("1", "K_L, lift factor of Eq. (47) (the family)"),
            "gamma1_deg": ("deg", "gamma1, entrance angle"),
            "xi_total": ("1", "xi2 = X2/lambda, total range of the skipping phase, Eq. (95) "
                              "(plotted)"),
            "xi_total_eq94": ("1", "xi2 = X2/lambda from Eq. (94) at the exit gamma = -gamma1"),
            "xi_total_exact": ("1", "xi2 = X2/lambda from the exact Eq. (93) at the exit"),
            "eta_low": ("1", "eta = h/lambda at the lowest point of the path (gamma = 0), "
                             "Eq. (91)"),
            "phi": ("1", "phi = K_L sigma1 / sin^2 gamma1, the small parameter of Eq. (94)"),
            "X_total_mi": ("mi", "X2 = xi2 lambda, total range by Eq. (95), statute miles"),
            "X_total_exact_mi": ("mi", "X2 = xi2 lambda, total range by the exact Eq. (93), "
                                       "statute miles"),
        })
def fig24(fig, const):
    eta1, lam = fig.params["eta1"], const["lambda_ft"]
    blocks, curves, notes = [], [], []
    for k, K_L in enumerate(fig.family):
        end = curve_end_fig24(fig.grid["gamma1_deg"], K_L, eta1)
        if end != fig.grid["gamma1_deg"].stop:
            notes.append(f"K_L = {K_L:g}: the curve ends at gamma1 = {end:.6g} deg, where the "
                         "path grazes the ground (K_L = 1 + C); steeper entries hit it")
        g1_deg = grid(fig.grid["gamma1_deg"], stop=end)
        g1 = g1_deg * DEG
        xi = sk.total_range_report(g1, K_L, eta1)
        xi_exact = sk.total_range_exact(g1, K_L, eta1)
        block = {"K_L": K_L, "gamma1_deg": g1_deg, "xi_total": xi,
                 "xi_total_eq94": sk.total_range_eq94(g1, K_L, eta1),
                 "xi_total_exact": xi_exact,
                 "eta_low": sk.lowest_altitude(g1, K_L, eta1),
                 "phi": sk.phi_parameter(g1, K_L, eta1),
                 "X_total_mi": xi * lam / FT_PER_MILE,
                 "X_total_exact_mi": xi_exact * lam / FT_PER_MILE}
        blocks.append(block)
        curves.append(Curve(-g1_deg, xi, family_label(fig, K_L), group=k))
    return long_table(24, tuple(blocks[0]), blocks, curves, notes)


# --------------------------------------------------------------------------- Figs. 25-31
# What each figure plots: 'gamma_star', or (kind, where) with kind 'n', 't', '' (normal,
# tangential, total) and where 'max' (at gamma*, Eqs. 98-99) or 'low' (at gamma = 0, Eq. 100).
QUANTITY = {25: "gamma_star", 26: ("n", "max"), 27: ("t", "max"), 28: ("", "max"),
            29: ("n", "low"), 30: ("t", "low"), 31: ("", "low")}
# alpha_n -> the plotted kind of acceleration (after Eq. 97, E24)
KIND = {"n": lambda a, E: a, "t": sk.tangential_from_normal, "": sk.total_from_normal}


def _max_values(g1, E, s):
    """(gamma*, alpha_n,max/u1^2) for the report's normalisation (s dropped) and exactly."""
    return (sk.max_acceleration_inclination(g1, E), sk.max_normal_acceleration(g1, E),
            sk.max_acceleration_inclination(g1, E, s), sk.max_normal_acceleration(g1, E, s))


def _acceleration_figure(number, fig, const):
    """Figs. 25-31 against gamma1 for each E (the quantity is :data:`QUANTITY` [number])."""
    quantity = QUANTITY[number]
    p = fig.params
    s = float(sk.entry_lift(p["K_L"], p["eta1"]))
    u1sq = float(fig.validation["V1_ft_s"] / reference_speed_sec5(const)) ** 2
    g1_deg = grid(fig.grid["gamma1_deg"])
    g1 = g1_deg * DEG
    blocks, curves = [], []
    for k, E in enumerate(fig.family):
        gs, an_max, gs_exact, an_max_exact = _max_values(g1, E, s)
        if quantity == "gamma_star":
            name = "gamma_star_deg"
            block = {name: gs / DEG, "gamma_star_exact_deg": gs_exact / DEG,
                     "alpha_n_max_over_u1sq": an_max}
        else:
            kind, where = quantity
            name = f"alpha{'_' + kind if kind else ''}_{where}_over_u1sq"
            if where == "max":
                an, an_exact = an_max, an_max_exact
            else:
                an = sk.lowest_point_normal_acceleration(g1, E)
                an_exact = sk.lowest_point_normal_acceleration(g1, E, s)
            value, exact = KIND[kind](an, E), KIND[kind](an_exact, E)
            block = {name: value, f"{name}_exact": exact,
                     name.replace("_over_u1sq", "_g"): exact * u1sq}
            if where == "max":
                block["gamma_star_deg"] = gs / DEG
        blocks.append({"E": E, "gamma1_deg": g1_deg, **block})
        curves.append(Curve(-g1_deg, -block[name] if quantity == "gamma_star" else block[name],
                            family_label(fig, E), group=k))
    return long_table(number, tuple(blocks[0]), blocks, curves)


ACC_FAMILY = {"E": ("1", "E = K_L/K_D, lift-to-drag ratio (the family)"),
              "gamma1_deg": ("deg", "gamma1, entrance angle")}
_GAMMA_STAR = ("gamma*, inclination of the maximum acceleration, root of Eq. (99) with "
               "K_L sigma1 dropped")
GAMMA_STAR = {"gamma_star_deg": ("deg", _GAMMA_STAR)}


def _acceleration_columns(name, symbol, meaning, equation):
    """The columns of Figs. 26-31: ``symbol`` over u1^2 as plotted (K_L sigma1 dropped, as in
    the report), exactly (K_L sigma1 kept), and in g at the spec's entry speed V1."""
    return {f"{name}_over_u1sq": ("1", f"{symbol}/u1^2, {meaning} over u1^2, {equation}; "
                                       "K_L sigma1 dropped (plotted)"),
            f"{name}_over_u1sq_exact": ("1", f"{symbol}/u1^2 as plotted but keeping K_L sigma1"),
            f"{name}_g": ("g", f"{symbol} in g at the entry speed validation.V1_ft_s "
                               "(u1 = V1/sqrt(lambda g)), keeping K_L sigma1")}


_AT_MAX = "Eq. (98) at gamma* of Eq. (99)"


@figure(25, schema=_acceleration_schema(),
        columns={**ACC_FAMILY,
                 "gamma_star_deg": ("deg", f"{_GAMMA_STAR} (plotted)"),
                 "gamma_star_exact_deg": ("deg", "gamma*, root of Eq. (99) keeping K_L sigma1"),
                 "alpha_n_max_over_u1sq": ("1", "alpha_n,max/u1^2, maximum normal acceleration "
                                                f"over u1^2, {_AT_MAX}; K_L sigma1 dropped")})
def fig25(fig, const):
    return _acceleration_figure(25, fig, const)


@figure(26, schema=_acceleration_schema(),
        columns={**ACC_FAMILY, **_acceleration_columns(
            "alpha_n_max", "alpha_n,max", "maximum normal acceleration", _AT_MAX), **GAMMA_STAR})
def fig26(fig, const):
    return _acceleration_figure(26, fig, const)


@figure(27, schema=_acceleration_schema(),
        columns={**ACC_FAMILY, **_acceleration_columns(
            "alpha_t_max", "alpha_t,max", "maximum tangential deceleration",
            "alpha_n,max/E (after Eq. 97)"), **GAMMA_STAR})
def fig27(fig, const):
    return _acceleration_figure(27, fig, const)


@figure(28, schema=_acceleration_schema(entry_speeds_ft_s=NumberList(POSITIVE)),
        columns={**ACC_FAMILY, **_acceleration_columns(
            "alpha_max", "alpha_max", "maximum total acceleration",
            "alpha_n,max sqrt(1 + E^2)/E (after Eq. 97)"), **GAMMA_STAR})
def fig28(fig, const):
    return _acceleration_figure(28, fig, const)


@figure(29, schema=_acceleration_schema(),
        columns={**ACC_FAMILY, **_acceleration_columns(
            "alpha_n_low", "alpha_n,low", "normal acceleration at the lowest point (gamma = 0)",
            "Eq. (100)")})
def fig29(fig, const):
    return _acceleration_figure(29, fig, const)


@figure(30, schema=_acceleration_schema(),
        columns={**ACC_FAMILY, **_acceleration_columns(
            "alpha_t_low", "alpha_t,low", "tangential deceleration at the lowest point",
            "alpha_n,low/E (after Eq. 97)")})
def fig30(fig, const):
    return _acceleration_figure(30, fig, const)


@figure(31, schema=_acceleration_schema(),
        columns={**ACC_FAMILY, **_acceleration_columns(
            "alpha_low", "alpha_low", "total acceleration at the lowest point",
            "alpha_n,low sqrt(1 + E^2)/E (after Eq. 97)")})
def fig31(fig, const):
    return _acceleration_figure(31, fig, const)
