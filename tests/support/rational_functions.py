"""Exact comparison of rational functions for the tests, without simplifying expression trees.

An expression is read into SymPy's field of rational functions in its symbols over ZZ (the same
field as over QQ, with the faster gcd). Numerator and denominator are read apart, so no
multivariate gcd is needed: ``a == b`` exactly when ``num(a) den(b) - num(b) den(a)`` is the zero
polynomial. Irrational constants (a Gauss rule's sqrt(21)) are written as polynomials in one
primitive element theta of the number field they generate (SymPy's ``algebraic_field``), theta
is a further variable, and the difference is zero exactly when its remainder by theta's minimal
polynomial is (that polynomial is irreducible).
"""

from __future__ import annotations

import sympy as sp


def _flat(parts) -> list:
    out = []
    for p in parts:
        if isinstance(p, (list, tuple, sp.MatrixBase)):
            out += _flat(list(p))
        else:
            out.append(sp.sympify(p))
    return out


def constants(*parts) -> list:
    """The irrational numeric constants (powers of numbers) in ``parts``, sorted."""
    return sorted({p for e in _flat(parts) for p in e.atoms(sp.Pow) if p.is_number and not p.is_Rational},
                  key=sp.default_sort_key)


def field(*parts, first=()):
    """The field of rational functions in the symbols of ``parts`` (``first`` leading, the rest by name)."""
    exprs = _flat(parts)
    rest = sorted(set().union(*(e.free_symbols for e in exprs)) - set(first), key=lambda s: s.name)
    alg = constants(*exprs)
    ground = sp.QQ.algebraic_field(*alg) if alg else sp.ZZ
    return ground.frac_field(*first, *rest)


def fraction(F, expr) -> tuple:
    """``(numerator, denominator)`` of ``expr`` as polynomials of ``F``'s ring, not reduced."""
    n, d = (F.from_sympy(part) for part in sp.fraction(sp.sympify(expr)))
    return F.numer(n) * F.denom(d), F.denom(n) * F.numer(d)


THETA = sp.Symbol("theta_primitive")


def _primitive(alg: list) -> tuple:
    """``({constant: polynomial in THETA}, minimal polynomial of THETA)`` for the constants ``alg``."""
    K = sp.QQ.algebraic_field(*alg)
    as_poly = lambda c: sum(sp.Rational(q) * THETA**k for k, q in enumerate(reversed(K.from_sympy(c).to_list())))  # noqa: E731
    minimal = sum(sp.Rational(q) * THETA**k for k, q in enumerate(reversed(K.mod.to_list())))
    return {c: as_poly(c) for c in alg}, minimal


def equal(a, b, primitive: tuple | None = None) -> bool:
    """``a == b`` exactly, for rational functions of symbols over the algebraic numbers.

    ``primitive``: ``_primitive`` of a set of constants that holds all of ``a``'s and ``b``'s (a
    matrix's, found once: a primitive element costs a PSLQ per constant)."""
    a, b = sp.sympify(a), sp.sympify(b)
    alg = constants(a, b)
    minimal = None
    if alg:
        subs, minimal = primitive if primitive is not None else _primitive(alg)
        a, b = a.xreplace(subs), b.xreplace(subs)
        assert not constants(a, b), f"irrational constants left after writing them in theta: {constants(a, b)}"
    F = field(a, b, first=(THETA,) if alg else ())
    na, da = fraction(F, a)
    nb, db = fraction(F, b)
    diff = na * db - nb * da
    if minimal is None:
        return not diff
    # the remainder by theta's minimal polynomial (monic, over QQ; theta is the first, main variable)
    Q = sp.QQ[tuple(F.symbols)].ring
    return not Q.from_dict({k: sp.QQ(int(v)) for k, v in diff.to_dict().items()}).rem(
        Q(sp.Poly(minimal, THETA).monic().as_expr()))


def matrices_equal(A: sp.MatrixBase, B: sp.MatrixBase) -> bool:
    if A.shape != B.shape:
        return False
    alg = constants(A, B)
    primitive = _primitive(alg) if alg else None
    return all(equal(A[i, j], B[i, j], primitive) for i in range(A.shape[0]) for j in range(A.shape[1]))
