"""Multi-degree-of-freedom systems by modal decomposition (section 2, eqs. 1-6).

``M u'' + C u' + K u = f(t)`` (eq. 1) with proportional damping decouples, in
the M-orthonormal modes ``phi`` of ``K phi = M phi diag(omega**2)``, into the
modal problems ``q'' + 2 xi omega q' + omega**2 q = phi^T f`` (eq. 4) with
``u = phi q``. Every mode is advanced by one call of a generated kernel
(``postint_kernels.<method>.integrate``) with the vector of modal frequencies;
rigid-body modes (``omega = 0``) are advanced like any other.

This module belongs to the run flow: it imports scipy and the generated
kernels, never sympy.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.linalg

# public here: postint.mdof.solve_direct (direct integration with any damping, the methods' matrix
# forms), mdof.kernel and mdof.available_methods (the kernel loader)
from postint.numeric.direct import solve_direct
from postint.numeric.direct.checks import SYMMETRY_RTOL, _check_step, _is_sparse, _matrix
from postint.numeric.kernels import available_methods, kernel, real_array, vector

#: an eigenvalue of (K, M) below this times n * eps * max|lambda| is zero: the
#: absolute rounding error of the generalised eigensolver is of that size
RIGID_FACTOR = 16.0
#: largest modal coupling ``|phi_i^T C phi_j|`` (relative to the largest modal
#: damping) that counts as rounding; rounding in ``phi^T C phi`` is about
#: n * eps * cond(phi), so 1e-8 covers cond(phi) up to ~1e6 while any physical
#: non-proportional coupling is orders of magnitude larger
PROPORTIONAL_RTOL = 1e-8
#: eigenvalues closer than this (relative) form one degenerate eigenspace,
#: inside which the modes are rotated to diagonalise C
DEGENERATE_RTOL = 1e-9


@dataclass(frozen=True)
class Modes:
    """The modal decomposition of ``(M, K)`` with its damping.

    Attributes
    ----------
    omega : ndarray, shape (n_modes,)
        Natural frequencies (rad/s), ascending; exactly 0 for rigid-body modes.
    phi : ndarray, shape (n_dof, n_modes)
        Mode shapes, M-orthonormal: ``phi.T @ M @ phi = I``.
    xi : ndarray, shape (n_modes,)
        Modal damping ratios (eq. 4), >= 0.
    """

    omega: np.ndarray
    phi: np.ndarray
    xi: np.ndarray


def _square(name: str, X, n: int | None = None) -> np.ndarray:
    """A real, finite, symmetric square matrix as a dense array (symmetrised), or a TypeError /
    ValueError naming it; the checks are :func:`postint.numeric.direct.checks._matrix`'s."""
    A = _matrix(name, X, n)
    if _is_sparse(A):
        A = A.toarray()
    scale = np.max(np.abs(A))
    asym = np.max(np.abs(A - A.T))
    if asym > SYMMETRY_RTOL * scale:
        raise ValueError(f"{name} must be symmetric (largest |{name} - {name}.T| = {asym:.3g}, max |{name}| = {scale:.3g})")
    return (A + A.T) / 2

def _nonnegative_real(name: str, x) -> float:
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(x).__name__}")
    x = float(x)
    if not np.isfinite(x) or x < 0:
        raise ValueError(f"{name} must be finite and >= 0, got {x!r}")
    return x


def modal_decomposition(M, K, *, C=None, rayleigh=None) -> Modes:
    """Modes, frequencies and damping ratios of ``M u'' + C u' + K u = f`` (eqs. 1-4).

    Parameters
    ----------
    M : array_like, shape (n, n)
        Mass matrix: symmetric positive definite.
    K : array_like, shape (n, n)
        Stiffness matrix: symmetric positive semidefinite (rigid-body modes allowed).
    C : array_like, shape (n, n), optional
        Damping matrix of proportional form: symmetric, positive semidefinite and
        diagonalised by the modes of ``(M, K)`` (e.g. ``a0 M + a1 K``).
    rayleigh : (a0, a1), optional
        Rayleigh coefficients, ``C = a0 M + a1 K``, i.e.
        ``xi_i = a0 / (2 omega_i) + a1 omega_i / 2``. At most one of ``C``, ``rayleigh``.

    Returns
    -------
    Modes
        ``omega`` (rad/s, ascending), ``phi`` (M-orthonormal), ``xi``.

    Raises
    ------
    ValueError, TypeError
        With the offending parameter's name: shapes, symmetry, definiteness,
        non-proportional ``C``, damping on a rigid-body mode (``xi`` would be
        infinite: the modal equation ``q'' + c q' = f`` has no finite ``xi``).
    """
    M = _square("M", M)
    n = M.shape[0]
    K = _square("K", K, n)
    if C is not None and rayleigh is not None:
        raise ValueError("give either C or rayleigh, not both")
    try:
        scipy.linalg.cholesky(M, lower=True)
    except np.linalg.LinAlgError:
        raise ValueError("M must be positive definite") from None

    lam, phi = scipy.linalg.eigh(K, M)
    lam_scale = float(np.max(np.abs(lam)))
    lam_tol = RIGID_FACTOR * n * np.finfo(float).eps * lam_scale
    if np.any(lam < -lam_tol):
        raise ValueError(f"K must be positive semidefinite (eigenvalue {lam.min():.6g} of (K, M) < 0)")
    lam = np.where(lam <= lam_tol, 0.0, lam)
    omega = np.sqrt(lam)
    rigid = omega == 0.0

    if rayleigh is not None:
        try:
            a0, a1 = rayleigh
        except (TypeError, ValueError):
            raise TypeError("rayleigh must be a pair (a0, a1)") from None
        a0 = _nonnegative_real("rayleigh a0", a0)
        a1 = _nonnegative_real("rayleigh a1", a1)
        if a0 > 0 and np.any(rigid):
            raise ValueError(
                "rayleigh a0 > 0 damps a rigid-body mode (omega = 0): its damping ratio "
                "a0/(2 omega) is infinite and the kernels' xi cannot represent it"
            )
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = np.where(rigid, 0.0, a0 / (2 * np.where(rigid, 1.0, omega)) + a1 * omega / 2)
    elif C is not None:
        C = _square("C", C, n)
        phi = _align_degenerate(lam, phi, C)
        Cm = phi.T @ C @ phi
        c = np.diag(Cm).copy()
        c_scale = float(np.max(np.abs(c))) if c.size else 0.0
        off = Cm - np.diag(c)
        coupling = float(np.max(np.abs(off))) if n > 1 else 0.0
        if coupling > PROPORTIONAL_RTOL * max(c_scale, np.finfo(float).tiny):
            i, j = np.unravel_index(np.argmax(np.abs(off)), off.shape)
            raise ValueError(
                "C is not proportional: the modes of (M, K) do not diagonalise it "
                f"(|phi_{i}^T C phi_{j}| = {coupling:.3g} against max modal damping {c_scale:.3g}); "
                "modal decomposition needs proportional damping (eq. 4)"
            )
        c_tol = RIGID_FACTOR * n * np.finfo(float).eps * max(c_scale, 0.0)
        if np.any(c < -c_tol):
            raise ValueError(f"C must be positive semidefinite (modal damping {c.min():.6g} < 0)")
        c = np.where(np.abs(c) <= c_tol, 0.0, c)
        if np.any(rigid & (c > 0)):
            raise ValueError(
                "C damps a rigid-body mode (omega = 0): its damping ratio c/(2 omega) is "
                "infinite and the kernels' xi cannot represent it"
            )
        xi = np.where(rigid, 0.0, c / (2 * np.where(rigid, 1.0, omega)))
    else:
        xi = np.zeros(n)
    if not np.all(np.isfinite(xi)):
        raise ValueError("the damping gives a non-finite modal damping ratio xi")
    return Modes(omega=omega, phi=phi, xi=xi)


def _align_degenerate(lam: np.ndarray, phi: np.ndarray, C: np.ndarray) -> np.ndarray:
    """Rotate the modes inside each degenerate eigenspace so that they diagonalise C.

    A repeated frequency leaves the modes' basis free; a proportional C is
    diagonal only in one choice of it.
    """
    n = lam.size
    scale = max(float(np.max(np.abs(lam))), np.finfo(float).tiny)
    phi = phi.copy()
    i = 0
    while i < n:
        j = i + 1
        while j < n and abs(lam[j] - lam[i]) <= DEGENERATE_RTOL * scale:
            j += 1
        if j - i > 1:
            block = phi[:, i:j]
            _, Q = np.linalg.eigh(block.T @ C @ block)
            phi[:, i:j] = block @ Q
        i = j
    return phi


def _initial(name: str, x, M: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Modal initial values ``phi^T M x`` of a physical vector (or scalar, every DOF)."""
    return phi.T @ (M @ vector(name, x, M.shape[0]))


def _modal_load(load, phi: np.ndarray, n_steps: int, n_samples: int) -> Callable | np.ndarray:
    """The modal load ``phi^T f`` in a form the kernels take (callable or samples)."""
    n = phi.shape[0]
    if load is None:
        return lambda t: np.zeros(np.shape(t))
    if callable(load):

        def modal(t):
            t = np.asarray(t, dtype=float)
            try:
                f = np.asarray(load(t), dtype=float)
            except (TypeError, ValueError) as exc:
                raise TypeError(
                    f"load must be a vectorised callable: load(t) for an array t of shape {t.shape} "
                    f"must return shape {t.shape + (n,)} ({exc})"
                ) from exc
            if n == 1 and f.shape == t.shape:
                f = f[..., None]
            if f.shape != t.shape + (n,):
                raise ValueError(
                    f"load(t) must return shape t.shape + (n_dof,) = {t.shape + (n,)}, got {f.shape}"
                )
            if not np.all(np.isfinite(f)):
                raise ValueError("load(t) returned non-finite values (NaN or inf)")
            return f @ phi

        return modal
    r = real_array(load, "load must be a callable or an array of samples",
                   "load must be a callable or an array of real samples")
    if n == 1 and r.shape == (n_steps, n_samples):
        r = r[..., None]
    if r.shape != (n_steps, n_samples, n):
        raise ValueError(
            f"load samples must have shape (n_steps, len(SAMPLES), n_dof) = {(n_steps, n_samples, n)}, got {r.shape}"
        )
    if not np.all(np.isfinite(r)):
        raise ValueError("load samples have non-finite entries (NaN or inf)")
    return r @ phi


def solve_modal(
    M,
    K,
    *,
    load=None,
    dt: float,
    n_steps: int,
    C=None,
    rayleigh=None,
    method="pi3",
    u0=None,
    v0=None,
    **method_params,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Solve ``M u'' + C u' + K u = f(t)`` (eqs. 1-3) by modal decomposition.

    Every mode (eq. 4) is advanced by ``postint_kernels.<method>.integrate``,
    one call for all modes, and the physical response is ``u = phi q``.

    Parameters
    ----------
    M, K : array_like, shape (n_dof, n_dof)
        Mass (symmetric positive definite) and stiffness (symmetric positive
        semidefinite; rigid-body modes allowed) matrices.
    load : callable or array_like, optional
        The load vector ``f`` (force units). A callable ``f(t)`` vectorised over
        an array of times (s), returning ``t.shape + (n_dof,)``; or samples of
        shape ``(n_steps, len(SAMPLES), n_dof)`` at ``t_n + SAMPLES*dt`` (eqs. 14, 24).
        None: free vibration.
    dt : float
        Step size (s), > 0.
    n_steps : int
        Number of steps, >= 0.
    C : array_like, shape (n_dof, n_dof), optional
        Proportional damping matrix (diagonalised by the modes).
    rayleigh : (a0, a1), optional
        Rayleigh damping ``C = a0 M + a1 K``: ``xi_i = a0/(2 omega_i) + a1 omega_i/2``.
    method : str or module
        Kernel module of ``postint_kernels`` (``"pi3"``, ``"trapezoidal"``, ...),
        by name or the module itself.
    u0, v0 : array_like, shape (n_dof,) or scalar, optional
        Initial displacements and velocities (eqs. 2-3); default 0.
    **method_params
        Passed to the kernel (``beta``, ``gamma`` for ``newmark``).

    Returns
    -------
    t : ndarray, shape (n_steps + 1,)
        Times (s).
    u, v : ndarray, shape (n_steps + 1, n_dof)
        Physical displacements and velocities.

    Raises
    ------
    ValueError, TypeError
        Bad input, with the parameter's name (``M``, ``K``, ``C``, ``rayleigh``,
        ``load``, ``dt``, ``n_steps``, ``method``, ``u0``, ``v0``).
    """
    dt, n_steps = _check_step(dt, n_steps)
    mod = kernel(method)
    modes = modal_decomposition(M, K, C=C, rayleigh=rayleigh)
    Mf = _square("M", M)
    q0 = _initial("u0", u0, Mf, modes.phi)
    p0 = _initial("v0", v0, Mf, modes.phi)
    force = _modal_load(load, modes.phi, n_steps, len(mod.SAMPLES))
    t, q, p = mod.integrate(modes.omega, dt, n_steps, force, u0=q0, v0=p0, xi=modes.xi, **method_params)
    q = np.asarray(q).reshape(n_steps + 1, -1)
    p = np.asarray(p).reshape(n_steps + 1, -1)
    return np.asarray(t), q @ modes.phi.T, p @ modes.phi.T

