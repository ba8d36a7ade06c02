"""Figures 1 and 2: |H_u|/|H_u*| against eps = nu/omega at Omega/2pi = 0.2 (section 4.2).

The ratio comes from the kernels' ``transfer_ratio`` (eqs. 25-27). Its spurious
peak is located numerically (grid maximum, then refined), independently of
eqs. (30)-(31), and compared with the asymptote those equations print and with
the kernels' ``resonance_eps``.
"""

from __future__ import annotations

import numpy as np

from ..claims import claim
from ..scene import Result, Scene

METHODS = ("pi3", "trapezoidal")


def eq30_printed(Omega):
    """Eq. (30) as printed (PI3): eps = atan2(144 Omega - 12 Omega**3, 144 - 60 Omega**2 + Omega**4)/Omega."""
    return np.arctan2(144 * Omega - 12 * Omega**3, 144 - 60 * Omega**2 + Omega**4) / Omega


def eq31_printed(Omega):
    """Eq. (31) as printed (trapezoidal rule): eps = atan2(4 Omega, 4 - Omega**2)/Omega."""
    return np.arctan2(4 * Omega, 4 - Omega**2) / Omega


PRINTED = {"pi3": (eq30_printed, "eq. (30)"), "trapezoidal": (eq31_printed, "eq. (31)")}


def find_peak(ratio, lo: float, hi: float, n: int = 20001) -> float:
    """The eps of the largest value of ``ratio`` on [lo, hi]: a grid maximum, then a
    golden-section search of 1/ratio (V-shaped at a pole) between its grid
    neighbours, down to the spacing of floats."""
    grid = np.linspace(lo, hi, n)
    k = int(np.argmax(ratio(grid)))
    a, b = float(grid[max(k - 1, 0)]), float(grid[min(k + 1, n - 1)])

    def f(e):
        return 1.0 / float(ratio(np.array([e]))[0])

    g = (np.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(200):
        if b - a <= 4 * np.spacing(b):
            break
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = f(d)
    return 0.5 * (a + b)


def lobe_width(eps, ratio, peak: float, tol: float) -> tuple[float, float]:
    """The contiguous eps interval (on a uniform grid) around ``peak`` where ratio > 1 + tol."""
    k = int(np.searchsorted(eps, peak))
    k = min(max(k, 1), len(eps) - 1)
    k = k if ratio[k] >= ratio[k - 1] else k - 1
    lo = hi = k
    while lo > 0 and ratio[lo - 1] > 1 + tol:
        lo -= 1
    while hi < len(eps) - 1 and ratio[hi + 1] > 1 + tol:
        hi += 1
    return float(eps[lo]), float(eps[hi])


def _curves(ctx):
    p = ctx.params
    Omega = 2 * np.pi * p["Omega_over_2pi"]
    out = {}
    for i, m in enumerate(METHODS):
        ctx.progress(i, len(METHODS), m)
        k = ctx.kernel(m)
        ratio = lambda e, k=k: np.asarray(k.transfer_ratio(e, Omega), dtype=float)  # noqa: E731
        peak = find_peak(ratio, p["search"][0], p["search"][1])
        printed_fn, printed_name = PRINTED[m]
        out[m] = {
            "ratio": ratio,
            "peak": peak,
            "printed": float(printed_fn(Omega)),
            "printed_name": printed_name,
            "kernel": float(np.asarray(k.resonance_eps(Omega))),
        }
    ctx.progress(len(METHODS), len(METHODS), "done")
    return Omega, out


def _plot_grid(lo, hi, n, peaks):
    """A uniform grid plus points crowding each peak, so the spikes are drawn."""
    grid = np.linspace(lo, hi, n)
    extra = [pk + s * np.geomspace(1e-9, 1e-2, 60) for pk in peaks for s in (-1, 1)]
    g = np.unique(np.concatenate([grid, *extra]))
    return g[(g >= lo) & (g <= hi)]


def _draw(ax, ctx, curves, lo, hi, ylim, log):
    from .. import plots

    peaks = [c["peak"] for c in curves.values()]
    e = _plot_grid(lo, hi, 4001, peaks)
    for m in METHODS:
        c = curves[m]
        r = c["ratio"](e)
        ax.plot(e, np.clip(r, ylim[0] * 0.5, ylim[1] * 2), **plots.method_style(m))
    for m in METHODS:
        c = curves[m]
        st = plots.method_style(m)
        ax.axvline(c["printed"], color=st["color"], linestyle=":", linewidth=1.0,
                   label=f"asymptote {c['printed_name']}: ε = {c['printed']:.5f}")
    ax.axhline(1.0, color="0.4", linewidth=0.7)
    ax.set_xlim(lo, hi)
    if log:
        ax.set_yscale("log")
    ax.set_ylim(*ylim)
    ax.set_xlabel("ε = ν/ω (-)")
    ax.set_ylabel("|H_u| / |H_u*| (-)")


def _result(ctx, which):
    from .. import plots

    p = ctx.params
    Omega, curves = _curves(ctx)
    lo, hi = p["eps_range"]
    fig, ax = plots.figure(figsize=(7.0, 4.4))
    _draw(ax, ctx, curves, lo, hi, tuple(p["ylim"]), p["log_y"])
    ax.set_title(f"{'Figure 1' if which == 'fig1' else 'Figure 2 (enlargement)'}: Ω/2π = {p['Omega_over_2pi']}"
                 f" (Ω = ωΔt = {Omega:.4f})")
    ax.legend(loc=p["legend"])
    data, claims = {}, []
    if ctx.wants("peak_eps"):
        data["peak_eps"] = {
            m: {"numerical": curves[m]["peak"], "printed": curves[m]["printed"], "kernel": curves[m]["kernel"]}
            for m in METHODS
        }
    err = {m: abs(curves[m]["peak"] - curves[m]["printed"]) for m in METHODS}
    tol = p["peak_tol"]
    if which == "fig1":
        wide = np.linspace(0.0, 2.0, 200001)
        zero_at_1 = {m: float(curves[m]["ratio"](np.array([1.0]))[0]) for m in METHODS}
        away = wide[np.abs(wide - 1.0) > 1e-3]
        min_away = {m: float(np.min(curves[m]["ratio"](away))) for m in METHODS}
        if ctx.wants("ratio_at_1"):
            data["ratio_at_1"] = {m: {"at_1": zero_at_1[m], "min_away_from_1": min_away[m]} for m in METHODS}
        ok = all(err[m] <= tol for m in METHODS)
        claims.append(claim(
            "fig1", ok,
            "Spurious peak of |H_u|/|H_u*| at Ω/2π = 0.2 located numerically on the kernels' transfer ratio: "
            + "; ".join(f"{m} at ε = {curves[m]['peak']:.10f}, {curves[m]['printed_name']} prints "
                        f"{curves[m]['printed']:.10f} (|Δ| = {err[m]:.1e})" for m in METHODS)
            + f"; tolerance {tol:g}.",
            {"peak_eps": {m: curves[m]["peak"] for m in METHODS},
             "printed_eps": {m: curves[m]["printed"] for m in METHODS}},
        ))
        ok0 = all(zero_at_1[m] == 0.0 or zero_at_1[m] < 1e-12 for m in METHODS) and all(v > 0 for v in min_away.values())
        claims.append(claim(
            "ratio_zero_only_at_resonance", ok0,
            "Section 4.2: the numerator of |H_u|/|H_u*| vanishes only at ε = 1. Measured at Ω/2π = 0.2: ratio at ε = 1 "
            + ", ".join(f"{m} {zero_at_1[m]:.1e}" for m in METHODS)
            + "; smallest ratio on ε in [0, 2] with |ε - 1| > 1e-3 (200001 points): "
            + ", ".join(f"{m} {min_away[m]:.3g}" for m in METHODS) + " (> 0).",
            {"ratio_at_1": zero_at_1, "min_ratio_away_from_1": min_away},
        ))
    else:
        grid = np.linspace(0.0, 2.0, 200001)
        lobes = {m: {str(t): lobe_width(grid, curves[m]["ratio"](grid), curves[m]["peak"], t) for t in p["width_tols"]}
                 for m in METHODS}
        widths = {m: {t: b - a for t, (a, b) in lobes[m].items()} for m in METHODS}
        if ctx.wants("width"):
            data["width"] = {m: {t: {"from": a, "to": b, "width": b - a} for t, (a, b) in lobes[m].items()}
                             for m in METHODS}
        ok = all(err[m] <= tol for m in METHODS)
        claims.append(claim(
            "fig2", ok,
            "Enlargement around the spurious peaks, ε in "
            f"[{lo}, {hi}]: peaks at " + ", ".join(f"{m} ε = {curves[m]['peak']:.12f}" for m in METHODS)
            + " coincide with the asymptotes of eqs. (30)-(31) (|Δ| "
            + ", ".join(f"{err[m]:.1e}" for m in METHODS) + f"; tolerance {tol:g}).",
            {"peak_eps": {m: curves[m]["peak"] for m in METHODS}},
        ))
        ratio_w = {t: widths["trapezoidal"][t] / widths["pi3"][t] for t in widths["pi3"]}
        okw = all(ratio_w[t] > 1.0 for t in ratio_w)
        claims.append(claim(
            "pi3_narrower_disturbance", okw,
            "Section 4.2: the width of the disturbance is greatly reduced for PI3. Measured at Ω/2π = 0.2 as the "
            "width of the lobe around the spurious peak where |H_u|/|H_u*| exceeds 1 + tol (grid step 1e-5): "
            + "; ".join(f"tol {float(t):g}: PI3 [{lobes['pi3'][t][0]:.5f}, {lobes['pi3'][t][1]:.5f}] "
                        f"(width {widths['pi3'][t]:.5f}), trapezoidal [{lobes['trapezoidal'][t][0]:.5f}, "
                        f"{lobes['trapezoidal'][t][1]:.5f}] (width {widths['trapezoidal'][t]:.5f}): "
                        f"{ratio_w[t]:.1f}x narrower" for t in widths["pi3"])
            + " (criterion: narrower at every tolerance; the factors quantify 'greatly').",
            {"width": widths, "trapezoidal_over_pi3": ratio_w},
        ))
    fig_stem = "fig1_transfer_ratio" if which == "fig1" else "fig2_transfer_ratio_enlarged"
    caption = ("|H_u|/|H_u*| against ε = ν/ω for PI3 (solid) and the trapezoidal rule (dashed) at Ω/2π = 0.2; "
               "dotted verticals: the spurious resonances that eqs. (30)-(31) print. The ratio is 0 at ε = 1 "
               "(exact resonance, where |H_u*| is infinite).")
    return Result(data=data, figures={fig_stem: fig}, claims=claims, captions={fig_stem: caption})


def run_fig1(ctx):
    return _result(ctx, "fig1")


def run_fig2(ctx):
    return _result(ctx, "fig2")


COMMON = {"Omega_over_2pi": 0.2, "search": [0.0, 2.0], "peak_tol": 1e-10}

SCENES = [
    Scene(
        name="fig1",
        title="Figure 1: transfer function ratio at Ω/2π = 0.2",
        methods=METHODS,
        params={**COMMON, "eps_range": [0.0, 2.0], "ylim": [0.0, 3.0], "log_y": False, "legend": "upper right"},
        outputs=("peak_eps", "ratio_at_1"),
        run=run_fig1,
        order=10,
    ),
    Scene(
        name="fig2",
        title="Figure 2: enlargement of the spurious peaks",
        methods=METHODS,
        params={**COMMON, "eps_range": [0.85, 1.02], "ylim": [0.01, 1000.0], "log_y": True,
                "legend": "lower left", "width_tols": [0.1, 0.01]},
        outputs=("peak_eps", "width"),
        run=run_fig2,
        order=20,
    ),
]
