"""Moment rules through the engine: a quadrature rule that maps ``s**k`` to a given moment, and the
family's ``A`` derived with it by :func:`postint.symbolic.methods.postintegration.derive`."""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.analysis import two_state
from postint.symbolic.methods.interpolants import CubicHermite, QuinticHermite
from postint.symbolic.methods.quadrature import Rule

#: ``w = Omega**2``: every undamped stability polynomial is a polynomial in it (the engine's)
W = two_state.W
R = sp.Rational

#: the interpolants studied, by name: (interpolant, highest moment index = degree of u)
INTERPOLANTS = {"cubic": (CubicHermite(), 3), "quintic": (QuinticHermite(), 5)}


@dataclass(frozen=True)
class MomentRule(Rule):
    """A rule given by its moments: ``integrate`` maps ``s**k`` to ``moments[k]``.

    ``exact=True`` makes the engine integrate the whole integrand with it
    (interpolated forcing); a polynomial of higher degree than the moments
    cover raises ``ValueError``.
    """

    moments: tuple = ()

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "exact", True)
        object.__setattr__(self, "moments", tuple(sp.sympify(m) for m in self.moments))

    def integrate(self, g: sp.Expr, s: sp.Symbol) -> sp.Expr:
        p = sp.Poly(sp.expand(g), s)
        if p.degree() >= len(self.moments):
            raise ValueError(f"rule {self.name!r}: degree {p.degree()} needs moments beyond the {len(self.moments)} given")
        return sp.Add(*[c * self.moments[k] for (k,), c in p.terms()])


def v_rule(m) -> MomentRule:
    """The V rule with moments ``m_k = L_V(s**k)``."""
    return MomentRule("V-moments", moments=tuple(m))


def d_rule(nu) -> MomentRule:
    """A D rule with D moments ``nu_k = L_D(s**k)``: moments ``mu_k = nu_k + mu_{k+1}``, last 0.

    The engine integrates ``(1 - s) a(s)`` with it, and ``L((1 - s) s**k) = mu_k - mu_{k+1} = nu_k``.
    """
    mu = [sp.Integer(0)] * (len(nu) + 1)
    for k in range(len(nu) - 1, -1, -1):
        mu[k] = sp.sympify(nu[k]) + mu[k + 1]
    return MomentRule("D-moments", moments=tuple(mu))


def rule_moments(rule: Rule, top: int) -> tuple:
    """``(nu_0..nu_top, m_0..m_top)`` of a quadrature rule (exact)."""
    s = sp.Symbol("s")
    nu = tuple(sp.nsimplify(sp.simplify(rule.integrate((1 - s) * s**k, s))) for k in range(top + 1))
    m = tuple(sp.nsimplify(sp.simplify(rule.integrate(s**k, s))) for k in range(top + 1))
    return nu, m


def same_rule_moments(mu) -> tuple:
    """``(nu, m)`` of one rule with moments ``mu_0..mu_{K+1}`` used for both D and V."""
    mu = [sp.sympify(x) for x in mu]
    return tuple(mu[k] - mu[k + 1] for k in range(len(mu) - 1)), tuple(mu[:-1])


def exact_nu(k: int) -> sp.Rational:
    return R(1, (k + 1) * (k + 2))


def exact_m(k: int) -> sp.Rational:
    return R(1, k + 1)


def derive_A(interp: str, nu, m) -> sp.Matrix:
    """Undamped ``A`` of ``interp`` x (D moments ``nu``, V moments ``m``), through the engine."""
    from postint.symbolic.methods.postintegration import INTERPOLATED, Scheme, derive

    interpolant, top = INTERPOLANTS[interp]
    if len(nu) != top + 1 or len(m) != top + 1:
        raise ValueError(f"{interp}: give nu_0..nu_{top} and m_0..m_{top}")
    d = derive(Scheme(f"{interp}_moments", interpolant, d_rule(nu), v_rule(m), forcing=INTERPOLATED))
    return d.A.subs(S.xi, 0)


def general_symbols(interp: str) -> tuple:
    """The free D and V moments of the general family (``nu_0 = 1/2``, ``m_0 = 1`` fixed)."""
    top = INTERPOLANTS[interp][1]
    nu = (R(1, 2),) + sp.symbols(f"nu1:{top + 1}", real=True)
    m = (sp.Integer(1),) + sp.symbols(f"m1:{top + 1}", real=True)
    return nu, m


@functools.cache
def general_family(interp: str) -> dict:
    """The whole family (any D rule, any V rule) of one interpolant: ``A`` in the free moments."""
    nu, m = general_symbols(interp)
    t0 = time.perf_counter()
    A = derive_A(interp, nu, m)
    return {"nu": nu, "m": m, "A": A, "seconds": time.perf_counter() - t0}
