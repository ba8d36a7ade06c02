"""The Padé family of Song, Eisenträger & Zhang beside PI3 and the dissipative second-order methods.

The diagonal members ``pade_MM`` (the ``[M/M]`` step, order ``2M``; ``pade_22`` is PI3) and the
mixed-order members ``pade_mixed_MM`` (``rho_inf [M/M] + (1 - rho_inf) [M-1/M]``, order
``2M - 1``, spectral radius ``rho_inf`` at infinity) of ``postint.symbolic.methods.pade``:

- accuracy against cost on a damped oscillator (``eps = nu/omega = 0.9``, ``xi = 0.05``,
  ``f = sin(nu t)`` from rest, 20 periods, against the exact response): the relative max
  displacement error at each number of steps per period, the fewest steps per period that
  reach each tolerance, and their cost for a structure integrated directly
  (``postint.mdof.solve_direct``): the step solves ``Q(dt F) y_{n+1} = ...`` by stages, one
  complex ``N x N`` solve per complex pair of roots of ``Q`` and one real solve per real root,
  a complex solve counted as two real ones (twice the bytes; the ``direct_cost`` scene measures
  it). So ``pade_MM`` and ``pade_mixed_MM`` cost ``M`` real solves a step, PI3 two (its one
  complex pair), generalized-alpha, HHT and the trapezoidal rule one, the rho_inf-Bathe method
  two (its two sub-steps);
- the dissipative members against generalized-alpha (Chung & Hulbert), HHT and rho_inf-Bathe
  at the same ``rho_inf``;
- the spurious resonance: the height of the peak of ``|H_u|/|H_u*|`` (eqs. 25-27) against
  ``Omega`` (:func:`.dissipative.peak`); a diagonal member keeps its roots on the unit circle
  (``|R(i y)| = 1``): a pole on the real ``eps`` axis, an infinite peak, as for PI3.
"""

from __future__ import annotations

import numpy as np

from postint.numeric.amplification import kernel_spectral_radius
from postint.presentation.markdown import table
from postint.report.claims import claim
from postint.report.scene import Result, Scene

from .dissipative import chung_hulbert, peak, strictly_inside

#: the orders M of the diagonal members beyond PI3 ([2/2]), and of the mixed members
HIGH_M, MIXED_M = (3, 4, 5), (2, 3, 4)
DIAGONAL = ("pade_22",) + tuple(f"pade_{m}{m}" for m in HIGH_M)
MIXED = ("pade_mixed_22", "pade_mixed_33", "pade_mixed_44")
METHODS = ("pi3", "trapezoidal", "generalized_alpha", "hht", "bathe") + DIAGONAL + MIXED

#: real N x N solves per step of direct integration (a complex solve counted as two)
SOLVES = {"pi3": 2, "trapezoidal": 1, "generalized_alpha": 1, "hht": 1, "bathe": 2,
          **{f"pade_{m}{m}": m for m in (2, *HIGH_M)}, **{f"pade_mixed_{m}{m}": m for m in MIXED_M}}
#: the order of each kernel as the scene labels it (the records hold it; checked in run)
ORDER = {"pi3": 4, "trapezoidal": 2, "generalized_alpha": 2, "hht": 2, "bathe": 2,
         **{f"pade_{m}{m}": 2 * m for m in (2, *HIGH_M)}, **{f"pade_mixed_{m}{m}": 2 * m - 1 for m in MIXED_M}}


def members(p) -> list[tuple[str, str, dict, float | None]]:
    """(label, kernel, parameters, rho_inf) of every curve."""
    out = [("PI3", "pi3", {}, 1.0), ("trapezoidal", "trapezoidal", {}, 1.0)]
    out += [(f"Padé [{m}/{m}]", f"pade_{m}{m}", {}, 1.0) for m in HIGH_M]
    for r in p["rhos"]:
        out += [(f"mixed [{m - 1}/{m}]+[{m}/{m}] ρ∞={r:g}", f"pade_mixed_{m}{m}", {"rho_inf": r}, r) for m in MIXED_M]
        out += [(f"gen.-α ρ∞={r:g}", "generalized_alpha", chung_hulbert(r), r),
                (f"Bathe ρ∞={r:g}", "bathe", {"rho_inf": r}, r)]
        if r >= 0.5:  # HHT's alpha in [-1/3, 0]: rho_inf = (1 + alpha)/(1 - alpha) in [1/2, 1]
            out.append((f"HHT ρ∞={r:g}", "hht", {"alpha": (r - 1) / (r + 1)}, r))
    return out


def _fewest(spp: list, err: list, tol: float) -> int | None:
    """The fewest steps per period of the grid whose error is <= tol (on this grid the errors fall
    monotonically down to round-off, 1e-14, below every tolerance asked)."""
    for i, n in enumerate(spp):
        if err[i] <= tol:
            return n
    return None


def run(ctx) -> Result:
    from fractions import Fraction

    import sympy as sp

    from postint.numeric.exact import sine_response
    from postint.presentation import plots
    from postint.symbolic import symbols as S

    p = ctx.params
    for m in ("pi3",) + DIAGONAL + MIXED:  # the labels' orders are the records' (generic: at every parameter)
        assert int(ctx.record(m)["order"]) == ORDER[m], (m, ctx.record(m)["order"])
    nu, eps, xi = p["nu"], p["eps"], p["xi"]
    omega = nu / eps
    T = 2 * np.pi / omega
    spp = list(p["steps_per_period"])
    mem = members(p)
    errors = {}
    for i, (lab, m, par, _) in enumerate(mem):
        ctx.progress(i, len(mem) + 1, lab)
        k = ctx.kernel(m)
        row = []
        for n in spp:
            t, u, _ = k.integrate(omega, T / n, n * p["periods"], lambda s: np.sin(nu * s), xi=xi, **par)
            ue, _ = sine_response(omega, nu, np.asarray(t), xi)
            row.append(float(np.max(np.abs(u - ue)) / np.max(np.abs(ue))))
        errors[lab] = row
    kern = {lab: m for lab, m, _, _ in mem}
    tols = list(p["tols"])
    every = sorted(set(tols) | set(p["diss_tols"]), reverse=True)
    fewest = {lab: {f"{t:g}": _fewest(spp, e, t) for t in every} for lab, e in errors.items()}
    cost = {lab: {k: (None if v is None else v * SOLVES[kern[lab]]) for k, v in f.items()} for lab, f in fewest.items()}

    def c(lab, t):
        return cost[lab][f"{t:g}"]

    def ratio(a, b, t):  # a's cost over b's (inf where a does not reach t on the grid, nan where neither does)
        ca, cb = c(a, t), c(b, t)
        if ca is None:
            return float("nan") if cb is None else float("inf")
        return float(ca / cb) if cb is not None else 0.0

    # ------------------------------------------------------------------ table and figure
    rows = []
    for lab, m, _, rho in mem:
        rows.append([lab, str(ORDER[m]), "-" if rho is None else f"{rho:g}", str(SOLVES[m]),
                     *[("-" if c(lab, t) is None else f"{fewest[lab][f'{t:g}']} / {c(lab, t)}") for t in tols]])
    md = table(["member", "order", "ρ∞", "real solves per step",
                *[f"tol {t:g}: steps per period / solves per period" for t in tols]], rows)
    fig, (ax, bx) = plots.figure(1, 2, figsize=(12.0, 4.6))
    for i, (lab, m, _, rho) in enumerate(mem):
        if rho not in (1.0, p["rhos"][0]):
            continue
        ls = "-" if m.startswith("pade") else "--"
        ax.loglog(spp, errors[lab], ls, label=lab, color=f"C{i % 10}", marker=".", markersize=3)
        solves = [n * SOLVES[m] for n in spp]
        bx.loglog(solves, errors[lab], ls, label=lab, color=f"C{i % 10}", marker=".", markersize=3)
    for a in (ax, bx):
        a.set_ylabel("relative max displacement error (-)")
        a.set_ylim(1e-15, 10)
        for t in tols:
            a.axhline(t, color="0.8", linewidth=0.6, zorder=0)
    ax.set_xlabel("steps per period T/dt (-)")
    bx.set_xlabel("real N x N solves per period of direct integration (-)")
    bx.legend(*ax.get_legend_handles_labels(), fontsize=6, ncol=2, loc="lower left")
    ax.set_title(f"ε = {eps:g}, ξ = {xi:g}, {p['periods']} periods")
    bx.set_title("the same against the solves of direct integration")

    # ------------------------------------------------------------------ claims
    high = [f"Padé [{m}/{m}]" for m in HIGH_M]
    where = {lab: next((f"{t:g}" for t in tols if ratio(lab, "PI3", t) < 1), None) for lab in high}
    best = {f"{t:g}": min(high, key=lambda lab: ratio(lab, "PI3", t)) for t in tols}
    strict = [t for t in tols if t <= p["high_accuracy"]]
    gain = {f"{t:g}": ratio(best[f"{t:g}"], "PI3", t) for t in tols}
    ok = all(gain[f"{t:g}"] <= p["pay_ratio"] for t in strict)
    # control: Pade [2/2] (PI3's step) in place of the higher members
    own = {f"{t:g}": ratio("PI3", "PI3", t) for t in strict}
    claims = [claim(
        "pade_beats_pi3", ok,
        f"Damped oscillator (ε = {eps:g}, ξ = {xi:g}, f = sin(ν t) from rest, {p['periods']} periods, relative max "
        "displacement error against the exact response); the fewest steps per period of the grid "
        f"({spp[0]} ... {spp[-1]}) that reach each tolerance, times the real N x N solves per step of direct "
        "integration (PI3 2, [M/M] M): "
        + "; ".join(f"tol {t:g}: PI3 {c('PI3', t)}, " + ", ".join(f"{lab} {c(lab, t)}" for lab in high)
                    + f" (best/PI3 = {gain[f'{t:g}']:.3g})" for t in tols)
        + ". Each order starts to pay (fewer solves than PI3) from tolerance "
        + ", ".join(f"{lab}: {where[lab] or 'never on this grid'}" for lab in high)
        + ". In steps per period alone (modal integration, the kernels: a 2 x 2 update and M + 1 force samples "
          "a step, the work_precision scene times them): "
        + "; ".join(f"tol {t:g}: PI3 {fewest['PI3'][f'{t:g}']}, "
                    + ", ".join(f"{lab} {fewest[lab][f'{t:g}']}" for lab in high) for t in tols) + ".",
        {"steps_per_period": spp, "errors": {k: errors[k] for k in ["PI3", *high]}, "fewest": fewest,
         "solves_per_period": cost, "best_over_pi3": gain, "pays_from": where},
        criterion=f"at every tolerance <= {p['high_accuracy']:g} the cheapest of {', '.join(high)} needs at most "
                  f"{p['pay_ratio']:g} x PI3's solves per period",
        control="Padé [2/2] (PI3's own step, the same solves) in place of them: "
                + ", ".join(f"tol {k}: {v:.3g} x" for k, v in own.items()) + ".",
        control_fails=not all(v <= p["pay_ratio"] for v in own.values()), check="pade_cost_to_tolerance")]

    # the dissipative members at the same rho_inf
    diss_rows, beat, worst = [], {}, {}
    for r in p["rhos"]:
        mixed = f"mixed [3/4]+[4/4] ρ∞={r:g}"
        others = [lab for lab, m, _, rho in mem if rho == r and not m.startswith("pade")]
        for t in p["diss_tols"]:
            rs = {o: ratio(mixed, o, t) for o in others}
            beat[f"{r:g} @ {t:g}"] = rs
            worst[f"{r:g} @ {t:g}"] = max(rs.values())
            diss_rows.append([f"{r:g}", f"{t:g}", f"{c(mixed, t)}",
                              ", ".join(f"{o} {c(o, t) if c(o, t) is not None else '> grid'}" for o in others),
                              f"{max(rs.values()):.3g}"])
    md2 = table(["ρ∞", "tol", "mixed [3/4]+[4/4]: solves per period", "second-order members at the same ρ∞",
                 "largest cost ratio mixed/other"], diss_rows)
    ok2 = all(v <= p["pay_ratio"] for v in worst.values())
    ctl2 = {f"{r:g} @ {t:g}": ratio(f"gen.-α ρ∞={r:g}", f"gen.-α ρ∞={r:g}", t) for r in p["rhos"] for t in p["diss_tols"]}
    at20 = {lab: errors[lab][spp.index(20)] for lab, _, _, rho in mem if rho in p["rhos"]} if 20 in spp else {}
    claims.append(claim(
        "pade_mixed_beats_dissipative", ok2,
        "The same problem: solves per period to reach each tolerance, the mixed-order member [3/4]+[4/4] (order 7, "
        "4 real solves a step) against generalized-alpha, rho_inf-Bathe and HHT (order 2) at the same ρ∞: "
        + "; ".join(f"ρ∞ {k}: " + ", ".join(f"{o} {v:.3g} x" for o, v in rs.items()) for k, rs in beat.items())
        + (". Relative max error at 20 steps per period: " + ", ".join(f"{k} {v:.3g}" for k, v in at20.items())
           if at20 else "") + ".",
        {"cost_ratio": beat, "error_at_20_steps_per_period": at20},
        criterion=f"at every ρ∞ in {list(p['rhos'])} and tolerance in {list(p['diss_tols'])} the mixed member needs at "
                  f"most {p['pay_ratio']:g} x the solves per period of each second-order member at that ρ∞",
        control="generalized-alpha against itself (the criterion on a member that is not better): "
                + ", ".join(f"{k}: {v:.3g} x" for k, v in ctl2.items()) + ".",
        control_fails=not all(v <= p["pay_ratio"] for v in ctl2.values()), check="pade_mixed_cost_to_tolerance"))

    # ------------------------------------------------------------------ the spurious resonance
    Om = np.geomspace(*p["peak_Omega"], p["peak_n"])
    peak_mem = [(lab, m, par, rho) for lab, m, par, rho in mem
                if rho in p["peak_rhos"] and (m.startswith("pade_mixed") or m == "generalized_alpha")]
    heights, radius = {}, {}
    for i, (lab, m, par, _) in enumerate(peak_mem):
        ctx.progress(i, len(peak_mem), f"peak {lab}")
        k = ctx.kernel(m)
        radius[lab] = float(np.max(kernel_spectral_radius(k, Om, **par)))
        heights[lab] = [peak(k, float(O), par)[1] for O in Om]
    diag_radius = {}
    for lab, m in (("PI3", "pi3"), *((f"Padé [{m}/{m}]", f"pade_{m}{m}") for m in HIGH_M)):
        r = kernel_spectral_radius(ctx.kernel(m), Om)
        diag_radius[lab] = float(np.max(np.abs(r - 1.0)))
    fig2, cx = plots.figure(figsize=(7.0, 4.4))
    for i, (lab, m, _, _) in enumerate(peak_mem):
        cx.loglog(Om, heights[lab], "-" if m.startswith("pade") else "--", label=lab, color=f"C{i % 10}", marker=".",
                  markersize=3)
    cx.set_xlabel("Ω = ωΔt (-)")
    cx.set_ylabel("height of the spurious peak, max |H_u|/|H_u*| (-)")
    cx.set_title("Spurious peak: mixed Padé members against generalized-alpha")
    cx.legend(fontsize=7)
    # every eigenvalue strictly inside the unit circle for every Omega > 0, exactly from the records
    # (dissipative.strictly_inside; the mixed records carry rho_inf itself, substituted here)
    proofs = {}
    for lab, m, _, rho in peak_mem:
        rec = ctx.record(m)
        if m.startswith("pade_mixed"):
            r = sp.Rational(Fraction(str(rho)))
            rec = {"A": [[sp.sstr(S.parse(e).subs(S.rho_inf, r)) for e in row] for row in rec["A"]]}
            proofs[lab] = strictly_inside(rec, None)
        else:
            proofs[lab] = strictly_inside(rec, rho)
    diag_proofs = {lab: strictly_inside(ctx.record(m), None)
                   for lab, m in (("PI3", "pi3"), *((f"Padé [{m}/{m}]", f"pade_{m}{m}") for m in HIGH_M))}
    mixed_labs = [lab for lab, m, _, _ in peak_mem if m.startswith("pade_mixed")]
    ga_labs = [lab for lab, m, _, _ in peak_mem if m == "generalized_alpha"]
    bound = p["peak_bound"]
    ok3 = all(proofs[lab]["strict"] and max(heights[lab]) <= bound for lab in mixed_labs)
    hO = {lab: [h * o for h, o in zip(heights[lab], Om)] for lab in heights}
    claims.append(claim(
        "pade_spurious_peak", ok3,
        f"Height of the spurious peak of |H_u|/|H_u*| (the kernels' transfer_ratio, maximised over 0 < ε < 1) on Ω in "
        f"[{Om[0]:g}, {Om[-1]:g}] ({Om.size} points): "
        + "; ".join(f"{lab}: {heights[lab][0]:.4g} at Ω = {Om[0]:g}, at most {max(heights[lab]):.4g} (at Ω = "
                    f"{Om[int(np.argmax(heights[lab]))]:.3g})" for lab in mixed_labs)
        + ". Generalized-alpha at the same ρ∞: " + "; ".join(
            f"{lab}: {heights[lab][0]:.4g} at Ω = {Om[0]:g}, height x Ω {min(hO[lab]):.4g} ... {max(hO[lab]):.4g}"
            for lab in ga_labs)
        + ". The mixed members' algorithmic damping (Ω^(2M-1)) outgrows their period error (Ω^(2M)) as Ω -> 0, so "
          "their peak falls to 1 (no spurious resonance left), where generalized-alpha's (damping Ω^3, period "
          "error Ω^2) grows as 1/Ω. Every eigenvalue strictly inside the circle for every Ω > 0, from the records: "
        + "; ".join(f"{lab}: {proofs[lab]['why']}" for lab in mixed_labs)
        + ". The diagonal members keep their roots on the circle (a pole on the real ε axis, an infinite peak, as "
          "PI3): " + "; ".join(f"{lab}: {v['why']}" for lab, v in diag_proofs.items()) + ".",
        {"Omega": Om.tolist(), "heights": heights, "strictly_inside": {k: v["strict"] for k, v in proofs.items()},
         "diagonal_strictly_inside": {k: v["strict"] for k, v in diag_proofs.items()},
         "diagonal_radius_minus_1": diag_radius},
        criterion=f"for each mixed member at ρ∞ in {list(p['peak_rhos'])}: every eigenvalue of the undamped A strictly "
                  f"inside the unit circle for every Ω > 0 (exact) and the peak height <= {bound:g} at every Ω of the "
                  "grid",
        control="generalized-alpha at the same ρ∞ (the same criterion): largest height "
                + ", ".join(f"{lab} {max(heights[lab]):.4g}" for lab in ga_labs) + ".",
        control_fails=not any(proofs[lab]["strict"] and max(heights[lab]) <= bound for lab in ga_labs),
        check="pade_spurious_peak"))
    data = {}
    if ctx.wants("errors"):
        data["errors"] = {"steps_per_period": spp, "relative_max": errors}
    if ctx.wants("peaks"):
        data["peaks"] = {"Omega": Om.tolist(), "heights": heights}
    ctx.progress(1, 1, "done")
    return Result(
        data=data,
        figures={"pade_accuracy": fig, "pade_spurious_peak": fig2},
        tables={"Padé members: steps and solves per period to a tolerance": md,
                "Mixed Padé against the dissipative second-order methods": md2},
        claims=claims,
        captions={
            "pade_accuracy": "Left: relative max displacement error against steps per period; right: the same "
                             "against the real N x N solves per period of direct integration (a complex solve "
                             "counted as two). Solid: the Padé members; dashed: PI3, the trapezoidal rule and the "
                             f"second-order dissipative methods at ρ∞ = {p['rhos'][0]:g}.",
            "pade_spurious_peak": "The height of the spurious peak against Ω; the mixed Padé members (solid) beside "
                                  "generalized-alpha (dashed) at the same ρ∞.",
        },
    )


SCENES = [
    Scene(
        name="pade",
        title="The Padé family (Song, Eisenträger & Zhang) against PI3 and the dissipative methods",
        methods=METHODS,
        params={
            "nu": 1.0, "eps": 0.9, "xi": 0.05, "periods": 20,
            "steps_per_period": [4, 5, 6, 8, 10, 12, 16, 20, 25, 32, 40, 50, 64, 80, 100, 128, 160, 200, 256, 320,
                                 400, 512, 640, 800, 1024, 1280, 1600, 2048],
            "tols": [1e-2, 1e-4, 1e-6, 1e-8, 1e-10], "high_accuracy": 1e-6, "pay_ratio": 0.5,
            "rhos": [0.0, 0.5, 0.8], "diss_tols": [1e-2, 1e-3, 1e-4],
            "peak_rhos": [0.0, 0.5], "peak_Omega": [1e-2, 3.0], "peak_n": 13, "peak_bound": 1.5,
        },
        outputs=("errors", "peaks"),
        run=run,
        order=85,
        needs_sympy=True,
        sources=("postint.numeric.amplification",),
    ),
]
