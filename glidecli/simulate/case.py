"""The case file of ``glidecli simulate``: schema, loading with line numbers, units.

Every error is a :class:`glidecli.spec.SpecError`, ``file:line: key.path: message``.  Values
are read in the file's units (``SI``: m, kg, s, N; ``english``: ft, slug, lbf, s; angles in
degrees) and held internally in SI; :class:`Units` converts back for the output.

English units, exactly: 1 ft = 0.3048 m, 1 lbf = 4.4482216152605 N, 1 slug = 1 lbf s^2/ft =
4.4482216152605 / 0.3048 kg (not a rounded 14.5939 kg, so that SI and english cases agree to
round-off).  ``wing_loading`` is a weight per area W/S (N/m^2 or lbf/ft^2; m/S = (W/S)/g0);
``ballistic_coefficient`` is a mass per area m/(C_D S) (kg/m^2 or slug/ft^2).
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

from ..motion.atmospheres import US1976_TOP_M, Atmosphere
from ..spec import SpecError, Where, parse_yaml
from ..units import DEG, M_PER_FT, N_PER_LBF

MAX_CASE_CHARS = 1_000_000
KG_PER_SLUG_EXACT = N_PER_LBF / M_PER_FT
DEFAULT_TIME_LIMIT_S = 3 * 3600.0
DEFAULT_SAMPLES = 1001
TOP_KEYS = ("name", "units", "planet", "atmosphere", "vehicle", "entry", "stop", "samples",
            "notes")


@dataclass(frozen=True)
class Units:
    """Conversion factors from the file's units to SI, and the output names."""
    name: str
    length: float            # m per file length unit
    mass: float              # kg per file mass unit
    force: float             # N per file force unit
    length_tag: str          # "m" | "ft"
    speed_tag: str           # "m_s" | "ft_s"
    pressure_tag: str        # "Pa" | "lbf_ft2"
    range_name: str          # "range_km" | "range_mi"
    range_unit: str          # "km" | "mi"
    range_length: float      # m per range unit

    @property
    def density(self):
        return self.mass / self.length ** 3

    @property
    def pressure(self):
        return self.force / self.length ** 2

    @property
    def areal_mass(self):
        return self.mass / self.length ** 2

    @property
    def length_unit(self):
        return self.length_tag

    @property
    def mass_unit(self):
        return "kg" if self.name == "SI" else "slug"

    @property
    def speed_unit(self):
        return "m/s" if self.name == "SI" else "ft/s"


UNITS = {
    "SI": Units("SI", 1.0, 1.0, 1.0, "m", "m_s", "Pa", "range_km", "km", 1000.0),
    "english": Units("english", M_PER_FT, KG_PER_SLUG_EXACT, N_PER_LBF, "ft", "ft_s", "lbf_ft2",
                     "range_mi", "mi", 5280.0 * M_PER_FT),
}
DEFAULT_RADIUS_M = 6371000.0
DEFAULT_G0 = 9.80665


@dataclass
class Case:
    """A validated case, SI inside (see the module docstring)."""
    name: str
    file: str
    units: Units
    models: tuple                      # ("flat", "spherical") or one of them
    radius: float                      # [m]
    g0: float                          # [m/s^2]
    atmosphere: Atmosphere
    beta: float                        # m/(C_D S) [kg/m^2]
    E: float                           # L/D
    h1: float                          # entry altitude [m]
    V1: float                          # entry speed [m/s]
    gamma1: float                      # entry flight-path angle [rad]
    stop_altitude: float               # [m]
    stop_time: float                   # [s]
    stop_speed: float | None           # [m/s]
    ceiling: float                     # [m] climbing through it ends the run (skip-out)
    ceiling_given: bool = False
    samples: int = DEFAULT_SAMPLES
    notes: list = field(default_factory=list)


def _mapping(node, where, allowed):
    if not isinstance(node, dict):
        where.fail(f"expected a mapping with keys {', '.join(allowed)}, "
                   f"got {type(node).__name__} {node!r}")
    for key in node:
        if key not in allowed:
            where.key(node, key).fail(f"unknown key (allowed: {', '.join(allowed)})")
    return node


def _number(node, key, where, default=None, gt=None, ge=None, lt=None, le=None):
    """The number at node[key], bounds checked; ``default`` when absent (None: required)."""
    if key not in node:
        if default is None:
            where.fail(f"missing key {key!r}")
        return default
    w = where.key(node, key)
    value = node[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        w.fail(f"expected a number, got {type(value).__name__} {value!r}")
    value = float(value)
    if not math.isfinite(value):
        w.fail(f"expected a finite number, got {value!r}")
    for bound, ok, text in ((gt, lambda b: value > b, "> {}"), (ge, lambda b: value >= b, ">= {}"),
                            (lt, lambda b: value < b, "< {}"), (le, lambda b: value <= b, "<= {}")):
        if bound is not None and not ok(bound):
            w.fail(f"must be {text.format(bound)}, got {value!r}")
    return value


def _within(node, key, where, value_si, lo_si, hi_si, scale, unit, why):
    """Refuse, at node[key], an SI value outside [lo_si, hi_si] (shown in the file's units:
    SI value / ``scale``, with ``unit``) where the models or the closed forms break down."""
    if not lo_si <= value_si <= hi_si:
        w = where.key(node, key) if key in node else where
        w.fail(f"must lie in [{lo_si / scale:.6g}, {hi_si / scale:.6g}] {unit}, got "
               f"{value_si / scale:.6g} ({why})")
    return value_si


def _choice(node, key, where, options, default):
    if key not in node:
        return default
    value = node[key]
    if value not in options:
        where.key(node, key).fail(f"must be one of {', '.join(options)}, got {value!r}")
    return value


def read_case_text(path):
    """The text of a case file; a SpecError naming it if it is not a readable regular file."""
    path = os.fspath(path)
    if not os.path.exists(path):
        raise SpecError("no such case file", file=path)
    if not os.path.isfile(path):
        raise SpecError("not a regular file", file=path)
    try:
        with open(path, encoding="utf-8") as handle:
            text = handle.read(MAX_CASE_CHARS + 1)
    except UnicodeDecodeError as err:
        raise SpecError(f"not UTF-8 text ({err.reason} at byte {err.start})", file=path) from None
    except OSError as err:
        raise SpecError(f"cannot read: {err.strerror}", file=path) from None
    if len(text) > MAX_CASE_CHARS:
        raise SpecError(f"longer than {MAX_CASE_CHARS:,} characters: not a case file", file=path)
    return text


def load_case(path):
    """Read, parse and validate a case file; a :class:`Case` (SpecError on any fault)."""
    path = os.fspath(path)
    name = os.path.splitext(os.path.basename(path))[0]
    return parse_case(read_case_text(path), path, name)


def parse_case(text, file="<case>", name="case"):
    """Validate case text (YAML); a :class:`Case`."""
    tree = parse_yaml(text, file)
    top = Where(file, 1, "")
    if tree is None:
        top.fail("the case file is empty")
    _mapping(tree, top, TOP_KEYS)
    for key in ("vehicle", "entry"):
        if key not in tree:
            top.fail(f"missing key {key!r}")
    if "name" in tree:
        if not isinstance(tree["name"], str) or not tree["name"].strip():
            top.key(tree, "name").fail("expected a non-empty text")
        name = tree["name"]
    if "notes" in tree and not isinstance(tree["notes"], str):
        top.key(tree, "notes").fail("expected text")
    unit_name = _choice(tree, "units", top, tuple(UNITS), "SI")
    u = UNITS[unit_name]
    L, M = u.length, u.mass

    # planet
    planet = tree.get("planet", {})
    pw = top.key(tree, "planet")
    _mapping(planet, pw, ("model", "radius", "g0"))
    model = _choice(planet, "model", pw, ("flat", "spherical", "both"), "both")
    models = ("flat", "spherical") if model == "both" else (model,)
    radius = _number(planet, "radius", pw, DEFAULT_RADIUS_M / L, gt=0) * L
    _within(planet, "radius", pw, radius, 1e5, 1e9, L, u.length_unit,
            "a body from 100 km to 1e6 km in radius")
    g0 = _number(planet, "g0", pw, DEFAULT_G0 / L, gt=0) * L
    _within(planet, "g0", pw, g0, 0.01, 100.0, L, f"{u.length_unit}/s^2",
            "surface gravity from 0.01 to 100 m/s^2")

    # atmosphere
    atm_node = tree.get("atmosphere", {})
    aw = top.key(tree, "atmosphere")
    _mapping(atm_node, aw, ("model", "rho0", "scale_height", "rho"))
    kind = _choice(atm_node, "model", aw, ("exponential", "us1976", "homogeneous", "none"),
                   "exponential")
    allowed = {"exponential": ("model", "rho0", "scale_height"), "us1976": ("model",),
               "homogeneous": ("model", "rho"), "none": ("model",)}[kind]
    _mapping(atm_node, aw, allowed)
    density_unit = f"{u.mass_unit}/{u.length_unit}^3"
    if kind == "exponential":
        rho0 = _number(atm_node, "rho0", aw, 1.225 / u.density, gt=0) * u.density
        _within(atm_node, "rho0", aw, rho0, 1e-9, 100.0, u.density, density_unit,
                "a surface density up to 100 kg/m^3 (Venus: 65)")
        H = _number(atm_node, "scale_height", aw, 7200.0 / L, gt=0) * L
        _within(atm_node, "scale_height", aw, H, 100.0, 1e6, L, u.length_unit,
                "a scale height from 100 m to 1,000 km")
        atmosphere = Atmosphere("exponential", rho0, H)
    elif kind == "homogeneous":
        rho = _number(atm_node, "rho", aw, None, gt=0) * u.density
        _within(atm_node, "rho", aw, rho, 1e-9, 100.0, u.density, density_unit,
                "a density up to 100 kg/m^3")
        atmosphere = Atmosphere("homogeneous", rho)
    elif kind == "us1976":
        from ..motion.atmospheres import us1976_state
        atmosphere = Atmosphere("us1976", us1976_state(0.0)[2])
    else:
        atmosphere = Atmosphere("none", 0.0)

    # vehicle
    veh = tree["vehicle"]
    vw = top.key(tree, "vehicle")
    _mapping(veh, vw, ("mass", "area", "cd", "cl", "wing_loading", "ballistic_coefficient",
                       "lift_to_drag"))
    forms = [k for k in ("mass", "wing_loading", "ballistic_coefficient") if k in veh]
    if len(forms) != 1:
        vw.fail("give exactly one of: {mass, area, cd}, {wing_loading, cd}, "
                f"{{ballistic_coefficient}} (got {', '.join(forms) or 'none'})")
    form = forms[0]
    if "cl" in veh and "lift_to_drag" in veh:
        vw.key(veh, "lift_to_drag").fail("give cl or lift_to_drag, not both")
    if form == "ballistic_coefficient":
        for key in ("area", "cd", "cl"):
            if key in veh:
                vw.key(veh, key).fail(f"{key!r} does not go with ballistic_coefficient "
                                      "(use lift_to_drag for lift)")
        beta = _number(veh, "ballistic_coefficient", vw, None, gt=0) * u.areal_mass
        E = _number(veh, "lift_to_drag", vw, 0.0, ge=0)
    else:
        if form == "mass":
            mass = _number(veh, "mass", vw, None, gt=0) * M
            area = _number(veh, "area", vw, None, gt=0) * L * L
            mass_per_area = mass / area
        else:
            if "area" in veh:
                vw.key(veh, "area").fail("'area' does not go with wing_loading")
            mass_per_area = _number(veh, "wing_loading", vw, None, gt=0) * u.pressure / g0
        cd = _number(veh, "cd", vw, None, gt=0, le=10)
        beta = mass_per_area / cd
        if "cl" in veh:
            E = _number(veh, "cl", vw, None, ge=0) / cd
        else:
            E = _number(veh, "lift_to_drag", vw, 0.0, ge=0)

    _within(veh, forms[0], vw, beta, 1e-3, 1e7, u.areal_mass,
            f"{u.mass_unit}/{u.length_unit}^2",
            "a ballistic coefficient m/(C_D S) from 1e-3 to 1e7 kg/m^2")
    if E > 20:
        vw.key(veh, "cl" if "cl" in veh else "lift_to_drag").fail(
            f"a lift-to-drag ratio of at most 20, got {E:.6g}")

    # entry
    ent = tree["entry"]
    ew = top.key(tree, "entry")
    _mapping(ent, ew, ("altitude", "speed", "flight_path_angle_deg"))
    h1 = _number(ent, "altitude", ew, None, ge=0) * L
    _within(ent, "altitude", ew, h1, 0.0, min(radius, 1e7), L, u.length_unit,
            "an entry altitude up to the planet's radius and 10,000 km")
    if kind == "exponential" and h1 / atmosphere.H > 200:
        ew.key(ent, "altitude").fail(f"{h1 / L:.6g} {u.length_unit} is {h1 / atmosphere.H:.0f} "
                                     "scale heights up, where sigma < 1e-87: start at most 200 "
                                     "scale heights above the surface")
    V1 = _number(ent, "speed", ew, None, gt=0) * L
    _within(ent, "speed", ew, V1, 0.1, 3e4, L, f"{u.length_unit}/s",
            "an entry speed from 0.1 m/s to 30 km/s")
    gamma_deg = _number(ent, "flight_path_angle_deg", ew, None, ge=-90, le=90)
    if abs(gamma_deg) == 90.0 and E > 0:
        ew.key(ent, "flight_path_angle_deg").fail("a vertical path with lift has no defined "
                                                 "lift direction; use |angle| < 90")
    if kind == "us1976" and h1 > US1976_TOP_M * (1 + 1e-12):
        ew.key(ent, "altitude").fail(f"above the top of the us1976 atmosphere "
                                     f"({US1976_TOP_M / L:.6g} {u.length_unit}); use the "
                                     "exponential model for higher entries")

    # stop
    stop = tree.get("stop", {})
    sw = top.key(tree, "stop")
    _mapping(stop, sw, ("altitude", "time", "speed", "ceiling"))
    stop_h = _number(stop, "altitude", sw, 0.0, ge=0) * L
    if not h1 > stop_h:
        (ew.key(ent, "altitude") if "altitude" not in stop else sw.key(stop, "altitude")).fail(
            f"the entry altitude ({h1 / L:.6g}) must be above the stop altitude ({stop_h / L:.6g})")
    stop_t = _number(stop, "time", sw, DEFAULT_TIME_LIMIT_S, gt=0, le=30 * 86400.0)
    stop_V = None
    if "speed" in stop:
        stop_V = _number(stop, "speed", sw, None, gt=0) * L
        if not stop_V < V1:
            sw.key(stop, "speed").fail(f"must be below the entry speed ({V1 / L:.6g}), "
                                       f"got {stop_V / L:.6g}")
    if "ceiling" in stop:
        ceiling = _number(stop, "ceiling", sw, None, gt=0) * L
        if not ceiling >= h1:
            sw.key(stop, "ceiling").fail(f"must be at or above the entry altitude "
                                         f"({h1 / L:.6g}), got {ceiling / L:.6g}")
        if ceiling == h1 and gamma_deg >= 0:
            sw.key(stop, "ceiling").fail("equal to the entry altitude of a path that does not "
                                         "descend: the run would end at once")
    else:
        scale = atmosphere.H if kind == "exponential" else 7000.0
        ceiling = h1 if gamma_deg < 0 else h1 + scale
    samples = 1001
    if "samples" in tree:
        samples = int(_number(tree, "samples", top, None, ge=2, le=200000))
        if samples != tree["samples"]:
            top.key(tree, "samples").fail(f"expected an integer, got {tree['samples']!r}")
    return Case(name=name, file=file, units=u, models=models, radius=radius, g0=g0,
                atmosphere=atmosphere, beta=beta, E=E, h1=h1, V1=V1, gamma1=gamma_deg * DEG,
                stop_altitude=stop_h, stop_time=stop_t, stop_speed=stop_V, ceiling=ceiling,
                ceiling_given="ceiling" in stop, samples=samples)
