"""The fast exact routes against the slow ones they replace: a zero test and a two-state ``(p, q)``.

``codegen.forms.is_zero`` decides rational functions in symbols by the fraction field's zero test and
keeps the minimal-polynomial route for algebraic numbers, where the field would take ``sqrt(3)`` as
an unrelated generator. ``characteristic._char2`` reads ``trace(A)/2`` and ``det(A)`` off the
characteristic polynomial over the field of the entries instead of ``det()`` on expression trees.
"""

import random

import pytest
import sympy as sp
from derived_schemes import derived

from postint.codegen.forms import is_zero
from postint.symbolic import symbols as S
from postint.symbolic.analysis import characteristic as ch
from postint.symbolic.taylor import field_matrix, is_rational_function_domain

x, y = sp.symbols("x y")


@pytest.mark.parametrize("expr, zero", [
    ((x**2 - y**2) / (x - y) - x - y, True),
    (x / (x + 1) - 1, False),
    (sp.Rational(1, 3), False),
    (sp.Integer(0), True),
    (sp.sqrt(2) * sp.sqrt(3) * x - sp.sqrt(6) * x, True),  # a relation between the radicals
    (sp.sqrt(2) * sp.sqrt(3) * x - sp.sqrt(5) * x, False),
    ((1 + sp.sqrt(3)) ** 2 - 4 - 2 * sp.sqrt(3), True),
])
def test_is_zero_decides_rational_functions_and_algebraic_numbers(expr, zero):
    assert is_zero(expr) is zero


def test_a_radical_is_not_a_rational_function_generator():
    assert field_matrix(sp.Matrix([[x, 1], [y, x / y]])) is not None
    assert field_matrix(sp.Matrix([[sp.sqrt(3) * x, 1], [0, 1]])) is None
    assert is_rational_function_domain(sp.QQ.frac_field(x, y))
    assert not is_rational_function_domain(sp.QQ.frac_field(x, sp.sqrt(3)))


@pytest.mark.parametrize("name", ["newmark", "bathe", "cubic_gl2", "pade_22"])
@pytest.mark.parametrize("damped", [False, True])
def test_two_state_p_and_q_are_half_the_trace_and_the_determinant(name, damped):
    """Exactly, at rational points (the expression route on bathe's damped A takes minutes)."""
    d = derived(name)
    A = d.A if damped else d.A.subs(S.xi, 0)
    p, q = ch._char2(d, damped)
    rng = random.Random(7)
    symbols = sorted((A.free_symbols | p.free_symbols | q.free_symbols), key=lambda s: s.name)
    for _ in range(3):
        at = {s: sp.Rational(rng.randint(1, 97), rng.randint(98, 199)) for s in symbols}
        Aat = A.subs(at)
        assert p.subs(at) == Aat.trace() / 2
        assert q.subs(at) == Aat.det()
    # a wrong pair fails the same comparison
    at = {s: sp.Rational(1, 3) for s in symbols}
    assert (q + S.Omega**2).subs(at) != A.subs(at).det()
