"""The observed order of convergence of the section-5 problem (section 4.1), against the derived LTE."""

from __future__ import annotations

import numpy as np

from postint.numeric.convergence import local_orders
from postint.report.claims import claim
from postint.report.scene import Result, Scene
from postint.report.scenes.section5.common import BOTH, SECTION5, simulate


def run_convergence(ctx):
    from postint.presentation import plots

    p = ctx.params
    e = p["eps_compare"]
    levels = p["steps_per_period_levels"]
    errs = {m: [] for m in BOTH}
    n, i = len(BOTH) * len(levels), 0
    for m in BOTH:
        for spp in levels:
            ctx.progress(i, n, f"{m} T/{spp}")
            r = simulate(ctx, m, e, steps_per_period=spp)
            errs[m].append(float(np.max(np.abs(r["eu"]))))
            i += 1
    ctx.progress(n, n, "done")
    orders = {m: [float(o) for o in local_orders(1.0 / np.asarray(levels, dtype=float), errs[m])] for m in BOTH}
    fig, ax = plots.figure(figsize=(6.0, 4.4))
    T = 2 * np.pi * e / p["nu"]
    dts = T / np.array(levels, dtype=float)
    for m in BOTH:
        ax.loglog(dts, errs[m], marker="o", **plots.method_style(m))
    for m, k in (("pi3", 4), ("trapezoidal", 2)):
        ref = errs[m][-1] * (dts / dts[-1]) ** k
        ax.loglog(dts, ref, color="0.5", linewidth=0.8, linestyle=":")
        ax.annotate(f"slope {k}", (dts[1], ref[1]), textcoords="offset points", xytext=(4, -12), fontsize=8,
                    color="0.3")
    ax.set_xlabel("Δt (s)")
    ax.set_ylabel("max |e_u| over [0, 20T] (m)")
    ax.set_title(f"Convergence: f = sin(νt), ε = {e}, Δt = T/{levels[0]} ... T/{levels[-1]}")
    ax.legend(loc="lower right")
    lte = {}
    for m in BOTH:
        try:
            rec = ctx.record(m)
            lte[m] = {q: rec["lte_homogeneous"][q]["power"] for q in ("u", "v")}
        except (FileNotFoundError, KeyError, TypeError):
            lte[m] = None
    claims = []
    for m, want in (("pi3", 4), ("trapezoidal", 2)):
        last = orders[m][-1]
        other = "trapezoidal" if m == "pi3" else "pi3"
        lte_txt = (f"derived LTE of the homogeneous solution O(Δt^{lte[m]['u']}) (u), O(Δt^{lte[m]['v']}) (v)"
                   if lte[m] else "derived LTE not in the record")
        lte_ok = lte[m] is not None and lte[m]["u"] == want + 1 and lte[m]["v"] == want + 1
        cid = "pi3_fourth_order" if m == "pi3" else "trapezoidal_second_order"
        claims.append(claim(
            cid, abs(last - want) <= 0.1 and lte_ok,
            f"Section 4.1: {'PI3 is fourth' if m == 'pi3' else 'Newmark with γ = 1/2 (trapezoidal) is second'} "
            f"order accurate. {lte_txt}; observed global order of max |e_u| at ε = {e} over [0, 20T] between "
            f"Δt = T/{levels[0]} and T/{levels[-1]}: " + ", ".join(f"{o:.3f}" for o in orders[m]) + ".",
            {"max_error": dict(zip(map(str, levels), errs[m])), "observed_order": orders[m], "lte_power": lte[m]},
            criterion=f"the observed order between the two finest steps within 0.1 of {want}, and the derived LTE "
                      f"power {want + 1} for u and v",
            control=f"the {other} kernel under the same criterion: observed order {orders[other][-1]:.3f}, derived "
                    f"LTE power {lte[other]['u'] if lte[other] else '-'}.",
            control_fails=abs(orders[other][-1] - want) > 0.1 or not (lte[other] and lte[other]["u"] == want + 1),
        ))
    data = {}
    if ctx.wants("observed_order"):
        data["observed_order"] = orders
    if ctx.wants("max_error"):
        data["max_error"] = {m: dict(zip(map(str, levels), errs[m])) for m in BOTH}
    stem = "convergence_section5"
    return Result(data=data, figures={stem: fig}, claims=claims, captions={
        stem: "Maximum displacement error of the section-5 problem (ε = 0.9, t_f = 20T) against Δt; "
              "dotted: slopes 4 and 2."})


SCENES = [
    Scene("convergence", "Observed order of convergence (section 4.1)", BOTH,
          {**SECTION5, "eps_compare": 0.9, "steps_per_period_levels": [20, 40, 80, 160]},
          ("observed_order", "max_error"), run_convergence, order=75,
          sources=("postint.numeric.convergence", "postint.report.scenes.section5.common")),
]
