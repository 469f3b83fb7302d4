"""The second_order column in the us1976 atmosphere (glidecli.simulation.second_order): its
scale height, the secant one of the standard over the theory's own peak -+ H, is continuous in
the entry angle where the peak crosses a layer boundary (the local one jumped 7% there), its
iteration converges, and its peak load and heat flux hold against the spherical integration
(the numbers glidecli/data/SIMULATE.md quotes)."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from glidecli.motion.atmospheres import R0_1976, US1976_LAYERS, Atmosphere
from glidecli.simulation.case import parse_case
from glidecli.simulation.run import run_model
from glidecli.simulation.second_order import predict_second_order

ROOT = Path(__file__).parents[1]
CAPSULE = (ROOT / "examples" / "capsule_us1976.yaml").read_text()
# the layer boundaries of the standard, geometric altitude [m]
BOUNDARIES = [R0_1976 * z / (R0_1976 - z) for z, _, _ in US1976_LAYERS[1:]]


def capsule(gamma_deg: float):
    """examples/capsule_us1976.yaml (L/D 0.3, m/(C_D S) 231 kg/m^2, 7.4 km/s from 85 km) at
    another entry angle, with a 1 m nose radius for the heat flux."""
    text = CAPSULE.replace("flight_path_angle_deg: -3}", f"flight_path_angle_deg: {gamma_deg!r}}}")
    text = text.replace("lift_to_drag: 0.3}", "lift_to_drag: 0.3, nose_radius: 1.0}")
    assert str(gamma_deg) in text and "nose_radius" in text
    return parse_case(text, "capsule_us1976.yaml")


def vehicle(V, gamma_deg, E, h1, beta=300.0):
    return parse_case(
        f"atmosphere: {{model: us1976}}\nvehicle: {{ballistic_coefficient: {beta!r}, "
        f"lift_to_drag: {E!r}, nose_radius: 1.0}}\nentry: {{altitude: {h1!r}, speed: {V!r}, "
        f"flight_path_angle_deg: {gamma_deg!r}}}\nstop: {{altitude: 0}}\n", "<us1976>")


def lifting(gamma_deg: float):
    """A lifting vehicle over us1976: L/D 1, m/(C_D S) 300 kg/m^2, 7.4 km/s from 85 km."""
    return vehicle(7400.0, gamma_deg, 1.0, 85000.0)


def _sph_load(case) -> float:
    return float(run_model(case, "spherical", samples=2, profile="validation").peak["load"])


# --------------------------------------------------------------------------- continuity
# Entry angles [deg] where the theory's peak crosses a layer boundary of the standard (found
# by Brent's method on its peak altitude), and where the local scale height's iteration
# jumped (between the two angles 1e-3 deg apart around these: 9.51 -> 10.20 g for the capsule
# at -6.489 deg, +7%; -6.3% at -4.816 deg; the lifting vehicle +7.0% at -8.3035 deg).
# (The 32.16 km boundary, crossed at -29.468 and -35.074 deg, behaves alike: not repeated.)
PEAK_CROSSINGS = [(capsule, -4.80542, 51412.5), (capsule, -6.60335, 47350.1),
                  (lifting, -8.28505, 51412.5), (lifting, -10.64997, 47350.1)]
OLD_JUMPS = [(capsule, -4.8163, None), (capsule, -6.4890, None), (lifting, -8.3035, None)]
STEP_DEG = 1e-3


@pytest.mark.parametrize("make, gamma_deg, boundary", PEAK_CROSSINGS + OLD_JUMPS)
def test_the_peak_load_is_continuous_across_a_layer_boundary(make, gamma_deg, boundary):
    """Across 1e-3 deg the second-order peak load moves by less than 1e-3 and by at most
    twice the spherical integration's own step (measured 1.09 to 1.15 times it: the slope of a
    smooth theory); the local scale height's moved by 6-7% at the OLD_JUMPS."""
    a, b = (make(gamma_deg - 0.5 * STEP_DEG), make(gamma_deg + 0.5 * STEP_DEG))
    sa, sb = predict_second_order(a), predict_second_order(b)
    if boundary is not None:        # the peak does cross it, where the local H jumps
        assert sa.values["h_peak"] < boundary < sb.values["h_peak"]
        atm = Atmosphere("us1976")
        local = [-1.0 / atm.dlog_density(boundary + d) for d in (-1.0, 1.0)]
        assert abs(local[1] / local[0] - 1) > 0.02
    step = abs(math.log(sb.values["peak_load"] / sa.values["peak_load"]))
    physical = abs(math.log(_sph_load(b) / _sph_load(a)))
    assert step < 1e-3 and step <= 2.0 * physical, (step, physical)


# --------------------------------------------------------------------------- the iteration
def test_the_scale_height_is_the_fixed_point_of_the_secant_at_the_peak():
    """us1976_fixed_point's H reproduces itself: the secant scale height over the peak of the
    solution with that H is H again (to 1e-6); the exponential atmosphere's secant is its H."""
    from glidecli.simulation import second_order as so

    assert so.us1976_scale_height(Atmosphere("exponential", 1.225, 7200.0), 40000.0,
                                  7200.0) == pytest.approx(7200.0, rel=1e-12)
    case = capsule(-3.0)
    H, residual, steps = so.us1976_fixed_point(case)
    assert residual <= so.US1976_TOL * H and 2 <= steps <= so.US1976_MAX_ITERATIONS
    sc, traj = so._solve_case(case, so.scales(case, H))
    peak = so._largest(case, sc, traj, "peak", "decel")
    assert so.us1976_scale_height(case.atmosphere, peak["h"], H) == pytest.approx(H, rel=2e-6)
    out = predict_second_order(case)
    assert out.solution[0].H == H
    assert any(f"H = {H:.6g} m (converged in {steps} steps" in n for n in out.notes)


def test_an_iteration_that_does_not_converge_is_a_note_not_a_number(monkeypatch):
    from glidecli.simulation import second_order as so

    monkeypatch.setattr(so, "US1976_MAX_ITERATIONS", 1)
    out = predict_second_order(capsule(-3.0))
    assert not out.evaluated and math.isnan(out.values["peak_load"])
    assert any("no solution: the us1976 scale height did not converge in 1 steps" in n
               for n in out.notes)


# --------------------------------------------------------------------------- accuracy
# Inside Chapman's second assumption (|(L/D) tan gamma| <= 0.1 to the peak, an interior
# peak): the capsule from -1 to -18 deg, the lifting vehicle at -2, -3, -5 deg, and seven
# entries from 80-86 km (4 to 7.8 km/s, L/D 0 and 0.3, m/(C_D S) 300 kg/m^2).
SEVEN = [(7400, -3, 0.3, 85000), (7400, -3, 0.0, 85000), (7800, -1.5, 0.0, 86000),
         (6000, -10, 0.0, 86000), (7000, -20, 0.3, 86000), (7800, -5, 0.3, 86000),
         (4000, -30, 0.0, 80000)]


@pytest.fixture(scope="module")
def us1976_sweep():
    cases = [capsule(g) for g in (-1.0, -2.0, -3.0, -5.0, -8.0, -12.0, -18.0)]
    cases += [lifting(g) for g in (-2.0, -3.0, -5.0)]
    cases += [vehicle(*c) for c in SEVEN]
    out = []
    for case in cases:
        so = predict_second_order(case)
        sph = run_model(case, "spherical", samples=2, profile="validation")
        out.append((case, so, so.values["peak_load"] / sph.peak["load"] - 1,
                    so.values["heat_peak"] / sph.heat_peak["flux"] - 1,
                    so.values["h_peak"] - sph.peak["h"]))
    return out


@pytest.mark.slow        # 17 spherical integrations (the sweep, shared with the next test)
def test_us1976_against_the_spherical_integration(us1976_sweep):
    """The 17 entries: peak load within 6% (worst 5.95%, the capsule at -12 deg; the local
    scale height's was 7.37% at -8 deg), peak heat flux within 7.5% (worst 7.22%), the peak's
    altitude within 1.5 km; the verdict not judged (the map is exponential)."""
    worst_load = worst_heat = worst_h = 0.0
    for _case, so, load, heat, dh in us1976_sweep:
        assert so.evaluated and so.inside is None and so.peak_interior
        assert "measured in the exponential atmosphere" in so.reasons[0]
        assert so.lift_tangent <= 0.11         # the seven's -20 deg, L/D 0.3 entry: 0.110
        worst_load, worst_heat = max(worst_load, abs(load)), max(worst_heat, abs(heat))
        worst_h = max(worst_h, abs(dh))
    assert 0.05 < worst_load <= 0.06 and 0.065 < worst_heat <= 0.075 and worst_h <= 1500.0


@pytest.mark.slow        # the sweep above
def test_the_docs_quote_the_measured_us1976_numbers(us1976_sweep):
    text = (ROOT / "glidecli" / "data" / "SIMULATE.md").read_text(encoding="utf-8")
    start = text.index("The us1976 atmosphere is taken as exponential with the standard's")
    paragraph = text[start:text.index("\n\n", start)]
    loads = [abs(r[2]) for r in us1976_sweep]
    heats = [abs(r[3]) for r in us1976_sweep]
    for quoted in (f"{len(us1976_sweep)} entries", f"{100 * max(loads):.1f}% of the spherical "
                   "peak load", f"{100 * max(heats):.1f}% of the peak heat flux",
                   f"rms {100 * math.sqrt(sum(x * x for x in loads) / len(loads)):.1f}%"):
        assert quoted in paragraph.replace("\n", " "), quoted
