"""The postintegration engine against the paper's printed A and B, and any member of the family.

Eqs. (12)-(14) for the Newmark family and eqs. (22)-(24) for PI3, as exact
symbolic identities; the one printed entry that disagrees (eq. 12, A[2,2]) is
checked against an independent, textbook derivation of the Newmark step.
"""

import pytest
import sympy as sp
from derived_schemes import derived as derive_cached

from derivations.registry import METHODS
from postint.reference import paper
from postint.symbolic import symbols as S
from postint.symbolic.checks import newmark_parameters, run_checks
from postint.symbolic.methods.derived import NotDerivableError
from postint.symbolic.methods.interpolants import CubicHermite, LinearLagrange, QuinticHermite
from postint.symbolic.methods.postintegration import INTERPOLATED, SAMPLED, Scheme, derive
from postint.symbolic.methods.quadrature import (
    Rule,
    exact,
    gauss_legendre,
    gauss_lobatto,
    one_point,
    simpson,
    simpson38,
)

half = sp.Rational(1, 2)


@pytest.fixture(scope="module")
def derived():
    return {name: derive_cached(name) for name in METHODS}


def same(a, b) -> bool:
    return sp.simplify(sp.cancel(sp.together(a - b))) == 0


def undamped(m):
    return m.subs(S.xi, 0)


#: the Newmark members of the registry and the beta, gamma their names say
NEWMARK_FAMILY = [
    ("newmark", S.beta, S.gamma),
    ("trapezoidal", sp.Rational(1, 4), sp.Rational(1, 2)),
    ("linear_acceleration", sp.Rational(1, 6), sp.Rational(1, 2)),
]


def textbook_newmark(beta, gamma):
    """Newmark's step as in Hughes (1987) eqs. (9.1.5)-(9.1.7), with damping:
    u1 = u + dt v + dt^2 ((1/2 - beta) a + beta a1), v1 = v + dt ((1 - gamma) a + gamma a1),
    equilibrium a_k = f_k - 2 xi omega v_k - omega^2 u_k at both ends. Solved here
    directly, independently of the postintegration engine."""
    u, v, u1, v1, f0, f1 = sp.symbols("u v u1 v1 f0 f1")
    w, h, xi = S.omega, S.dt, S.xi
    a0 = f0 - 2 * xi * w * v - w**2 * u
    a1 = f1 - 2 * xi * w * v1 - w**2 * u1
    sol = sp.solve(
        [
            u1 - (u + h * v + h**2 * ((sp.Rational(1, 2) - beta) * a0 + beta * a1)),
            v1 - (v + h * ((1 - gamma) * a0 + gamma * a1)),
        ],
        [u1, v1],
        dict=True,
    )[0]
    rows = [sol[u1], sol[v1]]
    A = sp.Matrix(2, 2, lambda i, j: sp.diff(rows[i], (u, v)[j]))
    B = sp.Matrix(2, 2, lambda i, j: sp.diff(rows[i], (f0, f1)[j]))
    sub = {w: S.Omega / h}
    return A.subs(sub), B.subs(sub)


@pytest.mark.parametrize("name, beta, gamma", NEWMARK_FAMILY)
def test_newmark_family_equals_textbook_newmark_with_damping(derived, name, beta, gamma):
    A, B = textbook_newmark(beta, gamma)
    d = derived[name]
    assert all(same(p, q) for p, q in zip(d.A, A))
    assert all(same(p, q) for p, q in zip(d.B, B))


@pytest.mark.parametrize("name, beta, gamma", NEWMARK_FAMILY)
def test_newmark_family_equals_eqs_12_to_14(derived, name, beta, gamma):
    d = derived[name]
    A12 = paper.EQ12_A.subs({S.beta: beta, S.gamma: gamma})
    B13 = paper.EQ13_B.subs({S.beta: beta, S.gamma: gamma})
    A0, B0 = undamped(d.A), undamped(d.B)
    # eq. (12): every entry but A[2,2] as printed; A[2,2] is erratum eq12-A22
    for i, j in [(0, 0), (0, 1), (1, 0)]:
        assert same(A0[i, j], A12[i, j]), (i, j)
    # the printed A[2,2] differs exactly by the sign of gamma*Omega**2
    assert same(A0[1, 1], (1 + beta * S.Omega**2 - gamma * S.Omega**2) / (1 + beta * S.Omega**2))
    assert not same(A0[1, 1], A12[1, 1])
    # eq. (13) and eq. (14) as printed
    assert all(same(p, q) for p, q in zip(B0, B13))
    assert d.samples == paper.EQ14_SAMPLES


def test_pi3_equals_eqs_22_to_24(derived):
    d = derived["pi3"]
    assert all(same(p, q) for p, q in zip(undamped(d.A), paper.EQ22_A))
    assert all(same(p, q) for p, q in zip(undamped(d.B), paper.EQ23_B))
    assert d.samples == paper.EQ24_SAMPLES


def test_newmark_members_carry_their_parameters(derived):
    assert newmark_parameters(derived["trapezoidal"]) == {"beta": sp.Rational(1, 4), "gamma": sp.Rational(1, 2)}
    assert newmark_parameters(derived["linear_acceleration"]) == {"beta": sp.Rational(1, 6), "gamma": sp.Rational(1, 2)}
    got = newmark_parameters(derived["newmark"])
    assert same(got["beta"], S.beta) and same(got["gamma"], S.gamma)


def test_newmark_specialises_to_its_fixed_members(derived):
    for name, (b, g) in {"trapezoidal": (sp.Rational(1, 4), sp.Rational(1, 2)),
                         "linear_acceleration": (sp.Rational(1, 6), sp.Rational(1, 2))}.items():
        sub = {S.beta: b, S.gamma: g}
        assert all(same(p.subs(sub), q) for p, q in zip(derived["newmark"].A, derived[name].A))
        assert all(same(p.subs(sub), q) for p, q in zip(derived["newmark"].B, derived[name].B))


def test_results_are_exact(derived):
    for d in derived.values():
        for e in list(d.A) + list(d.B):
            assert not e.atoms(sp.Float), (d.name, e)
        assert d.A.free_symbols <= {S.Omega, S.dt, S.xi, *d.params}


def test_pi3_undamped_determinant_is_one(derived):
    # PI3's A is the (2,2) Pade approximant of the rotation: det A = 1 exactly
    assert same(undamped(derived["pi3"].A).det(), 1)
    assert same(undamped(derived["trapezoidal"].A).det(), 1)


# ------------------------------------------------------------------ any interpolant x rules x forcing

def local_error_powers(d, N=9, xi=0):
    """The lowest power of dt in the local error of each state, from an exact trajectory.

    Any smooth ``u(t) = sum c_k t**k/k!`` (symbolic c_k) solves the equation of motion with
    the force ``f = u'' + 2 xi omega u' + omega**2 u``; one step from ``(u(0), u'(0))``
    with ``f`` sampled at the method's samples is compared with ``(u(dt), u'(dt))``.
    ``p`` means the local error is O(dt**p), the order p - 1. Independent of the analyses.
    """
    t = sp.Symbol("t")
    c = sp.symbols(f"c0:{N + 1}")
    u = sum(c[k] * t**k / sp.factorial(k) for k in range(N + 1))
    w = S.omega
    f = sp.diff(u, t, 2) + 2 * xi * w * sp.diff(u, t) + w**2 * u
    sub = {S.Omega: w * S.dt, S.xi: xi}
    y0 = sp.Matrix([u.subs(t, 0), sp.diff(u, t).subs(t, 0)])
    r = sp.Matrix([f.subs(t, ci * S.dt) for ci in d.samples])
    y1 = sp.Matrix([u.subs(t, S.dt), sp.diff(u, t).subs(t, S.dt)])
    # the series of each entry of A and B (small rational functions) in dt, then the products
    # with the polynomials y0 and r: y0 and r have no negative powers of dt, so the error's terms
    # below dt**(N - 1) are exact (a series of the whole error redoes each entry's per c_k)
    series = lambda e: sp.series(e.subs(sub), S.dt, 0, N + 2).removeO()  # noqa: E731
    err = (d.A.applyfunc(series) * y0 + d.B.applyfunc(series) * r - y1).applyfunc(sp.expand)
    return [next((k for k in range(N - 1) if sp.simplify(e.coeff(S.dt, k)) != 0), None) for e in err]


def test_quintic_hermite_takes_the_end_accelerations_from_the_equation_of_motion():
    # Gauss-Legendre(3) has no node at the ends: f_n and f_{n+1} become samples, and
    # a_n = f_n - 2 xi omega v_n - omega**2 u_n (likewise a_{n+1}) enter the interpolant
    g3 = gauss_legendre(3)
    d = derive(Scheme("quintic_gl3", QuinticHermite(), g3, g3, SAMPLED))
    assert d.samples == (0,) + g3.nodes + (1,)
    run_checks(d)
    # sixth order: the local error is O(dt**7) in u and v (with the accelerations set
    # to 0 instead, as a rule without the end points once had it, the order was 2)
    assert local_error_powers(d) == [7, 7]


def test_local_error_powers_tell_the_orders_apart():
    # the same measure on known members: PI3 and cubic Hermite x Gauss(2) are fourth order,
    # the trapezoidal rule second; quintic x Lobatto(4) (ends among the nodes) sixth, damped too
    assert local_error_powers(derive_cached("pi3")) == [5, 5]
    assert local_error_powers(derive_cached("trapezoidal")) == [3, 3]
    g2 = gauss_legendre(2)
    assert local_error_powers(derive(Scheme("cubic_gl2", CubicHermite(), g2, g2, SAMPLED))) == [5, 5]
    l4 = gauss_lobatto(4)
    assert local_error_powers(derive(Scheme("quintic_l4", QuinticHermite(), l4, l4, SAMPLED)), xi=sp.Rational(1, 5)) == [7, 7]


def test_quintic_hermite_with_interpolated_forcing_uses_f_n_and_f_n1():
    d = derive(Scheme("quintic_exact", QuinticHermite(), exact(), exact(), INTERPOLATED))
    assert d.samples == (0, 1)
    run_checks(d)


def test_simpson38_member_derives():
    r = simpson38()
    d = derive(Scheme("cubic_simpson38", CubicHermite(), r, r, SAMPLED))
    assert d.samples == (0, sp.Rational(1, 3), sp.Rational(2, 3), 1)
    run_checks(d)
    assert local_error_powers(d) == [5, 5]


def test_samples_of_both_rules_are_merged_exactly():
    # the same Gauss nodes written another way, and D and V with different rules
    g2 = gauss_legendre(2)
    other = Rule("gl2_written_otherwise", ((3 - sp.sqrt(3)) / 6, 1 / (3 - sp.sqrt(3))), g2.weights)
    assert sp.simplify(other.nodes[1] - g2.nodes[1]) == 0
    s = Scheme("mixed", CubicHermite(), g2, other, SAMPLED)
    assert s.samples() == g2.nodes
    d = derive(s)
    assert d.B.shape == (2, 2)
    mixed = Scheme("mixed2", CubicHermite(), simpson(), g2, SAMPLED).samples()
    assert mixed == (0, g2.nodes[0], sp.Rational(1, 2), g2.nodes[1], 1)


def test_exact_integration_with_sampled_forcing_is_refused_naming_the_combination():
    s = Scheme("bad", CubicHermite(), exact(), simpson(), SAMPLED)
    with pytest.raises(NotDerivableError, match=r"'bad' \(cubic_hermite \* exact, simpson; forcing=sampled\).*exact integration") as err:
        derive(s)
    assert isinstance(err.value, ValueError)


def test_a_sample_outside_the_step_is_refused():
    s = Scheme("bad", CubicHermite(), one_point(sp.Rational(3, 2)), simpson(), SAMPLED)
    with pytest.raises(NotDerivableError, match="not in \\[0, 1\\]"):
        derive(s)


def test_a_singular_step_is_refused():
    # an interpolant and rule that cancel u_{n+1} out of eq. (15), and a velocity that ignores
    # v_{n+1}: eqs. (15)-(16) no longer determine the new state
    class Degenerate(LinearLagrange):
        name = "degenerate"

        def displacement(self, s, n):
            return n.u1 - n.u0 - n.dt * n.v0

        def velocity(self, s, n):
            return n.v0

    w = -2 / (S.omega**2 * S.dt**2)  # D_n = dt**2 w (1/2) a(1/2) then holds + u_{n+1}
    s = Scheme("bad", Degenerate(), one_point(half, w), one_point(half, 1), INTERPOLATED)
    with pytest.raises(NotDerivableError, match=r"'bad'.*singular step"):
        derive(s)


def test_newmark_ranges_are_where_the_step_is_defined():
    """The step's denominator is 1 + 2 gamma xi Omega + beta Omega**2 (eq. 12 with damping):
    positive for every Omega > 0, xi >= 0 exactly when beta >= 0 and gamma >= 0, which are
    the registry's ranges (no upper bound: gamma = 1 with beta = 9/16 is a valid member)."""
    d = derive_cached("newmark")
    den = sp.fraction(sp.cancel(d.A[0, 1] / S.dt))[1]
    assert sp.expand(den - (1 + 2 * S.gamma * S.xi * S.Omega + S.beta * S.Omega**2)) == 0
    beta, gamma = METHODS["newmark"].params
    assert (beta.low, beta.high, gamma.low, gamma.high) == (0, None, 0, None)
    assert beta.admits(sp.Rational(9, 16)) and gamma.admits(1) and not beta.admits(-sp.Rational(1, 100))
    # just outside: a vanishing denominator at some Omega > 0
    W = S.Omega
    assert sp.solve(den.subs({S.beta: -sp.Rational(1, 100), S.gamma: half, S.xi: 0}), W)
    assert [x for x in sp.solve(den.subs({S.beta: 0, S.gamma: -sp.Rational(1, 100), S.xi: half}), W) if x > 0]
