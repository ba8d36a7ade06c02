"""Importing ``postint_kernels`` needs numpy only (docs/interface.md), and it holds one
module per registered method.

A fresh interpreter imports the package and every kernel module and lists
``sys.modules``: nothing of sympy, mpmath, matplotlib, scipy or ``postint``;
nothing is compiled at import (the accelerator is built on first use). The
package lists exactly the registry's methods, each module's parameters are its
record's, and each has the documented public names.
No timing is asserted; ``-X importtime`` gives the package's own import time.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import registry_cases

pytest.importorskip("postint_kernels")

CODE = """
import json, sys
import postint_kernels
from postint_kernels import _native
mods = [m for m in postint_kernels.METHODS]
public = {m: sorted(getattr(postint_kernels, m).__all__) for m in mods}
params = {m: getattr(postint_kernels, m).PARAMS for m in mods}
print(json.dumps({"modules": sorted(sys.modules), "methods": mods, "public": public, "params": params,
                  "built": sorted(_native._LIBS)}))
"""


def run(code, *flags):
    return subprocess.run([sys.executable, *flags, "-c", code], capture_output=True, text=True, check=True)


def test_import_needs_numpy_only():
    out = json.loads(run(CODE).stdout)
    mods = out["modules"]
    for banned in ("sympy", "mpmath", "matplotlib", "scipy", "postint"):
        hits = [m for m in mods if m == banned or m.startswith(banned + ".")]
        assert not hits, f"importing postint_kernels imported {hits}"
    assert "numpy" in mods
    assert out["built"] == []  # no compiler run at import


def test_one_module_per_registered_method():
    out = json.loads(run(CODE).stdout)
    assert out["methods"] == sorted(registry_cases.names())  # sorted by name, as documented
    functions = {"amplification", "load_matrix", "integrate", "transfer_ratio", "resonance_eps"}
    for m in out["methods"]:
        assert functions | {"SAMPLES", "PARAMS"} <= set(out["public"][m]), m
        assert out["params"][m] == registry_cases.defaults(m), m


def test_import_time_is_reported():
    """The package's own cumulative import time, excluding numpy's (informational)."""
    err = run("import numpy; import postint_kernels", "-X", "importtime").stderr
    own = [line for line in err.splitlines() if line.rstrip().endswith("postint_kernels")]
    assert own, err[-500:]
    cumulative_us = int(own[-1].split("|")[1])
    print(f"postint_kernels import: {cumulative_us / 1000:.1f} ms (numpy excluded)")
