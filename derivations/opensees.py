"""OpenSees' integrators as OpenSees applies them (SRC/analysis/integrator/<Name>.cpp of the
OpenSees repository), as their step equations
(:class:`~postint.symbolic.methods.step_equations.StepMethod`): its linear multistep methods
with their trapezoidal start-up, and its other integrators, each compared exactly
(``same_as``) with the textbook method it is where it is one. The textbook methods that
OpenSees has too (Newmark's members, generalized-alpha, HHT, Bathe, central differences) are
defined with theirs and name their OpenSees form in ``opensees``. Part of the registry
(:mod:`derivations.registry`, which lists every method).
"""

from __future__ import annotations

import sympy as sp

from derivations import postintegration, step_equations
from derivations.step_equations import RHO_INF, alpha_point, generalized_alpha_step, half, newmark_step, newmark_updates
from postint.symbolic import symbols as S
from postint.symbolic.methods.derived import Param, Reparametrisation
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

#: the methods defined before these: the textbook methods OpenSees' are compared with (``same_as``)
_EARLIER = {**postintegration.DEFINITIONS, **step_equations.DEFINITIONS}

DEFINITIONS: dict[str, StepMethod] = {}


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

DEFINITIONS["houbolt"] = StepMethod(
    "houbolt",
    states=("u", "v", "a", "u_1", "u_2"),
    samples=(0, 1),
    step=houbolt_step(),
    startup=(opensees_trapezoidal_startup(),),
    description="Houbolt's method (Houbolt 1950), OpenSees' Houbolt with its trapezoidal start-up",
    note=MULTISTEP_NOTE.format(ref="J. C. Houbolt, J. Aeronaut. Sci. 17 (1950) 540-550."),
    opensees={"integrator": "Houbolt", "args": ()},
)
DEFINITIONS["park_lms3"] = StepMethod(
    "park_lms3",
    states=("u", "v", "a", "u_1", "v_1", "u_2", "v_2"),
    samples=(0, 1),
    step=park_step(),
    startup=(opensees_trapezoidal_startup(),),
    description="Park's three-step method (Park 1975), OpenSees' ParkLMS3 with its trapezoidal start-up",
    note=MULTISTEP_NOTE.format(ref="K. C. Park, J. Appl. Mech. 42 (1975) 464-470."),
    opensees={"integrator": "ParkLMS3", "args": ()},
)
DEFINITIONS["backward_euler"] = StepMethod(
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
    opensees={"integrator": "BackwardEuler", "args": ("option",)},
)


# ------------------------------------------------------------------ OpenSees' other integrators
# Each as OpenSees applies it (SRC/analysis/integrator/<Name>.cpp of the OpenSees repository):
# which loads it samples, which velocity its damping sees, what it carries from step to step.


def leapfrog_step(damped: bool) -> tuple:
    """The central difference method in its leapfrog form (state u_n and v_n = (u_n - u_{n-1})/dt):
    ``a_n`` from equilibrium at t_n with the load f_n (and, if ``damped``, the damping of v_n),
    ``v_{n+1} = v_n + dt a_n``, ``u_{n+1} = u_n + dt v_{n+1}``."""
    h = S.dt
    return (
        equilibrium(a_n, v_n if damped else 0, u_n, force(0)),
        sp.Eq(v_n1, v_n + h * a_n),
        sp.Eq(u_n1, u_n + h * v_n1),
    )


# NewmarkExplicit.cpp: u_{n+1} = u_n + dt v_n + dt**2/2 a_n, then (M + gamma dt C) a_{n+1} =
# p_{n+1} - C (v_n + (1 - gamma) dt a_n) - K u_{n+1}: Newmark's updates with beta = 0 and
# equilibrium at t_{n+1} (Newmark 1959; Hughes 1987, sec. 9.1).
DEFINITIONS["newmark_explicit"] = StepMethod(
    "newmark_explicit",
    states=("u", "v"),
    samples=(0, 1),
    step=newmark_step(0, S.gamma),
    intermediates=(a_n, a_n1),
    params=(Param(S.gamma, half, 0, None, low_open=True,
              doc="Newmark's gamma (> 1/2: numerical dissipation; OpenSees refuses 0)"),),
    expected={"beta": 0, "gamma": S.gamma},
    description="explicit Newmark (beta = 0), OpenSees' NewmarkExplicit",
    opensees={"integrator": "NewmarkExplicit", "args": ("gamma",)},
    same_as=((_EARLIER["newmark"], {S.beta: 0, S.gamma: S.gamma}), (_EARLIER["central_difference"], {}, {S.gamma: half})),
)
# HHTExplicit.cpp: the same predictor u_{n+1} = u_n + dt v_n + dt**2/2 a_n, equilibrium
# M a_{n+1} + C v_{n+1-af} + K u_{n+1-af} = p(t_n + (1 + alpha) dt) with the weights
# alpha_OpenSees = 1 + alpha on the new state and on the load time (the load linear between
# the samples), v_{n+1} = v_pred + gamma dt a_{n+1}: generalized-alpha's equations with
# alpha_m = 0, alpha_f = -alpha, beta = 0. a_{n+1} is not in equilibrium at t_{n+1}: a state.
DEFINITIONS["hht_explicit"] = StepMethod(
    "hht_explicit",
    states=("u", "v", "a"),
    samples=(0, 1),
    step=generalized_alpha_step(alpha_m=0, alpha_f=-S.alpha, beta=0, gamma=S.gamma),
    params=(
        Param(S.alpha, 0, sp.Rational(-1, 3), 0, doc="HHT's alpha (OpenSees' alpha is 1 + alpha)"),
        Param(S.gamma, half, 0, None, low_open=True, doc="Newmark's gamma (OpenSees' default 1/2)"),
    ),
    description="explicit HHT-alpha (beta = 0), OpenSees' HHTExplicit, state (u, v, a)",
    opensees={"integrator": "HHTExplicit", "args": ("1 + alpha", "gamma")},
    same_as=((DEFINITIONS["newmark_explicit"], {S.gamma: S.gamma}, {S.alpha: 0}),),
)
# CentralDifferenceNoDamping.cpp (Goudreau & Hallquist 1982, as in DYNA): A_n = M^-1 (P_n - F_n),
# V_{n+1/2} = V_{n-1/2} + dt A_n, D_{n+1} = D_n + dt V_{n+1/2}; the damping force is not formed
# from the velocity it integrates (no C), so the step is the undamped one for every xi.
DEFINITIONS["central_difference_no_damping"] = StepMethod(
    "central_difference_no_damping",
    states=("u", "v"),
    samples=(0,),
    expected={"order": 1, "damping": "ignored"},  # v is the backward difference (u_n - u_{n-1})/dt: first order in (u, v)
    step=leapfrog_step(damped=False),
    intermediates=(a_n,),
    description="central differences, leapfrog form without damping (OpenSees' CentralDifferenceNoDamping)",
    opensees={"integrator": "CentralDifferenceNoDamping", "args": ()},
    same_as=((_EARLIER["central_difference"], {}, {S.xi: 0}),),
)


# OpenSees' HHTGeneralized.cpp: Chung & Hulbert's generalized-alpha with OpenSees' weights on the
# new state (alpha_i on the acceleration, alpha_f on u, v and the load time), Newmark's updates:
# the same equations as generalized_alpha with alpha_m = 1 - alpha_i, alpha_f = 1 - alpha_f.
def _hht_generalized_rho(rho):
    """OpenSees' HHTGeneralized(rhoInf) constructor: alphaI = (2 - rho)/(1 + rho), alphaF = 1/(1 + rho),
    beta = 1/(1 + rho)**2, gamma = (3 - rho)/(2 (1 + rho)) (Chung & Hulbert's optimal family)."""
    return {S.alpha_i: (2 - rho) / (1 + rho), S.alpha_f: 1 / (1 + rho), S.beta: 1 / (1 + rho) ** 2,
            S.gamma: (3 - rho) / (2 * (1 + rho))}


HHT_GENERALIZED_DEFAULTS = _hht_generalized_rho(RHO_INF.default)


def _opensees_weights(doc_f="OpenSees' alphaF: the weight of the new u, v and of the load time"):
    return (
        Param(S.alpha_i, HHT_GENERALIZED_DEFAULTS[S.alpha_i], 0, None, low_open=True,
              doc="OpenSees' alphaI: the weight of the new acceleration (1 - Chung & Hulbert's alpha_m)"),
        Param(S.alpha_f, HHT_GENERALIZED_DEFAULTS[S.alpha_f], 0, None, doc=doc_f + " (1 - Chung & Hulbert's alpha_f)"),
        Param(S.beta, HHT_GENERALIZED_DEFAULTS[S.beta], 0, None, low_open=True, doc="Newmark's beta (OpenSees refuses 0)"),
        Param(S.gamma, HHT_GENERALIZED_DEFAULTS[S.gamma], 0, None, low_open=True, doc="Newmark's gamma (OpenSees refuses 0)"),
    )


def _rho_reparametrisation():
    return Reparametrisation(
        "rho_inf", (RHO_INF,), _hht_generalized_rho(S.rho_inf),
        doc="OpenSees' one-argument form (Chung & Hulbert's optimal family): spectral radius rho_inf at Omega -> infinity",
    )


DEFINITIONS["hht_generalized"] = StepMethod(
    "hht_generalized",
    states=("u", "v", "a"),
    samples=(0, 1),
    step=generalized_alpha_step(alpha_m=1 - S.alpha_i, alpha_f=1 - S.alpha_f, beta=S.beta, gamma=S.gamma),
    params=_opensees_weights(),
    reparametrisations=(_rho_reparametrisation(),),
    description="generalized-alpha in OpenSees' weights (OpenSees' HHTGeneralized), state (u, v, a)",
    opensees={"integrator": "HHTGeneralized", "args": ("alpha_i", "alpha_f", "beta", "gamma")},
    same_as=((_EARLIER["generalized_alpha"], {S.alpha_m: 1 - S.alpha_i, S.alpha_f: 1 - S.alpha_f,
                                             S.beta: S.beta, S.gamma: S.gamma}),),
)

# AlphaOS.cpp (Combescure & Pegon 1997, the alpha operator-splitting method): the predictor
# u~_{n+1} = u_n + dt v_n + (1/2 - beta) dt**2 a_n, the resisting force at the predictors
# K ((1 - a) u~_n + a u~_{n+1}) (u~_n the previous step's predictor, kept as Upt), the correction
# a K du in the tangent (du = beta dt**2 a_{n+1}, the exact linear stiffness: K_initial = K) and
# (a - 1) K (u_n - u~_n) added to the load (AlphaOS::formElementResidual); the inertia M a_{n+1},
# the damping at (1 - a) v_n + a v_{n+1}, the load at t_n + a dt. OpenSees' a = 1 + HHT's alpha.
u_p, v_p, u_pp = sp.symbols("u_p v_p u_pp", real=True)  # this step's predictors; the previous step's


def alpha_os_step(a, beta, gamma, a_i=1):
    """The alpha-OS step for a linear system (OpenSees' weights ``a`` on the new state, ``a_i`` on
    the new acceleration): predictor, split stiffness, correction; the previous predictor is
    ``u~_n = u_n - beta dt**2 a_n`` (the previous correction was ``beta dt**2 a_n``)."""
    h = S.dt
    return (
        sp.Eq(u_p, u_n + h * v_n + (half - beta) * h**2 * a_n),
        sp.Eq(v_p, v_n + (1 - gamma) * h * a_n),
        sp.Eq(u_pp, u_n - beta * h**2 * a_n),
        equilibrium(
            a_i * a_n1 + (1 - a_i) * a_n,
            (1 - a) * v_n + a * v_n1,
            (1 - a) * u_pp + a * u_p + a * beta * h**2 * a_n1 + (1 - a) * (u_n - u_pp),
            (1 - a) * force(0) + a * force(1),
        ),
        sp.Eq(u_n1, u_p + beta * h**2 * a_n1),
        sp.Eq(v_n1, v_p + gamma * h * a_n1),
    )


DEFINITIONS["alpha_os"] = StepMethod(
    "alpha_os",
    states=("u", "v", "a"),
    samples=(0, 1),
    step=alpha_os_step(S.alpha, (2 - S.alpha) ** 2 / 4, sp.Rational(3, 2) - S.alpha),
    intermediates=(u_p, v_p, u_pp),
    params=(Param(S.alpha, 1, sp.Rational(2, 3), 1,
                  doc="OpenSees' alpha (1 + HHT's alpha; 1: no dissipation); beta = (2 - alpha)**2/4, gamma = 3/2 - alpha"),),
    description="alpha operator-splitting (Combescure & Pegon 1997) with the exact linear stiffness, OpenSees' AlphaOS",
    opensees={"integrator": "AlphaOS", "args": ("alpha",)},
    same_as=((_EARLIER["hht"], {S.alpha: S.alpha - 1}),),
)

DEFINITIONS["alpha_os_generalized"] = StepMethod(
    "alpha_os_generalized",
    states=("u", "v", "a"),
    samples=(0, 1),
    step=alpha_os_step(S.alpha_f, S.beta, S.gamma, a_i=S.alpha_i),
    intermediates=(u_p, v_p, u_pp),
    params=_opensees_weights(),
    reparametrisations=(_rho_reparametrisation(),),
    description="generalized alpha operator-splitting with the exact linear stiffness, OpenSees' AlphaOSGeneralized",
    opensees={"integrator": "AlphaOSGeneralized", "args": ("alpha_i", "alpha_f", "beta", "gamma")},
    same_as=((DEFINITIONS["hht_generalized"], {S.alpha_i: S.alpha_i, S.alpha_f: S.alpha_f, S.beta: S.beta, S.gamma: S.gamma}),),
)

# TRBDF2.cpp (Bank et al. 1985; Bathe & Baig 2005): each analyze call is one sub-step, alternately
# the trapezoidal rule and the three-point backward difference (v_{n+1} = (3 u_{n+1} - 4 u_{n+1/2}
# + u_n)/(2 h), a_{n+1} likewise from the velocities), with equilibrium at each sub-step's end:
# one step dt here is two OpenSees steps of dt/2.
u_h, v_h, a_h = sp.symbols("u_h v_h a_h", real=True)
u_2h, v_2h, a_2h = sp.symbols("u_2h v_2h a_2h", real=True)


def _trapezoidal_substep(h, u0_, v0_, a0_, u1_, v1_, a1_):
    return (sp.Eq(u1_, u0_ + h / 2 * (v0_ + v1_)), sp.Eq(v1_, v0_ + h / 2 * (a0_ + a1_)))


def trbdf2_step() -> tuple:
    h = S.dt / 2
    return (
        equilibrium(a_n, v_n, u_n, force(0)),
        *_trapezoidal_substep(h, u_n, v_n, a_n, u_h, v_h, a_h),
        equilibrium(a_h, v_h, u_h, force(1)),
        sp.Eq(v_n1, (3 * u_n1 - 4 * u_h + u_n) / (2 * h)),
        sp.Eq(a_n1, (3 * v_n1 - 4 * v_h + v_n) / (2 * h)),
        equilibrium(a_n1, v_n1, u_n1, force(2)),
    )


DEFINITIONS["trbdf2"] = StepMethod(
    "trbdf2",
    states=("u", "v"),
    samples=(0, half, 1),
    step=trbdf2_step(),
    intermediates=(a_n, u_h, v_h, a_h, a_n1),
    description="TR-BDF2 (Bathe & Baig 2005), OpenSees' TRBDF2 and Bathe: one step is two of its sub-steps",
    opensees={"integrator": "TRBDF2", "args": (), "substeps": 2},
    same_as=((_EARLIER["bathe"], {S.rho_inf: 0, S.gamma: half}),),
)


# TRBDF3.cpp: three sub-steps of dt/3 per step: the trapezoidal rule, the three-point backward
# difference, then Houbolt's four-point formulas (v = (11 u_3 - 18 u_2 + 9 u_1 - 2 u_0)/(6 h),
# a = (2 u_3 - 5 u_2 + 4 u_1 - u_0)/h**2) over the step's own points; equilibrium at each end.
def trbdf3_step() -> tuple:
    h = S.dt / 3
    return (
        equilibrium(a_n, v_n, u_n, force(0)),
        *_trapezoidal_substep(h, u_n, v_n, a_n, u_h, v_h, a_h),
        equilibrium(a_h, v_h, u_h, force(1)),
        sp.Eq(v_2h, (3 * u_2h - 4 * u_h + u_n) / (2 * h)),
        sp.Eq(a_2h, (3 * v_2h - 4 * v_h + v_n) / (2 * h)),
        equilibrium(a_2h, v_2h, u_2h, force(2)),
        sp.Eq(v_n1, (11 * u_n1 - 18 * u_2h + 9 * u_h - 2 * u_n) / (6 * h)),
        sp.Eq(a_n1, (2 * u_n1 - 5 * u_2h + 4 * u_h - u_n) / h**2),
        equilibrium(a_n1, v_n1, u_n1, force(3)),
    )


DEFINITIONS["trbdf3"] = StepMethod(
    "trbdf3",
    states=("u", "v"),
    samples=(0, sp.Rational(1, 3), sp.Rational(2, 3), 1),
    step=trbdf3_step(),
    intermediates=(a_n, u_h, v_h, a_h, u_2h, v_2h, a_2h, a_n1),
    description="TR-BDF3: trapezoidal, backward difference and Houbolt sub-steps (OpenSees' TRBDF3): one step is three of its sub-steps",
    opensees={"integrator": "TRBDF3", "args": (), "substeps": 3},
)


# Collocation.cpp (Hilber & Hughes 1978): Newmark's updates (beta, gamma) over theta dt to
# t_n + theta dt, equilibrium there with the load at t_n + theta dt (OpenSees: its time series
# there; here on the line through f_n, f_{n+1}, beyond t_{n+1} for theta > 1), the acceleration at
# t_{n+1} interpolated, a_{n+1} = a_n + (a_theta - a_n)/theta (Collocation::commit), then Newmark's
# updates over dt. a_{n+1} is not in equilibrium at t_{n+1}: a state. WilsonTheta.cpp is the same
# step at beta = 1/6, gamma = 1/2 (Wilson, Farhoomand & Bathe 1973: the linear acceleration over
# theta dt).
u_th, v_th, a_th = sp.symbols("u_theta v_theta a_theta", real=True)


def collocation_step(theta, beta, gamma) -> tuple:
    h = S.dt
    tau = theta * h
    return (
        sp.Eq(u_th, u_n + tau * v_n + tau**2 * ((half - beta) * a_n + beta * a_th)),
        sp.Eq(v_th, v_n + tau * ((1 - gamma) * a_n + gamma * a_th)),
        equilibrium(a_th, v_th, u_th, (1 - theta) * force(0) + theta * force(1)),
        sp.Eq(a_n1, a_n + (a_th - a_n) / theta),
        *newmark_updates(beta, gamma),
    )


DEFINITIONS["collocation"] = StepMethod(
    "collocation",
    states=("u", "v", "a"),
    samples=(0, 1),
    step=collocation_step(S.theta, S.beta, S.gamma),
    intermediates=(u_th, v_th, a_th),
    params=(
        Param(S.theta, 1, 0, None, low_open=True,
              doc="the collocation point t_n + theta dt where equilibrium holds (OpenSees refuses theta <= 0)"),
        Param(S.beta, sp.Rational(1, 4), 0, None, low_open=True, doc="Newmark's beta (OpenSees divides by it)"),
        Param(S.gamma, half, 0, None, doc="Newmark's gamma"),
    ),
    description="collocation (Hilber & Hughes 1978): Newmark over theta dt, equilibrium at t_n + theta dt, "
                "OpenSees' Collocation, state (u, v, a)",
    note="\nDefaults as OpenSees' Collocation constructor (theta = 1, beta = 1/4, gamma = 1/2: the trapezoidal\n"
         "rule). H. M. Hilber, T. J. R. Hughes, Earthquake Eng. Struct. Dyn. 6 (1978) 99-117.\n",
    opensees={"integrator": "Collocation", "args": ("theta", "beta", "gamma")},
    same_as=((_EARLIER["newmark"], {S.beta: S.beta, S.gamma: S.gamma}, {S.theta: 1}),),
)

DEFINITIONS["wilson_theta"] = StepMethod(
    "wilson_theta",
    states=("u", "v", "a"),
    samples=(0, 1),
    step=collocation_step(S.theta, sp.Rational(1, 6), half),
    intermediates=(u_th, v_th, a_th),
    params=(Param(S.theta, sp.Rational(7, 5), 1, None,
                  doc="Wilson's theta: equilibrium at t_n + theta dt (1: the linear acceleration method; "
                      "unconditionally stable from (1 + sqrt(3))/2, about 1.366)"),),
    description="Wilson's theta method (Wilson, Farhoomand & Bathe 1973), OpenSees' WilsonTheta, state (u, v, a)",
    note="\nE. L. Wilson, I. Farhoomand, K. J. Bathe, Earthquake Eng. Struct. Dyn. 1 (1973) 241-252.\n",
    opensees={"integrator": "WilsonTheta", "args": ("theta",)},
    same_as=((_EARLIER["linear_acceleration"], {}, {S.theta: 1}),
             (DEFINITIONS["collocation"], {S.theta: S.theta, S.beta: sp.Rational(1, 6), S.gamma: half})),
)


# HHTGeneralizedExplicit.cpp (the explicit generalized-alpha of Hulbert & Chung 1996): the predictors
# u~ = u_n + dt v_n + (1/2 - beta) dt**2 a_n, v~ = v_n + (1 - gamma) dt a_n; equilibrium at the
# alpha points with the stiffness at the predictor only (its tangent is alpha_i M + alpha_f gamma dt C,
# no K): M ((1 - alpha_i) a_n + alpha_i a_{n+1}) + C ((1 - alpha_f) v_n + alpha_f v_{n+1})
# + K ((1 - alpha_f) u_n + alpha_f u~) = p(t_n + alpha_f dt), then u_{n+1} = u~ + beta dt**2 a_{n+1},
# v_{n+1} = v~ + gamma dt a_{n+1} (HHTGeneralizedExplicit::newStep, update).
def _hht_generalized_explicit_rho_b(rho_b, a_f):
    """OpenSees' HHTGeneralizedExplicit(rhoB, alphaF) constructor: alphaI = (2 - rho_b)/(1 + rho_b),
    gamma = 1/2 + alphaI - alphaF and its beta (Hulbert & Chung's beta at alphaF = 0)."""
    a_i = (2 - rho_b) / (1 + rho_b)
    beta = ((5 - 3 * rho_b + 3 * a_f * (-2 - rho_b + rho_b**2) + a_f**2 * (2 + 3 * rho_b - rho_b**3))
            / ((a_f - 1) * (rho_b - 2) * (1 + rho_b) ** 2))
    return {S.alpha_i: a_i, S.alpha_f: a_f, S.beta: beta, S.gamma: half + a_i - a_f}


#: the defaults: OpenSees' two-argument form at rho_b = 1/2, alphaF = 1/2 (alpha_i = 1, beta = 31/54,
#: gamma = 1). At rho_b = 1 the spurious root is -1 at Omega = 0 and any damping moves it outside the
#: unit circle; the default constructor's (1/2, 1/2, 1/4, 1/2) is unstable at every Omega > 0
HHT_GENERALIZED_EXPLICIT_DEFAULTS = _hht_generalized_explicit_rho_b(half, half)


def _explicit_weights():
    d = HHT_GENERALIZED_EXPLICIT_DEFAULTS
    return (
        Param(S.alpha_i, d[S.alpha_i], 0, None, low_open=True,
              doc="OpenSees' alphaI: the weight of the new acceleration (1 - Hulbert & Chung's alpha_m)"),
        Param(S.alpha_f, d[S.alpha_f], 0, None,
              doc="OpenSees' alphaF: the weight of the predictors u~, v~ and of the load time (0: u_n, v_n, t_n)"),
        Param(S.beta, d[S.beta], 0, None, low_open=True, doc="Newmark's beta: u_{n+1} = u~ + beta dt**2 a_{n+1}"),
        Param(S.gamma, d[S.gamma], 0, None, low_open=True, doc="Newmark's gamma (OpenSees refuses 0)"),
    )


def hht_generalized_explicit_step(a_i, a_f, beta, gamma) -> tuple:
    h = S.dt
    return (
        sp.Eq(u_p, u_n + h * v_n + (half - beta) * h**2 * a_n),
        sp.Eq(v_p, v_n + (1 - gamma) * h * a_n),
        equilibrium(
            alpha_point(a_n1, a_n, 1 - a_i),
            alpha_point(v_n1, v_n, 1 - a_f),
            alpha_point(u_p, u_n, 1 - a_f),
            alpha_point(force(1), force(0), 1 - a_f),
        ),
        sp.Eq(u_n1, u_p + beta * h**2 * a_n1),
        sp.Eq(v_n1, v_p + gamma * h * a_n1),
    )


DEFINITIONS["hht_generalized_explicit"] = StepMethod(
    "hht_generalized_explicit",
    states=("u", "v", "a"),
    samples=(0, 1),
    step=hht_generalized_explicit_step(S.alpha_i, S.alpha_f, S.beta, S.gamma),
    intermediates=(u_p, v_p),
    params=_explicit_weights(),
    description="explicit generalized-alpha (Hulbert & Chung 1996) in OpenSees' weights, OpenSees' "
                "HHTGeneralizedExplicit, state (u, v, a)",
    note="\nDefaults: OpenSees' two-argument form at rho_b = 1/2, alphaF = 1/2 (at rho_b = 1 any damping makes\n"
         "the spurious root leave the unit circle; OpenSees' default constructor (1/2, 1/2, 1/4, 1/2) is\n"
         "unstable at every Omega > 0).\n"
         "G. M. Hulbert, J. Chung, Comput. Methods Appl. Mech. Engrg. 137 (1996) 175-188.\n",
    opensees={"integrator": "HHTGeneralizedExplicit", "args": ("alpha_i", "alpha_f", "beta", "gamma")},
)
