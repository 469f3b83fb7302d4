"""Figs. 22-31: skipping paths (Sec. 5.4 of the report).

Eqs. (87)-(88) with the kinematics (45-1)-(45-2), constant K_L, K_D, E, gravity neglected.
Figs. 22-24: the geometry of the path, Eqs. (91), (93)-(95).  Figs. 25-31: the accelerations
divided by u1^2 (Eqs. (98)–(100) corrected per E25), which then depend on gamma1 and E alone.  The
science is in :mod:`glidecli.solver.skip`; the checks against numerical integrations are in
:mod:`glidecli.checks.skip`, which also declares the ``validation`` inputs of these figures
(E, the checked entrance angles, overlay_n, ...) and their conditions; the schemas are typed
(``entry.params.K_L``), the entry speed V1 of Figs. 25-31's scale in g a figure parameter.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Literal, Union

import numpy as np

from ..results import (
    DASHDOT,
    DOTTED,
    Curve,
    FigureResult,
    Inset,
    Mark,
    SecondaryAxis,
    display_number,
    family_label,
    grid,
    long_table,
)
from ..solver import skip as sk
from ..spec import Bounded, Constants, FigureSpec, Grid, GridSpec, NumberList, Schema, declared
from ..units import DEG, FT_PER_MILE, reference_speed_sec5
from . import Builder, figure

# --------------------------------------------------------------------------- bounds
MAX_PHI = 1.0                 # Eqs. (94)-(95) expand in phi = K_L sigma1 / sin^2 gamma1


ANGLE = Bounded("an entrance angle in (-90, -0.1] deg: shallower, the closed forms "
                "lose their meaning (phi = K_L sigma1/sin^2 gamma1 grows without bound)",
                gt=-90, le=-0.1)
ACC_ANGLE = Bounded("an entrance angle in (-90, -0.01] deg: shallower, the loads underflow",
                    gt=-90, le=-0.01)
ETA1 = Bounded("eta1 = h1/lambda in (0, 100]: an entry above the sensible atmosphere",
               gt=0, le=100)
LIFT = Bounded("K_L in (0, 1000]: beyond it the entry lies in dense air", gt=0, le=1000)
RATIO = Bounded("E = K_L/K_D in [0.1, 100]: below 0.1 the integrations get stiff (their "
                "time grows as 1/E)", ge=0.1, le=100)
SPEED = Bounded("an entry speed in [2000, 40000] ft/s: a skip needs u1 >> 1, and beyond "
                "escape speed (36,700 ft/s) a flat Earth means nothing", ge=2000, le=40000)
INSET_ANGLE = Bounded("the entrance angle of the inset's optimum E, in [-60, -1] deg",
                      ge=-60, le=-1)


# --------------------------------------------------------------------------- typed entries
@dataclass(frozen=True)
class PathGrid:
    """The grid of Figs. 22-23: gamma/gamma1 along the path, 1 (entry) to -1 (exit)."""
    gamma_over_gamma1: GridSpec = declared(Grid(Bounded(
        "gamma/gamma1 runs from 1 (entry) to -1 (exit)", ge=-1, le=1)))


@dataclass(frozen=True)
class AngleGrid:
    """The grid of Fig. 24: the entrance angle gamma1 (log spacing in |gamma1|)."""
    gamma1_deg: GridSpec = declared(Grid(ANGLE, magnitude_log=True))


@dataclass(frozen=True)
class AccelerationGrid:
    """The grid of Figs. 25-31: the entrance angle gamma1 (log spacing in |gamma1|)."""
    gamma1_deg: GridSpec = declared(Grid(ACC_ANGLE, magnitude_log=True))


@dataclass(frozen=True)
class Fig22Params:
    """Fig. 22: the entry altitude and the lift factor of every path."""
    eta1: float = declared(ETA1)
    K_L: float = declared(LIFT)


@dataclass(frozen=True)
class Fig23Params:
    """Fig. 23: the entry altitude and the entrance angle of every path."""
    eta1: float = declared(ETA1)
    gamma1_deg: float = declared(ANGLE)


@dataclass(frozen=True)
class Fig24Params:
    """Fig. 24: the entry altitude."""
    eta1: float = declared(ETA1)


@dataclass(frozen=True)
class AccelerationParams:
    """Figs. 25-31: the entry altitude and lift factor (the *_exact columns keep K_L sigma1)
    and the entry speed V1 of the scale in g (u1 = V1/sqrt(lambda g))."""
    eta1: float = declared(ETA1)
    K_L: float = declared(LIFT)
    V1_ft_s: float = declared(SPEED)


@dataclass(frozen=True)
class Fig28Params:
    """Fig. 28: those of Figs. 25-31 and the entrance angle of the inset's optimum E."""
    eta1: float = declared(ETA1)
    K_L: float = declared(LIFT)
    inset_gamma1_deg: float = declared(INSET_ANGLE)
    V1_ft_s: float = declared(SPEED)


Paths22 = FigureSpec[PathGrid, Fig22Params]
Paths23 = FigureSpec[PathGrid, Fig23Params]
Ranges = FigureSpec[AngleGrid, Fig24Params]
Acceleration = FigureSpec[AccelerationGrid, AccelerationParams]
Fig28 = FigureSpec[AccelerationGrid, Fig28Params]
AnyAcceleration = Union[Acceleration, Fig28]
Array = np.ndarray


# --------------------------------------------------------------------------- schemas
def check_entry(fig: FigureSpec, gamma1_deg: float, K_L: float, eta1: float,
                *path: str) -> None:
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


def _check_phi(fig: FigureSpec, gamma1_deg: float, K_L: float, eta1: float,
               *path: str) -> None:
    """phi = K_L sigma1 / sin^2 gamma1 <= 1: Eqs. (94)-(95) are expansions in phi (E22)."""
    phi = float(sk.phi_parameter(gamma1_deg * DEG, K_L, eta1))
    if phi > MAX_PHI:
        fig.fail(f"phi = K_L sigma1/sin^2 gamma1 = {phi:.3g} at gamma1 = {gamma1_deg:g} deg, "
                 f"K_L = {K_L:g}: Eqs. (94)-(95) expand in phi and need phi <= {MAX_PHI:g} "
                 "(a steeper entry, a smaller K_L or a higher eta1)", *path)


def _check_fig22(fig: Paths22) -> None:
    for g1 in fig.family:
        check_entry(fig, g1, fig.params.K_L, fig.params.eta1, "family", "gamma1_deg")
        _check_phi(fig, g1, fig.params.K_L, fig.params.eta1, "family", "gamma1_deg")


def _check_fig23(fig: Paths23) -> None:
    for K_L in fig.family:
        check_entry(fig, fig.params.gamma1_deg, K_L, fig.params.eta1, "family", "K_L")
        _check_phi(fig, fig.params.gamma1_deg, K_L, fig.params.eta1, "family", "K_L")


def _check_fig24(fig: Ranges) -> None:
    g = fig.grid.gamma1_deg
    if abs(g.start) >= abs(g.end):
        fig.fail("start must be the shallower end (|start| < |stop|): a curve runs from start "
                 "until stop or until its path would reach the ground", "grid", "gamma1_deg",
                 "start")
    for K_L in fig.family:
        check_entry(fig, g.start, K_L, fig.params.eta1, "family", "K_L")
        _check_phi(fig, g.start, K_L, fig.params.eta1, "grid", "gamma1_deg", "start")
        end = curve_end_fig24(g, K_L, fig.params.eta1)
        check_entry(fig, end * (1 - 1e-12), K_L, fig.params.eta1, "family", "K_L")


def _check_acceleration(fig: AnyAcceleration) -> None:
    """Figs. 25-31: both ends of the grid enter the outer atmosphere and clear the ground."""
    g = fig.grid.gamma1_deg
    p = fig.params
    for g1 in (g.start, g.end):
        check_entry(fig, g1, p.K_L, p.eta1, "params", "K_L")


def _acceleration_schema(params: type[Any] = AccelerationParams) -> Schema:
    """The schema of Figs. 25-31 (Fig. 28 adds the entrance angle of its optimum E)."""
    return Schema(family=("E", NumberList(RATIO)), grid=AccelerationGrid, params=params,
                  check=_check_acceleration)


# --------------------------------------------------------------------------- presentation
def _lam_text(const: Constants) -> str:
    return f"$\\lambda$ = {display_number(const.lambda_ft)} ft"


def _path_scales(const: Constants) -> list[SecondaryAxis]:
    """Figs. 22-23: range X in miles on top, altitude h in thousands of ft on the right."""
    lam = const.lambda_ft
    return [SecondaryAxis("x", lam / FT_PER_MILE, "range $X = \\xi\\lambda$ (mi)"),
            SecondaryAxis("y", lam / 1000.0, "altitude $h = \\eta\\lambda$ (1,000 ft)")]


# Figs. 22-23 are drawn at a stated aspect: a y unit drawn this many times as long as an x
# unit (the paths are some ten times longer than they are deep)
EXAGGERATION = {22: 10.0, 23: 5.0}


def _path_note(number: int, const: Constants, fixed: str) -> str:
    return (f"Gravity neglected, Eqs. (87)–(88), {fixed}; independent of the speed; "
            f"{_lam_text(const)}; vertical exaggeration "
            f"{display_number(EXAGGERATION[number])}\u00d7")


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


def _path_block(gamma1_deg: float, K_L: float, eta1: float, ratio: Array, const: Constants
                ) -> dict[str, Array]:
    """One skipping path from gamma1 to -gamma1: Eq. (91) altitude, Eq. (94) and Eq. (93) range."""
    g1 = gamma1_deg * DEG
    gamma_deg = gamma1_deg * ratio
    g = gamma_deg * DEG
    xi, xi_exact = sk.range_report(g, g1, K_L, eta1), sk.range_exact(g, g1, K_L, eta1)
    eta = sk.altitude(g, g1, K_L, eta1)
    lam = const.lambda_ft
    return {"gamma_deg": gamma_deg, "xi": xi, "eta": eta, "xi_exact": xi_exact,
            "h_ft": eta * lam, "X_mi": xi * lam / FT_PER_MILE,
            "X_exact_mi": xi_exact * lam / FT_PER_MILE}


@figure(22, schema=Schema(family=("gamma1_deg", NumberList(ANGLE)), grid=PathGrid,
                          params=Fig22Params, check=_check_fig22),
        columns={"gamma1_deg": ("deg", "gamma1, entrance angle of the path (the family)"),
                 **PATH_COLUMNS}, required=4)
def fig22(fig: Paths22, const: Constants) -> FigureResult:
    p, ratio = fig.params, grid(fig.grid.gamma_over_gamma1)
    blocks, curves = [], []
    for k, g1 in enumerate(fig.family):
        block: dict[str, Any] = {"gamma1_deg": g1, **_path_block(g1, p.K_L, p.eta1, ratio, const)}
        blocks.append(block)
        curves.append(Curve(block["xi"], block["eta"], family_label(fig, g1), group=k))
    result = long_table(22, ("gamma1_deg",) + tuple(PATH_COLUMNS), blocks, curves)
    result.secondary = _path_scales(const)
    result.aspect = EXAGGERATION[22]
    result.note = _path_note(22, const, f"$K_L$ = {display_number(p.K_L)}, "
                                    f"$\\eta_1$ = {display_number(p.eta1)}")
    return result


@figure(23, schema=Schema(family=("K_L", NumberList(LIFT)), grid=PathGrid,
                          params=Fig23Params, check=_check_fig23),
        columns={"K_L": ("1", "K_L, lift factor of Eq. (47) (the family)"), **PATH_COLUMNS},
        required=4)
def fig23(fig: Paths23, const: Constants) -> FigureResult:
    p, ratio = fig.params, grid(fig.grid.gamma_over_gamma1)
    blocks, curves = [], []
    for k, K_L in enumerate(fig.family):
        block: dict[str, Any] = {"K_L": K_L, **_path_block(p.gamma1_deg, K_L, p.eta1, ratio, const)}
        blocks.append(block)
        curves.append(Curve(block["xi"], block["eta"], family_label(fig, K_L), group=k))
    result = long_table(23, ("K_L",) + tuple(PATH_COLUMNS), blocks, curves)
    result.secondary = _path_scales(const)
    result.aspect = EXAGGERATION[23]
    result.note = _path_note(23, const, f"$\\gamma_1$ = {display_number(p.gamma1_deg)}\u00b0, "
                                    f"$\\eta_1$ = {display_number(p.eta1)}")
    return result


# --------------------------------------------------------------------------- Fig. 24
def curve_end_fig24(spec_grid: GridSpec, K_L: float, eta1: float) -> float:
    """Where the Fig. 24 curve of ``K_L`` ends (deg): the grid's stop, or the entrance angle at
    which the path grazes the ground (K_L = 1 + C, E21) if that comes first."""
    graze = float(sk.grazing_entrance_angle(K_L, eta1)) / DEG
    if np.isnan(graze) or abs(graze) >= abs(spec_grid.end):
        return spec_grid.end
    return graze


GRAZE_TEXT = "grazes the ground"


@figure(24, schema=Schema(family=("K_L", NumberList(LIFT)), grid=AngleGrid,
                          params=Fig24Params, check=_check_fig24),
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
        }, required=3)
def fig24(fig: Ranges, const: Constants) -> FigureResult:
    eta1, lam = fig.params.eta1, const.lambda_ft
    blocks, curves, exact, notes, marks = [], [], [], [], []
    # (Eq. (95) / Eq. (93 - 1), gamma1_deg, K_L); the angle and K_L are None until a curve is larger
    worst: tuple[float, Any, Any] = (-np.inf, None, None)
    for k, K_L in enumerate(fig.family):
        end = curve_end_fig24(fig.grid.gamma1_deg, K_L, eta1)
        grazes = end != fig.grid.gamma1_deg.stop
        if grazes:
            notes.append(f"K_L = {K_L:g}: the curve ends at gamma1 = {end:.6g} deg, where the "
                         "path grazes the ground (K_L = 1 + C); steeper entries hit it")
        g1_deg = grid(fig.grid.gamma1_deg, stop=end)
        g1 = g1_deg * DEG
        xi = sk.total_range_report(g1, K_L, eta1)
        xi_exact = sk.total_range_exact(g1, K_L, eta1)
        eta_low = sk.lowest_altitude(g1, K_L, eta1)
        if grazes:
            # the last row is the grazing entry, defined by eta_low = 0 (K_L = 1 + C): exactly
            # zero there, not the round-off of the angle's trip through degrees
            eta_low[-1] = 0.0
            marks.append(Mark(-end, float(xi[-1]), GRAZE_TEXT, group=k, offset=(4.0, 5.0)))
        dev = xi / xi_exact - 1.0
        i = int(np.argmax(dev))
        if dev[i] > worst[0]:
            worst = (float(dev[i]), float(g1_deg[i]), K_L)
        block = {"K_L": K_L, "gamma1_deg": g1_deg, "xi_total": xi,
                 "xi_total_eq94": sk.total_range_eq94(g1, K_L, eta1),
                 "xi_total_exact": xi_exact,
                 "eta_low": eta_low,
                 "phi": sk.phi_parameter(g1, K_L, eta1),
                 "X_total_mi": xi * lam / FT_PER_MILE,
                 "X_total_exact_mi": xi_exact * lam / FT_PER_MILE}
        blocks.append(block)
        curves.append(Curve(-g1_deg, xi, family_label(fig, K_L), group=k))
        exact.append(Curve(-g1_deg, xi_exact, style=DASHDOT, group=k, width=1.1))
    # the two line styles, explained once in the legend (grey samples, no data)
    styles = [Curve(np.empty(0), np.empty(0), "Eq. (95)", guide=True),
              Curve(np.empty(0), np.empty(0), "exact, Eq. (93)", style=DASHDOT, guide=True)]
    result = long_table(24, tuple(blocks[0]), blocks, curves + exact + styles, notes)
    result.marks = marks
    largest, at, K_L = worst
    result.note = (f"Eq. (95) is {100 * largest:.1f}% above Eq. (93) at "
                   f"$|\\gamma_1|$ = {display_number(abs(at))}\u00b0, $K_L$ = "
                   f"{display_number(K_L)}; $\\eta_1$ = {display_number(eta1)}; $\\xi_2$ = 1 is "
                   f"{lam / FT_PER_MILE:.3g} mi; gravity neglected")
    return result


# --------------------------------------------------------------------------- Figs. 25-31
@dataclass(frozen=True)
class Plotted:
    """What one of Figs. 25-31 plots, declared with the figure (:func:`acceleration_figure`):
    the inclination gamma* of the largest acceleration (Eq. (99); ``component`` None), or an
    aerodynamic acceleration over u1^2 (Eq. (97)): its ``component`` (after Eq. (97), E24) at
    ``point``, the largest one ("max": at gamma*, Eqs. (98)-(99)) or the lowest point ("low":
    gamma = 0, Eq. (100)).  ``name``: the stem of its CSV columns (NAME_over_u1sq,
    NAME_over_u1sq_exact, NAME_g); ``tex``: the acceleration as mathtext, on the right-hand
    scale in g."""
    component: Literal["normal", "tangential", "total"] | None
    point: Literal["max", "low"]
    name: str = "gamma_star"
    tex: str | None = None

    @property
    def is_angle(self) -> bool:
        """gamma* (Fig. 25), not an acceleration."""
        return self.component is None

    @property
    def column(self) -> str:
        """The CSV column of the plotted value (K_L sigma1 dropped)."""
        return "gamma_star_deg" if self.is_angle else f"{self.name}_over_u1sq"

    @property
    def exact_column(self) -> str:
        """The CSV column of the value keeping K_L sigma1."""
        return "gamma_star_exact_deg" if self.is_angle else f"{self.name}_over_u1sq_exact"

    @property
    def equation(self) -> str:
        """The report's equation of the plotted acceleration: "(98)" or "(100)"."""
        return "(98)" if self.point == "max" else "(100)"

    def from_normal(self, alpha_n: Any, E: float) -> Any:
        """The plotted component from the normal acceleration ``alpha_n`` (after Eq. (97),
        E24): itself, alpha_n/E or alpha_n sqrt(1 + E^2)/E."""
        if self.component is None:
            raise ValueError("gamma* is an angle, not a component of the acceleration")
        return _FROM_NORMAL[self.component](alpha_n, E)


# alpha_n -> the plotted component of the acceleration (after Eq. (97), E24)
_FROM_NORMAL: dict[str, Callable[[Any, float], Any]] = {
    "normal": lambda a, E: a, "tangential": sk.tangential_from_normal,
    "total": sk.total_from_normal}


_PLOTTED: dict[int, Plotted] = {}


def acceleration_figure(number: int, plotted: Plotted, columns: dict[str, tuple[str, str]],
                        params: type[Any] = AccelerationParams
                        ) -> Callable[[Builder], Builder]:
    """Decorator: register one of Figs. 25-31 (:func:`glidecli.figures.figure`, the schema of
    Figs. 25-31 with ``params``) with what it plots, ``plotted`` (:func:`plotted`)."""
    _PLOTTED[number] = plotted
    return figure(number, schema=_acceleration_schema(params), columns={**ACC_FAMILY, **columns},
                  required=3)


def plotted(number: int) -> Plotted:
    """What figure ``number`` (25-31) plots, as its declaration says (KeyError otherwise)."""
    return _PLOTTED[number]


def acceleration_figures() -> tuple[int, ...]:
    """The figures declared by :func:`acceleration_figure` (25-31), in order."""
    return tuple(sorted(_PLOTTED))


def _max_values(g1: Array, E: float, s: float) -> tuple[Array, Array, Array, Array]:
    """(gamma*, alpha_n,max/u1^2) for the report's normalisation (s dropped) and exactly."""
    return (sk.max_acceleration_inclination(g1, E), sk.max_normal_acceleration(g1, E),
            sk.max_acceleration_inclination(g1, E, s), sk.max_normal_acceleration(g1, E, s))


def entry_speed_factor(fig: AnyAcceleration, const: Constants) -> float:
    """u1^2 = (V1 / sqrt(lambda g))^2 at the entry speed V1 of the params: alpha [g] =
    (alpha/u1^2) u1^2 (Eq. (96), alpha in g)."""
    return float(fig.params.V1_ft_s / reference_speed_sec5(const)) ** 2


def _acceleration_note(quantity: Plotted, const: Constants) -> str:
    ref = display_number(round(reference_speed_sec5(const)))
    if quantity.is_angle:      # angles only: no speed belongs to any curve here
        return ("The report's Eq. (99), $K_L\\sigma_1$ dropped: $\\gamma^*$ depends on "
                "$\\gamma_1$ and $E$ alone and lies between $\\gamma_1$ and 0 (the descending "
                "branch)")
    return (f"Divided by $u_1^2$, $K_L\\sigma_1$ dropped: the report's Eq. {quantity.equation} "
            f"with $u_1^2$ for $u_1$; $u_1 = V_1/\\sqrt{{\\lambda g}}$, $\\sqrt{{\\lambda g}}$ = "
            f"{ref} ft/s")


def _acceleration_figure(fig: AnyAcceleration, const: Constants) -> FigureResult:
    """Figs. 25-31 against gamma1 for each E (the quantity its declaration gives:
    :func:`plotted`)."""
    number = fig.number
    quantity = plotted(number)
    p = fig.params
    s = float(sk.entry_lift(p.K_L, p.eta1))
    u1sq = entry_speed_factor(fig, const)
    g1_deg = grid(fig.grid.gamma1_deg)
    g1 = g1_deg * DEG
    blocks, curves = [], []
    for k, E in enumerate(fig.family):
        gs, an_max, gs_exact, an_max_exact = _max_values(g1, E, s)
        name = quantity.column
        if quantity.is_angle:
            block = {name: gs / DEG, quantity.exact_column: gs_exact / DEG,
                     "alpha_n_max_over_u1sq": an_max}
        else:
            if quantity.point == "max":
                an, an_exact = an_max, an_max_exact
            else:
                an = sk.lowest_point_normal_acceleration(g1, E)
                an_exact = sk.lowest_point_normal_acceleration(g1, E, s)
            value, exact = quantity.from_normal(an, E), quantity.from_normal(an_exact, E)
            block = {name: value, quantity.exact_column: exact, f"{quantity.name}_g": exact * u1sq}
            if quantity.point == "max":
                block["gamma_star_deg"] = gs / DEG
        blocks.append({"E": E, "gamma1_deg": g1_deg, **block})
        curves.append(Curve(-g1_deg, -block[name] if quantity.is_angle else block[name],
                            family_label(fig, E), group=k))
    if quantity.is_angle:                  # gamma* lies in (gamma1, 0): its bound
        ends = np.array([0.0, float(np.max(np.abs(g1_deg)))])
        curves.append(Curve(ends, ends, r"bound $|\gamma^*| = |\gamma_1|$", style=DOTTED,
                            guide=True))
    result = long_table(number, tuple(blocks[0]), blocks, curves)
    result.note = _acceleration_note(quantity, const)
    if quantity.tex is not None:
        V1 = display_number(fig.params.V1_ft_s)
        result.secondary = [SecondaryAxis(
            "y", u1sq, f"${quantity.tex}$ (g) at $V_1$ = {V1} ft/s")]
    return result


ACC_FAMILY = {"E": ("1", "E = K_L/K_D, lift-to-drag ratio (the family)"),
              "gamma1_deg": ("deg", "gamma1, entrance angle")}
_GAMMA_STAR = ("gamma*, inclination of the maximum acceleration, root of Eq. (99) with "
               "K_L sigma1 dropped")
GAMMA_STAR = {"gamma_star_deg": ("deg", _GAMMA_STAR)}


def _acceleration_columns(name: str, symbol: str, meaning: str, equation: str
                          ) -> dict[str, tuple[str, str]]:
    """The columns of Figs. 26-31: ``symbol`` over u1^2 as plotted (K_L sigma1 dropped, as in
    the report), exactly (K_L sigma1 kept), and in g at the spec's entry speed V1."""
    return {f"{name}_over_u1sq": ("1", f"{symbol}/u1^2, {meaning} over u1^2, {equation}; "
                                       "K_L sigma1 dropped (plotted)"),
            f"{name}_over_u1sq_exact": ("1", f"{symbol}/u1^2 as plotted but keeping K_L sigma1"),
            f"{name}_g": ("g", f"{symbol} in g at the entry speed V1 stated on the "
                               "figure (u1 = V1/sqrt(lambda g)), keeping K_L sigma1")}


_AT_MAX = "Eq. (98) at gamma* of Eq. (99)"


@acceleration_figure(
    25, Plotted(None, "max"),
    columns={"gamma_star_deg": ("deg", f"{_GAMMA_STAR} (plotted)"),
             "gamma_star_exact_deg": ("deg", "gamma*, root of Eq. (99) keeping K_L sigma1"),
             "alpha_n_max_over_u1sq": ("1", "alpha_n,max/u1^2, maximum normal acceleration "
                                            f"over u1^2, {_AT_MAX}; K_L sigma1 dropped")})
def fig25(fig: Acceleration, const: Constants) -> FigureResult:
    return _acceleration_figure(fig, const)


@acceleration_figure(
    26, Plotted("normal", "max", "alpha_n_max", r"\alpha_{n,\max}"),
    columns={**_acceleration_columns("alpha_n_max", "alpha_n,max", "maximum normal acceleration",
                                     _AT_MAX), **GAMMA_STAR})
def fig26(fig: Acceleration, const: Constants) -> FigureResult:
    return _acceleration_figure(fig, const)


@acceleration_figure(
    27, Plotted("tangential", "max", "alpha_t_max", r"\alpha_{t,\max}"),
    columns={**_acceleration_columns("alpha_t_max", "alpha_t,max",
                                     "maximum tangential deceleration",
                                     "alpha_n,max/E (after Eq. (97))"), **GAMMA_STAR})
def fig27(fig: Acceleration, const: Constants) -> FigureResult:
    return _acceleration_figure(fig, const)


def optimum_inset(fig: Fig28, optimum: tuple[float, float]) -> Inset:
    """Fig. 28's inset: alpha_max/u1^2 against E at the entrance angle params.inset_gamma1_deg
    (the report: at 20 deg the minimum lies near E = 1, E34), its minimum ``optimum`` (E, alpha:
    :func:`glidecli.solver.skip.optimal_lift_to_drag`) marked.  Upper left, above the curves."""
    g1_deg = fig.params.inset_gamma1_deg
    g1 = g1_deg * DEG
    E_opt, a_opt = optimum
    lo, hi = min(min(fig.family), E_opt / 2.0), max(max(fig.family), 2.0 * E_opt)
    E = np.linspace(lo, hi, 200)
    curve = Curve(E, sk.total_acceleration_max(g1, E), group=None)
    angle = display_number(abs(g1_deg))
    return Inset((0.13, 0.56, 0.33, 0.36), [curve],
                 xlabel=(f"$\\alpha_{{\\max}}/u_1^2$ against $E$ at $|\\gamma_1|$ = {angle}\u00b0;"
                         f"\nminimum at $E$ = {E_opt:.2f}"),
                 marks=[Mark(E_opt, a_opt, group=None)])


@acceleration_figure(
    28, Plotted("total", "max", "alpha_max", r"\alpha_{\max}"),
    columns={**_acceleration_columns("alpha_max", "alpha_max", "maximum total acceleration",
                                     "alpha_n,max sqrt(1 + E^2)/E (after Eq. (97))"),
             **GAMMA_STAR}, params=Fig28Params)
def fig28(fig: Fig28, const: Constants) -> FigureResult:
    result = _acceleration_figure(fig, const)
    optimum = sk.optimal_lift_to_drag(fig.params.inset_gamma1_deg * DEG)    # a search: once
    result.insets = [optimum_inset(fig, optimum)]
    result.curves.append(inset_entry_line(fig))
    result.marks.append(inset_entry_mark(fig, optimum))
    return result


def inset_entry_line(fig: Fig28) -> Curve:
    """Fig. 28: the inset's entrance angle on the main plot, a thin vertical line from 0 to the
    largest alpha_max/u1^2 (Eq. (98) at gamma*, total) of the family there."""
    g1 = fig.params.inset_gamma1_deg * DEG
    top = max(float(sk.total_acceleration_max(g1, E)) for E in fig.family)
    x = abs(fig.params.inset_gamma1_deg)
    return Curve(np.array([x, x]), np.array([0.0, top]), style=DOTTED, group=None, width=0.8)


def inset_entry_mark(fig: Fig28, optimum: tuple[float, float]) -> Mark:
    """Fig. 28: the inset's minimum over E, ``optimum`` (E, alpha:
    :func:`glidecli.solver.skip.optimal_lift_to_drag`) at its entrance angle, on the main
    plot."""
    g1_deg = fig.params.inset_gamma1_deg
    E_opt, a_opt = optimum
    return Mark(abs(g1_deg), float(a_opt),
                f"inset: {display_number(abs(g1_deg))}\u00b0, least over $E$ ($E$ = {E_opt:.2f})",
                offset=(6.0, -12.0))


@acceleration_figure(
    29, Plotted("normal", "low", "alpha_n_low", r"\alpha_{n,\mathrm{low}}"),
    columns=_acceleration_columns("alpha_n_low", "alpha_n,low",
                                  "normal acceleration at the lowest point (gamma = 0)",
                                  "Eq. (100)"))
def fig29(fig: Acceleration, const: Constants) -> FigureResult:
    return _acceleration_figure(fig, const)


@acceleration_figure(
    30, Plotted("tangential", "low", "alpha_t_low", r"\alpha_{t,\mathrm{low}}"),
    columns=_acceleration_columns("alpha_t_low", "alpha_t,low",
                                  "tangential deceleration at the lowest point",
                                  "alpha_n,low/E (after Eq. (97))"))
def fig30(fig: Acceleration, const: Constants) -> FigureResult:
    return _acceleration_figure(fig, const)


@acceleration_figure(
    31, Plotted("total", "low", "alpha_low", r"\alpha_{\mathrm{low}}"),
    columns=_acceleration_columns("alpha_low", "alpha_low",
                                  "total acceleration at the lowest point",
                                  "alpha_n,low sqrt(1 + E^2)/E (after Eq. (97))"))
def fig31(fig: Acceleration, const: Constants) -> FigureResult:
    return _acceleration_figure(fig, const)

