"""One home for what the run side asks of the generated kernels: which there are, loading one by
name, and the check of a vector given per degree of freedom (initial values) that both
integrators of structures (:mod:`postint.numeric.mdof`, :mod:`postint.numeric.direct`) apply.
"""

from __future__ import annotations

import importlib
import pkgutil

import numpy as np


def available_methods() -> tuple[str, ...]:
    """Names of the kernel modules of ``postint_kernels`` that have ``integrate``, sorted."""
    import postint_kernels

    names = []
    for info in pkgutil.iter_modules(postint_kernels.__path__):
        if info.name.startswith("_") or info.ispkg:
            continue
        names.append(info.name)
    return tuple(sorted(names))


def kernel(method):
    """The generated kernel module ``postint_kernels.<method>``.

    ``method`` is a module's name, or a kernel module itself (as a scene's
    ``ctx.kernel(name)`` gives it), returned as it is.

    Raises
    ------
    TypeError, ValueError
        ``method`` is neither a string nor a kernel module, or names no kernel module.
    """
    if hasattr(method, "integrate") and hasattr(method, "SAMPLES"):
        return method
    if not isinstance(method, str):
        raise TypeError(f"method must be a string naming a kernel module, got {type(method).__name__}")
    names = available_methods()
    if method not in names:
        raise ValueError(f"method {method!r} is not a kernel of postint_kernels; available: {', '.join(names)}")
    mod = importlib.import_module(f"postint_kernels.{method}")
    if not hasattr(mod, "integrate") or not hasattr(mod, "SAMPLES"):
        raise ValueError(f"method {method!r}: postint_kernels.{method} has no integrate/SAMPLES")
    return mod


def real_array(x, unreadable: str, not_real: str) -> np.ndarray:
    """``x`` as a float array, or a TypeError: ``unreadable: <numpy's reason>`` when numpy cannot
    read it, ``not_real, got dtype ...`` when its entries are not real numbers (object, complex,
    strings). Shapes and finiteness are the caller's to check."""
    try:
        a = np.asarray(x)
    except Exception as exc:  # noqa: BLE001 - numpy raises many kinds for unreadable input
        raise TypeError(f"{unreadable}: {exc}") from None
    if a.dtype == object or np.iscomplexobj(a) or not (np.issubdtype(a.dtype, np.number) or a.dtype == bool):
        raise TypeError(f"{not_real}, got dtype {a.dtype}")
    return a.astype(float, copy=False)


def vector(name: str, x, n: int) -> np.ndarray:
    """``x`` as a float vector of ``n`` finite reals (a scalar is repeated; None: zeros), or a
    TypeError / ValueError naming ``name``."""
    if x is None:
        return np.zeros(n)
    a = real_array(x, f"{name} must be a vector of {n} real numbers", f"{name} must be real numbers")
    if a.ndim == 0:
        a = np.full(n, float(a))
    if a.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},) (one value per DOF), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} has non-finite entries")
    return a.copy()
