"""The loads and the record of a run: load samples step by step (from a callable, in chunks,
or from an array), what is kept of each state, and progress on long runs."""

from __future__ import annotations

import math
import sys
import time

import numpy as np
import scipy.sparse

from postint.numeric.direct.checks import _is_sparse
from postint.numeric.kernels import real_array

#: the callable load is evaluated on at most this many values at a time
LOAD_CHUNK_VALUES = 4_000_000
#: the full response (record=None) may take at most this many bytes
FULL_RECORD_BYTES = 2 * 1024**3
#: progress lines: the first after this many seconds, then one every this many
PROGRESS_SECONDS = 5.0


class _Loads:
    """The load samples ``p(t_n + SAMPLES dt)`` step by step, from a callable (in chunks,
    each distinct time once) or from an array of shape ``(n_steps, len(SAMPLES), n)``."""

    def __init__(self, load, n: int, n_steps: int, dt: float, samples: np.ndarray):
        self.n, self.n_steps, self.dt, self.samples = n, n_steps, dt, samples
        self.S = len(samples)
        self.fn = None
        self.array = None
        if load is None:
            self.fn = None
        elif callable(load):
            self.fn = load
        else:
            r = real_array(load, "load must be a callable or an array of samples",
                           "load must be a callable or an array of real samples")
            if n == 1 and r.shape == (n_steps, self.S):
                r = r[..., None]
            if r.shape != (n_steps, self.S, n):
                raise ValueError(
                    f"load samples must have shape (n_steps, len(SAMPLES), n_dof) = {(n_steps, self.S, n)}, got {r.shape}"
                )
            r = np.ascontiguousarray(r, dtype=float)  # no copy of float64 samples
            if not np.isfinite(r).all():
                raise ValueError("load samples have non-finite entries (NaN or inf)")
            self.array = r
        self.chunk = max(1, LOAD_CHUNK_VALUES // max(1, self.S * n))
        self.shared = self.S > 1 and samples[0] == 0.0 and samples[-1] == 1.0
        # check the callable on the first chunk before any step is taken
        self._first = self._chunk(0, min(self.chunk, n_steps)) if (self.fn is not None and n_steps) else None

    def _call(self, t: np.ndarray) -> np.ndarray:
        try:
            f = np.asarray(self.fn(t), dtype=float)
        except (TypeError, ValueError) as exc:
            raise TypeError(
                f"load must be a vectorised callable: load(t) for an array t of shape {t.shape} "
                f"must return shape {t.shape + (self.n,)} ({exc})"
            ) from exc
        if self.n == 1 and f.shape == t.shape:
            f = f[..., None]
        if f.shape != t.shape + (self.n,):
            raise ValueError(f"load(t) must return shape t.shape + (n_dof,) = {t.shape + (self.n,)}, got {f.shape}")
        bad = ~np.isfinite(f)
        if bad.any():
            k = np.unravel_index(int(np.argmax(bad)), f.shape)
            raise ValueError(
                f"load(t) returned a non-finite value ({float(f[k])!r}) at t = {float(t[k[:-1]])!r}, DOF {k[-1]} "
                f"({int(bad.sum())} non-finite of {f.size} in this call)"
            )
        return f

    def _times(self, k0: int, k1: int) -> np.ndarray:
        """The distinct sample times of steps ``k0 .. k1 - 1``, in order: a step's samples are
        ``S`` consecutive entries (its last shared with the next step's first when the samples
        include 0 and 1), so that a step's loads are a slice, not a copy."""
        steps = np.arange(k0, k1, dtype=float)
        if self.shared:
            t = (steps[:, None] + self.samples[None, :-1]).ravel()
            return np.append(t, float(k1)) * self.dt
        return (steps[:, None] + self.samples[None, :]).ravel() * self.dt

    def _chunk(self, k0: int, k1: int) -> np.ndarray:
        return self._call(self._times(k0, k1))

    def _slices(self, F: np.ndarray, count: int):
        stride = self.S - 1 if self.shared else self.S
        for i in range(count):
            yield F[i * stride: i * stride + self.S]

    def first(self) -> np.ndarray:
        """``p`` at the first sample of the first step."""
        if self.array is not None:
            return self.array[0, 0]
        if self.fn is None:
            return np.zeros(self.n)
        return self._first[0]

    def at_zero(self) -> np.ndarray:
        if self.fn is None or self.array is not None:
            return np.zeros(self.n)
        return self._call(np.zeros(1))[0]

    def steps(self):
        if self.array is not None:
            yield from self.array
            return
        if self.fn is None:
            zero = np.zeros((self.S, self.n))
            for _ in range(self.n_steps):
                yield zero
            return
        k0 = 0
        while k0 < self.n_steps:
            k1 = min(k0 + self.chunk, self.n_steps)
            F = self._first if k0 == 0 else self._chunk(k0, k1)
            yield from self._slices(F, k1 - k0)
            k0 = k1


class _Record:
    def __init__(self, fn, width: int):
        self.fn, self.width = fn, width

    def __call__(self, x):
        return self.fn(x)


def _recorder(record, n: int, n_steps: int) -> _Record:
    """What is kept of each state: everything, DOF indices, or a projection matrix."""
    if record is None:
        need = 2 * (n_steps + 1) * n * 8
        if need > FULL_RECORD_BYTES:
            raise ValueError(
                f"record=None keeps all {n} DOFs over {n_steps + 1} times ({need / 1024**3:.1f} GiB); "
                "pass record= DOF indices or a projection matrix"
            )
        return _Record(lambda x: x, n)
    if _is_sparse(record):
        P = scipy.sparse.csr_matrix(record, dtype=float)
        if P.ndim != 2 or P.shape[1] != n:
            raise ValueError(f"record as a projection matrix must have shape (n_out, {n}), got {P.shape}")
        return _Record(lambda x: P @ x, P.shape[0])
    try:
        r = np.asarray(record)
    except Exception as exc:  # noqa: BLE001
        raise TypeError(f"record must be DOF indices or a projection matrix: {exc}") from None
    if r.ndim == 1 and (np.issubdtype(r.dtype, np.integer) or r.size == 0):
        if r.size and (r.min() < -n or r.max() >= n):
            raise ValueError(f"record: DOF indices must be in [0, {n}), got {r.min()} ... {r.max()}")
        idx = r.astype(np.intp)
        return _Record(lambda x: x[idx], idx.size)
    if r.ndim == 2 and np.issubdtype(r.dtype, np.number) and not np.iscomplexobj(r):
        if r.shape[1] != n:
            raise ValueError(f"record as a projection matrix must have shape (n_out, {n}), got {r.shape}")
        if not np.all(np.isfinite(r)):
            raise ValueError("record: the projection matrix has non-finite entries")
        P = r.astype(float)
        return _Record(lambda x: P @ x, P.shape[0])
    raise TypeError(
        f"record must be a 1-D array of integer DOF indices or a (n_out, {n}) projection matrix, "
        f"got an array of shape {r.shape} and dtype {r.dtype}"
    )


class _Progress:
    """Progress of a long run: ``progress(step, n_steps)`` about once a second for a callable;
    a line on stderr every few seconds for ``None``; nothing for ``False``."""

    def __init__(self, progress, n_steps: int, name: str):
        if progress is not None and progress is not False and not callable(progress):
            raise TypeError("progress must be None, False or a callable progress(step, n_steps)")
        self.progress, self.n, self.name = progress, n_steps, name
        self.t0 = time.perf_counter()
        self.last = self.t0
        self.period = 1.0 if callable(progress) else PROGRESS_SECONDS
        self.printed = False

    def __call__(self, i: int) -> None:
        if self.progress is False or (i & 15 and i != self.n):
            return
        now = time.perf_counter()
        if now - self.last < self.period:
            return
        self.last = now
        if callable(self.progress):
            self.progress(i, self.n)
            return
        rate = i / (now - self.t0)
        eta = (self.n - i) / rate if rate > 0 else math.inf
        print(f"solve_direct ({self.name}): step {i}/{self.n} ({100 * i / max(self.n, 1):.0f}%), "
              f"{now - self.t0:.0f} s, about {eta:.0f} s left", file=sys.stderr, flush=True)
        self.printed = True

    def done(self) -> None:
        if callable(self.progress):
            self.progress(self.n, self.n)
        elif self.printed:
            print(f"solve_direct ({self.name}): {self.n} steps in {time.perf_counter() - self.t0:.1f} s",
                  file=sys.stderr, flush=True)
