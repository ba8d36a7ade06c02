"""Codegen of the kernel package ``postint_kernels``.

``make derive`` calls :func:`method_files` for every derived method and
:func:`package_files` once; both return ``{path relative to generated/: text}``.
Per method, ``postint_kernels/<name>.py`` (numpy) and ``<name>.c`` (the same
double-word programs in C, compiled on first use); per package, ``__init__.py``
and the runtime (``_checks.py``, ``_step.py``, ``_frequency.py``, ``_dd.py``,
``_native.py``, ``_runtime.c``, copied from ``postint/codegen/runtime``).

The flow: every entry of A and B (eqs. 10-11) -> an overflow-free rational
form (:mod:`.forms`) -> a straight-line double-word program with canonical CSE
(:mod:`.program`), checked exactly against the entry; with the samples, states
and parameters, the language-neutral :class:`~.method.Kernels` of the method
(:mod:`.method`) -> printed as numpy (:mod:`.python`, its text templates in
:mod:`.python_templates`) and as C (:mod:`.c`).
Output is deterministic: fixed banner without dates or versions, canonical CSE
with the symbol stream ``_tmp0, _tmp1, ...``, row-major emission, methods
sorted by name, LF.
"""

from __future__ import annotations

from pathlib import Path

from postint.codegen import c, python
from postint.codegen.forms import CodegenError
from postint.codegen.method import PACKAGE, banner, kernels, origin, reparam_module, reparametrised

__all__ = ["method_files", "package_files", "CodegenError"]

RUNTIME = Path(__file__).resolve().parent / "runtime"
RUNTIME_FILES = ("_checks.py", "_dd.py", "_frequency.py", "_native.py", "_runtime.c", "_step.py")


def method_files(d, record: dict | None = None) -> dict[str, str]:
    """``postint_kernels/<name>.py`` and ``<name>.c`` for one derived method.

    Emitted from the exact ``d.A``, ``d.B`` and ``d.samples`` (and eqs. 30-31's
    arguments from :func:`postint.symbolic.analysis.frequency.resonance_eps_args`), not from the
    record's strings; of ``record`` only the ``matrix_form`` entry is emitted, as the
    module's ``MATRIX_FORM`` (:mod:`postint.symbolic.matrix_form`).
    Raises :class:`CodegenError` before anything is written if an entry has no
    overflow-free form or the emitted program does not reproduce it exactly.
    """
    k = kernels(d)
    where = origin(d)
    files = {
        f"{PACKAGE}/{d.name}.py": python.module(k, where, (record or {}).get("matrix_form")),
        f"{PACKAGE}/{d.name}.c": c.module(k, where),
    }
    # a reparametrisation's kernels: a module of their own, derived exactly in its parameters
    for rp in getattr(d, "reparametrisations", ()) or ():
        lib = reparam_module(d, rp)
        kr = kernels(reparametrised(d, rp), lib=lib)
        at = f"{where}, in its parameters {', '.join(q.name for q in rp.parameters)}"
        files[f"{PACKAGE}/{lib}.py"] = python.module(kr, at)
        files[f"{PACKAGE}/{lib}.c"] = c.module(kr, at)
    return files


# ---------------------------------------------------------------- package files


_INIT = '''"""postint_kernels: numeric kernels generated from the postint derivations.

One module per method ({listing}), each with ``STATES``, ``SAMPLES``, ``amplification``,
``load_matrix``, ``integrate``, ``transfer_ratio`` and ``resonance_eps`` (see
docs/interface.md in the postint repository). Needs numpy only; ``integrate``
and the matrices use a small C accelerator compiled on first use (``_native``),
numpy without a compiler.
"""

from __future__ import annotations

{imports}

#: the kernel modules, sorted by name
METHODS = ({names})

__all__ = ["METHODS"{quoted}]
'''


def package_files(names) -> dict[str, str]:
    """The kernel package's ``__init__.py`` and its runtime.

    ``names``: the methods the package imports, those whose modules ``make derive``
    has written (any iterable of names; a registry dict gives its keys). Emitted
    sorted, so the order of ``names`` does not matter.
    """
    names = sorted(names)
    files = {
        f"{PACKAGE}/__init__.py": banner("derivations/registry.py (the methods derived)")
        + _INIT.format(
            listing=", ".join(f"``{n}``" for n in names) or "none derived yet",
            imports="\n".join(f"from . import {n}" for n in names),
            names=", ".join(f'"{n}"' for n in names) + ("," if len(names) == 1 else ""),
            quoted="".join(f', "{n}"' for n in names),
        )
    }
    for fname in RUNTIME_FILES:
        text = (RUNTIME / fname).read_text(encoding="utf-8").replace("\r\n", "\n")
        source = f"src/postint/codegen/runtime/{fname}"
        files[f"{PACKAGE}/{fname}"] = banner(source, c=fname.endswith(".c")) + text
    return files
