"""Resonance: the forced response at and next to ``eps = nu/omega = 1`` (eq. 34), and its reference's accuracy.

The reference is :func:`postint.numeric.exact.sine_response`, checked here
against eq. (34) (and its limit at ``eps = 1``) in 50-digit mpmath.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np

from postint.numeric import exact
from postint.numeric.robustness.common import finite, kernel, name, rel


def resonance_reference_error(eps: float, omega: float = 1.0, t_f: float | None = None, n: int = 400,
                              dps: int = 50) -> dict:
    """:func:`postint.numeric.exact.sine_response` against eq. (34) (and its limit) in ``dps`` digits.

    At ``eps = nu/omega = 1`` the reference is the secular limit
    ``(sin(omega t) - omega t cos(omega t)) / (2 omega**2)``; near it eq. (34) in
    50 digits loses about ``-log10|1 - eps|`` digits to cancellation and keeps
    more than 40.

    Returns
    -------
    dict : ``error_u``, ``error_v`` (max relative to the max of the reference).
    """
    t_f = 40 * math.pi / omega if t_f is None else t_f
    t = np.linspace(0.0, t_f, n + 1)
    nu = eps * omega
    u, v = exact.sine_response(omega, nu, t)
    with mp.workdps(dps):
        w = mp.mpf(omega)
        nu_m = mp.mpf(nu)
        ur, vr = [], []
        for tk in t:
            tk = mp.mpf(float(tk))
            if nu_m == w:
                ur.append((mp.sin(w * tk) - w * tk * mp.cos(w * tk)) / (2 * w**2))
                vr.append(tk * mp.sin(w * tk) / 2)
            else:
                den = w * (nu_m**2 - w**2)
                ur.append((-w * mp.sin(nu_m * tk) + nu_m * mp.sin(w * tk)) / den)
                vr.append((-w * nu_m * mp.cos(nu_m * tk) + nu_m * w * mp.cos(w * tk)) / den)
        ur = np.array([float(x) for x in ur])
        vr = np.array([float(x) for x in vr])
    return {"eps": eps, "error_u": rel(u - ur, ur), "error_v": rel(v - vr, vr)}


def resonance(kern, eps_list=(1 - 1e-6, 1.0, 1 + 1e-6), *, per_period: int = 20, n_periods: int = 20,
              **params) -> dict:
    """Forced response at and next to resonance (``f = sin(nu t)`` from rest, eq. 34).

    ``omega = 1``, ``dt = T/per_period`` (the paper's section 5 setting), up to
    ``n_periods`` periods. The reference is :func:`postint.numeric.exact.sine_response`,
    whose own accuracy is checked by :func:`resonance_reference_error`.

    Returns
    -------
    dict : ``rows`` (per eps: ``error_u``, ``error_v`` relative to the exact
        amplitude, ``ref_error_u``, ``ref_error_v``), ``continuity`` (largest
        relative change of the method's error between eps = 1 and 1 +- 1e-6),
        ``passed``, ``criterion``.
    """
    kern = kernel(kern)
    dt = 2 * math.pi / per_period
    n = per_period * n_periods
    rows = []
    for e in eps_list:
        t, u, v = kern.integrate(1.0, dt, n, lambda s, e=e: np.sin(e * s), **params)
        ue, ve = exact.sine_response(1.0, e, t)
        ref = resonance_reference_error(e, 1.0, t_f=float(t[-1]))
        rows.append(
            {
                "eps": e,
                "error_u": rel(u - ue, ue),
                "error_v": rel(v - ve, ve),
                "ref_error_u": ref["error_u"],
                "ref_error_v": ref["error_v"],
                "finite": finite(u, v),
            }
        )
    centre = [r for r in rows if r["eps"] == 1.0]
    cont = 0.0
    if centre:
        c = centre[0]["error_u"]
        cont = max(abs(r["error_u"] - c) / c for r in rows)
    # the reference: its terms are of size omega*t (<= 2 pi n_periods) and each is
    # rounded a few times, so 1e-13 of the amplitude leaves 100x margin; the method's
    # error must move continuously through eps = 1 (a 1e-6 change of nu changes it by
    # ~1e-6 relative; 1e-3 allows for the error's own slope)
    passed = bool(all(r["finite"] and r["ref_error_u"] <= 1e-13 and r["ref_error_v"] <= 1e-13 for r in rows)
                  and cont <= 1e-3)
    return {"method": name(kern), "dt": dt, "n_steps": n, "rows": rows, "continuity": cont, "passed": passed,
            "criterion": "finite; reference within 1e-13 of 50-digit eq. (34)/limit; error continuous (1e-3) across eps = 1"}


#: the method's error at eps = 1 above which its continuity is read: 100 times the reference's own 1e-13
RESOLVED_ERROR = 1e-11


def resonance_above_rounding(kern, eps_list=(1 - 1e-6, 1.0, 1 + 1e-6), *, per_period: int = 20, n_periods: int = 20,
                             **params) -> dict:
    """:func:`resonance`, with the steps per period halved (down to 5) while the method's smallest
    error is below :data:`RESOLVED_ERROR`: a relative change of an error at the reference's own
    rounding is noise (a tenth-order step, pade_55, is at 1e-14 at T/20 and its continuity reads
    0.17 there; at T/10 its error is read)."""
    r = resonance(kern, eps_list, per_period=per_period, n_periods=n_periods, **params)
    while min(row["error_u"] for row in r["rows"]) < RESOLVED_ERROR and per_period > 5:
        per_period //= 2
        r = resonance(kern, eps_list, per_period=per_period, n_periods=n_periods, **params)
    return r

