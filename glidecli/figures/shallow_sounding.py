"""Figs. 7-11: exponential atmosphere, shallow paths (Sec. 5.1) and the sounding rocket (Sec. 5.2).

Figs. 7-9: the shallow quasi-steady path, Eqs. (48)-(52).  Figs. 10-11: the peak altitude of a
vertical climb from the corrected Eq. (61), solved exactly.  The science is in
:mod:`glidecli.solver.shallow` and :mod:`glidecli.solver.sounding`.

Extra CSV columns after the contract's give physical units: V = u sqrt(lambda g) in ft/s and
h = eta lambda in ft.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from ..model import DASHED, DOTTED, Check, Curve, FigureDef, family_label, grid, long_table
from ..solver import shallow as sh
from ..solver import sounding as snd
from ..spec import Grid, Number, NumberList, Schema

DEG = np.pi / 180.0


def _speed_unit(const):
    """sqrt(lambda g), the reference velocity V_R of Sec. 5 (ft/s)."""
    return np.sqrt(const["lambda_ft"] * const["g_ft_s2"])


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


def fig07(fig, const):
    g, VR = fig.grid["u"], _speed_unit(const)
    blocks, curves = [], []
    for k, K_L in enumerate(fig.family):
        u = grid(dataclasses.replace(g, start=fig07_start(fig, K_L)))
        eta = sh.shallow_altitude(u, K_L)
        blocks.append({"K_L": K_L, "u": u, "eta": eta, "V_ft_s": u * VR,
                       "h_ft": eta * const["lambda_ft"]})
        curves.append(Curve(u, eta, family_label(fig, K_L), group=k))
    return long_table(7, ("K_L", "u", "eta", "V_ft_s", "h_ft"), blocks, curves)


# --------------------------------------------------------------------------- Fig. 8
def fig08(fig, const):
    u, VR = grid(fig.grid["u"]), _speed_unit(const)
    blocks, curves = [], []
    for k, E in enumerate(fig.family):
        gamma_deg = sh.shallow_inclination(u, E) / DEG
        blocks.append({"E": E, "u": u, "gamma_deg": gamma_deg, "V_ft_s": u * VR})
        curves.append(Curve(u, gamma_deg, family_label(fig, E), group=k))
    return long_table(8, ("E", "u", "gamma_deg", "V_ft_s"), blocks, curves)


# --------------------------------------------------------------------------- Fig. 9
def fig09(fig, const):
    u = grid(fig.grid["u"])
    alpha, beta = sh.alpha_function(u), sh.beta_function(u)
    curves = [Curve(u, alpha, "α(u), Eq. (51)", group=0), Curve(u, beta, "β(u), Eq. (52)", group=1)]
    block = {"u": u, "alpha": alpha, "beta": beta, "V_ft_s": u * _speed_unit(const)}
    return long_table(9, tuple(block), [block], curves)


# --------------------------------------------------------------------------- Figs. 10-11
def _peak_block(u1, K_D, eta1, const):
    peak, lam = snd.peak_solution(u1, K_D, eta1), const["lambda_ft"]
    return {"u1": u1, "eta2": peak["eta2"], "V1_ft_s": u1 * _speed_unit(const),
            "h1_ft": eta1 * lam, "h2_ft": peak["eta2"] * lam, "pi2": peak["pi2"],
            "eta2_vacuum": snd.vacuum_peak(u1, eta1), "climb_over_vacuum": peak["climb_over_vacuum"]}


PEAK_COLUMNS = ("eta2", "V1_ft_s", "h1_ft", "h2_ft", "pi2", "eta2_vacuum", "climb_over_vacuum")


def fig10(fig, const):
    u1, eta1 = grid(fig.grid["u1"]), fig.params["eta1"]
    blocks, curves = [], []
    for k, K_D in enumerate(fig.family):
        block = _peak_block(u1, K_D, eta1, const)
        blocks.append({"K_D": K_D, **block})
        label = family_label(fig, K_D) + (" (vacuum)" if K_D == 0 else "")
        curves.append(Curve(u1, block["eta2"], label, group=k))
    return long_table(10, ("K_D", "u1") + PEAK_COLUMNS, blocks, curves,
                      notes=["climb_over_vacuum = (eta2 - eta1) / (u1^2/2); its limit 1 at u1 = 0"])


def fig11(fig, const):
    u1, K_D = grid(fig.grid["u1"]), fig.params["K_D"]
    blocks, curves = [], []
    for k, eta1 in enumerate(fig.family):
        block = _peak_block(u1, K_D, eta1, const)
        blocks.append({"eta1": eta1, **block})
        curves.append(Curve(u1, block["eta2"], family_label(fig, eta1), group=k))
        curves.append(Curve(u1, block["eta2_vacuum"],
                            "vacuum, η2 = η1 + u1²/2" if k == 0 else None, style=DOTTED,
                            group=k, width=0.9))
    return long_table(11, ("eta1", "u1") + PEAK_COLUMNS, blocks, curves,
                      notes=["climb_over_vacuum = (eta2 - eta1) / (u1^2/2); its limit 1 at u1 = 0"])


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
        if fig.validation["u_start"] <= max(u0, fig.grid["u"].start):
            fig.fail(f"must be above the first speed of every curve ({max(u0, fig.grid['u'].start):.4g}"
                     f" for K_L = {K_L:g})", "validation", "u_start")


def _validation_low(fig):
    """Figs. 8-9: the validation runs end at the grid start or at the ground, whichever is higher."""
    return max(fig.grid["u"].start, float(sh.shallow_speed_at_altitude(0.0, fig.validation["K_L"])))


def _check_low_end(fig):
    """Figs. 8-9: the validation run starts above the grid start and above the ground."""
    _check_increasing(fig, "u")
    low = _validation_low(fig)
    if fig.validation["u_start"] <= low:
        fig.fail(f"must be above {low:.4g} (the grid start and the ground speed 1/sqrt(K_L))",
                 "validation", "u_start")


def _check_fig10_11(fig):
    _check_increasing(fig, "u1")
    if fig.validation["n_points"] > fig.grid["u1"].n:
        fig.fail("cannot exceed the grid's n", "validation", "n_points")


# --------------------------------------------------------------------------- verify / overlay
def _samples(sol, n=3000):
    """The dense output of a run at n times from start to end."""
    return sol.sol(np.linspace(sol.t[0], sol.t[-1], n))


def _shallow_start(u0, K_L, E):
    """A state (xi, eta, u, gamma) on the shallow path at speed u0: Eqs. (49), (50)."""
    return (0.0, float(sh.shallow_altitude(u0, K_L)), u0, float(sh.shallow_inclination(u0, E)))


def _full_run(u0, u_end, K_L, E, eta_floor=None):
    """Eqs. (45) from the shallow-path state at u0 down to u_end (or the ground)."""
    return _samples(sh.full_path(_shallow_start(u0, K_L, E), K_L, K_L / E, u_end=u_end,
                                 eta_floor=eta_floor))


def _dae_run(u0, u_end, K_L, E):
    """Eqs. (48), integrated as a differential-algebraic system, from u0 down to u_end."""
    return _samples(sh.shallow_dae_path(u0, K_L, K_L / E, u_end))


def verify07(fig, const):
    E, u0 = fig.validation["E"], fig.validation["u_start"]
    checks = []
    for K_L in fig.family:
        low, eta_min = fig07_start(fig, K_L), fig.params["eta_min"]
        xi, sigma, u, tau = _dae_run(u0, low, K_L, E)
        ver = np.max(np.abs(-np.log(sigma) - sh.shallow_altitude(u, K_L)))
        full = _full_run(u0, low, K_L, E, eta_floor=eta_min)
        val = np.max(np.abs(full[1] - sh.shallow_altitude(full[2], K_L)))
        checks.append(Check(7, f"K_L = {K_L:g}", "eta(u)", float(ver), float(val),
                            measure="max abs dev in eta",
                            note=f"E = {E:g}; from u = {u0:g} on the shallow path down to "
                                 f"u = {max(low, full[2, -1]):.3g}; verification: Eqs. (48) as a "
                                 f"DAE, validation: Eqs. (45)"))
    return checks


def verify08(fig, const):
    K_L, u0 = fig.validation["K_L"], fig.validation["u_start"]
    low, checks = _validation_low(fig), []
    for E in fig.family:
        xi, sigma, u, tau = _dae_run(u0, low, K_L, E)
        gamma_dae = -2.0 * (K_L / E) * u * u * sigma / (2.0 + u * u)
        law = sh.shallow_inclination(u, E)
        ver = np.max(np.abs(gamma_dae / law - 1))
        full = _full_run(u0, low, K_L, E, eta_floor=0.0)
        val = np.max(np.abs(full[3] / sh.shallow_inclination(full[2], E) - 1))
        checks.append(Check(8, f"E = {E:g}", "gamma(u)", float(ver), float(val),
                            note=f"K_L = {K_L:g}; from u = {u0:g} down to u = {low:.3g}; "
                                 f"verification: Eqs. (48) as a DAE, validation: Eqs. (45)"))
    return checks


def verify09(fig, const):
    v = fig.validation
    K_L, E, u0 = v["K_L"], v["E"], v["u_start"]
    low = _validation_low(fig)
    dae = _dae_run(u0, low, K_L, E)
    full = _full_run(u0, low, K_L, E, eta_floor=0.0)
    checks = []
    # rows of xi and tau: (xi, sigma, u, tau) in the DAE run, (xi, eta, u, gamma, tau) in Eqs. (45)
    for name, func, dae_row, full_row in (("alpha", sh.alpha_function, 0, 0),
                                          ("beta", sh.beta_function, 3, 4)):
        def dev(run, row):
            law = func(run[2]) - func(u0)
            return float(np.max(np.abs((run[row] - run[row][0]) / E - law)) / np.max(np.abs(law)))
        quantity = "xi/E - alpha(u)" if name == "alpha" else "tau/E - beta(u)"
        checks.append(Check(9, name, quantity, dev(dae, dae_row), dev(full, full_row),
                            measure="max abs dev / range of the function",
                            note=f"K_L = {K_L:g}, E = {E:g}; from u = {u0:g} down to "
                                 f"u = {low:.3g}; verification: Eqs. (48) as a DAE, "
                                 f"validation: Eqs. (45)"))
    return checks


def _check_points(fig):
    """Grid indices (u1 > 0) at which the peak is integrated for verify and the overlay."""
    u1 = grid(fig.grid["u1"])
    idx = np.unique(np.linspace(0, len(u1) - 1, fig.validation["n_points"]).round().astype(int))
    return u1, idx[u1[idx] > 0]


def _full_apex(u1, K_D, eta1):
    """The apex of Eqs. (45) with gamma = 90 deg and K_L = 0 (event u = 0)."""
    sol = sh.full_path((0.0, eta1, u1, np.pi / 2), 0.0, K_D, t_max=10.0 * u1 + 10.0)
    return float(sol.y[1, -1])


def _verify_peaks(number, fig, res, family_col, cases):
    u1, idx = _check_points(fig)
    checks = []
    for fam, K_D, eta1 in cases:
        m = res.column(family_col) == fam
        table = res.column("eta2")[m][idx]
        ode = np.array([snd.vertical_apex(u1[k], K_D, eta1) for k in idx])
        full = np.array([_full_apex(u1[k], K_D, eta1) for k in idx])
        checks.append(Check(number, f"{family_col} = {fam:g}", "eta2(u1)",
                            float(np.max(np.abs(table / ode - 1))),
                            float(np.max(np.abs(table / full - 1))),
                            note=f"{len(idx)} values of u1; verification: Eqs. (57) in time to "
                                 "u = 0; validation: Eqs. (45) with gamma = 90 deg, K_L = 0, "
                                 "the same model (exact for vertical flight, g constant)"))
    return checks


def verify10(fig, const):
    eta1 = fig.params["eta1"]
    return _verify_peaks(10, fig, fig10(fig, const), "K_D", [(K, K, eta1) for K in fig.family])


def verify11(fig, const):
    K_D = fig.params["K_D"]
    return _verify_peaks(11, fig, fig11(fig, const), "eta1", [(e, K_D, e) for e in fig.family])


def _dashed(x, y, k):
    return Curve(np.asarray(x), np.asarray(y), "full Eqs. (45)" if k == 0 else None, style=DASHED,
                 group=k, width=0.8)


def overlay07(fig, const):
    E, u0 = fig.validation["E"], fig.validation["u_start"]
    return [_dashed(run[2], run[1], k) for k, K_L in enumerate(fig.family)
            for run in [_full_run(u0, fig07_start(fig, K_L), K_L, E, fig.params["eta_min"])]]


def overlay08(fig, const):
    K_L, u0 = fig.validation["K_L"], fig.validation["u_start"]
    return [_dashed(run[2], run[3] / DEG, k) for k, E in enumerate(fig.family)
            for run in [_full_run(u0, _validation_low(fig), K_L, E, 0.0)]]


def overlay09(fig, const):
    v = fig.validation
    run = _full_run(v["u_start"], _validation_low(fig), v["K_L"], v["E"], 0.0)
    u0 = v["u_start"]
    return [_dashed(run[2], (run[0] - run[0][0]) / v["E"] + sh.alpha_function(u0), 0),
            _dashed(run[2], (run[4] - run[4][0]) / v["E"] + sh.beta_function(u0), 1)]


def overlay10(fig, const):
    u1, idx = _check_points(fig)
    eta1 = fig.params["eta1"]
    return [_dashed(u1[idx], [_full_apex(u1[j], K_D, eta1) for j in idx], k)
            for k, K_D in enumerate(fig.family)]


def overlay11(fig, const):
    u1, idx = _check_points(fig)
    K_D = fig.params["K_D"]
    return [_dashed(u1[idx], [_full_apex(u1[j], K_D, eta1) for j in idx], k)
            for k, eta1 in enumerate(fig.family)]


POSITIVE = Number(gt=0)
DRAG = Number(ge=0, le=100)        # pi1 = 2 K_D sigma1 <= 200: exp(pi1) stays far from overflow
SPEED_GRID = {"u": Grid(POSITIVE)}
PEAK_CHECKS = {"n_points": Number(ge=2, le=1000, integer=True)}
FIGURES = {
    7: FigureDef(Schema(family=("K_L", NumberList(POSITIVE)), grid=SPEED_GRID,
                        params={"eta_min": Number(ge=0)},
                        validation={"E": POSITIVE, "u_start": POSITIVE}, check=_check_fig07),
                 fig07, verify07, overlay07),
    8: FigureDef(Schema(family=("E", NumberList(POSITIVE)), grid={"u": Grid(Number(ge=0))},
                        validation={"K_L": POSITIVE, "u_start": POSITIVE}, check=_check_low_end),
                 fig08, verify08, overlay08),
    9: FigureDef(Schema(grid=SPEED_GRID,
                        validation={"K_L": POSITIVE, "E": POSITIVE, "u_start": POSITIVE},
                        check=_check_low_end),
                 fig09, verify09, overlay09),
    10: FigureDef(Schema(family=("K_D", NumberList(DRAG)), grid={"u1": Grid(Number(ge=0))},
                         params={"eta1": Number(ge=0)}, validation=PEAK_CHECKS,
                         check=_check_fig10_11),
                  fig10, verify10, overlay10),
    11: FigureDef(Schema(family=("eta1", NumberList(Number(ge=0))), grid={"u1": Grid(Number(ge=0))},
                         params={"K_D": DRAG}, validation=PEAK_CHECKS, check=_check_fig10_11),
                  fig11, verify11, overlay11),
}
