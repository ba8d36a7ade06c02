"""Direct integration of M, C, K (``postint.mdof.solve_direct``): cost per step and error against run time.

A reduced run of the measurements of :mod:`postint.numeric.direct_cost` (``make bench``
runs them at 1e5 and 1e6 DOF as well and writes ``generated/report/bench/direct.md``):
the time per step of the trapezoidal rule, PI3 (one complex solve per step, by
its first-order factors) and PI3 by the coupled 2N system, against a plain
loop of ``splu(E).solve`` on the trapezoidal rule's effective matrix, on a
shear-building chain and a 2-D membrane mesh of 1e3 and 1e4 DOF with dashpots
at 1 % of the DOFs; and error against run time on a damped chain with
dashpots on some storeys only, against the matrix exponential: PI3, the
trapezoidal rule and generalized-alpha (rho_inf = 0.8), with the run time at
1e-6 relative error. Wall times (BLAS on one thread): this scene is machine dependent.
"""

from __future__ import annotations

from postint.numeric import direct_cost as cost
from postint.report.claims import claim
from postint.report.scene import Result, Scene

METHODS = ("trapezoidal", "pi3", "generalized_alpha", "linear_acceleration")
CONTROL = "linear_acceleration"


def run(ctx) -> Result:
    with cost.one_blas_thread():
        return _run(ctx)


def _run(ctx) -> Result:
    p = ctx.params
    have = set(ctx.scene.methods)
    # the control of the cost claim: a second-order Newmark member, the trapezoidal rule's structure
    step_methods = {k: v for k, v in {**cost.STEP_METHODS, CONTROL: (CONTROL, {}, False)}.items() if v[0] in have}
    results = []
    jobs = [(m, n) for m in p["models"] for n in p["sizes"]]
    for i, (model, n) in enumerate(jobs):
        ctx.progress(i, len(jobs), f"{model} {n} DOF")
        results.append(cost.time_per_step(model, n, cost.step_counts(n, p["budget"]), step_methods,
                                           p["repeat"], kernel=ctx.kernel))
    ctx.progress(len(jobs), len(jobs), "time per step")
    wp_methods = {k: (m, params, p["steps_per_output"][k]) for k, (m, params, _) in cost.WP_METHODS.items() if m in have}
    wp = cost.work_precision(p["wp_dof"], p["wp_T"], p["wp_outputs"], wp_methods, repeat=p["wp_repeat"],
                              kernel=ctx.kernel)
    goals = cost.goals(results, wp)
    tables = {
        "Time per step of direct integration (ms; factorisation in seconds)": cost.step_table(results),
        f"Error against run time, chain of {wp['n_dof']} DOF with dashpots on 1 % of the storeys": cost.wp_table(wp),
    }
    return Result(data={"steps": results, "work_precision": wp, "goals": goals}, tables=tables,
                  claims=[_cost_claim(results, p["costlier"])])


def _cost_claim(results: list, costlier: float) -> dict:
    """Section 6: higher order methods are more computationally expensive than traditional ones, read as the
    measured time per step of direct integration (solve_direct, the same models and steps): PI3 against the
    trapezoidal rule, with a second-order Newmark member as the control."""
    def ratios(m):
        return {f"{r['model']} {r['n_dof']}": r["step_s"][m] / r["step_s"]["trapezoidal"] for r in results}

    pi3, ctl = ratios("pi3"), ratios(CONTROL)
    return claim(
        "higher_order_costlier_per_step", min(pi3.values()) >= costlier,
        "Section 6: higher order methods are more computationally expensive than traditional ones. Measured time "
        "per step of direct integration (solve_direct on M, C, K; minimum over repeats, BLAS on one thread; a shared "
        "machine), PI3 over the trapezoidal rule: " + ", ".join(f"{k} {v:.2f}x" for k, v in pi3.items())
        + " (PI3's step is one complex solve of its first-order factors, against one real solve); per step in ms: "
        + "; ".join(f"{r['model']} {r['n_dof']}: PI3 {r['step_s']['pi3'] * 1e3:.3g}, trapezoidal "
                    f"{r['step_s']['trapezoidal'] * 1e3:.3g}" for r in results) + ".",
        {"pi3_over_trapezoidal": pi3, "control_over_trapezoidal": ctl},
        reading=f"'more computationally expensive' as at least {costlier:g} times the time per step of direct "
                "integration, the same model and step (the cost a user pays; the accuracy per cost is the "
                "work-precision scene's)",
        criterion=f"PI3's time per step over the trapezoidal rule's >= {costlier:g} on every model and size",
        control="the linear acceleration method (second order, the trapezoidal rule's structure) in place of PI3: "
                + ", ".join(f"{k} {v:.2f}x" for k, v in ctl.items()) + ".",
        control_fails=min(ctl.values()) < costlier, check="higher_order_costlier_per_step")


SCENES = [
    Scene(
        name="direct_cost",
        title="Direct integration of M, C, K: cost per step and error against run time",
        methods=METHODS,
        params={
            "models": ["chain", "mesh"],
            "sizes": [1000, 10000],
            "budget": 0.1,
            "costlier": 1.2,
            "repeat": 3,
            "wp_dof": 200,
            "wp_T": 5.0,
            "wp_outputs": 10,
            "wp_repeat": 2,
            "steps_per_output": {
                "pi3": [1, 2, 4, 8, 16, 32],
                "trapezoidal": [4, 8, 16, 32, 64, 128, 256, 512],
                "generalized_alpha": [4, 8, 16, 32, 64, 128, 256, 512],
            },
        },
        outputs=("steps", "work_precision", "goals"),
        run=run,
        order=210,
        # a package is keyed by its __init__ only: every module of postint.numeric.direct is named
        sources=("postint.numeric.direct_cost", "postint.numeric.direct", "postint.numeric.direct.checks",
                 "postint.numeric.direct.factors", "postint.numeric.direct.loads", "postint.numeric.direct.rational",
                 "postint.numeric.direct.rows", "postint.numeric.direct.solver"),
        machine_dependent=True,
    ),
]
