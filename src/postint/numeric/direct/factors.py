"""One matrix factored once (diagonal, Cholesky, sparse LDL^T or LU, dense LU), refused when
singular for float64."""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from postint.numeric.direct.checks import _diagonal, _is_sparse

#: a dense matrix whose reciprocal condition number is below this is singular for float64
RCOND_MIN = 1e-15


class _Factor:
    """One matrix factored once: ``solve(b)``."""

    def __init__(self, A, label: str, symmetric: bool):
        self.label = label
        self.kind = ""
        d = _diagonal(A)
        if d is not None:
            if np.any(d == 0):
                raise ValueError(f"the {label} is singular (a zero on its diagonal)")
            self.inv = 1.0 / d
            self.kind = "diagonal"
            return
        if _is_sparse(A):
            A = scipy.sparse.csc_matrix(A)
            self.lu = None
            if symmetric:
                # symmetric ordering, diagonal pivots: the LDL^T of a matrix whose Hermitian part is
                # positive definite (every effective matrix with M SPD and C, K positive semidefinite)
                try:
                    lu = scipy.sparse.linalg.splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                                                  options={"SymmetricMode": True})
                    if np.array_equal(lu.perm_r, lu.perm_c) and np.all(np.real(lu.U.diagonal()) > 0):
                        self.lu = lu
                except RuntimeError:
                    pass  # singular without pivoting: try with it below
            if self.lu is None:
                try:
                    self.lu = scipy.sparse.linalg.splu(A)
                except RuntimeError as exc:
                    raise ValueError(f"the {label} is singular ({exc})") from None
            self.kind = "splu"
            return
        if symmetric and not np.iscomplexobj(A):
            try:
                self.cho = scipy.linalg.cho_factor(A, lower=True, check_finite=False)
                if np.min(np.abs(np.diag(self.cho[0]))) ** 2 > RCOND_MIN * np.max(np.abs(np.diag(A))):
                    self.kind = "cholesky"
                    return
            except np.linalg.LinAlgError:
                pass  # not positive definite: LU below
        lu, piv = scipy.linalg.lu_factor(A, check_finite=False)
        norm = np.linalg.norm(A, 1)
        rcond = _rcond(lu, norm, np.iscomplexobj(A))
        if not rcond > RCOND_MIN:
            raise ValueError(f"the {label} is singular (reciprocal condition number {rcond:.3g})")
        self.lu_dense = (lu, piv)
        self.kind = "lu"

    def solve(self, b):
        if self.kind == "diagonal":
            return self.inv * b
        if self.kind == "splu":
            return self.lu.solve(b)
        if self.kind == "cholesky":
            return scipy.linalg.cho_solve(self.cho, b, check_finite=False)
        return scipy.linalg.lu_solve(self.lu_dense, b, check_finite=False)


def _rcond(lu, norm: float, complex_: bool) -> float:
    gecon = scipy.linalg.get_lapack_funcs("gecon", (lu,))
    rcond, info = gecon(lu, norm, norm="1")
    return float(rcond) if info == 0 else 0.0


