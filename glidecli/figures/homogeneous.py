"""Figs. 1-6: homogeneous atmosphere (Sec. 4 of the report).

Figs. 1-4: zero-lift paths, Eqs. (34)-(35).  Figs. 5-6: level-flight deceleration with a
parabolic polar, Eqs. (41)-(44).  Each ``figNN`` turns a validated FigureSpec into a
FigureResult; the science is in :mod:`glidecli.solver.homogeneous`.
"""
from __future__ import annotations

import numpy as np

from ..model import DASHED, DOTTED, DASHDOT, Check, Curve, FigureDef, family_label, grid, long_table
from ..solver import homogeneous as hom
from ..solver.atmosphere import density_slug_ft3
from ..solver.numerics import bisect
from ..spec import Grid, Number, NumberList, Schema

DEG = np.pi / 180.0
FT_PER_MILE = 5280.0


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


def fig01(fig, const):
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
def fig02(fig, const):
    C = grid(fig.grid["C"])
    gamma_a = hom.asymptotic_inclination(C) / DEG
    return long_table(2, ("C", "gamma_a_deg"), [{"C": C, "gamma_a_deg": gamma_a}],
                      [Curve(C, gamma_a)])


# --------------------------------------------------------------------------- Fig. 3
def fig03(fig, const):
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
def fig04(fig, const):
    u1 = grid(fig.grid["u1"])
    xi_lim = hom.limiting_distance(u1)
    return long_table(4, ("u1", "xi_lim"), [{"u1": u1, "xi_lim": xi_lim}], [Curve(u1, xi_lim)])


# --------------------------------------------------------------------------- Fig. 5
def fig05(fig, const):
    u = grid(fig.grid["u"])
    A, B = hom.A_function(u), hom.B_function(u)
    curves = [Curve(u, A, "A(u), Eq. (41)", group=0), Curve(u, B, "B(u), Eq. (42)", group=1)]
    return long_table(5, ("u", "A", "B"), [{"u": u, "A": A, "B": B}], curves)


# --------------------------------------------------------------------------- Fig. 6
def fig06(fig, const):
    p = fig.params
    h = grid(fig.grid["h_ft"])
    rho = density_slug_ft3(h)
    X_ft, t_s = hom.level_deceleration(p["V1_ft_s"], p["V2_ft_s"], rho, p["wing_loading_lb_ft2"],
                                       p["CD0"], p["K"], const["g_ft_s2"])
    VR = hom.reference_speed_level(p["wing_loading_lb_ft2"], rho, p["CD0"], p["K"])
    X_mi = X_ft / FT_PER_MILE
    curves = [Curve(h, X_mi, "distance X (statute miles)", group=0),
              Curve(h, t_s, "time t (s)", style="dashed", group=1, axis=1)]
    block = {"h_ft": h, "X_mi": X_mi, "t_s": t_s, "X_ft": X_ft, "rho_slug_ft3": rho,
             "V_R_ft_s": VR, "u1": p["V1_ft_s"] / VR, "u2": p["V2_ft_s"] / VR}
    return long_table(6, tuple(block), [block], curves)


def _check_fig03(fig):
    if fig.grid["gamma_deg"].start != 0:
        fig.fail("must be 0: the launch is horizontal (gamma1 = 0)", "grid", "gamma_deg", "start")


def _check_fig06(fig):
    if fig.params["V2_ft_s"] >= fig.params["V1_ft_s"]:
        fig.fail("V2_ft_s must be below V1_ft_s (the glider decelerates)", "params", "V2_ft_s")
    g = fig.grid["h_ft"]
    if max(g.start, g.stop) > 65616:
        fig.fail("the standard atmosphere here ends at 65,616 ft (20 km geopotential)", "grid", "h_ft")


# --------------------------------------------------------------------------- verify / overlay
def _density_scale(fig, const):
    """V_R^2 / (g lambda): the exponential atmosphere in the units of Sec. 4 (validation)."""
    VR = fig.validation["reference_speed_ft_s"]
    return VR**2 / (const["g_ft_s2"] * const["lambda_ft"])


def _runs_through(u0, g0, gammas, density_scale):
    """States of Eq. (31), zero lift, started at (u0, g0), at each of ``gammas`` (both sides)."""
    from ..solver.motion import states_at_inclinations, zero_lift_path

    gammas = np.asarray(gammas, dtype=float)
    out = np.full((4, gammas.size), np.nan)
    down, up = gammas <= g0, gammas > g0
    if down.any():
        sol = zero_lift_path(u0, g0, 200.0, density_scale)
        keep = down & (gammas > sol.y[3, -1])
        out[:, keep] = states_at_inclinations(sol, gammas[keep])
    if up.any():     # backwards in time, towards the asymptote (u -> infinity)
        sol = zero_lift_path(u0, g0, -200.0, density_scale, u_stop=50.0)
        keep = up & (gammas < sol.y[3, -1])
        out[:, keep] = states_at_inclinations(sol, gammas[keep])
    return out


def _start_index(g):
    """Where a Fig. 1 curve's check starts: near gamma = 0, below the curve's end by 5 deg
    and no lower than -60 deg (both directions are then integrated from there)."""
    return int(np.argmin(np.abs(g - max(min(0.0, g[-1] - 5 * DEG), -60 * DEG))))


def _max_rel(a, b):
    ok = np.isfinite(a) & np.isfinite(b)
    return float(np.max(np.abs(a[ok] / b[ok] - 1))) if ok.any() else float("nan")


def verify01(fig, const):
    res, checks = fig01(fig, const), []
    s = _density_scale(fig, const)
    for C in fig.family:
        m = res.column("C") == C
        g, u = res.column("gamma_deg")[m] * DEG, res.column("u")[m]
        inner = g > -89.5 * DEG                     # the vertical limit is approached only as t -> inf
        k = _start_index(g)
        exact = _runs_through(u[k], g[k], g[inner], 0.0)[2]
        full = _runs_through(u[k], g[k], g[inner], s)[2]
        checks.append(Check(1, f"C = {C:g}", "u(gamma)", _max_rel(u[inner], exact),
                            _max_rel(u[inner], full),
                            note=f"validation: exponential atmosphere, V_R = "
                                 f"{fig.validation['reference_speed_ft_s']:g} ft/s, "
                                 f"started at gamma = {g[k] / DEG:.1f} deg"))
    return checks


def verify02(fig, const):
    """gamma_a is where the backward motion goes as u -> infinity: integrate back to u = 1e6."""
    from ..solver.motion import zero_lift_path

    res = fig02(fig, const)
    C, ga = res.column("C"), res.column("gamma_a_deg") * DEG
    worst = 0.0
    for k in np.linspace(0, len(C) - 1, 7).astype(int):
        g0 = ga[k] - 10 * DEG
        u0 = 1.0 / (np.cos(g0) * np.sqrt(C[k] - hom.asymptote_function(g0)))
        sol = zero_lift_path(u0, g0, -100.0, u_stop=1e6)
        worst = max(worst, abs(sol.y[3, -1] - ga[k]) / DEG)
    return [Check(2, "7 values of C", "gamma_a", worst, None, measure="max abs dev (deg)",
                  note="backward integration of Eq. (31) to u = 1e6; the asymptote belongs to "
                       "the homogeneous model, no validation")]


def verify03(fig, const):
    res, checks = fig03(fig, const), []
    s = _density_scale(fig, const)
    for u1 in fig.family:
        m = res.column("u1") == u1
        g, xi, eta = (res.column(c)[m] for c in ("gamma_deg", "xi", "eta"))
        g = g * DEG
        exact = _runs_through(u1, 0.0, g[1:], 0.0)
        full = _runs_through(u1, 0.0, g[1:], s)
        scale = max(np.ptp(xi), np.ptp(eta))
        dev = lambda st: float(np.nanmax(np.hypot(st[0] - xi[1:], st[1] - eta[1:])) / scale)  # noqa
        checks.append(Check(3, f"u1 = {u1:g}", "(xi, eta)(gamma)", dev(exact), dev(full),
                            measure="max distance / path extent",
                            note=f"validation: exponential atmosphere, V_R = "
                                 f"{fig.validation['reference_speed_ft_s']:g} ft/s"))
    return checks


def verify04(fig, const):
    res = fig04(fig, const)
    s = _density_scale(fig, const)
    u1, xil = res.column("u1"), res.column("xi_lim")
    idx = np.linspace(0, len(u1) - 1, 9).astype(int)
    exact = np.array([_runs_through(u1[k], 0.0, [-np.pi / 2 + 1e-12], 0.0)[0, 0] for k in idx])
    full = np.array([_runs_through(u1[k], 0.0, [-np.pi / 2 + 1e-12], s)[0, 0] for k in idx])
    return [Check(4, "9 values of u1", "xi_lim", _max_rel(xil[idx], exact), _max_rel(xil[idx], full),
                  note=f"validation: exponential atmosphere, V_R = "
                       f"{fig.validation['reference_speed_ft_s']:g} ft/s")]


def verify05(fig, const):
    from scipy.integrate import quad

    res = fig05(fig, const)
    u, A, B = res.column("u"), res.column("A"), res.column("B")
    idx = range(0, len(u), max(1, len(u) // 20))
    qa = np.array([quad(lambda v: 2 * v**3 / (1 + v**4), 0, u[k], epsabs=1e-15)[0] for k in idx])
    qb = np.array([quad(lambda v: 2 * v**2 / (1 + v**4), 0, u[k], epsabs=1e-15)[0] for k in idx])
    sel = list(idx)
    dev = lambda q, f: float(np.max(np.abs(q - f[sel]) / np.maximum(np.abs(q), 1e-12)))  # noqa
    note = "quadrature of dxi/du, dtau/du (Sec. 4.4); exact for level flight, no validation"
    return [Check(5, "A", "A(u)", dev(qa, A), None, note=note),
            Check(5, "B", "B(u)", dev(qb, B), None, note=note)]


def verify06(fig, const):
    from scipy.integrate import solve_ivp

    res, p, g = fig06(fig, const), fig.params, const["g_ft_s2"]
    h, X_ft, t_s, rho = (res.column(c) for c in ("h_ft", "X_ft", "t_s", "rho_slug_ft3"))
    WS, CD0, K = p["wing_loading_lb_ft2"], p["CD0"], p["K"]
    dX, dt = [], []
    for k in np.linspace(0, len(h) - 1, 9).astype(int):
        def rhs(t, y, r=rho[k]):
            q = 0.5 * r * y[1] ** 2
            return [y[1], -g * (CD0 * q + K * WS**2 / q) / WS]
        hit = lambda t, y: y[1] - p["V2_ft_s"]  # noqa: E731
        hit.terminal = True
        sol = solve_ivp(rhs, (0, 1e5), [0, p["V1_ft_s"]], events=hit, method="DOP853",
                        rtol=1e-12, atol=1e-9)
        dX.append(abs(sol.y_events[0][0][0] / X_ft[k] - 1))
        dt.append(abs(sol.t_events[0][0] / t_s[k] - 1))
    note = "level flight integrated in time, 9 altitudes; exact within the model (gamma = 0, L = W)"
    return [Check(6, "distance", "X", max(dX), None, note=note),
            Check(6, "time", "t", max(dt), None, note=note)]


def overlay01(fig, const):
    """Fig. 1 with the density varying (exponential atmosphere, validation speed)."""
    res, curves = fig01(fig, const), []
    s = _density_scale(fig, const)
    for k, C in enumerate(fig.family):
        m = res.column("C") == C
        g, u = res.column("gamma_deg")[m] * DEG, res.column("u")[m]
        inner = g > -89.5 * DEG
        j = _start_index(g)
        full = _runs_through(u[j], g[j], g[inner], s)[2]
        curves.append(Curve(g[inner] / DEG, full, "exponential atmosphere" if k == 0 else None,
                            style=DASHED, group=k, width=0.8))
    return curves


def overlay03(fig, const):
    res, curves = fig03(fig, const), []
    s = _density_scale(fig, const)
    for k, u1 in enumerate(fig.family):
        m = res.column("u1") == u1
        st = _runs_through(u1, 0.0, res.column("gamma_deg")[m][1:] * DEG, s)
        curves.append(Curve(st[0], st[1], "exponential atmosphere" if k == 0 else None,
                            style=DASHED, group=k, width=0.8))
    return curves


def overlay04(fig, const):
    """Fig. 4 with the density varying (exponential atmosphere, validation speed), 40 launches."""
    res = fig04(fig, const)
    s = _density_scale(fig, const)
    u1 = res.column("u1")
    idx = np.linspace(0, len(u1) - 1, 40).astype(int)
    full = np.array([_runs_through(u1[k], 0.0, [-np.pi / 2 + 1e-12], s)[0, 0] for k in idx])
    return [Curve(u1[idx], full, "exponential atmosphere", style=DASHED, width=0.8)]


VALIDATION_SPEED = {"reference_speed_ft_s": Number(gt=0)}
POSITIVE = Number(gt=0)
FIGURES = {
    1: FigureDef(Schema(family=("C", NumberList()),
                        grid={"gamma_deg": Grid(Number(ge=-90, lt=90), stop_optional=True)},
                        params={"u_clip": Number(gt=1)}, validation=VALIDATION_SPEED),
                 fig01, verify01, overlay01),
    2: FigureDef(Schema(grid={"C": Grid()}), fig02, verify02),
    3: FigureDef(Schema(family=("u1", NumberList(POSITIVE)),
                        grid={"gamma_deg": Grid(Number(le=0, gt=-90), stop_optional=True)},
                        params={"eta_cut": Number(lt=0)}, validation=VALIDATION_SPEED,
                        check=_check_fig03), fig03, verify03, overlay03),
    4: FigureDef(Schema(grid={"u1": Grid(POSITIVE)}, validation=VALIDATION_SPEED), fig04, verify04, overlay04),
    5: FigureDef(Schema(grid={"u": Grid(Number(ge=0))}), fig05, verify05),
    6: FigureDef(Schema(grid={"h_ft": Grid(Number(ge=0))},
                        params={"wing_loading_lb_ft2": POSITIVE, "CD0": POSITIVE, "K": POSITIVE,
                                "V1_ft_s": POSITIVE, "V2_ft_s": POSITIVE},
                        check=_check_fig06), fig06, verify06),
}
