"""The run side never imports SymPy: the one-way split of the two flows, checked on the source.

The run side is ``src/postint/numeric``, ``src/postint/report``, ``src/postint/bench``, ``src/postint/advise``,
``src/postint/mdof.py`` and the card's figures and pages (``postint.card.figures``, ``.page``,
``.notebook``; its derive half, ``postint.card.derive``, is on the derive side). None of its modules may import ``sympy``,
``postint.symbolic`` or ``postint.symbols`` (the public name of
``postint.symbolic.symbols``), neither directly nor through another module of
``postint`` or ``derivations`` that imports them when it is imported itself. The one exception is
a scene module (``postint.report.scenes.*``) that declares ``needs_sympy=True``:
it may import them inside its functions, so that SymPy loads only when such a
scene runs. The check reads each module's syntax tree, so an import hidden in a
function body is found without running the function.
"""

from __future__ import annotations

import ast

import pytest
from repo_paths import ROOT

SRC = ROOT / "src"
RUN_SIDE = ("postint.numeric", "postint.report", "postint.bench", "postint.advise", "postint.mdof",
            "postint.card.figures", "postint.card.page", "postint.card.notebook")
SCENES = "postint.report.scenes"


def forbidden(module: str) -> bool:
    """Whether importing ``module`` is importing SymPy or the derive side's symbolic code."""
    return any(module == f or module.startswith(f + ".") for f in ("sympy", "postint.symbolic", "postint.symbols"))


def _in(module: str, packages) -> bool:
    return any(module == p or module.startswith(p + ".") for p in packages)


def module_sources() -> dict[str, str]:
    """Dotted module name -> source text, for every module under ``src/postint`` and ``derivations``
    (the registry imports the derive side: a run-side import of it counts)."""
    out = {}
    paths = [(SRC, p) for p in (SRC / "postint").rglob("*.py")]
    paths += [(ROOT, p) for p in (ROOT / "derivations").rglob("*.py")]
    for base, path in sorted(paths):
        parts = list(path.relative_to(base).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path.read_text(encoding="utf-8")
    return out


def _with_parents(module: str) -> set[str]:
    """Importing ``a.b.c`` runs ``a`` and ``a.b`` too."""
    parts = module.split(".")
    return {".".join(parts[:i]) for i in range(1, len(parts) + 1)}


def _absolute(package: str, module: str | None, level: int) -> str:
    """The absolute name of ``from <level dots><module> import ...`` in ``package``."""
    if not level:
        return module or ""
    base = package.split(".")
    base = base[: len(base) - (level - 1)] if level > 1 else base
    return ".".join(base + ([module] if module else []))


def imports(name: str, source: str, is_package: bool = False) -> tuple[set[str], set[str]]:
    """The modules ``name`` imports: ``(at import time, inside functions)``.

    Statements at module level and in class bodies run when the module is
    imported; those inside a function (or lambda) run when it is called.
    ``importlib.import_module("x")`` and ``__import__("x")`` with a literal
    name count as imports of ``x``.
    """
    package = name if is_package else name.rpartition(".")[0]
    eager: set[str] = set()
    lazy: set[str] = set()

    def resolve(module: str | None, level: int) -> str:
        return _absolute(package, module, level)

    def visit(node, in_function: bool) -> None:
        found: list[str] = []
        if isinstance(node, ast.Import):
            found = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = resolve(node.module, node.level)
            found = [base] + [f"{base}.{a.name}" for a in node.names if a.name != "*"]
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant) \
                and isinstance(node.args[0].value, str):
            f = node.func
            if (isinstance(f, ast.Attribute) and f.attr == "import_module") or \
                    (isinstance(f, ast.Name) and f.id in ("import_module", "__import__")):
                found = [node.args[0].value]
        for m in found:
            (lazy if in_function else eager).update(_with_parents(m))
        inner = in_function or isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
        for child in ast.iter_child_nodes(node):
            visit(child, inner)

    visit(ast.parse(source, filename=name), False)
    return eager, lazy


def declares_sympy(source: str) -> bool:
    """Whether the module builds a ``Scene(...)`` with ``needs_sympy=True`` (keyword or 8th argument)."""
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call) and getattr(node.func, "id", getattr(node.func, "attr", None)) == "Scene":
            for kw in node.keywords:
                if kw.arg == "needs_sympy" and isinstance(kw.value, ast.Constant) and kw.value.value is True:
                    return True
            if len(node.args) >= 8 and isinstance(node.args[7], ast.Constant) and node.args[7].value is True:
                return True
    return False


def sympy_helper(name: str, sources: dict, table: dict) -> bool:
    """A helper module of the scenes (``NEEDS_SYMPY = True`` at module level) that only scene
    modules declaring ``needs_sympy=True`` import."""
    tree = ast.parse(sources[name])
    flagged = any(
        isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "NEEDS_SYMPY" for t in node.targets)
        and isinstance(node.value, ast.Constant) and node.value.value is True
        for node in tree.body
    )
    users = [n for n, (eager, lazy) in table.items() if n != name and name in eager | lazy]
    return flagged and bool(users) and all(_in(u, (SCENES,)) and declares_sympy(sources[u]) for u in users)


def violations(sources: dict[str, str]) -> list[str]:
    """Every breach of the rule among ``sources`` (module name -> source text), as messages."""
    packages = {n for n in sources if any(m.startswith(n + ".") for m in sources)}
    table = {n: imports(n, s, n in packages) for n, s in sources.items()}

    def reach(module: str) -> dict[str, list[str]]:
        """Modules imported when ``module`` is imported, each with the chain that imports it."""
        chains = {module: [module]}
        todo = [module]
        while todo:
            m = todo.pop()
            for nxt in sorted(table.get(m, (set(), set()))[0]):
                if nxt not in chains:
                    chains[nxt] = chains[m] + [nxt]
                    todo.append(nxt)
        return chains

    def bad(module: str) -> list[str] | None:
        for m, chain in sorted(reach(module).items()):
            if forbidden(m):
                return chain
        return None

    out = []
    for name in sorted(n for n in sources if _in(n, RUN_SIDE)):
        chain = bad(name)
        if chain:
            out.append(f"{name} imports {chain[-1]} when imported: {' -> '.join(chain)}")
        allowed = _in(name, (SCENES,)) and (declares_sympy(sources[name]) or sympy_helper(name, sources, table))
        for m in sorted(table[name][1]):
            chain = bad(m)
            if chain and not allowed:
                out.append(f"{name} imports {chain[-1]} inside a function ({' -> '.join(chain)}) but is not a "
                           "scene module declaring needs_sympy=True")
    return out


def test_run_side_never_imports_sympy():
    sources = module_sources()
    assert any(_in(n, ("postint.report.scenes",)) for n in sources)  # the walk found the run side
    assert violations(sources) == []


def test_the_scenes_that_import_sympy_declare_it():
    """The declared exception is used, and only by scene modules that declare it (a control on the parser)."""
    sources = module_sources()
    lazy_sympy = [n for n in sources if _in(n, RUN_SIDE) and any(forbidden(m) for m in imports(n, sources[n])[1])]
    assert lazy_sympy, "no run-side module imports SymPy lazily: the exception is unused, or the parser misses it"
    packages = {n for n in sources if any(m.startswith(n + ".") for m in sources)}
    table = {n: imports(n, s, n in packages) for n, s in sources.items()}
    assert all(_in(n, (SCENES,)) and (declares_sympy(sources[n]) or sympy_helper(n, sources, table)) for n in lazy_sympy), lazy_sympy


def test_the_check_catches_every_route():
    """Synthetic modules: each way in is reported, the declared lazy import is not."""
    base = {
        "postint": "",
        "postint.report": "",
        "postint.report.scenes": "",
        "postint.helper": "import sympy\n",
        "postint.clean": "import numpy\n",
        "derivations": "",
        "derivations.registry": "from postint.symbolic.methods import postintegration\n",
    }
    cases = {
        # module level, even in a declared scene
        "import sympy\nScene('a', 't', (), {}, (), run, needs_sympy=True)\n": True,
        # inside a function of an undeclared module
        "def run(ctx):\n    import sympy as sp\n    return sp\n": True,
        # inside a function, relative and aliased
        "def run(ctx):\n    from ...symbolic import symbols\n": True,
        # through another module that imports it at module level
        "from postint import helper\n": True,
        "def run(ctx):\n    import postint.helper\n": True,
        # through importlib
        "import importlib\ndef run(ctx):\n    importlib.import_module('postint.symbols')\n": True,
        # the public shim
        "from postint.symbols import parse\n": True,
        # the registry, which imports the derive side
        "def run(ctx):\n    from derivations.registry import METHODS\n": True,
        # a class body runs at import time
        "class A:\n    import sympy\n": True,
        # allowed: lazily, in a scene that declares it
        "def run(ctx):\n    import sympy\nSCENES = [Scene('a', 't', (), {}, (), run, needs_sympy=True)]\n": False,
        "def run(ctx):\n    import sympy\nSCENES = [Scene('a', 't', (), {}, (), run, 1, True)]\n": False,
        # allowed: a module that does not reach SymPy
        "from postint import clean\ndef run(ctx):\n    import numpy\n": False,
    }
    for source, expected in cases.items():
        found = violations({**base, "postint.report.scenes.x": source})
        assert bool(found) == expected, (source, found)
    # the same lazy import outside the scenes is not excused by a declaration
    src = "def run(ctx):\n    import sympy\nSCENES = [Scene('a', 't', (), {}, (), run, needs_sympy=True)]\n"
    assert violations({**base, "postint.numeric": "", "postint.numeric.x": src})


# ------------------------------------------------------------------ the layers

# The layers of postint follow the two flows (docs/STYLE: one-way dependencies).
#
# - the derive side (``postint.symbolic``, ``postint.codegen``, ``derivations``) never imports
#   the run side (``postint.numeric``, ``postint.report``, ``postint.bench``, ``postint.advise``),
#   nor the presentation layer; within it, ``symbolic`` is below ``codegen``, both below one
#   method's stages (``postint.pipeline``), and all below the driver ``derivations``;
# - ``postint.numeric`` never imports ``postint.report``, ``postint.bench`` or ``postint.advise``;
# - ``postint.report`` and ``postint.bench`` never import each other;
# - the presentation layer (``postint.presentation``: labels, styles, figures, Markdown tables)
#   sits below both report and bench, so it imports none of report, bench or advise;
# - no module imports another that imports it back, directly or round a longer cycle.
#
# Every import counts, at module level or inside a function: a lazy import is still an arrow
# of the design (it only moves the failure to run time).

DERIVE_SIDE = ("postint.symbolic", "postint.codegen", "postint.pipeline", "derivations", "postint.symbols")
RUN_LAYERS = ("postint.numeric", "postint.report", "postint.bench", "postint.advise", "postint.mdof")
PRESENTATION = ("postint.presentation",)

#: (importers, what they must not import, why)
LAYER_RULES = (
    (DERIVE_SIDE, RUN_LAYERS + PRESENTATION, "the derive side never imports the run side"),
    (("postint.symbolic", "postint.symbols"), ("postint.codegen", "postint.pipeline", "derivations"),
     "the exact engine is below codegen and the driver (derive -> codegen -> generated)"),
    (("postint.codegen",), ("postint.pipeline", "derivations"), "codegen is below the stages and the driver"),
    (("postint.pipeline",), ("derivations",), "one method's stages are below the driver"),
    (("postint.numeric",), ("postint.report", "postint.bench", "postint.advise"),
     "numeric is below report, bench and advise"),
    (("postint.report",), ("postint.bench",), "report and bench never import each other"),
    (("postint.bench",), ("postint.report",), "report and bench never import each other"),
    (PRESENTATION, ("postint.report", "postint.bench", "postint.advise"), "presentation is below report and bench"),
)


#: arrows against the rules that are still in the tree, each with why it waits; the test fails
#: when one of them goes (remove it here with its fix) as well as when a new one comes
PENDING: set[str] = set()
#: import cycles still in the tree
PENDING_CYCLES: list[list[str]] = []


def module_imports(name: str, source: str, sources: dict[str, str], is_package: bool) -> set[str]:
    """The modules of ``sources`` that ``name`` imports (anywhere in it), each as the module itself:
    ``from a.b import c`` is an arrow to ``a.b.c`` when that is a module, else to ``a.b``."""
    package = name if is_package else name.rpartition(".")[0]

    def resolve(module: str | None, level: int) -> str:
        return _absolute(package, module, level)

    def known(module: str) -> str | None:
        while module and module not in sources:
            module = module.rpartition(".")[0]
        return module or None

    out: set[str] = set()
    for node in ast.walk(ast.parse(source, filename=name)):
        found: list[str | None] = []
        if isinstance(node, ast.Import):
            found = [known(a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = resolve(node.module, node.level)
            found = [f"{base}.{a.name}" if f"{base}.{a.name}" in sources else known(base) for a in node.names]
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant) \
                and isinstance(node.args[0].value, str):
            f = node.func
            if (isinstance(f, ast.Attribute) and f.attr == "import_module") or \
                    (isinstance(f, ast.Name) and f.id in ("import_module", "__import__")):
                found = [known(node.args[0].value)]
        out.update(m for m in found if m and m != name)
    return out


def import_graph(sources: dict[str, str]) -> dict[str, set[str]]:
    packages = {n for n in sources if any(m.startswith(n + ".") for m in sources)}
    return {n: module_imports(n, s, sources, n in packages) for n, s in sources.items()}


def layer_violations(sources: dict[str, str]) -> list[str]:
    """Every arrow against :data:`LAYER_RULES` among ``sources``, as messages."""
    graph = import_graph(sources)
    out = []
    for importers, banned, why in LAYER_RULES:
        for name in sorted(n for n in graph if _in(n, importers)):
            for m in sorted(graph[name]):
                if _in(m, banned):
                    out.append(f"{name} imports {m}: {why}")
    return out


def import_cycles(sources: dict[str, str]) -> list[list[str]]:
    """The strongly connected groups of two or more modules of postint (Tarjan), sorted."""
    graph = {n: {m for m in ms if _in(m, ("postint",))} for n, ms in import_graph(sources).items()
             if _in(n, ("postint",))}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    groups: list[list[str]] = []

    def connect(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                groups.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            connect(v)
    return sorted(groups)


def test_the_layers_follow_the_flows():
    sources = module_sources()
    graph = import_graph(sources)
    # the walk sees every layer, and an arrow the rules allow (report -> numeric) is found
    for layer in ("postint.symbolic", "postint.codegen", "derivations", *RUN_LAYERS[:4]):
        assert any(_in(n, (layer,)) for n in sources), layer
    assert any(_in(n, ("postint.report",)) and any(_in(m, ("postint.numeric",)) for m in ms)
               for n, ms in graph.items())
    found = layer_violations(sources)
    assert sorted(v.partition(":")[0] for v in found) == sorted(PENDING), found


def test_no_import_cycles():
    assert import_cycles(module_sources()) == PENDING_CYCLES


LAYER_CASES = {
    # the arrows the layers forbid, each as a one-line module dropped into a small tree
    "symbolic imports codegen": ("postint.symbolic.x", "from postint import codegen\n", True),
    "derivations imports numeric": ("derivations.derive", "def f():\n    from postint.numeric import exact\n", True),
    "numeric imports report": ("postint.numeric.workprecision.plots", "from postint.report import plots\n", True),
    "numeric imports report lazily": ("postint.numeric.workprecision.methods",
                                      "def label():\n    from postint.report import styles\n", True),
    "numeric imports bench": ("postint.numeric.x", "import postint.bench.direct\n", True),
    "numeric imports advise": ("postint.numeric.x", "from postint.advise import search\n", True),
    "report imports bench": ("postint.report.scenes.direct", "from postint.bench import direct as bench\n", True),
    "bench imports report": ("postint.bench.work_precision", "def main():\n    from postint.report import store\n",
                             True),
    "bench imports report by importlib": ("postint.bench.x",
                                          "import importlib\nimportlib.import_module('postint.report.plots')\n", True),
    "presentation imports report": ("postint.presentation.styles", "from ..report import scene\n", True),
    # allowed arrows: run side over presentation and numeric, the derive side within itself
    "report imports numeric": ("postint.report.x", "from postint.numeric import exact\n", False),
    "bench imports presentation": ("postint.bench.x", "from postint.presentation import plots\n", False),
    "numeric imports presentation": ("postint.numeric.x", "from postint.presentation.styles import label\n", False),
    "codegen imports symbolic": ("postint.codegen.x", "from postint.symbolic import symbols\n", False),
    "codegen imports the stages": ("postint.codegen.x", "from postint import pipeline\n", True),
    "the stages import codegen": ("postint.pipeline", "from postint import codegen\n", False),
}

_TREE = {
    "postint": "", "postint.symbolic": "", "postint.symbolic.symbols": "", "postint.codegen": "", "postint.pipeline": "",
    "derivations": "", "postint.numeric": "", "postint.numeric.exact": "", "postint.numeric.workprecision": "",
    "postint.report": "", "postint.report.plots": "", "postint.report.styles": "", "postint.report.store": "",
    "postint.report.scene": "", "postint.report.scenes": "", "postint.bench": "", "postint.bench.direct": "",
    "postint.advise": "", "postint.advise.search": "", "postint.presentation": "",
    "postint.presentation.plots": "", "postint.presentation.styles": "",
}


@pytest.mark.parametrize("case", sorted(LAYER_CASES))
def test_the_layer_check_catches_each_arrow(case):
    """Synthetic modules: each forbidden arrow named in the rules is reported, the allowed ones are not."""
    name, source, expected = LAYER_CASES[case]
    found = layer_violations({**_TREE, name: source})
    assert bool(found) == expected, (case, found)


@pytest.mark.parametrize("cycle", [
    # direct and mdof importing each other (one of them lazily)
    {"postint.numeric.direct": "def f():\n    from postint.numeric.mdof import kernel\n",
     "postint.numeric.mdof": "from postint.numeric.direct import solve_direct\n"},
    # round three modules, by relative imports
    {"postint.numeric.a": "from . import b\n", "postint.numeric.b": "from .c import x\n",
     "postint.numeric.c": "from postint.numeric import a\n"},
])
def test_the_cycle_check_catches_a_cycle(cycle):
    found = import_cycles({"postint": "", "postint.numeric": "", **cycle})
    assert found == [sorted(cycle)]
    # the same modules without the arrow back: no cycle
    first = sorted(cycle)[0]
    assert import_cycles({"postint": "", "postint.numeric": "", **cycle, first: ""}) == []
