"""Truncated power series in one variable with exact coefficients.

The accuracy measures (local truncation errors, adr, rpe, the shift of the
resonance) are leading terms of Taylor series of rational functions composed
with ``exp``, ``sin``, ``cos``, ``atan``, ``log`` and ``sqrt``. ``sympy.series``
gets them, but slowly (seconds per entry with symbolic coefficients), and
``sympy.cancel`` on expression trees is not much faster. Here the
coefficients live in an exact field (:mod:`postint.symbolic.number_fields`):
rational functions over ``QQ``, or over a number field ``QQ(theta)`` where
the method has algebraic constants; every coefficient is canonical and a zero
test is exact.

The number fields' names (:func:`coefficient_field`, :func:`algebraic_numbers`,
:class:`NumberFieldExtension`, ...) are importable from here too, as before they had a module
of their own.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy.polys.fields import FracField
from sympy.polys.polyerrors import BasePolynomialError

from postint.symbolic.number_fields import (
    AlgebraicElement,
    NumberFieldExtension,
    algebraic_numbers,
    coefficient_field,
    field_matrix,
    is_rational_function_domain,
    number_field,
)

__all__ = [
    "AlgebraicElement", "NumberFieldExtension", "Taylor", "algebraic_numbers", "coefficient_field", "field_matrix",
    "is_rational_function_domain", "number_field", "trig_series",
]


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
    def of(cls, expr, t: sp.Symbol, prec: int, K: FracField) -> Taylor:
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

    def const(self, value, prec: int | None = None) -> Taylor:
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

    def normalized(self) -> Taylor:
        """Drop leading zero coefficients (raise ``val``)."""
        i = 0
        while i < len(self.c) and self.c[i] == 0:
            i += 1
        return Taylor(self.t, self.val + i, self.c[i:], self.K)

    def truncate(self, prec: int) -> Taylor:
        return Taylor(self.t, self.val, self.c[: max(prec - self.val, 0)], self.K)

    def shift(self, k: int) -> Taylor:
        """Multiply by ``t**k`` (``k < 0`` divides)."""
        return Taylor(self.t, self.val + k, self.c, self.K)

    # --- arithmetic ---------------------------------------------------------

    def _lift(self, other) -> Taylor:
        return other if isinstance(other, Taylor) else self.const(other, max(self.prec, 1))

    def _at(self, k: int):
        i = k - self.val
        return self.c[i] if 0 <= i < len(self.c) else self.K.zero

    def __add__(self, other) -> Taylor:
        other = self._lift(other)
        val, prec = min(self.val, other.val), min(self.prec, other.prec)
        c = tuple(self._at(val + k) + other._at(val + k) for k in range(prec - val))
        return Taylor(self.t, val, c, self.K)

    __radd__ = __add__

    def __neg__(self) -> Taylor:
        return Taylor(self.t, self.val, tuple(-c for c in self.c), self.K)

    def __sub__(self, other) -> Taylor:
        return self + (-self._lift(other))

    def __rsub__(self, other) -> Taylor:
        return self._lift(other) + (-self)

    def __mul__(self, other) -> Taylor:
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

    def inverse(self) -> Taylor:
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

    def __truediv__(self, other) -> Taylor:
        if isinstance(other, Taylor):
            return self * other.inverse()
        return self * (1 / self.K.from_expr(sp.sympify(other)))

    # --- composition with functions (arguments with no constant term) -------

    def compose(self, coeffs) -> Taylor:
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

    def atan(self) -> Taylor:
        """``atan(self)`` for ``self = O(t)``."""
        return self.compose(lambda k: 0 if k % 2 == 0 else sp.Rational((-1) ** (k // 2), k))

    def log1p(self) -> Taylor:
        """``log(1 + self)`` for ``self = O(t)``."""
        return self.compose(lambda k: 0 if k == 0 else sp.Rational((-1) ** (k + 1), k))

    def sqrt1p(self) -> Taylor:
        """``sqrt(1 + self)`` for ``self = O(t)``."""
        return self.compose(lambda k: sp.binomial(sp.Rational(1, 2), k))

    def log(self) -> Taylor:
        """``log(self)`` for ``self = 1 + O(t)``."""
        a = self.normalized()
        if a.val != 0 or a.c[0] != 1:
            raise ValueError("log of a series that does not start with 1")
        return (a - 1).log1p()

    def sqrt(self) -> Taylor:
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
