"""The frequency functions of every kernel module: the transfer function ratio
(eqs. 25-27) and eps of the spurious resonance (eqs. 30-31), undamped.

Both work in the dimensionless state (A and B at ``dt = 1``, so that the state
is ``[u, dt v]`` or ``[u, dt v, dt**2 a]``).
"""

from __future__ import annotations

import numpy as np

from . import _checks as C
from ._step import check_entries, entries, sample_values


def _matrices(spec, Om, pars, which=("A", "B")):
    """A and/or B at ``dt = 1``, ``xi = 0``: arrays (P, n*n) and (P, n*S); ValueError if not finite."""
    one, zero = np.ones_like(Om), np.zeros_like(Om)
    fl = [Om, one, zero, *pars]
    names = ["Omega", "dt", "xi", *spec.params]
    out = []
    for w in which:
        M = entries(spec, w, fl)
        check_entries(spec, w, M, fl, names)
        out.append(M)
    return out


def transfer_ratio(spec, eps, Omega, params) -> np.ndarray:
    """``|H_u| / |H_u*|`` of eqs. (25)-(27), undamped, for ``eps = nu/omega`` at ``Omega = omega*dt``.

    ``H = (z I - A)^-1 B r`` with ``z = exp(i Omega eps)``, ``r_j = exp(i Omega eps c_j)``
    (eq. 27; ``c`` the sample fractions at each point's parameters) and ``H_u*/dt**2 = 1/(Omega**2 (1 - eps**2))`` (eq. 25). Two states: the
    closed form ``H_u/dt**2 = ((z - a11) b0 + a01 b1) / ((z - a00)(z - a11) - a01 a10)``,
    ``b = B r``; more: ``(z I - A) h = B r`` solved per point (LU, numpy).
    """
    e = C.check_finite(C.real_array(eps, "eps"), "eps")
    Om = C.positive(Omega, "Omega")
    pars = C.params(spec, params)
    names = ["eps", "Omega", *spec.params]
    shape, flat = C.broadcast([e, Om, *pars], names)
    e, Om, pars = flat[0], flat[1], flat[2:]
    A, B = _matrices(spec, Om, pars)
    N, S = spec.n, len(spec.samples)
    phase = Om * e
    z = np.exp(1j * phase)
    Bs = (B * Om[:, None]) * Om[:, None]  # Omega**2 B, bounded where B ~ 1/Omega**2
    bk = [np.zeros_like(z) for _ in range(N)]
    for j, c in enumerate(sample_values(spec, pars)):  # at each point's parameters
        r = np.exp(1j * (phase * c))
        for k in range(N):
            bk[k] = bk[k] + Bs[:, k * S + j] * r
    if N == 2:
        a00, a01, a10, a11 = A.T
        num = (z - a11) * bk[0] + a01 * bk[1]
        det = (z - a00) * (z - a11) - a01 * a10
        singular = det == 0
    else:
        Mz = -A.reshape(-1, N, N).astype(complex)
        Mz[:, np.arange(N), np.arange(N)] += z[:, None]
        singular = np.linalg.det(Mz) == 0  # LU with an exact zero pivot, as solve would meet
        if not singular.any():
            num = np.linalg.solve(Mz, np.stack(bk, axis=-1)[..., None])[:, 0, 0]
            det = np.ones_like(z)
    if singular.any():
        i = int(np.flatnonzero(singular)[0])
        raise ValueError(f"eps: eps = {e[i]!r} is the spurious resonance at Omega = {Om[i]!r} (eqs. 28-31), where |H_u| is infinite")
    with np.errstate(over="ignore", invalid="ignore"):
        ratio = np.abs(num) / np.abs(det) * np.abs((1.0 - e) * (1.0 + e))
    if not C.all_finite(ratio):
        i = int(np.flatnonzero(~np.isfinite(ratio))[0])
        raise ValueError(f"eps, Omega: |H_u|/|H_u*| overflows float64 at eps = {e[i]!r}, Omega = {Om[i]!r}")
    return ratio.reshape(shape)


def resonance_eps(spec, Omega, params) -> np.ndarray:
    """eps of the spurious resonance, eqs. (30)-(31): ``atan2(b, a) / Omega``, principal value.

    With the method's closed form (``spec.resonance``, the root of the resonance
    polynomial in double-word arithmetic); without one (three states), numerically:
    see :func:`principal_eps`.
    """
    Om = C.positive(Omega, "Omega")
    pars = C.params(spec, params)
    names = ["Omega", *spec.params]
    shape, flat = C.broadcast([Om, *pars], names)
    if spec.resonance is None:
        eps = principal_eps(spec, flat[0], flat[1:], names)
    else:
        eps = _closed_form_eps(spec, flat, names)
    if not C.all_finite(eps):
        i = int(np.flatnonzero(~np.isfinite(eps))[0])
        raise ValueError(f"{spec.name}.resonance_eps: not finite at Omega = {flat[0][i]!r}; check {', '.join(names)}")
    return eps.reshape(shape)


def _no_resonance(spec, flat, names, i, why):
    at = ", ".join(f"{nm} = {float(x[i])!r}" for nm, x in zip(names, flat))
    raise ValueError(
        f"{spec.name}.resonance_eps: at {at} the resonance polynomial (eqs. 28-29) has real roots, "
        f"so there is no spurious resonance ({why}); check {', '.join(names)}"
    )


def _closed_form_eps(spec, flat, names):
    n = flat[0].size
    s, R, a = np.empty(n), np.empty(n), np.empty(n)
    small = flat[0] <= 1.0
    for sel, is_small in ((np.flatnonzero(small), True), (np.flatnonzero(~small), False)):
        if sel.size:
            s[sel], R[sel], a[sel] = spec.resonance(*(x[sel] for x in flat), is_small)
    if (R < 0).any():
        _no_resonance(spec, flat, names, int(np.flatnonzero(R < 0)[0]), "b = s*sqrt(R) with R < 0")
    b = s * np.sqrt(R)
    return np.arctan2(b, a) / flat[0]


def _balanced(A, Om):
    """``D A D^-1`` with ``D = diag(1, 1/Omega, 1/Omega**2, ...)`` (dt = 1): the state
    ``[u, v/omega, a/omega**2]`` in which A tends to a rotation as Omega -> 0, instead of a
    Jordan block whose eigenvalues move by the square root of a rounding error. Entry
    ``(k, c)`` is multiplied ``c - k`` times by Omega (divided for ``c < k``), one factor at a
    time; where that is not finite the unscaled entries are kept."""
    out = A.copy()
    N = A.shape[1]
    for k in range(N):
        for c in range(N):
            for _ in range(abs(c - k)):
                out[:, k, c] = out[:, k, c] * Om if c > k else out[:, k, c] / Om
    bad = ~np.isfinite(out).all(axis=(1, 2))
    out[bad] = A[bad]
    return out


def principal_eps(spec, Om, pars, names):
    """eps from the principal root of A (undamped, dt = 1): ``arg(x) / Omega``.

    ``x`` is the eigenvalue of A with positive imaginary part, the one that tends
    to ``exp(i Omega)`` as ``Omega -> 0`` (of several such, the nearest to it); its
    argument is in (0, pi), so eps in (0, pi/Omega), whereas a closed form
    ``atan2(b, a)`` follows the root's analytic branch and may turn negative. The
    eigenvalues come from ``numpy.linalg.eigvals`` of the rounded A in the state
    ``[u, v/omega, a/omega**2]`` (:func:`_balanced`): about ``1e-16 / Omega`` absolute
    in eps. ValueError where every eigenvalue is real.
    """
    (A,) = _matrices(spec, Om, pars, ("A",))
    N = spec.n
    A = _balanced(A.reshape(-1, N, N), Om)
    lam = np.linalg.eigvals(A) if Om.size else np.zeros((0, N), dtype=complex)
    lam = np.asarray(lam, dtype=complex)
    upper = lam.imag > 0
    none = ~upper.any(axis=1)
    if none.any():
        _no_resonance(spec, [Om, *pars], names, int(np.flatnonzero(none)[0]), "every eigenvalue of A is real")
    dist = np.where(upper, np.abs(lam - np.exp(1j * Om)[:, None]), np.inf)
    x = lam[np.arange(lam.shape[0]), np.argmin(dist, axis=1)]
    return np.angle(x) / Om
