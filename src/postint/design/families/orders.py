"""The fourth- and sixth-order families, and the moment ranges of positive rules."""

from __future__ import annotations

import functools

import sympy as sp

from postint.design.families.analysis import order_conditions
from postint.design.families.moments import INTERPOLANTS, exact_m, exact_nu, general_family


def _sstr(e) -> str:
    return sp.sstr(sp.factor(e)) if isinstance(e, sp.Expr) else str(e)


def _order_pattern(conds: list, nu, m) -> dict:
    """Order conditions as text, and whether they are "exact moments", order by order."""
    rows, cumulative, pattern = [], {}, True
    for c in conds:
        cumulative.update(c["new"])
        k = c["order"]
        want = {m[j]: exact_m(j) for j in range(1, k) if j < len(m)}
        want.update({nu[j]: exact_nu(j) for j in range(1, k - 1) if j < len(nu)})
        if c["possible"]:
            pattern = pattern and all(sp.simplify(cumulative.get(s, s) - v) == 0 for s, v in want.items()) and set(cumulative) == set(want)
        rows.append({
            "order": k,
            "possible": c["possible"],
            "conditions": {s.name: sp.sstr(v) for s, v in sorted(cumulative.items(), key=lambda kv: kv[0].name)} if c["possible"] else None,
        })
    return {"rows": rows, "exact_moment_pattern": bool(pattern),
            "max_order": max(r["order"] for r in rows if r["possible"])}


@functools.cache
def top_order_family(interp: str) -> dict:
    """The family at its highest order: general ``A`` with the order conditions imposed.

    Cubic Hermite: order 4, free ``nu_3``; quintic: order 6, free ``nu_5``.
    """
    g = general_family(interp)
    nu, m, A = g["nu"], g["m"], g["A"]
    params = [*nu[1:], *m[1:]]
    top = INTERPOLANTS[interp][1]
    conds = order_conditions(A, params, top + 3)
    pattern = _order_pattern(conds, nu, m)
    sol = {}
    for c in conds:
        sol.update(c["new"])
        sol = {a: sp.sympify(b).subs(c["new"]) for a, b in sol.items()}
    free = [p for p in params if p not in sol]
    At = A.subs(sol).applyfunc(lambda e: sp.factor(sp.cancel(e)))
    return {"A": At, "free": free, "solution": sol, "order_pattern": pattern, "derive_seconds": g["seconds"]}


# ---------------------------------------------------------------- positive rules: the moment ranges


def moment_range(known) -> tuple:
    """``(low, high)`` of the next moment ``c_n`` of a positive measure on [0, 1] with moments ``known = c_0..c_{n-1}``.

    Necessary conditions of the truncated Hausdorff moment problem (positive
    semidefinite Hankel matrices): for ``n = 2j+1`` the matrices
    ``[c_{i+k+1}]`` and ``[c_{i+k} - c_{i+k+1}]`` (``i, k <= j``), for ``n = 2j``
    ``[c_{i+k}]`` (``i, k <= j``) and ``[c_{i+k+1} - c_{i+k+2}]`` (``i, k < j``).
    The unknown sits in one corner, so each bound is a Schur complement (the
    leading blocks are positive definite here). The bounds are attained by the
    principal representations (for the V moments of degree 6: Gauss-Legendre(3)
    and Gauss-Lobatto(4)).
    """
    c = [sp.sympify(x) for x in known]
    n = len(c)
    x = sp.Symbol("c_next")
    c = c + [x]
    if n % 2:
        j = n // 2
        lower = sp.Matrix(j + 1, j + 1, lambda i, k: c[i + k + 1])
        upper = sp.Matrix(j + 1, j + 1, lambda i, k: c[i + k] - c[i + k + 1])
    else:
        j = n // 2
        lower = sp.Matrix(j + 1, j + 1, lambda i, k: c[i + k])
        upper = sp.Matrix(j, j, lambda i, k: c[i + k + 1] - c[i + k + 2])

    def corner_bound(M):
        lead = M[:-1, :-1]
        if not all(lead[:k, :k].det() > 0 for k in range(1, lead.shape[0] + 1)):
            raise ValueError("leading block not positive definite: the known moments are extreme")
        b = M[:-1, -1]
        return sp.nsimplify(sp.expand(M[-1, -1] - (b.T * lead.inv() * b)[0, 0]))

    lo_expr, hi_expr = corner_bound(lower), corner_bound(upper)  # >= 0 both
    lo = sp.solve(lo_expr, x)[0]
    hi = sp.solve(hi_expr, x)[0]
    return lo, hi
