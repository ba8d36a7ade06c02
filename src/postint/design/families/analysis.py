"""What a family's or a member's ``A`` is asked, through the exact analysis engine.

Every fact is the engine's (:mod:`postint.symbolic.analysis`): the characteristic
polynomial (:func:`~postint.symbolic.analysis.characteristic.matrix_char_poly`), the
Schur-Cohn polynomials, stability windows and one-parameter stable sets
(:mod:`~postint.symbolic.analysis.two_state`), the homogeneous order and its conditions
(:mod:`~postint.symbolic.analysis.accuracy`, ``A`` taken as a method by
:func:`~postint.symbolic.methods.derived.bare_method`), the rpe and adr series
(:func:`~postint.symbolic.analysis.adr_rpe.series_of_pq`), the Pade check
(:func:`~postint.symbolic.analysis.frequency.is_pade_root`). Here they are put in the
families' terms: polynomials in ``w = Omega**2``, the moments as unknowns, exact strings.
"""

from __future__ import annotations

import sympy as sp

from postint.design.families.moments import W, derive_A
from postint.symbolic import symbols as S
from postint.symbolic.analysis import accuracy, adr_rpe, frequency, two_state
from postint.symbolic.analysis import characteristic as ch
from postint.symbolic.analysis.two_state import between as _between  # noqa: F401 - as before
from postint.symbolic.analysis.two_state import sign_at as _sign_at  # noqa: F401 - as before
from postint.symbolic.analysis.two_state import sign_value as _sign_value  # noqa: F401 - as before
from postint.symbolic.analysis.two_state import vanishes_at as _vanishes_at  # noqa: F401 - as before
from postint.symbolic.methods.derived import bare_method
from postint.symbolic.taylor import Taylor, coefficient_field


def _free(A: sp.Matrix) -> tuple:
    """The symbols of ``A`` besides ``Omega`` and ``dt`` (a family's free moments), by name."""
    return tuple(sorted(A.free_symbols - {S.Omega, S.dt, S.xi}, key=lambda s: s.name))


def characteristic(A: sp.Matrix) -> tuple:
    """``(c2, c1, c0)``: the engine's ``det(x I - A)`` cleared of denominators, polynomials in ``w``.

    Scaled so that ``c2`` is the denominator of ``A``'s entries (``dt`` drops out), with ``c2(0) > 0``:
    the engine's primitive polynomial times a number (2 for the sixth-order quintic family).
    """
    P = ch.matrix_char_poly(A.subs(S.xi, 0), (S.x, S.Omega, *_free(A)))
    if P.degree(S.x) != 2:
        raise ValueError("not a two-state characteristic polynomial")
    lead = ch.x_coeffs(P)[2]
    scale = sp.cancel(sp.expand(sp.denom(sp.cancel(A.subs(S.dt, 1)[0, 0]))) / lead)
    if not scale.is_number or scale == 0:
        raise ValueError("the entries of A do not share one denominator")
    out = [two_state.in_w(sp.expand(scale * c)) for c in reversed(ch.x_coeffs(P))]
    sign = sp.sign(out[0].subs(W, 0))
    if sign == 0:
        raise ValueError("c2 vanishes at Omega = 0")
    return tuple(sp.expand(sign * p) for p in out)


def jury(c2, c1, c0) -> dict:
    """The Schur-Cohn polynomials in ``w`` by name (all must be >= 0 on ``w > 0``, ``c2 > 0``)."""
    return dict(zip(two_state.NAMES, two_state.polynomials(c2, c1, c0)))


def coeffs(p, gens=(W,)) -> list:
    """Ascending coefficients of a polynomial in ``w`` (factored expressions)."""
    P = sp.Poly(sp.expand(p), *gens)
    return [sp.factor(c) for c in reversed(P.all_coeffs())]


def order_equations(A: sp.Matrix, params, k: int) -> list:
    """Polynomial equations in ``params`` for homogeneous order ``k`` (eq. 8, Table 1): the engine's
    homogeneous LTE ``tau = y(dt) - A y(0) = O(dt**(k+1))`` at fixed ``omega``, for all ``u0, v0``."""
    return accuracy.homogeneous_order_equations(bare_method(A, tuple(params)), k)


def homogeneous_order(A: sp.Matrix, max_order: int = 12) -> int:
    """The homogeneous order of a member without free parameters (the engine's Table 1 LTE)."""
    return min(p for _, p in accuracy.lte_homogeneous(bare_method(A)).values()) - 1


def order_conditions(A: sp.Matrix, params, max_order: int) -> list:
    """For ``k = 1, 2, ...``: the moment values that give order ``k`` (cumulative).

    Returns ``[{"order": k, "new": {symbol: value}, "possible": bool}]`` up to the
    first impossible order (or ``max_order``), from the engine's homogeneous order conditions.
    """
    out, before = [], {}
    for k, sols in accuracy.homogeneous_order_conditions(bare_method(A, tuple(params)), max_order):
        if not sols:
            out.append({"order": k, "new": {}, "possible": False})
            break
        if len(sols) != 1:
            raise ValueError(f"order {k}: {len(sols)} solution branches; the family is not linear in its moments")
        (sol,) = sols
        out.append({"order": k, "new": {s: v for s, v in sol.items() if s not in before}, "possible": True})
        before = sol
    return out


def rpe_adr_series(c2, c1, c0, params, prec: int = 5) -> tuple:
    """Series in ``Omega`` of the relative period error and of ``xibar`` (section 4.1), to
    ``O(Omega**(2 prec))``: the engine's series of the roots of ``c2 x**2 + c1 x + c0``
    (coefficients in ``w`` and ``params``), ``p = -c1/(2 c2)``, ``q = c0/c2``."""
    K = coefficient_field(*params) if params else coefficient_field(sp.Symbol("_unused"))
    n = 2 * prec
    p, q = (sp.cancel(e.subs(W, S.Omega**2)) for e in (-c1 / (2 * c2), c0 / c2))
    return adr_rpe.series_of_pq(Taylor.of(p, S.Omega, n + 3, K), Taylor.of(q, S.Omega, n + 3, K), n)


def leading(T: Taylor, power_of_w: int = 2, odd: bool = False) -> dict:
    """``{"coefficient", "power"}`` of the first nonzero term of a series in ``w``, as a power of Omega."""
    c, k = T.leading()
    if k is None:
        return {"coefficient": "0", "power": None}
    return {"coefficient": sp.sstr(sp.factor(c)), "power": 2 * k + (1 if odd else 0)}


def rho_infinity(c2, c1, c0):
    """``lim rho(A)`` as ``Omega -> oo`` from the leading coefficients (numeric members; the engine's)."""
    return two_state.radius_at_infinity(c2, c1, c0, W)


def pade_exp(L: int, M: int) -> tuple:
    """``(z, P, Q)``: numerator and denominator of the [L/M] Pade approximant of ``exp(z)`` (the engine's)."""
    from postint.symbolic.methods.pade import pade_exp as coefficients

    z = sp.Symbol("z")
    p, q = coefficients(L, M)
    return z, sp.Add(*[c * z**j for j, c in enumerate(p)]), sp.Add(*[c * z**j for j, c in enumerate(q)])


def is_pade_root(c2, c1, c0, L: int, M: int) -> bool:
    """Exact: ``x = P_LM(i Omega)/Q_LM(i Omega)`` is a root of ``c2 x**2 + c1 x + c0`` for every Omega."""
    poly = sp.Add(*[c.subs(W, S.Omega**2) * S.x**k for k, c in ((2, c2), (1, c1), (0, c0))])
    return frequency.is_pade_root(poly, L, M)


# ---------------------------------------------------------------- stability windows (exact)


def _bound(v, infinite: str) -> str:
    return infinite if v is None else sp.sstr(v)


def stability_windows(c2, c1, c0, A: sp.Matrix | None = None) -> list:
    """The set of ``w = Omega**2 > 0`` where ``rho(A) <= 1`` (non-defective), as intervals
    (:func:`postint.symbolic.analysis.two_state.windows`).

    Returns ``[{"lo", "hi", "lo_closed", "hi_closed", "lo_value", "hi_value"}]``
    (``hi = "oo"`` unbounded), values as exact strings and floats.
    """
    return [{"lo": sp.sstr(w["lo"]), "hi": _bound(w["hi"], "oo"), "lo_closed": bool(w["lo_closed"]),
             "hi_closed": bool(w["hi_closed"]), "lo_value": float(w["lo"]),
             "hi_value": None if w["hi"] is None else float(w["hi"])}
            for w in two_state.windows(c2, c1, c0, A)]


def windows_text(windows: list) -> str:
    """``(0, 10] u [12, 60]`` in ``Omega**2``."""
    if not windows:
        return "nowhere"
    parts = []
    for w in windows:
        lo = ("[" if w["lo_closed"] else "(") + w["lo"]
        hi = "oo)" if w["hi"] == "oo" else w["hi"] + ("]" if w["hi_closed"] else ")")
        parts.append(f"{lo}, {hi}")
    return " u ".join(parts)


def member_polys(interp: str, nu, m) -> tuple:
    """``(A, (c2, c1, c0))`` of one member given its moments (exact numbers)."""
    A = derive_A(interp, nu, m).applyfunc(lambda e: sp.factor(sp.cancel(e)))
    return A, characteristic(A)


def unconditional_set(c2, c1, c0, param: sp.Symbol, A: sp.Matrix | None = None) -> list:
    """The values of one parameter for which the member is unconditionally stable (exact;
    :func:`postint.symbolic.analysis.two_state.stable_set`). Returns
    ``[{"lo", "hi", "lo_closed", "hi_closed"}]`` as strings (a point has ``lo == hi``)."""
    return [{"lo": _bound(c["lo"], "-oo"), "hi": _bound(c["hi"], "oo"), "lo_closed": c["lo_closed"],
             "hi_closed": c["hi_closed"]} for c in two_state.stable_set(c2, c1, c0, param, A)]


def _poly_strings(cs) -> list:
    """``[c2, c1, c0]``, each its ascending coefficients in ``w``: exact ``p/q`` for rationals, else 40 digits."""
    return [[sp.sstr(c) if c.is_Rational else str(sp.N(c, 40)) for c in reversed(sp.Poly(sp.expand(p), W).all_coeffs())]
            for p in cs]
