"""Quadrature rules on [0, 1] with exact nodes and weights (section 3).

A rule approximates ``integral_0^1 g(s) ds`` by ``sum(w_i * g(c_i))``. Nodes
and weights are exact SymPy numbers (rationals, radicals or symbols), never
floats: Gauss-Legendre and Gauss-Lobatto nodes are the exact roots of the
Legendre polynomials, checked in the tests against SymPy's numeric
``gauss_legendre`` and ``gauss_lobatto``.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class Rule:
    """A quadrature rule on [0, 1]: ``nodes`` and ``weights`` as exact expressions.

    ``exact=True`` marks exact integration (no nodes): the integral is taken
    symbolically.
    """

    name: str
    nodes: tuple = ()
    weights: tuple = ()
    exact: bool = False

    def __post_init__(self):
        if len(self.nodes) != len(self.weights):
            raise ValueError(f"rule {self.name!r}: {len(self.nodes)} nodes but {len(self.weights)} weights")

    def integrate(self, g: sp.Expr, s: sp.Symbol) -> sp.Expr:
        """Apply the rule to ``g(s)`` on [0, 1]."""
        if self.exact:
            return sp.integrate(sp.expand(g), (s, 0, 1))
        return sp.Add(*[w * g.subs(s, c) for c, w in zip(self.nodes, self.weights)])

    def degree(self, max_degree: int = 40) -> int:
        """Highest ``k`` such that the rule integrates ``s**j`` exactly for all ``j <= k``."""
        if self.exact:
            return max_degree
        s = sp.Symbol("s")
        for k in range(max_degree + 1):
            err = sp.nsimplify(sp.simplify(self.integrate(s**k, s) - sp.Rational(1, k + 1)))
            if err != 0:
                return k - 1
        return max_degree


def one_point(c, w=1, name: str | None = None) -> Rule:
    """One point at position ``c`` with weight ``w`` (symbols allowed: Newmark)."""
    c, w = sp.sympify(c), sp.sympify(w)
    return Rule(name or f"one_point({c}, {w})", (c,), (w,))


def trapezoid() -> Rule:
    return Rule("trapezoid", (sp.Integer(0), sp.Integer(1)), (sp.Rational(1, 2), sp.Rational(1, 2)))


def simpson() -> Rule:
    return Rule(
        "simpson",
        (sp.Integer(0), sp.Rational(1, 2), sp.Integer(1)),
        (sp.Rational(1, 6), sp.Rational(2, 3), sp.Rational(1, 6)),
    )


def simpson38() -> Rule:
    """Simpson's 3/8 rule: nodes 0, 1/3, 2/3, 1, weights 1/8, 3/8, 3/8, 1/8 (degree 3)."""
    third = sp.Rational(1, 3)
    return Rule(
        "simpson38",
        (sp.Integer(0), third, 2 * third, sp.Integer(1)),
        (sp.Rational(1, 8), sp.Rational(3, 8), sp.Rational(3, 8), sp.Rational(1, 8)),
    )


def exact() -> Rule:
    return Rule("exact", exact=True)


def _exact_roots(p: sp.Expr, t: sp.Symbol) -> list:
    """Exact real roots of ``p`` in increasing order: radicals where SymPy finds them."""
    found = sp.roots(sp.Poly(p, t), t)
    if sum(found.values()) == sp.degree(p, t):
        vals = []
        for r, m in found.items():
            vals += [sp.radsimp(r)] * m
        return sorted(vals, key=lambda r: float(r))
    return list(sp.Poly(p, t).all_roots())


def gauss_legendre(n: int) -> Rule:
    """n-point Gauss-Legendre rule on [0, 1] (degree 2n - 1), exact nodes and weights."""
    if n < 1:
        raise ValueError(f"gauss_legendre: n must be >= 1, got {n}")
    t = sp.Symbol("t")
    P = sp.legendre(n, t)
    dP = sp.diff(P, t)
    roots = _exact_roots(P, t)
    nodes = tuple(sp.radsimp((1 + r) / 2) for r in roots)
    weights = tuple(sp.radsimp(sp.simplify(1 / ((1 - r**2) * dP.subs(t, r) ** 2))) for r in roots)
    return Rule(f"gauss_legendre({n})", nodes, weights)


def gauss_lobatto(n: int) -> Rule:
    """n-point Gauss-Lobatto rule on [0, 1] (ends included, degree 2n - 3)."""
    if n < 2:
        raise ValueError(f"gauss_lobatto: n must be >= 2, got {n}")
    t = sp.Symbol("t")
    P = sp.legendre(n - 1, t)
    inner = _exact_roots(sp.diff(P, t), t) if n > 2 else []
    roots = [sp.Integer(-1)] + inner + [sp.Integer(1)]
    nodes = tuple(sp.radsimp((1 + r) / 2) for r in roots)
    weights = tuple(sp.radsimp(sp.simplify(sp.Integer(1) / (n * (n - 1) * P.subs(t, r) ** 2))) for r in roots)
    return Rule(f"gauss_lobatto({n})", nodes, weights)


#: the rule constructors by name, as a design-space spec writes them
#: (``one_point(c, w)``, ``gauss_legendre(n)``, ``simpson``, ...)
RULES: dict = {
    "one_point": one_point,
    "trapezoid": trapezoid,
    "simpson": simpson,
    "simpson38": simpson38,
    "gauss_legendre": gauss_legendre,
    "gauss_lobatto": gauss_lobatto,
    "exact": exact,
}


def by_name(name: str, *args) -> Rule:
    """The rule ``name(*args)``: ``by_name("gauss_legendre", 3)``, ``by_name("simpson")``.

    Raises ``ValueError`` listing the known names for any other.
    """
    try:
        make = RULES[name]
    except KeyError:
        raise ValueError(f"unknown quadrature rule {name!r}; known: {', '.join(RULES)}") from None
    return make(*args)
