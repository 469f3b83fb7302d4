"""The ``dispersions:`` and ``montecarlo:`` blocks of a case file (``glidecli montecarlo``):
declared and checked as the case's other blocks are (:mod:`.case`, :mod:`glidecli.inputs`),
and the draws.

``dispersions:`` maps a case-file key path (``entry.flight_path_angle_deg``) to a
distribution about the case's value of that key, in the file's units:

- ``{dist: normal, sigma: S}`` or ``sigma_rel: R`` (S = R |nominal|): nominal + S z;
- ``{dist: truncnormal, sigma | sigma_rel, low: A, high: B}``: the normal about the nominal
  truncated to [A, B], drawn by its inverse CDF (no rejection loop);
- ``{dist: uniform, low: A, high: B}`` or ``rel: R`` (nominal (1 +- R)): A + (B - A) u;
- ``{dist: lognormal, sigma: S}``: nominal exp(S z), a factor of median 1 (densities);
- ``{dist: choice, values: [...], weights: [...]}``: one of the values (weights optional).

Every distribution is a function of one uniform number u of sample i and key k, drawn from
``numpy.random.default_rng([seed, i, zlib.crc32(k.encode())])`` and nothing else (not the
order of the keys, the batches, the workers or the engine): u = (m + 1/2)/2^53 with m an
integer in [0, 2^53), so z = ndtri(u) lies within +-:data:`Z_MAX` (8.2924) and a draw's
reach is known exactly.  A distribution whose reach leaves the key's own bounds (those the
case file's table declares) is refused before any work, naming the key.  A drawn number is
rounded to the 12 significant digits the CSV writes, so that a sample's written inputs are
exactly the inputs it ran with.  Sample 0 is the nominal case (no draw).

``montecarlo:`` holds the defaults of the command's options: ``samples`` (sample 0 to N-1),
``seed``, ``batch`` (samples per task) and ``limits`` (``max_load`` in g, ``max_heat_flux``
in the summary's heat-flux unit, W/cm^2 or BTU/ft^2/s).
"""
from __future__ import annotations

import copy
import math
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from ..inputs import CaseFileError, Choice, Field, Number, Where, mapping, read_fields
from ..inputs.validators import Validator
from ..writers.csvfile import format_number
from .case import (
    ATMOSPHERE_MODELS,
    ATMOSPHERES,
    ENTRY,
    MAX_LOAD,
    PLANET,
    STOP,
    VEHICLE,
    Case,
    case_from_tree,
    fields_in_units,
)

MAX_SAMPLES = 1_000_000       # samples of one run (a cap stated in the docs)
MAX_SEED = 2 ** 63 - 1
MAX_BATCH = 100_000
MAX_CHOICES = 100
DEFAULT_SEED = 0
DEFAULT_MC_SAMPLES = 200
U_STEPS = 2 ** 53
# |z| of the extreme uniform numbers (1/2)/2^53 and 1 - (1/2)/2^53 (8.29236...), rounded up:
# the reach of a normal draw
Z_MAX = 8.2924

DISTRIBUTIONS = ("normal", "truncnormal", "uniform", "lognormal", "choice")
PARAMETERS = {"normal": ("dist", "sigma", "sigma_rel"),
              "truncnormal": ("dist", "sigma", "sigma_rel", "low", "high"),
              "uniform": ("dist", "low", "high", "rel"),
              "lognormal": ("dist", "sigma"),
              "choice": ("dist", "values", "weights")}
# block -> {key: its table entry}: the keys a dispersion may name (planet.model is the set of
# models run, not a property of the entry; the atmosphere's fields are its model's)
BLOCKS: dict[str, Mapping[str, Any]] = {
    "planet": {k: f for k, f in PLANET.items() if k != "model"},
    "atmosphere": {}, "vehicle": VEHICLE, "entry": ENTRY, "stop": STOP}
NONNEGATIVE = Number(ge=0)


@dataclass(frozen=True)
class Dispersion:
    """The distribution of one key (values in the case file's units)."""
    key: str
    dist: str
    nominal: Any
    sigma: float = 0.0
    low: float = -math.inf
    high: float = math.inf
    values: tuple[Any, ...] = ()
    cumulative: tuple[float, ...] = ()

    def draw(self, seed: int, sample: int) -> Any:
        """The value of ``sample`` (0: the nominal), rounded as the CSV writes it."""
        if sample == 0:
            return self.nominal
        return self.value(draw_index(seed, sample, self.key))

    def value(self, m: int) -> Any:
        """The value at the uniform number u = (m + 1/2)/2^53 (the inverse CDF at u)."""
        u = (2 * m + 1) / (2 * U_STEPS)
        if self.dist == "choice":
            for value, edge in zip(self.values, self.cumulative):
                if u < edge:
                    return value
            return self.values[-1]
        if self.dist == "uniform":
            x = self.low + (self.high - self.low) * u if self.low < self.high else self.low
        elif self.dist == "lognormal":
            x = self.nominal * math.exp(self.sigma * normal_z(m))
        elif self.sigma == 0.0 or self.low == self.high:      # a point: the nominal
            x = self.nominal
        elif self.dist == "normal":
            x = self.nominal + self.sigma * normal_z(m)
        else:
            from scipy.stats import truncnorm

            a, b = (self.low - self.nominal) / self.sigma, (self.high - self.nominal) / self.sigma
            x = float(truncnorm.ppf(u, a, b, loc=self.nominal, scale=self.sigma))
            x = min(max(x, self.low), self.high)
        return rounded(x)

    def reach(self) -> list[Any]:
        """The extreme values a draw can take (an interval's ends; every choice)."""
        if self.dist == "choice":
            return list(self.values)
        if self.dist in ("uniform", "truncnormal"):
            return [rounded(self.low), rounded(self.high)]
        if self.dist == "lognormal":
            return [rounded(self.nominal * _exp(s * self.sigma * Z_MAX)) for s in (-1, 1)]
        return [rounded(self.nominal + s * self.sigma * Z_MAX) for s in (-1, 1)]


def _exp(x: float) -> float:
    """exp(x), an infinity where it overflows (a reach beyond every float, which the key's
    bounds then refuse)."""
    try:
        return math.exp(x)
    except OverflowError:
        return math.inf


def rounded(x: float) -> float:
    """``x`` as the CSV writes it (12 significant digits): the value a sample runs with.  An
    infinity stays one (a reach that a key's bounds refuse, never a value drawn)."""
    x = float(x)
    return float(format_number(x)) if math.isfinite(x) else x


def draw_index(seed: int, sample: int, key: str) -> int:
    """The integer m in [0, 2^53) of ``sample`` for ``key`` (its uniform number is
    (m + 1/2)/2^53): a function of (seed, sample, key) only."""
    import numpy as np

    rng = np.random.default_rng([seed, sample, zlib.crc32(key.encode("utf-8"))])
    return int(rng.integers(0, U_STEPS))


def normal_z(m: int) -> float:
    """The standard normal quantile of u = (m + 1/2)/2^53, computed on the nearer tail so that
    its argument is exact (1 - u is not, near 1): |z| <= :data:`Z_MAX`."""
    from scipy.special import ndtri

    if m < U_STEPS // 2:
        return float(ndtri((2 * m + 1) / (2 * U_STEPS)))
    return -float(ndtri((2 * (U_STEPS - 1 - m) + 1) / (2 * U_STEPS)))


@dataclass(frozen=True)
class Settings:
    """The ``montecarlo:`` block (the options' defaults)."""
    samples: int = DEFAULT_MC_SAMPLES
    seed: int = DEFAULT_SEED
    batch: int | None = None
    max_load: float | None = None          # [g]
    max_heat_flux: float | None = None     # [the summary's heat-flux unit]


SAMPLES = Number(ge=1, le=MAX_SAMPLES, integer=True,
                 why=f"sample 0 (the nominal) to N-1, at most {MAX_SAMPLES:,}")
SEED = Number(ge=0, le=MAX_SEED, integer=True, why="a non-negative 64-bit integer")
BATCH = Number(ge=1, le=MAX_BATCH, integer=True, why="samples per task")
MONTECARLO: dict[str, Field[Validator]] = {
    "samples": Field(SAMPLES, DEFAULT_MC_SAMPLES), "seed": Field(SEED, DEFAULT_SEED),
    "batch": Field(BATCH, None), "limits": Field(lambda v, w: v, None)}
LIMITS: dict[str, Field[Validator]] = {
    "max_load": Field(MAX_LOAD, None),
    "max_heat_flux": Field(Number(gt=0, why="a heat flux in W/cm^2 (SI) or BTU/ft^2/s "
                                             "(english)"), None)}


@dataclass
class Plan:
    """A Monte Carlo run read from a case file: the nominal case, its parsed tree (without
    the two blocks), the dispersions, the settings."""
    case: Case
    tree: dict[str, Any]
    dispersions: tuple[Dispersion, ...]
    settings: Settings
    file: str
    name: str
    where: Where = field(repr=False)
    sweep: Dispersion | None = None      # --sweep: the grid (values) of one key
    per_point: int = 1                   # --sweep: draws per grid point (1: the nominal only)

    @property
    def keys(self) -> list[str]:
        """The keys that vary: the swept one first, then the dispersed ones."""
        swept = [] if self.sweep is None else [self.sweep.key]
        return swept + [d.key for d in self.dispersions]

    def point(self, sample: int) -> tuple[int, int]:
        """(grid point, draw) of ``sample``: with a sweep, sample = point * per_point + draw
        (every point sees the same draws of the other keys); without, (0, sample)."""
        return divmod(sample, self.per_point) if self.sweep is not None else (0, sample)

    def sample_tree(self, seed: int, sample: int) -> tuple[dict[str, Any], dict[str, Any]]:
        """(the case-file tree of ``sample``, {key: drawn value})."""
        tree = copy.deepcopy(self.tree)
        drawn: dict[str, Any] = {}
        point, draw = self.point(sample)
        values = [] if self.sweep is None else [(self.sweep.key, self.sweep.values[point])]
        values += [(d.key, d.draw(seed, draw)) for d in self.dispersions]
        for name, value in values:
            drawn[name] = value
            block, key = name.split(".")
            node = tree.setdefault(block, {})
            if block == "atmosphere" and key == "model":
                for other in [k for k in node if k != "model"]:
                    if other not in ATMOSPHERES[value]:
                        del node[other]          # another model's parameters
            node[key] = value
        return tree, drawn

    def sample_case(self, seed: int, sample: int) -> tuple[Case, dict[str, Any]]:
        """The validated :class:`Case` of ``sample`` and its drawn values; a case the draws
        make invalid (a rule between keys: stop.speed above a drawn entry speed) is a
        :class:`CaseFileError` at the ``dispersions`` block, naming the sample."""
        if self.sweep is None and (sample == 0 or not self.dispersions):
            return self.case, {d.key: d.nominal for d in self.dispersions}
        tree, drawn = self.sample_tree(seed, sample)
        try:
            return case_from_tree(tree, self.file, self.case.name, line=None), drawn
        except CaseFileError as err:
            values = ", ".join(f"{k} = {v}" for k, v in drawn.items())
            self.where.fail(f"sample {sample} ({values}) is not a valid case: {err.key}: "
                            f"{err.message}")


def plain(node: Any) -> Any:
    """A parsed tree as plain dicts and lists (no line tables)."""
    if isinstance(node, dict):
        return {k: plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [plain(v) for v in node]
    return node


def load_plan(path: str) -> Plan:
    """Read and check a case file with its ``dispersions:`` and ``montecarlo:`` blocks."""
    import os

    from ..inputs import parse_yaml
    from .case import read_case_text, shown_name

    path = os.fspath(path)
    name = shown_name(os.path.splitext(os.path.basename(path))[0])
    tree = parse_yaml(read_case_text(path), path, CaseFileError)
    return read_plan(tree, case_from_tree(tree, path, name), path)


def read_plan(tree: Any, case: Case, file: str, line: int | None = 1) -> Plan:
    """The Monte Carlo plan of a parsed case file whose ``case`` is already validated
    (``line`` None: a mapping that did not come from a file)."""
    top = Where(file, line, "", CaseFileError)
    settings = read_settings(tree, top, case)
    where = top.key(tree, "dispersions")
    node = tree.get("dispersions")
    dispersions: list[Dispersion] = []
    if node is not None:
        if not isinstance(node, dict) or not node:
            where.fail("expected a mapping of case-file keys (entry.speed: {dist: normal, "
                       "sigma: 10}) to distributions")
        for key in node:
            dispersions.append(read_dispersion(tree, node, key, where.key(node, key), case))
        atmosphere = [d.key for d in dispersions if d.key.startswith("atmosphere.")]
        if "atmosphere.model" in atmosphere and len(atmosphere) > 1:
            where.key(node, "atmosphere.model").fail(
                "a dispersed atmosphere model goes with no other dispersed atmosphere key")
    rest = {k: plain(v) for k, v in tree.items() if k not in ("dispersions", "montecarlo")}
    return Plan(case, rest, tuple(dispersions), settings, file, case.name, where)


def read_settings(tree: Any, top: Where, case: Case) -> Settings:
    node = tree.get("montecarlo")
    if node is None:
        return Settings()
    where = top.key(tree, "montecarlo")
    values = read_fields(node, where, MONTECARLO)
    limits: dict[str, Any] = {"max_load": None, "max_heat_flux": None}
    if values["limits"] is not None:
        lw = where.key(node, "limits")
        limits = read_fields(node["limits"], lw, LIMITS)
        if limits["max_heat_flux"] is not None and case.nose_radius is None:
            lw.key(node["limits"], "max_heat_flux").fail(
                "a heat-flux limit needs the vehicle's nose_radius (the heating is computed "
                "only with it)")
    return Settings(values["samples"], values["seed"], values["batch"], limits["max_load"],
                    limits["max_heat_flux"])


def _key_table(block: str, key: str, case: Case) -> Validator | None:
    """The validator of case-file key ``block.key`` in this case's units, or None."""
    units = case.units
    table: Mapping[str, Any]
    if block == "atmosphere":
        if key == "model":
            return Choice(ATMOSPHERE_MODELS)
        table = ATMOSPHERES[case.atmosphere.kind]
    else:
        table = BLOCKS[block]
    if key not in table:
        return None
    return fields_in_units({key: table[key]}, units)[key].check


def dispersible(case: Case) -> list[str]:
    keys = [f"{b}.{k}" for b, t in BLOCKS.items() if b != "atmosphere" for k in t]
    return keys + ["atmosphere.model"] + [f"atmosphere.{k}"
                                          for k in ATMOSPHERES[case.atmosphere.kind]]


def read_dispersion(tree: Any, node: Any, key: Any, where: Where, case: Case) -> Dispersion:
    """One entry of the ``dispersions:`` block, checked: the key, the distribution, its
    parameters, and its reach against the key's bounds."""
    parts = key.split(".") if isinstance(key, str) else []
    check = (_key_table(parts[0], parts[1], case) if len(parts) == 2 and parts[0] in BLOCKS
             else None)
    if check is None:
        where.fail(f"unknown key (dispersible: {', '.join(dispersible(case))})")
    block, name = parts
    spec = node[key]
    if not isinstance(spec, dict) or "dist" not in spec:
        where.fail(f"expected a mapping with dist: one of {', '.join(DISTRIBUTIONS)}")
    dist = Choice(DISTRIBUTIONS)(spec["dist"], where.key(spec, "dist"))
    mapping(spec, where, PARAMETERS[dist])
    written = tree.get(block, {}) if isinstance(tree.get(block, {}), dict) else {}
    if dist == "choice":
        nominal = written.get(name, case.atmosphere.kind if key == "atmosphere.model" else None)
        d = _choice(key, spec, where, nominal, check)
    else:
        if key == "atmosphere.model":
            where.key(spec, "dist").fail("the atmosphere model takes dist: choice")
        if name not in written:
            where.fail(f"the case file gives no {key} to disperse about: write its nominal "
                       "value in the file")
        nominal = written[name]                # checked by the case already: a number
        d = _numeric(key, dist, spec, where, float(nominal))
    for value in d.reach():
        try:
            check(value, Where(where.file, where.line, key, CaseFileError))
        except CaseFileError as err:
            where.fail(f"the {dist} draw reaches {value!r}, outside the key's bounds "
                       f"({err.message})")
    return d


def _sigma(spec: Any, where: Where, nominal: float) -> float:
    given = [k for k in ("sigma", "sigma_rel") if k in spec]
    if len(given) != 1:
        where.fail("give exactly one of sigma, sigma_rel")
    s = NONNEGATIVE(spec[given[0]], where.key(spec, given[0]))
    return s * abs(nominal) if given[0] == "sigma_rel" else s


def _numeric(key: str, dist: str, spec: Any, where: Where, nominal: float) -> Dispersion:
    if dist == "lognormal":
        if not nominal > 0:
            where.fail(f"a lognormal factor needs a positive nominal value, got {nominal:g}")
        return Dispersion(key, dist, nominal, sigma=NONNEGATIVE(spec.get("sigma"),
                                                                where.key(spec, "sigma")))
    if dist == "normal":
        return Dispersion(key, dist, nominal, sigma=_sigma(spec, where, nominal))
    if dist == "uniform" and "rel" in spec:
        if "low" in spec or "high" in spec:
            where.key(spec, "rel").fail("give rel or low and high, not both")
        rel = NONNEGATIVE(spec["rel"], where.key(spec, "rel"))
        return Dispersion(key, dist, nominal, low=nominal - rel * abs(nominal),
                          high=nominal + rel * abs(nominal))
    for bound in ("low", "high"):
        if bound not in spec:
            where.fail(f"missing key {bound!r}" + (" (or rel)" if dist == "uniform" else ""))
    low = Number()(spec["low"], where.key(spec, "low"))
    high = Number()(spec["high"], where.key(spec, "high"))
    if low > high:
        where.key(spec, "high").fail(f"the bounds cross: low {low:g} is above high {high:g}")
    if not low <= nominal <= high:      # sample 0, the nominal, must be a value it can draw
        where.fail(f"the nominal value {nominal:g} lies outside [low, high] = [{low:g}, "
                   f"{high:g}]")
    if dist == "uniform":
        return Dispersion(key, dist, nominal, low=low, high=high)
    return Dispersion(key, dist, nominal, sigma=_sigma(spec, where, nominal), low=low,
                      high=high)


def _choice(key: str, spec: Any, where: Where, nominal: Any, check: Validator) -> Dispersion:
    at = where.key(spec, "values")
    values = spec.get("values")
    if not isinstance(values, list) or not 1 <= len(values) <= MAX_CHOICES:
        at.fail(f"expected a list of 1 to {MAX_CHOICES} values")
    if len({_same(v) for v in values}) != len(values):
        at.fail("values repeat")
    for i, v in enumerate(values):
        check(v, at.item(values, i))
    if nominal is not None and _same(nominal) not in {_same(v) for v in values}:
        at.fail(f"the case file's value {nominal!r} is not among them (sample 0, the nominal "
                "case, must be a value the choice can draw)")
    weights = spec.get("weights")
    if weights is None:
        weights = [1.0] * len(values)
    else:
        ww = where.key(spec, "weights")
        if not isinstance(weights, list) or len(weights) != len(values):
            ww.fail(f"expected a list of {len(values)} weights, one per value")
        weights = [Number(gt=0)(w, ww.item(weights, i)) for i, w in enumerate(weights)]
    top = max(weights)                  # weights near the largest float must not overflow
    weights = [w / top for w in weights]
    total, acc, cumulative = math.fsum(weights), 0.0, []
    for w in weights:
        acc += w
        cumulative.append(acc / total)
    return Dispersion(key, "choice", nominal, values=tuple(plain(values)),
                      cumulative=tuple(cumulative))


def _same(value: Any) -> Any:
    """What makes two values of a choice the same: a number's value (1 is 1.0), else its
    representation."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return ("number", float(value))
    return ("other", repr(value))


MAX_SWEEP_POINTS = 100_000


def parse_sweep(text: str) -> tuple[str, float, float, float]:
    """``KEY=start:stop:step`` -> (key, start, stop, step); a ValueError that says what is
    wrong (no '=', not three numbers, a zero step, a step away from stop)."""
    key, sep, grid = text.partition("=")
    parts = grid.split(":")
    if not sep or not key or len(parts) != 3:
        raise ValueError(f"expected KEY=start:stop:step (entry.flight_path_angle_deg=-8:-5:0.05),"
                         f" got {text!r}")
    try:
        start, stop, step = (float(p) for p in parts)
    except ValueError:
        raise ValueError(f"start, stop and step must be numbers, got {grid!r}") from None
    if not all(math.isfinite(v) for v in (start, stop, step)):
        raise ValueError(f"start, stop and step must be finite, got {grid!r}")
    if step == 0:
        raise ValueError("the step is zero: the sweep would never end")
    if (stop - start) * step < 0:
        raise ValueError(f"a step of {step:g} goes away from stop ({start:g} to {stop:g}): the "
                         "sweep would never end")
    return key, start, stop, step


def sweep_plan(plan: Plan, text: str, per_point: int = 1) -> Plan:
    """``plan`` on a grid of one key (``--sweep``): point g is start + g step, up to stop
    (within 1e-9 of a step); at each point ``per_point`` samples, the draws 0 (the nominal) to
    per_point - 1 of the other dispersed keys (1: the nominal case at every point).
    ValueError or CaseFileError (the key, a grid point outside its bounds) before any work."""
    key, start, stop, step = parse_sweep(text)
    span = (stop - start) / step            # >= 0; an infinity where stop - start overflows
    if not span < MAX_SWEEP_POINTS:
        raise ValueError(f"(stop - start)/step = {span:.6g}: more than {MAX_SWEEP_POINTS:,} "
                         "grid points")
    n = math.floor(span + 1e-9) + 1
    if n > MAX_SWEEP_POINTS:
        raise ValueError(f"{n:,} grid points, more than {MAX_SWEEP_POINTS:,}")
    if n * per_point > MAX_SAMPLES:
        raise ValueError(f"{n:,} grid points of {per_point:,} samples: more than "
                         f"{MAX_SAMPLES:,} samples")
    values = [rounded(start + i * step) for i in range(n)]
    if len(set(values)) != n:
        raise ValueError(f"a step of {step:g} is below the 12 significant digits a grid point "
                         f"is written with near {start:g}: points would repeat")
    where = Where("--sweep", None, key, CaseFileError)
    parts = key.split(".")
    check = (_key_table(parts[0], parts[1], plan.case) if len(parts) == 2 and parts[0] in BLOCKS
             else None)
    if check is None or key == "atmosphere.model":
        where.fail(f"not a numeric key of the case (sweepable: "
                   f"{', '.join(k for k in dispersible(plan.case) if k != 'atmosphere.model')})")
    for value in (values[0], values[-1]):          # the grid is monotonic: its ends
        try:
            check(value, Where("--sweep", None, key, CaseFileError))
        except CaseFileError as err:
            where.fail(f"the grid reaches {value!r}, outside the key's bounds ({err.message})")
    block, name = parts
    written = plan.tree.get(block, {})
    sweep = Dispersion(key, "grid", written.get(name) if isinstance(written, dict) else None,
                       values=tuple(values))
    others = tuple(d for d in plan.dispersions if d.key != key)
    return Plan(plan.case, plan.tree, others if per_point > 1 else (),
                replace(plan.settings, samples=n * per_point), plan.file, plan.name, plan.where,
                sweep=sweep, per_point=per_point)
