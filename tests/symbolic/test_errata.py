"""The errata list is well formed, and the erratum of eq. (12) holds: the printed A[2,2] against the
derivation (det, spectral radius, consistency). The other entries are asserted in test_tables.py
(the LTE sign) and test_frequency.py (the numerator's zeros)."""

import sympy as sp

from derivations.registry import METHODS
from postint.reference import paper
from postint.reference.errata import ERRATA
from postint.symbolic import symbols as S
from postint.symbolic.methods.postintegration import derive

Om = S.Omega


def test_errata_ids_unique_and_complete():
    ids = [e.id for e in ERRATA]
    assert len(ids) == len(set(ids))
    for e in ERRATA:
        assert e.item and e.printed and e.correct and e.evidence


def test_eq12_A22_printed_sign_is_wrong():
    trap = {S.beta: sp.Rational(1, 4), S.gamma: sp.Rational(1, 2)}
    printed = paper.EQ12_A.subs(trap)
    derived = derive(METHODS["trapezoidal"]).A.subs(S.xi, 0)
    # printed: det A = (16 + 24 Omega^2 - 3 Omega^4)/(4 + Omega^2)^2, not 1
    assert sp.simplify(printed.det() - (16 + 24 * Om**2 - 3 * Om**4) / (4 + Om**2) ** 2) == 0
    assert sp.simplify(derived.det() - 1) == 0
    # printed spectral radius at Omega = 1 is sqrt(1.48) > 1: the printed scheme grows
    rho_printed = max(abs(complex(ev)) for ev in printed.subs({Om: 1, S.dt: 1}).eigenvals())
    rho_derived = max(abs(complex(ev)) for ev in derived.subs({Om: 1, S.dt: 1}).eigenvals())
    assert abs(rho_printed - 1.48**0.5) < 1e-12
    assert abs(rho_derived - 1) < 1e-12
    # consistency of the printed velocity row: v(dt) - A21 u0 - A22 v0 for free vibration
    h, w = S.dt, S.omega
    u0, v0 = S.u0, S.v0
    exact_v = -u0 * w * sp.sin(w * h) + v0 * sp.cos(w * h)
    for A, order in ((printed, 2), (derived, 3)):
        tau = exact_v - (A[1, 0] * u0 + A[1, 1] * v0).subs(Om, w * h)
        series = sp.series(tau, h, 0, order + 1).removeO()
        lowest = min(sp.Poly(sp.expand(series), h).monoms())[0]
        assert lowest == order  # printed: tau_v ~ dt^2 (first order); derived: ~ dt^3
    e = next(e for e in ERRATA if e.id == "eq12-A22")
    assert "1.2166" in e.evidence and e.item == "eq12"


def test_spectral_radius_condition_is_not_sufficient():
    """Erratum sec4-spectral-radius, exactly: the Newmark member beta = 0, gamma = 1/2 at Omega = 2 has
    rho(A) = 1 with a defective eigenvalue -1, and A**n grows as n; the trapezoidal rule at the same
    Omega has distinct eigenvalues on the circle."""
    e = next(e for e in ERRATA if e.id == "sec4-spectral-radius")
    assert e.item == "spectral_radius_stability" and "semisimple" in e.correct
    from postint.symbolic.methods import derive as derive_any

    newmark = derive_any(METHODS["newmark"])
    A = newmark.A.subs({S.xi: 0, S.beta: 0, S.gamma: sp.Rational(1, 2), Om: 2})
    A = A.applyfunc(sp.simplify)
    assert A == sp.Matrix([[-1, S.dt], [0, -1]])
    x = sp.Symbol("x")
    assert sp.factor(A.charpoly(x).as_expr()) == (x + 1) ** 2
    assert len(A.eigenvects()[0][2]) == 1  # one eigenvector for the double eigenvalue: a Jordan block
    n = 7
    assert A**n == (-1) ** n * sp.Matrix([[1, -n * S.dt], [0, 1]])
    trap = derive_any(METHODS["trapezoidal"]).A.subs({S.xi: 0, Om: 2})
    ev = trap.eigenvals()
    assert len(ev) == 2 and all(sp.simplify(sp.Abs(v) - 1) == 0 for v in ev)
