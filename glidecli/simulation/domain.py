"""Whether a case lies inside the domain where each of the report's closed forms holds, and
what a verdict of "inside" promises: the closed form's headline number within
:data:`ACCURACY` (10%) of the full equations over a spherical Earth, which is the truth the
user flies.  Each criterion is a nondimensional group derived from what the closed form
neglects, computed along the closed form's own path, with a threshold calibrated on a grid of
cases (``scripts/calibrate_domains.py``; the numbers quoted below are its) and verified on
an offset grid with a planet the calibration never saw (``tests/test_domains.py``).

The spherical equations (:mod:`glidecli.motion.planet`) turn the path by
V dgamma/dt = L/m - (g - V^2/r) cos gamma: gravity net of the centrifugal term, g - V^2/r,
which is positive below circular speed (it steepens the path) and negative above it (it
flattens it, and lifts a shallow entry back out).  Along the tangent, gravity releases the
potential energy g (h1 - h) on the way down.

- **Sec. 5.3** (zero lift, a straight path at gamma1, gravity kept along it).  Its peak
  deceleration is (alpha + 1) |sin gamma|, proportional to |sin gamma| at the peak, so what the
  straight path costs is the relative change of |sin gamma| that the turn causes on the way
  from the entry to the peak: with dgamma/dh = (g - V^2/r) cos gamma / (V^2 |sin gamma|),
  ``turn`` = cot^2|gamma1| int_h^{h1} (g(h')/V(h')^2 - 1/r) dh', V the closed form's own
  speed (Eq. 69), its largest magnitude for h from h1 down to the peak h*.  Criteria:
  u1^2 >= 10 (the report's u^2 >> 1) and |turn| <= :data:`SEC53_TURN` = 0.08.
  Calibration grid: 224 cases inside, the worst 8.1% off (the error is about 0.84 turn).
- **Allen-Eggers** (zero lift, straight, gravity free): its peak deceleration is proportional
  to V^2 |sin gamma| at the peak, so besides the turn (on its own path, V = V1 exp(-(K_B/2)
  (sigma - sigma1))) it misses the potential energy released before the peak, relative to
  the entry's kinetic energy: ``potential`` = g0 (h1 - h*) / (V1^2 / 2).  To first order the
  error is the sum of the two (fitted: 0.91 turn + 0.96 potential).  Criteria: u1^2 >= 10,
  |turn| <= :data:`AE_TURN` = 0.05, potential <= :data:`AE_POTENTIAL` = 0.05.  Calibration
  grid: 94 cases inside, the worst 7.2% off.
- **Sec. 5.4** (lift; gravity and the centrifugal term neglected, Eqs. 87-88).  The
  neglected term turns the path before the peak by
  dgamma_g = int (g/g0 - u^2 lambda / r) cos gamma / u dtau along the closed form's path
  (Eqs. 88, 90, 92), which acts like a change of the entry angle: ``turn`` =
  k dgamma_g / |gamma1| with k = d ln n / d ln |gamma1| the sensitivity of Eq. (98)'s peak
  (large at shallow entries).  Over the whole skip the same term decides whether the vehicle
  comes back out at all: ``exit`` = dgamma_g(gamma1 -> -gamma1) / (2 |gamma1|), gravity's net
  turn over the lift's.  Criteria: the path clears the ground (K_L > 1 + C, E21: the
  selection), |turn| <= :data:`SKIP_TURN` = 0.08, potential <= :data:`SKIP_POTENTIAL` =
  0.05, |exit| <= :data:`SKIP_EXIT` = 0.15.  Calibration grid: 29 cases inside, the worst
  6.2% off, each skipping out (where the vehicle fell back, exit was at least 0.2).  The
  range and the time of the skip are not promised (up to 26% off inside).
- **Sec. 5.1** (the quasi-equilibrium glide over a flat Earth, lift = weight, a shallow
  path).  On the sphere lift = m (g - V^2/r): the centrifugal term V1^2/(g r1) must be small
  (:data:`GLIDE_CENTRIFUGAL`), and the entry must be on the *spherical* equilibrium, or its
  first transient is the peak (:data:`GLIDE_MISMATCH`); the glide's inclination, up to 1/E
  (Eq. 50), shallow (:data:`GLIDE_INCLINATION`); the entry angle near Eq. (50)'s gamma50, or
  the phugoid swings the density by u1 |gamma1 - gamma50| (its altitude swing V dgamma /
  omega over H, omega = sqrt(g/H)) (:data:`GLIDE_PHUGOID`); and no climb above the run's
  ceiling (an excess of lift, an entry shallower than gamma50, or a phugoid that swings more
  than the glide sinks in half its period, pi u1 |gamma50| scale heights): a run that climbs
  through the ceiling ends there (:data:`GLIDE_CLIMB`).  The first three limits are weighed
  against the glide's altitude span in scale heights (up to one).  Range, flight time and
  peak load factor: calibration grid 87 cases inside, the worst 6.8% off.

Where a group cannot be evaluated, its criterion fails (the verdict is then "outside").
The note names the failing criteria first, each with its number and its limit.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

ACCURACY = 0.10            # what "inside" promises, against the spherical model
MIN_U1_SQUARED = 10.0      # u^2 >> 1 (Sec. 5.3)
SEC53_TURN = 0.08          # |relative change of sin gamma| between the entry and the peak
AE_TURN = 0.05
AE_POTENTIAL = 0.05        # g0 (h1 - h*) / (V1^2 / 2)
SKIP_TURN = 0.08           # k dgamma_g / |gamma1| before the peak of Eq. (98)
SKIP_POTENTIAL = 0.05
SKIP_EXIT = 0.15           # gravity's net turn over the whole skip / (2 |gamma1|)
GLIDE_CENTRIFUGAL = 0.1    # V1^2 / (g r1)
GLIDE_INCLINATION = 0.25   # 1/E [rad]: the shallow path
GLIDE_MISMATCH = 0.04      # |K_L u1^2 sigma1 - 1|
GLIDE_PHUGOID = 0.08       # u1 |gamma1 - gamma50|
GLIDE_CLIMB = 0.005        # + (ceiling - h1)/H: the climb that ends the run at the ceiling
PROMISES = {"5.3": "its peak load factor", "Allen-Eggers": "its peak deceleration",
            "5.4": "its peak load factor (Eq. 98), and the vehicle skips out",
            "5.1": "its range, flight time and load factor"}


@dataclass
class Criterion:
    """One criterion: ``text`` names the group and gives its value; ``limit`` its threshold
    in words; ``holds`` True, False, or None (it could not be evaluated: a failure)."""
    text: str
    limit: str
    holds: bool | None

    def sentence(self):
        if self.holds is None:
            return f"{self.text} (could not be evaluated)"
        return f"{self.text} (limit: {self.limit})" if self.limit else self.text


@dataclass
class Domain:
    """The verdict for one closed form: ``inside`` True, False, or None (nothing to judge),
    and the reasons, in words, the failing criteria first."""
    name: str
    inside: bool | None
    reasons: list = field(default_factory=list)
    promise: str = ""

    def sentence(self):
        if self.inside is None:
            head = f"{self.name}: domain not judged"
        elif self.inside:
            head = f"{self.name} is inside its domain" + (f" ({self.promise})"
                                                           if self.promise else "")
        else:
            head = f"{self.name} is outside its domain"
        return head + (": " + "; ".join(self.reasons) if self.reasons else "")


def verdict(name, key, criteria):
    """The :class:`Domain` of ``criteria``: inside when every one holds; failures first."""
    failing = [c for c in criteria if not c.holds]
    reasons = [c.sentence() for c in failing] + [c.sentence() for c in criteria if c.holds]
    promise = (f"{PROMISES[key]} measured within {100 * ACCURACY:g}% of the spherical model "
               "where these criteria hold")
    return Domain(name, not failing, reasons, promise)


def gravity_at(case, h):
    """g0 (R / (R + h))^2 [m/s^2], the spherical model's gravity."""
    return case.g0 * (case.radius / (case.radius + h)) ** 2


TURN_SAMPLES = 2001          # altitudes between the entry and the peak


def straight_path_turn(case, h_peak, speed):
    """The relative change of |sin gamma| that gravity net of the centrifugal term causes on
    the way from the entry down to the peak at ``h_peak``, on a straight path whose speed is
    ``speed(h)`` (h an array).  From dgamma/dh = (g - V^2/r) cos gamma / (V^2 |sin gamma|),
    at each altitude h above the peak: cot^2|gamma1| (int_h^{h1} g/V^2 dh' -
    ln((R + h1)/(R + h))).  Returned is the value of largest magnitude on the way: a path
    that first flattens above circular speed and then steepens as it slows is not straight,
    though the two may cancel at the peak.  Positive: the real path steepens.  Trapezoid
    rule on :data:`TURN_SAMPLES` altitudes, quadratically denser towards the peak."""
    import numpy as np

    if not h_peak < case.h1:
        return 0.0
    # from h1 down to the peak, denser towards the peak (where V and the density change on
    # the scale height), whatever the height of the entry
    h = h_peak + (case.h1 - h_peak) * (1.0 - np.linspace(0.0, 1.0, TURN_SAMPLES)) ** 2
    f = gravity_at(case, h) / speed(h) ** 2
    if not np.all(np.isfinite(f)):
        raise ArithmeticError("the closed form's speed vanishes before its peak")
    gravity = np.concatenate(([0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * -np.diff(h))))
    turn = (gravity - np.log((case.radius + case.h1) / (case.radius + h))) \
        / math.tan(abs(case.gamma1)) ** 2
    return float(turn[np.argmax(np.abs(turn))])


def potential_energy(case, h_peak):
    """g0 (h1 - h*) / (V1^2 / 2): the potential energy released before the peak, over the
    entry's kinetic energy."""
    return 2.0 * case.g0 * max(case.h1 - h_peak, 0.0) / case.V1 ** 2


def skip_turn(case, pred, gamma_end):
    """dgamma_g [rad]: the turn that gravity net of the centrifugal term (which Sec. 5.4
    neglects) would cause along the closed form's skip path from gamma1 to ``gamma_end``,
    int (g/g0 - u^2 lambda / r) cos gamma / u dtau with dtau = dgamma / (K_L sigma u)
    (Eq. 88), K_L sigma of Eq. (90), u of Eq. (92), h = lambda ln(K_L / (K_L sigma)); the
    gravity and the centrifugal parts are integrated apart (each positive)."""
    from .integrals import skip_time

    G, H = pred.groups, case.atmosphere.H
    K_L, g1 = G["K_L"], case.gamma1
    s = K_L * math.exp(-G["eta1"])

    def radius(ks):
        return case.radius + H * math.log(K_L / ks)

    def gravity(gam, u, ks):
        return case.radius ** 2 / radius(ks) ** 2 * math.cos(gam) / u

    def centrifugal(gam, u, ks):
        return u * H / radius(ks) * math.cos(gam)

    return (skip_time(g1, g1, gamma_end, s, case.E, G["u1"], weight=gravity, rtol=1e-6)
            - skip_time(g1, g1, gamma_end, s, case.E, G["u1"], weight=centrifugal, rtol=1e-6))


def skip_sensitivity(case, pred):
    """k = d ln n / d ln |gamma1| of Eq. (98)'s peak at fixed K_L sigma1 and E (central
    difference)."""
    from ..solver import skip as s54

    s = pred.groups["K_L"] * math.exp(-pred.groups["eta1"])
    g1, d = case.gamma1, 1e-4 * abs(case.gamma1)

    def n(g):
        return math.log(float(s54.total_acceleration_max(g, case.E, s)))
    return (n(g1 - d) - n(g1 + d)) / (2.0 * d) * abs(g1)


def _u1_criterion(u1):
    return Criterion(f"u1^2 = {u1 * u1:.3g}", f"at least {MIN_U1_SQUARED:g}, u^2 >> 1",
                     u1 * u1 >= MIN_U1_SQUARED)


def _guarded(make):
    """``make()`` -> Criterion, or a failed one when its group cannot be evaluated."""
    try:
        return make()
    except (ArithmeticError, ValueError) as err:
        return Criterion(f"a domain group: {err}", "", None)


def _turn_criterion(case, h_peak, speed, limit):
    turn = straight_path_turn(case, h_peak, speed)
    return Criterion(f"gravity net of the centrifugal term turns the path between the entry "
                     f"and the peak: |sin gamma| changes by up to {100 * turn:+.3g}%",
                     f"at most {100 * limit:g}% either way", abs(turn) <= limit)


def _potential_criterion(case, h_peak, limit):
    pot = potential_energy(case, h_peak)
    return Criterion(f"the potential energy released before the peak, g0 (h1 - h*) / "
                     f"(V1^2/2) = {pot:.3g}", f"at most {limit:g}", pot <= limit)


def ballistic(case, pred):
    """[Domain] of Sec. 5.3 and Allen-Eggers (zero lift)."""
    import numpy as np

    from ..solver import reentry as r53

    G, H, g0 = pred.groups, case.atmosphere.H, case.g0
    K_B, u1 = G["K_B"], G["u1"]
    out = []
    if pred.section == "5.3":
        C = G["C"]

        def speed53(h):
            return np.sqrt(2.0 * r53.energy(K_B * np.exp(-h / H), C) * H * g0)
        out.append(verdict("Sec. 5.3", "5.3", [
            _u1_criterion(u1),
            _guarded(lambda: _turn_criterion(case, pred.values["h_peak"], speed53,
                                             SEC53_TURN))]))
    ae = pred.allen_eggers
    if ae:
        sig1 = math.exp(-case.h1 / H)

        def speed_ae(h):
            return case.V1 * np.exp(-0.5 * K_B * (np.exp(-h / H) - sig1))
        out.append(verdict("Allen-Eggers", "Allen-Eggers", [
            _u1_criterion(u1),
            _guarded(lambda: _turn_criterion(case, ae["h_peak"], speed_ae, AE_TURN)),
            _potential_criterion(case, ae["h_peak"], AE_POTENTIAL)]))
    return out


def skip(case, pred):
    """The Domain of Sec. 5.4."""
    from ..solver import skip as s54

    g1 = case.gamma1
    s = pred.groups["K_L"] * math.exp(-pred.groups["eta1"])
    g_star = float(s54.max_acceleration_inclination(g1, case.E, s))

    def turn():
        dg = skip_turn(case, pred, g_star)
        value = skip_sensitivity(case, pred) * dg / abs(g1)
        return Criterion(f"gravity net of the centrifugal term (neglected) turns the path "
                         f"by {math.degrees(dg):+.3g} deg before the peak, which moves "
                         f"Eq. (98)'s peak by about {100 * value:+.3g}% (k dgamma/|gamma1|)",
                         f"at most {100 * SKIP_TURN:g}% either way", abs(value) <= SKIP_TURN)

    def exit_turn():
        dg = skip_turn(case, pred, -g1)
        value = dg / (2.0 * abs(g1))
        return Criterion(f"over the whole skip it turns the path by {math.degrees(dg):+.3g} "
                         f"deg, {value:+.3g} of the lift's 2|gamma1|",
                         f"at most {SKIP_EXIT:g} either way", abs(value) <= SKIP_EXIT)

    return verdict("Sec. 5.4", "5.4", [
        _guarded(turn), _potential_criterion(case, pred.values["h_peak"], SKIP_POTENTIAL),
        _guarded(exit_turn),
        Criterion("the skip path clears the ground (K_L > 1 + C, E21)", "", True)])


def _spanned(limit, span):
    return (f"at most {limit:g}" if span == 1.0 else
            f"at most {limit * span:.3g}: {limit:g} times the glide's span of {span:.3g} "
            "scale heights")


def glide(case, pred):
    """The Domain of Sec. 5.1."""
    G = pred.groups
    E, u1 = case.E, G["u1"]
    r1 = case.radius + case.h1
    centrifugal = case.V1 ** 2 / (gravity_at(case, case.h1) * r1)
    mismatch = G["K_L"] * u1 ** 2 * math.exp(-G["eta1"]) - 1.0
    gamma50 = -(1.0 / E) * 2.0 / (2.0 + u1 * u1)             # Eq. (50)
    phugoid = u1 * abs(case.gamma1 - gamma50)
    # the spherical equilibrium is K_L u^2 sigma = 1 - V^2/(g r): excess lift there, or an
    # entry shallower than Eq. (50), starts a climb, which ends the run at the ceiling
    excess = (1.0 + mismatch) / (1.0 - min(centrifugal, 0.5)) - 1.0
    # ... and so does a phugoid whose swing exceeds what the glide sinks in half its period
    # (pi sqrt(H/g) in an exponential atmosphere: pi u1 |gamma50| scale heights)
    rebound = abs(excess) + phugoid - math.pi * u1 * abs(gamma50)
    climb = max(excess, u1 * (case.gamma1 - gamma50), rebound)
    room = GLIDE_CLIMB + (case.ceiling - case.h1) / case.atmosphere.H
    # a glide over less than a scale height is a difference of nearly equal speeds: each
    # perturbation is weighed against its altitude span (in scale heights, up to one)
    span = min(1.0, (case.h1 - case.stop_altitude) / case.atmosphere.H)
    return verdict("Sec. 5.1", "5.1", [
        Criterion(f"the centrifugal term V1^2/(g r1) = {centrifugal:.3g} (lift = weight on "
                  "the flat Earth only)", _spanned(GLIDE_CENTRIFUGAL, span),
                  centrifugal <= GLIDE_CENTRIFUGAL * span),
        Criterion(f"the glide's inclination, up to 1/E = {1.0 / E:.3g} rad (Eq. 50; the "
                  "shallow path)", f"at most {GLIDE_INCLINATION:g}",
                  1.0 / E <= GLIDE_INCLINATION),
        Criterion(f"the entry is off the spherical equilibrium glide (Eq. 49 with lift = "
                  f"m (g - V^2/r)): K_L u1^2 sigma1 / (1 - V1^2/(g r1)) - 1 = {excess:+.3g}",
                  _spanned(GLIDE_MISMATCH, span) + " either way",
                  abs(excess) <= GLIDE_MISMATCH * span),
        Criterion(f"the entry angle is off Eq. (50)'s {math.degrees(gamma50):.3g} deg: the "
                  f"phugoid's density swing u1 |gamma1 - gamma50| = {phugoid:.3g}",
                  _spanned(GLIDE_PHUGOID, span), phugoid <= GLIDE_PHUGOID * span),
        Criterion(f"the climb from the entry, in scale heights (the excess lift over the "
                  "spherical equilibrium, u1 (gamma1 - gamma50) when shallower than Eq. (50), "
                  f"or the phugoid's swing beyond the glide's sink) = {climb:+.3g}",
                  f"at most {room:.3g}: {GLIDE_CLIMB:g} plus the ceiling's height over the "
                  "entry in scale heights, or the run ends at the ceiling", climb <= room)])


def judge(case, pred):
    """[Domain] for the closed forms the prediction used (possibly none)."""
    section = pred.section
    if section == "5.3" or pred.allen_eggers:
        return ballistic(case, pred)
    if section == "5.4":
        return [skip(case, pred)]
    if section == "5.1":
        return [glide(case, pred)]
    if section in ("4.2", "4.3"):
        return [Domain(f"Sec. {section}", True, [
            "exact for the flat model in a homogeneous atmosphere (a statement about the flat "
            "model: the spherical one differs by sph/flat-1)"])]
    return []
