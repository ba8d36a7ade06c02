"""Exact analyses over algebraic numbers: irrational quadrature nodes, weights and amplification matrices.

The Taylor coefficient field extended by a number field, checked against
SymPy; postintegration members with Gauss-Legendre, Gauss-Lobatto and
``2 - sqrt(2)`` nodes analysed exactly and checked by independent 40-digit
numerics (one-step errors, a global convergence run, eigenvalues).
"""

import functools

import mpmath
import pytest
import sympy as sp
from derived_schemes import derived, zero

from postint.symbolic import analysis
from postint.symbolic import symbols as S
from postint.symbolic.analysis import accuracy, frequency
from postint.symbolic.analysis.stability import stability
from postint.symbolic.methods.interpolants import CubicHermite, LinearLagrange, QuinticHermite
from postint.symbolic.methods.postintegration import INTERPOLATED, Scheme, derive
from postint.symbolic.methods.quadrature import gauss_legendre, gauss_lobatto, one_point, simpson
from postint.symbolic.taylor import NumberFieldExtension, Taylor, algebraic_numbers, coefficient_field, trig_series

Om, dt, w, nu, xi, x = S.Omega, S.dt, S.omega, S.nu, S.xi, S.x
half = sp.Rational(1, 2)
r2 = sp.sqrt(2)

SCHEMES = {
    "cubic_gl2": lambda: Scheme("cubic_gl2", CubicHermite(), gauss_legendre(2), gauss_legendre(2)),
    "cubic_simpson": lambda: Scheme("cubic_simpson", CubicHermite(), simpson(), simpson()),
    "quintic_gl1": lambda: Scheme("quintic_gl1", QuinticHermite(), gauss_legendre(1), gauss_legendre(1)),
    "quintic_lobatto5": lambda: Scheme("quintic_lobatto5", QuinticHermite(), gauss_lobatto(5), gauss_lobatto(5)),
    # Newmark with 2 beta = 2 - sqrt(2), gamma = 1/2 (the rule of the registry's newmark family): A is irrational
    "newmark_irrational": lambda: Scheme("newmark_irrational", LinearLagrange(),
                                         one_point(2 - r2, 1 / (2 * (r2 - 1))), one_point(half, 1), forcing=INTERPOLATED),
    # one node at 2 - sqrt(2) for both integrals, sampled forcing
    "cubic_one_node": lambda: Scheme("cubic_one_node", CubicHermite(), one_point(2 - r2, 1), one_point(2 - r2, 1)),
}


@functools.cache
def member(name):
    return derive(SCHEMES[name]())


@functools.cache
def record(name):
    return analysis.analyse(member(name))


# --- the coefficient field over a number field -------------------------------------------------


def _as_expr(T, n):
    return sum(T.expr(k) * T.t**k for k in range(n))


def test_number_field_arithmetic_is_exact():
    t, a = sp.symbols("t a")
    K = coefficient_field(a, constants=algebraic_numbers(half - sp.sqrt(3) / 6))
    assert isinstance(K, NumberFieldExtension) and K.degree == 2
    e = K.from_expr((1 + sp.sqrt(3) * a) / (2 - sp.sqrt(3)))
    assert zero(e.as_expr() - (1 + sp.sqrt(3) * a) / (2 - sp.sqrt(3)))
    assert (e / e) == 1 and (e - e) == 0 and e != 0
    assert zero((e * e).as_expr() - ((1 + sp.sqrt(3) * a) / (2 - sp.sqrt(3))) ** 2)
    assert zero((1 / e).as_expr() - (2 - sp.sqrt(3)) / (1 + sp.sqrt(3) * a))
    f = (1 + sp.sqrt(3) * t) / (2 - sp.sqrt(3) * a * t)
    assert zero(_as_expr(Taylor.of(f, t, 6, K), 6) - sp.series(f, t, 0, 6).removeO())
    g = a * sp.cos(sp.sqrt(3) * t) + sp.exp((half + sp.sqrt(3) / 6) * t)
    assert zero(_as_expr(trig_series(g, t, 6, K), 6) - sp.series(g, t, 0, 6).removeO())
    with pytest.raises(ValueError):
        Taylor.of(2 + t, t, 5, K).sqrt()  # sqrt(2) is not in QQ(sqrt(3))(a)


def test_nested_radicals_of_gauss_legendre_4():
    # the 4-point rule integrates s**k exactly for k <= 7 and not for k = 8: a zero test that must not round
    rule = gauss_legendre(4)
    s = sp.Symbol("s")
    K = coefficient_field(s, constants=algebraic_numbers(*rule.nodes, *rule.weights))
    assert K.degree == 8
    nodes = [K.from_expr(c) for c in rule.nodes]
    weights = [K.from_expr(c) for c in rule.weights]
    for k in range(10):
        total = sum((wt * c**k for wt, c in zip(weights, nodes)), K.zero)
        assert (total == K.from_expr(sp.Rational(1, k + 1))) == (k <= 7), k
    assert zero(nodes[0].as_expr() - rule.nodes[0])


# --- members with irrational samples ----------------------------------------------------------


def test_cubic_simpson_is_pi3():
    r, ref = record("cubic_simpson"), analysis.analyse(derived("pi3"))
    for key in ("order", "adr", "rpe", "eps_series", "lte_homogeneous", "lte_particular", "resonance_polynomial",
                "unconditionally_stable", "stability_limit", "spectral_radius_infinity"):
        assert r[key] == ref[key], key


def _numeric(d, h, dps=40):
    n = d.n_states
    A, B = d.A.subs(xi, 0), d.B.subs(xi, 0)
    fA = [[sp.lambdify((Om, dt), A[i, j], "mpmath")(h[0] * h[1], h[1]) for j in range(n)] for i in range(n)]
    fB = [[sp.lambdify((Om, dt), B[i, j], "mpmath")(h[0] * h[1], h[1]) for j in range(B.shape[1])] for i in range(n)]
    cs = [mpmath.mpf(sp.N(c, dps + 10)) for c in d.samples]
    return fA, fB, cs


def _one_step_error(d, h, wv=mpmath.mpf("1.3"), nuv=mpmath.mpf("0.7")):
    """u, v errors of one step from the exact state, forcing cos(nu t): homogeneous + particular together."""
    with mpmath.workdps(40):
        fA, fB, cs = _numeric(d, (wv, h))
        u0v, v0v = mpmath.mpf("0.4"), mpmath.mpf("-0.9")
        u = lambda t: (u0v * mpmath.cos(wv * t) + v0v / wv * mpmath.sin(wv * t)  # noqa: E731
                       + (mpmath.cos(nuv * t) - mpmath.cos(wv * t)) / (wv**2 - nuv**2))
        y = [u(0), mpmath.diff(u, 0)]
        r = [mpmath.cos(nuv * c * h) for c in cs]
        y1 = [sum(fA[i][j] * y[j] for j in range(2)) + sum(fB[i][j] * r[j] for j in range(len(r))) for i in range(2)]
        return [abs(u(h) - y1[0]), abs(mpmath.diff(u, h) - y1[1])]


def _global_error(d, N, T=1, wv=2, nuv=3):
    with mpmath.workdps(40):
        h = mpmath.mpf(T) / N
        fA, fB, cs = _numeric(d, (wv, h))
        u0v, v0v = mpmath.mpf("0.4"), mpmath.mpf("-0.7")
        y = [u0v, v0v]
        for k in range(N):
            r = [mpmath.cos(nuv * (k + c) * h) for c in cs]
            y = [sum(fA[i][j] * y[j] for j in range(2)) + sum(fB[i][j] * r[j] for j in range(len(r))) for i in range(2)]
        u = lambda t: (u0v * mpmath.cos(wv * t) + v0v / wv * mpmath.sin(wv * t)  # noqa: E731
                       + (mpmath.cos(nuv * t) - mpmath.cos(wv * t)) / (wv**2 - nuv**2))
        return abs(y[0] - u(T)), abs(y[1] - mpmath.diff(u, T))


def test_cubic_gauss_legendre_2_is_fourth_order():
    r = record("cubic_gl2")
    assert r["order"] == 4
    assert {q: e["power"] for q, e in r["lte_homogeneous"].items()} == {"u": 5, "v": 5}
    assert {q: e["power"] for q, e in r["lte_particular"].items()} == {"u": 5, "v": 5}
    assert r["rpe"] == {"coefficient": "1/4320", "power": 4} and r["adr"]["power"] is None
    d = member("cubic_gl2")
    # independent: one-step errors scale like h**5, global errors like h**4 (40-digit arithmetic)
    e1, e2 = _one_step_error(d, mpmath.mpf("0.02")), _one_step_error(d, mpmath.mpf("0.01"))
    for a, b in zip(e1, e2):
        assert abs(mpmath.log(a / b, 2) - 5) < 0.1  # next term O(h) relative
    g1, g2 = _global_error(d, 40), _global_error(d, 80)
    for a, b in zip(g1, g2):
        assert abs(mpmath.log(a / b, 2) - 4) < 0.1


def test_cubic_gauss_legendre_2_stability_window():
    # stable up to Omega = 3 (double root -1), unstable to 2 sqrt(3), stable again up to 6 (double root 1)
    r = record("cubic_gl2")
    assert r["unconditionally_stable"] is False and r["stability_limit"] == "3"
    assert r["stability_windows"] == [["2*sqrt(3)", "6"]]
    assert r["spectral_radius_infinity"] == "4*sqrt(3) + 7"
    d = member("cubic_gl2")
    A = d.A.subs(xi, 0).subs(dt, 1)
    with mpmath.workdps(30):
        def rho(O):
            M = mpmath.matrix([[sp.lambdify(Om, A[i, j], "mpmath")(mpmath.mpf(O)) for j in range(2)] for i in range(2)])
            return max(abs(e) for e in mpmath.eig(M, left=False, right=False))
        for O, stable in (("0.5", True), ("2.9", True), ("3.1", False), ("3.4", False), ("3.5", True), ("5.9", True),
                          ("6.1", False), ("100", False)):
            assert (rho(O) <= 1 + mpmath.mpf("1e-25")) == stable, O  # 30 digits, a few lost to round-off


def test_irrational_samples_in_the_transfer_functions():
    d = member("cubic_gl2")
    assert zero(frequency.transfer_denominator(d) - frequency.resonance_polynomial(d))
    Hu, Hv = frequency.transfer_functions(d)
    Hs, Hvs = frequency.exact_transfer_functions()
    vals = {S.eps: sp.Rational(7, 10), dt: 1}
    for O in (sp.Rational(1, 10), sp.Rational(1, 100)):
        ru = complex(sp.N((Hu / Hs).subs(vals).subs(Om, O), 30))
        rv = complex(sp.N((Hv / Hvs).subs(vals).subs(Om, O), 30))
        assert abs(ru - 1) < 2 * float(O) ** 2 and abs(rv - 1) < 2 * float(O) ** 2  # fourth order: far inside
    # the ratio against a direct 30-digit solve of (x I - A) H = B r
    ratio = frequency.transfer_ratio(d)
    O, e = mpmath.mpf("0.8"), mpmath.mpf("1.3")
    with mpmath.workdps(30):
        fA, fB, cs = _numeric(d, (1, O), dps=30)
        xx = mpmath.exp(1j * O * e)
        M = mpmath.matrix([[xx * (i == j) - fA[i][j] for j in range(2)] for i in range(2)])
        rhs = mpmath.matrix([sum(fB[i][j] * mpmath.exp(1j * O * e * cs[j]) for j in range(2)) for i in range(2)])
        Hnum = mpmath.lu_solve(M, rhs)[0]
        Hstar = O**2 / (O**2 * (1 - e**2))  # dt = O (omega = 1): dt**2/(Omega**2 (1 - eps**2))
        got = complex(sp.N(ratio.subs({Om: sp.Rational(4, 5), S.eps: sp.Rational(13, 10)}), 30))
        assert abs(got - complex(Hnum / Hstar)) < 1e-20  # 30 digits, a few lost to round-off


def test_one_sample_member_analyses():
    # one sample (s = 1/2): the common denominator of the sample fractions is that of one fraction
    r = record("quintic_gl1")
    assert r["order"] == 2 and r["stability_limit"] == "4*sqrt(10)/5"
    d = member("quintic_gl1")
    assert zero(frequency.transfer_denominator(d) - frequency.resonance_polynomial(d))
    Hu, _ = frequency.transfer_functions(d)
    Hs, _ = frequency.exact_transfer_functions()
    ru = complex(sp.N((Hu / Hs).subs({S.eps: sp.Rational(7, 10), dt: 1, Om: sp.Rational(1, 100)}), 30))
    assert abs(ru - 1) < 1e-3  # second order: O(Omega**2) = 1e-4


def _limit_is_sharp(d, lim: float) -> bool:
    """``rho(A) <= 1`` just below ``lim`` and ``> 1`` just above it (undamped, 30 digits)."""
    A = d.A.subs(xi, 0).subs(dt, 1)
    with mpmath.workdps(30):
        def rho(O):
            M = mpmath.matrix([[sp.lambdify(Om, A[i, j], "mpmath")(mpmath.mpf(O)) for j in range(2)] for i in range(2)])
            return max(abs(e) for e in mpmath.eig(M, left=False, right=False))
        return rho(lim * 0.999) <= 1 + mpmath.mpf("1e-25") and rho(lim * 1.001) > 1


def test_lobatto_5_member_analyses():
    r = record("quintic_lobatto5")
    assert r["order"] == 6 and r["rpe"]["power"] == 6
    # decided exactly (the Schur-Cohn windows, or the exact scan), not by the numeric sweep
    assert "exact" in r["stability_method"] and "sweep" not in r["stability_method"]
    d = member("quintic_lobatto5")
    lim = float(S.parse(r["stability_limit"]))
    for lo, _hi in r["stability_windows"]:
        assert float(S.parse(lo)) > lim
    assert _limit_is_sharp(d, lim)


# --- an irrational amplification matrix -----------------------------------------------------------


def test_irrational_newmark_member_equals_the_family():
    r = record("newmark_irrational")
    b = 1 - r2 / 2
    fam = derived("newmark")
    vals = {S.beta: b, S.gamma: half}
    c, p = accuracy.rpe(fam)
    assert r["rpe"]["power"] == p and zero(S.parse(r["rpe"]["coefficient"]) - c.subs(vals))
    # damped: the family's generic leading terms vanish at gamma = 1/2; its series at the member does not
    for k, key in ((0, "adr_damped"), (1, "rpe_damped")):
        series = accuracy._damped_series(fam, 6)[k]
        lead = next(j for j in range(1, 6) if not zero(series.expr(j).subs(vals)))
        assert r[key]["power"] == lead and zero(S.parse(r[key]["coefficient"]) - series.expr(lead).subs(vals)), key
    assert r["adr"]["power"] is None  # gamma = 1/2: no algorithmic damping
    assert r["order"] == 2 and r["unconditionally_stable"] is True  # 1/4 <= beta, gamma = 1/2 (Hughes 1987)
    for part, fn in (("lte_homogeneous", accuracy.lte_homogeneous), ("lte_particular", accuracy.lte_particular)):
        c, p = fn(fam)["u"]
        assert r[part]["u"]["power"] == p and zero(S.parse(r[part]["u"]["coefficient"]) - c.subs(vals))
    P = S.parse(r["resonance_polynomial"])
    Pf = frequency.resonance_polynomial(fam).subs(vals)
    assert zero(sp.cancel(P / Pf).diff(x)) and zero(sp.cancel(P / Pf).diff(Om))  # proportional


def test_irrational_member_stability_limit():
    # the stability analysis alone (the record's other fields are tested on the members above)
    d = member("cubic_one_node")
    r = stability(d)
    assert r["unconditionally_stable"] is False and r["method"].startswith("exact")
    lim = float(r["stability_limit"])
    assert _limit_is_sharp(d, lim)
