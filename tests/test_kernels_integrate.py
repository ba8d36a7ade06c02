"""``integrate`` (eq. 10) against a plain-Python recursion, and its behaviour, for every
registered method (``registry_cases.cases``).

The recursion uses the kernel's own A and B (``amplification``, ``load_matrix``):
written in the order the kernels document (``lu = b0 r0 + b1 r1 + ...``,
``u' = (a00 u + a01 v) + lu``) it must agree bit for bit; written naively it
agrees to round-off. Also: modes against single oscillators, both force forms,
the callable called once on the distinct sample times, complex forces,
``out=``, the numpy fallback, and the bench's plain C loop.
"""

from __future__ import annotations

from fractions import Fraction
from math import lcm

import numpy as np
import pytest

import registry_cases

kernels = pytest.importorskip("postint_kernels")
from postint_kernels import _native  # noqa: E402

EPS = np.finfo(float).eps
METHODS = registry_cases.cases()
IDS = registry_cases.case_ids(METHODS)


def kern(name):
    return getattr(kernels, name)


def recursion(A, B, r, u0, v0, documented=True):
    """y_{n+1} = A y_n + B r_n in Python floats; r has shape (n, S)."""
    a = [float(x) for x in np.ravel(A)]
    b = np.asarray(B, dtype=float)
    S = b.shape[1]
    u, v = float(u0), float(v0)
    us, vs = [u], [v]
    for rn in np.asarray(r, dtype=float).tolist():
        if documented:
            lu, lv = b[0, 0] * rn[0], b[1, 0] * rn[0]
            for j in range(1, S):
                lu = lu + b[0, j] * rn[j]
                lv = lv + b[1, j] * rn[j]
            u, v = (a[0] * u + a[1] * v) + lu, (a[2] * u + a[3] * v) + lv
        else:
            u, v = (
                a[0] * u + a[1] * v + sum(b[0, j] * rn[j] for j in range(S)),
                a[2] * u + a[3] * v + sum(b[1, j] * rn[j] for j in range(S)),
            )
        us.append(u)
        vs.append(v)
    return np.array(us), np.array(vs)


def sample_times(name, dt, n):
    """The sample times as integrate documents them: t_n + (p dt)/q, t_n = n dt, on the grid of
    the samples' common denominator q (the floats in SAMPLES are exact fractions)."""
    S = kern(name).SAMPLES
    q = lcm(*(Fraction(c).denominator for c in S))
    k = np.arange(q * n + 1)
    t = (k // q) * dt + ((k % q) * dt) / q
    t[::q] = np.arange(n + 1) * dt
    idx = np.array([[q * i + round(c * q) for c in S] for i in range(n)]) if n else np.zeros((0, len(S)), int)
    return t, idx


@pytest.mark.parametrize("name,params", METHODS, ids=IDS)
def test_one_mode_matches_the_plain_recursion(name, params):
    rng = np.random.default_rng(3)
    k = kern(name)
    n, w, dt, xi = 300, 2.0, 0.37, 0.1
    F = rng.standard_normal((n, len(k.SAMPLES)))
    t, u, v = k.integrate(w, dt, n, F, u0=0.5, v0=-1.25, xi=xi, **params)
    A = k.amplification(w * dt, dt, xi=xi, **params)
    B = k.load_matrix(w * dt, dt, xi=xi, **params)
    ur, vr = recursion(A, B, F, 0.5, -1.25)
    assert np.array_equal(u, ur) and np.array_equal(v, vr)
    assert np.array_equal(t, np.arange(n + 1) * dt)
    un, vn = recursion(A, B, F, 0.5, -1.25, documented=False)
    # another summation order: a few eps of the state per step, at most linear growth (stable)
    tol = 8 * n * EPS
    assert np.max(np.abs(u - un)) <= tol * np.max(np.abs(un))
    assert np.max(np.abs(v - vn)) <= tol * np.max(np.abs(vn))


@pytest.mark.parametrize("name,params", METHODS, ids=IDS)
def test_modes_are_independent_oscillators(name, params):
    rng = np.random.default_rng(5)
    k = kern(name)
    S = len(k.SAMPLES)
    n, dt = 120, 0.05
    omega = np.array([0.0, 0.5, 3.0, 20.0, 60.0])
    xi = np.array([0.0, 0.02, 0.5, 1.0, 3.0])
    u0 = rng.standard_normal(5)
    v0 = rng.standard_normal(5)
    # a conditionally stable method: only the modes well inside its stability limit
    keep = omega * dt < 0.9 * registry_cases.stability_limit(name, params)
    omega, xi, u0, v0 = omega[keep], xi[keep], u0[keep], v0[keep]
    assert omega.size >= 2, f"{name}: stability limit {registry_cases.stability_limit(name, params)}"
    M = omega.size
    shared = rng.standard_normal((n, S))
    modal = rng.standard_normal((n, S, M))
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
    tg, idx = sample_times(name, dt, n)
    assert np.array_equal(times, tg)
    assert np.all(np.diff(times) > 0)  # distinct: PI3's f_{n+1} is f at the next step's start
    # exactly the distinct instants t_i + c dt (PI3: 2 n + 1, the Newmark family: n + 1)
    distinct = {i + Fraction(c) for i in range(n) for c in kern(name).SAMPLES}
    assert times.size == len(distinct)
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


@pytest.mark.parametrize("name,params", METHODS, ids=IDS)
def test_rigid_mode_integrates_a_constant_force_exactly(name, params):
    """omega = 0: u'' = F, u = F t**2/2, v = F t; every member integrates it exactly."""
    k = kern(name)
    n, dt, F = 64, 0.125, 3.0  # dyadic, so that the exact values are floats
    t, u, v = k.integrate(0.0, dt, n, np.full((n, len(k.SAMPLES)), F), **params)
    assert np.array_equal(u, F * t**2 / 2) and np.array_equal(v, F * t)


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
    for label, n_modes, _, per_mode in throughput.CASES:
        r = throughput.run_case(kernels.pi3, lib, n_modes, 500, per_mode, 1, {})
        assert r["same_bits"], label
