"""What a work-precision run measures: error norms, wall time, observed order, round-off floor.

Each function here is independent of the methods and problems: it takes arrays
(errors, step counts) or a callable (for timing) and returns numbers.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np


def error_norms(u: np.ndarray, u_exact: np.ndarray) -> dict[str, float]:
    """The three error measures of a displacement history.

    Parameters
    ----------
    u, u_exact : ndarray, shape (n_t,) or (n_t, n_dof)
        Numerical and exact displacements at the same times (the last row at
        ``t_f``); same units.

    Returns
    -------
    dict
        ``max``: ``max |u - u_exact| / max |u_exact|`` over all times and dofs;
        ``final``: ``max_dof |u(t_f) - u_exact(t_f)| / max |u_exact|`` (scaled
        by the same maximum, since ``u_exact(t_f)`` itself may be near zero);
        ``rms``: ``sqrt(mean (u - u_exact)^2) / sqrt(mean u_exact^2)``.
        All dimensionless; ``inf`` when ``u`` is not finite (a diverged run).
    """
    u = np.asarray(u, dtype=float)
    u_exact = np.asarray(u_exact, dtype=float)
    if u.shape != u_exact.shape:
        raise ValueError(f"u has shape {u.shape}, u_exact {u_exact.shape}")
    if not np.all(np.isfinite(u)):
        return {"max": math.inf, "final": math.inf, "rms": math.inf}
    e = u - u_exact
    scale = float(np.max(np.abs(u_exact)))
    rms_exact = float(np.sqrt(np.mean(u_exact**2)))
    if not (scale > 0.0 and rms_exact > 0.0):
        raise ValueError("u_exact is identically zero: relative errors are undefined")
    return {
        "max": float(np.max(np.abs(e))) / scale,
        "final": float(np.max(np.abs(e[-1]))) / scale,
        "rms": float(np.sqrt(np.mean(e**2))) / rms_exact,
    }


@dataclass(frozen=True)
class Timing:
    """Wall time of one call: ``seconds`` is the minimum over ``repeats`` batches of ``number``
    calls, ``seconds_max`` the slowest of them (their spread is the timing noise)."""

    seconds: float
    repeats: int
    number: int
    seconds_max: float = math.nan


def time_call(
    fn: Callable[[], object],
    *,
    budget: float = 0.05,
    min_repeats: int = 1,
    max_repeats: int = 5,
    batch_time: float = 2e-3,
    first: float | None = None,
) -> Timing:
    """Wall time of ``fn()`` as the minimum over repeats (``time.perf_counter``).

    The caller warms up (runs ``fn`` once) first; ``first`` may pass that run's
    duration so that it need not run again to size the batches. Calls shorter
    than ``batch_time`` run ``number`` times in a batch (the batch time divided
    by ``number`` is one sample, as ``timeit`` does) so that the clock's
    resolution and the call overhead of the timer do not dominate.

    Parameters
    ----------
    fn : callable with no arguments
        The whole work timed (e.g. the kernel call including its force
        evaluations, or ``solve_ivp`` with its right-hand side).
    budget : float
        Seconds to spend on the repeats, roughly; at least ``min_repeats``
        batches run whatever it costs.
    min_repeats, max_repeats : int
        Bounds on the number of batches.
    batch_time : float
        Seconds one batch should last at least.
    first : float, optional
        A previous duration of one call (s); measured once if not given.

    Returns
    -------
    Timing
        ``seconds`` per call (s), the least batch; ``seconds_max`` the slowest batch
        (``first`` when no batch ran).
    """
    if first is None:
        t0 = time.perf_counter()
        fn()
        first = time.perf_counter() - t0
    first = max(first, 1e-9)
    number = max(1, math.ceil(batch_time / first))
    per_batch = first * number
    repeats = int(min(max_repeats, max(min_repeats, math.floor(budget / per_batch))))
    best = first if repeats == 0 else math.inf
    worst = first if repeats == 0 else 0.0
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        sample = (time.perf_counter() - t0) / number
        best, worst = min(best, sample), max(worst, sample)
    return Timing(seconds=best, repeats=repeats, number=number, seconds_max=worst)


#: a relative error at or above this carries no accuracy (a diverged or unstable run)
USEFUL = 1.0


@dataclass(frozen=True)
class Floor:
    """The round-off floor of a dt sweep: where refining dt stops reducing the error.

    ``reached`` is False when the error still fell at the finest dt of the
    sweep; ``n_steps`` and ``error`` are then those of the finest point (the
    floor lies at or beyond it).
    """

    reached: bool
    n_steps: int
    error: float


def _floor_index(e: np.ndarray, gain: float) -> int | None:
    """Index of the floor in errors ordered coarse to fine (all finite, > 0), None if not reached."""
    i_best = int(np.argmin(e))
    if i_best == len(e) - 1:
        return None
    # The floor starts at the coarsest dt of the contiguous run, ending at the
    # least error, whose errors are already within `gain` of that least error.
    i = i_best
    while i > 0 and e[i - 1] <= gain * e[i_best]:
        i -= 1
    return i


def roundoff_floor(n_steps, err, *, gain: float = 2.0) -> Floor:
    """Locate the round-off floor of a dt sweep.

    Refining dt stops reducing the error at the sweep's least error if some
    finer dt follows it (none lowers the error further, by definition of the
    least). The floor is reported at the coarsest dt of the contiguous run of
    points, ending at the least error, whose errors are within a factor
    ``gain`` of it: from there on, refining buys nothing.

    Parameters
    ----------
    n_steps : array-like of int, shape (k,)
        Steps of each run over the same interval (more steps = finer dt), any
        order.
    err : array-like of float, shape (k,)
        The relative error of each run; ``inf``/NaN (diverged) and values
        >= 1 (no accuracy left, e.g. an unstable step) are ignored.
    gain : float
        Factor by which the error must fall to count as progress: round-off
        makes the error wander by factors of order one at the floor.

    Returns
    -------
    Floor
    """
    n = np.asarray(n_steps, dtype=float)
    e = np.asarray(err, dtype=float)
    order = np.argsort(n, kind="stable")
    n, e = n[order], e[order]
    ok = np.isfinite(e) & (e > 0) & (e < USEFUL)
    if not np.any(ok):
        raise ValueError("err has no finite positive value below 1 (every run diverged)")
    n, e = n[ok], e[ok]
    i = _floor_index(e, gain)
    if i is None:
        return Floor(False, int(n[-1]), float(e[-1]))
    return Floor(True, int(n[i]), float(e[i]))


@dataclass(frozen=True)
class OrderFit:
    """Least-squares fit ``log err = log C + p log dt`` on the asymptotic range.

    ``dt_min``, ``dt_max`` bound the points used (``n_points`` of them);
    ``order`` is NaN when fewer than ``min_points`` points qualify.
    """

    order: float
    log10_c: float
    dt_min: float
    dt_max: float
    n_points: int

    def predict(self, dt):
        """The fitted error at ``dt`` (array-like)."""
        return 10.0 ** (self.log10_c + self.order * np.log10(np.asarray(dt, dtype=float)))


def observed_order(
    dt,
    err,
    *,
    err_max: float = 1e-2,
    floor_margin: float = 1e2,
    min_points: int = 3,
    slope_tol: float = 0.1,
    gain: float = 2.0,
) -> OrderFit:
    """The observed convergence order of a dt sweep, fitted on its asymptotic range.

    Admissible points have an error below ``err_max`` (coarser points are not
    asymptotic: relative errors of order one saturate), and, if the sweep
    reached its round-off floor (:func:`roundoff_floor`), are coarser than the
    floor with an error above ``floor_margin`` times it. Among the windows of
    consecutive admissible points, the asymptotic range is the longest one
    (the finest of equally long ones) in which every local slope (between
    neighbours) is within ``slope_tol`` of the window's least-squares slope:
    coarser points where the next error term still shows, and finer ones
    where round-off starts to flatten the curve before the floor, bend the
    local slopes away and fall outside it.

    Parameters
    ----------
    dt : array-like, shape (k,)
        Step sizes (s).
    err : array-like, shape (k,)
        Errors (dimensionless); ``inf``/NaN (diverged) and values >= 1 (no
        accuracy left) are ignored.
    err_max, floor_margin, min_points, slope_tol, gain
        The range's bounds, as above (``gain`` as in :func:`roundoff_floor`).

    Returns
    -------
    OrderFit
        ``order`` NaN when no window of ``min_points`` admissible points qualifies.
    """
    h = np.asarray(dt, dtype=float)
    e = np.asarray(err, dtype=float)
    order = np.argsort(-h, kind="stable")  # coarse to fine
    h, e = h[order], e[order]
    useful = np.isfinite(e) & (e > 0) & (e < USEFUL)
    keep = useful & (e < err_max)
    good = np.nonzero(useful)[0]
    i_floor = _floor_index(e[good], gain) if len(good) else None
    if i_floor is not None:
        k = good[i_floor]
        keep &= (np.arange(len(e)) < k) & (e > floor_margin * e[k])
    idx = np.nonzero(keep)[0]
    # the longest contiguous run of admissible points (a diverged point breaks a run)
    if len(idx):
        runs = np.split(idx, np.nonzero(np.diff(idx) != 1)[0] + 1)
        idx = max(reversed(runs), key=len)  # the finest of equally long runs
    if len(idx) < min_points:
        return OrderFit(math.nan, math.nan, math.nan, math.nan, int(len(idx)))
    x, y = np.log10(h[idx]), np.log10(e[idx])
    local = np.diff(y) / np.diff(x)
    best = None  # (length, start, p, c)
    for i in range(len(x)):
        for j in range(i + min_points, len(x) + 1):
            p, c = np.polyfit(x[i:j], y[i:j], 1)
            if np.all(np.abs(local[i:j - 1] - p) <= slope_tol):
                if best is None or (j - i, i) >= (best[0], best[1]):
                    best = (j - i, i, p, c)
    if best is None:
        return OrderFit(math.nan, math.nan, math.nan, math.nan, 0)
    n, i, p, c = best
    x = x[i:i + n]
    return OrderFit(float(p), float(c), float(10 ** x.min()), float(10 ** x.max()), int(len(x)))
