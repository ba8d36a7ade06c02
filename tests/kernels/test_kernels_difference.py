"""difference_form: A and B with history states as backward differences, for every registered
method (``derivations.registry.METHODS``), against the exact record in 60-digit mpmath.

``difference_form`` is ``(T A T**-1, T B)`` with ``T`` replacing each history state ``x_k`` by
the k-th backward difference of ``x`` over ``dt**k`` (the identity for a one-step method). Its
entries are derived exactly and rounded once; its principal roots at small ``Omega`` are what
``postint.advise`` takes, so they are checked against the exact roots of A, with the companion
form's rounding (Houbolt in its own states) as the control that the check can fail.
"""

from __future__ import annotations

import importlib
import math
from functools import cache

import mpmath
import numpy as np
import pytest
import sympy as sp
from registry_cases import record

from derivations.registry import METHODS
from postint.symbolic import symbols as S

pytest.importorskip("postint_kernels")

#: (Omega, dt, xi): a moderate step, and small ones where a companion block's double root is ill conditioned
POINTS = ((0.3, 0.01, 0.05), (2e-5, 3.4e-5, 0.02), (1e-3, 1e-3, 0.0))


def transform(states, dt) -> mpmath.matrix:
    """``T`` of the difference form, exactly in mpmath: row of ``x_k`` = the k-th backward difference / dt**k."""
    n = len(states)
    T = mpmath.zeros(n, n)
    for i, q in enumerate(states):
        base, _, lag = q.partition("_")
        k = int(lag) if lag else 0
        for j in range(k + 1):
            T[i, states.index(base if j == 0 else f"{base}_{j}")] += (-1) ** j * math.comb(k, j) / mpmath.mpf(dt) ** k
    return T


@cache
def exact(name, which):
    """The record's A or B as mpmath functions of (Omega, dt, xi), parameters at their defaults."""
    rec = record(name)
    defaults = {S.parse(p["name"]): S.parse(p["default"]) for p in rec["parameters"]}
    return [[sp.lambdify((S.Omega, S.dt, S.xi), S.parse(e).subs(defaults), modules="mpmath") for e in row] for row in rec[which]]


def exact_matrix(name, which, Om, dt, xi) -> mpmath.matrix:
    return mpmath.matrix([[f(mpmath.mpf(Om), mpmath.mpf(dt), mpmath.mpf(xi)) for f in row] for row in exact(name, which)])


@pytest.mark.parametrize("name", METHODS)
@pytest.mark.parametrize("at", POINTS)
def test_difference_form_is_T_A_T_inverse_within_an_ulp(name, at):
    """Every entry of A_d and B_d within one ulp of ``T A T**-1``, ``T B`` (exact A, B of the record)."""
    mod = importlib.import_module(f"postint_kernels.{name}")
    Om, dt, xi = at
    Ad, Bd = (np.asarray(x) for x in mod.difference_form(Om, dt, xi=xi))
    with mpmath.workdps(60):
        T = transform(mod.STATES, dt)
        want_A = T * exact_matrix(name, "A", Om, dt, xi) * T**-1
        want_B = T * exact_matrix(name, "B", Om, dt, xi)
        for got, want in ((Ad, want_A), (Bd, want_B)):
            assert got.shape == (want.rows, want.cols)
            for i in range(want.rows):
                for j in range(want.cols):
                    w = want[i, j]
                    assert abs(mpmath.mpf(float(got[i, j])) - w) <= abs(w) * 2.0**-52, (name, at, i, j, got[i, j], w)
    if not any("_" in q for q in mod.STATES):  # a one-step method: T is the identity
        assert np.array_equal(Ad, mod.amplification(Om, dt, xi=xi)) and np.array_equal(Bd, mod.load_matrix(Om, dt, xi=xi))


def principal_error(A: np.ndarray, name, Om, dt, xi) -> float:
    """|x - x*| for the eigenvalue x of ``A`` (numpy) closest to the exact principal root x* of the record's A."""
    with mpmath.workdps(60):
        lam = mpmath.eig(exact_matrix(name, "A", Om, dt, xi), left=False, right=False)
        s = mpmath.mpc(-xi * Om, Om * mpmath.sqrt(1 - mpmath.mpf(xi) ** 2))
        star = min(lam, key=lambda x: abs(x - mpmath.exp(s)))
        got = np.linalg.eigvals(A)
        x = got[np.argmin(np.abs(got - complex(star)))]
        return float(abs(mpmath.mpc(x) - star))


@pytest.mark.parametrize("name", METHODS)
def test_principal_root_of_the_difference_form_is_accurate_at_small_Omega(name):
    """numpy's principal root of A_d at Omega = 2e-5 within 1e-14 of the exact one (advise's drift
    over 1e6 steps needs it; a companion block's root is off by ~1e-16/Omega and more)."""
    mod = importlib.import_module(f"postint_kernels.{name}")
    Om, dt, xi = POINTS[1]
    Ad, _ = mod.difference_form(Om, dt, xi=xi)
    assert principal_error(np.asarray(Ad), name, Om, dt, xi) <= 1e-14


def test_control_houbolt_in_its_own_states_is_off():
    """The control: Houbolt's A in STATES (u, v, a, u_1, u_2) gives its principal root at Omega = 2e-5
    no better than 1e-12 (the companion block), so the check above can fail."""
    mod = importlib.import_module("postint_kernels.houbolt")
    Om, dt, xi = POINTS[1]
    assert principal_error(np.asarray(mod.amplification(Om, dt, xi=xi)), "houbolt", Om, dt, xi) > 1e-12
