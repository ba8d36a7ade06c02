"""Exact checks a derivation must pass before ``make derive`` writes anything.

They guard the generator itself (as ACTS's stepper generator does): each is an
exact SymPy identity, and a failure stops the derivation with a message.
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.methods.derived import DerivedMethod


class DerivationCheckError(RuntimeError):
    """A derived scheme failed one of the exact checks."""


def _zero(expr) -> bool:
    return sp.simplify(sp.cancel(sp.together(expr))) == 0


def static_fixed_point(d: DerivedMethod) -> None:
    """A constant force F has the static solution ``u = F/omega**2, v = 0`` as a fixed point."""
    F = sp.Symbol("F")
    ystar = sp.Matrix([F / S.omega**2, 0]).subs(S.omega, S.Omega / S.dt)
    residual = d.A * ystar + d.B * sp.ones(d.B.shape[1], 1) * F - ystar
    for i, e in enumerate(residual):
        if not _zero(e):
            raise DerivationCheckError(
                f"{d.name}: the static solution is not a fixed point (row {i}: residual {sp.simplify(e)})"
            )


def free_fall(d: DerivedMethod) -> None:
    """With omega = 0 a constant force F is integrated exactly:
    ``u = u0 + v0 dt + F dt**2/2``, ``v = v0 + F dt`` (consistency of both rules' weights)."""
    F = sp.Symbol("F")
    y0 = sp.Matrix([S.u0, S.v0])
    exact = sp.Matrix([S.u0 + S.v0 * S.dt + F * S.dt**2 / 2, S.v0 + F * S.dt])
    A0, B0 = d.A.subs(S.Omega, 0), d.B.subs(S.Omega, 0)
    residual = A0 * y0 + B0 * sp.ones(d.B.shape[1], 1) * F - exact
    for i, e in enumerate(residual):
        if not _zero(e):
            raise DerivationCheckError(
                f"{d.name}: with omega = 0 a constant force is not integrated exactly (row {i}: residual {sp.simplify(e)})"
            )


def consistent_identity(d: DerivedMethod) -> None:
    """A tends to the identity as dt tends to 0 (omega fixed)."""
    At = d.A.subs(S.Omega, S.omega * S.dt)
    for (i, j), e in zip([(0, 0), (0, 1), (1, 0), (1, 1)], At):
        lim = sp.limit(sp.cancel(e), S.dt, 0)
        want = 1 if i == j else 0
        if sp.simplify(lim - want) != 0:
            raise DerivationCheckError(f"{d.name}: A[{i},{j}] tends to {lim}, not {want}, as dt -> 0")


def newmark_parameters(d: DerivedMethod) -> dict:
    """The beta and gamma of a Newmark-family scheme, read off its load matrix.

    With ``r = [f_n, f_{n+1}]`` (eq. 14), ``B[0,1] -> beta*dt**2`` and
    ``B[1,1] -> gamma*dt`` as ``Omega -> 0`` (undamped).
    """
    B0 = d.B.subs(S.xi, 0)
    beta = sp.simplify(sp.limit(B0[0, 1] / S.dt**2, S.Omega, 0))
    gamma = sp.simplify(sp.limit(B0[1, 1] / S.dt, S.Omega, 0))
    return {"beta": beta, "gamma": gamma}


def expected_parameters(d: DerivedMethod) -> None:
    """Each Newmark member has the beta and gamma its name says."""
    if not d.expected:
        return
    if tuple(d.samples) != (0, 1):
        raise DerivationCheckError(f"{d.name}: expected Newmark parameters but the samples are {d.samples}, not f_n, f_n+1")
    got = newmark_parameters(d)
    for key, want in d.expected.items():
        if sp.simplify(got[key] - sp.sympify(want)) != 0:
            raise DerivationCheckError(f"{d.name}: derived {key} = {got[key]}, the registry says {want}")


ALL_CHECKS = (static_fixed_point, free_fall, consistent_identity, expected_parameters)


def run_checks(d: DerivedMethod) -> None:
    """Run every check; raise :class:`DerivationCheckError` on the first failure."""
    for check in ALL_CHECKS:
        check(d)
