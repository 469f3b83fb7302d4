"""The architecture, frozen: the import DAG between layers, one registration per figure, the
integrator door that raises instead of returning a number it did not reach, and a bound on the
complexity of the functions of the input and output layers."""
import ast
import functools
import pathlib

import numpy as np
import pytest

import glidecli
from glidecli import REPORT_FIGURES

PACKAGE = pathlib.Path(glidecli.__file__).parent


@functools.lru_cache(maxsize=None)
def _parsed(path):
    """The syntax tree of the module at ``path``, parsed once for all the tests here (they
    only read it)."""
    return ast.parse(path.read_text(encoding="utf-8"))


def _sources():
    """The package's modules: every .py file but the example scripts shipped as data
    (glidecli/data/examples, a user's scripts that import glidecli like any other user)."""
    return sorted(p for p in PACKAGE.rglob("*.py")
                  if p.relative_to(PACKAGE).parts[0] != "data")

# layer (every top-level module and package of glidecli) -> the glidecli layers it may import
# besides itself and the package's own __init__ (__version__, REPORT_FIGURES).  The arrows form a
# DAG (tested below); a new module must add its line here.
ALLOWED = {
    "__init__": {"api"},      # the facade: its __getattr__ loads the API on first use
    "interrupts": set(),
    "options": set(),         # the frozen options of a run
    "progress": set(),
    "inputs": set(),          # the YAML toolkit of the spec and the case files
    "processes": {"interrupts"},
    "solver": set(),
    "units": set(),
    "motion": {"solver", "units"},
    "results": set(),
    "spec": {"inputs"},
    "figures": {"solver", "units", "results", "spec"},
    "checks": {"figures", "motion", "solver", "units", "results", "spec", "options"},
    "statements": {"figures", "motion", "solver", "units", "results", "spec", "checks", "writers"},
    "writers": {"results", "spec", "checks", "interrupts"},
    "simulation": {"spec", "units", "motion", "solver", "writers", "results", "processes",
                 "progress", "inputs",
                 "interrupts"},     # montecarlo's Dask engine: Ctrl-C while it waits
    "datadict": {"figures", "spec", "writers"},
    "resources": {"datadict"},
    "buildcache": {"writers"},
    # validate -> compute -> render -> write, verify cached: never the report, never cli
    "pipeline": {"buildcache", "checks", "figures", "results", "processes", "progress", "spec",
                 "options",
                 "writers"},
    # exactly what the report uses: pipeline (compute, renderer, parallel_map, validate_all,
    # run_verify, write_files, check_output_dir), buildcache (its key, its manifest entry),
    # checks (is_failure, VERIFICATION_LIMIT), claims (evaluate_all), datadict (the CSV
    # columns), simulate (the validity map), units (the Earth's radius), writers (CSV, plot,
    # verify rows), progress
    "report": {"pipeline", "buildcache", "checks", "statements", "datadict", "simulation", "units",
               "writers", "progress", "options"},
    # the Python API: the layers' results as data, for notebooks and scripts
    "api": {"inputs", "motion", "spec", "pipeline", "datadict", "statements", "simulation",
            "writers"},
    # the command line may import anything but its own launchers
    "cli": {"interrupts", "options", "progress", "inputs", "processes", "solver", "units",
            "motion", "results", "spec", "figures", "checks", "statements", "writers",
            "simulation", "datadict", "resources", "buildcache", "pipeline", "report"},
    "entry": {"cli"},          # the launchers: the only importers of cli
    "__main__": {"entry"},
}


def _layer(path):
    rel = path.relative_to(PACKAGE)
    return rel.parts[0].removesuffix(".py")


def _imports(path):
    """The glidecli layers a module imports (relative and absolute imports)."""
    tree = _parsed(path)
    depth = len(path.relative_to(PACKAGE).parts) - 1       # folders below the package root
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                up = node.level - 1                          # 1 = this folder
                if up > depth:
                    continue
                base = list(path.relative_to(PACKAGE).parts[:depth - up])
                parts = base + (node.module.split(".") if node.module else [])
                if parts:
                    found.add(parts[0].removesuffix(".py"))
                else:       # from . import X at the root: X is a module, or a name of __init__
                    for alias in node.names:
                        is_module = ((PACKAGE / f"{alias.name}.py").exists()
                                     or (PACKAGE / alias.name).is_dir())
                        found.add(alias.name if is_module else "__init__")
            elif node.module and node.module.split(".")[0] == "glidecli":
                parts = node.module.split(".")
                found.add(parts[1] if len(parts) > 1 else "__init__")
        elif isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == "glidecli":
                    found.add(parts[1] if len(parts) > 1 else "__init__")
    return found


def test_layers_import_only_what_lies_below_them():
    bad = []
    for path in _sources():
        layer = _layer(path)
        imported = _imports(path) - {layer}
        if "cli" in imported and layer not in ("entry", "__main__"):   # the launchers
            bad.append(f"{path.relative_to(PACKAGE)} imports cli")
        extra = imported - ALLOWED.get(layer, set()) - {"__init__"}
        if extra:
            bad.append(f"{path.relative_to(PACKAGE)} ({layer}) imports {sorted(extra)}")
    assert not bad, bad


def test_every_module_has_its_arrows_written_down():
    layers = {_layer(path) for path in _sources()}
    assert layers == set(ALLOWED), (sorted(layers - set(ALLOWED)), sorted(set(ALLOWED) - layers))
    assert all(ALLOWED[layer] <= set(ALLOWED) for layer in ALLOWED)


def test_the_allowed_arrows_have_no_cycle():
    order = []          # layers, each after everything it may import (a topological order)

    def place(layer, path=()):
        assert layer not in path, " -> ".join([*path, layer])
        if layer not in order:
            for below in sorted(ALLOWED[layer]):
                place(below, (*path, layer))
            order.append(layer)

    for layer in sorted(ALLOWED):
        place(layer)
    assert len(order) == len(ALLOWED)


def test_the_pipeline_never_imports_the_report_or_the_command_line():
    assert not _imports(PACKAGE / "pipeline.py") & {"report", "cli"}
    assert not {"report", "cli"} & ALLOWED["pipeline"]


def test_every_dpi_default_is_one_of_the_packages_constants():
    """A default resolution is FIGURE_DPI, SIMULATE_DPI or NOTEBOOK_DPI (glidecli/__init__),
    never a number written where it is used: no parameter or field named ``dpi`` (or
    ``default_dpi``) defaults to a literal, and no module but the package's own states a
    ``DPI`` number, so the CLI's --dpi, the API and the writers cannot drift apart.  (None is
    "the figure's own"; writers/mathtext.py overrides matplotlib's MathTextParser.parse,
    whose dpi=72 is its signature's: points, not an image's resolution.)"""
    literal = []
    for path in _sources():
        where = path.relative_to(PACKAGE).as_posix()
        if where == "writers/mathtext.py":
            continue
        for node in ast.walk(_parsed(path)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                args = node.args
                named = args.posonlyargs + args.args
                pairs = list(zip(named[len(named) - len(args.defaults):], args.defaults))
                pairs += [(a, d) for a, d in zip(args.kwonlyargs, args.kw_defaults) if d]
                literal += [f"{where}:{d.lineno} {node.name}({a.arg}={d.value})"
                            for a, d in pairs if a.arg in ("dpi", "default_dpi")
                            and isinstance(d, ast.Constant) and d.value is not None]
            elif isinstance(node, ast.Call):           # image_options(default_dpi=120)
                literal += [f"{where}:{k.value.lineno} {k.arg}={k.value.value}"
                            for k in node.keywords if k.arg == "default_dpi"
                            and isinstance(k.value, ast.Constant)]
            elif isinstance(node, (ast.Assign, ast.AnnAssign)) and path != PACKAGE / "__init__.py":
                targets = node.targets if isinstance(node, ast.Assign) else [node.target]
                literal += [f"{where}:{node.lineno} {t.id} = {node.value.value}"
                            for t in targets if isinstance(t, ast.Name)
                            and (t.id == "dpi" or t.id.endswith("DPI"))
                            and isinstance(node.value, ast.Constant)]
    assert not literal, literal
    assert (glidecli.FIGURE_DPI, glidecli.SIMULATE_DPI, glidecli.NOTEBOOK_DPI) == (150, 120, 100)


# --------------------------------------------------------------------------- import cycles
def _module_name(path):
    """glidecli.x.y of a source file (a package's __init__.py is the package)."""
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _import_nodes(path):
    """Every node of ``path``, but the body of the root __init__'s ``__getattr__`` and of its
    ``if TYPE_CHECKING:``: the facade that loads glidecli.api on first use of
    ``glidecli.figure`` and the like, when glidecli has long finished importing, and the same
    names for a type checker only (never run), so neither arrow can close an import-order
    cycle (test_api holds that ``import glidecli`` loads no API)."""
    tree = _parsed(path)
    skipped = set()
    if path == PACKAGE / "__init__.py":
        for node in tree.body:
            facade = isinstance(node, ast.FunctionDef) and node.name == "__getattr__"
            typing_only = (isinstance(node, ast.If) and isinstance(node.test, ast.Name)
                           and node.test.id == "TYPE_CHECKING")
            if facade or typing_only:
                skipped |= {id(n) for n in ast.walk(node)}
    return [n for n in ast.walk(tree) if id(n) not in skipped]


def _module_graph():
    """{module: the glidecli modules it imports}, every import statement counted: at module
    level and inside functions (this package defers heavy imports into the functions that need
    them, and an import cycle there fails only when that function runs).  ``from P import X``
    is an arrow to P.X when that is a module, else to P (its __init__); the parent packages an
    import runs implicitly are not arrows (a package's __init__ exposes its submodules)."""
    modules = {_module_name(p): p for p in _sources()}
    graph = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        found = set()
        for node in _import_nodes(path):
            if isinstance(node, ast.Import):
                found |= {a.name for a in node.names if a.name in modules}
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[:len(package.split(".")) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                for alias in node.names:
                    if f"{target}.{alias.name}" in modules:
                        found.add(f"{target}.{alias.name}")
                    elif target in modules:
                        found.add(target)
        graph[name] = found - {name}
    return graph


def _cycles(graph):
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while not component or component[-1] != v:
                component.append(stack.pop())
                on_stack.discard(component[-1])
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_the_cycle_finder_sees_function_level_imports_and_the_old_circle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []
    graph = _module_graph()
    assert "glidecli.pipeline" in graph["glidecli.report.cache"]   # imported inside functions
    graph["glidecli.pipeline"].add("glidecli.report")       # the circle report.py once made
    assert any({"glidecli.pipeline", "glidecli.report", "glidecli.report.cache"} <= set(c)
               for c in _cycles(graph))


def test_no_import_cycle_between_glidecli_modules():
    graph = _module_graph()
    cycles = _cycles(graph)
    assert not cycles, [{m: sorted(graph[m] & set(c)) for m in c} for c in cycles]


def test_the_solver_never_integrates():
    for path in (PACKAGE / "solver").rglob("*.py"):
        assert "solve_ivp" not in path.read_text(encoding="utf-8"), path


# numpydoc's words for a type -> the annotation that says it (glidecli/solver/types.py)
NUMPYDOC_TYPES = {
    "array_like": {"ArrayLike"}, "ndarray": {"FloatArray"}, "ndarray of bool": {"BoolArray"},
    "float or ndarray": {"FloatOrArray", "Real"}, "float": {"float"}, "int": {"int"},
    "bool": {"bool"}, "dict of ndarray": {"dict[str, FloatArray]"},
    "tuple of float": {"tuple[float, float]"}, "sequence of float": {"Vector"},
    "sequence of float or ndarray": {"Vector"}, "list of float": {"list[float]"},
    "list of float or list of ndarray": {"Rates"},
}


def _numpydoc_sections(doc):
    """{"Parameters": [...], "Returns": [...]}: the unindented lines of each section."""
    sections, current, lines = {}, None, doc.splitlines()
    for line, underline in zip(lines, [*lines[1:], ""]):
        if line.strip() and underline.strip() and set(underline.strip()) == {"-"}:
            current = sections.setdefault(line.strip(), [])
        elif current is not None and line.strip() and not line.startswith(" "):
            if set(line.strip()) != {"-"}:
                current.append(line.strip())
    return sections


def _numpydoc_type(text):
    """The annotations a numpydoc type allows ("array_like [1]" -> {"ArrayLike"})."""
    words = text.split("[")[0].strip().removesuffix(", optional").strip()
    return NUMPYDOC_TYPES.get(words, {f"<no annotation for {words!r}>"})


def test_the_solvers_docstrings_and_annotations_agree():
    """Issue 33: the numpydoc of the solver (and of the equations of motion) states every type,
    and each annotation says the same thing: a parameter documented ``array_like`` is annotated
    ArrayLike (and converted), one used in arithmetic as it comes is ``float or ndarray``."""
    paths = sorted((PACKAGE / "solver").glob("*.py")) + [PACKAGE / "motion" / "equations.py"]
    bad, seen = [], 0
    for path in paths:
        for node in ast.walk(_parsed(path)):
            doc = ast.get_docstring(node) if isinstance(node, ast.FunctionDef) else None
            if not doc:
                continue
            sections = _numpydoc_sections(doc)
            where = f"{path.name}: {node.name}"
            annotated = {a.arg: ast.unparse(a.annotation) for a in node.args.args
                         if a.annotation is not None}
            for line in sections.get("Parameters", []):
                names, _, words = line.partition(" : ")
                for name in (n.strip() for n in names.split(",")):
                    seen += 1
                    if annotated.get(name) not in _numpydoc_type(words):
                        bad.append(f"{where}({name}): {words!r} vs {annotated.get(name)}")
            returned = []
            for line in sections.get("Returns", []):
                names, _, words = line.rpartition(" : ") if " : " in line else ("", "", line)
                returned += [_numpydoc_type(words)] * len(names.split(",") if names else [1])
            if returned and node.returns is not None:
                seen += 1
                got = ast.unparse(node.returns)
                inner = got.removeprefix("tuple[").removesuffix("]").split(", ")
                ok = (got in returned[0] if len(returned) == 1 else len(inner) == len(returned)
                      and all(t in allowed for t, allowed in zip(inner, returned)))
                if not ok:
                    bad.append(f"{where} returns {[sorted(r) for r in returned]} vs {got}")
    assert seen > 200 and not bad, (seen, bad)


def test_every_integration_goes_through_the_one_door():
    users = [p.relative_to(PACKAGE).as_posix() for p in _sources()
             if "solve_ivp(" in p.read_text(encoding="utf-8")]
    assert users == ["motion/integrate.py"]


def _bound_from_motion(path, tree):
    """The names a module binds by importing from glidecli.motion (functions, or the modules)."""
    depth = len(path.relative_to(PACKAGE).parts) - 1
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(path.relative_to(PACKAGE).parts[:depth - (node.level - 1)])
                parts = base + (node.module.split(".") if node.module else [])
            else:
                parts = (node.module or "").split(".")[1:] if (
                    node.module or "").startswith("glidecli") else [None]
            for alias in node.names:
                full = parts + [alias.name]
                if full[:1] == ["motion"]:
                    names.add(alias.asname or alias.name)
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("glidecli.motion") and alias.asname:
                    names.add(alias.asname)
    return names


def _root_name(expr):
    """The name an expression such as ``RHS[model]``, ``eq.vertical_rhs`` or a call of a
    factory of motion's (``heated(RHS[model], ...)``) starts from."""
    while isinstance(expr, (ast.Attribute, ast.Subscript, ast.Call)):
        expr = expr.func if isinstance(expr, ast.Call) else expr.value
    return expr.id if isinstance(expr, ast.Name) else None


def _integrate_calls(tree):
    """(call, enclosing function or module) for every call of ``integrate(...)``."""
    scopes = [tree] + [n for n in ast.walk(tree)
                       if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]
    found = {}
    for scope in scopes:
        for node in ast.walk(scope):
            if isinstance(node, ast.Call) and (
                    (isinstance(node.func, ast.Name) and node.func.id == "integrate")
                    or (isinstance(node.func, ast.Attribute) and node.func.attr == "integrate")):
                found[node] = scope            # the innermost scope is walked last
    return found.items()


def test_every_integrated_right_hand_side_comes_from_motion():
    """No layer above motion/ defines the equations it integrates: the first argument of every
    integrate(...) is a name imported from glidecli.motion (or a variable set from one, as
    ``rhs = RHS[model]``), never a local def or a lambda."""
    bad, calls = [], 0
    for path in _sources():
        if _layer(path) == "motion":
            continue
        tree = _parsed(path)
        motion = _bound_from_motion(path, tree)
        for call, scope in _integrate_calls(tree):
            calls += 1
            where = f"{path.relative_to(PACKAGE)}:{call.lineno}"
            first = call.args[0] if call.args else None
            root = _root_name(first) if first is not None else None
            if root in motion:
                continue
            sources = [node.value for node in ast.walk(scope) if isinstance(node, ast.Assign)
                       and any(isinstance(t, ast.Name) and t.id == root for t in node.targets)]
            if root is None or not sources or any(_root_name(v) not in motion
                                                  for v in sources):
                bad.append(f"{where}: integrate({ast.unparse(first) if first else ''}, ...)")
    assert calls >= 10, calls          # the test sees the checks' integrations
    assert not bad, bad


def test_no_right_hand_side_is_defined_outside_motion():
    bad = []
    for path in _sources():
        if _layer(path) == "motion":
            continue
        for node in ast.walk(_parsed(path)):
            names = []
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                names = [node.name]
            elif isinstance(node, ast.Assign):
                names = [t.id for t in node.targets if isinstance(t, ast.Name)]
            bad += [f"{path.relative_to(PACKAGE)}:{node.lineno} {name}" for name in names
                    if name.endswith("_rhs")]
    assert not bad, bad


def test_every_report_figure_is_registered_once_with_its_columns():
    from glidecli.figures import registry
    from glidecli.spec import load_spec

    reg = registry()
    assert list(reg) == list(REPORT_FIGURES)
    assert set(load_spec().figures) == set(reg)
    for number, definition in reg.items():
        assert definition.columns, f"fig {number} declares no CSV columns"
        for name, column in definition.columns.items():
            assert column.unit and column.description.strip(), (number, name)


def test_the_contract_columns_are_declared_once_at_the_figure():
    """``@figure(N, ..., required=k)``: the CSV contract's leading columns are the first k
    declared columns, the family parameter first where the schema has a family; the data
    dictionary's REQUIRED and NO_FAMILY are derived from them."""
    from glidecli.datadict import NO_FAMILY, REQUIRED
    from glidecli.figures import registry

    for number, definition in registry().items():
        assert definition.required, f"fig {number} declares no required columns"
        assert REQUIRED[number] == " ".join(definition.required)
        family = definition.schema.family
        assert (number in NO_FAMILY) == (family is None)
        if family is not None:
            assert definition.required[0] == family[0], number


def test_the_validation_inputs_are_declared_by_the_checks_and_applied_at_one_door():
    """A figure's schema declares family, grid, params and its own conditions, applied by
    figures.figure_entry (no check imported); the validation inputs (with their conditions
    and budget) are declared by its check (@verifies) and read by checks.checked alone."""
    import dataclasses

    from glidecli.checks import check_def
    from glidecli.figures import registry

    for number, definition in registry().items():
        assert "validation" not in {f.name for f in dataclasses.fields(definition.schema)}
        assert check_def(number).function is not None, f"fig {number} has no check"
    callers = sorted(p.relative_to(PACKAGE).as_posix() for p in _sources()
                     if "apply_schema(" in p.read_text(encoding="utf-8"))
    assert callers == ["figures/__init__.py", "spec.py"]
    readers = sorted(p.relative_to(PACKAGE).as_posix() for p in _sources()
                     if 'read_section(entry, "validation"' in p.read_text(encoding="utf-8"))
    assert readers == ["checks/__init__.py"]


SECTIONS = ("homogeneous", "reentry", "shallow_sounding", "skip")


def test_figure_entries_are_typed_values_declared_once_by_their_validators():
    """Every schema gives frozen values (grid, params) declared once by their validators,
    every check a frozen value of validation inputs (or none); no string lookup of a figure
    parameter is left in the figure, check and claims modules (issue 33)."""
    import dataclasses
    import re

    from glidecli.checks import check_def
    from glidecli.figures import registry
    from glidecli.spec import rules_of as fields_of

    for number, definition in registry().items():
        inputs = check_def(number).validation      # None: a check without inputs
        for kind in (definition.schema.grid, definition.schema.params) + (
                (inputs,) if inputs is not None else ()):
            assert isinstance(kind, type) and kind.__dataclass_params__.frozen, number
            names = [f.name for f in dataclasses.fields(kind)]
            assert list(fields_of(kind)) == names and all(map(callable,
                                                              fields_of(kind).values()))
    lookup = re.compile(r"""(params|validation|grid|const|constants)\[["']""")
    for section in SECTIONS:
        for layer in ("figures", "checks", "statements"):
            text = (PACKAGE / layer / f"{section}.py").read_text(encoding="utf-8")
            assert not lookup.search(text), (layer, section, lookup.search(text))


@pytest.mark.slow
def test_the_fig_command_of_a_typed_figure_imports_no_check(tmp_path):
    """``glidecli fig 19`` validates and builds the figure from its own part of the spec entry:
    no module of glidecli.checks is imported (a process of its own, as the command runs)."""
    import subprocess
    import sys

    code = ("import sys\n"
            "from glidecli.cli import main\n"
            "try:\n"
            f"    main(['fig', '19', '--out', {str(tmp_path)!r}, '-q', '--format', 'png'])\n"
            "except SystemExit as done:\n"
            "    assert not done.code, done.code\n"
            "loaded = sorted(m for m in sys.modules if m.startswith('glidecli.checks'))\n"
            "assert 'glidecli.figures.reentry' in sys.modules\n"
            "assert not loaded, loaded\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "fig19.png").is_file() and (tmp_path / "fig19.csv").is_file()


def test_registering_a_figure_twice_is_refused():
    from glidecli.figures import figure

    with pytest.raises(RuntimeError, match="registered twice"):
        for _ in range(2):
            figure(999, schema=None, columns={}, required=0)(lambda fig, const: None)


# --------------------------------------------------------------------------- the door
def _decay(t, y):
    return [-y[0]]


def test_integrate_returns_named_events_and_guards_its_dense_output():
    from glidecli.motion import IntegrationError, event, integrate

    half = event("half", lambda t, y: y[0] - 0.5, terminal=True, required=True)
    run = integrate(_decay, (0.0, 10.0), [1.0], events=[half], dense=True, what="test decay")
    t_half, y_half = run.first("half")
    assert run.terminated_by == "half"
    assert t_half == pytest.approx(np.log(2.0), rel=1e-11)
    assert run(0.3)[0] == pytest.approx(np.exp(-0.3), rel=1e-11)
    with pytest.raises(IntegrationError, match="outside the integrated interval"):
        run(5.0)            # beyond the terminal event: no silent extrapolation


def test_integrate_raises_when_a_required_event_does_not_occur():
    from glidecli.motion import IntegrationError, event, integrate

    never = event("ground", lambda t, y: y[0] + 1.0, terminal=True, required=True)
    with pytest.raises(IntegrationError, match="fig 99, C = 1: the expected event 'ground'"):
        integrate(_decay, (0.0, 5.0), [1.0], events=[never], what="fig 99, C = 1")


def test_integrate_raises_when_the_solver_stops_early():
    """A stiff problem with a tiny evaluation budget stops part-way: that is an error, not a
    solution whose dense output extrapolates (the old code returned sol.sol(5.0) = 1e112)."""
    from glidecli.motion import IntegrationError, integrate

    def stiff(t, y):
        return [-1e6 * (y[0] - np.cos(t))]

    with pytest.raises(IntegrationError, match="fig 7, stiff: more than 500 evaluations"):
        integrate(stiff, (0.0, 5.0), [0.0], budget=500, what="fig 7, stiff")


def test_integrate_raises_on_a_reported_solver_failure(monkeypatch):
    """The solver's step reports failure: an IntegrationError, whether the door steps the
    solver itself (DOP853) or hands it to solve_ivp (a class the door does not step)."""
    from scipy.integrate import DOP853

    from glidecli.motion import IntegrationError, integrate

    class ViaSolveIvp(DOP853):
        pass

    def failing(self):
        return False, "Required step size is less than spacing"

    monkeypatch.setattr(DOP853, "_step_impl", failing)
    for method in ("DOP853", ViaSolveIvp):
        with pytest.raises(IntegrationError,
                           match="fig 22, E = 1: the integrator failed: Required"):
            integrate(_decay, (0.0, 1.0), [1.0], what="fig 22, E = 1", method=method)


def test_verify_reports_a_failed_integration_as_a_failed_check(monkeypatch):
    """verify turns an IntegrationError into a failed row (exit 1), never a number."""
    import importlib

    from glidecli.checks import failures, verify_figure
    from glidecli.spec import load_spec

    door = importlib.import_module("glidecli.motion.integrate")   # the module, not the function
    monkeypatch.setitem(door.integrate.__kwdefaults__, "budget", 10)
    rows = verify_figure(load_spec(), 1)
    assert len(rows) == 1 and rows[0].measure == "error"
    assert "integration failed" in rows[0].note and "evaluations" in rows[0].note
    assert failures(rows) == rows


# --------------------------------------------------------------------------- complexity
COMPLEXITY_LIMIT = 20      # radon's cyclomatic complexity of one function
COMPLEXITY_HELD = ("writers", "report", "spec.py", "inputs", "simulation/case.py")


def _measured(blocks):
    """Every function radon measured in ``blocks`` (``cc_visit``'s: the functions, the classes
    and their methods), each once, with the closures inside them."""
    for block in blocks:
        if not hasattr(block, "methods"):    # a class's methods are in ``blocks`` themselves
            yield block
            yield from _measured(block.closures)


def test_no_function_of_the_input_and_output_layers_grows_too_complex():
    """The writers, the report, the spec, the input toolkit and the case file stay readable:
    no function has a cyclomatic complexity (as radon measures it) above the limit."""
    from radon.complexity import cc_visit

    paths = []
    for held in COMPLEXITY_HELD:
        target = PACKAGE / held
        paths += sorted(target.rglob("*.py")) if target.is_dir() else [target]
    assert len(paths) > 10 and all(p.is_file() for p in paths)
    too_complex = [f"{p.relative_to(PACKAGE)}:{f.lineno} {f.fullname}: {f.complexity}"
                   for p in paths for f in _measured(cc_visit(p.read_text(encoding="utf-8")))
                   if f.complexity > COMPLEXITY_LIMIT]
    assert not too_complex, too_complex


# --------------------------------------------------------------------------- no speed asserts
TESTS = pathlib.Path(__file__).resolve().parent
CLOCKS = {"time", "time_ns", "perf_counter", "perf_counter_ns", "monotonic", "monotonic_ns",
          "process_time", "process_time_ns", "thread_time", "thread_time_ns"}


class _ClockUse(ast.NodeVisitor):
    """Finds the tests' comparisons of clock readings: a clock (``time.perf_counter``, called or
    not, and its kin, ``resource.getrusage``, ``datetime.now``), or a name assigned from an
    expression holding one (``start``, ``elapsed = perf_counter() - start``, ``deadline``), is
    *timed*.  A timed value may bound a wait in the test of a ``while`` loop (``while alive()
    and time.time() < deadline``); anywhere else inside an ``assert`` or a comparison it is a
    claim about speed, which belongs to the benchmark (scripts/bench.py), not to the tests."""

    def __init__(self):
        self.time_modules, self.clock_names, self.timed = set(), set(), set()
        self.offences, self._while_tests = [], set()

    # which names are the time module, its clocks, and values computed from them
    def visit_Import(self, node):
        for alias in node.names:
            if alias.name in ("time", "resource", "datetime"):
                self.time_modules.add(alias.asname or alias.name)

    def visit_ImportFrom(self, node):
        for alias in node.names:
            if (node.module == "time" and alias.name in CLOCKS
                    or node.module == "resource" and alias.name == "getrusage"
                    or node.module == "datetime" and alias.name == "datetime"):
                self.clock_names.add(alias.asname or alias.name)

    def is_clock(self, node):
        """A clock (called or not: ``time.perf_counter`` passed to a helper counts)."""
        if isinstance(node, ast.Name):
            return node.id in self.clock_names
        if isinstance(node, ast.Attribute):
            if node.attr in ("now", "utcnow", "today") and "datetime" in ast.unparse(node.value):
                return True
            return (isinstance(node.value, ast.Name) and node.value.id in self.time_modules
                    and (node.attr in CLOCKS or node.attr == "getrusage"))
        return False

    def is_timed(self, node):
        return any(self.is_clock(sub) or isinstance(sub, ast.Name) and sub.id in self.timed
                   for sub in ast.walk(node))

    def _assigned(self, targets, value):
        if value is not None and self.is_timed(value):
            for target in targets:
                for sub in ast.walk(target):
                    if isinstance(sub, ast.Name):
                        self.timed.add(sub.id)

    def visit_Assign(self, node):
        self._assigned(node.targets, node.value)
        self.generic_visit(node)

    def visit_AugAssign(self, node):
        self._assigned([node.target], node.value)
        self.generic_visit(node)

    def visit_AnnAssign(self, node):
        self._assigned([node.target], node.value)
        self.generic_visit(node)

    def visit_NamedExpr(self, node):
        self._assigned([node.target], node.value)
        self.generic_visit(node)

    # where a timed value may not go
    def visit_While(self, node):
        self._while_tests.update(id(sub) for sub in ast.walk(node.test))
        self.generic_visit(node)

    def visit_Assert(self, node):
        if self.is_timed(node.test) or node.msg is not None and self.is_timed(node.msg):
            self.offences.append((node.lineno, ast.unparse(node)))
        self.generic_visit(node)

    def visit_Compare(self, node):
        if id(node) not in self._while_tests and self.is_timed(node):
            self.offences.append((node.lineno, ast.unparse(node)))
        self.generic_visit(node)


def clock_comparisons(source):
    """[(line, code)] of the comparisons of elapsed time in ``source`` (see _ClockUse).  Two
    passes: the names first (a name assigned after its use still counts), then the uses."""
    tree = ast.parse(source)
    names = _ClockUse()
    names.visit(tree)
    finder = _ClockUse()
    finder.time_modules, finder.clock_names = names.time_modules, names.clock_names
    finder.timed = names.timed
    finder.visit(tree)
    return sorted(dict(finder.offences).items())


def test_no_test_asserts_on_elapsed_time():
    """A test that compares elapsed time fails on a loaded machine and proves nothing about
    correctness: speed is measured by `make bench`.  Hang guards (no_hang: an alarm) and wait
    loops bounded by a deadline are allowed."""
    found = {path.name: hits for path in sorted(TESTS.glob("*.py"))
             if (hits := clock_comparisons(path.read_text(encoding="utf-8")))}
    assert not found, found


@pytest.mark.parametrize("source", [
    "import time\nstart = time.perf_counter()\nwork()\nassert time.perf_counter() - start < 2\n",
    "import time\nt0 = time.monotonic()\nwork()\nelapsed = time.monotonic() - t0\n"
    "assert elapsed < 2.0, elapsed\n",
    "from time import perf_counter as clock\nspent = 0.0\nfor x in y:\n    t = clock()\n"
    "    work(x)\n    spent += clock() - t\nassert spent < 2.0\n",
    "import time\nstart = time.time()\nwork()\nif time.time() - start > 2:\n    fail()\n",
    "import time\ndeadline = time.time() + 2\nwork()\nassert time.time() < deadline\n",
    "import resource\nr = resource.getrusage(resource.RUSAGE_SELF)\nwork()\n"
    "assert resource.getrusage(resource.RUSAGE_SELF).ru_utime - r.ru_utime < 1\n",
    "import datetime\nt = datetime.datetime.now()\nwork()\n"
    "assert (datetime.datetime.now() - t).total_seconds() < 1\n",
    "import time\ndef test():\n    assert took(time.perf_counter) < 1\n",
], ids=["perf_counter", "elapsed-name", "from-import-alias", "if-then-fail", "deadline-assert",
        "getrusage", "datetime", "clock-passed-on"])
def test_the_elapsed_time_checker_finds_speed_asserts(source):
    assert clock_comparisons(source)


@pytest.mark.parametrize("source", [
    "import time\ndeadline = time.time() + 60\nwhile alive() and time.time() < deadline:\n"
    "    time.sleep(0.05)\nassert not alive()\n",
    "import time\nstart = time.perf_counter()\nwork()\nprint(f'{time.perf_counter() - start} s')\n",
    "import time\ntime.sleep(0.3)\nassert proc.wait(timeout=60) == 0\n",
    "assert elapsed_budget < 2  # a name that merely sounds like time\n",
], ids=["deadline-wait", "printed", "sleep-and-timeout", "not-a-clock"])
def test_the_elapsed_time_checker_allows_waits_and_guards(source):
    assert clock_comparisons(source) == []


def test_the_command_line_is_a_package_of_small_typed_modules():
    """cli/ as pip-tools lays its scripts out: no module of 300 lines or more, every shared
    option a decorator defined once (cli/options.py), one guard of the commands' failures and
    one preamble of their work (cli/common.py: no command defines a closure to guard), and no
    private name imported from one of its modules into another."""
    import ast

    folder = PACKAGE / "cli"
    sizes = {p.name: len(p.read_text(encoding="utf-8").splitlines())
             for p in folder.glob("*.py")}
    assert max(sizes.values()) < 300, sizes
    for path in folder.glob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level:
                private = [a.name for a in node.names
                           if a.name.startswith("_") and not a.name.startswith("__")]
                assert not private, (path.name, node.module, private)
            if isinstance(node, ast.FunctionDef) and node.name.endswith("_cmd"):
                nested = [n.name for n in ast.walk(node)
                          if isinstance(n, ast.FunctionDef) and n is not node]
                assert nested in ([], ["show"]), (node.name, nested)   # verify's table hook
                names = {d.id if isinstance(d, ast.Name) else getattr(d, "attr", "")
                         for d in node.decorator_list}
                assert "guarded" in names, node.name
    options = (folder / "options.py").read_text(encoding="utf-8")
    for name in ("spec_option", "out_option", "jobs_option", "image_options",
                 "verbosity_options", "force_option", "table_format_option"):
        assert f"def {name}(" in options
        for path in folder.glob("*.py"):
            if path.name != "options.py":
                assert f"def {name}(" not in path.read_text(encoding="utf-8"), (path, name)


def test_no_private_name_is_imported_across_modules():
    """A name one module imports from another of glidecli is that module's public door, never
    its private ``_name`` (14 such imports once grew, each a promise nobody had made)."""
    import ast

    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (
                    node.level or (node.module or "").split(".")[0] == "glidecli"):
                found += [f"{path.relative_to(PACKAGE)}: {node.module}.{a.name}"
                          for a in node.names
                          if a.name.startswith("_") and not a.name.startswith("__")]
    assert not found, found
