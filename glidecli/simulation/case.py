"""The case file of ``glidecli simulate``: its schema, declared block by block, and its units.

Reading, YAML with lines, the errors and the validators are the input toolkit's
(:mod:`glidecli.inputs`, shared with the figure spec); every error is a
:class:`~glidecli.inputs.CaseFileError`, ``file:line: key.path: message``.  Each block of the
file (planet, atmosphere, vehicle, entry, stop) is a table of fields (:data:`PLANET`, ...); the
few conditions between fields are small functions after it.  Values are read in the file's
units (``SI``: m, kg, s, N; ``english``: ft, slug, lbf, s; angles in degrees) and held
internally in SI (:class:`Quantity`); :class:`Units` converts back for the output.

English units, exactly: 1 ft = 0.3048 m, 1 lbf = 4.4482216152605 N, 1 slug = 1 lbf s^2/ft =
4.4482216152605 / 0.3048 kg (not a rounded 14.5939 kg, so that SI and english cases agree to
round-off).  ``wing_loading`` is a weight per area W/S (N/m^2 or lbf/ft^2; m/S = (W/S)/g0);
``ballistic_coefficient`` is a mass per area m/(C_D S) (kg/m^2 or slug/ft^2).
"""
from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Union

from ..inputs import (
    CaseFileError,
    Choice,
    Field,
    Number,
    Text,
    Where,
    mapping,
    parse_yaml,
    read_fields,
    read_input_file,
)
from ..inputs.files import InputPath
from ..inputs.validators import Validator
from ..motion.atmospheres import US1976_TOP_M, Atmosphere
from ..motion.heating import SUTTON_GRAVES_K_EARTH
from ..units import DEG, M_PER_FT, N_PER_LBF

MAX_CASE_BYTES = 100_000           # a case file is a few hundred bytes
MAX_NAME_CHARS = 200               # a case name (a title, a file name in messages)
KG_PER_SLUG_EXACT = N_PER_LBF / M_PER_FT
DEFAULT_TIME_LIMIT_S = 3 * 3600.0
DEFAULT_SAMPLES = 1001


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
    def density(self) -> float:
        return self.mass / self.length ** 3

    @property
    def pressure(self) -> float:
        return self.force / self.length ** 2

    @property
    def areal_mass(self) -> float:
        return self.mass / self.length ** 2

    @property
    def length_unit(self) -> str:
        return self.length_tag

    @property
    def mass_unit(self) -> str:
        return "kg" if self.name == "SI" else "slug"

    @property
    def speed_unit(self) -> str:
        return "m/s" if self.name == "SI" else "ft/s"

    def factor(self, dimension: str) -> float:
        """SI per file unit of a :class:`Quantity`'s ``dimension``."""
        return {"length": self.length, "speed": self.length, "accel": self.length,
                "density": self.density, "areal_mass": self.areal_mass, "mass": self.mass,
                "area": self.length ** 2, "pressure": self.pressure, "1": 1.0}[dimension]

    def unit(self, dimension: str) -> str:
        """The file's unit of ``dimension``, as the messages write it."""
        L, M = self.length_unit, self.mass_unit
        return {"length": L, "speed": f"{L}/s", "accel": f"{L}/s^2", "density": f"{M}/{L}^3",
                "areal_mass": f"{M}/{L}^2", "mass": M, "area": f"{L}^2",
                "pressure": "Pa" if self.name == "SI" else "lbf/ft^2", "1": ""}[dimension]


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
    models: tuple[str, ...]            # ("flat", "spherical") or one of them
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
    nose_radius: float | None = None   # [m] heating is computed when given
    corridor_max_load: float | None = None  # [g] the entry corridor is searched when given
    heat_k: float = SUTTON_GRAVES_K_EARTH   # Sutton-Graves k [kg^0.5/m], always SI
    samples: int = DEFAULT_SAMPLES
    notes: list[str] = field(default_factory=list)


# --------------------------------------------------------------------------- quantities
@dataclass(frozen=True)
class Quantity:
    """A number written in the case file's units and held in SI: ``dimension`` names its
    conversion (:meth:`Units.factor`), ``number`` checks it as written (type, sign),
    ``si_range`` is the physical range [lo, hi] in SI where the models and closed forms hold,
    ``why`` says that range in words.  ``in_units(units)`` is the validator for one file."""
    dimension: str
    number: Number = Number()
    si_range: tuple[float, float] | None = None
    why: str = ""

    def in_units(self, units: Units) -> Validator:
        factor = units.factor(self.dimension)

        def check(value: Any, where: Where) -> float:
            si = self.number(value, where) * factor
            if self.si_range is not None:
                within(si, self.si_range, where, units, self.dimension, self.why)
            return si
        return check


def within(si: float, si_range: tuple[float, float], where: Where, units: Units,
           dimension: str, why: str) -> float:
    """Refuse at ``where`` an SI value outside ``si_range``, said in the file's units."""
    lo, hi = si_range
    if not lo <= si <= hi:
        factor, unit = units.factor(dimension), units.unit(dimension)
        where.fail(f"must lie in [{lo / factor:.6g}, {hi / factor:.6g}] {unit}, got "
                   f"{si / factor:.6g} ({why})")
    return si


POSITIVE = Number(gt=0)
# --------------------------------------------------------------------------- the blocks
# {key: Field(validator or Quantity, default)}: defaults in SI, not checked.
Table = dict[str, Field[Union[Validator, Quantity]]]
PLANET: Table = {
    "model": Field(Choice(("flat", "spherical", "both")), "both"),
    "radius": Field(Quantity("length", POSITIVE, (1e5, 1e9),
                             "a body from 100 km to 1e6 km in radius"), DEFAULT_RADIUS_M),
    "g0": Field(Quantity("accel", POSITIVE, (0.01, 100.0),
                         "surface gravity from 0.01 to 100 m/s^2"), DEFAULT_G0),
    # always SI (kg^0.5/m, for q in W/m^2), whatever the file's units: the constant of the
    # Sutton-Graves relation is quoted so in the literature
    "sutton_graves_k": Field(Number(gt=0, le=1.0, why="the Sutton-Graves constant in "
                                    "kg^0.5/m (Earth's air: 1.7415e-4)"), SUTTON_GRAVES_K_EARTH),
}
ATMOSPHERE_MODELS = ("exponential", "us1976", "homogeneous", "none")
ATMOSPHERES: dict[str, Table] = {           # model -> the fields beside "model"
    "exponential": {
        "rho0": Field(Quantity("density", POSITIVE, (1e-9, 100.0),
                               "a surface density up to 100 kg/m^3 (Venus: 65)"), 1.225),
        "scale_height": Field(Quantity("length", POSITIVE, (100.0, 1e6),
                                       "a scale height from 100 m to 1,000 km"), 7200.0)},
    "homogeneous": {
        "rho": Field(Quantity("density", POSITIVE, (1e-9, 100.0),
                              "a density up to 100 kg/m^3"))},
    "us1976": {},
    "none": {},
}
BETA_RANGE = (1e-3, 1e7)
BETA_WHY = "a ballistic coefficient m/(C_D S) from 1e-3 to 1e7 kg/m^2"
MAX_LIFT_TO_DRAG = 20.0
NOSE_RADIUS_RANGE = (1e-3, 100.0)
NOSE_RADIUS_WHY = ("a blunt nose from 1 mm to 100 m, where the Sutton-Graves stagnation-point "
                   "relation holds")
VEHICLE: Table = {                # one of three forms: {mass, area, cd}, {wing_loading, cd},
    "mass": Field(Quantity("mass", POSITIVE), None),              # {ballistic_coefficient}
    "area": Field(Quantity("area", POSITIVE), None),
    "cd": Field(Number(gt=0, le=10), None),
    "cl": Field(Number(ge=0), None),
    "wing_loading": Field(Quantity("pressure", POSITIVE), None),
    "ballistic_coefficient": Field(Quantity("areal_mass", POSITIVE), None),
    "lift_to_drag": Field(Number(ge=0), None),
    # the Sutton-Graves relation is a blunt body's stagnation point in continuum flow: below a
    # millimetre the boundary layer is as thick as the nose (and the flux 1/sqrt(R_n) runs
    # away), above 100 m no vehicle's nose
    "nose_radius": Field(Quantity("length", POSITIVE, NOSE_RADIUS_RANGE, NOSE_RADIUS_WHY),
                         None),
}
ENTRY: Table = {
    "altitude": Field(Quantity("length", Number(ge=0))),
    "speed": Field(Quantity("speed", POSITIVE, (0.1, 3e4),
                            "an entry speed from 0.1 m/s to 30 km/s")),
    "flight_path_angle_deg": Field(Number(ge=-90, le=90)),
}
STOP: Table = {
    "altitude": Field(Quantity("length", Number(ge=0)), 0.0),
    "time": Field(Number(ge=1e-3, le=30 * 86400.0,
                         why="a time limit from a millisecond to 30 days"), DEFAULT_TIME_LIMIT_S),
    "speed": Field(Quantity("speed", POSITIVE), None),
    "ceiling": Field(Quantity("length", POSITIVE), None),
}
def _block(value: Any, where: Where) -> Any:
    return value                 # a block: checked by its own table (read_block)


MAX_LOAD = Number(gt=0, le=1000, why="a peak load factor N in g, e.g. 10")
CORRIDOR: Table = {"max_load": Field(MAX_LOAD)}


TOP: dict[str, Field[Validator]] = {
    "name": Field(Text(nonempty=True, max_len=MAX_NAME_CHARS), None),
    "units": Field(Choice(tuple(UNITS)), "SI"),
    "planet": Field(_block, {}), "atmosphere": Field(_block, {}),
    "vehicle": Field(_block), "entry": Field(_block), "stop": Field(_block, {}),
    "corridor": Field(_block, None),
    # glidecli montecarlo's blocks, checked by simulation.dispersions (simulate ignores them)
    "dispersions": Field(_block, None), "montecarlo": Field(_block, None),
    "samples": Field(Number(ge=2, le=200000, integer=True), DEFAULT_SAMPLES),
    "notes": Field(Text(), ""),
}


def fields_in_units(table: Mapping[str, Field[Union[Validator, Quantity]]],
            units: Units) -> dict[str, Field[Validator]]:
    """A block's table with its quantities bound to the file's units (the validators)."""
    return {key: Field(f.check.in_units(units) if isinstance(f.check, Quantity) else f.check,
                       f.default) for key, f in table.items()}


def read_block(tree, key, top, table, units):
    """The checked values of block ``key`` of the file (SI), and where it is."""
    where = top.key(tree, key)
    return read_fields(tree.get(key, {}), where, fields_in_units(table, units)), where


# --------------------------------------------------------------------------- rules between fields
def _atmosphere(tree, top, units):
    node = tree.get("atmosphere", {})
    where = top.key(tree, "atmosphere")
    mapping(node, where, ("model", "rho0", "scale_height", "rho"))
    model = Choice(ATMOSPHERE_MODELS)(node.get("model", "exponential"), where.key(node, "model"))
    fields: Table = {"model": Field(Choice(ATMOSPHERE_MODELS), model), **ATMOSPHERES[model]}
    values = read_fields(node, where, fields_in_units(fields, units))
    if model == "exponential":
        return Atmosphere("exponential", values["rho0"], values["scale_height"])
    if model == "homogeneous":
        return Atmosphere("homogeneous", values["rho"])
    if model == "us1976":
        from ..motion.atmospheres import us1976_state
        return Atmosphere("us1976", us1976_state(0.0)[2])
    return Atmosphere("none", 0.0)


def _vehicle(v, node, where, units, g0):
    """(beta = m/(C_D S) [kg/m^2], E = L/D) from one of the vehicle's three forms."""
    forms = [k for k in ("mass", "wing_loading", "ballistic_coefficient") if v[k] is not None]
    if len(forms) != 1:
        where.fail("give exactly one of: {mass, area, cd}, {wing_loading, cd}, "
                   f"{{ballistic_coefficient}} (got {', '.join(forms) or 'none'})")
    form = forms[0]
    if v["cl"] is not None and v["lift_to_drag"] is not None:
        where.key(node, "lift_to_drag").fail("give cl or lift_to_drag, not both")
    if form == "ballistic_coefficient":
        for key in ("area", "cd", "cl"):
            if v[key] is not None:
                where.key(node, key).fail(f"{key!r} does not go with ballistic_coefficient "
                                          "(use lift_to_drag for lift)")
        beta, E = v["ballistic_coefficient"], v["lift_to_drag"] or 0.0
    else:
        beta, E = _vehicle_with_cd(v, node, where, units, g0, form)
    within(beta, BETA_RANGE, where.key(node, form), units, "areal_mass", BETA_WHY)
    if E > MAX_LIFT_TO_DRAG:
        where.key(node, "cl" if v["cl"] is not None else "lift_to_drag").fail(
            f"a lift-to-drag ratio of at most {MAX_LIFT_TO_DRAG:g}, got {E:.6g}")
    return beta, E


def _vehicle_with_cd(v, node, where, units, g0, form):
    """(beta, E) of the forms {mass, area, cd} and {wing_loading, cd}."""
    if form == "mass":
        if v["area"] is None:
            where.fail("missing key 'area'")
        mass_per_area = v["mass"] / v["area"]
    else:
        if v["area"] is not None:
            where.key(node, "area").fail("'area' does not go with wing_loading")
        mass_per_area = v["wing_loading"] / g0
    if v["cd"] is None:
        where.fail("missing key 'cd'")
    beta = mass_per_area / v["cd"]
    E = v["cl"] / v["cd"] if v["cl"] is not None else (v["lift_to_drag"] or 0.0)
    return beta, E


def _entry_rules(e, node, where, units, radius, atmosphere, E):
    """The entry altitude against the planet and the atmosphere; no vertical path with lift."""
    at = where.key(node, "altitude")
    within(e["altitude"], (0.0, min(radius, 1e7)), at, units, "length",
           "an entry altitude up to the planet's radius and 10,000 km")
    h1, L = e["altitude"], units.length
    if atmosphere.kind == "exponential" and h1 / atmosphere.H > 200:
        at.fail(f"{h1 / L:.6g} {units.length_unit} is {h1 / atmosphere.H:.0f} scale heights up, "
                "where sigma < 1e-87: start at most 200 scale heights above the surface")
    if abs(e["flight_path_angle_deg"]) == 90.0 and E > 0:
        where.key(node, "flight_path_angle_deg").fail(
            "a vertical path with lift has no defined lift direction; use |angle| < 90")
    if atmosphere.kind == "us1976" and h1 > US1976_TOP_M * (1 + 1e-12):
        at.fail(f"above the top of the us1976 atmosphere ({US1976_TOP_M / L:.6g} "
                f"{units.length_unit}); use the exponential model for higher entries")


def _stop_rules(s, node, where, e, entry_where, entry_node, units, atmosphere):
    """The stop conditions against the entry; the ceiling (given, or by default the entry
    altitude of a descending path and one scale height above a climbing one)."""
    h1, V1, L = e["altitude"], e["speed"], units.length
    gamma_deg = e["flight_path_angle_deg"]
    if not h1 > s["altitude"]:
        at = where.key(node, "altitude") if "altitude" in node else entry_where.key(
            entry_node, "altitude")
        at.fail(f"the entry altitude ({h1 / L:.6g}) must be above the stop altitude "
                f"({s['altitude'] / L:.6g})")
    if s["speed"] is not None and not s["speed"] < V1:
        where.key(node, "speed").fail(f"must be below the entry speed ({V1 / L:.6g}), got "
                                      f"{s['speed'] / L:.6g}")
    if s["ceiling"] is None:
        scale = atmosphere.H if atmosphere.kind == "exponential" else 7000.0
        return (h1 if gamma_deg < 0 else h1 + scale), False
    ceiling = s["ceiling"]
    if not ceiling >= h1:
        where.key(node, "ceiling").fail(f"must be at or above the entry altitude "
                                        f"({h1 / L:.6g}), got {ceiling / L:.6g}")
    if ceiling == h1 and gamma_deg >= 0:
        where.key(node, "ceiling").fail("equal to the entry altitude of a path that does not "
                                        "descend: the run would end at once")
    return ceiling, True


# --------------------------------------------------------------------------- reading a case
def read_case_text(path: InputPath) -> str:
    """The text of a case file: a regular file, at most :data:`MAX_CASE_BYTES`, UTF-8."""
    return read_input_file(path, "case file", MAX_CASE_BYTES, CaseFileError)


def load_case(path: str | os.PathLike[str]) -> Case:
    """Read, parse and validate a case file; a :class:`Case` (CaseFileError on any fault)."""
    path = os.fspath(path)
    name = shown_name(os.path.splitext(os.path.basename(path))[0])
    return parse_case(read_case_text(path), path, name)


def shown_name(text: str) -> str:
    """A file name as text that can be drawn and printed: the bytes of a name that is not
    UTF-8 (which Python holds as lone surrogates) written as ``\xff`` escapes."""
    return text.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")


def parse_case(text: str, file: str = "<case>", name: str = "case") -> Case:
    """Validate case text (YAML); a :class:`Case`."""
    return case_from_tree(parse_yaml(text, file, CaseFileError), file, name)


def case_from_tree(tree: Any, file: str = "<case>", name: str = "case",
                   line: int | None = 1) -> Case:
    """Validate a parsed case (a mapping in the case-file schema); a :class:`Case`.  ``line``:
    None for a mapping that did not come from a file (its errors then name no line)."""
    top = Where(file, line, "", CaseFileError)
    if tree is None:
        top.fail("the case file is empty")
    head = read_fields(tree, top, TOP)
    units = UNITS[head["units"]]
    planet, _ = read_block(tree, "planet", top, PLANET, units)
    atmosphere = _atmosphere(tree, top, units)
    vehicle, vw = read_block(tree, "vehicle", top, VEHICLE, units)
    beta, E = _vehicle(vehicle, tree["vehicle"], vw, units, planet["g0"])
    entry, ew = read_block(tree, "entry", top, ENTRY, units)
    _entry_rules(entry, tree["entry"], ew, units, planet["radius"], atmosphere, E)
    stop, sw = read_block(tree, "stop", top, STOP, units)
    ceiling, given = _stop_rules(stop, tree.get("stop", {}), sw, entry, ew, tree["entry"], units,
                                 atmosphere)
    corridor = None
    if head["corridor"] is not None:
        corridor = read_block(tree, "corridor", top, CORRIDOR, units)[0]["max_load"]
    model = planet["model"]
    return Case(name=head["name"] or name, file=file, units=units,
                models=("flat", "spherical") if model == "both" else (model,),
                radius=planet["radius"], g0=planet["g0"], atmosphere=atmosphere, beta=beta, E=E,
                h1=entry["altitude"], V1=entry["speed"],
                gamma1=entry["flight_path_angle_deg"] * DEG, stop_altitude=stop["altitude"],
                stop_time=stop["time"], stop_speed=stop["speed"], ceiling=ceiling,
                ceiling_given=given, samples=head["samples"], nose_radius=vehicle["nose_radius"],
                heat_k=planet["sutton_graves_k"], corridor_max_load=corridor)
