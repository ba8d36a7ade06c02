"""Scenes: one declared experiment each (a figure, a table, a sweep).

A :class:`Scene` declares everything its result depends on -- the kernel
modules it uses (``methods``), its parameters (``params``), the outputs it keeps
(``outputs``) -- and a ``run(ctx) -> Result`` function. The runner
(:mod:`postint.report.runner`) hashes those inputs together with the source of
the scene's module, of the report framework and of the exact solutions, and the
bytes of the kernel modules and derived records of the declared methods; an
unchanged hash means the stored result is reused and the scene is not run.

Rules a scene follows (the runner enforces the first three):

- it reaches kernels and derived records only through ``ctx.kernel(m)`` and
  ``ctx.record(m)`` for ``m`` in its ``methods``;
- ``Result.data`` holds only keys declared in ``outputs`` (an error norm needs
  no stored history): compute what ``ctx.wants(name)`` asks for;
- it imports SymPy only if it declares ``needs_sympy=True`` (and then lazily,
  inside ``run``);
- it calls ``ctx.progress(i, n, msg)`` in long loops.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import inspect
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

#: claim statuses of CONTRACT.md (claims.json)
STATUSES = ("reproduced", "interpreted", "erratum", "not-reproduced")

#: the repository root (src/postint/report/scene.py -> four levels up)
ROOT = Path(__file__).resolve().parents[3]
GENERATED = ROOT / "generated"

#: framework modules whose source is part of every scene's inputs (they shape
#: what a scene computes and stores, or how its figures are drawn); the runner
#: and the REPORT.md writer (``document``) are not: they only assemble stored results.
FRAMEWORK_MODULES = (
    "postint.exact",
    "postint.report.claims",
    "postint.report.markdown",
    "postint.report.plots",
    "postint.report.scene",
)


@dataclass(frozen=True)
class Scene:
    """One declared experiment.

    Parameters
    ----------
    name : unique; the stored result is ``generated/report/.scenes/<name>.json``
        and ``make report SCENE=<name>`` runs it alone.
    title : the heading of its section in REPORT.md.
    methods : kernel modules ``postint_kernels.<m>`` (and derived records
        ``generated/derived/<m>.json``) it uses; part of its inputs.
    params : everything else it declares (eps list, dt, t_f, ...); JSON-able;
        part of its inputs.
    outputs : the keys of ``Result.data`` it keeps (and computes).
    run : ``run(ctx) -> Result``.
    order : position of its section in REPORT.md (then by name).
    needs_sympy : True only if it needs a symbolic result.
    sources : extra modules (dotted names, e.g. ``"postint.experiments"``) whose
        source is part of its inputs, beyond its own module and the framework.
    """

    name: str
    title: str
    methods: tuple[str, ...]
    params: dict
    outputs: tuple[str, ...]
    run: Callable[["Context"], "Result"]
    order: int = 100
    needs_sympy: bool = False
    sources: tuple[str, ...] = ()

    def __post_init__(self):
        if not self.name or not all(c.isalnum() or c in "_-" for c in self.name):
            raise ValueError(f"scene name {self.name!r}: use letters, digits, '_' and '-' only")
        for key in ("methods", "outputs", "sources"):
            if not isinstance(getattr(self, key), tuple):
                raise TypeError(f"scene {self.name!r}: {key} must be a tuple")
        try:
            canonical_json(self.params)
        except (TypeError, ValueError) as exc:  # ValueError: NaN or inf, which JSON cannot hold
            raise type(exc)(f"scene {self.name!r}: params must be JSON-able ({exc})") from None

    @property
    def module(self) -> str:
        """The module that defines the scene's ``run``."""
        return self.run.__module__


@dataclass
class Result:
    """What a scene keeps.

    Attributes
    ----------
    data : JSON-able numbers, keys among the scene's ``outputs``; stored, read
        by tests and REPORT.md.
    figures : file stem -> matplotlib Figure, saved as ``<stem>.png``
        (deterministic bytes, see :func:`postint.report.plots.png_bytes`).
    tables : heading -> markdown snippet for REPORT.md.
    claims : entries of claims.json, made by :func:`postint.report.claims.claim`
        (``id``, ``status`` one of :data:`STATUSES`, ``detail``, ``criterion``,
        ``control``, ``check``; optionally ``measured``, a dict of numbers).
    files : extra text files (e.g. CSV), name -> content.
    captions : figure stem -> caption printed under it in REPORT.md.
    """

    data: dict = field(default_factory=dict)
    figures: dict = field(default_factory=dict)
    tables: dict = field(default_factory=dict)
    claims: list = field(default_factory=list)
    files: dict = field(default_factory=dict)
    captions: dict = field(default_factory=dict)


class Context:
    """What a running scene sees: its params, outputs, kernels, records, progress."""

    def __init__(self, scene: Scene, out_dir: Path, derived_dir: Path | None = None, stream=None):
        self.scene = scene
        self.params = scene.params
        self.outputs = scene.outputs
        self.out_dir = Path(out_dir)
        self.derived_dir = Path(derived_dir) if derived_dir is not None else GENERATED / "derived"
        self._stream = stream if stream is not None else sys.stderr
        self._last = 0.0

    def wants(self, output: str) -> bool:
        """Whether the scene declared ``output`` (compute it only then)."""
        return output in self.outputs

    def _check_method(self, method: str) -> None:
        if method not in self.scene.methods:
            raise KeyError(
                f"scene {self.scene.name!r} uses method {method!r} but declares only {self.scene.methods}"
            )

    def kernel(self, method: str):
        """The generated kernel module ``postint_kernels.<method>``."""
        self._check_method(method)
        return importlib.import_module(f"postint_kernels.{method}")

    def record(self, method: str) -> dict:
        """The derived record ``generated/derived/<method>.json`` (strings; parse with SymPy)."""
        self._check_method(method)
        path = self.derived_dir / f"{method}.json"
        if not path.exists():
            raise FileNotFoundError(f"{path} does not exist: run `make derive` first")
        return json.loads(path.read_text())

    def progress(self, i: int, n: int, msg: str = "") -> None:
        """Report progress ``i`` of ``n`` (printed at most twice a second, and at the end)."""
        now = time.monotonic()
        if i >= n or now - self._last >= 0.5:
            self._last = now
            print(f"    {self.scene.name}: {i}/{n} {msg}".rstrip(), file=self._stream, flush=True)


# ---------------------------------------------------------------- inputs hash


def canonical_json(obj: Any) -> str:
    """One text per value: sorted keys, no whitespace variation, floats by repr."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=False)


def module_file(name: str) -> Path:
    """The source file of a module, found without importing it."""
    mod = sys.modules.get(name)
    origin = getattr(mod, "__file__", None) if mod is not None else None
    if origin is None:
        spec = importlib.util.find_spec(name)
        origin = spec.origin if spec is not None else None
    if origin is None or not origin.endswith(".py"):
        raise ModuleNotFoundError(f"no Python source for module {name!r}")
    return Path(origin)


def kernel_dir() -> Path | None:
    """The folder of the ``postint_kernels`` package (None if it is not there)."""
    spec = importlib.util.find_spec("postint_kernels")
    if spec is None:
        return None
    locs = list(spec.submodule_search_locations or [])
    return Path(locs[0]) if locs else None


_COMPILED = {".so", ".pyd", ".o", ".dll", ".dylib", ".pyc"}


def kernel_files(methods: tuple[str, ...], derived_dir: Path) -> list[Path]:
    """The kernel files a scene depends on: its methods' modules (any suffix,
    e.g. ``pi3.py`` and ``pi3.c``) and the package's shared runtime files
    (every file whose stem is not a method with a derived record). Compiled
    artefacts are left out: their bytes vary per build, their source does not."""
    kdir = kernel_dir()
    if kdir is None or not kdir.is_dir():
        return []
    all_methods = {p.stem for p in Path(derived_dir).glob("*.json")}
    out = []
    for p in sorted(kdir.iterdir()):
        if not p.is_file() or p.suffix in _COMPILED or p.name.startswith("."):
            continue
        if p.stem in methods or p.stem not in all_methods:
            out.append(p)
    return out


def inputs_hash(scene: Scene, derived_dir: Path | None = None) -> str:
    """sha256 over everything the scene's result depends on (see module doc)."""
    import numpy

    derived_dir = Path(derived_dir) if derived_dir is not None else GENERATED / "derived"
    h = hashlib.sha256()

    def put(tag: str, data: bytes) -> None:
        h.update(tag.encode() + b"\0" + len(data).to_bytes(8, "little") + data)

    put("spec", canonical_json(
        {
            "name": scene.name,
            "methods": list(scene.methods),
            "params": scene.params,
            "outputs": list(scene.outputs),
            "needs_sympy": scene.needs_sympy,
        }
    ).encode())
    versions = {"numpy": numpy.__version__}
    try:  # figures depend on the matplotlib version; the hash must not import it
        from importlib.metadata import version

        versions["matplotlib"] = version("matplotlib")
    except Exception:  # pragma: no cover - matplotlib missing: no figures either
        versions["matplotlib"] = ""
    put("versions", canonical_json(versions).encode())
    modules = sorted({scene.module, *FRAMEWORK_MODULES, *scene.sources})
    for name in modules:
        put("module:" + name, module_file(name).read_bytes().replace(b"\r\n", b"\n"))
    for p in kernel_files(scene.methods, derived_dir):
        put("kernel:" + p.name, p.read_bytes())
    for m in scene.methods:
        p = derived_dir / f"{m}.json"
        put("record:" + m, p.read_bytes() if p.exists() else b"<missing>")
    return h.hexdigest()


def scene_source(scene: Scene) -> str:
    """Where the scene is defined, for messages."""
    try:
        return f"{inspect.getsourcefile(scene.run)}:{inspect.getsourcelines(scene.run)[1]}"
    except (TypeError, OSError):
        return scene.module
