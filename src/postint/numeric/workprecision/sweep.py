"""Sweeps of dt (kernels) and tolerance (solve_ivp), and what is read off them.

:func:`run_sweep` measures every (method, setting) of a problem: the three
error norms and the wall time (minimum over repeats after a warm-up, see
:func:`postint.numeric.workprecision.measures.time_call`). From the measured points:
:func:`fits` (observed order, round-off floor), :func:`time_to_target`,
:func:`target_table` (the fastest method per target error and its speed-up
over DOP853), and :func:`goal_comparison` (two methods side by side at one
target error, each at the cheapest setting that reaches it).
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field
from typing import Callable

import numpy as np

from .measures import USEFUL, OrderFit, error_norms, observed_order, roundoff_floor, time_call
from .methods import IVP, KERNEL, METHODS, Method, prepare
from .problems import Problem

#: errors at which the table names the fastest method (relative max error)
TARGETS = (1e-3, 1e-6, 1e-9)
#: the reference solver of the speed-ups
BASELINE = "DOP853"


@dataclass(frozen=True)
class SweepSpec:
    """What a sweep runs.

    Attributes
    ----------
    steps_per_period : kernel settings, ``dt = T / m`` for each ``m`` (the
        problem's reference period ``T``); ascending.
    rtols : solve_ivp settings, descending.
    rtol_min : per solve_ivp method, the tightest rtol it runs (Radau's cost
        grows steeply: its points below this cost seconds each).
    max_steps : kernel runs with ``n_steps * n_dof`` above this are skipped
        (memory: the output and the load samples grow with it).
    budget : seconds of timing repeats per point (beyond the first run).
    min_repeats, max_repeats : bounds on the timed batches per point beyond
        its first run (which is timed too, after the method's warm-up; with
        ``min_repeats = 0`` a point longer than ``budget`` is timed by its
        first run alone).
    stop_after_floor : stop refining a kernel method once this many points
        past its least error have not lowered it (the round-off floor is
        reached; finer dt only costs time). 0: never stop early.
    """

    steps_per_period: tuple[float, ...]
    rtols: tuple[float, ...]
    rtol_min: dict = field(default_factory=dict)
    max_steps: int = 2**22
    budget: float = 0.05
    min_repeats: int = 1
    max_repeats: int = 5
    stop_after_floor: int = 3

    def as_params(self) -> dict:
        """JSON-able form (a scene's params)."""
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(self).items()}


@dataclass(frozen=True)
class Point:
    """One measured run.

    ``setting`` is ``n_steps`` (kernels) or ``rtol`` (solve_ivp); ``dt`` (s) is
    ``t_f / n_steps`` for kernels and NaN for solve_ivp; ``seconds`` the wall
    time per run (s), the least of the first run and ``repeats`` batches
    of ``number`` runs, ``seconds_max`` the slowest of the batches (the first
    run alone when none ran; the spread is the timing noise); ``err_*`` the norms of
    :func:`postint.numeric.workprecision.measures.error_norms`; ``nfev`` the load
    (right-hand side) evaluations -- for kernels the distinct sample times,
    ``n_steps * (len(SAMPLES) - 1) + 1``; ``note`` says why a run has no
    error (e.g. it diverged).
    """

    problem: str
    method: str
    setting: float
    dt: float
    n_steps: int
    seconds: float
    repeats: int
    number: int
    err_max: float
    err_final: float
    err_rms: float
    nfev: int
    njev: int
    nlu: int
    note: str = ""
    seconds_max: float = math.nan

    @property
    def ok(self) -> bool:
        return math.isfinite(self.err_max)


_COLUMNS = tuple(Point.__dataclass_fields__)


def _samples(kernel_module) -> int:
    return len(getattr(kernel_module, "SAMPLES", (0.0, 1.0)))


def measure(problem: Problem, method: Method, setting, *, kernels: dict | None = None,
            budget: float = 0.05, min_repeats: int = 1, max_repeats: int = 5) -> Point:
    """Run and time one (method, setting) on ``problem`` (the caller has warmed the method up).

    Parameters
    ----------
    problem, method : what to run.
    setting : int n_steps (kernel) or float rtol (solve_ivp).
    kernels : kernel module name -> module (e.g. from a scene's context);
        imported when missing.
    budget, min_repeats, max_repeats : see :func:`postint.numeric.workprecision.measures.time_call`.

    Returns
    -------
    Point
    """
    import importlib

    mod = None
    if method.kind == KERNEL:
        mod = (kernels or {}).get(method.module) or importlib.import_module(f"postint_kernels.{method.module}")
    run = prepare(problem, method, setting, mod)
    note = ""
    t0 = time.perf_counter()
    try:
        with np.errstate(over="ignore", invalid="ignore"):
            t, u = run.work()
        first = time.perf_counter() - t0
        with np.errstate(over="ignore", invalid="ignore"):
            err = error_norms(u, problem.exact_at(t))
    except (ValueError, FloatingPointError, OverflowError, RuntimeError) as exc:
        # an unstable step (linear acceleration, Fox-Goodwin beyond their limits)
        # or a solver failure: no error, no time
        first = time.perf_counter() - t0
        err = {"max": math.inf, "final": math.inf, "rms": math.inf}
        note = f"{type(exc).__name__}: {exc}".splitlines()[0][:200]
    if math.isfinite(err["max"]):
        timing = time_call(run.work, budget=budget, min_repeats=min_repeats, max_repeats=max_repeats,
                           first=first)
        seconds, repeats, number = timing.seconds, timing.repeats, timing.number
        # the spread is that of the repeats (the first run, at a new size, also pays for
        # allocating it); the minimum includes the first run
        seconds, seconds_max = min(seconds, first), max(timing.seconds_max, min(seconds, first))
    else:
        seconds, seconds_max, repeats, number = math.nan, math.nan, 0, 0
        note = note or "diverged (non-finite displacement)"
    if method.kind == KERNEL:
        n = int(setting)
        dt = problem.t_f / n
        nfev = n * (_samples(mod) - 1) + 1
        njev = nlu = 0
    else:
        n, dt = 0, math.nan
        nfev = run.counters.get("nfev", 0)
        njev = run.counters.get("njev", 0)
        nlu = run.counters.get("nlu", 0)
    return Point(problem.name, method.name, float(setting), dt, n, seconds, repeats, number,
                 err["max"], err["final"], err["rms"], int(nfev), int(njev), int(nlu), note, seconds_max)


def settings(problem: Problem, method: Method, spec: SweepSpec) -> list:
    """The settings a sweep runs for ``method`` on ``problem``: n_steps ascending or rtol descending."""
    if method.kind == KERNEL:
        out = []
        for m in spec.steps_per_period:
            n = problem.n_steps(m)
            if n * problem.n_dof <= spec.max_steps and n not in out:
                out.append(n)
        return out
    lo = spec.rtol_min.get(method.name, 0.0)
    return [float(r) for r in spec.rtols if r >= lo]


def run_sweep(
    problem: Problem,
    methods,
    spec: SweepSpec,
    *,
    kernels: dict | None = None,
    progress: Callable[[int, int, str], None] | None = None,
) -> list[Point]:
    """Measure every method of ``methods`` on ``problem`` over its settings.

    Each method is warmed up first (its first setting run once, untimed:
    imports, caches, compiled code paths). Kernel sweeps stop early past the
    round-off floor (``spec.stop_after_floor``).

    Parameters
    ----------
    problem : Problem
    methods : iterable of Method
    spec : SweepSpec
    kernels : kernel module name -> module, optional
    progress : ``progress(i, n, msg)``, optional

    Returns
    -------
    list of Point, by method then setting.
    """
    methods = list(methods)
    plan = [(m, settings(problem, m, spec)) for m in methods]
    total = sum(len(s) for _, s in plan)
    done = 0
    points: list[Point] = []
    for method, values in plan:
        if not values:
            continue
        measure(problem, method, values[0], kernels=kernels, budget=0.0, min_repeats=0, max_repeats=0)  # warm-up
        errs: list[float] = []
        for v in values:
            p = measure(problem, method, v, kernels=kernels, budget=spec.budget,
                        min_repeats=spec.min_repeats, max_repeats=spec.max_repeats)
            points.append(p)
            done += 1
            if progress is not None:
                progress(done, total, f"{problem.name} {method.name} {p.setting:g}: err {p.err_max:.2e}")
            errs.append(p.err_max)
            if method.kind == KERNEL and spec.stop_after_floor and _past_floor(errs, spec.stop_after_floor):
                done += len(values) - len(errs)
                break
    if progress is not None:
        progress(total, total, f"{problem.name} done")
    return points


def _past_floor(errs: list[float], k: int) -> bool:
    """The last ``k`` finite errors are all above the least one before them (refining stopped helping)."""
    e = [x for x in errs if math.isfinite(x) and x < USEFUL]
    if len(e) <= k:
        return False
    best = min(e[:-k])
    return all(x > best for x in e[-k:]) and min(e) == best


@dataclass(frozen=True)
class MethodFit:
    """Observed order (fit on the asymptotic range of ``err_max`` against dt) and round-off floor of one kernel sweep."""

    problem: str
    method: str
    fit: OrderFit
    floor_reached: bool
    floor_n_steps: int
    floor_error: float


def fits(points: list[Point]) -> list[MethodFit]:
    """Order fit and floor for every (problem, kernel method) among ``points``, in their order."""
    out = []
    for (prob, meth), pts in _groups(points).items():
        if METHODS[meth].kind != KERNEL:
            continue
        ok = [p for p in pts if p.ok and p.err_max < USEFUL]
        if not ok:  # every run diverged: no order, no floor
            continue
        fit = observed_order([p.dt for p in pts], [p.err_max for p in pts])
        fl = roundoff_floor([p.n_steps for p in ok], [p.err_max for p in ok])
        out.append(MethodFit(prob, meth, fit, fl.reached, fl.n_steps, fl.error))
    return out


def _groups(points: list[Point]) -> dict:
    g: dict = {}
    for p in points:
        g.setdefault((p.problem, p.method), []).append(p)
    return g


def time_to_target(points: list[Point], target: float, measure: str = "err_max") -> Point | None:
    """The cheapest measured run among ``points`` whose error is at most ``target``.

    No interpolation: the time is that of a run that reached the target (the
    sweep's spacing bounds how far past the target it went).
    """
    good = [p for p in points if p.ok and getattr(p, measure) <= target and math.isfinite(p.seconds)]
    return min(good, key=lambda p: (p.seconds, p.method)) if good else None


def target_table(points: list[Point], targets=TARGETS, baseline: str = BASELINE) -> list[dict]:
    """For each problem and target error: the fastest method, its time, and the speed-up over ``baseline``.

    Returns
    -------
    list of dict with keys ``problem``, ``target``, ``method``, ``seconds``,
    ``setting``, ``baseline_seconds``, ``speedup`` (``baseline_seconds /
    seconds``; NaN when the baseline did not reach the target), and
    ``per_method``: method -> its time to the target (NaN if not reached).
    """
    rows = []
    problems = list(dict.fromkeys(p.problem for p in points))
    methods = list(dict.fromkeys(p.method for p in points))
    for prob in problems:
        pts = [p for p in points if p.problem == prob]
        for target in targets:
            best = time_to_target(pts, target)
            per = {}
            for m in methods:
                hit = time_to_target([p for p in pts if p.method == m], target)
                per[m] = hit.seconds if hit else math.nan
            base = per.get(baseline, math.nan)
            rows.append({
                "problem": prob,
                "target": target,
                "method": best.method if best else "",
                "seconds": best.seconds if best else math.nan,
                "setting": best.setting if best else math.nan,
                "baseline_seconds": base,
                "speedup": base / best.seconds if best and math.isfinite(base) else math.nan,
                "per_method": per,
            })
    return rows


def _cheapest_steps(problem: Problem, method: Method, target: float, mod, lo: int, hi: int) -> int:
    """The least n_steps in (lo, hi] whose max error is <= target, by bisection (err(hi) <= target < err(lo))."""
    while hi - lo > 1:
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
    import importlib

    mf, mr = METHODS[fast], METHODS[reference]
    if mf.kind != KERNEL or mr.kind != IVP:
        raise ValueError("goal_comparison compares a kernel method (fast) with a solve_ivp method (reference)")
    mod = (kernels or {}).get(mf.module) or importlib.import_module(f"postint_kernels.{mf.module}")

    # kernel: double until the target is met, then bisect
    lo, hi = 0, max(1, problem.n_steps(4))
    while True:
        t, u = prepare(problem, mf, hi, mod).work()
        if error_norms(u, problem.exact_at(t))["max"] <= target:
            break
        lo, hi = hi, 2 * hi
        if hi > 2**26:
            raise RuntimeError(f"{fast} does not reach {target:g} within 2**26 steps")
    n = _cheapest_steps(problem, mf, target, mod, lo, hi)

    # solve_ivp: the cheapest rtol on a fine grid that meets the target
    best = None
    for k in range(2 * rtols_per_decade, 13 * rtols_per_decade + 1):
        rtol = 10.0 ** (-k / rtols_per_decade)
        run = prepare(problem, mr, rtol)
        t, u = run.work()
        e = error_norms(u, problem.exact_at(t))["max"]
        if e <= target and (best is None or run.counters["nfev"] < best[1]):
            best = (rtol, run.counters["nfev"], e)
        if best is not None and run.counters["nfev"] > 2 * best[1]:
            break  # tighter tolerances only cost more from here on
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
               "nfev": n * (_samples(mod) - 1) + 1, "seconds": times[fast]},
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
    import importlib

    runs = {}
    for name in names:
        m = METHODS[name]
        if m.kind != KERNEL:
            raise ValueError(f"cost_per_step times kernel methods only, not {name!r}")
        mod = (kernels or {}).get(m.module) or importlib.import_module(f"postint_kernels.{m.module}")
        runs[name] = prepare(problem, m, n_steps, mod)
        runs[name].work()
    best = {name: math.inf for name in runs}
    for _ in range(rounds):
        for name, run in runs.items():
            best[name] = min(best[name], time_call(run.work, budget=0.0, min_repeats=1, max_repeats=1).seconds)
    return {name: best[name] / n_steps for name in runs}


def csv_text(points: list[Point]) -> str:
    """The points as CSV (one header line, LF endings; floats in ``%.6g``, settings in ``repr``)."""
    lines = [",".join(_COLUMNS)]
    for p in points:
        row = []
        for c in _COLUMNS:
            v = getattr(p, c)
            if isinstance(v, float):
                row.append(repr(v) if c == "setting" else f"{v:.6g}")
            elif isinstance(v, str):
                row.append('"' + v.replace('"', "'") + '"' if ("," in v or '"' in v) else v)
            else:
                row.append(str(v))
        lines.append(",".join(row))
    return "\n".join(lines) + "\n"
