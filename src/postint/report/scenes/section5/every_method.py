"""Section 5 for every registered method: its errors, and the trapezoidal rule's error over the
method's against the order of the displacement."""

from __future__ import annotations

import numpy as np

from postint.presentation.markdown import table
from postint.report.claims import claim
from postint.report.scene import Result, Scene
from postint.report.scenes.section5.common import CONTROL, SECTION5, _fmt, simulate, summary
from postint.report.scenes.section5.rows import NAMED, method_rows, registered_methods, row_label

#: the ratio a method of two orders more should gain at least, per two orders: Omega**-2 = 10.1 at
#: Omega = 2 pi/20, what two more powers of Omega give if the leading constants were equal
PER_TWO_ORDERS = 10.0
#: the lowest order of u the claim judges: the paper compares the second-order Newmark methods with a
#: higher-order one; below that a method's ratio is reported beside it, not judged
LOWEST_JUDGED = 2


def _term_text(term: dict) -> str:
    """A record's leading term ``{"coefficient", "power"}`` as text: ``c Ω^k`` (``0`` where it vanishes)."""
    return "0" if term.get("power") is None else f"{term['coefficient']} Ω^{term['power']}"


def displacement_order(record: dict, params: dict) -> int:
    """The order of the displacement, the error the ratio measures: the record's ``order`` at ``params``
    (its ``order_conditions``), or ``order_u`` (u's own recurrence) where that is higher, as for the
    leapfrog forms of central differences (v the backward difference: order 1; u order 2)."""
    from postint.numeric import method_facts

    return max(method_facts.order(record, params), int(record.get("order_u", 0)))


def stability(ctx, module: str, params: dict, Omega: float) -> tuple[float | None, bool]:
    """``(limit, stable at Omega)``: the record's stability limit where it gives one; else (a record
    that keeps the conditions symbolic or leaves them out) the kernel's spectral radius at ``Omega``."""
    from postint.numeric import method_facts

    limit = method_facts.stability_limit(ctx.record(module), params)
    if limit is not None:
        return limit, Omega <= limit
    A = np.asarray(ctx.kernel(module).amplification(Omega, 1.0, **params))
    # 1e-12: the entries are rounded to about an ulp, a spectral radius of exactly 1 comes out within that
    return None, bool(np.max(np.abs(np.linalg.eigvals(A))) <= 1 + 1e-12)


def _resonance_shift(kernel, Omega: float, params: dict) -> float | None:
    """``1 - eps`` of the spurious resonance (eqs. 30-31), None where the kernel has none."""
    try:
        return float(1.0 - np.asarray(kernel.resonance_eps(Omega, **params)))
    except (ValueError, NotImplementedError):
        return None


#: relative difference under which two methods' section-5 error curves are drawn as one (they would hide
#: each other at the figure's resolution)
SAME = 0.2


def run_section5_methods(ctx):
    from postint.presentation import plots

    p = ctx.params
    eps_list = p["eps"]
    e0 = p["eps_ratio"]
    Omega = 2 * np.pi / p["steps_per_period"]
    rows_all = method_rows(p["named"], ctx.scene.methods)
    rows, skipped = [], []
    for rid, m, par in rows_all:
        limit, ok = stability(ctx, m, par, Omega)
        (rows if ok else skipped).append((rid, m, par, limit))
    summ, n, i = {}, len(rows) * len(eps_list), 0
    for rid, m, par, _ in rows:
        for e in eps_list:
            ctx.progress(i, n, f"{rid} eps={e}")
            summ[(rid, e)] = summary(simulate(ctx, m, e, params=par))
            i += 1
    ctx.progress(n, n, "done")
    order = {rid: displacement_order(ctx.record(m), par) for rid, m, par, _ in rows}
    limits = {rid: lim for rid, _, _, lim in rows}
    shift = {rid: _resonance_shift(ctx.kernel(m), Omega, par) for rid, m, par, _ in rows}
    transfer = {rid: float(np.asarray(ctx.kernel(m).transfer_ratio(e0, Omega, **par))) for rid, m, par, _ in rows}
    labels = {rid: row_label(rid, m, par) for rid, m, par, _ in rows}
    ref = summ[("trapezoidal", e0)]["max_abs_error_u"]
    ratio = {rid: ref / summ[(rid, e0)]["max_abs_error_u"] for rid, *_ in rows}

    def lim_txt(x):
        return "-" if x is None else ("∞" if not np.isfinite(x) else f"{x:.4g}")

    head = ["method", "order of u", "Ω* (record)"]
    t_u = table(head + [f"ε = {e}" for e in eps_list] + [f"trap./method at ε = {e0}"],
                [[labels[r], order[r], lim_txt(limits[r])] + [_fmt(summ[(r, e)]["max_abs_error_u"]) for e in eps_list]
                 + [_fmt(ratio[r])] for r, *_ in rows])
    t_v = table(head + [f"ε = {e}" for e in eps_list],
                [[labels[r], order[r], lim_txt(limits[r])] + [_fmt(summ[(r, e)]["max_abs_error_v"]) for e in eps_list]
                 for r, *_ in rows])
    t_r = table(head + [f"ε = {e}" for e in eps_list],
                [[labels[r], order[r], lim_txt(limits[r])] + [_fmt(summ[(r, e)]["rate_u"]) for e in eps_list]
                 for r, *_ in rows])
    note = (f"f = sin(νt), ν = 1 rad/s, u0 = v0 = 0, Δt = T/{p['steps_per_period']} (Ω = {Omega:.4f}), "
            f"t_f = {p['periods']}T; every registered method at its kernel's defaults, then "
            + ", ".join(labels[r] for r, *_ in rows if r not in ctx.scene.methods)
            + ". Ω*: the record's stability limit ('-': the record gives none; the kernel's spectral radius at Ω "
            "decided). " + (f"Left out (unstable at Ω): {', '.join(r for r, *_ in skipped)}. " if skipped else "")
            + "\n\n")
    tables = {
        "Section 5 for every method: max |e_u| over [0, 20T] (m)": note + t_u,
        "Section 5 for every method: max |e_v| over [0, 20T] (m/s)": t_v,
        "Section 5 for every method: accumulation rate of the per-period max |e_u| (m/s)": t_r,
    }

    # the claim: does the error ratio grow with the order? criterion fixed before the runs
    by_order: dict[int, list[str]] = {}
    for r, *_ in rows:
        by_order.setdefault(order[r], []).append(r)
    orders = sorted(by_order)
    judged = [k for k in orders if k >= LOWEST_JUDGED]
    below_judged = [r for k in orders if k < LOWEST_JUDGED for r in by_order[k]]
    steps = []
    for a, b in zip(judged, judged[1:]):
        lo = max(by_order[a], key=lambda r: ratio[r])
        hi = min(by_order[b], key=lambda r: ratio[r])
        need = PER_TWO_ORDERS ** ((b - a) / 2)
        steps.append({"from": a, "to": b, "max_lower": lo, "min_higher": hi, "factor": ratio[hi] / ratio[lo],
                      "needed": need})
    ok = len(judged) >= 3 and all(s["factor"] >= s["needed"] for s in steps)
    low_over = {r: [q for q in by_order.get(LOWEST_JUDGED, []) if ratio[q] < ratio[r]] for r in below_judged}
    rmod = {rid: m for rid, m, _, _ in rows}
    same = [r for r in by_order.get(2, []) if r != "trapezoidal"]
    ctl = CONTROL if CONTROL in same else (same[0] if same else None)
    ctl_ratio = ratio[ctl] if ctl else None
    geo = {k: float(np.exp(np.mean(np.log([ratio[r] for r in v])))) for k, v in by_order.items()}
    tr_shift = shift.get("trapezoidal")
    # 1 - eps_res = c Omega**k + ...: the leading constant each method shows at this Omega
    const = {r: shift[r] / Omega ** order[r] for r, *_ in rows if shift[r] is not None}
    interplay = "; ".join(
        f"{r}: ratio {ratio[r]:.3g}, 1 - ε_res = {shift[r]:.3g} = {const[r]:.3g} Ω^{order[r]}"
        + (f", trapezoidal's |1 - ε_res| over it {abs(tr_shift / shift[r]):.3g}" if shift[r] and tr_shift else "")
        + f", |H_u|/|H_u*| - 1 at ε = {e0}: {transfer[r] - 1:.3g}"
        for r, *_ in rows if shift[r] is not None)
    # 0.99: the members equal to the trapezoidal rule at their defaults (hht, wbz at alpha = 0) differ by rounding
    below = [r for r, *_ in rows if ratio[r] < 0.99]
    follow = {r: ratio[r] / abs(tr_shift / shift[r]) - 1 for r, *_ in rows if shift[r] and tr_shift}
    worst = max(follow, key=lambda r: abs(follow[r])) if follow else None
    claims = [claim(
        "section5_ratio_grows_with_order", ok,
        f"Beyond the paper: section 5's error ratio max |e_u|(trapezoidal)/max |e_u|(method) at ε = {e0} against "
        "the order of the displacement, for every registered method stable at Δt = T/20 "
        f"(Ω = {Omega:.4f}). The ratio measures u, so the methods are grouped by u's order: the record's order, "
        "or its order_u (u's own recurrence) where higher; the two differ for the leapfrog forms of central "
        "differences, whose v is the backward difference (first order) and whose u is central differences' "
        f"(second order). The orders judged are {LOWEST_JUDGED} and higher, as the paper compares the "
        "second-order Newmark methods with a higher-order one; "
        + ("a lower order's rows are reported, not judged: " + "; ".join(
            f"{r} (order {order[r]}) {ratio[r]:.3g}"
            + (f", above the order-{LOWEST_JUDGED} " + ", ".join(f"{q} {ratio[q]:.3g}" for q in low_over[r])
               + f" (its record: period error {_term_text(ctx.record(rmod[r])['rpe'])}, numerical damping "
               f"{_term_text(ctx.record(rmod[r])['adr'])}; at Ω = {Omega:.4f} the leading constants, not the order, "
               "decide)" if low_over[r] else "")
            for r in below_judged) + ". " if below_judged else "none is below it. ")
        + "; ".join(f"order {k}: " + ", ".join(f"{r} {ratio[r]:.3g}" for r in by_order[k]) for k in orders)
        + ". Between consecutive orders, the smallest ratio of the higher order over the largest of the lower: "
        + "; ".join(f"{s['from']} -> {s['to']}: {s['min_higher']} {ratio[s['min_higher']]:.3g} / {s['max_lower']} "
                    f"{ratio[s['max_lower']]:.3g} = {s['factor']:.3g} (needed {s['needed']:.3g})" for s in steps)
        + ". Geometric mean per order: " + ", ".join(f"{k}: {geo[k]:.3g}" for k in orders)
        + f". The exact and the spurious resonance: at ε = {e0} the forced response is the exact one amplified "
        f"1/(1 - ε²) = {1 / (1 - e0**2):.3g} times, and a method moves the pole from ε = 1 to its spurious ε_res "
        "(eqs. 30-33), which changes the forced amplitude by about 2(1 - ε_res)/(1 - ε²); the ratio follows the "
        "ratio of the shifts |1 - ε_res|" + (f" within {abs(follow[worst]):.1%} ({worst})" if worst else "")
        + ", and the shift is c Ω^k, so the gain per two orders is "
        f"Ω⁻² = {Omega ** -2:.1f} times the ratio of the constants c: " + interplay
        + (". Ratio below 1 (a larger shift than the trapezoidal rule's, from the numerical dissipation): "
           + ", ".join(below) if below else "") + ".",
        {"ratio": ratio, "order": order, "steps": steps, "geometric_mean": {str(k): v for k, v in geo.items()},
         "resonance_shift": shift, "shift_constant": const, "ratio_over_shift_ratio": follow,
         "transfer_ratio": transfer, "control": {"method": ctl, "ratio": ctl_ratio}},
        criterion=f"with the methods grouped by the order k of u (the record's order, or order_u where higher), "
                  f"the orders k >= {LOWEST_JUDGED} judged (at least three present), for each "
                  f"pair of consecutive orders a < b the smallest ratio of order b over the largest of order a >= "
                  f"{PER_TWO_ORDERS:g}**((b - a)/2) (Ω⁻² ≈ 10 per two orders at Ω = 2π/20): the ratio grows "
                  "strictly with the order, every member of a higher order above every member of a lower one",
        control=(f"the same per-two-orders gain asked of a second member of the trapezoidal rule's order, "
                 f"{ctl} (order {order[ctl]}) over the trapezoidal rule: ratio {ctl_ratio:.3g}, needed "
                 f"{PER_TWO_ORDERS:g}." if ctl else "none: no second member of order 2 is registered"),
        control_fails=(ctl_ratio < PER_TWO_ORDERS) if ctl else None, check="section5_ratio_order",
    )]

    fig, (a1, a2) = plots.figure(1, 2, figsize=(11.0, 5.0))
    # rows whose curves coincide (within SAME at every eps) are drawn once, labelled with all of them:
    # one legend entry per visible curve
    groups: list[list[str]] = []
    curve = {r: np.array([summ[(r, e)]["max_abs_error_u"] for e in eps_list]) for r, *_ in rows}
    for r, *_ in rows:
        home = next((g for g in groups if np.all(np.abs(np.log(curve[r] / curve[g[0]])) <= np.log(1 + SAME))), None)
        if home is None:
            groups.append([r])
        else:
            home.append(r)
    colour = {}
    for j, g in enumerate(groups):
        kw = {"color": f"C{j % 10}", "linestyle": ("-", "--", ":")[j // 10 % 3]}
        label = ", ".join(g) if len(g) <= 3 else f"{g[0]}, {g[1]} and {len(g) - 2} more"
        a1.semilogy(eps_list, curve[g[0]], marker="o", markersize=3, linewidth=0.9, label=label, **kw)
        colour.update(dict.fromkeys(g, kw["color"]))
    for r, *_ in rows:
        a2.semilogy([order[r]], [ratio[r]], marker="o", linestyle="none", color=colour[r])
    for k in orders:  # one text per order: the members from the largest ratio down
        members = sorted(by_order[k], key=lambda r: -ratio[r])
        shown = members if len(members) <= 3 else [members[0], f"... {len(members) - 2} more ...", members[-1]]
        a2.annotate("\n".join(f"{r} {ratio[r]:.3g}" if r in ratio else r for r in shown), (k, ratio[members[0]]),
                    textcoords="offset points", xytext=(6, 4), fontsize=6, color="0.25", va="top")
    ks = np.array(orders, dtype=float)
    a2.semilogy(ks, Omega ** -(ks - 2), color="0.5", linestyle=":", linewidth=0.8, label="Ω^-(k-2)")
    a1.set_xlabel("ε = ν/ω (-)")
    a1.set_ylabel("max |e_u| over [0, 20T] (m)")
    a1.set_title("(a) max |e_u|, Δt = T/20")
    a1.legend(fontsize=7, loc="lower right")
    a2.set_xlabel("order of u, k (record's order, or order_u where higher)")
    a2.set_ylabel(f"max |e_u| trapezoidal / method at ε = {e0} (-)")
    a2.set_title(f"(b) error ratio against the order, ε = {e0}")
    a2.set_xticks(orders)
    a2.set_xlim(orders[0] - 0.5, orders[-1] + 2.5)
    a2.legend(fontsize=8, loc="upper left")
    fig.suptitle("Section 5 for every registered method: f = sin(νt), ν = 1 rad/s, Δt = T/20, t_f = 20T")
    stem = "section5_methods"
    data = {}
    if ctx.wants("max_error"):
        data["max_error"] = {r: {str(e): {"u": summ[(r, e)]["max_abs_error_u"], "v": summ[(r, e)]["max_abs_error_v"]}
                                 for e in eps_list} for r, *_ in rows}
    if ctx.wants("rate"):
        data["rate"] = {r: {str(e): summ[(r, e)]["rate_u"] for e in eps_list} for r, *_ in rows}
    if ctx.wants("ratio"):
        data["ratio"] = ratio
    if ctx.wants("rows"):
        data["rows"] = {"run": [{"id": r, "method": m, "params": par, "order": order[r], "label": labels[r],
                                 "limit": None if lim is None else (lim if np.isfinite(lim) else "inf")}
                                for r, m, par, lim in rows],
                        "skipped": [r for r, *_ in skipped]}
    return Result(data=data, tables=tables, figures={stem: fig}, claims=claims, captions={
        stem: f"(a) Max |e_u| of every registered method and named parameter choice against ε, one curve for "
              f"the methods whose errors agree within {SAME:.0%} at every ε: "
              + "; ".join(", ".join(g) for g in groups if len(g) > 1)
              + f"; (b) the trapezoidal rule's max |e_u| over each method's at ε = {e0} against the order of its "
              "displacement (the colour of its curve in (a)), dotted the Ω^-(k-2) a pure power of the step would give."})


SCENES = [
    Scene("section5_methods", "Section 5 for every registered method: errors and the ratio against the order",
          registered_methods(), {**SECTION5, "eps": [0.5, 0.9, 0.99, 1.0], "eps_ratio": 0.9, "named": NAMED},
          ("max_error", "rate", "ratio", "rows"), run_section5_methods, order=72,
          sources=("postint.report.scenes.section5.common", "postint.report.scenes.section5.rows")),
]
