"""A conditionally stable method on a stiff structure: the steps its stability limit costs.

A stiff model (:func:`postint.numeric.robustness.decades_model`: a chain whose
spring stiffnesses span many decades) is solved by modes; the response that
matters is the soft modes', the stiff ones only add a small quasi-static part.
An unconditionally stable method may take the step that resolves the soft
modes; a conditionally stable one must keep ``omega_max dt`` below its
stability limit ``Omega*`` (the derived record's, eqs. 28-29), however well it
resolves the soft modes. :func:`steps_to_tolerance` finds, per method, the
fewest steps over ``[0, t_f]`` that meet an accuracy target, never fewer than
the limit allows, against the exact modal solution (eq. 34 per mode, from rest,
:func:`postint.numeric.exact.sine_response`; the modes of ``eigh`` are accurate
to a few ulp for this ordering of the chain, :func:`eigen_accuracy`).

Work is counted, not timed: the steps and the distinct load evaluations
(a sample at the step's start and end is shared by consecutive steps).
"""

from __future__ import annotations

import math

import numpy as np

from postint.numeric import exact, mdof, method_facts
from postint.numeric.amplification import kernel_spectral_radius
from postint.numeric.robustness.common import check_count, kernel, name
from postint.numeric.robustness.structures import decades_model
from postint.numeric.workprecision.methods import load_evaluations

#: time steps per block when comparing with the exact solution (bounds the memory)
BLOCK = 100_000
#: where the kernel's spectral radius is swept when the record gives no limit at the parameters
SWEEP = (1e-4, 1e8, 241)


def stability_limit(kern, method: str | None = None, params: dict | None = None) -> float:
    """The largest ``Omega*`` with every ``Omega <= Omega*`` stable, undamped.

    The derived record's (:func:`postint.numeric.method_facts.stability_limit`) where it gives a
    number at ``params``; otherwise (a record that leaves the conditions out) the kernel's spectral
    radius on :data:`SWEEP`: ``inf`` if it stays <= 1 there, else the first crossing, refined by
    bisection to 1e-12 relative.
    """
    kern = kernel(kern)
    method = method or name(kern)
    params = dict(params or {})
    limit = method_facts.stability_limit(method, params)
    if limit is not None:
        return float(limit)
    lo, hi, n = SWEEP
    grid = np.geomspace(lo, hi, n)
    # 1e-12: entries rounded to about an ulp; a radius of exactly 1 comes out within that
    bad = kernel_spectral_radius(kern, grid, **params) > 1 + 1e-12
    if not bad.any():
        return math.inf
    k = int(np.argmax(bad))
    if k == 0:
        return 0.0
    a, b = float(grid[k - 1]), float(grid[k])
    while b - a > 1e-12 * b:
        c = 0.5 * (a + b)
        a, b = (c, b) if kernel_spectral_radius(kern, c, **params) <= 1 + 1e-12 else (a, c)
    return a


def model_error(kern, model: dict, t_f: float, n_steps: int, *, chunk: int = 500_000, **params) -> float:
    """max |u - u_exact| over every step and DOF, relative to max |u_exact|, for ``n_steps`` over ``[0, t_f]``.

    All modes in one ``integrate`` call per chunk; a two-state method runs in chunks whose end
    state starts the next (the same recurrence, eq. 10); a method that carries the acceleration
    restarts its ``a`` from equilibrium at every call, so it runs in one call.
    """
    check_count("n_steps", n_steps, 1)
    kern = kernel(kern)
    modes = mdof.modal_decomposition(model["M"], model["K"])
    w, phi = modes.omega, modes.phi
    Fm = phi.T @ model["F"]
    nu = model["nu"]
    dt = t_f / n_steps
    states = np.shape(kern.amplification(0.1, 1.0, **params))[-1]
    step = chunk if states == 2 else n_steps
    q0 = np.zeros_like(w)
    p0 = np.zeros_like(w)
    worst, peak, done = 0.0, 0.0, 0
    while done < n_steps:
        k = min(step, n_steps - done)
        t0 = done * dt
        _, q, p = kern.integrate(w, dt, k, lambda s, t0=t0: np.sin(nu * (np.asarray(s) + t0))[..., None] * Fm,
                                 u0=q0, v0=p0, **params)
        q = np.asarray(q).reshape(k + 1, -1)
        for b in range(0, k + 1, BLOCK):  # the exact solution and u = phi q in blocks of time
            qb = q[b:b + BLOCK]
            t = t0 + dt * np.arange(b, b + qb.shape[0])
            qe = np.stack([Fm[i] * exact.sine_response(float(w[i]), nu, t)[0] for i in range(w.size)], axis=1)
            ue = qe @ phi.T
            worst = max(worst, float(np.max(np.abs(qb @ phi.T - ue))))
            peak = max(peak, float(np.max(np.abs(ue))))
        q0, p0 = q[-1].copy(), np.asarray(p).reshape(k + 1, -1)[-1].copy()
        del q, p
        done += k
    return worst / peak


def steps_to_tolerance(kern, model: dict, t_f: float, tol: float, *, method: str | None = None,
                       params: dict | None = None, start: int = 20, max_steps: int = 2**20,
                       precision: float = 0.02, chunk: int = 500_000) -> dict:
    """The fewest steps over ``[0, t_f]`` that keep ``model_error <= tol``, within ``precision``.

    Never fewer than the stability limit allows: ``n_stab = ceil(t_f omega_max / Omega*)``
    (``Omega*`` from :func:`stability_limit`). From ``max(start, n_stab)`` the step count doubles
    until the target is met, then bisects between the last failure and the first success; if the
    first count meets it, the limit (or ``start``) binds. The search stops beyond
    ``max(max_steps, n_stab)`` steps (a first-order row at a tight target): ``n_steps`` is then None.

    Returns
    -------
    dict : ``method``, ``params``, ``order`` (the record's), ``limit``, ``n_stab``, ``n_steps``
        (None if ``max_steps`` did not reach ``tol``), ``error`` at ``n_steps``, ``limit_bound``,
        ``load_evaluations``, ``Omega_max``, ``Omega_min`` at ``n_steps``, ``runs`` (every
        ``[n_steps, error]`` tried).
    """
    kern = kernel(kern)
    method = method or name(kern)
    params = dict(params or {})
    modes = mdof.modal_decomposition(model["M"], model["K"])
    limit = stability_limit(kern, method, params)
    # 1 + 1e-9: the step a hair inside the limit (a step at the limit itself is marginal)
    n_stab = 1 if math.isinf(limit) else int(math.ceil(t_f * float(modes.omega.max()) / limit * (1 + 1e-9)))
    runs = []

    def err(n):
        e = model_error(kern, model, t_f, n, chunk=chunk, **params)
        runs.append([n, e])
        return e

    n = max(start, n_stab)
    first = n
    e = err(n)
    fail = None
    while e > tol and 2 * n <= max(max_steps, n_stab):
        fail, n = n, 2 * n
        e = err(n)
    reached = e <= tol
    if reached and fail is not None:
        good, good_e = n, e
        while good - fail > max(1, precision * fail):
            mid = (good + fail) // 2
            em = err(mid)
            if em <= tol:
                good, good_e = mid, em
            else:
                fail = mid
        n, e = good, good_e
    dt = t_f / n
    return {
        "method": method,
        "params": params,
        "order": method_facts.order(method, params),
        "limit": limit,
        "n_stab": n_stab,
        "n_steps": n if reached else None,
        "error": e,
        "limit_bound": bool(reached and n == first and n_stab >= start),
        "load_evaluations": load_evaluations(kern, n, params) if reached else None,
        "Omega_max": float(modes.omega.max() * dt),
        "Omega_min": float(modes.omega.min() * dt),
        "runs": runs,
    }


def stiff_chain(n_dof: int = 10, decades: float = 12.0) -> dict:
    """The stiff case of the robustness scene: :func:`decades_model` (stiff springs at the ground,
    the load at the soft end), with its softest period ``T_soft`` (s) and the frequency range."""
    model = decades_model(n_dof, decades)
    modes = mdof.modal_decomposition(model["M"], model["K"])
    return dict(model, T_soft=float(2 * math.pi / modes.omega.min()), omega_min=float(modes.omega.min()),
                omega_max=float(modes.omega.max()))
