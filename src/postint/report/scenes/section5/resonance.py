"""Exact resonance eps = 1, which the paper omits: the exact response (the limit of eq. 34) and both
methods' errors."""

from __future__ import annotations

import numpy as np

from postint.report.claims import claim
from postint.report.scene import Result, Scene
from postint.report.scenes.section5.common import BOTH, CONTROL, SECTION5, TWO_ORDERS, _fmt, _runs, simulate, summary


def run_eps1(ctx):
    from postint.presentation import plots

    runs = _runs(ctx, BOTH, [1.0])
    r0 = runs[(BOTH[0], 1.0)]
    fig, axes = plots.figure(3, 1, figsize=(7.0, 8.0), sharex=True)
    t = r0["t"]
    axes[0].plot(t, r0["ue"], color="0.55", linewidth=3.0, label="exact, limit of eq. (34)")
    axes[0].plot(t, t / 2, color="0.5", linewidth=0.8, linestyle=":", label="envelope ±t/2")
    axes[0].plot(t, -t / 2, color="0.5", linewidth=0.8, linestyle=":")
    for m in BOTH:
        r = runs[(m, 1.0)]
        st = plots.method_style(m)
        axes[0].plot(t, r["ue"] - r["eu"], linewidth=1.0, **st)
        axes[1].semilogy(t[1:], np.abs(r["eu"][1:]), linewidth=0.8, **st)
        axes[2].semilogy(t[1:], np.abs(r["ev"][1:]), linewidth=0.8, **st)
    axes[0].set_ylabel("u (m)")
    axes[0].set_title("(a) displacement, ν = ω = 1 rad/s; exact u = (sin t - t cos t)/2 m")
    axes[1].set_ylabel("|e_u| (m)")
    axes[1].set_title("(b) displacement error")
    axes[2].set_ylabel("|e_v| (m/s)")
    axes[2].set_title("(c) velocity error")
    axes[2].set_xlabel("t (s)")
    for ax in axes:
        ax.legend(loc="upper left", fontsize=8)
        ax.set_xlim(0, t[-1])
    fig.suptitle("Exact resonance ε = 1 (not in the paper): Δt = T/20, t_f = 20T")
    summ = {m: summary(runs[(m, 1.0)]) for m in BOTH}
    ratio_u = summ["trapezoidal"]["max_abs_error_u"] / summ["pi3"]["max_abs_error_u"]
    ratio_v = summ["trapezoidal"]["max_abs_error_v"] / summ["pi3"]["max_abs_error_v"]
    finite = bool(np.all(np.isfinite(r0["ue"])) and np.all(np.isfinite(r0["ve"])))
    data = {}
    if ctx.wants("max_error"):
        data["max_error"] = {m: {"u": summ[m]["max_abs_error_u"], "v": summ[m]["max_abs_error_v"]} for m in BOTH}
    if ctx.wants("exact_peak"):
        data["exact_peak"] = summ[BOTH[0]]["max_abs_exact_u"]
    la = summary(simulate(ctx, CONTROL, 1.0))
    la_u = summ["trapezoidal"]["max_abs_error_u"] / la["max_abs_error_u"]
    la_v = summ["trapezoidal"]["max_abs_error_v"] / la["max_abs_error_v"]
    c = claim(
        "eps1_exact_resonance", finite and ratio_u >= TWO_ORDERS and ratio_v >= TWO_ORDERS,
        "Not in the paper (extension of section 5 to ε = 1): the exact solution is the limit of eq. (34), "
        "u = (sin ωt - ωt cos ωt)/(2ω²), growing linearly (max |u| = "
        f"{_fmt(summ[BOTH[0]]['max_abs_exact_u'])} m over 20T). Max |e_u|: trapezoidal "
        f"{_fmt(summ['trapezoidal']['max_abs_error_u'])} m, PI3 {_fmt(summ['pi3']['max_abs_error_u'])} m "
        f"(ratio {ratio_u:.0f}); max |e_v|: trapezoidal {_fmt(summ['trapezoidal']['max_abs_error_v'])} m/s, "
        f"PI3 {_fmt(summ['pi3']['max_abs_error_v'])} m/s (ratio {ratio_v:.0f}): PI3's advantage holds at resonance.",
        {"ratio_u": ratio_u, "ratio_v": ratio_v, "max_abs_exact_u": summ[BOTH[0]]["max_abs_exact_u"]},
        criterion=f"the exact solution finite and the trapezoidal rule's max |e_u| and max |e_v| over PI3's both "
                  f">= {TWO_ORDERS:g}",
        control=f"the linear acceleration method in place of PI3: ratios u {la_u:.2f}, v {la_v:.2f}.",
        control_fails=min(la_u, la_v) < TWO_ORDERS, check="section5_error_ratio",
    )
    stem = "eps1_exact_resonance"
    return Result(data=data, figures={stem: fig}, claims=[c], captions={
        stem: "Exact resonance ε = 1, which the paper omits: the exact response (limit of eq. 34, computed as such) "
              "and both methods' errors."})


SCENES = [
    Scene("eps1", "Exact resonance ε = 1 (beyond the paper)", BOTH + (CONTROL,),
          {**SECTION5}, ("max_error", "exact_peak"), run_eps1, order=65,
          sources=("postint.report.scenes.section5.common",)),
]
