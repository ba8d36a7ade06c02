"""Figures 3-6: the displacement errors of the trapezoidal rule and PI3 at eps = 0.5, 0.9, 0.99
(each against the size its period error predicts, with a control), and both methods' displacement
and velocity errors at eps = 0.9."""

from __future__ import annotations

import numpy as np

from postint.report.claims import claim
from postint.report.scene import Result, Scene
from postint.report.scenes.section5.common import (
    BOTH,
    CONTROL,
    PANEL,
    SECTION5,
    TWO_ORDERS,
    _fmt,
    _runs,
    simulate,
    summary,
)

# ------------------------------------------------------------------ figures 3, 4


def _history_figure(ctx, method, runs, eps_list, fignum, quantity="u"):
    from postint.presentation import plots

    fig, axes = plots.figure(len(eps_list), 1, figsize=(7.0, 2.5 * len(eps_list) + 0.6))
    axes = np.atleast_1d(axes)
    st = plots.method_style(method)
    ends = [float(runs[(method, e)]["t"][-1]) for e in eps_list]
    for k, (ax, e) in enumerate(zip(axes, eps_list)):
        r = runs[(method, e)]
        ax.plot(r["t"], r["e" + quantity], color=st["color"], linestyle="-", linewidth=1.0, label=st["label"])
        ax.set_title(f"({PANEL[k]}) ε = {e} (ω = {r['omega']:.4g} rad/s, Δt = T/{ctx.params['steps_per_period']} "
                     f"= {r['dt']:.4g} s)")
        ax.set_ylabel("e_u (m)" if quantity == "u" else "e_v (m/s)")
        ax.set_xlim(0, ends[k])
        # each panel spans its own 20 T: a time axis label wherever the range differs from the next panel's
        if k == len(eps_list) - 1 or ends[k] != ends[k + 1]:
            ax.set_xlabel("t (s)")
    # one method in every panel: one legend, in the first panel
    axes[0].legend(loc="upper left")
    what = "displacement" if quantity == "u" else "velocity"
    fig.suptitle(f"Figure {fignum}: {what} error (exact - numerical), {st['label']}\n"
                 f"f = sin(νt), ν = 1 rad/s, u0 = v0 = 0, t_f = 20T")
    return fig


def run_fig3(ctx):
    return _single_method_figure(ctx, "trapezoidal", 3)


def run_fig4(ctx):
    return _single_method_figure(ctx, "pi3", 4)


def _single_method_figure(ctx, method, fignum):
    eps_list = ctx.params["eps"]
    other = "pi3" if method == "trapezoidal" else "trapezoidal"
    runs = _runs(ctx, (method, other), eps_list)
    fig = _history_figure(ctx, method, runs, eps_list, fignum)
    summ = {str(e): summary(runs[(method, e)]) for e in eps_list}
    data = {}
    if ctx.wants("max_error"):
        data["max_error"] = {str(e): summ[str(e)]["max_abs_error_u"] for e in eps_list}
    if ctx.wants("envelope"):
        data["envelope"] = {str(e): runs[(method, e)]["env_u"] for e in eps_list}
    if ctx.wants("rate"):
        data["rate"] = {str(e): summ[str(e)]["rate_u"] for e in eps_list}
    rates = [summ[str(e)]["rate_u"] for e in eps_list]
    growth = [summ[str(e)]["growth_u"] for e in eps_list]
    rel = [summ[str(e)]["max_abs_error_u"] / summ[str(e)]["max_abs_exact_u"] for e in eps_list]
    rel_other = [float(np.max(np.abs(runs[(other, e)]["eu"]))) / summ[str(e)]["max_abs_exact_u"] for e in eps_list]
    per_eps = "; ".join(
        f"ε = {e}: max |e_u| = {_fmt(summ[str(e)]['max_abs_error_u'])} m ({rel[k]:.2%} of max |u|), "
        f"envelope last/first period = {growth[k]:.0f}, accumulation rate {_fmt(rates[k])} m/s"
        for k, e in enumerate(eps_list)
    )
    stem = f"fig{fignum}_{method}_displacement_error"
    # The size the error must have, fixed before the run: eq. (34)'s free vibration, a fraction
    # eps/(1 + eps) of max |u| (the forced part is 1/(1 + eps)), drifts in phase by 2 pi c Omega**p per
    # period, c Omega**p the method's relative period error, which eqs. (32)-(33) print as the resonance
    # shift (PI3 1/720 Omega**4, trapezoidal 1/12 Omega**2); after N periods the error is
    # 2 sin(pi N c Omega**p) eps/(1 + eps) of max |u|.
    shift = {"trapezoidal": (1 / 12, 2, "eq. (33)"), "pi3": (1 / 720, 4, "eq. (32)")}
    c0, pw, eq = shift[method]
    Om = 2 * np.pi / ctx.params["steps_per_period"]
    N = ctx.params["periods"]

    def predicted(e):
        return 2 * np.sin(np.pi * N * c0 * Om**pw) * e / (1 + e)

    # The control's own relative period error (signed: + a longer period). Linear acceleration: its record's
    # Omega**2/24. Fox-Goodwin: Newmark with gamma = 1/2 has cos(Omega_h) = 1 - Omega**2/(2 (1 + beta Omega**2))
    # (Hughes, The Finite Element Method, 1987, ch. 9); at beta = 1/12 the Omega**2 term cancels and
    # Omega_h = Omega (1 + Omega**4/480 + ...), a period short by Omega**4/480.
    rival = {"trapezoidal": (1 / 24, "Ω²/24"), "pi3": (-1 / 480, "-Ω⁴/480")}
    c_ctl, c_ctl_txt = rival[method]
    # A band no wider than the geometric mean of the two sizes: a measured size inside it lies nearer (by
    # ratio) to the method's own prediction than to the control's, so the two cannot both pass.
    BAND = float(np.sqrt(max(abs(c_ctl) / c0, c0 / abs(c_ctl))))
    LARGE = 0.1  # Figure 3's "unsatisfactory": at least this fraction of max |u|
    pred = [predicted(e) for e in eps_list]

    def sized(rs):
        return [r / q for r, q in zip(rs, pred)]

    def in_band(q):
        return all(1 / BAND <= x <= BAND for x in q)

    def fails_at_every_eps(q, rs=None):
        # the control must fail at each eps, near the resonance included, not only somewhere
        return not any(1 / BAND <= x <= BAND and (rs is None or r >= LARGE)
                       for x, r in zip(q, rs or [None] * len(q)))

    # controls: a method of the same order with another period error, and the other method
    if method == "trapezoidal":
        ctl_name, ctl_params, ctl_label = CONTROL, None, "the linear acceleration method (second order, rpe Ω²/24)"
    else:
        ctl_name, ctl_params = "newmark", {"beta": 1 / 12, "gamma": 0.5}
        ctl_label = "the Fox-Goodwin method (Newmark β = 1/12, γ = 1/2: second order, yet its period error is O(Ω⁴))"
    ctl_rel = []
    for e in eps_list:
        r = simulate(ctx, ctl_name, e, params=ctl_params)
        ctl_rel.append(float(np.max(np.abs(r["eu"]))) / float(np.max(np.abs(r["ue"]))))
    q_self, q_ctl, q_other = sized(rel), sized(ctl_rel), sized(rel_other)
    size_txt = ", ".join(f"{x:.3f} (ε = {e})" for x, e in zip(q_self, eps_list))
    pred_txt = ", ".join(f"{x:.3%}" for x in pred)
    ctl_txt = (f"{ctl_label}: max |e_u| " + ", ".join(f"{x:.2%}" for x in ctl_rel) + " of max |u|, measured over "
               "predicted " + ", ".join(f"{x:.3f}" for x in q_ctl) + f"; {other} on the same runs: "
               + ", ".join(f"{x:.3g}" for x in q_other) + " (each must fail the criterion at every ε).")
    measured = {"relative_max_error": dict(zip(map(str, eps_list), rel)), "rate": dict(zip(map(str, eps_list), rates)),
                "predicted_relative_error": dict(zip(map(str, eps_list), pred)),
                "measured_over_predicted": dict(zip(map(str, eps_list), q_self)),
                "control_measured_over_predicted": dict(zip(map(str, eps_list), q_ctl)),
                "other_measured_over_predicted": dict(zip(map(str, eps_list), q_other))}
    law = (f"the size fixed before the run: 2 sin(π N c Ω^{pw}) ε/(1 + ε) of max |u|, c Ω^{pw} = Ω^{pw}/{round(1 / c0)} "
           f"the relative period error that {eq} prints as the resonance shift, N = {N} periods, Ω = 2π/"
           f"{ctx.params['steps_per_period']} (the free vibration of eq. (34), a fraction ε/(1 + ε) of max |u|, "
           "drifting in phase)")
    band_txt = (f"within a factor {BAND:.4g} = √{max(abs(c_ctl) / c0, c0 / abs(c_ctl)):.3g}, the square root of the "
                f"ratio of its coefficient to the control's ({c_ctl_txt}): a size in the band is nearer to its own "
                "prediction than to the control's")
    if method == "trapezoidal":
        measured["growth"] = dict(zip(map(str, eps_list), growth))
        ok = all(r >= LARGE for r in rel) and in_band(q_self)
        c = claim(
            "fig3", ok,
            f"Trapezoidal rule, displacement error histories (Figure 3). {per_eps}. Predicted ({pred_txt} of max |u|); "
            f"measured over predicted {size_txt}. The error is as large relative to the response at ε = 0.5 as near "
            "the resonance, and as large as the rule's period error makes it: at Δt = T/20 the phase drift of the free "
            "vibration over the 20 periods is the error Figure 3 shows.",
            measured,
            reading=f"'the unsatisfactory behaviour of the Newmark methods' as a displacement error of at least "
                    f"{LARGE:.0%} of the response's max |u| at every ε of the figure, of the size the trapezoidal "
                    "rule's period error predicts",
            criterion=f"max |e_u| >= {LARGE:.0%} of max |u| over [0, 20T] at ε = " + ", ".join(map(str, eps_list))
                      + f", and measured over {law} {band_txt}",
            control=ctl_txt, control_fails=fails_at_every_eps(q_ctl, ctl_rel) and fails_at_every_eps(q_other, rel_other),
            check="trapezoidal_relative_error")
        caption = ("Trapezoidal rule: displacement error at ε = " + ", ".join(map(str, eps_list))
                   + " (Δt = T/20, t_f = 20T). The paper's Figure 3.")
    else:
        ok = in_band(q_self)
        c = claim(
            "fig4", ok,
            f"PI3, displacement error histories (Figure 4). {per_eps}. Predicted ({pred_txt} of max |u|); measured "
            f"over predicted {size_txt}: the errors are small because PI3's period error is Ω⁴/720, and no smaller "
            "than that makes them.",
            measured,
            reading="'the errors are small' (ε = 0.5) and stay so at 0.9 and 0.99 as the size PI3's own period error "
                    "predicts, two orders below the trapezoidal rule's",
            criterion="max |e_u| / max |u| over [0, 20T] at ε = " + ", ".join(map(str, eps_list))
                      + f", over {law}, {band_txt}",
            control=ctl_txt, control_fails=fails_at_every_eps(q_ctl) and fails_at_every_eps(q_other),
            check="pi3_relative_error")
        caption = ("PI3: displacement error at ε = " + ", ".join(map(str, eps_list))
                   + " (Δt = T/20, t_f = 20T); note the scale, about 600 times below Figure 3. The paper's Figure 4.")
    return Result(data=data, figures={stem: fig}, claims=[c], captions={stem: caption})


# ------------------------------------------------------------------ figures 5, 6


def _comparison(ctx, quantity, fignum):
    from postint.presentation import plots

    e = ctx.params["eps_compare"]
    runs = _runs(ctx, BOTH, [e])
    key = "e" + quantity
    unit = "m" if quantity == "u" else "m/s"
    fig, (a1, a2) = plots.figure(2, 1, figsize=(7.0, 6.0), sharex=True)
    for m in BOTH:
        r = runs[(m, e)]
        st = plots.method_style(m)
        a1.plot(r["t"], r[key], linewidth=1.0, **st)
        a2.semilogy(r["t"][1:], np.abs(r[key][1:]), linewidth=0.8, **st)
    what = "displacement" if quantity == "u" else "velocity"
    a1.set_ylabel(f"e_{quantity} ({unit})")
    a1.set_title(f"(a) {what} error, ε = {e}, as in the paper")
    a2.set_ylabel(f"|e_{quantity}| ({unit})")
    a2.set_title("(b) the same, magnitude on a log scale")
    a2.set_xlabel("t (s)")
    for ax in (a1, a2):
        ax.legend(loc="upper left")
        ax.set_xlim(0, runs[(BOTH[0], e)]["t"][-1])
    fig.suptitle(f"Figure {fignum}: {what} errors (exact - numerical) of the trapezoidal rule and PI3\n"
                 f"ε = {e}, f = sin(νt), ν = 1 rad/s, Δt = T/{ctx.params['steps_per_period']}, t_f = 20T")
    mx = {m: float(np.max(np.abs(runs[(m, e)][key]))) for m in BOTH}
    ratio = mx["trapezoidal"] / mx["pi3"]
    env = {m: runs[(m, e)]["env_" + quantity] for m in BOTH}
    env_ratio = env["trapezoidal"] / env["pi3"]
    ctl = simulate(ctx, CONTROL, e)
    ctl_ratio = env["trapezoidal"] / ctl["env_" + quantity]
    data = {}
    if ctx.wants("max_error"):
        data["max_error"] = mx
    if ctx.wants("envelope"):
        data["envelope"] = env
    stem = f"fig{fignum}_{what}_errors_eps{str(e).replace('.', '')}"
    c = claim(
        f"fig{fignum}", bool(env_ratio.min() >= TWO_ORDERS),
        f"{what.capitalize()} errors at ε = {e} (Figure {fignum}): max |e_{quantity}| trapezoidal "
        f"{_fmt(mx['trapezoidal'])} {unit}, PI3 {_fmt(mx['pi3'])} {unit}, ratio {ratio:.0f}; per-period envelope ratio "
        f"between {env_ratio.min():.0f} and {env_ratio.max():.0f} over the 20 periods.",
        {"max_error": mx, "ratio": ratio, "envelope_ratio_min": float(env_ratio.min()),
         "envelope_ratio_max": float(env_ratio.max())},
        criterion=f"the trapezoidal rule's per-period max |e_{quantity}| over PI3's >= {TWO_ORDERS:g} in every one "
                  "of the 20 periods (the 'higher accuracy' the figure shows, at section 5's two orders)",
        control=f"the linear acceleration method in place of PI3: ratio between {ctl_ratio.min():.2f} and "
                f"{ctl_ratio.max():.2f}.",
        control_fails=bool(ctl_ratio.min() < TWO_ORDERS), check="section5_error_ratio")
    caption = (f"{what.capitalize()} errors of both methods at ε = {e}: solid PI3, dashed trapezoidal rule "
               f"(the paper's Figure {fignum}); (b) shows the PI3 error that (a) cannot resolve.")
    return Result(data=data, figures={stem: fig}, claims=[c], captions={stem: caption})


def run_fig5(ctx):
    return _comparison(ctx, "u", 5)


def run_fig6(ctx):
    return _comparison(ctx, "v", 6)



SCENES = [
    Scene("fig3", "Figure 3: displacement error, trapezoidal rule", BOTH + (CONTROL,),
          {**SECTION5, "eps": [0.5, 0.9, 0.99]}, ("max_error", "envelope", "rate"), run_fig3, order=30,
          sources=("postint.report.scenes.section5.common",)),
    Scene("fig4", "Figure 4: displacement error, PI3", BOTH + ("newmark",),
          {**SECTION5, "eps": [0.5, 0.9, 0.99]}, ("max_error", "envelope", "rate"), run_fig4, order=40,
          sources=("postint.report.scenes.section5.common",)),
    Scene("fig5", "Figure 5: displacement errors of both methods, ε = 0.9", BOTH + (CONTROL,),
          {**SECTION5, "eps_compare": 0.9}, ("max_error", "envelope"), run_fig5, order=50,
          sources=("postint.report.scenes.section5.common",)),
    Scene("fig6", "Figure 6: velocity errors of both methods, ε = 0.9", BOTH + (CONTROL,),
          {**SECTION5, "eps_compare": 0.9}, ("max_error", "envelope"), run_fig6, order=60,
          sources=("postint.report.scenes.section5.common",)),
]
