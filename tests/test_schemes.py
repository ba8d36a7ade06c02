"""The derivation engine against the paper's printed A and B (issue 2).

Eqs. (12)-(14) for the Newmark family and eqs. (22)-(24) for PI3, as exact
symbolic identities; the one printed entry that disagrees (eq. 12, A[2,2]) is
checked against an independent, textbook derivation of the Newmark step.
"""

import pytest
import sympy as sp

from derivations.registry import METHODS
from postint.reference import paper
from postint.symbolic import symbols as S
from postint.symbolic.checks import newmark_parameters
from derived_schemes import derived as derive_cached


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
        assert d.A.free_symbols <= {S.Omega, S.dt, S.xi, S.beta, S.gamma}


def test_pi3_undamped_determinant_is_one(derived):
    # PI3's A is the (2,2) Pade approximant of the rotation: det A = 1 exactly
    assert same(undamped(derived["pi3"].A).det(), 1)
    assert same(undamped(derived["trapezoidal"].A).det(), 1)
