"""Algorithmic damping ratio and relative period error (section 4.1), exact (SymPy), from the
derived ``A``: from the eigenvalues ``lambda = exp(Omegabar (-xibar +- I))`` of ``A`` (Hughes 1987,
section 9.3), ``rpe = Omega/Omegabar - 1``, and their damped counterparts for ``xi > 0``. More
states: of the principal roots (:mod:`.characteristic`).
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.analysis import characteristic as ch
from postint.symbolic.analysis import frequency
from postint.symbolic.analysis.characteristic import per_derivation
from postint.symbolic.methods.derived import DerivedMethod
from postint.symbolic.taylor import Taylor

Omega, dt, omega, nu, xi = S.Omega, S.dt, S.omega, S.nu, S.xi

#: highest power of dt (or Omega) searched for a leading term
MAX_POWER = 12


def _char(d: DerivedMethod, damped: bool = False):
    """``(p, q) = (trace(A)/2, det(A))``, so that ``lambda = p +- I sqrt(q - p**2)`` (two states)."""
    return ch._char2(d, bool(damped))


def _phase2_and_log(d: DerivedMethod, prec: int, damped: bool):
    """Series in ``Omega`` of ``phi**2`` (``phi = arg(lambda)``) and ``sigma = log|lambda|``.

    ``lambda = p +- I sqrt(q - p**2)`` are the roots of the principal factor
    ``x**2 - 2 p x + q`` (:func:`.characteristic.principal_pq`: the whole
    characteristic polynomial for two states). ``phi = atan(u)``,
    ``u = sqrt(q - p**2)/p`` (``p > 0`` for small ``Omega``), so
    ``phi**2 = u**2 F(u**2)**2`` with ``F(y) = sum (-y)**k/(2k+1)`` and
    ``u**2 = (q - p**2)/p**2`` rational: no radical enters the coefficients
    (``sqrt(1 - xi**2)`` would make every ``cancel`` slow).
    """
    return _phase2_and_log_of(*ch.principal_pq(d, prec + 3, damped), prec)


def _phase2_and_log_of(P: Taylor, Q: Taylor, prec: int) -> tuple:
    phi2 = frequency.phase_squared(P, Q)
    sigma = Q.log() * sp.Rational(1, 2)
    return phi2.truncate(prec + 2), sigma.truncate(prec + 1)


def _adr_of(phi2: Taylor, sigma: Taylor) -> Taylor:
    return -(sigma / phi2.sqrt())  # undamped: xibar = -log|lambda| / Omegabar, Omegabar = phi


def _rpe_of(phi2: Taylor, prec: int) -> Taylor:
    return (Taylor.of(Omega**2, Omega, prec + 2, phi2.K) / phi2).sqrt() - 1


def series_of_pq(P: Taylor, Q: Taylor, prec: int) -> tuple:
    """``(rpe, xibar)`` to ``O(Omega**prec)`` of the roots of ``x**2 - 2 p x + q``, from the series
    ``P``, ``Q`` of ``p``, ``q`` in ``Omega`` (to ``O(Omega**(prec + 3))``): the undamped series of
    :func:`rpe` and :func:`adr` for a characteristic polynomial given by its coefficients (a family
    in closed form)."""
    phi2, sigma = _phase2_and_log_of(P, Q, prec)
    return _rpe_of(phi2, prec), _adr_of(phi2, sigma)


def _first_term(fn, d: DerivedMethod):
    for prec in (4, 7, MAX_POWER + 1):
        c, p = fn(d, prec).leading()
        if p is not None:
            return sp.factor(c), p
    raise ValueError(f"{d.name}: no nonzero term up to Omega**{MAX_POWER}")


@per_derivation
def _adr_series(d: DerivedMethod, prec: int) -> Taylor:
    return _adr_of(*_phase2_and_log(d, prec, damped=False))


@per_derivation
def _rpe_series(d: DerivedMethod, prec: int) -> Taylor:
    phi2, _ = _phase2_and_log(d, prec, damped=False)
    return _rpe_of(phi2, prec)


def adr(d: DerivedMethod) -> tuple:
    """Leading term of the algorithmic damping ratio ``xibar`` (undamped, Table 1).

    ``xibar = -log|lambda| / Omegabar``. Returns ``(coefficient, power)`` of
    ``coefficient * Omega**power``; ``(0, None)`` when ``det A = 1`` exactly
    (no algorithmic damping at any ``Omega``, as for PI3 and the trapezoidal rule).
    More states: of the principal root (``det`` of the principal factor).
    """
    exact = ch.principal_pq_exact(d, False)
    if exact is not None and sp.cancel(exact[1] - 1) == 0:
        return sp.Integer(0), None
    return _first_term(_adr_series, d)


def rpe(d: DerivedMethod) -> tuple:
    """Leading term of the relative period error ``Omega/Omegabar - 1`` (undamped, Table 1)."""
    return _first_term(_rpe_series, d)


@per_derivation
def _damped_series(d: DerivedMethod, prec: int) -> tuple:
    phi2, sigma = _phase2_and_log(d, prec, damped=True)
    Obar = (sigma * sigma + phi2).sqrt()  # |log lambda| = Omegabar = Omega + ...
    adr_err = -(sigma / Obar) - xi
    # Tbar_d/T_d = Omega sqrt(1 - xi**2)/phi
    rpe_d = (Taylor.of(Omega**2 * (1 - xi**2), Omega, prec + 2, phi2.K) / phi2).sqrt() - 1
    return adr_err, rpe_d


def _ignores_damping(d: DerivedMethod) -> bool:
    """The step has no ``xi`` (OpenSees' CentralDifferenceNoDamping): its damped measures are
    its undamped ones against the damped solution, wrong at order 0 for ``xi > 0``."""
    return not any(xi in e.free_symbols for e in d.A)


def adr_damped(d: DerivedMethod) -> tuple:
    """Leading term of ``xibar - xi`` for ``0 <= xi < 1`` (the paper stops at ``xi = 0``).

    ``lambda = exp(-xibar Omegabar +- I Omegabar sqrt(1 - xibar**2))``,
    ``Omegabar = |log lambda|``. Coefficient in ``xi`` (and parameters). A step that
    ignores damping has ``xibar -> 0``: ``-xi``, at ``Omega**0``.
    """
    if _ignores_damping(d):
        return -xi, 0
    return _first_term(lambda dd, prec: _damped_series(dd, prec)[0], d)


def rpe_damped(d: DerivedMethod) -> tuple:
    """Leading term of the damped relative period error ``Tbar_d/T_d - 1``, ``0 <= xi < 1``.

    ``T_d = 2 pi / (omega sqrt(1 - xi**2))``, ``Tbar_d = 2 pi dt / arg(lambda)``. A step that
    ignores damping has the undamped period: ``sqrt(1 - xi**2) - 1`` at ``Omega**0``.
    """
    if _ignores_damping(d):
        return sp.sqrt(1 - xi**2) - 1, 0
    return _first_term(lambda dd, prec: _damped_series(dd, prec)[1], d)
