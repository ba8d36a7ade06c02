"""Section 5's table of maximum errors and the claims of its numerical tests: two orders of magnitude,
the accumulation of the error near the resonance, and the velocity error against the displacement's."""

from __future__ import annotations

import numpy as np

from postint.presentation.markdown import table
from postint.report.claims import claim
from postint.report.scene import Result, Scene
from postint.report.scenes.section5.common import BOTH, CONTROL, SECTION5, TWO_ORDERS, _fmt, _runs, simulate, summary


def run_section5(ctx):
    eps_list = ctx.params["eps"]
    runs = _runs(ctx, BOTH, eps_list)
    summ = {(m, e): summary(runs[(m, e)]) for m in BOTH for e in eps_list}
    rows = []
    ratios = {}
    for e in eps_list:
        tr, pi = summ[("trapezoidal", e)], summ[("pi3", e)]
        ru = tr["max_abs_error_u"] / pi["max_abs_error_u"]
        rv = tr["max_abs_error_v"] / pi["max_abs_error_v"]
        ratios[str(e)] = {"u": ru, "v": rv}
        rows.append([
            f"{e}" + (" (not in the paper)" if e == 1.0 else ""), f"{tr['omega']:.6g}", f"{tr['dt']:.4g}",
            _fmt(tr["max_abs_exact_u"]), _fmt(tr["max_abs_error_u"]), _fmt(pi["max_abs_error_u"]), f"{ru:.0f}",
            _fmt(tr["max_abs_error_v"]), _fmt(pi["max_abs_error_v"]), f"{rv:.0f}",
        ])
    md = table(
        ["ε", "ω (rad/s)", "Δt (s)", "max abs u exact (m)", "max abs e_u trap. (m)", "max abs e_u PI3 (m)",
         "ratio u", "max abs e_v trap. (m/s)", "max abs e_v PI3 (m/s)", "ratio v"],
        rows,
    )
    paper_eps = list(ctx.params["two_orders_eps"])
    la = {e: summary(simulate(ctx, CONTROL, e)) for e in paper_eps}
    la_ratio = {str(e): {"u": summ[("trapezoidal", e)]["max_abs_error_u"] / la[e]["max_abs_error_u"],
                         "v": summ[("trapezoidal", e)]["max_abs_error_v"] / la[e]["max_abs_error_v"]} for e in paper_eps}

    def two_orders(r):
        return all(r[str(e)]["u"] >= TWO_ORDERS and r[str(e)]["v"] >= TWO_ORDERS for e in paper_eps)

    la_txt = "; ".join(f"ε = {e}: u {la_ratio[str(e)]['u']:.2f}, v {la_ratio[str(e)]['v']:.2f}" for e in paper_eps)
    claims = [
        claim(
            "errors_two_orders_lower", two_orders(ratios),
            "Section 5 (and the introduction): at ε = 0.9 and 0.99 PI3's errors are at least two orders of magnitude "
            "below the trapezoidal rule's. Max-error ratios trapezoidal/PI3: "
            + "; ".join(f"ε = {e}: u {ratios[str(e)]['u']:.0f}, v {ratios[str(e)]['v']:.0f}" for e in eps_list) + ".",
            {"ratios": ratios, "control": la_ratio},
            criterion=f"max |e| of the trapezoidal rule over PI3's >= {TWO_ORDERS:g} for u and v at ε = "
                      + ", ".join(map(str, paper_eps)),
            control=f"the linear acceleration method in place of PI3: {la_txt}.",
            control_fails=not two_orders(la_ratio), check="section5_error_ratio",
        )
    ]
    e_in = [e for e in eps_list if e < 1.0]
    rates = {m: [summ[(m, e)]["rate_u"] for e in e_in] for m in BOTH}
    peak = {m: [summ[(m, e)]["max_abs_exact_u"] for e in e_in] for m in BOTH}
    tr_rates = rates["trapezoidal"]

    def increasing(x):
        return all(a < b for a, b in zip(x, x[1:]))

    # control: the same rates for the load scaled by (1 - eps**2), which holds the response's size fixed
    scaled = [r * (1 - e**2) for r, e in zip(tr_rates, e_in)]
    claims.append(claim(
        "error_accumulation_faster_near_resonance", increasing(tr_rates),
        "Section 5 (Figure 3): the trapezoidal rule's error accumulation is slow at ε = 0.5 and faster as the "
        "resonance is approached. Slope of the per-period max |e_u| against t: "
        + ", ".join(f"{_fmt(r)} m/s (ε = {e})" for r, e in zip(tr_rates, e_in))
        + ". PI3 meets the same criterion (" + ", ".join(f"{_fmt(r)}" for r in rates["pi3"]) + " m/s), and relative "
        "to max |u| the rates are flat for both (trapezoidal " + ", ".join(
            f"{r / u:.2g}" for r, u in zip(tr_rates, peak["trapezoidal"])) + " 1/s; PI3 " + ", ".join(
            f"{r / u:.2g}" for r, u in zip(rates["pi3"], peak["pi3"])) + " 1/s): the speed-up is the forced "
        "response's growth (as 1/(1 - ε²), and linearly in t near ε = 1), not a property of the trapezoidal rule. "
        "Not diagnostic of the method, then: the statement holds for any method whose error follows the response; "
        "what tells the methods apart is the rate relative to max |u|, trapezoidal over PI3 "
        + ", ".join(f"{(r / u) / (q / w):.0f}" for r, u, q, w in zip(tr_rates, peak["trapezoidal"], rates["pi3"], peak["pi3"]))
        + " (claim pi3_error_accumulation_slow).",
        {"rate_u": dict(zip(map(str, e_in), tr_rates)), "rate_u_pi3": dict(zip(map(str, e_in), rates["pi3"])),
         "rate_over_max_u": dict(zip(map(str, e_in), [r / u for r, u in zip(tr_rates, peak["trapezoidal"])]))},
        criterion="the slope of the per-period max |e_u| (the absolute accumulation Figure 3 plots) increases "
                  "strictly with ε = " + ", ".join(map(str, e_in)),
        control="the same slopes with the load scaled by (1 - ε²), which holds the size of the response fixed: "
                + ", ".join(f"{_fmt(r)} m/s" for r in scaled) + ".",
        control_fails=not increasing(scaled), check="trapezoidal_accumulation_rate",
        diagnostic=not increasing(rates["pi3"]),
    ))
    slow = {str(e): rates["trapezoidal"][k] / rates["pi3"][k] for k, e in enumerate(e_in)}
    la_rate = {str(e): summ[("trapezoidal", e)]["rate_u"] / la[e]["rate_u"] for e in paper_eps}
    claims.append(claim(
        "pi3_error_accumulation_slow", all(slow[str(e)] >= TWO_ORDERS for e in paper_eps),
        "Section 5 (Figure 4): even at ε = 0.9 and 0.99 PI3's error accumulation is quite slow. Slope of the "
        "per-period max |e_u| against t, PI3: " + ", ".join(f"{_fmt(r)} m/s (ε = {e})" for r, e in zip(rates["pi3"], e_in))
        + "; the trapezoidal rule's slope over PI3's: " + ", ".join(f"{slow[str(e)]:.0f} (ε = {e})" for e in e_in) + ".",
        {"rate_u_pi3": dict(zip(map(str, e_in), rates["pi3"])), "trapezoidal_over_pi3": slow},
        reading="'quite slow' as the paper's own gloss after the colon: at least two orders of magnitude below the "
                "trapezoidal rule's accumulation (slope of the per-period max |e_u|)",
        criterion=f"trapezoidal slope / PI3 slope >= {TWO_ORDERS:g} at ε = " + ", ".join(map(str, paper_eps)),
        control="the linear acceleration method in place of PI3: " + ", ".join(
            f"{r:.2f} (ε = {e})" for e, r in la_rate.items()) + ".",
        control_fails=not all(r >= TWO_ORDERS for r in la_rate.values()), check="section5_error_ratio",
    ))
    # "the velocity error time evolutions are very similar to the displacement error" (trapezoidal)
    FACTOR = 2.0
    sim, ctl_pi3, ctl_flat = {}, {}, {}
    for e in eps_list:
        r = runs[("trapezoidal", e)]
        ref = r["omega"] * r["env_u"]  # v ~ omega u for an error oscillating at ~omega
        scaled_v = r["env_v"] / ref
        sim[str(e)] = {"min": float(scaled_v.min()), "max": float(scaled_v.max())}
        q = runs[("pi3", e)]
        q = q["env_v"] / (q["omega"] * q["env_u"])  # PI3 on its own envelopes: not a control (see below)
        ctl_pi3[str(e)] = {"min": float(q.min()), "max": float(q.max())}
        q = np.full_like(ref, ref.mean()) / ref  # an envelope of the right size that does not grow
        ctl_flat[str(e)] = {"min": float(q.min()), "max": float(q.max())}

    def similar(d):
        return all(1 / FACTOR <= x["min"] and x["max"] <= FACTOR for x in d.values())

    claims.append(claim(
        "velocity_errors_similar", similar(sim),
        "Section 5: for the trapezoidal rule the velocity error evolves like the displacement error. Per-period max "
        "|e_v| over ω times the per-period max |e_u|, over the 20 periods: "
        + ", ".join(f"{s['min']:.2f}-{s['max']:.2f} (ε = {e})" for e, s in sim.items()) + ". PI3 on its own "
        "envelopes gives " + ", ".join(f"{s['min']:.2f}-{s['max']:.2f}" for s in ctl_pi3.values()) + ", inside the "
        "same band: the similarity belongs to any error oscillating near ω, not to the trapezoidal rule, so a second "
        "method cannot be the control; the control is an envelope that does not evolve like e_u.",
        {"similarity": sim, "pi3_own": ctl_pi3, "control_flat": ctl_flat},
        reading=f"'very similar time evolutions' as the per-period envelope of e_v equal to ω times that of e_u "
                f"within a factor {FACTOR:g}, period by period (ω: the units of v against u for an error oscillating "
                "near ω)",
        criterion=f"1/{FACTOR:g} <= max|e_v| / (ω max|e_u|) <= {FACTOR:g} in each of the 20 periods, at every ε",
        control="a velocity envelope of the right size that does not evolve (constant, the mean of ω max|e_u|): "
                + ", ".join(f"{s['min']:.2f}-{s['max']:.2f}" for s in ctl_flat.values()) + ".",
        control_fails=not similar(ctl_flat), diagnostic=not similar(ctl_pi3),
    ))
    data = {}
    if ctx.wants("max_error"):
        data["max_error"] = {m: {str(e): {"u": summ[(m, e)]["max_abs_error_u"], "v": summ[(m, e)]["max_abs_error_v"]}
                                 for e in eps_list} for m in BOTH}
    if ctx.wants("ratio"):
        data["ratio"] = ratios
    if ctx.wants("rate"):
        data["rate"] = {m: {str(e): summ[(m, e)]["rate_u"] for e in eps_list} for m in BOTH}
    return Result(data=data, tables={"Section 5: maximum errors over t in [0, 20T] (Δt = T/20, ν = 1 rad/s)": md},
                  claims=claims)


SCENES = [
    Scene("section5", "Section 5: maximum errors and the claims of the numerical tests", BOTH + (CONTROL,),
          {**SECTION5, "eps": [0.5, 0.9, 0.99, 1.0], "two_orders_eps": [0.9, 0.99]},
          ("max_error", "ratio", "rate"), run_section5, order=70,
          sources=("postint.report.scenes.section5.common",)),
]
