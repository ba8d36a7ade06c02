"""What is read off a sweep's points: observed orders and floors, the time to a target error, the target table.

:func:`fits` (observed order, round-off floor per kernel sweep),
:func:`time_to_target` and :func:`target_table` (the fastest method per
target error and its speed-up over DOP853).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from postint.numeric.convergence import USEFUL, OrderFit, observed_order, roundoff_floor
from postint.numeric.workprecision.methods import KERNEL, METHODS
from postint.numeric.workprecision.sweep import Point

#: errors at which the table names the fastest method (relative max error)
TARGETS = (1e-3, 1e-6, 1e-9)
#: the reference solver of the speed-ups
BASELINE = "DOP853"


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
