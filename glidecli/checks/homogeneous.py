"""Checks of Figs. 1-6 (Sec. 4, homogeneous atmosphere): ``glidecli verify`` and ``--overlay``.

Figs. 1-4: the closed forms of Sec. 4.2 against Eq. (31) with zero lift integrated in time
(verification: the homogeneous atmosphere, sigma = 1; validation: the same launch in the
exponential atmosphere, sigma = exp(-s eta) with s = V_R^2 / (g lambda)).  Fig. 5: quadrature
of dxi/du and dtau/du (Sec. 4.4).  Fig. 6: the level-flight deceleration integrated in time in
feet and seconds.  Every integration goes through :func:`glidecli.motion.integrate`.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..figures.homogeneous import fig01, fig02, fig03, fig04, fig05, fig06
from ..motion import IntegrationError, event, integrate, zero_lift_rhs
from ..motion.equations import level_flight_rhs
from ..results import Check, overlay_curve
from ..solver import homogeneous as hom
from ..solver.numerics import bisect
from ..units import DEG, max_relative_deviation
from . import Checked, overlays, verifies

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from ..figures.homogeneous import Fig1, Fig2Grid, Fig3, Fig4, Fig5Grid, Fig6
    from ..motion import Trajectory
    from ..results import Curve, FigureResult
    from ..spec import Constants, FigureSpec, NoParams

OVERLAY_TEXT = "exponential atmosphere"   # the --overlay legend of Figs. 1, 3 and 4
VALIDATION_KEY = "figures.{}.params.reference_speed_ft_s"   # named by a failed run
VERTICAL = -np.pi / 2 + 1e-12             # "the path has turned vertical" (Fig. 4's limit)


# --------------------------------------------------------------------------- integrations
def zero_lift_path(u0: float, gamma0: float, t_end: float, density_scale: float = 0.0,
                   u_stop: float | None = None, require_stop: bool = False, what: str = "",
                   gamma_stop: float | None = None, **options: Any) -> Trajectory:
    """Eq. (31) with zero lift (:func:`glidecli.motion.zero_lift_rhs`) integrated from
    (xi, eta, u, gamma) = (0, 0, u0, gamma0) for a time ``t_end`` (negative: backwards), with
    dense output: a :class:`~glidecli.motion.Trajectory`.

    ``u_stop``: stop where u reaches it (backwards in time, towards the asymptote, u grows
    without bound); with ``require_stop`` that event ("u_stop") must occur.  ``gamma_stop``:
    stop where gamma falls to it (event "gamma_stop", not required).  ``options`` go to
    :func:`glidecli.motion.integrate` (e.g. ``budget``, ``max_step``)."""
    events = []
    if u_stop is not None:
        events.append(event("u_stop", lambda t, y, s: y[2] - u_stop, terminal=True,
                            required=require_stop))
    if gamma_stop is not None:
        events.append(event("gamma_stop", lambda t, y, s: y[3] - gamma_stop, terminal=True,
                            direction=-1))
    return integrate(zero_lift_rhs, (0.0, t_end), [0.0, 0.0, u0, gamma0], args=(density_scale,),
                     events=events, profile="tight", dense=True, what=what, **options)


def states_at_inclinations(path: Trajectory, gammas: ArrayLike) -> np.ndarray:
    """The states of a zero-lift :class:`~glidecli.motion.Trajectory` where gamma equals each
    of ``gammas``.

    gamma is monotonic in time (Eq. 32: g' = -cos g / u < 0), so the time of each is found by
    vectorised bisection on the (guarded) dense output.  Inclinations outside the run are an
    :class:`~glidecli.motion.IntegrationError`.
    """
    gammas = np.asarray(gammas, dtype=float)
    t0, t1 = path.t[0], path.t[-1]
    g_run = path(np.array([t0, t1]))[3]
    if gammas.size and (gammas.max() > g_run.max() + 1e-12 or gammas.min() < g_run.min() - 1e-12):
        raise IntegrationError("inclination outside the integrated run", path.what)
    times = bisect(lambda t: path(t)[3] - gammas, np.full(gammas.shape, t0),
                   np.full(gammas.shape, t1), iterations=100)
    return path(times)


def runs_through(u0: float, g0: float, gammas: ArrayLike, density_scale: float, what: str = "",
                 **options: Any) -> np.ndarray:
    """States of Eq. (31), zero lift, started at (u0, g0), at each of ``gammas`` (both sides):
    forwards in time below g0, backwards (to u = 50) above it.  A column stays NaN where an
    inclination lies beyond the run (the backward stop u = 50 is not required)."""
    gammas = np.asarray(gammas, dtype=float)
    out = np.full((4, gammas.size), np.nan)
    down, up = gammas <= g0, gammas > g0
    if down.any():
        # to the lowest inclination asked for, not on to t = 200: in the exponential
        # atmosphere a path past the vertical falls into ever denser air, where it is stiff
        # (Fig. 4's validation runs cost 40 times more evaluations when run to the end)
        low = float(gammas[down].min())
        path = zero_lift_path(u0, g0, 200.0, density_scale, what=f"{what}, forwards",
                              gamma_stop=low, **options)
        keep = down if path.occurred("gamma_stop") else down & (gammas > path.y[3, -1])
        out[:, keep] = states_at_inclinations(path, gammas[keep])
    if up.any():     # backwards in time, towards the asymptote (u -> infinity)
        path = zero_lift_path(u0, g0, -200.0, density_scale, u_stop=50.0,
                              what=f"{what}, backwards", **options)
        keep = up & (gammas < path.y[3, -1])
        out[:, keep] = states_at_inclinations(path, gammas[keep])
    return out


def _density_scale(fig: Fig1 | Fig3 | Fig4, const: Constants) -> float:
    """V_R^2 / (g lambda): the exponential atmosphere in the units of Sec. 4 (validation), at
    the figure's params.reference_speed_ft_s."""
    VR = fig.params.reference_speed_ft_s
    return VR**2 / (const.g_ft_s2 * const.lambda_ft)


def _validation_note(fig: Fig1 | Fig3 | Fig4) -> str:
    return (f"validation: exponential atmosphere, V_R = "
            f"{fig.params.reference_speed_ft_s:g} ft/s")


def _finite_max_rel(value: np.ndarray, reference: np.ndarray) -> float:
    """:func:`~glidecli.units.max_relative_deviation` over the points where both are finite
    (NaN where none is)."""
    ok = np.isfinite(value) & np.isfinite(reference)
    return max_relative_deviation(value[ok], reference[ok]) if ok.any() else float("nan")


# --------------------------------------------------------------------------- Fig. 1
def _start_index(g: np.ndarray) -> int:
    """Where a Fig. 1 curve's check starts: near gamma = 0, below the curve's end by 5 deg
    and no lower than -60 deg (both directions are then integrated from there)."""
    return int(np.argmin(np.abs(g - max(min(0.0, g[-1] - 5 * DEG), -60 * DEG))))


def _fig01_curve(res: FigureResult, C: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """A Fig. 1 curve's inclinations [rad], speeds, the points checked (the vertical limit is
    approached only as t -> inf) and the index of the start point."""
    m = res.column("C") == C
    g, u = res.column("gamma_deg")[m] * DEG, res.column("u")[m]
    return g, u, g > -89.5 * DEG, _start_index(g)


@verifies(1)
def verify01(chk: Checked[Fig1, NoParams], const: Constants, **options: Any) -> list[Check]:
    """Eq. (34) against Eq. (31), zero lift, integrated both ways from a point of each curve."""
    fig = chk.entry                # its check reads the figure's params, no inputs of its own
    res, checks = fig01(fig, const), []
    s = _density_scale(fig, const)
    for C in fig.family:
        g, u, inner, k = _fig01_curve(res, C)
        what = f"fig 1, C = {C:g}"
        exact = runs_through(u[k], g[k], g[inner], 0.0, what=what, **options)[2]
        full = runs_through(u[k], g[k], g[inner], s,
                            what=f"{what} (validation, {VALIDATION_KEY.format(1)})", **options)[2]
        checks.append(Check(1, f"C = {C:g}", "u(gamma)", _finite_max_rel(u[inner], exact),
                            _finite_max_rel(u[inner], full), family_value=float(C), key="u",
                            note=f"{_validation_note(fig)}, started at gamma = "
                                 f"{g[k] / DEG:.1f} deg"))
    return checks


@overlays(1)
def overlay01(chk: Checked[Fig1, NoParams], const: Constants) -> list[Curve]:
    """Fig. 1 with the density varying (exponential atmosphere, validation speed)."""
    fig = chk.entry                # its check reads the figure's params, no inputs of its own
    res, curves = fig01(fig, const), []
    s = _density_scale(fig, const)
    for k, C in enumerate(fig.family):
        g, u, inner, j = _fig01_curve(res, C)
        full = runs_through(u[j], g[j], g[inner], s,
                            what=f"fig 1 overlay, C = {C:g} ({VALIDATION_KEY.format(1)})")[2]
        curves.append(overlay_curve(g[inner] / DEG, full, OVERLAY_TEXT if k == 0 else None,
                                    group=k))
    return curves


# --------------------------------------------------------------------------- Fig. 2
@verifies(2)
def verify02(chk: Checked[FigureSpec[Fig2Grid, NoParams], NoParams], const: Constants,
             **options: Any) -> list[Check]:
    """gamma_a is where the backward motion goes as u -> infinity: integrate back to u = 1e6."""
    fig = chk.entry                # its check reads the figure's params, no inputs of its own
    res = fig02(fig, const)
    C, ga = res.column("C"), res.column("gamma_a_deg") * DEG
    worst = 0.0
    for k in np.linspace(0, len(C) - 1, 7).astype(int):
        g0 = ga[k] - 10 * DEG
        u0 = 1.0 / (np.cos(g0) * np.sqrt(C[k] - hom.asymptote_function(g0)))
        path = zero_lift_path(u0, g0, -100.0, u_stop=1e6, require_stop=True,
                              what=f"fig 2, C = {C[k]:g}", **options)
        worst = max(worst, abs(path.y[3, -1] - ga[k]) / DEG)
    return [Check(2, "7 values of C", "gamma_a", worst, None, measure="max abs dev (deg)",
                  key="gamma_a_deg",
                  note="backward integration of Eq. (31) to u = 1e6; the asymptote belongs to "
                       "the homogeneous model, no validation")]


# --------------------------------------------------------------------------- Fig. 3
@verifies(3)
def verify03(chk: Checked[Fig3, NoParams], const: Constants, **options: Any) -> list[Check]:
    """Eqs. (34)-(35) against Eq. (31), zero lift, from the horizontal launch."""
    fig = chk.entry                # its check reads the figure's params, no inputs of its own
    res, checks = fig03(fig, const), []
    s = _density_scale(fig, const)
    for u1 in fig.family:
        m = res.column("u1") == u1
        g, xi, eta = (res.column(c)[m] for c in ("gamma_deg", "xi", "eta"))
        g = g * DEG
        what = f"fig 3, u1 = {u1:g}"
        exact = runs_through(u1, 0.0, g[1:], 0.0, what=what, **options)
        full = runs_through(u1, 0.0, g[1:], s,
                            what=f"{what} (validation, {VALIDATION_KEY.format(3)})", **options)
        scale = max(np.ptp(xi), np.ptp(eta))

        def dev(st: np.ndarray, xi: np.ndarray = xi, eta: np.ndarray = eta,
                scale: float = scale) -> float:
            return float(np.nanmax(np.hypot(st[0] - xi[1:], st[1] - eta[1:])) / scale)

        checks.append(Check(3, f"u1 = {u1:g}", "(xi, eta)(gamma)", dev(exact), dev(full),
                            measure="max distance / path extent", note=_validation_note(fig),
                            family_value=float(u1), key="xi_eta"))
    return checks


@overlays(3)
def overlay03(chk: Checked[Fig3, NoParams], const: Constants) -> list[Curve]:
    """Fig. 3 with the density varying (exponential atmosphere, validation speed)."""
    fig = chk.entry                # its check reads the figure's params, no inputs of its own
    res, curves = fig03(fig, const), []
    s = _density_scale(fig, const)
    for k, u1 in enumerate(fig.family):
        m = res.column("u1") == u1
        st = runs_through(u1, 0.0, res.column("gamma_deg")[m][1:] * DEG, s,
                          what=f"fig 3 overlay, u1 = {u1:g} ({VALIDATION_KEY.format(3)})")
        curves.append(overlay_curve(st[0], st[1], OVERLAY_TEXT if k == 0 else None, group=k))
    return curves


# --------------------------------------------------------------------------- Fig. 4
def _vertical_range(u1: float, density_scale: float, what: str, profile: str = "tight",
                    **options: Any) -> float:
    """xi where the path of a horizontal launch at ``u1`` has turned vertical (Eq. 31): the
    run stops at gamma = -pi/2 + 1e-12, a required event, by t ~ 30 at most within the
    spec's bounds (integrated on to t = 200, a validation path falls past the vertical into
    ever denser air, where it is stiff: 40 times the evaluations).  ``options`` go to
    :func:`glidecli.motion.integrate`."""
    run = integrate(zero_lift_rhs, (0.0, 200.0), [0.0, 0.0, u1, 0.0], args=(density_scale,),
                    events=[event("vertical", lambda t, y, s: y[3] - VERTICAL, terminal=True,
                                  required=True)],
                    profile=profile, what=what, **options)
    return float(run.first("vertical")[1][0])


@verifies(4)
def verify04(chk: Checked[Fig4, NoParams], const: Constants, **options: Any) -> list[Check]:
    """xi_lim of Eq. (35-1) against the range of Eq. (31), zero lift, run to the vertical."""
    fig = chk.entry                # its check reads the figure's params, no inputs of its own
    res = fig04(fig, const)
    s = _density_scale(fig, const)
    u1, xil = res.column("u1"), res.column("xi_lim")
    idx = np.linspace(0, len(u1) - 1, 9).astype(int)
    exact = np.array([_vertical_range(u1[k], 0.0, f"fig 4, u1 = {u1[k]:g}", **options)
                      for k in idx])
    full = np.array([_vertical_range(u1[k], s, f"fig 4, u1 = {u1[k]:g} (validation, "
                                     f"{VALIDATION_KEY.format(4)})", **options) for k in idx])
    return [Check(4, "9 values of u1", "xi_lim", _finite_max_rel(xil[idx], exact),
                  _finite_max_rel(xil[idx], full), note=_validation_note(fig), key="xi_lim")]


OVERLAY_BUDGET = 100_000     # evaluations of one --overlay run of Fig. 4 (about 1,300 needed)


def _vertical_range_overlay(u1: float, density_scale: float, what: str) -> float:
    """:func:`_vertical_range` for ``--overlay``: the overlay profile (rtol 1e-10, far below
    plot resolution) and its budget."""
    return _vertical_range(u1, density_scale, what, profile="overlay", budget=OVERLAY_BUDGET)


@overlays(4)
def overlay04(chk: Checked[Fig4, NoParams], const: Constants) -> list[Curve]:
    """Fig. 4 with the density varying (exponential atmosphere, validation speed), 40 launches,
    each run only until the path has turned vertical."""
    fig = chk.entry                # its check reads the figure's params, no inputs of its own
    res = fig04(fig, const)
    s = _density_scale(fig, const)
    u1 = res.column("u1")
    idx = np.unique(np.linspace(0, len(u1) - 1, 40).astype(int))
    full = np.array([_vertical_range_overlay(u1[k], s, f"fig 4 overlay, u1 = {u1[k]:g} "
                                             f"({VALIDATION_KEY.format(4)})") for k in idx])
    return [overlay_curve(u1[idx], full, OVERLAY_TEXT)]


# --------------------------------------------------------------------------- Fig. 5
@verifies(5)
def verify05(chk: Checked[FigureSpec[Fig5Grid, NoParams], NoParams], const: Constants
             ) -> list[Check]:
    """A(u), B(u) of Eqs. (41)-(42) against quadrature of dxi/du and dtau/du (Sec. 4.4)."""
    fig = chk.entry                # its check reads the figure's params, no inputs of its own
    from scipy.integrate import quad

    res = fig05(fig, const)
    u, A, B = res.column("u"), res.column("A"), res.column("B")
    idx = range(0, len(u), max(1, len(u) // 20))
    qa = np.array([quad(lambda v: 2 * v**3 / (1 + v**4), 0, u[k], epsabs=1e-15)[0] for k in idx])
    qb = np.array([quad(lambda v: 2 * v**2 / (1 + v**4), 0, u[k], epsabs=1e-15)[0] for k in idx])
    sel = list(idx)

    def dev(q: np.ndarray, f: np.ndarray) -> float:
        # relative to the quadrature, floored at 1e-12: A(0) = B(0) = 0 are exact zeros, where
        # units.max_relative_deviation would divide 0 by 0
        return float(np.max(np.abs(q - f[sel]) / np.maximum(np.abs(q), 1e-12)))

    note = ("quadrature over u of the range and time integrands (Sec. 4.4); exact for level "
            "flight, no validation")
    return [Check(5, "A", "A(u)", dev(qa, A), None, note=note, key="A"),
            Check(5, "B", "B(u)", dev(qb, B), None, note=note, key="B")]


# --------------------------------------------------------------------------- Fig. 6
@verifies(6)
def verify06(chk: Checked[Fig6, NoParams], const: Constants, **options: Any) -> list[Check]:
    """Eqs. (43)-(44) against the level-flight deceleration integrated in time, 9 altitudes."""
    fig = chk.entry                # its check reads the figure's params, no inputs of its own
    res, p, g = fig06(fig, const), fig.params, const.g_ft_s2
    h, X_ft, t_s, rho = (res.column(c) for c in ("h_ft", "X_ft", "t_s", "rho_slug_ft3"))
    idx = np.linspace(0, len(h) - 1, 9).astype(int)
    V2 = p.V2_ft_s
    X_num, t_num = [], []
    for k in idx:
        run = integrate(level_flight_rhs, (0, 1e5), [0, p.V1_ft_s],
                        args=(rho[k], g, p.wing_loading_lb_ft2, p.CD0, p.K),
                        events=[event("V2", lambda t, y, *a: y[1] - V2, terminal=True,
                                      required=True)],
                        profile="tight_dimensional", what=f"fig 6, h = {h[k]:g} ft", **options)
        t_hit, state = run.first("V2")
        X_num.append(state[0])
        t_num.append(t_hit)
    note = "level flight integrated in time, 9 altitudes; exact within the model (gamma = 0, L = W)"
    return [Check(6, "distance", "X", max_relative_deviation(X_num, X_ft[idx]), None, note=note,
                  key="X_ft"),
            Check(6, "time", "t", max_relative_deviation(t_num, t_s[idx]), None, note=note,
                  key="t_s")]

