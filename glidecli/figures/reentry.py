"""Figs. 12-21: re-entry of a ballistic missile (Sec. 5.3 of the report).

Figs. 12-13 velocity and Fig. 16 deceleration along the path against pi = K_B sigma (Eqs. 69,
73; light body Eqs. 80, 82 dotted); Figs. 14-15 and 17-18 the velocity and deceleration maxima
against C (roots of Eqs. 70 and 74, values Eqs. 71 and 75); Fig. 19 the envelope of the largest
decelerations against K_B (Eqs. 74-77, boundary alpha = 1/(K_B - 1), light body Eqs. 84-85);
Figs. 20-21 the light body against altitude (Eqs. 81, 83).  The science is in
:mod:`glidecli.solver.reentry`.

``verify`` compares each closed form with a numerical integration of its own simplified model
(Eq. 65 or its light-body form, in ln pi) and with the unsimplified Eqs. (45) (gamma free, zero
lift) from the entry state given in the figure's ``validation`` mapping; ``overlay`` draws the
latter as thin dashed curves.  For the full equations the deceleration is -u'/|sin gamma1|
(deceleration in g per |sin gamma1|, the alpha of Eq. 72 at the entry inclination).
"""
from __future__ import annotations

import math

import numpy as np

from ..model import DASHDOT, DASHED, DOTTED, Check, Curve, FigureDef, family_label, grid, long_table
from ..solver import reentry as rs
from ..spec import Grid, Number, NumberList, Schema

DEG = np.pi / 180.0
FULL_LABEL = "full Eqs. (45)"


def _speed_unit(const):
    """ft/s per unit of u: sqrt(lambda g) (Sec. 5)."""
    return math.sqrt(const["lambda_ft"] * const["g_ft_s2"])


# --------------------------------------------------------------------------- Figs. 12, 13
def fig12(fig, const):
    """Figs. 12 and 13 (one C each): u/sqrt(2C) of Eq. (69) and the light body Eq. (80)."""
    pi = grid(fig.grid["pi"])
    unit = _speed_unit(const)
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


fig13 = fig12


# --------------------------------------------------------------------------- Figs. 14, 15
def fig14(fig, const):
    C = grid(fig.grid["C"])
    pi_umax = rs.velocity_max_point(C)
    u_max = np.sqrt(2.0 / pi_umax)
    block = {"C": C, "pi_umax": pi_umax, "u_max": u_max, "V_max_ft_s": u_max * _speed_unit(const)}
    return long_table(14, tuple(block), [block], [Curve(C, pi_umax, "root of Eq. (70)")])


def fig15(fig, const):
    C = grid(fig.grid["C"])
    pi_umax = rs.velocity_max_point(C)
    u_max = np.sqrt(2.0 / pi_umax)
    ratio = u_max / np.sqrt(2.0 * C)
    block = {"C": C, "u_max": u_max, "u_max_over_sqrt2C": ratio, "pi_umax": pi_umax,
             "V_max_ft_s": u_max * _speed_unit(const)}
    return long_table(15, tuple(block), [block], [Curve(C, ratio, "Eq. (71)")])


# --------------------------------------------------------------------------- Fig. 16
def fig16(fig, const):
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
def fig17(fig, const):
    C = grid(fig.grid["C"])
    d = rs.deceleration_max_excess(C)
    block = {"C": C, "pi_alphamax": 1.0 + d, "alpha_max": 1.0 / d}
    return long_table(17, tuple(block), [block], [Curve(C, 1.0 + d, "root π > 1 of Eq. (74)")])


def fig18(fig, const):
    C = grid(fig.grid["C"])
    d = rs.deceleration_max_excess(C)
    block = {"C": C, "alpha_max": 1.0 / d, "alpha_max_over_C": 1.0 / (d * C),
             "pi_alphamax": 1.0 + d}
    return long_table(18, tuple(block), [block], [Curve(C, 1.0 / d, "Eq. (75)")])


# --------------------------------------------------------------------------- Fig. 19
def fig19(fig, const):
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


def fig20(fig, const):
    """Fig. 20: u/sqrt(2C) of the light body against altitude, Eq. (81)."""
    return _light_body_altitude(fig, const, "u_over_sqrt2C", rs.light_velocity_ratio_altitude)


def fig21(fig, const):
    """Fig. 21: alpha/C of the light body against altitude, Eq. (83)."""
    return _light_body_altitude(fig, const, "alpha_over_C", rs.light_deceleration_ratio_altitude)


# --------------------------------------------------------------------------- verification
def _entry(C, K_B, eta1, gamma1_deg):
    """The entry state of the heavy body with constant C: pi1 = K_B exp(-eta1),
    eps1 from Eq. (66) at pi1, and the drag factor K_D = -K_B sin(gamma1)/2."""
    pi1 = K_B * math.exp(-eta1)
    eps1 = float(rs.entry_energy(C, pi1))
    K_D = -0.5 * K_B * math.sin(gamma1_deg * DEG)
    return pi1, eps1, K_D


def _full_at(sol, eta):
    """States of a full-equation run (dense output in eta) at altitudes ``eta``."""
    return sol.sol(np.asarray(eta, dtype=float))


def _eps(run, s):
    """eps at s = ln pi from a :func:`glidecli.solver.reentry.heavy_body_path` run (ln eps)."""
    return np.exp(run.sol(np.asarray(s, dtype=float))[0])


def _maxrel(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a / b - 1.0)))


def _maxabs(a, b):
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def _distribution_runs(fig, C):
    """For one C of Figs. 12, 13, 16: the grid points on the path (pi1 <= pi <= K_B), the
    simplified-model runs (heavy, light) and the full-equation run from the entry state."""
    v = fig.validation
    K_B, eta1, g1 = v["K_B"], v["eta1"], v["gamma1_deg"]
    pi1, eps1, K_D = _entry(C, K_B, eta1, g1)
    pi = grid(fig.grid["pi"])
    pi = pi[(pi >= pi1) & (pi <= K_B)]
    heavy = rs.heavy_body_path(pi1, eps1, K_B)
    light = rs.heavy_body_path(pi1, C * math.exp(-pi1), K_B, light=True)
    full = rs.full_equations_path(math.sqrt(2.0 * eps1), g1 * DEG, eta1, K_D)
    state = _full_at(full, np.log(K_B / pi))
    return pi, heavy, light, state, K_D, g1 * DEG


def _verify_velocity(fig, const):
    checks = []
    for C in fig.family:
        pi, heavy, light, state, _, _ = _distribution_runs(fig, C)
        s = np.log(pi)
        scale = math.sqrt(2.0 * C)
        full = state[2] / scale
        closed, closed_light = rs.velocity_ratio(pi, C), rs.light_velocity_ratio(pi)
        worst = pi[np.argmax(np.abs(closed / full - 1))]
        checks.append(Check(fig.number, f"C = {C:g}", "u/sqrt(2C), heavy body (Eq. 69)",
                            _maxrel(closed, np.sqrt(_eps(heavy, s) / C)), _maxrel(closed, full),
                            note=f"{pi.size} points, pi {pi[0]:.3g}-{pi[-1]:.3g}; full Eqs. (45) "
                                 f"worst at pi = {worst:.3g}"))
        worst = pi[np.argmax(np.abs(closed_light / full - 1))]
        checks.append(Check(fig.number, f"C = {C:g}", "u/sqrt(2C), light body (Eq. 80)",
                            _maxrel(closed_light, np.sqrt(_eps(light, s) / C)),
                            _maxrel(closed_light, full),
                            note=f"full Eqs. (45) worst at pi = {worst:.3g} (terminal phase)"))
    return checks


def _overlay_velocity(fig, const):
    curves = []
    for k, C in enumerate(fig.family):
        pi, _, _, state, _, _ = _distribution_runs(fig, C)
        curves.append(Curve(pi, state[2] / math.sqrt(2.0 * C), FULL_LABEL if k == 0 else None,
                            style=DASHED, group=k, width=0.8))
    return curves


def _full_alpha(state, eta, K_D, gamma1):
    """-u'/|sin gamma1| of Eqs. (45) at the states ``state`` (deceleration in g per |sin g1|)."""
    return rs.full_equations_deceleration(eta, state, K_D) / -math.sin(gamma1)


def _verify_deceleration(fig, const):
    checks = []
    for C in fig.family:
        pi, heavy, light, state, K_D, g1 = _distribution_runs(fig, C)
        s = np.log(pi)
        eta = np.log(fig.validation["K_B"] / pi)
        full = _full_alpha(state, eta, K_D, g1) / C
        closed = rs.deceleration(pi, C) / C
        closed_light = rs.light_deceleration_ratio(pi)
        checks.append(Check(16, f"C = {C:g}", "alpha/C, heavy body (Eq. 73)",
                            _maxabs(closed, (pi * _eps(heavy, s) - 1.0) / C), _maxabs(closed, full),
                            measure="max abs. dev. of alpha/C (peak ~ 1/e)"))
        checks.append(Check(16, f"C = {C:g}", "alpha/C, light body (Eq. 82)",
                            _maxabs(closed_light, pi * _eps(light, s) / C),
                            _maxabs(closed_light, full),
                            measure="max abs. dev. of alpha/C (peak ~ 1/e)"))
    return checks


def _overlay_deceleration(fig, const):
    curves = []
    for k, C in enumerate(fig.family):
        pi, _, _, state, K_D, g1 = _distribution_runs(fig, C)
        eta = np.log(fig.validation["K_B"] / pi)
        curves.append(Curve(pi, _full_alpha(state, eta, K_D, g1) / C,
                            FULL_LABEL if k == 0 else None, style=DASHED, group=k, width=0.8))
    return curves


def _best_event(sol, index, value):
    """The event ``index`` of a run where ``value(t, y)`` is largest (a run of the full
    equations also meets the deceleration minimum of the early, gravity-driven phase).
    Returns (t, y); an error if the event never occurred."""
    ts, ys = sol.t_events[index], sol.y_events[index]
    if ts.size == 0:
        raise RuntimeError("the integrated path has no such extremum (entry state)")
    k = int(np.argmax([value(t, y) for t, y in zip(ts, ys)]))
    return ts[k], ys[k]


def _maxima_runs(fig):
    """For Figs. 14, 15, 17, 18: per validation C, the simplified model's maxima (events of
    Eq. 65 in ln pi) and the full equations' maxima (events of Eqs. 45), from the entry state.
    Returns arrays C, and dicts of pi_umax, u_max, pi_alphamax, alpha_max for both."""
    v = fig.validation
    Cs = grid(v["C"])
    K_B, eta1, g1 = v["K_B"], v["eta1"], v["gamma1_deg"]
    simp = {k: [] for k in ("pi_umax", "u_max", "pi_alphamax", "alpha_max")}
    full = {k: [] for k in simp}
    for C in Cs:
        pi1, eps1, K_D = _entry(C, K_B, eta1, g1)
        run = rs.heavy_body_path(pi1, eps1, K_B)
        s_u, y_u = _best_event(run, 0, lambda t, y: y[0])
        s_a, y_a = _best_event(run, 1, lambda t, y: t + y[0])
        simp["pi_umax"].append(math.exp(s_u))
        simp["u_max"].append(math.sqrt(2.0 * math.exp(y_u[0])))
        simp["pi_alphamax"].append(math.exp(s_a))
        simp["alpha_max"].append(math.exp(s_a + y_a[0]) - 1.0)
        sol = rs.full_equations_path(math.sqrt(2.0 * eps1), g1 * DEG, eta1, K_D)
        e_u, y_u = _best_event(sol, 0, lambda t, y: y[2])
        e_a, y_a = _best_event(sol, 1, lambda t, y: rs.full_equations_deceleration(t, y, K_D))
        full["pi_umax"].append(K_B * math.exp(-e_u))
        full["u_max"].append(y_u[2])
        full["pi_alphamax"].append(K_B * math.exp(-e_a))
        full["alpha_max"].append(float(_full_alpha(y_a, e_a, K_D, g1 * DEG)))
    return Cs, {k: np.array(x) for k, x in simp.items()}, {k: np.array(x) for k, x in full.items()}


def _closed_maxima(C):
    pi_u = rs.velocity_max_point(C)
    d = rs.deceleration_max_excess(C)
    return {"pi_umax": pi_u, "u_max": np.sqrt(2.0 / pi_u), "pi_alphamax": 1.0 + d,
            "alpha_max": 1.0 / d}


_MAXIMA = {14: ("pi_umax", "pi at the velocity maximum (Eq. 70)"),
           15: ("u_max", "u_max (Eq. 71)"),
           17: ("pi_alphamax", "pi at the deceleration maximum (Eq. 74)"),
           18: ("alpha_max", "alpha_max (Eq. 75)")}


def _verify_maxima(fig, const):
    key, what = _MAXIMA[fig.number]
    Cs, simp, full = _maxima_runs(fig)
    closed = _closed_maxima(Cs)[key]
    return [Check(fig.number, f"C = {C:g}", what, _maxrel(closed[i], simp[key][i]),
                  _maxrel(closed[i], full[key][i]),
                  note="events on Eq. (65) and on Eqs. (45), entry eta1 = "
                       f"{fig.validation['eta1']:g}, gamma1 = {fig.validation['gamma1_deg']:g} deg")
            for i, C in enumerate(Cs)]


def _overlay_maxima(fig, const):
    key, _ = _MAXIMA[fig.number]
    Cs, _, full = _maxima_runs(fig)
    y = full[key]
    if fig.number == 15:
        y = y / np.sqrt(2.0 * Cs)
    return [Curve(Cs, y, FULL_LABEL, style=DASHED, width=0.8)]


def _envelope_runs(fig, C):
    """For one C of Fig. 19: the subsampled K_B, the brute-force largest alpha along the
    simplified model (Eq. 65 from the entry to sea level: events and end points) and along
    the full Eqs. (45); and the light body's largest drag deceleration along its own model."""
    v = fig.validation
    K_B = grid(fig.grid["K_B"])[::v["K_B_stride"]]
    eta1, g1 = v["eta1"], v["gamma1_deg"]
    simp, light, full = [], [], []
    for kb in K_B:
        pi1, eps1, K_D = _entry(C, kb, eta1, g1)
        run = rs.heavy_body_path(pi1, eps1, kb)
        s = np.concatenate([run.t_events[1], run.t[[0, -1]]])
        simp.append(np.max(np.exp(s) * _eps(run, s) - 1.0))
        run = rs.heavy_body_path(pi1, C * math.exp(-pi1), kb, light=True)
        s = np.concatenate([run.t_events[1], run.t[[0, -1]]])
        light.append(np.max(np.exp(s) * _eps(run, s)))
        sol = rs.full_equations_path(math.sqrt(2.0 * eps1), g1 * DEG, eta1, K_D)
        e = np.concatenate([sol.t_events[1], sol.t[[0, -1]]])
        full.append(np.max(_full_alpha(sol.sol(e), e, K_D, g1 * DEG)))
    return K_B, np.array(simp), np.array(light), np.array(full)


def _verify_envelope(fig, const):
    checks = []
    for C in fig.family:
        K_B, simp, light_num, full = _envelope_runs(fig, C)
        closed = rs.largest_deceleration(C, K_B)[0]
        checks.append(Check(19, f"C = {C:g}", "largest alpha along the path (Eqs. 74-77)",
                            _maxrel(closed, simp), _maxrel(closed, full),
                            note=f"{K_B.size} K_B from {K_B[0]:.3g} to {K_B[-1]:.3g}, brute-force "
                                 "maximum over each integrated path; full Eqs. (45) worst at "
                                 f"K_B = {K_B[np.argmax(np.abs(closed / full - 1))]:.3g}"))
        light = C * rs.light_largest_deceleration_ratio(K_B)
        checks.append(Check(19, f"C = {C:g}", "light body, largest alpha (Eqs. 84-85)",
                            _maxrel(light, light_num), _maxrel(light, full),
                            note="light-body envelope against its own model and the full "
                                 "equations"))
    return checks


def _overlay_envelope(fig, const):
    curves = []
    for k, C in enumerate(fig.family):
        K_B, _, _, full = _envelope_runs(fig, C)
        curves.append(Curve(K_B, full, FULL_LABEL if k == 0 else None, style=DASHED, group=k,
                            width=0.8))
    return curves


def _light_runs(fig, K_B):
    """For one K_B of Figs. 20-21: the light-body constant C = eps1 exp(pi1) of the entry
    state, the grid eta below the entry, the light-body run (in ln pi) and the full run."""
    v = fig.validation
    u1, eta1, g1 = v["u1"], v["eta1"], v["gamma1_deg"]
    eta = grid(fig.grid["eta"])
    eta = eta[eta <= eta1]
    pi1, eps1 = K_B * math.exp(-eta1), 0.5 * u1 * u1
    C = float(rs.light_integration_constant(eps1, pi1))
    light = rs.heavy_body_path(pi1, eps1, K_B, light=True)
    K_D = -0.5 * K_B * math.sin(g1 * DEG)
    full = rs.full_equations_path(u1, g1 * DEG, eta1, K_D)
    return C, eta, light, full.sol(eta), K_D, g1 * DEG


def _verify_light(fig, const):
    checks = []
    for K_B in fig.family:
        C, eta, light, state, K_D, g1 = _light_runs(fig, K_B)
        pi = K_B * np.exp(-eta)
        eps = _eps(light, np.log(pi))
        if fig.number == 20:
            closed = rs.light_velocity_ratio_altitude(eta, K_B)
            full = state[2] / math.sqrt(2.0 * C)
            worst = eta[np.argmax(np.abs(closed / full - 1))]
            checks.append(Check(20, f"K_B = {K_B:g}", "u/sqrt(2C), light body (Eq. 81)",
                                _maxrel(closed, np.sqrt(eps / C)), _maxrel(closed, full),
                                note=f"C = eps1 exp(pi1) = {C:.6g} from "
                                     f"u1 = {fig.validation['u1']:g}; full Eqs. (45) worst at "
                                     f"eta = {worst:.3g}"))
        else:
            closed = rs.light_deceleration_ratio_altitude(eta, K_B)
            checks.append(Check(21, f"K_B = {K_B:g}", "alpha/C, light body (Eq. 83)",
                                _maxabs(closed, pi * eps / C),
                                _maxabs(closed, _full_alpha(state, eta, K_D, g1) / C),
                                measure="max abs. dev. of alpha/C (peak 1/e)",
                                note=f"C = eps1 exp(pi1) = {C:.6g}"))
    return checks


def _overlay_light(fig, const):
    curves = []
    for k, K_B in enumerate(fig.family):
        C, eta, _, state, K_D, g1 = _light_runs(fig, K_B)
        y = (state[2] / math.sqrt(2.0 * C) if fig.number == 20
             else _full_alpha(state, eta, K_D, g1) / C)
        curves.append(Curve(y, eta, FULL_LABEL if k == 0 else None, style=DASHED, group=k,
                            width=0.8))
    return curves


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


POSITIVE = Number(gt=0)
C_VALUE = Number(ge=1, le=1e4)            # the roots of Eqs. (70), (74) are bracketed for these
ENTRY_ANGLE = Number(gt=-90, lt=0)        # a re-entry descends
ENTRY = {"K_B": POSITIVE, "eta1": POSITIVE, "gamma1_deg": ENTRY_ANGLE}
PI_GRID = Grid(POSITIVE, default_spacing="log")
C_GRID = Grid(C_VALUE, default_spacing="log")

_DISTRIBUTION = Schema(family=("C", NumberList(C_VALUE)), grid={"pi": PI_GRID},
                       validation=ENTRY, check=_check_distribution)
_MAXIMA_SCHEMA = Schema(grid={"C": C_GRID}, validation={"C": C_GRID, **ENTRY}, check=_check_maxima)
_LIGHT = Schema(family=("K_B", NumberList(POSITIVE)), grid={"eta": Grid(Number(ge=0))},
                validation={"u1": POSITIVE, "eta1": POSITIVE, "gamma1_deg": ENTRY_ANGLE},
                check=_check_light)


FIGURES = {
    12: FigureDef(_DISTRIBUTION, fig12, _verify_velocity, _overlay_velocity),
    13: FigureDef(_DISTRIBUTION, fig13, _verify_velocity, _overlay_velocity),
    14: FigureDef(_MAXIMA_SCHEMA, fig14, _verify_maxima, _overlay_maxima),
    15: FigureDef(_MAXIMA_SCHEMA, fig15, _verify_maxima, _overlay_maxima),
    16: FigureDef(_DISTRIBUTION, fig16, _verify_deceleration, _overlay_deceleration),
    17: FigureDef(_MAXIMA_SCHEMA, fig17, _verify_maxima, _overlay_maxima),
    18: FigureDef(_MAXIMA_SCHEMA, fig18, _verify_maxima, _overlay_maxima),
    19: FigureDef(Schema(family=("C", NumberList(C_VALUE)), grid={"K_B": PI_GRID},
                         validation={"eta1": POSITIVE, "gamma1_deg": ENTRY_ANGLE,
                                     "K_B_stride": Number(ge=1, integer=True)},
                         check=_check_envelope),
                  fig19, _verify_envelope, _overlay_envelope),
    20: FigureDef(_LIGHT, fig20, _verify_light, _overlay_light),
    21: FigureDef(_LIGHT, fig21, _verify_light, _overlay_light),
}
