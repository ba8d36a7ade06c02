"""Numeric facts of amplification matrices A (eq. 10): the spectral radius and the Jury stability test.

The run side's one spectral radius: the stability figure, the damping cases
and any other check that reads ``rho(A)`` off a kernel's ``amplification``
take it from here. (The derive side computes ``rho(A)`` exactly in
``postint.symbolic.analysis``; the generated runtime has its own copy, since
the kernels import numpy only.)
"""

from __future__ import annotations

import numpy as np

EPS = float(np.finfo(float).eps)


def spectral_radius(A) -> np.ndarray:
    """``rho(A) = max |lambda_i(A)|`` of a stack of square matrices.

    Parameters
    ----------
    A : array_like, shape (..., n, n)

    Returns
    -------
    ndarray, shape (...): dimensionless.
    """
    return np.max(np.abs(np.linalg.eigvals(np.asarray(A, dtype=float))), axis=-1)


def kernel_spectral_radius(kern, Omega, **params) -> np.ndarray:
    """``rho(A(Omega))`` of a kernel's undamped amplification matrix (``dt = 1``) at each ``Omega``.

    Parameters
    ----------
    kern : a kernel module (``postint_kernels.<method>``).
    Omega : array_like, ``omega dt`` (dimensionless).
    **params : the method's parameters.
    """
    return spectral_radius(kern.amplification(np.asarray(Omega, dtype=float), 1.0, **params))


def jury_stable(A) -> np.ndarray:
    """Stability of ``y -> A y`` (all eigenvalues in the closed unit disk), per matrix of a stack.

    For 2x2 matrices the Jury conditions ``|det A| <= 1``, ``|tr A| <= 1 + det A``:
    unlike ``rho(A) <= 1`` from rounded eigenvalues, they stay reliable where the
    eigenvalues are near-defective (a double root on the unit circle moves by
    sqrt(eps) under rounding, its trace and determinant by eps). For larger
    matrices (three states) the rounded eigenvalues, with a margin of
    ``8 sqrt(eps)`` for that same sqrt(eps) displacement of a near-defective pair.

    Parameters
    ----------
    A : array_like, shape (..., n, n)

    Returns
    -------
    ndarray of bool, shape (...).
    """
    A = np.asarray(A, dtype=float)
    if A.ndim < 2 or A.shape[-1] != A.shape[-2]:
        raise ValueError(f"A must have shape (..., n, n), got {A.shape}")
    if A.shape[-1] != 2:
        return spectral_radius(A) <= 1 + 8 * np.sqrt(EPS)
    tr = np.trace(A, axis1=-2, axis2=-1)
    det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
    tol = 8 * EPS  # rounding of the entries (a few ulp) and of tr and det
    return (np.abs(det) <= 1 + tol) & (np.abs(tr) <= 1 + det + tol)
