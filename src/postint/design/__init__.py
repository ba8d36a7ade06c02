"""The postintegration design space: any interpolant x quadrature rule(s) x forcing, analysed.

``analyse(spec)`` derives one member (written as a one-line spec, see
:mod:`postint.design.spec`) exactly and returns its record: the keys of
``generated/derived/<method>.json`` (A, B, samples, order, stability, rho_inf,
LTEs, adr, rpe, the resonance polynomial and eps of eqs. 28-33) plus ``spec``,
``samples_per_step`` (distinct force samples per step), ``pade`` (whether the
principal root is a Pade approximant of ``exp(I Omega)``, and which) and
``derive_seconds``.

``python -m postint.design SPEC`` prints a member's summary; ``make design``
sweeps the grid of :func:`grid` into ``generated/design/`` (see
:mod:`postint.design.sweep`).
"""

from __future__ import annotations

import time

import sympy as sp

from postint.design.spec import SpecError, member_name, parse

__all__ = ["analyse", "parse", "member_name", "SpecError", "pade_of_principal_root"]


def pade_of_principal_root(d, max_degree: int = 4):
    """``(L, M)`` when ``x = P_LM(I Omega)/Q_LM(I Omega)``, the [L/M] Pade approximant of
    ``exp(I Omega)``, is a root of the resonance polynomial (eqs. 28-29) for every Omega; else None.

    Exact: the numerator of the polynomial at that ``x`` must vanish identically.
    PI3 is [2/2], the trapezoidal rule [1/1].
    """
    from postint.symbolic import symbols as S
    from postint.symbolic.analysis import frequency

    if d.params:
        return None
    P = sp.Poly(frequency.resonance_polynomial(d), S.x)
    for total in range(1, 2 * max_degree + 1):
        for L in range(0, min(total, max_degree) + 1):
            M = total - L
            if M > max_degree:
                continue
            if frequency.is_pade_root(P, L, M):
                return (L, M)
    return None


def analyse(spec: str, name: str | None = None, params: tuple = (), *, progress=None) -> dict:
    """The record of one design-space member, derived and analysed exactly.

    Parameters
    ----------
    spec : ``INTERPOLANT * RULE[, RULE_V][; forcing=sampled|interpolated]``,
        e.g. ``"cubic_hermite * gauss_legendre(2)"``.
    name, params : see :func:`postint.design.spec.parse`.
    progress : optional ``progress(stage)``, called with ``"derive"``, ``"checks"``,
        ``"analysis"``, ``"pade"`` as each stage starts (the command line prints them).

    Returns
    -------
    dict
        The derived-record keys (``order``, ``unconditionally_stable``,
        ``stability_limit``, ``spectral_radius_infinity``, ``lte_homogeneous``,
        ... as in ``generated/derived/<method>.json``), and ``spec``,
        ``samples_per_step``, ``pade`` (``[L, M]`` or None), ``derive_seconds``.

    Raises
    ------
    SpecError
        A malformed spec (the message points at the token).
    ValueError
        A member that cannot be derived (the message says why).
    """
    from postint.symbolic import analysis
    from postint.symbolic.checks import run_checks
    from postint.symbolic.methods import derive
    from postint.symbolic.records import scheme_record

    step = progress if progress is not None else (lambda stage: None)
    scheme = parse(spec, name=name, params=params)
    t0 = time.perf_counter()
    step("derive")
    d = derive(scheme)
    step("checks")
    run_checks(d)
    step("analysis")
    record = scheme_record(d)
    record.update(analysis.analyse(d))
    step("pade")
    pade = pade_of_principal_root(d)
    record.update(
        spec=spec.strip(),
        samples_per_step=len(d.samples),
        pade=None if pade is None else list(pade),
        derive_seconds=round(time.perf_counter() - t0, 3),
    )
    return record
