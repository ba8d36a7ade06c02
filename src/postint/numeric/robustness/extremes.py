"""Extreme arguments: time units, step sizes and loads over hundreds of decades."""

from __future__ import annotations

import math

import numpy as np

from postint.numeric import exact, method_facts
from postint.numeric.robustness.common import DRIFT_TOL, EPS, finite, kernel, name, rel, zero_force
from postint.numeric.robustness.long_runs import invariant_form, quadratic, used_matrix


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
    kern = kernel(kern)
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
                "finite": finite(u, v),
                "diff_u": rel(un - base[0], base[0]),
                "diff_v": rel(vn - base[1], base[1]),
                "error_u": rel(u - ue, ue),
                "error_v": rel(v - ve, ve),
            }
        )
    rows.sort(key=lambda r: r["dt"])
    # the same dimensionless problem up to rounding of Omega = omega*dt and of the
    # load (a few ulp each), amplified at most linearly over the steps
    tol = 8 * n_steps * EPS
    passed = bool(all(r["finite"] and r["diff_u"] <= tol and r["diff_v"] <= tol for r in rows))
    return {"method": name(kern), "Omega": Omega, "n_steps": n_steps, "rows": rows, "passed": passed,
            "criterion": f"finite; u and v*dt equal to the dt = 1 run within 8 n eps = {tol:.2g}"}


def scale_step(kern, *, ratios=tuple(10.0**k for k in (-8, -4, -2, 0, 2, 4, 8, 16, 50, 100, 150)),
               n_steps: int = 1000, **params) -> dict:
    """``dt`` from tiny to huge relative to the period ``T`` (``omega = 1``, ``dt = ratio T``).

    Free vibration from ``(1, 0.5)`` plus ``f = sin(0.7 t)``; measured: finite,
    the free run's largest drift of the method's conserved form ``y^T Q y``
    (:func:`postint.numeric.robustness.long_runs.invariant_form` of the matrix the
    kernel applies; ``u**2 + v**2`` for pi3 and the trapezoidal rule), the forced
    run's error against the exact solution (meaningful where ``dt`` resolves the period).

    Returns
    -------
    dict : ``rows`` per ratio, ``passed``, ``criterion``.
    """
    kern = kernel(kern)
    method = name(kern)
    rows = []
    conserving = method_facts.conserves_energy(method, params)
    for r in ratios:
        dt = r * 2 * math.pi
        row = {"ratio": r, "Omega": dt}
        try:
            t, u, v = kern.integrate(1.0, dt, n_steps, zero_force, u0=1.0, v0=0.5, **params)
            Q = invariant_form(used_matrix(kern, 1.0, dt, **params))
            # an unstable method's growth past 1e154 overflows: inf is the truth
            with np.errstate(over="ignore", invalid="ignore"):
                e = quadratic(Q, u, v)
            e0 = quadratic(Q, 1.0, 0.5)
            row["finite_free"] = finite(u, v)
            row["drift"] = float(np.max(np.abs(e - e0)) / abs(e0))
            t, u, v = kern.integrate(1.0, dt, n_steps, lambda s: np.sin(0.7 * s), **params)
            row["finite_forced"] = finite(u, v)
            ue, _ = exact.sine_response(1.0, 0.7, t)
            row["error_forced"] = rel(u - ue, ue)
            row["outcome"] = "finite" if row["finite_free"] and row["finite_forced"] else "non-finite"
        except Exception as exc:  # noqa: BLE001 - recorded, judged below
            row.update(outcome=f"raised {type(exc).__name__}: {exc}", finite_free=False, finite_forced=False,
                       drift=None, error_forced=None)
        rows.append(row)
    # energy-conserving methods: every dt finite, the conserved form kept to rounding at
    # the long runs' rate (DRIFT_TOL per 1e6 steps)
    tol = DRIFT_TOL / 1e6 * n_steps
    if conserving:
        passed = all(r["outcome"] == "finite" and r["drift"] <= tol for r in rows)
        crit = f"finite for every dt; drift of the conserved form <= 1e-15 per step = {tol:.2g}"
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
    kern = kernel(kern)
    t, u1, v1 = kern.integrate(1.0, Omega, n_steps, lambda s: np.sin(0.9 * s), **params)
    rows = []
    for L in loads:
        t, u, v = kern.integrate(1.0, Omega, n_steps, lambda s, L=L: L * np.sin(0.9 * s), **params)
        rows.append(
            {
                "load": L,
                "finite": finite(u, v),
                "diff_u": rel(u / L - u1, u1),
                "diff_v": rel(v / L - v1, v1),
                "max_u": float(np.max(np.abs(u))),
            }
        )
    # per-step rounding differences (an ulp or two of each term), growing at most linearly
    tol = 8 * n_steps * EPS
    passed = bool(all(r["finite"] and r["diff_u"] <= tol and r["diff_v"] <= tol for r in rows))
    return {"method": name(kern), "n_steps": n_steps, "rows": rows, "passed": passed,
            "criterion": f"finite; u/L, v/L equal to the L = 1 run within 8 n eps = {tol:.2g}"}
