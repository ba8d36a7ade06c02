"""The Padé producer (postint.symbolic.methods.pade): its expansions, its load treatment and
pade_22 = pi3, each against an independent construction."""

from __future__ import annotations

import pytest
import sympy as sp
from derived_schemes import derived

from derivations.registry import METHODS
from postint.symbolic import symbols as S
from postint.symbolic.methods import NotDerivableError, pade

z = pade.z


def _pade_by_series(L: int, M: int) -> sp.Expr:
    """``[L/M]`` of exp from its defining conditions (P - exp Q = O(z**(L+M+1)), Q(0) = 1),
    solved as a linear system: independent of the factorial formula."""
    a = sp.symbols(f"a0:{L + 1}")
    b = sp.symbols(f"b1:{M + 1}")
    P = sum(a[i] * z**i for i in range(L + 1))
    Q = 1 + sum(b[j - 1] * z**j for j in range(1, M + 1))
    resid = sp.expand(P - sp.series(sp.exp(z), z, 0, L + M + 1).removeO() * Q)
    eqs = [resid.coeff(z, k) for k in range(L + M + 1)]
    sol = sp.solve(eqs, list(a) + list(b), dict=True)[0]
    return sp.cancel((P / Q).subs(sol))


@pytest.mark.parametrize("m", [1, 2, 3, 4, 5])
def test_expansions_are_the_pade_approximants(m):
    p, q = pade.pade_coefficients(m)
    R = sp.cancel(sum(c * z**i for i, c in enumerate(p)) / sum(c * z**i for i, c in enumerate(q)))
    assert sp.cancel(R - _pade_by_series(m, m)) == 0
    # the mixed expansion at w = 0 is [M-1/M], and at any w matches exp to order 2M - 1 only
    p0, q0 = pade.pade_coefficients(m, 0)
    R0 = sp.cancel(sum(c * z**i for i, c in enumerate(p0)) / sum(c * z**i for i, c in enumerate(q0)))
    assert sp.cancel(R0 - _pade_by_series(m - 1, m)) == 0
    w = sp.Rational(1, 3)
    pw, qw = pade.pade_coefficients(m, w)
    Rw = sum(c * z**i for i, c in enumerate(pw)) / sum(c * z**i for i, c in enumerate(qw))
    err = sp.series(Rw - sp.exp(z), z, 0, 2 * m + 1).removeO()
    assert [sp.simplify(err.coeff(z, k)) for k in range(2 * m)] == [0] * (2 * m)
    assert sp.simplify(err.coeff(z, 2 * m)) != 0
    # spectral radius at infinity: |p_M/q_M| = w
    assert sp.simplify(abs(pw[m] / qw[m]) - w) == 0


@pytest.mark.parametrize("m", [1, 2, 3, 4])
def test_load_polynomials_are_the_laurent_sums(m):
    """H_k = Q X_k(1) - P X_k(0) with X_k = -sum_j k!/(k-j)! z**-(j+1) s**(k-j): summed directly."""
    p, q = pade.pade_coefficients(m)
    P = sum(c * z**i for i, c in enumerate(p))
    Q = sum(c * z**i for i, c in enumerate(q))
    H = pade.load_polynomials(p, q)
    for k in range(m + 1):
        direct = -sum(sp.factorial(k) / sp.factorial(k - j) * z ** (-(j + 1))
                      * (Q * sp.Rational(1, 2) ** (k - j) - P * sp.Rational(-1, 2) ** (k - j)) for j in range(k + 1))
        assert sp.cancel(direct - H[k]) == 0


def test_load_polynomials_refuse_a_non_approximant():
    with pytest.raises(NotDerivableError, match="remainder"):
        pade.load_polynomials((1, 1, 0), (1, 0, 1))


def test_pade_22_is_pi3_exactly():
    a, b = derived("pade_22"), derived("pi3")
    assert a.samples == b.samples
    assert (a.A - b.A).applyfunc(sp.cancel) == sp.zeros(2, 2)
    assert (a.B - b.B).applyfunc(sp.cancel) == sp.zeros(2, 3)


def _polynomial_particular(coeffs, Om, x):
    """The polynomial solution (u, v) of u'' + 2 xi omega u' + omega**2 u = sum c_k s**k
    (tau = t/dt, s = tau - 1/2) by undetermined coefficients, at dt = 1."""
    n = len(coeffs)
    tau = sp.Symbol("tau")
    s = tau - sp.Rational(1, 2)
    c = sp.symbols(f"c0:{n}")
    u = sum(c[k] * s**k for k in range(n))
    eq = sp.expand(sp.diff(u, tau, 2) + 2 * x * Om * sp.diff(u, tau) + Om**2 * u - sum(a * s**k for k, a in enumerate(coeffs)))
    sol = sp.solve([eq.coeff(tau, k) for k in range(n)], c, dict=True)[0]
    u = u.subs(sol)
    return sp.Matrix([u, sp.diff(u, tau)]), tau


@pytest.mark.parametrize("name", [n for n, d in METHODS.items() if isinstance(d, pade.PadeMethod) and d.m <= 3])
def test_a_step_carries_the_polynomial_particular_solution_exactly(name):
    """A load polynomial of degree M is interpolated exactly at the M + 1 samples; started on
    the polynomial particular solution, the step lands on it exactly (only the homogeneous
    part is approximated)."""
    d = derived(name)
    Om, x = sp.Rational(7, 5), sp.Rational(1, 10)
    coeffs = [sp.Rational(k + 2, k + 3) * (-1) ** k for k in range(METHODS[name].m + 1)]
    Y, tau = _polynomial_particular(coeffs, Om, x)
    f = lambda t: sum(a * (t - sp.Rational(1, 2)) ** k for k, a in enumerate(coeffs))  # noqa: E731
    at = {S.Omega: Om, S.dt: 1, S.xi: x, **{p.symbol: sp.Rational(1, 3) for p in d.parameters}}
    r = sp.Matrix([f(c) for c in d.samples])
    y1 = d.A.subs(at) * Y.subs(tau, 0) + d.B.subs(at) * r
    assert (y1 - Y.subs(tau, 1)).applyfunc(lambda e: sp.radsimp(sp.expand(e))) == sp.zeros(2, 1)
    # by the nodes' symmetry about 1/2 one degree more is carried exactly too; two more are not
    for extra, exact in ((1, True), (2, False)) if METHODS[name].weight == 1 else ((2, False),):
        deg = len(coeffs) - 1 + extra
        Y2, _ = _polynomial_particular([0] * deg + [1], Om, x)
        r2 = sp.Matrix([(c - sp.Rational(1, 2)) ** deg for c in d.samples])
        y2 = d.A.subs(at) * Y2.subs(tau, 0) + d.B.subs(at) * r2
        zero = (y2 - Y2.subs(tau, 1)).applyfunc(lambda e: sp.radsimp(sp.expand(e))) == sp.zeros(2, 1)
        assert zero is exact, (deg, exact)


def test_samples_are_gauss_lobatto_legendre():
    for defn in METHODS.values():
        if isinstance(defn, pade.PadeMethod):
            t = sp.Symbol("t")
            inner = sp.Poly(sp.diff(sp.legendre(defn.m, t), t), t)
            got = defn.samples()
            assert got[0] == 0 and got[-1] == 1 and len(got) == defn.m + 1
            for c in got[1:-1]:
                assert sp.simplify(inner.as_expr().subs(t, 2 * c - 1)) == 0


MIXED = [n for n, d in METHODS.items() if isinstance(d, pade.PadeMethod) and d.weight != 1]


@pytest.mark.parametrize("name", MIXED)
def test_mixed_members_are_recorded_unconditionally_stable(name):
    """The record says every admissible member (rho_inf in [0, 1]) is stable for every Omega > 0
    (the exact one-parameter decision); the 40-digit spectral radius of the undamped A on a
    grid of Omega agrees, and a member outside the range (rho_inf = 6/5, radius rho_inf at
    infinity) fails the same check."""
    import json

    import mpmath

    from postint.paths import DERIVED

    rec = json.loads((DERIVED / f"{name}.json").read_text())
    assert rec["unconditionally_stable"] is True
    A = sp.Matrix([[S.parse(e) for e in row] for row in rec["A"]]).subs({S.xi: 0, S.dt: 1})
    f = sp.lambdify((S.Omega, S.rho_inf), A, "mpmath")

    def excess(p: int, q: int) -> float:  # max |eigenvalue| - 1 on Omega in [1e-2, 1e4]
        with mpmath.workdps(40):
            rho = mpmath.mpf(p) / q
            return float(max(max(abs(e) for e in mpmath.eig(mpmath.matrix(f(mpmath.mpf(O), rho)))[0])
                             for O in (10.0 ** (k / 4) for k in range(-8, 17))) - 1)

    for p, q in ((0, 1), (1, 2), (1, 1)):
        assert excess(p, q) <= 1e-30, (p, q)
    assert excess(6, 5) > 1e-3


@pytest.mark.parametrize("L,M", [(L, M) for L in range(5) for M in range(5) if L + M])
def test_pade_exp_is_the_approximant(L, M):
    p, q = pade.pade_exp(L, M)
    assert sp.cancel(sum(c * z**i for i, c in enumerate(p)) / sum(c * z**i for i, c in enumerate(q))
                     - _pade_by_series(L, M)) == 0


DIAGONAL = [n for n, d in METHODS.items() if isinstance(d, pade.PadeMethod) and d.weight == 1]


@pytest.mark.parametrize("name", DIAGONAL)
def test_principal_root_of_a_diagonal_member_is_its_pade_approximant(name):
    """``frequency.is_pade_root`` on the record's resonance polynomial: [M/M] of exp(I Omega) is a root
    for every Omega; the neighbours [M-1/M] and [M/M+1] are not (controls)."""
    import dataclasses

    from postint.symbolic.analysis import frequency

    m = METHODS[name].m
    A = sp.Matrix([[S.parse(e) for e in row] for row in _record(name)["A"]])
    d = dataclasses.replace(derived("trapezoidal"), A=A)
    P = frequency.resonance_polynomial(d)
    assert frequency.is_pade_root(P, m, m)
    assert not frequency.is_pade_root(P, m - 1, m) and not frequency.is_pade_root(P, m, m + 1)


def _record(name):
    import json

    from postint.paths import DERIVED

    return json.loads((DERIVED / f"{name}.json").read_text())
