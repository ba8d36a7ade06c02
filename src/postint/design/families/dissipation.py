"""The third question: algorithmic dissipation. The dissipative families one order below the top,
their characteristic polynomials in three invariants, the least-rpe member for each rho_inf, and the
members that realize them."""

from __future__ import annotations

import sympy as sp

from postint.design.families.analysis import (
    _poly_strings,
    _sign_value,
    characteristic,
    is_pade_root,
    jury,
    order_equations,
    rpe_adr_series,
)
from postint.design.families.moments import INTERPOLANTS, R, W, exact_m, exact_nu, general_family

#: the invariants of the dissipative families, in the free moments (see :func:`dissipative_family`)
CUBIC_INVARIANTS = ("d", "alpha", "beta")
QUINTIC_INVARIANTS = ("d", "X", "Y")


def _family_invariants(interp: str, nu, m) -> dict:
    """The three numbers the characteristic polynomial of the dissipative family depends on.

    Cubic, order 3 (free ``nu_2, nu_3, m_3``)::

        d = 1 - 2 m_3 - 6 nu_2,  alpha = 12 m_3 + 36 nu_2 - 24 nu_3 - 5,
        beta = 48 m_3 nu_2 - 8 m_3 - 24 nu_2 + 8 nu_3 + 3

    Quintic, order 5 (free ``nu_4, nu_5, m_5``)::

        d = 3 m_5 + 15 nu_4 - 1,  X = 180 m_5 + 900 nu_4 - 360 nu_5 - 49,
        Y = 1080 m_5 nu_4 - 18 m_5 - 90 nu_4 - 36 nu_5 + 1
    """
    if interp == "cubic":
        nu2, nu3, m3 = nu[2], nu[3], m[3]
        return {"d": 1 - 2 * m3 - 6 * nu2, "alpha": 12 * m3 + 36 * nu2 - 24 * nu3 - 5,
                "beta": 48 * m3 * nu2 - 8 * m3 - 24 * nu2 + 8 * nu3 + 3}
    nu4, nu5, m5 = nu[4], nu[5], m[5]
    return {"d": 3 * m5 + 15 * nu4 - 1, "X": 180 * m5 + 900 * nu4 - 360 * nu5 - 49,
            "Y": 1080 * m5 * nu4 - 18 * m5 - 90 * nu4 - 36 * nu5 + 1}


def closed_characteristic(interp: str, inv: dict) -> tuple:
    """``(c2, c1, c0)`` of the dissipative family in its invariants (polynomials in ``w``)."""
    w = W
    if interp == "cubic":
        d, a, b = inv["d"], inv["alpha"], inv["beta"]
        c2 = 12 + (1 + a) * w + (a + b + 2 * d) * w**2 / 4
        c0 = 12 + (1 + a) * w + (a + b - 2 * d) * w**2 / 4
        c1 = -24 + (10 - 2 * a) * w + (a - b) * w**2 / 2
        return sp.expand(c2), sp.expand(c1), sp.expand(c0)
    d, X, Y = inv["d"], inv["X"], inv["Y"]
    c2 = 1800 - 30 * (X - 5) * w - R(5, 2) * (X - 2 * Y - 3) * w**2 - (5 * X - 20 * Y - 60 * d - 11) / 24 * w**3
    c0 = c2 - 5 * d * w**3
    P1 = 1800 * w - 30 * X * w**2 + 5 * Y * w**3
    return sp.expand(c2), sp.expand(P1 - c2 - c0), sp.expand(c0)


def _proportional(a: tuple, b: tuple) -> bool:
    """``a = lambda b`` for one nonzero constant ``lambda`` (exact)."""
    lam = sp.cancel(a[0].subs(W, 0) / b[0].subs(W, 0))
    return lam != 0 and all(sp.expand(sp.cancel(x - lam * y)) == 0 for x, y in zip(a, b))


def dissipative_family(interp: str) -> dict:
    """The highest-order family with ``det A != 1`` possible: cubic order 3, quintic order 5.

    One order below the top: three free moments, and the characteristic
    polynomial depends on them only through three invariants
    (:func:`_family_invariants`), checked here against the engine.
    """
    g = general_family(interp)
    nu, m, A = g["nu"], g["m"], g["A"]
    top = INTERPOLANTS[interp][1]
    k = top  # order 3 for the cubic (top index 3), order 5 for the quintic
    sol = {m[j]: exact_m(j) for j in range(1, k)}
    sol.update({nu[j]: exact_nu(j) for j in range(1, k - 1)})
    Ak = A.subs(sol)
    free = [s for s in (*nu[1:], *m[1:]) if s not in sol]
    # the family has exactly order k: the order conditions at k hold identically
    order_ok = not order_equations(Ak, free, k)
    polys = characteristic(Ak)
    inv_expr = _family_invariants(interp, nu, m)
    names = CUBIC_INVARIANTS if interp == "cubic" else QUINTIC_INVARIANTS
    syms = {n: sp.Symbol(n, real=True) for n in names}
    closed_in_moments = closed_characteristic(interp, inv_expr)
    matches = _proportional(polys, closed_in_moments)
    closed = closed_characteristic(interp, syms)
    J = jury(*closed)
    rpe, xib = rpe_adr_series(*closed, tuple(syms.values()), prec=top)
    return {"order": k, "free": free, "A": Ak, "invariants": inv_expr, "symbols": syms, "closed": closed,
            "closed_matches_engine": bool(matches), "order_holds": bool(order_ok), "jury": J, "rpe": rpe, "xib": xib}


def _family_entries(F: dict, family: str) -> dict:
    """The entries of a dissipation answer about its family (:func:`dissipative_family`), as text."""
    return {
        "family": family,
        "order_holds": F["order_holds"],
        "invariants": {k: sp.sstr(v) for k, v in F["invariants"].items()},
        "closed_characteristic": dict(zip(("c2", "c1", "c0"), (sp.sstr(c) for c in F["closed"]))),
        "closed_matches_engine": F["closed_matches_engine"],
        "jury": {k: sp.sstr(sp.factor(v)) for k, v in F["jury"].items()},
    }


def _series_entries(rpe_lead, adr_lead, order: int) -> dict:
    """The leading rpe and adr terms of an order-``order`` family as text (``Omega**(order+1)``, ``Omega**order``)."""
    return {"rpe": f"{sp.sstr(rpe_lead)} * Omega**{order + 1}", "adr": f"{sp.sstr(adr_lead)} * Omega**{order}"}


def optimal_family(interp: str):
    """The least-rpe unconditionally stable dissipative member for each rho_inf, in closed form.

    ``k = (1 - rho_inf)/(1 + rho_inf)``. Cubic (order 3): ``s = (sqrt(3 + 2 k**2) - sqrt(3))/k``,
    ``alpha = s**2``, ``beta = (2 - s**2)**2/12``, ``d = s (2 - s**2)/(2 sqrt(3))`` (double root
    ``+rho_inf`` of A at Omega = oo, ``P(-1) = beta (w - 24/(2 - alpha))**2``). Quintic (order 5):
    ``X = 2 (sqrt(36 + 33 k**2) - 5)/(1 + 3 k**2)``, ``Y = X**2/40``, ``d = k Y`` (double root
    ``-rho_inf`` at Omega = oo, ``P(1) = X**2 w (w - 120/X)**2/8``). Returns ``(rho symbol, invariants)``.
    """
    rho = sp.Symbol("rho_inf", nonnegative=True)
    k = (1 - rho) / (1 + rho)
    if interp == "cubic":
        s_ = (sp.sqrt(3 + 2 * k**2) - sp.sqrt(3)) / k
        return rho, {"alpha": s_**2, "beta": (2 - s_**2) ** 2 / 12, "d": s_ * (2 - s_**2) / (2 * sp.sqrt(3))}
    X = 2 * (sp.sqrt(36 + 33 * k**2) - 5) / (1 + 3 * k**2)
    return rho, {"X": X, "Y": X**2 / 40, "d": k * X**2 / 40}


def optimal_invariants(interp: str, rho_inf) -> dict:
    """The invariants of :func:`optimal_family` at one exact ``rho_inf`` in [0, 1] (1: PI3's, [3/3]'s)."""
    rho_inf = sp.sympify(rho_inf)
    if rho_inf == 1:  # k = 0: the conservative end of the family
        return ({"alpha": sp.Integer(0), "beta": R(1, 3), "d": sp.Integer(0)} if interp == "cubic"
                else {"X": sp.Integer(2), "Y": R(1, 10), "d": sp.Integer(0)})
    rho, fam = optimal_family(interp)
    return {key: sp.radsimp(v.subs(rho, rho_inf)) for key, v in fam.items()}


def moments_of(interp: str, inv: dict, branch: int = 1) -> tuple:
    """All D and V moments ``(nu, m)`` of the dissipative-family member with invariants ``inv``."""
    if interp == "cubic":
        mom = _moments_from_cubic_invariants(inv, branch)
        return (R(1, 2), R(1, 6), mom["nu2"], mom["nu3"]), (sp.Integer(1), R(1, 2), R(1, 3), mom["m3"])
    mom = _moments_from_quintic_invariants(inv, branch)
    return ((*(exact_nu(j) for j in range(4)), mom["nu4"], mom["nu5"]), (*(exact_m(j) for j in range(5)), mom["m5"]))


def cubic_dissipation() -> dict:
    """Third-order cubic members with ``det A != 1``: which are unconditionally stable, and the best."""
    F = dissipative_family("cubic")
    d, a, b = (F["symbols"][n] for n in CUBIC_INVARIANTS)
    nu2 = next(s for s in F["free"] if s.name == "nu2")
    nu3 = next(s for s in F["free"] if s.name == "nu3")
    m3 = next(s for s in F["free"] if s.name == "m3")
    inv = F["invariants"]
    # reachable invariants: real moments exist iff beta <= d**2 + (1 - alpha)/3
    real_identity = sp.expand(inv["d"] ** 2 + (1 - inv["alpha"]) / 3 - inv["beta"] - (12 * nu2 + inv["d"] - 1) ** 2) == 0
    # the same rule for D and V: nu_2 = 1/3 - mu_3, nu_3 = mu_3 - mu_4, m_3 = mu_3
    mu3, mu4 = sp.symbols("mu3 mu4", real=True)
    same = {nu2: R(1, 3) - mu3, nu3: mu3 - mu4, m3: mu3}
    same_identity = sp.expand((inv["beta"] - ((1 - inv["alpha"]) / 3 - 3 * inv["d"] ** 2)).subs(same)) == 0
    # a D rule with nonnegative weights and nodes in [0, 1]: nu_1 nu_3 >= nu_2**2 (Cauchy-Schwarz)
    x, y = sp.symbols("x y", real=True)  # x = 12 nu_2, y = 24 nu_3
    g3 = sp.expand((12 * inv["beta"] - (2 - inv["alpha"]) ** 2).subs({nu2: x / 12, nu3: y / 24}))
    dd, bb = sp.Symbol("d", real=True), sp.Symbol("beta", real=True)
    g3 = sp.expand(g3.subs(m3, sp.solve(inv["d"].subs(nu2, x / 12) - dd, m3)[0]))
    certificate = -12 * (x - 1) ** 2 - (y - 1) ** 2 + 12 * dd * (3 - 2 * x - y) - 36 * dd**2
    cert_ok = sp.expand(g3 - certificate) == 0
    # rpe and adr
    rpe_lead = sp.factor(F["rpe"].expr(4))
    adr_lead = sp.factor(F["xib"].expr(3))
    # infinity: alpha (x+1)**2 + beta (x-1)**2 + 2 d (x**2 - 1)
    X_ = sp.Symbol("x")
    n = 2
    lead = [sp.Poly(c, W).coeff_monomial(W**n) for c in F["closed"]]
    cayley = sp.expand(4 * (lead[0] * X_**2 + lead[1] * X_ + lead[2]) - (a * (X_ + 1) ** 2 + b * (X_ - 1) ** 2 + 2 * d * (X_**2 - 1))) == 0
    # the optimal family for a given rho_inf: its closed form is stable, real, and has rho_inf at infinity
    u, kq, xx = sp.symbols("u k x", nonnegative=True)  # u = s**2
    beta_f = (2 - u) ** 2 / 12
    square_ok = sp.cancel(jury(*closed_characteristic("cubic", {"alpha": u, "beta": beta_f, "d": dd}))["P(-1)"]
                          - beta_f * (W - 24 / (2 - u)) ** 2) == 0
    margin = sp.factor(u * (2 - u) ** 2 / 12 + (1 - u) / 3 - beta_f)  # d**2 + (1 - alpha)/3 - beta, d**2 = u beta
    # alpha = k**2 beta, d = k beta: the form at infinity is beta ((k + 1) x + k - 1)**2
    root_ok = sp.expand(kq**2 * bb * (xx + 1) ** 2 + bb * (xx - 1) ** 2 + 2 * kq * bb * (xx**2 - 1)
                        - bb * ((kq + 1) * xx + kq - 1) ** 2) == 0
    rho, fam = optimal_family("cubic")
    k_of = (1 - rho) / (1 + rho)
    on_line = sp.simplify(fam["alpha"] - k_of**2 * fam["beta"]) == 0 and sp.simplify(fam["d"] - k_of * fam["beta"]) == 0
    table = []
    for r in (R(0), R(1, 4), R(1, 2), R(3, 4), R(9, 10), R(1)):
        entry = _cubic_member_from_inv(optimal_invariants("cubic", r), rpe_lead, adr_lead, a, b, d)
        entry["rho_inf_target"] = sp.sstr(r)
        table.append(entry)
    pade12 = {"alpha": R(1, 3), "beta": R(1, 3), "d": R(1, 3)}
    pade_entry = _cubic_member_from_inv(pade12, rpe_lead, adr_lead, a, b, d)
    cs = closed_characteristic("cubic", pade12)
    pade_entry["pade_1_2"] = bool(is_pade_root(*cs, 1, 2))
    return {
        **_family_entries(F, "cubic Hermite, any D rule and V rule, order 3: m_0..m_2 = 1, 1/2, 1/3, nu_0, nu_1 = 1/2, "
                             "1/6; free nu_2, nu_3, m_3"),
        "stability_conditions": "d >= 0; alpha >= 0 (P(1) = w (alpha w + 12)); P(-1) = 48 + 4 (alpha - 2) w + "
                                "beta w**2 >= 0: beta >= 0 and (alpha >= 2 or (2 - alpha)**2 <= 12 beta)",
        "real_moments": "beta <= d**2 + (1 - alpha)/3  [d**2 + (1 - alpha)/3 - beta = (12 nu_2 + d - 1)**2]",
        "real_identity": bool(real_identity),
        "same_rule": "beta = (1 - alpha)/3 - 3 d**2",
        "same_rule_identity": bool(same_identity),
        "same_rule_conclusion": "(2 - alpha)**2 <= 12 beta = 4 - 4 alpha - 36 d**2 gives alpha**2 + 36 d**2 <= "
                                "0: d = alpha = 0, beta = 1/3 (PI3's A); alpha >= 2 gives beta < 0",
        "positive_d_certificate": "12 beta - (2 - alpha)**2 = " + sp.sstr(certificate) + "  (x = 12 nu_2, y = 24 nu_3)",
        "positive_d_certificate_identity": bool(cert_ok),
        "positive_d_conclusion": (
            "with y >= x**2 (D positive: nu_1 nu_3 >= nu_2**2), y <= 1 - 6 d (alpha >= 0), d >= 0: "
            "3 - 2x - y <= (1 - x)(3 + x), (1 - y)**2 >= 36 d**2 and |x| <= 1, so "
            "12 beta - (2 - alpha)**2 <= -12 [(1 - x - 2 d)**2 + 2 d**2] < 0 unless d = 0, x = y = 1 (PI3's moments)"
        ),
        **_series_entries(rpe_lead, adr_lead, 3),
        "rpe_bound": "10 alpha + 15 beta - 3 >= 10 alpha + 5 (2 - alpha)**2/4 - 3 = 2 + 5 alpha + 5 alpha**2/4 "
                     ">= 2 for alpha < 2 (>= 17 for alpha >= 2): rpe >= Omega**4/720 (PI3), equality iff alpha = 0, beta = 1/3",
        "optimality": (
            "rpe grows with alpha and beta; stability needs beta >= (2 - alpha)**2/12 (alpha < 2). At Omega = oo the roots "
            "solve alpha + 2 d z + beta z**2 = 0 in z = (x - 1)/(x + 1), z1 z2 = alpha/beta: complex roots have "
            "|x|**2 = (1 + |z|**2 + 2 Re z)/(1 + |z|**2 - 2 Re z), least at the double root d = sqrt(alpha beta); of real "
            "roots one has |z| <= r = sqrt(alpha/beta); so rho_inf >= |1 - r|/(1 + r), and rho_inf <= rho needs "
            "k <= r <= 1/k. The least rpe: beta = (2 - alpha)**2/12 and the least alpha with alpha >= k**2 beta, "
            "i.e. 2 sqrt(3) s = k (2 - s**2), s = sqrt(alpha): the family, which has real moments"
        ),
        "infinity_cayley": "4 (c2 x**2 + c1 x + c0) at Omega -> oo = alpha (x + 1)**2 + beta (x - 1)**2 + 2 d (x**2 - 1)",
        "infinity_cayley_identity": bool(cayley),
        "optimal_family": "s = (sqrt(3 + 2 k**2) - sqrt(3))/k, alpha = s**2, beta = (2 - s**2)**2/12, d = s (2 - s**2)/(2 sqrt(3)): "
                          "double root +rho_inf of A at Omega = oo, P(-1) = beta (w - 24/(2 - alpha))**2",
        "optimal_family_in_rho": {k: sp.sstr(v) for k, v in fam.items()},
        "optimal_family_parameter": "k = (1 - rho_inf)/(1 + rho_inf); s**2 in [0, 8 - 2 sqrt(15)]",
        "optimal_checks": {"P(-1) = beta (w - 24/(2 - alpha))**2": bool(square_ok),
                           "real moments margin (u = s**2)": sp.sstr(margin),
                           "real moments along the family": bool(sp.factor(margin - u * (1 - u) * (4 - u) / 12) == 0),
                           "alpha = k**2 beta, d = k beta": bool(on_line),
                           "at infinity beta ((k + 1) x + k - 1)**2: double root rho_inf": bool(root_ok)},
        "optimal_table": table,
        "pade_1_2": pade_entry,
    }


def _moments_from_cubic_invariants(inv: dict, branch: int = 1) -> dict:
    """The D and V moments ``nu_2, nu_3, m_3`` of a cubic order-3 member with given invariants."""
    d, a, b = (sp.sympify(inv[k]) for k in ("d", "alpha", "beta"))
    root = sp.sqrt(sp.radsimp(d**2 + (1 - a) / 3 - b))
    nu2 = ((1 - d) + branch * root) / 12
    return {"nu2": sp.radsimp(nu2), "nu3": sp.radsimp((1 - 6 * d - a) / 24), "m3": sp.radsimp((1 - d - 6 * nu2) / 2)}


def _cubic_member_from_inv(inv, rpe_lead, adr_lead, a, b, d) -> dict:
    sub = {a: inv["alpha"], b: inv["beta"], d: inv["d"]}
    cs = closed_characteristic("cubic", inv)
    mom = _moments_from_cubic_invariants(inv)
    nu = (R(1, 2), R(1, 6), mom["nu2"], mom["nu3"])
    return {
        "alpha": sp.sstr(sp.radsimp(inv["alpha"])), "beta": sp.sstr(sp.radsimp(inv["beta"])), "d": sp.sstr(sp.radsimp(inv["d"])),
        "alpha_value": float(inv["alpha"]), "beta_value": float(inv["beta"]), "d_value": float(inv["d"]),
        "moments": {k: sp.sstr(v) for k, v in mom.items()},
        "moment_values": {k: float(v) for k, v in mom.items()},
        "d_rule_positive": bool(nu[1] * nu[3] >= nu[2] ** 2),
        "rho_inf": float(_rho_inf_numeric(cs)),
        "rpe_coefficient": float(rpe_lead.subs(sub)), "adr_coefficient": float(adr_lead.subs(sub)),
        "characteristic_w": _poly_strings(cs),
    }


def _rho_inf_numeric(cs) -> float:
    import mpmath

    n = max(sp.degree(c, W) for c in cs)
    with mpmath.workdps(40):
        lead = [mpmath.mpf(str(sp.N(sp.Poly(c, W).coeff_monomial(W**n), 45))) for c in cs]
        if lead[0] == 0:
            return float("inf")
        disc = mpmath.sqrt(mpmath.mpc(lead[1] ** 2 - 4 * lead[0] * lead[2]))
        return float(max(abs((-lead[1] + sg * disc) / (2 * lead[0])) for sg in (1, -1)))


def _moments_from_quintic_invariants(inv: dict, branch: int = 1) -> dict:
    """``nu_4, nu_5, m_5`` of a quintic order-5 member with invariants ``d, X, Y``."""
    d, X, Y = (sp.sympify(inv[k]) for k in ("d", "X", "Y"))
    root = sp.sqrt(sp.radsimp(((X - 1) / 10 + 6 * d**2 - Y) / 6))
    nu4 = (1 + d + branch * root) / 30
    return {"nu4": sp.radsimp(nu4), "nu5": sp.radsimp((11 + 60 * d - X) / 360), "m5": sp.radsimp((1 + d) / 3 - 5 * nu4)}


def _d_positive_quintic(nu4, nu5) -> bool:
    """Whether D moments ``nu_0..nu_3`` exact and ``nu_4, nu_5`` admit a positive D rule on [0, 1] (Hankel test)."""
    nu = [exact_nu(k) for k in range(4)] + [sp.sympify(nu4), sp.sympify(nu5)]
    M1 = sp.Matrix(3, 3, lambda i, j: nu[i + j + 1])
    M2 = sp.Matrix(3, 3, lambda i, j: nu[i + j] - nu[i + j + 1])
    from itertools import combinations

    # positive semidefinite iff every principal minor is >= 0 (exact signs)
    return all(_sign_value(sp.radsimp(M.extract(list(I), list(I)).det())) >= 0
               for M in (M1, M2) for r in (1, 2, 3) for I in combinations(range(3), r))


def _quintic_member_from_inv(inv, rpe_lead, adr_lead, syms) -> dict:
    sub = {syms[k]: inv[k] for k in QUINTIC_INVARIANTS}
    cs = closed_characteristic("quintic", inv)
    mom = _moments_from_quintic_invariants(inv)
    return {
        **{k: sp.sstr(sp.radsimp(inv[k])) for k in QUINTIC_INVARIANTS},
        **{k + "_value": float(inv[k]) for k in QUINTIC_INVARIANTS},
        "moment_values": {k: float(v) for k, v in mom.items()},
        "d_rule_positive": bool(_d_positive_quintic(mom["nu4"], mom["nu5"])),
        "rho_inf": float(_rho_inf_numeric(cs)),
        "rpe_coefficient": float(rpe_lead.subs(sub)), "adr_coefficient": float(adr_lead.subs(sub)),
        "characteristic_w": _poly_strings(cs),
    }


def quintic_dissipation() -> dict:
    """Fifth-order quintic members with ``det A != 1``: which are unconditionally stable, and the best."""
    F = dissipative_family("quintic")
    syms = F["symbols"]
    d, X, Y = (syms[n] for n in QUINTIC_INVARIANTS)
    nu4 = next(s for s in F["free"] if s.name == "nu4")
    nu5 = next(s for s in F["free"] if s.name == "nu5")
    m5 = next(s for s in F["free"] if s.name == "m5")
    inv = F["invariants"]
    real_identity = sp.expand((inv["X"] - 1) / 10 + 6 * inv["d"] ** 2 - inv["Y"] - 6 * (30 * nu4 - 1 - inv["d"]) ** 2) == 0
    mu5, mu6 = sp.symbols("mu5 mu6", real=True)
    same = {nu4: R(1, 5) - mu5, nu5: mu5 - mu6, m5: mu5}
    same_identity = sp.expand((inv["Y"] - ((inv["X"] - 1) / 10 - R(15, 2) * inv["d"] ** 2)).subs(same)) == 0
    # a positive D rule: Schur complements of the two Hankel matrices, v = nu_4 - 1/30
    v = sp.Symbol("v", real=True)
    nu = [exact_nu(k) for k in range(4)] + [R(1, 30) + v, nu5]
    M1 = sp.Matrix(3, 3, lambda i, j: nu[i + j + 1])
    M2 = sp.Matrix(3, 3, lambda i, j: nu[i + j] - nu[i + j + 1])
    schur = lambda M: sp.expand(M[2, 2] - (M[:2, 2].T * M[:2, :2].inv() * M[:2, 2])[0, 0])  # noqa: E731
    lower = sp.expand(nu5 - schur(M1))   # nu_5 >= lower
    upper = sp.expand(nu5 + schur(M2))   # nu_5 <= upper  (schur(M2) = upper - nu_5)
    lower_ok = sp.expand(lower - (R(7, 300) + 2 * v + 120 * v**2)) == 0
    upper_ok = sp.expand(upper - (R(11, 450) + R(7, 3) * v - 80 * v**2)) == 0
    v_range = sorted(sp.solve(upper - lower, v), key=float)
    dd = sp.Symbol("d", real=True)
    Xm = sp.expand(inv["X"].subs(nu4, R(1, 30) + v))
    Ym = sp.expand(inv["Y"].subs(nu4, R(1, 30) + v))
    m5_of_d = sp.solve(inv["d"].subs(nu4, R(1, 30) + v) - dd, m5)[0]
    disc_identity = sp.expand((Xm**2 - 40 * Ym).subs(m5, m5_of_d) - ((Xm.subs(m5, m5_of_d) - 2) ** 2 + 216000 * v**2 - 14400 * dd * v)) == 0
    c_ = R(1, 5) - 840 * v + 28800 * v**2
    hmin = sp.minimum((c_ + 60 * dd) ** 2 - 14400 * v * dd + 216000 * v**2, dd)
    hmin_ok = sp.expand(hmin - 240 * v * (R(1, 5) + 28800 * v**2)) == 0
    rpe_lead = sp.factor(F["rpe"].expr(6))
    adr_lead = sp.factor(F["xib"].expr(5))
    x_ = sp.Symbol("x")
    lead = [sp.Poly(c, W).coeff_monomial(W**3) for c in F["closed"]]
    cayley = sp.expand(24 * (lead[0] * x_**2 + lead[1] * x_ + lead[2])
                       - (30 * Y * (x_ + 1) ** 2 + (11 - 5 * X - 10 * Y) * (x_ - 1) ** 2 + 60 * d * (x_**2 - 1))) == 0
    rho, fam = optimal_family("quintic")
    Xs = sp.Symbol("X", positive=True)
    P1f = sp.expand(jury(*closed_characteristic("quintic", {"d": dd, "X": Xs, "Y": Xs**2 / 40}))["P(1)"])
    p1_square = sp.expand(P1f - R(1, 8) * Xs**2 * W * (W - 120 / Xs) ** 2) == 0
    Pm = sp.expand(jury(*closed_characteristic("quintic", {"d": dd, "X": Xs, "Y": Xs**2 / 40}))["P(-1)"])
    disc = sp.factor(sp.discriminant(Pm, W))
    X1 = (sp.sqrt(69) - 5) / 2
    disc_roots = [r for f_, _ in sp.factor_list(sp.numer(disc))[1] if f_.has(Xs) for r in sp.Poly(f_, Xs).real_roots()]
    # the single real root of P(-1) is negative (leading coefficient > 0 for X < 2, P(-1)(0) = 7200 > 0)
    disc_ok = all(r == 2 or r < X1 for r in disc_roots) and bool(sp.N(disc.subs(Xs, R(9, 5))) < 0)
    k2 = (44 - 20 * Xs - Xs**2) / (3 * Xs**2)  # k**2 on the family
    realiz = sp.factor(sp.expand((Xs - 1) / 10 + 6 * k2 * Xs**4 / 1600 - Xs**2 / 40))
    realiz_roots = sp.Poly(sp.numer(sp.together(realiz)), Xs).real_roots()
    realiz_ok = all(not (X1 < r < 2) for r in realiz_roots) and bool(realiz.subs(Xs, R(9, 5)) > 0)
    kq, xx, yy = sp.symbols("k x Y", nonnegative=True)
    # on the family 11 - 5 X - 10 Y = 30 k**2 Y and d = k Y: the form at infinity is 30 Y ((k + 1) x + 1 - k)**2
    root_ok = sp.expand(30 * yy * (xx + 1) ** 2 + 30 * kq**2 * yy * (xx - 1) ** 2 + 60 * kq * yy * (xx**2 - 1)
                        - 30 * yy * ((kq + 1) * xx + 1 - kq) ** 2) == 0
    k_of = (1 - rho) / (1 + rho)
    on_line = sp.simplify(11 - 5 * fam["X"] - 10 * fam["Y"] - 30 * k_of**2 * fam["Y"]) == 0
    table = []
    for r in (R(0), R(1, 4), R(1, 2), R(3, 4), R(9, 10), R(1)):
        inv_r = optimal_invariants("quintic", r)
        entry = _quintic_member_from_inv(inv_r, rpe_lead, adr_lead, syms)
        entry["rho_inf_target"] = sp.sstr(r)
        table.append(entry)
    pade23 = {"X": R(7, 5), "Y": R(1, 10), "d": R(1, 10)}
    pade_entry = _quintic_member_from_inv(pade23, rpe_lead, adr_lead, syms)
    pade_entry["pade_2_3"] = bool(is_pade_root(*closed_characteristic("quintic", pade23), 2, 3))
    pade_entry["moments"] = {k: sp.sstr(v_) for k, v_ in _moments_from_quintic_invariants(pade23).items()}
    return {
        **_family_entries(F, "quintic Hermite, any D rule and V rule, order 5: m_0..m_4 = 1/(k+1), nu_0..nu_3 = "
                             "1/((k+1)(k+2)); free nu_4, nu_5, m_5"),
        "stability_conditions": "d >= 0; P(1)/(5 w) = Y w**2 - 6 X w + 360 >= 0: Y >= 0 and (X <= 0 or X**2 <= "
                                "40 Y); P(-1) >= 0 (a cubic in w; its leading coefficient gives 5 X + 10 Y <= 11)",
        "real_moments": "Y <= (X - 1)/10 + 6 d**2  [(X - 1)/10 + 6 d**2 - Y = 6 (30 nu_4 - 1 - d)**2]",
        "real_identity": bool(real_identity),
        "same_rule": "Y = (X - 1)/10 - 15 d**2/2",
        "same_rule_identity": bool(same_identity),
        "same_rule_conclusion": "X**2 <= 40 Y = 4 (X - 1) - 300 d**2 gives (X - 2)**2 + 300 d**2 <= 0: d = 0, X "
                                "= 2, Y = 1/10 (the sixth-order Pade [3/3] member); X <= 0 gives Y < 0",
        "positive_d_bounds": {"lower": sp.sstr(lower), "upper": sp.sstr(upper), "v": "nu_4 - 1/30",
                              "lower_ok": bool(lower_ok), "upper_ok": bool(upper_ok), "v_range": [sp.sstr(x) for x in v_range]},
        "positive_d_identities": {"X**2 - 40 Y": "(X - 2)**2 + 216000 v**2 - 14400 d v", "ok": bool(disc_identity),
                                  "min over d of (c + 60 d)**2 - 14400 v d + 216000 v**2": sp.sstr(sp.factor(hmin)),
                                  "min_ok": bool(hmin_ok)},
        "positive_d_conclusion": (
            "a D rule with nonnegative weights and nodes in [0, 1] needs lower(v) <= nu_5 <= upper(v), so |v| bounds: "
            "-1/600 <= v <= 1/300, and X - 2 >= g = 1/5 + 60 d - 840 v + 28800 v**2. If X > 0: g <= 0 forces "
            "0 <= d < 14 v, so X**2 - 40 Y >= 216000 v**2 - 14400 d v > 0; g > 0 gives X**2 - 40 Y >= g**2 + 216000 v**2 "
            "- 14400 d v >= 240 v (1/5 + 28800 v**2) > 0 (v > 0; trivially for v <= 0): P(1) < 0 somewhere. If X <= 0: "
            "g <= -2 forces v >= 11/4200 and d <= 1/100, so Y <= -1/10 + 360 v d <= -0.088 < 0: P(1) < 0 at large w. "
            "No fifth-order quintic member with a positive D rule is unconditionally stable, dissipative or not"
        ),
        **_series_entries(rpe_lead, adr_lead, 5),
        "rpe_bound": "27 + 70 Y - 14 X >= 27 + 7 X**2/4 - 14 X >= 6 on 0 < X <= 2 (Y >= X**2/40 and 5 X + 10 Y "
                     "<= 11 give X <= 2); X <= 0: >= 27. So rpe >= Omega**6/100800 (the [3/3] member), equality iff X = 2, Y = 1/10",
        "optimality": (
            "rpe grows with Y and falls with X. At Omega = oo the roots solve a + 2 c z + b z**2 = 0 in z = (x - 1)/(x + 1) "
            "with a = 30 Y, b = 11 - 5 X - 10 Y, c = 30 d, so as for the cubic rho_inf >= |1 - r|/(1 + r), "
            "r**2 = 30 Y/(11 - 5 X - 10 Y), and rho_inf <= rho needs r <= 1/k: Y (30 k**2 + 10) <= 11 - 5 X. With "
            "Y >= X**2/40 (P(1), X > 0) the least rpe is at Y = X**2/40 (7 X**2/4 - 14 X falls for X < 4) and the largest "
            "X with (3 k**2 + 1) X**2/4 + 5 X - 11 <= 0: the family, on which P(-1) > 0 and the moments are real, so it "
            "is feasible; X <= 0 gives rpe >= 27/604800, above the whole family"
        ),
        "infinity_cayley": "24 (c2 x**2 + c1 x + c0) at Omega -> oo = 30 Y (x + 1)**2 + (11 - 5 X - 10 Y) (x - 1)**2 + 60 d (x**2 - 1)",
        "infinity_cayley_identity": bool(cayley),
        "optimal_family": "X = 2 (sqrt(36 + 33 k**2) - 5)/(1 + 3 k**2), Y = X**2/40, d = k Y: double root -rho_inf of A at "
                          "Omega = oo, P(1) = X**2 w (w - 120/X)**2/8",
        "optimal_family_in_rho": {k: sp.sstr(v_) for k, v_ in fam.items()},
        "optimal_family_parameter": "k = (1 - rho_inf)/(1 + rho_inf); X in [(sqrt(69) - 5)/2, 2]",
        "optimal_checks": {"P(1) = X**2 w (w - 120/X)**2/8": bool(p1_square), "P(-1) discriminant": sp.sstr(disc),
                           "P(-1) > 0 on w >= 0": bool(disc_ok), "real moments along the family": bool(realiz_ok),
                           "real moments margin": sp.sstr(realiz),
                           "11 - 5 X - 10 Y = 30 k**2 Y": bool(on_line),
                           "at infinity 30 Y ((k + 1) x + 1 - k)**2: double root -rho_inf": bool(root_ok)},
        "optimal_table": table,
        "pade_2_3": pade_entry,
    }
