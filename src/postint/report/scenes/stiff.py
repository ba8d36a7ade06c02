"""Stiff, extreme and long: the robustness cases of the kernels as one table.

Every case is a function of :mod:`postint.numeric.robustness` that measures numbers
and judges them by a stated criterion; this scene runs them at full size
(1e6-step free vibration over Omega = 1e-5 ... 1e5, 1e7-step growth from
``det A != 1``, resonance at eps = 1 and 1 +- 1e-6, damping ratios 0 ... 5,
dt and loads over hundreds of decades, MDOF models) and lays out one row per
case and method, pass or fail, with the numbers. A case that raises is a
failed row carrying the message (the other cases still run).
"""

from __future__ import annotations

import math

import numpy as np

from postint.numeric import robustness
from postint.presentation import styles
from postint.presentation.markdown import table
from postint.report.claims import claim
from postint.report.scene import Result, Scene

from .section5.rows import NAMED, method_rows, registered_methods, row_label

#: every registered method (the kernel package's list): a method joins the day it is registered
METHODS = registered_methods()
#: the Newmark member shown: dissipative (gamma > 1/2, beta = (gamma + 1/2)**2/4),
#: since the default (beta, gamma) = (1/4, 1/2) is the trapezoidal rule
NEWMARK = {"beta": 0.3025, "gamma": 0.6}

PARAMS = {
    "newmark": NEWMARK,
    # the named parameter choices beside the defaults (section 5's): the dissipative members
    "named": NAMED,
    "mdof": {"dt": 0.01, "n_steps": 200},
    "decades": {"n_dof": 10, "decades": 12.0, "per_period": 50, "n_periods": 5.0},
    "free": {"Omegas": [10.0**k for k in range(-5, 6)], "n_steps": 1_000_000, "chunk": 250_000},
    "det": {"methods": ["pi3", "trapezoidal"], "Omegas": [1e-3, 2 * math.pi / 20, 10.0], "n_steps": 10_000_000,
            "chunk": 1_000_000, "dps": 30},
    "resonance": {"eps": [1 - 1e-6, 1.0, 1 + 1e-6], "per_period": 20, "n_periods": 20},
    "damping": {"xi": [0.0, 1e-6, 0.05, 1.0, 5.0], "per_period": [40, 80, 160, 320], "n_periods": 2.0},
    "scale_time": {"Omega": 0.3, "dts": [1e-100, 1e-50, 1e-10, 1.0, 1e10, 1e50, 1e100], "n_steps": 200},
    "scale_step": {"ratios": [10.0**k for k in (-200, -100, -8, -4, -2, 0, 2, 4, 8, 16, 50, 100, 150)],
                   "n_steps": 1000},
    "scale_load": {"loads": [1e-200, 1e200], "n_steps": 400},
}


def _g(x, digits: int = 3) -> str:
    """A number for a table cell."""
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if math.isnan(x):
            return "nan"
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return f"{x:.{digits}g}"
    return str(x)


def _clean(obj):
    """JSON-able and finite: non-finite floats become strings ("inf", "nan")."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return _g(obj)
    return obj


def rows_of(p: dict, methods=None) -> list[tuple[str, str, dict]]:
    """``(row id, kernel module, parameters)`` of every row: each registered method at its defaults
    (Newmark at ``p["newmark"]``), then the named choices."""
    out = []
    for rid, m, par in method_rows(p["named"], METHODS if methods is None else methods):
        out.append((rid, m, dict(p["newmark"]) if rid == "newmark" else par))
    return out


_ROW_IDS: dict[str, tuple[str, dict]] = {}


def _label(row: str) -> str:
    if row == "-":
        return row
    if row == "newmark":
        return styles.label(row, NEWMARK)
    m, par = _ROW_IDS.get(row, (row, {}))
    return row_label(row, m, par)


def unconditional(kern, method: str, params: dict) -> bool:
    """Whether the row is stable at every Omega: the record's limit where it gives one, else the kernel's
    spectral radius on Omega = 1e-4 ... 1e8 (undamped)."""
    from postint.numeric.robustness import conditional

    return math.isinf(conditional.stability_limit(kern, method, params))


def run(ctx) -> Result:
    R = robustness
    p = ctx.params
    kernels = {m: ctx.kernel(m) for m in ctx.scene.methods}
    ROWS = rows_of(p, ctx.scene.methods)
    _ROW_IDS.update({rid: (m, par) for rid, m, par in ROWS})
    rows = []  # the summary table: case, method, measured, criterion, verdict
    detail: dict[str, list] = {k: [] for k in ("mdof", "free", "det", "resonance", "damping", "scale")}
    jobs = []

    def add(case, method, fn, summary, section):
        jobs.append((case, method, fn, summary, section))

    for rid, m, mp in ROWS:
        k = kernels[m]
        add("MDOF 3-DOF, Rayleigh, vs 40-digit expm", rid,
            lambda k=k, mp=mp: R.mdof_small(k, dt=p["mdof"]["dt"], n_steps=p["mdof"]["n_steps"], **mp),
            lambda r: f"error u {_g(r['error_u'])}, order {_g(r['order'])}, sum-of-modes {_g(r['sum_of_modes'])}",
            "mdof")
        add("MDOF free-free (rigid mode), C matrix", rid,
            lambda k=k, mp=mp: R.mdof_small(k, rigid=True, damping="C", dt=p["mdof"]["dt"],
                                            n_steps=p["mdof"]["n_steps"], **mp),
            lambda r: f"error u {_g(r['error_u'])}, order {_g(r['order'])}, sum-of-modes {_g(r['sum_of_modes'])}",
            "mdof")
    # the decades chain puts Omega up to 1e5: the rows stable at every Omega (the conditionally stable
    # ones are compared at a step inside their limit in the stiff_limit scene)
    for rid, m, mp in [r for r in ROWS if unconditional(kernels[r[1]], r[1], r[2])]:
        k = kernels[m]
        d = p["decades"]
        add(f"MDOF {d['n_dof']}-DOF chain, stiffness over {d['decades']:g} decades", rid,
            lambda k=k, mp=mp: R.mdof_decades(k, n_dof=d["n_dof"], decades=d["decades"], per_period=d["per_period"],
                                              n_periods=d["n_periods"], **mp),
            lambda r: (f"omega {_g(r['omega_min'])} .. {_g(r['omega_max'])} rad/s, Omega {_g(r['Omega_min'])} .. "
                       f"{_g(r['Omega_max'])}; error u {_g(r['error_u'])} (bound {_g(r['bound_u'])}), "
                       f"eig rel. error {_g(r['eig_rel_error'])}"),
            "mdof")
    d = p["decades"]
    add(f"eigh accuracy, {d['n_dof']}-DOF chain, soft springs at the ground (unfavourable order)", "-",
        lambda: R.eigen_case(n_dof=d["n_dof"], decades=d["decades"]),
        lambda r: (f"max rel. error of lambda {_g(r['unfavourable']['max_rel_error_lambda'])} (bound n eps "
                   f"lambda_max/lambda_min = {_g(r['unfavourable']['bound'])}); stiff at the ground: "
                   f"{_g(r['favourable']['max_rel_error_lambda'])}"),
        "mdof")
    for rid, m, mp in ROWS:
        k = kernels[m]
        f = p["free"]
        add(f"free vibration, Omega 1e-5 .. 1e5, {f['n_steps']:.0e} steps", rid,
            lambda k=k, mp=mp: R.free_vibration(k, Omegas=f["Omegas"], n_steps=f["n_steps"], chunk=f["chunk"], **mp),
            lambda r: "max drift of u^2+(v/omega)^2 {}; of the invariant {}; non-finite/raised at Omega {}".format(
                _g(max((x["drift_energy"] for x in r["rows"] if x["drift_energy"] is not None), default=None)),
                _g(max((x["drift_invariant"] for x in r["rows"] if x["drift_invariant"] is not None), default=None)),
                ", ".join(_g(x["Omega"]) for x in r["rows"] if not x["finite"]) or "none"),
            "free")
    dp = p["det"]
    for m in dp["methods"]:
        for Om in dp["Omegas"]:
            k = kernels[m]
            add(f"det A - 1 growth, Omega = {_g(Om)}, {dp['n_steps']:.0e} steps", m,
                lambda k=k, Om=Om: R.det_growth(k, Om, n_steps=dp["n_steps"], chunk=dp["chunk"], dps=dp["dps"]),
                lambda r: (f"det-1 = {_g(r['det_ulps'])} eps; det^n-1 = {_g(r['predicted'])}; 30-digit A_f^n "
                           f"{_g(r['growth_exact_Af'])}; kernel {_g(r['growth_kernel'])} (E: {_g(r['growth_kernel_E'])})"),
                "det")
    for rid, m, mp in ROWS:
        k = kernels[m]
        rp = p["resonance"]
        add("resonance eps = 1, 1 +- 1e-6", rid,
            lambda k=k, mp=mp: R.resonance_above_rounding(k, rp["eps"], per_period=rp["per_period"],
                                                       n_periods=rp["n_periods"], **mp),
            lambda r: "error u {} (eps=1); reference error {}; continuity {}".format(
                _g(next(x["error_u"] for x in r["rows"] if x["eps"] == 1.0)),
                _g(max(x["ref_error_u"] for x in r["rows"])), _g(r["continuity"])),
            "resonance")
    for rid, m, mp in ROWS:
        k = kernels[m]
        dmp = p["damping"]
        for xi in dmp["xi"]:
            add(f"damping xi = {_g(xi)}", rid,
                lambda k=k, mp=mp, xi=xi: R.damping_case_above_rounding(k, xi, per_period=tuple(dmp["per_period"]),
                                                                        n_periods=dmp["n_periods"], **mp),
                lambda r: (f"orders u {', '.join(_g(o, 3) for o in r['orders'])}, v "
                           f"{', '.join(_g(o, 3) for o in r['orders_v'])}; stable {_g(r['stable'])}, "
                           f"max rho - 1 = {_g(r['rho_max'] - 1, 2)}"),
                "damping")
    for rid, m, mp in ROWS:
        k = kernels[m]
        st, ss, sl = p["scale_time"], p["scale_step"], p["scale_load"]
        add("scale: dt 1e-100 .. 1e100 at fixed Omega, load 1/dt^2", rid,
            lambda k=k, mp=mp: R.scale_time(k, Omega=st["Omega"], dts=st["dts"], n_steps=st["n_steps"], **mp),
            lambda r: f"max diff from dt = 1: {_g(max(max(x['diff_u'], x['diff_v']) for x in r['rows']))}",
            "scale")
        add("scale: dt/T 1e-200 .. 1e150", rid,
            lambda k=k, mp=mp: R.scale_step(k, ratios=ss["ratios"], n_steps=ss["n_steps"], **mp),
            lambda r: "free drift max {}; not finite at dt/T {}".format(
                _g(max((x["drift"] for x in r["rows"] if x["drift"] is not None), default=None)),
                ", ".join(_g(x["ratio"]) for x in r["rows"] if x["outcome"] != "finite") or "none"),
            "scale")
        add("scale: loads 1e-200, 1e200", rid,
            lambda k=k, mp=mp: R.scale_load(k, loads=sl["loads"], n_steps=sl["n_steps"], **mp),
            lambda r: f"max diff of u/L from L = 1: {_g(max(max(x['diff_u'], x['diff_v']) for x in r['rows']))}",
            "scale")

    results = []
    for i, (case, method, fn, summary, section) in enumerate(jobs):
        ctx.progress(i, len(jobs), f"{case} [{method}]")
        try:
            r = fn()
            verdict = "PASS" if r["passed"] else "FAIL"
            measured = summary(r)
            crit = r["criterion"]
        except Exception as exc:  # noqa: BLE001 - a case that raises is a failed row, with the message
            r = {"error": f"{type(exc).__name__}: {exc}"}
            verdict, measured, crit = "FAIL", f"raised {type(exc).__name__}: {exc}", "-"
        rows.append([case, _label(method), measured, crit, verdict])
        results.append({"case": case, "method": method, "passed": verdict == "PASS", "measured": measured})
        detail[section].append(_clean(dict(r, case=case, row=method)))
    ctx.progress(len(jobs), len(jobs), "done")

    tables = {}
    n_pass = sum(r["passed"] for r in results)
    tables["Cases: pass or fail, with the measured numbers"] = (
        f"{n_pass} of {len(results)} cases pass. Sizes: free vibration {p['free']['n_steps']:.0e} steps per Omega, "
        f"det growth {p['det']['n_steps']:.0e} steps; every reference is independent of the kernels "
        "(40-digit matrix exponential, mpmath eigenvalues, `postint.numeric.exact` checked against 50-digit eq. (34), "
        "exact rational det of the matrices the kernels apply).\n\n"
        + table(["case", "method", "measured", "criterion", "verdict"], rows)
    )
    tables["Free vibration: drift per Omega"] = _free_table(detail["free"])
    tables["Growth from det A != 1 in floating point"] = _det_table(detail["det"])
    tables["Damping: observed orders"] = _damping_table(detail["damping"], _limits(ctx, kernels, ROWS, p))

    claims = _claims(results, detail, kernels)
    data = {}
    if ctx.wants("cases"):
        data["cases"] = results
    for key in ("mdof", "free", "det", "resonance", "damping", "scale"):
        if ctx.wants(key):
            data[key] = detail[key]
    return Result(data=data, tables=tables, claims=claims)


def _free_table(free: list) -> str:
    Oms = []
    for r in free:
        for x in r.get("rows", []):
            if x["Omega"] not in Oms:
                Oms.append(x["Omega"])
    header = ["method", "quantity"] + [_g(o, 2) for o in Oms]
    out = []
    for r in free:
        if "rows" not in r:
            continue
        by = {x["Omega"]: x for x in r["rows"]}
        m = _label(r.get("row", r["method"]))
        out.append([m, "drift u^2+(v/omega)^2"] + [_g(by[o]["drift_energy"], 2) if o in by else "-" for o in Oms])
        out.append([m, "drift invariant"] + [_g(by[o]["drift_invariant"], 2) if o in by else "-" for o in Oms])
        out.append([m, "det A_f - 1 (eps)"] + [_g(by[o]["det_minus_1"] / robustness.EPS, 2) if o in by
                                               else "-" for o in Oms])
    note = ("Largest relative drift over every step of the free vibration from (u, v/omega) = (1, 0.5), "
            "dt = 1, omega = Omega. The invariant is the quadratic form the method's matrix conserves "
            "(`robustness.invariant_form`): u^2 + (v/omega)^2 itself for pi3 and the trapezoidal rule, "
            "u^2 + (v/omega)^2/(1 - Omega^2/12) for the linear acceleration method. '-' : the run did not stay "
            "finite (the kernel raised).\n\n")
    return note + table(header, out)


def _det_table(det: list) -> str:
    out = []
    for r in det:
        if "det_ulps" not in r:
            continue
        out.append([_label(r.get("row", r["method"])), _g(r["Omega"]), _g(r["n_steps"]), _g(r["det_ulps"]), _g(r["predicted"]),
                    _g(r["growth_exact_Af"]), _g(r["growth_kernel"]), _g(r["growth_kernel_E"]),
                    _g(r["max_drift_kernel_E"]), _g(r["rounding_part"])])
    note = ("A_f: the matrix the kernel applies (read off one step). Its det - 1 is exact (rational arithmetic); "
            "A^T Q A = det(A) Q holds for every 2x2 matrix, so its invariant form E_Q grows by det^n exactly, "
            "confirmed by propagating A_f^n in 30 digits; the exact method conserves E = u^2 + (v/omega)^2.\n\n")
    return note + table(["method", "Omega", "steps", "det A_f - 1 (eps)", "det^n - 1", "30-digit A_f^n (E_Q)",
                         "kernel E_Q", "kernel E", "max drift E", "kernel - det^n"], out)


def _limits(ctx, kernels: dict, rows: list, p: dict) -> dict:
    """Per method: the stability limit of its derived record (exact, undamped) as
    ``(text, value)``, and per damping ratio of the table whether the kernel's A is
    stable just below it and unstable just above it."""
    from .stability import kernel_agrees, shown_limit

    out = {}
    for rid, m, mp in rows:
        text, value = shown_limit(ctx.record(m), mp)
        agrees = {}
        if value is not None and math.isfinite(value):
            agrees = {xi: kernel_agrees(kernels[m], value, xi=xi, **mp) for xi in p["damping"]["xi"]}
        out[rid] = (text, value, agrees)
    return out


def _limit_cells(limit, xi) -> list[str]:
    if limit is None:
        return ["-", "-"]
    text, value, agrees = limit
    if value is None:
        return ["not in the record", "-"]
    if not math.isfinite(value):
        return ["none (unconditionally stable)", "-"]
    shown = text if text == _g(value, 5) else f"{text} = {value:.5g}"
    return [shown, _g(agrees.get(xi))]


def _damping_table(damp: list, limits: dict | None = None) -> str:
    out = []
    for r in damp:
        if "orders" not in r:
            continue
        out.append([_label(r.get("row", r["method"])), _g(r["xi"]), ", ".join(str(n) for n in r["per_period"]),
                    ", ".join(_g(e, 2) for e in r["errors"]), ", ".join(_g(o, 3) for o in r["orders"]),
                    ", ".join(_g(o, 3) for o in r["orders_v"]),
                    _g(r["nominal_order"]), _g(r["stable"])]
                   + _limit_cells((limits or {}).get(r.get("row", r["method"])), r["xi"]))
    checks = [ok for _, _, agrees in (limits or {}).values() for ok in agrees.values()]
    note = ("omega = 1, f = sin(0.7 t), u0 = 1, v0 = 0.5 over two periods; error = max |u - u_exact| / max |u_exact| "
            "(exact: `postint.numeric.exact`, damped). Stable: Jury conditions on A over Omega in [1e-4, 1e4] (for the "
            "linear acceleration method below its limit). Stability limit: the largest stable Omega in the derived "
            "record (exact, undamped; for Newmark the record's conditions of unconditional stability at these beta, "
            "gamma). Kernel agrees: the kernel's A at this xi is stable at 1 - 1e-6 times the limit and unstable at "
            "1 + 1e-6 times it (Jury conditions)"
            + (": damping does not move the limit" if checks and all(checks) else "") + ".\n\n")
    return note + table(["method", "xi", "steps per period", "errors (u)", "observed orders (u)",
                         "observed orders (v)", "nominal", "stable", "stability limit Omega (record)",
                         "kernel agrees"], out)


def decoupled_nonproportional(kern, *, dt: float = 0.01, n_steps: int = 200, dashpot: float = 2.0) -> dict:
    """The negative control of the modal decomposition: a damping that the modes do not diagonalise.

    :func:`postint.numeric.robustness.small_model` with a dashpot of ``dashpot`` N s/m between the
    ground and the first mass on top of its Rayleigh damping; each mode of ``(M, K)`` is
    advanced alone with the diagonal of ``phi^T C phi`` (the coupling dropped), at ``dt`` and
    ``dt/2``, against the 30-digit matrix exponential of the coupled first-order system.

    Returns
    -------
    dict : ``error_u`` at ``dt`` and ``dt/2`` (relative to the reference's max), ``order``.
    """
    from postint.numeric import mdof
    from postint.numeric import robustness as R

    m = R.small_model()
    a0, a1 = m["rayleigh"]
    C = a0 * m["M"] + a1 * m["K"]
    C[0, 0] += dashpot
    modes = mdof.modal_decomposition(m["M"], m["K"])
    phi = modes.phi
    xi = np.diag(phi.T @ C @ phi) / (2 * modes.omega)
    q0, p0, Fm = phi.T @ (m["M"] @ m["u0"]), phi.T @ (m["M"] @ m["v0"]), phi.T @ m["F"]
    ur, _ = R.first_order_reference(m["M"], m["K"], C, m["F"], m["nu"], m["u0"], m["v0"], dt, n_steps, 30)
    errs = []
    for h, n, stride in ((dt, n_steps, 1), (dt / 2, 2 * n_steps, 2)):
        _, q, _ = kern.integrate(modes.omega, h, n, lambda t: np.sin(m["nu"] * np.asarray(t))[..., None] * Fm,
                                 u0=q0, v0=p0, xi=xi)
        u = np.asarray(q).reshape(n + 1, -1) @ phi.T
        errs.append(float(np.max(np.abs(u[::stride] - ur)) / np.max(np.abs(ur))))
    return {"error_u": errs, "order": math.log2(errs[0] / errs[1])}


def _claims(results: list, detail: dict, kernels: dict) -> list:
    out = []
    md = [r for r in results if r["case"].startswith("MDOF")]
    if md:
        ok = all(r["passed"] for r in md)
        ctl = decoupled_nonproportional(kernels["pi3"])
        small = [r for r in detail["mdof"] if "order" in r and "nominal_order" in r]
        orders = ", ".join(f"{r['method']} {r['order']:.2f}" for r in small)
        out.append(claim(
            "modal_decomposition", ok,
            "Section 2: with proportional damping the modal decomposition decouples eqs. (1)-(3). "
            f"solve_modal against the 40-digit matrix exponential of the first-order system: "
            f"{sum(r['passed'] for r in md)} of {len(md)} MDOF cases pass (observed orders of the 3-DOF models: "
            f"{orders}).",
            {"passed": sum(r["passed"] for r in md), "cases": len(md), "control": ctl},
            criterion="every MDOF case meets its criterion in the table above: the error against the first-order "
                      "system's matrix exponential converges at the method's nominal order (within 0.3), the sum "
                      "of single-mode runs equals solve_modal (1e-13), and the decades model stays within the sum "
                      "of its single-mode errors",
            control="a non-proportional damping (a 2 N s/m dashpot at the first mass of the 3-DOF model) solved by "
                    "the modes of (M, K) with the coupling of φᵀCφ dropped, PI3: error against the coupled reference "
                    f"{ctl['error_u'][0]:.3g} at Δt = 0.01 s and {ctl['error_u'][1]:.3g} at 0.005 s, observed order "
                    f"{ctl['order']:.2f} instead of 4 (solve_modal itself refuses such a C).",
            control_fails=abs(ctl["order"] - 4) > 0.3,
        ))
    return out


SCENES = [
    Scene(
        name="stiff",
        title="Stiff, extreme and long: robustness of the kernels",
        methods=METHODS,
        params=PARAMS,
        outputs=("cases", "mdof", "free", "det", "resonance", "damping", "scale"),
        run=run,
        order=900,
        sources=robustness.MODULES + ("postint.report.scenes.stability", "postint.numeric.robustness.conditional",
                                      "postint.report.scenes.section5.rows"),
    )
]


# ------------------------------------------------------------------ conditionally stable members on the stiff chain

#: the gain the best unconditionally stable row must have over a conditionally stable member, in steps at the
#: same target, to call the limit not worth it: an order of magnitude, so that the cost of a step (2-4 load
#: samples, 2 or 3 states) cannot reverse the verdict
NOT_WORTH = 10.0

LIMIT_PARAMS = {
    "named": NAMED,
    "newmark": NEWMARK,
    "chain": {"n_dof": 10, "decades": 8.0},
    "control": {"n_dof": 1, "decades": 0.0},
    "n_periods": 5,
    "tol": 1e-6,
    "chunk": 500_000,
    # the search gives up beyond this many steps (or n_stab): a first-order row at the target
    "max_steps": 2**20,
}


def _limit_runs(ctx, rows, chain, p, progress=""):
    from postint.numeric.robustness import conditional as C

    ch = C.stiff_chain(chain["n_dof"], chain["decades"])
    t_f = p["n_periods"] * ch["T_soft"]
    out = {}
    for i, (rid, m, par) in enumerate(rows):
        ctx.progress(i, len(rows), f"{progress}{rid}")
        out[rid] = C.steps_to_tolerance(ctx.kernel(m), ch, t_f, p["tol"], method=m, params=par, chunk=p["chunk"],
                                        max_steps=p["max_steps"])
    ctx.progress(len(rows), len(rows), f"{progress}done")
    return ch, t_f, out


def _verdict(res: dict) -> dict:
    """The members the claim is about (finite limit, order >= 4), the best unconditionally stable row, ratios."""
    members = [r for r, x in res.items() if math.isfinite(x["limit"]) and x["order"] >= 4]
    free = {r: x["n_steps"] for r, x in res.items() if math.isinf(x["limit"]) and x["n_steps"]}
    best = min(free, key=free.get) if free else None
    ratio = {r: (res[r]["n_steps"] / free[best]) if best and res[r]["n_steps"] else None for r in members}
    return {"members": members, "best": best, "ratio": ratio,
            "holds": bool(members and best and all(v is not None and v >= NOT_WORTH for v in ratio.values()))}


def _equal_work_text(member: str, e: dict) -> str:
    """What the errors at equal work say: the same to a factor 2 (then the rounding of n steps, n eps,
    is the comparison's floor), or their order."""
    errs = {o: x for o, x in e.items() if o != "n_steps"}
    n = e["n_steps"]
    if max(errs.values()) <= 2 * min(errs.values()):
        return (f"at {member}'s {n} steps every error is {min(errs.values()):.2g} to a factor 2, below the "
                f"rounding bound n eps = {n * robustness.EPS:.2g}: at that work no method is more accurate")
    return f"at {member}'s {n} steps, from the smallest error: " + ", ".join(
        f"{o} {x:.2g}" for o, x in sorted(errs.items(), key=lambda kv: kv[1]))


def run_limit(ctx) -> Result:
    from postint.numeric.robustness import conditional as C

    p = ctx.params
    rows = rows_of(p, ctx.scene.methods)
    _ROW_IDS.update({rid: (m, par) for rid, m, par in rows})
    ch, t_f, res = _limit_runs(ctx, rows, p["chain"], p)
    cch, ct_f, cres = _limit_runs(ctx, rows, p["control"], p, "control ")
    v, cv = _verdict(res), _verdict(cres)
    best = v["best"]
    # equal work: the best unconditional row and the trapezoidal rule at each member's step count
    equal = {}
    for r in v["members"]:
        n = res[r]["n_steps"]
        if not n:
            continue
        equal[r] = {"n_steps": n, r: res[r]["error"]}
        for o in dict.fromkeys([best, "trapezoidal"]):
            if o in _ROW_IDS:
                m, par = _ROW_IDS[o]
                equal[r][o] = C.model_error(ctx.kernel(m), ch, t_f, n, chunk=p["chunk"], **par)

    def lim(x):
        return "∞" if math.isinf(x) else f"{x:.4g}"

    trows = []
    for rid, m, par in rows:
        x, c = res[rid], cres[rid]
        trows.append([_label(rid), x["order"], lim(x["limit"]), _g(x["n_stab"]), _g(x["n_steps"]),
                      _g(x["limit_bound"]), _g(x["error"], 2), _g(x["load_evaluations"]),
                      _g(x["n_steps"] / res[best]["n_steps"], 3) if best and x["n_steps"] else "-",
                      _g(c["n_steps"]), _g(c["n_steps"] / cres[cv["best"]]["n_steps"], 3)
                      if cv["best"] and c["n_steps"] else "-"])
    note = (f"The stiff chain of the robustness cases: {p['chain']['n_dof']} DOF, spring stiffnesses over "
            f"{p['chain']['decades']:g} decades (stiff at the ground), load sin(0.5 t) at the soft end, from rest, "
            f"t_f = {p['n_periods']} periods of the softest mode (ω = {ch['omega_min']:.4g} ... {ch['omega_max']:.4g} "
            f"rad/s). Steps: the fewest (within 2%) that keep max |u - u_exact| / max |u_exact| <= {p['tol']:g} over "
            "every step and DOF (exact: eq. (34) per mode), never fewer than n_stab = t_f ω_max / Ω*. Control: the "
            f"soft mode alone ({p['control']['n_dof']} DOF, ω = {cch['omega_min']:.4g} rad/s), same target.\n\n")
    table_md = note + table(
        ["method", "order", "Ω*", "n_stab", "steps at target", "limit binds", "error", "load evaluations",
         "steps / best unconditional", "control: steps", "control: / best"], trows)
    if equal:
        table_md += "\n\nEqual work (the member's steps): max relative error of u\n\n" + table(
            ["member", "steps"] + [f"error {o}" for o in dict.fromkeys([*v["members"], best, "trapezoidal"])
                                   if any(o in e for e in equal.values())],
            [[r, _g(e["n_steps"])] + [_g(e.get(o), 2) for o in dict.fromkeys([*v["members"], best, "trapezoidal"])
                                      if any(o in x for x in equal.values())] for r, e in equal.items()])
    cond2 = [r for r, x in res.items() if math.isfinite(x["limit"]) and x["order"] < 4]
    detail = (
        "Beyond the paper: is a conditionally stable member worth its limit on a stiff problem? On the stiff chain "
        f"(ω_max/ω_min = {ch['omega_max'] / ch['omega_min']:.3g}) at the target {p['tol']:g}: "
        + "; ".join(f"{r} (order {res[r]['order']}, Ω* = {res[r]['limit']:.4g}) {_g(res[r]['n_steps'])} steps "
                    f"(n_stab {_g(res[r]['n_stab'])}, error there {res[r]['error']:.2g})" for r in v["members"])
        + f"; the best unconditionally stable row, {best}, {_g(res[best]['n_steps']) if best else '-'} steps; "
        "members over it: " + ", ".join(f"{r} {_g(x, 3)}" for r, x in v["ratio"].items())
        + ". The trapezoidal rule needs " + _g(res.get("trapezoidal", {}).get("n_steps"))
        + ", the dissipative rows " + ", ".join(f"{r} {_g(res[r]['n_steps'])}" for r, _, _ in rows
                                                if r.startswith(("generalized_alpha_", "hht_")) or r == "bathe")
        + "; the second-order conditionally stable members " + ", ".join(
            f"{r} {_g(res[r]['n_steps'])} (n_stab {_g(res[r]['n_stab'])})" for r in cond2)
        + ". Equal work, at each member's steps: " + "; ".join(
            f"{r} {e['n_steps']} steps: " + ", ".join(f"{o} {e[o]:.2g}" for o in e if o != "n_steps")
            for r, e in equal.items())
        + ". " + "; ".join(_equal_work_text(r, e) for r, e in equal.items())
        + ". With the limit binding, the member spends its steps on modes the target does not need."
    )
    c = claim(
        "conditional_limit_not_worth_on_stiff", v["holds"], detail,
        {"steps": {r: x["n_steps"] for r, x in res.items()}, "n_stab": {r: x["n_stab"] for r, x in res.items()},
         "limit": {r: (x["limit"] if math.isfinite(x["limit"]) else "inf") for r, x in res.items()},
         "order": {r: x["order"] for r, x in res.items()}, "error": {r: x["error"] for r, x in res.items()},
         "members": v["members"], "best": best, "ratio": v["ratio"], "equal_work": equal,
         "control": {"steps": {r: x["n_steps"] for r, x in cres.items()}, "best": cv["best"], "ratio": cv["ratio"]}},
        criterion=f"every conditionally stable member of order >= 4 (finite Ω*, from the records) needs at least "
                  f"{NOT_WORTH:g} times the steps of the best unconditionally stable row to reach max relative error "
                  f"{p['tol']:g} on the stiff chain (its limit not worth it); the members must exist",
        control="the same criterion on the soft mode alone (no stiff modes), where the limit does not bind: "
                + ", ".join(f"{r} {_g(cres[r]['n_steps'])} steps" for r in cv["members"])
                + f" against {cv['best']} {_g(cres[cv['best']]['n_steps']) if cv['best'] else '-'}: ratios "
                + ", ".join(f"{r} {_g(x, 3)}" for r, x in cv["ratio"].items()) + ".",
        control_fails=not cv["holds"], check="stiff_conditional_limit",
    )
    data = {}
    if ctx.wants("steps"):
        data["steps"] = _clean({r: {k: x[k] for k in ("order", "limit", "n_stab", "n_steps", "error", "limit_bound",
                                                        "load_evaluations", "Omega_max", "Omega_min")}
                                for r, x in res.items()})
    if ctx.wants("control"):
        data["control"] = _clean({r: {k: x[k] for k in ("n_stab", "n_steps", "error")} for r, x in cres.items()})
    if ctx.wants("equal_work"):
        data["equal_work"] = equal
    return Result(data=data, tables={"Conditionally stable members on the stiff chain: steps at equal accuracy":
                                     table_md}, claims=[c])


SCENES.append(Scene(
    name="stiff_limit",
    title="Stiff chain: is a conditionally stable member worth its limit?",
    methods=METHODS,
    params=LIMIT_PARAMS,
    outputs=("steps", "control", "equal_work"),
    run=run_limit,
    order=905,
    sources=robustness.MODULES + ("postint.numeric.robustness.conditional", "postint.report.scenes.section5.rows"),
))
