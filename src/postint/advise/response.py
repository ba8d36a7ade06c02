"""The response error of one method at one step: steady state, free-vibration drift, resonances.

For a mode ``omega`` with damping ratio ``xi`` and a step ``dt`` the kernels give
A and B (eqs. 10-11; any number of states n; in their difference form, see
``difference_form`` of a kernel module, for a method with history states). Everything here is evaluated
from them, vectorised over modes, with no SymPy:

- the numerical transfer function of eqs. (25)-(26), damped: with ``f =
  exp(i nu t)`` the scheme's steady state is ``y_n = Y exp(i nu t_n)``, ``Y =
  (z I - A)^-1 B s``, ``z = exp(i nu dt)``, ``s_j = exp(i nu c_j dt)`` for the
  sample fractions ``c_j``; ``H_u = Y[0]``. The inverse is written as
  ``adj(w I - D) / det(w I - D)`` with ``D = A - I``, ``w = z - 1`` (Faddeev-LeVerrier,
  any n), so that no eigenvector basis is needed (A is nearly defective at small
  Omega) and ``z`` near 1 costs no cancellation. The steady-state error is
  ``|H_u / H_u* - 1|`` (eq. 27 damped, amplitude and phase together), ``H_u* =
  1/(omega**2 - nu**2 + 2 i xi omega nu)`` (eq. 25);
- the principal roots: the eigenvalues of A closest to the exact
  ``exp(s dt)``, ``s = omega (-xi +- sqrt(xi**2 - 1))``. The free vibration's
  relative error after m steps is ``|lambda**m - exp(s dt)**m|`` (unit initial
  amplitude); its drift over the duration is the largest value for ``m dt`` in
  ``(0, duration]``, phase and amplitude together;
- the start-up: a load switched on at rest starts the kernel from its own first steps (a leapfrog
  form reads v0 as v_{-1/2}, KR-alpha's predictor is off by gamma dt**2 a0, a multistep method
  takes start-up steps), which sets the amplitude of the free vibration the load excites. Under a
  unit constant force from rest the principal mode's amplitude in the kernel's ``u_k - 1/omega**2``
  is ``c_num``, the exact one ``c``: ``eps = |c_num/c - 1|``. The start's error is proportional to
  ``f(0)``; a harmonic ``exp(i nu t)`` from rest excites the free vibration ``c_nu exp(s t)``, ``|c_nu|
  = |H_u*| |s* - i nu|/|s - s*|``, so relative to it the start is off by ``eps_nu = eps |1/H_u*| /
  (omega |s* - i nu|)`` (``eps`` at ``nu = 0``, about ``2 xi eps`` at resonance), the largest over
  the load band taken. The free vibration's error is at most ``(1 + eps_nu) |lambda**m - exp(s dt)**m|
  + eps_nu``. eps is O(dt**2) or smaller for a start consistent to second order, O(dt) for one that
  is not;
- the numerical natural frequency ``arg(lambda) / dt`` of every root: where
  ``exp(i nu dt) = lambda / |lambda|`` the transfer function peaks (the spurious
  resonance, eqs. 28-31: ``eps(Omega) omega`` for the principal root, undamped).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: refinement of a sampled maximum: rounds of points across its bracket (each round shrinks it 3x)
_ROUNDS, _POINTS = 3, 7
#: load frequencies of the shared grid over the band (the smooth part of the error)
_GRID = 17
#: offsets around each resonance, in units of its half-width
_OFFSETS = np.array([-4.0, -2.0, -1.0, -0.5, -0.25, 0.25, 0.5, 1.0, 2.0, 4.0])
#: poles of the transfer function repeat every 2 pi / dt in nu; the band is searched over two periods
_ALIASES = 2
#: modes whose sampled bound is at least this fraction of the largest are refined
REFINE_FRACTION = 0.5
#: a spectral radius above 1 + this is unstable (the kernels' A is accurate to about an ulp)
RHO_TOL = 1e-9


@dataclass(frozen=True)
class Transfer:
    """The pieces of ``H_u(nu) = num(w, s) / den(w)`` for a stack of modes (see the module doc)."""

    G: np.ndarray  # (M, n, k): row 0 of the Faddeev-LeVerrier matrices N_j times B
    c: np.ndarray  # (M, n): coefficients of det(w I - D) = w**n + c_1 w**(n-1) + ... + c_n
    samples: np.ndarray  # (k,)
    dt: float

    def subset(self, idx) -> "Transfer":
        """The transfer functions of modes ``idx`` only."""
        return Transfer(G=self.G[idx], c=self.c[idx], samples=self.samples, dt=self.dt)

    @property
    def Gt(self) -> np.ndarray:
        """``G`` transposed to (M, k, n), for ``s @ Gt``."""
        return np.swapaxes(self.G, 1, 2)

    def __call__(self, nu: np.ndarray) -> np.ndarray:
        """``H_u`` at load frequencies ``nu`` of shape ``(M, C)`` (rad/s) -> complex ``(M, C)`` (s**2)."""
        theta = nu * self.dt
        # w = exp(i theta) - 1 without cancellation near theta = 0
        w = -2.0 * np.sin(0.5 * theta) ** 2 + 1j * np.sin(theta)
        s = np.exp(1j * theta[..., None] * self.samples)  # (M, C, k)
        n = self.G.shape[1]
        # (M, C, n): the rows G_j . s, summed over the k samples (no BLAS call per mode)
        g = np.sum(s[..., :, None] * self.Gt[:, None, :, :], axis=-2)
        num = g[..., 0]
        den = np.ones_like(w)
        for j in range(1, n + 1):
            den = den * w + self.c[:, j - 1, None]
            if j < n:
                num = num * w + g[..., j]
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(den == 0, np.inf + 0j, num / np.where(den == 0, 1.0, den))


def transfer(A: np.ndarray, B: np.ndarray, samples, dt: float) -> Transfer:
    """The transfer function of ``y_{n+1} = A y_n + B r_n`` (eq. 10) for stacks ``A (M, n, n)``, ``B (M, n, k)``."""
    M, n, _ = A.shape
    eye = np.eye(n)
    D = A - eye
    N = np.broadcast_to(eye, A.shape).copy()
    G = np.empty((M, n, B.shape[-1]))
    c = np.empty((M, n))
    for j in range(1, n + 1):
        G[:, j - 1, :] = np.einsum("mi,mik->mk", N[:, 0, :], B)
        DN = np.einsum("mij,mjk->mik", D, N)
        c[:, j - 1] = -np.trace(DN, axis1=-2, axis2=-1) / j
        N = DN + c[:, j - 1, None, None] * eye
    return Transfer(G=G, c=c, samples=np.asarray(samples, dtype=float), dt=float(dt))


def startup_error(method, omega, xi, dt: float, lam: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """``eps`` (M,) of the module doc: ``|c_num/c - 1|`` of the principal mode under a unit constant
    force from rest; 0 for an over-damped mode (real principal roots).

    ``c_num`` is fitted exactly to ``u_k - 1/omega**2`` (the static solution, a fixed point of every
    kernel) over ``n`` steps after the first ``n + 2`` (past any start-up and every root-0
    transient; n the number of states) by the pseudo-inverse of the Vandermonde matrix of the roots
    ``lam`` of A (the roots 0 of overwritten states drop out); ``c = (s* / (s - s*)) / omega**2``
    is the amplitude of ``exp(s t)`` in the exact ``u(t)``.
    """
    M, n = lam.shape
    k = np.arange(n + 2, 2 * n + 2)
    N = int(k[-1])
    with np.errstate(over="ignore", invalid="ignore", under="ignore"):
        V = lam[:, None, :] ** k[None, :, None]  # (M, n, n)
        Vp = np.linalg.pinv(V)
    S = exact_exponents(omega, xi, dt)[:, 0] / dt
    lp = np.take_along_axis(lam, idx[:, :1], axis=-1)[:, 0]
    under = (xi < 1.0) & np.all(np.isfinite(V), axis=(1, 2)) & (np.abs(lp.imag) > 0)
    forces = np.ones((N, len(method.samples)))
    _, u, _ = method.integrate(omega, dt, N, forces, u0=np.zeros(M), v0=np.zeros(M), xi=xi)
    u = np.asarray(u, dtype=float).reshape(N + 1, M)[k] - 1.0 / omega**2
    c_num = np.einsum("mij,jm->mi", Vp, u.astype(complex))
    c_num = np.take_along_axis(c_num, idx[:, :1], axis=-1)[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        c = (np.conj(S) / (S - np.conj(S))) / omega**2
        e = np.abs(c_num / c - 1.0)
    return np.where(under, np.where(np.isfinite(e), e, np.inf), 0.0)


def exact_factor(omega, xi, nu):
    """``1 / H_u*`` of eq. (25): ``omega**2 - nu**2 + 2 i xi omega nu`` (rad**2/s**2)."""
    return omega**2 - nu**2 + 2j * xi * omega * nu


def steady_error(T: Transfer, omega, xi, nu) -> np.ndarray:
    """``|H_u / H_u* - 1|`` at ``nu (M, C)`` for modes ``omega, xi (M,)``; inf on a numerical pole."""
    om = omega[:, None]
    with np.errstate(invalid="ignore", over="ignore"):
        e = np.abs(T(nu) * exact_factor(om, xi[:, None], nu) - 1.0)
    return np.where(np.isnan(e), np.inf, e)


def exact_exponents(omega, xi, dt):
    """``s dt`` of the two exact roots (M, 2): under-damped a conjugate pair (+ imaginary part first)."""
    root = np.sqrt(xi.astype(complex) ** 2 - 1.0)
    Om = omega * dt
    return np.stack([(-xi + root) * Om, (-xi - root) * Om], axis=-1)


def principal(lam: np.ndarray, S: np.ndarray) -> np.ndarray:
    """Index (M, 2) of the eigenvalue of A closest to each exact ``exp(S)``."""
    mu = np.exp(S)
    return np.argmin(np.abs(lam[:, None, :] - mu[:, :, None]), axis=-1)


def _cexpm1_abs(x: np.ndarray) -> np.ndarray:
    """``|exp(x) - 1|`` for complex x, accurate for small |x|."""
    with np.errstate(over="ignore", invalid="ignore"):
        return np.abs(np.expm1(x))


def drift_function(lam_p: np.ndarray, S: np.ndarray):
    """``f(m) = |lambda**m - exp(S)**m|`` (vectorised over the leading axes; m on a trailing axis).

    ``= exp(m Re S) |expm1(m (log lambda - S))|``: the free vibration's error
    after m steps relative to its initial amplitude, phase and amplitude together.
    At the steps m (integers) any branch of the logarithm gives the same value; the
    one nearest ``S`` (the phase error in (-pi, pi]) is taken, so that a root whose
    angle has passed pi (a step of more than half a period, Omega > pi for a
    high-order method) is not read as a phase error of 2 pi.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        delta = np.log(lam_p.astype(complex)) - S
        delta = delta - 2j * np.pi * np.round(delta.imag / (2.0 * np.pi))
    c = -S.real

    def f(m):
        with np.errstate(over="ignore", invalid="ignore", under="ignore"):
            v = np.exp(-c[..., None] * m) * _cexpm1_abs(m * delta[..., None])
        return np.where(np.isnan(v), np.inf, v)

    return f, c


def drift_samples(f, c: np.ndarray, n_steps: float):
    """``f`` on a geometric grid of m in ``[1, n_steps]`` plus the decay time ``1/(-Re S)`` (where the
    drift's linear growth meets the decay): the sampled maximum, its m, and its bracket in log m."""
    N = max(float(n_steps), 1.0)
    grid = np.geomspace(1.0, N, 25) if N > 1 else np.array([1.0])
    with np.errstate(divide="ignore"):
        tau = np.where(c > 0, 1.0 / np.where(c > 0, c, 1.0), N)
    ms = np.concatenate([np.broadcast_to(grid, c.shape + grid.shape), np.clip(tau, 1.0, N)[..., None]], axis=-1)
    ms = np.sort(ms, axis=-1)
    return _sampled_max(f(ms), np.log(ms))


def _sampled_max(vals, pts):
    """Largest of ``vals`` along the last axis: (value, point, bracket low, bracket high).

    The bracket is the nearest distinct points on either side (points may repeat)."""
    i = np.argmax(vals, axis=-1)[..., None]
    best = np.take_along_axis(vals, i, -1)[..., 0]
    at = np.take_along_axis(pts, i, -1)[..., 0]
    below = np.where(pts < at[..., None], pts, -np.inf).max(axis=-1)
    above = np.where(pts > at[..., None], pts, np.inf).min(axis=-1)
    lo = np.where(np.isfinite(below), below, at)
    hi = np.where(np.isfinite(above), above, at)
    return best, at, lo, hi


def _zoom(fun, lo, hi, best_x, best_v):
    """Refine a sampled maximum inside its bracket ``[lo, hi]`` (vectorised): ``_ROUNDS`` rounds of
    ``_POINTS`` points, each round keeping the best point's neighbours; (argmax, max), never below the sample."""
    x, v = np.asarray(best_x, dtype=float).copy(), np.asarray(best_v, dtype=float).copy()
    a, b = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    t = np.linspace(0.0, 1.0, _POINTS)
    for _ in range(_ROUNDS):
        pts = a[..., None] + (b - a)[..., None] * t
        vals = fun(pts)
        k = np.argmax(vals, axis=-1)
        vk = np.take_along_axis(vals, k[..., None], -1)[..., 0]
        xk = np.take_along_axis(pts, k[..., None], -1)[..., 0]
        take = vk > v
        x, v = np.where(take, xk, x), np.where(take, vk, v)
        a = np.take_along_axis(pts, np.maximum(k - 1, 0)[..., None], -1)[..., 0]
        b = np.take_along_axis(pts, np.minimum(k + 1, _POINTS - 1)[..., None], -1)[..., 0]
    return x, v


def resonant(omega, xi, load) -> np.ndarray:
    """Modes whose exact resonance is in the load band: ``|nu - omega| <= xi omega`` for some ``nu`` in it.

    The half-power band of the damped resonance (``xi < 1``) reaches the load band:
    the load excites the physical resonance, and the numerical peak near it is
    that resonance reproduced (judged by the steady-state error), not a spurious one.
    """
    lo, hi = load
    under = xi < 1.0
    return under & (omega * (1.0 + xi) >= lo) & (omega * (1.0 - xi) <= hi)


@dataclass
class StepErrors:
    """Errors of one method at one step, per mode (arrays of shape (M,))."""

    dt: float
    omega: np.ndarray
    xi: np.ndarray
    rho: np.ndarray  # spectral radius of A
    steady: np.ndarray  # largest |H_u/H_u* - 1| over the load band
    steady_nu: np.ndarray  # the load frequency where it is (rad/s)
    transient: np.ndarray  # largest free-vibration error over the duration
    transient_time: np.ndarray  # the time where it is (s)
    natural: np.ndarray  # numerical natural frequency arg(lambda)/dt of the principal root (nan: over-damped)
    refused: np.ndarray  # a spurious resonance in the load band (see resonant())
    unresolved: bool  # the load band reaches beyond the frequencies the search covers (nu dt >= 4 pi)

    @property
    def total(self) -> np.ndarray:
        return self.steady + self.transient

    @property
    def stable(self) -> bool:
        return bool(np.all(self.rho <= 1.0 + RHO_TOL))

    @property
    def feasible_modes(self) -> bool:
        return self.stable and not bool(np.any(self.refused)) and not self.unresolved

    @property
    def error(self) -> float:
        """The response error bound: max over modes of steady + transient; inf if unstable or refused."""
        if not self.feasible_modes:
            return np.inf
        e = float(np.max(self.total))
        return e if np.isfinite(e) else np.inf

    @property
    def worst(self) -> int:
        t = np.where(np.isfinite(self.total), self.total, np.finfo(float).max)
        return int(np.argmax(t))


def _band_grid(load) -> np.ndarray:
    lo, hi = load
    if lo > 0 and hi / lo > 1.5:
        return np.geomspace(lo, hi, _GRID)
    return np.linspace(lo, hi, _GRID)


def step_errors(method, omega, xi, dt: float, load, duration: float) -> StepErrors:
    """All errors of ``method`` at step ``dt`` for modes ``omega``, ``xi`` (M,) and the load band.

    The load frequencies searched per mode are a grid over the band plus every
    numerical resonance ``(arg(lambda) + 2 pi k)/dt`` of every root of A inside it
    (``k = 0, 1``), each with points at fixed multiples of its half-width
    ``-log|lambda| / dt``, plus the mode's own frequency. A peak of the transfer
    function sits where ``exp(i nu dt)`` comes nearest a root of A, so this
    finds it wherever it is, however narrow (a grid alone would not). The
    modes whose sampled bound is within a factor :data:`REFINE_FRACTION` of the
    largest are then refined (the steady state's and the drift's maxima between
    their neighbouring samples); a sampled maximum is within a few per cent of
    the true one, so no other mode can hold the largest bound.
    """
    omega = np.asarray(omega, dtype=float)
    xi = np.broadcast_to(np.asarray(xi, dtype=float), omega.shape).copy()
    lo, hi = load
    M = omega.size
    Om = omega * dt
    # the difference form (history states as backward differences over dt**k): similar to A, with
    # the same transfer function of u, and its principal roots well conditioned also for a step
    # that reads only earlier displacements (in those states, a companion block's near-double root)
    A, B = (np.asarray(x, dtype=float) for x in method.difference_form(Om, dt, xi))
    lam = np.linalg.eigvals(A)
    rho = np.max(np.abs(lam), axis=-1)
    # free vibration: principal roots (one per exact root; a conjugate pair gives the same drift twice)
    S = exact_exponents(omega, xi, dt)
    if np.all(xi < 1.0):
        S = S[:, :1]
    idx = principal(lam, S)
    lam_p = np.take_along_axis(lam, idx, axis=-1)
    fd, c = drift_function(lam_p, S)
    d_best, d_at, d_lo, d_hi = drift_samples(fd, c, duration / dt)
    under = xi < 1.0
    natural = np.where(under, np.abs(np.angle(lam_p[:, 0])) / dt, np.nan)
    refused = under & ~resonant(omega, xi, load) & (natural >= lo) & (natural <= hi)
    unresolved = hi * dt >= 2.0 * np.pi * _ALIASES
    # steady state: the candidate load frequencies (columns no mode has inside the band are dropped)
    T = transfer(A, B, method.samples, dt)
    theta = np.mod(np.angle(lam), 2.0 * np.pi)  # (M, n)
    poles = np.concatenate([(theta + 2.0 * np.pi * j) / dt for j in range(_ALIASES)], axis=-1)
    with np.errstate(divide="ignore"):
        width = -np.log(np.abs(lam)) / dt
    width = np.concatenate([width] * _ALIASES, axis=-1)
    width = np.maximum(np.where(np.isfinite(width), width, hi - lo), 1e-12 * np.maximum(poles, 1.0))
    local = poles[..., None] + width[..., None] * np.concatenate([[0.0], _OFFSETS])
    near = np.any((local >= lo) & (local <= hi), axis=(0, 2))  # poles (columns) inside the band somewhere
    local = local[:, near, :].reshape(M, -1)
    cand = np.concatenate([np.broadcast_to(_band_grid(load), (M, _GRID)), omega[:, None], local], axis=-1)
    cand = np.sort(np.clip(cand, lo, hi), axis=-1)
    s_best, s_at, s_lo, s_hi = _sampled_max(steady_error(T, omega, xi, cand), cand)
    # refinement of the modes that can hold the largest bound
    d_all = np.max(d_best, axis=-1)
    total = s_best + d_all
    top = np.max(np.where(np.isfinite(total), total, 0.0))
    sel = np.flatnonzero(np.isfinite(total) & (total >= REFINE_FRACTION * top))
    steady, steady_nu = s_best.copy(), s_at.copy()
    if sel.size:
        Ts = T.subset(sel)
        x, v = _zoom(lambda x: steady_error(Ts, omega[sel], xi[sel], x), s_lo[sel], s_hi[sel], s_at[sel], s_best[sel])
        steady[sel], steady_nu[sel] = v, x
        fs, _ = drift_function(lam_p[sel], S[sel])
        x, v = _zoom(lambda x: fs(np.exp(x)), d_lo[sel], d_hi[sel], d_at[sel], d_best[sel])
        d_best[sel], d_at[sel] = v, x
    k = np.argmax(d_best, axis=-1)[:, None]
    # the start-up relative to the free vibration each harmonic of the band excites (module doc)
    nus = _band_grid(load)[None, :]
    sb = np.conj(S[:, :1]) / dt
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.abs(exact_factor(omega[:, None], xi[:, None], nus)) / (omega[:, None] * np.abs(sb - 1j * nus))
    eps = startup_error(method, omega, xi, dt, lam, idx) * np.max(ratio, axis=-1)
    transient = (1.0 + eps) * np.take_along_axis(d_best, k, -1)[:, 0] + eps
    transient_time = np.exp(np.take_along_axis(d_at, k, -1)[:, 0]) * dt
    if unresolved:
        steady = np.full(M, np.inf)
    return StepErrors(
        dt=float(dt), omega=omega, xi=xi, rho=rho, steady=steady, steady_nu=steady_nu,
        transient=transient, transient_time=transient_time, natural=natural, refused=refused,
        unresolved=bool(unresolved),
    )
