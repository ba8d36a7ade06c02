"""The methods compared: the generated kernels and the solvers users would pick instead.

Two kinds:

- ``kernel``: a time advance scheme eq. (10) from ``postint_kernels``, run at a
  fixed step ``dt = t_f / n_steps`` with the load given as a callable (so the
  timed work includes its evaluations at the sample points, eqs. 14 and 24).
  One oscillator goes straight to ``integrate``; a multi-degree-of-freedom
  problem goes through :func:`postint.numeric.mdof.solve_modal` (modal decomposition,
  one kernel call for all modes, back to physical displacements), all of it
  timed.
- ``ivp``: ``scipy.integrate.solve_ivp`` on the first-order system
  ``y' = J y + g s(t)``, ``y = [u, v]``, at relative tolerance ``rtol`` with
  ``atol = rtol * scale`` per component (the displacement and velocity
  amplitudes, so that neither the zero start nor the sign changes of the
  response make the tolerance meaningless); Radau gets the constant Jacobian
  ``J``. The output is the dense solution at the problem's check grid
  (``t_eval``), which a user needs to see the response.

Every runner returns a zero-argument callable doing the whole timed work and
returning ``(t, u)`` -- ``u`` of shape ``(n_t,)`` or ``(n_t, n_dof)`` -- plus
the run's cost counters.
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from postint.numeric import models
from postint.numeric.workprecision.problems import Problem

KERNEL = "kernel"
IVP = "ivp"


@dataclass(frozen=True)
class Method:
    """One method of the comparison.

    Attributes
    ----------
    name : the method's id in tables, CSV and figures (``"pi3"``,
        ``"newmark_dissipative"``, ``"DOP853"``, ...); its label and plot style
        are :func:`postint.presentation.styles.style` of it.
    kind : ``"kernel"`` (fixed dt) or ``"ivp"`` (adaptive, tolerance-driven).
    module : the kernel module (``postint_kernels.<module>``) or the
        ``solve_ivp`` method name.
    params : keyword parameters of the kernel (``beta``, ``gamma``).
    """

    name: str
    kind: str
    module: str
    params: dict = field(default_factory=dict)

    @property
    def label(self) -> str:
        """Legend and table text (:func:`postint.presentation.styles.label`)."""
        from postint.presentation import styles

        return styles.label(self.name)

    @property
    def setting(self) -> str:
        """What the sweep varies: ``"n_steps"`` for kernels, ``"rtol"`` for solve_ivp."""
        return "n_steps" if self.kind == KERNEL else "rtol"


#: the fixed-step methods: the Newmark members, PI3, the dissipative second-order methods, the Pade steps
KERNEL_METHODS: tuple[Method, ...] = (
    Method("trapezoidal", KERNEL, "trapezoidal"),
    Method("linear_acceleration", KERNEL, "linear_acceleration"),
    # dissipative Newmark: gamma > 1/2 damps high frequencies, first order
    Method("newmark_dissipative", KERNEL, "newmark", {"beta": 0.3025, "gamma": 0.6}),
    # Fox-Goodwin: beta = 1/12 makes the period error fourth order
    Method("fox_goodwin", KERNEL, "newmark", {"beta": 1.0 / 12.0, "gamma": 0.5}),
    Method("pi3", KERNEL, "pi3"),
    # generalized-alpha (Chung & Hulbert 1993) at rho_inf = 0.8, eqs. (25)-(27): alpha_m = 1/3, alpha_f = 4/9
    Method("generalized_alpha_08", KERNEL, "generalized_alpha",
           {"alpha_m": 1.0 / 3.0, "alpha_f": 4.0 / 9.0, "beta": 25.0 / 81.0, "gamma": 11.0 / 18.0}),
    # HHT-alpha (Hilber, Hughes & Taylor 1977) at alpha = -0.1
    Method("hht_01", KERNEL, "hht", {"alpha": -0.1}),
    # the Pade steps of Song, Eisentraeger & Zhang: [3/3], [4/4] and [5/5] (orders 6, 8 and 10), and the
    # mixed [3/4] + [4/4] member (order 7) at rho_inf = 0.8
    Method("pade_33", KERNEL, "pade_33"),
    Method("pade_44", KERNEL, "pade_44"),
    Method("pade_55", KERNEL, "pade_55"),
    Method("pade_mixed_44", KERNEL, "pade_mixed_44", {"rho_inf": 0.8}),
)

#: the general-purpose solvers users would pick instead
IVP_METHODS: tuple[Method, ...] = (
    Method("DOP853", IVP, "DOP853"),
    Method("RK45", IVP, "RK45"),
    Method("Radau", IVP, "Radau"),
)

METHODS: dict[str, Method] = {m.name: m for m in KERNEL_METHODS + IVP_METHODS}


def kernel_modules(methods) -> tuple[str, ...]:
    """The distinct kernel modules the given methods use, sorted (a scene's ``methods``)."""
    return tuple(sorted({m.module for m in methods if m.kind == KERNEL}))


def kernel_for(method: Method, kernels: dict | None = None):
    """The module ``postint_kernels.<method.module>``: from ``kernels`` (module name -> module, e.g. a
    scene's ``ctx.kernel``), else imported."""
    return (kernels or {}).get(method.module) or importlib.import_module(f"postint_kernels.{method.module}")


def load_evaluations(kernel, n_steps: int, params: dict | None = None) -> int:
    """The distinct load sample times of ``n_steps`` steps (eqs. 14 and 24): every step's interior samples,
    and its samples at ``t_n`` and ``t_n + dt``, which consecutive steps share when both are sampled
    (``n_steps * (len(SAMPLES) - 1) + 1`` for the trapezoidal rule and PI3; ``2 n_steps`` for two
    Gauss-Legendre nodes)."""
    c = kernel.samples(**(params or {})) if hasattr(kernel, "samples") else getattr(kernel, "SAMPLES", (0.0, 1.0))
    interior = sum(1 for x in c if 0.0 < x < 1.0)
    start, end = any(x == 0.0 for x in c), any(x == 1.0 for x in c)
    ends = n_steps + 1 if (start and end) else n_steps * (int(start) + int(end))
    return n_steps * interior + ends


@dataclass
class Run:
    """A prepared run: ``work()`` does the whole timed computation.

    ``work()`` returns ``(t, u)``; after it has run once, ``counters`` holds
    the cost counters of the run (``n_steps`` for kernels; ``nfev``, ``njev``,
    ``nlu`` for solve_ivp).
    """

    work: Callable[[], tuple[np.ndarray, np.ndarray]]
    counters: dict


def kernel_run(problem: Problem, method: Method, n_steps: int, kernel_module=None) -> Run:
    """Prepare a fixed-step run of a kernel method with ``n_steps`` steps over ``[0, t_f]``.

    Parameters
    ----------
    problem : Problem
    method : Method of kind ``"kernel"``
    n_steps : int
        Steps; ``dt = t_f / n_steps`` (s).
    kernel_module : module, optional
        ``postint_kernels.<method.module>`` (imported if not given).

    Returns
    -------
    Run
        ``work()`` returns ``t`` (shape ``(n_steps + 1,)``, s) and ``u``
        (shape ``(n_steps + 1,)`` for one oscillator, ``(n_steps + 1, n_dof)``
        otherwise).
    """
    if method.kind != KERNEL:
        raise ValueError(f"method {method.name!r} is not a kernel method")
    if isinstance(n_steps, bool) or not isinstance(n_steps, (int, np.integer)) or n_steps < 1:
        raise ValueError(f"n_steps must be a positive integer, got {n_steps!r}")
    n_steps = int(n_steps)
    mod = kernel_module if kernel_module is not None else kernel_for(method)
    dt = problem.t_f / n_steps
    nu = problem.nu
    params = dict(method.params)
    counters = {"n_steps": n_steps}
    if problem.n_dof == 1:
        omega, xi, amp = problem.omega, problem.xi, float(problem.load[0])

        def force(t):
            return amp * np.sin(nu * t)

        def work():
            t, u, _ = mod.integrate(omega, dt, n_steps, force, xi=xi, **params)
            return t, u

    else:
        from postint.numeric import mdof

        M, K, p, rayleigh = problem.mass, problem.stiffness, problem.load, problem.rayleigh

        def load(t):
            return np.sin(nu * t)[..., None] * p

        def work():
            t, u, _ = mdof.solve_modal(M, K, load=load, dt=dt, n_steps=n_steps, rayleigh=rayleigh,
                                       method=method.module, **params)
            return t, u

    return Run(work, counters)


def first_order(problem: Problem) -> tuple[np.ndarray, np.ndarray]:
    """The first-order form ``y' = J y + g s(t)`` of the problem, ``y = [u, v]``.

    Built by :func:`postint.numeric.models.first_order`.

    Returns
    -------
    J : ndarray, shape (2 n_dof, 2 n_dof)
        ``[[0, I], [-M^-1 K, -M^-1 C]]`` (1/s and 1/s^2 blocks).
    g : ndarray, shape (2 n_dof,)
        ``[0, M^-1 p]``.
    """
    return models.first_order(problem.mass, problem.stiffness, problem.damping, problem.load)


def ivp_run(problem: Problem, method: Method, rtol: float) -> Run:
    """Prepare a ``solve_ivp`` run of the first-order system at relative tolerance ``rtol``.

    Parameters
    ----------
    problem : Problem
    method : Method of kind ``"ivp"``
    rtol : float
        Relative tolerance, > 0; ``atol = rtol * [u_scale]*n + rtol * [v_scale]*n``.

    Returns
    -------
    Run
        ``work()`` returns ``t`` = the problem's check grid (s) and ``u`` of
        shape ``(n_t,)`` or ``(n_t, n_dof)``; ``counters`` gets ``nfev``,
        ``njev``, ``nlu`` after a run.
    """
    from scipy.integrate import solve_ivp

    if method.kind != IVP:
        raise ValueError(f"method {method.name!r} is not a solve_ivp method")
    if not (isinstance(rtol, float) and math.isfinite(rtol) and rtol > 0):
        raise ValueError(f"rtol must be a positive float, got {rtol!r}")
    n = problem.n_dof
    J, g = first_order(problem)
    nu = problem.nu
    t_eval = problem.check_grid()
    atol = rtol * np.concatenate([np.full(n, problem.u_scale), np.full(n, problem.v_scale)])
    if n == 1:
        # one oscillator: scalar arithmetic, the cheapest right-hand side Python offers
        j10, j11, g1 = float(J[1, 0]), float(J[1, 1]), float(g[1])
        sin = math.sin

        def rhs(t, y):
            return np.array([y[1], j10 * y[0] + j11 * y[1] + g1 * sin(nu * t)])

    else:

        def rhs(t, y):
            return J @ y + g * math.sin(nu * t)

    kwargs = {"jac": J} if method.module in ("Radau", "BDF", "LSODA") else {}
    counters: dict = {}

    def work():
        sol = solve_ivp(rhs, (0.0, problem.t_f), np.zeros(2 * n), method=method.module, t_eval=t_eval,
                        rtol=rtol, atol=atol, **kwargs)
        if sol.status != 0:
            raise RuntimeError(f"solve_ivp {method.module} at rtol {rtol:g} failed: {sol.message}")
        counters.update(nfev=int(sol.nfev), njev=int(sol.njev), nlu=int(sol.nlu))
        u = sol.y[0] if n == 1 else sol.y[:n].T
        return sol.t, u

    return Run(work, counters)


def prepare(problem: Problem, method: Method, setting, kernel_module=None) -> Run:
    """:func:`kernel_run` or :func:`ivp_run` by the method's kind (``setting``: n_steps or rtol)."""
    if method.kind == KERNEL:
        return kernel_run(problem, method, setting, kernel_module)
    return ivp_run(problem, method, float(setting))
