"""Parametric postintegration families: what can exist, decided exactly.

For a polynomial interpolant the integrands of D and V (eqs. 17-21) are
polynomials in the local time ``s``, so the amplification matrix ``A`` depends
on the quadrature rules only through moments. With the acceleration from the
equation of motion (eq. 19), ``D = dt**2 * L_D(a)`` and ``V = dt * L_V(a)`` for
the linear functionals

    L_D(g) = sum_i w_i (1 - c_i) g(c_i),     L_V(g) = sum_i w_i g(c_i)

of the D rule and the V rule (nodes ``c_i``, weights ``w_i``), and ``A`` depends
on them only through the *D moments* ``nu_k = L_D(s**k)`` and the *V moments*
``m_k = L_V(s**k)``, ``k = 0 .. deg u``: ``nu_0..nu_3, m_0..m_3`` for the cubic
Hermite interpolant, ``nu_0..nu_5, m_0..m_5`` for the quintic. The same rule for
D and V has ``m_k = mu_k`` and ``nu_k = mu_k - mu_{k+1}`` with its moments
``mu_k = sum_i w_i c_i**k``. Exact integration has ``mu_k = 1/(k+1)``,
``nu_k = 1/((k+1)(k+2))``. Free fall (``a`` constant) fixes ``m_0 = 1`` and
``nu_0 = 1/2``.

:class:`MomentRule` (a quadrature rule that maps ``s**k`` to a given moment)
carries symbolic moments through the real engine,
:func:`postint.symbolic.methods.postintegration.derive` with interpolated
forcing (``A`` does not depend on the forcing treatment: the forcing enters
only ``B``). The whole family, all rule pairs at once, then comes out of one
derivation, and its order and stability conditions are exact statements about
every rule.

Definitions used throughout (undamped, ``w = Omega**2``):

* *order* ``k``: the homogeneous local truncation error (Table 1, eq. 8) is
  ``O(dt**(k+1))``, entrywise ``A`` against the exact propagator;
* the characteristic polynomial ``c2 x**2 + c1 x + c0`` of ``A`` (the
  resonance polynomial of eqs. 28-29) with ``c2(0) > 0``; by Schur-Cohn both
  roots lie in the closed unit disk iff ``c2 - c0 >= 0``,
  ``P(1) = c2 + c1 + c0 >= 0`` and ``P(-1) = c2 - c1 + c0 >= 0`` (``c2 > 0``);
  ``c2 - c0 = c2 (1 - det A)`` measures the algorithmic dissipation;
* *unconditionally stable*: those hold for every ``w > 0``, with no defective
  double eigenvalue on the unit circle.

Every fact about an ``A`` comes from the exact analysis engine
(:mod:`postint.symbolic.analysis`, through :mod:`.analysis`); the package adds what is
about families: the moments (:mod:`.moments`), the order conditions as equations in them
(:mod:`.orders`), the three questions (:mod:`.questions`: fourth and sixth order;
:mod:`.dissipation`: algorithmic dissipation), the search over positive rules
(:mod:`.search`) and the output (:mod:`.output`).

``python -m postint.design.families`` derives everything and writes
``generated/design/families.json`` and ``families.md``; the report scene
``design_families`` presents that file.
"""

from __future__ import annotations

from postint.design.families.analysis import (  # noqa: F401 - the package's names
    _between,
    _poly_strings,
    _sign_at,
    _sign_value,
    _vanishes_at,
    characteristic,
    coeffs,
    homogeneous_order,
    is_pade_root,
    jury,
    leading,
    member_polys,
    order_conditions,
    order_equations,
    pade_exp,
    rho_infinity,
    rpe_adr_series,
    stability_windows,
    unconditional_set,
    windows_text,
)
from postint.design.families.dissipation import (  # noqa: F401 - the package's names
    CUBIC_INVARIANTS,
    QUINTIC_INVARIANTS,
    _cubic_member_from_inv,
    _d_positive_quintic,
    _family_invariants,
    _moments_from_cubic_invariants,
    _moments_from_quintic_invariants,
    _proportional,
    _quintic_member_from_inv,
    _rho_inf_numeric,
    closed_characteristic,
    cubic_dissipation,
    dissipative_family,
    moments_of,
    optimal_family,
    optimal_invariants,
    quintic_dissipation,
)
from postint.design.families.moments import (  # noqa: F401 - the package's names
    INTERPOLANTS,
    MomentRule,
    R,
    W,
    d_rule,
    derive_A,
    exact_m,
    exact_nu,
    general_family,
    general_symbols,
    rule_moments,
    same_rule_moments,
    v_rule,
)
from postint.design.families.orders import (  # noqa: F401 - the package's names
    _order_pattern,
    _sstr,
    moment_range,
    top_order_family,
)
from postint.design.families.output import (  # noqa: F401 - the package's names
    OUT,
    _drop_keys,
    _jsonable,
    _probe,
    _window_probe,
    analyse_all,
    claims_data,
    main,
)
from postint.design.families.questions import (  # noqa: F401 - the package's names
    _matrix_strings,
    _top_order_members,
    _windows_of,
    cubic_fourth_order,
    named_rules,
    quintic_sixth_order,
    sampled_member,
    signed_rules,
)
from postint.design.families.search import positive_search  # noqa: F401 - the package's names
from postint.paths import ROOT  # noqa: F401 - as before the split
