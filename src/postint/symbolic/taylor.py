"""Truncated power series in one variable with exact coefficients.

The accuracy measures (local truncation errors, adr, rpe, the shift of the
resonance) are leading terms of Taylor series of rational functions composed
with ``exp``, ``sin``, ``cos``, ``atan``, ``log`` and ``sqrt``. ``sympy.series``
gets them, but slowly (seconds per entry with symbolic coefficients), and
``sympy.cancel`` on expression trees is not much faster. Here the
coefficients live in a field of rational functions over ``QQ``
(``sympy.polys.fields.FracField``), whose arithmetic is sparse-polynomial
arithmetic with gcds, so every coefficient is canonical and a zero test is
exact.

Algebraic constants (the nodes ``1/2 +- sqrt(3)/6`` of Gauss-Legendre(2),
``2 - sqrt(2)``, the nested radicals of Gauss-Legendre(4)) enter through
:class:`NumberFieldExtension`: ``QQ(symbols)(theta)`` with ``theta`` a
primitive element of the number field they generate, an element stored as its
coordinates ``sum(f_i theta**i)``, ``f_i`` in the rational function field.
This keeps every gcd over ``QQ`` (SymPy's gcds over algebraic fields are two
orders of magnitude slower) and the zero test exact. ``I`` is not a field
element: callers substitute it away first (e.g. ``nu = -I*kappa`` for the
forcing ``exp(I nu t)``).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import sympy as sp
from sympy.polys.fields import FracField
from sympy.polys.matrices import DomainMatrix
from sympy.polys.polyerrors import BasePolynomialError, CoercionFailed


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
        if isinstance(e, sp.MatrixBase):
            for entry in e:
                walk(sp.sympify(entry))
        elif isinstance(e, (list, tuple)):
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


@functools.lru_cache(maxsize=None)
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
        M = sp.Matrix(degree, degree, lambda i, k: sp.Rational(powers[k][i].numerator, powers[k][i].denominator))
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


@functools.lru_cache(maxsize=None)
def _extension(base: FracField, nf) -> "NumberFieldExtension":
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

    def embed(self, f) -> "AlgebraicElement":
        """An element of the base field as an element of the extension."""
        return AlgebraicElement(self, (f,) + (self.base.zero,) * (self.degree - 1))

    def _from_anp(self, a) -> list:
        coeffs = [sp.QQ(c) for c in a.to_list()]  # descending
        return list(reversed(coeffs)) + [sp.QQ(0)] * (self.degree - len(coeffs))

    def _from_poly_expr(self, e: sp.Expr) -> "AlgebraicElement":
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
                if isinstance(e, sp.Add):
                    out = alg.zero
                    for a in e.args:
                        out = out + self.number(a)
                elif isinstance(e, sp.Mul):
                    out = alg.one
                    for a in e.args:
                        out = out * self.number(a)
                elif isinstance(e, sp.Pow) and e.exp.is_Integer:
                    base = self.number(e.base)
                    out = base ** int(e.exp) if e.exp >= 0 else alg.one / base ** int(-e.exp)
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

    def from_expr(self, expr) -> "AlgebraicElement":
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


@dataclass(frozen=True)
class Taylor:
    """``sum(c[k] * t**(val + k) for k in range(len(c))) + O(t**(val + len(c)))``.

    ``c`` are elements of the field ``K``; ``val`` may be negative (Laurent
    series). The series is known up to, not including, the absolute order
    ``val + len(c)`` (:attr:`prec`).
    """

    t: sp.Symbol
    val: int
    c: tuple
    K: FracField

    @property
    def prec(self) -> int:
        return self.val + len(self.c)

    # --- construction -------------------------------------------------------

    @classmethod
    def of(cls, expr, t: sp.Symbol, prec: int, K: FracField) -> "Taylor":
        """The series of a rational function of ``t`` up to ``O(t**prec)``."""
        expr = sp.cancel(sp.together(sp.sympify(expr)))
        num, den = sp.fraction(expr)
        pn, pd = sp.Poly(num, t), sp.Poly(den, t)
        if pn.is_zero:
            return cls(t, prec, (), K)
        vn = min(m[0] for m in pn.monoms())
        vd = min(m[0] for m in pd.monoms())
        val = vn - vd
        n = prec - val
        if n <= 0:
            return cls(t, prec, (), K)  # nothing known below O(t**prec)
        nc = tuple(K.from_expr(pn.coeff_monomial(t ** (vn + k))) for k in range(n))
        dc = tuple(K.from_expr(pd.coeff_monomial(t ** (vd + k))) for k in range(n))
        return cls(t, val, nc, K) * cls(t, 0, dc, K).inverse()

    def const(self, value, prec: int | None = None) -> "Taylor":
        """The constant ``value`` in this series' variable and field."""
        prec = self.prec if prec is None else prec
        value = value if not isinstance(value, (int, sp.Basic)) else self.K.from_expr(sp.sympify(value))
        return Taylor(self.t, 0, tuple([value] + [self.K.zero] * (prec - 1)), self.K)

    # --- access -------------------------------------------------------------

    def coeff(self, k: int):
        """The field element multiplying ``t**k``."""
        if k >= self.prec:
            raise ValueError(f"coefficient of t**{k} unknown (series known to O(t**{self.prec}))")
        i = k - self.val
        return self.c[i] if i >= 0 else self.K.zero

    def expr(self, k: int) -> sp.Expr:
        """The coefficient of ``t**k`` as a SymPy expression."""
        return self.coeff(k).as_expr()

    def leading(self):
        """``(coefficient, power)`` of the first nonzero term (SymPy), or ``(0, None)``."""
        for i, c in enumerate(self.c):
            if c != 0:
                return c.as_expr(), self.val + i
        return sp.Integer(0), None

    def normalized(self) -> "Taylor":
        """Drop leading zero coefficients (raise ``val``)."""
        i = 0
        while i < len(self.c) and self.c[i] == 0:
            i += 1
        return Taylor(self.t, self.val + i, self.c[i:], self.K)

    def truncate(self, prec: int) -> "Taylor":
        return Taylor(self.t, self.val, self.c[: max(prec - self.val, 0)], self.K)

    def shift(self, k: int) -> "Taylor":
        """Multiply by ``t**k`` (``k < 0`` divides)."""
        return Taylor(self.t, self.val + k, self.c, self.K)

    # --- arithmetic ---------------------------------------------------------

    def _lift(self, other) -> "Taylor":
        return other if isinstance(other, Taylor) else self.const(other, max(self.prec, 1))

    def _at(self, k: int):
        i = k - self.val
        return self.c[i] if 0 <= i < len(self.c) else self.K.zero

    def __add__(self, other) -> "Taylor":
        other = self._lift(other)
        val, prec = min(self.val, other.val), min(self.prec, other.prec)
        c = tuple(self._at(val + k) + other._at(val + k) for k in range(prec - val))
        return Taylor(self.t, val, c, self.K)

    __radd__ = __add__

    def __neg__(self) -> "Taylor":
        return Taylor(self.t, self.val, tuple(-c for c in self.c), self.K)

    def __sub__(self, other) -> "Taylor":
        return self + (-self._lift(other))

    def __rsub__(self, other) -> "Taylor":
        return self._lift(other) + (-self)

    def __mul__(self, other) -> "Taylor":
        if not isinstance(other, Taylor):
            k = self.K.from_expr(sp.sympify(other)) if isinstance(other, (int, sp.Basic)) else other
            return Taylor(self.t, self.val, tuple(k * c for c in self.c), self.K)
        a, b = self.normalized(), other.normalized()
        n = min(len(a.c), len(b.c))
        c = []
        for k in range(n):
            acc = self.K.zero
            for i in range(k + 1):
                acc += a.c[i] * b.c[k - i]
            c.append(acc)
        return Taylor(self.t, a.val + b.val, tuple(c), self.K)

    __rmul__ = __mul__

    def inverse(self) -> "Taylor":
        """``1/self``; needs a nonzero term."""
        a = self.normalized()
        if not a.c:
            raise ZeroDivisionError("inverse of a series with no known nonzero term")
        inv0 = 1 / a.c[0]
        out = [inv0]
        for k in range(1, len(a.c)):
            acc = self.K.zero
            for j in range(1, k + 1):
                acc += a.c[j] * out[k - j]
            out.append(-acc * inv0)
        return Taylor(self.t, -a.val, tuple(out), self.K)

    def __truediv__(self, other) -> "Taylor":
        if isinstance(other, Taylor):
            return self * other.inverse()
        return self * (1 / self.K.from_expr(sp.sympify(other)))

    # --- composition with functions (arguments with no constant term) -------

    def compose(self, coeffs) -> "Taylor":
        """``sum(coeffs(k) * self**k)`` for ``self = O(t)``; ``coeffs(k)`` rational."""
        u = self.normalized()
        if u.c and u.val < 1:
            raise ValueError("composition needs an argument with no constant term")
        prec = self.prec
        out = self.const(coeffs(0), prec)
        power = self.const(1, prec)
        for k in range(1, prec + 1):
            power = (power * u).truncate(prec)
            pn = power.normalized()
            if not pn.c or pn.val >= prec:
                break
            ck = sp.sympify(coeffs(k))
            if ck != 0:
                out = out + power * ck
        return out.truncate(prec)

    def atan(self) -> "Taylor":
        """``atan(self)`` for ``self = O(t)``."""
        return self.compose(lambda k: 0 if k % 2 == 0 else sp.Rational((-1) ** (k // 2), k))

    def log1p(self) -> "Taylor":
        """``log(1 + self)`` for ``self = O(t)``."""
        return self.compose(lambda k: 0 if k == 0 else sp.Rational((-1) ** (k + 1), k))

    def sqrt1p(self) -> "Taylor":
        """``sqrt(1 + self)`` for ``self = O(t)``."""
        return self.compose(lambda k: sp.binomial(sp.Rational(1, 2), k))

    def log(self) -> "Taylor":
        """``log(self)`` for ``self = 1 + O(t)``."""
        a = self.normalized()
        if a.val != 0 or a.c[0] != 1:
            raise ValueError("log of a series that does not start with 1")
        return (a - 1).log1p()

    def sqrt(self) -> "Taylor":
        """``sqrt(self)`` for ``c0 t**(2m) + ...`` with ``c0`` a square in the field."""
        a = self.normalized()
        if not a.c or a.val % 2:
            raise ValueError("sqrt of a series of odd or unknown valuation")
        c0 = a.c[0]
        root = sp.sqrt(sp.factor(c0.as_expr()))
        try:
            r0 = self.K.from_expr(root)
        except (ValueError, BasePolynomialError) as exc:
            raise ValueError(f"sqrt: leading coefficient {c0} is not a square in the field") from exc
        if r0 * r0 != c0:
            raise ValueError(f"sqrt: leading coefficient {c0} is not a square in the field")
        inv = 1 / c0
        rest = Taylor(self.t, 0, tuple(c * inv for c in a.c), self.K) - 1
        return rest.sqrt1p().shift(a.val // 2) * r0


def trig_series(expr: sp.Expr, t: sp.Symbol, prec: int, K: FracField, subs: dict | None = None) -> Taylor:
    """Series of a linear combination of ``exp(k t)``, ``cos(k t)``, ``sin(k t)`` and powers of ``t``.

    ``expr`` may carry a factor independent of ``t`` (e.g. the denominator of
    eq. 9). Each coefficient is built as a SymPy expression, ``subs`` applied
    (to remove ``I``), and expanded before it enters the field.
    """
    expr = sp.sympify(expr)
    num, den = sp.fraction(sp.together(expr))
    if den.has(t):
        raise ValueError("trig_series: the denominator depends on t")
    terms = sp.Add.make_args(sp.expand(num))
    coeffs = [sp.Integer(0)] * prec
    for term in terms:
        if term == 0:
            continue
        fac, rest = term.as_independent(t, as_Add=False)
        if rest == 1:
            coeffs[0] += fac
            continue
        if rest.is_Pow and rest.base == t and rest.exp.is_Integer:
            if rest.exp < prec:
                coeffs[int(rest.exp)] += fac
            continue
        if rest == t:
            if prec > 1:
                coeffs[1] += fac
            continue
        if isinstance(rest, sp.Mul) and all(isinstance(f, sp.exp) for f in rest.args):
            # exp(I nu c dt) with an irrational c splits into exp(I nu dt/2) exp(-sqrt(3) I nu dt/6)
            rest = sp.exp(sp.Add(*[f.args[0] for f in rest.args]), evaluate=False)
        if not isinstance(rest, (sp.exp, sp.cos, sp.sin)):
            raise ValueError(f"trig_series: cannot expand {rest}")
        k = sp.cancel(rest.args[0] / t)
        if k.has(t):
            raise ValueError(f"trig_series: argument {rest.args[0]} is not linear in t")
        for n in range(prec):
            if isinstance(rest, sp.exp):
                c = k**n / sp.factorial(n)
            elif isinstance(rest, sp.cos):
                c = 0 if n % 2 else (-1) ** (n // 2) * k**n / sp.factorial(n)
            else:
                c = 0 if n % 2 == 0 else (-1) ** (n // 2) * k**n / sp.factorial(n)
            coeffs[n] += fac * c
    subs = subs or {}
    inv_den = sp.expand((1 / den).subs(subs))
    out = [K.from_expr(sp.expand((c * inv_den).subs(subs))) for c in coeffs]
    return Taylor(t, 0, tuple(out), K)
