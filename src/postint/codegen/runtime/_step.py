"""The time advance scheme ``y_{n+1} = A y_n + B r_n`` (eq. 10) of every kernel module:
A and B (eqs. 10-11) and ``integrate``, dispatched between the C accelerator
(``_native``) and the numpy fallback, which compute the same operations in
the same order and so give the same bits.

The state is ``y = [u, v]``, ``[u, v, a]`` or ``u, v`` followed by a multistep
method's other states (``Spec.states``: ``a`` and history states ``u_1``,
``v_1``, ...); ``integrate`` returns ``(t, u, v)`` for every method. A method
that carries ``a`` starts from equilibrium at ``t = 0``: ``a_0 = f(0) - 2 xi
omega v_0 - omega**2 u_0``, with ``f(0)`` the sample at 0 of the first step,
computed once here for both backends; history states start at 0 (OpenSees'
zero vectors) and are first read after the method's start-up steps
(``Spec.startup``: their own A and B, run here in numpy for both backends,
then the method's own recursion continues from the state they reach).

A method module (``pi3.py``, ...) holds its generated entry kernels and a
:class:`Spec`; its public functions call the ones here (and in ``_frequency``).
"""

from __future__ import annotations

import numpy as np

from . import _checks as C
from . import _native

_as_float = C.as_float  # on every call's fast path: a global, not a module attribute

_MAX_SAMPLES = 8  # the C loop keeps B and the sample offsets of a step in registers
_MAX_STATES = 8  # POSTINT_MAX_STATES of _runtime.c
_INF = float("inf")
_DT64 = np.dtype(np.float64)


class Spec:
    """What the generic code needs to know about one method (set by its module).

    ``times``: the positions of a step's block of distinct sample times, each
    ``(num, den)``: ``t_n + (num * dt) / den``, or ``t_n + num * dt`` for ``den = 0``
    (an irrational fraction, ``num`` correctly rounded); ``(0.0, q)`` is ``t_n``.
    Rational fractions share the integer grid ``p / q``. ``offsets``: per sample, its
    position in the block; ``len(times)`` is the next block's first, ``t_{n+1}``
    (a sample at 1). ``ranges``: a :class:`_checks.Param` per parameter.

    ``samples_at``: for a method whose sample fractions depend on its parameters,
    ``samples_at(*params)`` gives them (floats, or arrays elementwise); ``samples`` are
    then those at the defaults, and a position ``(None, 0.0)`` of ``times`` is
    ``t_n + c dt`` with ``c`` the fraction of the sample at that position, at the
    parameters of each call.
    """

    def __init__(self, name, states, samples, times, offsets, ranges, A, B, resonance=None, samples_at=None,
                 startup=(), difference=()):
        self.name = name
        self.states = states
        self.n = len(states)
        self.samples = samples  # sample fractions of dt (eqs. 14, 24), correctly rounded
        self.times = times
        self.offsets = offsets
        self.block = len(times)
        self.closed = self.block in offsets  # the last step samples t_n itself
        self.ranges = ranges
        self.params = tuple(p.name for p in ranges)  # names of the method's parameters
        self.A = A  # numpy fallback: A(Omega, dt, xi, *params, small) -> n*n entries, row-major
        self.B = B  # ... -> n * len(samples) entries, row-major
        self.resonance = resonance  # (Omega, *params, small) -> (s, R, a) of eqs. (30)-(31), or None
        self.reparams = {}  # name -> ((Param, ...), mapping to the method's parameters): e.g. rho_inf
        self.f0 = samples.index(0.0) if 0.0 in samples else None  # the sample at t_n
        self._c = (None, None)  # (the loaded library, its bound entry points), see _c_functions
        self.samples_at = samples_at
        self.startup = tuple(startup)  # ((A, B, steps), ...): the first steps' own kernels
        self.difference = tuple(difference)  # (A, B) kernels of the difference form, or () (see difference_form)
        self.carries_a = "a" in states  # its initial value from equilibrium
        self.varying = samples_at is not None  # the sample fractions depend on the parameters
        # per block position, the sample at it (None: t_n added for a sample at 1)
        self.position_sample = tuple(offsets.index(k) if k in offsets else None for k in range(self.block))
        if any(num is None and self.position_sample[k] is None for k, (num, _) in enumerate(times)):
            raise ValueError(f"{name}: a block position that depends on the parameters holds no sample")
        if len(samples) > _MAX_SAMPLES:
            raise ValueError(f"{name}: at most {_MAX_SAMPLES} forcing samples per step")
        if not 2 <= self.n <= _MAX_STATES:
            raise ValueError(f"{name}: 2 to {_MAX_STATES} states, got {states}")
        if self.carries_a and self.f0 is None:
            raise ValueError(f"{name}: a method that carries a needs a sample at 0 (a_0 from equilibrium)")


def c_functions(spec: Spec):
    """The method's C entry points (``_native.Functions``), or None for the numpy fallback."""
    lib = _native.library(spec.name)
    if lib is None:
        return None
    cached = spec._c
    if cached[0] is lib:
        return cached[1]
    fns = _native.bind(lib, spec.name, len(spec.params), spec.n, spec.varying)
    spec._c = (lib, fns)
    return fns


# ---------------------------------------------------------------- A and B


def entries(spec: Spec, which: str, flat: list) -> np.ndarray:
    """Entries of A or B (row-major) at 1-D float64 inputs ``[Omega, dt, xi, *params]``."""
    n = flat[0].size
    k = spec.n * (spec.n if which == "A" else len(spec.samples))
    out = np.empty((n, k))
    if n == 0:
        return out
    fns = c_functions(spec)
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


def check_entries(spec: Spec, which: str, out: np.ndarray, flat: list, names: list) -> None:
    if C.all_finite(out):
        return
    i = int(np.argwhere(~np.isfinite(out))[0][0])
    at = ", ".join(f"{n} = {float(a[i])!r}" for n, a in zip(names, flat))
    why = "an entry overflows float64"
    if spec.params:
        why = f"the step is singular (its denominator vanishes for these {', '.join(spec.params)}) or " + why
    raise ValueError(f"{spec.name}: {which} is not finite at {at}: {why}; check {', '.join(names)}")


def matrix(spec: Spec, which: str, Omega, dt, xi, params) -> np.ndarray:
    """A (eq. 10) or B (eq. 11), shape ``broadcast(Omega, dt, xi, params) + (n, n or S)``."""
    fns = c_functions(spec)
    if fns is not None:  # scalar inputs: one call with the values, no arrays to check or pass
        x = [_as_float(Omega), _as_float(dt), _as_float(xi), *(_as_float(p) for p in params)]
        if (
            x[0] is not None and 0.0 <= x[0] < _INF
            and x[1] is not None and 0.0 < x[1] < _INF
            and x[2] is not None and 0.0 <= x[2] < _INF
            and all(v is not None and -_INF < v < _INF and r.admits(v) for r, v in zip(spec.ranges, x[3:]))
        ):
            out = np.empty((spec.n, spec.n if which == "A" else len(spec.samples)))
            if (fns.A1 if which == "A" else fns.B1)(*x, _native.ptr(out)):
                return out
            # not finite: the general path below raises with its message
    names = ["Omega", "dt", "xi", *spec.params]
    arrays = [
        C.nonnegative(Omega, "Omega"),
        C.positive(dt, "dt"),
        C.nonnegative(xi, "xi"),
        *C.params(spec, params),
    ]
    shape, flat = C.broadcast(arrays, names)
    out = entries(spec, which, flat)
    check_entries(spec, which, out, flat, names)
    return out.reshape(shape + (spec.n, out.shape[1] // spec.n))


def _numpy_entries(fn, k: int, flat: list) -> np.ndarray:
    """The ``k`` entries (row-major) of numpy kernel ``fn`` at 1-D inputs ``flat``, per input."""
    res = np.empty((flat[0].size, k))
    small = flat[0] <= 1.0
    for sel, is_small in ((np.flatnonzero(small), True), (np.flatnonzero(~small), False)):
        if sel.size:
            vals = fn(*(a[sel] for a in flat), is_small)
            for j in range(k):
                res[sel, j] = vals[j]
    return res


def _numpy_pair(spec: Spec, A_fn, B_fn, flat: list, shape: tuple, names: list, what: str) -> tuple:
    """``(A, B)`` of the numpy kernels ``A_fn``, ``B_fn``, shapes as :func:`matrix`."""
    mats = []
    for which, fn, k in (("A", A_fn, spec.n * spec.n), ("B", B_fn, spec.n * len(spec.samples))):
        res = _numpy_entries(fn, k, flat)
        check_entries(spec, f"{what}{which}", res, flat, names)
        mats.append(res.reshape(shape + (spec.n, k // spec.n)))
    return mats[0], mats[1]


def startup_matrices(spec: Spec, Omega, dt, xi, params) -> tuple:
    """``((A, B, steps), ...)`` of the start-up steps, shapes as :func:`matrix` (numpy kernels)."""
    names = ["Omega", "dt", "xi", *spec.params]
    arrays = [C.nonnegative(Omega, "Omega"), C.positive(dt, "dt"), C.nonnegative(xi, "xi"), *C.params(spec, params)]
    shape, flat = C.broadcast(arrays, names)
    if not spec.startup:
        return ()
    return tuple(_numpy_pair(spec, A_fn, B_fn, flat, shape, names, "the start-up step's ") + (steps,)
                 for A_fn, B_fn, steps in spec.startup)


def difference_form(spec: Spec, Omega, dt, xi, params) -> tuple:
    """``(T A T**-1, T B)``: A and B with each history state ``x_k`` replaced by the k-th
    backward difference of ``x`` over ``dt**k`` (numpy kernels, each entry rounded once);
    ``(A, B)`` themselves for a method without history states. Shapes as :func:`matrix`."""
    if not spec.difference:
        return matrix(spec, "A", Omega, dt, xi, params), matrix(spec, "B", Omega, dt, xi, params)
    names = ["Omega", "dt", "xi", *spec.params]
    arrays = [C.nonnegative(Omega, "Omega"), C.positive(dt, "dt"), C.nonnegative(xi, "xi"), *C.params(spec, params)]
    shape, flat = C.broadcast(arrays, names)
    return _numpy_pair(spec, *spec.difference, flat, shape, names, "the difference form's ")


# ---------------------------------------------------------------- the samples


def sample_values(spec: Spec, pars) -> tuple:
    """The sample fractions at the (checked) parameters ``pars``: ``spec.samples`` for a
    method whose samples are numbers, else ``spec.samples_at(*pars)`` (floats, or arrays
    elementwise for array parameters); ValueError if one is not in [0, 1]."""
    if not spec.varying:
        return spec.samples
    cs = spec.samples_at(*pars)
    for c in cs:
        bad = ~((np.asarray(c) >= 0.0) & (np.asarray(c) <= 1.0))
        if bad.any():
            i = int(np.flatnonzero(np.reshape(bad, -1))[0])
            at = ", ".join(f"{nm} = {float(np.reshape(p, -1)[i] if np.ndim(p) else p)!r}" for nm, p in zip(spec.params, pars))
            raise ValueError(f"{spec.name}: a forcing sample is not in [0, 1] at {at}; check {', '.join(spec.params)}")
    return cs


def samples(spec: Spec, params) -> tuple:
    """The sample fractions at the parameters ``params`` (scalars, checked): floats."""
    return tuple(float(c) for c in sample_values(spec, C.param_values(spec, params)))


def block_positions(spec: Spec, pars):
    """``(num, den)`` of the block's positions at the parameters ``pars`` (float64 arrays):
    ``spec.times``, with a position that depends on the parameters at its sample's fraction."""
    cs = sample_values(spec, pars)
    num = np.array([cs[spec.position_sample[k]] if t[0] is None else t[0] for k, t in enumerate(spec.times)], dtype=np.float64)
    den = np.array([t[1] for t in spec.times], dtype=np.float64)
    return num, den


# ---------------------------------------------------------------- the force


def sample_times(spec: Spec, dt: float, n: int, fns=None, pars=()) -> np.ndarray:
    """The distinct sample times: block ``i`` holds ``t_i`` plus the positions of ``spec.times``,
    ``t_i = i dt``; then ``t_n`` when the last step samples it. ``pars``: the parameters
    (floats, checked), for a method whose samples depend on them.

    With the C accelerator (``fns``) one call computes the same operations."""
    K = spec.block
    size = K * n + (1 if spec.closed else 0)
    times = spec.times
    if spec.varying:
        num, den = block_positions(spec, pars)
        if fns is not None:
            tg = np.empty(size)
            fns.times(n, dt, _native.ptr(num), _native.ptr(den), _native.ptr(tg))
            return tg
        times = tuple(zip(num.tolist(), den.tolist()))
    elif fns is not None:
        tg = np.empty(size)
        fns.times(n, dt, _native.ptr(tg))
        return tg
    tn = np.arange(n + 1) * dt
    if K == 1 and times[0][0] == 0.0 and times[0][1] != 0.0 and spec.closed:
        return tn
    tg = np.empty(size)
    for k, (num, den) in enumerate(times):
        if den == 0.0:
            tg[k : K * n : K] = tn[:-1] + num * dt
        elif num == 0.0:
            tg[k : K * n : K] = tn[:-1]
        else:
            tg[k : K * n : K] = tn[:-1] + (num * dt) / den
    if spec.closed:
        tg[K * n] = tn[n]
    return tg


def force_layout(spec: Spec, force, n: int, dt: float, n_modes, fns=None, pars=()):
    """``(F, sn, on_grid, modal)``: sample j of step i (mode m) is ``F[i*sn + off[j] (+ m)]``
    with ``off`` of :func:`offsets`; ``pars`` as for :func:`sample_times`."""
    S = len(spec.samples)
    M = 1 if n_modes is None else n_modes
    if callable(force):
        if n == 0:
            return np.zeros(1), 0, False, 0
        times = sample_times(spec, dt, n, fns, pars)
        try:
            vals = force(times)
        except Exception as exc:
            if hasattr(exc, "add_note"):
                exc.add_note(f"(postint_kernels: raised by force(t), t of shape {times.shape})")
            raise
        if type(vals) is np.ndarray and vals.dtype is _DT64:
            F = vals
        else:
            F = C.real_array(vals, "force (the values of f(t))", allow_complex=True)
        K = times.size
        if F.shape == (K,):
            return F, spec.block, True, 0
        if n_modes is not None and F.shape == (K, M):
            return F, spec.block * M, True, 1
        want = f"({K},)" + ("" if n_modes is None else f" or ({K}, {M})")
        raise ValueError(f"force: f(t) returned shape {F.shape} for t of shape ({K},); expected {want}")
    if force is None or isinstance(force, (str, bytes)):
        raise TypeError(f"force: must be a callable f(t) or an array of samples, got {type(force).__name__}")
    if type(force) is np.ndarray and force.dtype is _DT64:
        F = force
    else:
        F = C.real_array(force, "force", allow_complex=True)
    if F.shape == (n, S):
        return F, S, False, 0
    if n_modes is not None and F.shape == (n, S, M):
        return F, S * M, False, 1
    want = f"({n}, {S})" + ("" if n_modes is None else f" or ({n}, {S}, {M})")
    raise ValueError(f"force: samples must have shape {want} (n_steps, len(SAMPLES){'' if n_modes is None else ', n_modes'}), got {F.shape}")


def offsets(spec: Spec, on_grid: bool, modal: int, M: int) -> np.ndarray:
    """Offsets of the samples of a step in the force layout (see :func:`force_layout`)."""
    off = np.asarray(spec.offsets, dtype=np.int64) if on_grid else np.arange(len(spec.samples), dtype=np.int64)
    return off * M if modal else off


def _f0(spec: Spec, F, n: int, on_grid: bool):
    """``f(0)``: the sample at 0 of the first step (a float or, one load per mode, an (M,) array)."""
    if n == 0:
        return 0.0
    return F[spec.offsets[spec.f0]] if on_grid else F[0, spec.f0]


def initial_acceleration(f0, omega, xi, u0, v0):
    """``a_0 = f(0) - 2 xi omega v_0 - omega**2 u_0``: equilibrium at t = 0, in this order."""
    return (f0 - ((2.0 * xi) * omega) * v0) - (omega * omega) * u0


def initial_extra(spec: Spec, f0, omega, xi, u0, v0) -> list:
    """The initial states after u and v: ``a_0`` from equilibrium, 0 for a history state."""
    zero = 0.0 if np.ndim(u0) == 0 else np.zeros(np.shape(u0))
    return [initial_acceleration(f0, omega, xi, u0, v0) if q == "a" else zero for q in spec.states[2:]]


# ---------------------------------------------------------------- the recursion (numpy)


def _advance_numpy(n, N, S, a, b, F, sn, off, modal, dt, t, U, V, single, extra):
    """The recursion in numpy, the same operations in the same order as the C loop:
    ``l_k = ((B_k0 r_0 + B_k1 r_1) + B_k2 r_2) ...``, ``y'_k = ((A_k0 u + A_k1 v) + A_k2 a) + l_k``.
    ``extra``: the initial states after u, v (the acceleration of a three-state method)."""
    t[:] = np.arange(n + 1) * dt
    if single and N == 2:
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
    if single:
        A = [float(x) for x in a]
        Bk = [[float(x) for x in b[k * S : (k + 1) * S]] for k in range(N)]
        f = F.tolist()
        o = [int(x) for x in off]
        y = [float(U[0]), float(V[0]), *(float(x) for x in extra)]
        us, vs = [y[0]], [y[1]]
        for i in range(n):
            base = i * sn
            r = f[base + o[0]]
            lk = [Bk[k][0] * r for k in range(N)]
            for j in range(1, S):
                r = f[base + o[j]]
                lk = [lk[k] + Bk[k][j] * r for k in range(N)]
            yn = []
            for k in range(N):
                s = A[k * N] * y[0] + A[k * N + 1] * y[1]
                for c in range(2, N):
                    s = s + A[k * N + c] * y[c]
                yn.append(s + lk[k])
            y = yn
            us.append(y[0])
            vs.append(y[1])
        U[:] = us
        V[:] = vs
        return
    # modes: a is (N*N, M), b is (N*S, M), coefficient-major
    carry = list(extra)
    for i in range(n):
        base = i * sn
        rs = [F[base + o : base + o + U.shape[1]] if modal else F[base + o] for o in off]
        lk = [b[k * S] * rs[0] for k in range(N)]
        for j in range(1, S):
            lk = [lk[k] + b[k * S + j] * rs[j] for k in range(N)]
        y = [U[i], V[i], *carry]
        yn = []
        for k in range(N):
            s = a[k * N] * y[0] + a[k * N + 1] * y[1]
            for c in range(2, N):
                s = s + a[k * N + c] * y[c]
            yn.append(s + lk[k])
        U[i + 1] = yn[0]
        V[i + 1] = yn[1]
        carry = yn[2:]


def _run(spec, n, a, b, F, sn, off, modal, dt, t, U, V, single, extra):
    """The numpy fallback's recursion."""
    S = len(spec.samples)
    F = np.ascontiguousarray(F, dtype=np.float64).reshape(-1)
    off = np.ascontiguousarray(off, dtype=np.int64)
    _advance_numpy(n, spec.n, S, a, b, F, sn, off, modal, dt, t, U, V, single, extra)


# ---------------------------------------------------------------- integrate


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


def entries_checked(spec: Spec, om, dt: float, xi_m: np.ndarray, pars: list, M: int):
    """A and B, shapes (M, n*n) and (M, n*S), at ``Omega = omega*dt``; ValueError if not finite."""
    Om = np.reshape(om, M) * dt
    flat = [np.ascontiguousarray(Om), np.full(M, dt), xi_m, *(np.full(M, x) for x in pars)]
    names = ["omega*dt", "dt", "xi", *spec.params]
    A = entries(spec, "A", flat)
    B = entries(spec, "B", flat)
    check_entries(spec, "A", A, flat, names)
    check_entries(spec, "B", B, flat, names)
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
    dt = d if (d is not None and 0.0 < d < _INF) else C.scalar(C.positive(dt, "dt"), "dt")
    w = _as_float(omega)
    if w is not None and 0.0 <= w < _INF:
        om, n_modes = w, None
    else:
        om = C.nonnegative(omega, "omega")
        if om.ndim > 1:
            raise ValueError(f"omega: must be a float or a 1-D array of modal frequencies, got shape {om.shape}")
        n_modes = None if om.ndim == 0 else om.shape[0]
        om = float(om) if n_modes is None else np.ascontiguousarray(om)
    n = n_steps if (type(n_steps) is int and n_steps >= 0) else C.n_steps(n_steps)
    single = n_modes is None
    M = 1 if single else n_modes
    if single:
        xi_v = C.value(xi, "xi", nonneg=True)
    else:
        xi_m = C.modes_values(xi, "xi", M, nonneg=True)
    pars = C.param_values(spec, params)
    if single:
        u0c, v0c = C.value(u0, "u0"), C.value(v0, "v0")
        xi_m = None
    else:
        u0c, v0c = C.modes_values(u0, "u0", M, scalar_ok=True), C.modes_values(v0, "v0", M, scalar_ok=True)
    fns = c_functions(spec)
    F, sn, on_grid, modal = force_layout(spec, force, n, dt, n_modes, fns, pars)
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
        entries_checked(spec, om, dt, xi_m, pars, M)  # an error of A or B comes first, as it did
        raise
    p = _native.ptr
    shape = (n + 1,) if single else (n + 1, M)
    if is_complex:
        Ur, Vr, Ui, Vi = np.empty(shape), np.empty(shape), np.empty(shape), np.empty(shape)
        runs = ((F.real, Ur, Vr, u0c, v0c), (F.imag, Ui, Vi, 0.0, 0.0))
    else:
        runs = ((F, U, V, u0c, v0c),)
    three = spec.n > 2
    for Fp, Up, Vp, a0, b0 in runs:
        Fc = Fp if Fp.flags.c_contiguous else np.ascontiguousarray(Fp)
        if spec.startup:
            st = _run_with_startup(spec, fns, n, om, dt, xi_m, pars, Fc, sn, on_grid, modal, a0, b0, t, Up, Vp, single, M)
        elif single:
            if three:
                ext = np.array(initial_extra(spec, float(_f0(spec, Fc, n, on_grid)), om, xi_v, a0, b0), dtype=np.float64)
                st = fns.integrate1(n, om, dt, xi_v, *pars, p(Fc), sn, on_grid, a0, b0, p(ext), p(t), p(Up), p(Vp))
            else:
                st = fns.integrate1(n, om, dt, xi_v, *pars, p(Fc), sn, on_grid, a0, b0, p(t), p(Up), p(Vp))
        else:
            Up[0], Vp[0] = a0, b0
            if three:  # the states after u, v, carried through the steps in place
                ext = np.array([np.broadcast_to(e, (M,)) for e in initial_extra(spec, _f0(spec, Fp, n, on_grid), om, xi_m, a0, b0)],
                               dtype=np.float64)
                st = fns.integrate_modes(n, M, p(om), dt, p(xi_m), *pars, p(Fc), sn, on_grid, modal, p(t), p(Up), p(Vp), p(ext))
            else:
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
    A, _ = entries_checked(spec, om, dt, xi_m, pars, M)  # raises for st = 1 (A) and 2 (B)
    _check_run(spec, U2, V2, F, om, dt, A)  # raises for st = 3
    raise RuntimeError(f"{spec.name}.integrate: the C accelerator reported status {st}, which the checks do not reproduce")


def _integrate_numpy(spec, om, dt, n, F, sn, on_grid, modal, xi_m, pars, u0c, v0c, n_modes, out, is_complex):
    """integrate without the C accelerator."""
    single = n_modes is None
    M = 1 if single else n_modes
    A, B = entries_checked(spec, om, dt, xi_m, pars, M)
    off = offsets(spec, on_grid, modal, M)
    if single:
        a, b = np.ascontiguousarray(A[0]), np.ascontiguousarray(B[0])
    else:  # coefficient-major, so that the loop over modes is contiguous
        a, b = np.ascontiguousarray(A.T), np.ascontiguousarray(B.T)

    def extra(Fp, u0, v0):
        if spec.n == 2:
            return ()
        f0 = _f0(spec, Fp, n, on_grid)
        return tuple(initial_extra(spec, float(f0) if single else f0, om if single else np.reshape(om, M),
                                   float(xi_m[0]) if single else xi_m, u0, v0))

    run = _run
    if spec.startup:
        def run(spec, n, a, b, Fp, sn, off, modal, dt, t, Up, Vp, single, ext):
            _run_with_startup(spec, None, n, om, dt, xi_m, pars, Fp, sn, on_grid, modal, Up[0], Vp[0], t, Up, Vp,
                              single, M, main=(a, b, off))

    t, U, V = _outputs(out, n, n_modes)
    U2, V2 = U.reshape(n + 1, M), V.reshape(n + 1, M)
    if is_complex:
        if out is not None:
            raise TypeError("out: not supported with a complex force")
        Ur, Vr = np.empty((n + 1, M)), np.empty((n + 1, M))
        Ur[0], Vr[0] = u0c, v0c
        Ui, Vi = np.zeros((n + 1, M)), np.zeros((n + 1, M))
        for Fp, Up, Vp, a0, b0 in ((F.real, Ur, Vr, u0c, v0c), (F.imag, Ui, Vi, 0.0, 0.0)):
            run(spec, n, a, b, Fp, sn, off, modal, dt, t, Up[:, 0] if single else Up, Vp[:, 0] if single else Vp,
                 single, extra(Fp, a0, b0))
        _check_run(spec, Ur, Vr, F.real, om, dt, A)
        _check_run(spec, Ui, Vi, F.imag, om, dt, A)
        U, V = Ur + 1j * Ui, Vr + 1j * Vi
        shape = (n + 1,) if single else (n + 1, M)
        return t, U.reshape(shape), V.reshape(shape)
    U2[0], V2[0] = u0c, v0c
    run(spec, n, a, b, F, sn, off, modal, dt, t, U if single else U2, V if single else V2, single, extra(F, u0c, v0c))
    _check_run(spec, U2, V2, F, om, dt, A)
    return t, U, V


def _startup_entries(spec: Spec, A_fn, B_fn, om, dt, xi_m, pars, M: int):
    """A start-up step's A and B, shapes (M, n*n) and (M, n*S), checked finite."""
    Om = np.reshape(om, M) * dt
    flat = [np.ascontiguousarray(Om), np.full(M, dt), xi_m, *(np.full(M, x) for x in pars)]
    names = ["omega*dt", "dt", "xi", *spec.params]
    out = []
    for which, fn, k in (("A", A_fn, spec.n * spec.n), ("B", B_fn, spec.n * len(spec.samples))):
        res = np.empty((M, k))
        small = flat[0] <= 1.0
        for sel, is_small in ((np.flatnonzero(small), True), (np.flatnonzero(~small), False)):
            if sel.size:
                vals = fn(*(x[sel] for x in flat), is_small)
                for j in range(k):
                    res[sel, j] = vals[j]
        check_entries(spec, f"the start-up step's {which}", res, flat, names)
        out.append(res)
    return out


def _run_with_startup(spec, fns, n, om, dt, xi_m, pars, F, sn, on_grid, modal, u0, v0, t, U, V, single, M, main=None):
    """integrate's recursion for a method with start-up steps (``spec.startup``): those
    steps in numpy (the same operations in the same order as the recursion), then the
    method's own recursion from the state they reach, by ``fns`` (C) or, with ``main``
    (its numpy coefficients and offsets), by the numpy loop. Returns the C status (0)."""
    N, S = spec.n, len(spec.samples)
    Fflat = np.ascontiguousarray(F, dtype=np.float64).reshape(-1)
    off = offsets(spec, on_grid, modal, M)
    U2, V2 = np.reshape(U, (n + 1, M)), np.reshape(V, (n + 1, M))
    U2[0], V2[0] = u0, v0
    om_m = np.reshape(np.asarray(om, dtype=np.float64), -1) * np.ones(M)
    f0 = _f0(spec, F, n, on_grid)
    y = [np.array(U2[0], dtype=np.float64), np.array(V2[0], dtype=np.float64)]
    y += [np.array(np.broadcast_to(e, (M,)), dtype=np.float64)
          for e in initial_extra(spec, np.broadcast_to(np.asarray(f0, dtype=np.float64), (M,)), om_m, xi_m, y[0], y[1])]
    i = 0
    for A_fn, B_fn, steps in spec.startup:
        if i >= n:
            break
        As, Bs = _startup_entries(spec, A_fn, B_fn, om, dt, xi_m, pars, M)
        for _ in range(min(steps, n - i)):
            base = i * sn
            rs = [Fflat[base + o : base + o + M] if modal else np.full(M, Fflat[base + o]) for o in off]
            lk = [Bs[:, k * S] * rs[0] for k in range(N)]
            for j in range(1, S):
                lk = [lk[k] + Bs[:, k * S + j] * rs[j] for k in range(N)]
            yn = []
            for k in range(N):
                acc = As[:, k * N] * y[0] + As[:, k * N + 1] * y[1]
                for c in range(2, N):
                    acc = acc + As[:, k * N + c] * y[c]
                yn.append(acc + lk[k])
            y = yn
            i += 1
            U2[i], V2[i] = y[0], y[1]
    t[:] = np.arange(n + 1) * dt
    rest = n - i
    if rest == 0:
        return 0
    Frest = Fflat[i * sn :]
    tr = np.empty(rest + 1)
    Ur, Vr = U2[i:], V2[i:]  # views: the recursion writes the steps after the start-up in place
    if main is not None:
        a, b, off_main = main
        ext = [float(e[0]) for e in y[2:]] if single else [e.copy() for e in y[2:]]
        _advance_numpy(rest, N, S, a, b, Frest, sn, off_main, modal, dt, tr,
                       Ur[:, 0] if single else Ur, Vr[:, 0] if single else Vr, single, ext)
        return 0
    p = _native.ptr
    ext = np.ascontiguousarray(np.array(y[2:], dtype=np.float64))
    if single:
        Uv, Vv = np.empty(rest + 1), np.empty(rest + 1)
        st = fns.integrate1(rest, float(om_m[0]), dt, float(xi_m[0]), *pars, p(Frest), sn, on_grid, float(y[0][0]), float(y[1][0]),
                            p(ext), p(tr), p(Uv), p(Vv))
        Ur[:, 0], Vr[:, 0] = Uv, Vv
        return st
    Uc, Vc = np.ascontiguousarray(Ur), np.ascontiguousarray(Vr)
    st = fns.integrate_modes(rest, M, p(np.ascontiguousarray(om_m)), dt, p(xi_m), *pars, p(Frest), sn, on_grid, modal,
                             p(tr), p(Uc), p(Vc), p(ext))
    Ur[:], Vr[:] = Uc, Vc
    return st


def spectral_radius(a, n: int) -> float:
    """Largest |eigenvalue| of the n x n matrix with row-major entries ``a``."""
    return float(np.max(np.abs(np.linalg.eigvals(np.reshape(np.asarray(a, dtype=float), (n, n))))))


def _check_run(spec, U, V, F, om, dt, A) -> None:
    """NaN and inf persist through the recursion (no step multiplies them away), so the
    last row is finite exactly when every row is: O(n_modes) instead of a pass over u, v."""
    if C.all_finite(U[-1]) and C.all_finite(V[-1]):
        return
    if not C.all_finite(F):
        raise ValueError(f"force: must be finite, got {C.first_bad(F, lambda a: ~np.isfinite(a))}")
    bad = np.flatnonzero(~(np.isfinite(U[-1]) & np.isfinite(V[-1])))
    m = int(bad[0])
    w = float(np.reshape(om, -1)[m])
    k = int(np.argmax(~(np.isfinite(U[:, m]) & np.isfinite(V[:, m]))))
    rho = spectral_radius(A[m], spec.n)
    at = f"step {k}, mode {m}, omega = {w!r}, dt = {dt!r}, Omega = omega*dt = {w * dt!r}"
    if rho > 1.0 + 1e-12:  # beyond rounding of a conservative step
        why = (f"the step is unstable there (spectral radius of the {spec.n} x {spec.n} A = {rho:.6g} > 1): "
               f"choose a smaller dt for this omega")
    else:
        why = "force, u0 or v0 are too large for float64"
    raise ValueError(f"{spec.name}.integrate: the solution overflows float64 ({at}): {why}")
