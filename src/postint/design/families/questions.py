"""Named rules and their realizations, and the first two questions: cubic Hermite of fourth order,
quintic Hermite of sixth order (the third, algorithmic dissipation, is :mod:`.dissipation`; the search
over positive rules :mod:`.search`)."""

from __future__ import annotations

import time

import sympy as sp

from postint.design.families.analysis import (
    characteristic,
    is_pade_root,
    jury,
    member_polys,
    stability_windows,
    unconditional_set,
    windows_text,
)
from postint.design.families.moments import INTERPOLANTS, R, exact_m, exact_nu, rule_moments
from postint.design.families.orders import _sstr, moment_range, top_order_family
from postint.symbolic import symbols as S
from postint.symbolic.methods.interpolants import CubicHermite
from postint.symbolic.methods.quadrature import Rule


def named_rules() -> dict:
    from postint.symbolic.methods import quadrature as Q

    return {
        "simpson": Q.simpson(),
        "simpson38": Rule("simpson38", (sp.Integer(0), R(1, 3), R(2, 3), sp.Integer(1)), (R(1, 8), R(3, 8), R(3, 8), R(1, 8))),
        "gauss_legendre(2)": Q.gauss_legendre(2),
        "gauss_legendre(3)": Q.gauss_legendre(3),
        "gauss_legendre(4)": Q.gauss_legendre(4),
        "gauss_lobatto(4)": Q.gauss_lobatto(4),
        "gauss_lobatto(5)": Q.gauss_lobatto(5),
    }


def signed_rules() -> dict:
    """Rules with a negative weight whose moments give the sixth-order unconditionally stable quintic member.

    ``equispaced(7)``: nodes ``k/6``, weights from ``mu_0..mu_5 = 1/(k+1)`` and ``mu_6 = 17/120``;
    ``2 gauss_legendre(3) - gauss_lobatto(4)``: ``mu_6 = 2 (57/400) - 43/300 = 17/120``.
    """
    from postint.symbolic.methods import quadrature as Q

    nodes = [R(k, 6) for k in range(7)]
    target = [R(1, k + 1) for k in range(6)] + [R(17, 120)]
    V = sp.Matrix(7, 7, lambda k, i: nodes[i] ** k)
    wts = list(V.LUsolve(sp.Matrix(target)))
    g, l = Q.gauss_legendre(3), Q.gauss_lobatto(4)
    pairs = sorted([(c, 2 * wt) for c, wt in zip(g.nodes, g.weights)] + [(c, -wt) for c, wt in zip(l.nodes, l.weights)],
                   key=lambda p: float(p[0]))
    return {
        "equispaced(7)": Rule("equispaced(7)", tuple(nodes), tuple(wts)),
        "2*gauss_legendre(3) - gauss_lobatto(4)": Rule("2*gauss_legendre(3) - gauss_lobatto(4)",
                                                       tuple(p[0] for p in pairs), tuple(p[1] for p in pairs)),
    }


def _matrix_strings(A: sp.Matrix) -> list:
    return [[sp.sstr(sp.factor(A[i, j])) for j in range(2)] for i in range(2)]


def _windows_of(interp: str, nu, m) -> dict:
    A, polys = member_polys(interp, nu, m)
    wins = stability_windows(*polys, A)
    first = wins[0] if wins and wins[0]["lo"] == "0" else None
    limit = None if first is None else ("oo" if first["hi"] == "oo" else first["hi"])
    return {"windows": wins, "windows_text": windows_text(wins),
            "stability_limit_Omega2": limit,
            "stability_limit_Omega": None if limit in (None, "oo") else float(sp.sqrt(sp.sympify(limit)))}


def _stable_top_member(interp: str) -> tuple:
    """The top-order family, its one free moment, ``A``, the Schur-Cohn polynomials, the exact
    unconditionally stable set, its single point (or None) and ``A`` there."""
    T = top_order_family(interp)
    (free,) = T["free"]
    A = T["A"]
    c2, c1, c0 = characteristic(A)
    stable = unconditional_set(c2, c1, c0, free, A)
    point = stable[0]["lo"] if len(stable) == 1 and stable[0]["lo"] == stable[0]["hi"] else None
    A_star = A.subs(free, sp.sympify(point)).applyfunc(sp.factor) if point else None
    return T, free, A, jury(c2, c1, c0), stable, point, A_star


def _top_order_members(interp: str) -> list:
    """The named rules (one for D and V) whose members have the top order, and exact integration:
    the free moment ``nu_top``, the same rule's ``mu_(top+1) = 1/(top+1) - nu_top``, the windows."""
    top = INTERPOLANTS[interp][1]
    key, same_key = f"nu{top}", f"mu{top + 1}"
    members = []
    for name, rule in named_rules().items():
        nu, m = rule_moments(rule, top)
        exact = all(sp.simplify(nu[j] - exact_nu(j)) == 0 for j in range(top))
        if exact and all(sp.simplify(m[j] - exact_m(j)) == 0 for j in range(top + 1)):
            entry = {"rule": name, key: sp.sstr(nu[top]), same_key: sp.sstr(R(1, top + 1) - nu[top])}
            entry.update(_windows_of(interp, nu, m))
            members.append(entry)
    exact_entry = {"rule": "exact", key: sp.sstr(exact_nu(top)), same_key: sp.sstr(exact_m(top + 1))}
    exact_entry.update(_windows_of(interp, tuple(exact_nu(k) for k in range(top + 1)), tuple(exact_m(k) for k in range(top + 1))))
    members.append(exact_entry)
    return members


def sampled_member(interp: str, rule_d: Rule, rule_v: Rule, name: str) -> dict:
    """A concrete member with the forcing sampled at the nodes: ``A``, samples and both LTE orders."""
    from postint.symbolic.analysis import accuracy
    from postint.symbolic.methods.postintegration import Scheme, derive

    t0 = time.perf_counter()
    d = derive(Scheme(name, INTERPOLANTS[interp][0], rule_d, rule_v))
    out = {"samples": [sp.sstr(c) for c in d.samples], "A": d.A.subs(S.xi, 0)}
    if all(c.is_Rational for c in d.samples):
        hom, part = accuracy.lte_homogeneous(d), accuracy.lte_particular(d)
        out["lte_homogeneous"] = {k: {"coefficient": sp.sstr(c), "power": p} for k, (c, p) in hom.items()}
        out["lte_particular"] = {k: {"coefficient": sp.sstr(c), "power": p} for k, (c, p) in part.items()}
        out["order"] = min(p for part_ in (hom, part) for _, p in part_.values()) - 1
    else:  # the LTE analysis works over the rationals (Taylor coefficients in QQ(omega, kappa))
        out["lte_error"] = "not computed: the LTE analysis needs rational samples"
    out["seconds"] = round(time.perf_counter() - t0, 2)
    return out


# ---------------------------------------------------------------- question 1: cubic Hermite, fourth order


def cubic_fourth_order() -> dict:
    """Every cubic-Hermite member of order 4, and which of them is unconditionally stable."""
    from postint.symbolic.methods import quadrature as Q
    from postint.symbolic.methods.postintegration import Scheme, derive

    T, nu3, A, J, stable, point, A_star = _stable_top_member("cubic")
    pi3 = derive(Scheme("pi3", CubicHermite(), Q.simpson(), Q.simpson())).A.subs(S.xi, 0)
    equals_pi3 = A_star is not None and all(sp.cancel(A_star[i] - pi3[i]) == 0 for i in range(4))
    cs = characteristic(A_star) if A_star is not None else None
    # the rules that realize it: same rule mu_4 = 1/4 - nu_3; positive rules are extreme there
    mu4_star = R(1, 4) - sp.sympify(point)
    same_range = moment_range([R(1, k + 1) for k in range(4)])
    d_range = moment_range([exact_nu(k) for k in range(3)])
    # a realization with different rules: D = Simpson, V = Simpson's 3/8 rule (sampled forcing)
    mixed = sampled_member("cubic", Q.simpson(), named_rules()["simpson38"], "cubic_simpson_simpson38")
    mixed_equal = all(sp.cancel(mixed["A"][i] - pi3[i]) == 0 for i in range(4))
    members = _top_order_members("cubic")
    return {
        "order_conditions": T["order_pattern"],
        "derive_seconds": round(T["derive_seconds"], 2),
        "free_parameter": nu3.name,
        "A": _matrix_strings(A),
        "jury": {k: _sstr(v) for k, v in J.items()},
        "det_is_one": J["c2 - c0"] == 0,
        "unconditionally_stable_set": stable,
        "stable_nu3": point,
        "stable_mu4_same_rule": sp.sstr(mu4_star),
        "A_stable": _matrix_strings(A_star) if A_star is not None else None,
        "equals_pi3": bool(equals_pi3),
        "pade_2_2": bool(cs is not None and is_pade_root(*cs, 2, 2)),
        "positive_same_rule_mu4_range": [sp.sstr(same_range[0]), sp.sstr(same_range[1])],
        "positive_d_nu3_range": [sp.sstr(d_range[0]), sp.sstr(d_range[1])],
        "stable_is_positive_extreme": bool(sp.sympify(point) == d_range[0] and mu4_star == same_range[1]),
        "mixed_realization": {"rule_d": "simpson", "rule_v": "simpson38", "samples": mixed["samples"],
                              "A_equals_pi3": bool(mixed_equal), "order": mixed.get("order"),
                              "lte_particular": mixed.get("lte_particular")},
        "members": members,
    }


# ---------------------------------------------------------------- question 2: quintic Hermite, sixth order


def quintic_sixth_order() -> dict:
    """Every quintic-Hermite member of order 6, which is unconditionally stable, and which rules give it."""
    T, nu5, A, J, stable, point, A_star = _stable_top_member("quintic")
    cs = characteristic(A_star)
    # the lead's closed form of the stable member
    O, dt = S.Omega, S.dt
    den = O**6 + 24 * O**4 + 720 * O**2 + 14400
    diag = -(O**3 - 12 * O**2 - 60 * O + 120) * (O**3 + 12 * O**2 - 60 * O - 120) / den
    closed = sp.Matrix([[diag, 24 * dt * (O**2 - 60) * (O**2 - 10) / den], [-24 * O**2 * (O**2 - 60) * (O**2 - 10) / (dt * den), diag]])
    closed_ok = all(sp.cancel(A_star[i] - closed[i]) == 0 for i in range(4))
    mu6_star = R(1, 6) - sp.sympify(point)
    same_range = moment_range([R(1, k + 1) for k in range(6)])
    d_range = moment_range([exact_nu(k) for k in range(5)])
    members = _top_order_members("quintic")
    signed = {}
    s = sp.Symbol("s")
    for name, rule in signed_rules().items():
        mom = [sp.nsimplify(sp.simplify(rule.integrate(s**k, s))) for k in range(8)]
        entry = {"nodes": [sp.sstr(c) for c in rule.nodes], "weights": [sp.sstr(wt) for wt in rule.weights],
                 "moments": [sp.sstr(x) for x in mom], "negative_weights": sum(1 for wt in rule.weights if wt < 0)}
        mem = sampled_member("quintic", rule, rule, "quintic_signed")
        entry["A_equals_stable_member"] = bool(all(sp.cancel(mem["A"][i] - A_star[i]) == 0 for i in range(4)))
        for key in ("samples", "order", "lte_homogeneous", "lte_particular", "lte_error", "seconds"):
            if key in mem:
                entry[key] = mem[key]
        signed[name] = entry
    return {
        "order_conditions": T["order_pattern"],
        "derive_seconds": round(T["derive_seconds"], 2),
        "free_parameter": nu5.name,
        "jury": {k: _sstr(v) for k, v in J.items()},
        "det_is_one": J["c2 - c0"] == 0,
        "unconditionally_stable_set": stable,
        "stable_nu5": point,
        "stable_mu6_same_rule": sp.sstr(mu6_star),
        "A_stable": _matrix_strings(A_star),
        "A_stable_matches_closed_form": bool(closed_ok),
        "pade_3_3": bool(is_pade_root(*cs, 3, 3)),
        "positive_same_rule_mu6_range": [sp.sstr(same_range[0]), sp.sstr(same_range[1])],
        "positive_d_nu5_range": [sp.sstr(d_range[0]), sp.sstr(d_range[1])],
        "stable_outside_positive": bool(not (same_range[0] <= mu6_star <= same_range[1])
                                        and not (d_range[0] <= sp.sympify(point) <= d_range[1])),
        "gauss_legendre3_is_minimal_mu6": sp.sstr(same_range[0]),
        "members": members,
        "signed_rules": signed,
    }
