"""Convergence measures of a dt sweep: local and fitted orders, the round-off floor.

Pure arithmetic on (dt, error) pairs, no clock: every observed order on the
run side (convergence scenes, robustness cases, work precision, tests) is
computed here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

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


def local_orders(dt, err) -> np.ndarray:
    """Observed orders between successive runs: ``p_i = log(err_i / err_{i+1}) / log(dt_i / dt_{i+1})``.

    Parameters
    ----------
    dt : array-like, shape (k,)
        Step sizes (or any quantity the error scales with as ``err ~ C dt**p``), any order.
    err : array-like, shape (k,)
        Errors (> 0; a zero error gives an infinite order).

    Returns
    -------
    ndarray, shape (k - 1,)
    """
    h = np.asarray(dt, dtype=float)
    e = np.asarray(err, dtype=float)
    if h.shape != e.shape or h.ndim != 1:
        raise ValueError(f"dt and err must be 1-D of the same length, got {h.shape} and {e.shape}")
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.log(e[:-1] / e[1:]) / np.log(h[:-1] / h[1:])


def coarser_window(steps_per_period) -> tuple | None:
    """The window of runs one step coarser, the ratio 2 between runs kept: every count halved when
    all are even and the coarsest above 4, else the coarsest one less (``(5, 10, 20)`` -> ``(4, 8, 16)``
    -> ``(3, 6, 12)`` -> ``(2, 4, 8)``); ``None`` below a coarsest count of 2. An eighth-order method
    reaches rounding from 20 steps a period, where halving from 40 stops at 5; a tenth-order one
    (pade_55) from 16, where (2, 4, 8) reads its order from T/4 and T/8, before the asymptotic range."""
    n = [int(N) for N in steps_per_period]
    if all(N % 2 == 0 for N in n) and n[0] > 4:
        out = [N // 2 for N in n]
    else:
        out = [(n[0] - 1) * 2**k for k in range(len(n))]
    return tuple(out) if out[0] >= 2 else None


def fitted_order(dt, err) -> tuple[float, float]:
    """Least-squares fit ``log10 err = log10 C + p log10 dt`` over every given run.

    Returns
    -------
    (p, log10 C)
    """
    p, c = np.polyfit(np.log10(np.asarray(dt, dtype=float)), np.log10(np.asarray(err, dtype=float)), 1)
    return float(p), float(c)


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
    h, e = h[idx], e[idx]
    local = local_orders(h, e)
    best = None  # (length, start, p, c)
    for i in range(len(h)):
        for j in range(i + min_points, len(h) + 1):
            p, c = fitted_order(h[i:j], e[i:j])
            if np.all(np.abs(local[i:j - 1] - p) <= slope_tol):
                if best is None or (j - i, i) >= (best[0], best[1]):
                    best = (j - i, i, p, c)
    if best is None:
        return OrderFit(math.nan, math.nan, math.nan, math.nan, 0)
    n, i, p, c = best
    h = h[i:i + n]
    return OrderFit(p, c, float(h.min()), float(h.max()), int(len(h)))
