"""The kernels of every registered method against ``lambdify`` of the same SymPy
expressions, and the C accelerator against the numpy fallback, bit for bit.

``lambdify`` evaluates the record's expressions (``generated/derived``) naively
in floats, so it is itself only accurate to the cancellation in them: the
comparison is relative to the largest entry of the dimensionless matrix
(D A D^-1, D B / dt**2, D = diag(1, dt)), at seeded random points in a
moderate range where the naive forms neither overflow nor lose more than a few
digits.
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import registry_cases
from postint.symbolic import symbols as S

kernels = pytest.importorskip("postint_kernels")

ROOT = Path(__file__).resolve().parent.parent
METHODS = registry_cases.names()
N = 400
#: lambdify evaluates the record's expanded forms naively: products such as 4*Omega**3*beta*xi
#: and 2*Omega**3*gamma*xi cancel for Newmark's random (beta, gamma), losing up to ~2 digits
#: (seen: 1.6e-14); the others stay within a few ulp
TOL = 1e-13


@lru_cache(maxsize=None)
def naive(name, which):
    rec = json.loads((ROOT / "generated" / "derived" / f"{name}.json").read_text())
    M = sp.Matrix([[S.parse(e) for e in row] for row in rec[which]])
    return sp.lambdify((S.Omega, S.dt, S.xi, *(S.parse(p) for p in rec["params"])), M, modules="numpy")


@lru_cache(maxsize=None)
def _stable_region(name):
    """The record's stability conditions on the parameters as one numpy predicate (or None)."""
    rec = registry_cases.record(name)
    if not rec.get("stability_conditions") or not rec.get("stability_conditions_exact"):
        return None
    conds = sp.And(*(S.parse(c) for c in rec["stability_conditions"]))
    return sp.lambdify([S.parse(p) for p in rec["params"]], conds, modules="numpy")


def random_inputs(name, seed):
    rng = np.random.default_rng(seed)
    Om = 10.0 ** rng.uniform(-3, 3, N)
    dt = 10.0 ** rng.uniform(-3, 1, N)
    xi = np.where(rng.random(N) < 0.25, 0.0, rng.uniform(0, 2, N))
    params = {}
    rec = registry_cases.record(name)
    if rec["parameters"]:
        # uniform over the admissible box (default +- 1 where unbounded), kept where the
        # record's stability conditions hold (Newmark: 1/2 <= gamma <= 2 beta)
        draws = {}
        for p in rec["parameters"]:
            d = float(S.parse(p["default"]))
            lo = d - 1 if p["low"] is None else float(S.parse(p["low"]))
            hi = d + 1 if p["high"] is None else float(S.parse(p["high"]))
            draws[p["name"]] = rng.uniform(lo, hi, 20 * N)
        inside = _stable_region(name)
        keep = np.ones(20 * N, bool) if inside is None else np.asarray(inside(*draws.values()), bool)
        assert keep.sum() >= N, f"{name}: too few stable parameter draws"
        params = {k: v[keep][:N] for k, v in draws.items()}
    return Om, dt, xi, params


def dimensionless(M, dt, which):
    M = M.copy()
    if which == "A":
        M[:, 0, 1] /= dt
        M[:, 1, 0] *= dt
    else:
        M[:, 0, :] /= dt[:, None] ** 2
        M[:, 1, :] /= dt[:, None]
    return M


@pytest.mark.parametrize("which", ["A", "B"])
@pytest.mark.parametrize("name", METHODS)
def test_kernels_match_lambdify(name, which):
    kern = getattr(kernels, name)
    Om, dt, xi, params = random_inputs(name, 7 + METHODS.index(name))
    got = (kern.amplification if which == "A" else kern.load_matrix)(Om, dt, xi=xi, **params)
    f = naive(name, which)
    values = {**registry_cases.defaults(name), **params}
    pvals = [values[p] for p in registry_cases.record(name)["params"]]
    want = np.moveaxis(np.array(f(Om, dt, xi, *pvals), dtype=float), -1, 0)
    want = np.broadcast_to(want, got.shape) if want.shape != got.shape else want
    g, w = dimensionless(got, dt, which), dimensionless(want, dt, which)
    scale = np.abs(w).reshape(N, -1).max(axis=1)
    err = np.abs(g - w).reshape(N, -1).max(axis=1) / scale
    assert err.max() < TOL, f"{name} {which}: worst relative error {err.max():.2e} at Omega = {Om[err.argmax()]!r}"


@pytest.mark.parametrize("name", METHODS)
def test_shapes_and_broadcasting(name):
    kern = getattr(kernels, name)
    S_ = len(kern.SAMPLES)
    assert kern.amplification(0.3, 0.1).shape == (2, 2)
    assert kern.load_matrix(0.3, 0.1).shape == (2, S_)
    Om = np.linspace(0.0, 3.0, 12).reshape(3, 4)
    assert kern.amplification(Om, 0.1).shape == (3, 4, 2, 2)
    assert kern.load_matrix(Om, 0.1, xi=np.array([0.0, 0.1, 0.2, 0.3])).shape == (3, 4, 2, S_)
    # element k of a batch is the scalar call at element k
    A = kern.amplification(Om, 0.1, xi=0.2)
    assert np.array_equal(A[1, 2], kern.amplification(Om[1, 2], 0.1, xi=0.2))
    assert kern.amplification(np.zeros((0,)), 0.1).shape == (0, 2, 2)


@pytest.mark.parametrize("name", METHODS)
def test_samples_are_the_records(name):
    want = tuple(float(S.parse(c)) for c in registry_cases.record(name)["samples"])
    assert getattr(kernels, name).SAMPLES == want


def test_samples():
    assert kernels.pi3.SAMPLES == (0.0, 0.5, 1.0)  # eq. (24)
    for name in ("trapezoidal", "linear_acceleration", "newmark"):
        assert getattr(kernels, name).SAMPLES == (0.0, 1.0)  # eq. (14)


def test_newmark_defaults_are_the_trapezoidal_rule():
    Om = 10.0 ** np.linspace(-5, 5, 41)
    for xi in (0.0, 0.3):
        a = kernels.newmark.amplification(Om, 0.2, xi=xi)
        b = kernels.trapezoidal.amplification(Om, 0.2, xi=xi)
        # two derivations of the same rational function, each rounded once: 1 ulp apart at most
        assert np.all(np.abs(a - b) <= np.spacing(np.abs(b)))
        a = kernels.newmark.load_matrix(Om, 0.2, xi=xi)
        b = kernels.trapezoidal.load_matrix(Om, 0.2, xi=xi)
        assert np.all(np.abs(a - b) <= np.spacing(np.abs(b)))


@pytest.mark.parametrize("name", METHODS)
def test_c_and_numpy_fallback_agree_bitwise(name, monkeypatch):
    kern = getattr(kernels, name)
    from postint_kernels import _native

    if _native.library(name) is None:
        pytest.skip("no C accelerator here")
    Om, dt, xi, params = random_inputs(name, 99)
    Om = np.concatenate([Om, [0.0, 1.0, np.nextafter(1.0, 2.0), 1e-100, 1e100, 1e-300]])
    dt = np.concatenate([dt, [1e-6, 1.0, 1.0, 1e3, 1e-6, 1.0]])
    xi = np.concatenate([xi, [0.0, 0.05, 1.0, 5.0, 0.0, 0.0]])
    params = {k: np.concatenate([v, np.full(6, registry_cases.defaults(name)[k])]) for k, v in params.items()}
    c = [kern.amplification(Om, dt, xi=xi, **params), kern.load_matrix(Om, dt, xi=xi, **params)]
    monkeypatch.setenv("POSTINT_KERNELS_BACKEND", "numpy")
    assert _native.library(name) is None
    py = [kern.amplification(Om, dt, xi=xi, **params), kern.load_matrix(Om, dt, xi=xi, **params)]
    for a, b in zip(c, py):
        assert np.array_equal(a, b)
        assert np.array_equal(np.signbit(a), np.signbit(b))
