"""The closed forms' domain verdicts held to the integrations: a verdict of "inside" promises
the closed form's headline number within ACCURACY (10%) of the spherical model, the truth the
user flies, and Sec. 5.4's inside promises a skip-out as well.  The thresholds of
glidecli/simulation/domain.py were calibrated on the grid of scripts/calibrate_domains.py;
the grids here are offset from it (other speeds, angles, L/D, ballistic coefficients, and a
planet it never saw, Venus), so the test is not fitted to itself.  The four cases of issue 30
(a Mars entry at 5.5 km/s, -8 and -14 deg; the lunar return; the ballistic missile's
Allen-Eggers row) are outside, the failing criterion and its number first in the note."""
import itertools
import math
import pathlib

import pytest

from glidecli.simulation.case import load_case, parse_case
from glidecli.simulation.closed_form import predict
from glidecli.simulation.domain import ACCURACY
from glidecli.simulation.run import run_model

ROOT = pathlib.Path(__file__).resolve().parent.parent
# radius [m], g0 [m/s^2], rho0 [kg/m^3], scale height [m], entry altitude [m]
PLANETS = {"earth": (6371000.0, 9.80665, 1.225, 7200.0, 120000.0),
           "mars": (3389500.0, 3.711, 0.020, 11100.0, 125000.0),
           "venus": (6051800.0, 8.87, 65.0, 15900.0, 250000.0)}


# The zero-lift grid's Venus entries stop at 50 km: their peaks are all above 84 km (two
# scale heights higher), and below 50 km the fall at terminal speed through the dense air
# took ~5,000 s of flight, four fifths of the grid's integration, with no peak in it.  (With
# the stop at the ground instead: the same verdicts, the same closed-form peaks and the same
# spherical peak load and deceleration of every integrated entry, bit for bit.)  The run's
# peak must be an interior maximum, so that no stop cuts a rising load.
ZERO_LIFT_STOP = {"venus": 50000.0}


def _text(planet, h1, V1, gamma, beta, E, stop_time=10800, stop_altitude=0):
    R, g0, rho0, H, _ = PLANETS[planet]
    return (f"planet: {{model: both, radius: {R!r}, g0: {g0!r}}}\n"
            f"atmosphere: {{model: exponential, rho0: {rho0!r}, scale_height: {H!r}}}\n"
            f"vehicle: {{ballistic_coefficient: {beta!r}, lift_to_drag: {E!r}}}\n"
            f"entry: {{altitude: {h1!r}, speed: {V1!r}, flight_path_angle_deg: {gamma!r}}}\n"
            f"stop: {{altitude: {stop_altitude!r}, time: {stop_time}}}\n")


def entry(planet, ratio, gamma, beta, E, stop_altitude=0):
    """An entry at ``ratio`` of the circular speed at the planet's entry altitude."""
    R, g0, _, _, h1 = PLANETS[planet]
    return parse_case(_text(planet, h1, ratio * math.sqrt(g0 * R * R / (R + h1)), gamma,
                            beta, E, stop_altitude=stop_altitude))


def glide(planet, ratio, beta, E, off, dg):
    """A glide entering at ``off`` times the density of Eq. (49)'s equilibrium, at Eq. (50)'s
    inclination plus ``dg`` deg (None where that altitude is below 1 km)."""
    R, g0, rho0, H, _ = PLANETS[planet]
    K_L, h1 = E * rho0 * H / (2.0 * beta), 60000.0
    for _ in range(60):
        V1 = ratio * math.sqrt(g0 * R * R / (R + h1))
        h1 = H * math.log(K_L * V1 * V1 / (g0 * H) / off)
    if h1 < 1000.0:
        return None
    gamma = math.degrees(-(1.0 / E) * 2.0 / (2.0 + V1 * V1 / (g0 * H))) + dg
    return parse_case(_text(planet, h1, V1, min(gamma, 0.0), beta, E, stop_time=30000))


def measured(case, profile="validation", pred=None):
    """{closed form: (inside, error, skipped out)}: error = spherical / closed - 1 of the
    number each verdict is about (the peak load factor; Allen-Eggers' peak deceleration;
    Sec. 5.1's worst of range, flight time and load factor); ``pred``: the case's
    prediction, when the caller has it already."""
    pred = pred or predict(case)
    sph = run_model(case, "spherical", samples=2, profile=profile)
    if case.stop_altitude > 0:
        assert sph.peak_kind == "maximum" and sph.peak["h"] > case.stop_altitude, sph.notes
    v, out = pred.values, {}
    for d in pred.domains:
        if d.name == "Allen-Eggers":
            err = sph.peak["decel"] / pred.allen_eggers["peak_decel"] - 1
        elif d.name == "Sec. 5.1":
            err = max((sph.end["x"] / v["range"] - 1, sph.end["t"] / v["time"] - 1,
                       sph.peak["load"] / v["peak_load"] - 1), key=abs)
        else:
            err = sph.peak["load"] / v["peak_load"] - 1
        out[d.name] = (d.inside, err, sph.terminated_by == "ceiling", d)
    return out


def _hold(cases, least):
    """Every verdict of "inside" on ``cases`` within ACCURACY (and Sec. 5.4's a skip-out);
    at least ``least[name]`` cases inside and some outside for each closed form: the grid
    tests the verdict both ways.  Only the cases with a verdict of "inside" are integrated:
    an "outside" promises nothing (the grid counts it from the prediction alone), and the
    outside cases that must be off are the issue's, integrated below.  (On these grids: 172
    of the 360 zero-lift entries, 28 of the 270 skips, 20 of the 132 glides; the same
    assertions as when every case was integrated, at a third of the cost.)"""
    inside, outside, broken = {}, {}, []
    for point, case in cases:
        if case is None:
            continue
        pred = predict(case)
        for d in pred.domains:
            (inside if d.inside else outside)[d.name] = \
                (inside if d.inside else outside).get(d.name, 0) + 1
        if not any(d.inside for d in pred.domains):
            continue
        for name, (ok, err, skipped, d) in measured(case, pred=pred).items():
            if ok and (abs(err) > ACCURACY or (name == "Sec. 5.4" and not skipped)):
                broken.append((point, name, f"{100 * err:+.1f}%", skipped, d.sentence()))
    assert not broken, broken[:5]
    for name, n in least.items():
        assert inside.get(name, 0) >= n and outside.get(name, 0) > 0, (name, inside, outside)


@pytest.mark.slow        # 360 entries, 172 integrated
def test_zero_lift_verdicts_hold_on_an_offset_grid():
    grid = itertools.product(("earth", "mars", "venus"), (0.4, 0.8, 0.95, 1.1, 1.35),
                             (-4, -6.5, -10, -15, -22, -33, -50, -72), (120, 800, 5000))
    _hold(((p, entry(*p, 0.0, ZERO_LIFT_STOP.get(p[0], 0))) for p in grid),
          {"Sec. 5.3": 40, "Allen-Eggers": 15})


@pytest.mark.slow        # 270 lifting entries, 28 integrated
def test_skip_verdicts_hold_on_an_offset_grid():
    grid = itertools.product(("earth", "mars", "venus"), (0.6, 0.8, 0.95, 1.1, 1.3),
                             (-3, -5, -8, -12, -20, -32), (250,), (0.5, 1.0, 2.0))
    _hold(((p, entry(*p)) for p in grid), {"Sec. 5.4": 5})


@pytest.mark.slow        # 144 glides (132 above ground), 20 integrated
def test_glide_verdicts_hold_on_an_offset_grid():
    grid = itertools.product(("earth", "mars"), (0.07, 0.15, 0.25, 0.35), (1000,),
                             (3.0, 6.0, 15.0), (0.96, 1.0, 1.06), (0.0, -0.5))
    _hold(((p, glide(*p)) for p in grid), {"Sec. 5.1": 10})


MARS = ("planet: {model: both, radius: 3389500, g0: 3.711}\n"
        "atmosphere: {model: exponential, rho0: 0.020, scale_height: 11100}\n"
        "vehicle: {ballistic_coefficient: 200}\n"
        "entry: {altitude: 125000, speed: 5500, flight_path_angle_deg: %s}\n")


@pytest.mark.parametrize("case,form,first", [
    (parse_case(MARS % -8), "Sec. 5.3", "turns the path between the entry and the peak"),
    (parse_case(MARS % -8), "Allen-Eggers", "turns the path between the entry and the peak"),
    (parse_case(MARS % -14), "Sec. 5.3", "turns the path between the entry and the peak"),
    (load_case(ROOT / "examples" / "lunar_return.yaml"), "Sec. 5.4",
     "turns the path by -2.9 deg before the peak"),
    (load_case(ROOT / "examples" / "ballistic_missile.yaml"), "Allen-Eggers",
     "turns the path between the entry and the peak"),
    (load_case(ROOT / "examples" / "capsule.yaml"), "Sec. 5.3", "turns the path"),
], ids=["mars-8", "mars-8-AE", "mars-14", "lunar_return", "ballistic_missile-AE", "capsule"])
def test_the_cases_of_the_issue_are_outside_and_the_note_says_why_first(case, form, first):
    """Each is off by more than 10% (measured: Mars -8 deg -96%, -14 deg -30%, the lunar
    return -66%, the missile's Allen-Eggers +30%, the capsule +85%), each is called outside,
    and its note
    names the failing criterion, with its number, right after the verdict."""
    inside, err, _, d = measured(case, profile="tight_dimensional")[form]
    assert abs(err) > ACCURACY and inside is False, (err, d.sentence())
    head = f"{form} is outside its domain: "
    sentence = d.sentence()
    assert sentence.startswith(head) and first in sentence.split("; ")[0], sentence
    assert any(ch.isdigit() for ch in sentence.split("; ")[0]), sentence


def test_the_ballistic_missile_potential_energy_is_named():
    """Allen-Eggers neglects the potential energy released before the peak, 2 g0 (h1 - h*) /
    V1^2 = 2 * 9.80665 * (100000 - 9077.26) / 3600^2 = 0.1376: named, beyond its limit."""
    case = load_case(ROOT / "examples" / "ballistic_missile.yaml")
    d = {x.name: x for x in predict(case).domains}["Allen-Eggers"]
    expected = 2 * 9.80665 * (100000 - predict(case).allen_eggers["h_peak"]) / 3600 ** 2
    assert abs(expected - 0.1376) < 1e-3
    assert f"(V1^2/2) = {expected:.3g} (limit: at most 0.05)" in d.sentence()


@pytest.mark.parametrize("path,form", [("jet_transport.yaml", "Sec. 5.1")])
def test_an_example_inside_keeps_the_promise(path, form):
    inside, err, _, d = measured(load_case(ROOT / "examples" / path), "tight_dimensional")[form]
    assert inside is True and abs(err) <= ACCURACY, (err, d.sentence())


def test_a_steep_fast_entry_is_inside_and_holds():
    case = entry("earth", 0.95, -60, 1000, 0.0)
    for name, (inside, err, _, d) in measured(case, "tight_dimensional").items():
        assert inside is True and abs(err) <= ACCURACY, (name, err, d.sentence())


def test_the_sec53_time_integrand_is_eq66_bit_for_bit():
    """closed_form's Sec. 5.3 time quadratures evaluate Eq. (66) at one float through a lean
    path (solver.reentry.energy_of): it gives solver.reentry.energy's floats exactly (the
    same ufuncs on the same numbers; one library, so compared bit for bit), on both sides of
    its asymptotic range, at the entry's (tiny pi) and deep in the air, for C of either
    sign."""
    import numpy as np

    from glidecli.solver import reentry as r53

    rng = np.random.default_rng(66)
    for C in (-3.7, -1e-3, 0.0, 2.5e-4, 1.3, 47.0, 3e4):
        energy = r53.energy_of(C)
        for pi in np.concatenate([10 ** rng.uniform(-14, 2.3, 400), [50.0, 50.5, 1e-300]]):
            expected = float(r53.energy(float(pi), C))
            got = energy(float(pi))
            assert got == expected or (math.isnan(got) and math.isnan(expected)), (C, pi)
