"""Input checks of every kernel function: each bad argument raises ValueError or
TypeError whose message names it (docs/interface.md), before any arithmetic.

The general checks cost microseconds per argument (numpy arrays, reductions); a
Python float (or numpy float64, or an int exactly representable) takes the fast
path of :func:`as_float` and a comparison. A value that fails the comparison
(NaN, inf, out of range) goes through the general check, which raises with its
usual message.
"""

from __future__ import annotations

import operator

import numpy as np

_DT64 = np.dtype(np.float64)
_INF = float("inf")
_F64 = np.float64
_EXACT_INT = 2**53


def as_float(x):
    """``x`` as a float when it is a float, a numpy float64 or an exactly representable int, else None."""
    t = type(x)
    if t is float or t is _F64:
        return float(x)
    if t is int and -_EXACT_INT <= x <= _EXACT_INT:
        return float(x)
    return None


def real_array(x, name: str, allow_complex: bool = False) -> np.ndarray:
    """``x`` as a float64 (or complex128) array; TypeError naming ``name`` if it is not numeric."""
    if x is None:
        raise TypeError(f"{name}: must be a real number, got None (not a number)")
    try:
        arr = np.asarray(x)
    except Exception as exc:  # ragged lists and the like
        raise TypeError(f"{name}: not a numeric array ({exc})") from None
    kind = arr.dtype.kind
    if kind in "biuf":
        return arr.astype(np.float64, copy=False)
    if kind == "c":
        if allow_complex:
            return arr.astype(np.complex128, copy=False)
        raise TypeError(f"{name}: must be real, got a complex value")
    if kind == "O":
        if any(e is None for e in arr.flat):  # numpy would read None as NaN
            raise TypeError(f"{name}: must be real numbers, got None (not a number) in {type(x).__name__}")
        try:
            return arr.astype(np.float64)
        except (TypeError, ValueError):
            pass
    raise TypeError(f"{name}: must be a real number or array of them, got {type(x).__name__} (dtype {arr.dtype})")


def all_finite(arr) -> bool:
    return bool(np.isfinite(arr).all())


def first_bad(arr, bad) -> str:
    """The first element where ``bad`` holds, with its index, for a message."""
    a = np.asarray(arr)
    if a.ndim == 0:
        return repr(a.item())
    idx = np.argwhere(bad(a))[0]
    return f"{a[tuple(idx)].item()!r} at index {tuple(int(i) for i in idx)}"


def check_finite(arr, name: str, what: str = "") -> np.ndarray:
    if not all_finite(arr):
        raise ValueError(f"{name}: must be finite{what}, got {first_bad(arr, lambda a: ~np.isfinite(a))}")
    return arr


def _fast_array(x, lo_ok):
    """``x`` as a float64 array when it is a float in range or a float64 array all in range
    (``lo_ok(min)`` and ``max < inf``), else None: the general check then runs and raises."""
    v = as_float(x)
    if v is not None:
        return np.array(v) if (lo_ok(v) and v < _INF) else None
    if type(x) is np.ndarray and x.dtype is _DT64:
        if x.size == 0 or (lo_ok(x.min()) and x.max() < _INF):  # NaN fails both comparisons
            return x
    return None


def _ge0(v) -> bool:
    return v >= 0.0


def _gt0(v) -> bool:
    return v > 0.0


def _finite_lo(v) -> bool:
    return v > -_INF


def nonnegative(x, name: str) -> np.ndarray:
    fast = _fast_array(x, _ge0)
    if fast is not None:
        return fast
    arr = check_finite(real_array(x, name), name, " and >= 0")
    if (arr < 0).any():
        raise ValueError(f"{name}: must be finite and >= 0, got {first_bad(arr, lambda a: a < 0)}")
    return arr


def positive(x, name: str) -> np.ndarray:
    fast = _fast_array(x, _gt0)
    if fast is not None:
        return fast
    arr = check_finite(real_array(x, name), name, " and > 0")
    if (arr <= 0).any():
        raise ValueError(f"{name}: must be finite and > 0, got {first_bad(arr, lambda a: a <= 0)}")
    return arr


def scalar(arr: np.ndarray, name: str) -> float:
    if arr.ndim != 0:
        raise ValueError(f"{name}: must be a scalar, got shape {arr.shape}")
    return float(arr)


# ---------------------------------------------------------------- the method's parameters


class Param:
    """A method parameter's admissible range as float comparisons.

    ``lo``/``hi`` (None: unbounded) with ``lo_strict``/``hi_strict`` for ``>``/``<``;
    codegen picks the doubles so that the comparison of a double is exactly the
    exact range's test (a bound that is not a double is rounded inwards and
    compared inclusively). ``text`` is the exact range, e.g. ``[0, 1/2]``.
    """

    __slots__ = ("name", "default", "lo", "lo_strict", "hi", "hi_strict", "text", "doc")

    def __init__(self, name, default, lo, lo_strict, hi, hi_strict, text, doc=""):
        self.name, self.default = name, default
        self.lo, self.lo_strict, self.hi, self.hi_strict = lo, lo_strict, hi, hi_strict
        self.text, self.doc = text, doc

    def admits(self, v: float) -> bool:
        """A finite float ``v`` lies in the range."""
        lo, hi = self.lo, self.hi
        if lo is not None and (v <= lo if self.lo_strict else v < lo):
            return False
        if hi is not None and (v >= hi if self.hi_strict else v > hi):
            return False
        return True

    def outside(self, arr: np.ndarray) -> np.ndarray:
        """Elementwise: outside the range (``arr`` finite)."""
        bad = np.zeros(arr.shape, dtype=bool)
        if self.lo is not None:
            bad |= (arr <= self.lo) if self.lo_strict else (arr < self.lo)
        if self.hi is not None:
            bad |= (arr >= self.hi) if self.hi_strict else (arr > self.hi)
        return bad

    def check(self, arr: np.ndarray, method: str) -> np.ndarray:
        """``arr`` (finite) if every element is in the range; else ValueError naming the parameter."""
        if arr.ndim == 0 and self.admits(float(arr)):
            return arr
        if arr.ndim and not self.outside(arr).any():
            return arr
        raise ValueError(
            f"{self.name}: must be in {self.text} (the admissible range of {method}'s {self.name}), "
            f"got {first_bad(arr, self.outside)}"
        )


def params(spec, values) -> list:
    """The method's parameters as float64 arrays: finite, in range (array_like arguments)."""
    out = []
    for prm, p in zip(spec.ranges, values):
        fast = _fast_array(p, _finite_lo)
        arr = fast if fast is not None else check_finite(real_array(p, prm.name), prm.name)
        out.append(prm.check(arr, spec.name))
    return out


def param_values(spec, values) -> list:
    """The method's parameters as floats (scalar arguments): finite, in range."""
    out = []
    for prm, x in zip(spec.ranges, values):
        v = as_float(x)
        if v is None or not (-_INF < v < _INF and prm.admits(v)):
            nm = prm.name
            v = scalar(prm.check(check_finite(real_array(x, nm), nm), spec.name), nm)
        out.append(v)
    return out


def reparametrisation(spec, function: str, unknown: dict, given: tuple):
    """The module of the reparametrisation (e.g. ``rho_inf``) whose parameters are among
    ``unknown``: its kernels are derived exactly in them, and it checks their values.

    ``given`` are the method's own parameters as passed; they must be at their defaults
    (one way or the other, not both). Any other unknown keyword is refused as by
    :func:`unknown_keywords`.
    """
    for params, module in spec.reparams.values():
        names = [q.name for q in params]
        if not any(n in unknown for n in names):
            continue
        rest = {k: v for k, v in unknown.items() if k not in names}
        if rest:
            unknown_keywords(spec, function, rest)
        moved = [p.name for p, g in zip(spec.ranges, given) if not (type(g) is float and g == p.default)]
        if moved:
            raise TypeError(
                f"{spec.name}.{function}: give {', '.join(names)} or {', '.join(spec.params)}, not both "
                f"({', '.join(moved)} given as well)"
            )
        return module
    unknown_keywords(spec, function, unknown)


def unknown_keywords(spec, function: str, unknown: dict) -> None:
    """TypeError for keyword arguments the function does not take, naming the method's parameters."""
    names = ", ".join(repr(k) for k in unknown)
    extra = "".join(
        f"; or {', '.join(q.name for q in params)} (in {', '.join(q.text for q in params)})"
        for params, _ in getattr(spec, "reparams", {}).values()
    )
    if spec.ranges:
        have = ", ".join(f"{p.name} (default {p.default!r}, in {p.text})" for p in spec.ranges)
        what = f"{spec.name}'s parameters are {have}{extra}"
    else:
        what = f"{spec.name} has no parameters"
    raise TypeError(f"{spec.name}.{function}: unknown keyword argument {names}; {what}")


# ---------------------------------------------------------------- shapes


def broadcast(arrays: list, names: list):
    """``(shape, flat)``: the broadcast shape and each array broadcast to it, 1-D, contiguous."""
    shapes = [a.shape for a in arrays]
    big = max(shapes, key=len)
    if all(sh == big or sh == () for sh in shapes):  # the common cases, without broadcast_shapes
        flat = [
            (a if a.flags.c_contiguous else np.ascontiguousarray(a)).reshape(-1)
            if a.shape == big
            else np.full(big, float(a)).reshape(-1)  # a 0-d float64 array: the same value
            for a in arrays
        ]
        return big, flat
    try:
        shape = np.broadcast_shapes(*shapes)
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in zip(names, arrays))
        raise ValueError(f"{', '.join(names)}: shapes do not broadcast ({shapes})") from None
    flat = [np.ascontiguousarray(np.broadcast_to(a, shape), dtype=np.float64).reshape(-1) for a in arrays]
    return shape, flat


def n_steps(value) -> int:
    if isinstance(value, (bool, np.bool_)):
        raise TypeError("n_steps: must be an integer, got a bool")
    try:
        n = operator.index(value)
    except TypeError:
        raise TypeError(f"n_steps: must be an integer, got {value!r}") from None
    if n < 0:
        raise ValueError(f"n_steps: must be >= 0, got {n}")
    return n


def per_mode(x, name: str, n_modes, nonneg: bool = False) -> np.ndarray:
    """A scalar or, with modes, a (n_modes,) array; returned as a (max(n_modes, 1),) array."""
    arr = nonnegative(x, name) if nonneg else check_finite(real_array(x, name), name)
    if n_modes is None:
        if arr.ndim != 0:
            raise ValueError(f"{name}: must be a scalar for a scalar omega, got shape {arr.shape}")
        return arr.reshape(1)
    if arr.ndim == 0 or arr.shape == (n_modes,):
        return np.ascontiguousarray(np.broadcast_to(arr, (n_modes,)), dtype=np.float64)
    raise ValueError(f"{name}: must be a scalar or have shape ({n_modes},) (one per mode), got {arr.shape}")


def value(x, name: str, nonneg: bool = False) -> float:
    """A finite (and, with ``nonneg``, >= 0) scalar as a float: the fast path of :func:`per_mode`."""
    v = as_float(x)
    if v is not None and v < _INF and (0.0 <= v if nonneg else -_INF < v):
        return v
    return float(per_mode(x, name, None, nonneg)[0])


def modes_values(x, name: str, M: int, nonneg: bool = False, scalar_ok: bool = False):
    """:func:`per_mode` for ``M`` modes, with a fast path for a float (returned as it is
    with ``scalar_ok``: an initial state row takes a float as well as an array)."""
    v = as_float(x)
    if v is not None and v < _INF and (0.0 <= v if nonneg else -_INF < v):
        return v if scalar_ok else np.full(M, v)
    return per_mode(x, name, M, nonneg)
