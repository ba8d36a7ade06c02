"""The method-independent part of every kernel module: input checks, dispatch
between the C accelerator and the numpy fallback, the time advance scheme
(eq. 10), the transfer function ratio (eqs. 25-27) and eps of the spurious
resonance (eqs. 30-31).

A method module (``pi3.py``, ...) holds its generated entry kernels and a
:class:`Spec`; its public functions call the ones here.
"""

from __future__ import annotations

import operator

import numpy as np

from . import _native

_MAX_SAMPLES = 8  # the C loop keeps B and the sample offsets of a step in registers


class Spec:
    """What the generic code needs to know about one method (set by its module)."""

    def __init__(self, name, samples, grid, params, A, B, resonance=None, resonance_note=""):
        self.name = name
        self.samples = samples  # sample fractions of dt (eqs. 14, 24)
        self.grid = grid  # (q, p): samples = p / q on the common integer grid
        self.params = params  # names of the method's parameters (beta, gamma)
        self.A = A  # numpy fallback: A(Omega, dt, xi, *params, small) -> 4 entries
        self.B = B  # ... -> 2 * len(samples) entries, row-major
        self.resonance = resonance  # (Omega, *params, small) -> (b, a) scaled alike, or None
        self.resonance_note = resonance_note
        self._c = (None, None)  # (the loaded library, its bound entry points), see _c_functions
        if len(samples) > _MAX_SAMPLES:
            raise ValueError(f"{name}: at most {_MAX_SAMPLES} forcing samples per step")


def _c_functions(spec: Spec):
    """The method's C entry points (``_native.Functions``), or None for the numpy fallback."""
    lib = _native.library(spec.name)
    if lib is None:
        return None
    cached = spec._c
    if cached[0] is lib:
        return cached[1]
    fns = _native.bind(lib, spec.name, len(spec.params))
    spec._c = (lib, fns)
    return fns


# ---------------------------------------------------------------- input checks

_DT64 = np.dtype(np.float64)

# The general checks below cost microseconds per argument (numpy arrays, reductions);
# a Python float (or numpy float64, or an int exactly representable) takes the fast
# path of _as_float and a comparison. A value that fails the comparison (NaN, inf,
# out of range) goes through the general check, which raises with its usual message.
_INF = float("inf")
_F64 = np.float64
_EXACT_INT = 2**53


def _as_float(x):
    """``x`` as a float when it is a float, a numpy float64 or an exactly representable int, else None."""
    t = type(x)
    if t is float or t is _F64:
        return float(x)
    if t is int and -_EXACT_INT <= x <= _EXACT_INT:
        return float(x)
    return None


def real_array(x, name: str, allow_complex: bool = False) -> np.ndarray:
    """``x`` as a float64 (or complex128) array; TypeError naming ``name`` if it is not numeric."""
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
        try:
            return arr.astype(np.float64)
        except (TypeError, ValueError):
            pass
    raise TypeError(f"{name}: must be a real number or array of them, got {type(x).__name__} (dtype {arr.dtype})")


def _all_finite(arr) -> bool:
    return bool(np.isfinite(arr).all())


def check_finite(arr, name: str, what: str = "") -> np.ndarray:
    if not _all_finite(arr):
        raise ValueError(f"{name}: must be finite{what}, got {_first_bad(arr, lambda a: ~np.isfinite(a))}")
    return arr


def _first_bad(arr, bad) -> str:
    a = np.asarray(arr)
    if a.ndim == 0:
        return repr(a.item())
    idx = np.argwhere(bad(a))[0]
    return f"{a[tuple(idx)].item()!r} at index {tuple(int(i) for i in idx)}"


def _fast_array(x, lo_ok):
    """``x`` as a float64 array when it is a float in range or a float64 array all in range
    (``lo_ok(min)`` and ``max < inf``), else None: the general check then runs and raises."""
    v = _as_float(x)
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
        raise ValueError(f"{name}: must be finite and >= 0, got {_first_bad(arr, lambda a: a < 0)}")
    return arr


def positive(x, name: str) -> np.ndarray:
    fast = _fast_array(x, _gt0)
    if fast is not None:
        return fast
    arr = check_finite(real_array(x, name), name, " and > 0")
    if (arr <= 0).any():
        raise ValueError(f"{name}: must be finite and > 0, got {_first_bad(arr, lambda a: a <= 0)}")
    return arr


def scalar(arr: np.ndarray, name: str) -> float:
    if arr.ndim != 0:
        raise ValueError(f"{name}: must be a scalar, got shape {arr.shape}")
    return float(arr)


def _params(spec: Spec, params) -> list:
    out = []
    for n, p in zip(spec.params, params):
        fast = _fast_array(p, _finite_lo)
        out.append(fast if fast is not None else check_finite(real_array(p, n), n))
    return out


def _broadcast(arrays: list, names: list):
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


# ---------------------------------------------------------------- A and B


def _entries(spec: Spec, which: str, flat: list) -> np.ndarray:
    """Entries of A or B (row-major) at 1-D float64 inputs ``[Omega, dt, xi, *params]``."""
    n = flat[0].size
    k = 4 if which == "A" else 2 * len(spec.samples)
    out = np.empty((n, k))
    if n == 0:
        return out
    fns = _c_functions(spec)
    if fns is not None:
        p = _native.ptr
        (fns.A if which == "A" else fns.B)(n, *[p(a) for a in flat], p(out))
        return out
    kernel = spec.A if which == "A" else spec.B
    small = flat[0] <= 1.0
    for sel, is_small in ((np.flatnonzero(small), True), (np.flatnonzero(~small), False)):
        if sel.size:
            res = kernel(*(a[sel] for a in flat), is_small)
            for j in range(k):
                out[sel, j] = res[j]
    return out


def _check_entries(spec: Spec, which: str, out: np.ndarray, flat: list, names: list) -> None:
    if _all_finite(out):
        return
    i = int(np.argwhere(~np.isfinite(out))[0][0])
    at = ", ".join(f"{n} = {float(a[i])!r}" for n, a in zip(names, flat))
    why = "an entry overflows float64"
    if spec.params:
        why = f"the step is singular (its denominator vanishes for these {', '.join(spec.params)}) or " + why
    raise ValueError(f"{spec.name}: {which} is not finite at {at}: {why}; check {', '.join(names)}")


def matrix(spec: Spec, which: str, Omega, dt, xi, params) -> np.ndarray:
    """A (eq. 10) or B (eq. 11), shape ``broadcast(Omega, dt, xi, params) + (2, 2 or S)``."""
    fns = _c_functions(spec)
    if fns is not None:  # scalar inputs: one call with the values, no arrays to check or pass
        x = [_as_float(Omega), _as_float(dt), _as_float(xi), *(_as_float(p) for p in params)]
        if (
            x[0] is not None and 0.0 <= x[0] < _INF
            and x[1] is not None and 0.0 < x[1] < _INF
            and x[2] is not None and 0.0 <= x[2] < _INF
            and all(v is not None and -_INF < v < _INF for v in x[3:])
        ):
            k = 2 if which == "A" else len(spec.samples)
            out = np.empty((2, k))
            if (fns.A1 if which == "A" else fns.B1)(*x, _native.ptr(out)):
                return out
            # not finite: the general path below raises with its message
    names = ["Omega", "dt", "xi", *spec.params]
    arrays = [
        nonnegative(Omega, "Omega"),
        positive(dt, "dt"),
        nonnegative(xi, "xi"),
        *_params(spec, params),
    ]
    shape, flat = _broadcast(arrays, names)
    out = _entries(spec, which, flat)
    _check_entries(spec, which, out, flat, names)
    return out.reshape(shape + (2, out.shape[1] // 2))


# ---------------------------------------------------------------- eq. (10)


def _n_steps(n_steps) -> int:
    if isinstance(n_steps, (bool, np.bool_)):
        raise TypeError("n_steps: must be an integer, got a bool")
    try:
        n = operator.index(n_steps)
    except TypeError:
        raise TypeError(f"n_steps: must be an integer, got {n_steps!r}") from None
    if n < 0:
        raise ValueError(f"n_steps: must be >= 0, got {n}")
    return n


def _per_mode(x, name: str, n_modes, nonneg: bool = False) -> np.ndarray:
    """A scalar or, with modes, a (n_modes,) array; returned as a (max(n_modes, 1),) array."""
    arr = nonnegative(x, name) if nonneg else check_finite(real_array(x, name), name)
    if n_modes is None:
        if arr.ndim != 0:
            raise ValueError(f"{name}: must be a scalar for a scalar omega, got shape {arr.shape}")
        return arr.reshape(1)
    if arr.ndim == 0 or arr.shape == (n_modes,):
        return np.ascontiguousarray(np.broadcast_to(arr, (n_modes,)), dtype=np.float64)
    raise ValueError(f"{name}: must be a scalar or have shape ({n_modes},) (one per mode), got {arr.shape}")


def _grid_times(dt: float, n: int, q: int, fns=None) -> np.ndarray:
    """The distinct sample times: ``t_k = t_n + (p dt)/q`` for ``k = q n + p``, ``t_n = n dt``.

    With the C accelerator (``fns``) one call computes the same operations."""
    if fns is not None:
        tg = np.empty(q * n + 1)
        fns.grid_times(n, q, dt, _native.ptr(tg))
        return tg
    tn = np.arange(n + 1) * dt
    if q == 1:
        return tn
    tg = np.empty(q * n + 1)
    tg[::q] = tn
    for p in range(1, q):
        tg[p::q] = tn[:-1] + (p * dt) / q
    return tg


def _force_layout(spec: Spec, force, n: int, dt: float, n_modes, fns=None):
    """``(F, sn, on_grid, modal)``: sample j of step i (mode m) is ``F[i*sn + off[j] (+ m)]``
    with ``off`` of :func:`_offsets`."""
    S = len(spec.samples)
    M = 1 if n_modes is None else n_modes
    if callable(force):
        q, p = spec.grid
        if n == 0:
            return np.zeros(1), 0, False, 0
        times = _grid_times(dt, n, q, fns)
        try:
            vals = force(times)
        except Exception as exc:
            if hasattr(exc, "add_note"):
                exc.add_note(f"(postint_kernels: raised by force(t), t of shape {times.shape})")
            raise
        if type(vals) is np.ndarray and vals.dtype is _DT64:
            F = vals
        else:
            F = real_array(vals, "force (the values of f(t))", allow_complex=True)
        K = times.size
        if F.shape == (K,):
            return F, q, True, 0
        if n_modes is not None and F.shape == (K, M):
            return F, q * M, True, 1
        want = f"({K},)" + ("" if n_modes is None else f" or ({K}, {M})")
        raise ValueError(f"force: f(t) returned shape {F.shape} for t of shape ({K},); expected {want}")
    if force is None or isinstance(force, (str, bytes)):
        raise TypeError(f"force: must be a callable f(t) or an array of samples, got {type(force).__name__}")
    if type(force) is np.ndarray and force.dtype is _DT64:
        F = force
    else:
        F = real_array(force, "force", allow_complex=True)
    if F.shape == (n, S):
        return F, S, False, 0
    if n_modes is not None and F.shape == (n, S, M):
        return F, S * M, False, 1
    want = f"({n}, {S})" + ("" if n_modes is None else f" or ({n}, {S}, {M})")
    raise ValueError(f"force: samples must have shape {want} (n_steps, len(SAMPLES){'' if n_modes is None else ', n_modes'}), got {F.shape}")


def _offsets(spec: Spec, on_grid: bool, modal: int, M: int) -> np.ndarray:
    """Offsets of the samples of a step in the force layout (see :func:`_force_layout`)."""
    off = np.asarray(spec.grid[1], dtype=np.int64) if on_grid else np.arange(len(spec.samples), dtype=np.int64)
    return off * M if modal else off


def _advance_numpy(n, S, a, b, F, sn, off, modal, dt, t, U, V, single):
    """The recursion in numpy, the same operations in the same order as the C loop."""
    t[:] = np.arange(n + 1) * dt
    if single:
        a00, a01, a10, a11 = (float(x) for x in a)
        b0 = [float(x) for x in b[:S]]
        b1 = [float(x) for x in b[S:]]
        f = F.tolist()
        o = [int(x) for x in off]
        u, v = float(U[0]), float(V[0])
        us, vs = [u], [v]
        for i in range(n):
            base = i * sn
            r = f[base + o[0]]
            lu, lv = b0[0] * r, b1[0] * r
            for j in range(1, S):
                r = f[base + o[j]]
                lu = lu + b0[j] * r
                lv = lv + b1[j] * r
            u, v = (a00 * u + a01 * v) + lu, (a10 * u + a11 * v) + lv
            us.append(u)
            vs.append(v)
        U[:] = us
        V[:] = vs
        return
    M = U.shape[1]
    a00, a01, a10, a11 = a
    for i in range(n):
        base = i * sn
        rs = [F[base + o : base + o + M] if modal else F[base + o] for o in off]
        lu = b[0] * rs[0]
        lv = b[S] * rs[0]
        for j in range(1, S):
            lu = lu + b[j] * rs[j]
            lv = lv + b[S + j] * rs[j]
        u, v = U[i], V[i]
        U[i + 1] = (a00 * u + a01 * v) + lu
        V[i + 1] = (a10 * u + a11 * v) + lv


def _run(spec, n, a, b, F, sn, off, modal, dt, t, U, V, single):
    """The numpy fallback's recursion."""
    S = len(spec.samples)
    F = np.ascontiguousarray(F, dtype=np.float64).reshape(-1)
    off = np.ascontiguousarray(off, dtype=np.int64)
    _advance_numpy(n, S, a, b, F, sn, off, modal, dt, t, U, V, single)


def _outputs(out, n: int, n_modes):
    shape = (n + 1,) if n_modes is None else (n + 1, n_modes)
    if out is None:
        return np.empty(n + 1), np.empty(shape), np.empty(shape)
    if not isinstance(out, tuple) or len(out) != 3:
        raise TypeError("out: must be a tuple (t, u, v) of arrays")
    for arr, want, nm in zip(out, ((n + 1,), shape, shape), ("t", "u", "v")):
        if not isinstance(arr, np.ndarray) or arr.dtype != np.float64 or arr.shape != want or not arr.flags.c_contiguous or not arr.flags.writeable:
            raise ValueError(f"out: {nm} must be a writeable C-contiguous float64 array of shape {want}")
    return out


def _value(x, name: str, nonneg: bool = False) -> float:
    """A finite (and, with ``nonneg``, >= 0) scalar as a float: the fast path of :func:`_per_mode`."""
    v = _as_float(x)
    if v is not None and v < _INF and (0.0 <= v if nonneg else -_INF < v):
        return v
    return float(_per_mode(x, name, None, nonneg)[0])


def _modes_values(x, name: str, M: int, nonneg: bool = False, scalar_ok: bool = False):
    """:func:`_per_mode` for ``M`` modes, with a fast path for a float (returned as it is
    with ``scalar_ok``: an initial state row takes a float as well as an array)."""
    v = _as_float(x)
    if v is not None and v < _INF and (0.0 <= v if nonneg else -_INF < v):
        return v if scalar_ok else np.full(M, v)
    return _per_mode(x, name, M, nonneg)


def _entries_checked(spec: Spec, om, dt: float, xi_m: np.ndarray, pars: list, M: int):
    """A and B, shapes (M, 4) and (M, 2 S), at ``Omega = omega*dt``; ValueError if not finite."""
    Om = np.reshape(om, M) * dt
    flat = [np.ascontiguousarray(Om), np.full(M, dt), xi_m, *(np.full(M, x) for x in pars)]
    names = ["omega*dt", "dt", "xi", *spec.params]
    A = _entries(spec, "A", flat)
    B = _entries(spec, "B", flat)
    _check_entries(spec, "A", A, flat, names)
    _check_entries(spec, "B", B, flat, names)
    return A, B


def integrate(spec: Spec, omega, dt, n_steps, force, u0, v0, xi, params, out=None):
    """The time advance scheme eq. (10) from t = 0; see the method module's docstring.

    Every input is checked as docs/interface.md documents; Python floats take a fast path (a
    comparison each) and the other inputs the general checks. With the C
    accelerator, A, B, their finiteness, the recursion and the finiteness of the
    last state are one call (``postint_<method>_integrate1`` or ``_modes``); when
    that call reports a non-finite value the error is rebuilt with the general
    code, so that the messages are those of the numpy fallback.
    """
    d = _as_float(dt)
    dt = d if (d is not None and 0.0 < d < _INF) else scalar(positive(dt, "dt"), "dt")
    w = _as_float(omega)
    if w is not None and 0.0 <= w < _INF:
        om, n_modes = w, None
    else:
        om = nonnegative(omega, "omega")
        if om.ndim > 1:
            raise ValueError(f"omega: must be a float or a 1-D array of modal frequencies, got shape {om.shape}")
        n_modes = None if om.ndim == 0 else om.shape[0]
        om = float(om) if n_modes is None else np.ascontiguousarray(om)
    n = n_steps if (type(n_steps) is int and n_steps >= 0) else _n_steps(n_steps)
    single = n_modes is None
    M = 1 if single else n_modes
    if single:
        xi_v = _value(xi, "xi", nonneg=True)
    else:
        xi_m = _modes_values(xi, "xi", M, nonneg=True)
    pars = []
    for nm, x in zip(spec.params, params):
        v = _as_float(x)
        pars.append(v if (v is not None and -_INF < v < _INF) else scalar(check_finite(real_array(x, nm), nm), nm))
    if single:
        u0c, v0c = _value(u0, "u0"), _value(v0, "v0")
        xi_m = None
    else:
        u0c, v0c = _modes_values(u0, "u0", M, scalar_ok=True), _modes_values(v0, "v0", M, scalar_ok=True)
    fns = _c_functions(spec)
    F, sn, on_grid, modal = _force_layout(spec, force, n, dt, n_modes, fns)
    is_complex = F.dtype.kind == "c"
    if single:
        xi_m = np.full(1, xi_v)
    if fns is None:
        return _integrate_numpy(spec, om, dt, n, F, sn, on_grid, modal, xi_m, pars, u0c, v0c, n_modes, out, is_complex)

    try:
        t, U, V = _outputs(out, n, n_modes)
        if is_complex and out is not None:
            raise TypeError("out: not supported with a complex force")
    except (TypeError, ValueError):
        _entries_checked(spec, om, dt, xi_m, pars, M)  # an error of A or B comes first, as it did
        raise
    p = _native.ptr
    shape = (n + 1,) if single else (n + 1, M)
    if is_complex:
        Ur, Vr, Ui, Vi = np.empty(shape), np.empty(shape), np.empty(shape), np.empty(shape)
        runs = ((F.real, Ur, Vr, u0c, v0c), (F.imag, Ui, Vi, 0.0, 0.0))
    else:
        runs = ((F, U, V, u0c, v0c),)
    for Fp, Up, Vp, a0, b0 in runs:
        Fc = Fp if Fp.flags.c_contiguous else np.ascontiguousarray(Fp)
        if single:
            st = fns.integrate1(n, om, dt, xi_v, *pars, p(Fc), sn, on_grid, a0, b0, p(t), p(Up), p(Vp))
        else:
            Up[0], Vp[0] = a0, b0
            st = fns.integrate_modes(n, M, p(om), dt, p(xi_m), *pars, p(Fc), sn, on_grid, modal, p(t), p(Up), p(Vp))
        if st:
            _c_failed(spec, st, om, dt, xi_m, pars, M, Up.reshape(n + 1, M), Vp.reshape(n + 1, M), Fp)
    if is_complex:
        return t, Ur + 1j * Ui, Vr + 1j * Vi
    return t, U, V


def _c_failed(spec, st, om, dt, xi_m, pars, M, U2, V2, F) -> None:
    """Raise the error the numpy fallback would for the C call's status ``st`` (see _runtime.c)."""
    if st < 0:
        raise MemoryError(f"{spec.name}.integrate: no memory for the coefficients of {M} modes")
    A, _ = _entries_checked(spec, om, dt, xi_m, pars, M)  # raises for st = 1 (A) and 2 (B)
    _check_run(spec, U2, V2, F, om, dt, A)  # raises for st = 3
    raise RuntimeError(f"{spec.name}.integrate: the C accelerator reported status {st}, which the checks do not reproduce")


def _integrate_numpy(spec, om, dt, n, F, sn, on_grid, modal, xi_m, pars, u0c, v0c, n_modes, out, is_complex):
    """integrate without the C accelerator."""
    single = n_modes is None
    M = 1 if single else n_modes
    A, B = _entries_checked(spec, om, dt, xi_m, pars, M)
    off = _offsets(spec, on_grid, modal, M)
    if single:
        a, b = np.ascontiguousarray(A[0]), np.ascontiguousarray(B[0])
    else:  # coefficient-major, so that the loop over modes is contiguous
        a, b = np.ascontiguousarray(A.T), np.ascontiguousarray(B.T)

    t, U, V = _outputs(out, n, n_modes)
    U2, V2 = U.reshape(n + 1, M), V.reshape(n + 1, M)
    if is_complex:
        if out is not None:
            raise TypeError("out: not supported with a complex force")
        Ur, Vr = np.empty((n + 1, M)), np.empty((n + 1, M))
        Ur[0], Vr[0] = u0c, v0c
        Ui, Vi = np.zeros((n + 1, M)), np.zeros((n + 1, M))
        for Fp, Up, Vp in ((F.real, Ur, Vr), (F.imag, Ui, Vi)):
            _run(spec, n, a, b, Fp, sn, off, modal, dt, t, Up[:, 0] if single else Up, Vp[:, 0] if single else Vp, single)
        _check_run(spec, Ur, Vr, F.real, om, dt, A)
        _check_run(spec, Ui, Vi, F.imag, om, dt, A)
        U, V = Ur + 1j * Ui, Vr + 1j * Vi
        shape = (n + 1,) if single else (n + 1, M)
        return t, U.reshape(shape), V.reshape(shape)
    U2[0], V2[0] = u0c, v0c
    _run(spec, n, a, b, F, sn, off, modal, dt, t, U if single else U2, V if single else V2, single)
    _check_run(spec, U2, V2, F, om, dt, A)
    return t, U, V


def _spectral_radius(a) -> float:
    """Largest |eigenvalue| of [[a00, a01], [a10, a11]]."""
    return float(np.max(np.abs(np.linalg.eigvals(np.reshape(np.asarray(a, dtype=float), (2, 2))))))


def _check_run(spec, U, V, F, om, dt, A) -> None:
    """NaN and inf persist through the recursion (no step multiplies them away), so the
    last row is finite exactly when every row is: O(n_modes) instead of a pass over u, v."""
    if _all_finite(U[-1]) and _all_finite(V[-1]):
        return
    if not _all_finite(F):
        raise ValueError(f"force: must be finite, got {_first_bad(F, lambda a: ~np.isfinite(a))}")
    bad = np.flatnonzero(~(np.isfinite(U[-1]) & np.isfinite(V[-1])))
    m = int(bad[0])
    w = float(np.reshape(om, -1)[m])
    k = int(np.argmax(~(np.isfinite(U[:, m]) & np.isfinite(V[:, m]))))
    rho = _spectral_radius(A[m])
    at = f"step {k}, mode {m}, omega = {w!r}, dt = {dt!r}, Omega = omega*dt = {w * dt!r}"
    if rho > 1.0 + 1e-12:  # beyond rounding of a conservative step
        why = (f"the step is unstable there (spectral radius of A = {rho:.6g} > 1): choose a smaller dt "
               f"for this omega")
    else:
        why = "force, u0 or v0 are too large for float64"
    raise ValueError(f"{spec.name}.integrate: the solution overflows float64 ({at}): {why}")


# ---------------------------------------------------------------- eqs. (25)-(31)


def transfer_ratio(spec: Spec, eps, Omega, params) -> np.ndarray:
    """``|H_u| / |H_u*|`` of eqs. (25)-(27), undamped, for ``eps = nu/omega`` at ``Omega = omega*dt``.

    In the dimensionless state ``[u, dt*v]`` (A and B at dt = 1),
    ``H_u/dt**2 = ((z - a11) b0 + a01 b1) / ((z - a00)(z - a11) - a01 a10)`` with
    ``z = exp(i Omega eps)``, ``b = B r``, ``r_j = exp(i Omega eps c_j)``, and
    ``H_u*/dt**2 = 1/(Omega**2 (1 - eps**2))``.
    """
    e = check_finite(real_array(eps, "eps"), "eps")
    Om = positive(Omega, "Omega")
    pars = _params(spec, params)
    names = ["eps", "Omega", *spec.params]
    shape, flat = _broadcast([e, Om, *pars], names)
    e, Om, pars = flat[0], flat[1], flat[2:]
    one, zero = np.ones_like(Om), np.zeros_like(Om)
    fl = [Om, one, zero, *pars]
    mnames = ["Omega", "dt", "xi", *spec.params]
    A = _entries(spec, "A", fl)
    B = _entries(spec, "B", fl)
    _check_entries(spec, "A", A, fl, mnames)
    _check_entries(spec, "B", B, fl, mnames)
    S = len(spec.samples)
    phase = Om * e
    z = np.exp(1j * phase)
    Bs = (B * Om[:, None]) * Om[:, None]  # Omega**2 B, bounded where B ~ 1/Omega**2
    b0 = np.zeros_like(z)
    b1 = np.zeros_like(z)
    for j, c in enumerate(spec.samples):
        r = np.exp(1j * (phase * c))
        b0 = b0 + Bs[:, j] * r
        b1 = b1 + Bs[:, S + j] * r
    a00, a01, a10, a11 = A.T
    num = (z - a11) * b0 + a01 * b1
    det = (z - a00) * (z - a11) - a01 * a10
    if (det == 0).any():
        i = int(np.flatnonzero(det == 0)[0])
        raise ValueError(f"eps: eps = {e[i]!r} is the spurious resonance at Omega = {Om[i]!r} (eqs. 28-31), where |H_u| is infinite")
    with np.errstate(over="ignore", invalid="ignore"):
        ratio = np.abs(num) / np.abs(det) * np.abs((1.0 - e) * (1.0 + e))
    if not _all_finite(ratio):
        i = int(np.flatnonzero(~np.isfinite(ratio))[0])
        raise ValueError(f"eps, Omega: |H_u|/|H_u*| overflows float64 at eps = {e[i]!r}, Omega = {Om[i]!r}")
    return ratio.reshape(shape)


def resonance_eps(spec: Spec, Omega, params) -> np.ndarray:
    """eps of the spurious resonance, eqs. (30)-(31): ``atan2(b, a) / Omega``, principal value."""
    if spec.resonance is None:
        raise NotImplementedError(f"{spec.name}.resonance_eps: {spec.resonance_note}")
    Om = positive(Omega, "Omega")
    pars = _params(spec, params)
    names = ["Omega", *spec.params]
    shape, flat = _broadcast([Om, *pars], names)
    n = flat[0].size
    s, R, a = np.empty(n), np.empty(n), np.empty(n)
    small = flat[0] <= 1.0
    for sel, is_small in ((np.flatnonzero(small), True), (np.flatnonzero(~small), False)):
        if sel.size:
            s[sel], R[sel], a[sel] = spec.resonance(*(x[sel] for x in flat), is_small)
    if (R < 0).any():
        i = int(np.flatnonzero(R < 0)[0])
        at = ", ".join(f"{nm} = {float(x[i])!r}" for nm, x in zip(names, flat))
        raise ValueError(
            f"{spec.name}.resonance_eps: at {at} the resonance polynomial (eqs. 28-29) has real roots, "
            f"so there is no spurious resonance (b = s*sqrt(R) with R < 0); check {', '.join(names)}"
        )
    b = s * np.sqrt(R)
    eps = np.arctan2(b, a) / flat[0]
    if not _all_finite(eps):
        i = int(np.flatnonzero(~np.isfinite(eps))[0])
        raise ValueError(f"{spec.name}.resonance_eps: not finite at Omega = {flat[0][i]!r}; check {', '.join(names)}")
    return eps.reshape(shape)
