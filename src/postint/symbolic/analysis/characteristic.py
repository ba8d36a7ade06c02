"""The characteristic polynomial of an n x n amplification matrix and its roots (eqs. 26-29).

``det(x I - A)`` cleared of denominators is the resonance polynomial of
eqs. (28)-(29) (undamped) and, with ``xi``, the polynomial whose roots give the
damped adr and rpe. For two states its two roots are the principal pair
``lambda = exp(Omegabar (-xibar +- I))``; a method with more states (``u, v,
a``) has ``n - 2`` spurious roots besides. The principal pair is a factor
``x**2 - 2 p x + q`` of the characteristic polynomial, found

* exactly, when the polynomial factors over the rationals (or the number field
  of the method's constants) with a quadratic factor that is ``(x - 1)**2`` at
  ``Omega = 0`` (the three-state Newmark method: ``x`` times the two-state
  polynomial);
* otherwise as power series in ``Omega`` by Hensel lifting of
  ``P(x, 0) = c (x - 1)**2 R(x)``, ``R(1) != 0`` (the generalized-alpha method):
  ``p``, ``q`` and the cofactor have real coefficients, no ``I``.

Everything is exact: coefficients in ``QQ`` or in the number field of the
algebraic constants of ``A`` (:mod:`postint.symbolic.taylor`).
"""

from __future__ import annotations

import functools

import sympy as sp
from sympy.polys.densearith import dup_div, dup_mul, dup_rem, dup_sub
from sympy.polys.densebasic import dup_strip
from sympy.polys.euclidtools import dup_gcdex

from postint.symbolic import symbols as S
from postint.symbolic.root_modulus import MaxAbsRoot
from postint.symbolic.taylor import Taylor, algebraic_numbers, coefficient_field, field_matrix, number_field

Omega, x, xi, dt = S.Omega, S.x, S.xi, S.dt


def per_derivation(fn):
    """Cache ``fn(d, *args)`` per derived scheme object (``DerivedMethod`` is unhashable).

    The cache holds the scheme object itself, so an ``id`` is never reused for
    another derivation while its entry lives.
    """
    cache: dict = {}

    @functools.wraps(fn)
    def wrapper(d, *args):
        key = (id(d), args)
        hit = cache.get(key)
        if hit is None or hit[0] is not d:
            hit = (d, fn(d, *args))
            cache[key] = hit
        return hit[1]

    wrapper.cache_clear = cache.clear
    return wrapper


# --- the number field of a method's constants -----------------------------------------


@per_derivation
def constants(d, parts: tuple = ("A", "B", "samples")) -> tuple:
    """The irrational constants of ``d.A``, ``d.B`` and the samples (those of ``parts``)."""
    objs = {"A": d.A, "B": d.B, "samples": list(d.samples)}
    return algebraic_numbers(*[objs[p] for p in parts])


def field(d, *symbols, parts: tuple = ("A",)):
    """The Taylor coefficient field ``QQ(symbols)``, extended by the constants of ``parts``."""
    return coefficient_field(*symbols, constants=constants(d, tuple(parts)))


def number_domain(d, parts: tuple = ("A",)):
    """``QQ`` or the SymPy ``AlgebraicField`` of the constants of ``parts`` (polynomial coefficients)."""
    nf = number_field(constants(d, tuple(parts)))
    return sp.QQ if nf is sp.QQ else nf[0]


def is_rational(d, parts: tuple = ("A",)) -> bool:
    return not constants(d, tuple(parts))


# --- the characteristic polynomial --------------------------------------------------------


def generators(d, damped: bool = False) -> tuple:
    """Polynomial generators, in a fixed order: x, Omega, (xi,) then the method's parameters."""
    return (x, Omega) + ((xi,) if damped else ()) + tuple(d.params)


def _drop_x_content(poly: sp.Poly, gens: tuple) -> sp.Poly:
    """Divide out a common factor of the ``x`` coefficients that depends on the other generators.

    ``det(x I - A)`` is monic in ``x``, so such a factor is a leftover of an
    incomplete cancellation (SymPy's ``cancel`` treats ``sqrt(2)`` as a free
    generator), never a factor of the characteristic polynomial.
    """
    if len(gens) < 2:
        return poly
    dom = poly.domain
    coeffs = [c for c in sp.Poly(poly.as_expr(), gens[0]).all_coeffs() if c != 0]
    g = None
    for c in coeffs:
        pc = sp.Poly(c, *gens[1:], domain=dom)
        g = pc if g is None else g.gcd(pc)
        if g.total_degree() == 0:
            return poly
    if g is None or g.total_degree() == 0:
        return poly
    return sp.Poly(poly.as_expr(), *gens, domain=dom).exquo(sp.Poly(g.as_expr(), *gens, domain=dom))


def _normalise_algebraic(poly: sp.Poly) -> sp.Poly:
    """Scale a polynomial over a number field to coprime integer coordinates (lex leading term first)."""
    poly = poly.monic()
    dom = poly.domain
    coords = [c for coeff in poly.rep.to_dict().values() for c in coeff.to_list()]
    den = 1
    for c in coords:
        den = sp.ilcm(den, int(sp.QQ(c).denominator))
    nums = [int(sp.QQ(c).numerator * den // sp.QQ(c).denominator) for c in coords if c]
    g = 0
    for v in nums:
        g = sp.igcd(g, v)
    return poly.mul_ground(dom.convert(sp.QQ(den, g or 1)))


def primitive(expr: sp.Expr, gens: tuple, domain=sp.QQ) -> sp.Poly:
    """The primitive integer polynomial of ``expr``, leading coefficient positive.

    The leading coefficient is taken in the first generator at ``Omega = 0``
    (for the resonance polynomial: the ``x**n`` coefficient at ``Omega = 0``).
    Over a number field: monic in the lex order, then scaled to coprime integer
    coordinates in the power basis.
    """
    if domain is sp.QQ:
        # cancel leaves numeric denominators distributed (gamma*Omega**2/2): clear them
        _, poly = sp.Poly(sp.expand(expr), *gens, domain="QQ").clear_denoms(convert=True)
        poly = _drop_x_content(poly, gens)
        _, poly = poly.primitive()
    else:
        poly = sp.Poly(sp.expand(expr), *gens, domain=domain)
        poly = _normalise_algebraic(_drop_x_content(poly, gens))
    lead = sp.Poly(poly.as_expr(), gens[0]).LC()
    lead0 = sp.sympify(lead).subs(Omega, 0)
    if lead0.is_number and lead0 < 0:
        poly = -poly
    return poly


def _charpoly_numerator(A: sp.Matrix):
    """``det(x I - A)`` times the lcm of its coefficients' denominators, or ``None``.

    The characteristic polynomial over the fraction field of ``A``'s entries
    (SymPy's ``DomainMatrix``, rational functions with rational coefficients):
    exact and much faster than ``det`` on expressions (the damped generalized-
    alpha family: 0.04 s instead of 4.6 s). :func:`primitive` then makes the
    result canonical, so it is the same polynomial as the expression route.
    ``None`` where the entries need SymPy's expression domain (irrational constants).
    """
    dM = field_matrix(A)
    if dM is None:
        return None
    K = dM.domain
    cp = dM.charpoly()  # highest power first
    if K.is_QQ:
        lcm = 1
        for c in cp:
            lcm = sp.ilcm(lcm, int(c.denominator))
        return sp.Add(*[sp.Rational(c * lcm) * x ** (len(cp) - 1 - i) for i, c in enumerate(cp)])
    R = K.get_ring()
    lcm = R.one
    for c in cp:
        lcm = R.lcm(lcm, K.denom(c))
    return sp.Add(*[R.to_sympy(K.numer(c) * R.quo(lcm, K.denom(c))) * x ** (len(cp) - 1 - i) for i, c in enumerate(cp)])


@per_derivation
def char_poly(d, damped: bool = False) -> sp.Poly:
    """``det(x I - A)`` cleared of denominators (:func:`primitive`), in :func:`generators`.

    Undamped (``xi = 0``) this is the resonance polynomial of eqs. (28)-(29).
    Raises ``ValueError`` if ``dt`` does not cancel.
    """
    A = d.A if damped else d.A.subs(xi, 0)
    return matrix_char_poly(A, generators(d, damped), number_domain(d), d.name)


def matrix_char_poly(A: sp.Matrix, gens: tuple, domain=None, name: str = "A") -> sp.Poly:
    """:func:`char_poly` of a bare matrix: ``det(x I - A)`` cleared of denominators, primitive, in ``gens``
    (``x`` first; every symbol of ``A`` but ``dt`` among them). ``domain``: ``QQ`` or the number field
    of ``A``'s irrational constants (``None``: found from ``A``)."""
    if domain is None:
        nf = number_field(algebraic_numbers(A))
        domain = sp.QQ if nf is sp.QQ else nf[0]
    n = A.shape[0]
    num = _charpoly_numerator(A)
    if num is None:  # entries outside a polynomial domain's fraction field (irrational constants)
        if n == 2:
            char = x**2 - A.trace() * x + A.det(method="berkowitz")
        else:
            char = (x * sp.eye(n) - A).det(method="berkowitz")
        num, _ = sp.fraction(sp.cancel(sp.together(char)))
    extra = sorted(str(sy) for sy in num.free_symbols - set(gens))
    if extra:
        raise ValueError(f"{name}: characteristic polynomial depends on {extra} (dt must cancel)")
    return primitive(num, gens, domain)


def x_coeffs(P: sp.Poly) -> list:
    """Coefficients of ``P`` in ``x``, ascending, as expressions in the other generators."""
    return list(reversed(sp.Poly(P.as_expr(), x).all_coeffs()))


@per_derivation
def factors(d, damped: bool = False) -> tuple:
    """Irreducible factors of :func:`char_poly` that contain ``x``: ``((Poly, multiplicity), ...)``."""
    P = char_poly(d, damped)
    _, fl = P.factor_list()
    out = [(f, k) for f, k in fl if f.degree(x) > 0]
    return tuple(sorted(out, key=lambda fk: (fk[0].degree(x), sp.default_sort_key(fk[0].as_expr()))))


def _is_principal(F: sp.Poly) -> bool:
    """``F(x, 0) = c (x - 1)**2`` with ``c`` free of ``x`` (nonzero)."""
    f0 = sp.expand(F.as_expr().subs(Omega, 0))
    if f0 == 0:
        return False
    c = sp.cancel(f0 / (x - 1) ** 2)
    return not c.has(x)


@per_derivation
def principal_factor(d, damped: bool = False):
    """The exact quadratic factor of :func:`char_poly` carrying the principal roots, or ``None``.

    Two states: the whole polynomial. More states: an irreducible factor of
    degree 2 in ``x`` that is ``c (x - 1)**2`` at ``Omega = 0``; ``None`` if
    the principal pair does not split off over the coefficient field (then
    :func:`principal_pq` lifts it as a power series).
    """
    P = char_poly(d, damped)
    if d.n_states == 2:
        return P
    for F, k in factors(d, damped):
        if F.degree(x) == 2 and k == 1 and _is_principal(F):
            return F
    return None


@per_derivation
def spurious_factor(d, damped: bool = False):
    """The exact cofactor of the principal factor (product of the other factors), or ``None``."""
    F = principal_factor(d, damped)
    if F is None or d.n_states == 2:
        return None
    P = char_poly(d, damped)
    q, r = sp.div(P, F)
    if not r.is_zero:
        raise ValueError(f"{d.name}: the principal factor does not divide the characteristic polynomial")
    return q


@per_derivation
def _char2(d, damped: bool):
    """``(p, q) = (trace(A)/2, det(A))`` of a two-state method, so that ``lambda = p +- I sqrt(q - p**2)``."""
    c0, c1, c2 = (sp.sympify(c) for c in x_coeffs(char_poly(d, damped)))  # c2 x**2 + c1 x + c0
    return sp.cancel(-c1 / (2 * c2)), sp.cancel(c0 / c2)


@per_derivation
def principal_pq_exact(d, damped: bool):
    """``(p, q)`` as exact rational functions of ``Omega``, or ``None`` (no exact principal factor)."""
    if d.n_states == 2:
        return _char2(d, damped)
    F = principal_factor(d, damped)
    if F is None:
        return None
    c0, c1, c2 = (sp.sympify(c) for c in x_coeffs(F))
    return sp.cancel(-c1 / (2 * c2)), sp.cancel(c0 / c2)


# --- the principal quadratic factor as power series (Hensel lifting) ---------------------


@per_derivation
def hensel(d, prec: int, damped: bool = False) -> tuple:
    """``(Q, S)``: ``P/lc_x(P) = Q S`` as power series in ``Omega`` to ``O(Omega**prec)``.

    ``Q = x**2 + Q1 x + Q0`` is the principal factor (``(x - 1)**2`` at
    ``Omega = 0``), ``S`` the monic cofactor of degree ``n - 2``. Each is a
    list of :class:`~postint.symbolic.taylor.Taylor` coefficients in ``x``,
    ascending. Linear Hensel lifting: at order ``k``,
    ``Q_0 S_k + S_0 Q_k = E_k`` with ``deg Q_k < 2``, solved with the Bezout
    identity of the coprime ``Q_0 = (x - 1)**2`` and ``S_0 = R``.
    """
    P = char_poly(d, damped)
    K = field(d, xi, *d.params)
    cs = [Taylor.of(c, Omega, prec, K) for c in x_coeffs(P)]
    n = len(cs) - 1
    inv = cs[n].inverse()
    m = [c * inv for c in cs]  # monic in x
    # M[k]: the Omega**k part, a polynomial in x (SymPy's dense form: coefficients descending)
    M = [[m[j].coeff(k) for j in range(n, -1, -1)] for k in range(prec)]
    D = K.to_domain() if hasattr(K, "to_domain") else K  # the domain SymPy's dense arithmetic takes
    Q0 = [K.one, K.from_expr(-2), K.one]
    S0, rem = dup_div(dup_strip(M[0]), Q0, D)
    if rem:
        raise ValueError(f"{d.name}: P(x, 0) is not divisible by (x - 1)**2 (no principal double root 1)")
    if sum(S0, K.zero) == 0:
        raise ValueError(f"{d.name}: x = 1 is more than a double root of P(x, 0)")
    _, t, h = dup_gcdex(Q0, S0, D)  # s Q0 + t S0 = h
    if h != [K.one]:
        raise ValueError("Hensel lifting: (x - 1)**2 and the cofactor at Omega = 0 are not coprime")
    Qs, Ss = [Q0], [S0]
    for k in range(1, prec):
        E = dup_strip(M[k])
        for j in range(1, k):
            E = dup_sub(E, dup_mul(Qs[j], Ss[k - j], D), D)
        Qk = dup_rem(dup_mul(t, E, D), Q0, D)
        Sk, r = dup_div(dup_sub(E, dup_mul(S0, Qk, D), D), Q0, D)
        if r:
            raise ValueError(f"{d.name}: Hensel lifting failed at Omega**{k}")
        Qs.append(Qk)
        Ss.append(Sk)

    def series(polys, j):  # the x**j coefficient of each (dense, descending) polynomial
        return Taylor(Omega, 0, tuple(p[len(p) - 1 - j] if j < len(p) else K.zero for p in polys), K)

    Q = [series(Qs, j) for j in range(3)]
    S = [series(Ss, j) for j in range(n - 1)]
    return Q, S


def principal_pq(d, prec: int, damped: bool = False) -> tuple:
    """Series ``(p, q)`` in ``Omega`` of the principal factor ``x**2 - 2 p x + q``, to ``O(Omega**prec)``.

    Exact factor (two states, or a split-off quadratic): the series of the
    rational functions; otherwise :func:`hensel`. Coefficients in
    ``QQ(xi, params)`` (with the constants of ``A``).
    """
    K = field(d, xi, *d.params)
    exact = principal_pq_exact(d, damped)
    if exact is not None:
        p, q = exact
        return Taylor.of(p, Omega, prec, K), Taylor.of(q, Omega, prec, K)
    Q, _ = hensel(d, prec, damped)
    return Q[1] * sp.Rational(-1, 2), Q[0]


# --- roots as Omega -> oo, and the spurious roots ---------------------------------------


def leading_polynomial(P: sp.Poly) -> sp.Expr:
    """``L(x) = sum(l_k x**k)``, ``l_k`` the coefficient of ``Omega**m`` in the ``x**k`` coefficient of ``P``,
    ``m`` the highest power of ``Omega`` in ``P``: the roots of ``P`` as ``Omega -> oo`` are those of ``L``."""
    coeffs = [sp.expand(c) for c in x_coeffs(P)]
    m = max(sp.degree(c, Omega) for c in coeffs if c != 0)
    return sp.Add(*[sp.Poly(c, Omega).coeff_monomial(Omega**m) * x**k for k, c in enumerate(coeffs) if c != 0])


def _param_assumptions(d) -> dict:
    """Symbols with the sign assumptions the parameters' ranges allow (to simplify ``Abs``)."""
    out = {}
    for p in d.parameters:
        if p.low is not None and bool(p.low >= 0):
            strict = bool(p.low > 0) or p.low_open
            out[p.symbol] = sp.Symbol(p.name, positive=True) if strict else sp.Symbol(p.name, nonnegative=True)
        elif p.high is not None and bool(p.high <= 0):
            strict = bool(p.high < 0) or p.high_open
            out[p.symbol] = sp.Symbol(p.name, negative=True) if strict else sp.Symbol(p.name, nonpositive=True)
        else:
            out[p.symbol] = sp.Symbol(p.name, real=True)
    return out


def root_polynomial(d, L: sp.Expr):
    """The product of the distinct irreducible factors of ``L`` in ``x`` when one has degree >= 3, else ``None``.

    Factored over the coefficient field of ``d`` with the parameters as
    generators; such a factor's roots in radicals are Cardano's (or none), so
    its largest modulus is kept as :class:`~postint.symbolic.root_modulus.MaxAbsRoot`.
    """
    poly = sp.Poly(L, x, *d.params, domain=number_domain(d))
    facs = [F for F, _k in poly.factor_list()[1] if F.degree(x) > 0]
    if all(F.degree(x) <= 2 for F in facs):
        return None
    if poly.domain.is_QQ or poly.domain.is_ZZ:  # integer coefficients, positive leading one
        facs = [F.clear_denoms()[1].primitive()[1] for F in facs]
        facs = [-F if F.LC() < 0 else F for F in facs]
    facs.sort(key=lambda F: (F.degree(x), sp.default_sort_key(F.as_expr())))
    return sp.Mul(*[F.as_expr() for F in facs])


def max_modulus(d, L: sp.Expr):
    """The largest modulus of the roots of ``L`` in ``x`` (exact), parameters kept symbolic.

    Factors of degree <= 2: in closed form. A factor of degree >= 3:
    ``MaxAbsRoot(P, x)`` with ``P`` the product of ``L``'s distinct factors
    (no radicals; its value at numbers for the parameters is exact, see
    :mod:`postint.symbolic.root_modulus`).
    """
    poly = sp.Poly(L, x)
    if poly.degree() < 1:
        return sp.Integer(0)
    P = root_polynomial(d, L)
    if P is not None:
        return MaxAbsRoot(P, x)
    params = tuple(d.params)
    found = sp.roots(poly, x)
    if sum(found.values()) == poly.degree():
        rts = list(found)
    elif not params:
        rts = poly.all_roots()
    else:
        raise ValueError(f"{d.name}: roots of {L} not found in radicals")
    if not params:
        mods = [sp.nsimplify(sp.Abs(r)) if r.is_Rational else sp.radsimp(sp.Abs(r)) for r in rts]
        best = mods[0]
        for m in mods[1:]:
            if bool(m > best):
                best = m
        return sp.simplify(best)
    assume = _param_assumptions(d)
    back = {v: k for k, v in assume.items()}
    mods = []
    for r in rts:
        m = sp.simplify(sp.Abs(r.subs(assume))).subs(back)
        if not any(sp.simplify(m - e) == 0 for e in mods):
            mods.append(m)
    return mods[0] if len(mods) == 1 else sp.Max(*mods)


def leading_radius(d):
    """``lim rho(A)`` as ``Omega -> oo`` (undamped) of any number of states: the largest root modulus
    of :func:`leading_polynomial` (the route of
    :func:`postint.symbolic.analysis.stability.spectral_radius_infinity` beyond two states).

    Where the characteristic polynomial splits into factors of degree <= 2,
    factor by factor (a quadratic with parameters: the two-state formula,
    ``Piecewise`` in the sign of the discriminant); otherwise from the roots of
    the leading polynomial, in radicals where the parameters stay symbolic.
    ``oo`` where the leading polynomial loses degree: an eigenvalue of A grows
    without bound (an explicit method, e.g. the central difference method).
    """
    P = char_poly(d, False)
    L = leading_polynomial(P)
    if sp.degree(L, x) < d.n_states:
        return sp.oo
    # factor by factor only for a family (factoring a member's polynomial, whose coefficients can be
    # long rationals, costs more than the roots of its leading polynomial)
    facs = factors(d, False) if d.params else ()
    if d.params and all(F.degree(x) <= 2 for F, _ in facs):
        mods = []
        for F, _k in facs:
            m = _modulus_expr(sp.Poly(leading_polynomial(F), x, *d.params))
            if m is not None and m != 0 and not any(sp.simplify(m - e) == 0 for e in mods):
                mods.append(m)
        if not mods:
            return sp.Integer(0)
        return mods[0] if len(mods) == 1 else sp.Max(*mods)
    return max_modulus(d, L)


def _one_modulus(d, L: sp.Expr) -> bool:
    """Every root of ``L`` (no parameters) has the same modulus, exactly.

    Closed form (factors of degree <= 2): the distinct moduli. Otherwise with
    ``M**2`` the largest squared modulus (:class:`MaxAbsRoot`): the moduli's
    product is ``|c_0/c_n|`` and none exceeds ``M``, so all equal ``M`` iff
    ``M**(2n) = (c_0/c_n)**2``, i.e. the minimal polynomial of ``M**2``
    divides ``y**n - (c_0/c_n)**2`` (whose only positive root is then ``M**2``).
    """
    P = root_polynomial(d, L)
    if P is None:
        return len(_root_moduli(d, L)) == 1
    poly = sp.Poly(L, x)
    n = poly.degree()
    c0, cn = poly.all_coeffs()[-1], poly.LC()
    if c0 == 0:
        return False
    m2 = MaxAbsRoot(P, x).square()
    q2 = sp.sympify(c0 / cn) ** 2
    if m2.is_Rational:
        return m2**n == q2
    f = m2.poly
    y = f.gen
    return sp.rem(sp.Poly(y**n - q2, y, domain="QQ"), f.set_domain("QQ")).is_zero


def _root_moduli(d, L: sp.Expr) -> list:
    """The distinct moduli of the roots of ``L`` (no parameters), exact."""
    poly = sp.Poly(L, x)
    found = sp.roots(poly, x)
    rts = list(found) if sum(found.values()) == poly.degree() else poly.all_roots()
    mods = []
    for r in rts:
        m = sp.radsimp(sp.Abs(r))
        if not any(sp.simplify(m - e) == 0 for e in mods):
            mods.append(m)
    return mods


def _modulus_expr(F: sp.Poly):
    """The largest root modulus of a factor of degree <= 2 in ``x``, as an expression in ``Omega``."""
    cs = [sp.sympify(c) for c in x_coeffs(F)]
    if len(cs) == 2:
        c0, c1 = cs
        return sp.factor(sp.Abs(sp.cancel(c0 / c1)))
    if len(cs) == 3:
        c0, c1, c2 = cs
        disc = sp.factor(c1**2 - 4 * c0 * c2)
        return sp.Piecewise((sp.sqrt(sp.factor(c0 / c2)), disc <= 0), ((sp.Abs(c1) + sp.sqrt(disc)) / (2 * sp.Abs(c2)), True))
    return None


@per_derivation
def spurious_roots(d, series_order: int = 4) -> dict:
    """The ``n - 2`` spurious roots (undamped): where they start, their size, their limit.

    Returns a dict: ``count``; ``factor`` (the exact cofactor of the principal
    pair, or ``None``); ``at_zero`` (the roots of ``P(x, 0)/(x - 1)**2``,
    exact); ``modulus`` (the largest spurious modulus as a function of
    ``Omega`` where the cofactor splits into factors of degree <= 2, else
    ``None``); ``modulus_infinity`` (its limit as ``Omega -> oo``, where the
    cofactor is exact, or where all roots tend to one modulus); ``series``
    (three states without an exact factor: the
    spurious root as a series in ``Omega`` to ``o(Omega**series_order)``).
    """
    n = d.n_states
    out = {"count": n - 2, "factor": None, "at_zero": [], "modulus": None, "modulus_infinity": None, "series": None}
    if n == 2:
        return out
    P = char_poly(d, False)
    P0 = sp.Poly(sp.expand(P.as_expr().subs(Omega, 0)), x)
    R0 = sp.quo(P0, sp.Poly((x - 1) ** 2, x))
    found = sp.roots(R0, x)
    rts = []
    for r, k in sorted(found.items(), key=lambda rk: sp.default_sort_key(rk[0])):
        rts += [r] * k
    if len(rts) != R0.degree():
        rts = R0.all_roots()
    out["at_zero"] = rts
    S_ = spurious_factor(d, False)
    if S_ is not None:
        out["factor"] = S_.as_expr()
        mods = []
        ok = True
        for F, _k in S_.factor_list()[1]:
            if F.degree(x) == 0:
                continue
            m = _modulus_expr(F)
            if m is None:
                ok = False
                break
            mods.append(m)
        if ok and mods:
            mods = [m for m in mods if m != 0] or [sp.Integer(0)]
            out["modulus"] = mods[0] if len(mods) == 1 else sp.Max(*mods)
        L = leading_polynomial(S_)
        if sp.degree(L, x) == S_.degree(x):
            out["modulus_infinity"] = max_modulus(d, L)
    else:
        L = leading_polynomial(P)
        if sp.degree(L, x) == n:
            try:
                m = max_modulus(d, L)
            except ValueError:
                m = None
            if isinstance(m, MaxAbsRoot):
                # one limit for every root only where all moduli are equal (decided exactly, numbers only)
                if not d.params and _one_modulus(d, L):
                    out["modulus_infinity"] = m
            elif m is not None and not isinstance(m, sp.Max):
                if d.params or _one_modulus(d, L):
                    # every root tends to the same modulus: so do the spurious ones
                    out["modulus_infinity"] = m
    if S_ is None and n == 3:
        _, S = hensel(d, series_order + 1, False)
        s = -S[0]
        out["series"] = sp.Add(*[sp.factor(s.expr(k)) * Omega**k for k in range(series_order + 1)])
        out["series_order"] = series_order
    return out
