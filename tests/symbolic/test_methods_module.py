"""``postint.methods``: the one import of a method file (docs/interface.md, docs/card.md)."""

from __future__ import annotations

import postint.methods as M

#: what the public interface promises a method file (CONTRACT: postint.methods)
PROMISED = ("StepMethod", "Scheme", "Param", "Reparametrisation", "u_n", "v_n", "a_n", "u_n1", "v_n1", "a_n1",
            "force", "equilibrium", "dt", "omega", "xi", "LinearLagrange", "CubicHermite", "QuinticHermite",
            "one_point", "trapezoid", "simpson", "simpson38", "gauss_legendre", "gauss_lobatto", "exact",
            # the symbols of history states (a linear multistep method) and its start-up steps
            "u_nm1", "u_nm2", "v_nm1", "v_nm2", "old", "Startup")


def test_every_promised_name_is_there_and_exported():
    for name in PROMISED:
        assert hasattr(M, name), name
        assert name in M.__all__, name
    assert all(hasattr(M, n) for n in M.__all__)


def test_the_names_are_the_derivation_s_own_objects():
    """A method file's symbols are the ones the producers solve for (same object, same assumptions)."""
    from postint.symbolic import symbols as S
    from postint.symbolic.methods import step_equations as E

    assert M.u_n1 is E.u_n1 and M.a_n is E.a_n and M.dt is S.dt and M.omega is S.omega and M.xi is S.xi
    assert M.force(1) == E.force(1)
    assert M.u_nm1 is E.u_nm1 and M.v_nm2 is E.v_nm2 and M.old("u_1") == E.u_nm1


def test_a_method_written_with_these_names_derives():
    """Newmark's trapezoidal rule as step equations, from postint.methods alone: A at Omega = 2 is
    the rule's (trace 0: the eigenvalues (4 - Omega**2 +- 4i Omega)/(4 + Omega**2) are +-i)."""
    import sympy as sp

    half, quarter = sp.Rational(1, 2), sp.Rational(1, 4)
    d = M.StepMethod(
        "t", states=("u", "v"), samples=(0, 1),
        step=(sp.Eq(M.u_n1, M.u_n + M.dt * M.v_n + M.dt**2 * (quarter * M.a_n + quarter * M.a_n1)),
              sp.Eq(M.v_n1, M.v_n + M.dt * (half * M.a_n + half * M.a_n1)),
              M.equilibrium(M.a_n, M.v_n, M.u_n, M.force(0)), M.equilibrium(M.a_n1, M.v_n1, M.u_n1, M.force(1))),
        intermediates=(M.a_n, M.a_n1),
    ).derive()
    A = d.A.subs({M.xi: 0, M.Omega: 2})
    assert sp.simplify(A.trace()) == 0 and sp.simplify(A.det()) == 1
