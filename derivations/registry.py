"""The one registry of methods.

A method is given by what defines it, never by typed-in A and B:

- the paper's methods (section 3) as interpolant x quadrature rules x forcing
  treatment (:class:`~postint.symbolic.methods.postintegration.Scheme`);
- the industry methods as their defining step equations
  (:class:`~postint.symbolic.methods.step_equations.StepMethod`): Newmark's
  updates with equilibrium at the generalized-alpha points (generalized-alpha,
  HHT, WBZ), the two sub-steps of rho_inf-Bathe, and central differences.

Its name is shared by its record (``generated/derived/<name>.json``), its
kernel module (``postint_kernels.<name>``) and its tests.

Parametrisations:

- ``generalized_alpha`` is derived in its four parameters ``alpha_m``,
  ``alpha_f``, ``beta``, ``gamma`` (Chung & Hulbert 1993, with
  ``x_{n+1-a} = (1-a) x_{n+1} + a x_n``); the one-parameter optimal family
  in ``rho_inf`` is carried as a
  :class:`~postint.symbolic.methods.derived.Reparametrisation`
  (``alpha_m = (2 rho_inf - 1)/(rho_inf + 1)``, ``alpha_f = rho_inf/(rho_inf + 1)``,
  ``gamma = 1/2 - alpha_m + alpha_f``, ``beta = (1 - alpha_m + alpha_f)**2/4``),
  so a kernel accepts ``rho_inf`` or all four; the four's defaults are the
  map at ``rho_inf = 1``. ``hht`` and ``wbz`` are derived in their own
  ``alpha``, from the same equations.
- ``bathe`` keeps ``gamma`` a parameter: its second sample, ``t_n + gamma dt``,
  is the symbol ``gamma`` (samples ``(0, gamma, 1)``, ordered for every
  ``gamma`` in (0, 1)), so that ``gamma = 2 - sqrt(2)`` is the exact
  substitution into one derivation.
- Ranges are where the step is defined: the implicit step's determinant is
  positive for every ``Omega > 0`` and ``xi >= 0`` (Newmark: ``beta >= 0``,
  ``gamma >= 0``; generalized-alpha: ``alpha_m < 1``, ``alpha_f <= 1``,
  ``beta >= 0``, ``gamma >= 0``), or where the method's author defines it
  (HHT's ``alpha`` in [-1/3, 0], rho_inf in [0, 1], Bathe's gamma in (0, 1)).
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.methods.derived import Param, Reparametrisation
from postint.symbolic.methods.interpolants import CubicHermite, LinearLagrange, QuinticHermite
from postint.symbolic.methods.pade import PadeMethod
from postint.symbolic.methods.postintegration import INTERPOLATED, SAMPLED, Scheme
from postint.symbolic.methods.quadrature import exact, gauss_legendre, gauss_lobatto, one_point, simpson
from postint.symbolic.methods.step_equations import (
    Startup,
    StepMethod,
    a_n,
    a_n1,
    equilibrium,
    force,
    u_n,
    u_n1,
    u_nm1,
    u_nm2,
    v_n,
    v_n1,
    v_nm1,
    v_nm2,
)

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


METHODS: dict[str, Scheme | StepMethod] = {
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
            Param(S.beta, sp.Rational(1, 4), 0, None, doc="Newmark's beta: the weight of f_{n+1} in the displacement update"),
            Param(S.gamma, half, 0, None, doc="Newmark's gamma: the weight of a_{n+1} in the velocity update"),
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
    # Chung & Hulbert (1993): four parameters; rho_inf (the optimal family) as a reparametrisation.
    "generalized_alpha": StepMethod(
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
    ),
    # Hilber, Hughes & Taylor (1977): alpha_m = 0, alpha_f = -alpha.
    "hht": StepMethod(
        "hht",
        states=("u", "v", "a"),
        samples=(0, 1),
        step=generalized_alpha_step(alpha_m=0, alpha_f=-S.alpha, beta=(1 - S.alpha) ** 2 / 4, gamma=half - S.alpha),
        params=(Param(S.alpha, 0, sp.Rational(-1, 3), 0, doc="HHT's alpha (<= 0: numerical dissipation)"),),
        description="HHT-alpha (Hilber, Hughes & Taylor 1977), state (u, v, a)",
    ),
    # Wood, Bossak & Zienkiewicz (1980): alpha_f = 0, alpha_m = alpha.
    "wbz": StepMethod(
        "wbz",
        states=("u", "v", "a"),
        samples=(0, 1),
        step=generalized_alpha_step(alpha_m=S.alpha, alpha_f=0, beta=(1 - S.alpha) ** 2 / 4, gamma=half - S.alpha),
        params=(Param(S.alpha, 0, None, 0, doc="Bossak's alpha (<= 0: numerical dissipation)"),),
        description="WBZ-alpha (Wood, Bossak & Zienkiewicz 1980), state (u, v, a)",
    ),
    # Noh & Bathe (2019); rho_inf = 0, gamma = 1/2 is Bathe & Baig's (2005) composite scheme.
    "bathe": StepMethod(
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
    ),
    # Newmark with beta = 0, gamma = 1/2: explicit in u, stable for Omega <= 2.
    "central_difference": StepMethod(
        "central_difference",
        states=("u", "v"),
        samples=(0, 1),
        step=newmark_step(0, half),
        intermediates=(a_n, a_n1),
        expected={"beta": 0, "gamma": half},
        description="central difference method (Newmark, beta = 0, gamma = 1/2)",
    ),
    # The design space's best members (make design, generated/design/space.md):
    # the most accurate sixth-order member: rpe = Omega**6/336000 with 4 force samples per
    # step (fewer than Gauss-Legendre(3)'s 5 with the end accelerations, and a smaller rpe);
    # conditionally stable, Omega* = sqrt(66 - 2 sqrt(789)) ~ 3.13, with stability windows beyond.
    "quintic_lobatto4": Scheme(
        "quintic_lobatto4",
        QuinticHermite(),
        rule_d=gauss_lobatto(4),
        rule_v=gauss_lobatto(4),
        forcing=SAMPLED,
        description="quintic Hermite interpolant with 4-point Gauss-Lobatto (sixth order)",
    ),
    # the fourth-order member with the fewest force samples: 2 per step (PI3 takes 3),
    # rpe = Omega**4/4320 (PI3: Omega**4/720); conditionally stable, Omega* = 3.
    "cubic_gl2": Scheme(
        "cubic_gl2",
        CubicHermite(),
        rule_d=gauss_legendre(2),
        rule_v=gauss_legendre(2),
        forcing=SAMPLED,
        description="cubic Hermite interpolant with 2-point Gauss-Legendre (fourth order, two force samples)",
    ),
    # Song, Eisentraeger & Zhang (2022): the [M/M] Pade step of the first-order form with the load
    # interpolated at M + 1 Gauss-Lobatto-Legendre points (their PTIM code); order 2M.
    # pade_22 is pi3 exactly (A and B: tests/symbolic/test_pade.py).
    **{
        f"pade_{m}{m}": PadeMethod(
            f"pade_{m}{m}",
            m,
            description=f"[{m}/{m}] Pade step (Song, Eisentraeger & Zhang 2022), order {2 * m}",
        )
        for m in (2, 3, 4)
    },
    # Song, Zhang, Eisentraeger & Kumar (2023): rho_inf [M/M] + (1 - rho_inf) [M-1/M] (their
    # TimeIntgCoeff.m), order 2M - 1 for rho_inf < 1, spectral radius rho_inf at infinity;
    # named by their code's order argument (22, 33, ...).
    **{
        f"pade_mixed_{m}{m}": PadeMethod(
            f"pade_mixed_{m}{m}",
            m,
            weight=S.rho_inf,
            params=(Param(S.rho_inf, 0, 0, 1, doc="spectral radius at Omega -> infinity (the weight of [M/M])"),),
            description=f"mixed-order [{m - 1}/{m}] + [{m}/{m}] Pade step (Song, Zhang, Eisentraeger & Kumar 2023), "
                        f"order {2 * m - 1} (rho_inf < 1)",
        )
        for m in (2,)
    },
}


# ---------------------------------------------------------------- OpenSees' linear multistep methods
#
# Houbolt, ParkLMS3 and BackwardEuler as OpenSees applies them (SRC/analysis/integrator/
# Houbolt.cpp, ParkLMS3.cpp, BackwardEuler.cpp): equilibrium at t_{n+1} with the load
# p(t_{n+1}) (TransientIntegrator's unbalance), velocity and acceleration at t_{n+1} from
# backward differences of the displacements (and velocities), and the first two steps of
# every run the trapezoidal rule (OpenSees' "step < 2": Newmark 1/2, 1/4 written with the
# committed acceleration, a_{n+1} = 4 (u_{n+1} - u_n)/dt**2 - 4 v_n/dt - a_n), whatever
# history the method needs. The state carries a (for those start-up steps; the multistep
# step does not read it) and the history; the sample at 0 gives a_0 by equilibrium.


def opensees_trapezoidal_startup() -> Startup:
    """OpenSees' start-up of its multistep integrators: two trapezoidal steps in (u, v, a)."""
    h = S.dt
    return Startup(
        step=(
            sp.Eq(v_n1, 2 * (u_n1 - u_n) / h - v_n),
            sp.Eq(a_n1, 4 * (u_n1 - u_n) / h**2 - 4 * v_n / h - a_n),
            equilibrium(a_n1, v_n1, u_n1, force(1)),
        ),
        steps=2,
        doc="OpenSees' trapezoidal start-up",
    )


def houbolt_step() -> tuple:
    """Houbolt (1950): third-order backward differences of u for v and a at t_{n+1}."""
    h = S.dt
    return (
        sp.Eq(v_n1, (11 * u_n1 - 18 * u_n + 9 * u_nm1 - 2 * u_nm2) / (6 * h)),
        sp.Eq(a_n1, (2 * u_n1 - 5 * u_n + 4 * u_nm1 - u_nm2) / h**2),
        equilibrium(a_n1, v_n1, u_n1, force(1)),
    )


def park_step() -> tuple:
    """Park (1975): Gear's three-step backward formula for v from u and for a from v."""
    h = S.dt
    return (
        sp.Eq(v_n1, (10 * u_n1 - 15 * u_n + 6 * u_nm1 - u_nm2) / (6 * h)),
        sp.Eq(a_n1, (10 * v_n1 - 15 * v_n + 6 * v_nm1 - v_nm2) / (6 * h)),
        equilibrium(a_n1, v_n1, u_n1, force(1)),
    )


def backward_euler_step(option) -> tuple:
    """OpenSees' BackwardEuler: v_{n+1} by the three-point backward difference (BDF2) of u;
    a_{n+1} by the same of v (option 0, as in Bathe's composite step) or, option 1 (Liu et
    al. 2012), 2 (u_{n+1} - u_n - dt v_n)/dt**2; between 0 and 1 the two weighted."""
    h = S.dt
    a3 = (3 * v_n1 - 4 * v_n + v_nm1) / (2 * h)
    a2 = 2 * (u_n1 - u_n - h * v_n) / h**2
    return (
        sp.Eq(v_n1, (3 * u_n1 - 4 * u_n + u_nm1) / (2 * h)),
        sp.Eq(a_n1, (1 - option) * a3 + option * a2),
        equilibrium(a_n1, v_n1, u_n1, force(1)),
    )


MULTISTEP_NOTE = (
    "\nAs OpenSees applies it: equilibrium at t_{{n+1}} with f(t_{{n+1}}); the first two steps are\n"
    "OpenSees' trapezoidal start-up (from a_0 by equilibrium at t = 0, the acceleration OpenSees\n"
    "commits when the initial state is in equilibrium); {ref}\n"
)

METHODS["houbolt"] = StepMethod(
    "houbolt",
    states=("u", "v", "a", "u_1", "u_2"),
    samples=(0, 1),
    step=houbolt_step(),
    startup=(opensees_trapezoidal_startup(),),
    description="Houbolt's method (Houbolt 1950), OpenSees' Houbolt with its trapezoidal start-up",
    note=MULTISTEP_NOTE.format(ref="J. C. Houbolt, J. Aeronaut. Sci. 17 (1950) 540-550."),
)
METHODS["park_lms3"] = StepMethod(
    "park_lms3",
    states=("u", "v", "a", "u_1", "v_1", "u_2", "v_2"),
    samples=(0, 1),
    step=park_step(),
    startup=(opensees_trapezoidal_startup(),),
    description="Park's three-step method (Park 1975), OpenSees' ParkLMS3 with its trapezoidal start-up",
    note=MULTISTEP_NOTE.format(ref="K. C. Park, J. Appl. Mech. 42 (1975) 464-470."),
)
METHODS["backward_euler"] = StepMethod(
    "backward_euler",
    states=("u", "v", "a", "u_1", "v_1"),
    samples=(0, 1),
    step=backward_euler_step(S.option),
    params=(Param(S.option, 0, 0, 1, doc="OpenSees' option: 0 three-point backward a (Bathe), 1 two-point (Liu et al. 2012); "
                                          "values between weight the two acceleration formulas (no OpenSees option)"),),
    startup=(opensees_trapezoidal_startup(),),
    description="backward Euler (three-point backward differences), OpenSees' BackwardEuler with its trapezoidal start-up",
    note=MULTISTEP_NOTE.format(ref="option 0: K.-J. Bathe, M. M. I. Baig, Comput. Struct. 83 (2005) 2513-2524; "
                                   "option 1: T. Liu et al., Comput. Struct. 106-107 (2012) 20-28."),
)
