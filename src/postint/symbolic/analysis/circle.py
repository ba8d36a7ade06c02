"""Where the roots of the characteristic polynomial leave the closed unit disk (stability, n states).

The undamped method is stable at ``Omega`` when every root of ``P(x, Omega) =
det(x I - A)`` (cleared) lies in the closed unit disk and none on the circle is
defective. Roots move continuously with ``Omega``; they can cross the unit
circle only where ``P`` has a root ``x`` with ``|x| = 1``. For real
coefficients ``conj(x) = 1/x`` is then a root too, so ``x`` is a common root of
``P`` and its reciprocal ``P*(x) = x**n P(1/x)``: the resultant
``Res_x(P, P*)`` vanishes. Factor by factor (``F`` irreducible):

* ``F`` not self-reciprocal: the boundary candidates are the zeros of
  ``Res_x(F, F*)`` (not identically zero, as ``gcd(F, F*) = 1``); between them
  no root is on the circle, so the strict Schur-Cohn test decides;
* ``F`` self-reciprocal (``F* = +-F``; the roots come in pairs ``x, 1/x``): all
  roots are in the closed disk iff all are on the circle; they leave it only
  through a double root, at a zero of the discriminant. On the circle iff
  ``F = x**m G(x + 1/x)`` with ``G`` having ``m`` real roots in ``[-2, 2]``
  (Sturm).

Zeros of the leading coefficient (a root through infinity) and ``Omega`` where
``+-1`` is a multiple root (possibly defective: linear growth) are candidates
as well. The positive real zeros of all candidates split ``Omega > 0`` into
intervals; each is decided at a rational point, exactly (rational arithmetic,
or the number field of ``A``'s constants, where signs of algebraic numbers are
evaluated at 60 digits and the candidates come from the norm over ``QQ``).
"""

from __future__ import annotations

import mpmath
import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.analysis import characteristic as ch

Omega, x, xi, dt = S.Omega, S.x, S.xi, S.dt
_w = sp.Symbol("w", positive=True)
_y = sp.Symbol("y")
_t = sp.Symbol("t")

#: digits for the signs of algebraic numbers and for ordering distinct algebraic edges
DIGITS = 60


class NotDecided(Exception):
    """The exact scan does not apply (parameters, a repeated factor on the circle, ...)."""


# --- exact signs --------------------------------------------------------------------------


def _sign(v, dom) -> int:
    """The sign of a domain element (exact in ``QQ``; a number field: exact zero test, then 60 digits)."""
    if dom.is_ZZ or dom.is_QQ:
        return int(v > 0) - int(v < 0)
    if v == dom.zero:
        return 0
    val = dom.to_sympy(v)
    for digits in (DIGITS, 4 * DIGITS):
        num = sp.N(val, digits)
        if abs(num) > sp.Float(10) ** (10 - digits):
            return 1 if num > 0 else -1
    raise NotDecided(f"sign of {val} not resolved at {4 * DIGITS} digits")


def _strip(a: list, dom) -> list:
    while a and a[0] == dom.zero:
        a = a[1:]
    return a


def _strictly_inside(coeffs: list, dom) -> bool:
    """All roots of ``sum(coeffs[k] x**(m-k))`` (real, highest first) in the open unit disk (Schur-Cohn).

    With ``|a_m| > |a_0|``, ``g = a_m f - a_0 f*`` has the zeros of ``a_m f``
    inside the disk (Rouche, ``|f*| = |f|`` on the circle) and ``g(0) = 0``, so
    ``f`` has all ``m`` roots inside iff ``g/x`` (degree ``m - 1``) has all of
    its roots inside; ``|a_m| <= |a_0|`` means the product of the roots has
    modulus ``>= 1``.
    """
    a = _strip(list(coeffs), dom)
    while len(a) > 1:
        am, a0 = a[0], a[-1]
        if _sign(am * am - a0 * a0, dom) <= 0:
            return False
        rev = a[::-1]
        g = [am * ai - a0 * ri for ai, ri in zip(a, rev)]
        a = _strip(g[:-1], dom)
    return True


def _horner(a: list, at, dom):
    out = dom.zero
    for c in a:
        out = out * at + c
    return out


def _rem(a: list, b: list, dom) -> list:
    a = _strip(list(a), dom)
    inv = dom.one / b[0]
    while len(a) >= len(b) and a:
        c = a[0] * inv
        a = _strip([ai - c * bi for ai, bi in zip(a, b + [dom.zero] * (len(a) - len(b)))], dom)
    return a


def _sturm_count(G: list, lo, hi, dom) -> int:
    """Distinct real roots of ``G`` (coefficients highest first, over a field) in ``[lo, hi]``, exact signs."""
    m = len(G) - 1
    seq = [G, [c * (m - k) for k, c in enumerate(G[:-1])]]
    while len(seq[-1]) > 1:
        r = _rem(seq[-2], seq[-1], dom)
        if not r:
            break
        seq.append([-c for c in r])

    def changes(at):
        signs = [_sign(_horner(p, at, dom), dom) for p in seq]
        signs = [v for v in signs if v != 0]
        return sum(1 for a, b in zip(signs, signs[1:]) if a != b)

    count = changes(lo) - changes(hi)
    if _sign(_horner(G, lo, dom), dom) == 0:
        count += 1
    return count


def _all_on_circle(a_desc: list, dom) -> bool:
    """A self-reciprocal polynomial (even degree ``2m``) has all its roots on ``|x| = 1``.

    ``x**(-m) f(x) = G(x + 1/x)``, ``G(y) = a_m + sum_j a_(m+j) D_j(y)``,
    ``D_j(x + 1/x) = x**j + x**(-j)`` (``D_0 = 2``, ``D_1 = y``,
    ``D_(j+1) = y D_j - D_(j-1)``); ``|x| = 1`` iff ``y`` is real in ``[-2, 2]``.
    """
    a = list(reversed(a_desc))  # ascending
    deg = len(a) - 1
    if deg % 2:
        raise NotDecided("self-reciprocal factor of odd degree > 1")
    m = deg // 2
    zero, one = dom.zero, dom.one
    D = [[one * 2], [one, zero]]  # descending in y
    for _ in range(2, m + 1):
        yD = D[-1] + [zero]
        prev = [zero] * (len(yD) - len(D[-2])) + D[-2]
        D.append([p - q for p, q in zip(yD, prev)])
    G = [zero] * (m + 1)
    for j in range(0, m + 1):
        coeff = a[m] if j == 0 else a[m + j]
        Dj = D[j] if j > 0 else [one]
        Dj = [zero] * (m + 1 - len(Dj)) + Dj
        G = [g + coeff * c for g, c in zip(G, Dj)]
    G = _strip(G, dom)
    return _sturm_count(G, dom.convert(-2), dom.convert(2), dom) == m


# --- factors and candidate polynomials ---------------------------------------------------


def _reciprocal(F: sp.Poly) -> sp.Poly:
    cs = ch.x_coeffs(F)  # ascending
    expr = sp.Add(*[c * x ** (len(cs) - 1 - k) for k, c in enumerate(cs)])
    return sp.Poly(expr, *F.gens, domain=F.domain)


def _in_var(g, var, even: bool, dom) -> sp.Poly:
    """A polynomial in ``Omega`` as one in ``var`` (``w = Omega**2`` when every power is even)."""
    g = sp.Poly(sp.expand(g.as_expr() if isinstance(g, sp.Poly) else sp.sympify(g)), Omega, domain=dom)
    if not even:
        return g
    terms = {}
    for (k,), c in g.rep.to_dict().items():
        if k % 2:
            raise NotDecided("odd power of Omega in a polynomial of an even characteristic polynomial")
        terms[(k // 2,)] = c
    return sp.Poly.from_dict(terms, var, domain=dom) if terms else sp.Poly(0, var, domain=dom)


def _norm(g: sp.Poly, dom) -> sp.Poly:
    """A polynomial over ``QQ`` whose roots include those of ``g`` (``g`` itself over ``QQ``; over a
    number field ``QQ(theta)``: the resultant with the minimal polynomial of ``theta``)."""
    if dom.is_ZZ or dom.is_QQ:
        return sp.Poly(g.as_expr(), g.gens[0], domain="QQ")
    var = g.gens[0]
    mod = [sp.QQ(c) for c in dom.mod.to_list()]
    m_t = sp.Poly(mod, _t, domain="QQ")
    expr = 0
    for (k,), a in g.rep.to_dict().items():
        coords = [sp.QQ(c) for c in a.to_list()]
        expr += sp.Poly(coords, _t, domain="QQ").as_expr() * var**k
    return sp.Poly(sp.resultant(sp.Poly(expr, _t, var, domain="QQ"), sp.Poly(m_t.as_expr(), _t, var, domain="QQ"), _t).as_expr(), var, domain="QQ")


class Edge:
    """A positive real root of an irreducible ``h`` over ``QQ``: exact value, ordered at 60 digits."""

    def __init__(self, h: sp.Poly, index: int, value: sp.Expr):
        self.h, self.index, self.value = h, index, value
        self.num = sp.N(value, DIGITS)

    def below(self, r) -> bool:
        """``self < r`` for a rational ``r``, exactly (Sturm count of ``h`` up to ``r``)."""
        if self.h.degree() == 1:
            return bool(self.value < r)
        return self.h.count_roots(None, r) >= self.index + 1

    def key(self):
        return (sp.default_sort_key(self.h.as_expr()), self.index)


def _edges(polys: list) -> list:
    """The distinct positive real roots of ``polys`` (over ``QQ``), sorted."""
    found = {}
    for g in polys:
        if g.is_zero or g.degree() < 1:
            continue
        for h, _k in g.factor_list()[1]:
            if h.degree() < 1:
                continue
            h = h.monic() if h.domain.is_Field else h
            roots = h.real_roots()
            for i, r in enumerate(roots):
                if bool(r > 0):
                    e = Edge(h, i, r)
                    found.setdefault(e.key(), e)
    edges = sorted(found.values(), key=lambda e: e.num)
    for a, b in zip(edges, edges[1:]):
        if abs(a.num - b.num) <= sp.Float(10) ** (10 - DIGITS) * (1 + abs(b.num)):
            raise NotDecided("two boundary candidates not separated at 60 digits")
    return edges


def _rational_between(lo, hi, even: bool):
    """A rational ``r`` in Omega with ``lo < r**2 < hi`` (``w`` edges) or ``lo < r < hi``; ``hi=None``: unbounded."""
    def ok(r):
        v = r * r if even else r
        return (lo is None or lo.below(v)) and (hi is None or not hi.below(v) and v != hi.value)

    if hi is None:
        base = 1 if lo is None else int(mpmath.ceil(mpmath.sqrt(lo.num) if even else lo.num)) + 1
        r = sp.Integer(base)
        if not ok(r):
            raise NotDecided("no test point beyond the last boundary candidate")
        return r
    a = sp.Integer(0) if lo is None else lo.num
    b = hi.num
    if even:
        a, b = sp.sqrt(a), sp.sqrt(b)
    for digits in (15, 30, DIGITS):
        mid = (sp.N(a, digits) + sp.N(b, digits)) / 2
        r = sp.nsimplify(mid, rational=True, tolerance=abs(sp.N(b - a, digits)) / 8)
        if r > 0 and ok(r):
            return r
    raise NotDecided("could not separate two boundary candidates by a rational point")


def boundary_factors(d):
    """``(P, factors [(F, k, self_reciprocal)], boundary candidates)`` of the undamped ``P``.

    The candidates are expressions in ``Omega`` (and a family's parameters): the
    leading coefficient (a root through infinity), ``Res_x(F, F*)`` of each
    factor that is not self-reciprocal, the discriminant of each one that is.
    """
    P = ch.char_poly(d, False)
    facs = []
    cands = [ch.x_coeffs(P)[-1]]  # leading coefficient: a root through oo
    for F, k in ch.factors(d, False):
        Fs = _reciprocal(F)
        sr = Fs == F or Fs == -F
        m = F.degree(x)
        if sr:
            if k > 1:
                raise NotDecided("repeated self-reciprocal factor: roots on the circle may be defective")
            if m % 2 and m > 1:
                raise NotDecided("self-reciprocal factor of odd degree > 1")
            if m >= 2:
                cands.append(F.discriminant())
        else:
            cands.append(F.resultant(Fs))
        facs.append((F, k, sr))
    return P, facs, cands


def _scan_factors(d):
    """``(P, factors [(F, k, self_reciprocal)], candidate polys in Omega)`` of the undamped ``P``."""
    P, facs, cands = boundary_factors(d)
    return P, facs, [_in_omega(c, P.domain) for c in cands]


def _in_omega(g, dom) -> sp.Poly:
    """A polynomial in ``Omega`` alone (a resultant or discriminant in ``x``), over ``dom``."""
    g = g if isinstance(g, sp.Poly) else sp.Poly(g, Omega, domain=dom)
    if g.gens != (Omega,):
        g = sp.Poly(g.as_expr(), Omega, domain=dom)
    return g if g.domain == dom else g.set_domain(dom)


def _stable_at(facs: list, r, dom) -> bool:
    """Every root of every factor at ``Omega = r`` (rational) in the closed unit disk."""
    fdom = dom.get_field()
    for F, _k, sr in facs:
        f = sp.Poly(F.as_expr().subs(Omega, r), x, domain=fdom)
        if f.degree() < 1:
            continue
        a = f.rep.to_list()
        if sr:
            if f.degree() == 1:
                continue  # x = +-1
            if not _all_on_circle(a, fdom):
                return False
        elif not _strictly_inside(a, fdom):
            return False
    return True


def _is_zero(e) -> bool:
    e = sp.sympify(e)
    if e == 0:
        return True
    if not e.is_number:
        return sp.simplify(e) == 0
    return sp.minimal_polynomial(e, _t) == sp.Poly(_t, _t) or sp.minimal_polynomial(e, _t).as_expr() == _t


def _defective_at(d, P: sp.Poly, s: int, value: sp.Expr) -> bool:
    """``A(Omega)`` at ``Omega = value`` has the eigenvalue ``s = +-1`` with fewer eigenvectors than its multiplicity."""
    n = d.n_states
    expr = P.as_expr()
    mult = 0
    for j in range(n + 1):
        if _is_zero(sp.diff(expr, x, j).subs({x: s, Omega: value})):
            mult += 1
        else:
            break
    if mult < 2:
        return False
    A = d.A.subs(xi, 0).subs(dt, 1).subs(Omega, value)
    rank = (A - s * sp.eye(n)).rank(iszerofunc=_is_zero)
    return n - rank < mult


def _multiple_root_candidates(facs: list, dom) -> list:
    """Polynomials in ``Omega`` that vanish where the characteristic polynomial may have a
    multiple root other than ``0`` and ``+-1`` (checked separately): the discriminant of
    each factor of degree >= 2, the resultant of each pair of factors, and the boundary
    candidates of a repeated factor. With four or more states a complex pair can meet on
    the unit circle (a double root of a real quartic and its conjugate) where a cubic
    cannot; :func:`scan` refuses to decide such an edge rather than call it stable."""
    nontrivial = [(F, k) for F, k, _sr in facs if F.degree(x) >= 1 and F.as_expr() != x]
    out = []
    for i, (F, k) in enumerate(nontrivial):
        if F.degree(x) >= 2:
            out.append(F.discriminant())
        if k > 1:
            out.append(F.resultant(_reciprocal(F)))
        for G, _ in nontrivial[i + 1:]:
            out.append(F.resultant(G))
    if out and not (dom.is_ZZ or dom.is_QQ):
        raise NotDecided("four or more states with irrational constants: multiple roots on the circle not checked")
    return [g for g in (_in_omega(c, dom) for c in out) if not g.is_zero]


def scan(d) -> dict:
    """The exact stability scan of an undamped method without parameters.

    Returns
    -------
    dict with ``stable`` (every ``Omega > 0``), ``limit`` (the largest
    ``Omega*`` such that every ``Omega <= Omega*`` is stable; ``oo`` if
    unconditional), ``windows`` (the stable intervals ``(lo, hi)`` beyond
    ``Omega*``, ``hi = oo`` for an unbounded one), ``method``.
    Raises :class:`NotDecided` where it does not apply.
    """
    if d.params:
        raise NotDecided("parameters: no exact scan over Omega for a family")
    P, facs, cands = _scan_factors(d)
    dom = P.domain
    even = all(m[1] % 2 == 0 for m in P.monoms())
    var = _w if even else Omega
    # +-1 a multiple root: where it may be defective
    defect = []
    for s in (1, -1):
        val = sp.Poly(sp.expand(P.as_expr().subs(x, s)), Omega, domain=dom)
        der = sp.Poly(sp.expand(sp.diff(P.as_expr(), x).subs(x, s)), Omega, domain=dom)
        g = val.gcd(der) if not (val.is_zero or der.is_zero) else (der if val.is_zero else val)
        if not g.is_zero and g.degree() > 0:
            defect.append((s, g))
            cands.append(g)
    multiple = _multiple_root_candidates(facs, dom) if d.n_states >= 4 else []
    if d.n_states >= 4:
        # two self-reciprocal factors (roots on the circle) can share a root anywhere on it, with
        # no other candidate there: their resultant's zeros are edges too (refused below)
        srs = [F for F, _k, sr in facs if sr and F.degree(x) >= 2]
        cands = cands + [_in_omega(F.resultant(G), dom) for i, F in enumerate(srs) for G in srs[i + 1:]]
    qq = [_norm(_in_var(c, var, even, dom), dom) for c in cands if not c.is_zero]
    edges = _edges(qq)
    lead = _norm(_in_var(cands[0], var, even, dom), dom)

    def omega_value(e: Edge):
        return sp.sqrt(e.value) if even else e.value

    def bad(e: Edge) -> bool:
        if dom.is_ZZ or dom.is_QQ:
            if lead.rem(e.h).is_zero:
                return True  # pole of A
        elif abs(sp.N(sp.Poly(ch.x_coeffs(P)[-1], Omega).eval(omega_value(e)), DIGITS)) < sp.Float(10) ** (10 - DIGITS):
            return True
        for s, g in defect:
            gq = _norm(_in_var(g, var, even, dom), dom)
            if gq.rem(e.h).is_zero and _defective_at(d, P, s, omega_value(e)):
                return True
        for g in multiple:
            gq = _norm(_in_var(g, var, even, dom), dom)
            if gq.rem(e.h).is_zero:
                raise NotDecided(
                    f"a multiple root of the characteristic polynomial at the boundary candidate Omega = "
                    f"{omega_value(e)}: whether it is on the unit circle and defective is not checked"
                )
        return False

    bounds = [None] + edges + [None]
    stable = []
    for lo, hi in zip(bounds[:-1], bounds[1:]):
        r = _rational_between(lo, hi, even)
        stable.append(_stable_at(facs, r, dom))
    bad_edge = [bad(e) for e in edges]
    limit = None
    if not stable[0]:
        limit = sp.Integer(0)
        first_unstable = 0
    else:
        first_unstable = None
        for i, e in enumerate(edges):
            if bad_edge[i] or not stable[i + 1]:
                limit = omega_value(e)
                first_unstable = i + 1
                break
    windows = []
    if limit is not None:
        # stable[j] is the interval (edges[j-1], edges[j]); the windows start after the limit
        j = first_unstable
        while j < len(stable):
            if stable[j]:
                start = j
                while j + 1 < len(stable) and stable[j + 1] and not bad_edge[j]:
                    j += 1
                lo = omega_value(edges[start - 1])
                hi = sp.oo if j == len(stable) - 1 else omega_value(edges[j])
                windows.append((lo, hi))
            j += 1
    rational = dom.is_ZZ or dom.is_QQ
    method = (
        "exact: boundary candidates from Res_x(P, x**n P(1/x)) (discriminant for self-reciprocal factors), "
        "leading coefficient and multiple roots +-1; Schur-Cohn at a rational point of every interval"
    )
    if not rational:
        method += " (number field coefficients: candidates from the norm over QQ, signs at 60 digits)"
    return {"stable": limit is None, "limit": sp.oo if limit is None else limit, "windows": windows, "method": method}
