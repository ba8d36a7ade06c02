"""Numeric evidence, the claims, and what ``python -m postint.design.families`` writes
(``generated/design/families.json`` and ``families.md``)."""

from __future__ import annotations

import json
import time
from pathlib import Path

import sympy as sp

from postint.design.families.analysis import (
    _poly_strings,
    characteristic,
    member_polys,
    stability_windows,
    windows_text,
)
from postint.design.families.dissipation import (
    CUBIC_INVARIANTS,
    QUINTIC_INVARIANTS,
    closed_characteristic,
    cubic_dissipation,
    quintic_dissipation,
)
from postint.design.families.moments import R, rule_moments
from postint.design.families.orders import top_order_family
from postint.design.families.questions import cubic_fourth_order, named_rules, quintic_sixth_order
from postint.design.families.search import positive_search
from postint.paths import GENERATED, ROOT  # noqa: F401 - ROOT as before

OUT = GENERATED / "design"


def _probe(label: str, cs, expect_stable: bool, rho_inf=None, window_points=None) -> dict:
    out = {"label": label, "characteristic_w": _poly_strings(cs), "expect_stable": bool(expect_stable)}
    if rho_inf is not None:
        out["rho_inf"] = float(rho_inf)
    if window_points:
        out["window_points"] = window_points
    return out


def _window_probe(label: str, interp: str, rule_name: str, top: int) -> dict:
    """Numeric probe points of a conditionally stable member: inside each window and each gap."""
    nu, m = rule_moments(named_rules()[rule_name], top)
    A, cs = member_polys(interp, nu, m)
    wins = stability_windows(*cs, A)
    inside, gaps = [], []
    edges = []
    for wdw in wins:
        lo, hi = wdw["lo_value"], wdw["hi_value"]
        inside.append((lo + hi) / 2 if hi is not None else 2 * lo + 1)
        edges.append((lo, hi))
    for (_, hi), (lo2, _) in zip(edges, edges[1:]):
        gaps.append((hi + lo2) / 2)
    if edges and edges[-1][1] is not None:
        gaps.append(2 * edges[-1][1])
    out = _probe(label, cs, False)
    out["windows_text"] = windows_text(wins)
    out["stable_points_w"] = inside
    out["unstable_points_w"] = gaps
    return out


def _probes_around(cs, sym, name: str, star: tuple, step, other: tuple) -> dict:
    """The stable member ``star = (value, label)`` of a one-parameter family as the candidate; the
    members ``step`` either side of it and ``other`` (a named rule's) as controls."""
    def probe(value, label, stable):
        return _probe(f"{name} = {label}", tuple(sp.expand(c.subs(sym, value)) for c in cs), stable, 1 if stable else None)

    (v, label), (o, other_label) = star, other
    return {"candidates": [probe(v, f"{v} ({label})", True)],
            "controls": [probe(v + step, f"{v} + {step}", False), probe(v - step, f"{v} - {step}", False),
                         probe(o, f"{o} ({other_label})", False)]}


def claims_data(q1: dict, q2: dict, dc: dict, dq: dict, search: dict) -> list:
    """The claims with their criteria, controls and the numbers a scene checks again (mpmath)."""
    T4, T6 = top_order_family("cubic"), top_order_family("quintic")
    (nu3,), (nu5,) = T4["free"], T6["free"]
    c4 = characteristic(T4["A"])
    c6 = characteristic(T6["A"])

    claims = []
    ok1 = (q1["order_conditions"]["exact_moment_pattern"] and q1["order_conditions"]["max_order"] == 4 and q1["det_is_one"]
           and q1["stable_nu3"] == "1/24" and q1["equals_pi3"] and q1["mixed_realization"]["A_equals_pi3"])
    claims.append({
        "id": "design_cubic_pi3_unique",
        "ok": bool(ok1),
        "statement": (
            "Cubic Hermite, any D rule and any V rule: order 4 iff the V moments m_0..m_3 and the D moments nu_0..nu_2 are "
            "exact (order 5 is impossible); the one free moment nu_3 = L_D(s**3) keeps det A = 1, and the member is "
            "unconditionally stable iff nu_3 = 1/24 (same rule: mu_4 = 5/24). That member's A is PI3's, exactly "
            "(principal root Pade [2/2]). Yes, PI3 is the only one: every fourth-order unconditionally stable cubic "
            "member has PI3's A; other rules with those moments (e.g. D = Simpson, V = Simpson's 3/8 rule) change only "
            "the force samples."
        ),
        "criterion": (
            "exact: the Schur-Cohn polynomials of the order-4 family, P(1) = -4 w ((24 nu_3 - 1) w - 12) and "
            "P(-1) = 16 (w - 12)(2 nu_3 w - 1), are >= 0 on all w = Omega**2 > 0 only at nu_3 = 1/24 (one-parameter "
            "decomposition); numeric: max rho(A) <= 1 + 1e-25 on Omega in [1e-2, 1e4] (mpmath, 40 digits) at nu_3 = 1/24"
        ),
        "control": "the same criterion at nu_3 = 1/24 +- 1/240 and at Gauss-Lobatto(4)'s nu_3 = 1/20 must fail",
        "detail": (
            f"order conditions {q1['order_conditions']['rows'][3]['conditions']}; stable set {q1['unconditionally_stable_set']}; "
            f"positive same rules have mu_4 in [{', '.join(q1['positive_same_rule_mu4_range'])}] (PI3's 5/24 is the upper end: "
            f"Simpson is the only positive rule with it), positive D rules nu_3 in [{', '.join(q1['positive_d_nu3_range'])}] "
            f"(1/24 the lower end: D must be Simpson's weights on 0, 1/2). Mixed D = Simpson, V = simpson38: A = PI3's, "
            f"samples {', '.join(q1['mixed_realization']['samples'])}, order {q1['mixed_realization']['order']}."
        ),
        **_probes_around(c4, nu3, "nu_3", (R(1, 24), "PI3"), R(1, 240), (R(1, 20), "Gauss-Lobatto(4), exact integration")),
    })
    sr = q2["signed_rules"]
    ok2 = (q2["order_conditions"]["exact_moment_pattern"] and q2["order_conditions"]["max_order"] == 6 and q2["det_is_one"]
           and q2["stable_nu5"] == "1/40" and q2["pade_3_3"] and q2["A_stable_matches_closed_form"] and q2["stable_outside_positive"]
           and all(e["A_equals_stable_member"] for e in sr.values()) and sr["equispaced(7)"].get("order") == 6)
    claims.append({
        "id": "design_quintic_sixth_order",
        "ok": bool(ok2),
        "statement": (
            "Quintic Hermite, any D rule and any V rule: order 6 iff m_0..m_5 and nu_0..nu_4 are exact (order 7 is "
            "impossible); det A = 1; unconditionally stable iff nu_5 = 1/40 (same rule: mu_6 = 17/120), and then the "
            "principal root is exactly the Pade [3/3] approximant of exp(i Omega). No rule with nonnegative weights and "
            "nodes in [0, 1] reaches it, neither one rule for both (mu_6 >= 57/400, Gauss-Legendre(3)) nor different "
            "rules (a positive D rule has nu_5 <= 11/450 < 1/40). Signed rules do: equispaced(7) and "
            "2 Gauss-Legendre(3) - Gauss-Lobatto(4); with the forcing sampled at equispaced(7)'s nodes the particular "
            "LTE is O(dt**7) as well (order 6)."
        ),
        "criterion": (
            "exact: P(1) = -10 w (w - 60)(36 nu_5 w - w + 6), P(-1) = 18 (w - 10)(40 nu_5 w**2 - 480 nu_5 w - w**2 + 20 w - 80) "
            ">= 0 on all w > 0 only at nu_5 = 1/40; Hankel bounds of the positive moment problem; numeric: max rho <= 1 + 1e-25 "
            "on Omega in [1e-2, 1e4] at nu_5 = 1/40"
        ),
        "control": "nu_5 = 1/40 +- 1/400 and Gauss-Legendre(3)'s nu_5 = 29/1200 must fail the numeric criterion",
        "detail": (
            f"stable set {q2['unconditionally_stable_set']}; positive same rules mu_6 in "
            f"[{', '.join(q2['positive_same_rule_mu6_range'])}], "
            f"positive D rules nu_5 in [{', '.join(q2['positive_d_nu5_range'])}]; equispaced(7) weights "
            f"{', '.join(sr['equispaced(7)']['weights'])}; LTE {sr['equispaced(7)'].get('lte_homogeneous')} (homogeneous), "
            f"{sr['equispaced(7)'].get('lte_particular')} (particular)."
        ),
        **_probes_around(c6, nu5, "nu_5", (R(1, 40), "Pade [3/3]"), R(1, 400), (R(29, 1200), "Gauss-Legendre(3)")),
    })
    ok3 = all(dx[key] for dx in (dc, dq) for key in ("order_holds", "closed_matches_engine", "real_identity",
                                                     "same_rule_identity", "infinity_cayley_identity"))
    ok3 = ok3 and dc["positive_d_certificate_identity"] and all(dq["positive_d_bounds"][k] for k in ("lower_ok", "upper_ok"))
    ok3 = ok3 and dq["positive_d_identities"]["ok"] and dq["positive_d_identities"]["min_ok"]
    ok3 = ok3 and all(v for dx in (dc, dq) for v in dx["optimal_checks"].values() if isinstance(v, bool))
    ok3 = ok3 and dc["pade_1_2"]["pade_1_2"] and dq["pade_2_3"]["pade_2_3"]
    # the least-rpe members at rho_inf = 0 beat the L-stable Pade members in rpe and in low-frequency damping
    for dx, ref in ((dc, dc["pade_1_2"]), (dq, dq["pade_2_3"])):
        best = dx["optimal_table"][0]
        ok3 = ok3 and best["rpe_coefficient"] < ref["rpe_coefficient"] and best["adr_coefficient"] < ref["adr_coefficient"]
    # and none of the dissipative ones has a positive D rule
    ok3 = ok3 and not any(r["d_rule_positive"] for dx in (dc, dq) for r in dx["optimal_table"] if r["rho_inf_target"] != "1")
    cands, ctrls = [], []
    for name, dx, interp in (("cubic", dc, "cubic"), ("quintic", dq, "quintic")):
        for row in dx["optimal_table"]:
            if row["rho_inf_target"] in ("0", "1/2"):
                keys = CUBIC_INVARIANTS if interp == "cubic" else QUINTIC_INVARIANTS
                inv = {k: sp.sympify(row[k]) for k in keys}
                cs = closed_characteristic(interp, inv)
                cands.append(_probe(f"{name} optimal, rho_inf = {row['rho_inf_target']}", cs, True, sp.Rational(row["rho_inf_target"])))
                # the invariant on its stability boundary lowered by 1%: cubic beta (P(-1) dips below 0), quintic Y (P(1))
                low = "beta" if interp == "cubic" else "Y"
                inv[low] = inv[low] * R(99, 100)
                ctrls.append(_probe(f"{name} optimal, rho_inf = {row['rho_inf_target']}, {low} - 1%",
                                    closed_characteristic(interp, inv), False))
    claims.append({
        "id": "design_dissipative_high_order",
        "ok": bool(ok3),
        "statement": (
            "Algorithmic dissipation (det A < 1) with a controllable rho_inf < 1 exists at order 3 in the cubic family and "
            "at order 5 in the quintic family (order 4 and 6 force det A = 1), but only with different D and V rules and "
            "a D rule with a negative weight: with one rule for D and V the only unconditionally stable members of those "
            "orders are PI3's A and the Pade [3/3] A; with a D rule of nonnegative weights and nodes in [0, 1] the only "
            "one in the cubic family is PI3's A, and in the quintic family there is none. The stable members cost phase "
            "accuracy: rpe >= Omega**4/720 (cubic, order 3) and >= Omega**6/100800 (quintic, order 5), the values of PI3 "
            "and [3/3]. The best for a given rho_inf (least rpe): a one-parameter family in closed form (cubic: double root "
            "+rho_inf at Omega = oo, P(-1) a perfect square; quintic: double root -rho_inf, P(1) a perfect square); it beats "
            "the L-stable Pade [1/2] and [2/3] members at rho_inf = 0 in both rpe and low-frequency damping."
        ),
        "criterion": (
            "exact identities (engine's characteristic polynomial = the closed form in the three invariants; realizability, "
            "same-rule and positivity certificates) and, numeric, max rho <= 1 + 1e-25 on Omega in [1e-2, 1e4] and "
            "|rho(Omega = 1e8) - rho_inf| < 1e-3 for the optimal members at rho_inf = 0 and 1/2"
        ),
        "control": "the optimal members with the boundary invariant lowered by 1% (cubic beta, quintic Y) must "
                   "fail the numeric stability criterion",
        "detail": (
            f"cubic: ADR {dc['adr']}, rpe {dc['rpe']}; at rho_inf = 0 rpe {dc['optimal_table'][0]['rpe_coefficient']:.4g} Omega**4 "
            f"vs Pade [1/2] {dc['pade_1_2']['rpe_coefficient']:.4g}; quintic: ADR {dq['adr']}, rpe {dq['rpe']}; at rho_inf = 0 "
            f"rpe {dq['optimal_table'][0]['rpe_coefficient']:.4g} Omega**6 vs Pade [2/3] {dq['pade_2_3']['rpe_coefficient']:.4g}. "
            "Not proven: quintic members of order 3 and 4 with positive rules. A numeric search over random positive "
            "rule pairs (it sees open sets only, not e.g. PI3's single point) finds stable members at order 1 only: "
            + "; ".join(f"{name} order {k}: {v['stable']} of {v['samples']} stable ({v['stable_and_dissipative']} dissipative)"
                        for name, part in search.items() for k, v in part.items()) + "."
        ),
        "candidates": cands,
        "controls": ctrls,
    })
    probes = [_window_probe("cubic x Gauss-Lobatto(4)", "cubic", "gauss_lobatto(4)", 3),
              _window_probe("quintic x Gauss-Lobatto(4)", "quintic", "gauss_lobatto(4)", 5),
              _window_probe("quintic x Gauss-Legendre(3)", "quintic", "gauss_legendre(3)", 5)]
    claims.append({
        "id": "design_stability_windows",
        "ok": all(len(p["stable_points_w"]) > 1 for p in probes),
        "statement": (
            "The conditionally stable fourth- and sixth-order members are stable again above their limit. "
            + "; ".join(f"{p['label']}: stable on Omega**2 in {p['windows_text']}" for p in probes)
            + ". Where a window ends at a double eigenvalue +-1 of A != +-I (a Jordan block, linear growth) the end is open."
        ),
        "criterion": "rho(A) <= 1 + 1e-25 at the midpoint of every exact window, rho > 1 + 1e-12 inside every gap",
        "control": "the gaps are the control: the same spectral radius evaluated there must exceed 1",
        "detail": "; ".join(f"{p['label']}: {p['windows_text']}" for p in probes),
        "candidates": [],
        "controls": [],
        "windows": probes,
    })
    return claims


def analyse_all() -> dict:
    """Everything ``python -m postint.design.families`` writes (exact; about a minute)."""
    import sympy

    t0 = time.perf_counter()
    q1 = cubic_fourth_order()
    q2 = quintic_sixth_order()
    dc = cubic_dissipation()
    dq = quintic_dissipation()
    search = {"cubic": positive_search("cubic", orders=(1, 2, 3)), "quintic": positive_search("quintic", orders=(1, 2, 3, 4, 5))}
    claims = claims_data(q1, q2, dc, dq, search)
    return {
        "about": (
            "Parametric postintegration families (cubic and quintic Hermite x any D rule x any V rule), exact. "
            "A depends on the rules only through the D moments nu_k = sum w_i (1 - c_i) c_i**k and the V moments "
            "m_k = sum w_i c_i**k; order = homogeneous LTE order (Table 1); stability by Schur-Cohn on w = Omega**2 > 0."
        ),
        "sympy": sympy.__version__,
        "cubic": q1,
        "quintic": q2,
        "dissipation": {"cubic": dc, "quintic": dq},
        "positive_search": search,
        "claims": claims,
        "seconds": round(time.perf_counter() - t0, 1),
    }


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, (bool, int, float, str)) or obj is None:
        return obj
    if isinstance(obj, sp.Basic):
        return sp.sstr(obj)
    return str(obj)


def _drop_keys(obj, keys) -> None:
    if isinstance(obj, dict):
        for k in keys:
            obj.pop(k, None)
        for v in obj.values():
            _drop_keys(v, keys)
    elif isinstance(obj, list):
        for v in obj:
            _drop_keys(v, keys)


def main(argv=None) -> int:
    import argparse

    from postint.numeric import family_evidence

    ap = argparse.ArgumentParser(prog="python -m postint.design.families",
                                 description="Derive the parametric families exactly; write generated/design/families.json and .md")
    ap.add_argument("--out", default=str(OUT), help="output folder (default generated/design)")
    args = ap.parse_args(argv)
    data = _jsonable(analyse_all())
    seconds = data.pop("seconds")
    # timings differ between runs: printed, not written
    _drop_keys(data, ("seconds", "derive_seconds"))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "families.json").write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    (out / "families.md").write_text(family_evidence.markdown(data))
    bad = [c["id"] for c in data["claims"] if not c["ok"]]
    print(f"families: {len(data['claims'])} claims ({', '.join(bad) or 'all criteria met'}) in {seconds} s -> {out}")
    return 1 if bad else 0
