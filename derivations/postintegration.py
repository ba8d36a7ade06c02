"""The paper's methods (section 3) and the design space's best members: postintegration schemes,
an interpolant x quadrature rules x a forcing treatment
(:class:`~postint.symbolic.methods.postintegration.Scheme`). Part of the registry
(:mod:`derivations.registry`, which lists every method).
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.methods.derived import Param
from postint.symbolic.methods.interpolants import CubicHermite, LinearLagrange, QuinticHermite
from postint.symbolic.methods.postintegration import INTERPOLATED, SAMPLED, Scheme
from postint.symbolic.methods.quadrature import exact, gauss_legendre, gauss_lobatto, one_point, simpson

half = sp.Rational(1, 2)

#: the printed eq. (12) differs from the derivation (see postint.reference.errata)
EQ12_NOTE = (
    "\nThe printed eq. (12) has a sign error in A[1,1] (erratum eq12-A22 in\n"
    "``postint.reference.errata``); these kernels follow the derivation.\n"
)
NEWMARK_EQUATIONS = {"A": "eq. (12)", "B": "eq. (13)", "samples": "eq. 14", "eps": "eqs. (30)-(31) for this method"}


def _newmark_member(beta: str) -> dict:
    return {
        "A": f"eq. (12) with beta = {beta}, gamma = 1/2",
        "B": f"eq. (13) with beta = {beta}, gamma = 1/2",
        "samples": "eq. 14",
    }


DEFINITIONS: dict[str, Scheme] = {}

# Section 3: "the weight equal to 1 and the integration point in the middle".
DEFINITIONS["trapezoidal"] = Scheme(
    "trapezoidal",
    LinearLagrange(),
    rule_d=one_point(half, 1),
    rule_v=one_point(half, 1),
    forcing=INTERPOLATED,
    expected={"beta": sp.Rational(1, 4), "gamma": half},
    description="trapezoidal rule (Newmark, beta = 1/4, gamma = 1/2)",
    equations={**_newmark_member("1/4"), "eps": "eq. (31)"},
    note=EQ12_NOTE,
    opensees={"integrator": "Newmark", "args": ("1/2", "1/4")},
)
# Section 3: the linear interpolant integrated exactly.
DEFINITIONS["linear_acceleration"] = Scheme(
    "linear_acceleration",
    LinearLagrange(),
    rule_d=exact(),
    rule_v=exact(),
    forcing=INTERPOLATED,
    expected={"beta": sp.Rational(1, 6), "gamma": half},
    description="linear acceleration method (Newmark, beta = 1/6, gamma = 1/2)",
    equations={**_newmark_member("1/6"), "eps": "eqs. (30)-(31) for this method"},
    note=EQ12_NOTE,
    opensees={"integrator": "Newmark", "args": ("1/2", "1/6")},
)
# Section 3: one-point rules whose positions and weights give beta and gamma.
# D_n's rule sits at s = 2 beta with weight 1/(2 (1 - 2 beta)) (so that
# w (1 - c) = 1/2, exact for a constant acceleration); V_n's sits at
# s = gamma with weight 1. beta = 1/2 is the limit c -> 1.
DEFINITIONS["newmark"] = Scheme(
    "newmark",
    LinearLagrange(),
    rule_d=one_point(2 * S.beta, 1 / (2 * (1 - 2 * S.beta)), name="one_point(2*beta, 1/(2*(1 - 2*beta)))"),
    rule_v=one_point(S.gamma, 1, name="one_point(gamma, 1)"),
    forcing=INTERPOLATED,
    params=(
        Param(S.beta, sp.Rational(1, 4), 0, None, doc="Newmark's beta: the weight of f_{n+1} in the displacement update"),
        Param(S.gamma, half, 0, None, doc="Newmark's gamma: the weight of a_{n+1} in the velocity update"),
    ),
    expected={"beta": S.beta, "gamma": S.gamma},
    description="Newmark family, beta and gamma symbolic",
    equations=NEWMARK_EQUATIONS,
    note=EQ12_NOTE,
    opensees={"integrator": "Newmark", "args": ("gamma", "beta")},
)
# Section 3: cubic Hermite displacement, Simpson's rule, f sampled at 0, 1/2, 1.
DEFINITIONS["pi3"] = Scheme(
    "pi3",
    CubicHermite(),
    rule_d=simpson(),
    rule_v=simpson(),
    forcing=SAMPLED,
    description="PI3: cubic Hermite interpolant with Simpson's rule (fourth order)",
    equations={"A": "eq. (22)", "B": "eq. (23)", "samples": "eq. 24", "eps": "eq. (30)"},
)
# The design space's best members (make design, generated/design/space.md):
# the most accurate sixth-order member: rpe = Omega**6/336000 with 4 force samples per
# step (fewer than Gauss-Legendre(3)'s 5 with the end accelerations, and a smaller rpe);
# conditionally stable, Omega* = sqrt(66 - 2 sqrt(789)) ~ 3.13, with stability windows beyond.
DEFINITIONS["quintic_lobatto4"] = Scheme(
    "quintic_lobatto4",
    QuinticHermite(),
    rule_d=gauss_lobatto(4),
    rule_v=gauss_lobatto(4),
    forcing=SAMPLED,
    description="quintic Hermite interpolant with 4-point Gauss-Lobatto (sixth order)",
)
# the fourth-order member with the fewest force samples: 2 per step (PI3 takes 3),
# rpe = Omega**4/4320 (PI3: Omega**4/720); conditionally stable, Omega* = 3.
DEFINITIONS["cubic_gl2"] = Scheme(
    "cubic_gl2",
    CubicHermite(),
    rule_d=gauss_legendre(2),
    rule_v=gauss_legendre(2),
    forcing=SAMPLED,
    description="cubic Hermite interpolant with 2-point Gauss-Legendre (fourth order, two force samples)",
)
