"""Quadrature rules on [0, 1]: exact nodes and weights (issue 2)."""

import pytest
import sympy as sp
from sympy.integrals.quadrature import gauss_legendre as sympy_gl
from sympy.integrals.quadrature import gauss_lobatto as sympy_gll

from postint.symbolic.methods import quadrature as Q

DIGITS = 30


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_gauss_legendre_matches_sympy_numeric_rule(n):
    rule = Q.gauss_legendre(n)
    xs, ws = sympy_gl(n, DIGITS)  # on [-1, 1]
    for c, w, xr, wr in zip(rule.nodes, rule.weights, xs, ws):
        # the exact node/weight at 30 digits agrees with SymPy's numeric rule to its precision
        assert abs(sp.N(c, DIGITS) - (1 + xr) / 2) < sp.Float(10) ** (2 - DIGITS)
        assert abs(sp.N(w, DIGITS) - wr / 2) < sp.Float(10) ** (2 - DIGITS)
    assert rule.degree() == 2 * n - 1


@pytest.mark.parametrize("n", [2, 3, 4, 5])
def test_gauss_lobatto_matches_sympy_numeric_rule(n):
    rule = Q.gauss_lobatto(n)
    xs, ws = sympy_gll(n, DIGITS)
    for c, w, xr, wr in zip(rule.nodes, rule.weights, xs, ws):
        assert abs(sp.N(c, DIGITS) - (1 + xr) / 2) < sp.Float(10) ** (2 - DIGITS)
        assert abs(sp.N(w, DIGITS) - wr / 2) < sp.Float(10) ** (2 - DIGITS)
    assert rule.degree() == 2 * n - 3


def test_nodes_and_weights_are_exact_not_floats():
    for rule in (Q.gauss_legendre(3), Q.gauss_lobatto(4), Q.simpson(), Q.trapezoid()):
        for e in rule.nodes + rule.weights:
            assert not e.atoms(sp.Float), (rule.name, e)


def test_simpson_is_three_point_lobatto_and_degrees():
    assert Q.gauss_lobatto(3).nodes == Q.simpson().nodes
    assert Q.gauss_lobatto(3).weights == Q.simpson().weights
    assert Q.simpson().degree() == 3
    assert Q.trapezoid().degree() == 1
    assert Q.one_point(sp.Rational(1, 2)).degree() == 1
    assert Q.one_point(sp.Rational(1, 3)).degree() == 0


def test_exact_rule_integrates_symbolically():
    s = sp.Symbol("s")
    assert Q.exact().integrate((1 - s) * s**2, s) == sp.Rational(1, 12)


def test_bad_rule_sizes_are_rejected():
    with pytest.raises(ValueError, match="n must be"):
        Q.gauss_legendre(0)
    with pytest.raises(ValueError, match="n must be"):
        Q.gauss_lobatto(1)
    with pytest.raises(ValueError, match="nodes"):
        Q.Rule("bad", (0, 1), (1,))
