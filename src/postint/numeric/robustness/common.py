"""What every robustness case shares: the kernel and its name, relative errors, the method facts it is judged by."""

from __future__ import annotations

import numpy as np

from postint.numeric import mdof, method_facts

EPS = float(np.finfo(float).eps)

#: drift of a conserved energy allowed over 1e6 steps, i.e. 1e-15 per step: a rounding
#: error of about eps per step, growing at most linearly (see long_runs.det_growth)
DRIFT_TOL = 1e-9


def kernel(kern):
    """The kernel module ``postint_kernels.<name>`` (a name, or the module itself)."""
    return mdof.kernel(kern)


def name(kern) -> str:
    """The method's name (``pi3``) of a kernel module."""
    return kern.__name__.rsplit(".", 1)[-1]


def zero_force(t):
    return np.zeros(np.shape(t))


def rel(err, ref) -> float:
    """``max |err| / max |ref|`` (``max |err|`` when the reference is identically 0)."""
    scale = float(np.max(np.abs(ref)))
    return float(np.max(np.abs(err))) / scale if scale > 0 else float(np.max(np.abs(err)))


def finite(*arrays) -> bool:
    return bool(all(np.all(np.isfinite(a)) for a in arrays))


def check_count(label: str, n, least: int) -> None:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < least:
        raise ValueError(f"{label} must be an integer >= {least}, got {n!r}")


def nominal_order(method, params: dict | None = None) -> int:
    """The order of accuracy a method should show, from its derived record (section 4.1, Table 1).

    Raises
    ------
    ValueError
        The method has no derived record.
    """
    return method_facts.order(method, params)
