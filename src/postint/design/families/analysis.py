"""Exact analyses of a family's ``A``: its characteristic polynomial, the Jury conditions, the
order conditions, the rpe and adr series, rho_inf, the Pade check, the stability windows and the
unconditional set."""

from __future__ import annotations

import sympy as sp

from postint.design.families.moments import R, W, derive_A
from postint.symbolic import symbols as S
from postint.symbolic.taylor import Taylor, coefficient_field


def characteristic(A: sp.Matrix) -> tuple:
    """``(c2, c1, c0)``: ``det(x I - A)`` times the common denominator, polynomials in ``w``.

    Scaled so that ``c2(0) > 0`` (``dt`` drops out of the trace and determinant).
    """
    A = A.subs(S.dt, 1)
    den = sp.denom(sp.cancel(A[0, 0]))
    M = sp.zeros(2, 2)
    for i in range(2):
        for j in range(2):
            e = sp.cancel(A[i, j] * den)
            if sp.denom(e).has(S.Omega):
                raise ValueError("the entries of A do not share one denominator")
            M[i, j] = sp.expand(e)
    q, r = sp.div(sp.expand(M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]), sp.expand(den), S.Omega)
    if r != 0:
        raise ValueError("det A * den is not a polynomial")
    polys = [sp.expand(den), sp.expand(-(M[0, 0] + M[1, 1])), sp.expand(q)]
    out = []
    for p in polys:
        P = sp.Poly(p, S.Omega)
        if any(k % 2 for (k,) in P.monoms()):
            raise ValueError("odd power of Omega in an undamped characteristic polynomial")
        out.append(sp.expand(p.subs(S.Omega, sp.sqrt(W))))
    sign = sp.sign(out[0].subs(W, 0))
    if sign == 0:
        raise ValueError("c2 vanishes at Omega = 0")
    return tuple(sp.expand(sign * p) for p in out)


def jury(c2, c1, c0) -> dict:
    """The Schur-Cohn polynomials in ``w`` (all must be >= 0 on ``w > 0``, ``c2 > 0``)."""
    return {
        "c2": sp.expand(c2),
        "c2 - c0": sp.expand(c2 - c0),
        "P(1)": sp.expand(c2 + c1 + c0),
        "P(-1)": sp.expand(c2 - c1 + c0),
    }


def coeffs(p, gens=(W,)) -> list:
    """Ascending coefficients of a polynomial in ``w`` (factored expressions)."""
    P = sp.Poly(sp.expand(p), *gens)
    return [sp.factor(c) for c in reversed(P.all_coeffs())]


def _exact_propagator_series(prec: int) -> tuple:
    cos = [0 if k % 2 else R((-1) ** (k // 2), sp.factorial(k)) for k in range(prec)]
    sinc = [0 if k % 2 else R((-1) ** (k // 2), sp.factorial(k + 1)) for k in range(prec)]
    osin = [0] * prec
    for k in range(2, prec, 2):
        osin[k] = -sinc[k - 2]
    return cos, sinc, osin


def order_equations(A: sp.Matrix, params, k: int) -> list:
    """Polynomial equations in ``params`` for homogeneous order ``k`` (eq. 8, Table 1).

    ``A - exp(dt M)`` entrywise: ``A_uu, A_vv - cos(Omega) = O(Omega**(k+1))``,
    ``A_uv/dt - sin(Omega)/Omega = O(Omega**k)``, ``dt A_vu + Omega sin(Omega) = O(Omega**(k+2))``,
    so that ``tau = y(dt) - A y(0) = O(dt**(k+1))`` at fixed ``omega``.
    """
    K = coefficient_field(*params) if params else coefficient_field(sp.Symbol("_unused"))
    cos, sinc, osin = _exact_propagator_series(k + 3)
    dt = S.dt
    entries = (
        (A[0, 0], cos, k),
        (A[1, 1], cos, k),
        (A[0, 1] / dt, sinc, k - 1),
        (A[1, 0] * dt, osin, k + 1),
    )
    eqs = []
    for e, exact, top in entries:
        T = Taylor.of(sp.cancel(e), S.Omega, top + 1, K)
        for q in range(top + 1):
            c = (T.coeff(q) - K.from_expr(sp.sympify(exact[q]))).as_expr()
            n = sp.expand(sp.numer(sp.together(c)))
            if n != 0:
                eqs.append(n)
    return eqs


def homogeneous_order(A: sp.Matrix, max_order: int = 12) -> int:
    """The homogeneous order of a member without free parameters."""
    for k in range(1, max_order + 1):
        if order_equations(A, (), k):
            return k - 1
    return max_order


def order_conditions(A: sp.Matrix, params, max_order: int) -> list:
    """For ``k = 1, 2, ...``: the moment values that give order ``k`` (cumulative).

    Returns ``[{"order": k, "new": {symbol: value}, "possible": bool}]`` up to the
    first impossible order (or ``max_order``).
    """
    sol: dict = {}
    out = []
    for k in range(1, max_order + 1):
        free = [p for p in params if p not in sol]
        eqs = order_equations(A.subs(sol), free, k)
        if not eqs:
            out.append({"order": k, "new": {}, "possible": True})
            continue
        found = sp.solve(eqs, free, dict=True)
        if not found:
            out.append({"order": k, "new": {}, "possible": False, "equations": eqs})
            break
        if len(found) != 1:
            raise ValueError(f"order {k}: {len(found)} solution branches; the family is not linear in its moments")
        new = found[0]
        sol = {a: sp.sympify(b).subs(new) for a, b in sol.items()}
        sol.update(new)
        out.append({"order": k, "new": dict(new), "possible": True})
    return out


def rpe_adr_series(c2, c1, c0, params, prec: int = 5) -> tuple:
    """Series in ``w`` of the relative period error and of ``xibar/Omega`` (section 4.1).

    The principal root ``lambda = sqrt(q) exp(i theta)``, ``q = c0/c2``,
    ``cos(theta) = p/sqrt(q)``, ``p = -c1/(2 c2)``; ``theta**2 = u F(u)**2`` with
    ``u = tan(theta)**2 = (q - p**2)/p**2`` and ``F(y) = atan(sqrt(y))/sqrt(y)``;
    ``rpe = Omega/theta - 1`` and ``xibar = -log|lambda|/theta``. Returns two
    :class:`Taylor` series in ``w`` (``xibar = Omega * series``).
    """
    K = coefficient_field(*params) if params else coefficient_field(sp.Symbol("_unused"))
    p = sp.cancel(-c1 / (2 * c2))
    q = sp.cancel(c0 / c2)
    P, Q = Taylor.of(p, W, prec + 2, K), Taylor.of(q, W, prec + 2, K)
    u2 = (Q - P * P) / (P * P)
    F = u2.compose(lambda j: R((-1) ** j, 2 * j + 1))
    g = (u2 * F * F).truncate(prec + 1).shift(-1)  # theta**2 / w
    rpe = g.inverse().sqrt() - 1
    xib = -((Q.log() * R(1, 2)).shift(-1) / g.sqrt())
    return rpe, xib


def leading(T: Taylor, power_of_w: int = 2, odd: bool = False) -> dict:
    """``{"coefficient", "power"}`` of the first nonzero term of a series in ``w``, as a power of Omega."""
    c, k = T.leading()
    if k is None:
        return {"coefficient": "0", "power": None}
    return {"coefficient": sp.sstr(sp.factor(c)), "power": 2 * k + (1 if odd else 0)}


def rho_infinity(c2, c1, c0):
    """``lim rho(A)`` as ``Omega -> oo`` from the leading coefficients (numeric members)."""
    n = max(sp.degree(c, W) for c in (c2, c1, c0))
    lead = [sp.Poly(c, W).coeff_monomial(W**n) for c in (c2, c1, c0)]
    if lead[0] == 0:
        return sp.oo
    x = sp.Symbol("x")
    roots = sp.Poly(lead[0] * x**2 + lead[1] * x + lead[2], x).all_roots()
    return sp.nsimplify(max((sp.Abs(r) for r in roots), key=lambda v: float(v)))


def pade_exp(L: int, M: int) -> tuple:
    """Numerator and denominator of the [L/M] Pade approximant of ``exp(z)`` (in ``z``)."""
    z = sp.Symbol("z")
    f = sp.factorial
    P = sum(f(L + M - j) * f(L) / (f(L + M) * f(j) * f(L - j)) * z**j for j in range(L + 1))
    Q = sum(f(L + M - j) * f(M) / (f(L + M) * f(j) * f(M - j)) * (-z) ** j for j in range(M + 1))
    return z, sp.expand(P), sp.expand(Q)


def is_pade_root(c2, c1, c0, L: int, M: int) -> bool:
    """Exact: ``x = P_LM(i Omega)/Q_LM(i Omega)`` is a root of ``c2 x**2 + c1 x + c0`` for every Omega."""
    z, P, Q = pade_exp(L, M)
    O = sp.Symbol("O", positive=True)
    Pn, Qn = P.subs(z, sp.I * O), Q.subs(z, sp.I * O)
    val = sum(c.subs(W, O**2) * Pn**k * Qn ** (2 - k) for k, c in ((2, c2), (1, c1), (0, c0)))
    return sp.expand(val) == 0


# ---------------------------------------------------------------- stability windows (exact)


def _vanishes_at(poly: sp.Expr, root) -> bool:
    """Exact: the polynomial ``poly(w)`` vanishes at the algebraic number ``root``."""
    if sp.Poly(poly, W).is_zero:
        return True
    mp = sp.minimal_polynomial(root, W)
    return sp.rem(sp.Poly(poly, W), sp.Poly(mp, W)).is_zero


def _sign_value(v) -> int:
    """Exact sign of an algebraic number (numeric at 80 digits unless it is exactly 0)."""
    v = sp.sympify(v)
    if v.is_Rational:
        return int(sp.sign(v))
    x = sp.N(v, 80)
    if abs(x) > sp.Float("1e-60"):
        return 1 if x > 0 else -1
    if sp.minimal_polynomial(v, sp.Symbol("x")) == sp.Symbol("x"):
        return 0
    raise ValueError("could not decide the sign of an algebraic number")


def _sign_at(poly: sp.Expr, root) -> int:
    if _vanishes_at(poly, root):
        return 0
    v = sp.N(sp.Poly(poly, W).eval(root), 60)
    if abs(v) < sp.Float("1e-45"):
        raise ValueError("could not decide a sign at an algebraic point")
    return 1 if v > 0 else -1


def _between(lo, hi):
    """A rational strictly between two algebraic numbers (``hi = None``: above ``lo``)."""
    if hi is None:
        return sp.Integer(int(sp.floor(sp.N(lo, 30))) + 1)
    for digits in (3, 6, 12, 24):
        q = sp.nsimplify(sp.N((lo + hi) / 2, digits + 5), rational=True)
        if bool(lo < q) and bool(q < hi):
            return q
    raise ValueError("could not separate two roots")


def stability_windows(c2, c1, c0, A: sp.Matrix | None = None) -> list:
    """The set of ``w = Omega**2 > 0`` where ``rho(A) <= 1`` (non-defective), as intervals.

    Exact for members without free parameters: the positive roots of the
    Schur-Cohn polynomials split ``w > 0`` into open intervals, each decided at
    a rational point inside it, and the roots themselves are decided exactly
    (a double eigenvalue ``+-1`` with ``A != +-I`` grows linearly: unstable).
    Returns ``[{"lo", "hi", "lo_closed", "hi_closed"}]`` (``hi = "oo"`` unbounded),
    values as exact strings.
    """
    J = jury(c2, c1, c0)
    roots = set()
    for p in J.values():
        P = sp.Poly(p, W)
        if not P.is_zero and P.degree() > 0:
            roots.update(r for r in P.real_roots() if r > 0)
    roots = sorted(roots, key=lambda r: sp.N(r, 40))

    def ok_at_rational(x) -> bool:
        v = {k: p.subs(W, x) for k, p in J.items()}
        return bool(v["c2"] > 0) and all(bool(v[k] >= 0) for k in ("c2 - c0", "P(1)", "P(-1)"))

    def ok_at_root(r) -> bool:
        sg = {k: _sign_at(p, r) for k, p in J.items()}
        if sg["c2"] <= 0 or any(sg[k] < 0 for k in ("c2 - c0", "P(1)", "P(-1)")):
            return False
        for key, x0 in (("P(1)", 1), ("P(-1)", -1)):
            if sg[key] == 0 and sg["c2 - c0"] == 0:  # double eigenvalue x0
                if A is None:
                    return False
                At = A.subs(S.dt, 1) - x0 * sp.eye(2)
                for e in At:
                    num = sp.numer(sp.cancel(sp.together(e)))
                    if not _vanishes_at(sp.expand(num.subs(S.Omega, sp.sqrt(W))), r):
                        return False
        return True

    pieces = []  # (lo, hi, stable) for open intervals, (r, r, stable) for points
    edges = [sp.Integer(0)] + roots
    for i, lo in enumerate(edges):
        hi = edges[i + 1] if i + 1 < len(edges) else None
        pieces.append(("open", lo, hi, ok_at_rational(_between(lo, hi))))
        if hi is not None:
            pieces.append(("point", hi, hi, ok_at_root(hi)))
    # a window opens at a good piece after a bad one: closed if that piece is a point,
    # open if it is an interval (its left edge is a bad point, or w = 0, which is excluded)
    windows = []
    cur = None
    for kind, lo, hi, good in pieces:
        if good:
            if cur is None:
                cur = {"lo": lo, "lo_closed": kind == "point"}
            cur["hi"], cur["hi_closed"] = hi, kind == "point"
        elif cur is not None:
            windows.append(cur)
            cur = None
    if cur is not None:
        windows.append(cur)
    out = []
    for wdw in windows:
        out.append({
            "lo": sp.sstr(wdw["lo"]),
            "hi": "oo" if wdw["hi"] is None else sp.sstr(wdw["hi"]),
            "lo_closed": bool(wdw["lo_closed"]),
            "hi_closed": bool(wdw["hi_closed"]) if wdw["hi"] is not None else False,
            "lo_value": float(wdw["lo"]),
            "hi_value": None if wdw["hi"] is None else float(wdw["hi"]),
        })
    return out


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
    """The values of one parameter for which the member is unconditionally stable (exact).

    A one-parameter cylindrical decomposition: the stable set can change only
    where, for some Schur-Cohn polynomial (in ``w``, coefficients in ``param``),
    the leading or trailing coefficient or the discriminant vanishes; every open
    interval between those values is decided at a rational point inside it and
    every such value itself, each by :func:`stability_windows`. Returns
    ``[{"lo", "hi", "lo_closed", "hi_closed"}]`` (a point has ``lo == hi``).
    """
    crit = set()
    for p in jury(c2, c1, c0).values():
        P = sp.Poly(p, W)
        if P.is_zero:
            continue
        while P.coeff_monomial(1) == 0:  # strip factors w (a root at w = 0 does not matter)
            P = sp.Poly(sp.cancel(P.as_expr() / W), W)
        cands = [P.LC(), P.TC()]
        if P.degree() >= 2:
            cands.append(sp.discriminant(P.as_expr(), W))
        for c in cands:
            c = sp.expand(c)
            if c.has(param):
                crit.update(r for r in sp.Poly(c, param).real_roots())
    crit = sorted(crit, key=lambda r: sp.N(r, 40))

    def stable_at(v) -> bool:
        if not v.is_Rational:
            return not _unstable_somewhere(v)
        sub = {param: v}
        polys = [sp.expand(c.subs(sub)) for c in (c2, c1, c0)]
        if sp.Poly(polys[0], W).is_zero:
            return False
        wins = stability_windows(*polys, A.subs(sub) if A is not None else None)
        return len(wins) == 1 and wins[0]["lo"] == "0" and wins[0]["hi"] == "oo"

    def _unstable_somewhere(v) -> bool:
        # an irrational critical value: certify instability by an exact negative sign
        # of a Schur-Cohn polynomial at a rational w (or c2 <= 0); else give up honestly
        J = {k: sp.expand(p.subs(param, v)) for k, p in jury(c2, c1, c0).items()}
        for x in [R(j, 4) for j in range(1, 40)] + [sp.Integer(10) ** j for j in range(1, 13)]:
            if _sign_value(J["c2"].subs(W, x)) <= 0:
                return True
            if any(_sign_value(J[k].subs(W, x)) < 0 for k in ("c2 - c0", "P(1)", "P(-1)")):
                return True
        raise NotImplementedError(f"cannot decide stability exactly at the irrational value {param} = {v}")

    pieces = []
    edges = [None] + crit + [None]
    for i in range(len(edges) - 1):
        lo, hi = edges[i], edges[i + 1]
        if lo is None and hi is None:
            x = sp.Integer(0)
        elif lo is None:
            x = sp.Integer(int(sp.floor(sp.N(hi, 30))) - 1)
        else:
            x = _between(lo, hi)
        pieces.append(("open", lo, hi, stable_at(x)))
        if hi is not None:
            pieces.append(("point", hi, hi, stable_at(hi)))
    out, cur = [], None
    for kind, lo, hi, good in pieces:
        if good:
            if cur is None:
                cur = {"lo": lo, "lo_closed": kind == "point"}
            cur["hi"], cur["hi_closed"] = hi, kind == "point"
        elif cur is not None:
            out.append(cur)
            cur = None
    if cur is not None:
        out.append(cur)
    return [{"lo": "-oo" if c["lo"] is None else sp.sstr(c["lo"]), "hi": "oo" if c["hi"] is None else sp.sstr(c["hi"]),
             "lo_closed": c["lo_closed"], "hi_closed": c["hi_closed"]} for c in out]


def _poly_strings(cs) -> list:
    """``[c2, c1, c0]``, each its ascending coefficients in ``w``: exact ``p/q`` for rationals, else 40 digits."""
    return [[sp.sstr(c) if c.is_Rational else str(sp.N(c, 40)) for c in reversed(sp.Poly(sp.expand(p), W).all_coeffs())]
            for p in cs]
