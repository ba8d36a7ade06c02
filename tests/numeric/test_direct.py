"""postint.mdof.solve_direct: direct integration of M u'' + C u' + K u = p(t) with any damping.

Cross-checks: equal to solve_modal for proportional damping (round-off); on
small models with non-proportional damping the observed order against the
matrix exponential of the first-order system is the method's order; PI3 by
its complex first-order factor equals PI3 by the coupled 2N system; record,
loads and progress behave as documented; bad input gets a clear error.
"""

from __future__ import annotations

import importlib
import math
import types

import numpy as np
import pytest
import registry_cases
import scipy.linalg
import scipy.sparse

from postint import mdof
from postint.numeric import direct, models
from postint.numeric.direct import DirectSolver

#: solve_direct against solve_modal: both are backward stable; the modal transform rounds at
#: about n eps cond(phi) and the factorisation at about eps cond(E), both well under 1e3 eps
#: here (cond <= 1e2), so 1e-12 is round-off with margin; a wrong coefficient gives >= 1e-4
MODAL_RTOL = 1e-12
#: two exact rearrangements of the same step (first-order factors, coupled 2N LU): round-off
SAME_STEP_RTOL = 1e-12


def chain(n: int, seed: int = 0, dampers=(1, 2), rayleigh=None):
    """A shear-building chain: storey stiffnesses k_i, masses m_i, dashpots on some storeys
    (non-proportional) or Rayleigh damping (proportional)."""
    rng = np.random.default_rng(seed)
    k = rng.uniform(800.0, 1200.0, n)
    m = rng.uniform(1.0, 2.0, n)
    M, K = models.chain(k, m)
    if rayleigh is not None:
        C = rayleigh[0] * M + rayleigh[1] * K
    else:
        C = np.zeros((n, n))
        for s in dampers:  # a dashpot between floor s-1 and s (floor -1 is the ground)
            c = 8.0
            C[s, s] += c
            if s > 0:
                C[s - 1, s - 1] += c
                C[s, s - 1] -= c
                C[s - 1, s] -= c
    return M, C, K


def harmonic(n: int, nu: float = 4.0):
    g = np.linspace(0.2, 1.0, n)
    return g, nu, (lambda t: np.multiply.outer(np.sin(nu * np.asarray(t)), g))


def kernel_with_matrix_form(name: str):
    """The kernel module if it carries MATRIX_FORM, else one built from the derivation."""
    try:
        mod = importlib.import_module(f"postint_kernels.{name}")
        if hasattr(mod, "MATRIX_FORM"):
            return mod
    except ImportError:
        pass
    from derivations.registry import METHODS
    from postint.symbolic import matrix_form as mfm
    from postint.symbolic.methods import derive

    d = derive(METHODS[name])
    return types.SimpleNamespace(MATRIX_FORM=mfm.record_entry(d), __name__=name)


def has_kernel(name: str) -> bool:
    try:
        return hasattr(importlib.import_module(f"postint_kernels.{name}"), "MATRIX_FORM")
    except ImportError:
        return False


KERNELS = [m for m in registry_cases.names() if has_kernel(m)]
CASES = [(m, p) for m, p in registry_cases.cases() if m in KERNELS]


def _rel(a, b) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


@pytest.mark.parametrize("method, params", CASES, ids=registry_cases.case_ids(CASES))
@pytest.mark.parametrize("sparse", [False, True], ids=["dense", "sparse"])
def test_equal_to_solve_modal_for_proportional_damping(method, params, sparse):
    n = 6
    M, C, K = chain(n, rayleigh=(0.2, 0.002))
    _, _, f = harmonic(n)
    wmax = math.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)[-1])
    dt = 0.5 / wmax  # inside every method's stability limit
    args = (scipy.sparse.csr_matrix(M), scipy.sparse.csr_matrix(K)) if sparse else (M, K)
    Cs = scipy.sparse.csr_matrix(C) if sparse else C
    u0, v0 = np.linspace(0, 0.01, n), np.linspace(0.02, 0, n)
    _, U, V = mdof.solve_direct(*args, C=Cs, load=f, dt=dt, n_steps=400, method=method, u0=u0, v0=v0, **params)
    _, Um, Vm = mdof.solve_modal(M, K, C=C, load=f, dt=dt, n_steps=400, method=method, u0=u0, v0=v0, **params)
    assert _rel(U, Um) <= MODAL_RTOL and _rel(V, Vm) <= MODAL_RTOL


def exact_response(M, C, K, g, nu, u0, v0, times):
    """The exact u(t), v(t) under p(t) = g sin(nu t): the matrix exponential of the first-order
    system augmented with the oscillator (s, c)' = (nu c, -nu s)."""
    n = M.shape[0]
    Mi = np.linalg.inv(M)
    A = np.zeros((2 * n + 2, 2 * n + 2))
    A[:n, n:2 * n] = np.eye(n)
    A[n:2 * n, :n] = -Mi @ K
    A[n:2 * n, n:2 * n] = -Mi @ C
    A[n:2 * n, 2 * n] = Mi @ g
    A[2 * n, 2 * n + 1] = nu
    A[2 * n + 1, 2 * n] = -nu
    x0 = np.r_[u0, v0, 0.0, 1.0]
    X = np.array([scipy.linalg.expm(t * A) @ x0 for t in times])
    return X[:, :n], X[:, n:2 * n]


ORDER_METHODS = [m for m in ("trapezoidal", "linear_acceleration", "newmark", "pi3", "central_difference",
                             "generalized_alpha", "hht", "wbz", "bathe") if m in registry_cases.names()]


@pytest.mark.parametrize("method", ORDER_METHODS)
def test_observed_order_against_the_matrix_exponential(method):
    """Non-proportional damping (dashpots on two storeys): the error at t = 1 s falls with dt
    at the method's order (the record's, at the parameters used)."""
    n = 5
    M, C, K = chain(n)
    g, nu, f = harmonic(n)
    u0, v0 = np.linspace(0.01, 0.0, n), np.zeros(n)
    T = 1.0
    params = {"generalized_alpha": {"rho_inf": 0.8}, "hht": {"alpha": -0.1}, "wbz": {"alpha": -0.1}}.get(method, {})
    mod = kernel_with_matrix_form(method)
    order = registry_cases.order(method, params)
    Ue, _ = exact_response(M, C, K, g, nu, u0, v0, [T])
    errors = []
    steps = (160, 320, 640)
    for ns in steps:
        _, U, _ = mdof.solve_direct(M, K, C=C, load=f, dt=T / ns, n_steps=ns, method=mod, u0=u0, v0=v0, **params)
        errors.append(np.max(np.abs(U[-1] - Ue[0])) / np.max(np.abs(Ue)))
    slopes = [math.log2(errors[i] / errors[i + 1]) for i in range(len(steps) - 1)]
    # 0.15: the next term of the error's expansion at these steps (slopes within 0.1 seen)
    assert all(abs(s - order) < 0.15 for s in slopes), (method, order, slopes, errors)


def test_pi3_first_order_factors_equal_the_coupled_2n_system():
    n = 7
    M, C, K = chain(n, dampers=(0, 3, 5))
    _, _, f = harmonic(n)
    for sparse in (False, True):
        m, k, c = (scipy.sparse.csr_matrix(X) if sparse else X for X in (M, K, C))
        a = DirectSolver(m, k, C=c, dt=0.01, method="pi3")
        b = DirectSolver(m, k, C=c, dt=0.01, method="pi3", coupled=True)
        assert [blk["kind"] for blk in a.blocks] == ["first_order"] and [blk["kind"] for blk in b.blocks] == ["coupled"]
        _, Ua, Va = a.run(300, load=f, u0=0.01)
        _, Ub, Vb = b.run(300, load=f, u0=0.01)
        assert _rel(Ua, Ub) <= SAME_STEP_RTOL and _rel(Va, Vb) <= SAME_STEP_RTOL


def test_generalized_alpha_at_rho_inf_one_is_the_trapezoidal_rule():
    """alpha_m = alpha_f = 1/2, beta = 1/4, gamma = 1/2 in (u, v, a), starting from equilibrium,
    is the trapezoidal rule in (u, v): from a state off rest and a load with p(0) != 0."""
    n = 5
    M, C, K = chain(n)
    g = np.linspace(1, 2, n)
    f = lambda t: np.multiply.outer(np.cos(3 * np.asarray(t)), g)  # noqa: E731
    ga = kernel_with_matrix_form("generalized_alpha")
    kw = dict(C=C, load=f, dt=0.01, n_steps=200, u0=0.01, v0=-0.02)
    _, U, V = mdof.solve_direct(M, K, method=ga, rho_inf=1.0, **kw)
    _, Ut, Vt = mdof.solve_direct(M, K, method="trapezoidal", **kw)
    assert _rel(U, Ut) <= SAME_STEP_RTOL and _rel(V, Vt) <= SAME_STEP_RTOL


def test_record_indices_and_projection():
    n = 6
    M, C, K = chain(n)
    _, _, f = harmonic(n)
    kw = dict(C=C, load=f, dt=0.01, n_steps=50, u0=0.01)
    _, U, V = mdof.solve_direct(M, K, **kw)
    _, Ui, Vi = mdof.solve_direct(M, K, record=[5, 0], **kw)
    assert np.array_equal(Ui, U[:, [5, 0]]) and np.array_equal(Vi, V[:, [5, 0]])
    P = np.zeros((2, n))
    P[0, 5], P[1] = 1.0, 1.0 / n
    _, Up, _ = mdof.solve_direct(M, K, record=scipy.sparse.csr_matrix(P), **kw)
    assert np.allclose(Up[:, 0], U[:, 5], rtol=0, atol=1e-15) and np.allclose(Up[:, 1], U.mean(axis=1), rtol=1e-14)


def test_load_samples_equal_the_callable_and_each_time_is_evaluated_once():
    n = 4
    M, C, K = chain(n)
    _, _, f = harmonic(n)
    calls = []

    def counted(t):
        calls.append(np.asarray(t).copy())
        return f(t)

    ns, dt = 40, 0.02
    _, U, _ = mdof.solve_direct(M, K, C=C, load=counted, dt=dt, n_steps=ns)
    times = np.concatenate(calls)
    assert times.size == np.unique(times).size == 2 * ns + 1  # PI3: t_n, t_n + dt/2; t_n + dt shared
    samples = np.asarray(importlib.import_module("postint_kernels.pi3").SAMPLES)
    P = f((np.arange(ns)[:, None] + samples[None, :]) * dt)
    _, Us, _ = mdof.solve_direct(M, K, C=C, load=P, dt=dt, n_steps=ns)
    assert np.array_equal(U, Us)


def test_the_callable_load_is_evaluated_in_chunks(monkeypatch):
    n = 3
    M, C, K = chain(n)
    _, _, f = harmonic(n)
    monkeypatch.setattr(direct.loads, "LOAD_CHUNK_VALUES", 3 * n * 10)  # ten steps per call
    calls = []
    _, U, _ = mdof.solve_direct(M, K, C=C, load=lambda t: calls.append(len(t)) or f(t), dt=0.01, n_steps=95)
    assert len(calls) == 10 and max(calls) <= 21
    monkeypatch.undo()
    _, U1, _ = mdof.solve_direct(M, K, C=C, load=f, dt=0.01, n_steps=95)
    assert np.array_equal(U, U1)


def test_progress(monkeypatch, capsys):
    n = 3
    M, C, K = chain(n)
    seen = []
    mdof.solve_direct(M, K, C=C, dt=0.01, n_steps=64, u0=0.01, progress=lambda i, total: seen.append((i, total)))
    assert seen[-1] == (64, 64)
    monkeypatch.setattr(direct.loads, "PROGRESS_SECONDS", 0.0)
    mdof.solve_direct(M, K, C=C, dt=0.01, n_steps=64, u0=0.01)
    err = capsys.readouterr().err
    assert "solve_direct (pi3): step" in err and "64 steps in" in err
    mdof.solve_direct(M, K, C=C, dt=0.01, n_steps=64, u0=0.01, progress=False)
    assert capsys.readouterr().err == ""


def test_full_record_that_does_not_fit_is_refused_before_running(monkeypatch):
    n = 3
    M, C, K = chain(n)
    monkeypatch.setattr(direct.loads, "FULL_RECORD_BYTES", 1000)
    with pytest.raises(ValueError, match="record="):
        mdof.solve_direct(M, K, C=C, dt=0.01, n_steps=100)
    _, U, _ = mdof.solve_direct(M, K, C=C, dt=0.01, n_steps=100, record=[0], u0=0.01)
    assert U.shape == (101, 1)


def test_lumped_and_consistent_mass_give_the_same_path():
    """A diagonal M is applied and solved elementwise; the same M as a general sparse matrix
    (factored) gives the same result."""
    n = 6
    M, C, K = chain(n)
    _, _, f = harmonic(n)
    Ms = scipy.sparse.csr_matrix(M + 1e-300 * np.ones((n, n)))  # not diagonal in pattern
    for method in ("pi3", "trapezoidal", "linear_acceleration"):
        _, U, _ = mdof.solve_direct(scipy.sparse.csr_matrix(M), scipy.sparse.csr_matrix(K), C=C, load=f, dt=0.01,
                                    n_steps=100, method=method)
        _, Uc, _ = mdof.solve_direct(Ms, scipy.sparse.csr_matrix(K), C=C, load=f, dt=0.01, n_steps=100, method=method)
        assert _rel(Uc, U) <= SAME_STEP_RTOL, method


# ---------------------------------------------------------------- bad input


def _ok():
    M, C, K = chain(4)
    return M, C, K


@pytest.mark.parametrize("sparse", [False, True], ids=["dense", "sparse"])
def test_mass_not_symmetric_or_not_definite(sparse):
    M, C, K = _ok()
    wrap = scipy.sparse.csr_matrix if sparse else np.asarray
    bad = M.copy()
    bad[0, 1] = 0.5
    with pytest.raises(ValueError, match="M must be symmetric"):
        mdof.solve_direct(wrap(bad), K, C=C, dt=0.01, n_steps=1)
    indefinite = M.copy()
    indefinite[0, 1] = indefinite[1, 0] = 3.0  # |m01| > sqrt(m00 m11)
    with pytest.raises(ValueError, match="M must be positive definite"):
        mdof.solve_direct(wrap(indefinite), K, C=C, dt=0.01, n_steps=1)
    with pytest.raises(ValueError, match="M must be positive definite"):
        mdof.solve_direct(wrap(-M), K, C=C, dt=0.01, n_steps=1)


@pytest.mark.parametrize("name", ["M", "C", "K"])
@pytest.mark.parametrize("sparse", [False, True], ids=["dense", "sparse"])
def test_nan_and_shape_name_the_matrix(name, sparse):
    M, C, K = _ok()
    mats = {"M": M, "C": C, "K": K}
    bad = mats[name].copy()
    bad[1, 1] = np.nan
    wrap = scipy.sparse.csr_matrix if sparse else np.asarray
    args = {k: wrap(v) for k, v in {**mats, name: bad}.items()}
    with pytest.raises(ValueError, match=f"{name} has non-finite"):
        mdof.solve_direct(args["M"], args["K"], C=args["C"], dt=0.01, n_steps=1)
    if name != "M":
        args = {k: wrap(v) for k, v in {**mats, name: np.eye(3)}.items()}
        with pytest.raises(ValueError, match=f"{name} has shape"):
            mdof.solve_direct(args["M"], args["K"], C=args["C"], dt=0.01, n_steps=1)
    with pytest.raises(ValueError, match=f"{name} must be a non-empty square"):
        args = {k: wrap(v) for k, v in {**mats, name: np.ones((4, 3))}.items()}
        mdof.solve_direct(args["M"], args["K"], C=args["C"], dt=0.01, n_steps=1)


@pytest.mark.parametrize("sparse", [False, True], ids=["dense", "sparse"])
def test_singular_effective_matrix(sparse):
    """K = -4 M / dt**2 makes the trapezoidal rule's M + dt C/2 + dt**2 K/4 exactly zero."""
    M, _, _ = _ok()
    dt = 0.01
    K = -4 * M / dt**2
    wrap = scipy.sparse.csr_matrix if sparse else np.asarray
    with pytest.raises(ValueError, match=r"effective matrix .* is singular"):
        mdof.solve_direct(wrap(M), wrap(K), dt=dt, n_steps=1, method="trapezoidal")


@pytest.mark.skipif(not has_kernel("central_difference"), reason="no central_difference kernel")
def test_unstable_explicit_step_is_refused():
    M, C, K = _ok()
    wmax = math.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)[-1])
    with pytest.raises(ValueError, match=r"unstable step: .*conditionally stable, for Omega = dt \* omega <= 2\b.*mode 4 of 4"):
        mdof.solve_direct(M, K, C=C, dt=2.01 / wmax, n_steps=10, method="central_difference")
    _, U, _ = mdof.solve_direct(M, K, C=C, dt=1.99 / wmax, n_steps=10, method="central_difference", u0=0.01)
    assert np.all(np.isfinite(U))


@pytest.mark.skipif(not has_kernel("quintic_lobatto4"), reason="no quintic_lobatto4 kernel")
def test_implicit_conditionally_stable_step_is_not_called_explicit():
    """quintic_lobatto4 is implicit and conditionally stable: the refusal names the limit in Omega,
    the mode and its Omega, not an 'explicit step'."""
    M, C, K = _ok()
    wmax = math.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)[-1])
    with pytest.raises(ValueError, match=r"unstable step: method 'quintic_lobatto4' is only conditionally stable") as err:
        mdof.solve_direct(M, K, C=C, dt=4.0 / wmax, n_steps=10, method="quintic_lobatto4")
    assert "explicit" not in str(err.value)
    assert f"omega = {wmax:.6g} rad/s, has Omega = {4.0:.6g}" in str(err.value)


def test_overflow_is_an_error_not_a_partial_result():
    """An indefinite K (no stability limit applies) grows without bound: said at once (a warning
    naming the growth rate), then an error, no result."""
    M, C, K = _ok()
    lam = scipy.linalg.eigh(-K, M, eigvals_only=True)[0]
    growth = rf"negative eigenvalue .* {lam:.6g}\): that mode grows as exp\({math.sqrt(-lam):.6g} t\)"
    with pytest.warns(RuntimeWarning, match=growth), pytest.raises(ValueError, match="overflowed"):
        mdof.solve_direct(M, -K, C=C, dt=0.5, n_steps=100_000, u0=1.0, record=[0], method="trapezoidal")


@pytest.mark.parametrize("sparse", [False, True], ids=["dense", "sparse"])
def test_indefinite_and_non_symmetric_stiffness_are_said(sparse):
    """A non-symmetric K is used as given, with a warning saying so; an indefinite K is named by
    its negative eigenvalue (exactly for a small model, by the inertia of K above 200 DOF: 240
    sparse DOF here). A definite symmetric K warns of nothing."""
    import warnings

    M, C, K = _ok()
    wrap = scipy.sparse.csr_matrix if sparse else np.asarray
    Kn = K.copy()
    Kn[0, 1] += 0.5
    with pytest.warns(RuntimeWarning, match=r"K is not symmetric \(largest \|K - K.T\| = 0.5"):
        mdof.solve_direct(wrap(M), wrap(Kn), dt=0.01, n_steps=2, method="trapezoidal")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mdof.solve_direct(wrap(M), wrap(K), dt=0.01, n_steps=2, method="trapezoidal")
    Ki = K.copy()
    Ki[0, 0] -= 2 * scipy.linalg.eigh(K, M, eigvals_only=True)[-1] * M[0, 0]
    with pytest.warns(RuntimeWarning, match="K has a negative eigenvalue"):
        mdof.solve_direct(wrap(M), wrap(Ki), dt=0.01, n_steps=2, method="trapezoidal")
    if sparse:
        big = scipy.sparse.block_diag([scipy.sparse.csr_matrix(Ki)] * 60, format="csr")
        bigM = scipy.sparse.block_diag([scipy.sparse.csr_matrix(M)] * 60, format="csr")
        with pytest.warns(RuntimeWarning, match="K has a negative eigenvalue"):
            mdof.solve_direct(bigM, big, dt=0.01, n_steps=1, method="trapezoidal")


def test_non_finite_load_names_the_time():
    M, C, K = _ok()

    def load(t):
        f = np.zeros(t.shape + (4,))
        f[t > 0.0299, 2] = np.nan
        return f

    with pytest.raises(ValueError, match=r"non-finite value \(nan\) at t = 0.03\d*, DOF 2"):
        mdof.solve_direct(M, K, C=C, dt=0.01, n_steps=10, load=load, method="pi3")


@pytest.mark.parametrize("kwargs, error, match", [
    ({"dt": 0.0}, ValueError, "dt must be finite and > 0"),
    ({"n_steps": -1}, ValueError, "n_steps must be >= 0"),
    ({"method": "nope"}, ValueError, "method 'nope'"),
    ({"method": 3}, TypeError, "method must be"),
    ({"u0": np.zeros(3)}, ValueError, "u0 must have shape"),
    ({"v0": [np.nan] * 4}, ValueError, "v0 has non-finite"),
    ({"load": np.zeros((5, 2, 4))}, ValueError, "load samples must have shape"),
    ({"load": lambda t: np.zeros(3)}, ValueError, r"load\(t\) must return shape"),
    ({"record": [7]}, ValueError, "record: DOF indices"),
    ({"record": np.zeros((2, 3))}, ValueError, "record as a projection matrix"),
    ({"beta": 0.3}, TypeError, "unexpected keyword argument.*'beta'"),
    ({"method": "newmark", "beta": -0.1}, ValueError, r"'newmark': beta must be >= 0, got -0.1$"),
    ({"method": "generalized_alpha", "rho_inf": 1.5}, ValueError, r"rho_inf must be in \[0, 1\], got 1.5$"),
    ({"method": "newmark", "gamma": 0.0}, ValueError, "divides by gamma = 0"),
    ({"progress": "yes"}, TypeError, "progress must be"),
])
def test_bad_arguments_are_named(kwargs, error, match):
    M, C, K = _ok()
    base = dict(C=C, dt=0.01, n_steps=5)
    with pytest.raises(error, match=match):
        mdof.solve_direct(M, K, **{**base, **kwargs})


def _pade_methods():
    from derivations.registry import METHODS
    from postint.symbolic.methods.pade import PadeMethod

    return sorted((n, d) for n, d in METHODS.items() if isinstance(d, PadeMethod) and has_kernel(n))


PADE = [(n, d.m, {p.symbol.name: v for p in d.params for v in (p.default,)}) for n, d in _pade_methods()]
PADE_PARAMS = [(n, params) for n, _, params in PADE]


def _exact_pade_run(name, M, K, C, dt, steps, g, nu, u0, params) -> tuple:
    """(U, V) of the record's rational step in 40 digits, ``Q(Z) y_{n+1} = P(Z) y_n + sum_j Z**j dt
    e_v sum_i load[j][i] f_i`` with ``Z = dt F``, the load ``sin(nu t) g`` at the record's samples
    and ``u(0) = u0`` in every DOF, ``v(0) = 0``."""
    import mpmath as mp
    import sympy as sp

    from postint.numeric import method_facts

    rec = method_facts.record(name)
    rs = rec["rational_step"]
    at = {sp.Symbol(k): sp.Rational(str(v)) for k, v in params.items()}
    n = M.shape[0]
    with mp.workdps(40):
        def val(e):
            return mp.mpf(str(sp.N(sp.sympify(e).subs(at), 45)))

        c = [val(e) for e in rec["samples"]]
        Mi = mp.inverse(mp.matrix(M.tolist()))
        Z = mp.zeros(2 * n, 2 * n)
        KK, CC = -(Mi * mp.matrix(K.tolist())) * dt, -(Mi * mp.matrix(C.tolist())) * dt
        for i in range(n):
            Z[i, n + i] = dt
            for j in range(n):
                Z[n + i, j], Z[n + i, n + j] = KK[i, j], CC[i, j]

        def poly(cs):
            out = mp.zeros(2 * n, 2 * n)
            for a in reversed(cs):
                out = out * Z + val(a) * mp.eye(2 * n)
            return out

        Qi = mp.inverse(poly(rs["q"]))
        R = Qi * poly(rs["p"])
        e = mp.matrix([0] * n + list(Mi * mp.matrix(g.tolist())))
        w, Zj = [], mp.eye(2 * n)
        for _ in rs["load"]:
            w.append(Qi * (Zj * e) * dt)
            Zj = Zj * Z
        L = [[val(a) for a in row] for row in rs["load"]]
        y = mp.matrix([mp.mpf(u0)] * n + [0] * n)
        U, V = [], []
        for k in range(steps + 1):
            U.append([float(y[i]) for i in range(n)])
            V.append([float(y[n + i]) for i in range(n)])
            s = [mp.sin(nu * (k + ci) * dt) for ci in c]
            y = R * y
            for wj, row in zip(w, L):
                y = y + wj * mp.fsum(r * si for r, si in zip(row, s))
    return np.array(U), np.array(V)


@pytest.mark.parametrize("name, m, params", PADE, ids=[n for n, _, _ in PADE])
def test_pade_stages_equal_the_records_matrix_form(name, m, params):
    """A Pade step by its stages (one complex solve per pair of roots of Q, one real solve per
    real root), the plan solve_direct runs, carries the record's exact step (40 digits) over 300
    damped, loaded steps to round-off, dense and sparse; the matrix form's plan (M solves and the
    coupled system; PI3's first-order block for [2/2]) is the same step: one step from a generic
    state equal to the stages' to round-off."""
    n = 7
    M, C, K = chain(n, dampers=(0, 3, 5))
    g, nu, f = harmonic(n)
    rng = np.random.default_rng(3)
    u1, v1 = rng.standard_normal(n), rng.standard_normal(n)
    for rho in ([0.0, 0.6, 1.0] if params else [None]):
        kw = {} if rho is None else {"rho_inf": rho}
        Ue, Ve = _exact_pade_run(name, M, K, C, 0.01, 300, g, nu, 0.01, kw)
        for sparse in (False, True):
            mm, kk, cc = (scipy.sparse.csr_matrix(X) if sparse else X for X in (M, K, C))
            a = DirectSolver(mm, kk, C=cc, dt=0.01, method=name, **kw)
            (blk,) = a.blocks
            assert blk["kind"] == "rational"
            assert sum(s["quadratic"] for s in blk["stages"]) == m // 2 and len(blk["stages"]) == m // 2 + m % 2
            other = (DirectSolver(mm, kk, C=cc, dt=0.01, method="pi3") if name == "pade_22"
                     else DirectSolver(mm, kk, C=cc, dt=0.01, method=name, coupled=True, **kw))
            assert all(b["kind"] != "rational" for b in other.blocks)
            _, Ua, Va = a.run(300, load=f, u0=0.01)
            assert _rel(Ua, Ue) <= SAME_STEP_RTOL and _rel(Va, Ve) <= SAME_STEP_RTOL, (name, kw, sparse)
            # the matrix form's plan: the same step (over 300 steps its round-off, which grows with
            # the M + 1 powers of dt F it carries, is not the question here)
            _, Ua1, Va1 = a.run(1, load=f, u0=u1, v0=v1)
            _, Ub1, Vb1 = other.run(1, load=f, u0=u1, v0=v1)
            assert _rel(Ua1, Ub1) <= SAME_STEP_RTOL and _rel(Va1, Vb1) <= SAME_STEP_RTOL, (name, kw, sparse)
    # controls: another member's stages are another step, and so is another member's exact step
    others = [o for o, _, _ in PADE if o != name and bool(dict(PADE_PARAMS)[o]) == bool(params)]
    if others:
        o = others[0]
        c = DirectSolver(M, K, C=C, dt=0.01, method=o, **kw)
        _, Uc, _ = c.run(300, load=f, u0=0.01)
        assert _rel(Uc, Ue) > 1e3 * SAME_STEP_RTOL, o
        _, Uc1, _ = c.run(1, load=f, u0=u1, v0=v1)
        assert _rel(Uc1, Ua1) > 1e3 * SAME_STEP_RTOL, o


def test_pade_stages_stay_accurate_on_stiff_steps():
    """At Omega_max ~ 50 (a step far beyond the stiff modes' periods) the stages, each bounded
    (all-pass for [M/M]), carry the exact step R(dt F)**n y_0 (40 digits) to 1e-12 relative; the
    Horner scheme of the matrix form's plan applies P(dt F) (Omega**M) before dividing by Q."""
    import mpmath as mp

    from postint.numeric import method_facts
    from postint.numeric.expressions import evaluate

    n = 5
    M, C, K = chain(n, dampers=(1, 3))
    wmax = math.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)[-1])
    dt, steps = 50.0 / wmax, 60
    u0 = np.linspace(0.01, -0.004, n)
    for name in ("pade_33", "pade_44"):
        rs = method_facts.record(name)["rational_step"]
        with mp.workdps(40):
            Mi = mp.inverse(mp.matrix(M.tolist()))
            Z = mp.zeros(2 * n, 2 * n)
            for i in range(n):
                Z[i, n + i] = dt
            KK, CC = -(Mi * mp.matrix(K.tolist())) * dt, -(Mi * mp.matrix(C.tolist())) * dt
            for i in range(n):
                for j in range(n):
                    Z[n + i, j], Z[n + i, n + j] = KK[i, j], CC[i, j]

            def poly(c, Z=Z):
                out = mp.zeros(2 * n, 2 * n)
                for a in reversed(c):
                    out = out * Z + mp.mpf(float(evaluate(a, {}))) * mp.eye(2 * n)
                return out

            R = mp.inverse(poly(rs["q"])) * poly(rs["p"])
            y = mp.matrix([*u0, *([0] * n)])
            ref = []
            for _ in range(steps + 1):
                ref.append([float(y[i]) for i in range(n)])
                y = R * y
        _, U, _ = DirectSolver(M, K, C=C, dt=dt, method=name).run(steps, u0=u0)
        assert _rel(U, np.array(ref)) <= 1e-12, name
