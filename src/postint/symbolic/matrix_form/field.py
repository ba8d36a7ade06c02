"""Exact arithmetic of the matrix form: canonical zero tests, readable exact forms, and
:class:`Field`, the smallest SymPy domain holding a step's coefficients, with the linear
algebra the solve plan needs (row echelon form, left null space, inverse, determinant, solve).
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic.methods.derived import exact_zero
from postint.symbolic.number_fields import AlgebraicElement, by_parts, coefficient_field


def _simp(e) -> sp.Expr:
    e = sp.cancel(sp.together(sp.sympify(e)))
    return sp.Integer(0) if e != 0 and exact_zero(e) else e


def _is_zero(e) -> bool:
    return e == 0 or exact_zero(e)


def _tidy(e) -> sp.Expr:
    """A readable exact form: factored, radicals rationalised."""
    e = _simp(e)
    if e.is_number:
        return sp.nsimplify(sp.radsimp(e)) if not e.is_Rational else e
    return sp.factor(e)


class Field:
    """Exact arithmetic in the smallest SymPy domain holding the given numbers and expressions
    (``QQ``, ``QQ<sqrt(3)>``, ``ZZ(beta, gamma)``, the rational functions over an algebraic
    field such as ``QQ<sqrt(5)>(rho_inf)``, else ``EX``): canonical elements, so that a zero
    test is exact and cheap.

    Over rational functions with algebraic coefficients the elements are computed as
    coordinates ``sum f_i theta**i`` with ``f_i`` in ``QQ(symbols)``
    (:class:`~postint.symbolic.number_fields.NumberFieldExtension`: every gcd over ``QQ``,
    where SymPy's frac field over ``QQ<theta>`` takes a gcd over the number field per
    product); ``K`` is then that frac field, used only to read a denominator's factors."""

    def __init__(self, exprs):
        exprs = [sp.sympify(e) for e in exprs] + [sp.Integer(1)]
        self.ext = None  # the coordinate arithmetic over QQ(symbols)(theta), where it is used
        self.K, _ = sp.construct_domain(exprs, field=True, extension=True)
        if getattr(self.K, "is_EX", False):
            # parameters over radicals (a mixed Pade member's rho_inf with its Lobatto nodes):
            # the rational functions over the algebraic field, where EX would cancel expressions
            symbols = sorted(set().union(*(e.free_symbols for e in exprs)), key=sp.default_sort_key)
            radicals = sorted({a for e in exprs for a in e.atoms(sp.Pow)
                               if a.base.is_number and a.exp.is_Rational and not a.exp.is_Integer}, key=sp.default_sort_key)
            if symbols and radicals:
                K = sp.QQ.algebraic_field(*radicals).frac_field(*symbols)
                try:
                    [K.from_sympy(e) for e in exprs]
                except (sp.CoercionFailed, sp.PolynomialError):
                    pass  # not rational in the symbols over those radicals: EX stays
                else:
                    self.K = K
                    self.ext = coefficient_field(*symbols, constants=radicals)
        if self.ext is not None:
            self.zero, self.one = self.ext.zero, self.ext.one
        else:
            self.zero, self.one = self.K.zero, self.K.one
        self._denominators = {}
        self._numbers = {}

    def __call__(self, e):
        e = sp.sympify(e)
        if self.ext is not None:
            return self.ext.from_expr(e)
        if e.is_number and getattr(self.K, "is_Algebraic", False):
            return self._number(e)
        return self.K.from_sympy(e)

    def _number(self, e):
        """A number of the algebraic field ``K``, from its parts (sums, products, integer powers;
        each radical converted once, memoised): SymPy's conversion of a whole number finds its
        minimal polynomial and the field isomorphism anew. Elements of ``K`` are its unique
        coordinates, so the result is the whole number's."""
        hit = self._numbers.get(e)
        if hit is not None:
            return hit
        K = self.K
        out = None
        try:
            out = by_parts(e, self._number, K.zero, K.one)
        except (sp.CoercionFailed, ValueError, NotImplementedError, ZeroDivisionError):
            out = None  # a part outside K (a product in it, its factors not): the whole number
        if out is None:
            out = K.from_sympy(e)
        self._numbers[e] = out
        return out

    def sympy(self, x) -> sp.Expr:
        if isinstance(x, AlgebraicElement):
            return x.as_expr()
        return self.K.to_sympy(x)

    def is_zero(self, x) -> bool:
        if isinstance(x, AlgebraicElement):
            return not x
        return self.K.is_zero(x)

    def _ground_denominator(self, x) -> bool:
        """``x`` is a polynomial in the parameters (its denominator a number)."""
        if isinstance(x, AlgebraicElement):
            return all(c.denom.is_ground for c in x.c)
        return bool(getattr(self.K, "is_FractionField", False)) and x.denom.is_ground

    def is_const(self, x) -> bool:
        """Free of the parameters (a number of the domain)."""
        if isinstance(x, AlgebraicElement):
            return all(c.numer.is_ground and c.denom.is_ground for c in x.c)
        if getattr(self.K, "is_FractionField", False):
            return x.numer.is_ground and x.denom.is_ground
        if getattr(self.K, "is_EX", False) or getattr(self.K, "is_EXRAW", False):
            return self.sympy(x).is_number
        return True

    def cost(self, x) -> tuple:
        """Pivot preference: a number first, then the shortest (the choice changes the work,
        never the reduced echelon form, which is unique)."""
        return (0 if self.is_const(x) else 1, len(str(x.c if isinstance(x, AlgebraicElement) else x)))

    def rref(self, rows: list, ncols: int) -> tuple:
        """Reduced row echelon form: ``(rows, pivot columns)``, numbers preferred as pivots."""
        R = [list(row) for row in rows]
        pivots, r = [], 0
        for j in range(ncols):
            cand = [i for i in range(r, len(R)) if not self.is_zero(R[i][j])]
            if not cand:
                continue
            i = min(cand, key=lambda i: (self.cost(R[i][j]), i))
            R[r], R[i] = R[i], R[r]
            inv = self.one / R[r][j]  # one inversion per pivot (in an algebraic field each is a gcdex)
            R[r] = [e if self.is_zero(e) else e * inv for e in R[r]]
            for k in range(len(R)):
                if k != r and not self.is_zero(R[k][j]):
                    f = R[k][j]
                    R[k] = [x if self.is_zero(y) else x - f * y for x, y in zip(R[k], R[r])]
            pivots.append(j)
            r += 1
            if r == len(R):
                break
        return R, pivots

    def left_nullspace(self, rows: list) -> list:
        """A basis of ``{w : sum_i w_i rows[i] = 0}``."""
        m = len(rows)
        if m == 0:
            return []
        p = len(rows[0])
        if p == 0:
            return [[self.one if i == k else self.zero for i in range(m)] for k in range(m)]
        R, piv = self.rref([[rows[i][j] for i in range(m)] for j in range(p)], m)
        basis = []
        for f in (j for j in range(m) if j not in piv):
            w = [self.zero] * m
            w[f] = self.one
            for r, pc in enumerate(piv):
                w[pc] = -R[r][f]
            basis.append(self.primitive(w))
        return basis

    def primitive(self, w: list) -> list:
        """``w`` times a common factor that clears the parameters from its denominators
        (a relation then divides only where it has to)."""
        if not getattr(self.K, "is_FractionField", False):
            return w
        den = self.one
        for x in w:
            if not self.is_zero(x) and not self._ground_denominator(x):
                d = self(sp.factor(self.sympy(x)).as_numer_denom()[1])
                den = den * d / self(sp.gcd(self.sympy(den), self.sympy(d)))
        return [x * den for x in w]

    def denominators(self, x) -> dict:
        """The parameter-dependent irreducible factors of ``x``'s denominator, by their text."""
        if self.is_zero(x) or self.is_const(x) or self._ground_denominator(x):
            return {}
        key = str(x.c if isinstance(x, AlgebraicElement) else x)
        if key not in self._denominators:
            if isinstance(x, AlgebraicElement):
                x = self.K.from_sympy(x.as_expr())
            if getattr(self.K, "is_FractionField", False):
                found = {str(f): f.as_expr() for f, _ in x.denom.factor_list()[1] if not f.is_ground}
            else:
                den = sp.fraction(sp.cancel(self.sympy(x)))[1]
                found = {str(f): f for f, _ in sp.factor_list(den)[1] if not f.is_number}
            self._denominators[key] = found
        return self._denominators[key]

    def inverse(self, A: list) -> list | None:
        n = len(A)
        R, piv = self.rref([list(A[i]) + [self.one if i == j else self.zero for j in range(n)] for i in range(n)], n)
        return [R[i][n:] for i in range(n)] if piv == list(range(n)) else None

    def det(self, A: list):
        """The determinant, by elimination (the product of the pivots)."""
        R = [list(row) for row in A]
        n, out = len(R), self.one
        for j in range(n):
            i = next((i for i in range(j, n) if not self.is_zero(R[i][j])), None)
            if i is None:
                return self.zero
            if i != j:
                R[i], R[j] = R[j], R[i]
                out = -out
            out = out * R[j][j]
            inv = self.one / R[j][j]
            for k in range(j + 1, n):
                f = R[k][j] * inv
                R[k] = [x - f * y for x, y in zip(R[k], R[j])]
        return out

    def solve(self, eqs: list, n: int) -> list | None:
        """The unique solution of the linear equations ``row[:n] . x = row[n]``, or None."""
        R, piv = self.rref([list(e) for e in eqs], n + 1)
        if n in piv or piv != list(range(n)):
            return None
        return [R[i][n] for i in range(n)]
