"""Exact number fields for the coefficients of :mod:`postint.symbolic.taylor`'s series.

The coefficients live in a field of rational functions over ``QQ``
(``sympy.polys.fields.FracField``, :func:`coefficient_field`), whose arithmetic is
sparse-polynomial arithmetic with gcds, so every coefficient is canonical and a zero test is
exact. Algebraic constants (the nodes ``1/2 +- sqrt(3)/6`` of Gauss-Legendre(2),
``2 - sqrt(2)``, the nested radicals of Gauss-Legendre(4)) enter through
:class:`NumberFieldExtension`: ``QQ(symbols)(theta)`` with ``theta`` a
primitive element of the number field they generate, an element stored as its
coordinates ``sum(f_i theta**i)``, ``f_i`` in the rational function field.
This keeps every gcd over ``QQ`` (SymPy's gcds over algebraic fields are two
orders of magnitude slower) and the zero test exact. ``I`` is not a field
element: callers substitute it away first (e.g. ``nu = -I*kappa`` for the
forcing ``exp(I nu t)``).

Also the matrix counterpart (:func:`field_matrix`: a SymPy matrix as a ``DomainMatrix`` over its
entries' rational function field).
"""

from __future__ import annotations

import functools

import sympy as sp
from sympy.polys.fields import FracField
from sympy.polys.matrices import DomainMatrix
from sympy.polys.polyerrors import CoercionFailed


def by_parts(e: sp.Expr, part, zero, one):
    """``e`` evaluated in a field from its parts: the sum, product or integer power of ``part(a)``
    over its arguments ``a`` (``zero``, ``one``: the field's), so that no product of expression trees
    is expanded; None where ``e`` is not a sum, product or integer power."""
    if isinstance(e, sp.Add):
        out = zero
        for a in e.args:
            out = out + part(a)
        return out
    if isinstance(e, sp.Mul):
        out = one
        for a in e.args:
            out = out * part(a)
        return out
    if isinstance(e, sp.Pow) and e.exp.is_Integer:
        base = part(e.base)
        return base ** int(e.exp) if e.exp >= 0 else one / base ** int(-e.exp)
    return None


def is_rational_function_domain(K) -> bool:
    """``K`` (a SymPy domain) is ``ZZ``, ``QQ``, or polynomials or rational functions over them in
    symbols only: ``sqrt(3)`` taken as a generator does not count (its relations would be lost)."""
    return bool(K.is_QQ or K.is_ZZ or K.is_FractionField or K.is_PolynomialRing) and all(
        g.is_Symbol for g in getattr(K, "symbols", ()))


def field_matrix(M: sp.Matrix):
    """``M`` as a ``DomainMatrix`` over the field of rational functions of its entries, or ``None`` where
    they need SymPy's expression domain (irrational constants). Its arithmetic is exact and much
    faster than cancelling expression trees (``det``, ``charpoly``, ``lu_solve``)."""
    dM = DomainMatrix.from_Matrix(M)
    if not is_rational_function_domain(dM.domain):
        return None
    return dM if dM.domain.is_Field else dM.convert_to(dM.domain.get_field())


def coefficient_field(*symbols: sp.Symbol, constants=()):
    """The field of the coefficients: ``QQ(symbols)``, generators sorted by name.

    ``constants``: algebraic numbers the coefficients may contain (see
    :func:`algebraic_numbers`); if any is irrational the field is
    ``QQ(symbols)(theta)``, ``QQ(theta)`` the number field they generate
    (:class:`NumberFieldExtension`), else the plain ``FracField`` over ``QQ``.
    """
    gens = tuple(sorted(set(symbols), key=lambda s: s.name))
    base = FracField(gens, sp.QQ)
    nf = number_field(constants)
    if nf is sp.QQ:
        return base
    return _extension(base, nf)


def algebraic_numbers(*exprs) -> tuple:
    """The irrational numeric constants of ``exprs`` (expressions or matrices), sorted.

    A product or sum of numbers counts as one constant (``sqrt(35)*sqrt(15 -
    2*sqrt(30))/70 + 1/2`` is one node, not two radicals), so the number field
    they generate is no larger than needed. Raises ``ValueError`` on ``I``.
    """
    found: set = set()

    def walk(e):
        if e.is_number:
            if e.is_Rational:
                return
            if e.has(sp.I):
                raise ValueError(f"algebraic_numbers: {e} is not real")
            found.add(e)
            return
        if isinstance(e, (sp.Add, sp.Mul)):
            numeric = [a for a in e.args if a.is_number]
            if numeric:
                walk(e.func(*numeric))
            for a in e.args:
                if not a.is_number:
                    walk(a)
            return
        for a in e.args:
            walk(a)

    for e in exprs:
        if isinstance(e, (sp.MatrixBase, list, tuple)):
            for entry in e:
                walk(sp.sympify(entry))
        else:
            walk(sp.sympify(e))
    return tuple(sorted(found, key=sp.default_sort_key))


def _core(e: sp.Expr) -> sp.Expr:
    """``e`` without a rational addend and a rational factor (``1/2 - sqrt(3)/6`` -> ``sqrt(3)``)."""
    while True:
        c, rest = e.as_coeff_Add()
        f, rest = rest.as_coeff_Mul()
        if rest == e:
            return e
        e = rest


def _radicals(numbers) -> list:
    found = {p for a in numbers for p in a.atoms(sp.Pow) if p.exp.is_Rational and not p.exp.is_Integer}
    return sorted(found, key=lambda e: (sp.count_ops(e), sp.default_sort_key(e)))


def _poly_in(alg, coeffs_desc, at):
    """``sum(c * at**k)`` (``coeffs_desc`` highest first, rationals) in the AlgebraicField ``alg``."""
    out = alg.zero
    for c in coeffs_desc:
        out = out * at + alg.convert(sp.QQ(c))
    return out


@functools.cache
def _number_field(numbers: tuple):
    """``(AlgebraicField, theta, ((number, element), ...))`` for the field generated by ``numbers``.

    One primitive element for all of them (``primitive_element(ex=True)`` also
    gives each number as a polynomial in it, so nothing is converted twice);
    then, if one of the radicals in the numbers generates the same field
    (``sqrt(3)`` for ``1/2 +- sqrt(3)/6``), that radical instead: it prints better.
    """
    from sympy.polys.numberfields.subfield import primitive_element

    nums = list(numbers)
    minpoly, coeffs, reps = primitive_element(nums, ex=True, polys=True)
    theta = sp.Add(*[c * a for c, a in zip(coeffs, nums)])
    degree = minpoly.degree()
    alg = sp.QQ.algebraic_field(sp.AlgebraicNumber((minpoly, theta)))
    seeds = {a: alg.new([sp.QQ(c) for c in rep]) for a, rep in zip(nums, reps)}
    for r in _radicals(nums):
        if sp.degree(sp.minimal_polynomial(r, _X), _X) != degree:
            continue
        try:
            r_old = alg.from_sympy(r)  # r in the field, of full degree: QQ(r) is the field
        except (CoercionFailed, ValueError, NotImplementedError):
            continue
        new = sp.QQ.algebraic_field(r)
        # theta in the new basis: solve sum(t_k r**k) = theta in the old coordinates
        powers, cur = [], alg.one
        for _ in range(degree):
            powers.append([sp.QQ(c) for c in reversed(cur.to_list())] + [sp.QQ(0)] * (degree - len(cur.to_list())))
            cur = cur * r_old
        M = sp.Matrix([[sp.Rational(powers[k][i].numerator, powers[k][i].denominator) for k in range(degree)]
                       for i in range(degree)])
        rhs = sp.Matrix([1 if i == 1 else 0 for i in range(degree)])
        t = M.LUsolve(rhs)
        theta_new = _poly_in(new, [sp.QQ(int(sp.fraction(x)[0]), int(sp.fraction(x)[1])) for x in reversed(list(t))], new.from_sympy(r))
        seeds = {a: _poly_in(new, v.to_list(), theta_new) for a, v in seeds.items()}
        return new, r, tuple(seeds.items())
    return alg, theta, tuple(seeds.items())


_X = sp.Dummy("x")
_NOT_IN_FIELD = object()


def number_field(numbers):
    """``QQ``, or ``(AlgebraicField, theta, ((number, element), ...))`` for the field ``QQ(numbers)``.

    The numbers are first stripped of rational addends and factors (see
    :func:`algebraic_numbers`); the field is the smallest containing them all.
    """
    cores = {_core(sp.sympify(a)) for a in numbers if not sp.sympify(a).is_Rational}
    cores = tuple(sorted(cores, key=sp.default_sort_key))
    if not cores:
        return sp.QQ
    return _number_field(cores)


@functools.cache
def _extension(base: FracField, nf) -> NumberFieldExtension:
    return NumberFieldExtension(base, *nf)


class NumberFieldExtension:
    """``QQ(symbols)(theta)``: rational functions with coefficients in a number field ``QQ(theta)``.

    An element is ``sum(c[i] * theta**i for i < deg)`` with ``c[i]`` in the
    rational function field ``base``; products are reduced with the minimal
    polynomial of ``theta``. The coordinates are unique, so ``==`` is exact.
    Mirrors what :class:`Taylor` uses of a ``FracField``: ``zero``, ``one``,
    ``from_expr`` and the element arithmetic.
    """

    def __init__(self, base: FracField, alg, theta: sp.Expr, seeds=()):
        self.base = base
        self.alg = alg  # sympy AlgebraicField QQ<theta>
        self.symbols = base.symbols
        mod = [sp.QQ(c) for c in alg.mod.to_list()]  # descending, degree d
        lead = mod[0]
        mono = [c / lead for c in reversed(mod)]  # ascending, monic
        self.degree = d = len(mono) - 1
        # theta**k for k = d .. 2d - 2 as coordinates in 1, theta, ..., theta**(d-1)
        red = {}
        cur = [-c for c in mono[:d]]  # theta**d
        red[d] = cur
        for k in range(d + 1, 2 * d - 1):
            nxt = [sp.QQ(0)] + cur[:-1]
            top = cur[-1]
            nxt = [a + top * b for a, b in zip(nxt, red[d])]
            red[k] = nxt
            cur = nxt
        self._red = red
        self._numbers: dict = dict(seeds or {})
        self._theta = theta  # the primitive element as a SymPy number
        self.zero = AlgebraicElement(self, (base.zero,) * d)
        self.one = AlgebraicElement(self, (base.one,) + (base.zero,) * (d - 1))

    def __repr__(self):
        return f"NumberFieldExtension({self.base.symbols}, {self.alg})"

    def embed(self, f) -> AlgebraicElement:
        """An element of the base field as an element of the extension."""
        return AlgebraicElement(self, (f,) + (self.base.zero,) * (self.degree - 1))

    def _from_anp(self, a) -> list:
        coeffs = [sp.QQ(c) for c in a.to_list()]  # descending
        return list(reversed(coeffs)) + [sp.QQ(0)] * (self.degree - len(coeffs))

    def _from_poly_expr(self, e: sp.Expr) -> AlgebraicElement:
        gens = self.symbols
        free = e.free_symbols - set(gens)
        if free:
            raise ValueError(f"expected an expression in {gens} with algebraic coefficients, got {e}")
        ring = self.base.ring
        parts = [dict() for _ in range(self.degree)]
        terms = sp.Poly(e, *gens, domain="EX").terms() if gens else [((), e)]
        for monom, number in terms:
            for i, c in enumerate(self._from_anp(self.number(number))):
                if c:
                    parts[i][monom] = c
        return AlgebraicElement(self, tuple(self.base.new(ring.from_dict(p)) if p else self.base.zero for p in parts))

    def number(self, e: sp.Expr):
        """A number of the field as an element of the AlgebraicField ``QQ<theta>`` (memoised).

        Sums, products and integer powers are evaluated in the field from their
        parts; a part that is not in the field by itself (``sqrt(35)`` of
        ``sqrt(35)*sqrt(15 - 2*sqrt(30))``) makes its product converted whole.
        """
        hit = self._numbers.get(e)
        if hit is _NOT_IN_FIELD:
            raise CoercionFailed(f"{e} is not in {self.alg}")
        if hit is not None:
            return hit
        alg = self.alg
        out = None
        if e.is_Rational:
            out = alg.convert(sp.QQ(int(e.p), int(e.q)))
        elif isinstance(e, sp.Add) and e.as_coeff_Add()[0] != 0:
            c, rest = e.as_coeff_Add()
            out = self.number(c) + self.number(rest)
        elif isinstance(e, sp.Mul) and e.as_coeff_Mul()[0] != 1:
            c, rest = e.as_coeff_Mul()
            out = self.number(c) * self.number(rest)
        else:
            try:
                out = by_parts(e, self.number, alg.zero, alg.one)
            except (CoercionFailed, ValueError, NotImplementedError):
                out = None
            if out is None:
                try:
                    out = alg.from_sympy(e)
                except (CoercionFailed, ValueError, NotImplementedError):
                    self._numbers[e] = _NOT_IN_FIELD
                    raise
        self._numbers[e] = out
        return out

    def from_expr(self, expr) -> AlgebraicElement:
        """The element of a SymPy expression rational in the symbols, with algebraic numbers."""
        expr = sp.sympify(expr)
        if not algebraic_numbers(expr):
            return self.embed(self.base.from_expr(expr))
        num, den = sp.fraction(sp.together(expr))
        out = self._from_poly_expr(sp.expand(num))
        if den != 1:
            out = out / self._from_poly_expr(sp.expand(den))
        return out

    def number_expr(self, coords) -> sp.Expr:
        """``sum(coords[i] * theta**i)`` as an expanded SymPy number."""
        theta = self._theta
        return sp.expand(sp.Add(*[sp.Rational(int(c.numerator), int(c.denominator)) * theta**i for i, c in enumerate(coords) if c]))

    def __call__(self, value):
        return self.from_expr(value)


class AlgebraicElement:
    """An element of a :class:`NumberFieldExtension` (coordinates in the power basis of ``theta``)."""

    __slots__ = ("K", "c")

    def __init__(self, K: NumberFieldExtension, c: tuple):
        self.K = K
        self.c = c

    def _coerce(self, other):
        if isinstance(other, AlgebraicElement):
            return other
        if isinstance(other, int):
            return self.K.embed(self.K.base(other))
        if isinstance(other, sp.Basic):
            return self.K.from_expr(other)
        if getattr(other, "field", None) is self.K.base:
            return self.K.embed(other)
        return NotImplemented

    def _is_base(self) -> bool:
        return all(ci == 0 for ci in self.c[1:])

    def __add__(self, other):
        o = self._coerce(other)
        if o is NotImplemented:
            return o
        return AlgebraicElement(self.K, tuple(a + b for a, b in zip(self.c, o.c)))

    __radd__ = __add__

    def __neg__(self):
        return AlgebraicElement(self.K, tuple(-a for a in self.c))

    def __sub__(self, other):
        o = self._coerce(other)
        if o is NotImplemented:
            return o
        return AlgebraicElement(self.K, tuple(a - b for a, b in zip(self.c, o.c)))

    def __rsub__(self, other):
        o = self._coerce(other)
        if o is NotImplemented:
            return o
        return o - self

    def __mul__(self, other):
        o = self._coerce(other)
        if o is NotImplemented:
            return o
        K, d, zero = self.K, self.K.degree, self.K.base.zero
        if o._is_base():
            s = o.c[0]
            return AlgebraicElement(K, tuple(a * s for a in self.c))
        if self._is_base():
            s = self.c[0]
            return AlgebraicElement(K, tuple(s * b for b in o.c))
        conv = [zero] * (2 * d - 1)
        for i, a in enumerate(self.c):
            if a == 0:
                continue
            for j, b in enumerate(o.c):
                if b != 0:
                    conv[i + j] += a * b
        out = conv[:d]
        for k in range(d, 2 * d - 1):
            if conv[k] != 0:
                for i, r in enumerate(K._red[k]):
                    if r:
                        out[i] += conv[k] * r
        return AlgebraicElement(K, tuple(out))

    __rmul__ = __mul__

    def inverse(self):
        if self == 0:
            raise ZeroDivisionError("inverse of zero in a number field extension")
        if self._is_base():
            return self.K.embed(1 / self.c[0])
        # solve (multiplication by self) y = 1 by Gaussian elimination over the base field
        K, d = self.K, self.K.degree
        cols = []
        basis = K.one
        theta = AlgebraicElement(K, tuple(K.base.one if i == 1 else K.base.zero for i in range(d)))
        for _ in range(d):
            cols.append((self * basis).c)
            basis = basis * theta
        M = [[cols[j][i] for j in range(d)] + [K.base.one if i == 0 else K.base.zero] for i in range(d)]
        for col in range(d):
            piv = next(r for r in range(col, d) if M[r][col] != 0)
            M[col], M[piv] = M[piv], M[col]
            inv = 1 / M[col][col]
            M[col] = [v * inv for v in M[col]]
            for r in range(d):
                if r != col and M[r][col] != 0:
                    f = M[r][col]
                    M[r] = [a - f * b for a, b in zip(M[r], M[col])]
        return AlgebraicElement(K, tuple(M[i][d] for i in range(d)))

    def __truediv__(self, other):
        o = self._coerce(other)
        if o is NotImplemented:
            return o
        return self * o.inverse()

    def __rtruediv__(self, other):
        o = self._coerce(other)
        if o is NotImplemented:
            return o
        return o * self.inverse()

    def __pow__(self, k: int):
        out = self.K.one
        for _ in range(int(k)):
            out = out * self
        return out

    def __eq__(self, other):
        o = self._coerce(other)
        if o is NotImplemented:
            return False
        return self.c == o.c

    def __ne__(self, other):
        return not self == other

    def __hash__(self):
        return hash(self.c)

    def __bool__(self):
        return any(a != 0 for a in self.c)

    def as_expr(self) -> sp.Expr:
        """The element as a SymPy expression: numerator with number-field coefficients over a common denominator."""
        K = self.K
        if self._is_base():
            return self.c[0].as_expr()
        den = K.base.ring.one
        for a in self.c:
            if a != 0:
                den = den.lcm(a.denom)
        terms: dict = {}
        for i, a in enumerate(self.c):
            if a == 0:
                continue
            numer = a.numer * den.exquo(a.denom)
            for monom, q in numer.terms():
                terms.setdefault(monom, [sp.QQ(0)] * K.degree)[i] += q
        gens = K.symbols
        num = sp.Add(*[K.number_expr(coords) * sp.Mul(*[g**e for g, e in zip(gens, monom)]) for monom, coords in terms.items()])
        return num / den.as_expr()

    def __repr__(self):
        return f"AlgebraicElement({self.as_expr()})"
