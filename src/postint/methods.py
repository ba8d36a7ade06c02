"""Everything a method file needs, in one import (the public module of docs/interface.md).

A method file defines a :class:`Scheme` (a postintegration member: interpolant x
quadrature rules x forcing, eqs. 15-21) or a :class:`StepMethod` (the method's
defining step equations, eqs. 10-11) with these names only::

    from postint.methods import StepMethod, Param, u_n, v_n, a_n, u_n1, v_n1, a_n1, \\
        force, equilibrium, dt, omega, xi

``postint card FILE.py:NAME`` then derives, analyses and draws it without a
registry entry; the registry's modules (``derivations/``) import the same names.

Names
-----
``StepMethod``, ``Scheme``, ``Param``, ``Reparametrisation``
    the two kinds of definition, a parameter and another way to give them.
``u_n``, ``v_n``, ``a_n``, ``u_n1``, ``v_n1``, ``a_n1``
    the old and new states (displacement, velocity, acceleration).
``u_nm1``, ``u_nm2``, ``v_nm1``, ``v_nm2``, ``old(label)``, ``Startup``
    a linear multistep method's history states in the old state (``u_{n-1}``, ...; states
    ``u_1``, ``u_2``, ``v_1``, ...; ``old("u_3")`` for any), and its start-up steps.
``force(i)``, ``equilibrium(a, v, u, f)``
    the ``i``-th force sample of a step; the residual of eq. (4).
``dt``, ``omega``, ``xi``, ``Omega``
    the step, the natural frequency, the damping ratio, ``Omega = omega*dt``.
``beta``, ``gamma``, ``alpha``, ``alpha_m``, ``alpha_f``, ``rho_inf``
    the parameter symbols the registry's families use (any other
    ``sympy.Symbol(name, real=True)`` serves as well).
``LinearLagrange``, ``CubicHermite``, ``QuinticHermite``
    the displacement interpolants.
``one_point``, ``trapezoid``, ``simpson``, ``simpson38``, ``gauss_legendre``, ``gauss_lobatto``, ``exact``
    the quadrature rules (exact nodes and weights).
``SAMPLED``, ``INTERPOLATED``
    a :class:`Scheme`'s forcing: sampled at the rules' nodes, or linear between ``f_n`` and ``f_{n+1}``.
"""

from __future__ import annotations

from postint.symbolic.methods.derived import NotDerivableError, Param, Reparametrisation
from postint.symbolic.methods.interpolants import CubicHermite, LinearLagrange, QuinticHermite
from postint.symbolic.methods.postintegration import INTERPOLATED, SAMPLED, Scheme
from postint.symbolic.methods.quadrature import (
    exact,
    gauss_legendre,
    gauss_lobatto,
    one_point,
    simpson,
    simpson38,
    trapezoid,
)
from postint.symbolic.methods.step_equations import (
    Startup,
    StepMethod,
    a_n,
    a_n1,
    equilibrium,
    force,
    old,
    u_n,
    u_n1,
    u_nm1,
    u_nm2,
    v_n,
    v_n1,
    v_nm1,
    v_nm2,
)
from postint.symbolic.symbols import Omega, alpha, alpha_f, alpha_m, beta, dt, gamma, omega, rho_inf, xi

__all__ = [
    "StepMethod", "Scheme", "Param", "Reparametrisation", "NotDerivableError",
    "u_n", "v_n", "a_n", "u_n1", "v_n1", "a_n1", "force", "equilibrium",
    "u_nm1", "u_nm2", "v_nm1", "v_nm2", "old", "Startup",
    "dt", "omega", "xi", "Omega", "beta", "gamma", "alpha", "alpha_m", "alpha_f", "rho_inf",
    "LinearLagrange", "CubicHermite", "QuinticHermite",
    "one_point", "trapezoid", "simpson", "simpson38", "gauss_legendre", "gauss_lobatto", "exact",
    "SAMPLED", "INTERPOLATED",
]
