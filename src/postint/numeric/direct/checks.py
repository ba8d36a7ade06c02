"""The input checks of :func:`postint.numeric.direct.solve_direct`: the matrices, the step, and the
method with its parameters (by name or kernel module, its ``MATRIX_FORM``, the parameters'
values and ranges)."""

from __future__ import annotations

import math
import numbers
from fractions import Fraction

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from postint.numeric.expressions import evaluate
from postint.numeric.kernels import kernel
from postint.numeric.method_facts import admits as _admits

#: relative asymmetry of a matrix still taken as rounding (assembled models are symmetric to a
#: few ulp; anything larger is a wrong model); postint.numeric.mdof checks with it too
SYMMETRY_RTOL = 1e-10


def _is_sparse(X) -> bool:
    return scipy.sparse.issparse(X)


def _matrix(name: str, X, n: int | None = None):
    """A real, finite, square matrix: a CSR matrix if sparse, else a float ndarray."""
    if X is None:
        raise TypeError(f"{name} is required (a square matrix, dense or scipy.sparse)")
    if _is_sparse(X):
        if np.iscomplexobj(X.data if hasattr(X, "data") else X):
            raise TypeError(f"{name} must be real, got a complex sparse matrix")
        A = scipy.sparse.csr_matrix(X, dtype=float)
        A.sum_duplicates()
        data = A.data
    else:
        try:
            A = np.asarray(X)
        except Exception as exc:  # noqa: BLE001 - anything numpy cannot read is bad input
            raise TypeError(f"{name} must be a square matrix of real numbers: {exc}") from None
        if A.dtype == object or not (np.issubdtype(A.dtype, np.number) or A.dtype == bool):
            raise TypeError(f"{name} must be a square matrix of real numbers, got dtype {A.dtype}")
        if np.iscomplexobj(A):
            raise TypeError(f"{name} must be real, got a complex matrix")
        A = np.array(A, dtype=float)
        data = A
    if A.ndim != 2 or A.shape[0] != A.shape[1] or A.shape[0] == 0:
        raise ValueError(f"{name} must be a non-empty square matrix, got shape {A.shape}")
    if n is not None and A.shape[0] != n:
        raise ValueError(f"{name} has shape {A.shape}, but M is {n} x {n}")
    if not np.all(np.isfinite(data)):
        raise ValueError(f"{name} has non-finite entries (NaN or inf)")
    return A


def _max_abs(A) -> float:
    if _is_sparse(A):
        return float(abs(A).max()) if A.nnz else 0.0
    return float(np.max(np.abs(A)))


def _asymmetry(A) -> float:
    return _max_abs(A - A.T)


def _symmetric(A) -> bool:
    return _asymmetry(A) <= SYMMETRY_RTOL * max(_max_abs(A), np.finfo(float).tiny)


def _diagonal(A):
    """The diagonal as a vector if ``A`` is diagonal, else None."""
    if _is_sparse(A):
        d = A.diagonal()
        off = A - scipy.sparse.diags(d, format="csr")
        off.eliminate_zeros()
        return d if off.nnz == 0 else None
    d = np.diag(A).copy()
    return d if np.count_nonzero(A - np.diag(d)) == 0 else None


def _check_mass(M) -> None:
    """M symmetric positive definite, or a ValueError saying which it is not."""
    if not _symmetric(M):
        raise ValueError(f"M must be symmetric (largest |M - M.T| = {_asymmetry(M):.3g}, max |M| = {_max_abs(M):.3g})")
    d = _diagonal(M)
    if d is not None:
        if np.any(d <= 0):
            raise ValueError(f"M must be positive definite (diagonal entry {d.min():.6g} <= 0)")
        return
    if _is_sparse(M):
        try:
            lu = scipy.sparse.linalg.splu(M.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                                          options={"SymmetricMode": True})
        except RuntimeError:
            raise ValueError("M must be positive definite (it is singular)") from None
        # a symmetric ordering without pivoting: U's diagonal is D of M = L D L^T
        piv = lu.U.diagonal()
        if not np.array_equal(lu.perm_r, lu.perm_c) or np.any(piv <= 0):
            raise ValueError("M must be positive definite (its LDL^T factorisation has a pivot <= 0)")
        return
    try:
        scipy.linalg.cholesky(M, lower=True)
    except np.linalg.LinAlgError:
        raise ValueError("M must be positive definite") from None


def _check_step(dt, n_steps) -> tuple[float, int]:
    if isinstance(dt, bool) or not isinstance(dt, numbers.Real):
        raise TypeError(f"dt must be a real number, got {type(dt).__name__}")
    dt = float(dt)
    if not np.isfinite(dt) or dt <= 0:
        raise ValueError(f"dt must be finite and > 0, got {dt!r}")
    if isinstance(n_steps, bool) or not isinstance(n_steps, numbers.Integral):
        raise TypeError(f"n_steps must be an integer, got {type(n_steps).__name__}")
    if n_steps < 0:
        raise ValueError(f"n_steps must be >= 0, got {n_steps}")
    return dt, int(n_steps)



# ---------------------------------------------------------------- the method's matrix form


def _method(method):
    """``(name, MATRIX_FORM)`` of a method: a kernel module's name, or an object with ``MATRIX_FORM``."""
    if isinstance(method, str):
        mod = kernel(method)
        name = method
    elif hasattr(method, "MATRIX_FORM"):
        mod = method
        name = getattr(method, "__name__", "method").rsplit(".", 1)[-1]
    else:
        raise TypeError(f"method must be a string naming a kernel module (or the module), got {type(method).__name__}")
    form = getattr(mod, "MATRIX_FORM", None)
    if form is None:
        raise ValueError(f"method {name!r}: its kernel module has no MATRIX_FORM (regenerate it with `make derive`)")
    return name, form



def _exact(name: str, v):
    if isinstance(v, bool) or not isinstance(v, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(v).__name__}")
    if isinstance(v, float) and not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v!r}")
    return Fraction(v) if isinstance(v, (int, float, Fraction)) else Fraction(float(v))


def _outside(method: str, name: str, value, range_text: str) -> str:
    """``method 'newmark': beta must be >= 0, got -0.1`` (a range such as ``[0, 1]``: "in [0, 1]")."""
    where = f"in {range_text}" if range_text[:1] in "[(" else range_text
    return f"method {method!r}: {name} must be {where}, got {float(value)!r}"


def method_parameters(name: str, form: dict, params: dict) -> dict:
    """The method's own parameters at the caller's values (exact where the values are):
    defaults, or a reparametrisation's parameters (``rho_inf``) mapped to them.

    Raises
    ------
    TypeError
        A keyword that is no parameter of the method.
    ValueError
        A value outside its range, or parameters of two parametrisations mixed.
    """
    own = {p["name"]: p for p in form.get("parameters", [])}
    reps = {r["name"]: r for r in form.get("reparametrisations", [])}
    rep_of = {p["name"]: r for r in reps.values() for p in r["parameters"]}
    unknown = sorted(set(params) - set(own) - set(rep_of))
    if unknown:
        known = sorted(own) + sorted(rep_of)
        raise TypeError(
            f"solve_direct() got unexpected keyword argument(s) {', '.join(map(repr, unknown))} for method {name!r} "
            f"(its parameters: {', '.join(known) or 'none'})"
        )
    values = {k: _exact(k, v) for k, v in params.items()}
    used = {rep_of[k]["name"] for k in values if k in rep_of}
    if used and (len(used) > 1 or set(values) & set(own)):
        raise ValueError(f"method {name!r}: give either {', '.join(sorted(own))} or one of {', '.join(sorted(used))}, not both")
    if used:
        rep = reps[used.pop()]
        given = {p["name"]: values.get(p["name"], evaluate(p["default"])) for p in rep["parameters"]}
        for p in rep["parameters"]:
            if not _admits(p, given[p["name"]]):
                raise ValueError(_outside(name, p["name"], given[p["name"]], p["range"]))
        out = {k: evaluate(text, given) for k, text in rep["values"].items()}
    else:
        out = {k: values.get(k, evaluate(p["default"])) for k, p in own.items()}
    for k, p in own.items():
        if not _admits(p, out[k]):
            how = "" if not used else f" (from {', '.join(f'{q} = {float(v)!r}' for q, v in given.items())})"
            raise ValueError(_outside(name, k, out[k], p["range"]) + how)
    return out


def _number(text: str, values: dict) -> float:
    return float(evaluate(text, values))

