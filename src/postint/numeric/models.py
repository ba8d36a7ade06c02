"""Structural models and their first-order form (section 2, eq. 1).

- :func:`chain`: the mass and stiffness matrices of a fixed-free spring-mass
  chain (a shear building is a chain of equal storeys).
- :func:`first_order`: ``M u'' + C u' + K u = F s(t)`` as ``y' = J y + g s(t)``,
  ``y = [u, v]``, in floats or in ``dps``-digit mpmath (the high-precision
  references).
"""

from __future__ import annotations

import numpy as np


def chain(springs, masses) -> tuple[np.ndarray, np.ndarray]:
    """A fixed-free spring-mass chain: spring ``i`` joins mass ``i - 1`` (the ground for ``i = 0``) to mass ``i``.

    Parameters
    ----------
    springs : array_like, shape (n,), N/m (``springs[0] = 0`` gives a free-free chain).
    masses : array_like, shape (n,), kg.

    Returns
    -------
    (M, K) : ndarrays, shape (n, n).
    """
    k = np.asarray(springs, dtype=float)
    m = np.asarray(masses, dtype=float)
    if k.shape != m.shape or k.ndim != 1:
        raise ValueError(f"springs and masses must be 1-D of the same length, got {k.shape} and {m.shape}")
    n = m.size
    K = np.zeros((n, n))
    for i, ki in enumerate(k):
        K[i, i] += ki
        if i > 0:
            K[i - 1, i - 1] += ki
            K[i - 1, i] -= ki
            K[i, i - 1] -= ki
    return np.diag(m), K


def first_order(M, K, C=None, F=None, *, dps: int | None = None):
    """The first-order form ``y' = J y + g s(t)`` of ``M u'' + C u' + K u = F s(t)``, ``y = [u, v]``.

    Parameters
    ----------
    M, K, C : array_like, shape (n, n); ``C`` None for no damping.
    F : array_like, shape (n,), the load's spatial distribution (N); None for none.
    dps : None for float ndarrays; an int for mpmath matrices computed with
        ``dps`` digits (``M^-1`` included), for references independent of LAPACK.

    Returns
    -------
    J : shape (2n, 2n), ``[[0, I], [-M^-1 K, -M^-1 C]]`` (1/s and 1/s**2 blocks).
    g : shape (2n,), ``[0, M^-1 F]``.
    """
    M = np.asarray(M, dtype=float)
    n = M.shape[0]
    K = np.asarray(K, dtype=float)
    C = np.zeros((n, n)) if C is None else np.asarray(C, dtype=float)
    F = np.zeros(n) if F is None else np.asarray(F, dtype=float).reshape(n)
    if dps is None:
        return _fill(n, np.linalg.inv(M), K, C, F, np.zeros((2 * n, 2 * n)), np.zeros(2 * n), np.asarray)
    import mpmath as mp

    with mp.workdps(dps):
        return _fill(n, mp.inverse(mp.matrix(M.tolist())), K, C, F, mp.zeros(2 * n, 2 * n), mp.zeros(2 * n, 1),
                     lambda X: mp.matrix(np.reshape(X, (n, -1)).tolist()))


def _fill(n, Mi, K, C, F, J, g, matrix):
    """``J``, ``g`` of :func:`first_order` filled in place, in the arithmetic of ``Mi`` and ``matrix``."""
    MK, MC, MF = Mi @ matrix(K), Mi @ matrix(C), Mi @ matrix(F)
    for i in range(n):
        J[i, n + i] = 1
        for j in range(n):
            J[n + i, j] = -MK[i, j]
            J[n + i, n + j] = -MC[i, j]
        g[n + i] = MF[i]
    return J, g
