"""Methods timed side by side: the goal comparison at one target error, and the cost per step.

Both run their methods in alternation (so that all see the same machine load)
and keep each one's minimum time.
"""

from __future__ import annotations

import math

from postint.numeric.workprecision.measures import error_norms, time_call
from postint.numeric.workprecision.methods import IVP, KERNEL, METHODS, Method, kernel_for, load_evaluations, prepare
from postint.numeric.workprecision.problems import Problem
from postint.numeric.workprecision.results import BASELINE


def _cheapest_steps(problem: Problem, method: Method, target: float, mod, max_steps: int) -> int | None:
    """The least n_steps whose max error is <= target: doubling from ``problem.n_steps(4)``, then
    bisection between the last two; None if ``max_steps`` steps do not reach it."""
    lo, hi = 0, max(1, problem.n_steps(4))
    while True:
        t, u = prepare(problem, method, hi, mod).work()
        if error_norms(u, problem.exact_at(t))["max"] <= target:
            break
        lo, hi = hi, 2 * hi
        if hi > max_steps:
            return None
    while hi - lo > 1:  # err(hi) <= target < err(lo)
        mid = (lo + hi) // 2
        t, u = prepare(problem, method, mid, mod).work()
        if error_norms(u, problem.exact_at(t))["max"] <= target:
            hi = mid
        else:
            lo = mid
    return hi


def goal_comparison(
    problem: Problem,
    target: float,
    *,
    fast: str = "pi3",
    reference: str = BASELINE,
    kernels: dict | None = None,
    rtols_per_decade: int = 8,
    rounds: int = 7,
    budget: float = 0.1,
) -> dict:
    """Two methods side by side at one target error on one problem, measured in one run.

    The kernel method runs at the least n_steps whose relative max error is
    at most ``target`` (bisection on n_steps); the solve_ivp method at the
    rtol, among ``rtols_per_decade`` per decade from 1e-2 to 1e-13, that
    reaches the target with the fewest right-hand-side evaluations. Then both
    are timed in alternation for ``rounds`` rounds (so that both see the same
    machine load) and each keeps its minimum.

    Returns
    -------
    dict with, per method (``fast``, ``reference``): ``setting``, ``err_max``,
    ``nfev``, ``seconds``; and ``ratio = seconds[reference] / seconds[fast]``.
    """
    mf, mr = METHODS[fast], METHODS[reference]
    if mf.kind != KERNEL or mr.kind != IVP:
        raise ValueError("goal_comparison compares a kernel method (fast) with a solve_ivp method (reference)")
    mod = kernel_for(mf, kernels)

    # kernel: double until the target is met, then bisect
    n = _cheapest_steps(problem, mf, target, mod, 2**26)
    if n is None:
        raise RuntimeError(f"{fast} does not reach {target:g} within 2**26 steps")

    # solve_ivp: the cheapest rtol on a fine grid that meets the target
    best = _cheapest_rtol(problem, mr, target, rtols_per_decade)
    if best is None:
        raise RuntimeError(f"{reference} does not reach {target:g} down to rtol 1e-13")
    rtol = best[0]

    runs = {fast: prepare(problem, mf, n, mod), reference: prepare(problem, mr, rtol)}
    results = {}
    for name, run in runs.items():
        t, u = run.work()  # warm-up, and the error of exactly the timed setting
        results[name] = {"err_max": error_norms(u, problem.exact_at(t))["max"]}
    times = {name: math.inf for name in runs}
    for _ in range(rounds):
        for name, run in runs.items():
            timing = time_call(run.work, budget=budget / rounds, min_repeats=1, max_repeats=1)
            times[name] = min(times[name], timing.seconds)
    out = {
        "problem": problem.name,
        "target": target,
        "rounds": rounds,
        fast: {"setting": n, "n_steps": n, "err_max": results[fast]["err_max"],
               "nfev": load_evaluations(mod, n), "seconds": times[fast]},
        reference: {"setting": rtol, "err_max": results[reference]["err_max"],
                    "nfev": runs[reference].counters["nfev"], "seconds": times[reference]},
    }
    out["ratio"] = times[reference] / times[fast]
    return out


def cost_per_step(problem: Problem, names, n_steps: int, *, kernels: dict | None = None, rounds: int = 5) -> dict:
    """Wall time per step (s) of kernel methods on ``problem`` at ``n_steps``, timed in alternation.

    Each method runs once (warm-up), then ``rounds`` rounds time each method
    once in turn (so that all see the same machine load); each keeps its
    minimum. Load evaluations are included (PI3 samples the load at twice as
    many distinct times as the Newmark family, eqs. 14 and 24).

    Returns
    -------
    dict: method name -> seconds per step.
    """
    runs = {}
    for name in names:
        m = METHODS[name]
        if m.kind != KERNEL:
            raise ValueError(f"cost_per_step times kernel methods only, not {name!r}")
        runs[name] = prepare(problem, m, n_steps, kernel_for(m, kernels))
        runs[name].work()
    best = {name: math.inf for name in runs}
    for _ in range(rounds):
        for name, run in runs.items():
            best[name] = min(best[name], time_call(run.work, budget=0.0, min_repeats=1, max_repeats=1).seconds)
    return {name: best[name] / n_steps for name in runs}


def _cheapest_rtol(problem: Problem, method: Method, target: float, rtols_per_decade: int) -> tuple | None:
    """``(rtol, nfev, err)`` of the rtol (``rtols_per_decade`` per decade, 1e-2 ... 1e-13) that reaches
    ``target`` with the fewest right-hand-side evaluations, or None."""
    best = None
    for k in range(2 * rtols_per_decade, 13 * rtols_per_decade + 1):
        rtol = 10.0 ** (-k / rtols_per_decade)
        run = prepare(problem, method, rtol)
        t, u = run.work()
        e = error_norms(u, problem.exact_at(t))["max"]
        if e <= target and (best is None or run.counters["nfev"] < best[1]):
            best = (rtol, run.counters["nfev"], e)
        if best is not None and run.counters["nfev"] > 2 * best[1]:
            break
    return best


def fastest_against(
    problem: Problem,
    target: float,
    candidates: dict,
    *,
    references: tuple = ("DOP853", "Radau"),
    rtols_per_decade: int = 4,
    rounds: int = 5,
    max_steps: int = 2**24,
) -> dict:
    """The fastest fixed-step kernel method of ``candidates`` at ``target`` against ``references``, side by side.

    ``candidates``: ``{name: Method}`` (kernel methods, e.g. every registered
    module at its defaults). Each runs at its least n_steps reaching the
    target (doubling, then bisection; a method that does not reach it within
    ``max_steps`` steps is listed as such); each solve_ivp reference at its
    cheapest rtol. Then every method that reached the target is timed in
    alternation for ``rounds`` rounds (all see the same machine load), each
    keeping its minimum.

    Returns
    -------
    dict: ``target``, ``problem``, ``methods`` (name -> ``{"kind", "setting", "err_max", "seconds"}``
    or ``{"kind", "reached": False}``), ``fastest`` (the fixed-step method's name) and
    ``ratios`` (reference -> seconds[reference] / seconds[fastest]).
    """
    runs, info = {}, {}
    for name, m in candidates.items():
        mod = kernel_for(m)
        n = _cheapest_steps(problem, m, target, mod, max_steps)
        if n is None:
            info[name] = {"kind": KERNEL, "reached": False, "max_steps": max_steps}
            continue
        runs[name] = prepare(problem, m, n, mod)
        info[name] = {"kind": KERNEL, "setting": n}
    for ref in references:
        best = _cheapest_rtol(problem, METHODS[ref], target, rtols_per_decade)
        if best is None:
            info[ref] = {"kind": IVP, "reached": False}
            continue
        runs[ref] = prepare(problem, METHODS[ref], best[0])
        info[ref] = {"kind": IVP, "setting": best[0], "nfev": best[1]}
    for name, run in runs.items():
        t, u = run.work()  # warm-up, and the error of exactly the timed setting
        info[name]["err_max"] = error_norms(u, problem.exact_at(t))["max"]
    times = {name: math.inf for name in runs}
    for _ in range(rounds):
        for name, run in runs.items():
            times[name] = min(times[name], time_call(run.work, budget=0.0, min_repeats=1, max_repeats=1).seconds)
    for name, s in times.items():
        info[name]["seconds"] = s
    fixed = [n for n in candidates if n in times]
    fastest = min(fixed, key=times.__getitem__) if fixed else None
    ratios = {ref: times[ref] / times[fastest] for ref in references if ref in times and fastest}
    return {"problem": problem.name, "target": target, "rounds": rounds, "methods": info, "fastest": fastest,
            "ratios": ratios}
