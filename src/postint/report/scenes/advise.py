"""Choosing a method and a step: ``postint.advise`` on a worked example, checked by simulation.

A 20-storey shear building (equal storeys, unit masses, fundamental 0.5 Hz,
2 % modal damping) under a footfall-like load: the first three harmonics of a
pacing rate of 1.8 to 2.2 Hz (dynamic load factors 0.4, 0.1, 0.1), so a load
band of 1.8 to 6.6 Hz with every mode to be resolved. The advice is given for
the trapezoidal rule, PI3, generalized-alpha at rho_inf = 0.8 and the best
design-space member (the cheapest registered fixed member of the
postintegration family besides those two), each for the methods that are
registered. Each is then run at its advised step and at 1.25 times it, on all
20 modes, under the footfall load at three pacing rates and under the single
harmonic where the bound peaks, against the exact solutions
(:mod:`postint.advise.simulate`).
"""

from __future__ import annotations

import math

import numpy as np

from postint.numeric.models import chain
from postint.presentation.markdown import table
from postint.report.scene import Result, Scene

TWO_PI = 2.0 * math.pi


def registered_methods() -> tuple[str, ...]:
    """The kernel package's methods, sorted by name; empty before ``make derive``."""
    try:
        import postint_kernels
    except ImportError:
        return ()
    return tuple(sorted(postint_kernels.METHODS))


def shear_building(n: int, f1: float):
    """Unit storey masses and equal storey stiffnesses with fundamental frequency ``f1`` (Hz): ``(M, K)``.

    ``omega_j = 2 sqrt(k) sin((2j - 1) pi / (2 (2n + 1)))`` for a cantilevered chain of n equal storeys.
    """
    k = (TWO_PI * f1 / (2.0 * math.sin(math.pi / (2 * (2 * n + 1))))) ** 2
    return chain(np.full(n, k), np.ones(n))  # storey i joins floor i to floor i - 1 (the ground for i = 0)


def shown(ctx) -> tuple[list, list, dict]:
    """The methods of the example that are registered (as advise() specs), the design-space members to
    choose the best from, and a note per missing one."""
    p = ctx.params
    have = set(ctx.scene.methods)
    specs, notes = [], {}
    for name in ("trapezoidal", "pi3"):
        if name in have:
            specs.append(name)
    ga = p["generalized_alpha"]
    if "generalized_alpha" in have:
        specs.append(("generalized_alpha", dict(ga)))
    else:
        notes["generalized_alpha"] = "generalized_alpha is not registered in this build"
    # the Pade steps (Song, Eisentraeger & Zhang): the diagonal ones, and the mixed one at generalized-alpha's rho_inf
    for name in p["pade"]:
        if name in have:
            specs.append(name)
    mixed = p["pade_mixed"]
    if mixed in have:
        specs.append((mixed, {"rho_inf": ga["rho_inf"]}))
    members = [m for m in ctx.scene.methods
               if m not in ("trapezoidal", "pi3") and ctx.record(m).get("producer") == "postintegration"
               and not ctx.record(m).get("parameters")]
    if not members:
        notes["design"] = "no other fixed design-space member is registered"
    return specs, members, notes


def run_advise(ctx):
    from postint.advise import advise, simulate
    from postint.advise.advice import stability_text
    from postint.advise import figure as afig
    from postint.advise import inputs
    from postint.presentation import plots

    p = ctx.params
    M, K = shear_building(p["storeys"], p["f1_hz"])
    load = (TWO_PI * p["pacing_hz"][0], TWO_PI * p["pacing_hz"][1] * len(p["dlf"]))
    problem = dict(modes=(M, K, math.inf), load=load, xi=p["xi"], duration=p["duration"], tol=p["tol"])
    specs, members, notes = shown(ctx)
    ctx.progress(0, 4, "advice")
    best_member = None
    if members:  # the best design-space member: the cheapest among them
        r_members = advise(**problem, methods=members)
        best_member = r_members["recommended"]
        if best_member is not None:
            specs.append(best_member)
    r = advise(**problem, methods=specs)
    omega = np.asarray(r["inputs"]["modes"]["omega"])
    tol = p["tol"]
    rows, data = [], {}
    for i, (label, a) in enumerate(r["methods"].items()):
        ctx.progress(1 + i, len(r["methods"]) + 2, f"simulating {label}")
        m = inputs.methods_from([(a["method"], a["params"])])[0]
        loads = [[(dlf, TWO_PI * fp * (k + 1)) for k, dlf in enumerate(p["dlf"])] for fp in p["pacing_simulated_hz"]]
        loads.append([(1.0, a["worst_load"])])
        sim = {}
        for f, key in ((1.0, "dt"), (1.25, "1.25 dt")):
            dt = a["dt"] * f
            sim[key] = max(float(simulate.forced_error(m, omega, p["xi"], dt, p["duration"], h).max()) for h in loads)
        if a["binding"] == "transient":
            source = float(simulate.free_error(m, [a["worst_mode"]], p["xi"], 1.25 * a["dt"], p["duration"])[0])
        else:
            source = float(simulate.forced_error(m, [a["worst_mode"]], p["xi"], 1.25 * a["dt"], p["duration"],
                                                 [(1.0, a["worst_load"])])[0])
        role = "best design-space member" if label == best_member else ""
        rows.append([
            f"`{label}`" + (f" ({role})" if role else ""), stability_text(a), f"{a['dt']:.4g}", f"{a['steps_per_second']:.4g}",
            f"{a['samples_per_step']} ({a['new_samples_per_step']} new)", f"{a['ns_per_step']:.3g}",
            f"{a['cost_per_second'] * 1e3:.3g}", a["binding"], f"{a['worst_mode'] / TWO_PI:.3g}",
            f"{a['error']:.3g}", f"{sim['dt']:.3g}", f"{sim['1.25 dt']:.3g}", f"{source:.3g}",
        ])
        data[label] = {
            "dt": a["dt"], "binding": a["binding"], "steps_per_second": a["steps_per_second"],
            "cost_per_second": a["cost_per_second"], "ns_per_step": a["ns_per_step"], "bound": a["error"],
            "worst_mode": a["worst_mode"], "worst_load": a["worst_load"],
            "simulated_at_dt": sim["dt"], "simulated_at_1_25_dt": sim["1.25 dt"], "binding_source_at_1_25_dt": source,
        }
    ctx.progress(len(r["methods"]) + 1, len(r["methods"]) + 2, "figure")
    fig, ax = plots.figure(figsize=(7.0, 4.4))
    afig.plot(r, ax=ax)
    ax.set_title(f"{p['storeys']}-storey shear building, footfall: pacing {p['pacing_hz'][0]:g}-"
                 f"{p['pacing_hz'][1]:g} Hz, load band {load[0] / TWO_PI:.3g}-{load[1] / TWO_PI:.3g} Hz "
                 f"({len(p['dlf'])} harmonics)", fontsize="medium")
    ctx.progress(len(r["methods"]) + 2, len(r["methods"]) + 2, "done")
    header = ["method", "stability", "dt (s)", "steps/s", "force samples per step", "ns per step and mode",
              "cost (ms per simulated s, 20 modes)", "binds", "worst mode (Hz)", "bound at dt",
              "simulated at dt", "simulated at 1.25 dt", "binding source at 1.25 dt"]
    missing = "; ".join(notes.values())
    body = table(header, rows) + (
        f"\nModes {omega.min() / TWO_PI:.3g} to {omega.max() / TWO_PI:.3g} Hz (all {omega.size}); load band "
        f"{load[0] / TWO_PI:.3g} to {load[1] / TWO_PI:.3g} Hz; xi = {p['xi']:g}; duration {p['duration']:g} s; "
        f"tol = {tol:g}. Recommended: `{r['recommended']}` ({r['reason']})."
        + (f" Caveat: {r['caveat']}." if r.get("caveat") else "") + " Stability: unconditional, or the record's "
        "limit on Omega = omega dt (conditional). Simulated: the largest relative error "
        "over the 20 modes (each mode's response from rest against the exact one, relative to the sum of its "
        "harmonics' peaks) under the footfall load at pacing rates "
        + ", ".join(f"{f:g}" for f in p["pacing_simulated_hz"])
        + " Hz and under the single harmonic where the bound peaks. Binding source: the simulated error of the "
        "part that binds, at 1.25 dt (transient: the worst mode's free vibration; steady: its forced response at "
        "the worst load). The bound adds the steady-state error and the free-vibration drift at their worst, which "
        "a response from rest reaches apart (in time, and on amplitudes that share the peak), so the simulated "
        "response error stays below the bound; each part alone reaches it."
        + (f" Not shown: {missing}." if missing else "") + "\n"
    )
    heading = "The advice per method, and its check by simulation"
    stem = "advise_footfall_error_against_dt"
    out = {}
    if ctx.wants("advice"):
        out["advice"] = data
    if ctx.wants("recommended"):
        out["recommended"] = r["recommended"]
    return Result(
        data=out, figures={stem: fig}, tables={heading: body},
        captions={stem: "The response error bound (steady-state error plus free-vibration drift, worst over the "
                        "20 modes and the load band) against the step, per method; dots at the advised steps, "
                        "dashed the tolerance."},
    )


SCENES = [
    Scene(
        name="advise",
        title="Choosing a method and a step: a shear building under footfall",
        methods=registered_methods(),
        params={
            "storeys": 20, "f1_hz": 0.5, "xi": 0.02, "duration": 10.0, "tol": 1e-3,
            "pacing_hz": [1.8, 2.2], "pacing_simulated_hz": [1.8, 2.0, 2.2], "dlf": [0.4, 0.1, 0.1],
            "generalized_alpha": {"rho_inf": 0.8}, "pade": ["pade_33", "pade_44", "pade_55"], "pade_mixed": "pade_mixed_44",
        },
        outputs=("advice", "recommended"),
        run=run_advise,
        order=200,
        sources=("postint.advise.advice", "postint.advise.cost", "postint.advise.figure", "postint.advise.inputs",
                 "postint.advise.response", "postint.advise.search", "postint.advise.simulate",
                 "postint.numeric.mdof", "postint.numeric.method_facts", "postint.numeric.models"),
        machine_dependent=True,
    ),
]
