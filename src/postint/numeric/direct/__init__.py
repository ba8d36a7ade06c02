"""Direct integration of ``M u'' + C u' + K u = p(t)`` (eq. 1) with any damping, by each method's matrix form.

:func:`solve_direct` integrates the full system, dense or ``scipy.sparse``,
with any ``C`` (proportional or not: discrete dampers, isolation, soil), by
the step equations the derivation gives for matrices. A method's kernel module
carries them as ``MATRIX_FORM`` (:mod:`postint.symbolic.matrix_form`, written
by ``make derive``): every row of the step is

    sum_z (a M + b dt C + c dt**2 K) z = sum_y (a M + b dt C + c dt**2 K) y + sum_i d dt**2 p_i

in the scaled states (``u``, ``dt v``, ``dt**2 a``), with exact coefficients,
and a plan, derived exactly, of how to solve it:

- kinematic relations (rows with ``M`` alone: Newmark's updates, the
  trapezoidal rule's ``u_{n+1} = u_n + dt (v_n + v_{n+1})/2``) were eliminated
  by substitution: no solve;
- what remains is a sequence of blocks, each solved with a matrix factored
  once, before the first step: an effective matrix ``a M + b dt C + c dt**2 K``
  (``M + dt C/2 + dt**2 K/4`` for the trapezoidal rule; generalized-alpha's
  ``(1 - alpha_m) M + (1 - alpha_f) gamma dt C + (1 - alpha_f) beta dt**2 K``),
  or ``M`` alone (a method of state ``(u, v)`` that needs the acceleration);
- PI3's two coupled blocks ``(u_{n+1}, v_{n+1})`` are, exactly, the (2,2) Pade
  step ``Q(dt F) y_{n+1} = P(dt F) y_n + loads`` of the first-order operator
  ``F = [[0, I], [-M^-1 K, -M^-1 C]]`` with ``Q(z) = 1 - z/2 + z**2/12``, whose
  roots are complex conjugate: ``Q(z) = (1 - theta z)(1 - conj(theta) z)``,
  ``theta = (3 + i sqrt(3))/12``. By partial fractions the step is one complex
  ``N x N`` solve with ``M + theta dt C + theta**2 dt**2 K``, factored once:
  ``u = Im(theta w)/Im(theta)``, ``dt v = Im(w)/Im(theta)`` (the conjugate
  factor's solve is the conjugate of this one for real data). The complex
  factor has the sparsity of the real effective matrix, so a PI3 step costs one
  complex solve (about twice a real one: twice the bytes) and twice the
  right-hand-side products of a trapezoidal step, instead of the solve of the
  coupled ``2N`` system (four times the factor's entries). ``coupled=True``
  solves that ``2N`` system instead (sparse LU, each degree of freedom's
  unknowns adjacent), for comparison.

- A Pade-type method (producer ``pade``: ``pade_33``, ``pade_44``, the mixed members) is
  solved from its record's ``rational_step``, ``Q(dt F) y_{n+1} = P(dt F) y_n + loads``, by
  stages, one per real factor of ``Q`` (a complex pair of roots or a real root): each stage is
  ``N_k(dt F) D_k(dt F)^-1`` with the loads' share, one complex (or real) ``N x N`` solve with
  ``M + theta dt C + theta**2 dt**2 K`` (``theta = 1/z_k``), no ``M^-1`` anywhere; ``[M/M]``
  takes ``M/2`` complex solves a step (one real more for odd ``M``) where the matrix form's plan
  solves ``M`` ``M``-systems and a coupled ``M N`` system. For ``[M/M]`` every stage is
  all-pass on the imaginary axis, so the step stays at round-off on stiff steps, where the
  plan's Horner scheme applies ``P(dt F)`` before dividing by ``Q`` (``coupled=True`` runs the
  plan).

Each step is then the right-hand sides (products of the sparse ``M``, ``dt C``,
``dt**2 K`` with combinations of the state; a diagonal matrix is applied
elementwise), the solves, and the substitutions. Effective matrices that are
symmetric positive definite are factored by Cholesky when dense
(``scipy.linalg.cho_factor``); sparse ones by ``scipy.sparse.linalg.splu``
(symmetric mode and a symmetric ordering when the matrix is symmetric).

``record`` keeps the memory of a long run small: DOF indices, or a projection
matrix, so that 1e5 DOF over 1e4 steps needs the state and the recorded
outputs only. A callable load is evaluated in chunks of steps, once per
distinct sample time. Progress goes to stderr every few seconds on long runs.

Run flow: numpy and scipy only; the matrix form's strings are evaluated by
:func:`postint.numeric.expressions.evaluate` (exact rationals for rational
parameters), never by SymPy.

The package, one idea a module: :mod:`~postint.numeric.direct.checks` (the matrices, the
step, the method and its parameters), :mod:`~postint.numeric.direct.factors` (a matrix
factored once), :mod:`~postint.numeric.direct.rows` (the right-hand sides),
:mod:`~postint.numeric.direct.rational` (a Pade-type step by its complex-conjugate factors),
:mod:`~postint.numeric.direct.solver` (:class:`DirectSolver`: the factors and the steps) and
:mod:`~postint.numeric.direct.loads` (load samples, the record, progress). The limits a caller
may tune (``LOAD_CHUNK_VALUES``, ``FULL_RECORD_BYTES``, ``PROGRESS_SECONDS``) are read where
they are defined, in :mod:`~postint.numeric.direct.loads`; this module re-exports their values.
"""

from __future__ import annotations

import numpy as np

from postint.numeric.direct.checks import SYMMETRY_RTOL, _check_step, method_parameters
from postint.numeric.direct.factors import RCOND_MIN
from postint.numeric.direct.loads import FULL_RECORD_BYTES, LOAD_CHUNK_VALUES, PROGRESS_SECONDS
from postint.numeric.direct.rows import MATRICES
from postint.numeric.direct.solver import DirectSolver

__all__ = [
    "solve_direct", "DirectSolver", "method_parameters",
    "SYMMETRY_RTOL", "RCOND_MIN", "LOAD_CHUNK_VALUES", "FULL_RECORD_BYTES", "PROGRESS_SECONDS", "MATRICES",
]


def solve_direct(
    M,
    K,
    *,
    C=None,
    load=None,
    dt: float,
    n_steps: int,
    method="pi3",
    u0=None,
    v0=None,
    record=None,
    progress=None,
    **params,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Integrate ``M u'' + C u' + K u = p(t)`` (eq. 1) directly, with any damping matrix.

    The method's step for matrices (its ``MATRIX_FORM``, derived exactly from
    the same step equations as its scalar A and B) is solved with matrices
    factored once; each step is sparse products and solves (module docstring).

    Parameters
    ----------
    M : array_like or scipy.sparse matrix, shape (n_dof, n_dof)
        Mass matrix: symmetric positive definite.
    K : array_like or scipy.sparse matrix, shape (n_dof, n_dof)
        Stiffness matrix (finite; symmetric for the stability check and Cholesky).
    C : array_like or scipy.sparse matrix, shape (n_dof, n_dof), optional
        Damping matrix, any (proportional or not); default none.
    load : callable or array_like, optional
        The load vector ``p`` (force units). A callable ``p(t)`` vectorised over
        an array of times (s), returning ``t.shape + (n_dof,)``, evaluated once
        per distinct sample time, in chunks; or samples of shape
        ``(n_steps, len(SAMPLES), n_dof)`` at ``t_n + SAMPLES*dt`` (the kernel
        module's ``SAMPLES``). None: free vibration.
    dt : float
        Step size (s), > 0.
    n_steps : int
        Number of steps, >= 0.
    method : str or module
        Kernel module of ``postint_kernels`` (``"pi3"``, ``"trapezoidal"``,
        ``"generalized_alpha"``, ...), by name or the module itself.
    u0, v0 : array_like, shape (n_dof,) or scalar, optional
        Initial displacements and velocities; default 0. A method whose state
        carries the acceleration starts from equilibrium,
        ``M a_0 = p(0) - C v_0 - K u_0``.
    record : array_like or scipy.sparse matrix, optional
        What to return of each state: None, every DOF; a 1-D array of DOF
        indices; or a projection matrix of shape ``(n_out, n_dof)``.
    progress : None, False or callable, optional
        None: a line on stderr every few seconds once a run has lasted that
        long; False: silent; a callable ``progress(step, n_steps)`` is called
        about once a second and at the end.
    **params
        The method's parameters (``beta``, ``gamma`` for ``newmark``;
        ``rho_inf`` or ``alpha_m``, ``alpha_f``, ``beta``, ``gamma`` for
        ``generalized_alpha``).

    Returns
    -------
    t : ndarray, shape (n_steps + 1,)
        Times (s).
    U, V : ndarray, shape (n_steps + 1, n_out)
        Displacements and velocities of the recorded DOFs (or projections).

    Raises
    ------
    ValueError, TypeError
        Bad input, naming the argument (``M``: not symmetric, not positive
        definite; ``M``, ``C``, ``K``: shapes, NaN; ``load``, ``dt``,
        ``n_steps``, ``u0``, ``v0``, ``record``, ``method`` and its
        parameters); a singular effective matrix; a step beyond a
        conditionally stable method's limit; a solution that overflows.
        Nothing is returned of a run that fails.
    """
    dt, n_steps = _check_step(dt, n_steps)
    solver = DirectSolver(M, K, C=C, dt=dt, method=method, **params)
    return solver.run(n_steps, load=load, u0=u0, v0=v0, record=record, progress=progress)
