"""Two states: the quadratic characteristic polynomial ``c2 x**2 + c1 x + c0`` in ``w = Omega**2``, exactly.

Undamped, the coefficients of a two-state method's characteristic polynomial
(the resonance polynomial of eqs. 28-29) are even in ``Omega``: polynomials in
``w = Omega**2``. With ``c2 > 0`` both roots lie in the closed unit disk iff
(Schur-Cohn) ``c2 - c0 >= 0``, ``P(1) = c2 + c1 + c0 >= 0`` and
``P(-1) = c2 - c1 + c0 >= 0``; ``c2 - c0 = c2 (1 - det A)`` measures the
algorithmic dissipation. A root on the circle is harmful only as a double
eigenvalue ``+-1`` of an ``A`` that is not ``+-I`` there (a Jordan block:
linear growth).

From these: :func:`windows`, the exact set of ``w > 0`` where a member is
stable (intervals with their ends decided, the stability limit of
:func:`postint.symbolic.analysis.stability.stability` is the end of the first);
:func:`stable_set`, the exact set of one parameter's values for which a family
is unconditionally stable (a one-parameter cylindrical decomposition, deciding
where :mod:`.family_stability` refuses: ``+-1`` multiple roots along a curve,
as in every family with ``det A = 1``); :func:`radius_at_infinity`, ``lim rho``.
Signs at algebraic points are exact (a zero is decided by the minimal
polynomial, a nonzero sign at 60-80 digits).
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic import symbols as S

#: ``w = Omega**2``
W = sp.Symbol("w", positive=True)

#: the Schur-Cohn polynomials of :func:`polynomials`, in order
NAMES = ("c2", "c2 - c0", "P(1)", "P(-1)")


def polynomials(c2, c1, c0) -> tuple:
    """``(c2, c2 - c0, P(1), P(-1))``: each must be ``>= 0`` (``c2 > 0``) for both roots in the closed disk."""
    return (sp.expand(c2), sp.expand(c2 - c0), sp.expand(c2 + c1 + c0), sp.expand(c2 - c1 + c0))


def in_w(expr: sp.Expr) -> sp.Expr:
    """An expression even in ``Omega`` written in ``w = Omega**2``."""
    e = sp.expand(expr)
    if any(m[0] % 2 for m in sp.Poly(e, S.Omega).monoms()):
        raise ValueError("odd power of Omega in an undamped stability polynomial")
    return sp.expand(e.subs(S.Omega, sp.sqrt(W)))


# --- exact signs at algebraic points ------------------------------------------------------


def vanishes_at(poly: sp.Expr, root) -> bool:
    """Exact: the polynomial ``poly(w)`` vanishes at the algebraic number ``root``."""
    if sp.Poly(poly, W).is_zero:
        return True
    mp = sp.minimal_polynomial(root, W)
    return sp.rem(sp.Poly(poly, W), sp.Poly(mp, W)).is_zero


def sign_value(v) -> int:
    """Exact sign of an algebraic number (numeric at 80 digits unless it is exactly 0)."""
    v = sp.sympify(v)
    if v.is_Rational:
        return int(sp.sign(v))
    x = sp.N(v, 80)
    if abs(x) > sp.Float("1e-60"):
        return 1 if x > 0 else -1
    if sp.minimal_polynomial(v, sp.Symbol("x")) == sp.Symbol("x"):
        return 0
    raise ValueError("could not decide the sign of an algebraic number")


def sign_at(poly: sp.Expr, root) -> int:
    """Exact sign of ``poly(w)`` at the algebraic number ``root``."""
    if vanishes_at(poly, root):
        return 0
    v = sp.N(sp.Poly(poly, W).eval(root), 60)
    if abs(v) < sp.Float("1e-45"):
        raise ValueError("could not decide a sign at an algebraic point")
    return 1 if v > 0 else -1


def between(lo, hi):
    """A rational strictly between two algebraic numbers (``hi = None``: above ``lo``)."""
    if hi is None:
        return sp.Integer(int(sp.floor(sp.N(lo, 30))) + 1)
    for digits in (3, 6, 12, 24):
        q = sp.nsimplify(sp.N((lo + hi) / 2, digits + 5), rational=True)
        if bool(lo < q) and bool(q < hi):
            return q
    raise ValueError("could not separate two roots")


def scalar_at(A: sp.Matrix, x0, root) -> bool:
    """Exact: ``A = x0 I`` at ``w = root`` (``A`` undamped, in ``Omega`` and ``dt``; ``dt`` drops out)."""
    for e in A.subs(S.dt, 1) - x0 * sp.eye(A.shape[0]):
        num = sp.numer(sp.cancel(sp.together(e)))
        if not vanishes_at(in_w(num), root):
            return False
    return True


# --- where a member is stable, and where a family is --------------------------------------


def _merge(pieces: list) -> list:
    """Maximal runs of good pieces ``(kind, lo, hi, good)`` (``kind`` "open" or "point", in order) as
    ``{"lo", "hi", "lo_closed", "hi_closed"}``: closed at an end that is a good point."""
    out, cur = [], None
    for kind, lo, hi, good in pieces:
        if good:
            if cur is None:
                cur = {"lo": lo, "lo_closed": kind == "point"}
            cur["hi"], cur["hi_closed"] = hi, kind == "point"
        elif cur is not None:
            out.append(cur)
            cur = None
    if cur is not None:
        out.append(cur)
    return out


def windows(c2, c1, c0, A: sp.Matrix | None = None) -> list:
    """The set of ``w = Omega**2 > 0`` where ``rho(A) <= 1`` (non-defective), as intervals.

    ``c2, c1, c0`` polynomials in ``w`` with numeric coefficients. The positive
    roots of the Schur-Cohn polynomials split ``w > 0`` into open intervals, each
    decided at a rational point inside it, and the roots themselves are decided
    exactly (a double eigenvalue ``+-1`` with ``A != +-I`` grows linearly:
    unstable; without ``A`` such a point counts as unstable). Returns
    ``[{"lo", "hi", "lo_closed", "hi_closed"}]``, exact values, ``hi = None``
    for an unbounded window; ``w = 0`` itself is excluded.
    """
    J = dict(zip(NAMES, polynomials(c2, c1, c0)))
    roots = set()
    for p in J.values():
        P = sp.Poly(p, W)
        if not P.is_zero and P.degree() > 0:
            roots.update(r for r in P.real_roots() if r > 0)
    roots = sorted(roots, key=lambda r: sp.N(r, 40))

    def ok_at_rational(x) -> bool:
        v = {k: p.subs(W, x) for k, p in J.items()}
        return bool(v["c2"] > 0) and all(bool(v[k] >= 0) for k in NAMES[1:])

    def ok_at_root(r) -> bool:
        sg = {k: sign_at(p, r) for k, p in J.items()}
        if sg["c2"] <= 0 or any(sg[k] < 0 for k in NAMES[1:]):
            return False
        for key, x0 in (("P(1)", 1), ("P(-1)", -1)):
            # a double eigenvalue x0 (P(x0) = 0, det A = 1) is harmless only where A = x0 I
            if sg[key] == 0 and sg["c2 - c0"] == 0 and (A is None or not scalar_at(A, x0, r)):
                return False
        return True

    pieces = []  # (kind, lo, hi, stable): open intervals, and (r, r) for the roots
    edges = [sp.Integer(0)] + roots
    for i, lo in enumerate(edges):
        hi = edges[i + 1] if i + 1 < len(edges) else None
        pieces.append(("open", lo, hi, ok_at_rational(between(lo, hi))))
        if hi is not None:
            pieces.append(("point", hi, hi, ok_at_root(hi)))
    # a window opens at a good piece after a bad one: closed if that piece is a point, open if it
    # is an interval (its left edge is a bad point, or w = 0, which is excluded)
    out = _merge(pieces)
    for wdw in out:
        if wdw["hi"] is None:
            wdw["hi_closed"] = False
    return out


def limit(wins: list):
    """``(stable for every w > 0, the largest w up to which it is stable)`` from :func:`windows`."""
    if wins and wins[0]["lo"] == 0 and wins[0]["hi"] is None:
        return True, sp.oo
    return False, wins[0]["hi"] if wins and wins[0]["lo"] == 0 else sp.Integer(0)


def stable_set(c2, c1, c0, param: sp.Symbol, A: sp.Matrix | None = None) -> list:
    """The values of one parameter for which the member is unconditionally stable (exact).

    ``c2, c1, c0`` polynomials in ``w`` and ``param``. A one-parameter
    cylindrical decomposition: the stable set can change only where, for some
    Schur-Cohn polynomial, the leading or trailing coefficient in ``w`` or the
    discriminant vanishes; every open interval between those values is decided
    at a rational point inside it and every such value itself, each by
    :func:`windows`. Returns ``[{"lo", "hi", "lo_closed", "hi_closed"}]``
    (exact values, ``None`` where unbounded; a point has ``lo == hi``).
    """
    J = polynomials(c2, c1, c0)
    crit = set()
    for p in J:
        P = sp.Poly(p, W)
        if P.is_zero:
            continue
        while P.coeff_monomial(1) == 0:  # strip factors w (a root at w = 0 does not matter)
            P = sp.Poly(sp.cancel(P.as_expr() / W), W)
        cands = [P.LC(), P.TC()]
        if P.degree() >= 2:
            cands.append(sp.discriminant(P.as_expr(), W))
        for c in cands:
            c = sp.expand(c)
            if c.has(param):
                crit.update(r for r in sp.Poly(c, param).real_roots())
    crit = sorted(crit, key=lambda r: sp.N(r, 40))

    def stable_at(v) -> bool:
        if not v.is_Rational:
            return not unstable_somewhere(v)
        sub = {param: v}
        polys = [sp.expand(c.subs(sub)) for c in (c2, c1, c0)]
        if sp.Poly(polys[0], W).is_zero:
            return False
        wins = windows(*polys, A.subs(sub) if A is not None else None)
        return len(wins) == 1 and wins[0]["lo"] == 0 and wins[0]["hi"] is None

    def unstable_somewhere(v) -> bool:
        # an irrational critical value: certify instability by an exact negative sign
        # of a Schur-Cohn polynomial at a rational w (or c2 <= 0); else give up honestly
        Jv = [sp.expand(p.subs(param, v)) for p in J]
        for x in [sp.Rational(j, 4) for j in range(1, 40)] + [sp.Integer(10) ** j for j in range(1, 13)]:
            if sign_value(Jv[0].subs(W, x)) <= 0:
                return True
            if any(sign_value(p.subs(W, x)) < 0 for p in Jv[1:]):
                return True
        raise NotImplementedError(f"cannot decide stability exactly at the irrational value {param} = {v}")

    pieces = []
    edges = [None] + crit + [None]
    for i in range(len(edges) - 1):
        lo, hi = edges[i], edges[i + 1]
        if lo is None and hi is None:
            x = sp.Integer(0)
        elif lo is None:
            x = sp.Integer(int(sp.floor(sp.N(hi, 30))) - 1)
        else:
            x = between(lo, hi)
        pieces.append(("open", lo, hi, stable_at(x)))
        if hi is not None:
            pieces.append(("point", hi, hi, stable_at(hi)))
    return _merge(pieces)


def radius_at_infinity(c2, c1, c0, var: sp.Symbol):
    """``lim rho`` as ``var -> oo`` (``Omega`` or ``w``) of numeric coefficients, from their leading terms.

    ``oo`` where the leading coefficient of ``x**2`` loses degree (an eigenvalue grows without bound).
    """
    n = max(sp.degree(c, var) for c in (c2, c1, c0))
    lead = [sp.Poly(c, var).coeff_monomial(var**n) for c in (c2, c1, c0)]
    if lead[0] == 0:
        return sp.oo
    roots = sp.Poly(lead[0] * S.x**2 + lead[1] * S.x + lead[2], S.x).all_roots()
    return sp.nsimplify(max((sp.Abs(r) for r in roots), key=lambda v: float(v)))
