"""amplification and load_matrix against 60-digit mpmath over the whole range.

The reference is the exact entry of the derived record (``generated/derived``)
evaluated in mpmath at the same float inputs (a float converts to mpf exactly),
for Omega from 1e-100 to 1e100, dt from 1e-6 to 1e3, xi in {0, 0.05, 1, 5}, for
every registered method at its defaults and at the parameter points of
``registry_cases.cases`` (and Newmark at the cancellation case (0.3025, 0.6)).

The required measure: within 16 ulp; for 1e-2 < Omega < 1e2 (where entries
cross zero) of the largest entry of the dimensionless D A D^-1 and D B / dt**2,
D = diag(1, dt); entry by entry elsewhere. The kernels evaluate in double-word
arithmetic and round once, so they are also checked entry by entry, everywhere,
against a bound of one ulp.
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp

import registry_cases
from postint.symbolic import symbols as S

kernels = pytest.importorskip("postint_kernels")

ROOT = Path(__file__).resolve().parent.parent
XIS = (0.0, 0.05, 1.0, 5.0)
CASES = registry_cases.cases()
N_OMEGA = 90  # log-spaced over 200 decades, plus the branch points; times 4 xi
ULP_REQUIRED = 16  # the accuracy the kernels promise for the dimensionless entries
ULP_ENTRY = 1  # double-word evaluation, one final rounding: at most one ulp per entry


@lru_cache(maxsize=None)
def record(name):
    return json.loads((ROOT / "generated" / "derived" / f"{name}.json").read_text())


@lru_cache(maxsize=None)
def mp_functions(name, which):
    """The record's entries as mpmath functions of (Omega, dt, xi, *the method's parameters)."""
    rows = record(name)[which]
    args = (S.Omega, S.dt, S.xi, *(S.parse(p) for p in record(name)["params"]))
    return [[sp.lambdify(args, S.parse(e), modules="mpmath") for e in row] for row in rows]


def points(seed):
    rng = np.random.default_rng(seed)
    Om = np.concatenate([10.0 ** rng.uniform(-100, 100, N_OMEGA), [0.0, 1e-2, 1.0, np.nextafter(1.0, 2.0), 1e2, 1e-100, 1e100]])
    dt = 10.0 ** rng.uniform(-6, 3, Om.size)
    return Om, dt


def reference(name, which, Om, dt, xi, params):
    fns = mp_functions(name, which)
    values = {**registry_cases.defaults(name), **params}
    pvals = [values[p] for p in record(name)["params"]]
    out = np.empty((Om.size, len(fns), len(fns[0])), dtype=object)
    with mpmath.workdps(60):
        for k, (o, h) in enumerate(zip(Om, dt)):
            a = [mpmath.mpf(float(v)) for v in (o, h, xi, *pvals)]
            for i, row in enumerate(fns):
                for j, f in enumerate(row):
                    out[k, i, j] = f(*a)
    return out


def scaled(M, dt, which):
    """D A D^-1 (A) or D B / dt**2 (B), D = diag(1, dt), entries as mpf or float."""
    out = M.copy()
    if which == "A":
        out[:, 0, 1] = M[:, 0, 1] / dt
        out[:, 1, 0] = M[:, 1, 0] * dt
    else:
        out[:, 0, :] = M[:, 0, :] / (dt**2)[:, None]
        out[:, 1, :] = M[:, 1, :] / dt[:, None]
    return out


to_mp = np.vectorize(mpmath.mpf, otypes=[object])


def ulp(x):
    return np.spacing(np.abs(np.asarray(x, dtype=float)))


@pytest.mark.parametrize("which", ["A", "B"])
@pytest.mark.parametrize("name,params", CASES, ids=registry_cases.case_ids(CASES))
def test_against_mpmath(name, params, which):
    kern = getattr(kernels, name)
    fn = kern.amplification if which == "A" else kern.load_matrix
    for seed, xi in enumerate(XIS):
        Om, dt = points(1000 + seed)
        got = fn(Om, dt, xi=xi, **params)
        assert np.all(np.isfinite(got))
        ref = reference(name, which, Om, dt, xi, params)
        with mpmath.workdps(60):
            err = np.abs(to_mp(got) - ref).astype(float)  # exact difference, rounded once
        reff = ref.astype(float)
        # entry by entry, everywhere: one ulp
        bad = err > ULP_ENTRY * ulp(reff)
        assert not bad.any(), _report(name, which, params, xi, Om, dt, got, reff, err, bad)
        # the required measure
        mid = (Om > 1e-2) & (Om < 1e2)
        with mpmath.workdps(60):
            ref_s = scaled(ref[mid], to_mp(dt[mid]), which).astype(float)
            dtm = to_mp(dt[mid])
            err_s = np.abs(scaled(to_mp(got[mid]), dtm, which) - scaled(ref[mid], dtm, which)).astype(float)
        scale = np.abs(ref_s).reshape(ref_s.shape[0], -1).max(axis=1)
        assert np.all(err_s <= ULP_REQUIRED * np.spacing(scale)[:, None, None])
        assert np.all(err[~mid] <= ULP_REQUIRED * ulp(reff[~mid]))


def _report(name, which, params, xi, Om, dt, got, ref, err, bad):
    k, i, j = np.argwhere(bad)[0]
    return (
        f"{name} {params} xi={xi} {which}[{i},{j}] at Omega={Om[k]!r}, dt={dt[k]!r}: got {got[k, i, j]!r}, "
        f"60-digit {ref[k, i, j]!r}, error {err[k, i, j] / ulp(ref[k, i, j]):.2f} ulp"
    )


def test_newmark_cancellation_case():
    """(beta, gamma) = (0.3025, 0.6): 2 beta - gamma = 0.005 multiplies Omega**2; at large
    Omega A[1,0] ~ -(2 beta - gamma) Omega**2 / (2 beta dt) is that small difference times a
    huge power, where the naive form loses every digit. Also A[0,0] at xi = 0.05 crosses zero
    near Omega = 790, outside the window of the dimensionless measure."""
    params = {"beta": 0.3025, "gamma": 0.6}
    Om = np.array([1e3, 1e10, 1e77, 1e100, 789.0, 790.0, 791.0])
    dt = np.full(Om.size, 0.5)
    for xi in (0.0, 0.05):
        got = kernels.newmark.amplification(Om, dt, xi=xi, **params)
        ref = reference("newmark", "A", Om, dt, xi, params)
        with mpmath.workdps(60):
            err = np.abs(to_mp(got) - ref).astype(float)
        assert np.all(err <= ULP_ENTRY * ulp(ref.astype(float)))
