"""The first-order structure of a coupled pair ``(x, x')`` of unknowns (PI3: ``u_{n+1}, v_{n+1}``),
and of a whole step of state ``(u, v)`` (:func:`first_order_form`).

With ``F = [[0, I], [-M^-1 K, -M^-1 C]]`` the rows are, up to an invertible numeric
combination ``S``, those of ``diag(M) T Q(dt F)`` for a quadratic ``Q(z) = 1 + q1 z + q2 z**2``
and ``T = [[I, 0], [M^-1 C, I]]``, namely
``[(M - q2 dt**2 K) x + (q1 M - q2 dt C) x', (dt C - q1 dt**2 K) x + (M - q2 dt**2 K) x']``
(the extra factor ``T`` removes the products ``M^-1 C M^-1 K`` that ``F**2`` has, so that the
rows stay linear in M, C, K). :func:`first_order` solves exactly for ``S``, ``q1``, ``q2``.
Then ``Q(z) = (1 - theta1 z)(1 - theta2 z)`` with ``theta`` the roots of
``theta**2 + q1 theta + q2 = 0``, and by partial fractions
``Q(dt F)^-1 = (theta1 (I - theta1 dt F)^-1 - theta2 (I - theta2 dt F)^-1) / (theta1 - theta2)``
(polynomials in the one matrix ``F`` commute: this holds for matrices, not only for one degree
of freedom). Each factor reduces to one ``N x N`` system,
``(M + theta dt C + theta**2 dt**2 K) w = s1 + theta s2`` with ``s = S b`` the combined
right-hand sides, and the solution is ``x = (theta1 w1 - theta2 w2)/(theta1 - theta2)``,
``x' = (w1 - w2)/(theta1 - theta2)`` (the terms in ``M^-1`` cancel). For complex conjugate
roots (PI3: ``Q = 1 - z/2 + z**2/12``, the (2,2) Pade denominator of ``exp(z)``,
``theta = (3 +- i sqrt(3))/12``) and real data ``w2 = conj(w1)``: one complex factorisation and
one complex solve per step, ``x = Im(theta1 w1)/Im(theta1)``, ``x' = Im(w1)/Im(theta1)`` (Song,
Eisentraeger & Zhang 2022 factor Pade-type schemes this way). Real distinct roots: two real
factorisations and solves. The plan (:mod:`postint.symbolic.matrix_form.plan`, step 3) takes
this split for a coupled block of two unknowns.
"""

from __future__ import annotations

from postint.symbolic.matrix_form.field import Field, _tidy
from postint.symbolic.matrix_form.form import MatrixForm


def _first_order_target(tau: int) -> list:
    """The rows of ``diag(M) T**tau Q(dt F)`` on the scaled ``(x, x')`` (module docstring):
    per row, unknown and matrix, the entry as ``(constant, q1 coefficient, q2
    coefficient)``. Row 1 ``[(M - q2 K), (q1 M - q2 C)]``, row 2
    ``[(tau C - q1 K), (M + (tau - 1) q1 C - q2 K)]`` (``dt`` powers in the triples); with
    ``tau = 0`` it is linear in M, C, K only for ``q2 = 0``."""
    z = (0, 0, 0)
    return [
        [[(1, 0, 0), z, (0, 0, -1)], [(0, 1, 0), (0, 0, -1), z]],
        [[z, (tau, 0, 0), (0, -1, 0)], [(1, 0, 0), (0, tau - 1, 0), (0, 0, -1)]],
    ]


def first_order(F: Field, L: list, R: list | None = None, tau: int = 1) -> dict | None:
    """``S``, ``Q`` (and ``P``) with ``S L = diag(M) T**tau Q(dt F)`` (and, with the same
    ``S``, ``S R = diag(M) T**tau P(dt F)``), exactly in the field ``F``.

    ``L`` (and ``R``): 2 x 2 lists of triples of ``F`` elements, rows by columns
    ``(x, x')``. Returns ``{"S": 2 x 2, "Q": [1, q1, q2], "P": [1, p1, p2] or None}``
    (``P`` None when ``R`` has not that form with the same ``S``), or None if no
    invertible ``S`` gives ``L`` that form.
    """
    target = _first_order_target(tau)

    def equations(X, offset, n):
        # unknowns: s00 s01 s10 s11, then (q1, q2) at offset; n unknowns in all
        eqs = []
        for i in range(2):
            for j in range(2):
                for c in range(3):
                    row = [F.zero] * (n + 1)
                    for k in range(2):
                        row[2 * i + k] = X[k][j][c]
                    const, a1, a2 = target[i][j][c]
                    row[offset] = F(-a1)
                    row[offset + 1] = F(-a2)
                    row[n] = F(const)
                    eqs.append(row)
        if tau == 0:
            row = [F.zero] * (n + 1)
            row[offset + 1] = F.one
            eqs.append(row)
        return eqs

    sol = F.solve(equations(L, 4, 6), 6)
    if sol is None:
        return None
    S_ = [sol[0:2], sol[2:4]]
    if F.is_zero(F.det(S_)):
        return None
    out = {"S": S_, "Q": [F.one, sol[4], sol[5]], "P": None}
    if R is not None:
        both = F.solve([r[:6] + [F.zero, F.zero] + r[6:] for r in equations(L, 4, 6)] + equations(R, 6, 8), 8)
        if both is not None:
            out["P"] = [F.one, both[6], both[7]]
    return out



def first_order_form(mf: MatrixForm) -> tuple:
    """The whole step as ``Q(dt F) y_{n+1} = P(dt F) y_n + loads`` if it is one (a method of
    state ``(u, v)`` without intermediates): ``({"S", "Q", "P"} in SymPy, tau)``, or
    ``(None, None)``. ``tau`` is 1 when the rows carry the factor ``T`` (a quadratic ``Q``)."""
    exprs = [a for row in mf.rows for part in (row.lhs, row.rhs) for t in part.values() for a in t]
    F = Field(exprs)
    z3 = (F.zero,) * 3
    conv = lambda t: tuple(F(a) for a in t)  # noqa: E731
    L = [[conv(row.lhs.get(v, z3)) if v in row.lhs else z3 for v in mf.unknowns] for row in mf.rows]
    R = [[conv(row.rhs.get(v, z3)) if v in row.rhs else z3 for v in mf.knowns] for row in mf.rows]
    for tau in (1, 0):
        got = first_order(F, L, R, tau)
        if got is not None:
            back = lambda xs: None if xs is None else [_tidy(F.sympy(a)) for a in xs]  # noqa: E731
            return {"S": [back(r) for r in got["S"]], "Q": back(got["Q"]), "P": back(got["P"])}, tau
    return None, None
