"""Exact solutions of the modal problem, eq. (4): u'' + 2 xi omega u' + omega**2 u = f(t).

numpy only (the run flow's reference solutions; no SymPy). Every function
returns ``(u, v)``, displacement and velocity, broadcast over its array
arguments; ``omega`` and ``nu`` in rad/s, ``t`` in s, forces per unit mass.

- :func:`free_response`: the homogeneous solution, eq. (8) (damped for ``xi > 0``).
- :func:`sine_response`: ``f = sin(nu t)``, ``u0 = v0 = 0``, eq. (34).
- :func:`cosine_response`, :func:`exp_response`: ``f = cos(nu t)`` and
  ``f = exp(i nu t)`` (eq. 9 is the latter's undamped form).
- :func:`transfer_function`: ``H_u*``, eq. (25).

Near resonance (``nu -> omega``, ``xi = 0``) eq. (34) is 0/0. It is evaluated
here in a divided-difference form without cancellation,

    u = [sin(omega t) - omega t cos(c) sinc(h)] / (omega (omega + nu)),
    v = nu t sin(c) sinc(h) / (omega + nu),
    c = (omega + nu) t / 2,  h = (nu - omega) t / 2,  sinc(h) = sin(h)/h,

(the identities ``sin a - sin b = 2 cos((a+b)/2) sin((a-b)/2)`` applied to the
numerator), whose value at ``nu = omega`` is the limit of eq. (34),
``u = (sin(omega t) - omega t cos(omega t)) / (2 omega**2)``, ``v = t sin(omega t) / 2``,
and whose rounding error stays at the level of the terms for every ``nu``.
For light damping (``0 < xi < 1/2``) the forced response is written through
``expm1`` (a divided difference in the complex frequency, also free of
cancellation near resonance); for ``xi >= 1/2`` the transfer function is at
most of order ``1/omega**2`` and the particular + homogeneous form is used.
"""

from __future__ import annotations

import numpy as np

__all__ = ["transfer_function", "free_response", "sine_response", "cosine_response", "exp_response"]

_LIGHT = 0.5  # xi below this: the expm1 form (see the module docstring)


def _arrays(omega, nu, t, xi):
    omega = np.asarray(omega, dtype=float)
    t = np.asarray(t, dtype=float)
    xi = np.asarray(xi, dtype=float)
    if not np.all(np.isfinite(omega)) or np.any(omega <= 0):
        raise ValueError("omega must be finite and > 0 (rad/s)")
    if not np.all(np.isfinite(t)):
        raise ValueError("t must be finite (s)")
    if not np.all(np.isfinite(xi)) or np.any(xi < 0):
        raise ValueError("xi must be finite and >= 0")
    if nu is not None:
        nu = np.asarray(nu, dtype=float)
        if not np.all(np.isfinite(nu)) or np.any(nu < 0):
            raise ValueError("nu must be finite and >= 0 (rad/s)")
        return np.broadcast_arrays(omega, nu, t, xi)
    omega, t, xi = np.broadcast_arrays(omega, t, xi)
    return omega, None, t, xi


def _sinc(h):
    """sin(h)/h, 1 at h = 0 (numpy's sinc is normalised by pi)."""
    return np.sinc(h / np.pi)


def transfer_function(omega, nu, xi=0.0):
    """The exact transfer function ``H_u* = 1/(omega**2 - nu**2 + 2 i xi omega nu)``, eq. (25).

    Parameters
    ----------
    omega, nu : array_like, rad/s (broadcast); ``xi`` the damping ratio.

    Returns
    -------
    complex ndarray, s**2: the steady response to ``f = exp(i nu t)`` is ``H_u* exp(i nu t)``
    (``inf`` at undamped resonance).
    """
    omega, nu, _, xi = _arrays(omega, nu, 0.0, xi)
    den = omega**2 - nu**2 + 2j * xi * omega * nu
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(den == 0, np.inf + 0j, 1.0 / np.where(den == 0, 1.0, den))


def _free_u(omega, t, u0, v0, xi):
    """Displacement of the free response (eq. 8, damped): ``u0 C(t) + (v0 + xi omega u0) S(t)``."""
    a = xi * omega
    under = xi < 1.0
    wd = omega * np.sqrt(np.where(under, 1.0 - xi**2, 0.0))
    kap = omega * np.sqrt(np.where(under, 0.0, xi**2 - 1.0))
    e = np.exp(-a * t)
    c_under = e * np.cos(wd * t)
    s_under = e * t * _sinc(wd * t)  # sin(wd t)/wd without 0/0 as wd -> 0
    # over-/critically damped: exp(-a t) cosh(k t), exp(-a t) sinh(k t)/k without overflow
    g = np.exp((kap - a) * t)
    m = np.expm1(-2.0 * kap * t)
    c_over = g * (1.0 + 0.5 * m)
    with np.errstate(divide="ignore", invalid="ignore"):
        s_over = np.where(kap * t == 0, t * np.exp(-a * t), g * (-m) / (2.0 * np.where(kap == 0, 1.0, kap)))
    C = np.where(under, c_under, c_over)
    S = np.where(under, s_under, s_over)
    return u0 * C + (v0 + a * u0) * S


def free_response(omega, t, u0=0.0, v0=0.0, xi=0.0):
    """The free (homogeneous) response, eq. (8) for ``xi = 0``; damped otherwise.

    Parameters
    ----------
    omega : array_like, rad/s, > 0.
    t : array_like, s (broadcast with the others).
    u0, v0 : initial displacement (m) and velocity (m/s).
    xi : damping ratio >= 0 (under-, critically or over-damped).

    Returns
    -------
    (u, v) : ndarrays of the broadcast shape.
    """
    omega, _, t, xi = _arrays(omega, None, t, xi)
    u0 = np.asarray(u0, dtype=float)
    v0 = np.asarray(v0, dtype=float)
    if not (np.all(np.isfinite(u0)) and np.all(np.isfinite(v0))):
        raise ValueError("u0 and v0 must be finite")
    u = _free_u(omega, t, u0, v0, xi)
    # the velocity obeys the same equation, with v(0) = v0 and v'(0) = -omega**2 u0 - 2 xi omega v0
    v = _free_u(omega, t, v0, -(omega**2) * u0 - 2.0 * xi * omega * v0, xi)
    return u, v


def _undamped(omega, nu, t):
    """Sine and cosine responses, xi = 0, zero initial conditions, cancellation-free near nu = omega."""
    c = 0.5 * (omega + nu) * t
    sh = _sinc(0.5 * (nu - omega) * t)
    wpn = omega + nu
    # f = sin(nu t): eq. (34) and its derivative
    us = (np.sin(omega * t) - omega * t * np.cos(c) * sh) / (omega * wpn)
    vs = nu * t * np.sin(c) * sh / wpn
    # f = cos(nu t): u = (cos nu t - cos omega t)/(omega^2 - nu^2), v = (omega sin omega t - nu sin nu t)/(omega^2 - nu^2)
    uc = t * np.sin(c) * sh / wpn
    vc = (np.sin(omega * t) + nu * t * np.cos(c) * sh) / wpn
    return us, vs, uc, vc


def _light(omega, nu, t, xi):
    """exp(i nu t) response for 0 < xi < 1, as divided differences through expm1.

    With poles ``l = -xi omega +- i wd``, ``J(l) = (exp(i nu t) - exp(l t))/(i nu - l)
    = t exp(l t) phi((i nu - l) t)``, ``phi(z) = expm1(z)/z``:
    ``u = (J(l+) - J(l-))/(l+ - l-)``, ``v = i nu u + exp(-xi omega t) sin(wd t)/wd``.
    """
    wd = omega * np.sqrt(1.0 - xi**2)
    lp = -xi * omega + 1j * wd
    lm = -xi * omega - 1j * wd

    def J(lam):
        z = (1j * nu - lam) * t
        with np.errstate(divide="ignore", invalid="ignore"):
            phi = np.where(z == 0, 1.0 + 0j, np.expm1(z) / np.where(z == 0, 1.0, z))
        return t * np.exp(lam * t) * phi

    u = (J(lp) - J(lm)) / (lp - lm)
    g = np.exp(-xi * omega * t) * t * _sinc(wd * t)
    return u, 1j * nu * u + g


def _heavy(omega, nu, t, xi):
    """exp(i nu t) response for xi >= 1/2: particular H exp(i nu t) plus the free response cancelling it at t = 0."""
    H = 1.0 / (omega**2 - nu**2 + 2j * xi * omega * nu)
    up = H * np.exp(1j * nu * t)
    vp = 1j * nu * up
    hr = [_free_u(omega, t, -q0, -p0, xi) for q0, p0 in ((H.real, (1j * nu * H).real), (H.imag, (1j * nu * H).imag))]
    hv = [
        _free_u(omega, t, -p0, omega**2 * q0 + 2 * xi * omega * p0, xi)
        for q0, p0 in ((H.real, (1j * nu * H).real), (H.imag, (1j * nu * H).imag))
    ]
    return up + hr[0] + 1j * hr[1], vp + hv[0] + 1j * hv[1]


def exp_response(omega, nu, t, xi=0.0):
    """Response to ``f = exp(i nu t)`` from rest (``u0 = v0 = 0``); eq. (9) for ``xi = 0``.

    Parameters
    ----------
    omega, nu : array_like, rad/s (``omega > 0``, ``nu >= 0``), broadcast with ``t`` (s) and ``xi``.

    Returns
    -------
    (u, v) : complex ndarrays; real part the cosine response, imaginary part the sine response.
    """
    omega, nu, t, xi = _arrays(omega, nu, t, xi)
    us, vs, uc, vc = _undamped(omega, nu, t)
    u = uc + 1j * us
    v = vc + 1j * vs
    light = (xi > 0) & (xi < _LIGHT)
    heavy = xi >= _LIGHT
    if np.any(light):
        # evaluate where needed only: xi = 1 would divide by wd = 0 in the light form
        xl = np.where(light, xi, 0.25)
        ul, vl = _light(omega, nu, t, xl)
        u = np.where(light, ul, u)
        v = np.where(light, vl, v)
    if np.any(heavy):
        xh = np.where(heavy, xi, 1.0)
        uh, vh = _heavy(omega, nu, t, xh)
        u = np.where(heavy, uh, u)
        v = np.where(heavy, vh, v)
    return u, v


def sine_response(omega, nu, t, xi=0.0):
    """Response to ``f = sin(nu t)`` from rest: eq. (34) for ``xi = 0``, its limit at ``nu = omega``.

    Parameters
    ----------
    omega : array_like, natural frequency, rad/s, > 0.
    nu : array_like, forcing frequency, rad/s, >= 0 (``eps = nu/omega``; ``nu = omega``
        is exact resonance, ``u = (sin(omega t) - omega t cos(omega t))/(2 omega**2)``).
    t : array_like, times, s.
    xi : damping ratio, >= 0.

    Returns
    -------
    (u, v) : float ndarrays of the broadcast shape, displacement (m) and velocity (m/s)
        per unit force amplitude per unit mass.
    """
    omega, nu, t, xi = _arrays(omega, nu, t, xi)
    if np.all(xi == 0):
        us, vs, _, _ = _undamped(omega, nu, t)
        return us, vs
    u, v = exp_response(omega, nu, t, xi)
    return u.imag, v.imag


def cosine_response(omega, nu, t, xi=0.0):
    """Response to ``f = cos(nu t)`` from rest (the real part of eq. 9 for ``xi = 0``).

    Same parameters and returns as :func:`sine_response`.
    """
    omega, nu, t, xi = _arrays(omega, nu, t, xi)
    if np.all(xi == 0):
        _, _, uc, vc = _undamped(omega, nu, t)
        return uc, vc
    u, v = exp_response(omega, nu, t, xi)
    return u.real, v.real
