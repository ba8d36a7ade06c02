"""What a step costs: the kernel's measured time per step and mode, and the force samples it reads.

The time is measured once per kernel module and process (cached): ``integrate``
on a small batch of modes with the force given as samples, the minimum over a
few repetitions after a warm-up, so that it is the kernel's own cost (checks, A
and B, the recursion), not the load's. It is a measurement on this machine: the
advice's ranking by cost uses it, nothing asserts it.
"""

from __future__ import annotations

import time

import numpy as np

#: modes and steps of the timed run (about 1e5 mode-steps: a millisecond or so)
MODES, STEPS, REPEATS = 32, 3000, 3

_CACHE: dict[str, float] = {}


def ns_per_step(method) -> float:
    """Wall time of ``integrate`` per step and mode (ns), measured once per kernel module."""
    key = method.module.__name__
    if key not in _CACHE:
        omega = np.linspace(1.0, 10.0, MODES)
        dt = 0.01
        force = np.full((STEPS, len(method.samples)), 0.5)
        method.integrate(omega, dt, STEPS, force)  # warm-up (and the accelerator's first use)
        best = np.inf
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            method.integrate(omega, dt, STEPS, force)
            best = min(best, time.perf_counter() - t0)
        _CACHE[key] = best / (STEPS * MODES) * 1e9
    return _CACHE[key]
