"""Figs. 22-31: skipping paths (Sec. 5.4 of the report).

Eqs. (87)-(88) with the kinematics (45-1)-(45-2), constant K_L, K_D, E, gravity neglected.
Figs. 22-24: the geometry of the path, Eqs. (91), (93)-(95).  Figs. 25-31: the accelerations
divided by u1^2 (corrected Eqs. 98-100, ERRATA), which then depend on gamma1 and E alone.  The
science is in :mod:`glidecli.solver.skip`; ``verify*`` and ``overlay*`` integrate the simplified
model and the full Eqs. (45) numerically.
"""
from __future__ import annotations

import numpy as np

from ..model import DASHED, Check, Curve, FigureDef, family_label, grid, long_table
from ..solver import skip as sk
from ..spec import Grid, Number, NumberList, Schema

DEG = np.pi / 180.0
FT_PER_MILE = 5280.0


# --------------------------------------------------------------------------- Figs. 22-23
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


PATH_COLUMNS = ("gamma_deg", "xi", "eta", "xi_exact", "h_ft", "X_mi", "X_exact_mi")


def fig22(fig, const):
    p, ratio = fig.params, grid(fig.grid["gamma_over_gamma1"])
    blocks, curves = [], []
    for k, g1 in enumerate(fig.family):
        block = {"gamma1_deg": g1, **_path_block(g1, p["K_L"], p["eta1"], ratio, const)}
        blocks.append(block)
        curves.append(Curve(block["xi"], block["eta"], family_label(fig, g1), group=k))
    return long_table(22, ("gamma1_deg",) + PATH_COLUMNS, blocks, curves)


def fig23(fig, const):
    p, ratio = fig.params, grid(fig.grid["gamma_over_gamma1"])
    blocks, curves = [], []
    for k, K_L in enumerate(fig.family):
        block = {"K_L": K_L, **_path_block(p["gamma1_deg"], K_L, p["eta1"], ratio, const)}
        blocks.append(block)
        curves.append(Curve(block["xi"], block["eta"], family_label(fig, K_L), group=k))
    return long_table(23, ("K_L",) + PATH_COLUMNS, blocks, curves)


# --------------------------------------------------------------------------- Fig. 24
def curve_end_fig24(spec_grid, K_L, eta1):
    """Where the Fig. 24 curve of ``K_L`` ends (deg): the grid's stop, or the entrance angle at
    which the path grazes the ground (K_L = 1 + C) if that comes first."""
    graze = float(sk.grazing_entrance_angle(K_L, eta1)) / DEG
    if np.isnan(graze) or abs(graze) >= abs(spec_grid.stop):
        return spec_grid.stop
    return graze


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
                 "xi_total_eq94": sk.total_range_eq94(g1, K_L, eta1), "xi_total_exact": xi_exact,
                 "eta_low": sk.lowest_altitude(g1, K_L, eta1), "phi": sk.phi_parameter(g1, K_L, eta1),
                 "X_total_mi": xi * lam / FT_PER_MILE, "X_total_exact_mi": xi_exact * lam / FT_PER_MILE}
        blocks.append(block)
        curves.append(Curve(-g1_deg, xi, family_label(fig, K_L), group=k))
    return long_table(24, tuple(blocks[0]), blocks, curves, notes)


# --------------------------------------------------------------------------- Figs. 25-31
def _max_values(g1, E, s):
    """(gamma*, alpha_n,max/u1^2) for the report's normalisation (s dropped) and exactly."""
    return (sk.max_acceleration_inclination(g1, E), sk.max_normal_acceleration(g1, E),
            sk.max_acceleration_inclination(g1, E, s), sk.max_normal_acceleration(g1, E, s))


_KIND = {"n": lambda a, E: a, "t": sk.tangential_from_normal, "": sk.total_from_normal}


def _acceleration_figure(number, quantity, fig, const):
    """Figs. 25-31 against gamma1 for each E.  ``quantity``: 'gamma_star', or (kind, where)
    with kind 'n', 't', '' (normal, tangential, total) and where 'max' or 'low'."""
    p = fig.params
    s = float(sk.entry_lift(p["K_L"], p["eta1"]))
    u1sq = float(sk.nondimensional_speed(fig.validation["V1_ft_s"], const["lambda_ft"],
                                         const["g_ft_s2"])) ** 2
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
            value, exact = _KIND[kind](an, E), _KIND[kind](an_exact, E)
            block = {name: value, f"{name}_exact": exact,
                     name.replace("_over_u1sq", "_g"): exact * u1sq}
            if where == "max":
                block["gamma_star_deg"] = gs / DEG
        blocks.append({"E": E, "gamma1_deg": g1_deg, **block})
        curves.append(Curve(-g1_deg, -block[name] if quantity == "gamma_star" else block[name],
                            family_label(fig, E), group=k))
    return long_table(number, tuple(blocks[0]), blocks, curves)


def fig25(fig, const):
    return _acceleration_figure(25, "gamma_star", fig, const)


def fig26(fig, const):
    return _acceleration_figure(26, ("n", "max"), fig, const)


def fig27(fig, const):
    return _acceleration_figure(27, ("t", "max"), fig, const)


def fig28(fig, const):
    return _acceleration_figure(28, ("", "max"), fig, const)


def fig29(fig, const):
    return _acceleration_figure(29, ("n", "low"), fig, const)


def fig30(fig, const):
    return _acceleration_figure(30, ("t", "low"), fig, const)


def fig31(fig, const):
    return _acceleration_figure(31, ("", "low"), fig, const)


# --------------------------------------------------------------------------- integrations
def integrate_skip(u1, gamma1, K_L, K_D, eta1, gravity, dense=False, rtol=1e-12):
    """Integrate a skipping path in time from (xi, eta, u, gamma) = (0, eta1, u1, gamma1).

    gravity=False: Eqs. (87)-(88) with (45-1)-(45-2) (the model of Sec. 5.4);
    gravity=True: the full Eqs. (45).  Stops at the exit (eta back to eta1, climbing), at an
    apex below eta1 (gamma back to 0 from above: the vehicle does not leave the atmosphere, the
    skip has failed) or on the ground (eta = 0).  Returns a dict: ``exit`` (state or None),
    ``low`` (state at the first gamma = 0 crossing upwards, or None), ``peak`` (state at the
    largest aerodynamic load K_L sigma u^2), ``apex`` and ``ground`` (bool), ``sol``.
    """
    from scipy.integrate import solve_ivp

    from ..solver.motion import exponential_rhs

    w = 1.0 if gravity else 0.0

    def rhs(t, y):
        return exponential_rhs(t, y, K_L, K_D, w)

    def low(t, y):
        return y[3]
    low.direction = 1

    def load_rate(t, y):          # d ln(sigma u^2) / dt
        xi, eta, u, g = y
        return -u * np.sin(g) + 2.0 * (-K_D * u * u * np.exp(-eta) - w * np.sin(g)) / u
    load_rate.direction = -1

    def leave(t, y):
        return y[1] - eta1
    leave.direction, leave.terminal = 1, True

    def ground(t, y):
        return y[1]
    ground.direction, ground.terminal = -1, True

    def apex(t, y):
        return y[3]
    apex.direction, apex.terminal = -1, True

    # time scale: the descent in near vacuum plus the turn at the lowest point's speed
    t_end = 50.0 * (eta1 / (u1 * max(abs(np.sin(gamma1)), 1e-3)) + 10.0 / u1) / min(
        1.0, np.exp(2.0 * gamma1 * K_D / K_L))
    sol = solve_ivp(rhs, (0.0, t_end), [0.0, eta1, u1, gamma1], method="DOP853", rtol=rtol,
                    atol=1e-14, events=(low, load_rate, leave, ground, apex), dense_output=dense)
    ev = sol.y_events
    peaks = ev[1]
    peak = None
    if len(peaks):
        loads = np.exp(-peaks[:, 1]) * peaks[:, 2] ** 2
        peak = peaks[int(np.argmax(loads))]
    return {"exit": ev[2][0] if len(ev[2]) else None, "low": ev[0][0] if len(ev[0]) else None,
            "peak": peak, "ground": bool(len(ev[3])), "apex": bool(len(ev[4])), "sol": sol}


def _validation_state(fig, const, K_L, E):
    u1 = float(sk.nondimensional_speed(fig.validation["V1_ft_s"], const["lambda_ft"],
                                       const["g_ft_s2"]))
    return u1, K_L / E


def _rel(a, b):
    return float(abs(a / b - 1.0))


# --------------------------------------------------------------------------- verify 22-23
def _verify_path(number, fig, const, label, gamma1_deg, K_L):
    eta1, E = fig.params["eta1"], fig.validation["E"]
    g1 = gamma1_deg * DEG
    model = integrate_skip(1.0, g1, K_L, K_L / E, eta1, gravity=False, dense=True)
    sol = model["sol"]
    t = np.linspace(0.0, sol.t[-1], 4001)
    xi_n, eta_n, _, g_n = sol.sol(t)
    g_n = np.clip(g_n, g1, -g1)
    xi2 = float(sk.total_range_exact(g1, K_L, eta1))
    d_eta = float(np.max(np.abs(sk.altitude(g_n, g1, K_L, eta1) / eta_n - 1)))
    d_xi93 = float(np.max(np.abs(sk.range_exact(g_n, g1, K_L, eta1) - xi_n))) / xi2
    d_xi94 = float(np.max(np.abs(sk.range_report(g_n, g1, K_L, eta1) - xi_n))) / xi2
    ex = model["exit"]
    d_exit = _rel(-ex[3], g1)

    u1, K_D = _validation_state(fig, const, K_L, E)
    full = integrate_skip(u1, g1, K_L, K_D, eta1, gravity=True)
    where = (f"full Eqs. (45) from the same entry state, V1 = {fig.validation['V1_ft_s']:g} ft/s "
             f"(u1 = {u1:.4g}), E = {E:g}")
    fex, flow = full["exit"], full["low"]
    eta_low = float(sk.lowest_altitude(g1, K_L, eta1))
    v_low = _rel(flow[1], eta_low) if flow is not None else None
    v_exit = _rel(-fex[3], g1) if fex is not None else None
    v93 = _rel(fex[0], xi2) if fex is not None else None
    v94 = _rel(fex[0], float(sk.total_range_eq94(g1, K_L, eta1))) if fex is not None else None
    lost = "" if fex is not None else ("; the full path does not leave the atmosphere (apex "
                                       "below eta1)")
    return [
        Check(number, label, "eta(gamma), Eq. (91)", d_eta, v_low,
              note=f"verification along the integrated path; validation: lowest altitude, {where}{lost}"),
        Check(number, label, "xi(gamma), exact Eq. (93)", d_xi93, v93, measure="max |dev| / xi2",
              note=f"validation: total range at the exit (eta = eta1), {where}{lost}"),
        Check(number, label, "xi(gamma), Eq. (94) (plotted)", None, v94, measure="rel. dev. of xi2",
              note=f"Eq. (94) expands Eq. (93) in phi = {float(sk.phi_parameter(g1, K_L, eta1)):.3g}: "
                   f"it differs from the integrated model by {d_xi94:.3g} of xi2 (not a bug); "
                   f"validation: {where}{lost}"),
        Check(number, label, "exit angle gamma2 = -gamma1", d_exit, v_exit,
              note=f"exit where eta returns to eta1; validation: {where}{lost}"),
    ]


def verify22(fig, const):
    return [c for g1 in fig.family
            for c in _verify_path(22, fig, const, family_label(fig, g1), g1, fig.params["K_L"])]


def verify23(fig, const):
    return [c for K_L in fig.family
            for c in _verify_path(23, fig, const, family_label(fig, K_L), fig.params["gamma1_deg"], K_L)]


def _overlay_path(fig, const, cases):
    curves = []
    for k, (g1_deg, K_L) in enumerate(cases):
        u1, K_D = _validation_state(fig, const, K_L, fig.validation["E"])
        run = integrate_skip(u1, g1_deg * DEG, K_L, K_D, fig.params["eta1"], gravity=True,
                             dense=True, rtol=1e-10)
        t = np.linspace(0.0, run["sol"].t[-1], 600)
        xi, eta = run["sol"].sol(t)[:2]
        curves.append(Curve(xi, eta, "full Eqs. (45)" if k == 0 else None, style=DASHED,
                            group=k, width=0.8))
    return curves


def overlay22(fig, const):
    return _overlay_path(fig, const, [(g1, fig.params["K_L"]) for g1 in fig.family])


def overlay23(fig, const):
    return _overlay_path(fig, const, [(fig.params["gamma1_deg"], K) for K in fig.family])


# --------------------------------------------------------------------------- verify 24
def verify24(fig, const):
    eta1, E = fig.params["eta1"], fig.validation["E"]
    checks = []
    for K_L in fig.family:
        end = curve_end_fig24(fig.grid["gamma1_deg"], K_L, eta1)
        sample = [g for g in fig.validation["gamma1_deg"] if abs(g) <= abs(end)]
        u1, K_D = _validation_state(fig, const, K_L, E)
        d93, d95, v93, v95, lost = [], [], [], [], []
        for g1_deg in sample:
            g1 = g1_deg * DEG
            xi_m = integrate_skip(1.0, g1, K_L, K_L / E, eta1, gravity=False)["exit"][0]
            x93, x95 = float(sk.total_range_exact(g1, K_L, eta1)), float(sk.total_range_report(g1, K_L, eta1))
            d93.append(_rel(x93, xi_m))
            d95.append(_rel(x95, xi_m))
            fex = integrate_skip(u1, g1, K_L, K_D, eta1, gravity=True)["exit"]
            if fex is None:
                lost.append(g1_deg)
                continue
            v93.append(_rel(x93, fex[0]))
            v95.append(_rel(x95, fex[0]))
        where = (f"{len(sample)} entrance angles {sample} deg; validation: full Eqs. (45), "
                 f"V1 = {fig.validation['V1_ft_s']:g} ft/s, E = {E:g}")
        if lost:
            where += f"; no exit from the atmosphere at {lost} deg"
        label = family_label(fig, K_L)
        checks.append(Check(24, label, "xi_total_exact, Eq. (93)", max(d93),
                            max(v93) if v93 else None, note=where))
        checks.append(Check(24, label, "xi_total, Eq. (95) (plotted)", None,
                            max(v95) if v95 else None,
                            note=f"Eq. (95) differs from the integrated model by up to {max(d95):.3g} "
                                 f"(its phi expansion, not a bug); {where}"))
    return checks


def overlay24(fig, const):
    eta1, E, n = fig.params["eta1"], fig.validation["E"], fig.validation["overlay_n"]
    curves = []
    for k, K_L in enumerate(fig.family):
        end = curve_end_fig24(fig.grid["gamma1_deg"], K_L, eta1)
        g1_deg = np.linspace(fig.grid["gamma1_deg"].start, end, n)
        u1, K_D = _validation_state(fig, const, K_L, E)
        xi = []
        for g in g1_deg:
            fex = integrate_skip(u1, g * DEG, K_L, K_D, eta1, gravity=True, rtol=1e-9)["exit"]
            xi.append(np.nan if fex is None else fex[0])
        curves.append(Curve(-g1_deg, np.array(xi), "full Eqs. (45)" if k == 0 else None,
                            style=DASHED, group=k, width=0.8))
    return curves


# --------------------------------------------------------------------------- verify 25-31
def _measured(run, K_L, K_D, gamma1, kind):
    """What a figure plots, measured on an integrated path (aerodynamic loads, Eq. 97, per u1^2)."""
    u1 = run["sol"].y[2, 0]
    if kind == "gamma_star":
        return None if run["peak"] is None else run["peak"][3]
    state = run["low"] if kind[1] == "low" else run["peak"]
    if state is None:
        return None
    factor = {"n": K_L, "t": K_D, "": np.hypot(K_L, K_D)}[kind[0]]
    return factor * np.exp(-state[1]) * state[2] ** 2 / u1**2


_QUANTITY = {25: "gamma_star", 26: ("n", "max"), 27: ("t", "max"), 28: ("", "max"),
             29: ("n", "low"), 30: ("t", "low"), 31: ("", "low")}


def _closed(number, g1, E, s):
    q = _QUANTITY[number]
    if q == "gamma_star":
        return float(sk.max_acceleration_inclination(g1, E, s))
    an = (sk.max_normal_acceleration(g1, E, s) if q[1] == "max"
          else sk.lowest_point_normal_acceleration(g1, E, s))
    return float(_KIND[q[0]](an, E))


def _verify_acceleration(number, fig, const):
    p, val = fig.params, fig.validation
    s = float(sk.entry_lift(p["K_L"], p["eta1"]))
    q = _QUANTITY[number]
    what = {25: "gamma*, Eq. (99)", 26: "alpha_n,max/u1^2", 27: "alpha_t,max/u1^2",
            28: "alpha_max/u1^2", 29: "alpha_n,low/u1^2, Eq. (100)", 30: "alpha_t,low/u1^2",
            31: "alpha_low/u1^2"}[number]
    far = val["eta1_far"]
    checks = []
    for E in fig.family:
        K_L = p["K_L"]
        K_D = K_L / E
        u1, _ = _validation_state(fig, const, K_L, E)
        d_rep, d_exact, v_rep, per = [], [], [], []
        for g1_deg in val["gamma1_deg"]:
            g1 = g1_deg * DEG
            # the report's normalisation is the limit sigma1 -> 0: an entry from far outside
            m_far = _measured(integrate_skip(1.0, g1, K_L, K_D, far, gravity=False), K_L, K_D, g1, q)
            m_exact = _measured(integrate_skip(1.0, g1, K_L, K_D, p["eta1"], gravity=False),
                                K_L, K_D, g1, q)
            d_rep.append(_rel(_closed(number, g1, E, 0.0), m_far))
            d_exact.append(_rel(_closed(number, g1, E, s), m_exact))
            m_full = _measured(integrate_skip(u1, g1, K_L, K_D, p["eta1"], gravity=True),
                               K_L, K_D, g1, q)
            if m_full is not None:
                v = _rel(_closed(number, g1, E, 0.0), m_full)
                v_rep.append(v)
                per.append(f"{g1_deg:g}: {v:.3g}")
        label = family_label(fig, E)
        where = (f"gamma1 = {list(val['gamma1_deg'])} deg, K_L = {K_L:g}; validation: full "
                 f"Eqs. (45) from eta1 = {p['eta1']:g}, V1 = {val['V1_ft_s']:g} ft/s "
                 f"(u1 = {u1:.4g}), aerodynamic loads (Eq. 97); by gamma1: {', '.join(per)}")
        checks.append(Check(number, label, f"{what} (plotted, K_L sigma1 dropped)", max(d_rep),
                            max(v_rep) if v_rep else None,
                            note=f"verification: Eqs. (87)-(88) integrated from eta1 = {far:g} "
                                 f"(sigma1 -> 0); {where}"))
        checks.append(Check(number, label, f"{what} (exact column, with K_L sigma1)", max(d_exact),
                            None, note=f"Eqs. (87)-(88) integrated from eta1 = {p['eta1']:g}"))
    return checks


def _overlay_acceleration(number, fig, const):
    p, val = fig.params, fig.validation
    g = fig.grid["gamma1_deg"]
    g1_deg = np.linspace(g.start, g.stop, val["overlay_n"])
    q = _QUANTITY[number]
    curves = []
    for k, E in enumerate(fig.family):
        K_L = p["K_L"]
        u1, K_D = _validation_state(fig, const, K_L, E)
        y = []
        for gd in g1_deg:
            run = integrate_skip(u1, gd * DEG, K_L, K_D, p["eta1"], gravity=True, rtol=1e-9)
            m = _measured(run, K_L, K_D, gd * DEG, q)
            y.append(np.nan if m is None else (-m / DEG if q == "gamma_star" else m))
        curves.append(Curve(-g1_deg, np.array(y), "full Eqs. (45)" if k == 0 else None,
                            style=DASHED, group=k, width=0.8))
    return curves


def _verify_for(n):
    return lambda fig, const: _verify_acceleration(n, fig, const)


def _overlay_for(n):
    return lambda fig, const: _overlay_acceleration(n, fig, const)


# --------------------------------------------------------------------------- schemas
def _check_entry(fig, gamma1_deg, K_L, eta1, *path):
    """Ground clearance K_L > 1 + C (Sec. 5.4, ERRATA) and C < 1 (entry in the outer atmosphere)."""
    g1 = gamma1_deg * DEG
    if sk.ground_clearance_margin(g1, K_L, eta1) <= 0:
        fig.fail(f"the path with gamma1 = {gamma1_deg:g} deg, K_L = {K_L:g}, eta1 = {eta1:g} "
                 f"reaches the ground: it needs K_L > 1 + C = 1 + K_L sigma1 - cos gamma1 = "
                 f"{1 + float(sk.integration_constant(g1, K_L, eta1)):.6g}", *path)
    if sk.integration_constant(g1, K_L, eta1) >= 1:
        fig.fail(f"C = K_L sigma1 - cos gamma1 = {float(sk.integration_constant(g1, K_L, eta1)):.6g}"
                 " must be below 1: the entry must lie in the thin outer atmosphere "
                 "(K_L sigma1 < 1 + cos gamma1)", *path)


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
                 "until stop or until its path would reach the ground", "grid", "gamma1_deg", "start")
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
POSITIVE = Number(gt=0)
PATH_GRID = {"gamma_over_gamma1": Grid(Number(ge=-1, le=1))}
PATH_VALIDATION = {"V1_ft_s": POSITIVE, "E": POSITIVE}
ACC_SCHEMA = dict(family=("E", NumberList(POSITIVE)),
                  grid={"gamma1_deg": Grid(ANGLE, magnitude_log=True)},
                  params={"eta1": ETA1, "K_L": POSITIVE},
                  validation={"V1_ft_s": POSITIVE, "gamma1_deg": NumberList(ANGLE),
                              "eta1_far": Number(gt=0, le=200),
                              "overlay_n": Number(ge=2, le=400, integer=True)},
                  check=_check_acceleration)
FIGURES = {
    22: FigureDef(Schema(family=("gamma1_deg", NumberList(ANGLE)), grid=PATH_GRID,
                         params={"eta1": ETA1, "K_L": POSITIVE}, validation=PATH_VALIDATION,
                         check=_check_fig22), fig22, verify22, overlay22),
    23: FigureDef(Schema(family=("K_L", NumberList(POSITIVE)), grid=PATH_GRID,
                         params={"eta1": ETA1, "gamma1_deg": ANGLE}, validation=PATH_VALIDATION,
                         check=_check_fig23), fig23, verify23, overlay23),
    24: FigureDef(Schema(family=("K_L", NumberList(POSITIVE)),
                         grid={"gamma1_deg": Grid(ANGLE, magnitude_log=True)},
                         params={"eta1": ETA1},
                         validation={**PATH_VALIDATION, "gamma1_deg": NumberList(ANGLE),
                                     "overlay_n": Number(ge=2, le=400, integer=True)},
                         check=_check_fig24), fig24, verify24, overlay24),
    **{n: FigureDef(Schema(**ACC_SCHEMA), globals()[f"fig{n}"], _verify_for(n), _overlay_for(n))
       for n in range(25, 32) if n != 28},
    28: FigureDef(Schema(**{**ACC_SCHEMA, "validation": {
        **ACC_SCHEMA["validation"], "entry_speeds_ft_s": NumberList(POSITIVE)}}),
        fig28, _verify_for(28), _overlay_for(28)),
}
