"""Long runs (the introduction): the rate of error growth in a long free vibration."""

from __future__ import annotations

import numpy as np

from postint.presentation.markdown import table
from postint.report.claims import claim
from postint.report.scene import Result, Scene
from postint.report.scenes.section5.common import CONTROL, TWO_ORDERS


def run_long_run(ctx):
    """The introduction: the main advantage of higher order methods is the low rate of error growth in
    long-term simulations. Free vibration u0 = 1 m, v0 = 0, omega = 1 rad/s, dt = T/spp, over many periods;
    the rate is the least-squares slope of the per-period max |e_u| against t while the error is still small
    (envelope < ``linear_below`` m, where the phase drift is linear in t)."""
    p = ctx.params
    spp, P = p["steps_per_period"], p["periods"]
    T = 2 * np.pi
    dt = T / spp
    n = spp * P
    out = {}
    for i, m in enumerate(p["methods"]):
        ctx.progress(i, len(p["methods"]), m)
        k = ctx.kernel(m)
        t, u, _ = k.integrate(1.0, dt, n, np.zeros((n, len(k.SAMPLES))), u0=1.0)
        env = np.abs(np.cos(np.asarray(t)) - np.asarray(u))[1:].reshape(P, spp).max(axis=1)
        tt = T * np.arange(1, P + 1)
        lin = env < p["linear_below"]
        out[m] = {"rate": float(np.polyfit(tt[lin], env[lin], 1)[0]), "periods_fitted": int(lin.sum()),
                  "end_error": float(env[-1])}
    ctx.progress(len(p["methods"]), len(p["methods"]), "done")
    ref = out["trapezoidal"]["rate"]
    over = {m: ref / v["rate"] for m, v in out.items() if m != "trapezoidal"}
    high = [m for m in p["methods"] if m not in ("trapezoidal", CONTROL)]
    ok = all(over[m] >= TWO_ORDERS for m in high)
    txt = "; ".join(f"{m}: {v['rate']:.3g} m/s over {v['periods_fitted']} periods, max |e_u| in the last period "
                    f"{v['end_error']:.3g} m" for m, v in out.items())
    c = claim(
        "low_error_growth_long_runs", ok,
        "Introduction: the main advantage of higher order methods is the low rate of error growth, particularly "
        f"in long-term simulations. Free vibration (u0 = 1 m, ω = 1 rad/s, Δt = T/{spp}, {P} periods, {n} steps): "
        f"growth rate of the per-period max |e_u| (fitted while it is below {p['linear_below']:g} m) {txt}. The "
        "trapezoidal rule's rate over the method's: " + ", ".join(f"{m} {r:.3g}" for m, r in over.items()) + ".",
        {"methods": out, "trapezoidal_over": over},
        criterion=f"the trapezoidal rule's error-growth rate over each higher order method's ({', '.join(high)}) "
                  f">= {TWO_ORDERS:g} (section 5's two orders)",
        control=f"the linear acceleration method, of the trapezoidal rule's order: ratio {over[CONTROL]:.3g}.",
        control_fails=over[CONTROL] < TWO_ORDERS, check="low_error_growth_long_runs")
    rows = [[m, f"{v['rate']:.3g}", str(v["periods_fitted"]), f"{v['end_error']:.3g}"] for m, v in out.items()]
    md = table(["method", "growth rate of max |e_u| (m/s)", "periods fitted", f"max |e_u| in period {P} (m)"], rows)
    data = {"rate": {m: v["rate"] for m, v in out.items()}} if ctx.wants("rate") else {}
    return Result(data=data, claims=[c], tables={"Error growth over a long free vibration": md})


SCENES = [
    Scene("long_run", "Long runs: the rate of error growth (the introduction)",
          ("trapezoidal", "pi3", "cubic_gl2", CONTROL),
          {"steps_per_period": 100, "periods": 1000, "linear_below": 0.1,
           "methods": ["trapezoidal", "pi3", "cubic_gl2", CONTROL]}, ("rate",), run_long_run, order=76,
          sources=("postint.report.scenes.section5.common",)),
]
