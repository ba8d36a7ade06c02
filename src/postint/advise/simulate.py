"""The advice checked by simulation: the kernels at a step against the exact solutions.

A load is a list of harmonics ``(a, nu)``: ``f(t) = sum a exp(i nu t)`` per unit
mass, switched on at rest (``u0 = v0 = 0``). The exact response of a harmonic
is the steady state ``H_u* exp(i nu t)`` (eq. 25) plus the free response
(eq. 8, damped) that cancels it at ``t = 0``, in closed form through the two
exact roots; where that form is singular (critical damping, an undamped
resonance) :func:`postint.numeric.exact.exp_response` is used. The error of a
mode is ``max_n |u_n - u(t_n)|`` over the duration, relative to the sum over
harmonics of each harmonic's peak response ``max_t |a u_nu(t)|`` (for one
harmonic: the response's own peak); the advice's bound holds per harmonic, and so
for their sum relative to that sum.
"""

from __future__ import annotations

import math

import numpy as np

from postint.numeric import exact


def _steps(dt: float, duration: float) -> int:
    return max(int(math.ceil(duration / dt - 1e-9)), 1)


def harmonic_response(omega, xi, nu: float, t) -> np.ndarray:
    """Exact ``u(t)`` for ``f = exp(i nu t)`` from rest, modes ``omega, xi (M,)``, times ``t (N,)`` -> (N, M).

    ``u = H exp(i nu t) + c+ exp(s+ t) + c- exp(s- t)``, ``s+- = omega (-xi +- sqrt(xi**2 - 1))``,
    ``c+ + c- = -H``, ``s+ c+ + s- c- = -i nu H``. Its rounding error is a few ulps of ``|H|``, the
    response's own scale, which is what the errors here are measured against.
    """
    omega = np.asarray(omega, dtype=float)
    xi = np.asarray(xi, dtype=float)
    t = np.asarray(t, dtype=float)[:, None]
    den = omega**2 - nu**2 + 2j * xi * omega * nu
    root = np.sqrt(xi.astype(complex) ** 2 - 1.0)
    sp, sm = omega * (-xi + root), omega * (-xi - root)
    singular = (np.abs(den) <= 1e-9 * omega**2) | (np.abs(sp - sm) <= 1e-6 * omega)
    H = 1.0 / np.where(singular, 1.0, den)
    cp = (sm - 1j * nu) * H / np.where(singular, 1.0, sp - sm)
    cm = -H - cp
    with np.errstate(under="ignore"):
        u = H * np.exp(1j * nu * t) + cp * np.exp(sp * t) + cm * np.exp(sm * t)
    if np.any(singular):
        j = np.flatnonzero(singular)
        u[:, j] = exact.exp_response(omega[j][None, :], nu, t, xi[j][None, :])[0]
    return u


def forced_error(method, omega, xi, dt: float, duration: float, harmonics) -> np.ndarray:
    """Relative error of each mode's response to the load ``harmonics`` = [(a, nu), ...] from rest, shape (M,)."""
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    xi = np.broadcast_to(np.asarray(xi, dtype=float), omega.shape)
    harmonics = [(complex(a), float(nu)) for a, nu in harmonics]
    n = _steps(dt, duration)

    def force(t):
        t = np.asarray(t, dtype=float)
        return sum(a * np.exp(1j * nu * t) for a, nu in harmonics)

    t, u, _ = method.integrate(omega, dt, n, force, xi=xi)
    ue = np.zeros((t.size, omega.size), dtype=complex)
    ref = np.zeros(omega.size)
    for a, nu in harmonics:
        uk = a * harmonic_response(omega, xi, nu, t)
        ue += uk
        ref += np.max(np.abs(uk), axis=0)
    return np.max(np.abs(np.asarray(u) - ue), axis=0) / ref


def free_error(method, omega, xi, dt: float, duration: float, u0=1.0, v0=0.0) -> np.ndarray:
    """Relative error of each mode's free vibration from ``(u0, v0)``: ``max_n |u_n - u(t_n)| / max |u|``, (M,)."""
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    xi = np.broadcast_to(np.asarray(xi, dtype=float), omega.shape)
    n = _steps(dt, duration)
    u0 = np.broadcast_to(np.asarray(u0, dtype=float), omega.shape)
    v0 = np.broadcast_to(np.asarray(v0, dtype=float), omega.shape)
    t, u, _ = method.integrate(omega, dt, n, np.zeros((n, len(method.samples))), u0=u0, v0=v0, xi=xi)
    ue = exact.free_response(omega[None, :], t[:, None], u0[None, :], v0[None, :], xi[None, :])[0]
    return np.max(np.abs(np.asarray(u) - ue), axis=0) / np.max(np.abs(ue), axis=0)
