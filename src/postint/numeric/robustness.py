"""Stiff, extreme and long: the robustness cases of the generated kernels (issue 7).

Each case is a function that runs kernels (``postint_kernels.<method>`` modules,
passed in, or their names) and returns the numbers it measured together with
``passed`` and the ``criterion`` it was judged by, so that the report scene
(:mod:`postint.report.scenes.stiff`) and the tests use the same definitions.
Long runs use the compiled ``integrate`` path, in chunks whose end state starts
the next chunk (the same recurrence, eq. 10, without holding 1e7 steps in memory).

References are independent of the kernels: the first-order system's matrix
exponential in 40-digit mpmath for MDOF models (the load ``F sin(nu t)`` carried
exactly by two extra states), mpmath eigenvalues for the modes, the exact SDOF
solutions of :mod:`postint.numeric.exact` (checked here against eq. (34) in 50 digits
near resonance), and exact rational / 30-digit propagation of the kernels'
floating-point amplification matrices.

This module belongs to the run flow: numpy, scipy, mpmath; never sympy.
"""

from __future__ import annotations

import math
from fractions import Fraction

import mpmath as mp
import numpy as np

from postint.numeric import exact

from postint.numeric import mdof

EPS = float(np.finfo(float).eps)

#: nominal orders of accuracy (section 4.1: Newmark methods are second order
#: for gamma = 1/2, first order otherwise; Table 1: PI3 is fourth order)
def nominal_order(method: str, params: dict | None = None) -> int:
    """The order of accuracy a method should show (section 4.1, Table 1)."""
    params = params or {}
    if method == "pi3":
        return 4
    if method in ("trapezoidal", "linear_acceleration"):
        return 2
    if method == "newmark":
        return 2 if float(params.get("gamma", 0.5)) == 0.5 else 1
    raise ValueError(f"method {method!r}: no nominal order known")


def _name(kern) -> str:
    return kern.__name__.rsplit(".", 1)[-1]


def _kern(kern):
    return mdof.kernel(kern)


def _zero_force(t):
    return np.zeros(np.shape(t))


# ------------------------------------------------------------------ models


def chain(springs, masses) -> tuple[np.ndarray, np.ndarray]:
    """A fixed-free spring-mass chain: spring ``i`` joins mass ``i - 1`` (the ground for ``i = 0``) to mass ``i``.

    Parameters
    ----------
    springs : array_like, shape (n,), N/m (``springs[0] = 0`` gives a free-free chain).
    masses : array_like, shape (n,), kg.

    Returns
    -------
    (M, K) : ndarrays, shape (n, n).
    """
    k = np.asarray(springs, dtype=float)
    m = np.asarray(masses, dtype=float)
    n = m.size
    K = np.zeros((n, n))
    for i, ki in enumerate(k):
        K[i, i] += ki
        if i > 0:
            K[i - 1, i - 1] += ki
            K[i - 1, i] -= ki
            K[i, i - 1] -= ki
    return np.diag(m), K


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
    so ``z((k+1) h) = expm(Z h) z(k h)`` carries the load without approximation;
    ``expm`` and the products are evaluated with ``dps`` digits (independent of
    LAPACK and of any modal decomposition).

    Parameters
    ----------
    M, K, C : ndarray, shape (n, n); ``F`` : shape (n,), N; ``nu`` : rad/s.
    u0, v0 : shape (n,), m and m/s.
    h : output spacing, s; ``n_out`` : number of spacings.

    Returns
    -------
    (u, v) : ndarrays, shape (n_out + 1, n), at ``t = k h``.
    """
    n = np.shape(M)[0]
    C = np.zeros((n, n)) if C is None else C
    with mp.workdps(dps):
        Mi = mp.inverse(mp.matrix(np.asarray(M, float).tolist()))
        MK = -Mi * mp.matrix(np.asarray(K, float).tolist())
        MC = -Mi * mp.matrix(np.asarray(C, float).tolist())
        MF = Mi * mp.matrix(np.asarray(F, float).reshape(n, 1).tolist())
        Z = mp.zeros(2 * n + 2, 2 * n + 2)
        for i in range(n):
            Z[i, n + i] = 1
            for j in range(n):
                Z[n + i, j] = MK[i, j]
                Z[n + i, n + j] = MC[i, j]
            Z[n + i, 2 * n] = MF[i]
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


def _rel(err, ref) -> float:
    scale = float(np.max(np.abs(ref)))
    return float(np.max(np.abs(err))) / scale if scale > 0 else float(np.max(np.abs(err)))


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
        reference's max), ``order`` (observed from ``dt`` and ``dt/2``),
        ``sum_of_modes`` (relative difference to the single-mode runs),
        ``omega`` (rad/s), ``Omega_max``, ``passed``, ``criterion``.
    """
    kern = _kern(kern)
    method = _name(kern)
    m = small_model(rigid)
    C = _rayleigh_C(m)
    damp = {"rayleigh": m["rayleigh"]} if damping == "rayleigh" else {"C": C}
    errs = []
    for k, (h, n) in enumerate(((dt, n_steps), (dt / 2, 2 * n_steps))):
        t, u, v = mdof.solve_modal(m["M"], m["K"], load=_load(m), dt=h, n_steps=n, method=kern,
                                   u0=m["u0"], v0=m["v0"], **damp, **params)
        if k == 0:
            ur, vr = first_order_reference(m["M"], m["K"], C, m["F"], m["nu"], m["u0"], m["v0"], dt, n_steps, dps)
            u1, v1 = u, v
            errs.append((_rel(u - ur, ur), _rel(v - vr, vr)))
        else:
            errs.append((_rel(u[::2] - ur, ur), _rel(v[::2] - vr, vr)))
    order = math.log2(errs[0][0] / errs[1][0]) if errs[1][0] > 0 else float("inf")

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
    sum_diff = max(_rel(u1 - us, us), _rel(v1 - vs, vs))
    p = nominal_order(method, params)
    # order: within 0.3 of the nominal one (dt, dt/2 are in the asymptotic range:
    # Omega_max <= 0.17); sum of modes: the same per-mode arithmetic, only the
    # phi q sums round differently (a few ulp of the amplitude)
    passed = bool(abs(order - p) <= 0.3 and sum_diff <= 1e-13 and np.all(np.isfinite(u1)))
    return {
        "method": method,
        "rigid": rigid,
        "damping": damping,
        "omega": modes.omega.tolist(),
        "Omega_max": float(modes.omega.max() * dt),
        "error_u": errs[0][0],
        "error_v": errs[0][1],
        "error_u_half": errs[1][0],
        "order": order,
        "nominal_order": p,
        "sum_of_modes": sum_diff,
        "passed": passed,
        "criterion": f"observed order within 0.3 of {p}; single-mode sum within 1e-13",
    }


def eigen_accuracy(model: dict, dps: int = 60) -> dict:
    """Relative error of ``eigh``'s frequencies against mpmath's (``dps`` digits) for the same matrices.

    The absolute rounding error of a backward-stable eigensolver is about
    ``n eps max(lambda)``, so a soft mode may carry a relative eigenvalue error up
    to ``n eps lambda_max / lambda`` unless the matrix is ordered in the
    solver's favour; ``bound`` is that figure for the softest mode.
    """
    M, K = model["M"], model["K"]
    modes = mdof.modal_decomposition(M, K)
    lam = modes.omega**2
    with mp.workdps(dps):
        Mm = mp.matrix(M.tolist())
        d = [1 / mp.sqrt(Mm[i, i]) for i in range(M.shape[0])]
        if np.count_nonzero(M - np.diag(np.diag(M))):
            raise ValueError("M: eigen_accuracy needs a diagonal mass matrix")
        S = mp.matrix(K.tolist())
        for i in range(S.rows):
            for j in range(S.cols):
                S[i, j] *= d[i] * d[j]
        ev = mp.eigsy(S, eigvals_only=True)
        ref = np.array(sorted(float(e) for e in ev))
    rel = np.abs(lam - ref) / ref
    n = M.shape[0]
    return {
        "omega_min": float(math.sqrt(ref[0])),
        "omega_max": float(math.sqrt(ref[-1])),
        "max_rel_error_lambda": float(rel.max()),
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
    kern = _kern(kern)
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
    finite = bool(np.all(np.isfinite(u)) and np.all(np.isfinite(v)))
    err_u = np.abs(u - ur)
    err_v = np.abs(v - vr)
    # the reference's own rounding (40 digits, then one float conversion) and the
    # sums' rounding: a few ulp of the amplitude
    floor_u = 64 * EPS * np.max(np.abs(ur))
    floor_v = 64 * EPS * np.max(np.abs(vr))
    within = bool(np.all(err_u <= eu * (1 + 1e-6) + floor_u) and np.all(err_v <= ev * (1 + 1e-6) + floor_v))
    eig = eigen_accuracy(model)
    return {
        "method": _name(kern),
        "n_dof": n_dof,
        "decades": decades,
        "omega_min": float(modes.omega[0]),
        "omega_max": float(modes.omega[-1]),
        "Omega_min": float(modes.omega[0] * dt),
        "Omega_max": float(modes.omega[-1] * dt),
        "n_steps": n,
        "finite": finite,
        "error_u": _rel(err_u, ur),
        "error_v": _rel(err_v, vr),
        "bound_u": _rel(eu, ur),
        "bound_v": _rel(ev, vr),
        "eig_rel_error": eig["max_rel_error_lambda"],
        "passed": finite and within,
        "criterion": "finite; |error| <= sum_i |phi_i| |single-mode error_i| at every step and DOF (+64 ulp)",
    }


# ------------------------------------------------ energy and long runs


def invariant_form(A: np.ndarray) -> np.ndarray:
    """The quadratic form ``Q`` a 2x2 matrix with ``det A = 1`` conserves: ``A^T Q A = Q``.

    ``Q = J (A - A^{-1})`` up to sign, ``J = [[0, 1], [-1, 0]]``, i.e.
    ``[[-A21, (A11 - A22)/2], [(A11 - A22)/2, A12]]`` (unique up to a factor for an
    elliptic A, ``|tr A| < 2``). For pi3 and the trapezoidal rule (eqs. 22, 12)
    ``A11 = A22`` and ``-A21/A12 = omega**2``: the form is ``u**2 + (v/omega)**2``;
    for the linear acceleration method it is ``u**2 + (v/omega)**2 / (1 - Omega**2/12)``.
    For any 2x2 matrix, ``A^T Q A = det(A) Q`` exactly (an identity in the
    entries), so a rounded A with ``det != 1`` scales ``y^T Q y`` by ``det`` per step.
    """
    A = np.asarray(A, dtype=float)
    a, b, c, d = A[..., 0, 0], A[..., 0, 1], A[..., 1, 0], A[..., 1, 1]
    Q = np.empty(A.shape)
    Q[..., 0, 0] = -c
    Q[..., 0, 1] = Q[..., 1, 0] = (a - d) / 2
    Q[..., 1, 1] = b
    return Q


def used_matrix(kern, omega, dt, *, xi=0.0, **params) -> np.ndarray:
    """The amplification matrix ``integrate`` actually applies, read off one free step.

    Starting from ``(1, 0)`` and ``(0, 1)`` one step gives the columns of A exactly
    (``1*a + 0*b`` rounds to ``a``), whatever the kernel computes inside.

    Returns
    -------
    ndarray, shape ``np.shape(omega) + (2, 2)``.
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    _, u1, v1 = kern.integrate(w, dt, 1, _zero_force, u0=1.0, v0=0.0, xi=xi, **params)
    _, u2, v2 = kern.integrate(w, dt, 1, _zero_force, u0=0.0, v0=1.0, xi=xi, **params)
    A = np.empty(w.shape + (2, 2))
    A[:, 0, 0], A[:, 1, 0] = u1[1], v1[1]
    A[:, 0, 1], A[:, 1, 1] = u2[1], v2[1]
    return A.reshape(np.shape(omega) + (2, 2))


def _check_count(name: str, n, least: int) -> None:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < least:
        raise ValueError(f"{name} must be an integer >= {least}, got {n!r}")


def run_free(kern, omega, dt, n_steps, *, u0, v0, chunk: int = 200_000, xi=0.0, on_chunk=None, **params):
    """Free vibration over ``n_steps`` in chunks (the end state starts the next chunk).

    ``on_chunk(u, v)`` sees each chunk's ``(chunk + 1, n_modes)`` arrays (first row
    the previous chunk's last). Returns the final ``(u, v)``; kernel errors
    (e.g. on overflow) propagate.
    """
    _check_count("n_steps", n_steps, 0)
    _check_count("chunk", chunk, 1)
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    u = np.broadcast_to(np.asarray(u0, dtype=float), w.shape).copy()
    v = np.broadcast_to(np.asarray(v0, dtype=float), w.shape).copy()
    done = 0
    while done < n_steps:
        k = min(chunk, n_steps - done)
        _, uc, vc = kern.integrate(w, dt, k, _zero_force, u0=u, v0=v, xi=xi, **params)
        uc = np.asarray(uc).reshape(k + 1, -1)
        vc = np.asarray(vc).reshape(k + 1, -1)
        if on_chunk is not None:
            on_chunk(uc, vc)
        u, v = uc[-1].copy(), vc[-1].copy()
        done += k
    return u, v


#: the energy-conserving methods of issue 7: A is a rotation of (u, v/omega)
CONSERVING = ("pi3", "trapezoidal")
#: drift allowed for them over 1e6 steps (the issue's figure)
DRIFT_TOL = 1e-9


def free_vibration(kern, Omegas=tuple(10.0**k for k in range(-5, 6)), n_steps: int = 1_000_000,
                   chunk: int = 200_000, **params) -> dict:
    """Free vibration of one mode per ``Omega`` (``dt = 1``, ``omega = Omega``) over ``n_steps``.

    Measures, per ``Omega``: whether everything stayed finite (or the kernel
    raised, e.g. for the conditionally stable linear acceleration method beyond
    ``Omega = sqrt(12)``), the largest relative drift of ``E = u**2 + (v/omega)**2``
    and of the method's own invariant ``y^T Q y`` (:func:`invariant_form` of the
    matrix the kernel applies), over every step.

    Returns
    -------
    dict : ``rows`` (one dict per Omega), ``passed``, ``criterion``.
    """
    kern = _kern(kern)
    method = _name(kern)
    _check_count("n_steps", n_steps, 0)
    _check_count("chunk", chunk, 1)
    Om = np.asarray(Omegas, dtype=float)
    if Om.ndim != 1 or Om.size == 0 or not np.all(np.isfinite(Om)) or np.any(Om <= 0):
        raise ValueError("Omegas must be a non-empty list of finite values > 0")
    u0 = np.ones_like(Om)
    v0 = 0.5 * Om  # v/omega = 0.5
    A = used_matrix(kern, Om, 1.0, **params)
    Q = invariant_form(A)

    def energies(u, v):
        e2 = u**2 + (v / Om) ** 2
        eq = Q[:, 0, 0] * u**2 + 2 * Q[:, 0, 1] * u * v + Q[:, 1, 1] * v**2
        return e2, eq

    e20, eq0 = energies(u0, v0)
    worst2 = np.zeros_like(Om)
    worstq = np.zeros_like(Om)

    def on_chunk(u, v):
        e2, eq = energies(u, v)
        np.maximum(worst2, np.max(np.abs(e2 - e20), axis=0) / e20, out=worst2)
        np.maximum(worstq, np.max(np.abs(eq - eq0), axis=0) / np.abs(eq0), out=worstq)

    rows = []
    # one call for every mode, unless the kernel refuses (overflow): then one Omega at a time
    try:
        uf, vf = run_free(kern, Om, 1.0, n_steps, u0=u0, v0=v0, chunk=chunk, on_chunk=on_chunk, **params)
        outcome = ["finite"] * Om.size
        finite = [bool(np.isfinite(uf[i]) and np.isfinite(vf[i])) for i in range(Om.size)]
    except Exception:  # noqa: BLE001 - some mode overflowed; find which, one by one
        outcome, finite = [], []
        worst2[:] = 0
        worstq[:] = 0
        for i, om in enumerate(Om):
            w2 = np.zeros(1)
            wq = np.zeros(1)

            def one(u, v, i=i, w2=w2, wq=wq):
                e2 = u[:, 0] ** 2 + (v[:, 0] / om) ** 2
                eq = Q[i, 0, 0] * u[:, 0] ** 2 + 2 * Q[i, 0, 1] * u[:, 0] * v[:, 0] + Q[i, 1, 1] * v[:, 0] ** 2
                w2[0] = max(w2[0], float(np.max(np.abs(e2 - e20[i]))) / e20[i])
                wq[0] = max(wq[0], float(np.max(np.abs(eq - eq0[i]))) / abs(eq0[i]))

            try:
                uf, vf = run_free(kern, om, 1.0, n_steps, u0=u0[i], v0=v0[i], chunk=chunk, on_chunk=one, **params)
                ok = bool(np.all(np.isfinite(uf)) and np.all(np.isfinite(vf)))
                outcome.append("finite" if ok else "non-finite result (silent)")
                finite.append(ok)
                worst2[i], worstq[i] = w2[0], wq[0]
            except Exception as exc:  # noqa: BLE001 - record what the kernel said
                outcome.append(f"raised {type(exc).__name__}: {exc}")
                finite.append(False)
                worst2[i] = worstq[i] = float("nan")
    stable = np.abs(np.trace(A, axis1=-2, axis2=-1)) < 2 + 1e-12  # elliptic: |tr A| <= 2 with det A = 1
    for i, om in enumerate(Om):
        rows.append(
            {
                "Omega": float(om),
                "outcome": outcome[i],
                "finite": finite[i],
                "stable": bool(stable[i]),
                "drift_energy": None if not finite[i] else float(worst2[i]),
                "drift_invariant": None if not finite[i] else float(worstq[i]),
                "det_minus_1": float(_exact_det(A[i]) - 1),
            }
        )
    if method in CONSERVING or (method == "newmark" and _is_trapezoidal(params)):
        passed = all(r["finite"] and r["drift_energy"] < DRIFT_TOL for r in rows)
        crit = f"all finite; drift of u^2 + (v/omega)^2 < {DRIFT_TOL:g} over {n_steps} steps"
    else:
        # others: finite where stable, and an unstable mode reported by the kernel, never silently inf
        passed = all((r["finite"] if r["stable"] else r["outcome"].startswith("raised")) for r in rows)
        crit = "finite where |tr A| <= 2 (stable); where unstable the kernel raises instead of returning inf"
    return {"method": method, "params": dict(params), "n_steps": n_steps, "rows": rows, "passed": bool(passed),
            "criterion": crit}


def _is_trapezoidal(params: dict) -> bool:
    return float(params.get("beta", 0.25)) == 0.25 and float(params.get("gamma", 0.5)) == 0.5


def _exact_det(A) -> Fraction:
    """det of a float 2x2 matrix in exact rational arithmetic."""
    a, b, c, d = (Fraction(float(x)) for x in (A[0, 0], A[0, 1], A[1, 0], A[1, 1]))
    return a * d - b * c


def _power_exact(A, y0, n: int, dps: int):
    """``A^n y0`` for a float 2x2 A taken exactly (as rationals), evaluated with ``dps`` digits.

    ``A = s Ahat`` with ``s = sqrt(det A)``, ``det Ahat = 1``; Cayley-Hamilton
    gives ``Ahat^n = U_{n-1}(c) Ahat - U_{n-2}(c) I`` with Chebyshev polynomials
    of the second kind at ``c = tr(Ahat)/2``, ``U_k(cos t) = sin((k+1) t)/sin t``
    (``t`` complex where ``|c| > 1``). Returns mpmath numbers ``(u_n, v_n)``.
    """
    def mpf(x):
        f = Fraction(float(x))
        return mp.mpf(f.numerator) / f.denominator

    a, b, c, d = (mpf(x) for x in (A[0, 0], A[0, 1], A[1, 0], A[1, 1]))
    s = mp.sqrt(a * d - b * c)
    a, b, c, d = a / s, b / s, c / s, d / s
    th = mp.acos((a + d) / 2)
    U1 = mp.sin(n * th) / mp.sin(th)
    U2 = mp.sin((n - 1) * th) / mp.sin(th)
    sn = s**n
    y = [mpf(y0[0]), mpf(y0[1])]
    un = sn * (U1 * (a * y[0] + b * y[1]) - U2 * y[0])
    vn = sn * (U1 * (c * y[0] + d * y[1]) - U2 * y[1])
    return mp.re(un), mp.re(vn)


def det_growth(kern, Omega: float, n_steps: int = 10_000_000, chunk: int = 500_000, dps: int = 30,
               **params) -> dict:
    """Energy growth over ``n_steps`` caused by ``det A != 1`` in floating point.

    The exact method conserves ``E = u**2 + (v/omega)**2`` exactly (pi3, the
    trapezoidal rule: their A is a rotation of ``(u, v/omega)``), so the exact
    reference keeps ``E_n = E_0``. ``A_f``, the matrix ``integrate`` applies
    (:func:`used_matrix`), taken as exact rationals, satisfies
    ``A_f^T Q A_f = det(A_f) Q`` for its form ``Q`` (:func:`invariant_form`), so
    the rounded matrix alone makes ``E_Q`` grow by exactly ``det(A_f)**n``; this
    is checked by propagating ``A_f^n y0`` in ``dps``-digit arithmetic
    (:func:`_power_exact`). The kernel's own run adds per-step rounding.
    ``dt = 1``, ``omega = Omega``, ``y0 = (1, 0.5 omega)``.

    Returns
    -------
    dict : ``det_minus_1`` (exact, of A_f), ``det_ulps`` (in units of eps),
        ``predicted`` (``det**n - 1``), ``growth_exact_Af`` (relative change of
        E_Q under the 30-digit propagation of A_f), ``growth_exact_Af_E`` (the
        same for E), ``growth_kernel`` (E_Q after the kernel's run),
        ``growth_kernel_E`` (E), ``max_drift_kernel_E`` (largest relative change
        of E over every step), ``rounding_part`` (kernel growth - det**n + 1: the
        per-step rounding's share), ``passed``, ``criterion``.
    """
    kern = _kern(kern)
    om = float(Omega)
    A = used_matrix(kern, om, 1.0, **params)
    Q = invariant_form(A)
    Q = Q / Q[0, 0] if Q[0, 0] != 0 else Q  # scaled so that E_Q ~ u**2 + (v/omega)**2 for pi3
    y0 = (1.0, 0.5 * om)

    def forms(u, v):
        return u**2 + (v / om) ** 2, Q[0, 0] * u**2 + 2 * Q[0, 1] * u * v + Q[1, 1] * v**2

    E0, EQ0 = forms(*y0)
    dm1 = _exact_det(A) - 1
    with mp.workdps(dps):
        ue, ve = _power_exact(A, y0, n_steps, dps)
        E0m, EQ0m = forms(mp.mpf(y0[0]), mp.mpf(y0[1]))
        Em, EQm = forms(ue, ve)
        growth_exact_E = float(Em / E0m - 1)
        growth_exact_Q = float(EQm / EQ0m - 1)
        predicted = float((1 + mp.mpf(dm1.numerator) / dm1.denominator) ** n_steps - 1)
    worst = [0.0]

    def on_chunk(u, v):
        e = u[:, 0] ** 2 + (v[:, 0] / om) ** 2
        worst[0] = max(worst[0], float(np.max(np.abs(e - E0))) / E0)

    uf, vf = run_free(kern, om, 1.0, n_steps, u0=y0[0], v0=y0[1], chunk=chunk, on_chunk=on_chunk, **params)
    Ek, EQk = forms(float(uf[0]), float(vf[0]))
    growth_kernel_E = Ek / E0 - 1
    growth_kernel = EQk / EQ0 - 1
    # the kernel's growth is the rounded matrix's (det**n - 1, exact) plus the per-step
    # rounding of u and v. The latter is not a random walk in general: at a rotation
    # angle near 2 pi p/q the orbit revisits the same q points and their rounding errors
    # add up coherently, so it is bounded only linearly in n. Judged by the issue's
    # figure: a drift below 1e-9 per 1e6 steps, i.e. 1e-15 per step, in total
    rate = DRIFT_TOL / 1e6
    consistent = abs(growth_exact_Q - predicted) <= 1e-12 * max(1.0, abs(predicted)) + 1e-20
    passed = bool(np.isfinite(growth_kernel) and consistent and worst[0] <= rate * n_steps)
    return {
        "method": _name(kern),
        "Omega": om,
        "n_steps": n_steps,
        "det_minus_1": float(dm1),
        "det_ulps": float(dm1) / EPS,
        "predicted": predicted,
        "growth_exact_Af": growth_exact_Q,
        "growth_exact_Af_E": growth_exact_E,
        "growth_kernel": float(growth_kernel),
        "growth_kernel_E": float(growth_kernel_E),
        "max_drift_kernel_E": worst[0],
        "rounding_part": float(growth_kernel - predicted),
        "passed": passed,
        "criterion": f"30-digit A_f^n gives det^n exactly; drift of E below {rate:g} per step ({rate * n_steps:.2g} in all)",
    }


# ------------------------------------------------------------ resonance


def resonance_reference_error(eps: float, omega: float = 1.0, t_f: float | None = None, n: int = 400,
                              dps: int = 50) -> dict:
    """:func:`postint.numeric.exact.sine_response` against eq. (34) (and its limit) in ``dps`` digits.

    At ``eps = nu/omega = 1`` the reference is the secular limit
    ``(sin(omega t) - omega t cos(omega t)) / (2 omega**2)``; near it eq. (34) in
    50 digits loses about ``-log10|1 - eps|`` digits to cancellation and keeps
    more than 40.

    Returns
    -------
    dict : ``error_u``, ``error_v`` (max relative to the max of the reference).
    """
    t_f = 40 * math.pi / omega if t_f is None else t_f
    t = np.linspace(0.0, t_f, n + 1)
    nu = eps * omega
    u, v = exact.sine_response(omega, nu, t)
    with mp.workdps(dps):
        w = mp.mpf(omega)
        nu_m = mp.mpf(nu)
        ur, vr = [], []
        for tk in t:
            tk = mp.mpf(float(tk))
            if nu_m == w:
                ur.append((mp.sin(w * tk) - w * tk * mp.cos(w * tk)) / (2 * w**2))
                vr.append(tk * mp.sin(w * tk) / 2)
            else:
                den = w * (nu_m**2 - w**2)
                ur.append((-w * mp.sin(nu_m * tk) + nu_m * mp.sin(w * tk)) / den)
                vr.append((-w * nu_m * mp.cos(nu_m * tk) + nu_m * w * mp.cos(w * tk)) / den)
        ur = np.array([float(x) for x in ur])
        vr = np.array([float(x) for x in vr])
    return {"eps": eps, "error_u": _rel(u - ur, ur), "error_v": _rel(v - vr, vr)}


def resonance(kern, eps_list=(1 - 1e-6, 1.0, 1 + 1e-6), *, per_period: int = 20, n_periods: int = 20,
              **params) -> dict:
    """Forced response at and next to resonance (``f = sin(nu t)`` from rest, eq. 34).

    ``omega = 1``, ``dt = T/per_period`` (the paper's section 5 setting), up to
    ``n_periods`` periods. The reference is :func:`postint.numeric.exact.sine_response`,
    whose own accuracy is checked by :func:`resonance_reference_error`.

    Returns
    -------
    dict : ``rows`` (per eps: ``error_u``, ``error_v`` relative to the exact
        amplitude, ``ref_error_u``, ``ref_error_v``), ``continuity`` (largest
        relative change of the method's error between eps = 1 and 1 +- 1e-6),
        ``passed``, ``criterion``.
    """
    kern = _kern(kern)
    dt = 2 * math.pi / per_period
    n = per_period * n_periods
    rows = []
    for e in eps_list:
        t, u, v = kern.integrate(1.0, dt, n, lambda s, e=e: np.sin(e * s), **params)
        ue, ve = exact.sine_response(1.0, e, t)
        ref = resonance_reference_error(e, 1.0, t_f=float(t[-1]))
        rows.append(
            {
                "eps": e,
                "error_u": _rel(u - ue, ue),
                "error_v": _rel(v - ve, ve),
                "ref_error_u": ref["error_u"],
                "ref_error_v": ref["error_v"],
                "finite": bool(np.all(np.isfinite(u)) and np.all(np.isfinite(v))),
            }
        )
    centre = [r for r in rows if r["eps"] == 1.0]
    cont = 0.0
    if centre:
        c = centre[0]["error_u"]
        cont = max(abs(r["error_u"] - c) / c for r in rows)
    # the reference: its terms are of size omega*t (<= 2 pi n_periods) and each is
    # rounded a few times, so 1e-13 of the amplitude leaves 100x margin; the method's
    # error must move continuously through eps = 1 (a 1e-6 change of nu changes it by
    # ~1e-6 relative; 1e-3 allows for the error's own slope)
    passed = bool(all(r["finite"] and r["ref_error_u"] <= 1e-13 and r["ref_error_v"] <= 1e-13 for r in rows)
                  and cont <= 1e-3)
    return {"method": _name(kern), "dt": dt, "n_steps": n, "rows": rows, "continuity": cont, "passed": passed,
            "criterion": "finite; reference within 1e-13 of 50-digit eq. (34)/limit; error continuous (1e-3) across eps = 1"}


# -------------------------------------------------------------- damping


def _jury(A) -> tuple[bool, float]:
    """Stability of y -> A y by the Jury conditions ``|det A| <= 1``, ``|tr A| <= 1 + det A``,
    rounding-robust where eigenvalues are near-defective; also the spectral radius."""
    A = np.asarray(A, dtype=float)
    tr = np.trace(A, axis1=-2, axis2=-1)
    det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
    tol = 8 * EPS  # rounding of the entries (a few ulp) and of tr/det
    ok = (np.abs(det) <= 1 + tol) & (np.abs(tr) <= 1 + det + tol)
    rho = np.max(np.abs(np.linalg.eigvals(A)), axis=-1)
    return bool(np.all(ok)), float(np.max(rho))


def damping_case(kern, xi: float, *, per_period=(40, 80, 160, 320), n_periods: float = 2.0,
                 Omegas=tuple(np.logspace(-4, 4, 33)), **params) -> dict:
    """Stability and observed order of accuracy at damping ratio ``xi``.

    Problem: ``omega = 1``, ``f = sin(0.7 t)``, ``u0 = 1``, ``v0 = 0.5`` up to
    ``n_periods`` periods; exact: :func:`postint.numeric.exact.sine_response` plus
    :func:`postint.numeric.exact.free_response` (damped). ``dt = T / N`` for the ``N`` in
    ``per_period``, scaled up by ``max(1, 2 xi)`` so that the fast overdamped
    root ``omega (xi + sqrt(xi**2 - 1))`` is resolved too. Stability: the Jury
    conditions on ``A(Omega, xi)`` of the kernel over ``Omegas``.

    Returns
    -------
    dict : ``errors`` (per N, relative to the max of the exact u), ``orders``
        (between successive N), ``order`` (the finest pair), ``errors_v``,
        ``orders_v`` (the same for v), ``stable``,
        ``rho_max``, ``passed``, ``criterion``.
    """
    kern = _kern(kern)
    method = _name(kern)
    nu, u0, v0 = 0.7, 1.0, 0.5
    T = 2 * math.pi
    scale = max(1.0, 2.0 * xi)
    Ns = [int(round(N * scale)) for N in per_period]
    errs, errs_v = [], []
    for N in Ns:
        dt = T / N
        n = int(round(N * n_periods))
        t, u, v = kern.integrate(1.0, dt, n, lambda s: np.sin(nu * s), u0=u0, v0=v0, xi=xi, **params)
        us, vs = exact.sine_response(1.0, nu, t, xi)
        uh, vh = exact.free_response(1.0, t, u0, v0, xi)
        ue, ve = us + uh, vs + vh
        errs.append(_rel(u - ue, ue))
        errs_v.append(_rel(v - ve, ve))
    orders = [math.log2(errs[i] / errs[i + 1]) for i in range(len(errs) - 1)]
    orders_v = [math.log2(errs_v[i] / errs_v[i + 1]) for i in range(len(errs_v) - 1)]
    Om = np.asarray(Omegas, dtype=float)
    A = kern.amplification(Om, 1.0, xi=xi, **params)
    stable_all = _jury(A)[0]
    rho_max = _jury(A)[1]
    p = nominal_order(method, params)
    if method == "linear_acceleration":
        # conditionally stable (section 4.1): required only below the undamped limit sqrt(12)
        sel = Om < math.sqrt(12.0)
        stable, rho_max = _jury(A[sel])
        limit = float(Om[~np.array([_jury(A[i])[0] for i in range(Om.size)])].min(initial=np.inf))
    else:
        stable, limit = stable_all, float("inf")
    order = orders[-1]
    # observed order at the finest pair within 0.3 of the nominal one, for u and v (the
    # errors are far above rounding: >= 1e-12 at the finest step)
    passed = bool(stable and abs(order - p) <= 0.3 and abs(orders_v[-1] - p) <= 0.3
                  and all(np.isfinite(errs)) and all(np.isfinite(errs_v)))
    return {
        "method": method,
        "xi": xi,
        "per_period": Ns,
        "errors": errs,
        "orders": orders,
        "errors_v": errs_v,
        "orders_v": orders_v,
        "order": order,
        "nominal_order": p,
        "stable": stable,
        "rho_max": rho_max,
        "first_unstable_Omega": limit,
        "passed": passed,
        "criterion": f"Jury-stable over Omega in [1e-4, 1e4]{' (< sqrt 12)' if method == 'linear_acceleration' else ''}; "
                     f"order of u and v within 0.3 of {p}",
    }


# ---------------------------------------------------------------- scale


def scale_time(kern, *, Omega: float = 0.3, dts=(1e-100, 1e-50, 1e-10, 1.0, 1e10, 1e50, 1e100), n_steps: int = 200,
               **params) -> dict:
    """Results scale with the time unit: ``dt -> s dt``, ``omega -> omega/s``, load ``F/s**2``.

    At fixed ``Omega`` the dimensionless solution ``u_n``, ``v_n dt`` is the same
    for every ``dt``; with ``F = 1/dt**2`` the loads run from 1e200 to 1e-200.
    Measured: the largest relative difference of ``u``, ``v dt`` from the
    ``dt = 1`` run, finiteness, and the error against the exact solution.

    Returns
    -------
    dict : ``rows`` per dt, ``passed``, ``criterion``.
    """
    kern = _kern(kern)
    rows = []
    base = None
    for dt in sorted(dts, key=lambda d: (d != 1.0, d)):
        w = Omega / dt
        F = 1.0 / dt**2
        nu = 0.7 * w
        t, u, v = kern.integrate(w, dt, n_steps, lambda s, F=F, nu=nu: F * np.sin(nu * s), u0=1.0, v0=0.5 * w,
                                 **params)
        us, vs = exact.sine_response(w, nu, t)
        uh, vh = exact.free_response(w, t, 1.0, 0.5 * w)
        ue, ve = F * us + uh, F * vs + vh
        un, vn = u, v * dt
        if base is None:
            base = (un, vn)
        rows.append(
            {
                "dt": dt,
                "load": F,
                "finite": bool(np.all(np.isfinite(u)) and np.all(np.isfinite(v))),
                "diff_u": _rel(un - base[0], base[0]),
                "diff_v": _rel(vn - base[1], base[1]),
                "error_u": _rel(u - ue, ue),
                "error_v": _rel(v - ve, ve),
            }
        )
    rows.sort(key=lambda r: r["dt"])
    # the same dimensionless problem up to rounding of Omega = omega*dt and of the
    # load (a few ulp each), amplified at most linearly over the steps
    tol = 8 * n_steps * EPS
    passed = bool(all(r["finite"] and r["diff_u"] <= tol and r["diff_v"] <= tol for r in rows))
    return {"method": _name(kern), "Omega": Omega, "n_steps": n_steps, "rows": rows, "passed": passed,
            "criterion": f"finite; u and v*dt equal to the dt = 1 run within 8 n eps = {tol:.2g}"}


def scale_step(kern, *, ratios=tuple(10.0**k for k in (-8, -4, -2, 0, 2, 4, 8, 16, 50, 100, 150)),
               n_steps: int = 1000, **params) -> dict:
    """``dt`` from tiny to huge relative to the period ``T`` (``omega = 1``, ``dt = ratio T``).

    Free vibration from ``(1, 0.5)`` plus ``f = sin(0.7 t)``; measured: finite,
    the free run's largest drift of ``u**2 + v**2`` (energy-conserving methods
    keep it), the forced run's error against the exact solution (meaningful
    where ``dt`` resolves the period).

    Returns
    -------
    dict : ``rows`` per ratio, ``passed``, ``criterion``.
    """
    kern = _kern(kern)
    method = _name(kern)
    rows = []
    conserving = method in CONSERVING or (method == "newmark" and _is_trapezoidal(params))
    for r in ratios:
        dt = r * 2 * math.pi
        row = {"ratio": r, "Omega": dt}
        try:
            t, u, v = kern.integrate(1.0, dt, n_steps, _zero_force, u0=1.0, v0=0.5, **params)
            with np.errstate(over="ignore"):  # an unstable method's growth past 1e154: inf is the truth
                e = u**2 + v**2
            row["finite_free"] = bool(np.all(np.isfinite(u)) and np.all(np.isfinite(v)))
            row["drift"] = float(np.max(np.abs(e - 1.25)) / 1.25)
            t, u, v = kern.integrate(1.0, dt, n_steps, lambda s: np.sin(0.7 * s), **params)
            row["finite_forced"] = bool(np.all(np.isfinite(u)) and np.all(np.isfinite(v)))
            ue, _ = exact.sine_response(1.0, 0.7, t)
            row["error_forced"] = _rel(u - ue, ue)
            row["outcome"] = "finite" if row["finite_free"] and row["finite_forced"] else "non-finite"
        except Exception as exc:  # noqa: BLE001 - recorded, judged below
            row.update(outcome=f"raised {type(exc).__name__}: {exc}", finite_free=False, finite_forced=False,
                       drift=None, error_forced=None)
        rows.append(row)
    # energy-conserving methods: every dt finite, energy kept to rounding, at the
    # issue's rate (1e-9 per 1e6 steps) as for the long runs
    tol = DRIFT_TOL / 1e6 * n_steps
    if conserving:
        passed = all(r["outcome"] == "finite" and r["drift"] <= tol for r in rows)
        crit = f"finite for every dt; energy drift <= 1e-15 per step = {tol:.2g}"
    else:
        passed = all(r["outcome"] == "finite" or r["outcome"].startswith("raised") for r in rows)
        crit = "finite, or a raised error (never a silent inf/NaN)"
    return {"method": method, "n_steps": n_steps, "rows": rows, "passed": bool(passed), "criterion": crit}


def scale_load(kern, *, loads=(1e-200, 1e200), Omega: float = 2 * math.pi / 20, n_steps: int = 400,
               **params) -> dict:
    """Loads of 1e-200 and 1e200: the response scales with the load and nothing overflows.

    ``omega = 1``, ``dt = Omega``, ``f = L sin(0.9 t)`` from rest: ``u / L`` must
    equal the ``L = 1`` run to rounding (the recurrence is linear; ``L`` is not a
    power of two, so every product rounds differently, by an ulp).

    Returns
    -------
    dict : ``rows`` per load, ``passed``, ``criterion``.
    """
    kern = _kern(kern)
    t, u1, v1 = kern.integrate(1.0, Omega, n_steps, lambda s: np.sin(0.9 * s), **params)
    rows = []
    for L in loads:
        t, u, v = kern.integrate(1.0, Omega, n_steps, lambda s, L=L: L * np.sin(0.9 * s), **params)
        rows.append(
            {
                "load": L,
                "finite": bool(np.all(np.isfinite(u)) and np.all(np.isfinite(v))),
                "diff_u": _rel(u / L - u1, u1),
                "diff_v": _rel(v / L - v1, v1),
                "max_u": float(np.max(np.abs(u))),
            }
        )
    # per-step rounding differences (an ulp or two of each term), growing at most linearly
    tol = 8 * n_steps * EPS
    passed = bool(all(r["finite"] and r["diff_u"] <= tol and r["diff_v"] <= tol for r in rows))
    return {"method": _name(kern), "n_steps": n_steps, "rows": rows, "passed": passed,
            "criterion": f"finite; u/L, v/L equal to the L = 1 run within 8 n eps = {tol:.2g}"}
