"""Overflow-free forms of the entries of A and B, exactly (SymPy).

Every entry of A and B (eqs. 10-11) is a rational function. Codegen writes it as

    e = dt**k * Omega**m * N(Omega) / d(Omega),

where ``N`` and ``d`` are polynomials in Omega whose coefficients are
polynomials in xi and the method's parameters (so that parameter combinations
such as ``2*beta - gamma`` are formed before they multiply a power of Omega),
and ``N(0)``, ``d(0)`` do not vanish identically. Their numbers are integers,
the rational ones scaled by a common denominator, or algebraic numbers
(``sqrt(3)``, the roots of a Legendre polynomial), which :mod:`.program`
emits as constants rounded once.
For ``Omega > 1`` the same entry is

    e = dt**k * Omega**(m + deg N - deg d) * N~(w) / d~(w),   w = 1/Omega,

with ``N~``, ``d~`` the reversed polynomials: every power of Omega that could
overflow is gone, and the factors left are applied one at a time, a dt factor
paired with an Omega or w factor (``dt*w = 1/omega``) so that neither a huge
Omega nor a huge dt overflows on its own (see :mod:`.program`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache, reduce

import sympy as sp

from postint.symbolic.number_fields import algebraic_numbers, by_parts, coefficient_field, is_rational_function_domain


class CodegenError(ValueError):
    """An expression codegen cannot emit (wrong symbols, not of the expected form)."""


@dataclass(frozen=True)
class Form:
    """``dt**k * Omega**m * N(Omega)/d(Omega)``; ``num``, ``den`` ascending coefficients."""

    k: int
    m: int
    num: tuple
    den: tuple

    @property
    def zero(self) -> bool:
        return not self.num

    @property
    def m_large(self) -> int:
        """The power of Omega left over for Omega > 1 (``N~(w)/d~(w)`` tends to a constant)."""
        return self.m + (len(self.num) - 1) - (len(self.den) - 1)

    def expr(self, Omega, dt) -> sp.Expr:
        N = sum((c * Omega**i for i, c in enumerate(self.num)), sp.Integer(0))
        d = sum((c * Omega**i for i, c in enumerate(self.den)), sp.Integer(0))
        return dt**self.k * Omega**self.m * N / d


def _monomial_in(expr: sp.Expr, x: sp.Symbol, what: str):
    """``expr = c * x**p`` with c free of x: return (p, c)."""
    poly = sp.Poly(expr, x)
    terms = poly.terms()
    if len(terms) != 1:
        raise CodegenError(f"{what}: {expr} is not a power of {x} times a function free of {x}")
    (p,), c = terms[0]
    return p, c


def _ascending(expr: sp.Expr, x: sp.Symbol) -> list:
    return list(reversed(sp.Poly(expr, x).all_coeffs()))


def _strip_low(coeffs: list) -> tuple:
    """Remove leading zero coefficients: ``(power removed, rest)``."""
    i = 0
    while i < len(coeffs) and coeffs[i] == 0:
        i += 1
    return i, coeffs[i:]


def is_zero(expr) -> bool:
    """Exactly: ``expr`` (a rational function over the algebraic numbers) is zero.

    The field of rational functions decides it for rational coefficients; with
    algebraic numbers (where cancelling may leave, e.g., ``sqrt(2)*sqrt(3) - sqrt(6)``)
    every coefficient of the numerator over a common denominator is decided by its
    minimal polynomial."""
    expr = sp.sympify(expr)
    if expr == 0:
        return True
    if expr.free_symbols:
        got = _field_zero(expr)
        if got is not None:
            return got
    if not any(a.is_number for a in expr.atoms(sp.Pow, sp.CRootOf)):
        K, (elem,) = sp.construct_domain([expr], field=True)
        if is_rational_function_domain(K):
            return not elem  # rational coefficients in symbols: the field's zero test, no cancelling of trees
    # over a common denominator (a product of nonzero ones, not cancelled: the numerator alone decides)
    num = sp.expand(sp.fraction(sp.together(expr))[0])
    if num == 0:
        return True
    syms = sorted(num.free_symbols, key=lambda s: s.name)
    coeffs = sp.Poly(num, *syms).coeffs() if syms else [num]
    z = sp.Dummy("z")
    return all(c == 0 or (not c.is_Rational and sp.minimal_polynomial(c, z) == z) for c in coeffs)


@lru_cache(maxsize=8192)
def _in_field(K, e: sp.Expr):
    """``e`` evaluated in the field ``K`` from its parts (sums, products, integer powers), so that
    no product is expanded as an expression tree (memoised: an entry and its parts recur in the
    checks of its form and of its program)."""
    if e.is_number or e.is_Symbol:
        return K.from_expr(e)
    out = by_parts(e, lambda a: _in_field(K, a), K.zero, K.one)
    if out is None:
        raise ValueError(f"not a rational function: {e}")
    return out


def _field_zero(expr: sp.Expr) -> bool | None:
    """The zero test of a rational function with algebraic coefficients in the field of its symbols
    over the number field of its constants (every gcd over ``QQ``), or None where that field does not
    hold it. Only for square roots of rationals: the number field of nested radicals (Lobatto(6)'s
    nodes) costs more to build than the test it would save."""
    if any(a.base.is_number and not a.exp.is_Integer and not (a.base.is_Rational and a.exp.is_Rational and a.exp.q == 2)
           for a in expr.atoms(sp.Pow)) or expr.has(sp.CRootOf):
        return None
    try:
        K = coefficient_field(*expr.free_symbols, constants=algebraic_numbers(expr))
        return not _in_field(K, expr)
    except (ValueError, ZeroDivisionError, NotImplementedError, sp.CoercionFailed, sp.PolynomialError):
        return None


def _numbers(c, gens: tuple) -> list:
    """The numeric coefficients of ``c``, a polynomial in ``gens``."""
    return sp.Poly(c, *gens).coeffs() if gens and not sp.sympify(c).is_number else [sp.sympify(c)]


def _denominator_lcm(coeffs: list, gens: tuple) -> int:
    """The least common denominator of the rational numbers of ``coeffs`` (and of the
    integer denominators of the algebraic ones, ``sqrt(3)/6`` -> 6)."""
    dens = [1]
    for c in coeffs:
        if c == 0:
            continue
        for q in _numbers(c, gens):
            if q.is_Rational:
                dens.append(int(q.q))
            else:
                den = sp.fraction(sp.together(q))[1]
                if den.is_Integer:
                    dens.append(abs(int(den)))
    return reduce(sp.ilcm, dens, 1)


def rational_form(expr, Omega: sp.Symbol, dt: sp.Symbol, gens: tuple, what: str) -> Form:
    """The :class:`Form` of ``expr``; raises :class:`CodegenError` if it has none.

    ``gens``: the other symbols allowed (xi and the method's parameters), in order.
    """
    expr = sp.sympify(expr)
    allowed = {Omega, dt, *gens}
    extra = expr.free_symbols - allowed
    if extra:
        names = ", ".join(sorted(s.name for s in extra))
        raise CodegenError(f"{what}: free symbols {names} are not among the kernel's arguments")
    if expr == 0:
        return Form(0, 0, (), (sp.Integer(1),))
    N, D = sp.fraction(sp.cancel(sp.together(expr)))
    kn, N = _monomial_in(N, dt, what)
    kd, D = _monomial_in(D, dt, what)
    mn, num = _strip_low(_ascending(N, Omega))
    md, den = _strip_low(_ascending(D, Omega))
    L = _denominator_lcm(num + den, gens)
    num = tuple(sp.factor(sp.expand(c * L)) for c in num)
    den = tuple(sp.factor(sp.expand(c * L)) for c in den)
    # a positive constant term of d keeps the printed forms close to the paper's
    if den[0].could_extract_minus_sign():
        num = tuple(sp.factor(-c) for c in num)
        den = tuple(sp.factor(-c) for c in den)
    form = Form(int(kn - kd), int(mn - md), num, den)
    if not is_zero(form.expr(Omega, dt) - expr):
        raise CodegenError(f"{what}: internal error, the form does not reproduce {expr}")
    return form
