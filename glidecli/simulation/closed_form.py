"""The report's predictions for a case: the case mapped onto the report's nondimensional groups
and the closed forms of the project's solver evaluated there.

The groups (the report's Sec. 5, lambda = the scale height H, g = g0; beta = m/(C_D S))::

    u = V / sqrt(lambda g)          (V_R of Sec. 5)       eta = h / lambda, sigma = exp(-eta)
    K_D = C_D rho0 S lambda g / (2 W) = rho0 H / (2 beta)               Eq. (46)
    K_L = C_L rho0 S lambda g / (2 W) = E K_D                           Eq. (47)
    K_B = -2 K_D / sin gamma1 = rho0 H / (beta |sin gamma1|)           Sec. 5.3, before Eq. (63)
    pi = K_B sigma (Eq. 63), eps = u^2/2 (Eq. 64), C = eps1 exp(pi1) - Ei(pi1) (Eq. 66, per E17)

For a homogeneous atmosphere (density rho everywhere) the groups are Sec. 4's instead
(:func:`homogeneous_groups`): V_R = sqrt(2 W / (C_D rho S)) of Eq. (29), u = V/V_R,
eta = h g / V_R^2 (E5), C of Eq. (34) at the entry.

Which closed form (exponential and homogeneous atmospheres; the report has none for the others):

- Sec. 4.2, homogeneous atmosphere, cl = 0, |gamma1| < 90 deg: u(gamma) of Eq. (34), path and
  time of Eq. (35), the stop at the root of eta(gamma) (:func:`_homogeneous`); Sec. 4.3 at
  gamma1 = -90 deg (:func:`_vertical`).  None with lift (Sec. 4.4's level flight needs a
  varying C_L).

- Sec. 5.3, ballistic re-entry: cl = 0 and a descending entry.  Straight path at gamma1 (the
  report's steep-path assumption).  The largest drag per weight is eps pi |sin gamma1| =
  (alpha + 1) |sin gamma1| (alpha of Eq. 72), largest where alpha is (Eq. 74): pi*/(pi* - 1)
  |sin gamma1|, at sigma = pi*/K_B, speed u = sqrt(2/(pi* - 1)).  Range (h1 - h2)/tan|gamma1|
  (Eq. 62-1 per E15), time by quadrature of dt = dh / (V(h) |sin gamma1|) with V of Eq. (69).
- Allen-Eggers, gravity free (Sec. 5.3.1, Ref. 1), as extra rows for the same cases:
  V = V1 exp(-(K_B/2)(sigma - sigma1)); drag/weight n = rho0 sigma V^2 / (2 beta g0), largest at
  sigma* = 1/K_B:  n_max = V1^2 |sin gamma1| exp(K_B sigma1) / (2 e g0 H), at
  h* = H ln(rho0 H / (beta |sin gamma1|)) and V* = V1 exp(-(1 - K_B sigma1)/2).  With
  sigma1 -> 0 this is the classical n_max = V1^2 beta_atm sin|gamma1| / (2 e g0), beta_atm = 1/H.
- Sec. 5.1, shallow glide: cl > 0, |gamma1| <= 5 deg and the entry within 25% of the
  equilibrium glide K_L u^2 sigma = 1 (Eq. 49).  Range and time from corrected Eqs. (55)-(56)
  (per E8, E9) between the entry and the stop altitude; drag/weight sqrt(1 + E^2)/E.
- Sec. 5.4, skip: cl > 0, a descending entry whose path clears the ground (K_L > 1 + C, per
  E21).  Gravity and the centrifugal term neglected (Eqs. 87-88); exit at the entry altitude
  with gamma = -gamma1.  Range Eq. (93) (total, per E23); peak total acceleration from the
  corrected Eq. (98) at the root of Eq. (99) (per E24-E26); speeds Eq. (92); time by
  quadrature of dt = dgamma / (K_L u sigma) sqrt(lambda/g) (Eq. 88).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..processes import warnings_filtered
from .integrals import quadrature, skip_time

if TYPE_CHECKING:
    from .case import Case
    from .domain import Domain
    from .second_order import SecondOrder

GLIDE_MAX_ANGLE_DEG = 5.0
GLIDE_EQUILIBRIUM_TOLERANCE = 0.25
# peak_load: the load factor |aerodynamic force|/(m g0) at its peak (what each section
# computes: Eq. 74 at zero lift, Eq. 98's total acceleration, the glide's sqrt(1 + E^2)/E);
# peak_decel: the drag deceleration D/(m g0) there (load / sqrt(1 + E^2)); peak_q: the dynamic
# pressure there (beta g0 times the drag deceleration, since D/m = q/beta).
QUANTITIES = ("peak_load", "peak_decel", "peak_q", "h_peak", "V_peak", "t_peak", "x_peak",
              "range", "time", "V_final")


@dataclass
class Prediction:
    """The report's predictions for a case (SI; NaN where none).  ``section``: which closed
    form ('5.3', '5.4', '5.1' or None); ``reason``: why there is none, or caveats."""
    section: str | None = None
    values: dict[str, float] = field(default_factory=lambda: dict.fromkeys(QUANTITIES, math.nan))
    allen_eggers: dict[str, float] = field(default_factory=dict)
    groups: dict[str, float] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    domains: list[Domain] = field(default_factory=list)
    second_order: SecondOrder | None = None     # Chapman's theory (second_order.attach)


def groups(case):
    """The report's nondimensional groups for the case (exponential atmosphere): a dict."""
    atm = case.atmosphere
    H, g = atm.H, case.g0
    VR = math.sqrt(H * g)
    K_D = atm.rho0 * H / (2.0 * case.beta)                     # Eq. (46)
    out = {"u1": case.V1 / VR, "eta1": case.h1 / H, "K_D": K_D, "E": case.E}
    if case.E > 0:
        out["K_L"] = case.E * K_D                              # Eq. (47)
    if case.gamma1 < 0:
        K_B = 2.0 * K_D / abs(math.sin(case.gamma1))           # Sec. 5.3
        out["K_B"] = K_B
        out["pi1"] = K_B * math.exp(-case.h1 / H)              # Eq. (63)
    out["V1_over_circular"] = case.V1 / circular_speed(case)
    return out


def circular_speed(case):
    """sqrt(g0 R^2 / (R + h1)) [m/s]: the circular orbital speed at the entry altitude (the
    speed the validity map's ratios refer to, at its 120 km)."""
    return math.sqrt(case.g0 * case.radius ** 2 / (case.radius + case.h1))


def predict(case: Case) -> Prediction:
    """The :class:`Prediction` for ``case`` (see the module docstring for the choice)."""
    pred = Prediction()
    atm = case.atmosphere
    if atm.kind == "homogeneous":
        _homogeneous(case, pred)
        return _finite(_peak_values(case, pred))
    if atm.kind != "exponential":
        pred.notes.append(f"no closed form: the report's solutions of Sec. 5 need the exponential "
                          f"atmosphere (this case: {atm.kind})")
        return pred
    pred.groups = groups(case)
    glide = (case.E > 0 and abs(case.gamma1) <= GLIDE_MAX_ANGLE_DEG * math.pi / 180
             and abs(pred.groups["K_L"] * pred.groups["u1"] ** 2 * math.exp(-pred.groups["eta1"])
                     - 1.0) <= GLIDE_EQUILIBRIUM_TOLERANCE)
    if case.E == 0 and case.gamma1 < 0:
        _ballistic(case, pred)
        _allen_eggers(case, pred)
    elif glide:
        _glide(case, pred)
    elif case.E > 0 and case.gamma1 < 0:
        _skip(case, pred)
    else:
        pred.notes.append("no closed form: the report's Sec. 5 solutions need a descending entry "
                          "(cl = 0: Sec. 5.3) or a lifting one (Secs. 5.1, 5.4)")
    if pred.section and case.stop_speed is not None:
        pred.notes.append("the closed form runs to the stop altitude; stop.speed is not used")
    return _finite(_peak_values(case, pred))


def _peak_values(case, pred):
    """The drag deceleration and the dynamic pressure at the closed form's load peak, and
    whether the case lies inside each closed form's domain (:mod:`.domain`)."""
    from .domain import judge

    v = pred.values
    v["peak_decel"] = v["peak_load"] / math.sqrt(1.0 + case.E ** 2)
    v["peak_q"] = v["peak_decel"] * case.beta * case.g0
    pred.domains = judge(case, pred)
    return pred


def groups_for(case):
    """The report's groups of a case whatever its closed form (Sec. 5's for an exponential
    atmosphere, Sec. 4's for a homogeneous one; none for the others), {} if they cannot be
    evaluated: kept in the summary even when a closed form refuses the case."""
    try:
        if case.atmosphere.kind == "exponential":
            return groups(case)
        if case.atmosphere.kind == "homogeneous":
            return homogeneous_groups(case)
    except (ValueError, ArithmeticError):
        pass
    return {}


NAMES = {"peak_load": "peak load factor", "peak_decel": "peak deceleration",
         "peak_q": "peak dynamic pressure", "h_peak": "altitude of the peak",
         "V_peak": "speed at the peak", "t_peak": "time of the peak",
         "x_peak": "downrange at the peak", "range": "range", "time": "flight time",
         "V_final": "final speed"}


def _finite(pred):
    """A closed-form value that is not finite (a quadrature that diverges for this entry, a
    group beyond floating point) is no number: left empty, with a note naming it."""
    for table, what in ((pred.values, ""), (pred.allen_eggers, "Allen-Eggers "),
                        (pred.groups, "group ")):
        for name, value in list(table.items()):
            if isinstance(value, float) and math.isinf(value):
                table[name] = math.nan
                pred.notes.append(f"the {what}{NAMES.get(name, name)} of the closed form is "
                                  "not finite for this case (not shown)")
    return pred


def _ballistic(case, pred):
    """Sec. 5.3 (Eqs. 63-75, corrected per E15-E18) on a straight path at gamma1."""
    from ..solver import reentry as r53

    G, H, g = pred.groups, case.atmosphere.H, case.g0
    VR, s1 = math.sqrt(H * g), abs(math.sin(case.gamma1))
    K_B, pi1 = G["K_B"], G["pi1"]
    C = float(r53.integration_constant(0.5 * G["u1"] ** 2, pi1))
    G["C"] = C
    pred.section = "5.3"
    pi2 = K_B * math.exp(-case.stop_altitude / H)
    eps = lambda p: float(r53.energy(p, C))                     # noqa: E731 - Eq. (66)
    pi_star = float(r53.deceleration_max_point(C)) if C > 0 else math.nan
    if pi1 < pi_star < pi2:
        n, p_at = pi_star / (pi_star - 1.0) * s1, pi_star
    else:
        p_at = max((pi1, pi2), key=lambda p: eps(p) * p)
        n = eps(p_at) * p_at * s1
        pred.notes.append("Sec. 5.3: the deceleration maximum of Eq. (74) is not on the path "
                          "(below the stop altitude): the largest value is at an end point")
    v = pred.values
    v["peak_load"] = n
    v["h_peak"] = H * math.log(K_B / p_at)
    v["V_peak"] = math.sqrt(2.0 * eps(p_at)) * VR
    v["x_peak"] = (case.h1 - v["h_peak"]) / math.tan(abs(case.gamma1))
    v["range"] = (case.h1 - case.stop_altitude) / math.tan(abs(case.gamma1))
    v["V_final"] = math.sqrt(2.0 * eps(pi2)) * VR

    energy = r53.energy_of(C)

    def dt_dh(h):
        return 1.0 / (math.sqrt(2.0 * energy(K_B * math.exp(-h / H))) * VR * s1)

    v["time"] = quadrature(dt_dh, case.stop_altitude, case.h1, "the Sec. 5.3 time")
    v["t_peak"] = quadrature(dt_dh, v["h_peak"], case.h1, "the Sec. 5.3 time")
    pred.notes.append("Sec. 5.3 assumes a straight path (steep entry, u^2 >> 1) and an "
                      "unchanged gravity; it is exact for neither.")


AE_FINAL_SPEED_FLOOR = 1e-6     # of V1: below it the Allen-Eggers final speed is no result


def _power_of_ten(log_value):
    """exp(log_value) written as 1.2e-234 even where it underflows a float (to 1e-308 and
    beyond)."""
    exponent = math.floor(log_value / math.log(10.0))
    mantissa = math.exp(log_value - exponent * math.log(10.0))
    if mantissa >= 9.995:
        mantissa, exponent = mantissa / 10.0, exponent + 1
    return f"{mantissa:.3g}e{exponent:+d}"


def _allen_eggers(case, pred):
    """Allen and Eggers' gravity-free straight-path solution (Sec. 5.3.1, Eqs. 78-83)."""
    H, rho0, beta = case.atmosphere.H, case.atmosphere.rho0, case.beta
    s1 = abs(math.sin(case.gamma1))
    K_B = pred.groups["K_B"]
    sig1, sig2 = math.exp(-case.h1 / H), math.exp(-case.stop_altitude / H)
    speed = lambda sig: case.V1 * math.exp(-0.5 * K_B * (sig - sig1))   # noqa: E731
    decel = lambda sig: rho0 * sig * speed(sig) ** 2 / (2.0 * beta * case.g0)   # noqa: E731
    sig_star = 1.0 / K_B
    if not sig1 < sig_star < sig2:
        sig_star = max((sig1, sig2), key=decel)
    pred.allen_eggers = {"peak_decel": decel(sig_star), "h_peak": -H * math.log(sig_star),
                         "V_peak": speed(sig_star), "V_final": speed(sig2)}
    decay = -0.5 * K_B * (sig2 - sig1)          # ln(V_final / V1)
    if decay < math.log(AE_FINAL_SPEED_FLOOR):
        pred.allen_eggers["V_final"] = math.nan
        pred.notes.append(
            "the Allen-Eggers final speed is not a result (left empty): the gravity-free "
            f"closed form's speed at the stop altitude is V1 exp(-K_B (sigma2 - sigma1)/2) = "
            f"V1 x {_power_of_ten(decay)}, below 1e-6 of the entry speed "
            "(its drag stops the vehicle above the stop altitude; gravity, which keeps a real "
            "one falling, is neglected)")
    if sig_star == 1.0 / K_B:      # the formula of the brief, exactly
        pred.allen_eggers["peak_decel"] = (case.V1 ** 2 * s1 * math.exp(K_B * sig1)
                                           / (2.0 * math.e * case.g0 * H))
    if case.nose_radius is not None:
        _allen_eggers_heating(case, pred, speed, sig1, sig2)


def _allen_eggers_heating(case, pred, speed, sig1, sig2):
    """Allen and Eggers' heating peak on the same gravity-free straight path: the Sutton-Graves
    flux q = k sqrt(rho0 sigma / R_n) V^3 with V = V1 exp(-(K_B/2)(sigma - sigma1)) has
    d ln q / d sigma = 1/(2 sigma) - (3/2) K_B, zero at sigma = 1/(3 K_B): there
    V = V1 exp(-1/6 + K_B sigma1 / 2), i.e. V1 exp(-1/6) for an entry from high above
    (sigma1 -> 0), at h = H ln(3 K_B) (docs/SIMULATE.md); an end point of the path when that
    point is not on it."""
    from ..motion.heating import stagnation_heat_flux

    H, rho0, K_B = case.atmosphere.H, case.atmosphere.rho0, pred.groups["K_B"]

    def flux(sig):
        return stagnation_heat_flux(rho0 * sig, speed(sig), case.nose_radius, case.heat_k)

    sig_h = 1.0 / (3.0 * K_B)
    if not sig1 < sig_h < sig2:
        sig_h = max((sig1, sig2), key=flux)
    pred.allen_eggers.update(heat_peak=flux(sig_h), h_heat=-H * math.log(sig_h),
                             V_heat=speed(sig_h))


def _skip(case, pred):
    """Sec. 5.4 (Eqs. 87-100, corrected per E21-E26)."""
    from ..solver import skip as s54

    G, H, g = pred.groups, case.atmosphere.H, case.g0
    K_L, eta1, E, g1 = G["K_L"], G["eta1"], case.E, case.gamma1
    s = K_L * math.exp(-eta1)
    G["C_skip"] = s - math.cos(g1)                              # Eq. (90)
    if float(s54.ground_clearance_margin(g1, K_L, eta1)) <= 0 or not G["C_skip"] < 1:
        pred.notes.append("no closed form: the Sec. 5.4 skip path of this entry does not clear "
                          "the ground (K_L <= 1 + C, per E21)")
        return
    pred.section = "5.4"
    u1, VR = G["u1"], math.sqrt(H * g)
    speed = lambda gam: u1 * np.exp((g1 - np.asarray(gam)) / E)          # noqa: E731 - Eq. (92)
    v = pred.values
    v["range"] = float(s54.total_range_exact(g1, K_L, eta1)) * H
    v["V_final"] = float(speed(-g1)) * VR
    g_star = float(s54.max_acceleration_inclination(g1, E, s))
    v["peak_load"] = float(s54.total_acceleration_max(g1, E, s)) * u1 ** 2   # Eq. (98)
    v["h_peak"] = float(s54.altitude(g_star, g1, K_L, eta1)) * H
    v["V_peak"] = float(speed(g_star)) * VR
    v["x_peak"] = float(s54.range_exact(g_star, g1, K_L, eta1)) * H

    T = math.sqrt(H / g)
    v["time"] = skip_time(g1, g1, -g1, s, E, u1) * T
    v["t_peak"] = skip_time(g1, g1, g_star, s, E, u1) * T
    pred.notes.append("Sec. 5.4 neglects gravity and the centrifugal term (Eqs. 87-88): it "
                      "predicts the skipping phase, from entry to the exit at the entry altitude")
    if case.ceiling != case.h1:
        pred.notes.append("the simulation's ceiling is not the entry altitude: its range and "
                          "time are not those of the Sec. 5.4 skipping phase")


def _glide(case, pred):
    """Sec. 5.1, the shallow quasi-equilibrium glide (Eqs. 48-56, corrected per E8-E9)."""
    from ..solver import shallow as s51

    G, H, g = pred.groups, case.atmosphere.H, case.g0
    K_L, E = G["K_L"], case.E
    eta_f = case.stop_altitude / H
    u_f = math.exp(eta_f / 2.0) / math.sqrt(K_L)               # Eq. (49) at the stop
    pred.section = "5.1"
    v = pred.values
    v["range"] = float(s51.range_between(G["eta1"], eta_f, G["u1"], u_f, E)) * H
    v["time"] = float(s51.time_between(math.exp(-G["eta1"]), math.exp(-eta_f), G["u1"], u_f,
                                       E, K_L)) * math.sqrt(H / g)
    v["V_final"] = u_f * math.sqrt(H * g)
    v["peak_load"] = math.sqrt(1.0 + E * E) / E               # lift = weight on the glide
    pred.notes.append("Sec. 5.1: on the equilibrium glide lift equals weight, so the "
                      "deceleration is sqrt(1 + E^2)/E all along (no peak altitude or speed)")


# --------------------------------------------------------------------------- Sec. 4
HALF_PI = 0.5 * math.pi
QUAD_RTOL = 1e-12
QUAD_RTOL_FALLBACK = 1e-10   # where quad meets round-off at QUAD_RTOL (near-vertical climbs)
QUAD_ATOL = 1e-15          # the integrals are O(1) in the nondimensional units
VERTICAL_S = 1e-100       # gamma + pi/2 below which the path is vertical to round-off


def homogeneous_groups(case):
    """The groups of Sec. 4 for a homogeneous atmosphere (density rho everywhere), a dict.

    Reference speed Eq. (29), V_R = sqrt(2 W / (C_D rho S)) = sqrt(2 beta g / rho), the terminal
    speed; u = V / V_R, eta = h g / V_R^2 and xi = X g / V_R^2 (Eq. 14 per E5), tau = t g / V_R.
    D / (m g) = u^2 (Eq. 31-3).  For zero lift off the vertical, ``C`` is the constant of
    Eq. (34) solved at the entry (Eq. 33's first integral):
    C = 1/(u1 cos gamma1)^2 + sin gamma1 / cos^2 gamma1 + ln|tan(pi/4 + gamma1/2)| (per E6).
    """
    g = case.g0
    length = 2.0 * case.beta / case.atmosphere.rho0            # V_R^2 / g
    VR = math.sqrt(length * g)                                 # Eq. (29)
    u1 = case.V1 / VR
    out = {"u1": u1, "eta1": case.h1 / length, "E": case.E,
           "V1_over_circular": case.V1 / circular_speed(case)}
    if case.E == 0 and abs(case.gamma1) < HALF_PI:
        c, s = math.cos(case.gamma1), math.sin(case.gamma1)
        out["C"] = 1.0 / (u1 * c) ** 2 + s / c ** 2 + math.asinh(math.tan(case.gamma1))
    return out


def _denominator(s, C):
    """D and 1 - D of Eq. (34), u^2 = 1/D, written in s = gamma + pi/2 (cos gamma = sin s,
    sin gamma = -cos s, ln|tan(pi/4 + gamma/2)| = asinh(tan gamma) = -asinh(cot s)), so that
    the approach to the vertical (s -> 0, u -> 1) loses no digits:
    D = (C + asinh(cot s)) sin^2 s + cos s, 1 - D = 2 sin^2(s/2) - (C + asinh(cot s)) sin^2 s.
    Both are kept: u^2 - 1 = (1 - D)/D is accurate near the vertical, u = 1/sqrt(D) where
    u << 1 (a slow launch, C >> 1)."""
    sn = math.sin(s)
    a = (C + math.asinh(math.cos(s) / sn)) * sn * sn
    one_minus_D = 2.0 * math.sin(0.5 * s) ** 2 - a
    return 1.0 - one_minus_D if abs(one_minus_D) < 0.5 else a + math.cos(s), one_minus_D


class ZeroLiftPath:
    """The Sec. 4.2 zero-lift path through the entry (gamma1, u1), as functions of
    s = gamma + pi/2 in (0, s1], s1 = gamma1 + pi/2 (gamma falls monotonically, Eq. 32:
    dgamma/dtau = -cos gamma / u).  Eq. (35) from the entry:

    - xi(s)  = int_s^s1 u^2 ds'                                     (Eq. 35-1)
    - eta(s) = eta1 - int_s^s1 u^2 cot s' ds'                        (Eq. 35-2)
    - tau(s) = int_s^s1 u / sin s' ds'                               (Eq. 35-3)

    On the descending part (s < pi/2) the logarithms of the vertical limit are taken out in
    closed form, int (u^2 - 1) cot s' ds' + ln(sin s_a / sin s) and int (u - 1)/sin s' ds' +
    ln(tan(s_a/2) / tan(s/2)), so that the integrands stay bounded (u - 1 = O(s^2 ln s)); the
    climbing part (s > pi/2) is integrated as it stands, over ln(pi - s') (a climb near the
    vertical turns over in a layer of width ~ cos gamma1).  scipy's adaptive quadrature.
    """

    def __init__(self, gamma1, u1, C):
        self.s1, self.u1, self.C = gamma1 + HALF_PI, u1, C

    def u(self, s):
        """Eq. (34) at s = gamma + pi/2."""
        return 1.0 / math.sqrt(_denominator(s, self.C)[0])

    def _u2(self, s):
        return 1.0 / _denominator(s, self.C)[0]

    def _u2_minus_1(self, s):
        D, one_minus_D = _denominator(s, self.C)
        return one_minus_D / D

    def _u_minus_1(self, s):
        D, one_minus_D = _denominator(s, self.C)
        return one_minus_D / (D + math.sqrt(D))        # (1/D - 1) / (1/sqrt(D) + 1)

    def _integral(self, s, climbing, descending, log_part):
        """int_s^s1 of a Eq. (35) integrand: ``climbing`` on s' > pi/2, ``descending`` (the
        integrand less its vertical singularity) plus ``log_part(a, b)`` on s' < pi/2."""
        from scipy.integrate import IntegrationWarning, quad

        def q(f, a, b, points=()):
            inside = [p for p in points if a < p < b] or None
            with warnings_filtered("error", IntegrationWarning):  # round-off at 1e-12:
                try:                                                # retry at 1e-10
                    return quad(f, a, b, epsabs=QUAD_ATOL, epsrel=QUAD_RTOL, limit=400,
                                points=inside)[0]
                except IntegrationWarning:
                    pass
            return quad(f, a, b, epsabs=QUAD_ATOL, epsrel=QUAD_RTOL_FALLBACK, limit=400,
                        points=inside)[0]

        mid = min(max(s, HALF_PI), self.s1)
        total = 0.0
        if mid < self.s1:          # over ln(pi - s'): the climb near the vertical is resolved
            total = q(lambda w: climbing(math.pi - math.exp(w)) * math.exp(w),
                      math.log(math.pi - self.s1), math.log(math.pi - mid))
        top = min(self.s1, HALF_PI)
        if s < top:
            # where C sin^2 s = 1 a slow launch (C >> 1) turns from u << 1 to u ~ 1
            bend = (math.asin(1.0 / math.sqrt(self.C)),) if self.C > 1 else ()
            total += q(descending, s, top, bend) + log_part(s, top)
        return total

    def xi(self, s):
        return self._integral(s, self._u2, self._u2, lambda a, b: 0.0)

    def eta_drop(self, s):
        """eta(s) - eta1 (Eq. 35-2)."""
        return -self._integral(
            s, lambda x: self._u2(x) / math.tan(x), lambda x: self._u2_minus_1(x) / math.tan(x),
            lambda a, b: math.log(math.sin(b) / math.sin(a)))

    def tau(self, s):
        return self._integral(
            s, lambda x: self.u(x) / math.sin(x), lambda x: self._u_minus_1(x) / math.sin(x),
            lambda a, b: math.log(math.tan(0.5 * b) / math.tan(0.5 * a)))

    def crossing(self, deta, lo, hi):
        """The s in [lo, hi] (on the climbing part) where eta - eta1 = ``deta`` (brentq)."""
        from scipy.optimize import brentq
        return brentq(lambda s: self.eta_drop(s) - deta, lo, hi, xtol=1e-300,
                      rtol=4 * np.finfo(float).eps, maxiter=200)

    def descent_to(self, deta):
        """The s where the descending branch (gamma <= min(gamma1, 0)) reaches eta - eta1 =
        ``deta`` (eta falls monotonically there, to -inf at the vertical, per E6), by brentq
        in ln s; None when it lies beyond s = ``VERTICAL_S`` (the path is then vertical to
        round-off: u = 1 there, and :func:`_vertical` continues it)."""
        from scipy.optimize import brentq
        if self.eta_drop(VERTICAL_S) > deta:
            return None
        f = lambda t: self.eta_drop(math.exp(t)) - deta        # noqa: E731
        t_hi = math.log(min(self.s1, HALF_PI))
        t_lo, step = t_hi - 1.0, 1.0
        while f(t_lo) > 0:
            t_hi, step = t_lo, 2.0 * step
            t_lo = max(t_lo - step, math.log(VERTICAL_S))
        return math.exp(brentq(f, t_lo, t_hi, xtol=1e-300, rtol=4 * np.finfo(float).eps,
                               maxiter=200))


def vertical_descent(u1, deta):
    """Sec. 4.3, the vertical descent (Eqs. 31 at gamma = -pi/2): du/dtau = 1 - u^2,
    deta/dtau = -u, so 1 - u^2 = (1 - u1^2) exp(2 deta) and
    tau = ln((1 + u)/(1 + u1)) - deta, the integral of du/(1 - u^2) written so that it holds
    for u1 <, = or > 1.  ``deta`` = eta - eta1 < 0; returns (u, tau)."""
    u = math.sqrt(-math.expm1(2.0 * deta) + u1 * u1 * math.exp(2.0 * deta))
    return u, math.log((1.0 + u) / (1.0 + u1)) - deta


def vertical_climb(u1, deta_ceiling, deta_stop):
    """Sec. 4.3 (a) then (b): the vertical climb du/dtau = -(1 + u^2), deta/dtau = u, so
    eta - eta1 = ln((1 + u1^2)/(1 + u^2)) / 2 and tau = arctan u1 - arctan u; the apex (u = 0)
    at deta = ln(1 + u1^2)/2, tau = arctan u1; from there the vertical descent from rest
    (:func:`vertical_descent`).  ``deta_ceiling``, ``deta_stop``: the ceiling and the stop
    over eta1.  Returns (u, tau, at_ceiling): at the stop, or at the ceiling when the apex
    lies above it."""
    deta_apex = 0.5 * math.log1p(u1 * u1)
    if deta_apex > deta_ceiling:
        u = math.sqrt((1.0 + u1 * u1) * math.exp(-2.0 * deta_ceiling) - 1.0)
        return u, math.atan(u1) - math.atan(u), True
    u, tau = vertical_descent(0.0, deta_stop - deta_apex)
    return u, math.atan(u1) + tau, False


def _homogeneous(case, pred):
    """Sec. 4 for a homogeneous atmosphere: zero lift only.  Off the vertical Sec. 4.2: u(gamma)
    of Eq. (34) with C from the entry, path and time of Eq. (35) (:class:`ZeroLiftPath`), the
    stop where eta(gamma) reaches the stop altitude (a root of the closed form), or the ceiling
    for a climbing entry whose apex (gamma = 0) lies above it.  Vertically downwards Sec. 4.3
    (:func:`vertical_descent`), which also continues a Sec. 4.2 path once it is vertical to
    round-off (gamma + pi/2 < ``VERTICAL_S``, u = 1).  The deceleration is D/(m g) = u^2
    (Eq. 31-3); u has no interior maximum along the path (du/dgamma = u (sin gamma + u^2) /
    cos gamma from Eq. 33 vanishes only where d2u/dgamma2 = u > 0, the minimum
    "gamma = -arcsin u^2" of Sec. 4.2; on the vertical u tends monotonically to 1), so the
    peak is at the entry or at the stop, whichever has the larger u."""
    G = pred.groups = homogeneous_groups(case)
    if case.E > 0:
        pred.notes.append("no closed form: Sec. 4 has closed forms for zero lift only "
                          "(Sec. 4.2); Sec. 4.4's level flight needs a varying C_L")
        return
    length = 2.0 * case.beta / case.atmosphere.rho0             # V_R^2 / g
    VR, T = math.sqrt(length * case.g0), math.sqrt(length / case.g0)   # V_R, V_R / g
    deta_stop = (case.stop_altitude - case.h1) / length
    u1, h_end = G["u1"], case.stop_altitude
    if case.gamma1 >= HALF_PI:
        pred.section = "4.3"
        xi = 0.0
        u_end, tau, at_ceiling = vertical_climb(u1, (case.ceiling - case.h1) / length,
                                                deta_stop)
        h_end = case.ceiling if at_ceiling else case.stop_altitude
        pred.notes.append("Sec. 4.3 (vertical climb to the apex at u = 0, then vertical "
                          "descent) is exact for the flat model in a homogeneous atmosphere")
    elif case.gamma1 <= -HALF_PI:
        pred.section = "4.3"
        xi, (u_end, tau) = 0.0, vertical_descent(u1, deta_stop)
        pred.notes.append("Sec. 4.3 (vertical descent) is exact for the flat model in a "
                          "homogeneous atmosphere")
    else:
        pred.section = "4.2"
        path = ZeroLiftPath(case.gamma1, u1, G["C"])
        s_end = None
        if case.gamma1 > 0:
            deta_ceiling = (case.ceiling - case.h1) / length
            if path.eta_drop(HALF_PI) > deta_ceiling:        # the apex is above the ceiling
                s_end = path.crossing(deta_ceiling, HALF_PI, path.s1)
                h_end = case.ceiling
                pred.notes.append("Sec. 4.2: the apex lies above the ceiling: the closed form "
                                  "runs to the ceiling, as the simulation does")
        if s_end is None:
            s_end = path.descent_to(deta_stop)
        if s_end is None:                  # vertical to round-off before the stop
            xi, tau = path.xi(VERTICAL_S), path.tau(VERTICAL_S)
            u_end, dtau = vertical_descent(path.u(VERTICAL_S),
                                           deta_stop - path.eta_drop(VERTICAL_S))
            tau += dtau
            G["gamma_final_deg"] = -90.0
            pred.notes.append("Sec. 4.2: the path is vertical to round-off above the stop; "
                              "Sec. 4.3 continues it")
        else:
            xi, tau, u_end = path.xi(s_end), path.tau(s_end), path.u(s_end)
            G["gamma_final_deg"] = math.degrees(s_end - HALF_PI)
        pred.notes.append("Sec. 4.2 (Eqs. 34-35) is exact for the flat model in a homogeneous "
                          "atmosphere: zero lift, constant g and C_D")
    v = pred.values
    v["range"], v["time"], v["V_final"] = xi * length, tau * T, u_end * VR
    at_entry = u1 >= u_end
    v["peak_load"] = max(u1, u_end) ** 2
    v["V_peak"] = max(u1, u_end) * VR
    v["h_peak"] = case.h1 if at_entry else h_end
    v["x_peak"] = 0.0 if at_entry else v["range"]
    v["t_peak"] = 0.0 if at_entry else v["time"]
    pred.notes.append("Sec. 4: the largest deceleration u^2 is at the "
                      + ("entry" if at_entry else "end") + " (u has no interior maximum)")
    if case.stop_speed is not None:
        pred.notes.append("the closed form runs to the stop altitude; stop.speed is not used")
    if v["time"] > case.stop_time:
        pred.notes.append(f"the closed form's flight time ({v['time']:.6g} s) exceeds "
                          "stop.time: the simulation ends earlier")
