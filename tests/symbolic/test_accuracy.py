"""Stability, local truncation error, adr and rpe (section 4), checked by second routes.

The exact results of ``postint.symbolic.analysis.accuracy`` against independent evidence:
``sympy.series`` for the truncated-series engine, 30-digit mpmath eigenvalues
for the spectral radius, the adr and the rpe, the Pade (2,2) structure of
PI3's amplification, and the textbook Newmark statement for the conditions.
"""

import dataclasses
import itertools

import mpmath
import pytest
import registry_cases
import sympy as sp
from derived_schemes import derived, zero

from postint.reference import paper
from postint.symbolic import symbols as S
from postint.symbolic.analysis import accuracy
from postint.symbolic.taylor import Taylor, coefficient_field, trig_series

Om, dt, w, nu, xi = S.Omega, S.dt, S.omega, S.nu, S.xi
beta, gamma = S.beta, S.gamma
half = sp.Rational(1, 2)


# --- the truncated series engine against sympy.series -------------------------------------


def _as_expr(T, n):
    return sum(T.expr(k) * T.t**k for k in range(n))


def test_taylor_matches_sympy_series():
    t, a, b = sp.symbols("t a b")
    K = coefficient_field(a, b)
    f = (1 + a * t + t**2) / (2 - b * t + t**3)
    assert zero(_as_expr(Taylor.of(f, t, 8, K), 8) - sp.series(f, t, 0, 8).removeO())
    g = t * (3 + a * t) / (1 + b * t**2)
    u = Taylor.of(g, t, 9, K)
    for series, fn in ((u.atan(), sp.atan), (u.log1p(), lambda e: sp.log(1 + e)), (u.sqrt1p(), lambda e: sp.sqrt(1 + e))):
        assert zero(_as_expr(series, 9) - sp.series(fn(g), t, 0, 9).removeO())
    h = t**2 * (4 + a * t)
    assert zero(_as_expr(Taylor.of(h, t, 8, K).sqrt(), 5) - sp.series(sp.sqrt(h), t, 0, 5).removeO())
    trig = a * sp.cos(b * t) - sp.sin(2 * t) / b + sp.exp(a * t)
    assert zero(_as_expr(trig_series(trig, t, 7, K), 7) - sp.series(trig, t, 0, 7).removeO())


def test_taylor_refuses_what_it_cannot_do():
    t, a = sp.symbols("t a")
    K = coefficient_field(a)
    with pytest.raises(ValueError):
        Taylor.of(3 + t, t, 5, K).sqrt()  # sqrt(3) is not in QQ(a)
    with pytest.raises(ValueError):
        Taylor.of(2 + t, t, 5, K).log()  # log(2) is not either
    with pytest.raises(ValueError):
        Taylor.of(1 + t, t, 5, K).atan()  # atan needs an argument O(t)
    with pytest.raises(ValueError):
        Taylor.of(t, t, 3, K).coeff(5)  # beyond the known precision


# --- stability ----------------------------------------------------------------------------------


def _rho_numeric(name, Omegas, values=None):
    d = derived(name)
    A = d.A.subs(xi, 0).subs({k: sp.nsimplify(v) for k, v in (values or {}).items()})
    out = []
    with mpmath.workdps(30):
        for O in Omegas:
            M = mpmath.matrix([[sp.lambdify((Om, dt), A[i, j], "mpmath")(mpmath.mpf(O), 1) for j in range(2)] for i in range(2)])
            ev = mpmath.eig(M)[0]
            out.append(max(abs(e) for e in ev))
    return out


def test_pi3_and_trapezoidal_spectral_radius_is_one():
    # section 4: "the spectral radius is equal to 1 for all dt" (PI3); the trapezoidal rule likewise
    for name in ("pi3", "trapezoidal"):
        st = accuracy.stability(derived(name))
        assert st["unconditionally_stable"] is True and st["spectral_radius"] == 1
        assert st["spectral_radius_infinity"] == 1 and st["stability_limit"] == sp.oo
        # the dense 30-digit sweep over Omega in [1e-6, 1e6] agrees
        _, rhos = accuracy.spectral_radius_sweep(derived(name), n=401)
        with mpmath.workdps(30):
            assert max(abs(r - 1) for r in rhos) < mpmath.mpf("1e-25")  # 30 digits, a few lost to round-off


def test_pi3_double_eigenvalue_is_not_defective():
    # at Omega**2 = 12 both eigenvalues are -1; A = -I there, so rho = 1 is no linear growth
    A = derived("pi3").A.subs(xi, 0).subs(Om, sp.sqrt(12))
    assert A.applyfunc(sp.simplify) == -sp.eye(2)


def test_linear_acceleration_is_conditionally_stable():
    st = accuracy.stability(derived("linear_acceleration"))
    assert st["unconditionally_stable"] is False
    assert st["stability_limit"] == 2 * sp.sqrt(3)  # dt <= T sqrt(3)/pi (Hughes 1987, Table 9.1.1)
    assert st["spectral_radius_infinity"] == 2 + sp.sqrt(3)
    below, above = _rho_numeric("linear_acceleration", [3.46, 3.47])
    assert abs(below - 1) < 1e-25 and above > 1
    rho = st["spectral_radius"]
    for O in (1, 3, 3.5, 10, 1000):
        (num,) = _rho_numeric("linear_acceleration", [O])
        assert abs(float(rho.subs(Om, O)) - float(num)) < 1e-12  # double precision of float(rho)


def _known_newmark(b, g) -> bool:
    """The textbook statement (section 4.1; Hughes 1987, section 9.1): 1/2 <= gamma <= 2 beta."""
    return half <= g <= 2 * b


def _derived_newmark(conds, b, g) -> bool:
    return all(bool(c.subs({beta: b, gamma: g})) for c in conds)


def test_newmark_unconditional_stability_conditions():
    st = accuracy.stability(derived("newmark"))
    conds = st["conditions"]
    assert st["exact"] is True and st["unconditionally_stable"] is False
    grid = [sp.Rational(k, 8) for k in range(-2, 9)]
    for b, g in itertools.product(grid, grid):
        assert _derived_newmark(conds, b, g) == _known_newmark(b, g), (b, g)


@pytest.mark.parametrize("b, g", [(sp.Rational(1, 4), half), (sp.Rational(3, 10), sp.Rational(6, 10)),
                                  (sp.Rational(1, 4), sp.Rational(6, 10)), (sp.Rational(1, 6), half),
                                  (sp.Rational(3, 10), sp.Rational(4, 10)), (sp.Rational(1, 2), 1)])
def test_newmark_conditions_against_a_numeric_sweep(b, g):
    # rho <= 1 on a 30-digit sweep iff the derived conditions hold (boundary (1/2, 1): gamma = 2 beta)
    _, rhos = accuracy.spectral_radius_sweep(derived("newmark"), n=301, lo=1e-3, hi=1e4, values={beta: b, gamma: g})
    with mpmath.workdps(30):
        stable_numeric = max(rhos) <= 1 + mpmath.mpf("1e-25")  # 30 digits, a few lost to round-off
    conds = accuracy.stability(derived("newmark"))["conditions"]
    assert stable_numeric == _derived_newmark(conds, b, g) == _known_newmark(b, g)


def test_newmark_spectral_radius_at_infinity():
    rho_inf = accuracy.stability(derived("newmark"))["spectral_radius_infinity"]
    # the trapezoidal rule keeps rho = 1 as Omega -> oo; other members against 30-digit eigenvalues
    assert sp.simplify(rho_inf.subs({beta: sp.Rational(1, 4), gamma: half})) == 1
    for b, g in ((sp.Rational(3, 10), sp.Rational(6, 10)), (sp.Rational(1, 6), half)):
        (num,) = _rho_numeric("newmark", [1e12], values={beta: b, gamma: g})
        assert abs(float(rho_inf.subs({beta: b, gamma: g})) - float(num)) < 1e-9  # Omega = 1e12 is not oo: O(1/Omega**2)


# --- local truncation error ------------------------------------------------------------------------


def test_particular_solution_eq9():
    t = sp.Symbol("t", real=True)
    up, vp = accuracy.particular_solution(t)
    assert zero(sp.diff(up, t, 2) + w**2 * up - sp.exp(sp.I * nu * t))
    assert up.subs(t, 0) == 0 and sp.simplify(vp.subs(t, 0)) == 0
    assert zero(up - paper.EQ9_UP.subs(paper.t, t))


def _newmark_step_lte(b, g, wv, h, u0v, v0v):
    """The textbook Newmark step (Hughes 1987, eqs. 9.1.5-9.1.6) from the exact state, 40 digits."""
    with mpmath.workdps(40):
        a0 = -(wv**2) * u0v
        # u1 = u0 + h v0 + h**2 ((1/2 - b) a0 + b a1), a1 = -w**2 u1
        u1 = (u0v + h * v0v + h**2 * (half_m - b) * a0) / (1 + b * h**2 * wv**2)
        a1 = -(wv**2) * u1
        v1 = v0v + h * ((1 - g) * a0 + g * a1)
        ue = u0v * mpmath.cos(wv * h) + v0v / wv * mpmath.sin(wv * h)
        ve = -u0v * wv * mpmath.sin(wv * h) + v0v * mpmath.cos(wv * h)
        return ue - u1, ve - v1


half_m = mpmath.mpf(1) / 2


@pytest.mark.parametrize("b, g", [(mpmath.mpf(1) / 4, half_m), (mpmath.mpf("0.3"), mpmath.mpf("0.6"))])
def test_newmark_lte_against_the_textbook_step(b, g):
    lte = accuracy.lte_homogeneous(derived("newmark"))
    wv, u0v, v0v = mpmath.mpf("1.3"), mpmath.mpf("0.4"), mpmath.mpf("-0.9")
    subs = {beta: sp.Float(str(b), 30), gamma: sp.Float(str(g), 30), w: 1.3, S.u0: 0.4, S.v0: -0.9}
    h = mpmath.mpf("1e-4")
    tu, tv = _newmark_step_lte(b, g, wv, h, u0v, v0v)
    for tau, q in ((tu, "u"), (tv, "v")):
        coeff, power = lte[q]
        c = complex(coeff.subs(subs))
        if abs(c) > 0:  # the generic leading term
            assert abs(complex(tau / h**power) - c) < 1e-2 * abs(c)  # next term O(omega dt) relative
        else:  # gamma = 1/2 kills the dt**2 velocity term: one order more
            assert abs(tau) < 1e-10


def test_trapezoidal_lte_known():
    # the trapezoidal rule: tau_u = omega**2 v0 dt**3 / 12, tau_v = -omega**4 u0 dt**3 / 12
    lte = accuracy.lte_homogeneous(derived("trapezoidal"))
    assert lte["u"] == (w**2 * S.v0 / 12, 3) and lte["v"] == (-(w**4) * S.u0 / 12, 3)


# --- adr and rpe -----------------------------------------------------------------------------------


def _eigen_measures(name, O, xiv=0, values=None, dps=40):
    """(xibar, Obar, phi) from ``dps``-digit eigenvalues of A: log lambda = -xibar Obar +- I phi, Obar = |log lambda|."""
    d = derived(name)
    A = d.A.subs({k: sp.nsimplify(v) for k, v in (values or {}).items()})
    with mpmath.workdps(dps):
        xv = mpmath.mpf(sp.Rational(xiv).p) / sp.Rational(xiv).q
        M = mpmath.matrix([[sp.lambdify((Om, dt, xi), A[i, j], "mpmath")(mpmath.mpf(O), 1, xv)
                            for j in range(A.shape[1])] for i in range(A.shape[0])])
        # the principal root: nearest exp(i Omega) (a multistep method's spurious roots may be complex,
        # Park's (1 +- i sqrt(15)/5)/4 at Omega = 0, with a larger imaginary part)
        lam = min(mpmath.eig(M)[0], key=lambda z: abs(z - mpmath.expj(mpmath.mpf(O))))
        z = mpmath.log(lam)
        Obar = abs(z)
        return -mpmath.re(z) / Obar, Obar, mpmath.im(z)


def accuracy_log_modulus(name, O, values):
    """-log|lambda| from det A (|lambda|**2 = det A for a complex pair), 40 digits."""
    A = derived(name).A.subs(xi, 0).subs({k: sp.nsimplify(v) for k, v in values.items()})
    with mpmath.workdps(40):
        q = sp.lambdify(Om, sp.cancel(A.det()), "mpmath")(mpmath.mpf(O))
        return -mpmath.log(q) / 2


def test_pi3_phase_is_pade_22():
    # independent route to Table 1's adr and rpe: the eigenvalue (a + I b)/d of PI3 is the (2,2)
    # Pade approximant R(z) = N(z)/N(-z) of exp(z) at z = I Omega (error constant 2! 2!/(4! 5!) = 1/720)
    o = sp.Symbol("o", positive=True)
    z = sp.I * o
    N = lambda zz: sum(sp.factorial(4 - j) * 2 / (24 * sp.factorial(j) * sp.factorial(2 - j)) * zz**j for j in range(3))  # noqa: E731
    R = N(z) / N(-z)
    A = derived("pi3").A.subs(xi, 0).subs(Om, o)
    p, q = A.trace() / 2, A.det()
    lam = p + sp.I * sp.sqrt(q - p**2)
    for ov in (sp.Rational(1, 3), sp.Rational(7, 5), 3):
        assert abs(complex(sp.N((lam - R).subs(o, ov), 30))) < 1e-25  # 30-digit evaluation of an exact identity
    assert zero(sp.simplify(q) - 1)  # |R(I Omega)| = 1: adr = 0
    Rc = sp.expand_complex(R)
    phase = sp.series(sp.atan(sp.im(Rc) / sp.re(Rc)), o, 0, 7).removeO()
    assert zero(phase - (o - o**5 / 720))  # Omegabar = Omega (1 - Omega**4/720): rpe = Omega**4/720


def _exact(name, params):
    """Float parameter values of ``registry_cases`` as ``{symbol: exact}`` of the derivation's symbols."""
    return {s: sp.Rational(params[s.name]) for s in derived(name).params if s.name in params} or None


GENERIC = registry_cases.generic_cases()


def _recorded(name, key):
    """``(coefficient, power)`` of a leading term as the derived record ships it (``accuracy`` wrote it at
    ``make derive``; test_generated_fresh keeps the record equal to a fresh derivation)."""
    term = registry_cases.record(name)[key]
    if term is None or term.get("coefficient") is None:
        return sp.Integer(0), None
    return S.parse(term["coefficient"]), term["power"]


@pytest.mark.parametrize("name,params", GENERIC, ids=registry_cases.case_ids(GENERIC))
def test_rpe_against_eigenvalues(name, params):
    values = _exact(name, params)
    c, p = _recorded(name, "rpe")
    c = c.subs(values or {})
    O = mpmath.mpf("1e-2")
    _, _, phi = _eigen_measures(name, O, values=values)
    with mpmath.workdps(40):  # rpe ~ 3e-18 for quintic_lobatto4: the difference needs the digits
        got = O / phi - 1  # Hughes 1987, section 9.3: lambda = exp(Obar (-xibar +- I)), Obar = arg(lambda)
    # next term O(Omega**2) relative; abs: the coefficient is negative for a method whose period shortens
    # (central difference: -1/24)
    assert abs(got / O**p - float(c)) < 1e-2 * abs(float(c))


def test_newmark_adr_rpe_against_eigenvalues():
    vals = {beta: sp.Rational(3, 10), gamma: sp.Rational(6, 10)}
    d = derived("newmark")
    (ca, pa), (cr, pr) = accuracy.adr(d), accuracy.rpe(d)
    assert pa == 1 and zero(ca - (2 * gamma - 1) / 4)  # xibar = (gamma - 1/2) Omega/2 (Hughes 1987, section 9.3)
    O = mpmath.mpf("1e-3")
    _, _, phi = _eigen_measures("newmark", O, values=vals)
    with mpmath.workdps(40):
        lam_abs = mpmath.exp(-accuracy_log_modulus("newmark", O, vals))
    xb = -mpmath.log(lam_abs) / phi  # Hughes: xibar = -log|lambda| / Obar, Obar = arg(lambda)
    assert abs(xb / O**pa - float(ca.subs(vals))) < 1e-2 * abs(float(ca.subs(vals)))  # O(Omega) relative
    assert abs((O / phi - 1) / O**pr - float(cr.subs(vals))) < 1e-2 * abs(float(cr.subs(vals)))


@pytest.mark.parametrize("name,params", GENERIC, ids=registry_cases.case_ids(GENERIC))
def test_damped_adr_rpe_against_eigenvalues(name, params):
    values = _exact(name, params)
    (ca, pa), (cr, pr) = _recorded(name, "adr_damped"), _recorded(name, "rpe_damped")
    xiv = sp.Rational(1, 10)
    subs = {**(values or {}), xi: xiv}
    ca_v, cr_v = float(ca.subs(subs)), float(cr.subs(subs))
    # at xi = 0 they reduce to the undamped measures
    for (c, p), (uc, up) in (((ca, pa), _recorded(name, "adr")), ((cr, pr), _recorded(name, "rpe"))):
        if up == p:
            assert zero(c.subs(xi, 0) - uc)
        else:  # the damped leading term vanishes with xi (Newmark, gamma != 1/2: O(xi Omega))
            assert c.subs(xi, 0) == 0 and (up is None or up > p)
    O1, O2 = mpmath.mpf("2e-3"), mpmath.mpf("1e-3")
    # the measures are ~ Omega**p (1e-15 for PI3, 1e-30 for the [5/5] Pade step): their differences
    # need 3 p digits and 20 more to fit them
    dps = max(40, 20 + 3 * max(pa, pr))
    meas = []
    for O in (O1, O2):
        xb, Obar, phi = _eigen_measures(name, O, xiv=xiv, values=values, dps=dps)
        with mpmath.workdps(dps):
            meas.append((xb - mpmath.mpf(1) / 10, O * mpmath.sqrt(1 - mpmath.mpf(1) / 100) / phi - 1))
    for k, (c, p) in enumerate(((ca_v, pa), (cr_v, pr))):
        fitted = mpmath.log(abs(meas[0][k] / meas[1][k])) / mpmath.log(2)
        assert abs(fitted - p) < 0.05, (name, k, fitted, p)  # next term O(Omega): 2e-3 relative
        assert abs(float(meas[1][k] / O2**p) - c) < 2e-2 * abs(c)  # same truncation, one order slower


def test_order_conditions_only_for_parameters():
    assert accuracy.order_conditions(derived("pi3")) == []


# --- the stability decision on schemes made up for the purpose --------------------------------


def _fake(A):
    """A DerivedMethod with a hand-made amplification matrix (B unused by the stability analysis)."""

    d = derived("trapezoidal")
    return dataclasses.replace(d, A=sp.Matrix(A))


def test_stability_of_explicit_schemes():
    # symplectic Euler: det A = 1, stable iff Omega <= 2 (Hughes 1987, central difference limit)
    st = accuracy.stability(_fake([[1 - Om**2, dt], [-(Om**2) / dt, 1]]))
    assert st["unconditionally_stable"] is False and st["stability_limit"] == 2 and st["exact"] is True
    # forward Euler: det A = 1 + Omega**2 > 1 for every Omega > 0: no stable range at all
    st = accuracy.stability(_fake([[1, dt], [-(Om**2) / dt, 1]]))
    assert st["unconditionally_stable"] is False and st["stability_limit"] == 0


def test_stability_with_odd_powers_uses_the_unit_circle_scan():
    # odd powers of Omega: the Schur-Cohn route in w = Omega**2 does not apply; the scan over the
    # resultant of P and its reciprocal decides, exactly
    A = sp.Matrix([[1, 0], [0, 1 / (1 + Om)]])
    st = accuracy.stability(_fake(A))
    assert st["method"].startswith("exact") and st["exact"] is True
    assert st["unconditionally_stable"] is True  # eigenvalues 1 and 1/(1 + Omega)
    st = accuracy.stability(_fake(sp.Matrix([[1, 0], [0, 1 + Om / (1 + Om**2)]])))
    assert st["unconditionally_stable"] is False and st["stability_limit"] == 0


def _fake3(A):
    """A three-state DerivedMethod with a hand-made amplification matrix (B unused by the stability analysis)."""
    from postint.symbolic.methods.derived import DerivedMethod

    return DerivedMethod(name="fake3", states=("u", "v", "a"), parameters=(), A=sp.Matrix(A),
                         B=sp.zeros(3, 2), samples=(sp.Integer(0), sp.Integer(1)))


def test_stability_falls_back_to_the_numeric_sweep():
    # a repeated factor on the unit circle (A = I: (x - 1)**3) is beyond the exact scan (it cannot tell a
    # defective triple root from this one); the dense sweep decides, not exactly
    st = accuracy.stability(_fake3(sp.eye(3)))
    assert st["method"].startswith("numeric sweep") and st["exact"] is False
    assert st["unconditionally_stable"] is True
    st = accuracy.stability(_fake3(sp.diag(1, 1, 1 + Om / (1 + Om**2))))
    assert st["method"].startswith("numeric sweep") and st["unconditionally_stable"] is False


# --- a double eigenvalue -1 touching the circle at Omega = 2: defective or not -------------------

_u = (Om**2 - 4) ** 2
_c = -1 + 2 * _u / (1 + _u)  # cos(theta): -1 exactly at Omega = 2, in (-1, 1] elsewhere


def _companion(c):
    """Eigenvalues of modulus 1 for all Omega; at c = -1 a Jordan block (not -I): linear growth."""
    return sp.Matrix([[0, dt], [-1 / dt, 2 * c]])


def _rotation_like(c):
    """The same characteristic polynomial, but A = -I where c = -1 (no linear growth)."""
    sigma = Om**2 - 4
    tau = 4 * (Om**2 - 4) / (1 + _u) ** 2  # sigma tau = 1 - c**2
    return sp.Matrix([[c, dt * sigma], [-tau / dt, c]])


@pytest.mark.parametrize("states", [2, 3])
def test_defective_double_root_ends_the_stable_range(states):
    A = _companion(_c)
    if states == 3:  # add a state with eigenvalue 0
        A = sp.diag(A, 0)
    d = _fake(A) if states == 2 else _fake3(A)
    st = accuracy.stability(d)
    assert st["exact"] is True and st["unconditionally_stable"] is False
    assert st["stability_limit"] == 2
    assert [tuple(wd) for wd in st["windows"]] == [(2, sp.oo)]  # stable again beyond the isolated point
    # independent: the Jordan block at Omega = 2 grows linearly
    M = A.subs(Om, 2).subs(dt, 1)
    powers = [(M**k).norm() for k in (10, 20, 40)]
    assert powers[0] < powers[1] < powers[2]


@pytest.mark.parametrize("states", [2, 3])
def test_non_defective_double_root_keeps_unconditional_stability(states):
    A = _rotation_like(_c)
    assert A.subs(Om, 2).subs(dt, 1) == -sp.eye(2)
    if states == 3:
        A = sp.diag(A, 0)
    d = _fake(A) if states == 2 else _fake3(A)
    assert zero(sp.Matrix(A).subs(dt, 1).charpoly(S.x).as_expr().subs(Om, 3)
                - (_companion(_c).subs(dt, 1).charpoly(S.x).as_expr() * (S.x if states == 3 else 1)).subs(Om, 3))
    st = accuracy.stability(d)
    assert st["exact"] is True and st["unconditionally_stable"] is True and st["stability_limit"] == sp.oo


#: the methods without parameters whose stability takes the Schur-Cohn route (two states)
_TWO_STATE = [n for n in registry_cases.names()
              if not registry_cases.record(n)["params"] and len(registry_cases.record(n)["states"]) == 2]


@pytest.mark.parametrize("name", _TWO_STATE)
def test_defective_unit_roots_are_the_jordan_blocks(name):
    """A double eigenvalue +-1 at Omega > 0 ends the stable range exactly where A is not +-I there.
    Independently of the analysis: the double roots from the characteristic polynomial of the
    record's A, and A at each of them in 40 digits (pade_44's and pade_55's are -I, which an
    entry-wise simplify at CRootOf values did not see; quintic_lobatto4's are Jordan blocks)."""
    from postint.symbolic.analysis import stability

    A = registry_cases.matrix(name, "A").subs(S.xi, 0)
    got = sorted({float(r) for r in stability._defective_unit_roots(_fake(A))})
    P = A.charpoly(S.x).as_expr()
    want = set()
    for x0 in (1, -1):
        val, der = (sp.fraction(sp.cancel(e.subs(S.x, x0)))[0] for e in (P, sp.diff(P, S.x)))
        g = sp.gcd(sp.Poly(val, Om), sp.Poly(der, Om))
        for r in (g.real_roots() if g.degree() > 0 else []):
            if r > 0:
                with mpmath.workdps(40):
                    M = A.subs(dt, 1).subs(Om, r.evalf(40)) - x0 * sp.eye(2)
                    if max(abs(complex(e.evalf(40))) for e in M) > 1e-25:
                        want.add(float(r))
    assert got == pytest.approx(sorted(want), rel=1e-12)


def _rational_two_state():
    from postint.symbolic.taylor import algebraic_numbers

    return [n for n in _TWO_STATE if not algebraic_numbers(registry_cases.matrix(n, "A").subs(S.xi, 0))]


@pytest.mark.parametrize("name", _rational_two_state())
def test_schur_cohn_windows_agree_with_the_unit_circle_scan(name):
    """Two exact routes to where a two-state member is stable: the Schur-Cohn windows in Omega**2
    (``two_state.windows``, which the record's stability limit comes from) and the unit-circle scan
    (``circle.scan``, resultants of P and its reciprocal). The same limit and the same windows
    beyond it, ends compared at 30 digits."""
    from postint.symbolic.analysis import circle, frequency, two_state

    d = _fake(registry_cases.matrix(name, "A"))
    P = sp.Poly(frequency.resonance_polynomial(d), S.x)
    wins = two_state.windows(*(two_state.in_w(c) for c in P.all_coeffs()), d.A.subs(S.xi, 0))
    scan = circle.scan(d)
    ok, lim = two_state.limit(wins)
    assert ok == scan["stable"]
    ends = [(w["lo"], w["hi"]) for w in wins if w["lo"] != 0]
    got = [float(sp.sqrt(lim))] + [float(sp.sqrt(e)) if e is not None else None for pair in ends for e in pair]
    want = [float(scan["limit"])] + [None if e == sp.oo else float(e) for pair in scan["windows"] for e in pair]
    assert got == pytest.approx(want, rel=1e-12), (got, want)
