"""``integrate`` (eq. 10) against a plain-Python recursion, and its behaviour, for every
registered method (``derivations.registry.METHODS``; parameters at their defaults, Newmark
also at (0.3025, 0.6)).

The recursion uses the kernel's own A and B (``amplification``, ``load_matrix``):
written in the order the kernels document (``l_k = B_k0 r0 + B_k1 r1 + ...``,
``y'_k = (A_k0 u + A_k1 v) + A_k2 a + l_k``, a three-state method from
``a_0 = f(0) - 2 xi omega v_0 - omega**2 u_0``) it must agree bit for bit; written
naively it agrees to round-off. Also: modes against single oscillators, both force
forms, the callable called once on the distinct sample times, complex forces,
``out=``, the numpy fallback, and the bench's plain C loop.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import registry_cases
import sympy as sp
from recursion import recursion
from registry_cases import record

from derivations.registry import METHODS as REGISTRY
from postint.symbolic import symbols as S

kernels = pytest.importorskip("postint_kernels")

from postint_kernels import _native  # noqa: E402

EPS = np.finfo(float).eps


def _cases():
    out = []
    for name in REGISTRY:
        prm = record(name)["parameters"]
        out.append((name, {p["name"]: float(S.parse(p["default"])) for p in prm}))
        if name == "newmark":  # 2 beta - gamma small, gamma != 1/2: the damped, first-order member
            out.append((name, {"beta": 0.3025, "gamma": 0.6}))
    return out


METHODS = _cases()
IDS = [n + "".join(f"-{k}={v:g}" for k, v in p.items()) for n, p in METHODS]


def kern(name):
    return getattr(kernels, name)


def stable(k, Om, params) -> np.ndarray:
    """Where the undamped step is stable: spectral radius of A within rounding of 1."""
    A = k.amplification(np.atleast_1d(Om), 1.0, **params)
    return np.max(np.abs(np.linalg.eigvals(A)), axis=-1) <= 1 + 1e-12


def initial_state(k, F0, w, xi, u0, v0):
    """(u0, v0), then a0 from equilibrium at t = 0 for the acceleration and 0 for a history
    state (u_1, ...), as integrate documents its start."""
    a0 = (F0 - ((2.0 * xi) * w) * v0) - (w * w) * u0
    return (u0, v0) + tuple(a0 if q == "a" else 0.0 for q in k.STATES[2:])


def step_matrices(k, Om, dt, xi, params, n):
    """Per step, the (A, B) integrate documents: its start-up steps' first, then its own."""
    out = [(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
           for a, b, steps in k.startup_matrices(Om, dt, xi=xi, **params) for _ in range(steps)]
    A = k.amplification(Om, dt, xi=xi, **params)
    B = k.load_matrix(Om, dt, xi=xi, **params)
    return (out + [(A, B)] * n)[:n]


def sample_times(name, dt, n, params):
    """The distinct sample times as integrate documents them: per step, the sample fractions
    below 1 (and 0 when 1 is one), rationals as t_n + (p dt)/q on their common grid q,
    irrationals as t_n + c dt, a fraction that depends on the parameters as t_n + c dt with
    c its value at ``params``; then t_n when 1 is a sample. Returns the times and, per step
    and sample, the index of its time."""
    fr = [S.parse(c) for c in record(name)["samples"]]
    values = {s_: sp.Rational(params[s_.name]) for c in fr for s_ in c.free_symbols}
    q = math.lcm(*(int(c.q) for c in fr if c.is_Rational))
    pos = sorted({c for c in fr if c != 1} | ({sp.Integer(0)} if 1 in fr else set()), key=lambda c: float(c.subs(values)))
    tn = np.arange(n + 1) * dt

    def at(i, c):
        if c.free_symbols:
            return tn[i] + float(c.subs(values)) * dt
        if c == 0:
            return tn[i]
        return tn[i] + (float(c * q) * dt) / q if c.is_Rational else tn[i] + float(sp.N(c, 30)) * dt

    t = [at(i, c) for i in range(n) for c in pos] + ([tn[n]] if 1 in fr else [])
    K = len(pos)
    idx = np.array([[K * i + (K if c == 1 else pos.index(c)) for c in fr] for i in range(n)], dtype=int)
    return np.array(t), idx.reshape(n, len(fr))


@pytest.mark.parametrize("name,params", METHODS, ids=IDS)
def test_one_mode_matches_the_plain_recursion(name, params):
    rng = np.random.default_rng(3)
    k = kern(name)
    n, w, dt, xi = 300, 2.0, 0.37, 0.1
    F = rng.standard_normal((n, len(k.SAMPLES)))
    t, u, v = k.integrate(w, dt, n, F, u0=0.5, v0=-1.25, xi=xi, **params)
    A = k.amplification(w * dt, dt, xi=xi, **params)
    B = k.load_matrix(w * dt, dt, xi=xi, **params)
    y0 = initial_state(k, F[0, list(k.SAMPLES).index(0.0)] if 0.0 in k.SAMPLES else 0.0, w, xi, 0.5, -1.25)
    steps = step_matrices(k, w * dt, dt, xi, params, n)
    ur, vr = recursion(A, B, F, y0, steps=steps)
    assert np.array_equal(u, ur) and np.array_equal(v, vr)
    assert np.array_equal(t, np.arange(n + 1) * dt)
    un, vn = recursion(A, B, F, y0, documented=False, steps=steps)
    # another summation order: a few eps of the state per step, at most linear growth (stable)
    tol = 8 * n * EPS
    assert np.max(np.abs(u - un)) <= tol * np.max(np.abs(un))
    assert np.max(np.abs(v - vn)) <= tol * np.max(np.abs(vn))


@pytest.mark.parametrize("name,params", METHODS, ids=IDS)
def test_modes_are_independent_oscillators(name, params):
    rng = np.random.default_rng(5)
    k = kern(name)
    S_ = len(k.SAMPLES)
    n, dt = 120, 0.05
    omega = np.array([0.0, 0.5, 3.0, 20.0, 60.0])
    xi = np.array([0.0, 0.02, 0.5, 1.0, 3.0])
    u0 = rng.standard_normal(5)
    v0 = rng.standard_normal(5)
    keep = stable(k, omega * dt, params)  # a conditionally stable method: its stable modes
    omega, xi, u0, v0 = omega[keep], xi[keep], u0[keep], v0[keep]
    M = omega.size
    assert M >= 3
    shared = rng.standard_normal((n, S_))
    modal = rng.standard_normal((n, S_, M))
    for F in (shared, modal):
        t, u, v = k.integrate(omega, dt, n, F, u0=u0, v0=v0, xi=xi, **params)
        assert t.shape == (n + 1,) and u.shape == v.shape == (n + 1, M)
        for m in range(M):
            Fm = F if F.ndim == 2 else F[:, :, m]
            _, um, vm = k.integrate(float(omega[m]), dt, n, Fm, u0=u0[m], v0=v0[m], xi=xi[m], **params)
            assert np.array_equal(u[:, m], um) and np.array_equal(v[:, m], vm)
    # scalar u0, v0, xi apply to every mode
    _, u, _ = k.integrate(omega, dt, n, shared, u0=1.0, xi=0.1, **params)
    _, u1, _ = k.integrate(float(omega[1]), dt, n, shared, u0=1.0, xi=0.1, **params)
    assert np.array_equal(u[:, 1], u1)


class Counting:
    def __init__(self, fn):
        self.fn, self.calls = fn, []

    def __call__(self, t):
        self.calls.append(np.array(t, copy=True))
        return self.fn(t)


@pytest.mark.parametrize("name,params", METHODS, ids=IDS)
def test_callable_force_once_on_distinct_times(name, params):
    k = kern(name)
    n, w, dt = 50, 3.0, 0.1
    f = Counting(lambda t: np.sin(1.7 * t) + 0.1 * t)
    _, u, v = k.integrate(w, dt, n, f, **params)
    assert len(f.calls) == 1
    times = f.calls[0]
    tg, idx = sample_times(name, dt, n, params)
    assert np.array_equal(times, tg)
    assert np.all(np.diff(times) > 0)  # distinct: a step's f_{n+1} is f at the next step's start
    _, ua, va = k.integrate(w, dt, n, f.fn(tg)[idx], **params)
    assert np.array_equal(u, ua) and np.array_equal(v, va)
    # a callable with a modes axis: one load per mode
    omega = np.array([1.0, 2.0, 3.0])
    g = Counting(lambda t: np.sin(np.outer(t, [1.0, 0.5, 0.25])))
    _, um, _ = k.integrate(omega, dt, n, g, **params)
    assert len(g.calls) == 1
    _, u2, _ = k.integrate(2.0, dt, n, lambda t: np.sin(0.5 * t), **params)
    assert np.array_equal(um[:, 1], u2)


def test_complex_force_is_real_and_imaginary_parts():
    k = kernels.pi3
    n, w, dt, nu = 80, 2.0, 0.1, 1.9
    _, u, v = k.integrate(w, dt, n, lambda t: np.exp(1j * nu * t), u0=0.3, xi=0.05)
    _, uc, vc = k.integrate(w, dt, n, lambda t: np.cos(nu * t), u0=0.3, xi=0.05)
    _, us, vs = k.integrate(w, dt, n, lambda t: np.sin(nu * t), xi=0.05)
    assert np.iscomplexobj(u)
    assert np.array_equal(u.real, uc) and np.array_equal(u.imag, us)
    assert np.array_equal(v.real, vc) and np.array_equal(v.imag, vs)


def test_zero_steps_and_out_buffers():
    k = kernels.trapezoidal
    t, u, v = k.integrate(1.0, 0.1, 0, np.zeros((0, 2)), u0=2.0, v0=3.0)
    assert t.tolist() == [0.0] and u.tolist() == [2.0] and v.tolist() == [3.0]
    calls = []
    t, u, v = k.integrate(np.array([1.0, 2.0]), 0.1, 0, lambda s: calls.append(s) or s, u0=2.0)
    assert u.shape == (1, 2) and not calls
    n = 40
    F = np.ones((n, 2))
    out = (np.empty(n + 1), np.empty(n + 1), np.empty(n + 1))
    res = k.integrate(1.0, 0.1, n, F, out=out)
    assert all(a is b for a, b in zip(res, out))
    ref = k.integrate(1.0, 0.1, n, F)
    assert all(np.array_equal(a, b) for a, b in zip(res, ref))


def _dyadic(name, params) -> bool:
    """A and B at Omega = 0 (dt = 1/8) have only dyadic entries: the rigid mode is then exact in floats."""
    rec = record(name)
    at = {S.Omega: 0, S.dt: sp.Rational(1, 8), S.xi: 0, **{S.parse(k): sp.nsimplify(v) for k, v in params.items()}}
    vals = [S.parse(e).subs(at) for which in ("A", "B") for row in rec[which] for e in row]
    return all(v.is_Rational and (int(v.q) & (int(v.q) - 1)) == 0 for v in (sp.nsimplify(x) for x in vals))


@pytest.mark.parametrize("name,params", METHODS, ids=IDS)
def test_rigid_mode_integrates_a_constant_force_exactly(name, params):
    """omega = 0: u'' = F, u = F t**2/2, v = F t; every member integrates it exactly."""
    k = kern(name)
    n, dt, F = 64, 0.125, 3.0  # dyadic, so that the exact values are floats
    t, u, v = k.integrate(0.0, dt, n, np.full((n, len(k.SAMPLES)), F), **params)
    if registry_cases.order(name, params) == 1 and not np.allclose(u, F * t**2 / 2, rtol=0, atol=1e-9):
        # a first-order method the registry declares so (leapfrog forms whose v is a backward
        # difference): v exact, u off by a multiple of F dt t, first order
        assert np.array_equal(v, F * t)
        c = (u - F * t**2 / 2)[1:] / (F * dt * t[1:])
        assert np.allclose(c, c[0], rtol=1e-12) and 0 < abs(c[0]) <= 1
        return
    if _dyadic(name, params):
        assert np.array_equal(u, F * t**2 / 2) and np.array_equal(v, F * t)
    else:  # irrational or non-dyadic weights: a few ulp of the state per step
        assert np.allclose(u, F * t**2 / 2, rtol=0, atol=8 * n * EPS * F * t[-1] ** 2)
        assert np.allclose(v, F * t, rtol=0, atol=8 * n * EPS * F * t[-1])


@pytest.mark.parametrize("name,params", METHODS, ids=IDS)
def test_numpy_fallback_gives_the_same_bits(name, params, monkeypatch):
    k = kern(name)
    if _native.library(name) is None:
        pytest.skip("no C accelerator here")
    rng = np.random.default_rng(11)
    S = len(k.SAMPLES)
    n, dt = 60, 0.07
    omega = np.array([0.3, 1.0, 10.0])
    cases = [
        (1.3, rng.standard_normal((n, S)), {}),
        (omega, rng.standard_normal((n, S)), {"xi": np.array([0.0, 0.1, 2.0]), "u0": np.array([1.0, 0.0, -1.0])}),
        (omega, rng.standard_normal((n, S, 3)), {"v0": 0.5}),
        (omega, lambda t: np.cos(t), {"xi": 0.2}),
    ]
    c = [k.integrate(w, dt, n, F, **kw, **params) for w, F, kw in cases]
    monkeypatch.setenv("POSTINT_KERNELS_BACKEND", "numpy")
    py = [k.integrate(w, dt, n, F, **kw, **params) for w, F, kw in cases]
    for a, b in zip(c, py):
        for x, y in zip(a, b):
            assert np.array_equal(x, y)


def test_the_bench_reference_loop_gives_the_same_bits(tmp_path):
    """The plain C loop of ``make bench`` and integrate compute the same recursion."""
    from postint.bench import throughput

    if _native._compiler() is None:
        pytest.skip("no C compiler")
    lib = throughput.compile_reference(tmp_path, _native.FLAGS)
    for name, params in METHODS:
        k = kern(name)
        if (len(k.SAMPLES) > 3 or len(k.STATES) > 3 or (len(k.STATES) == 3 and len(k.SAMPLES) == 1)
                or k.startup_matrices(0.1, 1.0, **params)):
            # the reference loops are written for [u, v] with 1 to 3 samples and [u, v, a] with 2 or 3,
            # without start-up steps (throughput's run_case refuses the others)
            continue
        for label, n_modes, _, per_mode in throughput.CASES:
            r = throughput.run_case(k, lib, n_modes, 500, per_mode, 1, params)
            assert r["same_bits"], (name, label)
