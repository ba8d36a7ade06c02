"""Which postintegration members step as a Padé ``[M/M]`` expansion does (the design space's
open question: PI3 is the ``[2/2]`` step; what gives ``[3/3]`` and ``[4/4]``?).

Undamped and unforced, a member's ``A`` depends on its rules only through the *moments*
of the interpolant's basis: with ``u(s) = sum_k y_k H_k(s)`` (data ``y = (u_n, dt v_n,
dt**2 a_n, u_{n+1}, dt v_{n+1}, dt**2 a_{n+1})`` for the quintic Hermite, the nodal
accelerations from the equation of motion), ``D_n`` needs
``d_k = sum_i w_i^D (1 - s_i) H_k(s_i)`` and ``V_n`` needs ``w_k = sum_i w_i^V H_k(s_i)``
(eqs. 17-21). :func:`moment_conditions` writes ``A == R_MM(Z)`` as polynomial equations
in those 12 numbers, whatever the rules, their nodes and their number; a Gröbner basis
decides them exactly (:func:`moment_solutions`).

Found (tests/test_pade_members.py checks each through the derivation engine):

- ``M = 3``: exactly one moment vector. ``V``: the exact integrals (any rule of degree 5,
  ``gauss_legendre(3)``); ``D``: the exact ``(1 - s)``-moments of ``1, s, ..., s**4`` but
  ``1/40`` for ``s**5`` (exact: ``1/42``). :func:`member` realises it with 6 equally
  spaced nodes and signed weights; the derived ``A`` equals ``pade_33``'s exactly,
  damping included. No rule with positive weights on [0, 1] has these moments (their
  3-node Gauss rule has a node at 1.28), and none with at most 3 nodes at all (the
  3-node solution of the 6 moment equations is that Gauss rule, unique).
- ``M = 4``: no quintic Hermite member (the Gröbner basis is ``[1]``), with any rules and
  any number of nodes; the cubic Hermite and the linear interpolant have ``A`` with a
  denominator of degree at most 4 in ``Omega`` (their step matrix is affine in
  ``Omega**2``), ``[4/4]``'s (and ``[3/3]``'s) in lowest terms has degree 8 (6).
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic.methods.interpolants import QuinticHermite
from postint.symbolic.methods.pade import pade_coefficients
from postint.symbolic.methods.postintegration import SAMPLED, Scheme
from postint.symbolic.methods.quadrature import Rule, gauss_legendre

Omega = sp.Symbol("Omega", positive=True)
#: the 12 moments: D's d1..d6 and V's w1..w6, in the order of the quintic Hermite's data
D_MOMENTS = sp.symbols("d1:7")
V_MOMENTS = sp.symbols("w1:7")


def quintic_basis(s: sp.Symbol) -> list:
    """The quintic Hermite basis ``H_k(s)`` for the data ``(u_0, u_0', u_0'', u_1, u_1', u_1'')``."""
    c = sp.symbols("_c0:6")
    y = sp.symbols("_y0:6")
    p = sum(ci * s**i for i, ci in enumerate(c))
    at = lambda k, x: sp.diff(p, s, k).subs(s, x)  # noqa: E731
    sol = sp.solve([at(0, 0) - y[0], at(1, 0) - y[1], at(2, 0) - y[2], at(0, 1) - y[3], at(1, 1) - y[4], at(2, 1) - y[5]],
                   c, dict=True)[0]
    P = sp.expand(p.subs(sol))
    return [sp.expand(P.coeff(yk)) for yk in y]


def moment_amplification() -> sp.Matrix:
    """Undamped ``A`` of a quintic Hermite member in ``(u, dt v)`` as a function of the moments."""
    u0, V0, u1, V1 = sp.symbols("_u0 _V0 _u1 _V1")
    data = [u0, V0, -Omega**2 * u0, u1, V1, -Omega**2 * u1]  # dt**2 a = -Omega**2 u
    e1 = u1 - (u0 + V0 - Omega**2 * sum(m * x for m, x in zip(D_MOMENTS, data)))
    e2 = V1 - (V0 - Omega**2 * sum(m * x for m, x in zip(V_MOMENTS, data)))
    sol = sp.solve([e1, e2], [u1, V1], dict=True)[0]
    return sp.Matrix(2, 2, lambda i, j: sp.diff([sol[u1], sol[V1]][i], [u0, V0][j]))


def pade_amplification(m: int) -> sp.Matrix:
    """``R_MM(Z)``, undamped, in ``(u, dt v)``: ``Z = [[0, 1], [-Omega**2, 0]]``."""
    p, q = pade_coefficients(m)
    Z = sp.Matrix([[0, 1], [-Omega**2, 0]])
    P = sum((c * Z**k for k, c in enumerate(p)), sp.zeros(2))
    Q = sum((c * Z**k for k, c in enumerate(q)), sp.zeros(2))
    return (Q.inv() * P).applyfunc(sp.cancel)


def moment_conditions(m: int) -> list:
    """Polynomial equations in the 12 moments: ``A(Omega) == R_MM(Omega)`` identically."""
    A, R = moment_amplification(), pade_amplification(m)
    eqs = []
    for i in range(2):
        for j in range(2):
            n1, d1 = sp.fraction(sp.together(A[i, j]))
            n2, d2 = sp.fraction(R[i, j])
            eqs += sp.Poly(sp.expand(n1 * d2 - n2 * d1), Omega).coeffs()
    return eqs


def moment_solutions(m: int) -> list:
    """The reduced Gröbner basis of :func:`moment_conditions` (``[1]``: no member)."""
    return list(sp.groebner(moment_conditions(m), *(D_MOMENTS + V_MOMENTS), order="lex").exprs)


def d_rule(d: list, nodes: tuple) -> Rule:
    """A rule for ``D`` with the moments ``d`` (of the quintic basis) at the given nodes
    (six distinct, below 1): its weights solve ``sum_i w_i (1 - s_i) s_i**j = L(s**j)``."""
    s = sp.Symbol("s")
    H = quintic_basis(s)
    T = sp.Matrix(6, 6, lambda k, j: sp.Poly(H[k], s).coeff_monomial(s**j))
    mono = T.solve(sp.Matrix(d))  # L(s**j)
    W = sp.Matrix(6, len(nodes), lambda j, i: (1 - nodes[i]) * nodes[i] ** j).solve(mono)
    return Rule("pade33_d(" + ", ".join(map(str, nodes)) + ")", tuple(nodes), tuple(W))


def member(m: int = 3) -> Scheme:
    """The postintegration member whose ``A`` is the ``[M/M]`` step (M = 3 only; see the
    module docstring for M = 4). Raises ``ValueError`` where none exists."""
    G = moment_solutions(m)
    if G == [1]:
        raise ValueError(f"no quintic Hermite member steps as [{m}/{m}] (the moment conditions are inconsistent)")
    values = sp.solve(G, D_MOMENTS + V_MOMENTS, dict=True)
    if len(values) != 1 or set(values[0]) != set(D_MOMENTS + V_MOMENTS):
        raise ValueError(f"[{m}/{m}]: the moments are not unique: {values}")
    d = [values[0][k] for k in D_MOMENTS]
    nodes = tuple(sp.Rational(i, 6) for i in range(6))
    return Scheme(f"quintic_pade{m}{m}", QuinticHermite(), rule_d=d_rule(d, nodes), rule_v=gauss_legendre(3),
                  forcing=SAMPLED, description=f"quintic Hermite member whose A is the [{m}/{m}] Pade step")
