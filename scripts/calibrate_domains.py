"""The calibration grid of the closed forms' domains (glidecli/simulation/domain.py): for each
case, the closed form's headline number against the spherical model, the domain groups, and
the verdict; at the end, per closed form, how many cases are called inside and the worst
error among them.  tests/test_domains.py checks the verdicts on a different (offset) grid.

    .venv/bin/python scripts/calibrate_domains.py [--jsonl FILE]
"""
from __future__ import annotations

import argparse
import itertools
import json
import math
import sys

from glidecli.simulation.case import parse_case
from glidecli.simulation.closed_form import predict
from glidecli.simulation.run import run_model

# radius [m], g0 [m/s^2], rho0 [kg/m^3], H [m], entry altitude [m]
PLANETS = {"earth": (6371000.0, 9.80665, 1.225, 7200.0, 120000.0),
           "mars": (3389500.0, 3.711, 0.020, 11100.0, 125000.0)}
BALLISTIC = dict(planet=("earth", "mars"), ratio=(0.3, 0.5, 0.7, 0.9, 1.0, 1.2, 1.5),
                 gamma=(-3, -5, -8, -12, -18, -27, -40, -60, -85), beta=(50, 300, 2000, 10000),
                 E=(0.0,))
LIFTING = dict(planet=("earth", "mars"), ratio=(0.5, 0.7, 0.9, 1.0, 1.2, 1.4),
               gamma=(-2, -4, -6.5, -10, -15, -25, -40), beta=(100, 1000), E=(0.3, 0.8, 1.5))
# glides: entry on Eq. (49) times ``off``, at Eq. (50)'s angle plus ``dg`` [deg]
GLIDING = dict(planet=("earth", "mars"), ratio=(0.05, 0.1, 0.2, 0.3, 0.4), beta=(300, 30000),
               E=(1.5, 4.0, 10.0, 20.0), off=(0.9, 0.97, 1.0, 1.03), dg=(0.5, 0.0, -0.3, -1.0))


def case_for(planet, ratio, gamma, beta, E, h1=None):
    """An entry at ``ratio`` of the circular speed at the entry altitude."""
    R, g0, rho0, H, h_default = PLANETS[planet]
    h1 = h_default if h1 is None else h1
    V1 = ratio * math.sqrt(g0 * R * R / (R + h1))
    return parse_case(f"planet: {{model: both, radius: {R!r}, g0: {g0!r}}}\n"
                      f"atmosphere: {{model: exponential, rho0: {rho0!r}, scale_height: {H!r}}}\n"
                      f"vehicle: {{ballistic_coefficient: {beta!r}, lift_to_drag: {E!r}}}\n"
                      f"entry: {{altitude: {h1!r}, speed: {V1!r}, "
                      f"flight_path_angle_deg: {gamma!r}}}\n"
                      "stop: {altitude: 0, time: 10800}\n")


def glide_case(planet, ratio, beta, E, off, dg):
    """A glide that enters at ``off`` times the equilibrium density of Eq. (49) at ``ratio``
    of the circular speed there, at Eq. (50)'s inclination plus ``dg`` degrees; None where
    that altitude is below the ground."""
    R, g0, rho0, H, _ = PLANETS[planet]
    K_L, h1 = E * rho0 * H / (2.0 * beta), 60000.0
    for _ in range(60):
        V1 = ratio * math.sqrt(g0 * R * R / (R + h1))
        h1 = H * math.log(K_L * V1 * V1 / (g0 * H) / off)
    if h1 < 1000.0:
        return None
    u1sq = V1 * V1 / (g0 * H)
    gamma = math.degrees(-(1.0 / E) * 2.0 / (2.0 + u1sq)) + dg
    return parse_case(f"planet: {{model: both, radius: {R!r}, g0: {g0!r}}}\n"
                      f"atmosphere: {{model: exponential, rho0: {rho0!r}, scale_height: {H!r}}}\n"
                      f"vehicle: {{ballistic_coefficient: {beta!r}, lift_to_drag: {E!r}}}\n"
                      f"entry: {{altitude: {h1!r}, speed: {V1!r}, "
                      f"flight_path_angle_deg: {min(gamma, 0.0)!r}}}\n"
                      "stop: {altitude: 0, time: 30000}\n")


def errors(case, pred=None):
    """[(closed form, inside, sph/closed - 1 of its headline number, skipped out or None)]."""
    pred = pred or predict(case)
    if not pred.domains:
        return []
    sph = run_model(case, "spherical", samples=2, profile="validation")
    v, out = pred.values, []
    for d in pred.domains:
        if d.name == "Allen-Eggers":
            err = sph.peak["decel"] / pred.allen_eggers["peak_decel"] - 1
        elif d.name == "Sec. 5.1":
            err = max((abs(sph.end["x"] / v["range"] - 1), abs(sph.end["t"] / v["time"] - 1),
                       abs(sph.peak["load"] / v["peak_load"] - 1)))
        else:
            err = sph.peak["load"] / v["peak_load"] - 1
        skipped = sph.terminated_by == "ceiling" if d.name == "Sec. 5.4" else None
        out.append((d.name, d.inside, err, skipped))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--jsonl")
    ap.add_argument("--grid", choices=("ballistic", "lifting", "gliding"), help="one grid only")
    args = ap.parse_args(argv)
    sink = open(args.jsonl, "w") if args.jsonl else None
    worst: dict[str, tuple[int, float, object]] = {}
    grids = {"ballistic": (BALLISTIC, case_for), "lifting": (LIFTING, case_for),
             "gliding": (GLIDING, glide_case)}
    for key, (grid, make) in grids.items():
        if args.grid and key != args.grid:
            continue
        for values in itertools.product(*grid.values()):
            point = dict(zip(grid, values))
            case = make(**point)
            for name, inside, err, skipped in (errors(case) if case else ()):
                if sink:
                    sink.write(json.dumps(dict(point, form=name, inside=inside, err=err,
                                               skipped=skipped)) + "\n")
                n, w, at = worst.get(name, (0, 0.0, None))
                if inside:
                    bad = abs(err) if skipped is not False else math.inf
                    worst[name] = (n + 1, max(w, bad), point if bad >= w else at)
                else:
                    worst.setdefault(name, (n, w, at))
    for name, (n, w, at) in worst.items():
        print(f"{name}: {n} cases inside, worst |error| {100 * w:.2f}% at {at}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
