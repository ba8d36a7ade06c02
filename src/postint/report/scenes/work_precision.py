"""Error against run time: the work-precision comparison of issue 6 (a modest sweep; ``make bench`` runs a bigger one).

Every kernel method runs a dt sweep and every ``solve_ivp`` method a tolerance
sweep on each problem (section 5's oscillator at eps = 0.5, 0.9, 0.99 and 1, a
damped case, a 20-storey shear building); each run's relative max, final-time
and RMS errors against the exact solution and its wall time (minimum over
repeats after a warm-up, load evaluations included) are kept. From them: the
work-precision and error-against-dt figures, the observed orders and
round-off floors, the fastest method per target error with its speed-up over
DOP853, and the goal measured side by side: PI3 against DOP853 at 1e-6 on
eps = 0.9 over 20 T. Section 6's two remarks on cost become claims.
"""

from __future__ import annotations

import math

from postint import workprecision as wp
from postint.workprecision import plots as wplots
from postint.workprecision import study as st

from ..claims import claim
from ..scene import Result, Scene

#: the report's study: 13 dt per problem (5 ... 20480 steps per period), 10 tolerances
STUDY = st.Study(
    problems=tuple(p.spec for p in wp.standard_problems()),
    methods=tuple(m.name for m in wp.KERNEL_METHODS + wp.IVP_METHODS),
    sweep=wp.SweepSpec(
        steps_per_period=tuple(5 * 2**k for k in range(13)),
        rtols=tuple(10.0**-k for k in range(3, 13)),
        rtol_min={"RK45": 1e-9, "Radau": 1e-6},  # tighter costs seconds per run
        max_steps=2**19,
        budget=0.02,
        min_repeats=0,
        max_repeats=3,
    ),
    goal={"problem": wp.section5(0.9).spec, "target": 1e-6, "fast": "pi3", "reference": "DOP853", "ratio": 100.0},
    cost={"problem": wp.section5(0.9).spec, "methods": ["trapezoidal", "pi3"], "n_steps": 2**20},
)

TARGET = 1e-6  # the accuracy of section 6's claim as measured here


def _claims(out: st.Outcome) -> list[dict]:
    titles = out.titles
    claims = []
    acc = {r["problem"]: r["per_method"] for r in out.targets if r["target"] == TARGET}
    near = [p.name for p in out.problems if p.spec.get("kind") == "section5" and p.spec.get("xi") == 0]
    ratios, pi3_only = {}, []
    for n in near:
        tp, tt = acc.get(n, {}).get("pi3", math.nan), acc.get(n, {}).get("trapezoidal", math.nan)
        if math.isfinite(tp) and math.isfinite(tt):
            ratios[n] = tt / tp
        elif math.isfinite(tp):
            pi3_only.append(n)
    ok = bool(near) and all((n in ratios and ratios[n] > 1) or n in pi3_only for n in near)
    claims.append(claim(
        "higher_order_faster_at_high_accuracy", ok,
        "Section 6: higher order algorithms are more suitable than Newmark methods when high accuracy is required "
        f"near resonance. Measured: wall time to reach {TARGET:g} relative max error on section 5's problems "
        "(t_f = 20 T), trapezoidal rule / PI3: "
        + ", ".join(f"{titles[n]}: {r:.3g}x" for n, r in ratios.items())
        + ("; the trapezoidal rule does not reach it within the sweep for " + ", ".join(titles[n] for n in pi3_only)
           if pi3_only else "")
        + ".",
        {"target": TARGET, "time_ratio_trapezoidal_over_pi3": ratios, "trapezoidal_not_reached": pi3_only},
    ))
    if out.cost is not None:
        sps = out.cost["seconds_per_step"]
        r = sps["pi3"] / sps["trapezoidal"]
        claims.append(claim(
            "higher_order_costlier_per_step", r > 1,
            "Section 6: higher order methods are more computationally expensive than traditional ones. Measured: "
            f"wall time per step at {out.cost['n_steps']} steps on eps = 0.9, load evaluations included (PI3 "
            f"samples f at 2 new times per step, the trapezoidal rule at 1): PI3 {sps['pi3'] * 1e9:.3g} ns, "
            f"trapezoidal rule {sps['trapezoidal'] * 1e9:.3g} ns, ratio {r:.2f}.",
            {"n_steps": out.cost["n_steps"], "ns_per_step": {m: s * 1e9 for m, s in sps.items()}, "ratio": r},
        ))
    return claims


def run(ctx) -> Result:
    study = st.Study.from_params(ctx.params)
    kernels = {m: ctx.kernel(m) for m in ctx.scene.methods}
    out = st.run_study(study, kernels=kernels, progress=ctx.progress)
    data = {k: v for k, v in st.outcome_data(out).items() if ctx.wants(k)}
    figures = {
        "work_precision": wplots.work_precision_figure(out.points, out.titles),
        "work_precision_dt": wplots.error_dt_figure(out.points, out.fits, out.titles, out.periods),
    }
    captions = {
        "work_precision": "Relative max displacement error against wall time per run (log-log): fixed-step kernels "
                          "(solid, dt sweep) and solve_ivp (dashed, tolerance sweep). Dotted: the target errors "
                          "1e-3, 1e-6, 1e-9. Times are minima over repeats on a shared 2-core machine.",
        "work_precision_dt": "Relative max displacement error against dt/T (T: the natural period; the fundamental "
                             "one for the building), with the fitted orders (pale bands: the fitted range). Where "
                             "a curve turns up at small dt, round-off has taken over.",
    }
    return Result(data=data, figures=figures, tables=st.markdown_tables(study, out), claims=_claims(out),
                  files=st.csv_files(out), captions=captions)


SCENES = [
    Scene(
        name="work_precision",
        title="Error against run time (work precision)",
        methods=wp.kernel_modules(wp.KERNEL_METHODS),
        params=STUDY.as_params(),
        outputs=("points", "fits", "targets", "goal", "cost"),
        run=run,
        order=70,
        sources=wp.MODULES + ("postint.mdof",),
        machine_dependent=True,  # wall times
    ),
]
