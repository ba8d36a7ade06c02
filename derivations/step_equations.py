"""The industry methods as their defining step equations
(:class:`~postint.symbolic.methods.step_equations.StepMethod`): Newmark's updates with
equilibrium at the generalized-alpha points (generalized-alpha, HHT, WBZ), the two sub-steps
of rho_inf-Bathe, and central differences; and the step-equation helpers that OpenSees'
integrators (:mod:`derivations.opensees`) share. Part of the registry
(:mod:`derivations.registry`, which lists every method).
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.methods.derived import Param, Reparametrisation
from postint.symbolic.methods.step_equations import StepMethod, a_n, a_n1, equilibrium, force, u_n, u_n1, v_n, v_n1

half = sp.Rational(1, 2)


def newmark_updates(beta, gamma) -> tuple:
    """Newmark's displacement and velocity updates (Hughes 1987, eqs. 9.1.5-9.1.6)."""
    h = S.dt
    return (
        sp.Eq(u_n1, u_n + h * v_n + h**2 * ((half - beta) * a_n + beta * a_n1)),
        sp.Eq(v_n1, v_n + h * ((1 - gamma) * a_n + gamma * a_n1)),
    )


def newmark_step(beta, gamma) -> tuple:
    """Newmark's step in the state (u, v): the updates with equilibrium at both ends
    eliminating the accelerations (intermediates ``a_n``, ``a_n1``)."""
    return newmark_updates(beta, gamma) + (
        equilibrium(a_n, v_n, u_n, force(0)),
        equilibrium(a_n1, v_n1, u_n1, force(1)),
    )


def alpha_point(new, old, a):
    """``x_{n+1-a} = (1 - a) x_{n+1} + a x_n`` (Chung & Hulbert 1993)."""
    return (1 - a) * new + a * old


def generalized_alpha_step(alpha_m, alpha_f, beta, gamma) -> tuple:
    """The generalized-alpha step in the state (u, v, a) (Chung & Hulbert 1993, eqs. 2-4):
    Newmark's updates and equilibrium at the alpha points,
    ``a_{n+1-am} + 2 xi omega v_{n+1-af} + omega**2 u_{n+1-af} = f(t_{n+1-af})``, the force
    linear between f_n and f_{n+1} (as OpenSees applies it)."""
    return newmark_updates(beta, gamma) + (
        equilibrium(
            alpha_point(a_n1, a_n, alpha_m),
            alpha_point(v_n1, v_n, alpha_f),
            alpha_point(u_n1, u_n, alpha_f),
            alpha_point(force(1), force(0), alpha_f),
        ),
    )


#: the optimal one-parameter family (Chung & Hulbert 1993, eqs. 25-27) in rho_inf
def _chung_hulbert(rho):
    am = (2 * rho - 1) / (rho + 1)
    af = rho / (rho + 1)
    return {S.alpha_m: am, S.alpha_f: af, S.gamma: half - am + af, S.beta: (1 - am + af) ** 2 / 4}


RHO_INF = Param(S.rho_inf, 1, 0, 1, doc="spectral radius at Omega -> infinity (1: no numerical dissipation)")
GA_DEFAULTS = _chung_hulbert(RHO_INF.default)

#: rho_inf-Bathe (Noh & Bathe 2019): the intermediate state at t_n + gamma dt
u_g, v_g, a_g = sp.symbols("u_g v_g a_g", real=True)


def bathe_step(rho, g) -> tuple:
    """rho_inf-Bathe (Noh & Bathe 2019): the trapezoidal rule over ``gamma dt``, then
    ``u_{n+1} = u_n + dt (q0 v_n + q1 v_{n+gamma} + q2 v_{n+1})`` and the same for v with
    the accelerations; equilibrium at t_n, t_n + gamma dt and t_{n+1}."""
    h = S.dt
    q1 = (rho + 1) / (2 * g * (rho - 1) + 4)
    q0 = (g - 1) * q1 + half
    q2 = -g * q1 + half
    return (
        equilibrium(a_n, v_n, u_n, force(0)),
        sp.Eq(u_g, u_n + g * h / 2 * (v_n + v_g)),
        sp.Eq(v_g, v_n + g * h / 2 * (a_n + a_g)),
        equilibrium(a_g, v_g, u_g, force(1)),
        sp.Eq(u_n1, u_n + h * (q0 * v_n + q1 * v_g + q2 * v_n1)),
        sp.Eq(v_n1, v_n + h * (q0 * a_n + q1 * a_g + q2 * a_n1)),
        equilibrium(a_n1, v_n1, u_n1, force(2)),
    )



DEFINITIONS: dict[str, StepMethod] = {}

# Chung & Hulbert (1993): four parameters; rho_inf (the optimal family) as a reparametrisation.
DEFINITIONS["generalized_alpha"] = StepMethod(
    "generalized_alpha",
    states=("u", "v", "a"),
    samples=(0, 1),
    step=generalized_alpha_step(alpha_m=S.alpha_m, alpha_f=S.alpha_f, beta=S.beta, gamma=S.gamma),
    params=(
        Param(S.alpha_m, GA_DEFAULTS[S.alpha_m], None, 1, high_open=True,
              doc="weight of a_n in the acceleration at the alpha point, x_{n+1-a} = (1-a) x_{n+1} + a x_n"),
        Param(S.alpha_f, GA_DEFAULTS[S.alpha_f], None, 1,
              doc="weight of u_n, v_n and f_n at the alpha point"),
        Param(S.beta, GA_DEFAULTS[S.beta], 0, None, doc="Newmark's beta"),
        Param(S.gamma, GA_DEFAULTS[S.gamma], 0, None, doc="Newmark's gamma"),
    ),
    reparametrisations=(
        Reparametrisation(
            "rho_inf",
            (RHO_INF,),
            _chung_hulbert(S.rho_inf),
            doc="the optimal family (Chung & Hulbert 1993): second order, high-frequency dissipation rho_inf",
        ),
    ),
    description="generalized-alpha (Chung & Hulbert 1993), state (u, v, a)",
    # OpenSees' constructor takes (alphaM, alphaF, beta, gamma), although its manual and
    # its own usage message print <$gamma $beta> (GeneralizedAlpha.cpp)
    opensees={"integrator": "GeneralizedAlpha", "args": ("1 - alpha_m", "1 - alpha_f", "beta", "gamma")},
)
# Hilber, Hughes & Taylor (1977): alpha_m = 0, alpha_f = -alpha.
DEFINITIONS["hht"] = StepMethod(
    "hht",
    states=("u", "v", "a"),
    samples=(0, 1),
    step=generalized_alpha_step(alpha_m=0, alpha_f=-S.alpha, beta=(1 - S.alpha) ** 2 / 4, gamma=half - S.alpha),
    params=(Param(S.alpha, 0, sp.Rational(-1, 3), 0, doc="HHT's alpha (<= 0: numerical dissipation)"),),
    description="HHT-alpha (Hilber, Hughes & Taylor 1977), state (u, v, a)",
    # OpenSees' HHT alpha is 1 + alpha (gamma = 3/2 - alpha_OpenSees, beta = (2 - alpha_OpenSees)**2/4)
    opensees={"integrator": "HHT", "args": ("1 + alpha",)},
)
# Wood, Bossak & Zienkiewicz (1980): alpha_f = 0, alpha_m = alpha.
DEFINITIONS["wbz"] = StepMethod(
    "wbz",
    states=("u", "v", "a"),
    samples=(0, 1),
    step=generalized_alpha_step(alpha_m=S.alpha, alpha_f=0, beta=(1 - S.alpha) ** 2 / 4, gamma=half - S.alpha),
    params=(Param(S.alpha, 0, None, 0, doc="Bossak's alpha (<= 0: numerical dissipation)"),),
    description="WBZ-alpha (Wood, Bossak & Zienkiewicz 1980), state (u, v, a)",
)
# Noh & Bathe (2019); rho_inf = 0, gamma = 1/2 is Bathe & Baig's (2005) composite scheme.
DEFINITIONS["bathe"] = StepMethod(
    "bathe",
    states=("u", "v"),
    samples=(0, S.gamma, 1),
    step=bathe_step(S.rho_inf, S.gamma),
    intermediates=(a_n, u_g, v_g, a_g, a_n1),
    params=(
        Param(S.rho_inf, 0, 0, 1, doc="spectral radius at Omega -> infinity"),
        Param(S.gamma, half, 0, 1, low_open=True, high_open=True,
              doc="the first sub-step's fraction of dt (also the middle sample)"),
    ),
    description="rho_inf-Bathe composite method (Noh & Bathe 2019)",
    # OpenSees' Bathe is its TRBDF2 (the same class): Bathe & Baig's (2005) scheme, this one at
    # rho_inf = 0, gamma = 1/2, with each analyze(1, dt/2) one sub-step (TRBDF2.cpp)
    opensees={"integrator": "Bathe", "args": (), "substeps": 2, "member": {"rho_inf": "0", "gamma": "1/2"}},
)
# Newmark with beta = 0, gamma = 1/2: explicit in u, stable for Omega <= 2.
DEFINITIONS["central_difference"] = StepMethod(
    "central_difference",
    states=("u", "v"),
    samples=(0, 1),
    step=newmark_step(0, half),
    intermediates=(a_n, a_n1),
    expected={"beta": 0, "gamma": half},
    description="central difference method (Newmark, beta = 0, gamma = 1/2)",
    opensees={"integrator": "CentralDifference", "args": ()},
)
