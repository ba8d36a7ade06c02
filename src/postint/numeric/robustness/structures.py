"""Stiff structures: MDOF models by modal decomposition against independent references.

References are independent of the kernels and of LAPACK: the first-order
system's matrix exponential in 40-digit mpmath (the load ``F sin(nu t)``
carried exactly by two extra states), mpmath eigenvalues for the modes, and
the exact SDOF solutions of :mod:`postint.numeric.exact` per mode.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np

from postint.numeric import exact, mdof, method_facts
from postint.numeric.models import chain, first_order
from postint.numeric.robustness.common import EPS, finite, kernel, name, nominal_order, rel
from postint.numeric.convergence import local_orders

# ------------------------------------------------------------------ models


def small_model(rigid: bool = False) -> dict:
    """A 3-DOF chain with Rayleigh damping, a sinusoidal load and initial values.

    ``rigid=True``: free-free (no spring to the ground, one rigid-body mode) with
    stiffness-proportional damping only (``a0 = 0``: a damped rigid mode has no
    finite xi).
    """
    M, K = chain([0.0 if rigid else 200.0, 100.0, 100.0], [2.0, 1.0, 1.5])
    return {
        "M": M,
        "K": K,
        "rayleigh": (0.0, 1e-3) if rigid else (0.1, 1e-3),
        "F": np.array([0.0, 1.0, 2.0]),
        "nu": 3.0,
        "u0": np.array([0.01, 0.0, -0.01]),
        "v0": np.array([0.0, 0.1, 0.0]),
    }


def decades_model(n_dof: int = 10, decades: float = 12.0, stiff_at_ground: bool = True) -> dict:
    """A chain whose spring stiffnesses span ``decades`` decades (frequencies ~ half as many).

    ``stiff_at_ground=True`` puts the stiff springs at the ground, the ordering
    in which LAPACK's ``eigh`` keeps every eigenvalue to high relative accuracy;
    ``False`` reverses it (see :func:`eigen_accuracy`).
    """
    k = np.logspace(decades, 0.0, n_dof) if stiff_at_ground else np.logspace(0.0, decades, n_dof)
    M, K = chain(k, np.ones(n_dof))
    F = np.zeros(n_dof)
    F[-1 if stiff_at_ground else 0] = 1.0
    return {"M": M, "K": K, "rayleigh": None, "F": F, "nu": 0.5, "u0": np.zeros(n_dof), "v0": np.zeros(n_dof)}


# ---------------------------------------------------------- MDOF reference


def first_order_reference(M, K, C, F, nu, u0, v0, h, n_out, dps: int = 40):
    """``M u'' + C u' + K u = F sin(nu t)`` by the first-order system's matrix exponential, in mpmath.

    The state ``z = [u, v, sin(nu t), cos(nu t)]`` obeys ``z' = Z z`` exactly,
    with ``Z = [[J, g, 0], [0, 0, nu], [0, -nu, 0]]`` from
    :func:`postint.numeric.models.first_order`, so ``z((k+1) h) = expm(Z h) z(k h)``
    carries the load without approximation; ``M^-1``, ``expm`` and the products
    are evaluated with ``dps`` digits (independent of LAPACK and of any modal
    decomposition).

    Parameters
    ----------
    M, K, C : ndarray, shape (n, n) (``C`` None: undamped); ``F`` : shape (n,), N; ``nu`` : rad/s.
    u0, v0 : shape (n,), m and m/s.
    h : output spacing, s; ``n_out`` : number of spacings.

    Returns
    -------
    (u, v) : ndarrays, shape (n_out + 1, n), at ``t = k h``.
    """
    n = np.shape(M)[0]
    with mp.workdps(dps):
        J, g = first_order(M, K, C, F, dps=dps)
        Z = mp.zeros(2 * n + 2, 2 * n + 2)
        for i in range(2 * n):
            for j in range(2 * n):
                Z[i, j] = J[i, j]
            Z[i, 2 * n] = g[i]
        Z[2 * n, 2 * n + 1] = mp.mpf(float(nu))
        Z[2 * n + 1, 2 * n] = -mp.mpf(float(nu))
        E = mp.expm(Z * mp.mpf(float(h)))
        z = mp.matrix([*map(float, u0), *map(float, v0), 0, 1])
        rows = [[float(z[i]) for i in range(2 * n)]]
        for _ in range(n_out):
            z = E * z
            rows.append([float(z[i]) for i in range(2 * n)])
    arr = np.array(rows)
    return arr[:, :n], arr[:, n:]


def _rayleigh_C(model):
    a0, a1 = model["rayleigh"] if model["rayleigh"] is not None else (0.0, 0.0)
    return a0 * model["M"] + a1 * model["K"]


def _load(model):
    F, nu = model["F"], model["nu"]
    return lambda t: np.sin(nu * np.asarray(t))[..., None] * F


def _mdof_errors(kern, m, C, damp, dt, n_steps, dps, params) -> tuple:
    """``([(error_u, error_v) at dt, at dt/2], u, v at dt)`` of :func:`mdof_small`, against the
    reference with damping matrix ``C``."""
    errs = []
    for k, (h, n) in enumerate(((dt, n_steps), (dt / 2, 2 * n_steps))):
        t, u, v = mdof.solve_modal(m["M"], m["K"], load=_load(m), dt=h, n_steps=n, method=kern,
                                   u0=m["u0"], v0=m["v0"], **damp, **params)
        if k == 0:
            ur, vr = first_order_reference(m["M"], m["K"], C, m["F"], m["nu"], m["u0"], m["v0"], dt, n_steps, dps)
            u1, v1 = u, v
            errs.append((rel(u - ur, ur), rel(v - vr, vr)))
        else:
            errs.append((rel(u[::2] - ur, ur), rel(v[::2] - vr, vr)))
    return errs, u1, v1


def mdof_small(kern, *, rigid: bool = False, damping: str = "rayleigh", dt: float = 0.01, n_steps: int = 200,
               dps: int = 30, **params) -> dict:
    """MDOF by modal decomposition against the matrix exponential and against single-mode runs.

    Runs :func:`postint.numeric.mdof.solve_modal` on :func:`small_model` at ``dt`` and
    ``dt/2`` (damping as Rayleigh coefficients, or as the matrix ``C``), compares
    with :func:`first_order_reference`, and with the sum over modes of one
    ``integrate`` call per mode (scalar ``omega``).

    Returns
    -------
    dict : ``error_u``, ``error_v`` (max over time and DOFs, relative to the
        reference's max), ``order`` (observed from ``dt`` and ``dt/2``; ``dt`` doubled while the
        error at ``dt/2`` is below rounding, the ``dt`` used returned),
        ``sum_of_modes`` (relative difference to the single-mode runs),
        ``omega`` (rad/s), ``Omega_max``, ``passed``, ``criterion``.
    """
    kern = kernel(kern)
    method = name(kern)
    m = small_model(rigid)
    C = _rayleigh_C(m)
    damp = {"rayleigh": m["rayleigh"]} if damping == "rayleigh" else {"C": C}
    # a step without xi (OpenSees' CentralDifferenceNoDamping) integrates the undamped equation
    # whatever the damping given: its order is read against the undamped reference
    undamped = method_facts.ignores_damping(method)
    C_ref = np.zeros_like(C) if undamped else C
    # an order is read from errors above rounding (10 n eps, n the steps of the finer run): where the
    # error at dt/2 is below it (an eighth-order method at Omega_max 0.17), dt is doubled, the same number
    # of steps, up to Omega_max = 1.5, still the asymptotic range: the tenth-order pade_55 reads 9.96 from
    # Omega_max 1.32 (and 9.82 from 2.64), where at 0.66 its error at dt/2 is at rounding (9.22)
    omega_max = float(np.sqrt(np.max(np.linalg.eigvals(np.linalg.solve(m["M"], m["K"])).real)))
    floor = 10 * 2 * n_steps * float(np.finfo(float).eps)
    while True:
        errs, u1, v1 = _mdof_errors(kern, m, C_ref, damp, dt, n_steps, dps, params)
        if errs[1][0] >= floor or 2 * dt * omega_max > 1.5:
            break
        dt *= 2
    order = float(local_orders([dt, dt / 2], [errs[0][0], errs[1][0]])[0])

    # the sum of single-mode runs: the same modes, one kernel call each
    modes = mdof.modal_decomposition(m["M"], m["K"], **damp)
    phi = modes.phi
    q0 = phi.T @ (m["M"] @ m["u0"])
    p0 = phi.T @ (m["M"] @ m["v0"])
    F_modal = phi.T @ m["F"]
    us = np.zeros_like(u1)
    vs = np.zeros_like(v1)
    for i in range(phi.shape[1]):
        fi = F_modal[i]
        _, qi, pi = kern.integrate(float(modes.omega[i]), dt, n_steps, lambda t, fi=fi: fi * np.sin(m["nu"] * t),
                                   u0=float(q0[i]), v0=float(p0[i]), xi=float(modes.xi[i]), **params)
        us += np.outer(qi, phi[:, i])
        vs += np.outer(pi, phi[:, i])
    sum_diff = max(rel(u1 - us, us), rel(v1 - vs, vs))
    p = nominal_order(method, params)
    # order: within 0.3 of the nominal one (dt, dt/2 are in the asymptotic range:
    # Omega_max <= 1.5, 0.17 unless the error was at rounding); sum of modes: the same per-mode arithmetic, only the
    # phi q sums round differently (a few ulp of the amplitude)
    passed = bool(abs(order - p) <= 0.3 and sum_diff <= 1e-13 and finite(u1))
    criterion = f"observed order within 0.3 of {p}; single-mode sum within 1e-13"
    if undamped:
        criterion = (f"the step has no xi: observed order within 0.3 of {p} against the undamped reference; "
                     "single-mode sum within 1e-13")
    return {
        "method": method,
        "rigid": rigid,
        "damping": damping,
        "omega": modes.omega.tolist(),
        "Omega_max": float(modes.omega.max() * dt),
        "dt": dt,
        "error_u": errs[0][0],
        "error_v": errs[0][1],
        "error_u_half": errs[1][0],
        "order": order,
        "nominal_order": p,
        "reference": "undamped" if undamped else "damped",
        "sum_of_modes": sum_diff,
        "passed": passed,
        "criterion": criterion,
    }


def eigen_accuracy(model: dict, dps: int = 60) -> dict:
    """Relative error of ``eigh``'s frequencies against mpmath's (``dps`` digits) for the same matrices.

    The absolute rounding error of a backward-stable eigensolver is about
    ``n eps max(lambda)``, so a soft mode may carry a relative eigenvalue error up
    to ``n eps lambda_max / lambda`` unless the matrix is ordered in the
    solver's favour; ``bound`` is that figure for the softest mode.
    """
    M, K = model["M"], model["K"]
    if np.count_nonzero(M - np.diag(np.diag(M))):
        raise ValueError("M: eigen_accuracy needs a diagonal mass matrix")
    modes = mdof.modal_decomposition(M, K)
    lam = modes.omega**2
    with mp.workdps(dps):
        Mm = mp.matrix(M.tolist())
        d = [1 / mp.sqrt(Mm[i, i]) for i in range(M.shape[0])]
        S = mp.matrix(K.tolist())
        for i in range(S.rows):
            for j in range(S.cols):
                S[i, j] *= d[i] * d[j]
        ev = mp.eigsy(S, eigvals_only=True)
        ref = np.array(sorted(float(e) for e in ev))
    rel_err = np.abs(lam - ref) / ref
    n = M.shape[0]
    return {
        "omega_min": float(math.sqrt(ref[0])),
        "omega_max": float(math.sqrt(ref[-1])),
        "max_rel_error_lambda": float(rel_err.max()),
        "bound": float(n * EPS * ref[-1] / ref[0]),
    }


def eigen_case(n_dof: int = 10, decades: float = 12.0) -> dict:
    """:func:`eigen_accuracy` for both orderings of :func:`decades_model`.

    Stiff springs at the ground: every eigenvalue to a few ulp (required).
    Soft springs at the ground: the soft eigenvalues lose accuracy, which must
    stay within the backward-stability bound ``n eps lambda_max / lambda`` (a
    limitation of double precision eigensolvers, reported, not hidden).
    """
    good = eigen_accuracy(decades_model(n_dof, decades, stiff_at_ground=True))
    bad = eigen_accuracy(decades_model(n_dof, decades, stiff_at_ground=False))
    # a few ulp: eigh's relative accuracy on a matrix graded in its favour
    passed = bool(good["max_rel_error_lambda"] <= 16 * EPS and bad["max_rel_error_lambda"] <= bad["bound"])
    return {"favourable": good, "unfavourable": bad, "passed": passed,
            "criterion": "favourable order: <= 16 eps; unfavourable: within n eps lambda_max/lambda_min"}


def mdof_decades(kern, *, n_dof: int = 10, decades: float = 12.0, per_period: int = 50, n_periods: float = 5.0,
                 dps: int = 40, **params) -> dict:
    """A model whose modes span many decades, against the 40-digit matrix exponential.

    ``dt`` resolves the softest mode (``per_period`` steps a period); the stiff
    modes have ``Omega`` up to ~1e5. The physical error of the modal solution is
    ``sum_i phi_i e_i(t)``, so it is bounded by ``sum_i |phi_i| |e_i(t)|`` with
    the single-mode errors ``e_i`` (each run alone against :mod:`postint.numeric.exact`);
    the case passes if the error against the independent reference stays within
    that bound (plus the reference's rounding), which fails if the modes, the
    projections or any stiff mode go wrong.

    Returns
    -------
    dict : ``omega_min``, ``omega_max``, ``Omega_min``, ``Omega_max``,
        ``error_u``, ``error_v`` (relative to the reference's max), ``bound_u``,
        ``bound_v``, ``finite``, eigen accuracy, ``passed``, ``criterion``.
    """
    kern = kernel(kern)
    model = decades_model(n_dof, decades)
    modes = mdof.modal_decomposition(model["M"], model["K"])
    dt = 2 * math.pi / modes.omega[0] / per_period
    n = int(round(per_period * n_periods))
    t, u, v = mdof.solve_modal(model["M"], model["K"], load=_load(model), dt=dt, n_steps=n, method=kern, **params)
    ur, vr = first_order_reference(model["M"], model["K"], None, model["F"], model["nu"], model["u0"], model["v0"],
                                   dt, n, dps)
    # per-mode errors against the exact SDOF solution (postint.numeric.exact), triangle bound
    Fm = modes.phi.T @ model["F"]
    eu = np.zeros_like(u)
    ev = np.zeros_like(v)
    for i, w in enumerate(modes.omega):
        _, q, p = kern.integrate(float(w), dt, n, lambda s, fi=Fm[i]: fi * np.sin(model["nu"] * s), **params)
        qe, pe = exact.sine_response(w, model["nu"], t)
        eu += np.outer(np.abs(q - Fm[i] * qe), np.abs(modes.phi[:, i]))
        ev += np.outer(np.abs(p - Fm[i] * pe), np.abs(modes.phi[:, i]))
    ok = finite(u, v)
    err_u = np.abs(u - ur)
    err_v = np.abs(v - vr)
    # the reference's own rounding (40 digits, then one float conversion) and the
    # sums' rounding: a few ulp of the amplitude
    floor_u = 64 * EPS * np.max(np.abs(ur))
    floor_v = 64 * EPS * np.max(np.abs(vr))
    within = bool(np.all(err_u <= eu * (1 + 1e-6) + floor_u) and np.all(err_v <= ev * (1 + 1e-6) + floor_v))
    eig = eigen_accuracy(model)
    return {
        "method": name(kern),
        "n_dof": n_dof,
        "decades": decades,
        "omega_min": float(modes.omega[0]),
        "omega_max": float(modes.omega[-1]),
        "Omega_min": float(modes.omega[0] * dt),
        "Omega_max": float(modes.omega[-1] * dt),
        "n_steps": n,
        "finite": ok,
        "error_u": rel(err_u, ur),
        "error_v": rel(err_v, vr),
        "bound_u": rel(eu, ur),
        "bound_v": rel(ev, vr),
        "eig_rel_error": eig["max_rel_error_lambda"],
        "passed": ok and within,
        "criterion": "finite; |error| <= sum_i |phi_i| |single-mode error_i| at every step and DOF (+64 ulp)",
    }
