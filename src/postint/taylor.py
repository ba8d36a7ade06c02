"""Truncated power series in one variable with exact coefficients.

The accuracy measures (local truncation errors, adr, rpe, the shift of the
resonance) are leading terms of Taylor series of rational functions composed
with ``exp``, ``sin``, ``cos``, ``atan``, ``log`` and ``sqrt``. ``sympy.series``
gets them, but slowly (seconds per entry with symbolic coefficients); this
does the same arithmetic on coefficient lists, which keeps ``make derive``
within its budget. Coefficients are kept canonical with ``sympy.cancel``.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


def _canon(c) -> sp.Expr:
    c = sp.sympify(c)
    if c.is_Rational:
        return c
    return sp.cancel(sp.expand(c))


@dataclass(frozen=True)
class Taylor:
    """``sum(c[k] * t**(val + k) for k in range(len(c))) + O(t**(val + len(c)))``.

    ``val`` may be negative (Laurent series). The series is known up to, not
    including, the absolute order ``val + len(c)`` (:attr:`prec`).
    """

    t: sp.Symbol
    val: int
    c: tuple

    @property
    def prec(self) -> int:
        return self.val + len(self.c)

    # --- construction -------------------------------------------------------

    @classmethod
    def of(cls, expr, t: sp.Symbol, prec: int) -> "Taylor":
        """The series of a rational function of ``t`` up to ``O(t**prec)``."""
        expr = sp.cancel(sp.together(sp.sympify(expr)))
        num, den = sp.fraction(expr)
        pn, pd = sp.Poly(num, t), sp.Poly(den, t)
        if pn.is_zero:
            return cls(t, prec, ())
        vn = min(m[0] for m in pn.monoms())
        vd = min(m[0] for m in pd.monoms())
        val = vn - vd
        n = max(prec - val, 0)
        nc = [_canon(pn.coeff_monomial(t ** (vn + k))) for k in range(n)]
        dc = [_canon(pd.coeff_monomial(t ** (vd + k))) for k in range(n)]
        return cls(t, val, tuple(nc)) * cls(t, 0, tuple(dc)).inverse()

    @classmethod
    def const(cls, value, t: sp.Symbol, prec: int) -> "Taylor":
        return cls(t, 0, tuple([_canon(value)] + [sp.Integer(0)] * (prec - 1)))

    @classmethod
    def from_function(cls, coeff, t: sp.Symbol, prec: int) -> "Taylor":
        """``sum(coeff(k) t**k)`` for ``k < prec``."""
        return cls(t, 0, tuple(_canon(coeff(k)) for k in range(prec)))

    # --- access -------------------------------------------------------------

    def coefficients(self, prec: int | None = None) -> list:
        """Coefficients of ``t**0 .. t**(prec-1)`` (the series must be known that far)."""
        prec = self.prec if prec is None else prec
        if prec > self.prec:
            raise ValueError(f"series known to O(t**{self.prec}), asked for {prec}")
        if self.val < 0 and any(c != 0 for c in self.c[: -self.val]):
            raise ValueError("series has negative powers")
        return [self.coeff(k) for k in range(prec)]

    def coeff(self, k: int) -> sp.Expr:
        if k >= self.prec:
            raise ValueError(f"coefficient of t**{k} unknown (series known to O(t**{self.prec}))")
        i = k - self.val
        return self.c[i] if i >= 0 else sp.Integer(0)

    def leading(self):
        """``(coefficient, power)`` of the first nonzero term, or ``(0, None)`` if none is known."""
        for i, c in enumerate(self.c):
            if c != 0:
                return c, self.val + i
        return sp.Integer(0), None

    def normalized(self) -> "Taylor":
        """Drop leading zero coefficients (raise ``val``)."""
        i = 0
        while i < len(self.c) and self.c[i] == 0:
            i += 1
        return Taylor(self.t, self.val + i, self.c[i:])

    def truncate(self, prec: int) -> "Taylor":
        return Taylor(self.t, self.val, self.c[: max(prec - self.val, 0)])

    def shift(self, k: int) -> "Taylor":
        """Multiply by ``t**k`` (``k < 0`` divides)."""
        return Taylor(self.t, self.val + k, self.c)

    # --- arithmetic ---------------------------------------------------------

    def _lift(self, other) -> "Taylor":
        if isinstance(other, Taylor):
            return other
        return Taylor.const(other, self.t, max(self.prec, 1))

    def __add__(self, other) -> "Taylor":
        other = self._lift(other)
        val, prec = min(self.val, other.val), min(self.prec, other.prec)
        c = [_canon(self.coeff_any(val + k) + other.coeff_any(val + k)) for k in range(prec - val)]
        return Taylor(self.t, val, tuple(c))

    __radd__ = __add__

    def coeff_any(self, k: int) -> sp.Expr:
        i = k - self.val
        return self.c[i] if 0 <= i < len(self.c) else sp.Integer(0)

    def __neg__(self) -> "Taylor":
        return Taylor(self.t, self.val, tuple(-c for c in self.c))

    def __sub__(self, other) -> "Taylor":
        return self + (-self._lift(other))

    def __rsub__(self, other) -> "Taylor":
        return self._lift(other) + (-self)

    def __mul__(self, other) -> "Taylor":
        if not isinstance(other, Taylor):
            other = sp.sympify(other)
            return Taylor(self.t, self.val, tuple(_canon(other * c) for c in self.c))
        a, b = self.normalized(), other.normalized()
        n = min(len(a.c), len(b.c))
        c = [_canon(sp.Add(*[a.c[i] * b.c[k - i] for i in range(k + 1)])) for k in range(n)]
        return Taylor(self.t, a.val + b.val, tuple(c))

    __rmul__ = __mul__

    def inverse(self) -> "Taylor":
        """``1/self``; the leading coefficient must be nonzero after normalisation."""
        a = self.normalized()
        if not a.c:
            raise ZeroDivisionError("inverse of a series with no known nonzero term")
        c0 = a.c[0]
        out = [_canon(1 / c0)]
        for k in range(1, len(a.c)):
            out.append(_canon(-sp.Add(*[a.c[j] * out[k - j] for j in range(1, k + 1)]) / c0))
        return Taylor(self.t, -a.val, tuple(out))

    def __truediv__(self, other) -> "Taylor":
        if isinstance(other, Taylor):
            return self * other.inverse()
        return self * (1 / sp.sympify(other))

    def __pow__(self, k: int) -> "Taylor":
        if not isinstance(k, int) or k < 1:
            raise ValueError("only positive integer powers")
        out = self
        for _ in range(k - 1):
            out = out * self
        return out

    # --- composition with functions (arguments with no constant term) -------

    def _compose(self, coeffs) -> "Taylor":
        """``sum(coeffs[k] * self**k)`` for a series ``self = O(t)``."""
        u = self.normalized()
        if u.c and u.val < 1:
            raise ValueError("composition needs an argument with no constant term")
        prec = self.prec
        out = Taylor(self.t, 0, tuple([coeffs(0)] + [sp.Integer(0)] * (prec - 1)))
        power = Taylor.const(1, self.t, prec)
        for k in range(1, prec + 1):
            power = (power * u).truncate(prec)
            if power.normalized().val >= prec or not power.normalized().c:
                break
            ck = coeffs(k)
            if ck != 0:
                out = out + power * ck
        return out.truncate(prec)

    def atan(self) -> "Taylor":
        """``atan(self)`` for ``self = O(t)``."""
        return self._compose(lambda k: sp.Integer(0) if k % 2 == 0 else sp.Rational((-1) ** (k // 2), k))

    def log1p(self) -> "Taylor":
        """``log(1 + self)`` for ``self = O(t)``."""
        return self._compose(lambda k: sp.Integer(0) if k == 0 else sp.Rational((-1) ** (k + 1), k))

    def exp(self) -> "Taylor":
        """``exp(self)`` for ``self = O(t)``."""
        return self._compose(lambda k: sp.Rational(1, sp.factorial(k)))

    def sqrt1p(self) -> "Taylor":
        """``sqrt(1 + self)`` for ``self = O(t)``."""
        return self._compose(lambda k: sp.binomial(sp.Rational(1, 2), k))

    def log(self) -> "Taylor":
        """``log(self)`` for ``self = c0 + O(t)``, ``c0 != 0`` (``log(c0)`` kept symbolic)."""
        a = self.normalized()
        if a.val != 0:
            raise ValueError("log of a series with a zero or pole at 0")
        c0 = a.c[0]
        rest = (a * (1 / c0)) - 1
        return rest.log1p() + sp.log(c0)

    def sqrt(self) -> "Taylor":
        """``sqrt(self)`` for a series ``c0 t**(2m) + ...`` (``sqrt(c0)`` kept symbolic)."""
        a = self.normalized()
        if a.val % 2:
            raise ValueError("sqrt of a series of odd valuation")
        c0 = a.c[0]
        rest = Taylor(self.t, 0, tuple(_canon(c / c0) for c in a.c)) - 1
        return rest.sqrt1p().shift(a.val // 2) * sp.sqrt(c0)


def trig_series(kind: str, k, t: sp.Symbol, prec: int) -> Taylor:
    """``exp(k t)``, ``cos(k t)`` or ``sin(k t)`` up to ``O(t**prec)``, ``k`` any expression."""
    k = sp.sympify(k)
    if kind == "exp":
        return Taylor.from_function(lambda n: k**n / sp.factorial(n), t, prec)
    if kind == "cos":
        return Taylor.from_function(lambda n: 0 if n % 2 else (-1) ** (n // 2) * k**n / sp.factorial(n), t, prec)
    if kind == "sin":
        return Taylor.from_function(lambda n: 0 if n % 2 == 0 else (-1) ** (n // 2) * k**n / sp.factorial(n), t, prec)
    raise ValueError(f"unknown function {kind!r}")
