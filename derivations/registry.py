"""The one registry of methods (section 3 of the paper).

Every method is an interpolant x quadrature rules x forcing treatment; its A
and B are derived by the engine in ``postint.symbolic.methods.postintegration``, never typed in. Its
name is shared by its record (``generated/derived/<name>.json``), its kernel
module (``postint_kernels.<name>``) and its tests.
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.methods.interpolants import CubicHermite, LinearLagrange
from postint.symbolic.methods.quadrature import exact, one_point, simpson
from postint.symbolic.methods.derived import Param
from postint.symbolic.methods.postintegration import INTERPOLATED, SAMPLED, Scheme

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

METHODS: dict[str, Scheme] = {
    # Section 3: "the weight equal to 1 and the integration point in the middle".
    "trapezoidal": Scheme(
        "trapezoidal",
        LinearLagrange(),
        rule_d=one_point(half, 1),
        rule_v=one_point(half, 1),
        forcing=INTERPOLATED,
        expected={"beta": sp.Rational(1, 4), "gamma": half},
        description="trapezoidal rule (Newmark, beta = 1/4, gamma = 1/2)",
        equations={**_newmark_member("1/4"), "eps": "eq. (31)"},
        note=EQ12_NOTE,
    ),
    # Section 3: the linear interpolant integrated exactly.
    "linear_acceleration": Scheme(
        "linear_acceleration",
        LinearLagrange(),
        rule_d=exact(),
        rule_v=exact(),
        forcing=INTERPOLATED,
        expected={"beta": sp.Rational(1, 6), "gamma": half},
        description="linear acceleration method (Newmark, beta = 1/6, gamma = 1/2)",
        equations={**_newmark_member("1/6"), "eps": "eqs. (30)-(31) for this method"},
        note=EQ12_NOTE,
    ),
    # Section 3: one-point rules whose positions and weights give beta and gamma.
    # D_n's rule sits at s = 2 beta with weight 1/(2 (1 - 2 beta)) (so that
    # w (1 - c) = 1/2, exact for a constant acceleration); V_n's sits at
    # s = gamma with weight 1. beta = 1/2 is the limit c -> 1.
    "newmark": Scheme(
        "newmark",
        LinearLagrange(),
        rule_d=one_point(2 * S.beta, 1 / (2 * (1 - 2 * S.beta)), name="one_point(2*beta, 1/(2*(1 - 2*beta)))"),
        rule_v=one_point(S.gamma, 1, name="one_point(gamma, 1)"),
        forcing=INTERPOLATED,
        params=(
            Param(S.beta, sp.Rational(1, 4), 0, half, doc="Newmark's beta: the weight of f_{n+1} in the displacement update"),
            Param(S.gamma, half, 0, 1, doc="Newmark's gamma: the weight of a_{n+1} in the velocity update"),
        ),
        expected={"beta": S.beta, "gamma": S.gamma},
        description="Newmark family, beta and gamma symbolic",
        equations=NEWMARK_EQUATIONS,
        note=EQ12_NOTE,
    ),
    # Section 3: cubic Hermite displacement, Simpson's rule, f sampled at 0, 1/2, 1.
    "pi3": Scheme(
        "pi3",
        CubicHermite(),
        rule_d=simpson(),
        rule_v=simpson(),
        forcing=SAMPLED,
        description="PI3: cubic Hermite interpolant with Simpson's rule (fourth order)",
        equations={"A": "eq. (22)", "B": "eq. (23)", "samples": "eq. 24", "eps": "eq. (30)"},
    ),
}
