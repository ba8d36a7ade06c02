"""The section-5 problem the scenes of :mod:`postint.report.scenes.section5` share: f = sin(nu t),
nu = 1 rad/s, u0 = v0 = 0, dt = T/20, t_f = 20 T, omega = nu/eps; one run's errors against eq. (34)
and what a scene keeps of it."""

from __future__ import annotations

import numpy as np

BOTH = ("trapezoidal", "pi3")
#: the negative control of the error-ratio claims: a second Newmark member, of the trapezoidal rule's order
CONTROL = "linear_acceleration"
#: the paper's "at least two orders of magnitude"
TWO_ORDERS = 100.0
SECTION5 = {"nu": 1.0, "steps_per_period": 20, "periods": 20}
PANEL = "abcdefgh"


def simulate(ctx, method: str, eps: float, steps_per_period: int | None = None, params: dict | None = None) -> dict:
    """One section-5 run: the errors (exact - numerical) and their per-period envelopes.

    ``params``: the kernel's parameters (its defaults if None).

    Returns a dict of arrays: ``t`` (s, shape (n+1,)), ``eu``, ``ev`` (m, m/s),
    ``ue``, ``ve`` (the exact solution), ``env_u``, ``env_v`` (max |error| over
    each period, shape (periods,)), ``t_env`` (end of each period, s), and the
    scalars ``omega``, ``T``, ``dt``.
    """
    p = ctx.params
    nu = p["nu"]
    spp = steps_per_period or p["steps_per_period"]
    periods = p["periods"]
    omega = nu / eps
    T = 2 * np.pi / omega
    dt = T / spp
    n = spp * periods
    from postint.numeric.exact import sine_response

    t, u, v = ctx.kernel(method).integrate(omega, dt, n, lambda s: np.sin(nu * s), **(params or {}))
    t, u, v = np.asarray(t), np.asarray(u), np.asarray(v)
    ue, ve = sine_response(omega, nu, t)
    eu, ev = ue - u, ve - v
    env_u = np.abs(eu[1:]).reshape(periods, spp).max(axis=1)
    env_v = np.abs(ev[1:]).reshape(periods, spp).max(axis=1)
    return {
        "t": t, "eu": eu, "ev": ev, "ue": ue, "ve": ve, "env_u": env_u, "env_v": env_v,
        "t_env": T * np.arange(1, periods + 1), "omega": omega, "T": T, "dt": dt,
    }


def accumulation_rate(run: dict, key: str = "env_u") -> float:
    """Least-squares slope of the per-period error envelope against time (m/s or m/s**2)."""
    return float(np.polyfit(run["t_env"], run[key], 1)[0])


def summary(run: dict) -> dict:
    """The numbers a scene keeps of one run (no history)."""
    return {
        "max_abs_error_u": float(np.max(np.abs(run["eu"]))),
        "max_abs_error_v": float(np.max(np.abs(run["ev"]))),
        "max_abs_exact_u": float(np.max(np.abs(run["ue"]))),
        "rate_u": accumulation_rate(run, "env_u"),
        "growth_u": float(run["env_u"][-1] / run["env_u"][0]),
        "omega": run["omega"],
        "T": run["T"],
        "dt": run["dt"],
    }


def _runs(ctx, methods, eps_list):
    out, n, i = {}, len(methods) * len(eps_list), 0
    for m in methods:
        for e in eps_list:
            ctx.progress(i, n, f"{m} eps={e}")
            out[(m, e)] = simulate(ctx, m, e)
            i += 1
    ctx.progress(n, n, "done")
    return out


def _fmt(x: float) -> str:
    return f"{x:.3g}"
